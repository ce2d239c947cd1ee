//! The layering of the workspace: every layer knows only those below it.
//!
//! - In `lolnmpc-core`, a module may name (`crate::<module>`) only modules of
//!   a lower layer: `linalg` < `qp`, `model` < `ocp` < `controller` (`qp` and
//!   `model` know nothing of each other).
//! - The crates depend downwards only: `lolnmpc-ir` < `lolnmpc-build`;
//!   `lolnmpc-core` depends on no other crate of the workspace; the models
//!   crate on the core (and the build crate at build time).
//! - The core names no model: none of the paper's model types appears in its
//!   code, and no crate includes a module by `#[path]`.
//!
//! The sources are read as text, comments left out.

use std::path::{Path, PathBuf};

/// The core's layers, lowest first; modules of one layer do not know each other.
const CORE_LAYERS: &[&[&str]] = &[&["linalg"], &["qp", "model"], &["ocp"], &["controller"]];

/// Each workspace crate and the workspace crates it may depend on (normal and build).
const CRATE_DEPENDENCIES: &[(&str, &[&str])] = &[
    ("crates/ir", &[]),
    ("crates/build", &["lolnmpc-ir"]),
    ("crates/core", &[]),
    ("crates/models", &["lolnmpc-core", "lolnmpc-build"]),
];

/// What the core must not name: the paper's models and the crates above it.
const NOT_IN_CORE: &[&str] = &["Standard", "Lol", "MotorSpeed", "MotorForce", "lolnmpc_models", "lolnmpc_build", "lolnmpc_ir"];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every `.rs` file under `dir`, sorted.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
            let path = entry.expect("directory entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|ext| ext == "rs") {
                files.push(path);
            }
        }
    }
    files.sort();
    files
}

/// `line` without its `//` comment (a `//` inside a string literal ends the
/// code too: the core's code has none that matters here).
fn code(line: &str) -> &str {
    line.find("//").map_or(line, |at| &line[..at])
}

/// The top-level core modules `line` names through `crate::` (plain or in a
/// `crate::{a::..., b}` group), or through `super::` from a top-level module file.
fn named_modules(line: &str, top_level_file: bool) -> Vec<String> {
    let mut names = Vec::new();
    let mut prefixes = vec!["crate::"];
    if top_level_file {
        prefixes.push("super::");
    }
    for prefix in prefixes {
        let mut rest = line;
        while let Some(at) = rest.find(prefix) {
            let before = rest[..at].chars().last();
            rest = &rest[at + prefix.len()..];
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                continue;
            }
            if let Some(group) = rest.strip_prefix('{') {
                let inner = group.split('}').next().unwrap_or("");
                let mut depth = 0;
                let mut item = String::new();
                for c in inner.chars().chain([',']) {
                    match c {
                        '{' => depth += 1,
                        '}' => depth -= 1,
                        ',' if depth == 0 => {
                            names.push(ident(item.trim()));
                            item.clear();
                            continue;
                        }
                        _ => {}
                    }
                    item.push(c);
                }
            } else {
                names.push(ident(rest));
            }
        }
    }
    names.retain(|name| !name.is_empty());
    names
}

/// The identifier `text` starts with.
fn ident(text: &str) -> String {
    text.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect()
}

fn layer_of(module: &str) -> Option<usize> {
    CORE_LAYERS.iter().position(|layer| layer.contains(&module))
}

/// The violations of the core's layering in the file `label` (under the
/// core's `src/`, its text `text`), one message each.
fn core_violations(label: &str, text: &str) -> Vec<String> {
    let module = label.split('/').next().unwrap_or("").trim_end_matches(".rs").to_string();
    let top_level_file = label.matches('/').count() == 1 && label.ends_with("/mod.rs") || !label.contains('/');
    let mut found = Vec::new();
    let Some(own) = layer_of(&module) else {
        if module != "lib" {
            found.push(format!("{label}: module `{module}` is in no layer of CORE_LAYERS"));
        }
        return found;
    };
    for (number, line) in text.lines().enumerate() {
        let line = code(line);
        for named in named_modules(line, top_level_file) {
            if named == module {
                continue;
            }
            match layer_of(&named) {
                Some(layer) if layer < own => {}
                Some(_) => found.push(format!("{label}:{}: `{module}` names `{named}`, which is not below it (`{}`)", number + 1, line.trim())),
                None => {}
            }
        }
        for name in NOT_IN_CORE {
            if words(line).any(|word| word == *name) {
                found.push(format!("{label}:{}: the core names `{name}` (`{}`)", number + 1, line.trim()));
            }
        }
        if line.contains("#[path") {
            found.push(format!("{label}:{}: a module included by #[path]", number + 1));
        }
    }
    found
}

fn words(line: &str) -> impl Iterator<Item = &str> {
    line.split(|c: char| !(c.is_alphanumeric() || c == '_')).filter(|word| !word.is_empty())
}

#[test]
fn core_modules_name_only_lower_layers() {
    let src = root().join("crates/core/src");
    let mut found = Vec::new();
    let files = rust_files(&src);
    assert!(files.len() > 30, "only {} files under {}", files.len(), src.display());
    for path in files {
        let label = path.strip_prefix(&src).expect("under src").to_string_lossy().replace('\\', "/");
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        found.extend(core_violations(&label, &text));
    }
    assert!(found.is_empty(), "layering violations:\n{}", found.join("\n"));
}

/// The workspace crates `manifest` depends on (`name = { path = ... }`), from
/// its `[dependencies]` and `[build-dependencies]`.
fn workspace_dependencies(manifest: &str) -> Vec<String> {
    let mut section = String::new();
    let mut found = Vec::new();
    for line in manifest.lines().map(str::trim) {
        if line.starts_with('[') {
            section = line.to_string();
        } else if (section == "[dependencies]" || section == "[build-dependencies]") && line.contains("path =") {
            found.push(line.split('=').next().unwrap_or("").trim().to_string());
        }
    }
    found
}

#[test]
fn crates_depend_downwards_only() {
    for (dir, allowed) in CRATE_DEPENDENCIES {
        let path = root().join(dir).join("Cargo.toml");
        let manifest = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        for dependency in workspace_dependencies(&manifest) {
            assert!(allowed.contains(&dependency.as_str()), "{dir}/Cargo.toml depends on {dependency}; allowed: {allowed:?}");
        }
    }
}

#[test]
fn no_module_is_included_by_path() {
    for dir in ["crates/ir", "crates/build", "crates/models", "src"] {
        for path in rust_files(&root().join(dir)) {
            let text = std::fs::read_to_string(&path).expect("source");
            assert!(!text.lines().any(|line| code(line).contains("#[path")), "{}: a module included by #[path]", path.display());
        }
    }
}

#[test]
fn the_checker_finds_what_it_must() {
    let upward = core_violations("qp/riccati/kkt.rs", "use crate::ocp::dense::axpy;\nuse crate::linalg::kernels::Kernels;\n");
    assert_eq!(upward.len(), 1, "{upward:?}");
    assert!(upward[0].starts_with("qp/riccati/kkt.rs:1:"), "{upward:?}");
    // The condensing solver lives in `qp`: it may read the stage-wise QP, not the OCP's configuration.
    let condensing = core_violations("qp/condensing/layout.rs", "use crate::{qp::OcpQp, ocp::OcpConfig};\n");
    assert_eq!(condensing.len(), 1, "{condensing:?}");
    let peer = core_violations("model/mod.rs", "pub use super::qp::QpStatus; // a peer\n");
    assert_eq!(peer.len(), 1, "{peer:?}");
    let grouped = core_violations("linalg/dense.rs", "use crate::{linalg::kernels, controller::Nmpc};\n");
    assert_eq!(grouped.len(), 1, "{grouped:?}");
    let model_name = core_violations("controller/nmpc.rs", "type Default = crate::model::Lol;\n");
    assert_eq!(model_name.len(), 1, "{model_name:?}");
    let comment = core_violations("qp/mod.rs", "// see crate::controller and the lol model\n");
    assert!(comment.is_empty(), "{comment:?}");
    let deep_super = core_violations("ocp/sens_chain.rs", "use super::kernels::Kernels;\n");
    assert!(deep_super.is_empty(), "`super` of a nested file is its own module: {deep_super:?}");
    assert_eq!(workspace_dependencies("[dependencies]\na = { path = \"../a\" }\nb = \"1\"\n[dev-dependencies]\nc = { path = \"c\" }\n"), ["a"]);
}
