//! `acotc tune`: the held-out split, the search never choosing worse than the
//! defaults on its training queries, repeatability, cancelling, and `scen --params` reporting
//! the held-out figures `tune` printed.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use acotc::aco::Params;
use acotc::cli::limits;
use acotc::map::formats;
use acotc::tune::space::{Dim, Kind};
use acotc::tune::{self, Event, Query, QuerySet, TuneConfig};

mod common;
use common::acotc;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

/// The first `n` queries of the maze scenario file.
fn maze_queries(n: usize) -> QuerySet {
    let map = formats::load(&data("maze-32-32-2.map")).expect("map");
    let scens = formats::scen::load(&data("maze-32-32-2-random-1.scen")).expect("scen");
    let queries = scens
        .iter()
        .take(n)
        .enumerate()
        .map(|(i, s)| Query {
            map: 0,
            index: i,
            line: s.line,
            bucket: s.bucket,
            start: s.start,
            goal: s.goal,
            optimal: s.optimal,
        })
        .collect();
    QuerySet { maps: vec![(data("maze-32-32-2.map"), map)], queries }
}

fn config(trials: usize, budget_ms: Option<f64>) -> TuneConfig {
    TuneConfig {
        algorithms: Vec::new(),
        trials,
        budget_ms,
        budget_defaults: None,
        seed: 3,
        jobs: 2,
        confirm: 0,
        pure: false,
    }
}

#[test]
fn the_split_holds_out_the_odd_queries() {
    let set = maze_queries(9);
    let (train, held) = set.split();
    assert_eq!(train.queries.iter().map(|q| q.index).collect::<Vec<_>>(), [0, 2, 4, 6, 8]);
    assert_eq!(held.queries.iter().map(|q| q.index).collect::<Vec<_>>(), [1, 3, 5, 7]);
    assert_eq!(train.maps.len(), 1);
}

#[test]
fn the_tuned_set_is_never_worse_than_the_defaults_on_its_training_queries() {
    let (train, _) = maze_queries(12).split();
    let cancel = AtomicBool::new(false);
    let (mut trials_heard, mut defaults_score) = (0, f64::NAN);
    let report = tune::tune(&train, &config(5, None), &cancel, &mut |e| {
        if let Event::Trial { trial, best } = e {
            trials_heard += 1;
            if trial.number == 0 {
                defaults_score = trial.figures.score;
            }
            assert!(best.figures.score <= defaults_score, "the best so far is never worse than the defaults");
        }
    })
    .expect("not cancelled");
    assert_eq!(trials_heard, 6, "the defaults and 5 trials");
    assert_eq!(report.trials.len(), 5);
    assert!(!report.cancelled);
    assert!(report.chosen.figures.score <= report.defaults.figures.score);
    let best = report.trials.iter().map(|t| t.figures.score).fold(report.defaults.figures.score, f64::min);
    assert_eq!(report.chosen.figures.score, best, "without a budget the lowest score wins");
    // The chosen figures are repeatable: evaluating its parameters again gives the same ratios.
    let again = tune::search::evaluate_figures(&train, &report.chosen.params, 3, 1, &cancel, &mut |_| {})
        .expect("not cancelled");
    assert_eq!(
        (again.mean_ratio, again.answered, again.score),
        (report.chosen.figures.mean_ratio, report.chosen.figures.answered, report.chosen.figures.score)
    );
    report.chosen.params.validate().expect("valid parameters");
}

#[test]
fn the_confirmation_chooses_by_the_mean_over_other_colony_seeds() {
    let (train, _) = maze_queries(12).split();
    let cancel = AtomicBool::new(false);
    let cfg = TuneConfig { confirm: 2, ..config(8, None) };
    let report = tune::tune(&train, &cfg, &cancel, &mut |_| {}).expect("not cancelled");
    assert!(!report.cancelled);
    let (d, c) = (&report.defaults, &report.chosen);
    assert_eq!(d.confirmed.len(), 2, "the defaults are scored again");
    assert!(!report.confirmed.is_empty() && report.confirmed.len() <= tune::search::CONFIRM_CANDIDATES);
    let scored_again: Vec<&tune::Trial> =
        report.trials.iter().filter(|t| report.confirmed.contains(&t.number)).collect();
    for t in &scored_again {
        assert_eq!(t.confirmed.len(), 2, "trial {}", t.number);
        assert!(t.figures.score <= d.figures.score, "only trials no worse on the first seeds");
    }
    // The choice: never worse than the defaults on the training queries, and a trial only when
    // its mean over the three seeds beats theirs and is the lowest of those scored again.
    assert!(c.figures.score <= d.figures.score);
    if c.number == 0 {
        assert!(scored_again.iter().all(|t| t.mean_score() >= d.mean_score()), "{}", report.why());
    } else {
        assert!(c.mean_score() < d.mean_score(), "{}", report.why());
        assert!(scored_again.iter().all(|t| c.mean_score() <= t.mean_score()));
    }
    // The other seeds are the ones documented: scoring the chosen parameters with them again
    // gives the same scores.
    for (round, &score) in c.confirmed.iter().enumerate() {
        let seed = tune::search::confirm_seed(3, round + 1);
        let f =
            tune::search::evaluate_figures(&train, &c.params, seed, 1, &cancel, &mut |_| {}).expect("not cancelled");
        assert_eq!(f.score, score, "round {}", round + 1);
    }
}

#[test]
fn a_larger_budget_first_tries_the_defaults_with_more_ants_and_epochs() {
    let d = Params::default();
    let scaled = tune::search::scaled_defaults(&d, Some(3.0));
    // 0.8 × 3 = 2.4 times the epochs, the ants, and √2.4 times both.
    let shape: Vec<(usize, usize)> = scaled.iter().map(|p| (p.ants, p.epochs)).collect();
    let r = |x: f64| x.round() as usize;
    assert_eq!(
        shape,
        [
            (d.ants, r(d.epochs as f64 * 2.4)),
            (r(d.ants as f64 * 2.4), d.epochs),
            (r(d.ants as f64 * 1.549), r(d.epochs as f64 * 1.549))
        ]
    );
    assert!(
        scaled.iter().all(|p| Params { ants: d.ants, epochs: d.epochs, ..p.clone() } == d),
        "only ants and epochs change"
    );
    assert!(scaled.iter().all(|p| p.validate().is_ok()));
    // No room, no budget: none.
    assert!(tune::search::scaled_defaults(&d, Some(1.2)).is_empty());
    assert!(tune::search::scaled_defaults(&d, None).is_empty());
    // Far more room: inside the search space's ranges.
    assert!(tune::search::scaled_defaults(&d, Some(1e6)).iter().all(|p| p.ants <= 16 && p.epochs <= 60));
    // The search starts with them when its budget is 3 × the defaults' time.
    let (train, _) = maze_queries(6).split();
    let cfg = TuneConfig { budget_ms: None, budget_defaults: Some(3.0), ..config(4, None) };
    let report = tune::tune(&train, &cfg, &AtomicBool::new(false), &mut |_| {}).expect("not cancelled");
    let first: Vec<Params> = report.trials.iter().take(3).map(|t| t.params.clone()).collect();
    assert_eq!(first, scaled);
}

#[test]
fn the_search_is_repeatable_and_keeps_the_defaults_when_nothing_fits_the_budget() {
    let (train, _) = maze_queries(6).split();
    let cancel = AtomicBool::new(false);
    let run = || tune::tune(&train, &config(3, None), &cancel, &mut |_| {}).expect("not cancelled");
    let (a, b) = (run(), run());
    let params = |r: &tune::TuneReport| r.trials.iter().map(|t| t.params.clone()).collect::<Vec<_>>();
    assert_eq!(params(&a), params(&b));
    // A budget no colony meets: nothing replaces the defaults.
    let r = tune::tune(&train, &config(3, Some(1e-9)), &cancel, &mut |_| {}).expect("not cancelled");
    assert_eq!(r.chosen.number, 0);
    assert!(r.trials.iter().all(|t| !t.within_budget));
    assert!(r.why().contains("kept the defaults"));
}

#[test]
fn a_pure_search_keeps_every_helper_off() {
    let (train, _) = maze_queries(6).split();
    let cfg = TuneConfig { pure: true, ..config(6, None) };
    let report = tune::tune(&train, &cfg, &AtomicBool::new(false), &mut |_| {}).expect("not cancelled");
    assert_eq!(report.defaults.params, Params::pure(acotc::aco::Algorithm::default()));
    assert_eq!(report.trials.len(), 6);
    for t in report.trials.iter().chain([&report.defaults, &report.chosen]) {
        assert!(t.params.is_pure(), "trial {}: {}", t.number, t.params.label());
    }
}

#[test]
fn cancelling_keeps_the_best_so_far() {
    let (train, _) = maze_queries(6).split();
    let cancel = AtomicBool::new(false);
    let report = tune::tune(&train, &config(50, None), &cancel, &mut |e| {
        if let Event::Trial { trial, .. } = e
            && trial.number == 2
        {
            cancel.store(true, Ordering::Relaxed);
        }
    })
    .expect("the defaults were measured");
    assert!(report.cancelled);
    assert_eq!(report.trials.len(), 2);
    assert!(report.chosen.figures.score <= report.defaults.figures.score);
}

#[test]
fn the_space_stays_inside_the_accepted_limits() {
    for d in Dim::ALL {
        let (kind, lo, hi) = d.range();
        let limit = match d {
            Dim::Algorithm => continue,
            Dim::Ants => limits::ANTS,
            Dim::Epochs => limits::EPOCHS,
            Dim::Alpha => limits::ALPHA,
            Dim::Beta => limits::BETA,
            Dim::BetaDecay => limits::BETA_DECAY,
            Dim::Rho => limits::RHO,
            Dim::Gamma => limits::GAMMA,
            Dim::LocalSearch => limits::LOCAL_SEARCH,
            Dim::EscapeScale => limits::ESCAPE_SCALE,
            Dim::Q0 => limits::Q0,
            Dim::LocalRho => limits::LOCAL_RHO,
            Dim::PBest => limits::P_BEST,
        };
        assert!(limit.contains(lo) && limit.contains(hi), "{}: [{lo}, {hi}] in {}", d.name(), limit.describe());
        assert_ne!(kind, Kind::Choice);
    }
    let mut space = tune::Space::new(&[]);
    let mut rng = acotc::experiment::rng(5);
    for _ in 0..50 {
        let p = space.ask(&mut rng);
        space.params(&p).validate().expect("every point is a valid parameter set");
        space.tell(&p, 1.0);
    }
}

#[test]
fn scen_with_the_file_reports_the_held_out_figures_tune_printed() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("tuned.json");
    let (scen, map) = (data("maze-32-32-2-random-1.scen"), data("maze-32-32-2.map"));
    let (scen, map, out_s) =
        (scen.to_str().expect("utf-8"), map.to_str().expect("utf-8"), out.to_str().expect("utf-8"));
    let o = acotc(&[
        "tune", scen, "--map", map, "--limit", "10", "--trials", "2", "--seed", "4", "--out", out_s, "--json",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    assert_eq!(t["held_out"]["queries"], 5);
    assert!(t["training"]["score"].as_f64() <= t["defaults_training"]["score"].as_f64());
    let o = acotc(&[
        "scen", scen, "--map", map, "--limit", "10", "--params", out_s, "--seed", "4", "--shard", "1/2", "--json",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    assert_eq!(s["scenarios"], 5);
    assert_eq!(s["answered"], t["held_out"]["answered"]);
    assert_eq!(s["mean_ratio"].as_f64(), t["held_out"]["mean_ratio"].as_f64());
    let file = acotc::params_file::ParamsFile::load(&out).expect("a parameter file");
    let prov = file.provenance.expect("provenance");
    assert_eq!(prov.held_out.and_then(|h| h.mean_ratio), t["held_out"]["mean_ratio"].as_f64());
    assert!(prov.reproduce[0].contains("--shard 1/2"));
}

#[test]
fn tune_refuses_bad_input() {
    let o = acotc(&["tune", "/nonexistent.scen", "--out", "/tmp/never.json"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent.scen"));
    let scen = data("maze-32-32-2-random-1.scen");
    let o = acotc(&[
        "tune",
        scen.to_str().expect("utf-8"),
        "--map",
        data("room-32-32-4.map").to_str().expect("utf-8"),
        "--limit",
        "1",
        "--out",
        "/tmp/never.json",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn a_folder_of_scenario_files_tunes_one_set_for_the_family() {
    let dir = tempfile::tempdir().expect("temp dir");
    for name in ["maze-32-32-2", "room-32-32-4"] {
        std::fs::copy(data(&format!("{name}.map")), dir.path().join(format!("{name}.map"))).expect("map copied");
        let scen = std::fs::read_to_string(data(&format!("{name}-random-1.scen"))).expect("scen");
        std::fs::write(dir.path().join(format!("{name}.scen")), scen).expect("scen written");
    }
    let out = dir.path().join("family.json");
    let o = acotc(&[
        "tune",
        dir.path().to_str().expect("utf-8"),
        "--limit",
        "6",
        "--trials",
        "1",
        "--out",
        out.to_str().expect("utf-8"),
        "--json",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    assert_eq!((t["training"]["queries"].as_u64(), t["held_out"]["queries"].as_u64()), (Some(6), Some(6)));
    let prov = acotc::params_file::ParamsFile::load(&out).expect("written").provenance.expect("provenance");
    assert_eq!(prov.scenarios.len(), 2);
    assert!(prov.maps.iter().any(|m| m.ends_with("room-32-32-4.map")), "{:?}", prov.maps);
    assert_eq!(prov.reproduce.len(), 2, "one scen command per file");
}
