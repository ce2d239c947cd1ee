//! PX4's simulator interface, served by our plant: one lockstep exchange per
//! IMU period on the link PX4 connected to (PX4 v1.13 connects to TCP 4560
//! and blocks its clock until the next HIL_SENSOR).

use std::time::Duration;

use mavlink::dialects::common::MavMessage;
use mavlink::MavHeader;

use super::config::SitlConfig;
use super::link::Link;
use super::messages::{actuator_controls, hil_gps, hil_sensor, hil_state};
use super::sitl_plant::SitlPlant;

/// Wall-time limit for PX4 to answer one HIL_SENSOR once lockstep runs.
pub const LOCKSTEP_TIMEOUT: Duration = Duration::from_secs(10);
/// How long to wait for PX4's HIL_ACTUATOR_CONTROLS per step while it is
/// disarmed: PX4 then publishes its outputs at a low rate, not one per
/// sensor sample, so the plant (at rest on its pad) runs on at about real
/// time; once armed PX4 answers every HIL_SENSOR and the plant waits.
const DISARMED_WAIT: Duration = Duration::from_millis(4);

/// The simulator end of the link.
#[derive(Debug)]
pub struct SimEndpoint {
    link: Link,
    armed: bool,
    motor_outputs: [f64; 4],
}

impl SimEndpoint {
    /// Serves PX4 on `link`.
    pub fn new(link: Link) -> Self {
        Self { link, armed: false, motor_outputs: [0.0; 4] }
    }

    /// Steps `plant` one IMU period, sends PX4 its sensors and waits for its
    /// outputs; `record` sees every message in (`true`) and out (`false`).
    pub fn exchange(
        &mut self,
        plant: &mut SitlPlant,
        sitl: &SitlConfig,
        record: &mut dyn FnMut(bool, &MavHeader, &MavMessage) -> Result<(), String>,
    ) -> Result<(), String> {
        let step = plant.step();
        let mut to_px4 = vec![hil_sensor(&step.imu)];
        if let Some(fix) = &step.gps {
            to_px4.push(hil_gps(fix, sitl.gps.eph_m, sitl.gps.epv_m, sitl.gps.satellites));
        }
        to_px4.push(hil_state(step.imu.time_us, plant.state(), &sitl.home, &step.imu.accel_frd));
        for message in &to_px4 {
            let header = self.link.send(message)?;
            record(false, &header, message)?;
        }
        loop {
            let wait = if self.armed { LOCKSTEP_TIMEOUT } else { DISARMED_WAIT };
            match self.link.recv_timeout(wait)? {
                Some((header, message)) => {
                    record(true, &header, &message)?;
                    if let Some((controls, armed)) = actuator_controls(&message) {
                        plant.set_actuators(&controls, armed)?;
                        self.motor_outputs = [0, 1, 2, 3].map(|i| f64::from(controls[i]));
                        self.armed = armed;
                        return Ok(());
                    }
                }
                None if self.armed => {
                    return Err(format!("PX4 sent no HIL_ACTUATOR_CONTROLS for {LOCKSTEP_TIMEOUT:?} at t = {:.3} s", plant.time()))
                }
                None => return Ok(()),
            }
        }
    }

    /// The latest ESC inputs PX4 sent (PX4 motor order).
    pub fn motor_outputs(&self) -> [f64; 4] {
        self.motor_outputs
    }
}
