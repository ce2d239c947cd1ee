//! Renders `generated/*.ir.json` (made from `models.py` by
//! `python -m lolnmpc_codegen`) into `OUT_DIR` with `lolnmpc-build`.

fn main() {
    if let Err(error) = lolnmpc_build::Config::new().ir_dir("generated").compile() {
        eprintln!("error: {error}");
        std::process::exit(1);
    }
}
