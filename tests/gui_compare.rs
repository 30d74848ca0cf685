//! The Experiments tab's comparison of colonies, driven through egui_kittest: tick algorithms,
//! compare on a small map, read the table and the curves, cancel a long comparison.

use std::time::Duration;

use acotc::aco::Algorithm;
use acotc::app::{App, BatchCommand, Command, FileCommand, Persisted};
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

mod gui_common;
use gui_common::{harness_with, wait_until};

/// Text labels (not buttons, radios or check boxes) reading exactly `text`.
fn labels(h: &Harness<'static, App>, text: &'static str) -> usize {
    h.query_all_by_role_and_label(Role::Label, text).count()
}

fn open_experiments(h: &mut Harness<'static, App>) {
    h.run_ok();
    h.get_by_label("Experiments").click();
    h.run_ok();
}

#[test]
fn two_ticked_algorithms_give_two_table_rows_and_two_curves() {
    let mut h = harness_with(egui::vec2(1280.0, 900.0), Persisted::default(), Vec::new());
    h.state_mut().apply(Command::File(FileCommand::New(16, 16)));
    h.state_mut().apply(Command::Batch(BatchCommand::Runs(3)));
    open_experiments(&mut h);
    assert_eq!(h.state().state().batch.algorithms, Algorithm::ALL.to_vec(), "all four are ticked at first");
    // Untick SACO and SACOdm: MMAS and ACS stay.
    h.get_by_role_and_label(Role::CheckBox, "SACO").click();
    h.run_ok();
    h.get_by_role_and_label(Role::CheckBox, "SACOdm").click();
    h.run_ok();
    assert_eq!(h.state().state().batch.algorithms, [Algorithm::Mmas, Algorithm::Acs]);
    assert!(h.query_by_label("Compare: pure colonies (ants alone)").is_some(), "pure colonies by default");

    h.get_by_label("Compare").click();
    h.step();
    assert!(h.state().batch().is_running());
    wait_until(&mut h, Duration::from_secs(120), |a| !a.batch().is_running());
    h.run_ok();

    let c = h.state().batch().comparison().expect("the comparison finished");
    let names: Vec<&str> = c.algorithms.iter().map(|a| a.algorithm.as_str()).collect();
    assert_eq!(names, ["mmas", "acs"]);
    assert!(c.algorithms.iter().all(|a| a.runs == 3 && a.success == 3), "free 16 × 16 map: every run arrives");
    // The table: one row per algorithm, named as a pure colony, with its success count.
    assert!(h.query_by_label("Pure colonies (ants alone)").is_some());
    assert_eq!(labels(&h, "MMAS (pure)"), 1);
    assert_eq!(labels(&h, "ACS (pure)"), 1);
    assert!(c.algorithms.iter().all(|a| a.pure));
    assert_eq!(labels(&h, "3 / 3"), 2);
    assert!(h.query_by_label("Improvement").is_some() && h.query_by_label("Within 1 % after").is_some());
    assert!(h.query_by_label("Mean ratio").is_some() && h.query_by_label("Epochs to best").is_some());
    // Beside the best cost: the cost ratios of every algorithm, never below Z / Y.
    assert!(h.query_by_label("Mean cost ratio").is_some() && h.query_by_label("Worst cost ratio").is_some());
    assert!(h.query_by_label_contains("Pareto routes, in").is_some(), "the best cost above the table");
    // Under it, the pairs: one row per metric for MMAS against ACS, and each colony's intervals.
    assert!(h.query_by_label("Pairs: which colony is better").is_some() && h.query_by_label("Holm p").is_some());
    assert_eq!(labels(&h, "length ratio") + labels(&h, "cost ratio"), c.pairs(0.05).len());
    assert_eq!(h.query_all_by_label_contains("95 % interval of the mean length ratio [").count(), 2);
    let best = c.query.cost_reference.as_ref().expect("a free 16 × 16 map has a best cost");
    for a in &c.algorithms {
        let worst = a.worst_cost_ratio.expect("every run has a cost ratio");
        assert!(worst >= best.lower_bound / best.best_cost - 1e-9, "{}: {worst}", a.algorithm);
    }
    assert!(h.query_by_label_contains("6 / 6 runs").is_some(), "the progress bar is full");
    // The plot: two curves, one per algorithm, starting at epoch 1.
    let curves = h.state().batch().curves();
    assert_eq!(curves.iter().map(|(a, _)| *a).collect::<Vec<_>>(), [Algorithm::Mmas, Algorithm::Acs]);
    for (a, points) in &curves {
        assert!(!points.is_empty(), "{a}: an empty curve");
        assert_eq!(points[0][0], 1.0);
        assert!(points.windows(2).all(|w| w[1][1] <= w[0][1] + 1e-9), "{a}: a best-so-far mean rose");
    }
}

#[test]
fn cancel_keeps_the_finished_runs() {
    let mut h = harness_with(egui::vec2(1280.0, 900.0), Persisted::default(), Vec::new());
    h.state_mut().apply(Command::Batch(BatchCommand::Runs(5000)));
    h.state_mut().state_mut().batch.jobs = 1;
    open_experiments(&mut h);
    h.get_by_label("Compare").click();
    h.step();
    wait_until(&mut h, Duration::from_secs(120), |a| a.batch().state().progress.0 >= 1);
    assert!(h.state().batch().is_running(), "20 000 runs cannot all be done yet");
    h.get_by_label("Cancel").click();
    wait_until(&mut h, Duration::from_secs(120), |a| !a.batch().is_running());
    h.run_ok();

    let state = h.state().batch().state();
    assert!(state.cancelled);
    assert!(state.error.is_none());
    let c = h.state().batch().comparison().expect("the finished runs are kept");
    let done: usize = c.algorithms.iter().map(|a| a.runs).sum();
    assert!((1..4 * 5000).contains(&done), "{done} runs kept");
    assert_eq!(c.algorithms.len(), 4, "every ticked algorithm has a row, even with no run");
    assert!(h.query_by_label_contains("Cancelled").is_some());
    assert!(h.query_by_label("Compare").is_some());
}

#[test]
fn the_hybrid_toggle_compares_colonies_with_their_helpers() {
    let mut h = harness_with(egui::vec2(1280.0, 900.0), Persisted::default(), Vec::new());
    h.state_mut().apply(Command::File(FileCommand::New(16, 16)));
    h.state_mut().apply(Command::Batch(BatchCommand::Runs(2)));
    h.state_mut().apply(Command::Batch(BatchCommand::Algorithms(vec![Algorithm::Mmas])));
    open_experiments(&mut h);
    h.get_by_label("hybrid (with helpers)").click();
    h.run_ok();
    assert!(h.state().state().batch.hybrid);
    assert!(h.query_by_label("Compare: hybrid colonies (with helpers)").is_some());
    // The Run panel names its (recommended, hybrid) colony too.
    let hybrid = "MMAS + corridor search + relinking + backward ants";
    let before = labels(&h, hybrid);
    h.get_by_label("Compare").click();
    h.step();
    wait_until(&mut h, Duration::from_secs(120), |a| !a.batch().is_running());
    h.run_ok();
    let c = h.state().batch().comparison().expect("the comparison finished");
    assert_eq!(c.params[0], acotc::aco::Params::recommended(Algorithm::Mmas));
    assert!(h.query_by_label("Hybrid colonies (with helpers)").is_some());
    assert_eq!(labels(&h, hybrid), before + 1);
}

#[test]
fn the_ablation_button_shows_one_row_per_step_of_the_ladder() {
    let mut h = harness_with(egui::vec2(1280.0, 900.0), Persisted::default(), Vec::new());
    h.state_mut().apply(Command::File(FileCommand::New(16, 16)));
    h.state_mut().apply(Command::Batch(BatchCommand::Runs(2)));
    h.state_mut().apply(Command::Batch(BatchCommand::Algorithms(vec![Algorithm::Acs])));
    open_experiments(&mut h);
    h.get_by_label("Ablation").click();
    h.step();
    assert!(h.state().batch().is_running());
    wait_until(&mut h, Duration::from_secs(120), |a| !a.batch().is_running());
    h.run_ok();
    let ladder = ["ants alone", "+ straightening", "+ corridor search", "+ relinking", "+ backward ants"];
    let rows: Vec<String> =
        h.state().batch().ablation().expect("the ablation finished").ablation.iter().map(|r| r.row.clone()).collect();
    assert_eq!(rows, ladder);
    for row in ladder {
        assert_eq!(labels(&h, row), 1, "{row}: one table row");
    }
    assert_eq!(labels(&h, "ACS (pure)"), 1);
    assert_eq!(labels(&h, "ACS + corridor search + relinking + backward ants"), 1);
    assert!(h.query_by_label("Ablation: the ants alone, then one helper added per row").is_some());
    assert!(h.query_by_label_contains("10 / 10 runs").is_some(), "the progress bar counts every row's runs");
}
