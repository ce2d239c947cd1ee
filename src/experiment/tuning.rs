//! What each controller flies in the experiments: a configuration file per
//! controller (`config/tuning/<config>/<model>.toml`, [`super::config_file`]),
//! loaded into a [`Tuning`] that builds the controller settings and states
//! itself in reports.
//!
//! The shipped configurations: `paper` (both controllers as the paper's code
//! configures them), `tuned` (written by `lolnmpc tune` on the paper's
//! vehicle, a noise-free state) and `tuned_ekf2` (the same protocol on
//! `config/vehicle/paper_ekf2.toml`, the state PX4's EKF2 hands the NMPC;
//! docs/tuning.md).

use std::path::{Path, PathBuf};

use crate::controller::{NmpcSettings, NmpcSettingsBuilder};
use crate::models::{check_param, check_weight, Model};

use super::config_file::{parse_config_file, ConfigFile, ModelNames};

/// The shipped configurations, in the order reports print them.
pub const SHIPPED_CONFIGS: [&str; 3] = ["paper", "tuned", "tuned_ekf2"];

/// The folder of configuration `config`: `config/tuning/<config>` of this
/// repository for a plain name (`paper`, `tuned`), else `config` as a path.
pub fn config_dir(config: &str) -> PathBuf {
    if config.contains(['/', '\\']) || config.starts_with('.') {
        PathBuf::from(config)
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("config/tuning").join(config)
    }
}

/// `path` relative to the repository when it lies inside it, for messages.
fn shown(path: &Path) -> String {
    path.strip_prefix(env!("CARGO_MANIFEST_DIR")).unwrap_or(path).display().to_string()
}

/// A controller as the experiments fly it: a model and its settings overrides.
#[derive(Debug, Clone, PartialEq)]
pub struct Tuning {
    /// The model's name.
    pub model: String,
    /// The configuration it came from (`paper`, `tuned` or a folder).
    pub config: String,
    /// The configuration file read (relative to the repository when inside
    /// it), or why there was none.
    pub source: String,
    /// The file's header comments (its provenance).
    pub header: Vec<String>,
    /// Integral relaxation node, if used.
    pub integral_relaxation: Option<usize>,
    /// Stage weight overrides (residual name, weight).
    pub stage_weights: Vec<(String, f64)>,
    /// Terminal weight overrides (terminal residual name, weight).
    pub terminal_weights: Vec<(String, f64)>,
    /// Parameter overrides (name, value).
    pub params: Vec<(String, f64)>,
    /// Input bound overrides (name, lower, upper).
    pub input_bounds: Vec<(String, f64, f64)>,
    /// State bound overrides (name, lower, upper).
    pub state_bounds: Vec<(String, f64, f64)>,
}

impl Tuning {
    /// `model` as configuration `config` has it: the file
    /// `<config_dir(config)>/<model>.toml`, parsed and checked against the
    /// model's names. A configuration folder without a file for `model`
    /// gives the model's declared defaults (and says so in [`Self::describe`]);
    /// a missing folder or a bad file is an error naming it.
    pub fn load(config: &str, model: &str) -> Result<Self, String> {
        Self::load_names(config, ModelNames::of(model)?)
    }

    /// [`Tuning::load`] for model type `M`, which need not be one of the
    /// registered models: a user's own model reads `<config>/<M::NAME>.toml`.
    pub fn load_for<M: Model>(config: &str) -> Result<Self, String> {
        Self::load_names(config, ModelNames::of_model::<M>())
    }

    fn load_names(config: &str, names: ModelNames) -> Result<Self, String> {
        let model = names.name;
        let dir = config_dir(config);
        if !dir.is_dir() {
            return Err(format!(
                "configuration `{config}`: no folder {} (expected {} or a folder of <model>.toml files)",
                shown(&dir),
                SHIPPED_CONFIGS.join(", ")
            ));
        }
        let path = dir.join(format!("{model}.toml"));
        let file = shown(&path);
        let parsed = if path.exists() {
            let text = std::fs::read_to_string(&path).map_err(|e| format!("{file}: {e}"))?;
            parse_config_file(&file, &text, &names)?
        } else {
            ConfigFile { header: vec![format!("no {file}: the model's declared (codegen) defaults")], ..Default::default() }
        };
        Ok(Self::from_file(config, model, file, parsed))
    }

    /// A tuning from a parsed configuration file.
    pub fn from_file(config: &str, model: &str, source: String, file: ConfigFile) -> Self {
        Self {
            model: model.to_string(),
            config: config.to_string(),
            source,
            header: file.header,
            integral_relaxation: file.integral_relaxation,
            stage_weights: file.stage_weights,
            terminal_weights: file.terminal_weights,
            params: file.params,
            input_bounds: file.input_bounds,
            state_bounds: file.state_bounds,
        }
    }

    /// This tuning as a configuration file (with the given header).
    pub fn to_file(&self, header: Vec<String>) -> ConfigFile {
        ConfigFile {
            header,
            integral_relaxation: self.integral_relaxation,
            stage_weights: self.stage_weights.clone(),
            terminal_weights: self.terminal_weights.clone(),
            params: self.params.clone(),
            input_bounds: self.input_bounds.clone(),
            state_bounds: self.state_bounds.clone(),
        }
    }

    /// Sets stage weight `name` (replacing an earlier value).
    pub fn set_stage_weight(&mut self, name: &str, weight: f64) {
        set(&mut self.stage_weights, name, weight);
    }

    /// The stage weight of `name` this tuning flies: its own, else the model's declared one.
    pub fn stage_weight(&self, name: &str) -> Result<f64, String> {
        if let Some((_, w)) = self.stage_weights.iter().rev().find(|(n, _)| n == name) {
            return Ok(*w);
        }
        let names = ModelNames::of(&self.model)?;
        names
            .residuals
            .iter()
            .position(|r| *r == name)
            .map(|i| names.residual_weights[i])
            .ok_or_else(|| format!("{}: no residual `{name}`", self.model))
    }

    /// Parses `name=value` overrides: `w.<residual>=<weight>` for a stage
    /// weight, `we.<residual>=<weight>` for a terminal weight,
    /// `p.<param>=<value>` for a parameter, `relax=<node|off>`. Weights must
    /// lie in [`crate::models::WEIGHT_RANGE`], parameters in their physical
    /// range ([`crate::models::param_range`]).
    pub fn with_overrides(mut self, overrides: &[String]) -> Result<Self, String> {
        for item in overrides {
            let (key, value) = item
                .split_once('=')
                .ok_or_else(|| format!("--set `{item}`: expected w.<residual>=<weight>, we.<residual>=<weight>, p.<param>=<value> or relax=<node|off>"))?;
            if key == "relax" {
                self.integral_relaxation = if value == "off" {
                    None
                } else {
                    Some(value.parse().map_err(|_| format!("--set `{item}`: relax expects a node index or `off`"))?)
                };
                continue;
            }
            let number: f64 = value.parse().map_err(|_| format!("--set `{item}`: `{value}` is not a number"))?;
            let in_range = match key.split_once('.') {
                Some(("w" | "we", name)) => check_weight(name, number),
                Some(("p", name)) => check_param(name, number),
                _ => Ok(()),
            };
            in_range.map_err(|e| format!("--set `{item}`: {e}"))?;
            match key.split_once('.') {
                Some(("w", name)) => set(&mut self.stage_weights, name, number),
                Some(("we", name)) => set(&mut self.terminal_weights, name, number),
                Some(("p", name)) => set(&mut self.params, name, number),
                _ => return Err(format!("--set `{item}`: key must start with `w.`, `we.` or `p.`, or be `relax`")),
            }
        }
        Ok(self)
    }

    /// The controller settings of this tuning (names are checked against the
    /// model when the controller is built).
    pub fn settings(&self) -> Result<NmpcSettings, String> {
        self.builder().build().map_err(|e| format!("{} ({}): {e}", self.model, self.source))
    }

    /// A settings builder holding this tuning, for callers that change more
    /// (grid, formulation, solver) before building.
    pub fn builder(&self) -> NmpcSettingsBuilder {
        let mut builder: NmpcSettingsBuilder = NmpcSettings::builder();
        if let Some(node) = self.integral_relaxation {
            builder = builder.integral_relaxation(node);
        }
        for (name, weight) in &self.stage_weights {
            builder = builder.stage_weight(name, *weight);
        }
        for (name, weight) in &self.terminal_weights {
            builder = builder.terminal_weight(name, *weight);
        }
        for (name, value) in &self.params {
            builder = builder.param(name, *value);
        }
        for (name, lower, upper) in &self.input_bounds {
            builder = builder.input_bound(name, *lower, *upper);
        }
        for (name, lower, upper) in &self.state_bounds {
            builder = builder.state_bound(name, *lower, *upper);
        }
        builder
    }

    /// One line stating the tuning, for reports: the configuration, its file
    /// and provenance, and every value that differs from the model's
    /// declared (codegen) defaults.
    pub fn describe(&self) -> String {
        let mut parts = vec![format!("configuration `{}` ({})", self.config, self.source)];
        if let Some(first) = self.header.first() {
            parts.push(first.trim_end_matches('.').to_string());
        }
        parts.push(match self.integral_relaxation {
            Some(node) => format!("integral relaxation from node {node}"),
            None => "no integral relaxation".to_string(),
        });
        let names = ModelNames::of(&self.model).ok();
        let declared = |list: &[&str], values: &[f64], name: &str| list.iter().position(|n| *n == name).map(|i| values[i]);
        let mut changed = Vec::new();
        for (name, weight) in &self.stage_weights {
            if names.and_then(|n| declared(n.residuals, n.residual_weights, name)) != Some(*weight) {
                changed.push(format!("stage weight {name} = {weight}"));
            }
        }
        for (name, weight) in &self.terminal_weights {
            if names.and_then(|n| declared(n.terminal, n.terminal_weights, name)) != Some(*weight) {
                changed.push(format!("terminal weight {name} = {weight}"));
            }
        }
        for (name, value) in &self.params {
            if names.and_then(|n| n.param_default(name)) != Some(*value) {
                changed.push(format!("param {name} = {value}"));
            }
        }
        if changed.is_empty() {
            parts.push("weights and parameters as declared in codegen".to_string());
        } else {
            parts.push(format!("differs from codegen's declared values in: {}", changed.join(", ")));
        }
        format!("{}: {}", self.model, parts.join("; "))
    }
}

/// Sets `name` to `value` in `list`, replacing an earlier entry.
fn set(list: &mut Vec<(String, f64)>, name: &str, value: f64) {
    match list.iter_mut().find(|(n, _)| n == name) {
        Some(entry) => entry.1 = value,
        None => list.push((name.to_string(), value)),
    }
}
