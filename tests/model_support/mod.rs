//! Fixtures shared by the generated-model tests: the golden points CasADi
//! evaluated (`generated/<model>.golden.json`) as [`Arguments`].

#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::PathBuf;

use lolnmpc::models::Arguments;
use serde::Deserialize;

/// One golden point: the arguments and CasADi's outputs, by function and output.
#[derive(Deserialize)]
pub struct GoldenPoint {
    /// What the point exercises (`hover`, `random 3`, ...).
    pub label: String,
    x: Vec<f64>,
    x1: Vec<f64>,
    u: Vec<f64>,
    p: Vec<f64>,
    dt: Vec<f64>,
    xref: Vec<f64>,
    uref: Vec<f64>,
    r: Vec<f64>,
    meas: Vec<f64>,
    /// CasADi's values: function -> output -> dense column-major values.
    pub outputs: BTreeMap<String, BTreeMap<String, Vec<f64>>>,
}

/// A model's golden file.
#[derive(Deserialize)]
pub struct Golden {
    /// The model's name.
    pub model: String,
    /// The CasADi version that evaluated the points.
    pub casadi_version: String,
    /// The points.
    pub points: Vec<GoldenPoint>,
}

impl GoldenPoint {
    /// The point's arguments (`dt` is stored as a 1-vector).
    pub fn arguments(&self) -> Arguments {
        assert_eq!(self.dt.len(), 1, "golden point {}: dt must have one entry", self.label);
        Arguments {
            x: self.x.clone(),
            x1: self.x1.clone(),
            u: self.u.clone(),
            p: self.p.clone(),
            dt: self.dt[0],
            xref: self.xref.clone(),
            uref: self.uref.clone(),
            r: self.r.clone(),
            meas: self.meas.clone(),
        }
    }
}

/// `generated/<file>` in this repository.
pub fn generated(file: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("generated").join(file)
}

/// Reads `generated/<model>.golden.json`.
pub fn golden(model: &str) -> Golden {
    let path = generated(&format!("{model}.golden.json"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let golden: Golden = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(golden.model, model, "{}: wrong model name", path.display());
    golden
}
