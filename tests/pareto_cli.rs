//! `acotc pareto`, `optimal --objective fuzzy` and the best cost beside the colony's routes in
//! `run`, `experiment`, `compare` and `scen`, through the real binary.

mod common;
use common::acotc;

use std::path::Path;
use std::process::Output;

use acotc::fuzzy::{self, PathCost};
use acotc::map::{self, GridMap};
use serde_json::Value;

const MAZE: &str = "tests/data/maze-32-32-2.map";
const ENDS: [&str; 4] = ["--start", "15,2", "--target", "1,27"];

/// `acotc SUB MAZE --start 15,2 --target 1,27 ARGS…`.
fn on_maze(sub: &str, args: &[&str]) -> Output {
    let mut v = vec![sub, MAZE];
    v.extend(ENDS);
    v.extend(args);
    acotc(&v)
}

fn json(out: &Output) -> Value {
    assert!(out.status.success(), "exit {:?}: {}", out.status.code(), String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("stdout is JSON ({e}): {}", String::from_utf8_lossy(&out.stdout)))
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is a number"))
}

fn maze() -> GridMap {
    map::formats::load(Path::new(env!("CARGO_MANIFEST_DIR")).join(MAZE).as_path()).expect("the maze loads")
}

fn cells(v: &Value) -> Vec<(i32, i32)> {
    serde_json::from_value(v.clone()).expect("a path of [x, y] cells")
}

/// Checks the route against the map by its own reading of the moves: from start to target,
/// 8-neighbour steps onto free cells, a diagonal only between two free side cells.
fn assert_valid(m: &GridMap, path: &[(i32, i32)], from: (i32, i32), to: (i32, i32)) {
    let free = |(x, y): (i32, i32)| {
        x >= 0 && y >= 0 && (x as usize) < m.width() && (y as usize) < m.height() && !m.is_obstacle((x, y))
    };
    assert_eq!(path.first(), Some(&from));
    assert_eq!(path.last(), Some(&to));
    assert!(path.iter().all(|&c| free(c)), "a cell of the route is blocked");
    for w in path.windows(2) {
        let (dx, dy) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
        assert!(dx.abs() <= 1 && dy.abs() <= 1 && (dx, dy) != (0, 0), "{:?} → {:?} is no move", w[0], w[1]);
        if dx != 0 && dy != 0 {
            assert!(
                free((w[0].0 + dx, w[0].1)) && free((w[0].0, w[0].1 + dy)),
                "{:?} → {:?} cuts a corner",
                w[0],
                w[1]
            );
        }
    }
}

#[test]
fn the_front_is_monotone_valid_and_its_best_cost_is_its_least() {
    let v = json(&on_maze("pareto", &["--json"]));
    let m = maze();
    let d0 = map::distance((15, 2), (1, 27));
    let pc = PathCost::paper(0.75);
    let front = v["front"].as_array().expect("a front");
    assert!(!front.is_empty());
    for w in front.windows(2) {
        assert!(f(&w[0]["length"]) < f(&w[1]["length"]), "lengths strictly increase");
        assert!(f(&w[0]["effort"]) > f(&w[1]["effort"]), "efforts strictly decrease");
    }
    let mut least = f64::INFINITY;
    for p in front {
        let path = cells(&p["path"]);
        assert_valid(&m, &path, (15, 2), (1, 27));
        assert!((map::route_length(&path) - f(&p["length"])).abs() < 1e-9);
        assert!((fuzzy::effort(&path) - f(&p["effort"])).abs() < 1e-9);
        let c = pc.evaluate(&path, d0);
        assert!((c.length + c.fuzzy_weight - f(&p["cost"])).abs() < 1e-9);
        least = least.min(f(&p["cost"]));
    }
    let (best, bound) = (f(&v["best_cost"]), f(&v["lower_bound"]));
    assert!((best - least).abs() < 1e-12, "best cost {best} is the least over the front {least}");
    assert!(bound <= best);
    assert_eq!(v["exact"].as_bool(), Some(best - bound <= 1e-6 * best));
    let b = cells(&v["best"]["path"]);
    assert_valid(&m, &b, (15, 2), (1, 27));
    assert!((pc.evaluate(&b, d0).cost - best).abs() < 1e-9);
    for key in ["map", "start", "target", "radius", "k", "labels", "elapsed_ms"] {
        assert!(v.get(key).is_some(), "no {key}");
    }
    assert_eq!(v["start"], serde_json::json!([15, 2]));
    assert_eq!(f(&v["k"]), 0.75);

    // The text shows the same table and figures.
    let out = on_maze("pareto", &[]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(text.contains(&format!("best cost Y {best:.4}")), "{text}");
    assert!(text.contains("lower bound Z") && text.contains("labels"), "{text}");
    let row = |l: &str| {
        let t: Vec<&str> = l.trim_start().trim_start_matches('*').split_whitespace().collect();
        t.len() == 5 && t.iter().all(|x| x.parse::<f64>().is_ok())
    };
    assert_eq!(text.lines().filter(|l| row(l)).count(), front.len(), "one row per route: {text}");
    assert_eq!(text.lines().filter(|l| row(l) && l.trim_start().starts_with('*')).count(), 1, "the best marked");
}

#[test]
fn a_larger_k_changes_the_cost_not_the_front() {
    let (a, b) = (json(&on_maze("pareto", &["--json"])), json(&on_maze("pareto", &["--json", "--k", "0.2"])));
    let lengths =
        |v: &Value| v["front"].as_array().expect("front").iter().map(|p| p["length"].clone()).collect::<Vec<_>>();
    assert_eq!(lengths(&a), lengths(&b));
    assert_eq!(f(&b["k"]), 0.2);
    assert_ne!(a["best_cost"], b["best_cost"]);
}

#[test]
fn run_reports_the_cost_beside_the_best_cost() {
    let v = json(&on_maze("run", &["--preset", "exp3b", "--json"]));
    let r = &v["cost_reference"];
    for key in ["best_cost", "lower_bound", "exact", "length", "effort"] {
        assert!(r.get(key).is_some(), "cost_reference lacks {key}: {r}");
    }
    assert!(v.get("optimal_cost").is_none() && v.get("optimal_effort").is_none(), "renamed");
    assert!(f(&v["shortest_route_cost"]) > 0.0 && f(&v["shortest_route_effort"]) >= 0.0);
    let (ratio, best, bound) = (f(&v["cost_ratio"]), f(&r["best_cost"]), f(&r["lower_bound"]));
    assert!(ratio >= bound / best - 1e-9, "ratio {ratio} below the bound's {}", bound / best);
    assert!((ratio * best - f(&v["length"]) - f(&v["fuzzy_weight"])).abs() < 1e-9);
    assert!((f(&v["cost_gap_percent"]) - 100.0 * (ratio - 1.0)).abs() < 1e-9);
    assert!(f(&v["reference_ms"]) >= 0.0);
    assert!(v["cost_reference_error"].is_null());
    // The best cost is the same as pareto's, and no route is cheaper than its bound.
    let p = json(&on_maze("pareto", &["--json"]));
    assert_eq!(p["best_cost"], r["best_cost"]);
    assert!(f(&v["cost"]) >= f(&p["lower_bound"]) - 1e-9);

    let out = on_maze("run", &["--preset", "exp3b"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("best cost Y") && text.contains("cost gap"), "{text}");
    assert!(text.contains("a shortest route's effort"), "{text}");
}

#[test]
fn no_route_of_a_shipped_map_costs_less_than_the_bound() {
    for m in ["maps/cluttered50.json", "maps/random50.json", "maps/trap50.json", "maps/rooms50_wide.json"] {
        for preset in ["exp3b", "exp3c"] {
            let v = json(&acotc(&["run", m, "--preset", preset, "--json"]));
            let r = &v["cost_reference"];
            let (cost, best, bound) =
                (f(&v["length"]) + f(&v["fuzzy_weight"]), f(&r["best_cost"]), f(&r["lower_bound"]));
            assert!(bound <= best && cost >= bound - 1e-9, "{m} {preset}: {cost} below the bound {bound}");
            assert!((f(&v["cost_ratio"]) - cost / best).abs() < 1e-12, "{m} {preset}");
        }
    }
}

#[test]
fn a_tight_label_budget_is_a_clear_error_or_a_missing_reference() {
    for args in [vec!["pareto", "--max-labels", "10"], vec!["optimal", "--objective", "fuzzy", "--max-labels", "10"]] {
        let out = on_maze(args[0], &args[1..]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains("label budget") && err.contains("--max-labels"), "{err}");
        assert!(!err.contains("panicked"), "{err}");
        assert!(out.stdout.is_empty());
    }
    // A run carries on without the best cost.
    let v = json(&on_maze("run", &["--max-labels", "10", "--json"]));
    assert!(v["cost_reference"].is_null() && v["cost_ratio"].is_null());
    assert!(v["cost_reference_error"].as_str().expect("why").contains("label budget"));
    let out = on_maze("run", &["--max-labels", "10"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("best cost: not computed"));
    // Bad values are refused before anything runs.
    for (flag, value) in [("--max-labels", "0"), ("--k", "2"), ("--colony-runs", "1001"), ("--max-labels", "x")] {
        let out = on_maze("pareto", &[flag, value]);
        assert_eq!(out.status.code(), Some(2), "{flag} {value}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("accepted"), "{flag} {value}");
    }
    let out = acotc(&["pareto", "maps/unreachable50.json"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no route exists"));
}

#[test]
fn optimal_by_the_fuzzy_objective() {
    let v = json(&on_maze("optimal", &["--objective", "fuzzy", "--json"]));
    for key in
        ["best_cost", "lower_bound", "exact", "length", "effort", "fuzzy_weight", "path", "front_size", "elapsed_ms"]
    {
        assert!(v.get(key).is_some(), "no {key}");
    }
    let path = cells(&v["path"]);
    assert_valid(&maze(), &path, (15, 2), (1, 27));
    assert!((map::route_length(&path) - f(&v["length"])).abs() < 1e-9);
    assert!(f(&v["lower_bound"]) <= f(&v["best_cost"]));
    assert!((f(&v["length"]) + f(&v["fuzzy_weight"]) - f(&v["best_cost"])).abs() < 1e-9);
    assert_eq!(v["best_cost"], json(&on_maze("pareto", &["--json"]))["best_cost"]);
    // The default objective is still the shortest route.
    let s = json(&on_maze("optimal", &["--json"]));
    assert!((f(&s["length"]) - 64.31370850).abs() < 1e-6);
    assert!(f(&s["length"]) <= f(&v["length"]) + 1e-9);
    let out = on_maze("optimal", &["--objective", "fuzzy"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("least-cost route") && text.contains("Pareto routes"), "{text}");
}

#[test]
fn the_plot_is_a_png_and_the_colony_is_beside_the_front() {
    let dir = tempfile::tempdir().expect("tmp");
    let png = dir.path().join("front.png");
    let v = json(&acotc(&[
        "pareto",
        "maps/rooms50.json",
        "--json",
        "--plot",
        &png.to_string_lossy(),
        "--colony-runs",
        "2",
    ]));
    let bytes = std::fs::read(&png).expect("the plot is written");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let colony = v["colony"].as_array().expect("colony");
    assert_eq!(colony.len(), 2);
    let (best, bound) = (f(&v["best_cost"]), f(&v["lower_bound"]));
    for c in colony {
        assert!(f(&c["cost"]) >= bound - 1e-9);
        assert!((f(&c["cost_ratio"]) - f(&c["cost"]) / best).abs() < 1e-12);
    }
    let out = acotc(&["pareto", "maps/rooms50.json", "--plot", "/nonexistent-dir/x.png"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("x.png"));
}

#[test]
fn experiment_and_compare_carry_cost_ratios() {
    let dir = tempfile::tempdir().expect("tmp");
    let csv = dir.path().join("e.csv");
    let v = json(&on_maze("experiment", &["--runs", "3", "--json", "--quiet", "--csv", &csv.to_string_lossy()]));
    let s = &v["summary"];
    let best = &s["cost_reference"];
    let floor = f(&best["lower_bound"]) / f(&best["best_cost"]);
    let ratios: Vec<f64> = v["runs"].as_array().expect("runs").iter().map(|r| f(&r["cost_ratio"])).collect();
    assert_eq!(ratios.len(), 3);
    assert!(ratios.iter().all(|&r| r >= floor - 1e-9));
    assert!((f(&s["mean_cost_ratio"]) - ratios.iter().sum::<f64>() / 3.0).abs() < 1e-12);
    assert_eq!(f(&s["worst_cost_ratio"]), ratios.iter().copied().fold(f64::MIN, f64::max));
    let text = std::fs::read_to_string(&csv).expect("csv");
    assert!(text.lines().next().expect("header").ends_with(",cost_ratio,moves"), "{text}");

    let csv = dir.path().join("c.csv");
    let v = json(&on_maze(
        "compare",
        &["--algos", "saco,mmas", "--runs", "2", "--json", "--quiet", "--csv", &csv.to_string_lossy()],
    ));
    assert!(v["cost_reference"]["best_cost"].is_number());
    for a in v["algorithms"].as_array().expect("algorithms") {
        assert!(f(&a["mean_cost_ratio"]) >= floor - 1e-9 && f(&a["worst_cost_ratio"]) >= f(&a["mean_cost_ratio"]));
        assert!(a["run_rows"].as_array().expect("rows").iter().all(|r| r["cost_ratio"].is_number()));
    }
    assert!(
        std::fs::read_to_string(&csv)
            .expect("csv")
            .starts_with("algorithm,label,row,run,seed,length,cost,ratio,cost_ratio,")
    );
    let out = on_maze("compare", &["--algos", "saco", "--runs", "1", "--quiet"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("mean cost"));
    // Without the reference, the ratios are left out.
    let v = json(&on_maze("compare", &["--algos", "saco", "--runs", "1", "--json", "--quiet", "--max-labels", "0"]));
    assert!(v["cost_reference"].is_null() && v["cost_reference_error"].is_null());
    assert!(v["algorithms"][0]["mean_cost_ratio"].is_null());
}

#[test]
fn scen_gives_each_query_a_cost_ratio_and_merge_keeps_them() {
    let dir = tempfile::tempdir().expect("tmp");
    let base = [
        "scen",
        "tests/data/maze-32-32-2-random-1.scen",
        "--map",
        MAZE,
        "--algo",
        "sacodm",
        "--limit",
        "6",
        "--json",
        "--quiet",
    ];
    let whole = json(&acotc(&base));
    let queries = whole["queries"].as_array().expect("queries");
    assert!(queries.iter().all(|q| q["cost_ratio"].is_number() && q["best_cost"].is_number()));
    assert_eq!(whole["cost_references"], 6);
    assert_eq!(whole["without_cost_reference"], 0);
    assert!(f(&whole["worst_cost_ratio"]) >= f(&whole["mean_cost_ratio"]));
    let mut files = Vec::new();
    for k in ["0/2", "1/2"] {
        let mut args = base.to_vec();
        args.extend(["--shard", k]);
        let out = acotc(&args);
        let p = dir.path().join(format!("s{}.json", &k[..1]));
        std::fs::write(&p, &out.stdout).expect("write");
        files.push(p.to_string_lossy().into_owned());
    }
    let merged = json(&acotc(&["merge", "--json", &files[0], &files[1]]));
    for key in ["mean_cost_ratio", "worst_cost_ratio", "cost_references", "without_cost_reference"] {
        assert_eq!(merged[key], whole[key], "{key}");
    }
    // Past the label budget a query has no cost ratio, and the summary counts it.
    let mut args = base.to_vec();
    args.extend(["--max-labels", "10"]);
    let v = json(&acotc(&args));
    assert!(v["mean_cost_ratio"].is_null());
    let lacking = v["queries"].as_array().expect("queries").iter().filter(|q| q["reference_error"].is_string()).count();
    assert_eq!(v["without_cost_reference"].as_u64(), Some(lacking as u64));
    assert!(lacking >= 5, "{lacking}");
}
