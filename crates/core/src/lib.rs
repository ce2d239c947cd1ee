//! The embeddable lolnmpc runtime, in layers that each know only those below:
//!
//! ```text
//! linalg      dense stage kernels, CPU-feature dispatch, stage shapes
//! qp          the stage-wise QP (OcpQp) and the solver trait (OcpQpSolver):
//!             Riccati IPM, condensing + Clarabel
//! model       the Model trait a generated model implements
//! ocp         linearise a Model on the horizon into the OcpQp, in place
//! controller  RTI tick, status, fallback; generic over Model and solver
//! ```
//!
//! It knows no model: models are rendered by `lolnmpc-build` into the crate
//! that declares them. Dependencies: nalgebra and clarabel only.

pub mod controller;
pub mod linalg;
pub mod model;
pub mod ocp;
pub mod qp;
