//! `lolnmpc traj`: generate reference trajectories (Poly, PMM) into the
//! native CSV format, summarise any readable trajectory file, plot a path.

mod plot;

use std::path::PathBuf;

use clap::{Args, Subcommand, ValueEnum};
use nalgebra::Vector3;

use super::{output_paths, ranges, CliError};
use crate::sim::VehicleConfig;
use crate::traj::{
    generate_pmm, generate_poly, generate_poly_rate_limited, read_trajectory, thrust_acceleration,
    write_native_csv, PmmOptions, PolyOptions, Shape, ThrustLimit, TrajStats, Trajectory, G,
};

/// Arguments of this subcommand.
#[derive(Args, Debug)]
pub struct TrajArgs {
    #[command(subcommand)]
    command: TrajCommand,
}

#[derive(Subcommand, Debug)]
enum TrajCommand {
    /// Generate a trajectory and write it as native CSV.
    Generate(GenerateArgs),
    /// Print duration, max speed and peak |a - g| of a trajectory file (any supported format).
    Info {
        /// The trajectory file (native, or the paper's cpc/pmm/poly; auto-detected).
        file: PathBuf,
    },
    /// Draw a trajectory's path (x-y and x-z) as PNG.
    Plot {
        /// The trajectory file (any supported format).
        file: PathBuf,
        /// The PNG to write.
        #[arg(long)]
        out: PathBuf,
    },
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum Method {
    /// Minimum-snap spline, time-scaled to the thrust limit.
    Poly,
    /// Point-mass minimum time.
    Pmm,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum Limit {
    /// |a - g| <= n g.
    Thrust,
    /// |a| <= (n - 1) g (what the paper's Poly files satisfy).
    Accel,
}

#[derive(Args, Debug)]
struct GenerateArgs {
    /// Generator.
    #[arg(long, value_enum)]
    method: Method,
    /// Shape: fig8, fig8_slanted or hypotrochoid.
    #[arg(long)]
    shape: String,
    /// Thrust-to-weight limit n (thrust acceleration at most n g), in [1.1, 10].
    #[arg(long = "g", value_parser = ranges::thrust_g)]
    thrust_g: f64,
    /// Speed cap (m/s, in [1, 100]), PMM only.
    #[arg(long, value_parser = ranges::vmax)]
    vmax: Option<f64>,
    /// Count the paper vehicle's linear body drag (per world axis, per unit mass) in the PMM thrust limit.
    #[arg(long)]
    drag: bool,
    /// Loops (figure-8s; default 5, the paper's PMM files fly 4) or tips (hypotrochoid; default 7), in [1, 50].
    #[arg(long, value_parser = ranges::shape_count)]
    count: Option<usize>,
    /// Poly only: body-rate limits per body axis x y z (rad/s, each in [0.1, 50]), e.g. `--max-body-rate 6 6 3`.
    #[arg(long, num_args = 3, value_names = ["WX", "WY", "WZ"], value_parser = ranges::body_rate_limit)]
    max_body_rate: Option<Vec<f64>>,
    /// Poly only: how the limit bounds the acceleration.
    #[arg(long, value_enum, default_value = "thrust")]
    limit: Limit,
    /// Sample period of the written file (s, in [0.0001, 1]); default 0.001 (pmm) or 0.01 (poly), the paper's.
    #[arg(long, value_parser = ranges::sample_dt)]
    dt: Option<f64>,
    /// Output file (native CSV).
    #[arg(long)]
    out: PathBuf,
}

/// Runs the subcommand.
pub fn run(args: TrajArgs) -> Result<(), CliError> {
    match args.command {
        TrajCommand::Generate(g) => generate(&g),
        TrajCommand::Info { file } => {
            let (traj, format) = read_trajectory(&file)?;
            println!(
                "{}: format {format:?}, {} samples",
                file.display(),
                traj.samples().len()
            );
            print_stats(&traj);
            Ok(())
        }
        TrajCommand::Plot { file, out } => {
            output_paths::check_file("--out", &out)?;
            let (traj, _) = read_trajectory(&file)?;
            let labelled = plot::plot_path(&traj, &out)?;
            if !labelled {
                println!("no usable font found: drew {} without text", out.display());
            } else {
                println!("wrote {}", out.display());
            }
            Ok(())
        }
    }
}

fn generate(g: &GenerateArgs) -> Result<(), CliError> {
    output_paths::check_file("--out", &g.out)?;
    let shape = Shape::parse(&g.shape)?;
    let waypoints = shape.waypoints_with(g.count.unwrap_or_else(|| shape.default_count()));
    let (traj, drag) = match g.method {
        Method::Poly => {
            if g.vmax.is_some() || g.drag {
                return Err("--vmax and --drag apply to --method pmm only".into());
            }
            let limit = if g.limit == Limit::Accel {
                ThrustLimit::AccelerationNorm
            } else {
                ThrustLimit::ThrustNorm
            };
            let options = PolyOptions {
                thrust_g: g.thrust_g,
                limit,
            };
            let spline = match &g.max_body_rate {
                Some(w) => generate_poly_rate_limited(
                    &waypoints,
                    &options,
                    &Vector3::new(w[0], w[1], w[2]),
                )?,
                None => generate_poly(&waypoints, &options)?,
            };
            (spline.to_trajectory(g.dt.unwrap_or(0.01))?, None)
        }
        Method::Pmm => {
            if g.limit != Limit::Thrust || g.max_body_rate.is_some() {
                return Err("--limit and --max-body-rate apply to --method poly only".into());
            }
            let drag = if g.drag {
                let body = VehicleConfig::paper().body;
                Some(Vector3::from(body.drag_n_s_m) / body.mass_kg)
            } else {
                None
            };
            let plan = generate_pmm(
                &waypoints,
                &PmmOptions {
                    thrust_g: g.thrust_g,
                    v_max: g.vmax,
                    drag,
                },
            )?;
            (plan.to_trajectory(g.dt.unwrap_or(0.001))?, drag)
        }
    };
    write_native_csv(&traj, &g.out)?;
    println!(
        "wrote {} ({} samples)",
        g.out.display(),
        traj.samples().len()
    );
    print_stats(&traj);
    if let Some(d) = drag {
        let peak = traj
            .samples()
            .iter()
            .map(|s| thrust_acceleration(&s.a, &s.v, &d).norm())
            .fold(0.0, f64::max);
        println!(
            "peak thrust acceleration incl. drag {peak:.3} m/s^2 ({:.3} g)",
            peak / G
        );
    }
    Ok(())
}

fn print_stats(traj: &Trajectory) {
    let s = TrajStats::of(traj);
    println!("duration {:.3} s", s.duration);
    println!("max speed {:.3} m/s", s.max_speed);
    println!(
        "peak |a - g| {:.3} m/s^2 ({:.3} g)",
        s.peak_thrust_acc,
        s.peak_thrust_acc / G
    );
}
