//! `acotc compare` and the core `compare` API: algorithms side by side on one map.

use std::path::Path;

use acotc::aco::{Algorithm, Params, Preset};
use acotc::compare::{self, CompareOptions, CompareRun};
use acotc::map::GridMap;
use serde_json::Value;

mod common;
use common::acotc;

fn maze() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/maze-32-32-2.map").to_string_lossy().into_owned()
}

fn options(jobs: usize, shard: (usize, usize)) -> CompareOptions {
    CompareOptions {
        algorithms: vec![Algorithm::Saco, Algorithm::Sacodm],
        params: vec![Params { epochs: 12, ..Preset::Exp2.params() }],
        runs: 5,
        seed: 3,
        jobs,
        shard,
    }
}

fn map() -> GridMap {
    let mut m = GridMap::new(20, 20).expect("size");
    for x in 4..20 {
        m.set_obstacle((x, 10), true);
    }
    m.set_start((18, 2));
    m.set_target((18, 17));
    m
}

fn timeless(rows: &[CompareRun]) -> Vec<CompareRun> {
    rows.iter().map(|r| CompareRun { elapsed_ms: 0.0, ..r.clone() }).collect()
}

#[test]
fn compare_gives_the_same_runs_for_any_jobs_and_reports_each() {
    let m = map();
    let mut reported = 0;
    let one = compare::compare(
        &m,
        &options(1, (0, 1)),
        |_, total, _, _| {
            reported += 1;
            assert_eq!(total, 10);
        },
        || false,
    )
    .expect("runs");
    let two = compare::compare(&m, &options(2, (0, 1)), |_, _, _, _| {}, || false).expect("runs");
    assert_eq!(reported, 10);
    assert_eq!(one.algorithms.len(), 2);
    for (a, b) in one.algorithms.iter().zip(&two.algorithms) {
        assert_eq!(a.runs, 5);
        assert_eq!(a.run_rows.iter().map(|r| r.seed).collect::<Vec<_>>(), vec![3, 4, 5, 6, 7]);
        assert_eq!(timeless(&a.run_rows), timeless(&b.run_rows));
        assert_eq!(
            (a.mean_ratio, a.worst_ratio, &a.mean_best_so_far),
            (b.mean_ratio, b.worst_ratio, &b.mean_best_so_far)
        );
        assert!(a.worst_ratio.expect("routes") >= 1.0 - 1e-9);
        // After the last epoch every successful run holds its best cost.
        let costs: Vec<f64> = a.run_rows.iter().filter_map(|r| r.cost).collect();
        let last = a.mean_best_so_far.last().copied().flatten().expect("a curve");
        assert!((last - costs.iter().sum::<f64>() / costs.len() as f64).abs() < 1e-9);
    }
}

#[test]
fn compare_shards_summarise_to_the_whole() {
    let m = map();
    let whole = compare::compare(&m, &options(2, (0, 1)), |_, _, _, _| {}, || false).expect("runs");
    let parts: Vec<_> =
        (0..2).map(|k| compare::compare(&m, &options(1, (k, 2)), |_, _, _, _| {}, || false).expect("runs")).collect();
    assert_eq!(parts[0].algorithms[0].runs, 3);
    assert_eq!(parts[1].algorithms[0].runs, 2);
    for (i, w) in whole.algorithms.iter().enumerate() {
        let rows = parts.iter().flat_map(|p| p.algorithms[i].run_rows.clone()).collect();
        let merged = compare::summarise(&w.algorithm, rows);
        assert_eq!(timeless(&merged.run_rows), timeless(&w.run_rows));
        assert_eq!(
            (merged.success, merged.mean_ratio, merged.epochs_to_best),
            (w.success, w.mean_ratio, w.epochs_to_best)
        );
        assert_eq!(merged.mean_best_so_far, w.mean_best_so_far);
    }
}

#[test]
fn cli_compare_json_csv_plot_and_merge() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (csv, png) = (dir.path().join("c.csv"), dir.path().join("c.png"));
    let (csv_s, png_s) = (csv.to_string_lossy().into_owned(), png.to_string_lossy().into_owned());
    let m = maze();
    let base = ["compare", &m, "--start", "15,2", "--target", "1,27", "--runs", "3", "--json", "--quiet"];
    let mut args = base.to_vec();
    args.extend(["--algos", "saco,sacodm,mmas,acs", "--csv", &csv_s, "--plot", &png_s]);
    let out = acotc(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let algos = v["algorithms"].as_array().expect("algorithms");
    assert_eq!(
        algos.iter().map(|a| a["algorithm"].as_str().expect("name")).collect::<Vec<_>>(),
        ["saco", "sacodm", "mmas", "acs"]
    );
    for a in algos {
        for key in ["algorithm", "runs", "success", "mean_ratio", "worst_ratio", "mean_ms", "epochs_to_best"] {
            assert!(a.get(key).is_some(), "{key} in {a}");
        }
        assert_eq!(a["runs"], 3);
    }
    assert_eq!(std::fs::read_to_string(&csv).expect("csv").lines().count(), 1 + 4 * 3);
    assert_eq!(&std::fs::read(&png).expect("png")[..8], b"\x89PNG\r\n\x1a\n");

    // Two shards merge to the whole run's statistics.
    let mut files = Vec::new();
    for k in ["0/2", "1/2"] {
        let mut a = base.to_vec();
        a.extend(["--algos", "saco,acs", "--shard", k]);
        let o = acotc(&a);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let f = dir.path().join(format!("s{}.json", &k[..1]));
        std::fs::write(&f, &o.stdout).expect("write");
        files.push(f.to_string_lossy().into_owned());
    }
    let merged = acotc(&["merge", &files[0], &files[1], "--json"]);
    assert!(merged.status.success(), "{}", String::from_utf8_lossy(&merged.stderr));
    let mv: Value = serde_json::from_slice(&merged.stdout).expect("JSON");
    let pick = |v: &Value, name: &str| {
        v["algorithms"].as_array().expect("list").iter().find(|a| a["algorithm"] == name).cloned().expect("algorithm")
    };
    for name in ["saco", "acs"] {
        let (w, m) = (pick(&v, name), pick(&mv, name));
        for key in ["runs", "success", "mean_ratio", "worst_ratio", "epochs_to_best", "mean_best_so_far"] {
            assert_eq!(w[key], m[key], "{name} {key}");
        }
    }
}

#[test]
fn cli_compare_refuses_bad_input() {
    let m = maze();
    let out = acotc(&["compare", &m, "--start", "15,2", "--target", "1,27", "--algos", "saco,nope"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("nope"));
    let out = acotc(&["compare", &m, "--start", "15,2", "--target", "1,27", "--runs", "0"]);
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(e.contains("--runs") && e.contains("[1, 100000]"), "{e}");
}
