//! Parallel batches: the same results for any number of jobs, shards that merge to the
//! whole, runs in index order and a cancel that keeps the finished runs.

use std::path::Path;
use std::process::Output;
use std::sync::atomic::{AtomicUsize, Ordering};

use acotc::aco::{Params, Preset};
use acotc::experiment::{self, RunSummary};
use acotc::map::GridMap;
use serde_json::Value;

mod common;
use common::acotc;

fn data(rel: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(rel).to_string_lossy().into_owned()
}

fn json(out: &Output) -> Value {
    assert!(out.status.success(), "exit {:?}: {}", out.status, String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

/// A run without its wall time, which is the one thing that may differ between job counts.
fn timeless(r: &RunSummary) -> RunSummary {
    RunSummary { elapsed_ms: 0.0, ..r.clone() }
}

fn walled_map() -> GridMap {
    let mut m = GridMap::new(24, 24).expect("size");
    for y in 0..18 {
        m.set_obstacle((12, y), true);
    }
    m.set_start((2, 2));
    m.set_target((21, 3));
    m
}

#[test]
fn one_job_and_two_jobs_give_the_same_experiment() {
    let map = walled_map();
    let params = Params { epochs: 15, ..Preset::Exp2.params() };
    let one = experiment::run_experiment_jobs(&map, &params, 5, 8, 1, &mut ()).expect("runs");
    let two = experiment::run_experiment_jobs(&map, &params, 5, 8, 2, &mut ()).expect("runs");
    assert_eq!(one.runs.len(), 8);
    assert_eq!(one.runs.iter().map(|r| r.seed).collect::<Vec<_>>(), (5..13).collect::<Vec<_>>());
    assert_eq!(one.runs.iter().map(timeless).collect::<Vec<_>>(), two.runs.iter().map(timeless).collect::<Vec<_>>());
    assert_eq!(
        (one.summary.cost, one.summary.length, one.summary.optimum_found),
        (two.summary.cost, two.summary.length, two.summary.optimum_found)
    );
}

#[test]
fn batch_returns_results_in_index_order_and_reports_each() {
    let mut seen = Vec::new();
    let out = experiment::batch(20, 3, |i, _| i * i, |i, r| seen.push((i, *r)), || false);
    assert_eq!(out, (0..20).map(|i| Some(i * i)).collect::<Vec<_>>());
    seen.sort_unstable();
    assert_eq!(seen, (0..20).map(|i| (i, i * i)).collect::<Vec<_>>());
}

#[test]
fn a_cancelled_batch_keeps_the_finished_runs_and_starts_no_more() {
    let started = AtomicUsize::new(0);
    let finished = std::cell::Cell::new(0);
    let out = experiment::batch(
        50,
        1,
        |i, _| {
            started.fetch_add(1, Ordering::Relaxed);
            // Slow enough that the cancel lands long before the fiftieth run.
            std::thread::sleep(std::time::Duration::from_millis(20));
            i
        },
        |_, _| finished.set(finished.get() + 1),
        || finished.get() >= 3,
    );
    let kept: Vec<usize> = out.iter().flatten().copied().collect();
    assert!(kept.len() >= 3 && kept.len() < 50, "kept {} runs", kept.len());
    assert_eq!(kept, (0..kept.len()).collect::<Vec<_>>(), "one job runs in index order");
    assert_eq!(started.load(Ordering::Relaxed), kept.len());
}

#[test]
fn experiment_jobs_flag_gives_identical_runs_and_writes_csv() {
    let map = data("maze-32-32-2.map");
    let csv = tempfile::NamedTempFile::new().expect("temp file");
    let csv_path = csv.path().to_string_lossy().into_owned();
    let args = ["experiment", &map, "--start", "15,2", "--target", "1,27", "--runs", "4", "--json"];
    let mut one: Vec<&str> = args.to_vec();
    one.extend(["--jobs", "1", "--csv", &csv_path]);
    let mut two: Vec<&str> = args.to_vec();
    two.extend(["--jobs", "2"]);
    let (a, b) = (json(&acotc(&one)), json(&acotc(&two)));
    let rows = |v: &Value| {
        v["runs"]
            .as_array()
            .expect("runs")
            .iter()
            .map(|r| (r["seed"].clone(), r["length"].clone(), r["cost"].clone()))
            .collect::<Vec<_>>()
    };
    assert_eq!(rows(&a).len(), 4);
    assert_eq!(rows(&a), rows(&b));
    let text = std::fs::read_to_string(csv.path()).expect("csv written");
    assert!(text.starts_with("algorithm,seed,cost,length,"), "{text}");
    assert_eq!(text.lines().count(), 5, "a header and one line per run: {text}");
}

#[test]
fn scen_shards_merge_to_the_whole() {
    let (scen, map) = (data("maze-32-32-2-random-1.scen"), data("maze-32-32-2.map"));
    let dir = tempfile::tempdir().expect("temp dir");
    let base = ["scen", &scen, "--map", &map, "--limit", "25", "--json", "--quiet"];
    let whole = json(&acotc(&base));
    let mut files = Vec::new();
    for k in ["0/3", "1/3", "2/3"] {
        let mut args = base.to_vec();
        args.extend(["--shard", k, "--jobs", "2"]);
        let out = acotc(&args);
        let part = json(&out);
        assert!(part["scenarios"].as_u64().expect("count") < 25);
        let f = dir.path().join(format!("shard{}.json", &k[..1]));
        std::fs::write(&f, &out.stdout).expect("write");
        files.push(f.to_string_lossy().into_owned());
    }
    let mut args = vec!["merge", "--json"];
    args.extend(files.iter().map(String::as_str));
    let merged = json(&acotc(&args));
    for key in [
        "scenarios",
        "answered",
        "mismatches",
        "success_rate",
        "mean_ratio",
        "max_ratio",
        "buckets",
        "failures",
        "file",
        "algorithm",
    ] {
        assert_eq!(merged[key], whole[key], "{key}");
    }
    let lengths = |v: &Value| {
        v["queries"]
            .as_array()
            .expect("queries")
            .iter()
            .map(|q| (q["line"].clone(), q["length"].clone()))
            .collect::<Vec<_>>()
    };
    assert_eq!(lengths(&merged), lengths(&whole));

    // A shard missing or given twice is an error naming it.
    let out = acotc(&["merge", &files[0], &files[1]]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("shard 2/3 is missing"));
    let out = acotc(&["merge", &files[0], &files[0], &files[2]]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("given twice"));
}

#[test]
fn bad_shard_and_jobs_are_refused() {
    let (scen, map) = (data("maze-32-32-2-random-1.scen"), data("maze-32-32-2.map"));
    for (flag, value) in [("--shard", "2/2"), ("--shard", "1"), ("--shard", "0/0"), ("--jobs", "0")] {
        let out = acotc(&["scen", &scen, "--map", &map, flag, value]);
        assert_eq!(out.status.code(), Some(2), "{flag} {value}");
        assert!(String::from_utf8_lossy(&out.stderr).contains(value), "{flag} {value}");
    }
}
