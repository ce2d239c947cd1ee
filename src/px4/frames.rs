//! The one place where PX4's frames meet the models': PX4 and MAVLink use a
//! local world frame NED (x north, y east, z down) and a body frame FRD
//! (x forward, y right, z down); the models, the simulator and the
//! trajectories use world ENU (x east, y north, z up) and body FLU (x forward,
//! y left, z up).
//!
//! Both changes of axes are rotations by pi (NED <-> ENU about the axis
//! halfway between north and east, FRD <-> FLU about the forward axis), so each
//! map is its own inverse. An attitude `q_ned_frd` (body FRD to world NED, as
//! PX4 sends it) becomes `q_enu_flu = Q_ENU_NED * q_ned_frd * Q_FRD_FLU`.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// A world vector (position, velocity, force) from NED to ENU.
pub fn ned_to_enu(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v.y, v.x, -v.z)
}

/// A world vector from ENU to NED.
pub fn enu_to_ned(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v.y, v.x, -v.z)
}

/// A body vector (body rate, specific force, magnetic field) from FRD to FLU.
pub fn frd_to_flu(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v.x, -v.y, -v.z)
}

/// A body vector from FLU to FRD.
pub fn flu_to_frd(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v.x, -v.y, -v.z)
}

/// The rotation taking NED coordinates to ENU coordinates.
fn enu_from_ned() -> UnitQuaternion<f64> {
    let h = std::f64::consts::FRAC_1_SQRT_2;
    UnitQuaternion::new_unchecked(Quaternion::new(0.0, h, h, 0.0))
}

/// The rotation taking FLU coordinates to FRD coordinates (pi about forward).
fn frd_from_flu() -> UnitQuaternion<f64> {
    UnitQuaternion::new_unchecked(Quaternion::new(0.0, 1.0, 0.0, 0.0))
}

/// PX4's attitude (body FRD to world NED) as the models' (body FLU to world ENU).
pub fn attitude_ned_frd_to_enu_flu(q_ned_frd: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    enu_from_ned() * q_ned_frd * frd_from_flu()
}

/// The models' attitude (body FLU to world ENU) as PX4's (body FRD to world NED).
pub fn attitude_enu_flu_to_ned_frd(q_enu_flu: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    enu_from_ned().inverse() * q_enu_flu * frd_from_flu().inverse()
}

/// A MAVLink quaternion `[w, x, y, z]` as a unit quaternion, or `None` when a
/// component is not finite or its norm is not within 1e-3 of one (MAVLink
/// sends unit quaternions; anything else is a corrupt or unset field).
pub fn quaternion_from_wxyz(q: [f32; 4]) -> Option<UnitQuaternion<f64>> {
    let q = Quaternion::new(q[0] as f64, q[1] as f64, q[2] as f64, q[3] as f64);
    let finite = q.coords.iter().all(|c| c.is_finite());
    (finite && (q.norm() - 1.0).abs() < 1e-3).then(|| UnitQuaternion::from_quaternion(q))
}

/// A unit quaternion as MAVLink's `[w, x, y, z]`.
pub fn quaternion_to_wxyz(q: &UnitQuaternion<f64>) -> [f32; 4] {
    [q.w as f32, q.i as f32, q.j as f32, q.k as f32]
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn pseudo_random(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed;
        move || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    #[test]
    fn vector_maps_round_trip() {
        let mut r = pseudo_random(1);
        for _ in 0..200 {
            let v = Vector3::new(r() * 50.0, r() * 50.0, r() * 50.0);
            assert_eq!(enu_to_ned(&ned_to_enu(&v)), v);
            assert_eq!(flu_to_frd(&frd_to_flu(&v)), v);
        }
    }

    #[test]
    fn attitude_maps_round_trip_and_keep_vectors_consistent() {
        let mut r = pseudo_random(2);
        for _ in 0..200 {
            let q = UnitQuaternion::from_euler_angles(r() * 3.1, r() * 1.5, r() * 3.1);
            let back = attitude_ned_frd_to_enu_flu(&attitude_enu_flu_to_ned_frd(&q));
            assert!(back.angle_to(&q) < 1e-12);
            // A body vector rotated into the world must agree in both conventions.
            let b_flu = Vector3::new(r(), r(), r());
            let world_enu = q * b_flu;
            let world_ned = attitude_enu_flu_to_ned_frd(&q) * flu_to_frd(&b_flu);
            assert!((ned_to_enu(&world_ned) - world_enu).norm() < 1e-12);
        }
    }

    #[test]
    fn px4_identity_attitude_faces_north() {
        // PX4 level with its nose north: in ENU/FLU that is a yaw of +90 deg.
        let q = attitude_ned_frd_to_enu_flu(&UnitQuaternion::identity());
        let expected = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), FRAC_PI_2);
        assert!(q.angle_to(&expected) < 1e-12);
        // Nose east in PX4 (yaw +90 deg about down) is yaw 0 in ENU.
        let east = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), FRAC_PI_2);
        assert!(attitude_ned_frd_to_enu_flu(&east).angle_to(&UnitQuaternion::identity()) < 1e-12);
    }

    #[test]
    fn a_nose_up_rate_changes_sign_between_frd_and_flu() {
        // Roll is about the shared forward axis; a nose-up pitch rate is
        // positive about FRD's y (right) and negative about FLU's y (left).
        let roll = Vector3::new(0.3, 0.0, 0.0);
        assert_eq!(frd_to_flu(&roll), roll);
        let nose_up_flu = frd_to_flu(&Vector3::new(0.0, 0.4, 0.0));
        assert_eq!(nose_up_flu, Vector3::new(0.0, -0.4, 0.0));
        let q = UnitQuaternion::from_scaled_axis(nose_up_flu * 0.1);
        assert!((q * Vector3::x()).z > 0.0, "the nose rises");
    }

    #[test]
    fn gravity_and_upward_thrust_match_the_models_conventions() {
        // Down in NED is -z in ENU, where the models put gravity.
        assert_eq!(ned_to_enu(&Vector3::new(0.0, 0.0, 9.81)), Vector3::new(0.0, 0.0, -9.81));
        // Rotor thrust is body -z in FRD and +z in FLU (the simulator's thrust axis).
        assert_eq!(frd_to_flu(&Vector3::new(0.0, 0.0, -1.0)), Vector3::z());
    }

    #[test]
    fn mavlink_quaternions_are_checked() {
        assert!(quaternion_from_wxyz([1.0, 0.0, 0.0, 0.0]).is_some());
        assert!(quaternion_from_wxyz([f32::NAN, 0.0, 0.0, 0.0]).is_none());
        assert!(quaternion_from_wxyz([0.0, 0.0, 0.0, 0.0]).is_none());
        let q = UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3);
        let back = quaternion_from_wxyz(quaternion_to_wxyz(&q)).unwrap();
        assert!(back.angle_to(&q) < 1e-6);
    }
}
