//! The askama templates and writing their output only when it changed.

use std::path::Path;

use askama::Template;

use crate::view::ModelView;

/// `templates/model.rs.j2`: one model module.
#[derive(Template)]
#[template(path = "model.rs.j2", escape = "none")]
pub struct ModelTemplate<'a> {
    /// The model.
    pub m: &'a ModelView,
}

/// One entry of the registry in `models.rs`.
pub struct ModelEntry {
    /// Module name.
    pub name: String,
    /// The name as a string literal.
    pub name_literal: String,
    /// Type implementing `Model`.
    pub type_name: String,
    /// One-line description, safe in a comment.
    pub description: String,
    /// The IR file it was rendered from, as labelled in messages.
    pub file: String,
    /// The values of its layout constants (`view_contract::LAYOUTS`), which
    /// every model of one registry must share.
    pub layouts: Vec<String>,
}

/// `templates/models.rs.j2`: the module list and the registry.
#[derive(Template)]
#[template(path = "models.rs.j2", escape = "none")]
pub struct ModelsTemplate<'a> {
    /// The IR schema version.
    pub schema_version: u64,
    /// The models, sorted by name.
    pub models: &'a [ModelEntry],
    /// The model whose layouts the registry re-exports as the ones all its
    /// models share (the first; none for an empty registry).
    pub shared: Option<&'a str>,
    /// Where the models' IR files were read from, for the header.
    pub source: String,
    /// The functions every model provides (`lolnmpc-ir`'s `SIGNATURES`), as string literals.
    pub function_names: Vec<String>,
}

/// Writes `contents` to `path` unless the file already holds exactly that
/// (so unchanged output keeps its mtime and nothing downstream rebuilds).
pub fn write_if_changed(path: &Path, contents: &str) -> std::io::Result<()> {
    match std::fs::read_to_string(path) {
        Ok(existing) if existing == contents => Ok(()),
        _ => std::fs::write(path, contents),
    }
}
