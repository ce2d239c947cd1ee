//! Flying a controller chosen by name: dispatch over the generated models.

use crate::controller::NmpcSettings;
use crate::models::{visit_model, Model, ModelVisitor, MODEL_NAMES};

use super::flight::{fly, FlightSpec};
use super::log::FlightLog;

struct Fly<'a, 'b> {
    spec: &'a FlightSpec<'b>,
    settings: &'a NmpcSettings,
}

impl ModelVisitor for Fly<'_, '_> {
    type Output = Result<FlightLog, String>;
    fn visit<M: Model>(self) -> Self::Output {
        fly::<M>(self.spec, self.settings)
    }
}

/// Flies `spec` with the NMPC of the generated model named `model`.
pub fn fly_model(model: &str, spec: &FlightSpec, settings: &NmpcSettings) -> Result<FlightLog, String> {
    visit_model(model, Fly { spec, settings })
        .ok_or_else(|| format!("unknown model `{model}`: expected one of {}", MODEL_NAMES.join(", ")))?
}
