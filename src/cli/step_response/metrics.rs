//! Step-response figures: 10-90 % rise time, overshoot and settling time.

/// Half-width of the settling band, as a fraction of the step.
pub(crate) const SETTLING_BAND: f64 = 0.05;

/// Rise time (10 % to 90 %), overshoot and settling time of one response to a step of size `target`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StepMetrics {
    /// Time from the first sample at 10 % of the step to the first at 90 % (s);
    /// `None` if 90 % is never reached.
    pub(crate) rise_s: Option<f64>,
    /// Peak beyond the step, in % of the step (0 if it never exceeds it).
    pub(crate) overshoot_pct: f64,
    /// Time from the first sample to the last one outside the band of
    /// +-[`SETTLING_BAND`] around the step (s); `None` if the last sample
    /// is still outside it.
    pub(crate) settling_s: Option<f64>,
}

impl StepMetrics {
    /// From samples `(t, y)` taken while the step is held, in time order.
    pub(crate) fn of(samples: &[(f64, f64)], target: f64) -> Self {
        let crossing = |level: f64| {
            samples
                .iter()
                .find(|(_, y)| y / target >= level)
                .map(|(t, _)| *t)
        };
        let rise_s = crossing(0.1).zip(crossing(0.9)).map(|(t10, t90)| t90 - t10);
        let peak = samples
            .iter()
            .map(|(_, y)| y / target)
            .fold(f64::NEG_INFINITY, f64::max);
        let outside = |y: f64| (y / target - 1.0).abs() > SETTLING_BAND;
        let settling_s = match samples.iter().rposition(|(_, y)| outside(*y)) {
            None => samples.first().map(|_| 0.0),
            Some(last) if last + 1 < samples.len() => Some(samples[last + 1].0 - samples[0].0),
            Some(_) => None,
        };
        Self {
            rise_s,
            overshoot_pct: 100.0 * (peak - 1.0).max(0.0),
            settling_s,
        }
    }

    /// One line for the summary.
    pub(crate) fn describe(&self) -> String {
        let rise = self
            .rise_s
            .map_or("90 % not reached".to_string(), |r| format!("rise {r:.3} s"));
        let settling = self
            .settling_s
            .map_or("not settled".to_string(), |s| format!("settles in {s:.3} s"));
        format!("{rise}, overshoot {:.1} %, {settling}", self.overshoot_pct)
    }
}

#[cfg(test)]
mod tests {
    use super::{StepMetrics, SETTLING_BAND};

    /// `f` sampled every `dt` over `[0, end]`.
    fn sampled(f: impl Fn(f64) -> f64, dt: f64, end: f64) -> Vec<(f64, f64)> {
        (0..=(end / dt).round() as usize)
            .map(|k| (k as f64 * dt, f(k as f64 * dt)))
            .collect()
    }

    #[test]
    fn first_order_rises_in_tau_ln_9_without_overshoot() {
        let (tau, dt) = (0.05, 1e-5);
        let metrics = StepMetrics::of(&sampled(|t| -2.0 * (1.0 - (-t / tau).exp()), dt, 1.0), -2.0);
        assert!((metrics.rise_s.unwrap() - tau * 9f64.ln()).abs() < 2.0 * dt);
        assert_eq!(metrics.overshoot_pct, 0.0);
    }

    #[test]
    fn second_order_overshoot_is_the_analytic_one() {
        // Underdamped unit step: overshoot = exp(-zeta pi / sqrt(1 - zeta^2)).
        let (zeta, wn) = (0.4f64, 30.0);
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let phi = (1.0 - zeta * zeta).sqrt().atan2(zeta);
        let y = |t: f64| {
            1.0 - (-zeta * wn * t).exp() * (wd * t + phi).sin() / (1.0 - zeta * zeta).sqrt()
        };
        let metrics = StepMetrics::of(&sampled(y, 1e-5, 1.0), 1.0);
        let expected = 100.0 * (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp();
        assert!(
            (metrics.overshoot_pct - expected).abs() < 1e-3,
            "{}",
            metrics.overshoot_pct
        );
    }

    #[test]
    fn never_reaching_90_percent_has_no_rise_time() {
        let metrics = StepMetrics::of(&sampled(|t| 0.5 * t, 0.01, 1.0), 1.0);
        assert_eq!(metrics.rise_s, None);
        assert_eq!(metrics.describe(), "90 % not reached, overshoot 0.0 %, not settled");
    }

    #[test]
    fn first_order_settles_within_the_band_in_tau_ln_20() {
        // 1 - exp(-t / tau) enters the 5 % band at t = tau ln(1 / 0.05).
        let (tau, dt) = (0.05, 1e-5);
        let metrics = StepMetrics::of(&sampled(|t| 3.0 * (1.0 - (-t / tau).exp()), dt, 1.0), 3.0);
        assert!((metrics.settling_s.unwrap() - tau * (1.0 / SETTLING_BAND).ln()).abs() < 2.0 * dt);
    }

    #[test]
    fn underdamped_response_settles_after_its_last_excursion() {
        // Envelope exp(-zeta wn t) / sqrt(1 - zeta^2) crosses the band once the
        // oscillation's last peak outside it has passed: the settling time lies
        // between the analytic envelope bound minus one half period and the bound.
        let (zeta, wn) = (0.3f64, 40.0);
        let root = (1.0 - zeta * zeta).sqrt();
        let wd = wn * root;
        let y = |t: f64| 1.0 - (-zeta * wn * t).exp() * (wd * t + root.atan2(zeta)).sin() / root;
        let metrics = StepMetrics::of(&sampled(y, 1e-5, 2.0), 1.0);
        let envelope = -(SETTLING_BAND * root).ln() / (zeta * wn);
        let settling = metrics.settling_s.unwrap();
        assert!(settling <= envelope && settling > envelope - std::f64::consts::PI / wd, "{settling} vs {envelope}");
    }
}
