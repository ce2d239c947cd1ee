//! The Newton system of one iteration: the reduced Hessian
//! `H + C' diag(lam/s) C`, its Riccati factorisation, and the directions
//! (predictor and corrector) through it.
//!
//! The loops over the inequalities run over every entry without a branch on
//! which ends are finite: an infinite end has slack 1 and multiplier 0 (the
//! starts set them so), and its reciprocals are 0, so its terms vanish and
//! its direction is 0. The divisions of an iteration all happen in
//! [`Kkt::factorise`]: the reciprocals of the slacks and multipliers, which
//! both directions and both step lengths use.

use super::{ends, Kkt};
use crate::qp::riccati::recursion::LqData;
use crate::qp::OcpQp;

impl Kkt {
    /// Reduced Hessian `H + C' diag(lam/s) C` and its Riccati factorisation;
    /// false if it is not positive definite.
    pub fn factorise(&mut self, qp: &OcpQp) -> bool {
        self.invert();
        // Every entry an earlier iteration changed is written afresh from
        // the problem's (`load` copied every other): box diagonals first, the
        // rows' Gram terms onto them.
        self.boxes
            .set_diagonal(&self.row, &qp.q, &qp.r, &mut self.hq, &mut self.hr);
        self.rows.set_hessian(
            &self.row[self.nb..],
            (&qp.q, &qp.s, &qp.r),
            (&mut self.hq, &mut self.hs, &mut self.hr),
        );
        let lq = LqData {
            ab: &self.ab,
            abt: &self.abt,
            range: &self.range,
            hq: &self.hq,
            hs: &self.hs,
            hr: &self.hr,
        };
        self.riccati.factorise(&lq, &self.e)
    }

    /// The reciprocals of the slacks and multipliers at the finite ends (0 at
    /// the infinite ones) and the reduced-Hessian weights `lam/s` into `row`.
    fn invert(&mut self) {
        ends::invert(
            &self.has_l,
            &self.sl,
            &self.laml,
            &mut self.inv_sl,
            &mut self.inv_laml,
        );
        ends::invert(
            &self.has_u,
            &self.su,
            &self.lamu,
            &mut self.inv_su,
            &mut self.inv_lamu,
        );
        ends::weights(
            &self.laml,
            &self.inv_sl,
            &self.lamu,
            &self.inv_su,
            &mut self.row,
        );
    }

    /// The Newton direction for the complementarity target `target_mu`, with the
    /// Mehrotra second-order term of the stored affine direction if `corrector`;
    /// also the largest step along it and its complementarity polynomial
    /// ([`Kkt::max_step`], [`Kkt::mu_after`]).
    pub fn direction(&mut self, target_mu: f64, corrector: bool) {
        if corrector {
            self.slack_gradient::<true>(target_mu);
        } else {
            self.slack_gradient::<false>(target_mu);
        }
        self.gx.copy_from_slice(&self.rdx);
        self.gu.copy_from_slice(&self.rdu);
        self.boxes
            .scatter_add(&self.row, &mut self.gx, &mut self.gu);
        self.rows
            .add_transposed_all(&self.row[self.nb..], &mut self.gx, &mut self.gu);
        let lq = LqData {
            ab: &self.ab,
            abt: &self.abt,
            range: &self.range,
            hq: &self.hq,
            hs: &self.hs,
            hr: &self.hr,
        };
        self.riccati.solve(
            &lq,
            &self.gx,
            &self.gu,
            &mut self.dx,
            &mut self.du,
            &mut self.dpi,
        );
        Self::constraint_values(
            &self.boxes,
            &self.rows,
            self.nb,
            &self.dx,
            &self.du,
            &mut self.row,
        );
        self.recover();
    }

    /// The complementarity residuals `s lam - target_mu (+ ds_aff dlam_aff)`
    /// into `dlam` (kept for [`Kkt::recover`]) and the gradient they and the
    /// slack residuals add, `(rc_l + lam_l r_l) / s_l - (rc_u + lam_u r_u) / s_u`,
    /// into `row`.
    fn slack_gradient<const CORRECTOR: bool>(&mut self, target_mu: f64) {
        let [asl, asu, all, alu] = &self.aff;
        ends::gradient::<CORRECTOR, false>(
            &self.sl,
            &self.laml,
            &self.inv_sl,
            &self.rl,
            (asl, all),
            target_mu,
            &mut self.dlaml,
            &mut self.row,
        );
        ends::gradient::<CORRECTOR, true>(
            &self.su,
            &self.lamu,
            &self.inv_su,
            &self.ru,
            (asu, alu),
            target_mu,
            &mut self.dlamu,
            &mut self.row,
        );
    }

    /// The slack and multiplier directions from `row = C dw` (0 at the
    /// infinite ends), with the largest ratio `-d / v` over them and the
    /// coefficients of `sum (s + a ds)(lam + a dlam)` in `a`.
    fn recover(&mut self) {
        let (inv_sl, inv_su) = (&self.inv_sl, &self.inv_su);
        ends::recover::<false>(
            &self.has_l,
            &self.rl,
            &self.row,
            &self.laml,
            inv_sl,
            &mut self.dsl,
            &mut self.dlaml,
        );
        ends::recover::<true>(
            &self.has_u,
            &self.ru,
            &self.row,
            &self.lamu,
            inv_su,
            &mut self.dsu,
            &mut self.dlamu,
        );
        let (ratio_l, cl) = ends::step_terms(
            &self.sl,
            &self.laml,
            &self.dsl,
            &self.dlaml,
            inv_sl,
            &self.inv_laml,
        );
        let (ratio_u, cu) = ends::step_terms(
            &self.su,
            &self.lamu,
            &self.dsu,
            &self.dlamu,
            inv_su,
            &self.inv_lamu,
        );
        self.ratio = ratio_l.max(ratio_u);
        self.comp_poly = [cl[0] + cu[0], cl[1] + cu[1], cl[2] + cu[2]];
    }
}
