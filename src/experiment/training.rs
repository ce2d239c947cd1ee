//! The tuning protocol's training set: random closed loops planned by our
//! own generators, smooth (minimum-snap Poly) and bang-bang (PMM) in turn, at
//! thrust limits drawn in [2, 3.5] g, from a seed. None is one of the
//! study's 18 cases (their shapes are the figure-8s and the hypotrochoid)
//! nor one of the paper's files, so tuning on them never sees an evaluated
//! trajectory.

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::sim::VehicleConfig;
use crate::traj::{generate_pmm, generate_poly, PmmOptions, PolyOptions, ThrustLimit, Trajectory};

use super::case::Method;
use super::trajectories::REFERENCE_DT;

/// Thrust-to-weight limits (g) the training trajectories are drawn from.
pub const TRAINING_THRUST_G: (f64, f64) = (2.0, 3.5);
/// Waypoints of a training loop besides the start and end at the origin.
const LOOP_POINTS: (usize, usize) = (5, 7);
/// Radius range (m) of a loop's waypoints about its centre.
const LOOP_RADIUS_M: (f64, f64) = (8.0, 18.0);
/// Height range (m) of a loop's waypoints.
const LOOP_HEIGHT_M: (f64, f64) = (-3.0, 3.0);

/// One training trajectory.
#[derive(Debug, Clone)]
pub struct TrainingTrajectory {
    /// `train<i>_<poly|pmm>_<n>g`.
    pub name: String,
    /// Poly or Pmm.
    pub method: Method,
    /// The planner's thrust-to-weight limit (g).
    pub thrust_g: f64,
    /// The waypoints planned through (start and end at the origin, at rest).
    pub waypoints: Vec<Vector3<f64>>,
    /// The reference, resampled to [`REFERENCE_DT`].
    pub trajectory: Trajectory,
}

/// `count` training trajectories drawn from `seed`: even indices Poly, odd
/// PMM; each a loop from the origin through 5 to 7 waypoints at angles
/// spread around a centre one radius away (radii 8-18 m, heights +-3 m) and
/// back. PMM uses the vehicle's drag and the study's speed caps (15 m/s
/// below 3 g, 20 m/s above), Poly the acceleration-norm limit, as the
/// study's cases do.
pub fn training_set(seed: u64, count: usize, vehicle: &VehicleConfig) -> Result<Vec<TrainingTrajectory>, String> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x7a11_5e7);
    (0..count)
        .map(|i| {
            let method = if i % 2 == 0 { Method::Poly } else { Method::Pmm };
            let thrust_g = (rng.gen_range(TRAINING_THRUST_G.0..=TRAINING_THRUST_G.1) * 10.0).round() / 10.0;
            let waypoints = random_loop(&mut rng);
            let name = format!("train{i}_{}_{thrust_g}g", method.name());
            let planned = match method {
                Method::Pmm => {
                    let drag = Vector3::from(vehicle.body.drag_n_s_m) / vehicle.body.mass_kg;
                    let options = PmmOptions { thrust_g, v_max: Some(if thrust_g < 3.0 { 15.0 } else { 20.0 }), drag: Some(drag) };
                    let plan = generate_pmm(&waypoints, &options).map_err(|e| format!("{name}: PMM: {e}"))?;
                    plan.to_trajectory(0.001).map_err(|e| format!("{name}: PMM: {e}"))?
                }
                _ => {
                    let options = PolyOptions { thrust_g, limit: ThrustLimit::AccelerationNorm };
                    let spline = generate_poly(&waypoints, &options).map_err(|e| format!("{name}: Poly: {e}"))?;
                    spline.to_trajectory(REFERENCE_DT).map_err(|e| format!("{name}: Poly: {e}"))?
                }
            };
            let trajectory = planned.resample(REFERENCE_DT).map_err(|e| format!("{name}: resampling: {e}"))?;
            Ok(TrainingTrajectory { name, method, thrust_g, waypoints, trajectory })
        })
        .collect()
}

/// A loop from the origin around a centre one radius away and back.
fn random_loop(rng: &mut ChaCha8Rng) -> Vec<Vector3<f64>> {
    let points = rng.gen_range(LOOP_POINTS.0..=LOOP_POINTS.1);
    let radius = rng.gen_range(LOOP_RADIUS_M.0..LOOP_RADIUS_M.1);
    let heading = rng.gen_range(0.0..std::f64::consts::TAU);
    let centre = Vector3::new(radius * heading.cos(), radius * heading.sin(), 0.0);
    let spacing = std::f64::consts::TAU / (points + 1) as f64;
    let mut waypoints = vec![Vector3::zeros()];
    for j in 1..=points {
        let angle = heading + std::f64::consts::PI + spacing * (j as f64 + rng.gen_range(-0.3..0.3));
        let r = rng.gen_range(LOOP_RADIUS_M.0..LOOP_RADIUS_M.1);
        let z = rng.gen_range(LOOP_HEIGHT_M.0..LOOP_HEIGHT_M.1);
        waypoints.push(centre + Vector3::new(r * angle.cos(), r * angle.sin(), z));
    }
    waypoints.push(Vector3::zeros());
    waypoints
}
