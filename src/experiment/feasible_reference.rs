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
//!
//! Anticipation ([`FeasibleReference::anticipating`]): the governor above is
//! causal, so the whole lag of a stretch comes after it. The trajectory is
//! known in advance, so half of each stretch's deficit (the acceleration the
//! cone takes from the ungoverned trajectory) is instead absorbed ahead of it:
//! a second offset `a(t)` is the same critically damped system driven by
//! [`ANTICIPATED_SHARE`] of that deficit run backward in time, so it starts
//! braking about 2 s before the stretch and is zero after it. The causal
//! governor then runs on
//! the trajectory plus `a` and takes up whatever is still infeasible. In the
//! linear regime a lag split evenly before and after a stretch carries half
//! the squared position error of one taken wholly after it.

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

/// The share of the ungoverned trajectory's deficit the anticipating governor
/// absorbs ahead of a stretch (the rest, and whatever the anticipation leaves
/// infeasible, after it): an even split, the smallest squared lag for a
/// deficit short against `1 / RETURN_RATE`.
pub const ANTICIPATED_SHARE: f64 = 0.5;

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
    /// The anticipating offset at the sample times, its rate and (held)
    /// acceleration; empty for the causal governor alone.
    ahead: Vec<[Vector3<f64>; 3]>,
}

impl<'a> FeasibleReference<'a> {
    /// The windows of `trajectory` under `flatness` (whose tilt limit, if any,
    /// decides what is feasible).
    pub fn new(trajectory: &'a Trajectory, flatness: FlatnessParams) -> Self {
        Self::governed(trajectory, flatness, Vec::new())
    }

    /// As [`FeasibleReference::new`], with [`ANTICIPATED_SHARE`] of every
    /// infeasible stretch's deficit absorbed ahead of it (module
    /// documentation). Where the trajectory is feasible everywhere, the
    /// windows are the flat references exactly, as with `new`.
    pub fn anticipating(trajectory: &'a Trajectory, flatness: FlatnessParams) -> Self {
        let samples = trajectory.samples();
        let deficit: Vec<Vector3<f64>> = match flatness.max_tilt {
            Some(_) => samples.iter().map(|s| flat_state(s, &flatness).infeasible_acceleration).collect(),
            None => Vec::new(),
        };
        if deficit.iter().all(|d| *d == Vector3::zeros()) {
            return Self::new(trajectory, flatness);
        }
        // Backward in time s = -t: f'' = correction(f, f') + share * deficit,
        // integrated exactly for the held acceleration, as the causal pass.
        let n = samples.len();
        let mut ahead = vec![[Vector3::zeros(); 3]; n];
        let (mut f, mut df) = (Vector3::zeros(), Vector3::zeros());
        for i in (0..n).rev() {
            let ddf = correction(&f, &df) + deficit[i] * ANTICIPATED_SHARE;
            ahead[i] = [f, -df, ddf];
            if i > 0 {
                let h = samples[i].t - samples[i - 1].t;
                f += df * h + ddf * (0.5 * h * h);
                df += ddf * h;
            }
        }
        Self::governed(trajectory, flatness, ahead)
    }

    /// The causal governor on the trajectory plus the anticipating offset `ahead`.
    fn governed(trajectory: &'a Trajectory, flatness: FlatnessParams, ahead: Vec<[Vector3<f64>; 3]>) -> Self {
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
                    if let Some([a, da, dda]) = ahead.get(i) {
                        governed.p += a;
                        governed.v += da;
                        governed.a += dda;
                    }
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
        FeasibleReference { trajectory, flatness, times, offset, rate, acceleration, ahead }
    }

    /// Whether the governed reference departs from the trajectory anywhere.
    pub fn has_infeasible_stretch(&self) -> bool {
        !self.ahead.is_empty() || self.acceleration.iter().any(|a| *a != Vector3::zeros())
    }

    /// The anticipating offset and its rate and acceleration at `t`: exact
    /// for the held acceleration between samples (the acceleration of the
    /// sample after `t`: the offset was integrated backward), zero outside the
    /// samples and for the causal governor alone.
    fn ahead_at(&self, t: f64) -> [Vector3<f64>; 3] {
        let i = self.times.partition_point(|&ti| ti < t);
        let zero = [Vector3::zeros(); 3];
        if self.ahead.is_empty() || i >= self.times.len() || (i == 0 && t < self.times[0]) {
            return zero;
        }
        let [a, da, dda] = self.ahead[i];
        let s = t - self.times[i];
        [a + da * s + dda * (0.5 * s * s), da + dda * s, dda]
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
            if !self.ahead.is_empty() {
                let [a, da, dda] = self.ahead_at(tau);
                sample.p += a;
                sample.v += da;
                sample.a += dda;
            }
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
