//! The LoL-NMPC paper's models (`standard`, `lol`, `motor_speed`,
//! `motor_force`): one module per `generated/<model>.ir.json`, rendered by
//! `lolnmpc-build` from this crate's `build.rs`, plus the registry
//! ([`MODELS`], [`MODEL_NAMES`], [`visit_model`]) that picks one by name.
//!
//! The runtime's model interface ([`Model`], [`DimensionError`], ...) is
//! re-exported here: the generated modules name it through `super::`, and a
//! user of this crate finds the trait beside its implementations.

pub use lolnmpc_core::model::*;

#[cfg(test)]
mod emitter_ops;

include!(concat!(env!("OUT_DIR"), "/models.rs"));
