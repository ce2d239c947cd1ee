//! Time per call of every generated function of every generated model,
//! through the `Model` trait (slice checks included), at the golden point
//! `random 0` of `generated/<model>.golden.json`; `step_sens_x4` evaluates
//! that point in all four lanes (compare with four `step_sens` calls).
//!
//! Run: `cargo bench --bench models` (criterion prints ns per call; one
//! group per model, one benchmark per function).

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use lolnmpc::models::{visit_model, Model, ModelVisitor, MODEL_NAMES, NCMD, NROTORS};
use serde_json::Value;

/// The golden point the functions are timed at.
const POINT: &str = "random 0";

/// Field `name` of the golden point of `model`, as numbers.
fn golden_field(point: &Value, model: &str, name: &str) -> Vec<f64> {
    serde_json::from_value(point[name].clone()).unwrap_or_else(|e| panic!("{model} golden `{POINT}`.{name}: {e}"))
}

/// Registers one benchmark per function of `M`.
struct BenchModel<'a> {
    criterion: &'a mut Criterion,
}

impl ModelVisitor for BenchModel<'_> {
    type Output = ();

    fn visit<M: Model>(self) {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("generated/{}.golden.json", M::NAME));
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let golden: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let points = golden["points"].as_array().expect("points");
        let point = points.iter().find(|p| p["label"] == POINT).unwrap_or_else(|| panic!("{}: no point `{POINT}`", M::NAME));
        let field = |name: &str| golden_field(point, M::NAME, name);
        let (x, x1, u, p, xref, uref, r, meas) =
            (field("x"), field("x1"), field("u"), field("p"), field("xref"), field("uref"), field("r"), field("meas"));
        let dt = field("dt")[0];
        let (nx, nu, ny, nye, nh) = (M::NX, M::NU, M::NY, M::NYE, M::NH);
        let (mut v_nx, mut v_nu) = (vec![0.0; nx], vec![0.0; nu]);
        let (mut a, mut b) = (vec![0.0; nx * nx], vec![0.0; nx * nu]);
        let (mut y, mut jx, mut ju) = (vec![0.0; ny], vec![0.0; ny * nx], vec![0.0; ny * nu]);
        let (mut ye, mut jxe) = (vec![0.0; nye], vec![0.0; nye * nx]);
        let (mut h, mut hx, mut hu) = (vec![0.0; nh], vec![0.0; nh * nx], vec![0.0; nh * nu]);
        let (mut cmd, mut f) = (vec![0.0; NCMD], vec![0.0; NROTORS]);

        let mut group = self.criterion.benchmark_group(M::NAME);
        group.warm_up_time(Duration::from_millis(300)).measurement_time(Duration::from_secs(1)).sample_size(30);
        let x = black_box(&x[..]);
        group.bench_function("dynamics", |bench| bench.iter(|| M::dynamics(x, &u, &p, &mut v_nx).unwrap()));
        group.bench_function("step", |bench| bench.iter(|| M::step(x, &u, &p, black_box(dt), &mut v_nx).unwrap()));
        group.bench_function("step_sens", |bench| {
            bench.iter(|| M::step_sens(x, &u, &p, black_box(dt), &mut v_nx, &mut a, &mut b).unwrap())
        });
        let mut lanes = [(); 4].map(|_| (vec![0.0; nx], vec![0.0; nx * nx], vec![0.0; nx * nu]));
        group.bench_function("step_sens_x4", |bench| {
            bench.iter(|| {
                let [l0, l1, l2, l3] = &mut lanes;
                M::step_sens_x4(
                    [x; 4],
                    [&u[..]; 4],
                    [&p[..]; 4],
                    [black_box(dt); 4],
                    [&mut l0.0[..], &mut l1.0[..], &mut l2.0[..], &mut l3.0[..]],
                    [&mut l0.1[..], &mut l1.1[..], &mut l2.1[..], &mut l3.1[..]],
                    [&mut l0.2[..], &mut l1.2[..], &mut l2.2[..], &mut l3.2[..]],
                )
                .unwrap()
            })
        });
        group.bench_function("residual", |bench| bench.iter(|| M::residual(x, &u, &p, &xref, &uref, &mut y).unwrap()));
        group.bench_function("residual_jac", |bench| {
            bench.iter(|| M::residual_jac(x, &u, &p, &xref, &uref, &mut y, &mut jx, &mut ju).unwrap())
        });
        group.bench_function("terminal_residual", |bench| bench.iter(|| M::terminal_residual(x, &p, &xref, &mut ye).unwrap()));
        group.bench_function("terminal_residual_jac", |bench| {
            bench.iter(|| M::terminal_residual_jac(x, &p, &xref, &mut ye, &mut jxe).unwrap())
        });
        group.bench_function("constraints", |bench| bench.iter(|| M::constraints(x, &u, &p, &mut h).unwrap()));
        group.bench_function("constraints_jac", |bench| {
            bench.iter(|| M::constraints_jac(x, &u, &p, &mut h, &mut hx, &mut hu).unwrap())
        });
        group.bench_function("command", |bench| bench.iter(|| M::command(x, &u, &x1, &p, &mut cmd).unwrap()));
        group.bench_function("rotor_thrusts", |bench| bench.iter(|| M::rotor_thrusts(x, &u, &p, &mut f).unwrap()));
        group.bench_function("reference", |bench| bench.iter(|| M::reference(black_box(&r), &p, &mut v_nx, &mut v_nu).unwrap()));
        group.bench_function("state_from_measurement", |bench| {
            bench.iter(|| M::state_from_measurement(black_box(&meas), &p, &mut v_nx).unwrap())
        });
        group.finish();
    }
}

fn models(criterion: &mut Criterion) {
    for name in MODEL_NAMES {
        visit_model(name, BenchModel { criterion: &mut *criterion }).expect("registered model");
    }
}

criterion_group!(benches, models);
criterion_main!(benches);
