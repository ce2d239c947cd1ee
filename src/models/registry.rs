//! Choosing a generated model by name at run time: [`visit_model`] calls a
//! [`ModelVisitor`] with the model's type, so callers stay generic over
//! [`Model`] and adding a model needs no edit of the runtime.
//!
//! [`visit_model`]: super::visit_model

use super::Model;

/// Something done with one model, chosen by name (see [`super::visit_model`]).
pub trait ModelVisitor {
    /// What the visit returns.
    type Output;
    /// Does the work for model `M`.
    fn visit<M: Model>(self) -> Self::Output;
}
