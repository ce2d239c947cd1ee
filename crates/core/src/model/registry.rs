//! What a registry of generated models (`MODELS`, `MODEL_NAMES`,
//! `visit_model`, rendered by `lolnmpc-build` into the models' crate) is made
//! of: choosing a model by name at run time while callers stay generic over
//! [`Model`], so adding a model needs no runtime edit.

use super::Model;

/// Something done with one model, chosen by name (a registry's `visit_model`).
pub trait ModelVisitor {
    /// What the visit returns.
    type Output;
    /// Does the work for model `M`.
    fn visit<M: Model>(self) -> Self::Output;
}

/// A generated model's name, description and dimensions (a registry's `MODELS`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelInfo {
    /// The model's name (its module under `models`).
    pub name: &'static str,
    /// One line describing the model.
    pub description: &'static str,
    /// State dimension.
    pub nx: usize,
    /// Input dimension.
    pub nu: usize,
    /// Parameter dimension.
    pub np: usize,
    /// Stage residual dimension.
    pub ny: usize,
    /// Terminal residual dimension.
    pub nye: usize,
    /// Number of path constraints.
    pub nh: usize,
}
