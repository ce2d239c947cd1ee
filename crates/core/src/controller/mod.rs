//! The real-time-iteration NMPC controller: one Gauss-Newton QP per tick on the
//! shifted previous plan, with documented fallbacks and no allocation per tick.
//!
//! ```text
//! tick(x, reference window, elapsed)
//!   shift the plan by `elapsed` (interpolated on the grid)   -> initial guess
//!   map references, linearise every stage (generated sensitivities) into
//!     the stage-wise QP in deltas, in place (gaps included, dx_0 = x - xbar_0)
//!   solve (the solver `S`: Riccati IPM, or condensing + Clarabel),
//!     update the plan, renormalise `q`
//!   command = M::command(x_0, u_0, x_1, p)
//! ```

mod command_bounds;
mod disturbance;
mod error;
mod nmpc;
mod plan;
mod resolve;
mod settings;
mod status;
mod tick;

pub use disturbance::{TorqueObserver, DEFAULT_TORQUE_TIME_CONSTANT_S};
pub use error::NmpcError;
pub use nmpc::Nmpc;
pub use settings::{NmpcSettings, NmpcSettingsBuilder, Substeps};
pub use status::{Failure, TickOutput, TickStats, TickStatus, TickTiming};
pub use tick::BOUND_TOLERANCE;
pub use plan::normalise_quaternions;
