//! Closed loop with a generated model as its own plant: the plan's first
//! input is held over each 10 ms tick and the model's RK4 `step` (2 x 5 ms)
//! moves the plant.

#![allow(dead_code)]

use lolnmpc::controller::{Nmpc, NmpcSettings, TickStatus};
use lolnmpc::models::{Model, NREF};

/// The controller period (s).
pub const PERIOD: f64 = 0.01;

/// What a flight recorded.
pub struct Flight {
    /// Plant state after every tick.
    pub states: Vec<Vec<f64>>,
    /// Status of every tick.
    pub statuses: Vec<TickStatus>,
    /// Largest violation of a path-constraint bound over every planned node of every tick.
    pub worst_path_violation: f64,
    /// Largest violation of an input bound over every planned input of every tick.
    pub worst_input_violation: f64,
}

/// A flat reference: position `p`, identity attitude, zero velocity and rates,
/// hover thrust per rotor from the model's `mass` and `gravity`.
pub fn hover_reference<M: Model>(p: [f64; 3]) -> [f64; NREF] {
    let param = |name: &str| M::PARAM_DEFAULTS[M::PARAM_NAMES.iter().position(|n| *n == name).unwrap()];
    let f = param("mass") * param("gravity") / 4.0;
    let mut r = [0.0; NREF];
    r[..3].copy_from_slice(&p);
    r[3] = 1.0;
    r[13..17].fill(f);
    r
}

/// The model's hover state at `p` (its own mapping of the hover reference).
pub fn hover_state<M: Model>(p: [f64; 3]) -> Vec<f64> {
    let (mut x, mut u) = (vec![0.0; M::NX], vec![0.0; M::NU]);
    M::reference(&hover_reference::<M>(p), M::PARAM_DEFAULTS, &mut x, &mut u).unwrap();
    x
}

/// Index of the state group `name`.
pub fn group<M: Model>(name: &str) -> usize {
    M::STATE_GROUPS.iter().find(|g| g.name == name).unwrap().start
}

/// Flies `seconds` from `x0` tracking the constant reference `r`.
pub fn fly<M: Model>(settings: &NmpcSettings, x0: &[f64], r: &[f64; NREF], seconds: f64) -> Flight {
    let mut nmpc = Nmpc::<M>::new(settings).unwrap();
    let n = nmpc.config().horizon();
    let window: Vec<f64> = (0..=n).flat_map(|_| r.iter().copied()).collect();
    let p = nmpc.config().params.clone();
    let q = group::<M>("q");
    let mut x = x0.to_vec();
    let mut next = vec![0.0; M::NX];
    let mut h = vec![0.0; M::NH];
    let mut flight = Flight { states: Vec::new(), statuses: Vec::new(), worst_path_violation: 0.0, worst_input_violation: 0.0 };
    let ticks = (seconds / PERIOD).round() as usize;
    for i in 0..ticks {
        let out = nmpc.tick(&x, &window, if i == 0 { 0.0 } else { PERIOD }).unwrap();
        flight.statuses.push(out.status);
        let (xs, us) = (nmpc.planned_states(), nmpc.planned_inputs());
        for k in 0..n {
            let (xk, uk) = (&xs[k * M::NX..(k + 1) * M::NX], &us[k * M::NU..(k + 1) * M::NU]);
            M::constraints(xk, uk, &p, &mut h).unwrap();
            for (v, b) in h.iter().zip(&nmpc.config().constraint_bounds) {
                flight.worst_path_violation = flight.worst_path_violation.max(b.lower - v).max(v - b.upper);
            }
            for (v, b) in uk.iter().zip(&nmpc.config().input_bounds) {
                flight.worst_input_violation = flight.worst_input_violation.max(b.lower - v).max(v - b.upper);
            }
        }
        let u = us[..M::NU].to_vec();
        for _ in 0..2 {
            M::step(&x, &u, &p, PERIOD / 2.0, &mut next).unwrap();
            x.copy_from_slice(&next);
        }
        let norm = x[q..q + 4].iter().map(|v| v * v).sum::<f64>().sqrt();
        x[q..q + 4].iter_mut().for_each(|v| *v /= norm);
        flight.states.push(x.clone());
    }
    flight
}

/// Distance of the state's position from `p`.
pub fn position_error<M: Model>(x: &[f64], p: [f64; 3]) -> f64 {
    let s = group::<M>("p");
    (0..3).map(|i| (x[s + i] - p[i]).powi(2)).sum::<f64>().sqrt()
}

/// Tilt angle (rad) of the body z axis from the world z axis.
pub fn tilt<M: Model>(x: &[f64]) -> f64 {
    let s = group::<M>("q");
    let (_w, qx, qy) = (x[s], x[s + 1], x[s + 2]);
    // R_zz = 1 - 2 (qx^2 + qy^2) for a unit quaternion (w first).
    (1.0 - 2.0 * (qx * qx + qy * qy)).clamp(-1.0, 1.0).acos()
}
