//! Benchmark results in the formats of OMPL's tools: the benchmark log (OMPL's
//! `doc/markdown/benchmark.md`, "The benchmark logfile format") and the SQLite database that
//! `ompl_benchmark_statistics.py` (`ompl.tools.readBenchmarkLog`) makes of it, which Planner Arena
//! plots.
//!
//! A [`Log`] holds one experiment: its properties (the map, the query, the robot, k, the movement
//! rule), the machine, and one [`Planner`] per colony configuration (named by
//! [`Params::label`], its parameters as the planner's settings), each with one row of run
//! properties per seeded run and, where the runs kept them, the best-so-far cost per epoch as
//! progress properties. The progress `time` is the **epoch number, counted from 1** (the colony
//! keeps no clock per epoch), so Planner Arena's "progress" plots draw cost against epochs.
//!
//! [`write_log`] writes the log to any [`Write`]; [`insert`] adds the same experiment to a
//! database exactly as `readBenchmarkLog` would from the log (same tables, the same columns added
//! as needed, values stored through the same column types), so a database filled by either
//! holds the same rows. Both append: a second experiment keeps the rows of the first.
//!
//! Where `readBenchmarkLog` and the EBNF differ, the log follows the parser: experiment
//! properties read `name TYPE = value`, the first progress property is `time REAL`, a progress
//! sample is `t,value,` and samples are separated by `;`, and every run line ends with `; `.
//! The log starts with its `Experiment` line (no `OMPL version` line, which would claim the
//! library; the version is the experiment property `acotc_version`).

use std::fmt::Write as _;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use rusqlite::{Connection, OptionalExtension, params};

use crate::aco::Params;
use crate::compare::{AlgorithmResult, Comparison};
use crate::experiment::Experiment;
use crate::map::GridMap;

/// A failure to write a log or a database, naming the file.
#[derive(Debug, thiserror::Error)]
pub enum OmplError {
    /// The log file could not be written.
    #[error("cannot write the benchmark log {path}: {source}")]
    Log {
        /// The file.
        path: PathBuf,
        /// Why.
        source: io::Error,
    },
    /// The database could not be opened or written.
    #[error("cannot write the benchmark database {path}: {source}")]
    Db {
        /// The file.
        path: PathBuf,
        /// Why.
        source: rusqlite::Error,
    },
}

/// The type of a property, as OMPL's logs name it (and as the database's column is declared).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `BOOLEAN`: 0 or 1.
    Boolean,
    /// `INTEGER`.
    Integer,
    /// `REAL`.
    Real,
    /// `STRING`.
    String,
}

impl Kind {
    /// The name in the log and the column type in the database.
    #[must_use]
    pub fn sql(self) -> &'static str {
        match self {
            Kind::Boolean => "BOOLEAN",
            Kind::Integer => "INTEGER",
            Kind::Real => "REAL",
            Kind::String => "STRING",
        }
    }
}

/// A named, typed value: an experiment property or a planner setting. The value is the text
/// written to the log; an empty text is no value.
#[derive(Clone, Debug, PartialEq)]
pub struct Property {
    /// The name: one word for experiment properties (the database column's name).
    pub name: String,
    /// Its type.
    pub kind: Kind,
    /// The value as written.
    pub value: String,
}

impl Property {
    /// A property; line breaks and ` = ` in the value are replaced by spaces and `=`, which the
    /// format cannot hold.
    #[must_use]
    pub fn new(name: &str, kind: Kind, value: impl Into<String>) -> Property {
        let value = value.into().replace(['\n', '\r'], " ").replace(" = ", "=").trim().to_string();
        Property { name: name.to_string(), kind, value }
    }
}

/// One planner configuration and its runs.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Planner {
    /// Its name (one line): [`Params::label`], e.g. "MMAS (pure)".
    pub name: String,
    /// Its parameters ("common properties"), sorted by name as OMPL writes them.
    pub settings: Vec<Property>,
    /// The run properties' names and types.
    pub run_properties: Vec<(String, Kind)>,
    /// One row per run, one value per run property (empty: none).
    pub runs: Vec<Vec<String>>,
    /// The progress properties' names and types; the first is `time`. Empty: no progress.
    pub progress_properties: Vec<(String, Kind)>,
    /// Per run (in the order of `runs`), its samples, one value per progress property.
    pub progress: Vec<Vec<Vec<String>>>,
}

/// One experiment, as one benchmark log holds it.
#[derive(Clone, Debug, PartialEq)]
pub struct Log {
    /// The experiment's name (one word).
    pub name: String,
    /// Experiment properties.
    pub properties: Vec<Property>,
    /// The host (one word).
    pub host: String,
    /// When it started: `YYYY-MM-DD HH:MM:SS` (UTC).
    pub date: String,
    /// What was run, several lines.
    pub setup: String,
    /// The CPU, several lines.
    pub cpu: String,
    /// The first seed.
    pub seed: u64,
    /// Time limit per run in seconds (0: none).
    pub time_limit_s: f64,
    /// Memory limit per run in MB (0: none).
    pub memory_limit_mb: f64,
    /// Runs asked per planner.
    pub runs_per_planner: usize,
    /// Seconds spent on the whole experiment.
    pub total_time_s: f64,
    /// The planners.
    pub planners: Vec<Planner>,
}

/// Where and when an experiment ran, and how.
#[derive(Clone, Debug, PartialEq)]
pub struct Context {
    /// The host (one word).
    pub host: String,
    /// The start, `YYYY-MM-DD HH:MM:SS` (UTC).
    pub date: String,
    /// The CPU.
    pub cpu: String,
    /// The command line.
    pub command: String,
    /// Seconds spent on the whole experiment.
    pub total_time_s: f64,
}

impl Context {
    /// This machine (`/proc/sys/kernel/hostname`, `/proc/cpuinfo`; "UNKNOWN" where they cannot
    /// be read), this process's command line, the start `started`, and `total_time_s`.
    #[must_use]
    pub fn this_machine(started: std::time::SystemTime, total_time_s: f64) -> Context {
        let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
            .ok()
            .or_else(|| std::env::var("HOSTNAME").ok())
            .map(|h| one_word(h.trim()))
            .filter(|h| !h.is_empty())
            .unwrap_or_else(|| "UNKNOWN".to_string());
        let info = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
        let model = info
            .lines()
            .find_map(|l| l.strip_prefix("model name").and_then(|r| r.split_once(':')).map(|(_, m)| m.trim()))
            .unwrap_or("UNKNOWN");
        let cores = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
        let secs = started.duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
        Context {
            host,
            date: utc_date(secs),
            cpu: format!("{model}\n{cores} cores\n"),
            command: std::env::args().collect::<Vec<_>>().join(" "),
            total_time_s,
        }
    }
}

/// `YYYY-MM-DD HH:MM:SS` of `secs` seconds after 1970-01-01 00:00:00 UTC.
#[must_use]
pub fn utc_date(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    // Howard Hinnant's civil_from_days.
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02} {:02}:{:02}:{:02}", rem / 3600, rem / 60 % 60, rem % 60)
}

/// `s` with every run of white space made one `_` (a name the log reads as one word).
#[must_use]
pub fn one_word(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join("_")
}

/// A real value as the log writes it: the shortest text that reads back as the same number;
/// none (empty) for `None` and values that are not finite.
#[must_use]
pub fn real(x: Option<f64>) -> String {
    x.filter(|v| v.is_finite()).map_or_else(String::new, |v| v.to_string())
}

/// An integer value (empty for `None`).
#[must_use]
pub fn int<T: ToString>(x: Option<T>) -> String {
    x.map_or_else(String::new, |v| v.to_string())
}

/// A boolean value: `1` or `0`.
#[must_use]
pub fn boolean(b: bool) -> String {
    if b { "1" } else { "0" }.to_string()
}

/// A colony's parameters as planner settings, sorted by name: each field of [`Params`] with its
/// JSON value (numbers as INTEGER or REAL, flags as BOOLEAN, the rest as STRING).
#[must_use]
pub fn settings(params: &Params) -> Vec<Property> {
    let value = serde_json::to_value(params).unwrap_or_default();
    let Some(fields) = value.as_object() else { return Vec::new() };
    let mut out: Vec<Property> = fields
        .iter()
        .filter(|(_, v)| !v.is_null())
        .map(|(name, v)| match v {
            serde_json::Value::Bool(b) => Property::new(name, Kind::Boolean, boolean(*b)),
            serde_json::Value::Number(n) if n.is_f64() => Property::new(name, Kind::Real, n.to_string()),
            serde_json::Value::Number(n) => Property::new(name, Kind::Integer, n.to_string()),
            serde_json::Value::String(s) => Property::new(name, Kind::String, s.clone()),
            other => Property::new(name, Kind::String, other.to_string()),
        })
        .collect();
    out.sort_by(|a, b| a.name.cmp(&b.name));
    out
}

/// The experiment properties every log of a query has: the map, its size, the start and the
/// target, the robot radius (cells) and the cell size (cm), k, the movement rule, the optimal
/// length and the best cost (when known), and this program's version.
fn query_properties(map: &GridMap, k: f64, optimal_length: f64, best_cost: Option<f64>) -> Vec<Property> {
    let ((sx, sy), (tx, ty)) = (map.start(), map.target());
    vec![
        Property::new("map", Kind::String, map.name()),
        Property::new("width", Kind::Integer, map.width().to_string()),
        Property::new("height", Kind::Integer, map.height().to_string()),
        Property::new("start_x", Kind::Integer, sx.to_string()),
        Property::new("start_y", Kind::Integer, sy.to_string()),
        Property::new("target_x", Kind::Integer, tx.to_string()),
        Property::new("target_y", Kind::Integer, ty.to_string()),
        Property::new("robot_radius", Kind::Real, real(Some(map.robot_radius()))),
        Property::new("cell_size_cm", Kind::Real, real(Some(map.cell_size_cm()))),
        Property::new("k", Kind::Real, real(Some(k))),
        Property::new("moves", Kind::String, map.moves().name()),
        Property::new("optimal_length", Kind::Real, real(Some(optimal_length))),
        Property::new("best_cost", Kind::Real, real(best_cost)),
        Property::new("acotc_version", Kind::String, env!("CARGO_PKG_VERSION")),
    ]
    .into_iter()
    // The parser cannot read an experiment property without a value.
    .filter(|p| !p.value.is_empty())
    .collect()
}

/// The experiment's name: the map and the query, one word.
fn query_name(map: &GridMap) -> String {
    let ((sx, sy), (tx, ty)) = (map.start(), map.target());
    one_word(&format!("{}_{sx},{sy}_{tx},{ty}", map.name()))
}

/// The setup text: the command line, the map and the query.
fn query_setup(map: &GridMap, ctx: &Context) -> String {
    let ((sx, sy), (tx, ty)) = (map.start(), map.target());
    format!(
        "acotc {}: {}\nmap {} ({} x {} cells, {} cm each), start ({sx},{sy}), target ({tx},{ty}), robot radius {} cells, {}\n",
        env!("CARGO_PKG_VERSION"),
        ctx.command,
        map.name(),
        map.width(),
        map.height(),
        map.cell_size_cm(),
        map.robot_radius(),
        map.moves().label()
    )
}

/// A log with `ctx`'s machine and no planners yet.
fn empty_log(name: String, properties: Vec<Property>, setup: String, ctx: &Context, seed: u64, runs: usize) -> Log {
    Log {
        name,
        properties,
        host: one_word(&ctx.host),
        date: ctx.date.clone(),
        setup,
        cpu: ctx.cpu.clone(),
        seed,
        time_limit_s: 0.0,
        memory_limit_mb: 0.0,
        runs_per_planner: runs,
        total_time_s: ctx.total_time_s,
        planners: Vec::new(),
    }
}

fn props(names: &[(&str, Kind)]) -> Vec<(String, Kind)> {
    names.iter().map(|&(n, k)| (n.to_string(), k)).collect()
}

/// The progress properties: the epoch (counted from 1) and the best-so-far cost after it.
fn progress_properties() -> Vec<(String, Kind)> {
    props(&[("time", Kind::Real), ("best cost", Kind::Real)])
}

/// One run's progress samples: `(epoch from 1, best-so-far cost)`.
fn samples(best_so_far: &[Option<f64>]) -> Vec<Vec<String>> {
    best_so_far.iter().enumerate().map(|(e, c)| vec![(e + 1).to_string(), real(*c)]).collect()
}

/// The log of `acotc experiment`: one planner (the colony `params`), one run per seed (the
/// failed ones unsolved), `runs` asked from seed `seed`, with each run's best-so-far cost per
/// epoch as progress.
#[must_use]
pub fn from_experiment(map: &GridMap, params: &Params, e: &Experiment, seed: u64, runs: usize, ctx: &Context) -> Log {
    let s = &e.summary;
    let best = s.cost_reference.as_ref().map(|b| b.best_cost);
    let properties = query_properties(map, params.k, s.optimal_length, best);
    let mut log = empty_log(query_name(map), properties, query_setup(map, ctx), ctx, seed, runs);
    let mut planner = Planner {
        name: params.label(),
        settings: settings(params),
        run_properties: props(&[
            ("time", Kind::Real),
            ("solved", Kind::Boolean),
            ("seed", Kind::Integer),
            ("length", Kind::Real),
            ("cost", Kind::Real),
            ("effort", Kind::Real),
            ("fuzzy weight", Kind::Real),
            ("length ratio", Kind::Real),
            ("cost ratio", Kind::Real),
            ("optimal", Kind::Boolean),
            ("epochs", Kind::Integer),
            ("epochs to best", Kind::Integer),
            ("ant steps", Kind::Integer),
            ("improvement", Kind::Real),
            ("epochs to within 1pct", Kind::Integer),
        ]),
        progress_properties: progress_properties(),
        ..Planner::default()
    };
    let mut rows: Vec<(u64, Vec<String>, Vec<Vec<String>>)> = Vec::new();
    for r in &e.runs {
        let ratio = (s.optimal_length > 0.0).then(|| r.length / s.optimal_length);
        let values = vec![
            real(Some(r.elapsed_ms / 1e3)),
            boolean(true),
            r.seed.to_string(),
            real(Some(r.length)),
            real(Some(r.cost)),
            real(Some(r.effort)),
            real(Some(r.fuzzy_weight)),
            real(ratio),
            real(r.cost_ratio),
            boolean(r.optimal),
            r.epochs_run.to_string(),
            r.epochs_to_best.to_string(),
            r.total_steps.to_string(),
            real(r.learning.improvement),
            int(r.learning.epochs_to_within_1pct),
        ];
        rows.push((r.seed, values, samples(&r.best_so_far)));
    }
    for (seed, _) in &e.failures {
        let mut values = vec![String::new(); planner.run_properties.len()];
        values[1] = boolean(false);
        values[2] = seed.to_string();
        rows.push((*seed, values, Vec::new()));
    }
    rows.sort_by_key(|r| r.0);
    for (_, values, progress) in rows {
        planner.runs.push(values);
        planner.progress.push(progress);
    }
    log.planners.push(planner);
    log
}

/// The log of `acotc compare`: one planner per algorithm, named by its colony's label, with its
/// runs and their best-so-far costs per epoch.
#[must_use]
pub fn from_comparison(map: &GridMap, c: &Comparison, ctx: &Context) -> Log {
    let rows: Vec<&AlgorithmResult> = c.algorithms.iter().collect();
    colonies_log(map, &Query::of(&c.query, c.runs_per_algorithm), &c.params, &rows, ctx)
}

/// What a batch of colonies shares: the query's optimum and best cost, the first seed, the runs asked.
struct Query {
    optimal_length: f64,
    best_cost: Option<f64>,
    seed: u64,
    runs: usize,
}

impl Query {
    /// A comparison's or an ablation's query with its `runs` per colony or per row.
    fn of(q: &crate::compare::Query, runs: usize) -> Self {
        Query {
            optimal_length: q.optimal_length,
            best_cost: q.cost_reference.as_ref().map(|b| b.best_cost),
            seed: q.seed,
            runs,
        }
    }
}

/// One planner per colony (`params[i]` ran `results[i]`).
fn colonies_log(map: &GridMap, q: &Query, params: &[Params], results: &[&AlgorithmResult], ctx: &Context) -> Log {
    let k = params.first().map_or(Params::default().k, |p| p.k);
    let properties = query_properties(map, k, q.optimal_length, q.best_cost);
    let mut log = empty_log(query_name(map), properties, query_setup(map, ctx), ctx, q.seed, q.runs);
    for (i, a) in results.iter().enumerate() {
        let params = params.get(i).cloned().unwrap_or_default();
        let mut planner = Planner {
            name: if a.label.is_empty() { params.label() } else { a.label.clone() },
            settings: settings(&params),
            run_properties: props(&[
                ("time", Kind::Real),
                ("solved", Kind::Boolean),
                ("seed", Kind::Integer),
                ("length", Kind::Real),
                ("cost", Kind::Real),
                ("length ratio", Kind::Real),
                ("cost ratio", Kind::Real),
                ("epochs", Kind::Integer),
                ("epochs to best", Kind::Integer),
                ("improvement", Kind::Real),
                ("epochs to within 1pct", Kind::Integer),
            ]),
            progress_properties: progress_properties(),
            ..Planner::default()
        };
        for r in &a.run_rows {
            let solved = r.length.is_some();
            planner.runs.push(vec![
                real(Some(r.elapsed_ms / 1e3)),
                boolean(solved),
                r.seed.to_string(),
                real(r.length),
                real(r.cost),
                real(r.ratio),
                real(r.cost_ratio),
                r.epochs_run.to_string(),
                int(solved.then_some(r.epochs_to_best)),
                real(r.learning.improvement),
                int(r.learning.epochs_to_within_1pct),
            ]);
            planner.progress.push(samples(&r.best_so_far));
        }
        log.planners.push(planner);
    }
    log
}

/// A log for results that are not one query's (a scenario file): `name` (made one word),
/// `properties`, `setup` and `ctx`'s machine; add the planners.
#[must_use]
pub fn new_log(name: &str, properties: Vec<Property>, setup: String, ctx: &Context, seed: u64, runs: usize) -> Log {
    let mut log = empty_log(one_word(name), properties, setup, ctx, seed, runs);
    log.properties.push(Property::new("acotc_version", Kind::String, env!("CARGO_PKG_VERSION")));
    log
}

/// A multi-line value between `<<<|` and `|>>>`.
fn multiline(w: &mut dyn Write, text: &str) -> io::Result<()> {
    writeln!(w, "<<<|")?;
    for line in text.lines() {
        // A line starting with the end marker would end the value early.
        let line = if line.starts_with("|>>>") { line.replacen("|>>>", "| >>>", 1) } else { line.to_string() };
        writeln!(w, "{line}")?;
    }
    writeln!(w, "|>>>")
}

/// Writes `log` in OMPL's benchmark log format.
///
/// # Errors
/// The writer's error.
pub fn write_log(log: &Log, w: &mut dyn Write) -> io::Result<()> {
    writeln!(w, "Experiment {}", one_word(&log.name))?;
    writeln!(w, "{} experiment properties", log.properties.len())?;
    for p in &log.properties {
        writeln!(w, "{} {} = {}", one_word(&p.name), p.kind.sql(), p.value)?;
    }
    writeln!(w, "Running on {}", one_word(&log.host))?;
    writeln!(w, "Starting at {}", log.date)?;
    multiline(w, &log.setup)?;
    multiline(w, &log.cpu)?;
    writeln!(w, "{} is the random seed", log.seed)?;
    writeln!(w, "{} seconds per run", log.time_limit_s)?;
    writeln!(w, "{} MB per run", log.memory_limit_mb)?;
    writeln!(w, "{} runs per planner", log.runs_per_planner)?;
    writeln!(w, "{} seconds spent to collect the data", log.total_time_s)?;
    writeln!(w, "0 enum types")?;
    writeln!(w, "{} planners", log.planners.len())?;
    for p in &log.planners {
        write_planner(p, w)?;
    }
    Ok(())
}

fn write_planner(p: &Planner, w: &mut dyn Write) -> io::Result<()> {
    writeln!(w, "{}", p.name.replace(['\n', '\r'], " "))?;
    writeln!(w, "{} common properties", p.settings.len())?;
    for s in &p.settings {
        writeln!(w, "{}", setting_line(s))?;
    }
    writeln!(w, "{} properties for each run", p.run_properties.len())?;
    for (name, kind) in &p.run_properties {
        writeln!(w, "{name} {}", kind.sql())?;
    }
    writeln!(w, "{} runs", p.runs.len())?;
    for run in &p.runs {
        let mut line = String::new();
        for v in run {
            let _ = write!(line, "{}; ", v.replace(';', ","));
        }
        writeln!(w, "{line}")?;
    }
    if !p.progress_properties.is_empty() && !p.runs.is_empty() {
        writeln!(w, "{} progress properties for each run", p.progress_properties.len())?;
        for (name, kind) in &p.progress_properties {
            writeln!(w, "{name} {}", kind.sql())?;
        }
        writeln!(w, "{} runs", p.runs.len())?;
        for i in 0..p.runs.len() {
            let mut line = String::new();
            for sample in p.progress.get(i).map_or(&[][..], Vec::as_slice) {
                for v in sample {
                    let _ = write!(line, "{},", v.replace([',', ';'], " "));
                }
                line.push(';');
            }
            writeln!(w, "{line}")?;
        }
    }
    writeln!(w, ".")
}

fn setting_line(s: &Property) -> String {
    format!("{} {} = {}", s.name, s.kind.sql(), s.value)
}

/// Writes `log` to `path` atomically (a temporary file beside it, then a rename).
///
/// # Errors
/// [`OmplError::Log`] naming the file.
pub fn save_log(log: &Log, path: &Path) -> Result<(), OmplError> {
    let mut bytes = Vec::new();
    write_log(log, &mut bytes).map_err(|source| OmplError::Log { path: path.to_path_buf(), source })?;
    crate::map::formats::write_atomic(path, &bytes).map_err(|e| OmplError::Log {
        path: path.to_path_buf(),
        source: match e {
            crate::map::MapError::Io { error, .. } => error,
            other => io::Error::other(other.to_string()),
        },
    })
}

/// The tables `readBenchmarkLog` creates (it adds the property columns as it reads).
pub const SCHEMA: &str = "CREATE TABLE IF NOT EXISTS experiments
    (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512),
    totaltime REAL, timelimit REAL, memorylimit REAL, runcount INTEGER,
    version VARCHAR(128), hostname VARCHAR(1024), cpuinfo TEXT,
    date DATETIME, seed VARCHAR(24), setup TEXT);
    CREATE TABLE IF NOT EXISTS plannerConfigs
    (id INTEGER PRIMARY KEY AUTOINCREMENT,
    name VARCHAR(512) NOT NULL, settings TEXT);
    CREATE TABLE IF NOT EXISTS enums
    (name VARCHAR(512), value INTEGER, description TEXT,
    PRIMARY KEY (name, value));
    CREATE TABLE IF NOT EXISTS runs
    (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid INTEGER,
    FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE,
    FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);
    CREATE TABLE IF NOT EXISTS progress
    (runid INTEGER, time REAL, PRIMARY KEY (runid, time),
    FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE)";

/// The database column of an experiment property, as the parser names it (spaces dropped,
/// `-` made `_`).
#[must_use]
pub fn experiment_column(name: &str) -> String {
    name.split(' ').collect::<String>().replace('-', "_")
}

/// The database column of a run or progress property, as the parser names it (words joined by `_`).
#[must_use]
pub fn run_column(name: &str) -> String {
    one_word(name)
}

fn columns(db: &Connection, table: &str) -> rusqlite::Result<Vec<String>> {
    let mut st = db.prepare(&format!("PRAGMA table_info({table})"))?;
    st.query_map([], |r| r.get::<_, String>(1))?.collect()
}

fn add_column(db: &Connection, table: &str, have: &mut Vec<String>, name: &str, kind: Kind) -> rusqlite::Result<()> {
    if !have.iter().any(|c| c == name) {
        db.execute(&format!("ALTER TABLE {table} ADD \"{}\" {}", name.replace('"', ""), kind.sql()), [])?;
        have.push(name.to_string());
    }
    Ok(())
}

/// `None` for the texts the parser stores as NULL (empty, `nan`, `inf`).
fn value(v: &str) -> Option<&str> {
    (!v.is_empty() && v != "nan" && v != "inf").then_some(v)
}

fn insert_row(
    db: &Connection,
    table: &str,
    names: &[String],
    values: &[Option<&str>],
    or_ignore: bool,
) -> rusqlite::Result<i64> {
    let cols: Vec<String> = names.iter().map(|n| format!("\"{}\"", n.replace('"', ""))).collect();
    let marks = vec!["?"; cols.len()].join(",");
    let verb = if or_ignore { "INSERT OR IGNORE" } else { "INSERT" };
    let sql = format!("{verb} INTO {table} ({}) VALUES ({marks})", cols.join(","));
    db.execute(&sql, rusqlite::params_from_iter(values.iter()))?;
    Ok(db.last_insert_rowid())
}

/// Adds `log` to the database `db` as `readBenchmarkLog` adds a log file: the tables created if
/// missing, columns added for new properties, one experiments row, a plannerConfigs row per new
/// (name, settings), a runs row per run and a progress row per sample; earlier rows stay. One
/// transaction: all of it or nothing.
///
/// # Errors
/// The database's error.
pub fn insert(db: &mut Connection, log: &Log) -> rusqlite::Result<i64> {
    db.execute_batch("PRAGMA foreign_keys = ON")?;
    let tx = db.transaction()?;
    tx.execute_batch(SCHEMA)?;
    let mut have = columns(&tx, "experiments")?;
    let mut sorted: Vec<&Property> = log.properties.iter().collect();
    sorted.sort_by_key(|p| experiment_column(&p.name));
    for p in sorted {
        add_column(&tx, "experiments", &mut have, &experiment_column(&p.name), p.kind)?;
    }
    tx.execute(
        "INSERT INTO experiments (name, totaltime, timelimit, memorylimit, runcount, version, hostname, cpuinfo, date, seed, setup) VALUES (?,?,?,?,?,?,?,?,?,?,?)",
        params![
            one_word(&log.name),
            log.total_time_s,
            log.time_limit_s,
            log.memory_limit_mb,
            log.runs_per_planner as i64,
            "OMPL 0.0.0",
            one_word(&log.host),
            read_back(&log.cpu),
            log.date,
            log.seed.to_string(),
            read_back(&log.setup),
        ],
    )?;
    let experiment = tx.last_insert_rowid();
    if !log.properties.is_empty() {
        let names: Vec<String> = log.properties.iter().map(|p| experiment_column(&p.name)).collect();
        let values: Vec<Option<&str>> = log.properties.iter().map(|p| Some(p.value.as_str())).collect();
        let sets: Vec<String> = names.iter().map(|n| format!("\"{n}\" = ?")).collect();
        let sql = format!("UPDATE experiments SET {} WHERE id = {experiment}", sets.join(", "));
        tx.execute(&sql, rusqlite::params_from_iter(values.iter()))?;
    }
    for p in &log.planners {
        insert_planner(&tx, experiment, p)?;
    }
    tx.commit()?;
    Ok(experiment)
}

/// A multi-line value as the parser reads it back: each line ended by a line break.
fn read_back(text: &str) -> String {
    text.lines()
        .map(|l| if l.starts_with("|>>>") { l.replacen("|>>>", "| >>>", 1) } else { l.to_string() } + "\n")
        .collect()
}

fn insert_planner(tx: &Connection, experiment: i64, p: &Planner) -> rusqlite::Result<()> {
    let name = p.name.replace(['\n', '\r'], " ");
    let settings: String = p.settings.iter().map(|s| setting_line(s) + "\n;").collect();
    let found: Option<i64> = tx
        .query_row("SELECT id FROM plannerConfigs WHERE (name=? AND settings=?)", params![name, settings], |r| r.get(0))
        .optional()?;
    let planner = match found {
        Some(id) => id,
        None => {
            tx.execute("INSERT INTO plannerConfigs VALUES (?,?,?)", params![None::<i64>, name, settings])?;
            tx.last_insert_rowid()
        }
    };
    let mut have = columns(tx, "runs")?;
    let mut names = vec!["experimentid".to_string(), "plannerid".to_string()];
    for (n, kind) in &p.run_properties {
        add_column(tx, "runs", &mut have, &run_column(n), *kind)?;
        names.push(run_column(n));
    }
    let (e, pl) = (experiment.to_string(), planner.to_string());
    let mut run_ids = Vec::with_capacity(p.runs.len());
    for run in &p.runs {
        let cleaned: Vec<String> = run.iter().map(|v| v.replace(';', ",")).collect();
        let mut values: Vec<Option<&str>> = vec![Some(&e), Some(&pl)];
        values.extend(cleaned.iter().map(|v| value(v)));
        values.resize(names.len(), None);
        run_ids.push(insert_row(tx, "runs", &names, &values, false)?);
    }
    if p.progress_properties.is_empty() || p.runs.is_empty() {
        return Ok(());
    }
    let mut have = columns(tx, "progress")?;
    let mut names = vec!["runid".to_string()];
    for (n, kind) in &p.progress_properties {
        add_column(tx, "progress", &mut have, &run_column(n), *kind)?;
        names.push(run_column(n));
    }
    for (i, id) in run_ids.iter().enumerate() {
        let id = id.to_string();
        for sample in p.progress.get(i).map_or(&[][..], Vec::as_slice) {
            let cleaned: Vec<String> = sample.iter().map(|v| v.replace([',', ';'], " ")).collect();
            let mut values: Vec<Option<&str>> = vec![Some(&id)];
            values.extend(cleaned.iter().map(|v| value(v)));
            values.resize(names.len(), None);
            insert_row(tx, "progress", &names, &values, true)?;
        }
    }
    Ok(())
}

/// Opens (or creates) the database at `path` and adds `log` to it ([`insert`]).
///
/// # Errors
/// [`OmplError::Db`] naming the file: it cannot be opened, is not a database, or the write failed.
pub fn save_db(log: &Log, path: &Path) -> Result<i64, OmplError> {
    let err = |source| OmplError::Db { path: path.to_path_buf(), source };
    let mut db = Connection::open(path).map_err(err)?;
    insert(&mut db, log).map_err(err)
}

/// The log of `acotc compare --ablation`: one planner per row of each ladder (named by the
/// row's colony label), as [`from_comparison`].
#[must_use]
pub fn from_ablation(map: &GridMap, a: &crate::compare::Ablation, ctx: &Context) -> Log {
    let rows: Vec<&AlgorithmResult> = a.ablation.iter().map(|r| &r.result).collect();
    colonies_log(map, &Query::of(&a.query, a.runs_per_row), &a.params, &rows, ctx)
}
