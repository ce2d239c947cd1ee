//! The common time-sampled reference trajectory: validation, sampling at any
//! time, resampling to a grid and windows for the NMPC horizon.

use super::csv_fields::QUATERNION_NORM_TOLERANCE;
use super::sample::{interpolate, Sample};
use super::TrajError;

/// The longest trajectory (s): an hour, far beyond a battery's flight time;
/// it bounds what resampling and a flight log allocate.
pub const MAX_DURATION_S: f64 = 3600.0;

/// The most grid steps [`Trajectory::resample`] takes (an hour at 1 ms).
pub const MAX_RESAMPLE_STEPS: usize = 3_600_000;

/// Which optional fields every sample of a trajectory carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Fields {
    /// Jerk.
    pub jerk: bool,
    /// Snap.
    pub snap: bool,
    /// Heading and heading rate (otherwise both are 0).
    pub heading: bool,
    /// Attitude quaternion.
    pub q: bool,
    /// Body rates.
    pub w: bool,
    /// Rotor thrusts.
    pub f: bool,
}

impl Fields {
    /// The optional fields present in `s`.
    pub fn of(s: &Sample) -> Self {
        Fields {
            jerk: s.jerk.is_some(),
            snap: s.snap.is_some(),
            heading: false,
            q: s.q.is_some(),
            w: s.w.is_some(),
            f: s.f.is_some(),
        }
    }
}

/// A reference trajectory: samples at strictly increasing times, every sample
/// carrying the same optional fields, every value finite.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    samples: Vec<Sample>,
    fields: Fields,
}

impl Trajectory {
    /// Builds a trajectory, checking that there are at least two samples, that
    /// times strictly increase over at most [`MAX_DURATION_S`], that all
    /// values are finite, that quaternions have unit norm (within 1e-3) and
    /// that every sample has the same optional fields. `has_heading` says whether the
    /// heading fields carry information (they are written to files then).
    pub fn new(samples: Vec<Sample>, has_heading: bool) -> Result<Self, TrajError> {
        if samples.len() < 2 {
            return Err(TrajError::invalid(
                "samples",
                format!("{} samples, expected at least 2", samples.len()),
            ));
        }
        let mut fields = Fields::of(&samples[0]);
        fields.heading = has_heading;
        for (i, s) in samples.iter().enumerate() {
            let mut f = Fields::of(s);
            f.heading = has_heading;
            if f != fields {
                return Err(TrajError::invalid(
                    format!("samples[{i}]"),
                    format!("optional fields {f:?} differ from the first sample's {fields:?}"),
                ));
            }
            if !sample_is_finite(s) {
                return Err(TrajError::invalid(
                    format!("samples[{i}]"),
                    format!("non-finite value at t = {}", s.t),
                ));
            }
            if let Some(q) = s.q.filter(|q| (q.norm() - 1.0).abs() > QUATERNION_NORM_TOLERANCE) {
                return Err(TrajError::invalid(
                    format!("samples[{i}].q"),
                    format!(
                        "norm {}, expected a unit quaternion (norm 1 within {QUATERNION_NORM_TOLERANCE})",
                        q.norm()
                    ),
                ));
            }
            if i > 0 && s.t <= samples[i - 1].t {
                return Err(TrajError::invalid(
                    format!("samples[{i}].t"),
                    format!("time {} does not increase after {}", s.t, samples[i - 1].t),
                ));
            }
        }
        let duration = samples[samples.len() - 1].t - samples[0].t;
        if duration > MAX_DURATION_S {
            return Err(TrajError::invalid(
                "samples",
                format!("duration {duration} s, expected at most {MAX_DURATION_S} s"),
            ));
        }
        Ok(Trajectory { samples, fields })
    }

    /// The samples, in time order.
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }

    /// The optional fields every sample carries.
    pub fn fields(&self) -> Fields {
        self.fields
    }

    /// Time of the first sample (s).
    pub fn start_time(&self) -> f64 {
        self.samples[0].t
    }

    /// Time of the last sample (s).
    pub fn end_time(&self) -> f64 {
        self.samples[self.samples.len() - 1].t
    }

    /// Duration (s).
    pub fn duration(&self) -> f64 {
        self.end_time() - self.start_time()
    }

    /// The reference at time `t`: interpolated between the bracketing samples
    /// (see [`interpolate`]); before the start or after the end, the first or
    /// last sample held with zero rates ([`Sample::held_at`]).
    pub fn sample(&self, t: f64) -> Sample {
        let n = self.samples.len();
        if t <= self.samples[0].t {
            return if t == self.samples[0].t {
                self.samples[0].clone()
            } else {
                self.samples[0].held_at(t)
            };
        }
        if t >= self.samples[n - 1].t {
            return if t == self.samples[n - 1].t {
                self.samples[n - 1].clone()
            } else {
                self.samples[n - 1].held_at(t)
            };
        }
        // First index whose time exceeds t; 1 <= k <= n - 1 here.
        let k = self.samples.partition_point(|s| s.t <= t);
        interpolate(&self.samples[k - 1], &self.samples[k], t)
    }

    /// The reference at each of `times` (any order, any spacing), e.g. the
    /// nodes of a non-uniform NMPC horizon.
    pub fn sample_many(&self, times: &[f64]) -> Vec<Sample> {
        times.iter().map(|&t| self.sample(t)).collect()
    }

    /// The horizon window starting at `t0`: the reference at `t0 + offset`
    /// for each offset (the horizon's node times relative to now).
    pub fn window(&self, t0: f64, offsets: &[f64]) -> Vec<Sample> {
        offsets.iter().map(|&o| self.sample(t0 + o)).collect()
    }

    /// This trajectory resampled to the uniform grid `start, start + dt, ...`
    /// up to the end time (the end time is appended when the grid misses it),
    /// at most [`MAX_RESAMPLE_STEPS`] steps.
    pub fn resample(&self, dt: f64) -> Result<Trajectory, TrajError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(TrajError::invalid(
                "dt",
                format!("{dt}, expected a finite positive step"),
            ));
        }
        let (t0, t1) = (self.start_time(), self.end_time());
        let steps = ((t1 - t0) / dt).floor();
        if steps > MAX_RESAMPLE_STEPS as f64 {
            return Err(TrajError::invalid(
                "dt",
                format!(
                    "{dt} s gives {steps} steps over {} s, expected at most {MAX_RESAMPLE_STEPS} steps",
                    t1 - t0
                ),
            ));
        }
        let steps = steps as usize;
        let mut times: Vec<f64> = (0..=steps).map(|k| t0 + k as f64 * dt).collect();
        if t1 - times[times.len() - 1] > 1e-9 * dt {
            times.push(t1);
        }
        self.resample_at(&times)
    }

    /// This trajectory resampled at `times` (strictly increasing, any spacing).
    pub fn resample_at(&self, times: &[f64]) -> Result<Trajectory, TrajError> {
        Trajectory::new(self.sample_many(times), self.fields.heading)
    }
}

fn sample_is_finite(s: &Sample) -> bool {
    let v3 = |v: &nalgebra::Vector3<f64>| v.iter().all(|x| x.is_finite());
    let v4 = |v: &nalgebra::Vector4<f64>| v.iter().all(|x| x.is_finite());
    s.t.is_finite()
        && v3(&s.p)
        && v3(&s.v)
        && v3(&s.a)
        && s.jerk.as_ref().map_or(true, v3)
        && s.snap.as_ref().map_or(true, v3)
        && s.heading.is_finite()
        && s.heading_rate.is_finite()
        && s.q.as_ref().map_or(true, v4)
        && s.w.as_ref().map_or(true, v3)
        && s.f.as_ref().map_or(true, v4)
}
