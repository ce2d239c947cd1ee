//! `lolnmpc sim --px4 <addr>`: our plant as PX4 SITL's simulator, with no
//! controller of ours: PX4's own estimator, rate controller and mixer close
//! the loop, and whatever flies PX4 (a ground station, an offboard computer,
//! `lolnmpc px4-offboard`) flies our plant.

use std::path::PathBuf;

use nalgebra::Vector3;

use super::{study_inputs, CliError};
use crate::px4::{Link, SimEndpoint, SitlConfig, SitlPlant};
use crate::sim::VehicleState;

/// Arguments of `lolnmpc sim`.
#[derive(clap::Args, Debug)]
pub struct SimArgs {
    /// Serve PX4's simulator link here (PX4 v1.13 SITL connects to TCP 4560: `tcpin:127.0.0.1:4560`).
    #[arg(long)]
    pub px4: String,
    /// Vehicle file (default: the paper's vehicle).
    #[arg(long)]
    pub vehicle: Option<PathBuf>,
    /// PX4 SITL file (default config/px4/sitl.toml).
    #[arg(long)]
    pub sitl: Option<PathBuf>,
    /// Seed of the sensor noise.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The pad's position, world ENU (m): `x,y,z`.
    #[arg(long, default_value = "0,0,0", value_delimiter = ',', num_args = 3)]
    pub start: Vec<f64>,
    /// Stop after this much plant time (s); default: until PX4 closes the link.
    #[arg(long)]
    pub duration_s: Option<f64>,
    /// Run the plant in real time (each IMU step waits for the wall clock), for a controller
    /// that flies PX4 on the wall clock (`lolnmpc px4-offboard`); otherwise as fast as PX4 answers.
    #[arg(long)]
    pub real_time: bool,
}

/// Runs `lolnmpc sim --px4`.
pub fn run(args: SimArgs) -> Result<(), CliError> {
    let vehicle = study_inputs::vehicle(&args.vehicle)?;
    let sitl = match &args.sitl {
        Some(path) => SitlConfig::from_file(path)?,
        None => SitlConfig::shipped(),
    };
    let start = Vector3::new(args.start[0], args.start[1], args.start[2]);
    let mut plant = SitlPlant::new(&vehicle, &sitl, VehicleState::hover(&vehicle, start, 0.0), args.seed)?;
    println!("waiting for PX4 on {}", args.px4);
    let mut endpoint = SimEndpoint::new(Link::open(&args.px4)?);
    println!("PX4 connected; serving HIL_SENSOR at {} Hz, HIL_GPS at {} Hz", sitl.imu.rate_hz, sitl.gps.rate_hz);
    let mut next_report = 1.0;
    let clock = std::time::Instant::now();
    loop {
        if args.real_time {
            let ahead = plant.time() - clock.elapsed().as_secs_f64();
            if ahead > 0.0 {
                std::thread::sleep(std::time::Duration::from_secs_f64(ahead));
            }
        }
        if let Err(error) = endpoint.exchange(&mut plant, &sitl, &mut |_, _, _| Ok(())) {
            println!("stopped at t = {:.3} s: {error}", plant.time());
            return Ok(());
        }
        if plant.time() >= next_report {
            let s = plant.state();
            println!(
                "t {:7.2} s  position {:7.2} {:7.2} {:7.2} m  speed {:5.2} m/s  ESC {:?}",
                plant.time(),
                s.position.x,
                s.position.y,
                s.position.z,
                s.velocity.norm(),
                endpoint.motor_outputs().map(|u| (u * 1000.0).round() / 1000.0)
            );
            next_report += 1.0;
        }
        if args.duration_s.is_some_and(|d| plant.time() >= d) {
            return Ok(());
        }
    }
}
