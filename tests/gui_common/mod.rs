//! Helpers shared by the window tests (egui_kittest): the harness and a hang-guarded wait.

#![allow(dead_code)] // each test file uses the helpers it needs

use std::time::{Duration, Instant};

use acotc::app::{App, Command, Persisted};
use egui_kittest::Harness;

/// The window at `size` with the persisted `state`, replaying `startup` at its first frame.
pub fn harness_with(size: egui::Vec2, state: Persisted, startup: Vec<Command>) -> Harness<'static, App> {
    Harness::builder()
        .with_size(size)
        .with_accessibility_check(false)
        .with_max_steps(20)
        .build_eframe(move |cc| App::with_state(cc.egui_ctx.clone(), state.clone(), startup.clone()))
}

/// The window at 1280 × 800 with the default state, replaying `startup` at its first frame.
pub fn harness(startup: Vec<Command>) -> Harness<'static, App> {
    harness_with(egui::vec2(1280.0, 800.0), Persisted::default(), startup)
}

/// Steps until `done` holds, at most `limit` of real time (a hang guard, not a timing
/// assertion), then two more frames so that the window shows the new state.
pub fn wait_until(h: &mut Harness<'static, App>, limit: Duration, done: impl Fn(&App) -> bool) {
    wait_explained(h, limit, |_| String::new(), done);
}

/// [`wait_until`], with `explain(app)` in the panic message on a timeout.
pub fn wait_explained(
    h: &mut Harness<'static, App>,
    limit: Duration,
    explain: impl Fn(&App) -> String,
    done: impl Fn(&App) -> bool,
) {
    let t0 = Instant::now();
    while !done(h.state()) {
        assert!(t0.elapsed() < limit, "timed out after {limit:?}{}", explain(h.state()));
        h.step();
        std::thread::sleep(Duration::from_millis(10));
    }
    h.step();
    h.step();
}

/// Presses and releases the pointer at `p` (a click the canvas sees as a one-cell drag), a frame
/// after each step.
pub fn press_release(h: &mut Harness<'static, App>, p: egui::Pos2) {
    h.hover_at(p);
    h.step();
    h.drag_at(p);
    h.step();
    h.drop_at(p);
    h.step();
}
