//! Controller configuration files, `config/tuning/<config>/<model>.toml`:
//! what one controller flies (weights by residual name, bounds by input and
//! state name, model parameters, the integral relaxation), parsed and
//! validated against the model's IR names, with errors naming the file, the
//! line and the key.
//!
//! ```toml
//! # provenance comments
//! model = "lol"
//! integral_relaxation = 3          # shooting node; leave out for none
//! [stage_weights]                  # by residual name
//! p_x = 100.0
//! [terminal_weights]               # by terminal residual name
//! [params]                         # by parameter name
//! drag_z = 1.5
//! [input_bounds]                   # [lower, upper] by input name
//! t_c = [0.1715, 0.8862]
//! [state_bounds]                   # [lower, upper] by state name
//! w_x = [-6.0, 6.0]
//! ```
//!
//! Anything not in the file keeps the model's declared (codegen) default.
//! Weights and parameters must lie in the ranges `--set` enforces
//! ([`WEIGHT_RANGE`], the parameters' physical ranges).

use crate::models::{check_param, check_weight, visit_model, Model, ModelVisitor, MODEL_NAMES, WEIGHT_RANGE};

/// The names and declared defaults of a generated model, for validation and
/// for reports.
#[derive(Debug, Clone, Copy)]
pub struct ModelNames {
    /// The model's name.
    pub name: &'static str,
    /// Stage residual names and their declared weights.
    pub residuals: &'static [&'static str],
    /// Declared stage weights.
    pub residual_weights: &'static [f64],
    /// Terminal residual names.
    pub terminal: &'static [&'static str],
    /// Declared terminal weights.
    pub terminal_weights: &'static [f64],
    /// Parameter names.
    pub params: &'static [&'static str],
    /// Declared parameter values.
    pub param_defaults: &'static [f64],
    /// Input names.
    pub inputs: &'static [&'static str],
    /// State names.
    pub states: &'static [&'static str],
}

struct Names;

impl ModelVisitor for Names {
    type Output = ModelNames;
    fn visit<M: Model>(self) -> ModelNames {
        ModelNames::of_model::<M>()
    }
}

impl ModelNames {
    /// The names of model type `M`, registered or not (a user's own model).
    pub fn of_model<M: Model>() -> Self {
        ModelNames {
            name: M::NAME,
            residuals: M::RESIDUAL_NAMES,
            residual_weights: M::RESIDUAL_WEIGHTS,
            terminal: M::TERMINAL_RESIDUAL_NAMES,
            terminal_weights: M::TERMINAL_WEIGHTS,
            params: M::PARAM_NAMES,
            param_defaults: M::PARAM_DEFAULTS,
            inputs: M::INPUT_NAMES,
            states: M::STATE_NAMES,
        }
    }

    /// The names of the generated model `model`, or an error listing the models.
    pub fn of(model: &str) -> Result<Self, String> {
        visit_model(model, Names)
            .ok_or_else(|| format!("unknown model `{model}`: expected one of {}", MODEL_NAMES.join(", ")))
    }

    /// The declared value of parameter `name`, if the model has it.
    pub fn param_default(&self, name: &str) -> Option<f64> {
        self.params.iter().position(|p| *p == name).map(|i| self.param_defaults[i])
    }
}

/// A parsed configuration file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ConfigFile {
    /// The leading comment lines (without `# `): where the file came from.
    pub header: Vec<String>,
    /// Integral relaxation node, if any.
    pub integral_relaxation: Option<usize>,
    /// Stage weights (residual name, weight).
    pub stage_weights: Vec<(String, f64)>,
    /// Terminal weights (terminal residual name, weight).
    pub terminal_weights: Vec<(String, f64)>,
    /// Parameters (name, value).
    pub params: Vec<(String, f64)>,
    /// Input bounds (name, lower, upper).
    pub input_bounds: Vec<(String, f64, f64)>,
    /// State bounds (name, lower, upper).
    pub state_bounds: Vec<(String, f64, f64)>,
}

/// The tables a configuration file may have, with what names their keys must be.
const TABLES: [&str; 5] = ["stage_weights", "terminal_weights", "params", "input_bounds", "state_bounds"];

/// Parses the configuration file `file` (its text `text`) of `model`.
pub fn parse_config_file(file: &str, text: &str, model: &ModelNames) -> Result<ConfigFile, String> {
    let table: toml::Table = text.parse().map_err(|e| format!("{file}: not valid TOML: {e}"))?;
    let at = |section: Option<&str>, key: &str| format!("{file}:{}", line_of(text, section, key));
    let mut config = ConfigFile { header: header_of(text), ..Default::default() };
    match table.get("model") {
        Some(toml::Value::String(name)) if name == model.name => {}
        Some(other) => {
            return Err(format!("{}: model = {other}: expected \"{}\" (the file is read for that model)", at(None, "model"), model.name))
        }
        None => return Err(format!("{file}: missing key `model` (expected model = \"{}\")", model.name)),
    }
    for (key, value) in &table {
        match key.as_str() {
            "model" => {}
            "integral_relaxation" => {
                let node = value
                    .as_integer()
                    .filter(|n| *n >= 0)
                    .ok_or_else(|| format!("{}: integral_relaxation = {value}: expected a shooting node >= 0", at(None, key)))?;
                config.integral_relaxation = Some(node as usize);
            }
            section if TABLES.contains(&section) => {
                let entries = value
                    .as_table()
                    .ok_or_else(|| format!("{}: `{section}` must be a table [{section}], found {}", at(None, key), value.type_str()))?;
                for (name, value) in entries {
                    let here = at(Some(section), name);
                    let (names, what) = match section {
                        "stage_weights" => (model.residuals, "a residual"),
                        "terminal_weights" => (model.terminal, "a terminal residual"),
                        "params" => (model.params, "a parameter"),
                        "input_bounds" => (model.inputs, "an input"),
                        _ => (model.states, "a state"),
                    };
                    if !names.contains(&name.as_str()) {
                        return Err(format!(
                            "{here}: {section}.{name}: `{name}` is not {what} of {} (expected one of {})",
                            model.name,
                            names.join(", ")
                        ));
                    }
                    match section {
                        "stage_weights" | "terminal_weights" => {
                            let weight = number(value).filter(|w| check_weight(name, *w).is_ok()).ok_or_else(|| {
                                format!(
                                    "{here}: {section}.{name} = {value}: expected a weight in [{}, {}]",
                                    WEIGHT_RANGE.start(),
                                    WEIGHT_RANGE.end()
                                )
                            })?;
                            let list = if section == "stage_weights" { &mut config.stage_weights } else { &mut config.terminal_weights };
                            list.push((name.clone(), weight));
                        }
                        "params" => {
                            let v = number(value)
                                .ok_or_else(|| format!("{here}: params.{name} = {value}: expected a finite number"))?;
                            check_param(name, v).map_err(|e| format!("{here}: params.{e}"))?;
                            config.params.push((name.clone(), v));
                        }
                        _ => {
                            let bound = value
                                .as_array()
                                .filter(|a| a.len() == 2)
                                .and_then(|a| Some((bound_end(&a[0])?, bound_end(&a[1])?)))
                                .filter(|(lo, hi)| lo <= hi)
                                .ok_or_else(|| {
                                    format!("{here}: {section}.{name} = {value}: expected [lower, upper] with lower <= upper (numbers, or \"-inf\" / \"inf\")")
                                })?;
                            let list = if section == "input_bounds" { &mut config.input_bounds } else { &mut config.state_bounds };
                            list.push((name.clone(), bound.0, bound.1));
                        }
                    }
                }
            }
            other => {
                return Err(format!(
                    "{}: unknown key `{other}` (expected model, integral_relaxation, or the tables [{}])",
                    at(None, other),
                    TABLES.join("], [")
                ))
            }
        }
    }
    Ok(config)
}

/// A finite TOML number (integer or float).
fn number(value: &toml::Value) -> Option<f64> {
    let v = match value {
        toml::Value::Float(v) => *v,
        toml::Value::Integer(v) => *v as f64,
        _ => return None,
    };
    v.is_finite().then_some(v)
}

/// A bound's end: a finite number or the strings `"-inf"` / `"inf"`.
fn bound_end(value: &toml::Value) -> Option<f64> {
    match value.as_str() {
        Some("inf") => Some(f64::INFINITY),
        Some("-inf") => Some(f64::NEG_INFINITY),
        _ => number(value),
    }
}

/// The leading `#` comment lines of `text`.
fn header_of(text: &str) -> Vec<String> {
    text.lines()
        .take_while(|l| l.trim_start().starts_with('#'))
        .map(|l| l.trim_start().trim_start_matches('#').trim().to_string())
        .collect()
}

/// The 1-based line where `key` is set in table `section` (top level for
/// `None`), or the line of the section header; 0 if neither is found.
fn line_of(text: &str, section: Option<&str>, key: &str) -> usize {
    let mut current: Option<String> = None;
    let mut header_line = 0;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if let Some(name) = line.strip_prefix('[').and_then(|l| l.split(']').next()) {
            current = Some(name.trim().to_string());
            if Some(name.trim()) == section {
                header_line = i + 1;
            }
            if section.is_none() && name.trim() == key {
                return i + 1;
            }
            continue;
        }
        let in_section = current.as_deref() == section;
        let sets_key = line
            .strip_prefix(key)
            .is_some_and(|rest| rest.trim_start().starts_with('='));
        if in_section && sets_key {
            return i + 1;
        }
    }
    header_line
}

/// Renders a configuration file: `header` lines as `# ` comments, then every field.
pub fn render_config_file(header: &[String], model: &str, config: &ConfigFile) -> String {
    let mut text: String = header.iter().map(|line| format!("# {line}\n")).collect();
    text.push_str(&format!("\nmodel = \"{model}\"\n"));
    if let Some(node) = config.integral_relaxation {
        text.push_str(&format!("integral_relaxation = {node}\n"));
    }
    let scalars = [
        ("stage_weights", &config.stage_weights),
        ("terminal_weights", &config.terminal_weights),
        ("params", &config.params),
    ];
    for (section, list) in scalars {
        text.push_str(&format!("\n[{section}]\n"));
        for (name, value) in list {
            text.push_str(&format!("{name} = {}\n", toml_number(*value)));
        }
    }
    for (section, list) in [("input_bounds", &config.input_bounds), ("state_bounds", &config.state_bounds)] {
        text.push_str(&format!("\n[{section}]\n"));
        for (name, lower, upper) in list {
            text.push_str(&format!("{name} = [{}, {}]\n", toml_end(*lower), toml_end(*upper)));
        }
    }
    text
}

/// A number as TOML reads it back exactly (always with a decimal point or exponent).
fn toml_number(v: f64) -> String {
    let text = format!("{v:?}");
    if text.contains(['.', 'e', 'E']) { text } else { format!("{text}.0") }
}

fn toml_end(v: f64) -> String {
    match v {
        f64::INFINITY => "\"inf\"".to_string(),
        f64::NEG_INFINITY => "\"-inf\"".to_string(),
        v => toml_number(v),
    }
}
