//! The tuning search: it starts from the base configuration, spends no more
//! than its budget, and writes back the base with exactly the best eligible
//! candidate's multipliers on the searched groups.
#![cfg(feature = "cli")]

use lolnmpc::experiment::{search_groups, training_set, tune, FlightProtocol, Tuning, TuneSpec};
use lolnmpc::sim::VehicleConfig;

#[test]
fn search_starts_at_the_base_keeps_its_budget_and_applies_the_best_candidate() {
    let vehicle = VehicleConfig::paper();
    let training: Vec<_> = training_set(0, 2, &vehicle).unwrap().into_iter().skip(1).collect();
    let base = Tuning::load("paper", "standard").unwrap();
    let protocol = FlightProtocol { settle_s: 0.5, ..FlightProtocol::default() };
    let spec = TuneSpec { base: base.clone(), training: &training, seed: 0, budget: 4, vehicle: &vehicle, protocol };
    let outcome = tune(&spec, &|_, _| {}).unwrap();
    assert_eq!(outcome.trace[0].log10, [0.0, 0.0], "the first evaluation is the base");
    assert!(outcome.trace.len() <= 4, "{} evaluations for a budget of 4", outcome.trace.len());
    let best = &outcome.trace[outcome.best.expect("an eligible candidate")];
    for e in &outcome.trace {
        assert!(e.ineligible > 0 || e.objective >= best.objective, "{e:?} beats the best {best:?}");
    }
    let searched: Vec<String> = search_groups("standard").unwrap().into_iter().flat_map(|g| g.residuals).collect();
    for (group, l) in search_groups("standard").unwrap().iter().zip(&best.log10) {
        for residual in &group.residuals {
            let expected = base.stage_weight(residual).unwrap() * 10f64.powf(*l);
            let got = outcome.tuned.stage_weight(residual).unwrap();
            assert!((got - expected).abs() <= 1e-12 * expected, "{residual}: {got} vs {expected}");
        }
    }
    for (name, weight) in &base.stage_weights {
        if !searched.contains(name) {
            assert_eq!(outcome.tuned.stage_weight(name).unwrap(), *weight, "{name} is not searched");
        }
    }
    assert_eq!(outcome.tuned.params, base.params);
}
