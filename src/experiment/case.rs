//! The paper's benchmark cases: trajectory type x shape x thrust limit.

use std::fmt;

use crate::traj::Shape;

/// How a benchmark trajectory was planned.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// Time-optimal with the full quadrotor model (complementary progress constraints).
    Cpc,
    /// Point-mass minimum time.
    Pmm,
    /// Minimum-snap polynomial.
    Poly,
}

impl Method {
    /// Every method, in the paper's table order.
    pub const ALL: [Method; 3] = [Method::Cpc, Method::Pmm, Method::Poly];

    /// `cpc`, `pmm` or `poly`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Cpc => "cpc",
            Method::Pmm => "pmm",
            Method::Poly => "poly",
        }
    }

    /// Parses `cpc`, `pmm` or `poly`.
    pub fn parse(name: &str) -> Result<Self, String> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == name)
            .ok_or_else(|| format!("method `{name}`: expected cpc, pmm or poly"))
    }

    /// Whether the paper planned this method's trajectories with drag.
    pub fn with_drag(self) -> bool {
        !matches!(self, Method::Poly)
    }
}

/// The paper's thrust-to-weight limits.
pub const THRUST_LIMITS: [f64; 2] = [2.5, 3.5];

/// Every shape, in the paper's table order.
pub const SHAPES: [Shape; 3] = [Shape::Fig8, Shape::Fig8Slanted, Shape::Hypotrochoid];

/// One benchmark case: a trajectory type, a shape and a thrust limit `n` (g).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    /// How the trajectory is planned.
    pub method: Method,
    /// Which shape it flies.
    pub shape: Shape,
    /// The planner's thrust-to-weight limit.
    pub thrust_g: f64,
}

impl Case {
    /// The paper's 18 cases: 3 methods x 3 shapes x 2 thrust limits.
    pub fn paper_cases() -> Vec<Case> {
        let mut cases = Vec::new();
        for method in Method::ALL {
            for shape in SHAPES {
                for thrust_g in THRUST_LIMITS {
                    cases.push(Case { method, shape, thrust_g });
                }
            }
        }
        cases
    }

    /// `cpc_fig8_3.5g`: the case's name in file names and reports.
    pub fn name(&self) -> String {
        format!("{}_{}_{}g", self.method.name(), self.shape.name(), self.thrust_g)
    }

    /// The file name the paper's own trajectory for this case has.
    pub fn paper_file_name(&self) -> String {
        let drag = if self.method.with_drag() { "drag" } else { "nodrag" };
        format!("{}_{}_{}_{}g.csv", self.method.name(), self.shape.name(), drag, self.thrust_g)
    }

    /// Parses a case name such as `pmm_fig8_slanted_2.5g`.
    pub fn parse(name: &str) -> Result<Case, String> {
        let expected = "expected <cpc|pmm|poly>_<fig8|fig8_slanted|hypotrochoid>_<n>g, e.g. cpc_fig8_3.5g";
        let (method, rest) = name.split_once('_').ok_or_else(|| format!("case `{name}`: {expected}"))?;
        let (shape, g) = rest.rsplit_once('_').ok_or_else(|| format!("case `{name}`: {expected}"))?;
        let thrust_g: f64 = g
            .strip_suffix('g')
            .and_then(|n| n.parse().ok())
            .filter(|n: &f64| n.is_finite() && *n > 1.0)
            .ok_or_else(|| format!("case `{name}`: thrust limit `{g}`: {expected}"))?;
        Ok(Case {
            method: Method::parse(method)?,
            shape: Shape::parse(shape).map_err(|e| format!("case `{name}`: {e}"))?,
            thrust_g,
        })
    }
}

impl fmt::Display for Case {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}
