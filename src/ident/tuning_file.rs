//! Parameter override files, `config/tuning/<model>.toml`: a comment header
//! saying what produced the file, then one table `[params]` of
//! `name = number` (model parameter names, checked against the model when
//! the controller is built; each value within the parameter's physical
//! range, [`crate::models::param_range`]).

use crate::models::check_param;
use crate::sim::config_lines::key_line;

/// Parses a tuning file's text (a leading UTF-8 byte-order mark is
/// accepted); `file` names it in errors. Unknown tables or keys,
/// non-numeric values and values outside their parameter's physical range
/// are errors naming the file, the line and the key.
pub fn parse_tuning_file(file: &str, text: &str) -> Result<Vec<(String, f64)>, String> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let at = |key: &str| key_line(text, key).map_or(file.to_string(), |line| format!("{file}:{line}"));
    let table: toml::Table = text
        .parse()
        .map_err(|e| format!("{file}: not valid TOML: {e}"))?;
    let mut params = Vec::new();
    for (key, value) in &table {
        if key != "params" {
            return Err(format!(
                "{}: unknown key `{key}` (expected only the table [params])",
                at(key)
            ));
        }
        let entries = value.as_table().ok_or_else(|| {
            format!(
                "{file}: `params` must be a table [params], found {}",
                value.type_str()
            )
        })?;
        for (name, value) in entries {
            let key = format!("params.{name}");
            let number = match value {
                toml::Value::Float(v) => *v,
                toml::Value::Integer(v) => *v as f64,
                other => {
                    return Err(format!("{}: {key} = {other}: expected a number", at(&key)))
                }
            };
            if !number.is_finite() {
                return Err(format!("{}: {key} = {number}: expected a finite number", at(&key)));
            }
            check_param(name, number).map_err(|e| format!("{}: params.{e}", at(&key)))?;
            params.push((name.clone(), number));
        }
    }
    Ok(params)
}

/// Renders a tuning file: `header` lines as `# ` comments, then `[params]`.
pub fn render_tuning_file(header: &[String], params: &[(&str, f64)]) -> String {
    let mut text: String = header.iter().map(|line| format!("# {line}\n")).collect();
    text.push_str("\n[params]\n");
    for (name, value) in params {
        text.push_str(&format!("{name} = {value:.6e}\n"));
    }
    text
}
