//! Renders model IR files (`<model>.ir.json`, written by
//! `python -m lolnmpc_codegen`) into Rust, from a crate's own `build.rs`, the
//! prost-build way: every IR file of a directory becomes `OUT_DIR/<model>.rs`,
//! and the registry `OUT_DIR/models.rs` declares one module per model plus
//! `MODELS`, `MODEL_NAMES` and `visit_model`. Needs nothing but cargo.
//!
//! ```no_run
//! // build.rs
//! fn main() {
//!     if let Err(error) = lolnmpc_build::Config::new().ir_dir("generated").compile() {
//!         eprintln!("error: {error}");
//!         std::process::exit(1);
//!     }
//! }
//! ```
//!
//! The crate's `lib.rs` then brings the runtime's model interface into scope
//! (the generated modules name it through `super::`) and includes the registry:
//!
//! ```ignore
//! pub use lolnmpc_core::model::*;
//! include!(concat!(env!("OUT_DIR"), "/models.rs"));
//! ```
//!
//! Output is written only where it changed, so an unchanged IR rebuilds nothing.

mod emit;
mod literal;
mod render;
mod view;
mod view_consts;
mod view_contract;

use std::fmt;
use std::path::{Path, PathBuf};

use askama::Template;
use lolnmpc_ir as ir;

/// What to render and where; a builder, each setter documenting its default.
#[derive(Debug, Clone)]
pub struct Config {
    ir_dir: Option<PathBuf>,
    out_dir: Option<PathBuf>,
    registry: bool,
    rerun_if_changed: bool,
}

impl Default for Config {
    fn default() -> Self {
        Self::new()
    }
}

impl Config {
    /// A configuration with every default; [`Config::ir_dir`] must be set.
    pub fn new() -> Self {
        Self { ir_dir: None, out_dir: None, registry: true, rerun_if_changed: true }
    }

    /// The directory whose `*.ir.json` files are rendered (other files are
    /// ignored), as given: relative paths are relative to the build script's
    /// working directory, the package root. No default.
    pub fn ir_dir(&mut self, dir: impl Into<PathBuf>) -> &mut Self {
        self.ir_dir = Some(dir.into());
        self
    }

    /// Where the Rust is written. Default: the `OUT_DIR` cargo gives the build script.
    pub fn out_dir(&mut self, dir: impl Into<PathBuf>) -> &mut Self {
        self.out_dir = Some(dir.into());
        self
    }

    /// Whether the registry `models.rs` is written beside the models. Default: true.
    pub fn registry(&mut self, enabled: bool) -> &mut Self {
        self.registry = enabled;
        self
    }

    /// Whether `cargo:rerun-if-changed` lines are printed for the directory
    /// and every IR file. Default: true.
    pub fn rerun_if_changed(&mut self, enabled: bool) -> &mut Self {
        self.rerun_if_changed = enabled;
        self
    }

    /// Renders every IR file of [`Config::ir_dir`]; returns the models' names, sorted.
    pub fn compile(&self) -> Result<Vec<String>, Error> {
        let dir = self.ir_dir.as_ref().ok_or_else(|| Error::new("Config::ir_dir: not set (the directory of <model>.ir.json files)"))?;
        let out = match &self.out_dir {
            Some(out) => out.clone(),
            None => PathBuf::from(std::env::var("OUT_DIR").map_err(|e| Error::new(format!("OUT_DIR: {e} (set Config::out_dir outside a build script)")))?),
        };
        std::fs::create_dir_all(&out).map_err(|e| Error::new(format!("{}: {e}", out.display())))?;
        if self.rerun_if_changed {
            println!("cargo:rerun-if-changed={}", dir.display());
        }
        let mut entries = Vec::new();
        for path in ir_files(dir)? {
            if self.rerun_if_changed {
                println!("cargo:rerun-if-changed={}", path.display());
            }
            let (view, name) = render_model(&path, &out)?;
            let layouts = view_contract::LAYOUTS
                .iter()
                .map(|layout| view.consts.iter().find(|c| c.name == *layout).map_or_else(String::new, |c| c.value.clone()))
                .collect();
            entries.push(render::ModelEntry {
                name_literal: literal::string(&name),
                type_name: view.type_name,
                description: view.description,
                file: path.display().to_string(),
                layouts,
                name,
            });
        }
        if self.registry {
            shared_layouts(&entries)?;
            let shared = entries.first().map(|entry| entry.name.as_str());
            let function_names = ir::SIGNATURES.iter().map(|s| literal::string(s.name)).collect();
            let registry = render::ModelsTemplate { schema_version: ir::SCHEMA_VERSION, source: dir.display().to_string(), models: &entries, shared, function_names }
                .render()
                .map_err(|e| Error::new(format!("rendering models.rs: {e}")))?;
            let target = out.join("models.rs");
            render::write_if_changed(&target, &registry).map_err(|e| Error::new(format!("writing {}: {e}", target.display())))?;
        }
        Ok(entries.into_iter().map(|entry| entry.name).collect())
    }
}

/// Why rendering failed: the file and field at fault, and the command that
/// regenerates the IR where regenerating is the fix.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    message: String,
}

impl Error {
    fn new(message: impl Into<String>) -> Self {
        Self { message: message.into() }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

/// Renders the IR at `path` into `out/<model>.rs`; returns its view and the model's name.
fn render_model(path: &Path, out: &Path) -> Result<(view::ModelView, String), Error> {
    let label = path.display().to_string();
    let regenerate = |error: ir::IrError| match error.problem {
        // The schema-version message already names the command.
        ir::Problem::SchemaVersion { .. } => Error::new(error.to_string()),
        _ => Error::new(format!("{error}\n  (regenerate with `{}`, see the README)", ir::REGENERATE_COMMAND)),
    };
    let model = ir::load_ir(path).map_err(|e| regenerate(ir::IrError { file: label.clone(), ..e }))?;
    let view = view::model_view(&model, &label).map_err(regenerate)?;
    let text = render::ModelTemplate { m: &view }.render().map_err(|e| Error::new(format!("rendering {label}: {e}")))?;
    let target = out.join(format!("{}.rs", model.model));
    render::write_if_changed(&target, &text).map_err(|e| Error::new(format!("writing {}: {e}", target.display())))?;
    Ok((view, model.model))
}

/// Checks that every model of a registry declares the same layouts, which the
/// registry re-exports for the code that serves all of them (the simulator's
/// measurement, the trajectories' reference); the error names the first
/// model that differs, the layout, and the model it differs from.
fn shared_layouts(entries: &[render::ModelEntry]) -> Result<(), Error> {
    let Some(first) = entries.first() else { return Ok(()) };
    for entry in &entries[1..] {
        for ((layout, ours), theirs) in view_contract::LAYOUTS.iter().zip(&entry.layouts).zip(&first.layouts) {
            if ours != theirs {
                return Err(Error::new(format!(
                    "{}: {layout} is `{ours}`, but {} declares `{theirs}`: every model of one registry needs the same reference, measurement and command layout and lengths",
                    entry.file, first.file
                )));
            }
        }
    }
    Ok(())
}

/// `<dir>/*.ir.json`, sorted by name.
fn ir_files(dir: &Path) -> Result<Vec<PathBuf>, Error> {
    let entries = std::fs::read_dir(dir).map_err(|e| Error::new(format!("{}: {e} (Config::ir_dir)", dir.display())))?;
    let mut files = Vec::new();
    for entry in entries {
        let path = entry.map_err(|e| Error::new(format!("{}: {e}", dir.display())))?.path();
        if path.file_name().is_some_and(|name| name.to_string_lossy().ends_with(".ir.json")) {
            files.push(path);
        }
    }
    files.sort();
    Ok(files)
}
