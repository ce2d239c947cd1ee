//! Step-response figures: 10-90 % rise time and overshoot.

/// Rise time (10 % to 90 %) and overshoot of one response to a step of size `target`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StepMetrics {
    /// Time from the first sample at 10 % of the step to the first at 90 % (s);
    /// `None` if 90 % is never reached.
    pub(crate) rise_s: Option<f64>,
    /// Peak beyond the step, in % of the step (0 if it never exceeds it).
    pub(crate) overshoot_pct: f64,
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
        Self {
            rise_s,
            overshoot_pct: 100.0 * (peak - 1.0).max(0.0),
        }
    }

    /// One line for the summary.
    pub(crate) fn describe(&self) -> String {
        let rise = self
            .rise_s
            .map_or("90 % not reached".to_string(), |r| format!("rise {r:.3} s"));
        format!("{rise}, overshoot {:.1} %", self.overshoot_pct)
    }
}

#[cfg(test)]
mod tests {
    use super::StepMetrics;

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
        assert_eq!(metrics.describe(), "90 % not reached, overshoot 0.0 %");
    }
}
