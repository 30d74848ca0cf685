//! Mode II in the window, driven through egui_kittest: Navigate with the simulated Boe-Bot, see it
//! arrive; drop an obstacle in its way during a navigation and see the replan.

use std::time::Duration;

use acotc::app::{App, LinkKind, Persisted};
use acotc::robot::navigator::Outcome;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

mod gui_common;
use gui_common::press_release;

fn harness(time_scale: f64) -> Harness<'static, App> {
    let mut state = Persisted::default();
    state.nav.kind = LinkKind::Simulated;
    state.nav.time_scale = time_scale;
    gui_common::harness_with(egui::vec2(1280.0, 800.0), state, Vec::new())
}

/// The robot's cell from its last reported pose.
fn robot_cell(app: &App) -> Option<acotc::map::Cell> {
    app.robot().robot_cell(app.document().map().cell_size_cm())
}

/// Steps until `done` holds, at most `limit` of real time; the timeout names `what` and shows the
/// navigation log.
fn wait_until(h: &mut Harness<'static, App>, limit: Duration, what: &str, done: impl Fn(&App) -> bool) {
    let explain = |a: &App| format!(" waiting for {what}; log:\n{}", a.robot().log().join("\n"));
    gui_common::wait_explained(h, limit, explain, done);
}

/// Opens the navigation chooser with the simulated robot chosen.
fn open_simulated_chooser(h: &mut Harness<'static, App>) {
    h.get_by_label("Navigate…").click();
    h.run_ok();
    h.get_by_label("Simulated").click();
    h.run_ok();
}

fn open_chooser_and_connect(h: &mut Harness<'static, App>) {
    open_simulated_chooser(h);
    h.get_by_label("Connect and navigate").click();
    h.step();
    h.step();
    assert!(h.state().robot().active() || h.state().robot().outcome().is_some());
}

#[test]
fn navigate_with_the_simulated_robot_and_see_it_arrive() {
    let mut h = harness(20.0);
    open_chooser_and_connect(&mut h);
    wait_until(&mut h, Duration::from_secs(90), "the navigation to end", |a| a.robot().outcome().is_some());
    assert_eq!(h.state().robot().outcome(), Some(&Outcome::Reached), "log:\n{}", h.state().robot().log().join("\n"));
    h.get_by_label("arrived");
    assert!(!h.state().robot().routes().is_empty());
    let target = h.state().document().map().target();
    let at = robot_cell(h.state()).expect("the robot reported its pose");
    assert!((at.0 - target.0).abs() <= 1 && (at.1 - target.1).abs() <= 1, "robot at {at:?}, target {target:?}");
    assert!(h.state().robot().log().iter().any(|l| l.contains("connected to")));
    // The target lies 6 cm from two edges of the map: the robot looked around there.
    assert!(h.state().robot().log().iter().any(|l| l.contains("looking around to localise")));
}

#[test]
fn without_the_look_around_the_robot_arrives_at_once() {
    let mut h = harness(20.0);
    open_simulated_chooser(&mut h);
    h.get_by_label("Look around at the target before arriving").click();
    h.run_ok();
    assert!(!h.state().state().nav.look_around, "the box unticks the setting");
    h.get_by_label("Connect and navigate").click();
    h.step();
    wait_until(&mut h, Duration::from_secs(90), "the navigation to end", |a| a.robot().outcome().is_some());
    assert_eq!(h.state().robot().outcome(), Some(&Outcome::Reached), "log:\n{}", h.state().robot().log().join("\n"));
    assert!(!h.state().robot().log().iter().any(|l| l.contains("looking around")));
}

#[test]
fn an_obstacle_dropped_during_navigation_forces_a_replan() {
    let mut h = harness(1.5);
    h.state_mut().state_mut().editor.brush = 2;
    open_chooser_and_connect(&mut h);
    wait_until(&mut h, Duration::from_secs(30), "the first route and a pose", |a| {
        !a.robot().routes().is_empty() && robot_cell(a).is_some()
    });
    // A cell on the route, well ahead of the robot.
    let route = h.state().robot().routes()[0].clone();
    let robot = robot_cell(h.state()).unwrap_or(route[0]);
    let here = route.iter().position(|&c| (c.0 - robot.0).abs() <= 1 && (c.1 - robot.1).abs() <= 1).unwrap_or(0);
    let ahead = route[(here + 12).min(route.len() - 4)];
    let p = h.state().canvas().cell_center(ahead);
    press_release(&mut h, p);
    assert!(
        h.state().robot().log().iter().any(|l| l.contains("obstacle dropped")),
        "the click did not reach the robot's world; log:\n{}",
        h.state().robot().log().join("\n")
    );
    wait_until(&mut h, Duration::from_secs(60), "a replan", |a| {
        a.robot().replans() >= 1 || a.robot().outcome().is_some()
    });
    assert!(h.state().robot().replans() >= 1, "no replan; log:\n{}", h.state().robot().log().join("\n"));
    h.get_by_label_contains("Replans: 1");
    assert!(h.state().robot().routes().len() >= 2);
    // Stop: the robot is told to halt and the navigation ends (or it already arrived).
    if h.state().robot().active() {
        // The toolbar and the Robot tab both offer it, under the same name.
        assert_eq!(h.query_all_by_label("Halt robot").count(), 2);
        h.query_all_by_label("Halt robot").next().expect("a Halt robot button").click();
        h.step();
    }
    wait_until(&mut h, Duration::from_secs(20), "the end", |a| a.robot().outcome().is_some());
    assert!(matches!(h.state().robot().outcome(), Some(Outcome::Cancelled | Outcome::Reached)));
}

#[test]
fn a_fault_chosen_in_the_chooser_reaches_the_simulated_robot_and_the_host_recovers() {
    let mut h = harness(20.0);
    open_simulated_chooser(&mut h);
    assert!(h.query_by_label("Fault").is_some());
    h.get_by_value("none").click();
    h.run_ok();
    h.get_by_label("reset").click();
    h.run_ok();
    let faults = &h.state().state().nav.faults;
    assert_eq!(faults.kind, Some(acotc::robot::sim::FaultKind::Reset));
    assert!(h.query_by_label(acotc::robot::sim::FaultKind::Reset.describe()).is_some(), "the fault is described");
    h.get_by_label("Connect and navigate").click();
    h.step();
    wait_until(&mut h, Duration::from_secs(120), "the navigation to end", |a| a.robot().outcome().is_some());
    let log = h.state().robot().log().join("\n");
    assert!(log.contains("the robot reset"), "the simulated robot reset after 2 waypoints; log:\n{log}");
    assert_eq!(h.state().robot().outcome(), Some(&Outcome::Reached), "log:\n{log}");
}

#[test]
fn the_chooser_places_and_clears_hidden_obstacles_and_lists_the_ports() {
    let mut h = harness(20.0);
    h.state_mut().state_mut().editor.brush = 1;
    open_simulated_chooser(&mut h);
    // With the chooser open a click on the map hides an obstacle from the planner (not an edit).
    let version = h.state().document().version();
    let p = h.state().canvas().cell_center((2, 40));
    press_release(&mut h, p);
    assert_eq!(h.state().robot().hidden(), &[(2, 40)]);
    assert_eq!(h.state().document().version(), version, "the map is not edited");
    h.get_by_label_contains("Hidden obstacles: 1");
    h.get_by_label("Clear hidden obstacles").click();
    h.run_ok();
    assert!(h.state().robot().hidden().is_empty());
    h.get_by_label_contains("Hidden obstacles: 0");
    // The serial section lists the ports on a worker, again on Refresh.
    h.get_by_label("Serial port").click();
    h.run_ok();
    gui_common::wait_until(&mut h, Duration::from_secs(20), |a| a.robot().ports().is_some());
    h.get_by_label("Refresh").click();
    h.run_ok();
    assert!(h.query_by_label("Connect and navigate").is_some(), "the chooser stays open");
    assert!(!h.state().robot().active(), "nothing started");
}
