//! `acotc cost MAP ROUTE`: any route checked against the map and scored as `run` scores its own,
//! through the real binary.

mod common;
use common::acotc;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use serde_json::Value;

fn json(out: &Output) -> Value {
    assert!(out.status.success(), "exit {:?}: {}", out.status.code(), String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is a number"))
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("writes");
    p
}

/// A 6 × 6 map with one obstacle at (2, 1).
fn small_map(dir: &Path) -> PathBuf {
    write(dir, "small.map", "type octile\nheight 6\nwidth 6\nmap\n......\n..@...\n......\n......\n......\n......\n")
}

/// Runs `acotc cost MAP ROUTE ARGS…`, returning exit code and stderr.
fn refused(map: &Path, route: &str, args: &[&str]) -> (Option<i32>, String) {
    let dir = map.parent().expect("a folder");
    let r = write(dir, "route.json", route);
    let mut v = vec!["cost", map.to_str().expect("utf-8"), r.to_str().expect("utf-8")];
    v.extend(args);
    let out = acotc(&v);
    (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn a_run_route_scores_as_run_reports_it() {
    let run = json(&acotc(&["run", "maps/rooms50.json", "--json", "--seed", "3"]));
    let dir = tempfile::tempdir().expect("temp dir");
    let route = write(dir.path(), "run.json", &run["path"].to_string());
    let cost = json(&acotc(&["cost", "maps/rooms50.json", route.to_str().expect("utf-8"), "--json"]));
    for field in ["length", "effort", "fuzzy_weight", "paper_cost", "optimal_length", "gap_percent", "cost_ratio"] {
        let (a, b) = (f(&run[field]), f(&cost[field]));
        assert!((a - b).abs() < 1e-9, "{field}: run {a}, cost {b}");
    }
    assert_eq!(run["start"], cost["start"]);
    assert_eq!(run["target"], cost["target"]);
    assert!((f(&run["cost_reference"]["best_cost"]) - f(&cost["cost_reference"]["best_cost"])).abs() < 1e-9);
    // `run --json`'s whole output is a route file too.
    let whole = write(dir.path(), "whole.json", &run.to_string());
    let again = json(&acotc(&["cost", "maps/rooms50.json", whole.to_str().expect("utf-8"), "--json"]));
    assert_eq!(again["cost"], cost["cost"]);
}

#[test]
fn csv_json_and_stdin_give_the_same_numbers() {
    let dir = tempfile::tempdir().expect("temp dir");
    let map = small_map(dir.path());
    let m = map.to_str().expect("utf-8");
    let j = write(dir.path(), "r.json", "[[0,0],[1,1],[1,2],[2,3]]");
    let c = write(dir.path(), "r.csv", "x,y\n0,0\n1,1\n\n1,2\n2,3\n");
    let from_json = json(&acotc(&["cost", m, j.to_str().expect("utf-8"), "--json"]));
    let from_csv = json(&acotc(&["cost", m, c.to_str().expect("utf-8"), "--json", "--start", "0,0"]));
    let mut child = Command::new(common::EXE)
        .args(["cost", m, "-", "--json"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("starts");
    child.stdin.take().expect("piped").write_all(b"0,0\n1,1\n1,2\n2,3\n").expect("writes");
    let from_stdin = json(&child.wait_with_output().expect("ends"));
    assert!((f(&from_json["length"]) - (2.0 * 2f64.sqrt() + 1.0)).abs() < 1e-12);
    for v in [&from_csv, &from_stdin] {
        for field in ["length", "effort", "fuzzy_weight", "cost", "cost_ratio", "gap_percent"] {
            assert_eq!(v[field], from_json[field], "{field}");
        }
    }
    let text = acotc(&["cost", m, j.to_str().expect("utf-8")]);
    assert!(text.status.success());
    assert!(String::from_utf8_lossy(&text.stdout).contains("length 3.828"));
}

#[test]
fn each_kind_of_bad_route_is_refused_naming_the_step() {
    let dir = tempfile::tempdir().expect("temp dir");
    let map = small_map(dir.path());
    let cases: [(&str, &[&str], &str); 8] = [
        ("[[0,0],[2,2]]", &[], "step 1 (0,0) -> (2,2) jumps"),
        ("[[0,0],[1,0],[2,1]]", &[], "cell 2 (2,1) is blocked: it is an obstacle"),
        ("[[0,0],[-1,0]]", &[], "cell 1 (-1,0) is blocked: it is off the map"),
        ("[[1,0],[2,0],[3,1]]", &[], "step 2 (2,0) -> (3,1) cuts a corner: side cell (2,1)"),
        ("[[0,0],[1,0],[1,1],[0,0]]", &[], "cell 3 (0,0) repeats cell 0"),
        ("[[0,0],[1,1]]", &["--moves", "4"], "step 1 (0,0) -> (1,1) is diagonal"),
        ("[[0,0],[1,1]]", &["--start", "1,0"], "starts at (0,0), but the start is (1,0)"),
        ("[[0,0],[0,1]]", &["--radius", "1"], "the first cell (0,0) is blocked: the robot does not fit"),
    ];
    for (route, args, want) in cases {
        let (code, err) = refused(&map, route, args);
        assert_eq!(code, Some(2), "{route} {args:?}: {err}");
        assert!(err.contains(want), "{route} {args:?}: {err:?} lacks {want:?}");
        assert!(err.contains("route.json"), "names the file: {err}");
    }
    // Corner cutting is allowed under 8-corner.
    let r = write(dir.path(), "cut.json", "[[1,0],[2,0],[3,1]]");
    let ok = acotc(&["cost", map.to_str().expect("utf-8"), r.to_str().expect("utf-8"), "--moves", "8-corner"]);
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));
}

#[test]
fn a_bad_file_names_the_file_and_line() {
    let dir = tempfile::tempdir().expect("temp dir");
    let map = small_map(dir.path());
    let m = map.to_str().expect("utf-8");
    for (name, text, want) in [
        ("bad.csv", "x,y\n0,0\n1,one\n", "bad.csv line 3: 'one'"),
        ("bad.json", "[[0,0],\n[1]]", "bad.json line 2"),
        ("empty.csv", "x,y\n", "the route is empty"),
    ] {
        let r = write(dir.path(), name, text);
        let out = acotc(&["cost", m, r.to_str().expect("utf-8")]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(want), "{name}: {err:?} lacks {want:?}");
    }
    let out = acotc(&["cost", m, "no/such/route.json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no/such/route.json"));
}
