//! The example's model `lol_d` (module [`lol_d`], type `lol_d::LolD`), rendered
//! from `generated/lol_d.ir.json` by this crate's `build.rs`, with the
//! registry (`MODELS`, `MODEL_NAMES`, `visit_model`) the build crate writes.
//!
//! The runtime's model interface is re-exported: the generated module names
//! it through `super::`.

pub use lolnmpc_core::model::*;

include!(concat!(env!("OUT_DIR"), "/models.rs"));
