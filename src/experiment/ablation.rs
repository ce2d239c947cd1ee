//! The ablation behind the study's gain (`lolnmpc ablation`): the plant and
//! the sensing pipeline with one element at a time switched to its simplest
//! form, each a named function of the vehicle file; the study's mean gain
//! of lol over standard (same configuration, cases and seeds) under each.
//! Adding an element is one entry of [`ablation_variants`].

use std::fmt::Write as _;

use crate::models::{lol, standard};
use crate::sim::VehicleConfig;

use super::batch::FlightResult;
use super::case::Case;
use super::report::{cell, gain_percent};

/// One plant variant.
#[derive(Debug, Clone, Copy)]
pub struct Variant {
    /// Its name in the table.
    pub name: &'static str,
    /// What it changes, for the report.
    pub description: &'static str,
    /// Switches the element to its simplest form in a vehicle file.
    pub apply: fn(&mut VehicleConfig),
}

impl Variant {
    /// `base` with this variant's element in its simplest form.
    pub fn vehicle(&self, base: &VehicleConfig) -> VehicleConfig {
        let mut vehicle = base.clone();
        (self.apply)(&mut vehicle);
        vehicle
    }
}

/// The highest filter cutoff the vehicle file accepts, just below the rate
/// loop's Nyquist frequency: a filter that is nearly transparent (today's
/// vehicle has no "filter off" setting).
fn transparent_cutoff_hz(v: &VehicleConfig) -> f64 {
    0.45 * v.px4.rate_loop_hz
}

/// Every variant, the nominal vehicle first.
pub fn ablation_variants() -> Vec<Variant> {
    vec![
        Variant { name: "nominal", description: "the vehicle file as it is", apply: |_| {} },
        Variant {
            name: "no_dterm_filter",
            description: "D-term pipeline: the rate derivative's low-pass (IMU_DGYRO_CUTOFF) at 0.45 x the rate-loop rate, nearly transparent",
            apply: |v| {
                v.px4.dgyro_cutoff_hz = transparent_cutoff_hz(&v);
            },
        },
        Variant {
            name: "no_d_term",
            description: "D-term pipeline: no D term (MC_*RATE_D = 0 on every axis), the PI loop the lol model has",
            apply: |v| {
                for axis in [&mut v.px4.roll, &mut v.px4.pitch, &mut v.px4.yaw] {
                    axis.d = 0.0;
                }
            },
        },
        Variant {
            name: "no_gyro_filter",
            description: "gyro filter: the gyro low-pass (IMU_GYRO_CUTOFF) at 0.45 x the rate-loop rate, nearly transparent",
            apply: |v| {
                v.px4.gyro_cutoff_hz = transparent_cutoff_hz(&v);
            },
        },
        Variant {
            name: "symmetric_motors",
            description: "motor asymmetry and ESC offset: one motor time constant both ways (lol's declared k_mot) and the ESC map w_ref = u (idle 0, gain 1)",
            apply: |v| {
                let tau = lol::PARAM_DEFAULTS[lol::PARAM_K_MOT];
                v.propulsion.motor_tau_up_s = tau;
                v.propulsion.motor_tau_down_s = tau;
                v.propulsion.esc_idle = 0.0;
                v.propulsion.esc_gain = 1.0;
            },
        },
        Variant {
            name: "no_rotor_drag",
            description: "rotor drag: none (body drag kept)",
            apply: |v| {
                v.propulsion.rotor_drag_n_s_m = 0.0;
            },
        },
        Variant {
            name: "ideal_sensing",
            description: "estimator noise and lag: no noise on any channel, no state latency, ESC RPM telemetry at the physics rate instead of held samples",
            apply: |v| {
                let s = &mut v.sensing;
                s.latency_s = 0.0;
                s.position_noise_m = 0.0;
                s.attitude_noise_rad = 0.0;
                s.velocity_noise_m_s = 0.0;
                s.rate_noise_rad_s = 0.0;
                s.rotor_speed_noise = 0.0;
                s.rpm_telemetry_rate_hz = v.simulation.physics_rate_hz;
            },
        },
        Variant {
            name: "no_command_latency",
            description: "command latency: PX4 uses each command when it is sent (px4.command_latency_s = 0) and state samples are published when taken (sensing.latency_s = 0)",
            apply: |v| {
                v.px4.command_latency_s = 0.0;
                v.sensing.latency_s = 0.0;
            },
        },
        Variant {
            name: "model_geometry",
            description: "arm and f_max mismatch: rotors at the models' declared (+-arm_x, +-arm_y), max thrust the lol model's declared f_max",
            apply: |v| {
                let (ax, ay) = (standard::PARAM_DEFAULTS[standard::PARAM_ARM_X], standard::PARAM_DEFAULTS[standard::PARAM_ARM_Y]);
                for rotor in &mut v.rotors {
                    rotor.position_m[0] = ax.copysign(rotor.position_m[0]);
                    rotor.position_m[1] = ay.copysign(rotor.position_m[1]);
                }
                v.propulsion.max_thrust_n = lol::PARAM_DEFAULTS[lol::PARAM_F_MAX];
            },
        },
    ]
}

/// One row of the ablation table.
#[derive(Debug, Clone, PartialEq)]
pub struct AblationRow {
    /// The variant's name.
    pub variant: String,
    /// Whether the variant left the vehicle unchanged (then it is not flown
    /// and its row repeats the nominal one).
    pub unchanged: bool,
    /// Mean over cases of lol's gain over standard (%).
    pub mean_gain: f64,
    /// Cases where lol's mean RMSE is lower.
    pub lol_better: usize,
    /// Cases with both controllers.
    pub cases: usize,
    /// Mean RMSE over cases, standard (m).
    pub standard_rmse: f64,
    /// Mean RMSE over cases, lol (m).
    pub lol_rmse: f64,
    /// Crashed flights, standard.
    pub standard_crashes: usize,
    /// Crashed flights, lol.
    pub lol_crashes: usize,
}

impl AblationRow {
    /// The row of `variant` from its study's results.
    pub fn of(variant: &str, cases: &[Case], results: &[FlightResult]) -> Self {
        let (mut gains, mut better, mut standard, mut lol, mut sc, mut lc) = (Vec::new(), 0, 0.0, 0.0, 0, 0);
        for case in cases {
            if let (Some(s), Some(l)) = (cell(results, case, "standard"), cell(results, case, "lol")) {
                gains.push(gain_percent(s.mean, l.mean));
                better += usize::from(l.mean < s.mean);
                standard += s.mean;
                lol += l.mean;
                sc += s.crashes;
                lc += l.crashes;
            }
        }
        let n = gains.len().max(1) as f64;
        Self {
            variant: variant.to_string(),
            unchanged: false,
            mean_gain: gains.iter().sum::<f64>() / n,
            lol_better: better,
            cases: gains.len(),
            standard_rmse: standard / n,
            lol_rmse: lol / n,
            standard_crashes: sc,
            lol_crashes: lc,
        }
    }
}

/// The Markdown table of the rows.
pub fn ablation_table(rows: &[AblationRow]) -> String {
    let mut text = String::from(
        "| variant | mean gain (%) | lol better | standard mean RMSE (m) | lol mean RMSE (m) | crashes standard / lol |\n|---|---:|---:|---:|---:|---:|\n",
    );
    for r in rows {
        let name = if r.unchanged { format!("{} (= nominal: the vehicle already has it)", r.variant) } else { r.variant.clone() };
        let _ = writeln!(
            text,
            "| {name} | {:.2} | {} of {} | {:.4} | {:.4} | {} / {} |",
            r.mean_gain, r.lol_better, r.cases, r.standard_rmse, r.lol_rmse, r.standard_crashes, r.lol_crashes
        );
    }
    text
}
