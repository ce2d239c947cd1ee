//! Flatness: the full-state reference, pushed back through the rigid-body
//! dynamics (thrust along body z, gravity, linear body drag), reproduces
//! p, v, a; finite differences of its attitude reproduce its body rates;
//! hand-computed hover and tilted cases; the flat NREF layout.
#![cfg(feature = "sim")]

use lolnmpc::models::NREF;
use lolnmpc::traj::{
    flat_state, full_state_reference, generate_poly, gravity, FlatnessParams, PolyOptions,
    PolySpline, Sample, Shape, Trajectory, G,
};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

const MASS: f64 = 1.21;

fn drag() -> Vector3<f64> {
    Vector3::new(0.28, 0.35, 0.70)
}

fn spline() -> PolySpline {
    generate_poly(&Shape::Fig8Slanted.waypoints(), &PolyOptions::new(3.5)).unwrap()
}

/// The exact sample of the spline at `t` with a heading of 0.4 sin(0.5 t).
fn sample(s: &PolySpline, t: f64) -> Sample {
    let mut x = Sample::kinematic(
        t,
        s.derivative(t, 0),
        s.derivative(t, 1),
        s.derivative(t, 2),
    );
    x.jerk = Some(s.derivative(t, 3));
    x.heading = 0.4 * (0.5 * t).sin();
    x.heading_rate = 0.2 * (0.5 * t).cos();
    x
}

fn rotation(q: &nalgebra::Vector4<f64>) -> Matrix3<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]))
        .to_rotation_matrix()
        .into_inner()
}

/// Acceleration of the rigid body at velocity `v` under the reference's attitude and thrust.
fn dynamics(
    r: &Matrix3<f64>,
    thrust: f64,
    v: &Vector3<f64>,
    params: &FlatnessParams,
) -> Vector3<f64> {
    let d = Matrix3::from_diagonal(&params.body_drag);
    (r * Vector3::z() * thrust - r * d * r.transpose() * v) / params.mass + gravity()
}

#[test]
fn attitude_and_thrust_reproduce_the_acceleration() {
    let s = spline();
    for params in [
        FlatnessParams::new(MASS).unwrap(),
        FlatnessParams::new(MASS)
            .unwrap()
            .with_drag(drag())
            .unwrap(),
    ] {
        for k in 0..400 {
            let x = sample(&s, s.duration() * k as f64 / 400.0);
            let f = flat_state(&x, &params);
            let a = dynamics(&rotation(&f.q), f.thrust, &x.v, &params);
            assert!(
                (a - x.a).norm() < 1e-9 * (1.0 + x.a.norm()),
                "t {}: {a:?} vs {:?}",
                x.t,
                x.a
            );
            // Heading: body x projected on the ground points along the heading.
            let xb = rotation(&f.q) * Vector3::x();
            let yaw = xb.y.atan2(xb.x);
            assert!(
                (yaw - x.heading).abs() < 1e-9,
                "t {}: yaw {yaw} vs {}",
                x.t,
                x.heading
            );
            assert!((f.f.sum() - f.thrust).abs() < 1e-12);
        }
    }
}

#[test]
fn finite_differences_of_the_attitude_reproduce_the_body_rates() {
    let s = spline();
    let h = 1e-5;
    for params in [
        FlatnessParams::new(MASS).unwrap(),
        FlatnessParams::new(MASS)
            .unwrap()
            .with_drag(drag())
            .unwrap(),
    ] {
        for k in 1..200 {
            let t = s.duration() * k as f64 / 200.0;
            let f = flat_state(&sample(&s, t), &params);
            let (rm, rp) = (
                rotation(&flat_state(&sample(&s, t - h), &params).q),
                rotation(&flat_state(&sample(&s, t + h), &params).q),
            );
            let omega = rotation(&f.q).transpose() * (rp - rm) / (2.0 * h);
            let fd = Vector3::new(omega[(2, 1)], omega[(0, 2)], omega[(1, 0)]);
            assert!(
                (fd - f.w).norm() < 1e-5 * (1.0 + f.w.norm()),
                "t {t}: fd {fd:?} vs {:?}",
                f.w
            );
        }
    }
}

#[test]
fn integrating_the_dynamics_under_the_reference_reproduces_p_and_v() {
    let s = spline();
    let params = FlatnessParams::new(MASS)
        .unwrap()
        .with_drag(drag())
        .unwrap();
    let input = |t: f64| {
        let f = flat_state(&sample(&s, t), &params);
        (rotation(&f.q), f.thrust)
    };
    let (t0, t1, dt) = (3.0, 8.0, 1e-3);
    let x0 = sample(&s, t0);
    let (mut p, mut v) = (x0.p, x0.v);
    let mut t = t0;
    while t < t1 - 1e-12 {
        let f = |t: f64, v: &Vector3<f64>| {
            let (r, thrust) = input(t);
            dynamics(&r, thrust, v, &params)
        };
        let (k1p, k1v) = (v, f(t, &v));
        let (k2p, k2v) = (
            v + k1v * (dt / 2.0),
            f(t + dt / 2.0, &(v + k1v * (dt / 2.0))),
        );
        let (k3p, k3v) = (
            v + k2v * (dt / 2.0),
            f(t + dt / 2.0, &(v + k2v * (dt / 2.0))),
        );
        let (k4p, k4v) = (v + k3v * dt, f(t + dt, &(v + k3v * dt)));
        p += (k1p + k2p * 2.0 + k3p * 2.0 + k4p) * (dt / 6.0);
        v += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (dt / 6.0);
        t += dt;
    }
    let x1 = sample(&s, t1);
    assert!(
        (p - x1.p).norm() < 1e-6 && (v - x1.v).norm() < 1e-6,
        "p {p:?} vs {:?}, v {v:?} vs {:?}",
        x1.p,
        x1.v
    );
}

#[test]
fn hover_and_a_constant_horizontal_acceleration_by_hand() {
    let params = FlatnessParams::new(MASS).unwrap();
    let hover = flat_state(
        &Sample::kinematic(
            0.0,
            Vector3::new(1.0, 2.0, 3.0),
            Vector3::zeros(),
            Vector3::zeros(),
        ),
        &params,
    );
    assert!((hover.q - nalgebra::Vector4::new(1.0, 0.0, 0.0, 0.0)).norm() < 1e-15);
    assert!(
        hover.w.norm() < 1e-15
            && (hover.f - nalgebra::Vector4::repeat(MASS * G / 4.0)).norm() < 1e-12
    );
    // a = (g, 0, 0): thrust tilted 45 deg about +y (pitch forward in FLU), magnitude m g sqrt 2.
    let tilt = flat_state(
        &Sample::kinematic(
            0.0,
            Vector3::zeros(),
            Vector3::zeros(),
            Vector3::new(G, 0.0, 0.0),
        ),
        &params,
    );
    let half = std::f64::consts::FRAC_PI_8;
    assert!(
        (tilt.q - nalgebra::Vector4::new(half.cos(), 0.0, half.sin(), 0.0)).norm() < 1e-12,
        "{:?}",
        tilt.q
    );
    assert!((tilt.thrust - MASS * G * 2f64.sqrt()).abs() < 1e-12);
}

#[test]
fn flat_reference_vector_layout() {
    let s = spline();
    let samples = (0..=100).map(|k| sample(&s, k as f64 * 0.05)).collect();
    let traj = Trajectory::new(samples, true).unwrap();
    let params = FlatnessParams::new(MASS).unwrap();
    let t = 2.0;
    let r: [f64; NREF] = full_state_reference(&traj, t, &params);
    let f = flat_state(&traj.sample(t), &params);
    let expected: Vec<f64> =
        f.p.iter()
            .chain(f.q.iter())
            .chain(f.v.iter())
            .chain(f.w.iter())
            .chain(f.f.iter())
            .copied()
            .collect();
    assert_eq!(r.to_vec(), expected);
    assert!((r[3] * r[3] + r[4] * r[4] + r[5] * r[5] + r[6] * r[6] - 1.0).abs() < 1e-12);
}

#[test]
fn free_fall_gives_a_finite_level_reference() {
    let params = FlatnessParams::new(MASS).unwrap();
    let f = flat_state(
        &Sample::kinematic(
            0.0,
            Vector3::zeros(),
            Vector3::new(1.0, 0.0, -3.0),
            gravity(),
        ),
        &params,
    );
    assert!(f.thrust == 0.0 && f.w.norm() == 0.0, "{f:?}");
    assert!(
        (f.q - nalgebra::Vector4::new(1.0, 0.0, 0.0, 0.0)).norm() < 1e-15,
        "{:?}",
        f.q
    );
}
