//! `config/lol_d.toml` is lol's tuned configuration unchanged (the fair
//! comparison with `lolnmpc fly --model lol`), apart from its header and the
//! model it names; and the flight's loader accepts it for `LolD`.

use std::path::Path;

use lolnmpc::controller::Nmpc;
use lolnmpc::experiment::Tuning;
use lolnmpc_custom_model::lol_d::LolD;

/// The file's lines from `model = ...` on, with the model line dropped.
fn body(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let lines: Vec<&str> = text.lines().collect();
    let start = lines.iter().position(|l| l.starts_with("model = ")).unwrap_or_else(|| panic!("{}: no model line", path.display()));
    lines[start + 1..].iter().map(|l| l.to_string()).collect()
}

#[test]
fn lol_d_flies_lols_tuned_configuration() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let lol = root.join("../../config/tuning/tuned/lol.toml");
    let lol_d = root.join("config/lol_d.toml");
    assert_eq!(body(&lol_d), body(&lol), "config/lol_d.toml differs from {}: copy it again", lol.display());
    let tuning = Tuning::load_for::<LolD>(root.join("config").to_str().expect("UTF-8 path")).expect("config/lol_d.toml loads for LolD");
    assert!(tuning.params.iter().any(|(name, value)| name == "kd_x" && *value == 0.0015), "kd_x from the file");
    let settings = tuning.settings().expect("settings");
    Nmpc::<LolD>::new(&settings).expect("every name in the file is one of LolD's");
}
