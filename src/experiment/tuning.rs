//! How each controller is tuned for the experiments, stated once so reports
//! can print it.

use crate::controller::{NmpcSettings, NmpcSettingsBuilder};
use crate::ident::parse_tuning_file;
use crate::models::{check_param, check_weight};

/// Parameter override files shipped in the repository, compiled in:
/// `(model, path relative to the repository, text)`. `lolnmpc identify`
/// writes `config/tuning/lol.toml`; add a row here for another model's file.
pub const TUNING_FILES: &[(&str, &str, &str)] =
    &[("lol", "config/tuning/lol.toml", include_str!("../../config/tuning/lol.toml"))];

/// The parameter overrides of `model`'s shipped tuning file, with the file's
/// path; `None` when it has none; an error naming the file and key when the
/// file is bad.
pub fn shipped_params(model: &str) -> Result<Option<(&'static str, Vec<(String, f64)>)>, String> {
    TUNING_FILES
        .iter()
        .find(|(name, _, _)| *name == model)
        .map(|(_, path, text)| parse_tuning_file(path, text).map(|params| (*path, params)))
        .transpose()
}

/// The paper code's integral relaxation node for lol (ki = 0 and z bounds
/// opened from this shooting node on; PARAMETERS.md section 3).
pub const LOL_INTEGRAL_RELAXATION_NODE: usize = 3;

/// lol's stage weight on the collective-thrust residual (N^-2) in the
/// experiments, instead of the declared 0.2: lol's rotor-thrust residuals
/// already weigh a collective change, and the extra 0.2 dT^2 made lol five
/// times stiffer in thrust than standard, which showed as a one-sided height
/// error. Measured with `lolnmpc fly --model lol --set w.collective=W`,
/// seed 0: poly_fig8_2.5g 0.197 / 0.119 / 0.102 m and pmm_fig8_3.5g
/// 0.413 / 0.374 / 0.363 m for W = 0.2 / 0.02 / 0.002.
pub const LOL_COLLECTIVE_WEIGHT: f64 = 0.002;

/// Stage weights of the rotor-thrust residuals `f_1..f_4` (N^-2) for every
/// controller that has them, instead of the declared 0.2.
pub const ROTOR_THRUST_WEIGHT: f64 = 0.005;
/// Stage weights of the body-rate residuals `w_x, w_y, w_z` ((rad/s)^-2),
/// instead of the declared 2.
pub const BODY_RATE_WEIGHT: f64 = 0.2;
/// lol's stage weights of the rate-command residuals `w_c_x, w_c_y, w_c_z`
/// ((rad/s)^-2), instead of the paper's 12.
pub const LOL_RATE_COMMAND_WEIGHT: f64 = 0.1;

/// The experiments' stage weight overrides of `model`, chosen per controller
/// by the same sweep (`scripts/tuning-sweep`, docs/tuning.md): lol's rate
/// command over {12, 3, 1, 0.3, 0.1, 0.03}, then the same 12 (rotor thrust,
/// body rate) points for both controllers, on cpc_fig8_3.5g,
/// pmm_fig8_slanted_3.5g and poly_fig8_3.5g (seed 0), keeping the lowest
/// mean RMSE with no crash. Position, attitude and velocity weights and
/// every terminal weight stay the paper's.
pub fn tuned_stage_weights(model: &str) -> Vec<(String, f64)> {
    let mut weights = Vec::new();
    let mut set = |names: &[&str], weight: f64| weights.extend(names.iter().map(|n| (n.to_string(), weight)));
    if matches!(model, "standard" | "lol") {
        set(&["f_1", "f_2", "f_3", "f_4"], ROTOR_THRUST_WEIGHT);
        set(&["w_x", "w_y", "w_z"], BODY_RATE_WEIGHT);
    }
    if model == "lol" {
        set(&["collective"], LOL_COLLECTIVE_WEIGHT);
        set(&["w_c_x", "w_c_y", "w_c_z"], LOL_RATE_COMMAND_WEIGHT);
    }
    weights
}

/// The body-z drag coefficient (N s/m) every controller's model flies with,
/// instead of the paper NMPC's 1.5: the plant's own body drag along z
/// (PARAMETERS.md section 1: 0.70; rotor drag has no z component). The
/// paper's x and y coefficients (0.38, 0.47) are kept: they lie within the
/// plant's body plus rotor drag (0.43-0.57, 0.50-0.64 N s/m between hover
/// and 3.5 g). Measured on the tuning cases (`scripts/tuning-sweep <model> -
/// p.drag_z=0.7`, docs/tuning.md): mean RMSE standard 0.1110 -> 0.0931 m,
/// lol 0.1394 -> 0.0642 m.
pub const MODEL_DRAG_Z: f64 = 0.70;

/// A controller as the experiments fly it: a model and its settings overrides.
#[derive(Debug, Clone, PartialEq)]
pub struct Tuning {
    /// The model's name.
    pub model: String,
    /// Integral relaxation node, if used.
    pub integral_relaxation: Option<usize>,
    /// Stage weight overrides (residual name, weight).
    pub stage_weights: Vec<(String, f64)>,
    /// Terminal weight overrides (terminal residual name, weight).
    pub terminal_weights: Vec<(String, f64)>,
    /// Parameter overrides (name, value).
    pub params: Vec<(String, f64)>,
    /// The tuning file the first parameter overrides came from, if any.
    pub params_file: Option<&'static str>,
}

impl Tuning {
    /// The documented default tuning of `model`: the paper's horizon (10 x
    /// 0.02 s, 5 x 0.04 s, 5 x 0.08 s), the paper's bounds and NMPC model
    /// parameters but for the body-z drag ([`MODEL_DRAG_Z`]), the paper's
    /// weights but for [`tuned_stage_weights`]; lol additionally uses the
    /// paper code's integral relaxation. The parameters of the model's
    /// shipped tuning file ([`TUNING_FILES`], e.g. the identified
    /// `config/tuning/lol.toml`) override the defaults.
    ///
    /// # Panics
    /// If a shipped tuning file is bad (the message names the file and key);
    /// `tests/ident_tuning_file.rs` checks that every shipped file parses.
    pub fn paper(model: &str) -> Self {
        let (params_file, mut params) = match shipped_params(model) {
            Ok(Some((file, params))) => (Some(file), params),
            Ok(None) => (None, Vec::new()),
            Err(message) => panic!("{message}"),
        };
        params.push(("drag_z".to_string(), MODEL_DRAG_Z));
        Self {
            model: model.to_string(),
            integral_relaxation: (model == "lol").then_some(LOL_INTEGRAL_RELAXATION_NODE),
            stage_weights: tuned_stage_weights(model),
            terminal_weights: Vec::new(),
            params,
            params_file,
        }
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
                Some(("w", name)) => self.stage_weights.push((name.to_string(), number)),
                Some(("we", name)) => self.terminal_weights.push((name.to_string(), number)),
                Some(("p", name)) => self.params.push((name.to_string(), number)),
                _ => return Err(format!("--set `{item}`: key must start with `w.`, `we.` or `p.`, or be `relax`")),
            }
        }
        Ok(self)
    }

    /// The controller settings of this tuning (names are checked against the
    /// model when the controller is built).
    pub fn settings(&self) -> Result<NmpcSettings, String> {
        self.builder().build().map_err(|e| format!("{}: {e}", self.model))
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
        builder
    }

    /// One line stating the tuning, for reports.
    pub fn describe(&self) -> String {
        let mut parts = vec![match self.params_file {
            Some(file) => format!(
                "paper horizon, weights (but the stage weights below, from scripts/tuning-sweep) and bounds (codegen defaults); low-level model parameters identified against the plant ({file}, `lolnmpc identify`); body-z drag set to the plant's"
            ),
            None => "paper horizon, weights (but the stage weights below, from scripts/tuning-sweep), bounds and model parameters (codegen defaults; body-z drag set to the plant's)".to_string(),
        }];
        if let Some(node) = self.integral_relaxation {
            parts.push(format!("integral relaxation from node {node}"));
        }
        for (name, weight) in &self.stage_weights {
            parts.push(format!("stage weight {name} = {weight}"));
        }
        for (name, weight) in &self.terminal_weights {
            parts.push(format!("terminal weight {name} = {weight}"));
        }
        for (name, value) in &self.params {
            parts.push(format!("param {name} = {value}"));
        }
        format!("{}: {}", self.model, parts.join("; "))
    }
}
