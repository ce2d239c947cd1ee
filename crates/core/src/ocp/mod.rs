//! The optimal control problem of one controller: time grid, resolved
//! configuration, and the per-tick linearisation that fills the stage-wise
//! QP ([`crate::qp::OcpQp`]) in place.

mod config;
mod cost_scaling;
mod gauss_newton;
mod grid;
mod lane_schedule;
mod linearise;
mod sens_chain;
mod stage_qp;

pub use crate::qp::QpFormulation;
pub use config::OcpConfig;
pub use cost_scaling::CostScaling;
pub use grid::TimeGrid;
pub use linearise::{linearise, LineariseWork};
pub use stage_qp::stage_qp;
