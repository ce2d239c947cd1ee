//! Every parameter of every generated model has a physical range, and every
//! declared default (the IR's, from the CasADi declaration) and every
//! shipped tuning file's value lies in it.

use lolnmpc::models::{param_range, visit_model, Model, ModelVisitor, MODEL_NAMES};

/// `(model, parameter, default)` for every parameter of the model visited.
struct Params;

impl ModelVisitor for Params {
    type Output = Vec<(&'static str, &'static str, f64)>;

    fn visit<M: Model>(self) -> Self::Output {
        M::PARAM_NAMES.iter().zip(M::PARAM_DEFAULTS).map(|(n, d)| (M::NAME, *n, *d)).collect()
    }
}

#[test]
fn every_parameter_has_a_range_holding_its_default() {
    for name in MODEL_NAMES {
        for (model, param, default) in visit_model(name, Params).unwrap() {
            let range = param_range(param).unwrap_or_else(|| panic!("{model}.{param} has no physical range"));
            assert!(range.range().contains(&default), "{model}.{param} default {default} outside {range:?}");
            assert!(range.lower <= range.upper && range.lower.is_finite() && range.upper.is_finite(), "{range:?}");
        }
    }
}

#[cfg(feature = "cli")]
#[test]
fn the_shipped_tuning_files_lie_within_the_ranges() {
    // Every shipped configuration, read through the range-checking parser.
    for config in lolnmpc::experiment::SHIPPED_CONFIGS {
        for model in ["standard", "lol"] {
            let tuning = lolnmpc::experiment::Tuning::load(config, model).unwrap();
            for (name, value) in &tuning.params {
                assert!(param_range(name).unwrap().range().contains(value), "{config}/{model}: {name} = {value}");
            }
        }
    }
}
