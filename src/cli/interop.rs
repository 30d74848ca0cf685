//! `acotc convert` and `acotc scen`: map formats and Moving AI scenario runs.
//!
//! - `acotc convert IN OUT`: any supported map format to any other, chosen by the file extensions
//!   (see [`crate::map::formats`] and `docs/FORMATS.md`).
//! - `acotc scen FILE.scen`: runs every query of a Moving AI scenario file with the optimal baseline
//!   (checking the file's optimal lengths) or with a colony (success rate, length ratios, and cost
//!   ratios: each route's length + fuzzy weight over its query's best cost, from the exact Pareto
//!   front of that query within `--max-labels`; a query past the budget has none, and the summary
//!   counts it).

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::time::Instant;

use anyhow::anyhow;
use clap::{Args, ValueEnum};
use serde_json::json;

use super::scen_report::{QueryRow, ScenMeta, scen_summary, scen_text};
use super::{AcoArgs, Failure, bad, io, limits};
use crate::aco::{self, Algorithm};
use crate::baseline;
use crate::experiment;
use crate::map::formats::{self, Format, LoadOptions, ros, scen::Scenario};
use crate::map::{CSpace, GridMap, Moves};

/// What unknown cells of a ROS map (or bare PGM) become.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Unknown {
    /// Unknown cells are obstacles (the default).
    Obstacle,
    /// Unknown cells are free.
    Free,
}

/// `acotc convert IN OUT`.
#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// Input map: `.json`, `.map`, `.yaml`/`.yml` (ROS), `.pgm`, `.png`, `.jpg`/`.jpeg`.
    pub input: PathBuf,
    /// Output map: `.json`, `.map`, `.yaml` (writes the `.pgm` beside it), `.pgm`, `.png`.
    pub output: PathBuf,
    /// Robot radius in cm; stored as radius in cells (radius / cell size) in `.json` and `.yaml` output.
    #[arg(long, value_parser = limits::radius_cm, help = limits::RADIUS_CM.help("Robot radius in cm, at most half the map's diagonal; stored as radius in cells (radius / cell size) in `.json` and `.yaml` output."))]
    pub radius_cm: Option<f64>,
    /// Downscale to cells of about this size in cm (blocks of whole cells; any obstacle blocks a cell).
    #[arg(long, value_parser = limits::cell_cm, help = limits::CELL_CM.help("Downscale to cells of about this size in cm (blocks of whole cells; any obstacle blocks a cell)."))]
    pub cell_cm: Option<f64>,
    /// Pictures: pixels darker than this fraction of white are obstacles.
    #[arg(long, default_value_t = 0.5, value_parser = limits::threshold, help = limits::THRESHOLD.help("Pictures: pixels darker than this fraction of white are obstacles."))]
    pub threshold: f64,
    /// Pictures and bare `.pgm`: the size of one pixel in cm.
    #[arg(long, default_value_t = crate::map::DEFAULT_CELL_CM, value_parser = limits::cell_cm, help = limits::CELL_CM.help("Pictures and bare `.pgm`: the size of one pixel in cm."))]
    pub pixel_cm: f64,
    /// ROS maps: what unknown cells become.
    #[arg(long, value_enum, default_value_t = Unknown::Obstacle)]
    pub unknown: Unknown,
}

/// Which planner `acotc scen` runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ScenAlgo {
    /// The exact optimal baseline (A*): checks every optimal length of the file.
    Optimal,
    /// Simple ACO.
    Saco,
    /// SACOdm.
    Sacodm,
    /// MAX–MIN Ant System.
    Mmas,
    /// Ant Colony System.
    Acs,
}

/// `acotc scen FILE.scen`.
#[derive(Debug, Args)]
#[command(mut_arg("algo", |a| a.long("aco-algo").hide(true)))]
pub struct ScenArgs {
    /// Scenario file (Moving AI `.scen`).
    pub file: PathBuf,
    /// The map; by default the one the scenario names, looked up from the scenario file's folder.
    #[arg(long)]
    pub map: Option<PathBuf>,
    /// Planner [default: optimal; with --params, the file's algorithm].
    #[arg(long = "algo", value_enum)]
    pub method: Option<ScenAlgo>,
    /// Colony options (for saco / sacodm).
    #[command(flatten)]
    pub aco: AcoArgs,
    /// Run only the first N scenarios.
    #[arg(long, value_parser = super::limits::queries, help = super::limits::QUERIES.help("Run only the first N scenarios."))]
    pub limit: Option<usize>,
    /// Run N scenarios spread evenly over the file (every bucket, short and long queries).
    #[arg(long, conflicts_with = "limit", value_parser = super::limits::queries, help = super::limits::QUERIES.help("Run N scenarios spread evenly over the file (every bucket, short and long queries)."))]
    pub sample: Option<usize>,
    /// ACO: stop a query's colony after the first epoch that ends past this many milliseconds.
    #[arg(long, value_parser = limits::query_ms, help = limits::QUERY_MS.help("ACO: stop a query's colony after the first epoch that ends past this many milliseconds."))]
    pub query_ms: Option<f64>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// No progress bar on stderr (there is none when stderr is not a terminal either).
    #[arg(long)]
    pub quiet: bool,
    /// Threads for the queries (default: every core); the results are the same for any number.
    #[arg(long, value_parser = super::limits::jobs, help = super::limits::JOBS.help("Threads for the queries (default: every core); the results are the same for any number."))]
    pub jobs: Option<u16>,
    /// Run only share K of N (queries K, K+N, …; K from 0); `acotc merge` joins the JSON outputs.
    #[arg(long, value_parser = super::batch::parse_shard)]
    pub shard: Option<(usize, usize)>,
    /// ACO: the best cost of each query, beside which its route's cost is measured.
    #[command(flatten)]
    pub reference: super::pareto::ReferenceArgs,
    /// Movement rule: 8 (Moving AI's, no corner cutting; the default), 8-corner or 4. With a rule
    /// other than 8 the file's optimal lengths (Moving AI's rule) are replaced by the exact optimum
    /// of each query under the rule.
    #[arg(long, value_parser = super::described::<Moves>(Moves::ALL.map(|m| (m.name(), m.describe()))))]
    pub moves: Option<Moves>,
    /// `--ompl-log FILE`, `--db FILE.sqlite`: one run per query for OMPL's tools.
    #[command(flatten)]
    pub ompl: super::bench_log::OmplArgs,
}

/// Runs `acotc convert`.
///
/// # Errors
/// A bad-input [`Failure`] (exit 2) naming the file and the problem.
pub fn convert(a: ConvertArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let in_format = Format::from_path(&a.input).map_err(bad)?;
    let out_format = Format::from_path(&a.output).map_err(bad)?;
    let mut options = LoadOptions::default();
    options.ros.unknown_is_obstacle = a.unknown == Unknown::Obstacle;
    options.image.threshold = a.threshold;
    options.image.pixel_cm = a.pixel_cm;
    options.cell_cm = a.cell_cm;
    // A ROS input keeps its metadata (origin, thresholds) for a ROS output.
    let (mut map, meta) = if in_format == Format::Ros {
        let r = ros::load_with(&a.input, &options.ros).map_err(bad)?;
        let m = match a.cell_cm {
            Some(cm) => formats::coarsen(&r.map, cm).map_err(bad)?,
            None => r.map,
        };
        (m, Some(r.meta))
    } else {
        (formats::load_with(&a.input, &options).map_err(bad)?, None)
    };
    if let Some(cm) = a.radius_cm {
        map.set_robot_radius(cm / map.cell_size_cm()).map_err(|e| bad(anyhow!("--radius-cm {cm}: {e}")))?;
    }
    match (out_format, meta) {
        (Format::Ros, Some(meta)) => ros::save_with(&map, &a.output, &meta).map_err(bad)?,
        _ => formats::save(&map, &a.output).map_err(bad)?,
    }
    if matches!(out_format, Format::MovingAi | Format::Pgm | Format::Image) && map.robot_radius() > 0.0 {
        eprintln!(
            "note: {} keeps only the obstacles; the robot radius ({:.3} cells) and cell size are not stored",
            out_format.name(),
            map.robot_radius()
        );
    }
    if out_format != Format::Native && map.moves() != Moves::Eight {
        eprintln!(
            "note: {} does not store the movement rule ({}); it loads as moves 8 (give --moves to run it as before)",
            out_format.name(),
            map.moves().label()
        );
    }
    writeln!(
        out,
        "{} ({}) -> {} ({}): {} × {} cells of {} cm, {} obstacles, robot radius {} cells",
        a.input.display(),
        in_format.name(),
        a.output.display(),
        out_format.name(),
        map.width(),
        map.height(),
        map.cell_size_cm(),
        map.obstacle_count(),
        map.robot_radius()
    )
    .map_err(io)?;
    Ok(())
}

/// The places where the map a scenario names may be, in the order they are tried.
pub fn map_candidates(scen_file: &Path, name: &str) -> Vec<PathBuf> {
    let dir = scen_file.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let base = Path::new(name).file_name().map(PathBuf::from).unwrap_or_else(|| PathBuf::from(name));
    let sub = dir.file_name().map(PathBuf::from);
    let mut v = vec![dir.join(name), dir.join(&base)];
    if let Some(own) = scen_file.file_name().and_then(|f| f.to_str()).and_then(|f| f.strip_suffix(".scen")) {
        v.push(dir.join(own));
    }
    let mut a = Some(dir);
    for _ in 0..3 {
        let Some(d) = a.and_then(Path::parent) else { break };
        let d = if d.as_os_str().is_empty() { Path::new("..") } else { d };
        v.push(d.join(name));
        v.push(d.join(&base));
        v.push(d.join("maps").join(name));
        v.push(d.join("maps").join(&base));
        if let Some(s) = &sub {
            v.push(d.join("maps").join(s).join(&base));
        }
        a = Some(d);
    }
    let mut seen = std::collections::HashSet::new();
    v.retain(|p| seen.insert(p.clone()));
    v
}

/// The queries `--limit N` (the first N) or `--sample N` (N spread evenly) choose.
pub fn choose(mut scens: Vec<Scenario>, limit: Option<usize>, sample: Option<usize>) -> Vec<Scenario> {
    if let Some(n) = limit {
        scens.truncate(n);
    }
    if let Some(n) = sample
        && n < scens.len()
    {
        let len = scens.len();
        scens = (0..n).map(|i| scens[i * len / n].clone()).collect();
    }
    scens
}

/// The map a scenario file names, looked up from its folder ([`map_candidates`]).
///
/// # Errors
/// Bad input naming the places tried.
pub fn find_map(scen_file: &Path, name: &str) -> Result<PathBuf, Failure> {
    let c = map_candidates(scen_file, name);
    c.iter().find(|p| p.is_file()).cloned().ok_or_else(|| {
        let tried: Vec<String> = c.iter().take(6).map(|p| p.display().to_string()).collect();
        bad(anyhow!(
            "{}: cannot find the map '{name}' it names (tried {}, …); give it with --map",
            scen_file.display(),
            tried.join(", ")
        ))
    })
}

impl ScenArgs {
    /// The planner: `--algo`, else the parameter file's algorithm, else the optimal baseline.
    pub fn planner(&self) -> ScenAlgo {
        self.method.unwrap_or_else(|| match self.aco.params.as_ref().map(|p| p.algorithm) {
            Some(Algorithm::Saco) => ScenAlgo::Saco,
            Some(Algorithm::Sacodm) => ScenAlgo::Sacodm,
            Some(Algorithm::Mmas) => ScenAlgo::Mmas,
            Some(Algorithm::Acs) => ScenAlgo::Acs,
            None => ScenAlgo::Optimal,
        })
    }
}

/// Runs `acotc scen`.
///
/// # Errors
/// A bad-input [`Failure`] (exit 2) for an unreadable scenario file or map, a scenario made for
/// another map size, bad options; exit 1 when `--algo optimal` finds a mismatch.
pub fn scen(a: ScenArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let started = super::bench_log::Started::now();
    let method = a.planner();
    let scens = choose(formats::scen::load(&a.file).map_err(bad)?, a.limit, a.sample);
    let mut params = a.aco.params_for(Some(match method {
        ScenAlgo::Saco => Algorithm::Saco,
        ScenAlgo::Sacodm | ScenAlgo::Optimal => Algorithm::Sacodm,
        ScenAlgo::Mmas => Algorithm::Mmas,
        ScenAlgo::Acs => Algorithm::Acs,
    }));
    params.keep_routes = false;
    if method != ScenAlgo::Optimal {
        params.validate().map_err(Failure::from)?;
    }
    let shard = a.shard.unwrap_or((0, 1));
    let chosen: Vec<usize> = (shard.0..scens.len()).step_by(shard.1).collect();
    let mut maps: BTreeMap<String, (PathBuf, GridMap, CSpace)> = BTreeMap::new();
    for &i in &chosen {
        let s = &scens[i];
        let key = if a.map.is_some() { String::new() } else { s.map.clone() };
        if !maps.contains_key(&key) {
            let path = match &a.map {
                Some(p) => p.clone(),
                None => find_map(&a.file, &s.map)?,
            };
            let mut m = formats::load(&path).map_err(bad)?;
            if let Some(rule) = a.moves {
                m.set_moves(rule);
            }
            let cs = CSpace::new(&m);
            maps.insert(key.clone(), (path, m, cs));
        }
        let Some((path, map, _)) = maps.get(&key) else { continue };
        crate::tune::eval::check_scenario_size(s, &a.file, map, &path.display().to_string()).map_err(bad)?;
    }
    let bar = super::batch::progress_bar(chosen.len(), a.quiet || chosen.len() < 2, "scen");
    let reference = a.reference.front_options();
    let path_cost = crate::fuzzy::PathCost::paper(params.k);
    let t_all = Instant::now();
    let work = |j: usize, _stop: &std::sync::atomic::AtomicBool| {
        let i = chosen[j];
        let s = &scens[i];
        let key = if a.map.is_some() { "" } else { s.map.as_str() };
        let mut optimal = s.optimal;
        let (q, best) = match maps.get(key) {
            Some((_, map, cs)) => {
                optimal = rule_optimum(cs, s);
                let q = run_query(&a, method, &params, map, cs, s, i);
                // The colony's routes beside the query's best cost, searched apart from the query's time.
                let best = reference.filter(|_| method != ScenAlgo::Optimal).map(|opts| {
                    experiment::best_cost(cs, s.start, s.goal, &path_cost, &opts, &mut |_| true).map(|(b, _)| b)
                });
                (q, best)
            }
            None => (Query { length: None, cost: None, why: Some("map not loaded".to_string()), ms: 0.0 }, None),
        };
        let (best_cost, reference_ms, reference_error) = match &best {
            Some(Ok(b)) => (Some(b.best_cost), Some(b.elapsed_ms), None),
            Some(Err(e)) => (None, None, Some(e.to_string())),
            None => (None, None, None),
        };
        let cost_ratio = match (&best, q.cost) {
            (Some(Ok(b)), Some(c)) => Some(b.ratio(c)),
            _ => None,
        };
        QueryRow {
            index: i,
            line: s.line,
            bucket: s.bucket,
            optimal,
            length: q.length,
            ms: q.ms,
            why: q.why,
            cost: q.cost,
            best_cost,
            cost_ratio,
            reference_ms,
            reference_error,
        }
    };
    let cancel = super::interrupt::on_ctrl_c("scen: Ctrl-C: stopping; the finished queries are reported");
    let jobs = super::batch::jobs(a.jobs);
    let rows: Vec<QueryRow> =
        crate::experiment::batch(chosen.len(), jobs, work, |_, _| bar.inc(1), || cancel.load(Ordering::Relaxed))
            .into_iter()
            .flatten()
            .collect();
    bar.finish_and_clear();
    let cancelled = super::batch::cancelled_after(&cancel, rows.len(), chosen.len(), "queries");
    let meta = ScenMeta {
        file: a.file.display().to_string(),
        maps: maps.values().map(|(p, _, _)| p.display().to_string()).collect(),
        algorithm: match method {
            ScenAlgo::Optimal => "optimal".to_string(),
            _ => params.algorithm.name().to_string(),
        },
        seed: a.aco.seed,
        params: if method == ScenAlgo::Optimal { serde_json::Value::Null } else { json!(params) },
        elapsed_ms: t_all.elapsed().as_secs_f64() * 1e3,
        shard,
        moves: maps.values().next().map_or(a.moves.unwrap_or_default(), |(_, m, _)| m.moves()),
    };
    let colony = (method != ScenAlgo::Optimal).then_some(&params);
    a.ompl.write(|| super::bench_log::scen_log(&meta, &rows, colony, a.query_ms, &started.context()))?;
    let v = scen_summary(&meta, &rows);
    if a.json {
        writeln!(out, "{v}").map_err(io)?;
    } else {
        write!(out, "{}", scen_text(&v)).map_err(io)?;
    }
    let mismatches = v["mismatches"].as_u64().unwrap_or(0);
    if method == ScenAlgo::Optimal && mismatches > 0 {
        let n = rows.len();
        return Err(super::no_route(anyhow!("{mismatches} of {n} optimal lengths do not match the file")));
    }
    cancelled.map_or(Ok(()), Err)
}

/// The optimal length of query `s` under the rule of `cs`: the file's for Moving AI's rule
/// ([`Moves::Eight`]), otherwise the exact optimum under the rule (the file's when there is none,
/// and the query then fails).
pub fn rule_optimum(cs: &CSpace, s: &Scenario) -> f64 {
    if cs.rule() == Moves::Eight {
        return s.optimal;
    }
    baseline::optimal(cs, s.start, s.goal).map_or(s.optimal, |o| o.length)
}

/// What one query gave: the route's length and paper cost (`None`: no route; the cost also for
/// `--algo optimal`), why not, and the time.
struct Query {
    length: Option<f64>,
    cost: Option<f64>,
    why: Option<String>,
    ms: f64,
}

fn run_query(
    a: &ScenArgs,
    method: ScenAlgo,
    params: &aco::Params,
    map: &GridMap,
    cs: &CSpace,
    s: &Scenario,
    i: usize,
) -> Query {
    if method == ScenAlgo::Optimal {
        let t0 = Instant::now();
        let (length, why) = match baseline::optimal(cs, s.start, s.goal) {
            Some(o) => (Some(o.length), None),
            None => (None, Some("no route".into())),
        };
        return Query { length, cost: None, why, ms: t0.elapsed().as_secs_f64() * 1e3 };
    }
    // The same run as `acotc tune`'s evaluator: same map, seed and deadline, so the same routes.
    let o = crate::tune::eval::run_query(map, params, s.start, s.goal, a.aco.seed.wrapping_add(i as u64), a.query_ms);
    Query { length: o.length, cost: o.cost, why: o.why, ms: o.ms }
}
