//! The best-cost reference in the window: the exact Pareto front of the current task is
//! computed off the UI thread, drawn as a map layer and a plot on the Fuzzy cost tab, and the
//! Result panel shows the run's cost gap to the best cost beside its length gap to the shortest
//! route.

use std::time::Duration;

use acotc::aco::Preset;
use acotc::app::{App, Command, EditCommand, Layer, PlanCommand, ReferenceStatus, Tab, ViewCommand};
use egui::Key;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};

mod gui_common;
use gui_common::{harness, wait_explained, wait_until};

const LIMIT: Duration = Duration::from_secs(60);

fn label_text(h: &Harness<'static, App>, prefix: &str) -> String {
    let node = h.get_by_label_contains(prefix).accesskit_node();
    node.value().or_else(|| node.label()).unwrap_or_default()
}

/// The best-cost search of the current task has ended (ready or failed).
fn settled(a: &App) -> bool {
    matches!(a.best_cost().status(), ReferenceStatus::Ready(_) | ReferenceStatus::Failed(_))
}

fn explain(a: &App) -> String {
    match a.best_cost().status() {
        ReferenceStatus::Idle => ": idle".into(),
        ReferenceStatus::Computing { labels } => format!(": computing, {labels} labels"),
        ReferenceStatus::Ready(_) => ": ready".into(),
        ReferenceStatus::Failed(m) => format!(": failed: {m}"),
        ReferenceStatus::Stale => ": stale".into(),
    }
}

#[test]
fn a_run_on_the_default_map_shows_both_gaps_and_the_best_cost() {
    let mut h = harness(vec![PlanCommand::Preset(Preset::Exp3c).into()]);
    h.run_ok();
    wait_explained(&mut h, LIMIT, explain, settled);
    // Before a run: the task's best cost, no gap yet.
    let best = label_text(&h, "Best cost: ");
    assert!(best.contains("exact") || best.contains('≥'), "{best}");
    assert!(h.query_by_label_contains("Cost gap: ").is_none());
    h.get_by_label("Run").click();
    h.step();
    wait_until(&mut h, LIMIT, |a| !a.planning().is_running() && settled(a));
    assert!(label_text(&h, "Length gap: ").contains("% (to the shortest route)"));
    let gap = label_text(&h, "Cost gap: ");
    assert!(gap.contains("% (to the best cost"), "{gap}");
    assert!(label_text(&h, "Shortest route's cost: ").chars().any(|c| c.is_ascii_digit()));
    assert!(h.query_by_label_contains("ptimal cost").is_none(), "never 'optimal cost'");
    // The gap is the run's cost against Y.
    let app = h.state();
    let r = &app.planning().outcome().expect("a route").result;
    let y = app.best_cost().current().expect("the reference").cost.best_cost;
    let want = format!("{:.2} %", 100.0 * ((r.cost.length + r.cost.fuzzy_weight) / y - 1.0));
    assert!(gap.starts_with(&format!("Cost gap: {want}")), "{gap} vs {want}");
    assert!(r.cost.cost >= app.best_cost().current().unwrap().cost.lower_bound - 1e-9, "no route beats Z");
}

#[test]
fn the_fuzzy_tab_plots_the_front_and_every_epoch_lies_on_or_above_it() {
    let mut h = harness(vec![PlanCommand::Preset(Preset::Exp3b).into(), ViewCommand::Tab(Tab::Fuzzy).into()]);
    h.run_ok();
    assert!(h.query_by_label("Pareto front of length and effort").is_some());
    wait_explained(&mut h, LIMIT, explain, settled);
    assert!(h.query_by_label_contains("Pareto routes; best cost").is_some());
    h.get_by_label("Run").click();
    h.step();
    wait_until(&mut h, LIMIT, |a| !a.planning().is_running());
    let app = h.state();
    let front = &app.best_cost().current().expect("the reference").front;
    let epochs = &app.planning().run().epochs;
    assert!(!epochs.is_empty());
    // The colony's routes are (weakly) dominated by a Pareto route: none is both shorter and
    // straighter than the front.
    for e in epochs {
        for c in e.ants.iter().filter_map(|a| a.cost) {
            let covered = front.points.iter().any(|p| p.length <= c.length + 1e-9 && p.effort <= c.effort + 1e-9);
            assert!(covered, "epoch {}: ({}, {}) lies below the front", e.epoch, c.length, c.effort);
        }
    }
}

#[test]
fn moving_the_start_recomputes_the_best_cost_route_and_k_keeps_the_front() {
    let mut h = harness(Vec::new());
    h.run_ok();
    wait_explained(&mut h, LIMIT, explain, settled);
    let first = h.state().best_cost().current().expect("the reference").front.clone();
    let map = h.state().document().map().clone();
    let start = (1..map.width() as i32 - 1)
        .map(|x| (x, map.start().1))
        .find(|&c| c != map.start() && h.state().document().cspace().is_free(c))
        .expect("a free cell on the start's row");
    h.state_mut().apply(Command::Edit(EditCommand::SetStart { cell: start, begin: true }));
    h.step();
    assert!(h.state().best_cost().current().is_none(), "the old route is not shown for the new start");
    wait_explained(&mut h, LIMIT, explain, |a| a.best_cost().current().is_some_and(|r| r.key == a.task()));
    let r = h.state().best_cost().current().expect("the new reference");
    assert_eq!(r.cost.path.first(), Some(&start));
    let moved = r.front.clone();
    assert!(!std::sync::Arc::ptr_eq(&first, &moved));
    h.state_mut().state_mut().params.k = 0.2;
    h.step();
    wait_explained(&mut h, LIMIT, explain, |a| a.best_cost().current().is_some_and(|r| r.key == a.task()));
    let r = h.state().best_cost().current().expect("the reference at the new k");
    assert!(std::sync::Arc::ptr_eq(&r.front, &moved), "only k changed: the front is kept");
    assert_eq!(r.key.k, 0.2);
}

#[test]
fn a_blocked_start_is_a_message_in_the_window_not_a_panic() {
    let mut h = harness(vec![ViewCommand::Tab(Tab::Fuzzy).into()]);
    h.run_ok();
    let map = h.state().document().map().clone();
    let blocked = (0..map.len()).map(|i| map.cell(i)).find(|&c| map.is_obstacle(c)).expect("an obstacle");
    h.state_mut().apply(Command::Edit(EditCommand::SetStart { cell: blocked, begin: true }));
    wait_explained(&mut h, LIMIT, explain, |a| matches!(a.best_cost().status(), ReferenceStatus::Failed(_)));
    assert!(label_text(&h, "No Pareto front: ").contains("start"));
    assert!(label_text(&h, "Best cost: none").contains("blocked"));
}

#[test]
fn y_toggles_the_best_cost_layer() {
    let mut h = harness(Vec::new());
    h.run_ok();
    assert!(h.state().state().layers.best_cost, "on by default");
    h.key_press(Key::Y);
    h.run_ok();
    assert!(!h.state().state().layers.best_cost);
    h.state_mut().apply(ViewCommand::SetLayer(Layer::BestCost, true).into());
    assert!(h.state().state().layers.best_cost);
    assert!(h.query_by_label("Best cost route").is_some(), "the toolbar's toggle");
}
