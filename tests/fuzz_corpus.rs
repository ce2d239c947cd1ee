//! The fuzzers' smoke run for CI (stable Rust, no cargo-fuzz): every file of
//! the committed corpus (`fuzz/corpus/<target>/*`) and every input the
//! fuzzers once crashed on (`fuzz/regressions/<target>/*`) goes through the
//! fuzz targets' own entry points (`fuzz/src/lib.rs`, included here), and
//! must be accepted or rejected with an error naming the input; a panic
//! fails the test.
#![cfg(feature = "cli")]

#[path = "../fuzz/src/lib.rs"]
mod entries;

use std::path::Path;

type Entry = fn(&[u8]) -> Result<(), String>;

/// Each target, its entry point and how its errors name what is wrong (one
/// of these in every message): the input's label (also in the entry
/// points' own "not UTF-8"), `stdin` for `model eval`, or for tuning values
/// the controller rejects, the parameter (the controller does not know the file).
const TARGETS: &[(&str, Entry, &[&str])] = &[
    ("ir", entries::ir, &[entries::LABEL]),
    ("traj_csv", entries::traj_csv, &[entries::LABEL]),
    ("vehicle_toml", entries::vehicle_toml, &[entries::LABEL]),
    ("tuning_toml", entries::tuning_toml, &[entries::LABEL, "invalid NMPC setting `param."]),
    ("model_eval", entries::model_eval, &["stdin", entries::LABEL]),
];

/// The files of `dir` (none if it does not exist), sorted.
fn files(dir: &Path) -> Vec<std::path::PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    let mut files: Vec<_> = entries.map(|e| e.unwrap().path()).filter(|p| p.is_file()).collect();
    files.sort();
    files
}

#[test]
fn every_corpus_and_regression_input_is_accepted_or_cleanly_rejected() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz");
    for &(target, entry, names) in TARGETS {
        let corpus = files(&root.join("corpus").join(target));
        assert!(!corpus.is_empty(), "no corpus for fuzz target {target}");
        let regressions = files(&root.join("regressions").join(target));
        let (mut accepted, mut rejected) = (0, 0);
        for file in corpus.iter().chain(&regressions) {
            let data = std::fs::read(file).unwrap();
            match entry(&data) {
                Ok(()) => accepted += 1,
                Err(message) => {
                    assert!(names.iter().any(|n| message.contains(n)), "{}: error names none of {names:?}: {message}", file.display());
                    rejected += 1;
                }
            }
        }
        println!("{target}: {} corpus + {} regression inputs, {accepted} accepted, {rejected} rejected", corpus.len(), regressions.len());
        assert!(accepted > 0, "{target}: the corpus holds no valid input (the fuzzer would not get past the parser)");
    }
}
