//! The tilt look-ahead's calibration (`lolnmpc tune-lookahead`, the last step
//! of `lolnmpc tune`; docs/tuning.md): the same procedure for every
//! controller. The tilt residual (docs/flips.md) extrapolates a roll toward
//! more tilt by `tilt_lookahead` seconds; a controller whose model lags the
//! way the vehicle does needs less of it than one whose model rolls at once,
//! and every tenth of a second of it costs accuracy on fast rolls that no
//! overshoot threatens. So each controller gets the smallest value on a fixed
//! grid that, on every safety reference ([`super::safety_references`]: none
//! an evaluation case, a paper file or a training trajectory), keeps the
//! vehicle within the reference's tilt bound and brings it back on track.

use nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector4};
use rayon::prelude::*;

use crate::sim::{Faults, VehicleConfig};

use super::crash::CrashLimits;
use super::flight::{FlightProtocol, FlightSpec, Perturbation};
use super::log::FlightLog;
use super::run::fly_model;
use super::safety_references::{safety_references, SafetyReference, TiltBound};
use super::tuning::Tuning;

/// The candidate look-aheads (s), tried smallest first.
pub const LOOKAHEAD_GRID_S: [f64; 9] = [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5];
/// Position error (m) the vehicle must be back under ...
pub const RECOVERED_ERROR_M: f64 = 0.5;
/// ... from this long (s) after the stretch ...
pub const RECOVERY_S: f64 = 1.5;
/// ... for this long (s).
pub const HOLD_S: f64 = 1.0;

/// One flight of the calibration: a candidate on one safety reference.
#[derive(Debug, Clone)]
pub struct LookaheadFlight {
    /// The safety reference's name.
    pub reference: String,
    /// The candidate look-ahead (s).
    pub lookahead_s: f64,
    /// Largest tilt of the flight (deg); NaN when the flight could not be set up.
    pub peak_tilt_deg: f64,
    /// Largest tilt beyond the reference's bound (deg; negative within it).
    pub excess_deg: f64,
    /// Largest position error over the recovery window (m).
    pub recovered_error_m: f64,
    /// Why the flight fails the criteria, or `None` when it passes.
    pub failure: Option<String>,
}

/// The calibration's outcome.
#[derive(Debug, Clone)]
pub struct LookaheadCalibration {
    /// The chosen look-ahead (s): the first candidate every flight of which
    /// passes; `None` when none does.
    pub chosen_s: Option<f64>,
    /// Every flight flown, candidate by candidate (the search stops at the
    /// chosen one).
    pub flights: Vec<LookaheadFlight>,
}

/// Calibrates `tuning`'s look-ahead on the nominal `vehicle` under `protocol`
/// with flight seed `seed`; `progress` is called after each candidate.
pub fn calibrate_tilt_lookahead(
    tuning: &Tuning,
    vehicle: &VehicleConfig,
    protocol: FlightProtocol,
    seed: u64,
    progress: &dyn Fn(f64, &[LookaheadFlight]),
) -> Result<LookaheadCalibration, String> {
    let references = safety_references(vehicle)?;
    let faults = Faults::default();
    let mut flights = Vec::new();
    for lookahead in LOOKAHEAD_GRID_S {
        let candidate = tuning.clone().with_overrides(&[format!("p.tilt_lookahead={lookahead}")])?;
        let settings = candidate.settings()?;
        let results: Vec<LookaheadFlight> = references
            .par_iter()
            .map(|r| {
                let spec = FlightSpec {
                    vehicle,
                    faults: &faults,
                    trajectory: &r.trajectory,
                    label: r.name.clone(),
                    seed,
                    perturbation: Perturbation::default(),
                    protocol,
                    crash: CrashLimits::default(),
                };
                judge(r, lookahead, fly_model(&tuning.model, &spec, &settings))
            })
            .collect();
        progress(lookahead, &results);
        let passes = results.iter().all(|f| f.failure.is_none());
        flights.extend(results);
        if passes {
            return Ok(LookaheadCalibration { chosen_s: Some(lookahead), flights });
        }
    }
    Ok(LookaheadCalibration { chosen_s: None, flights })
}

/// The criteria on one flight.
fn judge(r: &SafetyReference, lookahead_s: f64, log: Result<FlightLog, String>) -> LookaheadFlight {
    let reference = r.name.clone();
    let log = match log {
        Ok(log) => log,
        Err(e) => {
            return LookaheadFlight {
                reference,
                lookahead_s,
                peak_tilt_deg: f64::NAN,
                excess_deg: f64::NAN,
                recovered_error_m: f64::NAN,
                failure: Some(format!("not flown: {e}")),
            }
        }
    };
    let peak_tilt_deg = log.ticks.iter().map(|t| tilt_deg(&t.attitude)).fold(0.0, f64::max);
    let excess_deg = log
        .ticks
        .iter()
        .map(|t| {
            let tilt = tilt_deg(&t.attitude);
            match r.bound {
                TiltBound::BelowDeg(bound) => tilt - bound,
                TiltBound::BeyondReference { floor_deg, beyond_deg } => {
                    let own = r.trajectory.sample(t.t).q.map_or(0.0, |q| tilt_deg(&q));
                    tilt - floor_deg.max(own) - beyond_deg
                }
            }
        })
        .fold(f64::NEG_INFINITY, f64::max);
    let window = r.stretch_s.1 + RECOVERY_S..=r.stretch_s.1 + RECOVERY_S + HOLD_S;
    let recovered_error_m = log
        .ticks
        .iter()
        .filter(|t| window.contains(&t.t))
        .map(|t| (t.position - t.reference_position).norm())
        .fold(0.0, f64::max);
    let end = log.ticks.last().map_or(f64::NEG_INFINITY, |t| t.t);
    let failure = if let Some(crash) = &log.crash {
        Some(format!("crashed: {crash}"))
    } else if end < r.trajectory.duration() - 0.1 {
        Some(format!("ended at t = {end:.2} s"))
    } else if !(excess_deg < 0.0) {
        Some(match r.bound {
            TiltBound::BelowDeg(bound) => format!("peak tilt {peak_tilt_deg:.1} deg, below {bound} deg needed"),
            TiltBound::BeyondReference { floor_deg, beyond_deg } => format!(
                "{:.1} deg beyond the larger of {floor_deg} deg and the reference's tilt, below {beyond_deg} deg needed",
                excess_deg + beyond_deg
            ),
        })
    } else if !recovered_error_m.is_finite() || recovered_error_m >= RECOVERED_ERROR_M {
        Some(format!("error {recovered_error_m:.3} m after the stretch, below {RECOVERED_ERROR_M} m needed"))
    } else {
        None
    };
    LookaheadFlight { reference, lookahead_s, peak_tilt_deg, excess_deg, recovered_error_m, failure }
}

/// Angle (deg) between the body z axis of the attitude `q` (w, x, y, z) and world up.
fn tilt_deg(q: &Vector4<f64>) -> f64 {
    let body_z = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])).transform_vector(&Vector3::z());
    body_z.z.clamp(-1.0, 1.0).acos().to_degrees()
}
