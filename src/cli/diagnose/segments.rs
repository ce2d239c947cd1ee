//! Where along a flight the tracking error arises: the flight cut into time
//! windows, with what the reference, the commands and the rates do in each.

use crate::experiment::{FlightLog, TickRecord, SATURATION_MARGIN};

/// One time window of one flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Segment {
    /// Window start and end (s, trajectory time).
    pub(crate) t: (f64, f64),
    /// Position RMSE over the window (m).
    pub(crate) rmse_m: f64,
    /// Mean reference speed (m/s).
    pub(crate) speed_m_s: f64,
    /// Largest reference acceleration (m/s^2, finite differences of the reference velocity).
    pub(crate) peak_accel_m_s2: f64,
    /// RMS of the commanded body rates' norm (rad/s).
    pub(crate) command_rate_rad_s: f64,
    /// RMS of |true rates - commanded rates| (rad/s): how far the rate loop is behind the command.
    pub(crate) rate_lag_rad_s: f64,
    /// Fraction of ticks with a motor output at 0 or 1.
    pub(crate) saturated: f64,
}

/// `log` cut into windows of `window_s` (the last one may be shorter).
pub(crate) fn segments(log: &FlightLog, window_s: f64) -> Vec<Segment> {
    let ticks = &log.ticks;
    let Some(first) = ticks.first() else { return Vec::new() };
    let mut out = Vec::new();
    let mut start = 0;
    while start < ticks.len() {
        let t0 = first.t + out.len() as f64 * window_s;
        let end = ticks[start..].iter().position(|t| t.t >= t0 + window_s).map_or(ticks.len(), |n| start + n);
        out.push(segment(ticks, start, end.max(start + 1), t0));
        start = end.max(start + 1);
    }
    out
}

fn segment(ticks: &[TickRecord], start: usize, end: usize, t0: f64) -> Segment {
    let window = &ticks[start..end];
    let n = window.len() as f64;
    let rms = |f: &dyn Fn(&TickRecord) -> f64| (window.iter().map(|t| f(t).powi(2)).sum::<f64>() / n).sqrt();
    let commanded = |t: &TickRecord| nalgebra::Vector3::new(t.command[1], t.command[2], t.command[3]);
    let peak_accel_m_s2 = (start.max(1)..end)
        .map(|i| {
            let (a, b) = (&ticks[i - 1], &ticks[i]);
            (b.reference_velocity - a.reference_velocity).norm() / (b.t - a.t)
        })
        .fold(0.0, f64::max);
    Segment {
        t: (t0, window.last().map_or(t0, |t| t.t)),
        rmse_m: rms(&|t| (t.position - t.reference_position).norm()),
        speed_m_s: window.iter().map(|t| t.reference_velocity.norm()).sum::<f64>() / n,
        peak_accel_m_s2,
        command_rate_rad_s: rms(&|t| commanded(t).norm()),
        rate_lag_rad_s: rms(&|t| (t.body_rate - commanded(t)).norm()),
        saturated: window
            .iter()
            .filter(|t| t.motor_outputs.iter().any(|&u| u <= SATURATION_MARGIN || u >= 1.0 - SATURATION_MARGIN))
            .count() as f64
            / n,
    }
}

#[cfg(test)]
mod tests {
    use super::segments;
    use crate::controller::TickStatus;
    use crate::experiment::{FlightLog, TickRecord};
    use nalgebra::{Vector3, Vector4};

    /// A log of a vehicle 0.1 m off a reference moving at 2 m/s along x, turning
    /// at 1 rad/s commanded while its true rate is 0.5 rad/s, ticks every 0.01 s.
    fn straight_line_log(ticks: usize) -> FlightLog {
        let record = |i: usize| {
            let t = 0.01 * i as f64;
            TickRecord {
                t,
                position: Vector3::new(2.0 * t, 0.1, 0.0),
                attitude: Vector4::new(1.0, 0.0, 0.0, 0.0),
                velocity: Vector3::new(2.0, 0.0, 0.0),
                body_rate: Vector3::new(0.0, 0.0, 0.5),
                reference_position: Vector3::new(2.0 * t, 0.0, 0.0),
                reference_velocity: Vector3::new(2.0 + if i >= 150 { 0.1 } else { 0.0 }, 0.0, 0.0),
                command: [12.0, 0.0, 0.0, 1.0],
                throttle: 0.3,
                rotor_thrusts: Vector4::repeat(3.0),
                motor_outputs: if i % 4 == 0 { [1.0, 0.5, 0.5, 0.5] } else { [0.5; 4] },
                status: TickStatus::Solved,
                iterations: 1,
                timing: Default::default(),
            }
        };
        FlightLog {
            controller: "test".into(),
            trajectory: "line".into(),
            seed: 0,
            ticks: (0..ticks).map(record).collect(),
            settle_ticks: 0,
            node_times: vec![0.0, 0.1],
            predicted_thrusts: Vec::new(),
            predicted_rates: Vec::new(),
            crash: None,
            stats: Default::default(),
            throttle_clipped: 0,
            open_loop_estimate_ticks: 0,
            predicted_estimate_ticks: 0,
            invariant_violations: 0,
            first_violation: None,
            reference_duration: 0.01 * ticks as f64,
        }
    }

    #[test]
    fn windows_carry_the_hand_computed_figures() {
        let windows = segments(&straight_line_log(250), 1.0);
        assert_eq!(windows.len(), 3);
        for w in &windows {
            assert!((w.rmse_m - 0.1).abs() < 1e-12, "{w:?}");
            assert!((w.command_rate_rad_s - 1.0).abs() < 1e-12);
            assert!((w.rate_lag_rad_s - 0.5).abs() < 1e-12);
            assert!((w.saturated - 0.25).abs() < 0.011, "{w:?}");
        }
        // The reference velocity steps by 0.1 m/s between two ticks 0.01 s apart, in the second window.
        assert_eq!(windows[0].peak_accel_m_s2, 0.0);
        assert!((windows[1].peak_accel_m_s2 - 10.0).abs() < 1e-9, "{:?}", windows[1]);
        assert!((windows[2].t.1 - 2.49).abs() < 1e-9 && windows[2].t.0 == 2.0);
    }
}
