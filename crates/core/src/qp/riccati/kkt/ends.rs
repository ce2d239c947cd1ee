//! The per-entry work of an iteration on one end (lower or upper) of every
//! inequality, as free functions of slices: the compiler then knows the
//! slices do not overlap and vectorises the loops (on fields of one struct
//! it cannot).
//!
//! An end is its slack `s`, multiplier `lam`, slack residual `r` and whether
//! it is finite; an infinite end has `s = 1`, `lam = 0`, `r = 0` (the starts
//! set them so) and zero reciprocals, so every term of it vanishes.

/// `inv_s = 1 / s`, `inv_lam = 1 / lam` at the finite entries, 0 elsewhere.
pub(crate) fn invert(
    finite: &[bool],
    s: &[f64],
    lam: &[f64],
    inv_s: &mut [f64],
    inv_lam: &mut [f64],
) {
    let m = finite.len();
    let (s, lam, inv_s, inv_lam) = (&s[..m], &lam[..m], &mut inv_s[..m], &mut inv_lam[..m]);
    for i in 0..m {
        inv_s[i] = if finite[i] { 1.0 / s[i] } else { 0.0 };
        inv_lam[i] = if finite[i] { 1.0 / lam[i] } else { 0.0 };
    }
}

/// `w = lam_l inv_l + lam_u inv_u`: the reduced-Hessian weights `lam / s`.
pub(crate) fn weights(lam_l: &[f64], inv_l: &[f64], lam_u: &[f64], inv_u: &[f64], w: &mut [f64]) {
    let m = w.len();
    let (lam_l, inv_l, lam_u, inv_u) = (&lam_l[..m], &inv_l[..m], &lam_u[..m], &inv_u[..m]);
    for i in 0..m {
        w[i] = lam_l[i] * inv_l[i] + lam_u[i] * inv_u[i];
    }
}

/// The complementarity residual `rc = s lam - target (+ aff_s aff_lam)` and
/// its gradient term `g = (rc + lam r) / s`: `row = g` for the lower end,
/// `row -= g` for the upper (`UPPER`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn gradient<const CORRECTOR: bool, const UPPER: bool>(
    s: &[f64],
    lam: &[f64],
    inv_s: &[f64],
    r: &[f64],
    aff: (&[f64], &[f64]),
    target: f64,
    rc: &mut [f64],
    row: &mut [f64],
) {
    let m = row.len();
    let (s, lam, inv_s, r, rc) = (&s[..m], &lam[..m], &inv_s[..m], &r[..m], &mut rc[..m]);
    let (aff_s, aff_lam) = (&aff.0[..m], &aff.1[..m]);
    for i in 0..m {
        let second = if CORRECTOR {
            aff_s[i] * aff_lam[i]
        } else {
            0.0
        };
        rc[i] = s[i] * lam[i] - target + second;
        let g = (rc[i] + lam[i] * r[i]) * inv_s[i];
        row[i] = if UPPER { row[i] - g } else { g };
    }
}

/// The slack and multiplier directions from `cdw = C dw`: `ds = r + cdw`
/// (lower end) or `r - cdw` (`UPPER`), 0 at the infinite entries, and
/// `dlam = -(rc + lam ds) / s` from the residual `rc` that `dlam` holds.
pub(crate) fn recover<const UPPER: bool>(
    finite: &[bool],
    r: &[f64],
    cdw: &[f64],
    lam: &[f64],
    inv_s: &[f64],
    ds: &mut [f64],
    dlam: &mut [f64],
) {
    let m = finite.len();
    let (r, cdw, lam, inv_s) = (&r[..m], &cdw[..m], &lam[..m], &inv_s[..m]);
    let (ds, dlam) = (&mut ds[..m], &mut dlam[..m]);
    for i in 0..m {
        let step = if UPPER { r[i] - cdw[i] } else { r[i] + cdw[i] };
        ds[i] = if finite[i] { step } else { 0.0 };
        dlam[i] = -(dlam[i] + lam[i] * ds[i]) * inv_s[i];
    }
}

/// Along a direction `(ds, dlam)`: the largest `-d / v` over the slacks and
/// multipliers (0 if none tightens; a NaN is ignored) and the coefficients
/// `[sum s lam, sum (s dlam + lam ds), sum ds dlam]` of the complementarity
/// after a step `a`, each summed in four lanes.
pub(crate) fn step_terms(
    s: &[f64],
    lam: &[f64],
    ds: &[f64],
    dlam: &[f64],
    inv_s: &[f64],
    inv_lam: &[f64],
) -> (f64, [f64; 3]) {
    let m = s.len();
    let (lam, ds, dlam, inv_s, inv_lam) =
        (&lam[..m], &ds[..m], &dlam[..m], &inv_s[..m], &inv_lam[..m]);
    let (mut ratio, mut c0, mut c1, mut c2) = ([0.0f64; 4], [0.0f64; 4], [0.0f64; 4], [0.0f64; 4]);
    let mut add = |l: usize, s: f64, lam: f64, ds: f64, dlam: f64, inv_s: f64, inv_lam: f64| {
        ratio[l] = max(max(-ds * inv_s, -dlam * inv_lam), ratio[l]);
        c0[l] += s * lam;
        c1[l] += s * dlam + lam * ds;
        c2[l] += ds * dlam;
    };
    let full = m / 4 * 4;
    let chunks = s[..full]
        .chunks_exact(4)
        .zip(lam[..full].chunks_exact(4))
        .zip(ds[..full].chunks_exact(4))
        .zip(dlam[..full].chunks_exact(4))
        .zip(
            inv_s[..full]
                .chunks_exact(4)
                .zip(inv_lam[..full].chunks_exact(4)),
        );
    for ((((s, lam), ds), dlam), (inv_s, inv_lam)) in chunks {
        for l in 0..4 {
            add(l, s[l], lam[l], ds[l], dlam[l], inv_s[l], inv_lam[l]);
        }
    }
    for i in full..m {
        add(0, s[i], lam[i], ds[i], dlam[i], inv_s[i], inv_lam[i]);
    }
    let c = [c0, c1, c2];
    let sum = |c: [f64; 4]| (c[0] + c[1]) + (c[2] + c[3]);
    let ratio = max(max(ratio[0], ratio[1]), max(ratio[2], ratio[3]));
    (ratio, [sum(c[0]), sum(c[1]), sum(c[2])])
}

/// `a` if `a > b`, else `b` (a NaN `a` gives `b`).
fn max(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_terms_match_the_definitions_for_every_remainder() {
        for m in 0..11 {
            let f = |k: usize, i: usize| ((i * k + 3) % 7) as f64 * 0.5 - 1.0;
            let s: Vec<f64> = (0..m).map(|i| 1.0 + f(3, i).abs()).collect();
            let lam: Vec<f64> = (0..m).map(|i| 0.5 + f(5, i).abs()).collect();
            let (ds, dlam): (Vec<f64>, Vec<f64>) = (0..m).map(|i| (f(2, i), f(4, i))).unzip();
            let inv_s: Vec<f64> = s.iter().map(|v| 1.0 / v).collect();
            let inv_lam: Vec<f64> = lam.iter().map(|v| 1.0 / v).collect();
            let (ratio, c) = step_terms(&s, &lam, &ds, &dlam, &inv_s, &inv_lam);
            // The longest step keeping s + a ds >= 0 and lam + a dlam >= 0.
            let longest = (0..m)
                .flat_map(|i| [(s[i], ds[i]), (lam[i], dlam[i])])
                .filter(|(_, d)| *d < 0.0)
                .map(|(v, d)| -v / d)
                .fold(f64::INFINITY, f64::min);
            if longest.is_finite() {
                assert!((1.0 / ratio - longest).abs() <= 1e-12 * longest, "m = {m}");
            } else {
                assert_eq!(ratio, 0.0, "m = {m}: nothing tightens");
            }
            for a in [0.0, 0.3, 1.0] {
                let direct: f64 = (0..m)
                    .map(|i| (s[i] + a * ds[i]) * (lam[i] + a * dlam[i]))
                    .sum();
                let poly = c[0] + a * (c[1] + a * c[2]);
                assert!(
                    (poly - direct).abs() <= 1e-12 * (1.0 + direct.abs()),
                    "m = {m}, a = {a}"
                );
            }
        }
    }

    #[test]
    fn infinite_ends_contribute_nothing() {
        let finite = [true, false, true];
        let (s, lam) = ([2.0, 1.0, 4.0], [0.5, 0.0, 0.25]);
        let (mut inv_s, mut inv_lam) = ([9.0; 3], [9.0; 3]);
        invert(&finite, &s, &lam, &mut inv_s, &mut inv_lam);
        assert_eq!((inv_s, inv_lam), ([0.5, 0.0, 0.25], [2.0, 0.0, 4.0]));
        let (r, cdw) = ([0.1, 0.0, -0.2], [1.0, 5.0, 2.0]);
        let (mut ds, mut dlam) = ([9.0; 3], [0.3, -7.0, 0.1]);
        recover::<false>(&finite, &r, &cdw, &lam, &inv_s, &mut ds, &mut dlam);
        assert_eq!(ds, [1.1, 0.0, 1.8]);
        assert_eq!(dlam[1], 0.0);
        assert_eq!(dlam[0], -(0.3 + 0.5 * 1.1) * 0.5);
    }
}
