//! The integrators `step` and `step_sens` dispatch at run time to an AVX
//! build of their body on x86-64 CPUs that have it (`build/view.rs`,
//! `AVX_VARIANT`). Whichever variant runs must give, bit for bit, the values
//! of the baseline build `*_portable`, at every golden point of every model;
//! `models_golden.rs` checks the dispatched variant against CasADi, so this
//! covers the other one.

mod model_support;

use model_support::golden;

/// Compares `step` / `step_sens` with their `_portable` builds for module `$m`.
macro_rules! check_model {
    ($m:ident) => {{
        use lolnmpc::models::$m::{self, NP, NU, NX};
        let mut compared = 0usize;
        for point in &golden(stringify!($m)).points {
            let args = point.arguments();
            let x = <&[f64; NX]>::try_from(&args.x[..]).expect("x length");
            let u = <&[f64; NU]>::try_from(&args.u[..]).expect("u length");
            let p = <&[f64; NP]>::try_from(&args.p[..]).expect("p length");
            let (mut x_next, mut x_next_portable) = ([f64::NAN; NX], [f64::NAN; NX]);
            $m::step(x, u, p, args.dt, &mut x_next);
            $m::step_portable(x, u, p, args.dt, &mut x_next_portable);
            assert_eq!(bits(&x_next), bits(&x_next_portable), "{}::step at `{}`", stringify!($m), point.label);
            let (mut a, mut a_portable) = ([f64::NAN; NX * NX], [f64::NAN; NX * NX]);
            let (mut b, mut b_portable) = ([f64::NAN; NX * NU], [f64::NAN; NX * NU]);
            $m::step_sens(x, u, p, args.dt, &mut x_next, &mut a, &mut b);
            $m::step_sens_portable(x, u, p, args.dt, &mut x_next_portable, &mut a_portable, &mut b_portable);
            let at = |output: &str| format!("{}::step_sens.{output} at `{}`", stringify!($m), point.label);
            assert_eq!(bits(&x_next), bits(&x_next_portable), "{}", at("x_next"));
            assert_eq!(bits(&a), bits(&a_portable), "{}", at("a"));
            assert_eq!(bits(&b), bits(&b_portable), "{}", at("b"));
            compared += 2 * NX + NX * NX + NX * NU;
        }
        compared
    }};
}

/// The bit patterns of `values` (so that NaN compares equal to itself).
fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn dispatched_integrators_equal_their_portable_builds_bit_for_bit() {
    #[cfg(target_arch = "x86_64")]
    println!("this CPU has AVX: {} (if not, both sides are the portable build)", std::is_x86_feature_detected!("avx"));
    let compared = check_model!(lol) + check_model!(standard) + check_model!(motor_speed) + check_model!(motor_force);
    assert!(compared > 10_000, "only {compared} values compared");
}
