//! `lolnmpc model list` and `lolnmpc model eval <name>`: inspect the
//! generated models and evaluate every function at a point read from stdin.

use std::io::Read;

use serde_json::{Map, Value};

use super::CliError;
use crate::ir::SIGNATURES;
use crate::models::{evaluate, visit_model, Arguments, Model, ModelVisitor, MODELS, MODEL_NAMES, NMEAS, NREF};

/// Arguments of this subcommand.
#[derive(clap::Args, Debug)]
pub struct ModelArgs {
    #[command(subcommand)]
    command: ModelCommand,
}

#[derive(clap::Subcommand, Debug)]
enum ModelCommand {
    /// One line per generated model: name, dimensions, description.
    List,
    /// Evaluates every function of model NAME at the point on stdin and
    /// prints `{"model", "outputs": {function: {output: [dense column-major]}}}`.
    ///
    /// Stdin holds one JSON object. Required: `x` (NX numbers), `u` (NU),
    /// `dt` (a number, s). Optional: `p` (NP; default: the model's parameter
    /// defaults), `x1` (NX, the node-1 state `command` reads; default: `x`),
    /// `xref` (NX; default: `x`), `uref` (NU; default: `u`), `r` (17, the
    /// flat reference) and `meas` (20, the measurement). Without `r`
    /// (`meas`), `reference` (`state_from_measurement`) prints `null`.
    /// A point at which a function's output is not finite (a value so large
    /// that it overflows, a zero quaternion, ...) is an error naming the
    /// function, the output and the entry.
    Eval {
        /// The model's name (see `lolnmpc model list`).
        name: String,
    },
}

/// Runs the subcommand.
pub fn run(args: ModelArgs) -> Result<(), CliError> {
    match args.command {
        ModelCommand::List => {
            for model in MODELS {
                println!(
                    "{:<12} nx={:<3} nu={:<3} np={:<3} ny={:<3} nye={:<3} nh={:<3} {}",
                    model.name, model.nx, model.nu, model.np, model.ny, model.nye, model.nh, model.description
                );
            }
            Ok(())
        }
        ModelCommand::Eval { name } => {
            let mut text = String::new();
            std::io::stdin().read_to_string(&mut text)?;
            println!("{}", eval_json(&name, &text)?);
            Ok(())
        }
    }
}

/// What `lolnmpc model eval <name>` prints for the JSON point `text` (the
/// command's stdin, described in its help): every function of model `name`
/// evaluated at that point, as one JSON object. Errors name the field, what
/// was found and what was expected.
pub fn eval_json(name: &str, text: &str) -> Result<String, CliError> {
    visit_model(name, Eval { text }).ok_or_else(|| -> CliError {
        format!("unknown model `{name}` (generated models: {})", MODEL_NAMES.join(", ")).into()
    })?
}

/// Evaluates every function of a model at the point in `text`.
struct Eval<'a> {
    text: &'a str,
}

const FIELDS: &[&str] = &["x", "x1", "u", "p", "dt", "xref", "uref", "r", "meas"];

impl ModelVisitor for Eval<'_> {
    type Output = Result<String, CliError>;

    fn visit<M: Model>(self) -> Result<String, CliError> {
        let value: Value = serde_json::from_str(self.text).map_err(|e| format!("stdin: not valid JSON: {e}"))?;
        let object = value.as_object().ok_or("stdin: expected one JSON object {x, u, dt, ...}")?;
        if let Some(field) = object.keys().find(|key| !FIELDS.contains(&key.as_str())) {
            return Err(format!("stdin: unknown field `{field}` (expected: {})", FIELDS.join(", ")).into());
        }
        let x = vector(object, "x", M::NX, "NX")?.ok_or_else(|| missing("x", M::NX, "NX"))?;
        let u = vector(object, "u", M::NU, "NU")?.ok_or_else(|| missing("u", M::NU, "NU"))?;
        let dt = match object.get("dt") {
            Some(value) => value.as_f64().ok_or_else(|| format!("stdin: field `dt`: expected a number, found {value}"))?,
            None => return Err("stdin: missing field `dt` (expected a number, s)".into()),
        };
        let r = vector(object, "r", NREF, "NREF")?;
        let meas = vector(object, "meas", NMEAS, "NMEAS")?;
        let args = Arguments {
            p: vector(object, "p", M::NP, "NP")?.unwrap_or_else(|| M::PARAM_DEFAULTS.to_vec()),
            x1: vector(object, "x1", M::NX, "NX")?.unwrap_or_else(|| x.clone()),
            xref: vector(object, "xref", M::NX, "NX")?.unwrap_or_else(|| x.clone()),
            uref: vector(object, "uref", M::NU, "NU")?.unwrap_or_else(|| u.clone()),
            r: r.clone().unwrap_or_else(|| vec![0.0; NREF]),
            meas: meas.clone().unwrap_or_else(|| vec![0.0; NMEAS]),
            x,
            u,
            dt,
        };
        if let Some(attitude) = M::STATE_GROUPS.iter().find(|group| group.name == "q") {
            for (field, values) in [("x", &args.x), ("x1", &args.x1), ("xref", &args.xref)] {
                check_unit_quaternion(field, values, attitude.start)?;
            }
        }
        for (field, values) in [("r", &r), ("meas", &meas)] {
            if let Some(values) = values {
                check_unit_quaternion(field, values, LAYOUT_QUATERNION_START)?;
            }
        }
        let mut functions = Vec::new();
        for function in SIGNATURES.iter().map(|s| s.name) {
            let skipped = (function == "reference" && r.is_none()) || (function == "state_from_measurement" && meas.is_none());
            let rendered = if skipped {
                "null".to_string()
            } else {
                let outputs = evaluate::<M>(function, &args)?.ok_or_else(|| format!("{}: no function `{function}`", M::NAME))?;
                for (output, values) in &outputs {
                    if let Some((i, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                        return Err(format!(
                            "stdin: at this point `{function}` output `{output}` entry {i} is {v}; expected a point where \
                             every function is finite (a unit quaternion, values of a physical size)"
                        )
                        .into());
                    }
                }
                let fields: Vec<String> = outputs
                    .iter()
                    .map(|(output, values)| Ok(format!("\"{output}\":{}", serde_json::to_string(values)?)))
                    .collect::<Result<_, serde_json::Error>>()?;
                format!("{{{}}}", fields.join(","))
            };
            functions.push(format!("\"{function}\":{rendered}"));
        }
        Ok(format!("{{\"model\":{},\"outputs\":{{{}}}}}", serde_json::to_string(M::NAME)?, functions.join(",")))
    }
}

/// Where the attitude quaternion (w first) starts in the flat reference and
/// in the measurement (`NREF`, `NMEAS`: `p(3), q(4), ...`).
const LAYOUT_QUATERNION_START: usize = 3;

/// How far from 1 a quaternion's norm may be: the models' attitude residuals
/// and rotations assume a unit quaternion, so a point far from one (a zero
/// quaternion, a typo) evaluates to numbers that describe no attitude.
const QUATERNION_NORM_TOLERANCE: f64 = 1e-3;

/// An error naming `field` unless its quaternion at `start..start + 4` has a
/// norm within [`QUATERNION_NORM_TOLERANCE`] of 1.
fn check_unit_quaternion(field: &str, values: &[f64], start: usize) -> Result<(), CliError> {
    let q = &values[start..start + 4];
    let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    if (norm - 1.0).abs() <= QUATERNION_NORM_TOLERANCE {
        return Ok(());
    }
    Err(format!(
        "stdin: field `{field}` entries {start}..{}: the attitude quaternion {q:?} has norm {norm}; expected a unit \
         quaternion (norm within {QUATERNION_NORM_TOLERANCE} of 1, w first)",
        start + 4
    )
    .into())
}

fn missing(field: &str, size: usize, dimension: &str) -> CliError {
    format!("stdin: missing field `{field}` (expected {size} numbers, {dimension})").into()
}

/// Field `field` as exactly `size` numbers, `None` if absent.
fn vector(object: &Map<String, Value>, field: &str, size: usize, dimension: &str) -> Result<Option<Vec<f64>>, CliError> {
    let Some(value) = object.get(field) else {
        return Ok(None);
    };
    let wrong = || -> CliError { format!("stdin: field `{field}`: expected an array of {size} numbers ({dimension}), found {value}").into() };
    let items = value.as_array().ok_or_else(wrong)?;
    if items.len() != size {
        return Err(format!("stdin: field `{field}`: expected {size} numbers ({dimension}), found {}", items.len()).into());
    }
    items.iter().map(|item| item.as_f64().ok_or_else(wrong)).collect::<Result<Vec<f64>, CliError>>().map(Some)
}
