//! The reference window a flight hands the controller each tick: the flat
//! full state of the trajectory at every horizon node, governed to stay
//! feasible where the trajectory asks for a thrust no upright quadrotor gives.
//!
//! Why: an NMPC sees the whole window. Projecting only the attitude and
//! thrust reference onto the tilt cone leaves positions and velocities that
//! demand the impossible deceleration, and the controller plans a flip to
//! deliver it; shifting each window from the trajectory's current state hands
//! it the accumulated lag as a sudden error, with the same result. The window
//! must itself be a path the vehicle can fly, continuous from tick to tick
//! (docs/infeasible-references.md).
//!
//! What: a reference governor, run once along the trajectory. The governed
//! reference is the trajectory plus an offset `e(t)` (zero from the start)
//! whose acceleration is the correction `-K_P e - K_D de/dt` (critically
//! damped at [`RETURN_RATE`]) plus whatever the vehicle cannot give of the
//! trajectory's and the correction's demand: at each trajectory sample the
//! governed sample's thrust vector is projected onto the tilt cone
//! (`traj::flat_state`), and the acceleration it loses
//! (`FullState::infeasible_acceleration`) is added to `e`'s. So the governed
//! reference only asks for thrusts the vehicle can give, lags an infeasible
//! stretch and returns to the trajectory after it as a damped second-order
//! response, itself kept within the cone. Where the trajectory is feasible
//! everywhere `e` stays zero and every window is the flat reference itself,
//! bit for bit. The score is still taken against the trajectory's own
//! positions, so the lag counts. Each node's attitude, body rates and thrust
//! are the flat state of its governed sample (the trajectory's jerk is kept).

use nalgebra::Vector3;

use crate::models::NREF;
use crate::traj::{flat_state, FlatnessParams, Trajectory};

/// How fast (rad/s) the governed reference returns to the trajectory after an
/// infeasible stretch: the natural frequency of the critically damped offset,
/// settled (2 %) about 2 s after the stretch. Fast enough that the governed
/// reference rejoins the trajectory before the next stretch of the paper's
/// PMM slanted figure-8 (1.65 s later), slow enough that the return itself
/// needs little thrust.
pub const RETURN_RATE: f64 = 3.0;

/// A trajectory's reference windows, governed to stay feasible under a tilt limit.
#[derive(Debug, Clone)]
pub struct FeasibleReference<'a> {
    trajectory: &'a Trajectory,
    flatness: FlatnessParams,
    /// Sample times, and the offset, its rate and its (held) acceleration there.
    times: Vec<f64>,
    offset: Vec<Vector3<f64>>,
    rate: Vec<Vector3<f64>>,
    acceleration: Vec<Vector3<f64>>,
}

impl<'a> FeasibleReference<'a> {
    /// The windows of `trajectory` under `flatness` (whose tilt limit, if any,
    /// decides what is feasible).
    pub fn new(trajectory: &'a Trajectory, flatness: FlatnessParams) -> Self {
        let samples = trajectory.samples();
        let n = samples.len();
        let times: Vec<f64> = samples.iter().map(|s| s.t).collect();
        let (mut offset, mut rate, mut acceleration) = (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
        let (mut e, mut de) = (Vector3::zeros(), Vector3::zeros());
        for (i, sample) in samples.iter().enumerate() {
            let correction = correction(&e, &de);
            let dde = match flatness.max_tilt {
                Some(_) => {
                    let mut governed = sample.clone();
                    governed.p += e;
                    governed.v += de;
                    governed.a += correction;
                    correction + flat_state(&governed, &flatness).infeasible_acceleration
                }
                None => Vector3::zeros(),
            };
            offset.push(e);
            rate.push(de);
            acceleration.push(dde);
            if i + 1 < n {
                let h = times[i + 1] - times[i];
                e += de * h + dde * (0.5 * h * h);
                de += dde * h;
            }
        }
        FeasibleReference { trajectory, flatness, times, offset, rate, acceleration }
    }

    /// Whether the governed reference departs from the trajectory anywhere.
    pub fn has_infeasible_stretch(&self) -> bool {
        self.acceleration.iter().any(|a| *a != Vector3::zeros())
    }

    /// The offset and its rate at `t`: exact for the held acceleration, zero
    /// before the first sample, held after the last.
    fn offset_at(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        let i = self.times.partition_point(|&ti| ti <= t);
        if i == 0 {
            return (Vector3::zeros(), Vector3::zeros());
        }
        let i = i - 1;
        let (e, de, dde) = (self.offset[i], self.rate[i], self.acceleration[i]);
        let s = if i + 1 < self.times.len() { t - self.times[i] } else { 0.0 };
        (e + de * s + dde * (0.5 * s * s), de + dde * s)
    }

    /// Writes the reference of the tick at trajectory time `t` for nodes at
    /// `t + node_times[k]` into `out` (`node_times.len() * NREF` values).
    pub fn window(&self, t: f64, node_times: &[f64], out: &mut [f64]) {
        for (k, &tk) in node_times.iter().enumerate() {
            let tau = t + tk;
            let mut sample = self.trajectory.sample(tau);
            let (e, de) = self.offset_at(tau);
            sample.p += e;
            sample.v += de;
            sample.a += correction(&e, &de);
            out[k * NREF..(k + 1) * NREF].copy_from_slice(&flat_state(&sample, &self.flatness).to_reference());
        }
    }
}

/// The offset's correcting acceleration, critically damped at [`RETURN_RATE`].
fn correction(e: &Vector3<f64>, de: &Vector3<f64>) -> Vector3<f64> {
    -(e * (RETURN_RATE * RETURN_RATE) + de * (2.0 * RETURN_RATE))
}
