//! Excitation of the plant from hover: body-rate steps and doublets on each
//! axis at several magnitudes and collective thrusts, recorded over one
//! prediction window.

use crate::models::NMEAS;
use crate::sim::{SimError, Simulator, ThrottleModel, VehicleConfig, VehicleState};

/// Sample interval of the recordings and of the model integration (s).
pub const SAMPLE_DT: f64 = 0.01;
/// Prediction window: the NMPC horizon (10 x 0.02 + 5 x 0.04 + 5 x 0.08 s).
pub const WINDOW_S: f64 = 0.8;
/// Time the plant settles at the experiment's collective thrust before the window (s).
pub const SETTLE_S: f64 = 0.2;

/// The shape of a rate command over the window.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// `magnitude` held over the whole window.
    Step,
    /// `+magnitude` for 0.15 s, `-magnitude` for 0.15 s, then zero.
    Doublet,
}

/// One experiment: a command shape on one body axis at one collective thrust.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Excitation {
    /// Body axis (0 roll, 1 pitch, 2 yaw; FLU).
    pub axis: usize,
    /// Command size (rad/s, FLU sign).
    pub magnitude: f64,
    /// Collective thrust held by the throttle command (N).
    pub thrust_n: f64,
    /// Command shape.
    pub shape: Shape,
}

impl Excitation {
    /// The rate command at time `t` into the window.
    pub fn command(&self, t: f64) -> [f64; 3] {
        let value = match self.shape {
            Shape::Step => self.magnitude,
            Shape::Doublet if t < 0.15 - 1e-9 => self.magnitude,
            Shape::Doublet if t < 0.30 - 1e-9 => -self.magnitude,
            Shape::Doublet => 0.0,
        };
        let mut w = [0.0; 3];
        w[self.axis] = value;
        w
    }

    /// The default experiment set: steps and doublets on every axis at three
    /// magnitudes (roll/pitch 1, 3, 6 rad/s; yaw 0.5, 1.5, 3 rad/s) and
    /// collective thrusts 10, 20, 30, 40 N.
    pub fn default_set() -> Vec<Self> {
        let mut set = Vec::new();
        for thrust_n in [10.0, 20.0, 30.0, 40.0] {
            for axis in 0..3 {
                let magnitudes = if axis == 2 {
                    [0.5, 1.5, 3.0]
                } else {
                    [1.0, 3.0, 6.0]
                };
                for magnitude in magnitudes {
                    for shape in [Shape::Step, Shape::Doublet] {
                        set.push(Self {
                            axis,
                            magnitude,
                            thrust_n,
                            shape,
                        });
                    }
                }
            }
        }
        set
    }
}

/// What the plant did over one window.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// The experiment.
    pub excitation: Excitation,
    /// The measurement at the start of the window (see `models::NMEAS`).
    pub measurement: [f64; NMEAS],
    /// Commands in force over each interval `k` (FLU, rad/s).
    pub commands: Vec<[f64; 3]>,
    /// True body rates at the end of interval `k` (FLU, rad/s).
    pub rates: Vec<[f64; 3]>,
    /// True rotor thrusts at the end of interval `k` (N, PX4 motor order).
    pub thrusts: Vec<[f64; 4]>,
}

/// Flies `excitation` on the plant (`seed` for its sensing noise) and records it.
pub fn record(
    config: &VehicleConfig,
    seed: u64,
    excitation: Excitation,
) -> Result<Recording, SimError> {
    let throttle = ThrottleModel::new(config).throttle(excitation.thrust_n);
    let initial = VehicleState::hover(config, [0.0, 0.0, 50.0].into(), 0.0);
    let mut sim = Simulator::new(config, seed, initial)?;
    let steps = |s: f64| (s / SAMPLE_DT).round() as usize;
    for _ in 0..steps(SETTLE_S) {
        sim.set_command(throttle, [0.0; 3])?;
        sim.advance(SAMPLE_DT)?;
    }
    let measurement = *sim.measurement();
    let n = steps(WINDOW_S);
    let (mut commands, mut rates, mut thrusts) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for k in 0..n {
        let command = excitation.command(k as f64 * SAMPLE_DT);
        sim.set_command(throttle, command)?;
        sim.advance(SAMPLE_DT)?;
        commands.push(command);
        rates.push(sim.true_state().body_rate.into());
        thrusts.push(sim.rotor_thrusts().into());
    }
    Ok(Recording {
        excitation,
        measurement,
        commands,
        rates,
        thrusts,
    })
}
