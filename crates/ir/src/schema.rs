//! The IR data model: one struct per object of `docs/ir-schema.md`.

use super::op::{BinaryOp, UnaryOp};

/// The schema version this build reads.
pub const SCHEMA_VERSION: u64 = 2;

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
    pub state_groups: Vec<StateGroupIr>,
    /// Input components, in order.
    pub inputs: Vec<Quantity>,
    /// Runtime parameters with their defaults.
    pub params: Vec<Param>,
    /// Stage residual components and default weights.
    pub residual: Vec<ResidualComponent>,
    /// Terminal residual components and default weights.
    pub terminal_residual: Vec<ResidualComponent>,
    /// Bounded states (input and path-constraint bounds are the `bounds`
    /// function of the parameters).
    pub state_bounds: Vec<StateBoundIr>,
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
}

/// A named vector component with its unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    /// The component's name.
    pub name: String,
    /// Its unit.
    pub unit: String,
}

/// A named contiguous slice of the state.
#[derive(Debug, Clone, PartialEq)]
pub struct StateGroupIr {
    /// The group's name.
    pub name: String,
    /// Index of its first state.
    pub start: usize,
    /// Number of states.
    pub len: usize,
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
