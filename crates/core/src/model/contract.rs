//! The contract between a generated model and the code around it: where the
//! slices the simulator, the trajectories and the vehicle fill or read sit in
//! the flat reference, the measurement and the command (IR schema 3's
//! `reference`, `measurement` and `command` groups), and which parameters the
//! runtime writes. `lolnmpc-build` renders them from the IR as the
//! [`Model`](super::Model) constants [`REFERENCE`](super::Model::REFERENCE),
//! [`MEASUREMENT`](super::Model::MEASUREMENT),
//! [`COMMAND`](super::Model::COMMAND) and
//! [`DIST_TORQUE_PARAMS`](super::Model::DIST_TORQUE_PARAMS), so no offset or
//! parameter name is written by hand outside the model declaration.

use core::ops::Range;

use super::{Bound, NCMD};

/// The contiguous slice `start..start + len` of a flat vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Span {
    /// Index of its first component.
    pub start: usize,
    /// Number of components.
    pub len: usize,
}

impl Span {
    /// The slice as an index range.
    pub const fn range(self) -> Range<usize> {
        self.start..self.start + self.len
    }
}

/// The groups of the flat reference [`Model::reference`](super::Model::reference)
/// reads, by the role a trajectory fills them in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReferenceLayout {
    /// Position (m, world).
    pub p: Span,
    /// Attitude quaternion, `w` first.
    pub q: Span,
    /// Velocity (m/s, world).
    pub v: Span,
    /// Body rates (rad/s).
    pub w: Span,
    /// Rotor thrusts (N, declared rotor order).
    pub f: Span,
}

/// The groups of the measurement
/// [`Model::state_from_measurement`](super::Model::state_from_measurement)
/// reads, by the role the vehicle fills them in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MeasurementLayout {
    /// Position (m, world).
    pub p: Span,
    /// Attitude quaternion, `w` first.
    pub q: Span,
    /// Velocity (m/s, world).
    pub v: Span,
    /// Body rates (rad/s).
    pub w: Span,
    /// Rotor thrusts estimated from the ESC RPM telemetry (N).
    pub f_esc: Span,
    /// The low-level rate controller's integrator (normalised torque).
    pub i_rate: Span,
}

/// The groups of the command [`Model::command`](super::Model::command)
/// writes and the range the vehicle accepts of each component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandLayout {
    /// Collective thrust (N).
    pub collective: Span,
    /// Body-rate command (rad/s).
    pub w_c: Span,
    /// What the vehicle accepts of each component (infinite ends: unbounded):
    /// the body-rate limits of the low-level controller.
    pub bounds: [Bound; NCMD],
}
