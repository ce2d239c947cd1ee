//! The stored CPC trajectories' attitude convention, checked against the
//! CPC solution's own motion as the trajectory reader hands it to the
//! controllers: the body z axis of each stored quaternion is the direction of
//! the thrust that central differences of the stored velocity need
//! (`m (dv/dt - g) + R D R^T v`), and central differences of the quaternion
//! are `q * (0, w) / 2` with the stored rates in the body frame. So the
//! 108 deg tilts of `cpc_fig8_slanted_3.5g` (186 of its 801 nodes beyond
//! 90 deg) are what the time-optimal solution flies, not a frame or order
//! mix-up (docs/flips.md).
#![cfg(feature = "sim")]

use std::path::{Path, PathBuf};

use lolnmpc::traj::{gravity, read_trajectory, Sample};
use nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector4};

const CASES: [&str; 6] = [
    "cpc_fig8_2.5g",
    "cpc_fig8_3.5g",
    "cpc_fig8_slanted_2.5g",
    "cpc_fig8_slanted_3.5g",
    "cpc_hypotrochoid_2.5g",
    "cpc_hypotrochoid_3.5g",
];

/// The vehicle the CPC cases were solved for (`codegen/lolnmpc_codegen/cpc/cases.py`).
const MASS: f64 = 1.21;
const DRAG: [f64; 3] = [0.28, 0.35, 0.70];

/// Largest angle (deg) between the stored body z axis and the finite-difference
/// thrust, where that thrust exceeds `MIN_THRUST_N`. Central differences over
/// the 21-28 ms nodes of a trajectory rolling at up to 5 rad/s with
/// piecewise-constant rotor thrusts: measured at most 2.1 deg (median below
/// 0.1 deg); a quaternion read in another convention (conjugate, other order)
/// is off by tens of degrees.
const MAX_THRUST_ANGLE_DEG: f64 = 3.0;
const MIN_THRUST_N: f64 = 5.0;
/// Largest rms gap between the central-difference quaternion rate and
/// `q * (0, w) / 2`: measured 0.023-0.037 (the world-frame reading
/// `(0, w) * q / 2` misses by 0.54-0.72).
const MAX_RATE_RMS: f64 = 0.1;

fn path(case: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/trajectories").join(format!("{case}.csv"))
}

fn samples(case: &str) -> Vec<Sample> {
    let (trajectory, _) = read_trajectory(&path(case)).unwrap_or_else(|e| panic!("{case}: {e}"));
    trajectory.samples().to_vec()
}

fn rotation(q: &Vector4<f64>) -> nalgebra::Matrix3<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])).to_rotation_matrix().into_inner()
}

fn hamilton(a: &Vector4<f64>, b: &Vector4<f64>) -> Vector4<f64> {
    let (aw, av) = (a[0], Vector3::new(a[1], a[2], a[3]));
    let (bw, bv) = (b[0], Vector3::new(b[1], b[2], b[3]));
    let v = bv * aw + av * bw + av.cross(&bv);
    Vector4::new(aw * bw - av.dot(&bv), v.x, v.y, v.z)
}

#[test]
fn the_stored_body_z_axis_is_the_thrust_the_velocity_needs() {
    let drag = nalgebra::Matrix3::from_diagonal(&Vector3::from(DRAG));
    for case in CASES {
        let s = samples(case);
        let mut worst: f64 = 0.0;
        for k in 1..s.len() - 1 {
            let r = rotation(&s[k].q.expect("CPC samples carry their attitude"));
            let acceleration = (s[k + 1].v - s[k - 1].v) / (s[k + 1].t - s[k - 1].t);
            let thrust = (acceleration - gravity()) * MASS + r * drag * r.transpose() * s[k].v;
            if thrust.norm() > MIN_THRUST_N {
                worst = worst.max(thrust.angle(&(r * Vector3::z())).to_degrees());
            }
        }
        println!("{case}: thrust direction within {worst:.2} deg of the body z axis");
        assert!(worst < MAX_THRUST_ANGLE_DEG, "{case}: {worst:.2} deg");
    }
}

#[test]
fn the_stored_body_rates_are_the_quaternion_rate_in_the_body_frame() {
    for case in CASES {
        let s = samples(case);
        let mut sum = 0.0;
        for k in 1..s.len() - 1 {
            let (q0, q, q1) = (s[k - 1].q.unwrap(), s[k].q.unwrap(), s[k + 1].q.unwrap());
            let q1 = if q1.dot(&q0) < 0.0 { -q1 } else { q1 };
            let rate = (q1 - q0) / (s[k + 1].t - s[k - 1].t);
            let w = s[k].w.unwrap();
            let body = hamilton(&q, &Vector4::new(0.0, w.x, w.y, w.z)) * 0.5;
            sum += (rate - body).norm_squared() / 4.0;
        }
        let rms = (sum / (s.len() - 2) as f64).sqrt();
        println!("{case}: quaternion rate rms gap {rms:.4}");
        assert!(rms < MAX_RATE_RMS, "{case}: {rms}");
    }
}
