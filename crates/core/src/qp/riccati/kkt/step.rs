//! Step lengths along a Newton direction and the update of the iterate.

use super::Kkt;
use crate::linalg::dense::{all_finite, axpy, dot_lanes};

impl Kkt {
    /// The largest step in `[0, cap]` keeping every slack and multiplier
    /// nonnegative along the last [`Kkt::direction`].
    pub fn max_step(&self, cap: f64) -> f64 {
        // ratio = max -d / v over the entries that tighten (`d < 0`), 0 if none.
        if self.ratio * cap > 1.0 {
            1.0 / self.ratio
        } else {
            cap
        }
    }

    /// Mean complementarity after a step of `alpha` along the last [`Kkt::direction`].
    pub fn mu_after(&self, alpha: f64) -> f64 {
        if self.active == 0 {
            return 0.0;
        }
        let [c0, c1, c2] = self.comp_poly;
        (c0 + alpha * (c1 + alpha * c2)) / self.active as f64
    }

    /// Keeps the current direction's slack and multiplier parts as the affine
    /// one (by swapping buffers: the next direction overwrites every entry).
    pub fn keep_affine(&mut self) {
        std::mem::swap(&mut self.aff[0], &mut self.dsl);
        std::mem::swap(&mut self.aff[1], &mut self.dsu);
        std::mem::swap(&mut self.aff[2], &mut self.dlaml);
        std::mem::swap(&mut self.aff[3], &mut self.dlamu);
    }

    /// Moves the iterate by `alpha` along the direction; false if it is not
    /// finite. Also sums the new complementarity for [`Kkt::stepped_residuals`].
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
            axpy(alpha, d, v);
            finite &= all_finite(v);
        }
        self.comp = dot_lanes(&self.sl, &self.laml) + dot_lanes(&self.su, &self.lamu);
        finite
    }
}
