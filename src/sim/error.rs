//! Errors of the simulator: bad configuration files and misuse of the facade.

use std::fmt;

/// A vehicle configuration that could not be read, parsed or accepted.
///
/// The message always names the file, and the key (with its line) when one is at fault.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigError {
    message: String,
    /// The dotted key at fault, if one is.
    key: Option<String>,
}

impl ConfigError {
    /// A key whose value is out of range: `key`, what was found, what was expected.
    pub(crate) fn invalid(key: &str, found: impl fmt::Display, expected: &str) -> Self {
        Self {
            message: format!("{key} = {found}: expected {expected}"),
            key: Some(key.to_string()),
        }
    }

    /// Prefixes the message with the file it came from, `source:line:` when
    /// the key at fault is found in the file's `text`.
    pub(crate) fn in_file(self, source: &str, text: &str) -> Self {
        let line = self.key.as_deref().and_then(|key| super::config_lines::key_line(text, key));
        let message = match line {
            Some(line) => format!("{source}:{line}: {}", self.message),
            None => format!("{source}: {}", self.message),
        };
        Self { message, key: self.key }
    }

    /// The file could not be read.
    pub(crate) fn io(source: &str, error: &std::io::Error) -> Self {
        Self {
            message: format!("{source}: cannot read the vehicle file: {error}"),
            key: None,
        }
    }

    /// The file is not UTF-8 from line `line` on.
    pub(crate) fn not_utf8(source: &str, line: usize, byte: u8) -> Self {
        Self {
            message: format!("{source}:{line}: found the byte 0x{byte:02x}, which is not UTF-8; expected a UTF-8 TOML file"),
            key: None,
        }
    }

    /// The file is not valid TOML, or a key is unknown, missing or of the wrong type.
    pub(crate) fn parse(source: &str, error: &toml::de::Error) -> Self {
        Self {
            message: format!("{source}: {}", error.to_string().trim_end()),
            key: None,
        }
    }
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ConfigError {}

/// Misuse of the [`Simulator`](super::Simulator): a configuration, initial
/// state, command or time step it cannot accept.
#[derive(Debug, Clone, PartialEq)]
pub enum SimError {
    /// The vehicle configuration is out of range.
    Config(ConfigError),
    /// A component of the initial state is not finite, or a rotor speed is outside [0, 1].
    InitialState {
        /// The state field (`position`, `rotor_speed`, ...).
        field: &'static str,
        /// Its value.
        found: String,
    },
    /// A fault injection field is out of range.
    Fault {
        /// The [`Faults`](super::Faults) field.
        field: &'static str,
        /// Its value.
        found: String,
        /// What it must be.
        expected: &'static str,
    },
    /// The collective throttle is not finite or outside [0, 1].
    Throttle(f64),
    /// A body-rate command component is not finite (axis index, value).
    BodyRate(usize, f64),
    /// The time step is not positive and finite, or not a whole number of physics steps.
    TimeStep {
        /// The requested step (s).
        dt: f64,
        /// The physics step (s).
        physics_dt: f64,
    },
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Config(error) => error.fmt(f),
            SimError::InitialState { field, found } => write!(
                f,
                "initial state {field} = {found}: expected finite values (rotor speeds in [0, 1])"
            ),
            SimError::Fault { field, found, expected } => write!(f, "fault {field} = {found}: expected {expected}"),
            SimError::Throttle(t) => write!(f, "throttle command {t}: expected a finite value in [0, 1]"),
            SimError::BodyRate(axis, w) => {
                write!(f, "body-rate command {w} on axis {axis}: expected a finite rate (rad/s)")
            }
            SimError::TimeStep { dt, physics_dt } => write!(
                f,
                "time step {dt} s: expected a positive whole multiple of the physics step {physics_dt} s"
            ),
        }
    }
}

impl std::error::Error for SimError {}

impl From<ConfigError> for SimError {
    fn from(error: ConfigError) -> Self {
        SimError::Config(error)
    }
}
