//! Import of the paper's three trajectory formats and format auto-detection.
//!
//! - cpc: header row; columns `t, p_*, q_w..q_z, v_*, w_*, a_lin_*, a_rot_*,
//!   u_1..u_4` (rotor thrusts, N, taken in file order), then planner
//!   internals (ignored); variable time step.
//! - pmm: no header, 10 columns `t, p(3), v(3), a(3)`, 1 ms step.
//! - poly: no header, no time, 14 values each followed by a comma
//!   `p(3), v(3), a(3), jerk(3), heading, heading_rate`, 100 Hz (t = k / 100).

use std::path::Path;

use nalgebra::{Vector3, Vector4};

use super::csv_fields::{check_quaternion, check_time, fields, numbered_lines, parse_row, read_text};
use super::csv_native::parse_native_csv;
use super::csv_ranges::check_ranges;
use super::sample::Sample;
use super::{TrajError, Trajectory};

/// Sample period of the paper's Poly files (s).
pub const POLY_FILE_DT: f64 = 0.01;

/// The columns of the paper's PMM files.
const PMM_COLUMNS: [&str; 10] = ["t", "p_x", "p_y", "p_z", "v_x", "v_y", "v_z", "a_x", "a_y", "a_z"];

/// The values of the paper's Poly files.
const POLY_COLUMNS: [&str; 14] = [
    "p_x", "p_y", "p_z", "v_x", "v_y", "v_z", "a_x", "a_y", "a_z", "j_x", "j_y", "j_z", "heading", "heading_rate",
];

/// A trajectory file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrajFormat {
    /// This crate's format (docs/trajectory-csv.md).
    Native,
    /// The paper's CPC files.
    Cpc,
    /// The paper's PMM files.
    Pmm,
    /// The paper's Poly files.
    Poly,
}

/// Detects the format from the first non-empty line: a header (a line with a
/// field `t`, in any column) with `a_lin_x` is cpc, another header native;
/// without a header, 10 fields are pmm and 14 values with a trailing comma
/// poly.
pub fn detect_format(path: &Path, text: &str) -> Result<TrajFormat, TrajError> {
    let (no, first) = numbered_lines(text)
        .next()
        .ok_or_else(|| TrajError::format(path, 1, 0, "an empty file", "a trajectory"))?;
    let f = fields(first);
    if f.contains(&"t") {
        return Ok(if f.contains(&"a_lin_x") {
            TrajFormat::Cpc
        } else {
            TrajFormat::Native
        });
    }
    match (f.len(), f.last()) {
        (10, _) => Ok(TrajFormat::Pmm),
        (15, Some(&"")) => Ok(TrajFormat::Poly),
        (n, _) => Err(TrajError::format(
            path,
            no,
            0,
            format!("{n} fields and no header"),
            "a header with a column `t` (native, cpc), 10 fields (pmm) or 14 values with a trailing comma (poly)",
        )),
    }
}

/// Reads a trajectory file of any supported format (auto-detected).
pub fn read_trajectory(path: &Path) -> Result<(Trajectory, TrajFormat), TrajError> {
    parse_trajectory(path, &read_text(path)?)
}

/// Parses trajectory `text` of any supported format (auto-detected, as
/// [`read_trajectory`] does); `path` names its origin in errors.
pub fn parse_trajectory(path: &Path, text: &str) -> Result<(Trajectory, TrajFormat), TrajError> {
    let format = detect_format(path, text)?;
    let traj = match format {
        TrajFormat::Native => parse_native_csv(path, text)?,
        TrajFormat::Cpc => parse_cpc(path, text)?,
        TrajFormat::Pmm => parse_headerless(path, text, false)?,
        TrajFormat::Poly => parse_headerless(path, text, true)?,
    };
    Ok((traj, format))
}

/// Parses the paper's CPC format.
pub fn parse_cpc(path: &Path, text: &str) -> Result<Trajectory, TrajError> {
    let mut lines = numbered_lines(text);
    let (hline, header) = lines
        .next()
        .ok_or_else(|| TrajError::format(path, 1, 0, "an empty file", "a header line"))?;
    let names = fields(header);
    let wanted = [
        "t", "p_x", "p_y", "p_z", "q_w", "q_x", "q_y", "q_z", "v_x", "v_y", "v_z", "w_x", "w_y",
        "w_z", "a_lin_x", "a_lin_y", "a_lin_z", "u_1", "u_2", "u_3", "u_4",
    ];
    let mut c = [0usize; 21];
    for (k, name) in wanted.iter().enumerate() {
        c[k] = names.iter().position(|n| n == name).ok_or_else(|| {
            TrajError::format(
                path,
                hline,
                0,
                format!("no column `{name}`"),
                "the cpc columns t, p, q, v, w, a_lin, u",
            )
        })?;
    }
    let mut samples = Vec::new();
    let (mut previous, mut first) = (None, None);
    for (no, line) in lines {
        let x = parse_row(path, no, line, names.len(), false)?;
        check_ranges(path, no, 1, &names, &x)?;
        let v3 = |i: usize| Vector3::new(x[c[i]], x[c[i + 1]], x[c[i + 2]]);
        let v4 = |i: usize| Vector4::new(x[c[i]], x[c[i + 1]], x[c[i + 2]], x[c[i + 3]]);
        let t = x[c[0]];
        check_time(path, no, c[0] + 1, t, previous, first)?;
        previous = Some(t);
        first = first.or(Some(t));
        let mut s = Sample::kinematic(t, v3(1), v3(8), v3(14));
        let q = v4(4);
        check_quaternion(path, no, c[4] + 1, &q)?;
        s.q = Some(q);
        s.w = Some(v3(11));
        s.f = Some(v4(17));
        samples.push(s);
    }
    finish(path, hline, samples, false)
}

/// Parses the paper's PMM (`poly = false`) or Poly (`poly = true`) format.
pub fn parse_headerless(path: &Path, text: &str, poly: bool) -> Result<Trajectory, TrajError> {
    let mut samples = Vec::new();
    let (mut previous, mut first) = (None, None);
    let mut last_line = 1;
    for (k, (no, line)) in numbered_lines(text).enumerate() {
        last_line = no;
        let s = if poly {
            let x = parse_row(path, no, line, 14, true)?;
            check_ranges(path, no, 1, &POLY_COLUMNS, &x)?;
            let v3 = |i: usize| Vector3::new(x[i], x[i + 1], x[i + 2]);
            let t = k as f64 * POLY_FILE_DT;
            // No time column: t = k dt only needs the duration check.
            check_time(path, no, 0, t, None, Some(0.0))?;
            let mut s = Sample::kinematic(t, v3(0), v3(3), v3(6));
            s.jerk = Some(v3(9));
            s.heading = x[12];
            s.heading_rate = x[13];
            s
        } else {
            let x = parse_row(path, no, line, 10, false)?;
            check_ranges(path, no, 1, &PMM_COLUMNS, &x)?;
            let v3 = |i: usize| Vector3::new(x[i], x[i + 1], x[i + 2]);
            check_time(path, no, 1, x[0], previous, first)?;
            previous = Some(x[0]);
            first = first.or(Some(x[0]));
            Sample::kinematic(x[0], v3(1), v3(4), v3(7))
        };
        samples.push(s);
    }
    finish(path, last_line, samples, poly)
}

fn finish(
    path: &Path,
    line: usize,
    samples: Vec<Sample>,
    heading: bool,
) -> Result<Trajectory, TrajError> {
    if samples.len() < 2 {
        return Err(TrajError::format(
            path,
            line,
            0,
            format!("{} data rows", samples.len()),
            "at least 2 data rows",
        ));
    }
    Trajectory::new(samples, heading)
}
