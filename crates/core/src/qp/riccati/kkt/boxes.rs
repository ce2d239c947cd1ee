//! The box bounds of an [`OcpQp`] as two flat lists, built once at
//! construction: the bounds on inputs and the bounds on states, each entry
//! naming the inequality, the variable it reads and the variable's diagonal
//! entry of the Hessian. Every loop over the boxes is then a gather or a
//! scatter without a branch on the kind of variable.

use crate::qp::OcpQp;

/// One box bound: indices into the flat horizon arrays.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct BoxEntry {
    /// Index of the box among all inequalities (`0..nb`).
    pub ineq: u32,
    /// Index of its variable in `u` (`k * NU + i`) or `x` (`k * NX + j`).
    pub var: u32,
    /// Index of the variable's diagonal entry in `R` (`k * NU^2 + i * (NU + 1)`)
    /// or `Q` (`k * NX^2 + j * (NX + 1)`).
    pub diag: u32,
}

/// The box bounds by kind of variable.
#[derive(Debug, Clone, Default)]
pub(crate) struct BoxMap {
    /// Bounds on inputs.
    pub inputs: Vec<BoxEntry>,
    /// Bounds on states.
    pub states: Vec<BoxEntry>,
}

impl BoxMap {
    /// The boxes of problems shaped like `qp`.
    pub fn new(qp: &OcpQp) -> Self {
        let (nx, nu) = (qp.nx(), qp.nu());
        let index = |v: usize| u32::try_from(v).expect("OcpQp index exceeds u32");
        let mut map = Self::default();
        for k in 0..=qp.horizon() {
            for (b, &i) in qp.box_index(k).iter().enumerate() {
                let ineq = index(qp.box_offset(k) + b);
                if i < nu {
                    map.inputs.push(BoxEntry {
                        ineq,
                        var: index(k * nu + i),
                        diag: index(k * nu * nu + i * (nu + 1)),
                    });
                } else {
                    let j = i - nu;
                    map.states.push(BoxEntry {
                        ineq,
                        var: index(k * nx + j),
                        diag: index(k * nx * nx + j * (nx + 1)),
                    });
                }
            }
        }
        map
    }

    /// `out[box] = ` the box's variable in `x` or `u`.
    pub fn gather(&self, x: &[f64], u: &[f64], out: &mut [f64]) {
        for e in &self.inputs {
            out[e.ineq as usize] = u[e.var as usize];
        }
        for e in &self.states {
            out[e.ineq as usize] = x[e.var as usize];
        }
    }

    /// `gx[var] += v[box]`, `gu[var] += v[box]` (the transposed gather).
    pub fn scatter_add(&self, v: &[f64], gx: &mut [f64], gu: &mut [f64]) {
        for e in &self.inputs {
            gu[e.var as usize] += v[e.ineq as usize];
        }
        for e in &self.states {
            gx[e.var as usize] += v[e.ineq as usize];
        }
    }

    /// `hq[diag] = q[diag] + d[box]`, `hr[diag] = r[diag] + d[box]`.
    pub fn set_diagonal(&self, d: &[f64], q: &[f64], r: &[f64], hq: &mut [f64], hr: &mut [f64]) {
        for e in &self.inputs {
            let i = e.diag as usize;
            hr[i] = r[i] + d[e.ineq as usize];
        }
        for e in &self.states {
            let i = e.diag as usize;
            hq[i] = q[i] + d[e.ineq as usize];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Horizon 3, NX = 3, NU = 2: node 0 bounds u_1, node 1 x_2 and u_0, node 3 x_0.
    fn problem() -> OcpQp {
        let boxes = vec![vec![1], vec![2 + 2, 0], vec![], vec![2]];
        OcpQp::with_boxes(3, 3, 2, &boxes, &[0, 0, 0, 0]).unwrap()
    }

    #[test]
    fn entries_name_the_variable_and_its_diagonal() {
        let map = BoxMap::new(&problem());
        let e = |ineq, var, diag| BoxEntry { ineq, var, diag };
        // u_1 of node 0; u_0 of node 1 (R_1 starts at 4).
        assert_eq!(map.inputs, vec![e(0, 1, 3), e(2, 2, 4)]);
        // x_2 of node 1 (Q_1 starts at 9, entry (2, 2) at 8); x_0 of node 3.
        assert_eq!(map.states, vec![e(1, 5, 17), e(3, 9, 27)]);
    }

    #[test]
    fn gather_and_scatter_are_transposes() {
        let map = BoxMap::new(&problem());
        let x: Vec<f64> = (0..12).map(|i| 10.0 + f64::from(i)).collect();
        let u: Vec<f64> = (0..6).map(|i| -1.0 - f64::from(i)).collect();
        let mut out = [0.0; 4];
        map.gather(&x, &u, &mut out);
        assert_eq!(out, [u[1], x[3 + 2], u[2], x[9]]);
        let (mut gx, mut gu) = (vec![0.0; 12], vec![0.0; 6]);
        map.scatter_add(&[1.0, 2.0, 3.0, 4.0], &mut gx, &mut gu);
        // <gather(x, u), v> = <x, gx> + <u, gu> for v = (1, 2, 3, 4).
        let lhs: f64 = out
            .iter()
            .zip([1.0, 2.0, 3.0, 4.0])
            .map(|(a, b)| a * b)
            .sum();
        let rhs: f64 = x
            .iter()
            .zip(&gx)
            .chain(u.iter().zip(&gu))
            .map(|(a, b)| a * b)
            .sum();
        assert_eq!(lhs, rhs);
        assert_eq!((gu[1], gx[5], gu[2], gx[9]), (1.0, 2.0, 3.0, 4.0));
    }
}
