//! The native trajectory CSV format (see docs/trajectory-csv.md): a header
//! of named columns, then one row per sample; numbers are written in Rust's
//! shortest round-trip form, so writing then reading is bit-exact.

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::{Vector3, Vector4};

use super::csv_fields::{check_quaternion, check_time, fields, numbered_lines, parse_row, read_text};
use super::csv_ranges::check_ranges;
use super::sample::Sample;
use super::{Fields, TrajError, Trajectory};

/// The required columns, in the order they are written.
const REQUIRED: [&str; 10] = [
    "t", "p_x", "p_y", "p_z", "v_x", "v_y", "v_z", "a_x", "a_y", "a_z",
];

/// The optional column groups, in the order they are written; a group is
/// present with all its columns or not at all.
const GROUPS: [(&str, &[&str]); 6] = [
    ("jerk", &["j_x", "j_y", "j_z"]),
    ("snap", &["s_x", "s_y", "s_z"]),
    ("q", &["q_w", "q_x", "q_y", "q_z"]),
    ("w", &["w_x", "w_y", "w_z"]),
    ("f", &["f_1", "f_2", "f_3", "f_4"]),
    ("heading", &["heading", "heading_rate"]),
];

fn has_group(fields: &Fields, name: &str) -> bool {
    match name {
        "jerk" => fields.jerk,
        "snap" => fields.snap,
        "q" => fields.q,
        "w" => fields.w,
        "f" => fields.f,
        _ => fields.heading,
    }
}

/// The header line's column names of a trajectory with `fields`.
fn columns(fields: &Fields) -> Vec<&'static str> {
    let mut c: Vec<&str> = REQUIRED.to_vec();
    for (name, cols) in GROUPS {
        if has_group(fields, name) {
            c.extend_from_slice(cols);
        }
    }
    c
}

/// The native CSV text of `traj`.
pub fn to_native_csv(traj: &Trajectory) -> String {
    let fl = traj.fields();
    let mut out = columns(&fl).join(",");
    out.push('\n');
    for s in traj.samples() {
        let mut row: Vec<f64> = vec![s.t];
        row.extend(s.p.iter().chain(s.v.iter()).chain(s.a.iter()));
        for x in [s.jerk, s.snap].into_iter().flatten() {
            row.extend(x.iter());
        }
        if let Some(q) = s.q {
            row.extend(q.iter());
        }
        if let Some(w) = s.w {
            row.extend(w.iter());
        }
        if let Some(f) = s.f {
            row.extend(f.iter());
        }
        if fl.heading {
            row.extend([s.heading, s.heading_rate]);
        }
        for (i, x) in row.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            write!(out, "{x:?}").expect("writing to a String");
        }
        out.push('\n');
    }
    out
}

/// Writes `traj` to `path` in the native format.
pub fn write_native_csv(traj: &Trajectory, path: &Path) -> Result<(), TrajError> {
    std::fs::write(path, to_native_csv(traj)).map_err(|source| TrajError::Io {
        file: path.to_path_buf(),
        source,
    })
}

/// Reads a native CSV file.
pub fn read_native_csv(path: &Path) -> Result<Trajectory, TrajError> {
    parse_native_csv(path, &read_text(path)?)
}

/// Parses native CSV `text` (read from `path`, named in errors).
pub fn parse_native_csv(path: &Path, text: &str) -> Result<Trajectory, TrajError> {
    let mut lines = numbered_lines(text);
    let (hline, header) = lines
        .next()
        .ok_or_else(|| TrajError::format(path, 1, 0, "an empty file", "a header line"))?;
    let names = fields(header);
    let index = |name: &str| names.iter().position(|n| *n == name);
    for (i, n) in names.iter().enumerate() {
        let known = REQUIRED.contains(n) || GROUPS.iter().any(|(_, c)| c.contains(n));
        if !known || names[..i].contains(n) {
            let what = if known {
                "a repeated column"
            } else {
                "an unknown column"
            };
            return Err(TrajError::format(
                path,
                hline,
                i + 1,
                format!("{what} `{n}`"),
                format!(
                    "the columns of docs/trajectory-csv.md: {}",
                    REQUIRED.join(",")
                ),
            ));
        }
    }
    let mut req = [0usize; 10];
    for (k, name) in REQUIRED.iter().enumerate() {
        req[k] = index(name).ok_or_else(|| {
            TrajError::format(
                path,
                hline,
                0,
                format!("no column `{name}`"),
                format!("the required columns {}", REQUIRED.join(",")),
            )
        })?;
    }
    let mut groups: Vec<Option<Vec<usize>>> = Vec::new();
    for (gname, cols) in GROUPS {
        let found: Vec<Option<usize>> = cols.iter().map(|c| index(c)).collect();
        if found.iter().all(Option::is_none) {
            groups.push(None);
        } else if let Some(k) = found.iter().position(Option::is_none) {
            return Err(TrajError::format(
                path,
                hline,
                0,
                format!("no column `{}` of group {gname}", cols[k]),
                format!("all of {}", cols.join(",")),
            ));
        } else {
            groups.push(Some(found.into_iter().flatten().collect()));
        }
    }
    let mut samples = Vec::new();
    let (mut previous, mut first) = (None, None);
    for (no, line) in lines {
        let x = parse_row(path, no, line, names.len(), false)?;
        check_ranges(path, no, 1, &names, &x)?;
        let v3 = |c: &[usize]| Vector3::new(x[c[0]], x[c[1]], x[c[2]]);
        let v4 = |c: &[usize]| Vector4::new(x[c[0]], x[c[1]], x[c[2]], x[c[3]]);
        let t = x[req[0]];
        check_time(path, no, req[0] + 1, t, previous, first)?;
        previous = Some(t);
        first = first.or(Some(t));
        let mut s = Sample::kinematic(t, v3(&req[1..4]), v3(&req[4..7]), v3(&req[7..10]));
        s.jerk = groups[0].as_deref().map(v3);
        s.snap = groups[1].as_deref().map(v3);
        s.q = groups[2].as_deref().map(v4);
        if let (Some(q), Some(c)) = (&s.q, &groups[2]) {
            check_quaternion(path, no, c[0] + 1, q)?;
        }
        s.w = groups[3].as_deref().map(v3);
        s.f = groups[4].as_deref().map(v4);
        if let Some(h) = &groups[5] {
            s.heading = x[h[0]];
            s.heading_rate = x[h[1]];
        }
        samples.push(s);
    }
    if samples.len() < 2 {
        return Err(TrajError::format(
            path,
            hline,
            0,
            format!("{} data rows", samples.len()),
            "at least 2 data rows",
        ));
    }
    Trajectory::new(samples, groups[5].is_some())
}
