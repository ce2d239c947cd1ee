//! CasADi instructions -> straight-line Rust: the op -> expression table and
//! the SSA renaming of work slots into fresh `let` bindings, for one point
//! (`f64` values) or for four points at once ([`Flavor::Lanes`]).

use std::collections::{BTreeMap, HashMap};

use crate::ir::{BinaryOp, FunctionIr, Instruction, UnaryOp};
use crate::literal;

/// The Rust expression of a one-argument op (CasADi's `calculus.hpp` semantics).
fn unary(op: UnaryOp, a: &str) -> String {
    match op {
        UnaryOp::Assign => a.to_string(),
        UnaryOp::Neg => format!("-{a}"),
        UnaryOp::Exp => format!("{a}.exp()"),
        UnaryOp::Log => format!("{a}.ln()"),
        UnaryOp::Sqrt => format!("{a}.sqrt()"),
        UnaryOp::Sq => format!("{a} * {a}"),
        UnaryOp::Twice => format!("2.0 * {a}"),
        UnaryOp::Sin => format!("{a}.sin()"),
        UnaryOp::Cos => format!("{a}.cos()"),
        UnaryOp::Tan => format!("{a}.tan()"),
        UnaryOp::Asin => format!("{a}.asin()"),
        UnaryOp::Acos => format!("{a}.acos()"),
        UnaryOp::Atan => format!("{a}.atan()"),
        UnaryOp::Fabs => format!("{a}.abs()"),
        UnaryOp::Sign => format!("if {a} < 0.0 {{ -1.0 }} else if {a} > 0.0 {{ 1.0 }} else {{ {a} }}"),
        UnaryOp::Inv => format!("1.0 / {a}"),
        UnaryOp::Sinh => format!("{a}.sinh()"),
        UnaryOp::Cosh => format!("{a}.cosh()"),
        UnaryOp::Tanh => format!("{a}.tanh()"),
        UnaryOp::Not => format!("if {a} == 0.0 {{ 1.0 }} else {{ 0.0 }}"),
        UnaryOp::Floor => format!("{a}.floor()"),
        UnaryOp::Ceil => format!("{a}.ceil()"),
        UnaryOp::Log1p => format!("{a}.ln_1p()"),
        UnaryOp::Expm1 => format!("{a}.exp_m1()"),
    }
}

/// The Rust expression of a two-argument op (CasADi's `calculus.hpp` semantics).
fn binary(op: BinaryOp, a: &str, b: &str) -> String {
    let test = |condition: String| format!("if {condition} {{ 1.0 }} else {{ 0.0 }}");
    match op {
        BinaryOp::Add => format!("{a} + {b}"),
        BinaryOp::Sub => format!("{a} - {b}"),
        BinaryOp::Mul => format!("{a} * {b}"),
        BinaryOp::Div => format!("{a} / {b}"),
        BinaryOp::Pow | BinaryOp::ConstPow => format!("{a}.powf({b})"),
        BinaryOp::Atan2 => format!("{a}.atan2({b})"),
        BinaryOp::Copysign => format!("{a}.copysign({b})"),
        BinaryOp::Fmin => format!("{a}.min({b})"),
        BinaryOp::Fmax => format!("{a}.max({b})"),
        BinaryOp::Lt => test(format!("{a} < {b}")),
        BinaryOp::Le => test(format!("{a} <= {b}")),
        BinaryOp::Eq => test(format!("{a} == {b}")),
        BinaryOp::Ne => test(format!("{a} != {b}")),
        BinaryOp::And => test(format!("{a} != 0.0 && {b} != 0.0")),
        BinaryOp::Or => test(format!("{a} != 0.0 || {b} != 0.0")),
        BinaryOp::IfElseZero => format!("if {a} == 0.0 {{ 0.0 }} else {{ {b} }}"),
        BinaryOp::Fmod => format!("{a} % {b}"),
        BinaryOp::Hypot => format!("{a}.hypot({b})"),
    }
}

/// The Rust expression of a one-argument op on four lanes (`L: Lanes`,
/// `lolnmpc-core`'s `model/lanes.rs`): IEEE arithmetic lane-wise, every other op the
/// scalar expression on each lane.
fn unary_lanes(op: UnaryOp, a: &str) -> String {
    match op {
        UnaryOp::Assign => a.to_string(),
        UnaryOp::Neg => format!("-{a}"),
        UnaryOp::Sq => format!("{a} * {a}"),
        UnaryOp::Twice => format!("L::splat(2.0) * {a}"),
        UnaryOp::Inv => format!("L::splat(1.0) / {a}"),
        _ => format!("{a}.map(|a| {})", unary(op, "a")),
    }
}

/// The Rust expression of a two-argument op on four lanes (see [`unary_lanes`]).
fn binary_lanes(op: BinaryOp, a: &str, b: &str) -> String {
    match op {
        BinaryOp::Add => format!("{a} + {b}"),
        BinaryOp::Sub => format!("{a} - {b}"),
        BinaryOp::Mul => format!("{a} * {b}"),
        BinaryOp::Div => format!("{a} / {b}"),
        _ => format!("{a}.zip({b}, |a, b| {})", binary(op, "a", "b")),
    }
}

/// What one SSA value of a generated body holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flavor {
    /// One `f64`: the function evaluates one point.
    Scalar,
    /// Four lanes of the body's type parameter `L: Lanes`: the function
    /// evaluates four points, input `x` is `[&[f64; n]; 4]` (`[f64; 4]` for
    /// a scalar input), output `y` is `[&mut [f64; n]; 4]`.
    Lanes,
}

/// Bindings declared per `let [...]: [f64; n];` (or `[L; n]`) statement. Every `let` opens
/// a lexical scope nested in the previous one; one `let` per value gives
/// scopes nested thousands deep, which overflows LLVM's stack when it emits
/// debug info. Declaring the bindings in batches (each still assigned exactly
/// once, in straight-line SSA form) keeps the nesting shallow.
const DECLARATION_BATCH: usize = 100;

/// The body of a generated function: batched declarations of the bindings,
/// one single assignment per computed value, one assignment per structural
/// nonzero of the outputs and, if asked, the structural zeros written as `0.0`.
pub struct Body {
    /// The statements, in order.
    pub statements: Vec<String>,
    /// `op: count` for the header comment, by op name.
    pub op_counts: BTreeMap<&'static str, usize>,
}

/// Renders `function` (validated: every read slot was written before).
/// `scalar[i]` says input `i` is passed as an `f64` rather than an array;
/// `writes_zeros` says the structural zeros of the outputs are written too
/// (`Signature::writes_zeros`); `flavor` says what each value holds.
pub fn body(function: &FunctionIr, scalar: &[bool], writes_zeros: bool, flavor: Flavor) -> Body {
    let lanes = flavor == Flavor::Lanes;
    let mut statements = Vec::new();
    let mut op_counts = BTreeMap::new();
    let mut slots: HashMap<usize, String> = HashMap::new();
    let mut next = 0usize;
    let dense: Vec<Vec<usize>> = function.outputs.iter().map(|o| o.dense_indices()).collect();
    if writes_zeros {
        for output in &function.outputs {
            let fills = zero_fills(if lanes { "lane" } else { &output.name }, output.dense_len(), &output.dense_indices());
            if lanes && !fills.is_empty() {
                statements.push(format!("for lane in {}.iter_mut() {{ {} }}", output.name, fills.join(" ")));
            } else {
                statements.extend(fills);
            }
        }
    }
    for instruction in &function.instructions {
        *op_counts.entry(instruction.op_name()).or_insert(0) += 1;
        let value = |slot: &usize| slots[slot].clone();
        let (out, expression) = match instruction {
            Instruction::Input { out, input, nonzero } => {
                let name = &function.inputs[*input].name;
                let read = match (scalar[*input], lanes) {
                    (true, false) => name.clone(),
                    (false, false) => format!("{name}[{nonzero}]"),
                    (true, true) => format!("L::from_array({name})"),
                    (false, true) => format!("L::gather(&{name}, {nonzero})"),
                };
                (*out, read)
            }
            Instruction::Output { arg, output, nonzero } => {
                let name = &function.outputs[*output].name;
                let index = dense[*output][*nonzero];
                statements.push(if lanes {
                    format!("{}.scatter(&mut {name}, {index});", value(arg))
                } else {
                    format!("{name}[{index}] = {};", value(arg))
                });
                continue;
            }
            Instruction::Const { out, value } if lanes => (*out, format!("L::splat({})", literal::float(*value))),
            Instruction::Const { out, value } => (*out, literal::float(*value)),
            Instruction::Unary { op: UnaryOp::Assign, out, arg } => {
                let alias = value(arg);
                slots.insert(*out, alias);
                continue;
            }
            Instruction::Unary { op, out, arg } if lanes => (*out, unary_lanes(*op, &value(arg))),
            Instruction::Unary { op, out, arg } => (*out, unary(*op, &value(arg))),
            Instruction::Binary { op, out, lhs, rhs } if lanes => (*out, binary_lanes(*op, &value(lhs), &value(rhs))),
            Instruction::Binary { op, out, lhs, rhs } => (*out, binary(*op, &value(lhs), &value(rhs))),
        };
        let binding = format!("v{next}");
        next += 1;
        statements.push(format!("{binding} = {expression};"));
        slots.insert(out, binding);
    }
    let value_type = if lanes { "L" } else { "f64" };
    let mut declarations: Vec<String> = (0..next)
        .step_by(DECLARATION_BATCH)
        .map(|start| {
            let end = (start + DECLARATION_BATCH).min(next);
            let names: Vec<String> = (start..end).map(|n| format!("v{n}")).collect();
            format!("let [{}]: [{value_type}; {}];", names.join(", "), end - start)
        })
        .collect();
    declarations.extend(statements);
    Body { statements: declarations, op_counts }
}

/// `name[i] = 0.0;` (or `name[s..e].fill(0.0);` for runs) for every dense
/// entry of an output that is not a structural nonzero.
fn zero_fills(name: &str, len: usize, nonzeros: &[usize]) -> Vec<String> {
    let mut structural = vec![false; len];
    for &index in nonzeros {
        structural[index] = true;
    }
    let mut fills = Vec::new();
    let mut start = 0;
    while start < len {
        if structural[start] {
            start += 1;
            continue;
        }
        let end = (start..len).find(|&i| structural[i]).unwrap_or(len);
        fills.push(if end - start == 1 {
            format!("{name}[{start}] = 0.0;")
        } else {
            format!("{name}[{start}..{end}].fill(0.0);")
        });
        start = end;
    }
    fills
}
