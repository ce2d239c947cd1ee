//! What a flight records, tick by tick, and its CSV form.

use std::fmt::Write as _;
use std::io;
use std::path::Path;

use nalgebra::{Vector3, Vector4};

use crate::controller::{TickStats, TickStatus, TickTiming};
use crate::models::{Model, NCMD, NROTORS};

use super::crash::Crash;

/// One control tick of a flight.
#[derive(Debug, Clone, PartialEq)]
pub struct TickRecord {
    /// Simulated time at the tick (s).
    pub t: f64,
    /// True position (world ENU, m).
    pub position: Vector3<f64>,
    /// True attitude quaternion (w, x, y, z).
    pub attitude: Vector4<f64>,
    /// True velocity (world, m/s).
    pub velocity: Vector3<f64>,
    /// True body rates (FLU, rad/s).
    pub body_rate: Vector3<f64>,
    /// Reference position at `t` (m).
    pub reference_position: Vector3<f64>,
    /// Reference velocity at `t` (m/s).
    pub reference_velocity: Vector3<f64>,
    /// The controller's command: collective thrust (N), body rates (rad/s).
    pub command: [f64; NCMD],
    /// The collective throttle sent to the low-level controller.
    pub throttle: f64,
    /// True rotor thrusts at `t` (N, PX4 order).
    pub rotor_thrusts: Vector4<f64>,
    /// The mixer's motor outputs in [0, 1] at `t`.
    pub motor_outputs: [f64; NROTORS],
    /// The tick's status.
    pub status: TickStatus,
    /// QP iterations.
    pub iterations: u32,
    /// Time spent in each phase of the tick.
    pub timing: TickTiming,
}

/// Everything a flight produced.
#[derive(Debug, Clone)]
pub struct FlightLog {
    /// Controller (model) name.
    pub controller: String,
    /// Case or trajectory label.
    pub trajectory: String,
    /// The seed of plant noise and initial perturbation.
    pub seed: u64,
    /// The ticks flown along the trajectory (the settle hover before it is not logged).
    pub ticks: Vec<TickRecord>,
    /// Ticks of hover flown before the trajectory started.
    pub settle_ticks: u64,
    /// Horizon node times (s from the tick), `N + 1`.
    pub node_times: Vec<f64>,
    /// Predicted rotor thrusts per tick and node: `ticks x (N + 1) x 4` (N).
    pub predicted_thrusts: Vec<f64>,
    /// Predicted body rates per tick and node: `ticks x (N + 1) x 3` (FLU, rad/s).
    pub predicted_rates: Vec<f64>,
    /// Why the flight ended early, if it did.
    pub crash: Option<Crash>,
    /// The controller's tick counters (settle ticks included, as in every
    /// count below).
    pub stats: TickStats,
    /// Ticks whose throttle fell outside [0, 1] and was clipped to it before
    /// reaching the low-level controller.
    pub throttle_clipped: u64,
    /// Ticks on which a low-level state (rotor speeds, PID integral) was
    /// estimated open loop because its telemetry was missing.
    pub open_loop_estimate_ticks: u64,
    /// Ticks whose state estimate was carried forward from its sample time
    /// to now (a latency or a dropout; [`super::Estimator::predict`]).
    pub predicted_estimate_ticks: u64,
    /// Ticks whose command broke an invariant (`experiment::invariants`).
    pub invariant_violations: u64,
    /// The first invariant violation, if any.
    pub first_violation: Option<String>,
    /// Duration of the reference trajectory (s).
    pub reference_duration: f64,
}

/// The CSV header of [`FlightLog::write_csv`].
pub const LOG_COLUMNS: &str = "t,p_x,p_y,p_z,q_w,q_x,q_y,q_z,v_x,v_y,v_z,w_x,w_y,w_z,\
ref_p_x,ref_p_y,ref_p_z,ref_v_x,ref_v_y,ref_v_z,cmd_thrust,cmd_w_x,cmd_w_y,cmd_w_z,throttle,\
f_1,f_2,f_3,f_4,f_pred1_1,f_pred1_2,f_pred1_3,f_pred1_4,motor_1,motor_2,motor_3,motor_4,\
status,qp_iterations,t_linearise_us,t_assemble_us,t_solve_us,t_total_us";

impl FlightLog {
    /// The log of a flight of `M` that has not started: `ticks` trajectory
    /// ticks after `settle_ticks` of hover, the horizon at `node_times`, room
    /// reserved for every tick's record and prediction.
    pub fn started<M: Model>(
        trajectory: &str,
        seed: u64,
        ticks: usize,
        settle_ticks: usize,
        node_times: &[f64],
        reference_duration: f64,
    ) -> Self {
        let nodes = node_times.len();
        FlightLog {
            controller: M::NAME.to_string(),
            trajectory: trajectory.to_string(),
            seed,
            ticks: Vec::with_capacity(ticks),
            settle_ticks: settle_ticks as u64,
            node_times: node_times.to_vec(),
            predicted_thrusts: Vec::with_capacity(ticks * nodes * NROTORS),
            predicted_rates: Vec::with_capacity(ticks * nodes * 3),
            crash: None,
            stats: Default::default(),
            throttle_clipped: 0,
            open_loop_estimate_ticks: 0,
            predicted_estimate_ticks: 0,
            invariant_violations: 0,
            first_violation: None,
            reference_duration,
        }
    }

    /// Predicted rotor thrusts of tick `i` at node `k`.
    pub fn prediction(&self, i: usize, k: usize) -> &[f64] {
        let start = (i * self.node_times.len() + k) * NROTORS;
        &self.predicted_thrusts[start..start + NROTORS]
    }

    /// Predicted body rates of tick `i` at node `k`.
    pub fn rate_prediction(&self, i: usize, k: usize) -> &[f64] {
        let start = (i * self.node_times.len() + k) * 3;
        &self.predicted_rates[start..start + 3]
    }

    /// The log as CSV text with the columns of [`LOG_COLUMNS`]; the predicted
    /// thrusts are those for node 1 (one grid step ahead).
    pub fn to_csv(&self) -> String {
        let mut out = String::with_capacity(self.ticks.len() * 400);
        out.push_str(LOG_COLUMNS);
        out.push('\n');
        for (i, tick) in self.ticks.iter().enumerate() {
            let node = 1.min(self.node_times.len() - 1);
            let mut values: Vec<f64> = vec![tick.t];
            values.extend(tick.position.iter());
            values.extend(tick.attitude.iter());
            values.extend(tick.velocity.iter());
            values.extend(tick.body_rate.iter());
            values.extend(tick.reference_position.iter());
            values.extend(tick.reference_velocity.iter());
            values.extend(tick.command.iter());
            values.push(tick.throttle);
            values.extend(tick.rotor_thrusts.iter());
            values.extend(self.prediction(i, node).iter());
            values.extend(tick.motor_outputs.iter());
            for v in values {
                let _ = write!(out, "{v},");
            }
            let us = |d: std::time::Duration| d.as_secs_f64() * 1e6;
            let _ = writeln!(
                out,
                "{},{},{:.3},{:.3},{:.3},{:.3}",
                status_label(tick.status),
                tick.iterations,
                us(tick.timing.linearise),
                us(tick.timing.assemble),
                us(tick.timing.solve),
                us(tick.timing.total)
            );
        }
        out
    }

    /// Writes [`FlightLog::to_csv`] to `path`.
    pub fn write_csv(&self, path: &Path) -> io::Result<()> {
        std::fs::write(path, self.to_csv())
    }
}

/// A short, comma-free label of a tick status.
pub fn status_label(status: TickStatus) -> String {
    match status {
        TickStatus::Solved => "solved".into(),
        TickStatus::AlmostSolved => "almost_solved".into(),
        TickStatus::PreviousPlan(failure) => format!("previous_plan:{failure:?}").replace([',', ' '], ""),
        TickStatus::SafeCommand(failure) => format!("safe_command:{failure:?}").replace([',', ' '], ""),
    }
}
