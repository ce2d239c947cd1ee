//! The Gauss-Newton cost blocks `J' W J` and `J' W y` of one stage, row by
//! row over the residual Jacobian's structural nonzeros ([`GaussNewtonPlan`],
//! built once from the model's sparsity constants): a tracking residual's
//! row reads one to a few states or inputs, so a row costs its few nonzero
//! pairs instead of a scan of all `NX + NU` entries (`lol`: 32 structural
//! nonzeros of 552 entries in `[J_x J_u]`).

/// One structural nonzero of a row: its column in `J_x` (or `J_u`) and its
/// index in that column-major buffer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Entry {
    col: usize,
    at: usize,
}

/// A row with structural nonzeros: `entries[start..split]` are in `J_x`,
/// `entries[split..end]` in `J_u`, each ascending by column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Row {
    row: usize,
    start: usize,
    split: usize,
    end: usize,
}

/// The structural nonzeros of a residual Jacobian `[J_x J_u]`, row by row,
/// for [`gauss_newton`]; built once, read every tick.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct GaussNewtonPlan {
    dims: (usize, usize, usize),
    rows: Vec<Row>,
    entries: Vec<Entry>,
}

impl GaussNewtonPlan {
    /// The plan of an `ny x nx` `J_x` and an `ny x nu` `J_u` (`dims = (ny,
    /// nx, nu)`) whose structural nonzeros are `jx` and `ju`, as `(row,
    /// column)` in any order.
    ///
    /// # Panics
    /// If an entry lies outside its matrix or is listed twice: the model's
    /// sparsity constants contradict its dimensions (never for the generated
    /// ones: lolnmpc-build validates the IR's patterns they are rendered from).
    pub fn new(dims: (usize, usize, usize), jx: impl IntoIterator<Item = (usize, usize)>, ju: impl IntoIterator<Item = (usize, usize)>) -> Self {
        let (ny, nx, nu) = dims;
        // Per row, the columns of its nonzeros in J_x and in J_u.
        let mut columns = vec![[Vec::new(), Vec::new()]; ny];
        let mut add = |block: usize, (i, j): (usize, usize)| {
            let (name, cols) = [("J_x", nx), ("J_u", nu)][block];
            assert!(i < ny && j < cols, "Gauss-Newton plan: nonzero ({i}, {j}) outside the {ny} x {cols} {name}");
            columns[i][block].push(j);
        };
        jx.into_iter().for_each(|e| add(0, e));
        ju.into_iter().for_each(|e| add(1, e));
        let (mut rows, mut entries) = (Vec::new(), Vec::new());
        for (row, [xs, us]) in columns.iter_mut().enumerate() {
            let start = entries.len();
            for cols in [&mut *xs, &mut *us] {
                cols.sort_unstable();
                let len = cols.len();
                cols.dedup();
                assert_eq!(len, cols.len(), "Gauss-Newton plan: a nonzero of row {row} listed twice");
            }
            entries.extend(xs.iter().map(|&col| Entry { col, at: col * ny + row }));
            let split = entries.len();
            entries.extend(us.iter().map(|&col| Entry { col, at: col * ny + row }));
            if entries.len() > start {
                rows.push(Row { row, start, split, end: entries.len() });
            }
        }
        Self { dims, rows, entries }
    }

    /// `(ny, nx, nu)`.
    pub fn dims(&self) -> (usize, usize, usize) {
        self.dims
    }
}

/// Writes `q = scale J_x' W J_x`, `s = scale J_x' W J_u`, `r = scale J_u' W J_u`,
/// `qx = scale J_x' W y`, `qu = scale J_u' W y` for the column-major `ny x nx`
/// `jx` and `ny x nu` `ju` of `plan`'s pattern (`nu = 0` for the terminal
/// stage: `ju`, `s`, `r`, `qu` then empty) and `W = diag(weights)`. Entries
/// of `jx`, `ju` outside the pattern are not read.
#[allow(clippy::too_many_arguments)]
pub(crate) fn gauss_newton(
    plan: &GaussNewtonPlan,
    weights: &[f64],
    scale: f64,
    jx: &[f64],
    ju: &[f64],
    y: &[f64],
    blocks: (&mut [f64], &mut [f64], &mut [f64]),
    qx: &mut [f64],
    qu: &mut [f64],
) {
    let (_, nx, nu) = plan.dims;
    let (q, s, r) = blocks;
    q[..nx * nx].fill(0.0);
    s[..nx * nu].fill(0.0);
    r[..nu * nu].fill(0.0);
    qx[..nx].fill(0.0);
    qu[..nu].fill(0.0);
    for row in &plan.rows {
        let (w, yr) = (scale * weights[row.row], y[row.row]);
        let (xs, us) = (&plan.entries[row.start..row.split], &plan.entries[row.split..row.end]);
        for b in xs {
            let wb = w * jx[b.at];
            qx[b.col] += wb * yr;
            let q_col = &mut q[b.col * nx..(b.col + 1) * nx];
            for a in xs {
                q_col[a.col] += jx[a.at] * wb;
            }
        }
        for b in us {
            let wb = w * ju[b.at];
            qu[b.col] += wb * yr;
            let s_col = &mut s[b.col * nx..(b.col + 1) * nx];
            for a in xs {
                s_col[a.col] += jx[a.at] * wb;
            }
            let r_col = &mut r[b.col * nu..(b.col + 1) * nu];
            for a in us {
                r_col[a.col] += ju[a.at] * wb;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A Jacobian pattern with rows reading one state, several states, only
    /// an input, states and inputs, and nothing: `(row, column)` of
    /// `[J_x J_u]` for `nx = 5`, columns `5..8` in `J_u` (dropped if `nu = 0`).
    fn pattern(nu: usize) -> Vec<(usize, usize)> {
        let rows: [&[usize]; 7] = [&[0], &[1, 2, 3], &[], &[5], &[0, 4, 6, 7], &[2, 3], &[7]];
        let all = rows.iter().enumerate().flat_map(|(i, cols)| cols.iter().map(move |&c| (i, c)));
        all.filter(|&(_, c)| c < 5 + nu).collect()
    }

    // Against the dense products written out over every entry, on a
    // Jacobian whose structural nonzeros are the plan's (one of them zero in
    // value) and the plan built from them in scrambled order: a nonzero the
    // plan dropped or misplaced changes some product.
    #[test]
    fn matches_the_dense_products() {
        for (ny, nx, nu) in [(7, 5, 3), (6, 5, 0)] {
            let mut nonzeros = pattern(nu);
            let (mut jx, mut ju) = (vec![0.0; ny * nx], vec![0.0; ny * nu]);
            for (k, &(i, c)) in nonzeros.iter().enumerate() {
                let v = if k == 3 { 0.0 } else { (k as f64 * 0.37 + 0.2).sin() };
                if c < nx {
                    jx[c * ny + i] = v;
                } else {
                    ju[(c - nx) * ny + i] = v;
                }
            }
            nonzeros.reverse();
            nonzeros.rotate_left(5);
            let plan = GaussNewtonPlan::new(
                (ny, nx, nu),
                nonzeros.iter().filter(|&&(_, c)| c < nx).copied(),
                nonzeros.iter().filter(|&&(_, c)| c >= nx).map(|&(i, c)| (i, c - nx)),
            );
            let weights: Vec<f64> = (0..ny).map(|i| 0.5 + i as f64).collect();
            let y: Vec<f64> = (0..ny).map(|i| 1.0 - 0.3 * i as f64).collect();
            let scale = 1.7;
            let (mut q, mut s, mut r) = (vec![9.0; nx * nx], vec![9.0; nx * nu], vec![9.0; nu * nu]);
            let (mut qx, mut qu) = (vec![9.0; nx], vec![9.0; nu]);
            gauss_newton(&plan, &weights, scale, &jx, &ju, &y, (&mut q, &mut s, &mut r), &mut qx, &mut qu);
            let j = |row: usize, c: usize| if c < nx { jx[c * ny + row] } else { ju[(c - nx) * ny + row] };
            let h = |a: usize, b: usize| (0..ny).map(|i| scale * weights[i] * j(i, a) * j(i, b)).sum::<f64>();
            let g = |a: usize| (0..ny).map(|i| scale * weights[i] * j(i, a) * y[i]).sum::<f64>();
            let close = |x: f64, e: f64| (x - e).abs() <= 1e-12 * (1.0 + e.abs());
            let mut nonzero_products = 0;
            for b in 0..nx + nu {
                for a in 0..nx + nu {
                    let got = match (a < nx, b < nx) {
                        (true, true) => q[b * nx + a],
                        (true, false) => s[(b - nx) * nx + a],
                        (false, false) => r[(b - nx) * nu + a - nx],
                        (false, true) => continue,
                    };
                    assert!(close(got, h(a, b)), "{ny} x {nx} + {nu}: ({a}, {b}): {got} vs {}", h(a, b));
                    nonzero_products += usize::from(got != 0.0);
                }
                let got = if b < nx { qx[b] } else { qu[b - nx] };
                assert!(close(got, g(b)), "{ny} x {nx} + {nu}: gradient {b}: {got} vs {}", g(b));
            }
            assert!(nonzero_products > nx + nu, "{ny} x {nx} + {nu}: only {nonzero_products} nonzero products");
        }
    }

    #[test]
    #[should_panic(expected = "outside the 4 x 2 J_u")]
    fn an_entry_outside_its_matrix_is_refused() {
        GaussNewtonPlan::new((4, 3, 2), [(0, 0)], [(1, 2)]);
    }

    #[test]
    #[should_panic(expected = "listed twice")]
    fn a_repeated_entry_is_refused() {
        GaussNewtonPlan::new((4, 3, 2), [(1, 2), (0, 0), (1, 2)], []);
    }
}
