//! The 6-DoF rigid body with rotors, drag and first-order motors, integrated
//! with a fixed-step classical RK4 over the rigid-body and motor states.
//!
//! Forces and torques (body FLU), per rotor `i` at hub position `r_i`:
//! thrust `f_i = max_thrust w_i |w_i|` along +z, rotor drag
//! `-c_r |w_i| v_perp,i` with `v_perp,i` the hub velocity `v_B + w x r_i`
//! minus its component along the rotor axis, both applied at `r_i` (so they
//! make torques `r_i x F_i`), and the yaw reaction `km f_i` opposite to the
//! spin. The body drag `-diag(d) v_B` acts at the centre of mass; gravity
//! along world -z. Drag acts on the velocity relative to the air (the wind
//! set by [`Vehicle::set_wind`], zero by default). The quaternion is renormalised after every step; the
//! rotor-speed reference is held over the step (zero-order hold).

use nalgebra::{Quaternion, SVector, UnitQuaternion, Vector3, Vector4};

use super::config::VehicleConfig;
use super::faults::Faults;
use super::propulsion::Propulsion;
use super::state::VehicleState;

/// Length of the integrated state: p(3), q(4, w first), v(3), w(3), rotor speed(4).
const NSTATE: usize = 17;
type Flat = SVector<f64, NSTATE>;

/// The plant: parameters and the RK4 integrator.
#[derive(Debug, Clone)]
pub struct Vehicle {
    mass: f64,
    inertia: Vector3<f64>,
    body_drag: Vector3<f64>,
    gravity: f64,
    rotor_position: [Vector3<f64>; 4],
    reaction_sign: [f64; 4],
    yaw_moment_arm: f64,
    rotor_drag: f64,
    propulsion: Propulsion,
    thrust_scale: [f64; 4],
    wind_world: Vector3<f64>,
}

impl Vehicle {
    /// The plant of a validated configuration.
    pub fn new(config: &VehicleConfig) -> Self {
        Self::with_faults(config, &Faults::default())
    }

    /// The plant of a validated configuration, changed by validated `faults`
    /// (mass, per-rotor thrust, centre-of-gravity offset; the wind is set
    /// step by step with [`Vehicle::set_wind`]).
    pub fn with_faults(config: &VehicleConfig, faults: &Faults) -> Self {
        let cog = Vector3::from(faults.cog_offset_m);
        let rotor = |i: usize| Vector3::from(config.rotors[i].position_m) - cog;
        let sign = |i: usize| config.rotors[i].spin.reaction_sign();
        Self {
            mass: config.body.mass_kg * faults.mass_scale,
            inertia: Vector3::from(config.body.inertia_kg_m2),
            body_drag: Vector3::from(config.body.drag_n_s_m),
            gravity: config.simulation.gravity_m_s2,
            rotor_position: [rotor(0), rotor(1), rotor(2), rotor(3)],
            reaction_sign: [sign(0), sign(1), sign(2), sign(3)],
            yaw_moment_arm: config.propulsion.yaw_moment_arm_m,
            rotor_drag: config.propulsion.rotor_drag_n_s_m,
            propulsion: Propulsion::new(&config.propulsion),
            thrust_scale: faults.motor_thrust_scale,
            wind_world: Vector3::zeros(),
        }
    }

    /// Sets the wind (m/s, world ENU) the drag sees from now on.
    pub fn set_wind(&mut self, wind_world: Vector3<f64>) {
        self.wind_world = wind_world;
    }

    /// Thrust of rotor `i` at speed `w` (N), its fault scale included.
    fn rotor_thrust(&self, i: usize, w: f64) -> f64 {
        self.thrust_scale[i] * self.propulsion.thrust(w)
    }

    /// Thrusts of the four rotors at speeds `w` (N).
    pub fn rotor_thrusts(&self, w: &Vector4<f64>) -> Vector4<f64> {
        Vector4::from_fn(|i, _| self.rotor_thrust(i, w[i]))
    }

    /// Total force and torque on the body (FLU, N and N m) at a state.
    pub fn wrench(&self, state: &VehicleState) -> (Vector3<f64>, Vector3<f64>) {
        let v_body = state.attitude.inverse_transform_vector(&(state.velocity - self.wind_world));
        let mut force = -self.body_drag.component_mul(&v_body);
        let mut torque = Vector3::zeros();
        for i in 0..4 {
            let w = state.rotor_speed[i];
            let thrust = self.rotor_thrust(i, w);
            let r = &self.rotor_position[i];
            let mut hub_velocity = v_body + state.body_rate.cross(r);
            hub_velocity.z = 0.0;
            let rotor_force =
                Vector3::new(0.0, 0.0, thrust) - self.rotor_drag * w.abs() * hub_velocity;
            force += rotor_force;
            torque += r.cross(&rotor_force);
            torque.z += self.reaction_sign[i] * self.yaw_moment_arm * thrust;
        }
        (force, torque)
    }

    /// Time derivative of the flat state under the rotor-speed reference `w_ref`.
    fn derivative(&self, x: &Flat, w_ref: &Vector4<f64>) -> Flat {
        let state = unflatten(x);
        let (force, torque) = self.wrench(&state);
        let q = state.attitude.quaternion();
        let omega = state.body_rate;
        let q_dot = q * Quaternion::from_parts(0.0, omega) * 0.5;
        let acceleration =
            state.attitude * force / self.mass - Vector3::new(0.0, 0.0, self.gravity);
        let momentum = self.inertia.component_mul(&omega);
        let omega_dot = (torque - omega.cross(&momentum)).component_div(&self.inertia);
        let mut dx = Flat::zeros();
        dx.fixed_rows_mut::<3>(0).copy_from(&state.velocity);
        dx[3] = q_dot.w;
        dx[4] = q_dot.i;
        dx[5] = q_dot.j;
        dx[6] = q_dot.k;
        dx.fixed_rows_mut::<3>(7).copy_from(&acceleration);
        dx.fixed_rows_mut::<3>(10).copy_from(&omega_dot);
        for i in 0..4 {
            dx[13 + i] = self.propulsion.speed_rate(state.rotor_speed[i], w_ref[i]);
        }
        dx
    }

    /// Advances `state` by one RK4 step of `dt` seconds with the rotor-speed
    /// reference `w_ref` (normalised, in [0, 1]) held over the step.
    pub fn step(&self, state: &mut VehicleState, w_ref: &Vector4<f64>, dt: f64) {
        let x = flatten(state);
        let k1 = self.derivative(&x, w_ref);
        let k2 = self.derivative(&(x + k1 * (0.5 * dt)), w_ref);
        let k3 = self.derivative(&(x + k2 * (0.5 * dt)), w_ref);
        let k4 = self.derivative(&(x + k3 * dt), w_ref);
        *state = unflatten(&(x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0)));
    }
}

fn flatten(state: &VehicleState) -> Flat {
    let q = state.attitude.quaternion();
    let mut x = Flat::zeros();
    x.fixed_rows_mut::<3>(0).copy_from(&state.position);
    x[3] = q.w;
    x[4] = q.i;
    x[5] = q.j;
    x[6] = q.k;
    x.fixed_rows_mut::<3>(7).copy_from(&state.velocity);
    x.fixed_rows_mut::<3>(10).copy_from(&state.body_rate);
    x.fixed_rows_mut::<4>(13).copy_from(&state.rotor_speed);
    x
}

/// The state of a flat vector; the quaternion is normalised here.
fn unflatten(x: &Flat) -> VehicleState {
    VehicleState {
        position: x.fixed_rows::<3>(0).into_owned(),
        attitude: UnitQuaternion::from_quaternion(Quaternion::new(x[3], x[4], x[5], x[6])),
        velocity: x.fixed_rows::<3>(7).into_owned(),
        body_rate: x.fixed_rows::<3>(10).into_owned(),
        rotor_speed: x.fixed_rows::<4>(13).into_owned(),
    }
}
