//! The contract between a generated model and the code around it: where the
//! slices the simulator, the trajectories and the vehicle fill or read sit in
//! the flat reference, the measurement and the command (IR schema 3's
//! `reference`, `measurement` and `command` groups), and which parameters the
//! runtime writes. `lolnmpc-build` renders them from the IR as the
//! [`Model`](super::Model) constants [`REFERENCE`](super::Model::REFERENCE),
//! [`MEASUREMENT`](super::Model::MEASUREMENT),
//! [`COMMAND`](super::Model::COMMAND) and
//! [`DIST_TORQUE_PARAMS`](super::Model::DIST_TORQUE_PARAMS),
//! [`HOVER_PARAMS`](super::Model::HOVER_PARAMS),
//! [`RIGID_BODY_PARAMS`](super::Model::RIGID_BODY_PARAMS) and
//! [`RATE_INTEGRATOR`](super::Model::RATE_INTEGRATOR) and
//! [`TELEMETRY_STATES`](super::Model::TELEMETRY_STATES), so no offset or
//! parameter name is written by hand outside the model declaration. The
//! lengths (`NREF`, `NMEAS`, `NCMD`, `NROTORS`) are the model's too: nothing
//! here fixes a rotor count or a reference length.

use core::fmt;
use core::ops::Range;

use super::Bound;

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
    /// What the vehicle accepts of each component (infinite ends: unbounded),
    /// one per command component: the body-rate limits of the low-level controller.
    pub bounds: &'static [Bound],
}

/// The state groups the measurement's low-level telemetry sets (IR
/// `measurement.sets` of its `f_esc` and `i_rate` groups): what an estimator
/// fills in open loop when those channels are missing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TelemetryStates {
    /// The state groups set by the ESC thrusts (`f_esc`): rotor states.
    pub esc: &'static [Span],
    /// The state groups set by the rate integrator (`i_rate`).
    pub rate_integrator: &'static [Span],
}

/// A command value (`[f64; N]` for a model's `NCMD`): copied out of every
/// tick, never allocated.
pub trait CommandVector: Copy + PartialEq + fmt::Debug + Send + Sync + AsRef<[f64]> + AsMut<[f64]> + 'static {
    /// All components zero.
    const ZERO: Self;
}

impl<const N: usize> CommandVector for [f64; N] {
    const ZERO: Self = [0.0; N];
}

/// What a model lacks that a tool needs: the model's contract constants
/// carry this instead of indices, so the tool's error names both.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MissingParam {
    /// The model's name.
    pub model: &'static str,
    /// What it lacks (`parameter `mass``, `state group `z``).
    pub missing: &'static str,
}

impl fmt::Display for MissingParam {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "model `{}` has no {}", self.model, self.missing)
    }
}

/// Indices of the parameters a model's hover thrust `mass * gravity` is
/// made of (IR `params`), found by name at build time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HoverParams {
    /// `mass` (kg).
    pub mass: usize,
    /// `gravity` (m/s^2).
    pub gravity: usize,
}

/// Indices of a model's rigid-body parameters (IR `params`), found by name
/// at build time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RigidBodyParams {
    /// `inertia_x`, `inertia_y`, `inertia_z` (kg m^2).
    pub inertia: [usize; 3],
    /// `drag_x`, `drag_y`, `drag_z`, linear body drag (N s/m).
    pub drag: [usize; 3],
    /// `arm_x` (m).
    pub arm_x: usize,
    /// `arm_y` (m).
    pub arm_y: usize,
    /// `kappa`, yaw torque per thrust (m).
    pub kappa: usize,
}

/// The low-level rate integrator a model carries: its gains and its states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RateIntegrator {
    /// Indices of the parameters `ki_x`, `ki_y`, `ki_z`.
    pub gains: [usize; 3],
    /// The state group `z` (the integrator, normalised torque).
    pub states: Span,
}
