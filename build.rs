//! Renders generated/*.ir.json into OUT_DIR (bootstrap: no models yet).
fn main() {
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").unwrap()).join("models.rs");
    std::fs::write(out, "").unwrap();
    println!("cargo:rerun-if-changed=build.rs");
}
