//! The typed view-model the templates render: every decision about the
//! generated Rust (names, types, literals, statements) is made here.

use crate::emit;
use crate::ir::{IrError, ModelIr, Size, SIGNATURES, SCHEMA_VERSION};
use crate::literal;

/// One generated model module.
pub struct ModelView {
    /// The `// @generated ...` first line.
    pub header: String,
    /// The module name (the model's name).
    pub name: String,
    /// The zero-sized type implementing `Model`.
    pub type_name: String,
    /// The model's description, safe in a comment.
    pub description: String,
    /// `(NX, NU)`, the stage shape of its OCP.
    pub stage_shape: (usize, usize),
    /// Every `pub const` of the module.
    pub consts: Vec<ConstView>,
    /// The generated functions.
    pub functions: Vec<FunctionView>,
}

/// A `pub const`.
pub struct ConstView {
    /// Its doc line.
    pub doc: String,
    /// Its name.
    pub name: String,
    /// Its type.
    pub ty: String,
    /// Its value, a Rust expression.
    pub value: String,
}

/// One generated function and its `Model` method.
pub struct FunctionView {
    /// The function's name.
    pub name: String,
    /// Its doc line.
    pub doc: String,
    /// `instructions, work_size, op counts` for the comment above it.
    pub summary: String,
    /// Its arguments, inputs then outputs.
    pub args: Vec<ArgView>,
    /// The typed parameter list (`x: &[f64; NX], dt: f64, ...`).
    pub params: String,
    /// The argument names as a call's argument list (`x, dt, ...`).
    pub call: String,
    /// The statements of its body.
    pub statements: Vec<String>,
    /// Whether it also gets an AVX variant chosen at run time on x86-64
    /// (see [`AVX_VARIANT`]); its body is then `<name>_portable`.
    pub avx: bool,
    /// Its 4-point variant `<name>_x4` (see [`LANE_VARIANT`]), if it has one.
    pub lanes: Option<LanesView>,
}

/// The 4-point variant `<name>_x4` of a function: the same ops on four
/// independent points, each SSA value four lanes (`lolnmpc-core`'s `model/lanes.rs`).
pub struct LanesView {
    /// Its name (`step_sens_x4`).
    pub name: String,
    /// The typed parameter list (`x: [&[f64; NX]; 4], dt: [f64; 4], ...`).
    pub params: String,
    /// The same for its body, which writes through its outputs (`mut x_next: ...`).
    pub body_params: String,
    /// The argument names as a call's argument list.
    pub call: String,
    /// The `Model` method's parameter list (`x: [&[f64]; 4], ...`).
    pub slice_params: String,
    /// The `Model` method's conversions of its arguments, one statement each.
    pub conversions: Vec<String>,
    /// The statements of its body (generic over `L: Lanes`).
    pub statements: Vec<String>,
}

/// The functions that get a 4-point variant `<name>_x4` (a `Model` method):
/// the RK4 sensitivities, which the linearisation evaluates at 20-40
/// independent points per tick. On x86-64 CPUs with AVX each value is one
/// 256-bit register and each arithmetic op one instruction for all four
/// points; elsewhere a portable build of the same body runs.
const LANE_VARIANT: &[&str] = &["step_sens"];

/// The functions that get an AVX variant, chosen at run time on x86-64 CPUs
/// that have it: the RK4 integrators, the bulk of each linearisation
/// (thousands of straight-line ops with far more live values than SSE2's 16
/// registers). AVX's three-operand encoding drops most register copies; the
/// ops and their order are the same (Rust never fuses or reassociates float
/// ops), so results are bit-identical. The other functions are too small
/// for the dispatch to pay.
const AVX_VARIANT: &[&str] = &["step", "step_sens"];

/// One argument of a generated function.
pub struct ArgView {
    /// Its name.
    pub name: String,
    /// The type in the typed function (`&[f64; NX]`, `f64`).
    pub typed: String,
    /// The type in the `Model` method (`&[f64]`, `f64`).
    pub slice: String,
    /// How the `Model` method converts it, or empty for a scalar
    /// (`let x = fixed(x, FUNCTION, "x")?;`).
    pub conversion: String,
    /// The same for the 4-point variant's method (`[&[f64]; 4]` ->
    /// `[&[f64; N]; 4]`), or empty for a scalar.
    pub lanes_conversion: String,
}

/// Builds the view of `ir`, read from `file` (errors name the file and field).
pub fn model_view(ir: &ModelIr, file: &str) -> Result<ModelView, IrError> {
    let consts = crate::view_consts::consts(ir, file)?;
    let mut functions = Vec::new();
    for (function, signature) in ir.functions.iter().zip(SIGNATURES) {
        let mut args = Vec::new();
        let mut scalar = Vec::new();
        let function_path = format!("{}::{}", ir.model, function.name);
        for (input, (_, size)) in function.inputs.iter().zip(signature.inputs) {
            scalar.push(*size == Size::One);
            args.push(arg(&input.name, &size_expr(*size, Size::One), *size == Size::One, false, &function_path));
        }
        for (output, (_, rows, cols)) in function.outputs.iter().zip(signature.outputs) {
            args.push(arg(&output.name, &size_expr(*rows, *cols), false, true, &function_path));
        }
        let lanes = LANE_VARIANT
            .contains(&function.name.as_str())
            .then(|| lanes_view(function, &args, &scalar, signature.writes_zeros));
        let body = emit::body(function, &scalar, signature.writes_zeros, emit::Flavor::Scalar);
        let params: Vec<String> = args.iter().map(|a| format!("{}: {}", a.name, a.typed)).collect();
        let call: Vec<&str> = args.iter().map(|a| a.name.as_str()).collect();
        let counts: Vec<String> = body.op_counts.iter().map(|(op, n)| format!("{op} {n}")).collect();
        functions.push(FunctionView {
            name: function.name.clone(),
            doc: if signature.writes_zeros {
                signature.doc.to_string()
            } else {
                format!("{} Writes only the structural nonzeros: the rest of each output buffer must be zero.", signature.doc)
            },
            summary: format!(
                "{}: {} instructions, work_size {}; {}",
                function.name,
                function.instructions.len(),
                function.work_size,
                if counts.is_empty() { "no ops".to_string() } else { counts.join(", ") }
            ),
            params: params.join(", "),
            call: call.join(", "),
            args,
            statements: body.statements,
            avx: AVX_VARIANT.contains(&function.name.as_str()),
            lanes,
        });
    }
    Ok(ModelView {
        header: format!(
            "// @generated by lolnmpc-build from {} (schema v{SCHEMA_VERSION}, casadi {}, source hash {}); do not edit",
            literal::comment(file),
            literal::comment(&ir.casadi_version),
            literal::comment(&ir.source_hash)
        ),
        name: ir.model.clone(),
        stage_shape: (ir.dims.nx, ir.dims.nu),
        type_name: literal::upper_camel(&ir.model),
        description: literal::comment(&ir.description),
        consts,
        functions,
    })
}

/// The 4-point variant of `function`, whose scalar arguments are `args`.
fn lanes_view(function: &crate::ir::FunctionIr, args: &[ArgView], scalar: &[bool], writes_zeros: bool) -> LanesView {
    let params: Vec<String> = args.iter().map(|a| format!("{}: [{}; 4]", a.name, a.typed)).collect();
    let body_params: Vec<String> = args
        .iter()
        .map(|a| format!("{}{}: [{}; 4]", if a.typed.starts_with("&mut") { "mut " } else { "" }, a.name, a.typed))
        .collect();
    let slice_params: Vec<String> = args.iter().map(|a| format!("{}: [{}; 4]", a.name, a.slice)).collect();
    let call: Vec<&str> = args.iter().map(|a| a.name.as_str()).collect();
    LanesView {
        name: format!("{}_x4", function.name),
        params: params.join(", "),
        body_params: body_params.join(", "),
        call: call.join(", "),
        slice_params: slice_params.join(", "),
        conversions: args.iter().filter(|a| !a.lanes_conversion.is_empty()).map(|a| a.lanes_conversion.clone()).collect(),
        statements: emit::body(function, scalar, writes_zeros, emit::Flavor::Lanes).statements,
    }
}

fn arg(name: &str, size: &str, scalar: bool, output: bool, function: &str) -> ArgView {
    let lanes_function = format!("{function}_x4");
    let convert = |helper: &str, function: &str| format!("let {name} = super::{helper}::<{{ {size} }}>({name}, {function:?}, {name:?})?;");
    let (typed, slice, conversion, lanes_conversion) = match (scalar, output) {
        (true, _) => ("f64".to_string(), "f64".to_string(), String::new(), String::new()),
        (false, false) => (
            format!("&[f64; {size}]"),
            "&[f64]".to_string(),
            convert("fixed", function),
            convert("fixed_lanes", &lanes_function),
        ),
        (false, true) => (
            format!("&mut [f64; {size}]"),
            "&mut [f64]".to_string(),
            convert("fixed_mut", function),
            convert("fixed_lanes_mut", &lanes_function),
        ),
    };
    ArgView { name: name.to_string(), typed, slice, conversion, lanes_conversion }
}

/// The Rust constant expression of a size.
fn size_const(size: Size) -> &'static str {
    match size {
        Size::Nx => "NX",
        Size::Nu => "NU",
        Size::Np => "NP",
        Size::Ny => "NY",
        Size::Nye => "NYE",
        Size::Nh => "NH",
        Size::One => "1",
        Size::Reference => "NREF",
        Size::Measurement => "NMEAS",
        Size::Command => "NCMD",
        Size::Rotors => "NROTORS",
    }
}

/// The length of a dense `rows x cols` argument.
fn size_expr(rows: Size, cols: Size) -> String {
    if cols == Size::One {
        size_const(rows).to_string()
    } else {
        format!("{} * {}", size_const(rows), size_const(cols))
    }
}
