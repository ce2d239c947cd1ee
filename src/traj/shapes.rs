//! The paper's benchmark shapes as waypoint sequences (and the hypotrochoid's
//! parametric curve).

use nalgebra::Vector3;

use super::TrajError;

/// A benchmark shape of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// Planar figure-8 at z = 0.
    Fig8,
    /// The figure-8 with z = -y / 3 (z in [-5, 5]).
    Fig8Slanted,
    /// Hypotrochoid R = 15, r = 9, d = 15 (five outer tips).
    Hypotrochoid,
}

/// Loops (half figure-8s, each from the origin back to it, alternately the
/// x > 0 and the x < 0 one) of the paper's CPC and Poly figure-8 files: the
/// x > 0 loop three times, the x < 0 loop twice.
pub const FIG8_LOOPS: usize = 5;

/// Loops of the paper's PMM figure-8 files (each loop twice).
pub const FIG8_LOOPS_PMM: usize = 4;

/// The figure-8's two loops (x, y), each after leaving the origin; each closes
/// back at the origin.
const FIG8_LOOP_WAYPOINTS: [[(f64, f64); 3]; 2] = [
    [(15.0, -15.0), (20.0, 0.0), (15.0, 15.0)],
    [(-15.0, -15.0), (-20.0, 0.0), (-15.0, 15.0)],
];

/// Offset (in the curve parameter s, degrees) of the waypoints either side of
/// each hypotrochoid tip.
pub const HYPOTROCHOID_SIDE_DEG: f64 = 60.92;

/// Tips of the paper's hypotrochoid files: tips 1, 2, 3, 4, 0, 1, 2 from the
/// origin (tip k at s = 6 pi k / 5).
pub const HYPOTROCHOID_TIPS: usize = 7;

impl Shape {
    /// Parses `fig8`, `fig8_slanted` or `hypotrochoid`.
    pub fn parse(name: &str) -> Result<Self, TrajError> {
        match name {
            "fig8" => Ok(Shape::Fig8),
            "fig8_slanted" => Ok(Shape::Fig8Slanted),
            "hypotrochoid" => Ok(Shape::Hypotrochoid),
            other => Err(TrajError::invalid(
                "shape",
                format!("`{other}`, expected fig8, fig8_slanted or hypotrochoid"),
            )),
        }
    }

    /// The shape's name as used in file names.
    pub fn name(self) -> &'static str {
        match self {
            Shape::Fig8 => "fig8",
            Shape::Fig8Slanted => "fig8_slanted",
            Shape::Hypotrochoid => "hypotrochoid",
        }
    }

    /// The number of loops (figure-8s) or tips (hypotrochoid) the paper's
    /// CPC and Poly files fly: [`FIG8_LOOPS`], [`HYPOTROCHOID_TIPS`].
    pub fn default_count(self) -> usize {
        match self {
            Shape::Fig8 | Shape::Fig8Slanted => FIG8_LOOPS,
            Shape::Hypotrochoid => HYPOTROCHOID_TIPS,
        }
    }

    /// The waypoint sequence the paper's CPC and Poly files fly
    /// (`waypoints_with(self.default_count())`).
    pub fn waypoints(self) -> Vec<Vector3<f64>> {
        self.waypoints_with(self.default_count())
    }

    /// The waypoint sequence starting at the origin (at rest) and ending at
    /// rest at the last point. The figure-8s fly `count` loops, alternately
    /// the x > 0 and the x < 0 one, each back to the origin; the hypotrochoid
    /// flies `count` tips from tip 1 on (tip k at s = 6 pi k / 5, k mod 5),
    /// with a waypoint at each tip and at +-[`HYPOTROCHOID_SIDE_DEG`] around
    /// it, ending at the last side point.
    pub fn waypoints_with(self, count: usize) -> Vec<Vector3<f64>> {
        let mut w = vec![Vector3::zeros()];
        match self {
            Shape::Fig8 | Shape::Fig8Slanted => {
                let slant = if self == Shape::Fig8Slanted {
                    -1.0 / 3.0
                } else {
                    0.0
                };
                for lp in 0..count {
                    for &(x, y) in FIG8_LOOP_WAYPOINTS[lp % 2]
                        .iter()
                        .chain(std::iter::once(&(0.0, 0.0)))
                    {
                        w.push(Vector3::new(x, y, slant * y));
                    }
                }
            }
            Shape::Hypotrochoid => {
                let side = HYPOTROCHOID_SIDE_DEG.to_radians();
                for tip in 1..=count {
                    let s = 6.0 * std::f64::consts::PI * (tip % 5) as f64 / 5.0;
                    for ds in [-side, 0.0, side] {
                        w.push(hypotrochoid(s + ds));
                    }
                }
            }
        }
        w
    }
}

/// The hypotrochoid R = 15, r = 9, d = 15 at parameter `s`:
/// `x = 6 cos s + 15 cos(2s/3)`, `y = 6 sin s - 15 sin(2s/3)`, `z = 0`.
pub fn hypotrochoid(s: f64) -> Vector3<f64> {
    let u = 2.0 * s / 3.0;
    Vector3::new(
        6.0 * s.cos() + 15.0 * u.cos(),
        6.0 * s.sin() - 15.0 * u.sin(),
        0.0,
    )
}
