//! Static layout facts the generated models carry: state groups and bounds.

/// A named, contiguous slice of the state (`p`, `q`, `v`, `w`, `z`, `r`, ...).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateGroup {
    /// The group's name.
    pub name: &'static str,
    /// Index of its first component in the state.
    pub start: usize,
    /// Number of components.
    pub len: usize,
}

/// A closed interval `[lower, upper]`; infinite ends mean unbounded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bound {
    /// Lower end.
    pub lower: f64,
    /// Upper end.
    pub upper: f64,
}

impl Bound {
    /// Whether `value` lies inside the interval (ends included).
    pub fn contains(&self, value: f64) -> bool {
        value >= self.lower && value <= self.upper
    }
}
