//! `acotc replan-bench`: the colony, D* Lite and A* driving through a world they discover.
//!
//! Only sound invariants are checked, never timings: every planner arrives on maps with a route;
//! the exact planners' first plans are equally long (both optimal on the same knowledge; their
//! later replans may differ, since each discovers the obstacles along its own route); no driven
//! route is shorter than the optimum with full knowledge of the world or than the first plan's
//! optimum on the planning map.

mod common;

use common::{acotc, json, root, stderr};
use serde_json::Value;

fn planner<'a>(v: &'a Value, name: &str) -> &'a Value {
    v["planners"].as_array().unwrap().iter().find(|p| p["planner"] == name).unwrap_or_else(|| panic!("no {name}: {v}"))
}

fn f(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("{key} is not a number: {v}"))
}

fn check_sound(v: &Value, seeds: u64) {
    let names: Vec<&str> = v["planners"].as_array().unwrap().iter().map(|p| p["planner"].as_str().unwrap()).collect();
    assert_eq!(names, ["aco", "dstar-lite", "astar"]);
    assert_eq!(v["seeds"], seeds);
    let best = f(v, "world_optimum_cells");
    let (a, d, c) = (planner(v, "astar"), planner(v, "dstar-lite"), planner(v, "aco"));
    for p in [a, d, c] {
        assert_eq!(p["runs"], seeds, "{p}");
        assert_eq!(p["reached"], seeds, "every drive arrives: {p}");
        let len = f(p, "executed_length_cells");
        assert!(len + 1e-9 >= best, "{}: driven {len} < full-knowledge optimum {best}", p["planner"]);
        assert!(len + 1e-9 >= f(d, "first_plan_length_cells"), "{}: driven {len} < first-plan optimum", p["planner"]);
        assert!((f(p, "executed_length_cm") - 4.0 * len).abs() < 1e-6, "{p}");
        assert!(f(p, "replans") >= 1.0, "an empty planning map is always corrected: {p}");
    }
    assert!((f(a, "first_plan_length_cells") - f(d, "first_plan_length_cells")).abs() < 1e-9);
    assert!(f(d, "expansions_per_replan") > 0.0);
    assert!(a["expansions_per_replan"].is_null() && c["expansions_per_replan"].is_null());
    assert!(f(v, "dstar_speedup_over_astar") > 0.0);
    let ratio = f(v, "aco_length_over_dstar");
    assert!((ratio - f(c, "executed_length_cells") / f(d, "executed_length_cells")).abs() < 1e-9);
}

#[test]
fn cluttered_world_discovered_from_an_empty_map() {
    let o = acotc(&["replan-bench", "maps/cluttered50.json", "--seeds", "1", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    check_sound(&v, 1);
    // The empty default planning map: the first plan is the free-space diagonal.
    let d = planner(&v, "dstar-lite");
    assert!((f(d, "first_plan_length_cells") - 46.0 * std::f64::consts::SQRT_2).abs() < 1e-9);
}

#[test]
fn rooms_planned_on_the_free_map_and_the_table() {
    let o = acotc(&["replan-bench", "maps/rooms50.json", "--plan", "maps/free50.json", "--seeds", "2", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    check_sound(&json(&o), 2);
    let o = acotc(&["replan-bench", "maps/rooms50.json", "--plan", "maps/free50.json", "--seeds", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    for word in ["aco", "dstar-lite", "astar", "mean ms/replan", "1/1", "D* Lite speed-up over A*", "over D* Lite's"] {
        assert!(text.contains(word), "{word} missing:\n{text}");
    }
}

#[test]
fn full_knowledge_needs_no_replan() {
    let o = acotc(&["replan-bench", "maps/rooms50.json", "--plan", "maps/rooms50.json", "--seeds", "1", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    let best = f(&v, "world_optimum_cells");
    for name in ["aco", "dstar-lite", "astar"] {
        let p = planner(&v, name);
        assert_eq!(p["replans"], 0.0, "{p}");
        if name != "aco" {
            assert!((f(p, "executed_length_cells") - best).abs() < 1e-9, "{p}");
        }
    }
}

#[test]
fn obstacles_appearing_on_a_known_map() {
    let o = acotc(&["replan-bench", "maps/cluttered50.json", "--appear", "5", "--seeds", "1", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    check_sound(&v, 1);
    assert!(v["plan"].as_str().unwrap().contains("5 obstacles of 3×3 cells appear"), "{}", v["plan"]);
    // The map is known: the first plan is the map's own shortest route, shorter than the world's.
    assert!(f(planner(&v, "astar"), "first_plan_length_cells") < f(&v, "world_optimum_cells"));
    for (opt, val) in [("--appear", "0"), ("--appear-size", "0"), ("--appear-size", "21")] {
        let mut args = vec!["replan-bench", "maps/cluttered50.json", "--seeds", "1", opt, val];
        if opt != "--appear" {
            args.extend(["--appear", "3"]);
        }
        assert_eq!(acotc(&args).status.code(), Some(2), "{opt} {val}");
    }
    let o = acotc(&["replan-bench", "maps/cluttered50.json", "--appear", "3", "--plan", "maps/free50.json"]);
    assert_eq!(o.status.code(), Some(2), "--appear and --plan together: {}", stderr(&o));
}

#[test]
fn bad_plan_size_and_bad_options_are_bad_input() {
    let small = root("tests/data/empty-8-8.map");
    let o = acotc(&["replan-bench", "maps/cluttered50.json", "--plan", &small, "--seeds", "1"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("empty-8-8.map"), "{}", stderr(&o));
    let o = acotc(&["replan-bench", "maps/no-such-world.json"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no-such-world.json"), "{}", stderr(&o));
    for (opt, v) in [("--seeds", "0"), ("--seeds", "1001"), ("--sensor-cells", "0.5"), ("--sensor-cells", "21")] {
        let o = acotc(&["replan-bench", "maps/cluttered50.json", opt, v]);
        assert_eq!(o.status.code(), Some(2), "{opt} {v}");
    }
}
