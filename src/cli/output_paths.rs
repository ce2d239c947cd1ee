//! Output paths, checked before any work starts: a run that would end in
//! "cannot write" fails at once, naming the option and the path.

use std::path::Path;

use super::CliError;

/// Creates the output folder `dir` of `option` (and its parents) and checks
/// that a file can be written in it.
pub fn prepare_dir(option: &str, dir: &Path) -> Result<(), CliError> {
    let fail = |what: String| -> CliError { format!("{option} {}: {what}", dir.display()).into() };
    if dir.exists() && !dir.is_dir() {
        return Err(fail("exists and is not a folder; expected a folder for the output files".into()));
    }
    std::fs::create_dir_all(dir).map_err(|e| fail(format!("cannot create the output folder: {e}")))?;
    let probe = dir.join(format!(".lolnmpc-write-check-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(|e| fail(format!("cannot write in the output folder: {e}")))?;
    std::fs::remove_file(&probe).map_err(|e| fail(format!("cannot write in the output folder: {e}")))
}

/// Checks that the output file `file` of `option` can be written: not a
/// folder, its folder exists, and it can be opened for writing (a file that
/// did not exist is removed again).
pub fn check_file(option: &str, file: &Path) -> Result<(), CliError> {
    let fail = |what: String| -> CliError { format!("{option} {}: {what}", file.display()).into() };
    if file.as_os_str().is_empty() {
        return Err(fail("an empty path; expected a file to write".into()));
    }
    if file.is_dir() {
        return Err(fail("is a folder; expected a file to write".into()));
    }
    if let Some(parent) = file.parent().filter(|p| !p.as_os_str().is_empty()) {
        if !parent.is_dir() {
            return Err(fail(format!("its folder {} does not exist", parent.display())));
        }
    }
    let existed = file.exists();
    std::fs::OpenOptions::new()
        .append(true)
        .create(true)
        .open(file)
        .map_err(|e| fail(format!("cannot write the file: {e}")))?;
    if !existed {
        std::fs::remove_file(file).map_err(|e| fail(format!("cannot write the file: {e}")))?;
    }
    Ok(())
}
