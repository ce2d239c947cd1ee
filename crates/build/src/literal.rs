//! Rust source literals for values taken from the IR.

/// An exact `f64` literal: the shortest round-trip decimal (`{:?}`), always
/// with a `.` or an exponent; named constants for infinities and NaN.
pub fn float(value: f64) -> String {
    if value.is_nan() {
        "f64::NAN".to_string()
    } else if value == f64::INFINITY {
        "f64::INFINITY".to_string()
    } else if value == f64::NEG_INFINITY {
        "f64::NEG_INFINITY".to_string()
    } else {
        let text = format!("{value:?}");
        if text.contains(['.', 'e', 'E']) {
            text
        } else {
            format!("{text}.0")
        }
    }
}

/// A string literal (Rust's `Debug` escaping is valid Rust syntax).
pub fn string(value: &str) -> String {
    format!("{value:?}")
}

/// `value` on one line, safe inside a `//` or `///` comment.
pub fn comment(value: &str) -> String {
    value.chars().map(|c| if c.is_control() { ' ' } else { c }).collect()
}

/// A slice literal `&[a, b, ...]` of already rendered items.
pub fn slice(items: impl IntoIterator<Item = String>) -> String {
    format!("&[{}]", items.into_iter().collect::<Vec<_>>().join(", "))
}

/// An array literal `[a, b, ...]` of already rendered items.
pub fn array(items: impl IntoIterator<Item = String>) -> String {
    format!("[{}]", items.into_iter().collect::<Vec<_>>().join(", "))
}

/// `Bound { lower, upper }` with unbounded ends as infinities.
pub fn bound(lower: Option<f64>, upper: Option<f64>) -> String {
    format!(
        "Bound {{ lower: {}, upper: {} }}",
        float(lower.unwrap_or(f64::NEG_INFINITY)),
        float(upper.unwrap_or(f64::INFINITY))
    )
}

/// A model name in UpperCamelCase (`motor_speed` -> `MotorSpeed`).
pub fn upper_camel(name: &str) -> String {
    name.split('_')
        .map(|part| {
            let mut chars = part.chars();
            match chars.next() {
                Some(first) => first.to_ascii_uppercase().to_string() + chars.as_str(),
                None => String::new(),
            }
        })
        .collect()
}
