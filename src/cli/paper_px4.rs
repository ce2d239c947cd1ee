//! `lolnmpc paper --px4-bin PATH`: the study's PX4 leg. Every controller
//! flies the leg's cases through PX4 v1.13 SITL (its EKF2, rate controller
//! and mixer between the NMPC and our plant, `px4-fly`'s lockstep
//! co-simulation), one PX4 at a time, and the report puts its table beside
//! our plant's table for the same cases, controllers and seeds.

use std::path::{Path, PathBuf};

use crate::experiment::{
    case_trajectory, flight_seed, markdown_table, Case, CrashLimits, FlightProtocol, FlightResult, FlightSpec, Method, Perturbation,
    TrajectorySource, Tuning,
};
use crate::px4::launcher::sitl_build;
use crate::px4::SitlConfig;
use crate::sim::{Faults, VehicleConfig};

use super::px4_fly::fly_through_px4;
use super::CliError;

/// PX4's simulator and offboard links, as `px4-fly`'s defaults.
const ADDRESSES: (&str, &str) = ("tcpin:127.0.0.1:4560", "udpin:127.0.0.1:14540");

/// What the PX4 leg flies.
#[derive(Debug, Clone)]
pub struct Px4Leg {
    /// The PX4 SITL binary.
    pub px4_bin: PathBuf,
    /// The cases, with their index in the study's case list (which sets their seeds).
    pub cases: Vec<(usize, Case)>,
    /// The controllers (one configuration).
    pub controllers: Vec<Tuning>,
    /// The configuration's name.
    pub config: String,
    /// Seeds per case, the study's first ones.
    pub seeds: u64,
    /// The vehicle (PX4's airframe is written from it).
    pub vehicle: VehicleConfig,
    /// How every flight is flown.
    pub protocol: FlightProtocol,
    /// Folder of the flight logs and PX4's working folders.
    pub out: PathBuf,
}

/// What the PX4 leg gave.
#[derive(Debug, Default)]
pub struct Px4LegResults {
    /// One per flight that ran to an outcome.
    pub results: Vec<FlightResult>,
    /// Flights that did not run (PX4 did not start, connect or arm), with the cause.
    pub failures: Vec<String>,
}

/// The leg's cases: every requested one (`--cases`, CPC included), else the
/// Poly and PMM cases among the study's (the ones measured through PX4;
/// of the CPC cases only cpc_fig8_3.5g has been flown through it).
pub fn default_cases(study: &[Case], requested: &[String]) -> Vec<(usize, Case)> {
    study.iter().copied().enumerate().filter(|(_, c)| !requested.is_empty() || c.method != Method::Cpc).collect()
}

/// Why the leg cannot fly with `px4_bin`, if it cannot (no SITL build there).
pub fn unavailable(px4_bin: &Path) -> Option<String> {
    sitl_build(px4_bin).err().map(|e| format!("{e}; the PX4 leg is skipped, the rest of the study runs"))
}

impl Px4Leg {
    /// Flights in the leg.
    pub fn flights(&self) -> usize {
        self.cases.len() * self.controllers.len() * self.seeds as usize
    }

    /// Flies the leg one flight at a time, calling `progress` after each;
    /// a flight that does not start is a failure in the results, not an error.
    pub fn fly(&self, progress: &dyn Fn(usize)) -> Result<Px4LegResults, CliError> {
        let sitl = SitlConfig::shipped();
        let faults = Faults::default();
        std::fs::create_dir_all(&self.out).map_err(|e| format!("{}: {e}", self.out.display()))?;
        let mut out = Px4LegResults::default();
        let mut done = 0;
        let mut offboard = None;
        for &(index, case) in &self.cases {
            let trajectory = case_trajectory(&case, &TrajectorySource::generated(), &self.vehicle)?;
            for tuning in &self.controllers {
                let settings = tuning.settings()?;
                for s in 0..self.seeds {
                    let seed = flight_seed(index, s);
                    let spec = FlightSpec {
                        vehicle: &self.vehicle,
                        faults: &faults,
                        trajectory: &trajectory,
                        label: case.name(),
                        seed,
                        perturbation: Perturbation { position_std_m: 0.0, yaw_std_rad: 0.0 },
                        protocol: self.protocol,
                        crash: CrashLimits::default(),
                    };
                    let stem = format!("{}_{}_px4_seed{seed}", case.name(), tuning.model);
                    let workdir = self.out.join(format!("{stem}_px4"));
                    match fly_through_px4(&tuning.model, &spec, &settings, &sitl, Some(&self.px4_bin), &workdir, ADDRESSES, &mut offboard, None, None) {
                        Ok((flight, _)) => {
                            let path = self.out.join(format!("{stem}.csv"));
                            flight.log.write_csv(&path).map_err(|e| format!("{}: {e}", path.display()))?;
                            out.results.push(FlightResult::of(case, &tuning.model, seed, &flight.log, (s == 0).then_some(&trajectory)));
                        }
                        Err(e) => {
                            let failure = format!("{case} {} seed {seed}: {e} (PX4's console: {})", tuning.model, workdir.join("px4.log").display());
                            eprintln!("paper: PX4 leg: {failure}");
                            out.failures.push(failure);
                        }
                    }
                    done += 1;
                    progress(done);
                }
            }
        }
        Ok(out)
    }

    /// The report's section: the leg's table beside our plant's for the same
    /// cases, controllers and seeds (`ours`: the study's results of this configuration).
    pub fn report(&self, flown: &Px4LegResults, ours: &[FlightResult], models: &[String]) -> String {
        let cases: Vec<Case> = self.cases.iter().map(|&(_, c)| c).collect();
        let seeds: Vec<u64> = self.cases.iter().flat_map(|&(i, _)| (0..self.seeds).map(move |s| flight_seed(i, s))).collect();
        let same: Vec<FlightResult> = ours.iter().filter(|r| cases.contains(&r.case) && seeds.contains(&r.seed)).cloned().collect();
        let mut text = format!(
            "## Through PX4 v1.13 SITL, configuration `{}`: RMSE of position (m)\n\n\
             PX4's EKF2, rate controller and mixer between the NMPC and our plant (`px4-fly`'s lockstep co-simulation, \
             {}), {} seed(s) per case (the study's first), each flight starting on PX4's pad at the reference's start.\n\n",
            self.config,
            self.px4_bin.display(),
            self.seeds
        );
        text.push_str(&markdown_table(&flown.results, &cases, "standard", &models[1..]));
        text.push_str(&format!("\nOur plant, the same cases and seeds (configuration `{}`):\n\n", self.config));
        text.push_str(&markdown_table(&same, &cases, "standard", &models[1..]));
        if !flown.failures.is_empty() {
            text.push_str("\nFlights that did not run:\n\n");
            for failure in &flown.failures {
                text.push_str(&format!("- {failure}\n"));
            }
        }
        text.push('\n');
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_leg_is_the_poly_and_pmm_cases_with_their_study_index() {
        let study = Case::paper_cases();
        let leg = default_cases(&study, &[]);
        assert_eq!(leg.len(), 12);
        assert!(leg.iter().all(|&(i, c)| study[i] == c && c.method != Method::Cpc));
        assert_eq!(leg.iter().filter(|(_, c)| c.method == Method::Poly).count(), 6);
        let asked = vec![Case::parse("cpc_fig8_3.5g").unwrap(), Case::parse("pmm_fig8_2.5g").unwrap()];
        assert_eq!(default_cases(&asked, &["cpc_fig8_3.5g".into(), "pmm_fig8_2.5g".into()]), vec![(0, asked[0]), (1, asked[1])]);
    }
}
