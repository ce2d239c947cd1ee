//! Calls one generated function of one model a given number of times at the
//! golden point `random 0` (the point `benches/models.rs` times), for
//! load-independent instruction counts with callgrind:
//!
//! ```text
//! cargo build --release --no-default-features --example model_calls
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/model_calls lol step_sens 1000
//! ```
//!
//! Instructions per call: the difference to the same run with 0 calls,
//! divided by the calls. `codegen/tools/casadi_c_bench.py --callgrind` counts
//! CasADi's C the same way.

use std::hint::black_box;
use std::path::Path;
use std::process::ExitCode;

use lolnmpc::models::{visit_model, Model, ModelVisitor, FUNCTION_NAMES};
use serde_json::Value;

/// Output buffers of every function, allocated once.
struct Outputs {
    x: Vec<f64>,
    u: Vec<f64>,
    a: Vec<f64>,
    b: Vec<f64>,
    y: Vec<f64>,
    jx: Vec<f64>,
    ju: Vec<f64>,
    ye: Vec<f64>,
    jxe: Vec<f64>,
    h: Vec<f64>,
    hx: Vec<f64>,
    hu: Vec<f64>,
    cmd: Vec<f64>,
    f: Vec<f64>,
    lbu: Vec<f64>,
    ubu: Vec<f64>,
    lbh: Vec<f64>,
    ubh: Vec<f64>,
}

/// Calls `function` of the visited model `calls` times.
struct Calls<'a> {
    function: &'a str,
    calls: usize,
}

impl ModelVisitor for Calls<'_> {
    type Output = Result<(), String>;

    fn visit<M: Model>(self) -> Result<(), String> {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("generated/{}.golden.json", M::NAME));
        let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let golden: Value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        let point = golden["points"]
            .as_array()
            .and_then(|points| points.iter().find(|p| p["label"] == "random 0"))
            .ok_or_else(|| format!("{}: no point `random 0`", path.display()))?;
        let field = |name: &str| -> Result<Vec<f64>, String> {
            serde_json::from_value(point[name].clone()).map_err(|e| format!("{}: `random 0`.{name}: {e}", path.display()))
        };
        let (x, x1, u, p, xref, uref, r, meas) =
            (field("x")?, field("x1")?, field("u")?, field("p")?, field("xref")?, field("uref")?, field("r")?, field("meas")?);
        let dt = field("dt")?[0];
        let (nx, nu, ny, nye, nh) = (M::NX, M::NU, M::NY, M::NYE, M::NH);
        let mut o = Outputs {
            x: vec![0.0; nx],
            u: vec![0.0; nu],
            a: vec![0.0; nx * nx],
            b: vec![0.0; nx * nu],
            y: vec![0.0; ny],
            jx: vec![0.0; ny * nx],
            ju: vec![0.0; ny * nu],
            ye: vec![0.0; nye],
            jxe: vec![0.0; nye * nx],
            h: vec![0.0; nh],
            hx: vec![0.0; nh * nx],
            hu: vec![0.0; nh * nu],
            cmd: vec![0.0; M::NCMD],
            f: vec![0.0; M::NROTORS],
            lbu: vec![0.0; nu],
            ubu: vec![0.0; nu],
            lbh: vec![0.0; nh],
            ubh: vec![0.0; nh],
        };
        let x = black_box(&x[..]);
        for _ in 0..self.calls {
            let result = match self.function {
                "dynamics" => M::dynamics(x, &u, &p, &mut o.x),
                "step" => M::step(x, &u, &p, black_box(dt), &mut o.x),
                "step_sens" => M::step_sens(x, &u, &p, black_box(dt), &mut o.x, &mut o.a, &mut o.b),
                "residual" => M::residual(x, &u, &p, &xref, &uref, &mut o.y),
                "residual_jac" => M::residual_jac(x, &u, &p, &xref, &uref, &mut o.y, &mut o.jx, &mut o.ju),
                "terminal_residual" => M::terminal_residual(x, &p, &xref, &mut o.ye),
                "terminal_residual_jac" => M::terminal_residual_jac(x, &p, &xref, &mut o.ye, &mut o.jxe),
                "constraints" => M::constraints(x, &u, &p, &mut o.h),
                "constraints_jac" => M::constraints_jac(x, &u, &p, &mut o.h, &mut o.hx, &mut o.hu),
                "command" => M::command(x, &u, &x1, &p, &mut o.cmd),
                "rotor_thrusts" => M::rotor_thrusts(x, &u, &p, &mut o.f),
                "reference" => M::reference(black_box(&r), &p, &mut o.x, &mut o.u),
                "state_from_measurement" => M::state_from_measurement(black_box(&meas), &p, &mut o.x),
                "bounds" => M::bounds(&p, &mut o.lbu, &mut o.ubu, &mut o.lbh, &mut o.ubh),
                other => unreachable!("`{other}` was checked against FUNCTION_NAMES"),
            };
            result.map_err(|e| e.to_string())?;
            black_box(&mut o);
        }
        Ok(())
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [model, function, calls] = &args[..] else {
        eprintln!("usage: model_calls <model> <function> <calls>");
        return ExitCode::FAILURE;
    };
    if !FUNCTION_NAMES.contains(&function.as_str()) {
        eprintln!("error: unknown function `{function}`; expected one of {FUNCTION_NAMES:?}");
        return ExitCode::FAILURE;
    }
    let Ok(calls) = calls.parse() else {
        eprintln!("error: <calls> must be a count, found `{calls}`");
        return ExitCode::FAILURE;
    };
    match visit_model(model, Calls { function, calls }) {
        None => {
            eprintln!("error: unknown model `{model}`; expected one of {:?}", lolnmpc::models::MODEL_NAMES);
            ExitCode::FAILURE
        }
        Some(Err(message)) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
        Some(Ok(())) => ExitCode::SUCCESS,
    }
}
