//! The error the IR loader reports: which file, which field, what is wrong.

use std::fmt;

use super::schema::{REGENERATE_COMMAND, SCHEMA_VERSION};

/// A problem with an IR file.
#[derive(Debug, Clone, PartialEq)]
pub struct IrError {
    /// The file (or label) the IR came from.
    pub file: String,
    /// The field, as a path (`functions[2].outputs[0].colind`); empty for the
    /// whole file.
    pub field: String,
    /// What is wrong.
    pub problem: Problem,
}

/// What is wrong with an IR field.
#[derive(Debug, Clone, PartialEq)]
pub enum Problem {
    /// The file could not be read.
    Io(String),
    /// The text is not JSON.
    Syntax {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// `schema_version` is not the one this build reads.
    SchemaVersion {
        /// The version in the file.
        found: String,
    },
    /// A required field is absent.
    Missing,
    /// A field the schema does not define.
    Unknown {
        /// The fields the schema allows here.
        allowed: &'static [&'static str],
    },
    /// A field has the wrong type or an invalid value.
    Invalid {
        /// What the schema expects.
        expected: String,
        /// What the file holds.
        found: String,
    },
    /// An instruction names an op the emitter does not know.
    UnknownOp {
        /// The op's name.
        op: String,
        /// The function the instruction belongs to.
        function: String,
    },
}

impl IrError {
    /// An error at `field` (the file is filled in by the loader).
    pub(crate) fn at(field: impl Into<String>, problem: Problem) -> Self {
        IrError { file: String::new(), field: field.into(), problem }
    }

    /// An invalid value at `field`.
    pub(crate) fn invalid(field: impl Into<String>, expected: impl Into<String>, found: impl Into<String>) -> Self {
        Self::at(field, Problem::Invalid { expected: expected.into(), found: found.into() })
    }

    /// This error, reported against `file`.
    pub(crate) fn in_file(mut self, file: &str) -> Self {
        self.file = file.to_string();
        self
    }
}

impl fmt::Display for IrError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if !self.field.is_empty() {
            write!(f, ": field `{}`", self.field)?;
        }
        match &self.problem {
            Problem::Io(message) => write!(f, ": cannot read: {message}"),
            // serde_json's message ends with the line and column.
            Problem::Syntax { message, .. } => write!(f, ": not valid JSON: {message}"),
            Problem::SchemaVersion { found } => write!(
                f,
                ": found schema version {found}, this build reads version {SCHEMA_VERSION}; \
                 regenerate the IR with `{REGENERATE_COMMAND}` (see the README)"
            ),
            Problem::Missing => write!(f, ": missing"),
            Problem::Unknown { allowed } => {
                write!(f, ": not a field of the schema (expected one of: {})", allowed.join(", "))
            }
            Problem::Invalid { expected, found } => write!(f, ": expected {expected}, found {found}"),
            Problem::UnknownOp { op, function } => write!(
                f,
                ": unknown op `{op}` in function `{function}` (the emitter knows the ops listed in docs/ir-schema.md)"
            ),
        }
    }
}

impl std::error::Error for IrError {}
