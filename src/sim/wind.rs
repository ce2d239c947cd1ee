//! Wind gusts: a Dryden-like turbulence field, each world axis an independent
//! first-order Gauss-Markov process (the low-frequency form of the Dryden
//! spectrum, `S(w) = 2 sigma^2 tau / (1 + (tau w)^2)`), sampled exactly at
//! every physics step from its own seeded random stream.

use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::error::SimError;

/// The statistics of a gust field (world ENU).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GustSpec {
    /// Mean wind (m/s, world ENU).
    pub mean_m_s: [f64; 3],
    /// Standard deviation of the gust about the mean, per world axis (m/s).
    pub sigma_m_s: [f64; 3],
    /// Correlation time of the gusts (s): the Dryden length scale over the airspeed.
    pub correlation_time_s: f64,
}

impl GustSpec {
    /// Checks the fields, naming the first that is out of range.
    pub fn validate(&self) -> Result<(), SimError> {
        let ok = self.mean_m_s.iter().all(|v| v.is_finite())
            && self.sigma_m_s.iter().all(|s| s.is_finite() && *s >= 0.0)
            && self.correlation_time_s.is_finite()
            && self.correlation_time_s > 0.0;
        if ok {
            Ok(())
        } else {
            Err(SimError::Fault {
                field: "gusts",
                found: format!("{self:?}"),
                expected: "a finite mean, finite sigma >= 0 and a correlation time > 0 s",
            })
        }
    }
}

/// The gust field's state: the wind now.
#[derive(Debug, Clone)]
pub(crate) struct Gusts {
    spec: GustSpec,
    gust: Vector3<f64>,
    rng: ChaCha8Rng,
}

impl Gusts {
    /// A field that starts from a gust drawn from its stationary distribution.
    pub(crate) fn new(spec: GustSpec, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x9a57_5eed);
        let gust = Vector3::from_fn(|i, _| spec.sigma_m_s[i] * normal(&mut rng));
        Self { spec, gust, rng }
    }

    /// The wind now (m/s, world ENU).
    pub(crate) fn wind(&self) -> Vector3<f64> {
        Vector3::from(self.spec.mean_m_s) + self.gust
    }

    /// Advances the field by `dt` seconds (exact discretisation of the process).
    pub(crate) fn advance(&mut self, dt: f64) {
        let a = (-dt / self.spec.correlation_time_s).exp();
        let b = (1.0 - a * a).sqrt();
        for i in 0..3 {
            self.gust[i] = a * self.gust[i] + b * self.spec.sigma_m_s[i] * normal(&mut self.rng);
        }
    }
}

fn normal(rng: &mut ChaCha8Rng) -> f64 {
    StandardNormal.sample(rng)
}
