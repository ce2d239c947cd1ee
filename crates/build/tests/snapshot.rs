//! Snapshots of the rendered Rust: the emitter fixture (every op of the IR
//! schema, `tests/fixtures/emitter_ops.ir.json`) rendered by [`Config`] must
//! equal `tests/fixtures/expected/`, byte for byte. A change of the emitter or
//! the templates shows up here as a diff to review; after reviewing it,
//! `LOLNMPC_BLESS=1 cargo test -p lolnmpc-build --test snapshot` rewrites the
//! expected files. (That the rendered code computes what CasADi computes is
//! checked by the models crate's `emitter_ops` test.)

use std::path::{Path, PathBuf};

use lolnmpc_build::Config;

fn manifest_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh directory under the system's temporary one.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lolnmpc-build-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch directory");
    dir
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn rendered_code_matches_the_snapshots() {
    let out = scratch("snapshot");
    // Relative, as a build script gives it: the label in the headers stays machine independent.
    std::env::set_current_dir(manifest_dir()).expect("package directory");
    let names = Config::new().ir_dir("tests/fixtures").out_dir(&out).rerun_if_changed(false).compile().expect("renders");
    assert_eq!(names, ["emitter_ops"]);
    let expected = manifest_dir().join("tests/fixtures/expected");
    let bless = std::env::var_os("LOLNMPC_BLESS").is_some();
    for file in ["emitter_ops.rs", "models.rs"] {
        let rendered = read(&out.join(file));
        if bless {
            std::fs::write(expected.join(file), &rendered).expect("bless");
            continue;
        }
        let snapshot = read(&expected.join(file));
        if rendered != snapshot {
            let line = rendered.lines().zip(snapshot.lines()).position(|(a, b)| a != b).map_or_else(|| rendered.lines().count().min(snapshot.lines().count()), |i| i);
            panic!(
                "{file} differs from tests/fixtures/expected/{file} from line {}:\n  rendered: {}\n  snapshot: {}\n(review, then LOLNMPC_BLESS=1 cargo test -p lolnmpc-build --test snapshot)",
                line + 1,
                rendered.lines().nth(line).unwrap_or("<end>"),
                snapshot.lines().nth(line).unwrap_or("<end>")
            );
        }
    }
}

#[test]
fn unchanged_output_is_not_rewritten() {
    let out = scratch("unchanged");
    let ir_dir = manifest_dir().join("tests/fixtures");
    Config::new().ir_dir(&ir_dir).out_dir(&out).rerun_if_changed(false).compile().expect("renders");
    // A second render of the same IR leaves the file's modification time alone.
    let target = out.join("emitter_ops.rs");
    let before = std::fs::metadata(&target).expect("rendered").modified().expect("mtime");
    std::thread::sleep(std::time::Duration::from_millis(20));
    Config::new().ir_dir(&ir_dir).out_dir(&out).rerun_if_changed(false).compile().expect("renders again");
    assert_eq!(std::fs::metadata(&target).expect("rendered").modified().expect("mtime"), before, "unchanged output was written again");
    // A changed file is rewritten.
    std::fs::write(&target, "stale").expect("stale");
    Config::new().ir_dir(&ir_dir).out_dir(&out).rerun_if_changed(false).compile().expect("renders a third time");
    assert_ne!(read(&target), "stale");
}

#[test]
fn a_bad_ir_file_is_named_with_the_regeneration_command() {
    let dir = scratch("bad");
    std::fs::write(dir.join("broken.ir.json"), "{\"schema_version\": 1}").expect("fixture");
    let error = Config::new().ir_dir(&dir).out_dir(dir.join("out")).rerun_if_changed(false).compile().expect_err("refused").to_string();
    assert!(error.contains("broken.ir.json"), "{error}");
    assert!(error.contains("python -m lolnmpc_codegen"), "{error}");
}

#[test]
fn an_unset_ir_dir_is_misuse() {
    let error = Config::new().out_dir(scratch("unset")).compile().expect_err("refused").to_string();
    assert!(error.contains("Config::ir_dir"), "{error}");
}

/// The emitter fixture's IR with `edit` applied to its text, as `<model>.ir.json` in `dir`.
fn edited_fixture(dir: &Path, model: &str, edit: impl Fn(String) -> String) {
    let text = read(&manifest_dir().join("tests/fixtures/emitter_ops.ir.json"));
    let text = edit(text.replace("\"model\": \"emitter_ops\"", &format!("\"model\": \"{model}\"")));
    std::fs::write(dir.join(format!("{model}.ir.json")), text).expect("fixture");
}

#[test]
fn a_model_without_a_group_the_runtime_fills_is_named() {
    let dir = scratch("no_f_esc");
    // A measurement whose ESC channels are called `rpm`: valid IR, but the simulator fills `f_esc`.
    edited_fixture(&dir, "renamed", |text| text.replace("\"f_esc\"", "\"rpm\""));
    let error = Config::new().ir_dir(&dir).out_dir(dir.join("out")).rerun_if_changed(false).compile().expect_err("refused").to_string();
    for part in ["renamed.ir.json", "measurement.groups", "no group `f_esc`", "p, q, v, w, f_esc, i_rate"] {
        assert!(error.contains(part), "missing {part:?} in: {error}");
    }
}

#[test]
fn models_of_one_registry_must_share_their_layouts() {
    let dir = scratch("two_layouts");
    edited_fixture(&dir, "first", |text| text);
    // The same model with a body-rate limit on one command component.
    let limited = "{\"name\": \"c1\", \"unit\": \"1\", \"lower\": -6.0, \"upper\": 6.0}";
    edited_fixture(&dir, "second", |text| text.replace("{\"name\": \"c1\", \"unit\": \"1\", \"lower\": null, \"upper\": null}", limited));
    let error = Config::new().ir_dir(&dir).out_dir(dir.join("out")).rerun_if_changed(false).compile().expect_err("refused").to_string();
    for part in ["second.ir.json", "COMMAND", "first.ir.json", "same reference, measurement and command layout"] {
        assert!(error.contains(part), "missing {part:?} in: {error}");
    }
    // Each renders on its own (no registry to share).
    Config::new().ir_dir(&dir).out_dir(dir.join("alone")).registry(false).rerun_if_changed(false).compile().expect("renders");
}
