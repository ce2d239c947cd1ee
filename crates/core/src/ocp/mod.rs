//! The optimal control problem of one controller: time grid, resolved
//! configuration, the per-tick linearisation and its assembly into a QP
//! (full condensing, partial condensing or sparse).

mod assemble;
mod condense;
mod config;
mod formulation;
mod gauss_newton;
mod grid;
mod lane_schedule;
mod layout;
mod linearise;
mod sens_chain;
mod stage_data;
mod stage_qp;

pub use assemble::QpAssembler;
pub use config::OcpConfig;
pub use formulation::{CostScaling, QpFormulation};
pub use grid::TimeGrid;
pub use layout::{Block, QpLayout};
pub use linearise::{linearise, LineariseWork};
pub use stage_data::OcpData;
pub use stage_qp::{fill_stage_qp, stage_qp, with_stage_qp};
