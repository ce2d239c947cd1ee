//! A QP solver that exploits the OCP structure: a primal-dual interior-point
//! method (Mehrotra predictor-corrector) whose Newton steps are Riccati
//! recursions over the stages (the HPIPM approach; Rao, Wright & Rawlings 1998;
//! Frison & Diehl 2020), so one iteration costs `O(N (NX^3 + NX^2 NU))`
//! instead of a sparse factorisation of the whole KKT matrix.
//!
//! It reads the [`OcpQp`](crate::qp::OcpQp) as it is; [`RiccatiSolver`] holds
//! every buffer, and after [`RiccatiSolver::new`] a solve allocates nothing.

mod ipm;
mod kkt;
mod recursion;
mod rows;

pub use ipm::{RiccatiSolver, INFEASIBLE_DUAL, REDUCED_FEAS, REDUCED_GAP};
