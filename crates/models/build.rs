//! Renders the paper's models (`generated/*.ir.json` at the repository root)
//! into `OUT_DIR` with `lolnmpc-build`, as a user's model crate would, and the
//! emitter fixture into `OUT_DIR/fixtures/` for the unit test `emitter_ops`.

use lolnmpc_build::Config;

fn main() {
    let fixtures = std::path::PathBuf::from(std::env::var("OUT_DIR").unwrap_or_default()).join("fixtures");
    let result = Config::new()
        .ir_dir("../../generated")
        .compile()
        .and_then(|_| Config::new().ir_dir("../build/tests/fixtures").out_dir(fixtures).registry(false).compile());
    if let Err(error) = result {
        eprintln!("error: {error}");
        std::process::exit(1);
    }
}
