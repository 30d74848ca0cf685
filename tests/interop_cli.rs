//! `acotc convert` and `acotc scen`, run as the real binary in a temporary folder.

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::acotc_in;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

fn json(o: &Output) -> serde_json::Value {
    let text = String::from_utf8_lossy(&o.stdout);
    let last = text.lines().last().unwrap_or("");
    serde_json::from_str(last).unwrap_or_else(|e| panic!("JSON ({e}): {text}"))
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

#[test]
fn convert_ros_test_map_to_moving_ai() {
    let dir = tempfile::tempdir().expect("tmp");
    let o = acotc_in(&["convert", s(&data("ros/testmap.yaml")), "out.map"], dir.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(dir.path().join("out.map")).expect("written");
    let rows: Vec<&str> = text.lines().skip(4).collect();
    // expected_occupancy.txt lists the bottom row first; the .map lists the top row first.
    let want = std::fs::read_to_string(data("ros/expected_occupancy.txt")).expect("fixture");
    let mut want: Vec<String> = want
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| l.split_whitespace().map(|v| if v == "0" { '.' } else { '@' }).collect())
        .collect();
    want.reverse();
    assert_eq!(rows, want);
}

#[test]
fn convert_radius_cm_and_formats() {
    let dir = tempfile::tempdir().expect("tmp");
    // 10 cm cells: a 25 cm robot is 2.5 cells.
    let o = acotc_in(&["convert", s(&data("ros/testmap.yaml")), "t.json", "--radius-cm", "25"], dir.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("t.json")).expect("written")).expect("json");
    assert_eq!(v["robot_radius"], 2.5);
    assert_eq!(v["cell_size_cm"], 10.0);
    // native → ROS → native keeps everything but the name.
    let o = acotc_in(&["convert", "t.json", "t.yaml"], dir.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(dir.path().join("t.pgm").is_file());
    let o = acotc_in(&["convert", "t.yaml", "u.json"], dir.path());
    assert!(o.status.success());
    let u: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("u.json")).expect("written")).expect("json");
    for k in ["rows", "robot_radius", "cell_size_cm", "start", "target", "width", "height"] {
        assert_eq!(u[k], v[k], "{k}");
    }
    // ROS → ROS keeps the origin.
    let o = acotc_in(&["convert", s(&data("ros/testmap.yaml")), "copy.yaml"], dir.path());
    assert!(o.status.success());
    let y = std::fs::read_to_string(dir.path().join("copy.yaml")).expect("written");
    assert!(y.contains("origin: [2.0, 3.0, 1.0]"), "{y}");
    // Downscaling the Willow map to 20 cm cells; unknown free.
    let o = acotc_in(
        &["convert", s(&data("ros/willow-2010-02-18-0.10.yaml")), "w.map", "--cell-cm", "20", "--unknown", "free"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let w = std::fs::read_to_string(dir.path().join("w.map")).expect("written");
    assert!(w.starts_with("type octile\nheight 304\nwidth 283\nmap\n"), "{}", &w[..40]);
}

#[test]
fn convert_errors_exit_2() {
    let dir = tempfile::tempdir().expect("tmp");
    std::fs::write(dir.path().join("bad.yaml"), "image: missing.pgm\nresolution: 0.05\n").expect("write");
    let o = acotc_in(&["convert", "bad.yaml", "x.map"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad.yaml, line 1: image") && err.contains("missing.pgm"), "{err}");
    assert!(!err.contains("panicked"));
    assert!(!dir.path().join("x.map").exists(), "no half-written output");
    let o = acotc_in(&["convert", "bad.yaml", "x.bmp"], dir.path());
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn scen_optimal_reproduces_the_file() {
    let dir = tempfile::tempdir().expect("tmp");
    // The map is found from the scenario's folder by the name it gives.
    let o = acotc_in(&["scen", s(&data("maze-32-32-2-random-1.scen")), "--json", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    assert_eq!(v["scenarios"], 333);
    assert_eq!(v["mismatches"], 0);
    assert_eq!(v["success_rate"], 1.0);
    for k in ["mean_ratio", "max_ratio", "elapsed_ms", "queries_per_second", "buckets"] {
        assert!(!v[k].is_null(), "{k}");
    }
    // The rate is over the command's wall time.
    let (qps, wall_s) = (v["queries_per_second"].as_f64().expect("rate"), v["elapsed_ms"].as_f64().expect("ms") / 1e3);
    assert!((qps * wall_s - 333.0).abs() < 1e-6 * 333.0, "{qps} queries/s over {wall_s} s");
    // Moving AI layout: `maps/dao/arena.map` named from a scenario file in another folder.
    let root = dir.path().join("bench");
    std::fs::create_dir_all(root.join("maps/dao")).expect("mkdir");
    std::fs::create_dir_all(root.join("scenarios/dao")).expect("mkdir");
    std::fs::copy(data("arena.map"), root.join("maps/dao/arena.map")).expect("copy");
    std::fs::copy(data("arena.map.scen"), root.join("scenarios/dao/arena.map.scen")).expect("copy");
    let o = acotc_in(&["scen", "bench/scenarios/dao/arena.map.scen", "--json", "--limit", "40"], dir.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!((json(&o)["scenarios"].clone(), json(&o)["mismatches"].clone()), (40.into(), 0.into()));
}

#[test]
fn scen_aco_reports_ratios() {
    let dir = tempfile::tempdir().expect("tmp");
    let scen = data("empty-8-8-random-1.scen");
    let o =
        acotc_in(&["scen", s(&scen), "--algo", "sacodm", "--preset", "exp2", "--limit", "10", "--json"], dir.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    assert_eq!(v["algorithm"], "sacodm");
    assert_eq!(v["scenarios"], 10);
    let rate = v["success_rate"].as_f64().expect("rate");
    assert!(rate > 0.5, "{v}");
    assert!(v["mean_ratio"].as_f64().expect("mean") >= 1.0 - 1e-9);
    assert!(v["max_ratio"].as_f64().expect("max") >= v["mean_ratio"].as_f64().expect("mean"));
    // Each answered query beside its best cost (empty 8 × 8: every front is small).
    assert_eq!(v["without_cost_reference"], 0);
    let worst = v["worst_cost_ratio"].as_f64().expect("worst cost ratio");
    assert!(worst >= v["mean_cost_ratio"].as_f64().expect("mean cost ratio"));
    for q in v["queries"].as_array().expect("queries") {
        if let (Some(c), Some(y)) = (q["cost"].as_f64(), q["best_cost"].as_f64()) {
            assert!((q["cost_ratio"].as_f64().expect("ratio") * y - c).abs() < 1e-9);
        }
    }
}

#[test]
fn scen_errors() {
    let dir = tempfile::tempdir().expect("tmp");
    std::fs::copy(data("empty-8-8-random-1.scen"), dir.path().join("lonely.scen")).expect("copy");
    let o = acotc_in(&["scen", "lonely.scen"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("cannot find the map 'empty-8-8.map'") && err.contains("--map"), "{err}");
    // The wrong map for the scenarios.
    let o = acotc_in(&["scen", "lonely.scen", "--map", s(&data("maze-32-32-2.map"))], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is for a 8 × 8 map"));
    std::fs::write(dir.path().join("bad.scen"), "version 1\n0\tm.map\t8\t8\t1\n").expect("write");
    let o = acotc_in(&["scen", "bad.scen", "--map", s(&data("empty-8-8.map"))], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("bad.scen, line 2: expected 9 fields"));
}
