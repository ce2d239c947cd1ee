//! `step_sens_x4` evaluates `step_sens` at four points at once. Each lane
//! must give, bit for bit, the scalar `step_sens` at that lane's point: for
//! every model, both the dispatched build (AVX registers where the CPU has
//! them) and the portable one, at the golden points and at random points
//! around them, with a different point in every lane. A slice of the wrong
//! length in any lane is a `DimensionError` and writes nothing.

mod model_support;

use lolnmpc::models::{visit_model, DimensionError, Model, ModelVisitor, MODEL_NAMES};
use model_support::golden;

/// One evaluation point of `step_sens`.
#[derive(Clone)]
struct Point {
    label: String,
    x: Vec<f64>,
    u: Vec<f64>,
    p: Vec<f64>,
    dt: f64,
}

/// A small deterministic generator (xorshift64*), uniform in [-1, 1).
struct Noise(u64);

impl Noise {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
        bits as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// The golden points of `model` and, for each, three random points around
/// it (states and inputs moved by up to 30 %, parameters by up to 5 %, one
/// of the grid's substep lengths).
fn points(model: &str) -> Vec<Point> {
    let mut noise = Noise(0x9e37_79b9_7f4a_7c15);
    let mut points = Vec::new();
    for golden in &golden(model).points {
        let args = golden.arguments();
        points.push(Point { label: golden.label.clone(), x: args.x.clone(), u: args.u.clone(), p: args.p.clone(), dt: args.dt });
        for r in 0..3 {
            let mut jitter = |values: &[f64], scale: f64| -> Vec<f64> {
                values.iter().map(|v| v + scale * noise.next() * v.abs().max(1.0)).collect()
            };
            let (x, u, p) = (jitter(&args.x, 0.3), jitter(&args.u, 0.3), jitter(&args.p, 0.05));
            let dt = [0.005, 0.02, 0.04, 0.08][(r + 1) % 4];
            points.push(Point { label: format!("{} + random {r}", golden.label), x, u, p, dt });
        }
    }
    points
}

/// The bit patterns of `values` (so that NaN compares equal to itself).
fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

/// Outputs of one lane: `x_next`, `a`, `b`.
type Outputs = [Vec<f64>; 3];

fn nan_outputs<M: Model>() -> [Outputs; 4] {
    std::array::from_fn(|_| [vec![f64::NAN; M::NX], vec![f64::NAN; M::NX * M::NX], vec![f64::NAN; M::NX * M::NU]])
}

/// `step_sens` at `point`, one point at a time.
fn scalar<M: Model>(point: &Point) -> Outputs {
    let [[mut x_next, mut a, mut b], _, _, _] = nan_outputs::<M>();
    M::step_sens(&point.x, &point.u, &point.p, point.dt, &mut x_next, &mut a, &mut b).expect("golden sizes");
    [x_next, a, b]
}

/// Runs a 4-lane function on `lanes` through the `Model` method's signature.
type LaneFunction = fn([&[f64]; 4], [&[f64]; 4], [&[f64]; 4], [f64; 4], [&mut [f64]; 4], [&mut [f64]; 4], [&mut [f64]; 4]) -> Result<(), DimensionError>;

fn run_lanes<M: Model>(function: LaneFunction, lanes: [&Point; 4]) -> Result<[Outputs; 4], DimensionError> {
    let mut out = nan_outputs::<M>();
    let [o0, o1, o2, o3] = &mut out;
    let [[x0, a0, b0], [x1, a1, b1], [x2, a2, b2], [x3, a3, b3]] = [o0, o1, o2, o3];
    function(
        lanes.map(|p| &p.x[..]),
        lanes.map(|p| &p.u[..]),
        lanes.map(|p| &p.p[..]),
        lanes.map(|p| p.dt),
        [x0, x1, x2, x3],
        [a0, a1, a2, a3],
        [b0, b1, b2, b3],
    )?;
    Ok(out)
}

/// Every lane of `function` against `step_sens` at every point of `model`
/// (point `i + l` in lane `l`); returns the number of values compared.
fn check_lanes<M: Model>(function: LaneFunction, what: &str) -> usize {
    let points = points(M::NAME);
    assert!(points.len() >= 8, "{}: {} points", M::NAME, points.len());
    let expected: Vec<Outputs> = points.iter().map(scalar::<M>).collect();
    let mut compared = 0;
    for i in 0..points.len() {
        let index = |l: usize| (i + l) % points.len();
        let lanes = [0, 1, 2, 3].map(|l| &points[index(l)]);
        let found = run_lanes::<M>(function, lanes).expect("golden sizes");
        for (l, outputs) in found.iter().enumerate() {
            let point = lanes[l];
            for (name, (found, wanted)) in ["x_next", "a", "b"].iter().zip(outputs.iter().zip(&expected[index(l)])) {
                assert_eq!(bits(found), bits(wanted), "{} {what}.{name} lane {l} at `{}`", M::NAME, point.label);
                compared += found.len();
            }
        }
    }
    compared
}

struct CheckModel;

impl ModelVisitor for CheckModel {
    type Output = usize;
    fn visit<M: Model>(self) -> usize {
        check_lanes::<M>(M::step_sens_x4, "step_sens_x4")
    }
}

#[test]
fn every_lane_equals_the_scalar_step_sens_bit_for_bit() {
    #[cfg(target_arch = "x86_64")]
    println!("this CPU has AVX: {} (if not, the dispatched build is the portable one)", std::is_x86_feature_detected!("avx"));
    let mut compared = 0;
    for name in MODEL_NAMES {
        compared += visit_model(name, CheckModel).expect("a registered model");
    }
    println!("step_sens_x4: {compared} values compared");
    assert!(compared > 100_000, "only {compared} values compared");
}

/// The portable build of `step_sens_x4` of module `$m`, behind the `Model` method's signature.
macro_rules! portable_check {
    ($m:ident, $t:ident) => {{
        use lolnmpc::models::$m::{self, NP, NU, NX};
        fn run(
            x: [&[f64]; 4],
            u: [&[f64]; 4],
            p: [&[f64]; 4],
            dt: [f64; 4],
            x_next: [&mut [f64]; 4],
            a: [&mut [f64]; 4],
            b: [&mut [f64]; 4],
        ) -> Result<(), DimensionError> {
            let x = x.map(|s| <&[f64; NX]>::try_from(s).expect("x"));
            let (u, p) = (u.map(|s| <&[f64; NU]>::try_from(s).expect("u")), p.map(|s| <&[f64; NP]>::try_from(s).expect("p")));
            let x_next = x_next.map(|s| <&mut [f64; NX]>::try_from(s).expect("x_next"));
            let a = a.map(|s| <&mut [f64; NX * NX]>::try_from(s).expect("a"));
            let b = b.map(|s| <&mut [f64; NX * NU]>::try_from(s).expect("b"));
            $m::step_sens_x4_portable(x, u, p, dt, x_next, a, b);
            Ok(())
        }
        check_lanes::<$m::$t>(run, "step_sens_x4_portable")
    }};
}

#[test]
fn every_lane_of_the_portable_build_equals_the_scalar_step_sens_bit_for_bit() {
    let compared = portable_check!(lol, Lol) + portable_check!(standard, Standard) + portable_check!(motor_speed, MotorSpeed) + portable_check!(motor_force, MotorForce);
    println!("step_sens_x4_portable: {compared} values compared");
    assert!(compared > 100_000, "only {compared} values compared");
}

struct CheckLengths;

impl ModelVisitor for CheckLengths {
    type Output = ();
    fn visit<M: Model>(self) {
        let point = points(M::NAME).swap_remove(0);
        let short = Point { x: point.x[1..].to_vec(), ..point.clone() };
        let short_p = Point { p: point.p[1..].to_vec(), ..point.clone() };
        for (lane, bad, argument, expected) in [(2, &short, "x", M::NX), (3, &short_p, "p", M::NP)] {
            let mut lanes = [&point; 4];
            lanes[lane] = bad;
            let error = run_lanes::<M>(M::step_sens_x4, lanes).expect_err("a short lane");
            assert_eq!((error.argument, error.expected, error.found), (argument, expected, expected - 1), "{}: {error}", M::NAME);
            assert!(error.to_string().contains("step_sens_x4"), "{}: {error}", M::NAME);
        }
        // A short output in lane 1: nothing is written in any lane.
        let mut out = nan_outputs::<M>();
        let [o0, o1, o2, o3] = &mut out;
        let [[x0, a0, b0], [x1, a1, b1], [x2, a2, b2], [x3, a3, b3]] = [o0, o1, o2, o3];
        let lanes = [&point; 4];
        let error = M::step_sens_x4(
            lanes.map(|p| &p.x[..]),
            lanes.map(|p| &p.u[..]),
            lanes.map(|p| &p.p[..]),
            lanes.map(|p| p.dt),
            [x0, x1, x2, x3],
            [a0, &mut a1[1..], a2, a3],
            [b0, b1, b2, b3],
        )
        .expect_err("a short output");
        assert_eq!((error.argument, error.expected), ("a", M::NX * M::NX), "{}: {error}", M::NAME);
        assert!(out.iter().flatten().flatten().all(|v| v.is_nan()), "{}: an output was written", M::NAME);
    }
}

#[test]
fn a_lane_of_the_wrong_length_is_an_error_and_writes_nothing() {
    for name in MODEL_NAMES {
        visit_model(name, CheckLengths).expect("a registered model");
    }
}
