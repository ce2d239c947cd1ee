//! Reference trajectories: the paper's shapes, the Poly (minimum-snap) and
//! PMM (point-mass minimum-time) generators, a common time-sampled
//! [`Trajectory`] type, full-state references by differential flatness, and
//! CSV files (a native format and the paper's three formats).

mod banded;
mod csv_fields;
mod csv_native;
mod csv_paper;
mod csv_ranges;
mod error;
mod flatness;
mod pmm;
mod pmm_axis;
mod pmm_decompose;
mod pmm_segment;
mod poly;
mod poly_spline;
mod sample;
mod shapes;
mod stats;
mod thrust_cone;
mod trajectory;

pub use csv_native::{parse_native_csv, read_native_csv, to_native_csv, write_native_csv};
pub use csv_paper::{
    detect_format, parse_cpc, parse_headerless, parse_trajectory, read_trajectory, TrajFormat, POLY_FILE_DT,
};
pub use error::{FileLocation, TrajError};
pub use flatness::{flat_state, full_state_reference, FlatnessParams, FullState};
pub use pmm::{generate_pmm, PmmOptions, PmmTrajectory};
pub use pmm_axis::{
    min_time as pmm_min_time, with_duration as pmm_with_duration, AxisLimits, AxisProfile,
};
pub use pmm_segment::PmmSegment;
pub use poly::{generate_poly, generate_poly_rate_limited, PolyOptions, ThrustLimit};
pub use poly_spline::PolySpline;
pub use sample::{interpolate, Sample};
pub use shapes::{
    hypotrochoid, Shape, FIG8_LOOPS, FIG8_LOOPS_PMM, HYPOTROCHOID_SIDE_DEG, HYPOTROCHOID_TIPS,
};
pub use stats::{gravity, thrust_acceleration, TrajStats, G};
pub use trajectory::{Fields, Trajectory, MAX_DURATION_S, MAX_RESAMPLE_STEPS};
