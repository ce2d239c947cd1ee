//! The vehicle state PX4 publishes (ODOMETRY: EKF2's estimate, NED / FRD), in
//! the models' frames, and the measurement vector a controller reads.

use nalgebra::{UnitQuaternion, Vector3};

use crate::models::{MEASUREMENT, NMEAS};

use super::frames::{attitude_ned_frd_to_enu_flu, frd_to_flu, ned_to_enu, quaternion_from_wxyz};

/// PX4's state estimate in world ENU / body FLU.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Px4State {
    /// When it arrived, on the bridge's clock (s).
    pub received_s: f64,
    /// PX4's sample time stamp (us, PX4's clock).
    pub sample_us: u64,
    /// Position (m, world ENU, relative to the bridge's origin).
    pub position: Vector3<f64>,
    /// Attitude, body FLU to world ENU.
    pub attitude: UnitQuaternion<f64>,
    /// Velocity (m/s, world ENU).
    pub velocity: Vector3<f64>,
    /// Body rate (rad/s, FLU).
    pub body_rate: Vector3<f64>,
}

/// The fields of an ODOMETRY message, as sent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Odometry {
    /// PX4's sample time stamp (us).
    pub time_usec: u64,
    /// Position (m, local NED).
    pub position_ned: [f32; 3],
    /// Attitude `[w, x, y, z]`, body FRD to NED.
    pub q: [f32; 4],
    /// Velocity (m/s, body FRD: PX4 v1.13 sends ODOMETRY's velocity in the child frame).
    pub velocity_frd: [f32; 3],
    /// Body rate (rad/s, FRD).
    pub rates_frd: [f32; 3],
}

impl Px4State {
    /// The state of an ODOMETRY message received at `received_s`, offset by
    /// `origin` (the world ENU position of PX4's local origin); `Err` names
    /// the first field that is not finite or not a unit quaternion.
    pub fn from_odometry(odometry: &Odometry, received_s: f64, origin: &Vector3<f64>) -> Result<Self, String> {
        let vector = |name: &str, v: [f32; 3]| {
            let v = Vector3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]));
            if v.iter().all(|c| c.is_finite()) {
                Ok(v)
            } else {
                Err(format!("ODOMETRY {name}: found {v:?}, expected finite values"))
            }
        };
        let position = ned_to_enu(&vector("x, y, z", odometry.position_ned)?) + origin;
        let q_ned_frd = quaternion_from_wxyz(odometry.q)
            .ok_or_else(|| format!("ODOMETRY q: found {:?}, expected a finite unit quaternion", odometry.q))?;
        let velocity_frd = vector("vx, vy, vz", odometry.velocity_frd)?;
        let velocity = ned_to_enu(&(q_ned_frd * velocity_frd));
        let body_rate = frd_to_flu(&vector("rollspeed, pitchspeed, yawspeed", odometry.rates_frd)?);
        Ok(Self {
            received_s,
            sample_us: odometry.time_usec,
            position,
            attitude: attitude_ned_frd_to_enu_flu(&q_ned_frd),
            velocity,
            body_rate,
        })
    }

    /// The measurement vector (see [`crate::models::NMEAS`]): PX4 v1.13 SITL
    /// publishes neither ESC RPM nor its rate integrator over MAVLink, so
    /// those channels read NaN and the estimator fills them in open loop.
    pub fn measurement(&self) -> [f64; NMEAS] {
        let (mut m, at) = ([f64::NAN; NMEAS], MEASUREMENT);
        m[at.p.range()].copy_from_slice(self.position.as_slice());
        let q = self.attitude.quaternion();
        m[at.q.range()].copy_from_slice(&[q.w, q.i, q.j, q.k]);
        m[at.v.range()].copy_from_slice(self.velocity.as_slice());
        m[at.w.range()].copy_from_slice(self.body_rate.as_slice());
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_north_flying_level_vehicle_reads_as_flying_along_enu_y() {
        // Level, nose north, 2 m/s forward, 1 m up, yawing right at 0.5 rad/s.
        let odometry = Odometry {
            time_usec: 7,
            position_ned: [3.0, 4.0, -1.0],
            q: [1.0, 0.0, 0.0, 0.0],
            velocity_frd: [2.0, 0.0, 0.0],
            rates_frd: [0.0, 0.0, 0.5],
        };
        let state = Px4State::from_odometry(&odometry, 1.5, &Vector3::new(10.0, 0.0, 0.0)).unwrap();
        assert_eq!(state.position, Vector3::new(14.0, 3.0, 1.0));
        assert!((state.velocity - Vector3::new(0.0, 2.0, 0.0)).norm() < 1e-12);
        // Yawing right (clockwise from above) is negative about FLU z.
        assert_eq!(state.body_rate, Vector3::new(0.0, 0.0, -0.5));
        let m = state.measurement();
        assert!(m[13..].iter().all(|v| v.is_nan()));
        // Nose north is a yaw of +90 deg in ENU.
        let yaw_90 = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2);
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(m[3], m[4], m[5], m[6]));
        assert!(q.angle_to(&yaw_90) < 1e-9);
    }

    #[test]
    fn corrupt_fields_are_named() {
        let mut odometry = Odometry { time_usec: 0, position_ned: [0.0; 3], q: [1.0, 0.0, 0.0, 0.0], velocity_frd: [0.0; 3], rates_frd: [0.0; 3] };
        odometry.q = [f32::NAN, 0.0, 0.0, 0.0];
        assert!(Px4State::from_odometry(&odometry, 0.0, &Vector3::zeros()).unwrap_err().contains("ODOMETRY q"));
        odometry.q = [1.0, 0.0, 0.0, 0.0];
        odometry.velocity_frd[1] = f32::INFINITY;
        assert!(Px4State::from_odometry(&odometry, 0.0, &Vector3::zeros()).unwrap_err().contains("vx, vy, vz"));
    }
}
