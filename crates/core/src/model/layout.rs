//! Static layout facts the generated models carry: state groups, bounds and
//! the structural sparsity of the Jacobians that write only their nonzeros.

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

/// The structural nonzeros of a `rows x cols` Jacobian, in CasADi's
/// compressed-column form (as in the IR): column `j` has its nonzeros in
/// rows `row[colind[j]..colind[j + 1]]`, ascending. Every other entry is
/// structurally zero: the generated function never writes it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sparsity {
    /// Number of rows.
    pub rows: usize,
    /// Number of columns.
    pub cols: usize,
    /// Column pointers, `cols + 1` entries from 0 to the number of nonzeros.
    pub colind: &'static [usize],
    /// Row of each structural nonzero, column after column.
    pub row: &'static [usize],
}

impl Sparsity {
    /// Every structural nonzero as `(row, column)`, column after column.
    pub fn nonzeros(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.colind.windows(2).enumerate().flat_map(move |(j, span)| self.row[span[0]..span[1]].iter().map(move |&i| (i, j)))
    }
}
