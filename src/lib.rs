//! lolnmpc: a build-time OCP compiler and a real-time RTI runtime for quadrotor
//! NMPC that models the low-level flight controller (LoL-NMPC).
//!
//! The embeddable core ([`controller`], [`ocp`], [`qp`], [`linalg`]: the crate
//! `lolnmpc-core`) and the paper's models ([`models`]: `lolnmpc-models`, with
//! the core's `Model` interface) build with `--no-default-features`; the
//! simulator, trajectories and experiments need the `sim` / `cli` features.

pub use lolnmpc_core::{controller, linalg, ocp, qp};
pub use lolnmpc_models as models;

#[cfg(feature = "sim")]
pub mod ident;
#[cfg(feature = "sim")]
pub mod sim;
#[cfg(feature = "sim")]
pub mod traj;

#[cfg(feature = "cli")]
pub mod cli;
#[cfg(feature = "cli")]
pub mod experiment;
#[cfg(feature = "cli")]
pub use lolnmpc_ir as ir;
#[cfg(feature = "px4")]
pub mod px4;
