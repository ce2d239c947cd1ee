//! The flight-protocol flags `fly`, `paper` and `robustness` share.

use super::ranges::TORQUE_OBSERVER_S;
use super::CliError;
use crate::experiment::{FlightProtocol, ReferenceDrag, DEFAULT_REFERENCE_MAX_TILT_DEG, DEFAULT_SETTLE_S};

/// How every flight is flown, the same for every controller.
#[derive(clap::Args, Debug, Clone)]
pub struct ProtocolArgs {
    /// Seconds of closed-loop hover at the start point before the trajectory (0 to 60).
    #[arg(long, default_value_t = DEFAULT_SETTLE_S)]
    pub settle: f64,
    /// Time constant (s, in [0.001, 10]) of the external-torque observer that
    /// feeds every controller's `dist_torque_*` parameters, or `off`.
    #[arg(long, default_value = "0.1")]
    pub torque_observer: String,
    /// Carry each state sample from its sample time to now through the
    /// controller's model (latency and dropout compensation): `on` or `off`.
    #[arg(long, default_value = "on")]
    pub state_prediction: String,
    /// Largest tilt (deg, in (0, 90]) of the reference's thrust vector: a
    /// reference asking for more (a downward acceleration beyond gravity) is
    /// projected onto it; `off` leaves it free.
    #[arg(long, default_value_t = DEFAULT_REFERENCE_MAX_TILT_DEG.to_string())]
    pub reference_max_tilt: String,
    /// The drag the reference's attitude and thrust are computed with: `model`
    /// (the controller's model drag) or `vehicle` (the vehicle file's body drag).
    #[arg(long, default_value = "vehicle")]
    pub reference_drag: String,
    /// Whether the reference governor takes half of each infeasible stretch's
    /// lag ahead of it (`on`) or all of it after (`off`).
    #[arg(long, default_value = "on")]
    pub reference_anticipation: String,
}

impl ProtocolArgs {
    /// The protocol these flags describe, or an error naming the flag.
    pub fn protocol(&self) -> Result<FlightProtocol, CliError> {
        if !(self.settle.is_finite() && (0.0..=60.0).contains(&self.settle)) {
            return Err(format!("--settle: found {}, expected seconds in [0, 60]", self.settle).into());
        }
        let torque_observer_s = match self.torque_observer.as_str() {
            "off" => None,
            text => match text.parse::<f64>() {
                Ok(tc) if TORQUE_OBSERVER_S.contains(&tc) => Some(tc),
                _ => {
                    let (lo, hi) = (TORQUE_OBSERVER_S.start(), TORQUE_OBSERVER_S.end());
                    return Err(format!("--torque-observer: found `{text}`, expected a time constant in [{lo}, {hi}] s or `off`").into());
                }
            },
        };
        let state_prediction = match self.state_prediction.as_str() {
            "on" => true,
            "off" => false,
            other => return Err(format!("--state-prediction: found `{other}`, expected `on` or `off`").into()),
        };
        let reference_max_tilt_rad = match self.reference_max_tilt.as_str() {
            "off" => None,
            text => match text.parse::<f64>() {
                Ok(deg) if deg > 0.0 && deg <= 90.0 => Some(deg.to_radians()),
                _ => return Err(format!("--reference-max-tilt: found `{text}`, expected degrees in (0, 90] or `off`").into()),
            },
        };
        let reference_drag = match self.reference_drag.as_str() {
            "model" => ReferenceDrag::Model,
            "vehicle" => ReferenceDrag::VehicleBody,
            other => return Err(format!("--reference-drag: found `{other}`, expected `model` or `vehicle`").into()),
        };
        let reference_anticipation = match self.reference_anticipation.as_str() {
            "on" => true,
            "off" => false,
            other => return Err(format!("--reference-anticipation: found `{other}`, expected `on` or `off`").into()),
        };
        Ok(FlightProtocol {
            settle_s: self.settle,
            torque_observer_s,
            state_prediction,
            reference_max_tilt_rad,
            reference_drag,
            reference_anticipation,
        })
    }
}
