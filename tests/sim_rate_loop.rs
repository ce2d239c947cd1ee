//! PX4 rate loop: hand-computed PID terms, the Butterworth filters'
//! frequency response, a closed-loop step response, and the anti-windup.
#![cfg(feature = "sim")]

use lolnmpc::sim::{
    Airmode, Butterworth2, LowLevelController, RateController, Saturation, Simulator,
    VehicleConfig, VehicleState,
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
    let mut rate = RateController::new(&config.px4, Vector3::zeros());
    let torque = rate.update(Vector3::zeros(), Vector3::new(1.0, -2.0, 0.5));
    assert!(
        (torque - Vector3::new(0.042, -0.084, 0.1)).norm() < 1e-15,
        "{torque}"
    );
    // The integrator ran after the output: I = i_factor * I_gain * e * dt, dt = 4 ms.
    let i_factor = |e: f64| 1.0 - (e / 6.98f64).powi(2);
    let expected = Vector3::new(
        i_factor(1.0) * 0.08 * 0.004,
        -i_factor(2.0) * 0.08 * 2.0 * 0.004,
        i_factor(0.5) * 0.1 * 0.5 * 0.004,
    );
    assert!(
        (rate.integrator() - expected).norm() < 1e-15,
        "{}",
        rate.integrator()
    );
}

#[test]
fn integrator_attenuation_vanishes_beyond_the_limit() {
    // |e| >= 6.98 rad/s: i_factor = 0, the integrator does not move.
    let config = VehicleConfig::paper();
    let mut rate = RateController::new(&config.px4, Vector3::zeros());
    rate.update(Vector3::zeros(), Vector3::new(7.5, -8.0, 10.0));
    assert_eq!(rate.integrator(), Vector3::zeros());
}

#[test]
fn butterworth_has_unit_dc_gain_and_half_power_at_cutoff() {
    let (fs, fc) = (250.0, 30.0);
    let mut dc = Butterworth2::new(fs, fc);
    let mut last = 0.0;
    for _ in 0..500 {
        last = dc.apply(1.0);
    }
    assert!((last - 1.0).abs() < 1e-12);
    // A sinusoid at the cutoff comes out at 1/sqrt(2) of its amplitude.
    let mut filter = Butterworth2::new(fs, fc);
    let mut peak = 0.0f64;
    for n in 0..5000 {
        let y = filter.apply((2.0 * std::f64::consts::PI * fc * n as f64 / fs).sin());
        if n > 2500 {
            peak = peak.max(y.abs());
        }
    }
    assert!(
        (peak - std::f64::consts::FRAC_1_SQRT_2).abs() < 0.01,
        "gain at cutoff {peak}"
    );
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
    0.08 * 3.0 * 0.004 * (1.0 - (3.0f64 / 6.98).powi(2))
}

#[test]
fn anti_windup_holds_the_integrator_while_saturated() {
    // Airmode 0 at throttle 0.05: the roll command clips m1 and m4 at zero,
    // the mixer flags roll-positive saturation and the roll integrator holds
    // at the value of the very first iteration (before any report).
    let mut px4 = on_test_stand(Airmode::Disabled);
    for _ in 0..250 {
        let outputs = px4.update(Vector3::zeros(), Vector3::new(3.0, 0.0, 0.0), 0.05);
        assert!(
            outputs[0] < 0.005 && outputs[3] < 0.005,
            "m1, m4 clipped: {outputs:?}"
        );
        assert!(px4.saturation().positive[0]);
        assert!(
            (px4.integrator_flu().x - roll_increment()).abs() < 1e-15,
            "{}",
            px4.integrator_flu().x
        );
    }
    // A negative error still integrates (it leaves the saturation).
    px4.update(Vector3::zeros(), Vector3::new(-1.0, 0.0, 0.0), 0.05);
    assert!(px4.integrator_flu().x < roll_increment());
}

#[test]
fn without_saturation_reports_the_integrator_winds_up_to_its_limit() {
    // Same stand in airmode 2: PX4 reports no saturation (thrust is shifted
    // instead), so the roll integrator grows by the same increment each
    // iteration and stops at INT_LIM = 0.3.
    let mut px4 = on_test_stand(Airmode::RollPitchYaw);
    for n in 1..=500 {
        px4.update(Vector3::zeros(), Vector3::new(3.0, 0.0, 0.0), 0.05);
        assert_eq!(px4.saturation(), Saturation::default());
        let expected = (n as f64 * roll_increment()).min(0.3);
        assert!(
            (px4.integrator_flu().x - expected).abs() < 1e-12,
            "iteration {n}: {}",
            px4.integrator_flu().x
        );
    }
    assert_eq!(px4.integrator_flu().x, 0.3);
}

#[test]
fn flu_commands_reach_px4_in_frd() {
    // A FLU pitch-rate command of +1 is FRD -1: the FRD integrator goes negative,
    // which reads back positive in FLU.
    let mut px4 = on_test_stand(Airmode::RollPitchYaw);
    px4.update(Vector3::zeros(), Vector3::new(0.0, 1.0, -1.0), 0.5);
    let i = px4.integrator_flu();
    assert!(i.y > 0.0 && i.z < 0.0, "{i}");
    // Positive FLU pitch (nose down) raises the rear motors m2, m4.
    let outputs = px4.update(Vector3::zeros(), Vector3::new(0.0, 1.0, 0.0), 0.5);
    assert!(
        outputs[1] > outputs[2] && outputs[3] > outputs[0],
        "{outputs:?}"
    );
}
