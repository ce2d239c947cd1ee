//! Errors of the trajectory module: bad files name the file, line and column;
//! bad arguments name the field.

use std::fmt;
use std::path::PathBuf;

/// Where in a file a problem was found (1-based line and column; column 0
/// means the whole line).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FileLocation {
    /// The file that was read.
    pub file: PathBuf,
    /// 1-based line number.
    pub line: usize,
    /// 1-based column number (comma-separated field), 0 for the whole line.
    pub column: usize,
}

/// An error from reading, writing, validating or generating a trajectory.
#[derive(Debug)]
pub enum TrajError {
    /// The file could not be opened, read or written.
    Io {
        /// The file concerned.
        file: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file's content is malformed at a location.
    Format {
        /// Where the problem is.
        at: FileLocation,
        /// What was found.
        found: String,
        /// What was expected.
        expected: String,
    },
    /// An argument or an in-memory trajectory is invalid.
    Invalid {
        /// The field or argument concerned.
        field: String,
        /// What is wrong and what was expected.
        message: String,
    },
}

impl TrajError {
    /// A format error at `file:line:column`.
    pub(crate) fn format(
        file: &std::path::Path,
        line: usize,
        column: usize,
        found: impl Into<String>,
        expected: impl Into<String>,
    ) -> Self {
        TrajError::Format {
            at: FileLocation {
                file: file.to_path_buf(),
                line,
                column,
            },
            found: found.into(),
            expected: expected.into(),
        }
    }

    /// An invalid argument or field.
    pub(crate) fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        TrajError::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }

    /// The file location of a format error, if this is one.
    pub fn location(&self) -> Option<&FileLocation> {
        match self {
            TrajError::Format { at, .. } => Some(at),
            _ => None,
        }
    }
}

impl fmt::Display for TrajError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TrajError::Io { file, source } => write!(f, "{}: {source}", file.display()),
            TrajError::Format {
                at,
                found,
                expected,
            } => write!(
                f,
                "{}:{}:{}: found {found}, expected {expected}",
                at.file.display(),
                at.line,
                at.column
            ),
            TrajError::Invalid { field, message } => write!(f, "invalid {field}: {message}"),
        }
    }
}

impl std::error::Error for TrajError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            TrajError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}
