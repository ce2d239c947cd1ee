//! Fixtures shared by the controller and QP tests.

pub mod closed_loop;
pub mod counting_alloc;
pub mod linear_model;
pub mod reference_solver;
