//! The parameter file: round trip, strict reading (unknown fields and bad values name
//! the file and the field), and `--params FILE` on the commands that plan.

use std::path::Path;

use acotc::aco::{Algorithm, Params};
use acotc::params_file::{ParamsFile, Provenance, SplitFigures};

mod common;
use common::acotc;

fn tuned() -> Params {
    Params {
        algorithm: Algorithm::Acs,
        ants: 7,
        epochs: 23,
        alpha: 1.25,
        beta: 0.75,
        beta_decay: 0.125,
        rho: 0.3,
        gamma: 4,
        local_search: 2,
        escape_scale: 11,
        q0: 0.8,
        local_rho: 0.05,
        ..Params::default()
    }
}

#[test]
fn a_file_reads_back_as_written() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("p.json");
    let prov = Provenance {
        tool: "test".into(),
        seed: 9,
        trials: 3,
        budget_ms: Some(5.0),
        training: Some(SplitFigures { queries: 4, answered: 4, mean_ratio: Some(1.0123), mean_ms: 2.5 }),
        reproduce: vec!["acotc scen x.scen --params p.json --shard 1/2".into()],
        ..Provenance::default()
    };
    let file = ParamsFile::new(tuned(), Some(prov));
    file.save(&path).expect("written");
    let back = ParamsFile::load(&path).expect("read back");
    assert_eq!(back, file);
    assert_eq!(back.params, tuned());
    // Without provenance too.
    let bare = ParamsFile::new(Params::default(), None);
    assert_eq!(ParamsFile::parse(&bare.to_json()).expect("parses"), bare);
}

#[test]
fn fields_left_out_take_the_defaults() {
    let f = ParamsFile::parse(r#"{"format": "acotc-params", "version": 1, "params": {"ants": 9}}"#).expect("parses");
    assert_eq!(f.params, Params { ants: 9, ..Params::default() });
    assert_eq!(f.provenance, None);
}

fn error_of(text: &str) -> String {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("bad.json");
    std::fs::write(&path, text).expect("written");
    let e = ParamsFile::load(&path).expect_err("refused").to_string();
    assert!(e.contains("bad.json"), "names the file: {e}");
    e
}

#[test]
fn unknown_fields_and_bad_values_name_the_file_and_the_field() {
    let e = error_of(r#"{"format": "acotc-params", "version": 1, "params": {"antz": 3}}"#);
    assert!(e.contains("unknown field `params.antz`"), "{e}");
    let e = error_of(r#"{"format": "acotc-params", "version": 1, "params": {}, "extra": 1}"#);
    assert!(e.contains("unknown field `extra`"), "{e}");
    let e = error_of(r#"{"format": "acotc-params", "version": 1, "params": {}, "provenance": {"who": 1}}"#);
    assert!(e.contains("provenance") && e.contains("who"), "{e}");
    let e = error_of(r#"{"format": "acotc-params", "version": 1, "params": {"beta": "high"}}"#);
    assert!(e.contains("params.beta"), "{e}");
    let e = error_of(r#"{"format": "acotc-params", "version": 1, "params": {"rho": 1.5}}"#);
    assert!(e.contains("rho = 1.5"), "{e}");
    let e = error_of(r#"{"format": "acotc-params", "version": 2, "params": {}}"#);
    assert!(e.contains("version"), "{e}");
    let e = error_of(r#"{"version": 1, "params": {}}"#);
    assert!(e.contains("format"), "{e}");
    let e = error_of("{\n  \"format\": \"acotc-params\",\n  \"version\": 1,\n  \"params\": {\n}");
    assert!(e.contains("line"), "a syntax error names the line: {e}");
}

fn data(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name).display().to_string()
}

#[test]
fn run_and_experiment_plan_with_the_file() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("p.json");
    ParamsFile::new(tuned(), None).save(&path).expect("written");
    let p = path.to_str().expect("utf-8 path");
    let maze = data("maze-32-32-2.map");
    let o = acotc(&["run", &maze, "--start", "15,2", "--target", "1,27", "--params", p, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    let used: Params = serde_json::from_value(v["params"].clone()).expect("params");
    assert_eq!(used, tuned());
    // An option given still overrides the file.
    let o = acotc(&[
        "experiment",
        &maze,
        "--start",
        "15,2",
        "--target",
        "1,27",
        "--params",
        p,
        "--ants",
        "2",
        "--runs",
        "2",
        "--json",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    assert_eq!((v["params"]["ants"].as_u64(), v["params"]["epochs"].as_u64()), (Some(2), Some(23)));
    assert_eq!(v["algorithm"], "acs");
    // scen without --algo runs the file's algorithm.
    let o = acotc(&[
        "scen",
        &data("maze-32-32-2-random-1.scen"),
        "--map",
        &maze,
        "--limit",
        "3",
        "--params",
        p,
        "--json",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    assert_eq!(v["algorithm"], "acs");
    assert!(v["mean_ratio"].as_f64().is_some_and(|r| r > 0.999), "{v}");
}

#[test]
fn a_bad_file_is_bad_input() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("typo.json");
    std::fs::write(&path, r#"{"format": "acotc-params", "version": 1, "params": {"bta": 1}}"#).expect("written");
    let o = acotc(&["run", &data("maze-32-32-2.map"), "--params", path.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("typo.json") && e.contains("params.bta"), "{e}");
    let o = acotc(&["run", &data("maze-32-32-2.map"), "--params", "/nonexistent/p.json"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent/p.json"));
}
