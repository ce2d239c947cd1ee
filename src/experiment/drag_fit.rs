//! The models' linear drag identified from logged flights, the same way for
//! every controller (`lolnmpc identify-drag`, docs/tuning.md).
//!
//! The models predict `m a = R (T e3 - D v_B) + m g` with one diagonal `D`
//! (N s/m, body FLU). The plant's force is the body drag plus each rotor's
//! drag `-k |w_i| v_perp`, which grows with rotor speed and has no body-z
//! component; no constant `D` equals it. The least-squares `D` over flights
//! of the training set is the constant drag closest to the plant's force
//! where the vehicle flies: per body axis, the residual force
//! `F_B = R^T (m a - m g) - T e3` (true attitude, velocity and rotor thrusts
//! of the log, the acceleration by central differences of the velocity) is
//! regressed on `-v_B` without intercept.

use nalgebra::{UnitQuaternion, Vector3, Quaternion};

use super::log::FlightLog;

/// One instant of a flight, what the force balance needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragSample {
    /// Body-to-world attitude.
    pub attitude: UnitQuaternion<f64>,
    /// Velocity (world ENU, m/s).
    pub velocity: Vector3<f64>,
    /// Acceleration (world ENU, m/s^2).
    pub acceleration: Vector3<f64>,
    /// Sum of the rotor thrusts, along body +z (N).
    pub thrust_n: f64,
}

/// The fitted drag and how well a constant drag explains the force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragFit {
    /// The least-squares diagonal `D` (N s/m, body FLU).
    pub drag: Vector3<f64>,
    /// RMS of the residual force the fitted drag leaves, per body axis (N).
    pub residual_rms_n: Vector3<f64>,
    /// RMS of the force the drag explains, `D v_B`, per body axis (N).
    pub explained_rms_n: Vector3<f64>,
    /// Samples fitted.
    pub samples: usize,
}

/// The samples of `log`: every tick with both neighbours one control step
/// away (central difference of the velocity for the acceleration).
pub fn drag_samples(log: &FlightLog) -> Vec<DragSample> {
    log.ticks
        .windows(3)
        .filter_map(|w| {
            let (before, at, after) = (&w[0], &w[1], &w[2]);
            let (h1, h2) = (at.t - before.t, after.t - at.t);
            if !(h1 > 0.0 && (h1 - h2).abs() <= 1e-9 * h1) {
                return None;
            }
            let q = at.attitude;
            Some(DragSample {
                attitude: UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])),
                velocity: at.velocity,
                acceleration: (after.velocity - before.velocity) / (h1 + h2),
                thrust_n: at.rotor_thrusts.sum(),
            })
        })
        .collect()
}

/// The least-squares linear drag of `samples` for a vehicle of `mass_kg`
/// under gravity `gravity_m_s2` (along world -z). `Err` when the samples
/// carry no body velocity on an axis or a value is not finite.
pub fn fit_linear_drag(samples: &[DragSample], mass_kg: f64, gravity_m_s2: f64) -> Result<DragFit, String> {
    if !(mass_kg.is_finite() && mass_kg > 0.0 && gravity_m_s2.is_finite()) {
        return Err(format!("drag fit: mass {mass_kg} kg, gravity {gravity_m_s2} m/s^2: expected finite, mass > 0"));
    }
    let g = Vector3::new(0.0, 0.0, -gravity_m_s2);
    let pairs: Vec<(Vector3<f64>, Vector3<f64>)> = samples
        .iter()
        .map(|s| {
            let v_body = s.attitude.inverse_transform_vector(&s.velocity);
            let force = s.attitude.inverse_transform_vector(&(mass_kg * (s.acceleration - g))) - Vector3::new(0.0, 0.0, s.thrust_n);
            (v_body, force)
        })
        .collect();
    if let Some(i) = pairs.iter().position(|(v, f)| !(v.iter().chain(f.iter()).all(|x| x.is_finite()))) {
        return Err(format!("drag fit: sample {i} is not finite"));
    }
    let mut drag = Vector3::zeros();
    let mut residual = Vector3::zeros();
    let mut explained = Vector3::zeros();
    for axis in 0..3 {
        let vv: f64 = pairs.iter().map(|(v, _)| v[axis] * v[axis]).sum();
        if !(vv > 0.0) {
            return Err(format!("drag fit: no body velocity along axis {axis} in {} samples", pairs.len()));
        }
        let vf: f64 = pairs.iter().map(|(v, f)| v[axis] * f[axis]).sum();
        drag[axis] = -vf / vv;
        let n = pairs.len() as f64;
        residual[axis] = (pairs.iter().map(|(v, f)| (f[axis] + drag[axis] * v[axis]).powi(2)).sum::<f64>() / n).sqrt();
        explained[axis] = (drag[axis] * drag[axis] * vv / n).sqrt();
    }
    Ok(DragFit { drag, residual_rms_n: residual, explained_rms_n: explained, samples: pairs.len() })
}
