//! The closed-loop plant an experiment drives: vehicle physics and PX4's
//! rate loop in lockstep, plus the sensors.

use std::collections::VecDeque;

use nalgebra::{Vector3, Vector4};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::config::VehicleConfig;
use super::error::SimError;
use super::faults::Faults;
use super::low_level::LowLevelController;
use super::propulsion::Propulsion;
use super::schedule::{to_ns, NS_PER_S};
use super::sensing::Sensing;
use super::state::VehicleState;
use super::vehicle::Vehicle;
use super::wind::Gusts;
use crate::models::NMEAS;

/// Plant plus low-level controller plus sensors, advanced in fixed physics steps.
///
/// Each physics step first hands PX4 the offboard commands whose
/// `px4.command_latency_s` has elapsed, then runs PX4's rate loop when it is
/// due (every `physics_rate / rate_loop` steps, starting at step 0) on the
/// current true body rate, stamped with the physics time in whole
/// microseconds, then integrates the vehicle one RK4 step with the resulting
/// rotor-speed references held, then lets the sensors sample. PX4 is armed
/// and in flight throughout. The same configuration, seed, initial state and
/// commands give the same flight, bit for bit.
#[derive(Debug, Clone)]
pub struct Simulator {
    vehicle: Vehicle,
    propulsion: Propulsion,
    low_level: LowLevelController,
    sensing: Sensing,
    gusts: Option<Gusts>,
    rng: ChaCha8Rng,
    state: VehicleState,
    throttle: f64,
    rates_flu: Vector3<f64>,
    sent: (f64, [f64; 3]),
    in_transit: VecDeque<InTransit>,
    command_latency_ns: u64,
    speed_reference: Vector4<f64>,
    steps: u64,
    steps_per_rate_loop: u64,
    physics_dt_ns: u64,
}

impl Simulator {
    /// A simulator of `config` starting at `initial`, its noise drawn from `seed`.
    ///
    /// The command starts as the vehicle's hover throttle with zero body rates.
    pub fn new(config: &VehicleConfig, seed: u64, initial: VehicleState) -> Result<Self, SimError> {
        Self::with_faults(config, &Faults::default(), seed, initial)
    }

    /// A simulator of `config` whose plant and sensors suffer `faults` (the
    /// wind gusts draw from their own stream of `seed`, so the other noise is
    /// the same as without them).
    pub fn with_faults(config: &VehicleConfig, faults: &Faults, seed: u64, initial: VehicleState) -> Result<Self, SimError> {
        config.validate()?;
        faults.validate()?;
        check_initial_state(&initial)?;
        let physics_dt_ns = to_ns(config.physics_dt());
        let steps_per_rate_loop =
            (config.simulation.physics_rate_hz / config.px4.rate_loop_hz).round() as u64;
        let mut simulator = Self {
            vehicle: Vehicle::with_faults(config, faults),
            propulsion: Propulsion::new(&config.propulsion),
            low_level: LowLevelController::new(config, initial.body_rate),
            sensing: Sensing::new(config, physics_dt_ns, faults),
            gusts: faults.gusts.map(|spec| Gusts::new(spec, seed)),
            rng: ChaCha8Rng::seed_from_u64(seed),
            state: initial,
            throttle: VehicleState::hover_throttle(config),
            rates_flu: Vector3::zeros(),
            sent: (VehicleState::hover_throttle(config), [0.0; 3]),
            in_transit: VecDeque::with_capacity(COMMANDS_IN_TRANSIT),
            command_latency_ns: to_ns(config.px4.command_latency_s),
            speed_reference: initial.rotor_speed,
            steps: 0,
            steps_per_rate_loop,
            physics_dt_ns,
        };
        simulator
            .sensing
            .record(0, &initial, initial.body_rate, Vector3::zeros(), &mut simulator.rng);
        Ok(simulator)
    }

    /// The offboard command sent to PX4: collective throttle in [0, 1] and
    /// body rates (FLU, rad/s). It takes effect at the first rate-loop
    /// iteration after `px4.command_latency_s` has passed.
    pub fn set_command(&mut self, throttle: f64, body_rates: [f64; 3]) -> Result<(), SimError> {
        if !(throttle.is_finite() && (0.0..=1.0).contains(&throttle)) {
            return Err(SimError::Throttle(throttle));
        }
        if let Some(axis) = body_rates.iter().position(|w| !w.is_finite()) {
            return Err(SimError::BodyRate(axis, body_rates[axis]));
        }
        self.sent = (throttle, body_rates);
        self.in_transit.push_back(InTransit {
            arrives_ns: self.steps * self.physics_dt_ns + self.command_latency_ns,
            throttle,
            rates_flu: Vector3::from(body_rates),
        });
        Ok(())
    }

    /// Runs physics and rate loop until the time has advanced by `dt` (s), a
    /// positive whole number of physics steps.
    pub fn advance(&mut self, dt: f64) -> Result<(), SimError> {
        let physics_dt = self.physics_dt_ns as f64 / NS_PER_S;
        let steps = dt / physics_dt;
        if !(steps.is_finite() && steps >= 0.5 && (steps - steps.round()).abs() < 1e-6) {
            return Err(SimError::TimeStep { dt, physics_dt });
        }
        for _ in 0..steps.round() as u64 {
            self.physics_step(physics_dt);
        }
        Ok(())
    }

    fn physics_step(&mut self, physics_dt: f64) {
        let now_ns = self.steps * self.physics_dt_ns;
        while let Some(command) = self.in_transit.front().filter(|c| c.arrives_ns <= now_ns) {
            self.throttle = command.throttle;
            self.rates_flu = command.rates_flu;
            self.in_transit.pop_front();
        }
        if self.steps % self.steps_per_rate_loop == 0 {
            let outputs = self.low_level.update(
                now_ns / NS_PER_US,
                self.state.body_rate,
                self.rates_flu,
                self.throttle,
            );
            self.speed_reference = if self.low_level.armed() {
                Vector4::from(outputs.map(|u| self.propulsion.speed_reference(u)))
            } else {
                Vector4::zeros()
            };
        }
        if let Some(gusts) = self.gusts.as_mut() {
            self.vehicle.set_wind(gusts.wind());
            gusts.advance(physics_dt);
        }
        self.vehicle
            .step(&mut self.state, &self.speed_reference, physics_dt);
        self.steps += 1;
        let now_ns = self.steps * self.physics_dt_ns;
        self.sensing.record(
            now_ns,
            &self.state,
            self.low_level.filtered_rate_flu(),
            self.low_level.integrator_flu(),
            &mut self.rng,
        );
    }

    /// The latest published measurement (see [`crate::models::NMEAS`]).
    pub fn measurement(&self) -> &[f64; NMEAS] {
        self.sensing.measurement()
    }

    /// The time the latest measurement shows (s): when it was sampled, before its latency.
    pub fn measurement_time(&self) -> f64 {
        self.sensing.measured_at_ns() as f64 / NS_PER_S
    }

    /// The true plant state now.
    pub fn true_state(&self) -> &VehicleState {
        &self.state
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        (self.steps * self.physics_dt_ns) as f64 / NS_PER_S
    }

    /// True normalised rotor speeds (PX4 motor order).
    pub fn rotor_speeds(&self) -> Vector4<f64> {
        self.state.rotor_speed
    }

    /// The wind now (m/s, world ENU; zero without gusts).
    pub fn wind(&self) -> Vector3<f64> {
        self.gusts.as_ref().map_or(Vector3::zeros(), Gusts::wind)
    }

    /// True rotor thrusts (N, PX4 motor order).
    pub fn rotor_thrusts(&self) -> Vector4<f64> {
        self.vehicle.rotor_thrusts(&self.state.rotor_speed)
    }

    /// The latest ESC inputs in [0, 1] (PX4 motor order): the mixer outputs
    /// after PX4's PWM stage.
    pub fn motor_outputs(&self) -> [f64; 4] {
        self.low_level.outputs()
    }

    /// PX4's rate integrator now (FLU, normalised torque).
    pub fn rate_integrator(&self) -> Vector3<f64> {
        self.low_level.integrator_flu()
    }

    /// The latest command sent: collective throttle and body rates (FLU, rad/s).
    pub fn command(&self) -> (f64, [f64; 3]) {
        self.sent
    }
}

/// Nanoseconds per microsecond: PX4 stamps its samples in whole microseconds.
const NS_PER_US: u64 = 1000;

/// Room for the commands of 0.1 s at 100 Hz before the queue grows.
const COMMANDS_IN_TRANSIT: usize = 16;

/// An offboard command on its way to PX4.
#[derive(Debug, Clone, Copy)]
struct InTransit {
    arrives_ns: u64,
    throttle: f64,
    rates_flu: Vector3<f64>,
}

/// Every component finite, rotor speeds in [0, 1].
fn check_initial_state(state: &VehicleState) -> Result<(), SimError> {
    let q = state.attitude.quaternion();
    let fields: [(&'static str, &[f64], bool); 5] = [
        ("position", state.position.as_slice(), true),
        ("attitude", q.coords.as_slice(), true),
        ("velocity", state.velocity.as_slice(), true),
        ("body_rate", state.body_rate.as_slice(), true),
        ("rotor_speed", state.rotor_speed.as_slice(), false),
    ];
    for (field, values, unbounded) in fields {
        let valid = |v: &f64| v.is_finite() && (unbounded || (0.0..=1.0).contains(v));
        if !values.iter().all(valid) {
            let found = format!("{values:?}");
            return Err(SimError::InitialState { field, found });
        }
    }
    Ok(())
}
