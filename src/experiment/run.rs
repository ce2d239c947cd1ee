//! Flying a controller chosen by name: dispatch over the generated models.

use crate::controller::NmpcSettings;
use crate::models::{visit_model, Model, ModelVisitor, MODEL_NAMES};

use super::flight::{fly_reporting, FlightSpec};
use super::log::FlightLog;

struct Fly<'a, 'b> {
    spec: &'a FlightSpec<'b>,
    settings: &'a NmpcSettings,
    progress: &'a mut dyn FnMut(usize, usize),
}

impl ModelVisitor for Fly<'_, '_> {
    type Output = Result<FlightLog, String>;
    fn visit<M: Model>(self) -> Self::Output {
        fly_reporting::<M>(self.spec, self.settings, self.progress)
    }
}

/// Flies `spec` with the NMPC of the generated model named `model`.
pub fn fly_model(model: &str, spec: &FlightSpec, settings: &NmpcSettings) -> Result<FlightLog, String> {
    fly_model_reporting(model, spec, settings, &mut |_, _| {})
}

/// [`fly_model`], calling `progress(ticks done, ticks in all)` after every tick.
pub fn fly_model_reporting(
    model: &str,
    spec: &FlightSpec,
    settings: &NmpcSettings,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<FlightLog, String> {
    visit_model(model, Fly { spec, settings, progress })
        .ok_or_else(|| format!("unknown model `{model}`: expected one of {}", MODEL_NAMES.join(", ")))?
}
