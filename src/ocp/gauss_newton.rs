//! The Gauss-Newton cost blocks `J' W J` and `J' W y` of one stage, row by
//! row over the residual Jacobian's nonzeros: a tracking residual's row
//! reads one to a few states or inputs, so the products cost a few flops per
//! row instead of a dense `(NX + NU)^2 NY`.

/// Scratch of [`gauss_newton`]: the nonzeros `(index into [x; u], value)` of one row.
#[derive(Debug, Clone)]
pub(crate) struct RowScratch {
    nz: Vec<(usize, f64)>,
}

impl RowScratch {
    /// Room for rows of up to `len` entries.
    pub fn new(len: usize) -> Self {
        Self {
            nz: Vec::with_capacity(len),
        }
    }
}

/// Writes `q = scale J_x' W J_x`, `s = scale J_x' W J_u`, `r = scale J_u' W J_u`,
/// `qx = scale J_x' W y`, `qu = scale J_u' W y` for the column-major `ny x nx`
/// `jx` and `ny x nu` `ju` (`nu = 0` for the terminal stage, `s`, `r`, `qu`
/// then empty) and `W = diag(weights)`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn gauss_newton(
    dims: (usize, usize, usize),
    weights: &[f64],
    scale: f64,
    jx: &[f64],
    ju: &[f64],
    y: &[f64],
    blocks: (&mut [f64], &mut [f64], &mut [f64]),
    qx: &mut [f64],
    qu: &mut [f64],
    scratch: &mut RowScratch,
) {
    let (ny, nx, nu) = dims;
    let (q, s, r) = blocks;
    q[..nx * nx].fill(0.0);
    s[..nx * nu].fill(0.0);
    r[..nu * nu].fill(0.0);
    qx[..nx].fill(0.0);
    qu[..nu].fill(0.0);
    let nz = &mut scratch.nz;
    for (row, (&wt, &yr)) in weights[..ny].iter().zip(&y[..ny]).enumerate() {
        let w = scale * wt;
        nz.clear();
        for c in 0..nx {
            let v = jx[c * ny + row];
            if v != 0.0 {
                nz.push((c, v));
            }
        }
        for c in 0..nu {
            let v = ju[c * ny + row];
            if v != 0.0 {
                nz.push((nx + c, v));
            }
        }
        for &(b, vb) in nz.iter() {
            let wb = w * vb;
            if b < nx {
                qx[b] += wb * yr;
                for &(a, va) in nz.iter().take_while(|(a, _)| *a < nx) {
                    q[b * nx + a] += va * wb;
                }
            } else {
                let cb = b - nx;
                qu[cb] += wb * yr;
                for &(a, va) in nz.iter() {
                    if a < nx {
                        s[cb * nx + a] += va * wb;
                    } else {
                        r[cb * nu + a - nx] += va * wb;
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Against the dense products written out, on a Jacobian with zero and
    // nonzero entries in every pattern (state only, input only, both).
    #[test]
    fn matches_the_dense_products() {
        let (ny, nx, nu) = (7, 5, 3);
        let jx: Vec<f64> = (0..ny * nx)
            .map(|i| if i % 3 == 0 { 0.0 } else { (i as f64 * 0.37).sin() })
            .collect();
        let ju: Vec<f64> = (0..ny * nu)
            .map(|i| if i % 4 == 1 { 0.0 } else { (i as f64 * 0.71).cos() })
            .collect();
        let weights: Vec<f64> = (0..ny).map(|i| 0.5 + i as f64).collect();
        let y: Vec<f64> = (0..ny).map(|i| 1.0 - 0.3 * i as f64).collect();
        let scale = 1.7;
        let (mut q, mut s, mut r) = (vec![9.0; nx * nx], vec![9.0; nx * nu], vec![9.0; nu * nu]);
        let (mut qx, mut qu) = (vec![9.0; nx], vec![9.0; nu]);
        let mut scratch = RowScratch::new(nx + nu);
        gauss_newton(
            (ny, nx, nu),
            &weights,
            scale,
            &jx,
            &ju,
            &y,
            (&mut q, &mut s, &mut r),
            &mut qx,
            &mut qu,
            &mut scratch,
        );
        let j = |row: usize, c: usize| if c < nx { jx[c * ny + row] } else { ju[(c - nx) * ny + row] };
        let h = |a: usize, b: usize| (0..ny).map(|i| scale * weights[i] * j(i, a) * j(i, b)).sum::<f64>();
        let g = |a: usize| (0..ny).map(|i| scale * weights[i] * j(i, a) * y[i]).sum::<f64>();
        let close = |x: f64, e: f64| (x - e).abs() <= 1e-12 * (1.0 + e.abs());
        for b in 0..nx + nu {
            for a in 0..nx + nu {
                let got = match (a < nx, b < nx) {
                    (true, true) => q[b * nx + a],
                    (true, false) => s[(b - nx) * nx + a],
                    (false, false) => r[(b - nx) * nu + a - nx],
                    (false, true) => continue,
                };
                assert!(close(got, h(a, b)), "({a}, {b}): {got} vs {}", h(a, b));
            }
            let got = if b < nx { qx[b] } else { qu[b - nx] };
            assert!(close(got, g(b)), "gradient {b}: {got} vs {}", g(b));
        }
    }
}
