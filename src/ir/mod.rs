//! The model IR (`generated/<model>.ir.json`, see `docs/ir-schema.md`): the
//! data model and its validating loader. `build.rs` includes this module
//! (`#[path]`) so that the build and the library share one parser.
//!
//! The loader never panics: any text gives either a [`ModelIr`] whose fields
//! are mutually consistent (dims match the lists, sparsity is well formed,
//! every instruction operand is in range and reads a written slot) or an
//! [`IrError`] naming the file, the field and what was expected.

mod error;
mod json;
mod op;
mod parse;
mod schema;
mod signature;
mod validate;
mod validate_contract;
mod validate_function;

use std::path::Path;

pub use error::{IrError, Problem};
pub use op::{BinaryOp, UnaryOp};
pub use schema::*;
pub use signature::{Signature, Size, SIGNATURES};

/// Reads and validates the IR file at `path`. A file named `<name>.ir.json`
/// must declare `model: "<name>"`.
pub fn load_ir(path: &Path) -> Result<ModelIr, IrError> {
    let label = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|error| IrError::at("", Problem::Io(error.to_string())).in_file(&label))?;
    let ir = parse_ir(&text, &label)?;
    let stem = path.file_name().and_then(|name| name.to_str()).and_then(|name| name.strip_suffix(".ir.json"));
    match stem {
        Some(stem) if stem != ir.model => Err(IrError::invalid(
            "model",
            format!("{stem:?} (the file name)"),
            format!("{:?}", ir.model),
        )
        .in_file(&label)),
        _ => Ok(ir),
    }
}

/// Parses and validates IR text; `file_label` names its origin in errors.
pub fn parse_ir(text: &str, file_label: &str) -> Result<ModelIr, IrError> {
    let value: serde_json::Value = serde_json::from_str(text).map_err(|error| {
        let problem = Problem::Syntax { line: error.line(), column: error.column(), message: error.to_string() };
        IrError::at("", problem).in_file(file_label)
    })?;
    let ir = parse::model_from_json(&value).map_err(|e| e.in_file(file_label))?;
    validate::check_model(&ir).map_err(|e| e.in_file(file_label))?;
    validate_contract::check_contract(&ir).map_err(|e| e.in_file(file_label))?;
    validate_function::check_functions(&ir.functions, &ir.dims).map_err(|e| e.in_file(file_label))?;
    Ok(ir)
}
