//! A plain Nelder-Mead simplex minimiser (standard coefficients: reflection 1,
//! expansion 2, contraction 1/2, shrink 1/2), deterministic: the initial
//! simplex is the start point plus one step along each coordinate.

/// Result of a minimisation.
#[derive(Debug, Clone, PartialEq)]
pub struct Minimum {
    /// Best point found.
    pub x: Vec<f64>,
    /// Objective at `x`.
    pub value: f64,
    /// Objective evaluations used.
    pub evaluations: usize,
}

/// Minimises `f` from `start` with initial steps `step` (one per coordinate),
/// until the spread of the simplex values falls below `tolerance` (absolute)
/// or `max_evaluations` is spent. Non-finite values count as +infinity.
pub fn minimise<E>(
    mut f: impl FnMut(&[f64]) -> Result<f64, E>,
    start: &[f64],
    step: &[f64],
    tolerance: f64,
    max_evaluations: usize,
) -> Result<Minimum, E> {
    let n = start.len();
    let mut evaluations = 0;
    let mut eval = |x: &[f64], evaluations: &mut usize| -> Result<f64, E> {
        *evaluations += 1;
        let v = f(x)?;
        Ok(if v.is_finite() { v } else { f64::INFINITY })
    };
    let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
    simplex.push((start.to_vec(), eval(start, &mut evaluations)?));
    for i in 0..n {
        let mut x = start.to_vec();
        x[i] += step[i];
        let v = eval(&x, &mut evaluations)?;
        simplex.push((x, v));
    }
    let towards = |a: &[f64], b: &[f64], t: f64| -> Vec<f64> {
        a.iter().zip(b).map(|(a, b)| a + t * (b - a)).collect()
    };
    loop {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        if simplex[n].1 - simplex[0].1 <= tolerance || evaluations >= max_evaluations {
            let (x, value) = simplex.swap_remove(0);
            return Ok(Minimum {
                x,
                value,
                evaluations,
            });
        }
        let mut centroid = vec![0.0; n];
        for (x, _) in &simplex[..n] {
            for (c, xi) in centroid.iter_mut().zip(x) {
                *c += xi / n as f64;
            }
        }
        let worst = simplex[n].clone();
        let reflected = towards(&centroid, &worst.0, -1.0);
        let fr = eval(&reflected, &mut evaluations)?;
        if fr < simplex[0].1 {
            let expanded = towards(&centroid, &worst.0, -2.0);
            let fe = eval(&expanded, &mut evaluations)?;
            simplex[n] = if fe < fr {
                (expanded, fe)
            } else {
                (reflected, fr)
            };
        } else if fr < simplex[n - 1].1 {
            simplex[n] = (reflected, fr);
        } else {
            // Contract towards the better of the worst point and its reflection.
            let (base, fb) = if fr < worst.1 {
                (&reflected, fr)
            } else {
                (&worst.0, worst.1)
            };
            let contracted = towards(&centroid, base, 0.5);
            let fc = eval(&contracted, &mut evaluations)?;
            if fc < fb {
                simplex[n] = (contracted, fc);
            } else {
                let best = simplex[0].0.clone();
                for vertex in simplex.iter_mut().skip(1) {
                    let x = towards(&best, &vertex.0, 0.5);
                    let v = eval(&x, &mut evaluations)?;
                    *vertex = (x, v);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::minimise;

    #[test]
    fn finds_the_rosenbrock_minimum_at_one_one() {
        let rosenbrock = |x: &[f64]| -> Result<f64, ()> {
            Ok((1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2))
        };
        let m = minimise(rosenbrock, &[-1.2, 1.0], &[0.5, 0.5], 1e-14, 5000).unwrap();
        assert!(
            (m.x[0] - 1.0).abs() < 1e-4 && (m.x[1] - 1.0).abs() < 1e-4,
            "{:?}",
            m
        );
    }

    #[test]
    fn quadratic_minimum_is_its_centre_in_five_dimensions() {
        let centre = [0.3, -2.0, 1.5, 0.0, 4.0];
        let f = |x: &[f64]| -> Result<f64, ()> {
            Ok(x.iter()
                .zip(&centre)
                .enumerate()
                .map(|(i, (a, c))| (i + 1) as f64 * (a - c).powi(2))
                .sum())
        };
        let m = minimise(f, &[0.0; 5], &[1.0; 5], 1e-16, 20000).unwrap();
        for (a, c) in m.x.iter().zip(&centre) {
            assert!((a - c).abs() < 1e-5, "{:?}", m.x);
        }
    }
}
