//! Step lengths along a Newton direction and the update of the iterate.

use super::Kkt;

impl Kkt {
    /// The largest step in `[0, cap]` keeping every slack and multiplier nonnegative.
    pub fn max_step(&self, cap: f64) -> f64 {
        let mut alpha = cap;
        for (v, d) in [
            (&self.sl, &self.dsl),
            (&self.su, &self.dsu),
            (&self.laml, &self.dlaml),
            (&self.lamu, &self.dlamu),
        ] {
            for (vi, di) in v.iter().zip(d.iter()) {
                // Divides only where the bound tightens (`v + alpha d < 0`).
                if *di < 0.0 && alpha * -di > *vi {
                    alpha = -vi / di;
                }
            }
        }
        alpha
    }

    /// Mean complementarity after a step of `alpha`.
    pub fn mu_after(&self, alpha: f64) -> f64 {
        if self.active == 0 {
            return 0.0;
        }
        let mut sum = 0.0;
        for i in 0..self.sl.len() {
            if self.has_l[i] {
                sum += (self.sl[i] + alpha * self.dsl[i]) * (self.laml[i] + alpha * self.dlaml[i]);
            }
            if self.has_u[i] {
                sum += (self.su[i] + alpha * self.dsu[i]) * (self.lamu[i] + alpha * self.dlamu[i]);
            }
        }
        sum / self.active as f64
    }

    /// Stores the current direction's slack and multiplier parts as the affine one.
    pub fn keep_affine(&mut self) {
        self.aff[0].copy_from_slice(&self.dsl);
        self.aff[1].copy_from_slice(&self.dsu);
        self.aff[2].copy_from_slice(&self.dlaml);
        self.aff[3].copy_from_slice(&self.dlamu);
    }

    /// Moves the iterate by `alpha` along the direction; false if it is not finite.
    pub fn take_step(&mut self, alpha: f64) -> bool {
        let pairs: [(&mut Vec<f64>, &Vec<f64>); 7] = [
            (&mut self.x, &self.dx),
            (&mut self.u, &self.du),
            (&mut self.pi, &self.dpi),
            (&mut self.sl, &self.dsl),
            (&mut self.su, &self.dsu),
            (&mut self.laml, &self.dlaml),
            (&mut self.lamu, &self.dlamu),
        ];
        let mut finite = true;
        for (v, d) in pairs {
            for (vi, di) in v.iter_mut().zip(d.iter()) {
                *vi += alpha * di;
                finite &= vi.is_finite();
            }
        }
        finite
    }
}
