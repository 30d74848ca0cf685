//! The real binary on every shipped map: exit codes, JSON fields, error messages.

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

mod common;
use common::acotc;

fn root(rel: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel).to_string_lossy().into_owned()
}

fn json(out: &Output) -> Value {
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("stdout is JSON ({e}): {}", String::from_utf8_lossy(&out.stdout)))
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn shipped_maps() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root("maps"))
        .expect("maps/ exists")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    v.sort();
    assert!(v.len() >= 5, "maps/ ships at least five maps");
    v
}

#[test]
fn run_on_every_shipped_map() {
    for map in shipped_maps() {
        let m = map.to_string_lossy();
        // Without the best cost (tests/pareto_cli.rs checks it): its bound takes seconds on slalom50 in a debug build.
        let out = acotc(&["run", &m, "--preset", "exp3c", "--seed", "4", "--json", "--max-labels", "0"]);
        if m.contains("unreachable") {
            assert_eq!(out.status.code(), Some(1), "{m}: {}", stderr(&out));
            assert!(stderr(&out).contains("no route exists from (2,2) to (48,48)"), "{}", stderr(&out));
            continue;
        }
        assert_eq!(out.status.code(), Some(0), "{m}: {}", stderr(&out));
        let v = json(&out);
        for key in [
            "algorithm",
            "seed",
            "path",
            "length",
            "effort",
            "fuzzy_weight",
            "cost",
            "epochs_run",
            "elapsed_ms",
            "optimal_length",
            "shortest_route_cost",
            "shortest_route_effort",
            "cost_reference",
            "cost_ratio",
        ] {
            assert!(v.get(key).is_some(), "{m}: missing {key}");
        }
        assert!(v.get("optimal_cost").is_none(), "{m}: optimal_cost is now shortest_route_cost");
        assert!(v["cost_reference"].is_null() && v["cost_ratio"].is_null(), "{m}: --max-labels 0 skips it");
        assert_eq!(v["algorithm"], "sacodm");
        assert_eq!(v["seed"], 4);
        let path = v["path"].as_array().expect("path array");
        assert_eq!(path.first(), Some(&serde_json::json!([2, 2])));
        assert_eq!(path.last(), Some(&serde_json::json!([48, 48])));
        let (len, opt) = (v["length"].as_f64().expect("f64"), v["optimal_length"].as_f64().expect("f64"));
        assert!(len >= opt - 1e-9);
        assert!((v["cost"].as_f64().expect("f64") - len - v["fuzzy_weight"].as_f64().expect("f64")).abs() < 1e-9);
    }
}

#[test]
fn seeded_runs_repeat_exactly() {
    let m = root("maps/random50.json");
    let a = json(&acotc(&["run", &m, "--preset", "exp3b", "--seed", "9", "--json"]));
    let b = json(&acotc(&["run", &m, "--preset", "exp3b", "--seed", "9", "--json"]));
    assert_eq!(a["path"], b["path"]);
    assert_eq!(a["cost"], b["cost"]);
}

#[test]
fn options_override_the_preset_and_the_map() {
    let m = root("maps/free50.json");
    let out = acotc(&[
        "run", &m, "--preset", "exp2", "--algo", "saco", "--ants", "2", "--epochs", "3", "--start", "5,5", "--target",
        "40,10", "--json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v = json(&out);
    assert_eq!(v["algorithm"], "saco");
    assert_eq!(v["params"]["ants"], 2);
    assert_eq!(v["params"]["beta"], 1.0, "β is kept but SACO does not use it");
    assert_eq!(v["path"][0], serde_json::json!([5, 5]));
    assert!(v["epochs_run"].as_u64().expect("u64") <= 3);
}

#[test]
fn narrow_gap_only_fits_a_small_robot() {
    let m = root("maps/narrow_gap50.json");
    assert_eq!(acotc(&["optimal", &m]).status.code(), Some(0));
    let out = acotc(&["optimal", &m, "--radius", "1"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let out = acotc(&["run", &m, "--radius", "1", "--preset", "exp2"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("no route"), "{}", stderr(&out));
}

#[test]
fn optimal_on_a_moving_ai_map() {
    let m = root("tests/data/maze-32-32-2.map");
    let out = acotc(&["optimal", &m, "--start", "15,2", "--target", "1,27", "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v = json(&out);
    assert!((v["length"].as_f64().expect("f64") - 64.31370850).abs() < 1e-6);
}

#[test]
fn experiment_reports_runs_and_summary() {
    let m = root("maps/free50.json");
    let out = acotc(&["experiment", &m, "--preset", "exp2", "--runs", "5", "--seed", "10", "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v = json(&out);
    let runs = v["runs"].as_array().expect("runs");
    assert_eq!(runs.len(), 5);
    assert_eq!(runs[4]["seed"], 14);
    for key in ["seed", "cost", "length", "elapsed_ms"] {
        assert!(runs[0].get(key).is_some(), "run lacks {key}");
    }
    let s = &v["summary"];
    for key in ["time_ms", "cost", "best_found", "optimum_found", "optimal_length", "mean_gap_percent"] {
        assert!(s.get(key).is_some(), "summary lacks {key}");
    }
    assert_eq!(s["optimum_found"], 5);
}

#[test]
fn bad_input_exits_2_and_names_file_and_line() {
    let dir = tempfile::tempdir().expect("tmp");
    let bad = dir.path().join("bad.map");
    std::fs::write(&bad, "type octile\nheight 4\nwidth 4\nmap\n....\n..\n").expect("write");
    let out = acotc(&["run", &bad.to_string_lossy(), "--start", "0,0", "--target", "1,1"]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(err.contains("bad.map, line 6: row 1 has 2 cells, but width is 4"), "{err}");
    assert!(!err.contains("panicked"));

    let out = acotc(&["run", &root("maps/free50.json"), "--start", "60,2"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("--start (60,2) is off the map: x must lie in 0..=49, y in 0..=49"),
        "{}",
        stderr(&out)
    );

    let out = acotc(&["run", &root("maps/free50.json"), "--rho", "2"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("'2' for '--rho <RHO>': out of range; accepted: [0, 1]"), "{}", stderr(&out));

    let out = acotc(&["run", &root("maps/nothing-here.json")]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("nothing-here.json"), "{}", stderr(&out));

    let out = acotc(&["run", &root("maps/free50.json"), "--start", "1;2"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn start_on_an_obstacle_means_no_route() {
    let out = acotc(&["run", &root("maps/cluttered50.json"), "--start", "9,10"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("start (9,10) is blocked: it is an obstacle"), "{}", stderr(&out));
}

#[test]
fn a_blocked_default_end_is_named_as_a_default_with_the_option_that_moves_it() {
    // A Moving AI map holds no start or target; (30,30) is the default target of a 32 × 32 map
    // and a wall cell of this one.
    let maze = root("tests/data/maze-32-32-2.map");
    let out = acotc(&["run", &maze]);
    assert_eq!(out.status.code(), Some(1));
    let e = stderr(&out);
    assert!(e.contains("target (30,30) is blocked"), "{e}");
    assert!(e.contains("holds no target") && e.contains("default target") && e.contains("--target X,Y"), "{e}");
    // A target the user gave is not a default, whatever the cell.
    let out = acotc(&["run", &maze, "--start", "15,2", "--target", "0,0"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(!stderr(&out).contains("default"), "{}", stderr(&out));
    // The native JSON holds its ends: its start on an obstacle is the file's, not a default.
    let out = acotc(&["run", &root("maps/cluttered50.json"), "--start", "9,10"]);
    assert!(!stderr(&out).contains("default"), "{}", stderr(&out));
    let help = String::from_utf8_lossy(&acotc(&["run", "--help"]).stdout).into_owned();
    assert!(help.contains("starts at (2,2)"), "{help}");
}

#[test]
fn epochs_are_numbered_from_one_in_the_text_and_the_json() {
    let map = root("maps/cluttered50.json");
    let text = String::from_utf8_lossy(&acotc(&["run", &map, "--seed", "4"]).stdout).into_owned();
    let v = json(&acotc(&["run", &map, "--seed", "4", "--json"]));
    let best = v["best_epoch"].as_u64().expect("best_epoch");
    assert!(best >= 1 && best <= v["epochs_run"].as_u64().expect("epochs_run"), "{v}");
    assert!(text.contains(&format!("best in epoch {best},")), "{text}");
}

#[test]
fn the_stop_text_names_the_convergence_rule_that_ended_the_run() {
    let map = root("maps/free50.json");
    let stop = |rule: &str| {
        let out = acotc(&["run", &map, "--preset", "exp2", "--epochs", "60", "--convergence", rule, "--json"]);
        json(&out)["stop"].as_str().expect("stop").to_string()
    };
    assert_eq!(stop("same-route"), "same_route");
    let text = |rule: &str| {
        let out = acotc(&["run", &map, "--preset", "exp2", "--epochs", "60", "--convergence", rule]);
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    assert!(text("same-route").contains("stopped: all ants of the epoch followed the same route"));
    let p = text("pheromone");
    assert!(!p.contains("same route)") && !p.contains("followed the same route"), "{p}");
}

#[test]
fn quiet_navigation_prints_only_its_result() {
    let (map, world) = (root("maps/free50.json"), root("maps/cluttered50.json"));
    let loud = acotc(&["navigate", &map, "--robot", "sim", "--world", &world, "--json"]);
    assert!(loud.status.success(), "{}", stderr(&loud));
    assert!(stderr(&loud).contains("navigate: "), "events are logged by default");
    let quiet = acotc(&["navigate", &map, "--robot", "sim", "--world", &world, "--json", "--quiet"]);
    assert!(quiet.status.success(), "{}", stderr(&quiet));
    assert_eq!(stderr(&quiet), "", "--quiet: nothing on stderr");
    assert_eq!(json(&quiet)["reached"], true);
}

#[test]
fn navigation_reports_its_pose_error_against_the_simulators_truth() {
    let (map, world) = (root("maps/free50.json"), root("maps/cluttered50.json"));
    let error = |noise: &str| {
        let o = acotc(&["navigate", &map, "--robot", "sim", "--world", &world, "--noise", noise, "--json", "--quiet"]);
        assert!(o.status.success(), "{}", stderr(&o));
        let v = json(&o);
        assert_eq!(v["reached"], true, "{v}");
        let e = &v["pose_error_cm"];
        let f = |k: &str| e[k].as_f64().unwrap_or_else(|| panic!("pose_error_cm.{k}: {e}"));
        assert!(0.0 <= f("mean") && f("mean") <= f("max") && f("final") <= f("max"), "{e}");
        f("max")
    };
    // Without wheel noise the estimate stays within rounding of the truth; with noise it drifts.
    assert!(error("0") < 2.0);
    assert!(error("0.1") > 0.0);
}

#[test]
fn a_seeded_lock_step_navigation_repeats_exactly() {
    // A drifting robot in a world the map does not hold, with the particle filter: the simulated
    // robot of `navigate` runs in lock-step by default, so everything but the wall-clock times
    // is the same twice (`--sim-clock real-time`: how fast the host answers moves the robot).
    let (map, world) = (root("maps/free50.json"), root("maps/cluttered50.json"));
    let run = || {
        let o = acotc(&[
            "navigate",
            &map,
            "--robot",
            "sim",
            "--world",
            &world,
            "--noise",
            "0.1",
            "--seed",
            "3",
            "--time-scale",
            "50",
            "--json",
            "--quiet",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let mut v = json(&o);
        let o = v.as_object_mut().expect("an object");
        // The wall clock: how long it took, and how often a reply came late enough for the robot
        // to repeat its request (the host answers a repeat from its cache; nothing else changes).
        o.remove("elapsed_s");
        o.remove("repeated_requests");
        for e in o.get_mut("events").and_then(|e| e.as_array_mut()).expect("events") {
            e.as_object_mut().expect("an event").remove("t_s");
        }
        v
    };
    let (a, b) = (run(), run());
    assert_eq!(a["reached"], true, "{a}");
    assert!(a["replans"].as_u64().is_some_and(|n| n > 0), "hidden obstacles make it replan: {a}");
    assert!(a["pose_error_cm"]["max"].as_f64().is_some_and(|e| e > 0.0), "it drifts: {a}");
    let (a, b) = (a.as_object().expect("an object"), b.as_object().expect("an object"));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (k, v) in a {
        if let (Some(x), Some(y)) = (v.as_array(), b[k].as_array()) {
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                assert_eq!(p, q, "{k}[{i}]");
            }
            assert_eq!(x.len(), y.len(), "{k}");
        } else {
            assert_eq!(v, &b[k], "{k}");
        }
    }
}

#[test]
fn the_text_says_when_the_robot_arrived_by_its_estimate_only() {
    // "Reached" is judged from the robot's estimate. In the hidden slalom (seed 6, noise 0.05,
    // lock-step: the same run every time) the heading drifts over thirty turns and, without a
    // look around at the target, the robot stops about 30 cm from it; on a known map it stops
    // within a cell.
    let line = |args: &[&str]| {
        let o = acotc(
            &[&["navigate"], args, &["--robot", "sim", "--noise", "0.05", "--time-scale", "50", "--quiet"]].concat(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let text = String::from_utf8_lossy(&o.stdout).to_string();
        text.lines()
            .find(|l| l.starts_with("the simulated robot truly stands"))
            .map(str::to_string)
            .unwrap_or_else(|| panic!("{text}"))
    };
    let (free, slalom) = (root("maps/free50.json"), root("maps/slalom50.json"));
    let far = line(&[&free, "--world", &slalom, "--seed", "6", "--looks", "0"]);
    assert!(far.ends_with("more than a cell, so it arrived by its estimate only"), "{far}");
    let near = line(&[&root("maps/cluttered50.json")]);
    assert!(near.ends_with("cm from the target's centre"), "{near}");
}

#[test]
fn the_robot_looks_around_at_the_target_before_it_counts_as_arrived() {
    // The hidden rooms planned on the empty map (seed 2, noise 0.05, lock-step: the same run
    // every time): the drift over the route leaves the estimate about 10 cm off the truth at the
    // target. Looking around there, the side sensors sweep the map's edge and the estimate ends
    // within a cm or two of the truth; `--looks 0` is the ablation.
    let run = |looks: &str| {
        let (free, rooms) = (root("maps/free50.json"), root("maps/rooms50.json"));
        let o = acotc(&[
            "navigate",
            &free,
            "--world",
            &rooms,
            "--robot",
            "sim",
            "--noise",
            "0.05",
            "--seed",
            "2",
            "--time-scale",
            "50",
            "--json",
            "--quiet",
            "--looks",
            looks,
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        json(&o)
    };
    let (with, without) = (run("5"), run("0"));
    for v in [&with, &without] {
        assert_eq!(v["reached"], true, "{}", v["outcome"]);
        assert_eq!(v["collisions"], 0);
    }
    let looks: Vec<&Value> =
        with["events"].as_array().expect("events").iter().filter(|e| e["kind"] == "looking_around").collect();
    let n = with["localization"]["looks"].as_u64().expect("looks");
    assert!((1..=5).contains(&n) && looks.len() as u64 == n, "{n} looks, events {looks:?}");
    // The loop stays within a cell of the target's centre (194, 194) and ends there.
    for e in &looks {
        let w = e["waypoints"].as_array().expect("waypoints");
        assert!(w.len() >= 3, "{e}");
        assert!(
            w.iter().all(|p| (p[0].as_i64().unwrap() - 194).abs() + (p[1].as_i64().unwrap() - 194).abs() <= 3),
            "{e}"
        );
        assert_eq!(w.last().expect("a waypoint"), &serde_json::json!([194, 194]));
    }
    let last = |v: &Value| v["pose_error_cm"]["final"].as_f64().expect("final");
    assert!(last(&with) <= 2.0 && with["true_target_error_cm"].as_f64().expect("truth") <= 4.0, "{}", last(&with));
    assert!(last(&without) > 4.0, "without a look the drift stays: {}", last(&without));
    assert_eq!(without["localization"]["looks"], 0);
    assert!(!without["events"].as_array().expect("events").iter().any(|e| e["kind"] == "looking_around"));
    // Out of range: refused, the accepted range named.
    let o = acotc(&["navigate", &root("maps/free50.json"), "--robot", "sim", "--looks", "21"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("[0, 20]"), "{}", stderr(&o));
}

#[test]
fn navigation_localised_by_the_particle_filter_reports_it_and_plots_its_clouds() {
    let map = root("maps/cluttered50.json");
    let dir = tempfile::tempdir().expect("tmp");
    let png = dir.path().join("nav.png");
    let png_arg = png.to_string_lossy().to_string();
    let args = ["navigate", &map, "--robot", "sim", "--noise", "0.05", "--time-scale", "20", "--json", "--quiet"];
    let o = acotc(&[&args[..], &["--localize", "mcl", "--particles", "500", "--plot", &png_arg]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["reached"], true, "{v}");
    assert_eq!(v["localize"], "mcl");
    let l = &v["localization"];
    assert_eq!(l["particles"], 500, "{l}");
    assert!(l["corrections"].as_u64().is_some_and(|n| n > 0), "{l}");
    assert!(l.get("clouds").is_none(), "the clouds are for plots, not the JSON: {l}");
    let img = image::open(&png).expect("a PNG");
    assert!(img.width() > 100 && img.height() > 100);
    // The scan match has no filter: its localisation block is all zero.
    let o = acotc(&[&args[..], &["--localize", "scan"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(json(&o)["localization"]["particles"], 0);
    let bad = acotc(&[&args[..], &["--particles", "5"]].concat());
    assert_eq!(bad.status.code(), Some(2), "{}", stderr(&bad));
}

#[test]
fn the_boe_bot_is_the_default_body_where_it_fits() {
    let map = root("maps/free50.json");
    let nav = |extra: &[&str]| {
        let mut args = vec!["navigate", &map, "--robot", "sim", "--time-scale", "50", "--json"];
        args.extend_from_slice(extra);
        let o = acotc(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        (json(&o), stderr(&o))
    };
    // 4 cm cells: a 10 cm body has no route from (2,2); the message says so and how to scale.
    let (v, err) = nav(&[]);
    assert_eq!(v["robot_body"], "map", "{v}");
    assert_eq!(v["robot_radius_cm"], 0.0);
    assert!(err.contains("does not fit") && err.contains("--cell-cm 8"), "{err}");
    // At the cell size the message names, the Boe-Bot is the body, and it drives without contact.
    let (v, _) = nav(&["--cell-cm", "8"]);
    assert_eq!(v["robot_body"], "boe-bot", "{v}");
    assert_eq!(v["robot_radius_cm"], 10.0);
    assert_eq!(v["cell_size_cm"], 8.0);
    assert_eq!(v["reached"], true);
    assert_eq!(v["collisions"], 0);
    // A given radius is the body, and a bad cell size is refused.
    assert_eq!(nav(&["--robot-radius-cm", "0"]).0["robot_body"], "given");
    assert_eq!(acotc(&["navigate", &map, "--cell-cm", "0"]).status.code(), Some(2));
}
