//! Parameter override files, `config/tuning/<model>.toml`: a comment header
//! saying what produced the file, then one table `[params]` of
//! `name = number` (model parameter names, checked against the model when
//! the controller is built).

/// Parses a tuning file's text; `file` names it in errors. Unknown tables or
/// keys and non-numeric values are errors naming the file and the key.
pub fn parse_tuning_file(file: &str, text: &str) -> Result<Vec<(String, f64)>, String> {
    let table: toml::Table = text
        .parse()
        .map_err(|e| format!("{file}: not valid TOML: {e}"))?;
    let mut params = Vec::new();
    for (key, value) in &table {
        if key != "params" {
            return Err(format!(
                "{file}: unknown key `{key}` (expected only the table [params])"
            ));
        }
        let entries = value.as_table().ok_or_else(|| {
            format!(
                "{file}: `params` must be a table [params], found {}",
                value.type_str()
            )
        })?;
        for (name, value) in entries {
            let number = match value {
                toml::Value::Float(v) => *v,
                toml::Value::Integer(v) => *v as f64,
                other => {
                    return Err(format!(
                        "{file}: params.{name} = {other}: expected a number"
                    ))
                }
            };
            if !number.is_finite() {
                return Err(format!(
                    "{file}: params.{name} = {number}: expected a finite number"
                ));
            }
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
