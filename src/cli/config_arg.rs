//! The `--config` flag `fly`, `paper` and `robustness` share: which
//! controller configurations (`config/tuning/<config>/<model>.toml`) to fly.

use crate::experiment::SHIPPED_CONFIGS;

/// The configurations `--config <arg>` names, in order and each once: a
/// comma-separated list of configuration names or folders, where `both` is
/// `paper` and `tuned` (the study's plant) and `all` every shipped one
/// (`paper`, `tuned`, `tuned_ekf2`); `Err` for a list that names none.
pub fn config_names(arg: &str) -> Result<Vec<String>, String> {
    let mut names: Vec<String> = Vec::new();
    for item in arg.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let expanded: Vec<&str> = match item {
            "both" => vec!["paper", "tuned"],
            "all" => SHIPPED_CONFIGS.to_vec(),
            one => vec![one],
        };
        for name in expanded {
            if !names.iter().any(|n| n == name) {
                names.push(name.to_string());
            }
        }
    }
    if names.is_empty() {
        return Err(format!("`{arg}` names no configuration; expected paper, tuned, tuned_ekf2, both, all, a folder, or a comma-separated list of them"));
    }
    Ok(names)
}

#[cfg(test)]
mod tests {
    use super::config_names;

    #[test]
    fn lists_expand_in_order_without_repeats() {
        assert_eq!(config_names("both").unwrap(), ["paper", "tuned"]);
        assert_eq!(config_names("all").unwrap(), ["paper", "tuned", "tuned_ekf2"]);
        assert_eq!(config_names("tuned_ekf2, both,tuned").unwrap(), ["tuned_ekf2", "paper", "tuned"]);
        assert_eq!(config_names("config/tuning/tuned").unwrap(), ["config/tuning/tuned"]);
        assert!(config_names(" , ").unwrap_err().contains("names no configuration"));
    }
}
