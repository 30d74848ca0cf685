//! Pure colonies and the ablation from the command line: `--pure` on the colony commands (the
//! label says whether helpers ran, and an override turns a pure colony into a hybrid), `compare
//! --ablation` (the ladder's rows, in order, with their figures and plot) and the learning
//! figures of `experiment` and `compare`.

use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;

mod common;
use common::EXE;

/// The ladder of `Params::ablation`, in its order.
const LADDER: [&str; 5] = ["ants alone", "+ straightening", "+ corridor search", "+ relinking", "+ backward ants"];

fn data(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name).to_string_lossy().into_owned()
}

/// Runs `acotc COMMAND MAZE --start 15,2 --target 1,27 MORE…` (a query of the maze with a
/// detour; batches on two threads).
fn on_maze(command: &str, more: &[&str]) -> Output {
    let jobs: &[&str] = if command == "run" { &[] } else { &["--jobs", "2"] };
    Command::new(EXE)
        .arg(command)
        .arg(data("maze-32-32-2.map"))
        .args(["--start", "15,2", "--target", "1,27"])
        .args(jobs)
        .args(more)
        .output()
        .expect("the binary runs")
}

fn json(o: &Output) -> Value {
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("one JSON object")
}

/// An improvement, where one is given: below 1 (a route has a length), at least 0 when routes
/// are ranked by length first.
fn check_improvement(v: &Value, length_first: bool) {
    let Some(i) = v["improvement"].as_f64() else { panic!("no improvement in {v}") };
    assert!(i < 1.0 && (!length_first || i >= 0.0), "improvement {i}");
}

/// An epoch count from 1, or null.
fn check_epochs(v: &Value, most: f64) {
    let e = &v["epochs_to_within_1pct"];
    assert!(e.is_null() || e.as_f64().is_some_and(|e| (1.0..=most).contains(&e)), "epochs_to_within_1pct {e}");
}

/// The epoch budget of a `params` object.
fn epochs(params: &Value) -> f64 {
    params["epochs"].as_f64().expect("an epoch budget")
}

#[test]
fn run_pure_is_the_ants_alone_and_says_so() {
    let v = json(&on_maze("run", &["--pure", "--objective", "length", "--json"]));
    assert_eq!(v["pure"], true);
    assert_eq!(v["label"], "MMAS (pure)");
    assert_eq!(v["helper_calls"]["region_searches"], 0);
    assert_eq!(v["helper_calls"]["route_rewrites"], 0);
    let p = &v["params"];
    assert_eq!(
        (p["local_search"].as_u64(), &p["relink"], &p["bidirectional"], &p["smooth"]),
        (Some(0), &Value::Bool(false), &Value::Bool(false), &Value::Bool(false))
    );
    check_improvement(&v, true);
    check_epochs(&v, v["epochs_run"].as_f64().expect("epochs run"));
}

#[test]
fn an_override_makes_a_pure_colony_a_hybrid_and_its_label_says_so() {
    let v = json(&on_maze("run", &["--pure", "--local-search", "3", "--json"]));
    assert_eq!(v["pure"], false);
    assert_eq!(v["label"], "MMAS + corridor search");
    assert!(v["helper_calls"]["region_searches"].as_u64().is_some_and(|n| n > 0), "{}", v["helper_calls"]);
    // The recommended settings are a hybrid, named with every helper.
    let r = json(&on_maze("run", &["--json"]));
    assert_eq!(r["pure"], false);
    assert_eq!(r["label"], "MMAS + corridor search + relinking + backward ants");
    // A preset is the paper's colony, pure; --pure keeps it so.
    let p = json(&on_maze("run", &["--preset", "exp3b", "--pure", "--json"]));
    assert_eq!((p["label"].as_str(), p["params"]["epochs"].as_u64()), (Some("SACOdm (pure)"), Some(15)));
    // The text names the colony too.
    let t = on_maze("run", &["--pure", "--algo", "acs"]);
    assert!(String::from_utf8_lossy(&t.stdout).starts_with("ACS (pure) on maze-32-32-2"));
}

#[test]
fn compare_ablation_gives_the_ladders_rows_in_order_with_their_figures() {
    let dir = std::env::temp_dir().join(format!("acotc-ablation-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let png = dir.join("ablation.png");
    let png_arg = png.to_string_lossy().into_owned();
    let v = json(&on_maze("compare", &["--ablation", "--algos", "mmas", "--runs", "2", "--json", "--plot", &png_arg]));
    assert_eq!(v["kind"], "ablation");
    let rows = v["ablation"].as_array().expect("ablation rows");
    assert_eq!(rows.iter().map(|r| r["row"].as_str().unwrap_or("?")).collect::<Vec<_>>(), LADDER);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!((r["algorithm"].as_str(), r["runs"].as_u64()), (Some("mmas"), Some(2)), "{}", r["row"]);
        for f in
            ["success", "mean_ratio", "worst_ratio", "mean_cost_ratio", "worst_cost_ratio", "mean_ms", "epochs_to_best"]
        {
            assert!(r[f].is_number(), "{}: {f} = {}", r["row"], r[f]);
        }
        assert!(r["mean_ratio"].as_f64() <= r["worst_ratio"].as_f64());
        assert!(r["reached_within_1pct"].as_u64().is_some_and(|n| n <= 2));
        check_improvement(r, false);
        check_epochs(r, epochs(&v["params"][i]));
    }
    assert_eq!((&rows[0]["pure"], rows[0]["label"].as_str()), (&Value::Bool(true), Some("MMAS (pure)")));
    assert_eq!(rows[1]["label"], "MMAS + straightening");
    assert_eq!(rows[4]["label"], "MMAS + corridor search + relinking + backward ants");
    // The last row is the recommended hybrid: the parameters `run` uses without options.
    let run = json(&on_maze("run", &["--json"]));
    assert_eq!(v["params"][4], run["params"]);
    let bytes = std::fs::read(&png).expect("the plot was written");
    assert!(bytes.starts_with(b"\x89PNG"), "a PNG");
    let _ = std::fs::remove_dir_all(&dir);
    // The text table: a heading per algorithm and one line per row.
    let t = on_maze("compare", &["--ablation", "--algos", "saco", "--runs", "1"]);
    let text = String::from_utf8_lossy(&t.stdout);
    assert!(text.contains("SACO (pure) → SACO + corridor search + relinking + backward ants"), "{text}");
    assert!(LADDER.iter().all(|r| text.contains(r)), "{text}");
}

#[test]
fn compare_ablation_refuses_what_it_cannot_do() {
    for extra in [["--pure", ""], ["--shard", "0/2"]] {
        let args: Vec<&str> =
            ["--ablation", "--runs", "1"].into_iter().chain(extra.into_iter().filter(|a| !a.is_empty())).collect();
        let o = on_maze("compare", &args);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", String::from_utf8_lossy(&o.stderr));
    }
}

#[test]
fn compare_pure_runs_each_algorithm_alone_and_shows_the_learning() {
    let v = json(&on_maze("compare", &["--pure", "--runs", "2", "--json"]));
    let labels: Vec<&str> =
        v["algorithms"].as_array().expect("rows").iter().map(|a| a["label"].as_str().unwrap_or("?")).collect();
    assert_eq!(labels, ["SACO (pure)", "SACOdm (pure)", "MMAS (pure)", "ACS (pure)"]);
    for (i, a) in v["algorithms"].as_array().expect("rows").iter().enumerate() {
        assert_eq!(a["pure"], true);
        check_improvement(a, false);
        check_epochs(a, epochs(&v["params"][i]));
        for r in a["run_rows"].as_array().expect("runs") {
            check_improvement(r, false);
            check_epochs(r, r["epochs_run"].as_f64().expect("epochs run"));
        }
    }
    let t = on_maze("compare", &["--pure", "--runs", "1", "--algos", "mmas"]);
    let text = String::from_utf8_lossy(&t.stdout);
    assert!(text.contains("MMAS (pure)") && text.contains("improve") && text.contains("1% epoch"), "{text}");
}

#[test]
fn experiment_shows_the_learning_figures() {
    let v = json(&on_maze("experiment", &["--pure", "--runs", "3", "--objective", "length", "--json"]));
    assert_eq!((v["label"].as_str(), &v["pure"]), (Some("MMAS (pure)"), &Value::Bool(true)));
    let s = &v["summary"];
    check_improvement(s, true);
    check_epochs(s, epochs(&v["params"]));
    let reached = v["runs"].as_array().expect("runs").iter().filter(|r| !r["epochs_to_within_1pct"].is_null()).count();
    assert_eq!(s["reached_within_1pct"].as_u64(), Some(reached as u64));
    for r in v["runs"].as_array().expect("runs") {
        check_improvement(r, true);
    }
    let t = on_maze("experiment", &["--runs", "2"]);
    let text = String::from_utf8_lossy(&t.stdout);
    assert!(text.starts_with("MMAS + corridor search + relinking + backward ants on maze-32-32-2"), "{text}");
    assert!(text.contains("learning: the route"), "{text}");
}

#[test]
fn scen_names_the_colony() {
    let o = Command::new(EXE)
        .args(["scen", &data("maze-32-32-2-random-1.scen"), "--map", &data("maze-32-32-2.map")])
        .args(["--algo", "sacodm", "--pure", "--limit", "2", "--json", "--quiet"])
        .output()
        .expect("the binary runs");
    let v = json(&o);
    assert_eq!((v["label"].as_str(), &v["pure"]), (Some("SACOdm (pure)"), &Value::Bool(true)));
    assert_eq!(v["params"]["local_search"], 0);
}
