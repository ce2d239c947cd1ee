//! JSON -> [`ModelIr`]: field presence and types. Consistency between
//! fields is checked afterwards by `validate`.

use serde_json::Value;

use super::error::{IrError, Problem};
use super::json::Node;
use super::op::{BinaryOp, UnaryOp};
use super::schema::*;

const TOP_KEYS: &[&str] = &[
    "schema_version", "generator", "casadi_version", "source_hash", "model", "description", "dims",
    "states", "state_groups", "inputs", "input_groups", "params", "residual", "residual_groups",
    "terminal_residual", "terminal_residual_groups", "state_bounds", "reference", "measurement", "command",
    "max_substep", "functions",
];

const DIMS_KEYS: &[&str] = &["nx", "nu", "np", "ny", "nye", "nh", "nref", "nmeas", "ncmd", "nrotors"];

/// Parses the JSON document into the data model, checking the schema
/// version before anything else.
pub(crate) fn model_from_json(root: &Value) -> Result<ModelIr, IrError> {
    check_schema_version(root)?;
    let top = Node::root(root).object(TOP_KEYS)?;
    let dims = top.get("dims")?.object(DIMS_KEYS)?;
    Ok(ModelIr {
        schema_version: SCHEMA_VERSION,
        generator: top.get("generator")?.string()?,
        casadi_version: top.get("casadi_version")?.string()?,
        source_hash: top.get("source_hash")?.string()?,
        model: top.get("model")?.string()?,
        description: top.get("description")?.string()?,
        dims: Dims {
            nx: dims.get("nx")?.usize()?,
            nu: dims.get("nu")?.usize()?,
            np: dims.get("np")?.usize()?,
            ny: dims.get("ny")?.usize()?,
            nye: dims.get("nye")?.usize()?,
            nh: dims.get("nh")?.usize()?,
            nref: dims.get("nref")?.usize()?,
            nmeas: dims.get("nmeas")?.usize()?,
            ncmd: dims.get("ncmd")?.usize()?,
            nrotors: dims.get("nrotors")?.usize()?,
        },
        states: list(&top.get("states")?, quantity)?,
        state_groups: list(&top.get("state_groups")?, group)?,
        inputs: list(&top.get("inputs")?, quantity)?,
        input_groups: list(&top.get("input_groups")?, group)?,
        params: list(&top.get("params")?, |node| {
            let param = node.object(&["name", "unit", "default", "description"])?;
            Ok(Param {
                name: param.get("name")?.string()?,
                unit: param.get("unit")?.string()?,
                default: param.get("default")?.finite()?,
                description: param.get("description")?.string()?,
            })
        })?,
        residual: list(&top.get("residual")?, residual_component)?,
        residual_groups: list(&top.get("residual_groups")?, group)?,
        terminal_residual: list(&top.get("terminal_residual")?, residual_component)?,
        terminal_residual_groups: list(&top.get("terminal_residual_groups")?, group)?,
        state_bounds: list(&top.get("state_bounds")?, |node| {
            let index = node.object(&["index", "lower", "upper"])?.get("index")?.usize()?;
            Ok(StateBoundIr { index, bound: bound(node, &["index", "lower", "upper"])? })
        })?,
        reference: reference(&top.get("reference")?)?,
        measurement: measurement(&top.get("measurement")?)?,
        command: command(&top.get("command")?)?,
        max_substep: top.get("max_substep")?.finite()?,
        functions: list(&top.get("functions")?, function)?,
    })
}

fn check_schema_version(root: &Value) -> Result<(), IrError> {
    let Some(map) = root.as_object() else {
        return Err(IrError::invalid("", "a JSON object", "another JSON value"));
    };
    match map.get("schema_version") {
        None => Err(IrError::at("schema_version", Problem::Missing)),
        Some(value) if value.as_u64() == Some(SCHEMA_VERSION) => Ok(()),
        Some(value) => Err(IrError::at("schema_version", Problem::SchemaVersion { found: value.to_string() })),
    }
}

fn list<'a, T>(node: &Node<'a>, item: impl Fn(&Node<'a>) -> Result<T, IrError>) -> Result<Vec<T>, IrError> {
    node.array()?.iter().map(item).collect()
}

fn quantity(node: &Node) -> Result<Quantity, IrError> {
    let quantity = node.object(&["name", "unit"])?;
    Ok(Quantity { name: quantity.get("name")?.string()?, unit: quantity.get("unit")?.string()? })
}

fn group(node: &Node) -> Result<GroupIr, IrError> {
    let group = node.object(&["name", "start", "len"])?;
    Ok(GroupIr { name: group.get("name")?.string()?, start: group.get("start")?.usize()?, len: group.get("len")?.usize()? })
}

fn reference(node: &Node) -> Result<ReferenceIr, IrError> {
    let reference = node.object(&["components", "groups", "feeds"])?;
    Ok(ReferenceIr {
        components: list(&reference.get("components")?, quantity)?,
        groups: list(&reference.get("groups")?, group)?,
        feeds: list(&reference.get("feeds")?, |node| {
            let feed = node.object(&["group", "residual", "terminal_residual"])?;
            Ok(ReferenceFeed {
                group: feed.get("group")?.string()?,
                residual: list(&feed.get("residual")?, Node::string)?,
                terminal_residual: list(&feed.get("terminal_residual")?, Node::string)?,
            })
        })?,
    })
}

fn measurement(node: &Node) -> Result<MeasurementIr, IrError> {
    let measurement = node.object(&["components", "groups", "sets"])?;
    Ok(MeasurementIr {
        components: list(&measurement.get("components")?, quantity)?,
        groups: list(&measurement.get("groups")?, group)?,
        sets: list(&measurement.get("sets")?, |node| {
            let set = node.object(&["group", "states"])?;
            Ok(MeasurementSet { group: set.get("group")?.string()?, states: list(&set.get("states")?, Node::string)? })
        })?,
    })
}

fn command(node: &Node) -> Result<CommandIr, IrError> {
    let command = node.object(&["components", "groups"])?;
    Ok(CommandIr {
        components: list(&command.get("components")?, |node| {
            const KEYS: &[&str] = &["name", "unit", "lower", "upper"];
            let component = node.object(KEYS)?;
            Ok(CommandComponent {
                name: component.get("name")?.string()?,
                unit: component.get("unit")?.string()?,
                bound: bound(node, KEYS)?,
            })
        })?,
        groups: list(&command.get("groups")?, group)?,
    })
}

fn residual_component(node: &Node) -> Result<ResidualComponent, IrError> {
    let component = node.object(&["name", "weight"])?;
    Ok(ResidualComponent { name: component.get("name")?.string()?, weight: component.get("weight")?.finite()? })
}

fn bound(node: &Node, keys: &'static [&'static str]) -> Result<BoundIr, IrError> {
    let bound = node.object(keys)?;
    Ok(BoundIr { lower: bound.get("lower")?.optional_f64()?, upper: bound.get("upper")?.optional_f64()? })
}

fn function(node: &Node) -> Result<FunctionIr, IrError> {
    let function = node.object(&["name", "inputs", "outputs", "work_size", "instructions"])?;
    let name = function.get("name")?.string()?;
    Ok(FunctionIr {
        inputs: list(&function.get("inputs")?, |node| {
            let input = node.object(&["name", "size"])?;
            Ok(FunctionInput { name: input.get("name")?.string()?, size: input.get("size")?.usize()? })
        })?,
        outputs: list(&function.get("outputs")?, |node| {
            let output = node.object(&["name", "rows", "cols", "colind", "row"])?;
            Ok(FunctionOutput {
                name: output.get("name")?.string()?,
                rows: output.get("rows")?.usize()?,
                cols: output.get("cols")?.usize()?,
                colind: list(&output.get("colind")?, Node::usize)?,
                row: list(&output.get("row")?, Node::usize)?,
            })
        })?,
        work_size: function.get("work_size")?.usize()?,
        instructions: list(&function.get("instructions")?, |node| instruction(node, &name))?,
        name,
    })
}

/// One instruction array: `[op, ...operands]`, the operand count fixed by the op.
fn instruction(node: &Node, function: &str) -> Result<Instruction, IrError> {
    let items = node.array()?;
    let Some(op) = items.first() else {
        return Err(IrError::invalid(node.path(), "[op, operands...]", "an empty array"));
    };
    let op = op.str()?;
    let arity = |n: usize| -> Result<(), IrError> {
        if items.len() == n + 1 {
            Ok(())
        } else {
            Err(IrError::invalid(
                node.path(),
                format!("`{op}` with {n} operands"),
                format!("{} operands", items.len() - 1),
            ))
        }
    };
    let operand = |k: usize| items[k].usize();
    match op {
        "INPUT" => {
            arity(3)?;
            Ok(Instruction::Input { out: operand(1)?, input: operand(2)?, nonzero: operand(3)? })
        }
        "OUTPUT" => {
            arity(3)?;
            Ok(Instruction::Output { arg: operand(1)?, output: operand(2)?, nonzero: operand(3)? })
        }
        "CONST" => {
            arity(2)?;
            Ok(Instruction::Const { out: operand(1)?, value: constant(&items[2])? })
        }
        _ => {
            if let Some(op) = UnaryOp::from_name(op) {
                arity(2)?;
                Ok(Instruction::Unary { op, out: operand(1)?, arg: operand(2)? })
            } else if let Some(op) = BinaryOp::from_name(op) {
                arity(3)?;
                Ok(Instruction::Binary { op, out: operand(1)?, lhs: operand(2)?, rhs: operand(3)? })
            } else {
                Err(IrError::at(
                    format!("{}[0]", node.path()),
                    Problem::UnknownOp { op: op.to_string(), function: function.to_string() },
                ))
            }
        }
    }
}

/// A constant: a number, or `"inf"`, `"-inf"`, `"nan"`.
fn constant(node: &Node) -> Result<f64, IrError> {
    match node.str() {
        Ok("inf") => Ok(f64::INFINITY),
        Ok("-inf") => Ok(f64::NEG_INFINITY),
        Ok("nan") => Ok(f64::NAN),
        Ok(other) => Err(IrError::invalid(node.path(), "a number, \"inf\", \"-inf\" or \"nan\"", format!("{other:?}"))),
        Err(_) => node.f64(),
    }
}
