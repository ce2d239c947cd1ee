//! A JSON value with the path that led to it, so that every type error names
//! its field (`functions[2].outputs[0].rows`).

use serde_json::{Map, Value};

use super::error::{IrError, Problem};

/// A JSON value and its field path.
pub(crate) struct Node<'a> {
    value: &'a Value,
    path: String,
}

/// A JSON object whose keys were checked against the schema.
pub(crate) struct Object<'a> {
    map: &'a Map<String, Value>,
    path: String,
}

/// A short description of a JSON value for error messages.
fn describe(value: &Value) -> String {
    let text = value.to_string();
    if text.chars().count() > 40 {
        let head: String = text.chars().take(40).collect();
        format!("{head}...")
    } else {
        text
    }
}

impl<'a> Node<'a> {
    /// The document root.
    pub(crate) fn root(value: &'a Value) -> Self {
        Node { value, path: String::new() }
    }

    /// The field path of this value.
    pub(crate) fn path(&self) -> &str {
        &self.path
    }

    fn invalid(&self, expected: &str) -> IrError {
        IrError::invalid(&self.path, expected, describe(self.value))
    }

    /// This value as an object with exactly the keys `required` (no others).
    pub(crate) fn object(&self, required: &'static [&'static str]) -> Result<Object<'a>, IrError> {
        let map = self.value.as_object().ok_or_else(|| self.invalid("an object"))?;
        if let Some(key) = map.keys().find(|key| !required.contains(&key.as_str())) {
            return Err(IrError::at(self.child_path(key), Problem::Unknown { allowed: required }));
        }
        if let Some(key) = required.iter().find(|key| !map.contains_key(**key)) {
            return Err(IrError::at(self.child_path(key), Problem::Missing));
        }
        Ok(Object { map, path: self.path.clone() })
    }

    fn child_path(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    /// This value as an array of nodes.
    pub(crate) fn array(&self) -> Result<Vec<Node<'a>>, IrError> {
        let items = self.value.as_array().ok_or_else(|| self.invalid("an array"))?;
        Ok(items
            .iter()
            .enumerate()
            .map(|(i, value)| Node { value, path: format!("{}[{i}]", self.path) })
            .collect())
    }

    /// This value as a non-negative integer that fits `usize`.
    pub(crate) fn usize(&self) -> Result<usize, IrError> {
        self.value
            .as_u64()
            .and_then(|n| usize::try_from(n).ok())
            .ok_or_else(|| self.invalid("a non-negative integer"))
    }

    /// This value as a number.
    pub(crate) fn f64(&self) -> Result<f64, IrError> {
        self.value.as_f64().ok_or_else(|| self.invalid("a number"))
    }

    /// This value as a finite number.
    pub(crate) fn finite(&self) -> Result<f64, IrError> {
        let value = self.f64()?;
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.invalid("a finite number"))
        }
    }

    /// This value as a number, or `None` for `null`.
    pub(crate) fn optional_f64(&self) -> Result<Option<f64>, IrError> {
        if self.value.is_null() {
            Ok(None)
        } else {
            self.value.as_f64().map(Some).ok_or_else(|| self.invalid("a number or null"))
        }
    }

    /// This value as a string.
    pub(crate) fn str(&self) -> Result<&'a str, IrError> {
        self.value.as_str().ok_or_else(|| self.invalid("a string"))
    }

    /// This value as an owned string.
    pub(crate) fn string(&self) -> Result<String, IrError> {
        self.str().map(str::to_string)
    }
}

impl<'a> Object<'a> {
    /// The value of `key` (present: checked by [`Node::object`]).
    pub(crate) fn get(&self, key: &str) -> Result<Node<'a>, IrError> {
        let path = if self.path.is_empty() { key.to_string() } else { format!("{}.{key}", self.path) };
        match self.map.get(key) {
            Some(value) => Ok(Node { value, path }),
            None => Err(IrError::at(path, Problem::Missing)),
        }
    }
}
