//! Renders every `generated/<model>.ir.json` into `OUT_DIR/<model>.rs` and
//! the registry `OUT_DIR/models.rs` (included by `src/models/mod.rs`), with
//! the askama templates in `templates/`; test fixtures
//! `tests/fixtures/*.ir.json` go to `OUT_DIR/fixtures/`. Needs nothing but cargo.

// The IR module is shared with the library, which uses all of it.
#[allow(dead_code, unused_imports)]
#[path = "src/ir/mod.rs"]
mod ir;

#[path = "build/emit.rs"]
mod emit;
#[path = "build/literal.rs"]
mod literal;
#[path = "build/render.rs"]
mod render;
#[path = "build/view.rs"]
mod view;
#[path = "build/view_consts.rs"]
mod view_consts;

use std::path::{Path, PathBuf};

use askama::Template;

/// Files whose change must re-run this script (besides `generated/`).
const INPUTS: &[&str] = &[
    "build.rs",
    "build/emit.rs",
    "build/literal.rs",
    "build/render.rs",
    "build/view.rs",
    "build/view_consts.rs",
    "templates/model.rs.j2",
    "templates/models.rs.j2",
    "src/ir/mod.rs",
    "src/ir/error.rs",
    "src/ir/json.rs",
    "src/ir/op.rs",
    "src/ir/parse.rs",
    "src/ir/schema.rs",
    "src/ir/signature.rs",
    "src/ir/validate.rs",
    "src/ir/validate_contract.rs",
    "src/ir/validate_function.rs",
];

fn main() {
    if let Err(message) = run() {
        eprintln!("error: {message}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").map_err(|e| format!("CARGO_MANIFEST_DIR: {e}"))?);
    let out = PathBuf::from(std::env::var("OUT_DIR").map_err(|e| format!("OUT_DIR: {e}"))?);
    for input in INPUTS {
        println!("cargo:rerun-if-changed={input}");
    }
    println!("cargo:rerun-if-changed=generated");
    let mut entries = Vec::new();
    let mut stage_shapes = Vec::new();
    for path in json_files(&root.join("generated"))? {
        println!("cargo:rerun-if-changed=generated/{}", file_name(&path));
        if file_name(&path).ends_with(".ir.json") {
            let (view, name) = render_model(&path, "generated", &out)?;
            stage_shapes.push(view.stage_shape);
            entries.push(render::ModelEntry {
                name_literal: literal::string(&name),
                type_name: view.type_name,
                description: view.description,
                name,
            });
        }
    }
    // Test fixtures (not registered as models): `models::emitter_ops` compiles them.
    println!("cargo:rerun-if-changed=tests/fixtures");
    let fixtures_out = out.join("fixtures");
    std::fs::create_dir_all(&fixtures_out).map_err(|e| format!("{}: {e}", fixtures_out.display()))?;
    for path in json_files(&root.join("tests/fixtures"))? {
        println!("cargo:rerun-if-changed=tests/fixtures/{}", file_name(&path));
        if file_name(&path).ends_with(".ir.json") {
            render_model(&path, "tests/fixtures", &fixtures_out)?;
        }
    }
    stage_shapes.sort_unstable();
    stage_shapes.dedup();
    let registry = render::ModelsTemplate { schema_version: ir::SCHEMA_VERSION, models: entries, stage_shapes }
        .render()
        .map_err(|e| format!("rendering models.rs: {e}"))?;
    let target = out.join("models.rs");
    render::write_if_changed(&target, &registry).map_err(|e| format!("writing {}: {e}", target.display()))
}

/// Renders the IR at `path` (in directory `dir`, for messages) into
/// `out/<model>.rs`; returns its view and the model's name.
fn render_model(path: &Path, dir: &str, out: &Path) -> Result<(view::ModelView, String), String> {
    let label = format!("{dir}/{}", file_name(path));
    let regenerate = |error: ir::IrError| match error.problem {
        // The schema-version message already names the command.
        ir::Problem::SchemaVersion { .. } => error.to_string(),
        _ => format!("{error}\n  (regenerate with `{}`, see the README)", ir::REGENERATE_COMMAND),
    };
    let model = ir::load_ir(path).map_err(|e| regenerate(ir::IrError { file: label.clone(), ..e }))?;
    let view = view::model_view(&model, &label).map_err(regenerate)?;
    let text = render::ModelTemplate { m: &view }.render().map_err(|e| format!("rendering {label}: {e}"))?;
    let target = out.join(format!("{}.rs", model.model));
    render::write_if_changed(&target, &text).map_err(|e| format!("writing {}: {e}", target.display()))?;
    Ok((view, model.model))
}

/// `<dir>/*.json`, sorted by name; none if the directory is absent.
fn json_files(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let entries = match std::fs::read_dir(dir) {
        Ok(entries) => entries,
        Err(error) if error.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(error) => return Err(format!("{}: {error}", dir.display())),
    };
    let mut files = Vec::new();
    for entry in entries {
        let path = entry.map_err(|e| format!("{}: {e}", dir.display()))?.path();
        if file_name(&path).ends_with(".json") {
            files.push(path);
        }
    }
    files.sort();
    Ok(files)
}

fn file_name(path: &Path) -> String {
    path.file_name().map(|name| name.to_string_lossy().into_owned()).unwrap_or_default()
}
