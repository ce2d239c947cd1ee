//! Reading comma-separated lines: fields, numbers and times, each error
//! naming the file, line and column.

use std::path::Path;

use nalgebra::Vector4;

use super::trajectory::MAX_DURATION_S;
use super::TrajError;

/// How far from 1 the norm of a quaternion read from a file may be.
pub(crate) const QUATERNION_NORM_TOLERANCE: f64 = 1e-3;

/// The UTF-8 byte-order mark some editors write at the start of a file.
const BOM: char = '\u{feff}';

/// The text of `path`, or an error naming it: an I/O error, or the line and
/// column of the first byte that is not UTF-8. A leading byte-order mark is
/// accepted (and dropped by [`numbered_lines`]).
pub(crate) fn read_text(path: &Path) -> Result<String, TrajError> {
    if path.is_dir() {
        let source = std::io::Error::new(std::io::ErrorKind::InvalidInput, "is a folder; expected a trajectory CSV file");
        return Err(TrajError::Io { file: path.to_path_buf(), source });
    }
    let bytes = std::fs::read(path).map_err(|source| TrajError::Io {
        file: path.to_path_buf(),
        source,
    })?;
    String::from_utf8(bytes).map_err(|e| {
        let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = valid.iter().filter(|&&b| b == b'\n').count() + 1;
        let line_start = valid.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        let bad = e.as_bytes()[valid.len()];
        TrajError::format(
            path,
            line,
            0,
            format!("the byte 0x{bad:02x} (byte {} of the line), which is not UTF-8", valid.len() - line_start + 1),
            "UTF-8 text (ASCII numbers and column names)",
        )
    })
}

/// The non-empty lines of `text` with their 1-based line numbers (a
/// leading byte-order mark dropped).
pub(crate) fn numbered_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.strip_prefix(BOM)
        .unwrap_or(text)
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
        .filter(|(_, l)| !l.trim().is_empty())
}

/// The comma-separated fields of `line`, trimmed.
pub(crate) fn fields(line: &str) -> Vec<&str> {
    line.split(',').map(str::trim).collect()
}

/// Parses the finite numbers of one data line, expecting exactly `expected`
/// fields (after dropping one empty trailing field when `trailing_comma`).
pub(crate) fn parse_row(
    path: &Path,
    line_no: usize,
    line: &str,
    expected: usize,
    trailing_comma: bool,
) -> Result<Vec<f64>, TrajError> {
    let mut f = fields(line);
    if trailing_comma {
        if f.last() != Some(&"") {
            return Err(TrajError::format(
                path,
                line_no,
                f.len(),
                format!("no trailing comma after {} fields", f.len()),
                format!("{expected} values each followed by a comma"),
            ));
        }
        f.pop();
    }
    if f.len() != expected {
        return Err(TrajError::format(
            path,
            line_no,
            0,
            format!("{} fields", f.len()),
            format!("{expected} fields"),
        ));
    }
    f.iter()
        .enumerate()
        .map(|(i, s)| {
            let x: f64 = s.parse().map_err(|_| {
                TrajError::format(path, line_no, i + 1, format!("`{s}`"), "a number")
            })?;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(TrajError::format(
                    path,
                    line_no,
                    i + 1,
                    format!("`{s}`"),
                    "a finite number",
                ))
            }
        })
        .collect()
}

/// Checks that time `t` (column `column` of line `line_no`) strictly
/// increases after `previous` and lies within [`MAX_DURATION_S`] of `first`,
/// the first row's time.
pub(crate) fn check_time(
    path: &Path,
    line_no: usize,
    column: usize,
    t: f64,
    previous: Option<f64>,
    first: Option<f64>,
) -> Result<(), TrajError> {
    match (previous, first) {
        (Some(p), _) if t <= p => Err(TrajError::format(
            path,
            line_no,
            column,
            format!("time {t} after {p}"),
            "strictly increasing time (no repeated or decreasing time)",
        )),
        (_, Some(t0)) if t - t0 > MAX_DURATION_S => Err(TrajError::format(
            path,
            line_no,
            column,
            format!("time {t}, {} s after the first row's {t0}", t - t0),
            format!("a trajectory of at most {MAX_DURATION_S} s"),
        )),
        _ => Ok(()),
    }
}

/// Checks that the quaternion `q` (its `w` in column `column` of line
/// `line_no`) has unit norm within [`QUATERNION_NORM_TOLERANCE`].
pub(crate) fn check_quaternion(
    path: &Path,
    line_no: usize,
    column: usize,
    q: &Vector4<f64>,
) -> Result<(), TrajError> {
    let norm = q.norm();
    if (norm - 1.0).abs() <= QUATERNION_NORM_TOLERANCE {
        Ok(())
    } else {
        Err(TrajError::format(
            path,
            line_no,
            column,
            format!("a quaternion of norm {norm}"),
            format!("a unit quaternion (norm 1 within {QUATERNION_NORM_TOLERANCE})"),
        ))
    }
}
