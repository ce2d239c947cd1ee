//! The physical range of every value a trajectory file holds, by column
//! name: a quadrotor's reference stays within 10 km of the origin, 100 m/s,
//! 200 m/s^2 (20 g), and so on, far beyond any trajectory flown (the paper's
//! reach 30 m/s and 5 g) and far inside what the arithmetic of a flight can
//! hold. A value outside its range is an error naming the file, line,
//! column and field.

use std::path::Path;

use super::TrajError;

/// `(column name prefix, largest magnitude, what it is)`, first match wins.
const LIMITS: &[(&str, f64, &str)] = &[
    ("heading_rate", 100.0, "rad/s"),
    ("heading", 1e4, "rad"),
    ("t", 1e6, "s"),
    ("p_", 1e4, "m"),
    ("v_", 100.0, "m/s"),
    ("a_rot_", f64::INFINITY, ""),
    ("a_", 200.0, "m/s^2"),
    ("j_", 1e5, "m/s^3"),
    ("s_", 1e7, "m/s^4"),
    ("w_", 100.0, "rad/s"),
    ("f_", 1000.0, "N"),
    ("u_", 1000.0, "N"),
];

/// The largest magnitude and unit of column `name`, if it is a column the
/// importers read (`t` matches only itself).
fn limit(name: &str) -> Option<(f64, &'static str)> {
    LIMITS
        .iter()
        .find(|(prefix, ..)| if *prefix == "t" { name == "t" } else { name.starts_with(prefix) })
        .filter(|(_, magnitude, _)| magnitude.is_finite())
        .map(|&(_, magnitude, unit)| (magnitude, unit))
}

/// `value` as a reader would type it: `1e9`, `-1e308`, `0.5`.
fn short(value: f64) -> String {
    if value != 0.0 && !(1e-4..1e6).contains(&value.abs()) {
        format!("{value:e}")
    } else {
        value.to_string()
    }
}

/// Checks each of `values` (line `line_no`, the fields named `names`, in
/// column order from `first_column`) against the range of its column.
pub(crate) fn check_ranges(
    path: &Path,
    line_no: usize,
    first_column: usize,
    names: &[&str],
    values: &[f64],
) -> Result<(), TrajError> {
    for (i, (name, &value)) in names.iter().zip(values).enumerate() {
        let Some((magnitude, unit)) = limit(name) else { continue };
        if value.abs() > magnitude {
            return Err(TrajError::format(
                path,
                line_no,
                first_column + i,
                format!("{name} = {}", short(value)),
                format!("|{name}| <= {magnitude} {unit} (the physical range of a quadrotor's reference)"),
            ));
        }
    }
    Ok(())
}
