//! Fixtures shared by the controller and QP tests.

pub mod linear_model;
