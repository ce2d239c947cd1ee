//! PX4 rate loop: hand-computed PID terms, the filters' responses, landed,
//! disarm, non-finite inputs, PWM steps, a closed-loop step response, and
//! the anti-windup. (PX4's own outputs: tests/sim_px4_golden.rs.)
#![cfg(feature = "sim")]

use lolnmpc::sim::{
    AlphaFilter, Airmode, Butterworth2, LowLevelController, RateController, Saturation, Simulator,
    VehicleConfig, VehicleState, I_ATTENUATION_RAD_S,
};
use nalgebra::Vector3;

/// The paper's vehicle hovering 10 m up, with airmode `airmode`.
fn hovering(airmode: Airmode) -> (VehicleConfig, Simulator) {
    let mut config = VehicleConfig::paper();
    config.px4.mc_airmode = airmode;
    let initial = VehicleState::hover(&config, Vector3::new(0.0, 0.0, 10.0), 0.0);
    let sim = Simulator::new(&config, 3, initial).unwrap();
    (config, sim)
}

#[test]
fn first_iteration_is_the_proportional_term() {
    // At rest, gyro 0, setpoint (1, -2, 0.5) FRD: filtered gyro and derivative are 0.
    let config = VehicleConfig::paper();
    let mut rate = RateController::new(&config.px4);
    let torque = rate.update([0.0; 3], [1.0, -2.0, 0.5], [0.0; 3], 0.004, false);
    assert_eq!(torque, [0.042, -0.084, 0.2 * 0.5]);
    // The integrator ran after the output: I = i_factor * I_gain * e * dt, dt = 4 ms,
    // with PX4's attenuation radians(400) = 6.9813 rad/s.
    assert!((f64::from(I_ATTENUATION_RAD_S) - 400f64.to_radians()).abs() < 1e-6);
    let i_factor = |e: f64| 1.0 - (e / 400f64.to_radians()).powi(2);
    let expected = [
        i_factor(1.0) * 0.08 * 0.004,
        -i_factor(2.0) * 0.08 * 2.0 * 0.004,
        i_factor(0.5) * 0.1 * 0.5 * 0.004,
    ];
    for (found, expected) in rate.integrator().iter().zip(expected) {
        assert!((f64::from(*found) - expected).abs() < 1e-9, "{found} vs {expected}");
    }
}

#[test]
fn integrator_attenuation_vanishes_beyond_the_limit() {
    // |e| >= radians(400) rad/s: i_factor = 0, the integrator does not move.
    let config = VehicleConfig::paper();
    let mut rate = RateController::new(&config.px4);
    rate.update([0.0; 3], [7.5, -8.0, 10.0], [0.0; 3], 0.004, false);
    assert_eq!(rate.integrator(), [0.0; 3]);
}

#[test]
fn landed_holds_the_integrator_and_disarm_resets_it() {
    let mut px4 = on_test_stand(Airmode::RollPitchYaw);
    let roll = Vector3::new(3.0, 0.0, 0.0);
    px4.update(0, Vector3::zeros(), roll, 0.5);
    let one_cycle = px4.integrator_flu();
    assert!(one_cycle.x > 0.0);
    px4.set_landed(true);
    for k in 1..10 {
        px4.update(k * 4000, Vector3::zeros(), roll, 0.5);
        assert_eq!(px4.integrator_flu(), one_cycle, "landed: the integrator holds");
    }
    px4.set_landed(false);
    for k in 10..20 {
        px4.update(k * 4000, Vector3::zeros(), roll, 0.5);
    }
    assert!(px4.integrator_flu().x > 5.0 * one_cycle.x, "flying: it integrates");
    // Disarmed, PX4 resets the integrator before each update, which then
    // integrates once: one cycle's worth from zero.
    px4.set_armed(false);
    let outputs = px4.update(80_000, Vector3::zeros(), roll, 0.5);
    assert_eq!(px4.integrator_flu(), one_cycle, "disarmed: reset, then one update");
    assert_eq!(outputs, [0.0; 4], "disarmed: no ESC input");
}

#[test]
fn non_finite_inputs_are_handled_as_px4_does() {
    // A NaN setpoint axis is replaced by the measured rate: no error, no torque on it.
    let mut px4 = on_test_stand(Airmode::RollPitchYaw);
    let cycle = *px4.update_frd(0, [0.0; 3], [f32::NAN, 1.0, 0.0], 0.5);
    assert_eq!(cycle.torque[0], 0.0);
    assert!(cycle.torque[1] > 0.0);
    // A gyro jump to f32::MAX makes the D term overflow: the torque is zeroed.
    let mut px4 = on_test_stand(Airmode::RollPitchYaw);
    px4.update_frd(0, [0.0; 3], [0.0; 3], 0.5);
    let cycle = *px4.update_frd(4000, [f32::MAX, 0.0, 0.0], [0.0; 3], 0.5);
    assert_eq!(cycle.torque[0], 0.0);
    assert!(cycle.esc.iter().all(|u| u.is_finite()), "{:?}", cycle.esc);
    // A non-finite gyro sample is dropped: the previous cycle stands.
    let before = *px4.cycle();
    assert_eq!(*px4.update_frd(8000, [f32::NAN, 0.0, 0.0], [1.0; 3], 0.5), before);
    // A non-finite thrust is 0: all motors at their lower limit.
    let mut px4 = on_test_stand(Airmode::RollPitchYaw);
    let cycle = *px4.update_frd(0, [0.0; 3], [0.0; 3], f32::NAN);
    assert_eq!(cycle.pwm_us, [1000; 4]);
}

#[test]
fn esc_inputs_come_in_whole_microseconds() {
    // SITL's 1000-2000 us: the ESC input moves in steps of 0.001, truncated.
    let mut px4 = on_test_stand(Airmode::RollPitchYaw);
    let cycle = *px4.update_frd(0, [0.0; 3], [0.3, -0.2, 0.1], 0.4567);
    for (m, (pwm, esc)) in cycle.mix.iter().zip(cycle.pwm_us.iter().zip(cycle.esc)) {
        let exact = 1500.0 + 500.0 * f64::from(*m);
        assert_eq!(u32::from(*pwm), exact.floor() as u32, "mix {m}");
        assert_eq!(esc, (f32::from(*pwm) - 1000.0) / 1000.0);
    }
    // The hardware range 1075-1950 us: the mixer's -1 gives 1075 us, i.e. ESC input 0.075.
    let mut config = VehicleConfig::paper();
    (config.px4.pwm_min_us, config.px4.pwm_max_us) = (1075, 1950);
    let mut px4 = LowLevelController::new(&config, Vector3::zeros());
    let cycle = *px4.update_frd(0, [0.0; 3], [0.0; 3], 0.0);
    assert_eq!(cycle.pwm_us, [1075; 4]);
    assert_eq!(cycle.esc, [0.075; 4]);
}

#[test]
fn butterworth_has_unit_dc_gain_and_half_power_at_cutoff() {
    let (fs, fc) = (250.0f32, 30.0f32);
    let mut dc = Butterworth2::new(fs, fc);
    let mut last = 0.0;
    for _ in 0..500 {
        last = dc.apply(1.0);
    }
    assert!((last - 1.0).abs() < 1e-6);
    // A sinusoid at the cutoff comes out at 1/sqrt(2) of its amplitude.
    let mut filter = Butterworth2::new(fs, fc);
    let mut peak = 0.0f32;
    for n in 0..5000 {
        let y = filter.apply((2.0 * std::f32::consts::PI * fc * n as f32 / fs).sin());
        if n > 2500 {
            peak = peak.max(y.abs());
        }
    }
    assert!(
        (peak - std::f32::consts::FRAC_1_SQRT_2).abs() < 0.01,
        "gain at cutoff {peak}"
    );
    // Reset to a constant: the steady state, and a cutoff of 0 passes the input through.
    let mut steady = Butterworth2::new(fs, fc);
    assert!((steady.reset(2.5) - 2.5).abs() < 1e-6);
    assert!((steady.apply(2.5) - 2.5).abs() < 1e-6);
    assert_eq!(Butterworth2::new(fs, 0.0).apply(0.123), 0.123);
}

#[test]
fn alpha_filter_has_px4s_alpha() {
    // alpha = dt / (tau + dt), dt = 1/250 s, tau = 1 / (2 pi 30 Hz): a unit step's first output.
    let mut filter = AlphaFilter::new(250.0, 30.0);
    let dt = 1.0 / 250.0;
    let tau = 1.0 / (2.0 * std::f64::consts::PI * 30.0);
    assert!((f64::from(filter.update(1.0)) - dt / (tau + dt)).abs() < 1e-7);
    assert_eq!(AlphaFilter::new(250.0, 0.0).update(0.7), 0.7, "cutoff 0: no filtering");
}

#[test]
fn roll_rate_step_settles() {
    let (config, mut sim) = hovering(Airmode::RollPitchYaw);
    let throttle = VehicleState::hover_throttle(&config);
    let command = 3.0;
    sim.set_command(throttle, [command, 0.0, 0.0]).unwrap();
    let mut peak = 0.0f64;
    let mut settled_since = None;
    for k in 1..=100 {
        sim.advance(0.01).unwrap();
        let w = sim.true_state().body_rate;
        peak = peak.max(w.x.abs());
        // Within 10 % of the command from then on.
        if (w.x - command).abs() < 0.1 * command {
            settled_since.get_or_insert(k);
        } else {
            settled_since = None;
        }
        assert!(
            w.yz().norm() < 0.1 * command,
            "cross-axis rate {w} at {} s",
            sim.time()
        );
    }
    let settled = settled_since.expect("never settled") as f64 * 0.01;
    assert!(settled < 0.5, "settled after {settled} s");
    assert!(peak < 1.5 * command, "peak {peak}");
    // Back to zero: the rate decays, no divergence.
    sim.set_command(throttle, [0.0; 3]).unwrap();
    sim.advance(1.0).unwrap();
    assert!(
        sim.true_state().body_rate.norm() < 0.05 * command,
        "{}",
        sim.true_state().body_rate
    );
}

#[test]
fn yaw_rate_step_settles() {
    let (config, mut sim) = hovering(Airmode::RollPitchYaw);
    sim.set_command(VehicleState::hover_throttle(&config), [0.0, 0.0, -1.5])
        .unwrap();
    sim.advance(1.5).unwrap();
    let w = sim.true_state().body_rate;
    assert!((w.z + 1.5).abs() < 0.1 * 1.5, "{w}");
    assert!(w.xy().norm() < 0.05, "{w}");
}

/// The low-level controller of the paper vehicle with `airmode`, on a test
/// stand: the gyro reads zero whatever the command.
fn on_test_stand(airmode: Airmode) -> LowLevelController {
    let mut config = VehicleConfig::paper();
    config.px4.mc_airmode = airmode;
    LowLevelController::new(&config, Vector3::zeros())
}

/// Roll integrator increment of one 4 ms iteration at a 3 rad/s error.
fn roll_increment() -> f64 {
    0.08 * 3.0 * 0.004 * (1.0 - (3.0 / 400f64.to_radians()).powi(2))
}

#[test]
fn anti_windup_holds_the_integrator_while_saturated() {
    // Airmode 0 at throttle 0.05: the roll command clips m1 and m4 at zero,
    // the mixer flags roll-positive saturation and the roll integrator holds
    // at the value of the very first iteration (before any report).
    let mut px4 = on_test_stand(Airmode::Disabled);
    for k in 0..250 {
        let outputs = px4.update(k * 4000, Vector3::zeros(), Vector3::new(3.0, 0.0, 0.0), 0.05);
        assert!(
            outputs[0] < 0.005 && outputs[3] < 0.005,
            "m1, m4 clipped: {outputs:?}"
        );
        assert!(px4.saturation().positive[0]);
        assert!(
            (px4.integrator_flu().x - roll_increment()).abs() < 1e-9,
            "{}",
            px4.integrator_flu().x
        );
    }
    // A negative error still integrates (it leaves the saturation).
    px4.update(250 * 4000, Vector3::zeros(), Vector3::new(-1.0, 0.0, 0.0), 0.05);
    assert!(px4.integrator_flu().x < roll_increment() - 1e-6);
}

#[test]
fn without_saturation_reports_the_integrator_winds_up_to_its_limit() {
    // Same stand in airmode 2: PX4 reports no saturation (thrust is shifted
    // instead), so the roll integrator grows by the same increment each
    // iteration and stops at INT_LIM = 0.3.
    let mut px4 = on_test_stand(Airmode::RollPitchYaw);
    for n in 1..=500 {
        px4.update(n * 4000, Vector3::zeros(), Vector3::new(3.0, 0.0, 0.0), 0.05);
        assert_eq!(px4.saturation(), Saturation::default());
        let expected = (n as f64 * roll_increment()).min(0.3);
        // f32 sums: up to half an ulp of 0.3 per iteration.
        assert!(
            (px4.integrator_flu().x - expected).abs() < 1e-5,
            "iteration {n}: {}",
            px4.integrator_flu().x
        );
    }
    assert_eq!(px4.integrator_flu().x, f64::from(0.3f32));
}

#[test]
fn flu_commands_reach_px4_in_frd() {
    // A FLU pitch-rate command of +1 is FRD -1: the FRD integrator goes negative,
    // which reads back positive in FLU.
    let mut px4 = on_test_stand(Airmode::RollPitchYaw);
    px4.update(0, Vector3::zeros(), Vector3::new(0.0, 1.0, -1.0), 0.5);
    let i = px4.integrator_flu();
    assert!(i.y > 0.0 && i.z < 0.0, "{i}");
    // Positive FLU pitch (nose down) raises the rear motors m2, m4.
    let outputs = px4.update(4000, Vector3::zeros(), Vector3::new(0.0, 1.0, 0.0), 0.5);
    assert!(
        outputs[1] > outputs[2] && outputs[3] > outputs[0],
        "{outputs:?}"
    );
}
