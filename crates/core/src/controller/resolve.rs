//! Settings resolved against a model: every name looked up, every default filled.

use crate::model::{Bound, CommandVector, Model};
use crate::ocp::{OcpConfig, TimeGrid};

use super::settings::{NmpcSettings, Substeps};
use super::NmpcError;

/// The OCP configuration of `settings` for model `M`.
pub(crate) fn resolve<M: Model>(settings: &NmpcSettings) -> Result<OcpConfig, NmpcError> {
    let grid: TimeGrid = settings.grid.clone();
    let n = grid.len();
    let substeps = match &settings.substeps {
        // A tiny slack keeps 0.08 / 0.04 at 2 despite rounding.
        Substeps::Auto => grid.intervals().iter().map(|dt| ((dt / M::MAX_SUBSTEP) * (1.0 - 1e-12)).ceil().max(1.0) as usize).collect(),
        Substeps::Uniform(c) => vec![*c; n],
        Substeps::PerInterval(c) => c.clone(),
    };
    let stage_weights = overrides("stage_weight", M::RESIDUAL_NAMES, M::RESIDUAL_WEIGHTS, &settings.stage_weights)?;
    let terminal_weights =
        overrides("terminal_weight", M::TERMINAL_RESIDUAL_NAMES, M::TERMINAL_WEIGHTS, &settings.terminal_weights)?;
    let params = overrides("param", M::PARAM_NAMES, M::PARAM_DEFAULTS, &settings.params)?;
    check_physical_params(M::PARAM_NAMES, M::PARAM_UNITS, &params)?;
    let (model_input_bounds, model_constraint_bounds) = bounds_at::<M>(&params)?;
    let input_bounds = overrides("input_bound", M::INPUT_NAMES, &model_input_bounds, &settings.input_bounds)?;

    let mut state_bounds: Vec<(usize, Bound)> = M::STATE_BOUNDS.to_vec();
    for (name, bound) in &settings.state_bounds {
        let i = index_of("state_bound", M::STATE_NAMES, name)?;
        state_bounds.retain(|(j, _)| *j != i);
        if bound.lower.is_finite() || bound.upper.is_finite() {
            state_bounds.push((i, *bound));
        }
    }
    state_bounds.sort_by_key(|(i, _)| *i);

    let mut constraint_bounds = model_constraint_bounds;
    for (row, bound) in &settings.constraint_bounds {
        match constraint_bounds.get_mut(*row) {
            Some(b) => *b = *bound,
            None => {
                return Err(NmpcError::setting(format!("constraint_bound[{row}]"), row.to_string(), format!("a row of h in 0..{}", M::NH)))
            }
        }
    }

    let mut node_state_bounds = vec![state_bounds.clone(); n + 1];
    node_state_bounds[0].clear();
    let mut stage_params = params.repeat(n + 1);
    if let Some(node) = settings.integral_relaxation {
        let integrator = M::RATE_INTEGRATOR.map_err(|missing| {
            NmpcError::setting("integral_relaxation", missing.to_string(), "a model with the rate integrator (`ki_x`, `ki_y`, `ki_z` and a state group `z`)")
        })?;
        let z = integrator.states.range();
        for k in node..=n {
            for &g in &integrator.gains {
                stage_params[k * M::NP + g] = 0.0;
            }
            node_state_bounds[k].retain(|(i, _)| !z.contains(i));
        }
    }
    let quaternion_starts = M::STATE_GROUPS.iter().filter(|g| g.name == "q" && g.len == 4).map(|g| g.start).collect();
    Ok(OcpConfig {
        nx: M::NX,
        nu: M::NU,
        np: M::NP,
        ny: M::NY,
        nye: M::NYE,
        nh: M::NH,
        substeps,
        stage_weights,
        stage_cost_scale: grid.intervals().iter().map(|&dt| settings.cost_scaling.factor(dt)).collect(),
        terminal_weights,
        input_bounds,
        node_state_bounds,
        constraint_bounds,
        params,
        stage_params,
        quaternion_starts,
        grid,
        formulation: settings.formulation,
    })
}

/// The model's input and path-constraint bounds at `params` ([`Model::bounds`]):
/// evaluated once here, at setup, so they follow `f_max`, `f_min` and the
/// collective limits the controller is built with, and the tick reads plain
/// numbers. An empty or NaN interval is an error naming the bound and the
/// parameters it comes from.
fn bounds_at<M: Model>(params: &[f64]) -> Result<(Vec<Bound>, Vec<Bound>), NmpcError> {
    let (mut lbu, mut ubu, mut lbh, mut ubh) = (vec![0.0; M::NU], vec![0.0; M::NU], vec![0.0; M::NH], vec![0.0; M::NH]);
    M::bounds(params, &mut lbu, &mut ubu, &mut lbh, &mut ubh).map_err(|e| NmpcError::setting("params", e.to_string(), format!("{} values", M::NP)))?;
    let pair = |lower: Vec<f64>, upper: Vec<f64>| lower.into_iter().zip(upper).map(|(lower, upper)| Bound { lower, upper }).collect::<Vec<_>>();
    let (inputs, rows) = (pair(lbu, ubu), pair(lbh, ubh));
    let named = M::INPUT_NAMES.iter().map(|n| format!("input_bound.{n}")).zip(&inputs);
    for (field, b) in named.chain((0..M::NH).map(|r| format!("constraint_bound[{r}]")).zip(&rows)) {
        if b.lower.is_nan() || b.upper.is_nan() || b.lower > b.upper {
            let values: Vec<String> = M::PARAM_NAMES.iter().zip(params).map(|(n, v)| format!("{n} = {v}")).collect();
            return Err(NmpcError::setting(
                field,
                format!("[{}, {}] from the parameters ({})", b.lower, b.upper, values.join(", ")),
                "lower <= upper (check f_max, f_min and the collective limits)",
            ));
        }
    }
    Ok((inputs, rows))
}

/// The hover command: collective `mass * gravity` (the model's rigid-body
/// parameters) held within `collective`, every other component zero.
pub(crate) fn hover_command<M: Model>(params: &[f64], collective: &Bound) -> Result<M::Command, NmpcError> {
    let hover = M::HOVER_PARAMS.map_err(|missing| NmpcError::setting("param", missing.to_string(), "a model with `mass` and `gravity` (the safe command's hover thrust)"))?;
    let mut command = M::Command::ZERO;
    command.as_mut()[M::COMMAND.collective.start] = (params[hover.mass] * params[hover.gravity]).clamp(collective.lower, collective.upper);
    Ok(command)
}

/// The parameters that are physical magnitudes, by name, and whether they
/// must be strictly positive (`true`) or only non-negative: a model that has
/// one of these names means the quantity the name says.
const PHYSICAL_PARAMS: &[(&str, bool)] = &[
    ("mass", true),
    ("inertia_x", true),
    ("inertia_y", true),
    ("inertia_z", true),
    ("gravity", true),
    ("f_max", true),
    ("f_min", false),
    ("collective_min", false),
    ("collective_max", true),
    ("k_mot", true),
    ("k_mot_f", true),
    ("arm_x", true),
    ("arm_y", true),
    ("drag_x", false),
    ("drag_y", false),
    ("drag_z", false),
    ("kappa", false),
];

/// Rejects a negative (or zero, where it must be positive) mass, inertia,
/// gravity, thrust, time constant, arm or drag: values the model would
/// silently fly with.
fn check_physical_params(names: &[&str], units: &[&str], params: &[f64]) -> Result<(), NmpcError> {
    for ((name, unit), &value) in names.iter().zip(units).zip(params) {
        let Some(&(_, positive)) = PHYSICAL_PARAMS.iter().find(|(n, _)| n == name) else { continue };
        if (positive && value <= 0.0) || value < 0.0 {
            let expected = if positive { "a value > 0" } else { "a value >= 0" };
            return Err(NmpcError::setting(format!("param.{name}"), format!("{value} {unit}"), expected));
        }
    }
    Ok(())
}

/// `defaults` with the named entries replaced.
fn overrides<T: Copy>(field: &str, names: &[&str], defaults: &[T], given: &[(String, T)]) -> Result<Vec<T>, NmpcError> {
    let mut values = defaults.to_vec();
    for (name, value) in given {
        values[index_of(field, names, name)?] = *value;
    }
    Ok(values)
}

/// Index of `name` in `names`, or an error naming the field and the known names.
fn index_of(field: &str, names: &[&str], name: &str) -> Result<usize, NmpcError> {
    names.iter().position(|n| *n == name).ok_or_else(|| {
        NmpcError::setting(format!("{field}.{name}"), format!("unknown name `{name}`"), format!("one of {names:?}"))
    })
}
