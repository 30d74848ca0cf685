//! `--ompl-log` and `--db`: the benchmark log read back with a reader of OMPL's grammar (written
//! here, apart from the writer), and the database opened with SQLite, appending across runs.

use std::collections::BTreeMap;
use std::path::Path;

use acotc::ompl::{self, Kind, Log, Planner, Property};
use rusqlite::Connection;

mod common;
use common::acotc;

fn root(rel: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel).display().to_string()
}

/// One planner as read from a log.
#[derive(Debug, Default)]
struct ReadPlanner {
    name: String,
    common: Vec<String>,
    run_properties: Vec<String>,
    runs: Vec<Vec<String>>,
    progress_properties: Vec<String>,
    progress: Vec<Vec<Vec<String>>>,
}

/// A log as read.
#[derive(Debug, Default)]
struct ReadLog {
    name: String,
    properties: BTreeMap<String, (String, String)>,
    host: String,
    setup: String,
    cpu: String,
    runs_per_planner: usize,
    planners: Vec<ReadPlanner>,
}

/// A line reader that fails with the line number and what it expected.
struct Lines<'a> {
    lines: Vec<&'a str>,
    at: usize,
}

impl<'a> Lines<'a> {
    fn next(&mut self, what: &str) -> &'a str {
        let l = self.lines.get(self.at).unwrap_or_else(|| panic!("end of log, expected {what}"));
        self.at += 1;
        l
    }
    /// A line `N words…`: N.
    fn count(&mut self, words: &str) -> usize {
        let l = self.next(words);
        let (n, rest) = l.split_once(' ').unwrap_or_else(|| panic!("line {}: '{l}', expected N {words}", self.at));
        assert_eq!(rest, words, "line {}: '{l}'", self.at);
        n.parse().unwrap_or_else(|_| panic!("line {}: '{n}' is not a count", self.at))
    }
    /// A line `prefix rest`: rest.
    fn after(&mut self, prefix: &str) -> &'a str {
        let l = self.next(prefix);
        l.strip_prefix(prefix).unwrap_or_else(|| panic!("line {}: '{l}', expected '{prefix}…'", self.at))
    }
    fn multiline(&mut self) -> String {
        assert_eq!(self.next("<<<|"), "<<<|");
        let mut out = String::new();
        loop {
            let l = self.next("|>>>");
            if l.starts_with("|>>>") {
                return out;
            }
            out.push_str(l);
            out.push('\n');
        }
    }
    /// `name TYPE` with one of OMPL's types.
    fn typed(&mut self) -> String {
        let l = self.next("a property");
        let (name, ty) = l.rsplit_once(' ').unwrap_or_else(|| panic!("line {}: '{l}' has no type", self.at));
        assert!(["BOOLEAN", "INTEGER", "REAL", "STRING", "ENUM"].contains(&ty), "line {}: type '{ty}'", self.at);
        name.to_string()
    }
}

fn read_planner(r: &mut Lines<'_>) -> ReadPlanner {
    let mut p = ReadPlanner { name: r.next("a planner name").to_string(), ..ReadPlanner::default() };
    for _ in 0..r.count("common properties") {
        let l = r.next("a common property");
        assert!(l.contains(" = "), "line {}: '{l}' is not 'name TYPE = value'", r.at);
        p.common.push(l.to_string());
    }
    for _ in 0..r.count("properties for each run") {
        p.run_properties.push(r.typed());
    }
    for _ in 0..r.count("runs") {
        let l = r.next("a run");
        let values = l.strip_suffix("; ").unwrap_or_else(|| panic!("line {}: '{l}' does not end with '; '", r.at));
        let values: Vec<String> = values.split("; ").map(str::to_string).collect();
        assert_eq!(values.len(), p.run_properties.len(), "line {}: '{l}'", r.at);
        p.runs.push(values);
    }
    let next = r.next("'.' or progress properties");
    if next == "." {
        return p;
    }
    r.at -= 1;
    for _ in 0..r.count("progress properties for each run") {
        p.progress_properties.push(r.typed());
    }
    assert_eq!(p.progress_properties.first().map(String::as_str), Some("time"), "the first progress property");
    let n = r.count("runs");
    assert_eq!(n, p.runs.len(), "progress of every run");
    for _ in 0..n {
        let l = r.next("a run's progress");
        let samples: Vec<Vec<String>> = l
            .split(';')
            .filter(|s| !s.is_empty())
            .map(|s| {
                let v =
                    s.strip_suffix(',').unwrap_or_else(|| panic!("line {}: sample '{s}' does not end with ','", r.at));
                v.split(',').map(str::to_string).collect::<Vec<_>>()
            })
            .collect();
        assert!(l.is_empty() || l.ends_with(';'), "line {}: '{l}'", r.at);
        for s in &samples {
            assert_eq!(s.len(), p.progress_properties.len(), "line {}: '{l}'", r.at);
        }
        p.progress.push(samples);
    }
    assert_eq!(r.next("'.'"), ".");
    p
}

/// Reads a log by the grammar of OMPL's benchmark.md, as the parser reads it.
fn read_log(text: &str) -> ReadLog {
    let mut r = Lines { lines: text.lines().collect(), at: 0 };
    let mut log = ReadLog::default();
    if text.starts_with("OMPL version") {
        r.next("version");
    }
    log.name = r.after("Experiment ").to_string();
    assert!(!log.name.contains(char::is_whitespace), "the experiment name is one word");
    for _ in 0..r.count("experiment properties") {
        let l = r.next("an experiment property");
        let (left, value) =
            l.split_once(" = ").unwrap_or_else(|| panic!("line {}: '{l}' is not 'name TYPE = value'", r.at));
        let (name, ty) = left.rsplit_once(' ').expect("name TYPE");
        assert!(!value.trim().is_empty(), "line {}: '{l}' has no value", r.at);
        log.properties.insert(name.to_string(), (ty.to_string(), value.to_string()));
    }
    log.host = r.after("Running on ").to_string();
    assert!(!log.host.is_empty() && !log.host.contains(' '));
    let date = r.after("Starting at ");
    assert!(date.len() >= 10, "a date: '{date}'");
    log.setup = r.multiline();
    log.cpu = r.multiline();
    assert!(r.after("").ends_with(" is the random seed"));
    assert!(r.after("").ends_with(" seconds per run"));
    assert!(r.after("").ends_with(" MB per run"));
    log.runs_per_planner = r.count("runs per planner");
    let total = r.after("");
    let total = total.strip_suffix(" seconds spent to collect the data").expect("the total time");
    assert!(total.parse::<f64>().expect("a number") >= 0.0);
    let enums = r.next("enum types");
    let n_enums: usize = enums.split(' ').next().and_then(|n| n.parse().ok()).expect("N enum types");
    for _ in 0..n_enums {
        r.next("an enum");
    }
    for _ in 0..r.count("planners") {
        log.planners.push(read_planner(&mut r));
    }
    assert_eq!(r.at, r.lines.len(), "nothing after the last planner");
    log
}

fn column<'a>(p: &'a ReadPlanner, run: usize, name: &str) -> &'a str {
    let i = p.run_properties.iter().position(|n| n == name).unwrap_or_else(|| panic!("no run property {name}"));
    &p.runs[run][i]
}

#[test]
fn experiment_log_follows_the_grammar() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let log = dir.path().join("bench.log");
    let out = acotc(&[
        "experiment",
        &root("maps/free50.json"),
        "--runs",
        "3",
        "--quiet",
        "--json",
        "--ompl-log",
        log.to_str().expect("utf-8"),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let text = std::fs::read_to_string(&log).expect("the log");
    assert!(text.starts_with("Experiment "));
    let l = read_log(&text);
    assert_eq!(l.name, "free50_2,2_48,48");
    for p in ["map", "start_x", "start_y", "target_x", "target_y", "robot_radius", "k", "moves", "optimal_length"] {
        assert!(l.properties.contains_key(p), "experiment property {p}");
    }
    assert_eq!(l.properties["map"], ("STRING".to_string(), "free50".to_string()));
    assert_eq!(l.properties["k"].0, "REAL");
    assert_eq!(l.runs_per_planner, 3);
    assert!(l.setup.contains("experiment"), "the setup names the command: {}", l.setup);
    assert!(!l.cpu.is_empty());
    assert_eq!(l.planners.len(), 1);
    let p = &l.planners[0];
    assert_eq!(p.name, json["label"].as_str().expect("a label"));
    assert!(p.common.iter().any(|c| c == "algorithm STRING = mmas"), "{:?}", p.common);
    for name in
        ["time", "solved", "length", "cost", "cost ratio", "length ratio", "epochs", "epochs to best", "ant steps"]
    {
        assert!(p.run_properties.iter().any(|n| n == name), "run property {name}");
    }
    assert_eq!(p.runs.len(), 3);
    assert_eq!(p.progress_properties, ["time", "best cost"]);
    for (i, run) in json["runs"].as_array().expect("runs").iter().enumerate() {
        assert_eq!(column(p, i, "solved"), "1");
        assert_eq!(column(p, i, "seed"), run["seed"].to_string());
        let length: f64 = column(p, i, "length").parse().expect("a length");
        assert_eq!(length, run["length"].as_f64().expect("a length"));
        let epochs: usize = column(p, i, "epochs").parse().expect("epochs");
        let samples = &p.progress[i];
        assert_eq!(samples.len(), epochs, "one progress sample per epoch");
        let mut last = f64::INFINITY;
        for (e, s) in samples.iter().enumerate() {
            assert_eq!(s[0], (e + 1).to_string(), "time is the epoch, from 1");
            let c: f64 = s[1].parse().expect("a cost");
            assert!(c <= last, "the best-so-far cost never rises");
            last = c;
        }
        let cost: f64 = column(p, i, "cost").parse().expect("a cost");
        assert_eq!(last, cost, "the last best-so-far cost is the run's cost");
    }
}

#[test]
fn compare_log_has_one_planner_per_colony() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let log = dir.path().join("compare.log");
    let out = acotc(&[
        "compare",
        &root("tests/data/maze-32-32-2.map"),
        "--start",
        "15,2",
        "--target",
        "1,27",
        "--algos",
        "mmas,acs",
        "--pure",
        "--runs",
        "2",
        "--quiet",
        "--ompl-log",
        log.to_str().expect("utf-8"),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let l = read_log(&std::fs::read_to_string(&log).expect("the log"));
    let names: Vec<&str> = l.planners.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["MMAS (pure)", "ACS (pure)"]);
    assert_eq!(l.properties["start_x"].1, "15");
    assert_eq!(l.properties["target_y"].1, "27");
    for p in &l.planners {
        assert_eq!(p.runs.len(), 2);
        assert_eq!(p.progress.len(), 2);
    }
}

#[test]
fn scen_log_has_one_run_per_query() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let log = dir.path().join("scen.log");
    let out = acotc(&[
        "scen",
        &root("tests/data/den312d.map.scen"),
        "--map",
        &root("tests/data/den312d.map"),
        "--limit",
        "4",
        "--quiet",
        "--ompl-log",
        log.to_str().expect("utf-8"),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let l = read_log(&std::fs::read_to_string(&log).expect("the log"));
    assert_eq!(l.planners.len(), 1);
    assert_eq!(l.planners[0].name, "optimal (A*)");
    assert_eq!(l.planners[0].runs.len(), 4);
    assert!(l.planners[0].progress_properties.is_empty());
}

fn experiment_into(db: &Path, seed: &str) {
    let out = acotc(&[
        "experiment",
        &root("maps/free50.json"),
        "--runs",
        "2",
        "--seed",
        seed,
        "--quiet",
        "--db",
        db.to_str().expect("utf-8"),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

type RunRow = (i64, i64, f64, i64, f64);

fn runs_of(db: &Connection, experiment: i64) -> Vec<RunRow> {
    let mut st = db
        .prepare("SELECT id, plannerid, time, solved, length FROM runs WHERE experimentid = ? ORDER BY id")
        .expect("a query");
    st.query_map([experiment], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?, r.get(4)?)))
        .expect("rows")
        .collect::<Result<_, _>>()
        .expect("rows")
}

fn count(db: &Connection, sql: &str) -> i64 {
    db.query_row(sql, [], |r| r.get(0)).expect("a count")
}

#[test]
fn db_appends_and_keeps_earlier_rows() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let db = dir.path().join("runs.sqlite");
    experiment_into(&db, "1");
    let first = runs_of(&Connection::open(&db).expect("the database"), 1);
    assert_eq!(first.len(), 2);
    assert!(first.iter().all(|r| r.3 == 1 && r.4 > 0.0));
    experiment_into(&db, "11");
    let c = Connection::open(&db).expect("the database");
    assert_eq!(count(&c, "SELECT count(*) FROM experiments"), 2);
    assert_eq!(count(&c, "SELECT count(*) FROM runs"), 4);
    assert_eq!(runs_of(&c, 1), first, "the first experiment's runs are kept as they were");
    assert_eq!(count(&c, "SELECT count(*) FROM plannerConfigs"), 1, "the same colony is one planner");
    let epochs = count(&c, "SELECT sum(epochs) FROM runs");
    assert_eq!(count(&c, "SELECT count(*) FROM progress"), epochs, "one progress row per epoch");
    let seeds: Vec<String> = c
        .prepare("SELECT seed FROM experiments ORDER BY id")
        .and_then(|mut s| s.query_map([], |r| r.get(0))?.collect())
        .expect("seeds");
    assert_eq!(seeds, ["1", "11"]);
    let k: f64 = c.query_row("SELECT k FROM experiments WHERE id = 1", [], |r| r.get(0)).expect("k");
    assert_eq!(k, 0.75);
    let ratio: Option<f64> =
        c.query_row("SELECT cost_ratio FROM runs WHERE id = 1", [], |r| r.get(0)).expect("a cost ratio");
    assert!(ratio.is_some_and(|r| r >= 1.0 - 1e-9));
}

#[test]
fn bad_files_are_named_and_left_alone() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let not_db = dir.path().join("notes.sqlite");
    std::fs::write(&not_db, "not a database, just some notes that are long enough to read\n".repeat(20))
        .expect("written");
    let before = std::fs::read(&not_db).expect("read");
    let one_run_into = |flag: &str, file: &Path| {
        acotc(&["experiment", &root("maps/free50.json"), "--runs", "1", "--quiet", flag, file.to_str().expect("utf-8")])
    };
    let out = one_run_into("--db", &not_db);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("notes.sqlite"), "{err}");
    assert_eq!(std::fs::read(&not_db).expect("read"), before);
    let nowhere = dir.path().join("missing").join("bench.log");
    let out = one_run_into("--ompl-log", &nowhere);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("bench.log"));
}

fn tiny_log() -> Log {
    let ctx = ompl::Context {
        host: "a host".to_string(),
        date: ompl::utc_date(86_400 * 365),
        cpu: "cpu\n".to_string(),
        command: "test".to_string(),
        total_time_s: 1.5,
    };
    let mut log =
        ompl::new_log("tiny log", vec![Property::new("note", Kind::String, "a = b\nc")], "setup\n".into(), &ctx, 3, 2);
    log.planners.push(Planner {
        name: "P (pure)".to_string(),
        settings: vec![Property::new("alpha", Kind::Real, "1.5")],
        run_properties: vec![("time".to_string(), Kind::Real), ("length".to_string(), Kind::Real)],
        runs: vec![vec!["0.5".into(), ompl::real(Some(2.0))], vec!["0.25".into(), ompl::real(None)]],
        progress_properties: vec![("time".to_string(), Kind::Real), ("best cost".to_string(), Kind::Real)],
        progress: vec![vec![vec!["1".into(), String::new()], vec!["2".into(), "4".into()]], Vec::new()],
    });
    log
}

#[test]
fn a_written_log_reads_back_and_inserts_as_the_parser_would() {
    let log = tiny_log();
    assert_eq!(log.date, "1971-01-01 00:00:00");
    let mut bytes = Vec::new();
    ompl::write_log(&log, &mut bytes).expect("written");
    let text = String::from_utf8(bytes).expect("utf-8");
    let r = read_log(&text);
    assert_eq!(r.name, "tiny_log");
    assert_eq!(r.host, "a_host");
    assert_eq!(r.properties["note"].1, "a=b c");
    assert_eq!(r.planners[0].runs[1], ["0.25", ""]);
    assert_eq!(r.planners[0].progress[0], [vec!["1", ""], vec!["2", "4"]]);
    assert!(r.planners[0].progress[1].is_empty());
    let mut db = Connection::open_in_memory().expect("a database");
    ompl::insert(&mut db, &log).expect("inserted");
    ompl::insert(&mut db, &log).expect("inserted again");
    assert_eq!(count(&db, "SELECT count(*) FROM experiments"), 2);
    assert_eq!(count(&db, "SELECT count(*) FROM plannerConfigs"), 1);
    assert_eq!(count(&db, "SELECT count(*) FROM runs WHERE length IS NULL"), 2);
    assert_eq!(count(&db, "SELECT count(*) FROM progress WHERE best_cost IS NULL"), 2);
    let settings: String = db.query_row("SELECT settings FROM plannerConfigs", [], |r| r.get(0)).expect("settings");
    assert_eq!(settings, "alpha REAL = 1.5\n;");
    let note: String = db.query_row("SELECT note FROM experiments WHERE id = 2", [], |r| r.get(0)).expect("a note");
    assert_eq!(note, "a=b c");
}
