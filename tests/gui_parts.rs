//! The window's parts driven through egui_kittest: keyboard input becomes commands, start-up hooks
//! are replayed through the same path, and the document, planning and batch sessions answer.

use std::time::Duration;

use acotc::aco::{Algorithm, Preset};
use acotc::app::{App, BatchCommand, Command, EditCommand, FileCommand, Layer, PlanCommand, Tab, ViewCommand};
use egui::{Key, Modifiers};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

mod gui_common;
use gui_common::{harness, wait_until};

#[test]
fn plain_keys_toggle_layers_pick_tools_and_size_the_brush() {
    let mut h = harness(Vec::new());
    h.run_ok();
    let before = h.state().state().layers.pheromone;
    h.key_press(Key::M);
    h.run_ok();
    assert_eq!(h.state().state().layers.pheromone, !before);
    assert!(!h.state().state().layers.clearance, "the clearance layer starts off");
    h.key_press(Key::L);
    h.run_ok();
    assert!(h.state().state().layers.clearance);
    h.key_press(Key::E);
    h.run_ok();
    assert_eq!(h.state().state().editor.tool, acotc::app::Tool::Erase);
    let brush = h.state().state().editor.brush;
    h.key_press(Key::CloseBracket);
    h.key_press(Key::CloseBracket);
    h.run_ok();
    assert_eq!(h.state().state().editor.brush, brush + 2);
    for _ in 0..100 {
        h.key_press(Key::OpenBracket);
    }
    h.run_ok();
    assert_eq!(h.state().state().editor.brush, 1, "the brush stops at one cell");
}

#[test]
fn f6_steps_and_the_arrow_keys_replay_epochs() {
    let mut h = harness(vec![PlanCommand::Preset(Preset::Exp3c).into()]);
    h.run_ok();
    for n in 1..=3 {
        h.key_press(Key::F6);
        h.step();
        wait_until(&mut h, Duration::from_secs(60), |a| !a.planning().is_running());
        assert_eq!(h.state().planning().run().epochs.len(), n);
    }
    assert_eq!(h.state().planning().replay().epoch, 2);
    h.key_press(Key::ArrowLeft);
    h.run_ok();
    h.key_press(Key::ArrowLeft);
    h.run_ok();
    assert_eq!(h.state().planning().replay().epoch, 0);
    assert!(!h.state().planning().replay().follow);
    h.key_press(Key::ArrowRight);
    h.run_ok();
    assert_eq!(h.state().planning().replay().epoch, 1);
}

#[test]
fn start_up_commands_run_at_the_first_frame() {
    let startup = vec![
        ViewCommand::SetLayer(Layer::Pheromone, true).into(),
        ViewCommand::Tab(Tab::Experiments).into(),
        BatchCommand::Runs(2).into(),
        BatchCommand::Run(vec![Algorithm::Saco, Algorithm::Sacodm]).into(),
    ];
    let mut h = harness(startup);
    h.step();
    assert!(h.state().state().layers.pheromone);
    assert_eq!(h.state().state().tab, Tab::Experiments);
    assert_eq!(h.state().state().batch.runs, 2);
    wait_until(&mut h, Duration::from_secs(60), |a| !a.batch().is_running());
    h.run_ok();
    assert_eq!(h.state().batch().algorithms(), &[Algorithm::Saco, Algorithm::Sacodm]);
    assert!(h.state().batch().result(Algorithm::Sacodm).is_some());
    assert!(h.query_by_label_contains("4 / 4 runs").is_some());
}

#[test]
fn the_start_up_hooks_of_the_environment_parse_into_the_same_commands() {
    let cmds = acotc::app::startup::commands(|name| match name {
        "ACOTC_AUTORUN" => Some("exp3c".into()),
        "ACOTC_TAB" => Some("fuzzy".into()),
        _ => None,
    });
    let mut h = harness(cmds);
    h.step();
    assert_eq!(h.state().state().tab, Tab::Fuzzy);
    assert_eq!(h.state().state().params, Preset::Exp3c.params());
    wait_until(&mut h, Duration::from_secs(60), |a| !a.planning().is_running());
    assert!(h.state().planning().outcome().is_some());
}

#[test]
fn an_edit_makes_the_document_dirty_and_open_asks_first_then_save_first_saves() {
    let dir = tempfile::tempdir().expect("temp dir");
    let mut h = harness(Vec::new());
    h.run_ok();
    h.state_mut().apply(EditCommand::Clear.into());
    assert!(h.state().document().is_dirty());
    assert!(h.state().document().history().can_undo());
    // No file yet: Save first would need a dialog, so give the document a file by saving it.
    let saved = dir.path().join("cleared.json");
    h.state_mut().apply(FileCommand::SaveAs(saved.clone()).into());
    assert!(!h.state().document().is_dirty());
    h.state_mut().apply(EditCommand::Rect { a: (10, 10), b: (12, 12), obstacle: true }.into());
    assert!(h.state().document().is_dirty());
    h.state_mut().apply(FileCommand::OpenDefault.into());
    h.run_ok();
    assert_eq!(h.state().document().map().obstacle_count(), 9, "opened without asking");
    h.get_by_label("Save first").click();
    h.run_ok();
    assert!(!h.state().document().is_dirty());
    let back = acotc::map::formats::load(&saved).expect("the saved map loads");
    assert_eq!(back.obstacle_count(), 9, "the edit was saved before the default map replaced it");
    assert!(h.state().document().map().obstacle_count() > 9, "the default map is open now");
    assert!(!h.state().document().history().can_undo(), "a new map has no undo");
}

#[test]
fn ctrl_z_goes_through_the_document_and_a_step_colony_is_forgotten_on_an_edit() {
    let mut h = harness(vec![PlanCommand::Preset(Preset::Exp3c).into(), PlanCommand::Step.into()]);
    h.step();
    wait_until(&mut h, Duration::from_secs(60), |a| !a.planning().is_running());
    assert!(h.state().planning().run().stepping);
    h.state_mut().apply(EditCommand::Clear.into());
    assert!(!h.state().planning().run().stepping, "the kept colony was for the old map");
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_ok();
    assert!(!h.state().document().history().can_undo());
    assert!(h.state().document().history().can_redo());
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_ok();
    assert_eq!(h.state().status().message(), Some("nothing to undo"));
}

#[test]
fn the_run_panel_shows_each_algorithms_own_parameters() {
    use egui::accesskit::Role;
    let mut h = harness(Vec::new());
    h.run_ok();
    let shown = |h: &Harness<'static, App>, name: &'static str| h.query_by_label(name).is_some();
    h.get_by_role_and_label(Role::RadioButton, "MMAS").click();
    h.run_ok();
    assert_eq!(h.state().state().params.algorithm, Algorithm::Mmas);
    assert!(shown(&h, "p_best") && shown(&h, "Restart after") && shown(&h, "β decay"));
    assert!(!shown(&h, "q0") && !shown(&h, "Local ξ"));
    assert!(shown(&h, "Local search"), "local search applies to every algorithm");
    h.get_by_role_and_label(Role::RadioButton, "ACS").click();
    h.run_ok();
    assert_eq!(h.state().state().params.algorithm, Algorithm::Acs);
    assert!(shown(&h, "q0") && shown(&h, "Local ξ") && !shown(&h, "p_best"));
    h.get_by_role_and_label(Role::RadioButton, "SACO").click();
    h.run_ok();
    assert!(!shown(&h, "β decay") && !shown(&h, "q0") && !shown(&h, "p_best"), "SACO has no β to decay");
}

#[test]
fn a_fresh_window_runs_the_recommended_colony_and_the_button_restores_it() {
    let mut h = harness(Vec::new());
    h.run_ok();
    assert_eq!(h.state().state().params, acotc::aco::Params::default(), "Run uses the defaults on a fresh start");
    assert_eq!(h.state().state().params.algorithm, Algorithm::Mmas);
    h.get_by_label("Exp 1").click();
    h.run_ok();
    assert_eq!(h.state().state().params, Preset::Exp1.params());
    h.get_by_label("Recommended").click();
    h.run_ok();
    // Exp. 1 chose SACO: its recommended settings now.
    assert_eq!(h.state().state().params, acotc::aco::Params::recommended(Algorithm::Saco));
}

#[test]
fn the_pure_toggle_switches_to_the_ants_alone_and_back_and_the_label_follows() {
    use acotc::aco::Params;
    let mut h = harness(Vec::new());
    h.run_ok();
    let hybrid = "MMAS + corridor search + relinking + backward ants";
    assert!(h.query_by_label(hybrid).is_some(), "the recommended colony is named as a hybrid");
    h.get_by_label("Pure colony (ants alone)").click();
    h.run_ok();
    assert_eq!(h.state().state().params, Params::pure(Algorithm::Mmas));
    assert!(h.query_by_label("MMAS (pure)").is_some() && h.query_by_label(hybrid).is_none());
    // A run names its colony in the Result panel.
    h.get_by_label("Run").click();
    h.step();
    wait_until(&mut h, Duration::from_secs(60), |a| {
        a.planning().outcome().is_some() || a.planning().run().error.is_some()
    });
    assert!(h.query_by_label("Colony: MMAS (pure)").is_some());
    assert!(h.query_by_label("Helper calls: 0 region searches, 0 route rewrites").is_some());
    // Back to the recommended settings; a helper switched on by hand also ends "pure".
    h.get_by_label("Pure colony (ants alone)").click();
    h.run_ok();
    assert_eq!(h.state().state().params, Params::recommended(Algorithm::Mmas));
    h.get_by_label("Pure colony (ants alone)").click();
    h.run_ok();
    h.state_mut().state_mut().params.bidirectional = true;
    h.run_ok();
    assert!(!h.state().state().params.is_pure());
    assert!(h.query_by_label("MMAS + backward ants").is_some());
}

#[test]
fn file_export_animation_writes_the_last_run_as_a_gif() {
    let dir = tempfile::tempdir().expect("temp dir");
    let gif_path = dir.path().join("run.gif");
    let mut h = harness(vec![PlanCommand::Preset(Preset::Exp3c).into()]);
    h.run_ok();
    assert!(h.state().planning().animation().is_none(), "no run yet: nothing to export");
    h.state_mut().apply(Command::File(FileCommand::ExportAnimation(gif_path.clone())));
    assert!(h.state().status().is_error(), "{:?}", h.state().status().message());
    h.state_mut().apply(PlanCommand::Run.into());
    h.step();
    wait_until(&mut h, Duration::from_secs(120), |a| !a.planning().is_running());
    let epochs = h.state().planning().outcome().expect("a route").result.epochs_run;
    assert_eq!(h.state().planning().animation().expect("frames").frame_count(), epochs.min(120));
    h.state_mut().apply(Command::File(FileCommand::ExportAnimation(gif_path.clone())));
    wait_until(&mut h, Duration::from_secs(120), |a| a.status().message().is_some_and(|m| m.starts_with("exported")));
    let bytes = std::fs::read(&gif_path).expect("gif written");
    let mut decoder = gif::DecodeOptions::new().read_info(bytes.as_slice()).expect("a GIF");
    let mut frames = 0;
    while decoder.read_next_frame().expect("decodes").is_some() {
        frames += 1;
    }
    assert_eq!(frames, epochs.min(120));
}
