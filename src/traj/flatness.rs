//! Full-state references by differential flatness: attitude, body rates,
//! collective and rotor thrusts from position derivatives and heading.
//!
//! Conventions: world ENU (z up), body FLU, body z along thrust, quaternion
//! world-from-body with `w` first. The vehicle obeys
//! `m a = R e3 T + m g - R D R^T v` (linear body drag `D`), so the thrust
//! vector is `c = m (a - g) + R D R^T v`, `T = |c|`, `z_B = c / T`. The
//! attitude completes `z_B` with the heading `psi` as `x_B ~ y_C x z_B`,
//! `y_C = (-sin psi, cos psi, 0)`, `y_B = z_B x x_B`. Body rates are the
//! exact `vee(R^T dR/dt)` of this construction, with `dc/dt` from the jerk;
//! since `c` depends on `R` (drag) and `dc/dt` on the body rates, both are
//! found by fixed-point iteration (exact at convergence; without drag one
//! pass is exact). Where the source has no jerk (PMM: piecewise-constant
//! acceleration) the jerk is taken as zero, so the body rates are those of
//! the heading rate alone. In free fall (`c = 0`) the body z axis is taken
//! vertical. Rotor thrusts are the hover-like equal split
//! `T / 4` (no torque feed-forward).
//!
//! With a tilt limit ([`FlatnessParams::with_max_tilt`]) the thrust vector
//! `c` (and `dc/dt`) is first projected onto the cone of tilts the vehicle can
//! fly (`thrust_cone`): a reference asking for more downward acceleration than
//! gravity and drag give (PMM references do) yields the closest upright
//! attitude and thrust instead of an upside-down one, while references inside
//! the cone are unchanged. The acceleration the projected thrust cannot give
//! is reported ([`FullState::infeasible_acceleration`]) so that a reference
//! window can make its positions and velocities agree
//! (`experiment::FeasibleReference`).

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3, Vector4};

use super::sample::Sample;
use super::stats::gravity;
use super::thrust_cone::project_thrust;
use super::{TrajError, Trajectory};
use crate::models::{NREF, REFERENCE};

/// Thrust (N) below which the thrust direction is taken as vertical.
const MIN_THRUST: f64 = 1e-9;
/// Most fixed-point passes for the drag coupling (it stops once converged).
const MAX_DRAG_PASSES: usize = 100;

/// Vehicle parameters the flat outputs map through.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlatnessParams {
    /// Mass (kg); no default.
    pub mass: f64,
    /// Linear body drag diagonal `D` (N s/m), `F_B = -D v_B`; default zero.
    pub body_drag: Vector3<f64>,
    /// Largest tilt (rad) of the thrust vector from world up; a reference
    /// asking for more is projected onto it. Default `None`: no projection.
    pub max_tilt: Option<f64>,
}

impl FlatnessParams {
    /// Parameters for `mass` without drag.
    pub fn new(mass: f64) -> Result<Self, TrajError> {
        if !(mass.is_finite() && mass > 0.0) {
            return Err(TrajError::invalid(
                "mass",
                format!("{mass}, expected a positive mass in kg"),
            ));
        }
        Ok(FlatnessParams {
            mass,
            body_drag: Vector3::zeros(),
            max_tilt: None,
        })
    }

    /// The same with the thrust vector projected onto tilts up to `max_tilt`
    /// (rad, in (0, pi/2]; see the module documentation).
    pub fn with_max_tilt(self, max_tilt: f64) -> Result<Self, TrajError> {
        if !(max_tilt > 0.0 && max_tilt <= std::f64::consts::FRAC_PI_2) {
            return Err(TrajError::invalid(
                "max_tilt",
                format!("{max_tilt} rad, expected a tilt in (0, pi/2]"),
            ));
        }
        Ok(FlatnessParams {
            max_tilt: Some(max_tilt),
            ..self
        })
    }

    /// The same with linear body drag `body_drag` (N s/m, each >= 0).
    pub fn with_drag(self, body_drag: Vector3<f64>) -> Result<Self, TrajError> {
        if body_drag.iter().any(|d| !(d.is_finite() && *d >= 0.0)) {
            return Err(TrajError::invalid(
                "body_drag",
                format!("{body_drag:?}, expected finite non-negative coefficients"),
            ));
        }
        Ok(FlatnessParams { body_drag, ..self })
    }
}

/// The full state (and thrusts) of a reference sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FullState {
    /// Position (m).
    pub p: Vector3<f64>,
    /// Attitude quaternion world-from-body `(w, x, y, z)`, `w >= 0`.
    pub q: Vector4<f64>,
    /// Velocity, world (m/s).
    pub v: Vector3<f64>,
    /// Body rates, body FLU (rad/s).
    pub w: Vector3<f64>,
    /// Collective thrust (N).
    pub thrust: f64,
    /// Rotor thrusts (N).
    pub f: Vector4<f64>,
    /// The part of the sample's acceleration the (tilt-limited) thrust cannot
    /// give, world (m/s^2): `(c_projected - c) / m`; zero inside the cone and
    /// without a tilt limit.
    pub infeasible_acceleration: Vector3<f64>,
}

impl FullState {
    /// The flat reference vector `p, q, v, w, f` (see [`NREF`]), laid out as
    /// the models declare ([`REFERENCE`]).
    pub fn to_reference(&self) -> [f64; NREF] {
        let (mut r, at) = ([0.0; NREF], REFERENCE);
        r[at.p.range()].copy_from_slice(self.p.as_slice());
        r[at.q.range()].copy_from_slice(self.q.as_slice());
        r[at.v.range()].copy_from_slice(self.v.as_slice());
        r[at.w.range()].copy_from_slice(self.w.as_slice());
        r[at.f.range()].copy_from_slice(self.f.as_slice());
        r
    }
}

/// The attitude of thrust direction `z` (unit) and heading `psi`, and its
/// time derivative for `dz` and `dpsi`.
fn attitude(
    z: &Vector3<f64>,
    dz: &Vector3<f64>,
    psi: f64,
    dpsi: f64,
) -> (Matrix3<f64>, Matrix3<f64>) {
    let yc = Vector3::new(-psi.sin(), psi.cos(), 0.0);
    let dyc = Vector3::new(-psi.cos(), -psi.sin(), 0.0) * dpsi;
    let u = yc.cross(z);
    let du = dyc.cross(z) + yc.cross(dz);
    let x = u / u.norm();
    let dx = (du - x * x.dot(&du)) / u.norm();
    let y = z.cross(&x);
    let dy = dz.cross(&x) + z.cross(&dx);
    (
        Matrix3::from_columns(&[x, y, *z]),
        Matrix3::from_columns(&[dx, dy, *dz]),
    )
}

/// The full state of sample `s` by differential flatness (see the module
/// documentation). A sample that already carries attitude, body rates and
/// rotor thrusts (CPC files) is passed through, its collective thrust being
/// their sum.
pub fn flat_state(s: &Sample, params: &FlatnessParams) -> FullState {
    if let (Some(q), Some(w), Some(f)) = (s.q, s.w, s.f) {
        return FullState {
            p: s.p,
            q,
            v: s.v,
            w,
            thrust: f.sum(),
            f,
            infeasible_acceleration: Vector3::zeros(),
        };
    }
    let m = params.mass;
    let d = Matrix3::from_diagonal(&params.body_drag);
    let jerk = s.jerk.unwrap_or_else(Vector3::zeros);
    let base = (s.a - gravity()) * m;
    let mut rot: Matrix3<f64> = Matrix3::identity();
    let mut omega_hat: Matrix3<f64> = Matrix3::zeros();
    let passes = if params.body_drag == Vector3::zeros() {
        1
    } else {
        MAX_DRAG_PASSES
    };
    let (mut c, mut dc) = (base, jerk * m);
    let project = |c: &Vector3<f64>, dc: &Vector3<f64>| match params.max_tilt {
        Some(max_tilt) => project_thrust(c, dc, max_tilt),
        None => (*c, *dc),
    };
    for pass in 0..=passes {
        if pass > 0 {
            let dr: Matrix3<f64> = rot * omega_hat;
            let (c_new, dc_new) = (
                base + rot * d * rot.transpose() * s.v,
                jerk * m
                    + (dr * d * rot.transpose() + rot * d * dr.transpose()) * s.v
                    + rot * d * rot.transpose() * s.a,
            );
            let converged = (c_new - c).norm() <= 1e-15 * c.norm()
                && (dc_new - dc).norm() <= 1e-13 * (1.0 + dc.norm());
            (c, dc) = (c_new, dc_new);
            if converged {
                break;
            }
        }
        let (cp, dcp) = project(&c, &dc);
        // Free fall (no thrust) leaves the thrust direction free: keep it vertical.
        let (z, dz) = if cp.norm() > MIN_THRUST {
            let z = cp / cp.norm();
            (z, (dcp - z * z.dot(&dcp)) / cp.norm())
        } else {
            (Vector3::z(), Vector3::zeros())
        };
        let (r, dr) = attitude(&z, &dz, s.heading, s.heading_rate);
        rot = r;
        omega_hat = r.transpose() * dr;
    }
    let w = Vector3::new(omega_hat[(2, 1)], omega_hat[(0, 2)], omega_hat[(1, 0)]);
    let uq = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rot));
    let sign = if uq.w < 0.0 { -1.0 } else { 1.0 };
    let q = Vector4::new(uq.w, uq.i, uq.j, uq.k) * sign;
    let projected = project(&c, &dc).0;
    let thrust = projected.norm();
    FullState {
        p: s.p,
        q,
        v: s.v,
        w,
        thrust,
        f: Vector4::repeat(thrust / 4.0),
        infeasible_acceleration: (projected - c) / m,
    }
}

/// The flat full-state reference (see [`NREF`]) of `traj` at time `t`
/// (sampled as [`Trajectory::sample`] does), for the controller's
/// `Model::reference`.
pub fn full_state_reference(traj: &Trajectory, t: f64, params: &FlatnessParams) -> [f64; NREF] {
    flat_state(&traj.sample(t), params).to_reference()
}
