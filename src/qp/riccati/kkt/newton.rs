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

use super::lanes::{dot, max_ratio};
use super::Kkt;
use crate::qp::riccati::recursion::LqData;
use crate::qp::riccati::OcpQp;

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
        let m = self.lo.len();
        let (has_l, has_u) = (&self.has_l[..m], &self.has_u[..m]);
        let (sl, su) = (&self.sl[..m], &self.su[..m]);
        let (laml, lamu) = (&self.laml[..m], &self.lamu[..m]);
        let (isl, isu) = (&mut self.inv_sl[..m], &mut self.inv_su[..m]);
        let (ill, ilu) = (&mut self.inv_laml[..m], &mut self.inv_lamu[..m]);
        let row = &mut self.row[..m];
        for i in 0..m {
            let (l, u) = (has_l[i], has_u[i]);
            isl[i] = if l { 1.0 / sl[i] } else { 0.0 };
            isu[i] = if u { 1.0 / su[i] } else { 0.0 };
            ill[i] = if l { 1.0 / laml[i] } else { 0.0 };
            ilu[i] = if u { 1.0 / lamu[i] } else { 0.0 };
            row[i] = laml[i] * isl[i] + lamu[i] * isu[i];
        }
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
        let m = self.lo.len();
        let (sl, su) = (&self.sl[..m], &self.su[..m]);
        let (laml, lamu) = (&self.laml[..m], &self.lamu[..m]);
        let (isl, isu) = (&self.inv_sl[..m], &self.inv_su[..m]);
        let (rl, ru) = (&self.rl[..m], &self.ru[..m]);
        let [asl, asu, all, alu] = &self.aff;
        let (asl, asu, all, alu) = (&asl[..m], &asu[..m], &all[..m], &alu[..m]);
        let (rcl, rcu) = (&mut self.dlaml[..m], &mut self.dlamu[..m]);
        let row = &mut self.row[..m];
        for i in 0..m {
            let (second_l, second_u) = if CORRECTOR {
                (asl[i] * all[i], asu[i] * alu[i])
            } else {
                (0.0, 0.0)
            };
            rcl[i] = sl[i] * laml[i] - target_mu + second_l;
            rcu[i] = su[i] * lamu[i] - target_mu + second_u;
            row[i] = (rcl[i] + laml[i] * rl[i]) * isl[i] - (rcu[i] + lamu[i] * ru[i]) * isu[i];
        }
    }

    /// The slack and multiplier directions from `row = C dw` (0 at the
    /// infinite ends), with the largest ratio `-d / v` over them and the
    /// coefficients of `sum (s + a ds)(lam + a dlam)` in `a`.
    fn recover(&mut self) {
        let m = self.lo.len();
        let (has_l, has_u) = (&self.has_l[..m], &self.has_u[..m]);
        let (laml, lamu) = (&self.laml[..m], &self.lamu[..m]);
        let (isl, isu) = (&self.inv_sl[..m], &self.inv_su[..m]);
        let (rl, ru, cdw) = (&self.rl[..m], &self.ru[..m], &self.row[..m]);
        let (dsl, dsu) = (&mut self.dsl[..m], &mut self.dsu[..m]);
        let (dll, dlu) = (&mut self.dlaml[..m], &mut self.dlamu[..m]);
        for i in 0..m {
            dsl[i] = if has_l[i] { rl[i] + cdw[i] } else { 0.0 };
            dsu[i] = if has_u[i] { ru[i] - cdw[i] } else { 0.0 };
            // dlam holds the complementarity residual (`slack_gradient`).
            dll[i] = -(dll[i] + laml[i] * dsl[i]) * isl[i];
            dlu[i] = -(dlu[i] + lamu[i] * dsu[i]) * isu[i];
        }
        let (sl, su) = (&self.sl[..m], &self.su[..m]);
        let (dsl, dsu, dll, dlu) = (
            &self.dsl[..m],
            &self.dsu[..m],
            &self.dlaml[..m],
            &self.dlamu[..m],
        );
        let ratio_s = max_ratio(dsl, isl).max(max_ratio(dsu, isu));
        let ratio_lam =
            max_ratio(dll, &self.inv_laml[..m]).max(max_ratio(dlu, &self.inv_lamu[..m]));
        self.ratio = ratio_s.max(ratio_lam);
        self.comp_poly = [
            dot(sl, laml) + dot(su, lamu),
            (dot(sl, dll) + dot(laml, dsl)) + (dot(su, dlu) + dot(lamu, dsu)),
            dot(dsl, dll) + dot(dsu, dlu),
        ];
    }
}
