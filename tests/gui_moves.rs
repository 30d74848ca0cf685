//! The window's movement-rule selector (beside the robot radius): picking a rule changes the map's
//! rule, rebuilds the C-space, and is saved with the map.

use acotc::app::{Command, FileCommand};
use acotc::map::{Moves, formats};
use egui_kittest::kittest::Queryable;

mod gui_common;
use gui_common::harness;

#[test]
fn the_moves_selector_sets_the_maps_rule_and_saves_it() {
    let mut h = harness(Vec::new());
    h.run_ok();
    assert_eq!(h.state().document().map().moves(), Moves::Eight);
    h.get_by_label("Moves").click();
    h.run_ok();
    h.get_by_label("8-corner").click();
    h.run_ok();
    assert_eq!(h.state().document().map().moves(), Moves::EightCorner);
    assert!(h.state().document().is_dirty());
    assert!(h.state().document().cspace_is_current());
    assert_eq!(h.state().document().cspace().rule(), Moves::EightCorner);
    let dir = std::env::temp_dir().join(format!("acotc-gui-moves-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("saved.json");
    h.state_mut().apply(Command::File(FileCommand::SaveAs(path.clone())));
    h.run_ok();
    assert_eq!(formats::load(&path).expect("saved").moves(), Moves::EightCorner);
    let _ = std::fs::remove_dir_all(&dir);
}
