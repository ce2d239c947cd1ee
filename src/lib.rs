//! lolnmpc: a build-time OCP compiler and a real-time RTI runtime for quadrotor
//! NMPC that models the low-level flight controller (LoL-NMPC).
//!
//! The embeddable core ([`models`], [`ocp`], [`qp`], [`controller`]) builds with
//! `--no-default-features`; the simulator, trajectories and experiments need the
//! `sim` / `cli` features.

pub mod controller;
pub mod models;
pub mod ocp;
pub mod qp;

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
pub mod ir;
#[cfg(feature = "px4")]
pub mod px4;
