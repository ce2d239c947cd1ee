//! The IR data model: one struct per object of `docs/ir-schema.md`.

use super::op::{BinaryOp, UnaryOp};

/// The schema version this build reads.
pub const SCHEMA_VERSION: u64 = 3;

/// The command that regenerates `generated/` (run from the repository root,
/// see the README).
pub const REGENERATE_COMMAND: &str = "python -m lolnmpc_codegen";

/// One model's IR (`generated/<model>.ir.json`), validated.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelIr {
    /// Always [`SCHEMA_VERSION`] once loaded.
    pub schema_version: u64,
    /// `lolnmpc_codegen <version>`.
    pub generator: String,
    /// The CasADi version that generated the file.
    pub casadi_version: String,
    /// sha256 (hex) over the codegen sources.
    pub source_hash: String,
    /// The model's name, a Rust identifier.
    pub model: String,
    /// One line describing the model.
    pub description: String,
    /// Dimensions.
    pub dims: Dims,
    /// State components, in order.
    pub states: Vec<Quantity>,
    /// Named contiguous state groups.
    pub state_groups: Vec<GroupIr>,
    /// Input components, in order.
    pub inputs: Vec<Quantity>,
    /// Named contiguous input groups, tiling the inputs.
    pub input_groups: Vec<GroupIr>,
    /// Runtime parameters with their defaults (a parameter's index is its position).
    pub params: Vec<Param>,
    /// Stage residual components and default weights.
    pub residual: Vec<ResidualComponent>,
    /// Named contiguous row groups of the stage residual (`p`, `att`, ...), tiling it.
    pub residual_groups: Vec<GroupIr>,
    /// Terminal residual components and default weights.
    pub terminal_residual: Vec<ResidualComponent>,
    /// Named contiguous row groups of the terminal residual, tiling it.
    pub terminal_residual_groups: Vec<GroupIr>,
    /// Bounded states (input and path-constraint bounds are the `bounds`
    /// function of the parameters).
    pub state_bounds: Vec<StateBoundIr>,
    /// The flat reference `r` the `reference` function reads.
    pub reference: ReferenceIr,
    /// The measurement vector `meas` the `state_from_measurement` function reads.
    pub measurement: MeasurementIr,
    /// The command vector the `command` function writes.
    pub command: CommandIr,
    /// Longest stable RK4 substep (s).
    pub max_substep: f64,
    /// The model's functions, in the order of [`super::SIGNATURES`].
    pub functions: Vec<FunctionIr>,
}

/// The model's dimensions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dims {
    /// State dimension.
    pub nx: usize,
    /// Input dimension.
    pub nu: usize,
    /// Parameter dimension.
    pub np: usize,
    /// Stage residual dimension.
    pub ny: usize,
    /// Terminal residual dimension.
    pub nye: usize,
    /// Number of path constraints.
    pub nh: usize,
    /// Length of the flat reference `r`.
    pub nref: usize,
    /// Length of the measurement vector `meas`.
    pub nmeas: usize,
    /// Length of the command `cmd`.
    pub ncmd: usize,
    /// Number of rotor thrusts `rotor_thrusts` predicts.
    pub nrotors: usize,
}

/// A named vector component with its unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    /// The component's name.
    pub name: String,
    /// Its unit.
    pub unit: String,
}

/// A named contiguous slice of a vector (states, inputs, residual rows, ...).
#[derive(Debug, Clone, PartialEq)]
pub struct GroupIr {
    /// The group's name.
    pub name: String,
    /// Index of its first component.
    pub start: usize,
    /// Number of components.
    pub len: usize,
}

/// The flat reference layout and which residual groups each of its groups feeds.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceIr {
    /// Components, in order (`dims.nref` of them).
    pub components: Vec<Quantity>,
    /// Named contiguous groups, tiling the components.
    pub groups: Vec<GroupIr>,
    /// One entry per group, in group order.
    pub feeds: Vec<ReferenceFeed>,
}

/// The residual groups a reference group reaches through `(xref, uref)`.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceFeed {
    /// The reference group.
    pub group: String,
    /// Stage residual groups whose rows depend on it.
    pub residual: Vec<String>,
    /// Terminal residual groups whose rows depend on it.
    pub terminal_residual: Vec<String>,
}

/// The measurement layout and which state groups each of its groups sets.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasurementIr {
    /// Components, in order (`dims.nmeas` of them).
    pub components: Vec<Quantity>,
    /// Named contiguous groups, tiling the components.
    pub groups: Vec<GroupIr>,
    /// One entry per group, in group order.
    pub sets: Vec<MeasurementSet>,
}

/// The state groups `state_from_measurement` computes from a measurement group.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasurementSet {
    /// The measurement group.
    pub group: String,
    /// State groups whose components depend on it.
    pub states: Vec<String>,
}

/// The command layout with what the vehicle accepts.
#[derive(Debug, Clone, PartialEq)]
pub struct CommandIr {
    /// Components, in order (`dims.ncmd` of them), each with its bound.
    pub components: Vec<CommandComponent>,
    /// Named contiguous groups, tiling the components.
    pub groups: Vec<GroupIr>,
}

/// One command component: name, unit and the range the vehicle accepts.
#[derive(Debug, Clone, PartialEq)]
pub struct CommandComponent {
    /// The component's name.
    pub name: String,
    /// Its unit.
    pub unit: String,
    /// The range the vehicle accepts (the body-rate limits; unbounded ends `None`).
    pub bound: BoundIr,
}

/// A runtime parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// The parameter's name.
    pub name: String,
    /// Its unit.
    pub unit: String,
    /// Its default value (finite).
    pub default: f64,
    /// One line describing it.
    pub description: String,
}

/// A residual component and its default weight.
#[derive(Debug, Clone, PartialEq)]
pub struct ResidualComponent {
    /// The component's name.
    pub name: String,
    /// Its default weight (finite, non-negative).
    pub weight: f64,
}

/// An interval; `None` ends are unbounded (`null` in the IR).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundIr {
    /// Lower end.
    pub lower: Option<f64>,
    /// Upper end.
    pub upper: Option<f64>,
}

/// A bound on one state component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateBoundIr {
    /// Index of the bounded state.
    pub index: usize,
    /// The bound.
    pub bound: BoundIr,
}

/// A CasADi SX function as an instruction list.
#[derive(Debug, Clone, PartialEq)]
pub struct FunctionIr {
    /// The function's name.
    pub name: String,
    /// Its inputs, dense column vectors.
    pub inputs: Vec<FunctionInput>,
    /// Its outputs with their sparsity.
    pub outputs: Vec<FunctionOutput>,
    /// Number of work slots the instructions use.
    pub work_size: usize,
    /// The instructions, in execution order.
    pub instructions: Vec<Instruction>,
}

/// A function input: a dense column vector.
#[derive(Debug, Clone, PartialEq)]
pub struct FunctionInput {
    /// The input's name.
    pub name: String,
    /// Its number of entries.
    pub size: usize,
}

/// A function output: a `rows x cols` matrix in compressed-column sparsity.
#[derive(Debug, Clone, PartialEq)]
pub struct FunctionOutput {
    /// The output's name.
    pub name: String,
    /// Number of rows.
    pub rows: usize,
    /// Number of columns.
    pub cols: usize,
    /// Column pointers (`cols + 1` entries).
    pub colind: Vec<usize>,
    /// Row index of each structural nonzero.
    pub row: Vec<usize>,
}

impl FunctionOutput {
    /// Number of dense entries, `rows * cols`.
    pub fn dense_len(&self) -> usize {
        self.rows * self.cols
    }

    /// The dense column-major index (`j * rows + i`) of every structural
    /// nonzero, in nonzero order.
    pub fn dense_indices(&self) -> Vec<usize> {
        let mut indices = Vec::with_capacity(self.row.len());
        for (column, bounds) in self.colind.windows(2).enumerate() {
            for &row in &self.row[bounds[0]..bounds[1]] {
                indices.push(column * self.rows + row);
            }
        }
        indices
    }
}

/// One CasADi instruction; `w` is the work vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Instruction {
    /// `w[out] = input_{input}[nonzero]`.
    Input {
        /// Work slot written.
        out: usize,
        /// Index of the function input.
        input: usize,
        /// Nonzero of that input.
        nonzero: usize,
    },
    /// `output_{output}.nonzero[nonzero] = w[arg]`.
    Output {
        /// Work slot read.
        arg: usize,
        /// Index of the function output.
        output: usize,
        /// Nonzero of that output.
        nonzero: usize,
    },
    /// `w[out] = value`.
    Const {
        /// Work slot written.
        out: usize,
        /// The constant (may be infinite or NaN).
        value: f64,
    },
    /// `w[out] = op(w[arg])`.
    Unary {
        /// The op.
        op: UnaryOp,
        /// Work slot written.
        out: usize,
        /// Work slot read.
        arg: usize,
    },
    /// `w[out] = op(w[lhs], w[rhs])`.
    Binary {
        /// The op.
        op: BinaryOp,
        /// Work slot written.
        out: usize,
        /// First work slot read.
        lhs: usize,
        /// Second work slot read.
        rhs: usize,
    },
}

impl Instruction {
    /// The op's name as written in the IR.
    pub fn op_name(&self) -> &'static str {
        match self {
            Instruction::Input { .. } => "INPUT",
            Instruction::Output { .. } => "OUTPUT",
            Instruction::Const { .. } => "CONST",
            Instruction::Unary { op, .. } => op.name(),
            Instruction::Binary { op, .. } => op.name(),
        }
    }
}
