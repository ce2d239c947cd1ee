//! The feasibility projection of a reference's thrust vector onto the cone of
//! tilts a quadrotor can fly.
//!
//! Why: a reference's acceleration `a` asks for the thrust vector
//! `c = m (a - g) + drag`; an upright quadrotor can only push along its body
//! z axis, so `c` must point up. Point-mass (PMM) references ignore this: the
//! paper's `pmm_fig8_slanted_drag_3.5g` asks for `a_z = -35 m/s^2` for 0.2 s
//! at a time, a thrust vector 160 deg from vertical, and differential flatness
//! turned it into an upside-down attitude reference that both controllers
//! chased into a flip. The paper does not say what its tracker did there.
//!
//! What: the Euclidean projection of `c` onto the convex cone
//! `K = { c : angle(c, e_z) <= max_tilt }`, the closest thrust vector an
//! upright vehicle tilted at most `max_tilt` can give: `c` itself inside `K`
//! (so feasible references are untouched, bit for bit); zero thrust (free
//! fall) in the polar cone, where every direction of `K` points away from
//! `c`; otherwise `c`'s component along the boundary ray `d` in `c`'s own
//! vertical plane. The time derivative is the projection's Jacobian applied to
//! `dc`, so the body-rate reference stays exact on every piece.

use nalgebra::Vector3;

/// `c` and its time derivative `dc`, projected onto the cone of tilts at most
/// `max_tilt` (rad, in (0, pi/2]) about world up (see the module documentation).
pub(crate) fn project_thrust(c: &Vector3<f64>, dc: &Vector3<f64>, max_tilt: f64) -> (Vector3<f64>, Vector3<f64>) {
    let (s, k) = max_tilt.sin_cos();
    let horizontal = Vector3::new(c.x, c.y, 0.0);
    let h = horizontal.norm();
    let v = c.z;
    if h * k <= v * s {
        return (*c, *dc);
    }
    if h * s <= -v * k {
        return (Vector3::zeros(), Vector3::zeros());
    }
    // Here h > 0: with h = 0 one of the two tests above holds.
    let e = horizontal / h;
    let dc_h = Vector3::new(dc.x, dc.y, 0.0);
    let de = (dc_h - e * e.dot(&dc_h)) / h;
    let d = Vector3::new(s * e.x, s * e.y, k);
    let dd = de * s;
    let lambda = h * s + v * k;
    let dlambda = s * e.dot(&dc_h) + k * dc.z;
    (d * lambda, d * dlambda + dd * lambda)
}

#[cfg(test)]
mod tests {
    use super::project_thrust;
    use nalgebra::Vector3;

    const TILT: f64 = 80.0 * std::f64::consts::PI / 180.0;

    fn tilt(c: &Vector3<f64>) -> f64 {
        c.xy().norm().atan2(c.z)
    }

    #[test]
    fn inside_the_cone_nothing_changes() {
        let (c, dc) = (Vector3::new(3.0, -4.0, 2.0), Vector3::new(0.1, 0.2, 0.3));
        assert_eq!(project_thrust(&c, &dc, TILT), (c, dc));
    }

    #[test]
    fn straight_down_projects_to_free_fall() {
        let c = Vector3::new(0.5, 0.0, -20.0);
        assert_eq!(project_thrust(&c, &Vector3::new(1.0, 2.0, 3.0), TILT).0, Vector3::zeros());
    }

    /// Outside both cones the projection lies on the boundary and is the
    /// closest point of it: no point of a fine sweep of the boundary ray in
    /// any azimuth is closer.
    #[test]
    fn outside_it_is_the_closest_boundary_point() {
        let c = Vector3::new(7.7, 1.0, -21.6);
        let (p, _) = project_thrust(&c, &Vector3::zeros(), TILT);
        assert!((tilt(&p) - TILT).abs() < 1e-12, "tilt {}", tilt(&p).to_degrees());
        let best = (p - c).norm();
        for i in 0..360 {
            let az = (i as f64).to_radians();
            let d = Vector3::new(TILT.sin() * az.cos(), TILT.sin() * az.sin(), TILT.cos());
            for j in 0..200 {
                let q = d * (j as f64 * 0.1);
                assert!((q - c).norm() >= best - 1e-12, "{q:?} closer than {p:?}");
            }
        }
    }

    /// The derivative is the projection's Jacobian: central differences of
    /// the projection along `c + t dc` match it.
    #[test]
    fn derivative_matches_finite_differences() {
        let (c, dc) = (Vector3::new(7.7, 1.0, -21.6), Vector3::new(-3.0, 5.0, 2.0));
        let (_, derivative) = project_thrust(&c, &dc, TILT);
        let h = 1e-6;
        let ahead = project_thrust(&(c + dc * h), &Vector3::zeros(), TILT).0;
        let behind = project_thrust(&(c - dc * h), &Vector3::zeros(), TILT).0;
        let fd = (ahead - behind) / (2.0 * h);
        assert!((fd - derivative).norm() < 1e-6 * (1.0 + derivative.norm()), "{fd:?} vs {derivative:?}");
    }
}
