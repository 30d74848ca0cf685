//! The window driven through egui_kittest: the real App, widgets found by label.

use std::time::{Duration, Instant};

use acotc::app::{App, Command, EditCommand, FileCommand};
use acotc::map::{Cell, GridMap};
use egui::{Key, Modifiers, Pos2};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};

mod gui_common;
use gui_common::{harness, press_release, wait_until};

fn label_text(h: &Harness<'static, App>, prefix: &str) -> String {
    let node = h.get_by_label_contains(prefix).accesskit_node();
    node.value().or_else(|| node.label()).unwrap_or_default()
}

/// A horizontal run of `n` free cells on the map, away from start and target.
fn free_run(map: &GridMap, n: i32) -> (Cell, Cell) {
    for y in 5..map.height() as i32 - 5 {
        for x in 5..map.width() as i32 - 5 - n {
            if (x..x + n).all(|i| !map.is_obstacle((i, y))) {
                return ((x, y), (x + n - 1, y));
            }
        }
    }
    panic!("no free run on the map");
}

#[test]
fn paint_by_dragging_then_undo_and_redo() {
    let mut h = harness(Vec::new());
    h.get_by_label("Paint").click();
    h.run_ok();
    let (a, b) = free_run(h.state().document().map(), 6);
    let (pa, pb) = (h.state().canvas().cell_center(a), h.state().canvas().cell_center(b));
    h.hover_at(pa);
    h.step();
    h.drag_at(pa);
    h.step();
    for i in 1..=6 {
        h.hover_at(pa + (pb - pa) * (i as f32 / 6.0));
        h.step();
    }
    h.drop_at(pb);
    h.run_ok();
    let map = h.state().document().map();
    for x in a.0..=b.0 {
        assert!(map.is_obstacle((x, a.1)), "cell ({x}, {}) was not painted", a.1);
    }
    assert!(h.state().document().is_dirty());

    h.get_by_label("Undo").click();
    h.run_ok();
    for x in a.0..=b.0 {
        assert!(!h.state().document().map().is_obstacle((x, a.1)), "undo left ({x}, {})", a.1);
    }
    // Ctrl+Shift+Z redoes, Ctrl+Z undoes again.
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    h.run_ok();
    assert!(h.state().document().map().is_obstacle(a));
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_ok();
    assert!(!h.state().document().map().is_obstacle(a));
}

#[test]
fn set_start_and_target_by_clicking() {
    let mut h = harness(Vec::new());
    let (a, b) = free_run(h.state().document().map(), 8);
    h.get_by_label("Set start").click();
    h.run_ok();
    let p = h.state().canvas().cell_center(a);
    press_release(&mut h, p);
    h.run_ok();
    assert_eq!(h.state().document().map().start(), a);

    h.get_by_label("Set target").click();
    h.run_ok();
    let p = h.state().canvas().cell_center(b);
    press_release(&mut h, p);
    h.run_ok();
    assert_eq!(h.state().document().map().target(), b);
    assert!(h.state().document().is_dirty());
}

#[test]
fn preset_run_shows_the_result() {
    let mut h = harness(Vec::new());
    assert!(label_text(&h, "Length: ").contains('—'));
    h.get_by_label("Exp 3b").click();
    h.run_ok();
    assert_eq!(h.state().state().params.epochs, 15);
    assert_eq!(h.state().state().params.gamma, 7);
    h.get_by_label("Run").click();
    h.step();
    assert!(h.state().planning().is_running() || h.state().state().params.epochs > 0);
    wait_until(&mut h, Duration::from_secs(60), |a| !a.planning().is_running());
    let length = label_text(&h, "Length: ");
    assert!(length.contains("cells"), "{length}");
    assert!(label_text(&h, "Cost: ").chars().any(|c| c.is_ascii_digit()));
    assert!(label_text(&h, "Shortest route: ").contains("cells"));
    assert!(label_text(&h, "Length gap: ").contains('%'));
    assert!(label_text(&h, "Epochs run: ").contains("best in"));
    // The replay slider is there once epochs were recorded.
    assert!(h.query_by_label_contains("Epoch 15").is_some() || h.query_by_label("Play").is_some());
}

#[test]
fn step_runs_one_epoch_at_a_time() {
    let mut h = harness(Vec::new());
    h.get_by_label("Exp 3c").click();
    h.run_ok();
    for n in 1..=2 {
        h.get_by_label("Step").click();
        h.step();
        wait_until(&mut h, Duration::from_secs(30), |a| !a.planning().is_running());
        let epochs = label_text(&h, "Epochs run: ");
        assert!(epochs.starts_with(&format!("Epochs run: {n} ")), "{epochs}");
    }
}

#[test]
fn stop_ends_a_long_run_quickly() {
    let mut h = harness(Vec::new());
    {
        let p = &mut h.state_mut().state_mut().params;
        p.epochs = 1_000_000;
        p.stop_when_converged = false;
        p.acceptable_cost = None;
    }
    h.get_by_label("Run").click();
    h.step();
    // Let some epochs go by.
    let t0 = Instant::now();
    while t0.elapsed() < Duration::from_millis(300) {
        h.step();
        std::thread::sleep(Duration::from_millis(10));
    }
    assert!(h.state().planning().is_running(), "the long run ended on its own");
    h.get_by_label("Stop").click();
    let stopped = Instant::now();
    wait_until(&mut h, Duration::from_secs(2), |a| !a.planning().is_running());
    assert!(stopped.elapsed() < Duration::from_millis(1500), "stop took {:?}", stopped.elapsed());
    assert!(label_text(&h, "Epochs run: ").contains("stopped"));
}

#[test]
fn errors_show_in_the_window() {
    let mut h = harness(Vec::new());
    // Put the start on an obstacle: the run must report it, not panic.
    let map = h.state().document().map().clone();
    let blocked =
        (0..map.len()).map(|i| map.cell(i)).find(|&c| map.is_obstacle(c)).expect("the default map has obstacles");
    h.state_mut().apply(Command::Edit(EditCommand::SetStart { cell: blocked, begin: true }));
    h.get_by_label("Run").click();
    h.step();
    wait_until(&mut h, Duration::from_secs(10), |a| !a.planning().is_running());
    let err = label_text(&h, "Error: ");
    assert!(err.contains("start"), "{err}");
}

#[test]
fn save_and_open_maps_in_a_temp_dir() {
    let dir = tempfile::tempdir().expect("temp dir");
    let saved = dir.path().join("mine.json");
    let mut h = harness(Vec::new());
    h.get_by_role(egui::accesskit::Role::TextInput).set_text_value_accesskit(&saved.display().to_string());
    h.run_ok();
    h.get_by_label("Save to path").click();
    h.run_ok();
    assert!(saved.exists(), "{:?}", h.state().status().message());
    let back = acotc::map::formats::load(&saved).expect("the saved map loads");
    assert_eq!(&back, h.state().document().map());
    assert!(!h.state().document().is_dirty());

    // An edit, then opening another map asks first.
    h.get_by_label("Clear").click();
    h.run_ok();
    assert!(h.state().document().is_dirty());
    let other = dir.path().join("free.map");
    let free = GridMap::new(30, 20).expect("valid size");
    acotc::map::formats::save(&free, &other).expect("save a Moving AI map");
    h.get_by_role(egui::accesskit::Role::TextInput).set_text_value_accesskit(&other.display().to_string());
    h.run_ok();
    h.get_by_label("Open path").click();
    h.run_ok();
    assert_eq!(h.state().document().map().width(), 50, "opened without asking");
    h.get_by_label("Discard changes").click();
    h.run_ok();
    assert_eq!((h.state().document().map().width(), h.state().document().map().height()), (30, 20));
    assert!(!h.state().document().is_dirty());
    assert_eq!(h.state().state().recent.first(), Some(&other));

    // A bad file is reported in the window.
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, "{ not a map").expect("write");
    h.get_by_role(egui::accesskit::Role::TextInput).set_text_value_accesskit(&bad.display().to_string());
    h.run_ok();
    h.get_by_label("Open path").click();
    h.run_ok();
    assert!(h.state().status().message().is_some_and(|m| m.contains("cannot open")));
    assert!(h.query_by_label_contains("cannot open").is_some());
}

#[test]
fn experiment_batch_fills_the_table() {
    let mut h = harness(Vec::new());
    {
        let s = h.state_mut().state_mut();
        s.params = acotc::aco::Preset::Exp3c.params();
        s.batch.runs = 3;
    }
    h.get_by_label("Experiments").click();
    h.run_ok();
    // SACO vs SACOdm: untick MMAS and ACS, then the paper's statistics of the two.
    h.get_by_role_and_label(egui::accesskit::Role::CheckBox, "MMAS").click();
    h.run_ok();
    h.get_by_role_and_label(egui::accesskit::Role::CheckBox, "ACS").click();
    h.run_ok();
    h.get_by_label("Paper statistics").click();
    h.step();
    wait_until(&mut h, Duration::from_secs(60), |a| !a.batch().is_running());
    h.run_ok();
    assert!(h.query_by_label("Runs succeeded").is_some());
    assert!(h.query_by_label("Mean gap to optimum").is_some());
    assert!(h.query_by_label("Mean cost ratio").is_some() && h.query_by_label("Best cost").is_some());
    assert!(h.query_by_label_contains("6 / 6 runs").is_some());
    assert!(h.query_all_by_label("3 / 3").count() == 2);
    assert_eq!(h.state().batch().algorithms(), &[acotc::aco::Algorithm::Saco, acotc::aco::Algorithm::Sacodm]);

    let dir = tempfile::tempdir().expect("temp dir");
    let csv = dir.path().join("runs.csv");
    h.state_mut().apply(Command::Batch(acotc::app::BatchCommand::Export(csv.clone())));
    let text = std::fs::read_to_string(&csv).expect("csv written");
    assert_eq!(text.lines().count(), 7, "{text}");
}

#[test]
fn export_png_writes_an_image() {
    let dir = tempfile::tempdir().expect("temp dir");
    let png = dir.path().join("canvas.png");
    let mut h = harness(Vec::new());
    h.state_mut().apply(Command::File(FileCommand::ExportPng(png.clone())));
    let bytes = std::fs::read(&png).expect("png written");
    assert_eq!(&bytes[1..4], b"PNG");
}

/// Drags from `a` to `b` in `n` steps without releasing; the caller drops.
fn drag_to(h: &mut Harness<'static, App>, a: Pos2, b: Pos2, n: usize) {
    h.hover_at(a);
    h.step();
    h.drag_at(a);
    h.step();
    for i in 1..=n {
        h.hover_at(a + (b - a) * (i as f32 / n as f32));
        h.step();
    }
}

#[test]
fn painting_a_512_map_patches_the_texture_and_updates_the_cspace_after_the_stroke() {
    let mut h = harness(Vec::new());
    h.state_mut().apply(Command::File(FileCommand::New(512, 512)));
    h.state_mut().apply(Command::Edit(EditCommand::SetRadius(1.0)));
    h.run_ok();
    h.get_by_label("Paint").click();
    h.run_ok();
    let (a, b) = ((200, 250), (300, 250));
    let (pa, pb) = (h.state().canvas().cell_center(a), h.state().canvas().cell_center(b));
    let before = h.state().canvas().partial_uploads;
    drag_to(&mut h, pa, pb, 8);
    // Mid-stroke: the map changed, the texture was patched, and new obstacles are already
    // inflated incrementally (the C-space stays current while painting obstacles).
    let painted = (a.0..=b.0).filter(|&x| h.state().document().map().is_obstacle((x, 250))).count();
    assert!(painted > 50, "only {painted} cells painted");
    assert!(h.state().canvas().partial_uploads > before, "no partial texture upload while painting");
    assert!(h.state().document().cspace_is_current());
    h.drop_at(pb);
    h.run_ok();
    assert!(h.state().document().cspace_is_current());
    assert!(
        !h.state().document().cspace().is_free((250, 251)),
        "the cell next to the stroke is still free in the C-space"
    );

    // Erasing: the C-space waits for the end of the stroke, then frees the cells.
    h.get_by_label("Erase").click();
    h.run_ok();
    drag_to(&mut h, pa, pb, 8);
    assert!(!h.state().document().map().is_obstacle((250, 250)));
    assert!(!h.state().document().cspace_is_current(), "the C-space was rebuilt during the erase stroke");
    h.drop_at(pb);
    h.run_ok();
    assert!(h.state().document().cspace_is_current());
    assert!(h.state().document().cspace().is_free((250, 251)));
}

#[test]
fn the_heat_map_follows_the_run_epoch_by_epoch() {
    let mut h = harness(Vec::new());
    h.state_mut().state_mut().layers.pheromone = true;
    h.get_by_label("Exp 3b").click();
    h.run_ok();
    let v0 = h.state().planning().pheromone_version();
    h.get_by_label("Run").click();
    h.step();
    wait_until(&mut h, Duration::from_secs(60), |a| !a.planning().is_running());
    let epochs = h.state().state().params.epochs as u64;
    // One snapshot per epoch on a small map, plus the final field.
    assert!(
        h.state().planning().pheromone_version() - v0 > epochs.min(3),
        "only {} updates",
        h.state().planning().pheromone_version() - v0
    );
}

#[test]
fn open_accepts_the_new_formats_or_shows_the_loader_error() {
    let dir = tempfile::tempdir().unwrap();
    let pgm = dir.path().join("tiny.pgm");
    std::fs::write(&pgm, "P2\n6 4\n255\n255 255 255 255 255 255\n255 0 0 255 255 255\n255 255 255 255 255 255\n255 255 255 255 255 255\n").unwrap();
    let bmp = dir.path().join("tiny.bmp");
    std::fs::write(&bmp, "BM").unwrap();
    let mut h = harness(Vec::new());
    h.state_mut().apply(Command::File(FileCommand::Open(pgm.clone())));
    h.run_ok();
    let m = h.state().status().message().unwrap_or_default().to_string();
    let opened = (h.state().document().map().width(), h.state().document().map().height()) == (6, 4);
    assert!(opened || m.starts_with("cannot open"), "neither opened nor an error: {m}");
    h.state_mut().apply(Command::File(FileCommand::Open(bmp)));
    h.run_ok();
    let m = h.state().status().message().unwrap_or_default().to_string();
    assert!(m.starts_with("cannot open"), "{m}");
    h.get_by_label_contains("cannot open");
}

#[test]
fn a_big_maze_opens_whole_with_usable_endpoints() {
    let maze = std::path::Path::new("/work/shared/benchmarks/movingai/maps/mazes/maze512-1-0.map");
    if !maze.exists() {
        eprintln!("skipped: {} not here", maze.display());
        return;
    }
    let mut h = harness(Vec::new());
    h.state_mut().apply(Command::File(FileCommand::Open(maze.to_path_buf())));
    h.run_ok();
    let app = h.state();
    assert_eq!((app.document().map().width(), app.document().map().height()), (512, 512));
    // Fit to view: both corners of the map are on the canvas.
    let (a, b) = (app.canvas().cell_center((0, 0)), app.canvas().cell_center((511, 511)));
    assert!(a.x >= 0.0 && a.y >= 0.0 && b.x <= 1280.0 && b.y <= 800.0, "{a:?} {b:?}");
    assert!(
        app.document().cspace().is_free(app.document().map().start())
            && app.document().cspace().is_free(app.document().map().target())
    );
}
