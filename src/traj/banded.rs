//! A banded linear solver: LU factorisation with partial pivoting (the
//! LAPACK `gbsv` scheme) for `n x n` systems with `kl` sub- and `ku`
//! super-diagonals and several right-hand sides.

use super::TrajError;

/// A square banded matrix, stored with room for the fill-in of row pivoting.
#[derive(Debug, Clone)]
pub(crate) struct BandedMatrix {
    n: usize,
    kl: usize,
    ku: usize,
    ld: usize,
    ab: Vec<f64>,
}

impl BandedMatrix {
    /// An `n x n` zero matrix with `kl` sub- and `ku` super-diagonals.
    pub(crate) fn zeros(n: usize, kl: usize, ku: usize) -> Self {
        let ld = 2 * kl + ku + 1;
        BandedMatrix {
            n,
            kl,
            ku,
            ld,
            ab: vec![0.0; ld * n],
        }
    }

    fn index(&self, i: usize, j: usize) -> usize {
        j * self.ld + (self.kl + self.ku + i - j)
    }

    /// Sets entry `(i, j)`; it must lie within the declared band.
    pub(crate) fn set(&mut self, i: usize, j: usize, value: f64) {
        assert!(
            i < self.n && j < self.n && j <= i + self.ku && i <= j + self.kl,
            "entry ({i}, {j}) outside the band"
        );
        let k = self.index(i, j);
        self.ab[k] = value;
    }

    fn get(&self, i: usize, j: usize) -> f64 {
        self.ab[self.index(i, j)]
    }

    /// Solves `A x = b` in place for `M` right-hand sides (`b[i][m]` is row
    /// `i` of right-hand side `m`), consuming the matrix. A zero pivot (a
    /// singular matrix) is an error.
    pub(crate) fn solve<const M: usize>(mut self, b: &mut [[f64; M]]) -> Result<(), TrajError> {
        let n = self.n;
        if b.len() != n {
            return Err(TrajError::invalid(
                "right-hand side",
                format!("{} rows, expected {n}", b.len()),
            ));
        }
        let width = self.kl + self.ku;
        for k in 0..n {
            let last_row = (k + self.kl).min(n - 1);
            let last_col = (k + width).min(n - 1);
            let mut p = k;
            for i in k + 1..=last_row {
                if self.get(i, k).abs() > self.get(p, k).abs() {
                    p = i;
                }
            }
            let pivot = self.get(p, k);
            if pivot == 0.0 || !pivot.is_finite() {
                return Err(TrajError::invalid(
                    "linear system",
                    format!("singular at column {k}"),
                ));
            }
            if p != k {
                for j in k..=last_col {
                    let (ik, ip) = (self.index(k, j), self.index(p, j));
                    self.ab.swap(ik, ip);
                }
                b.swap(k, p);
            }
            for i in k + 1..=last_row {
                let l = self.get(i, k) / pivot;
                if l == 0.0 {
                    continue;
                }
                for j in k + 1..=last_col {
                    let v = self.get(k, j);
                    let idx = self.index(i, j);
                    self.ab[idx] -= l * v;
                }
                let bk = b[k];
                for m in 0..M {
                    b[i][m] -= l * bk[m];
                }
            }
        }
        for i in (0..n).rev() {
            let last_col = (i + width).min(n - 1);
            let mut x = b[i];
            for (j, bj) in b.iter().enumerate().take(last_col + 1).skip(i + 1) {
                let a = self.get(i, j);
                for m in 0..M {
                    x[m] -= a * bj[m];
                }
            }
            let d = self.get(i, i);
            for m in 0..M {
                b[i][m] = x[m] / d;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_tridiagonal_system_needing_pivots() {
        // [[0, 1, 0], [2, 1, 1], [0, 3, 4]] x = b with x = (1, 2, 3).
        let mut a = BandedMatrix::zeros(3, 1, 1);
        a.set(0, 1, 1.0);
        a.set(1, 0, 2.0);
        a.set(1, 1, 1.0);
        a.set(1, 2, 1.0);
        a.set(2, 1, 3.0);
        a.set(2, 2, 4.0);
        let mut b = [[2.0], [7.0], [18.0]];
        a.solve(&mut b).unwrap();
        for (x, e) in b.iter().zip([1.0, 2.0, 3.0]) {
            assert!((x[0] - e).abs() < 1e-14, "{x:?}");
        }
    }
}
