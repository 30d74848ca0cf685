//! The Tune window and File → Load / Save parameters, driven through egui_kittest.

use std::time::Duration;

use acotc::app::FileCommand;
use acotc::app::tune::Source;
use egui_kittest::kittest::Queryable;

mod gui_common;
use gui_common::{harness, wait_until};

#[test]
fn the_tune_window_searches_and_applies_the_best_parameters() {
    let mut h = harness(vec![FileCommand::Tune.into()]);
    h.step();
    h.step();
    assert!(h.state().tune().open, "File → Tune parameters… opens the window");
    {
        let t = h.state_mut().tune_mut();
        t.source = Source::Random(6);
        t.trials = 2;
        t.budget_ms = 0.0;
    }
    h.step();
    h.get_by_label("Start tuning").click();
    h.step();
    assert!(h.state().tune().is_running() || h.state().tune().best.is_some(), "{}", h.state().tune().note);
    wait_until(&mut h, Duration::from_secs(300), |a| !a.tune().is_running());
    let t = h.state().tune();
    assert_eq!(t.log.len(), 4, "the defaults, two trials and why the choice: {:?}", t.log);
    let why = &t.log[3];
    assert!(why.starts_with("kept the defaults") || why.starts_with("trial "), "{why}");
    assert!(t.note.starts_with("done"), "{}", t.note);
    let best = t.best.clone().expect("a best trial");
    let defaults = t.defaults.clone().expect("the defaults' trial");
    assert!(best.figures.score <= defaults.figures.score);
    h.get_by_label("Apply best").click();
    h.step();
    h.step();
    assert_eq!(h.state().state().params, best.params);
}

#[test]
fn cancel_keeps_the_best_so_far() {
    let mut h = harness(vec![FileCommand::Tune.into()]);
    h.step();
    {
        let t = h.state_mut().tune_mut();
        t.source = Source::Random(6);
        t.trials = 200;
        t.budget_ms = 0.0;
    }
    h.step();
    h.get_by_label("Start tuning").click();
    wait_until(&mut h, Duration::from_secs(300), |a| a.tune().best.is_some());
    h.get_by_label("Cancel").click();
    wait_until(&mut h, Duration::from_secs(300), |a| !a.tune().is_running());
    let t = h.state().tune();
    assert!(t.note.contains("cancelled"), "{}", t.note);
    assert!(t.log.len() < 201);
    assert!(t.best.is_some());
}

#[test]
fn parameters_save_and_load_through_the_file_menu_commands() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("p.json");
    let mut h = harness(Vec::new());
    h.step();
    h.state_mut().state_mut().params.ants = 9;
    h.state_mut().apply(FileCommand::SaveParams(path.clone()).into());
    let file = acotc::params_file::ParamsFile::load(&path).expect("saved");
    assert_eq!(file.params.ants, 9);
    h.state_mut().state_mut().params.ants = 2;
    h.state_mut().apply(FileCommand::LoadParams(path.clone()).into());
    assert_eq!(h.state().state().params.ants, 9);
    std::fs::write(&path, r#"{"format": "acotc-params", "version": 1, "params": {"antz": 1}}"#).expect("written");
    h.state_mut().apply(FileCommand::LoadParams(path).into());
    h.step();
    assert_eq!(h.state().state().params.ants, 9, "a bad file changes nothing");
    let msg = h.state().status().message().unwrap_or_default().to_string();
    assert!(msg.contains("params.antz"), "the status names the field: {msg}");
}
