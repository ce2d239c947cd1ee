//! The `--config` flag `fly`, `paper` and `robustness` share: which
//! controller configuration (`config/tuning/<config>/<model>.toml`) to fly.

use crate::experiment::SHIPPED_CONFIGS;

/// The configurations `--config <arg>` names: `both` is every shipped one
/// (`paper`, `tuned`); anything else is one configuration name or folder.
pub fn config_names(arg: &str) -> Vec<String> {
    if arg == "both" {
        SHIPPED_CONFIGS.iter().map(|c| c.to_string()).collect()
    } else {
        vec![arg.to_string()]
    }
}
