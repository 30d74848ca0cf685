//! The one evaluator of a colony on scenario queries: `acotc scen` runs each query through
//! [`run_query`], and `acotc tune` scores its trials and reports its held-out split through
//! [`evaluate`], which calls the same function with the same seeds, so `scen --params FILE`
//! prints the figures `tune` printed.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use crate::aco::{self, Params};
use crate::experiment::BesideOptimum;
use crate::map::formats::scen::Scenario;
use crate::map::{Cell, GridMap};

/// One query: a start and goal on one of the set's maps, with its optimal length.
#[derive(Clone, Debug, PartialEq)]
pub struct Query {
    /// Which map of the [`QuerySet`].
    pub map: usize,
    /// Its index among its file's chosen queries (after `--limit` / `--sample`): the colony runs
    /// with seed `seed + index`, as `acotc scen` does.
    pub index: usize,
    /// Its line in the scenario file (0 for generated queries).
    pub line: usize,
    /// Its bucket.
    pub bucket: u32,
    /// Start cell.
    pub start: Cell,
    /// Goal cell.
    pub goal: Cell,
    /// The optimal length.
    pub optimal: f64,
}

impl Query {
    /// Query `index` of the set's map `map`, from a line of a scenario file.
    pub fn from_scenario(map: usize, index: usize, s: &Scenario) -> Query {
        Query { map, index, line: s.line, bucket: s.bucket, start: s.start, goal: s.goal, optimal: s.optimal }
    }
}

/// Checks that the scenario line `s` of `file` is for a map of `grid`'s size (`what` names the map
/// in the message, e.g. its path or "the current map").
///
/// # Errors
/// A [`crate::map::MapError::Parse`] naming the scenario file and line: "the scenario is for a
/// W × H map, but WHAT is w × h".
pub fn check_scenario_size(s: &Scenario, file: &Path, grid: &GridMap, what: &str) -> Result<(), crate::map::MapError> {
    if (s.width, s.height) == (grid.width(), grid.height()) {
        return Ok(());
    }
    Err(crate::map::MapError::parse(
        file,
        s.line,
        format!(
            "the scenario is for a {} × {} map, but {what} is {} × {}",
            s.width,
            s.height,
            grid.width(),
            grid.height()
        ),
    ))
}

/// Queries and the maps they run on.
#[derive(Clone, Debug, Default)]
pub struct QuerySet {
    /// `(file, map)`: where each map came from, and the map.
    pub maps: Vec<(PathBuf, GridMap)>,
    /// The queries.
    pub queries: Vec<Query>,
}

impl QuerySet {
    /// The queries with an even index (`scen --shard 0/2`) and those with an odd one
    /// (`scen --shard 1/2`): the training and the held-out split.
    pub fn split(&self) -> (QuerySet, QuerySet) {
        let part = |odd: bool| QuerySet {
            maps: self.maps.clone(),
            queries: self.queries.iter().filter(|q| (q.index % 2 == 1) == odd).cloned().collect(),
        };
        (part(false), part(true))
    }
}

/// What one query gave.
#[derive(Clone, Debug, PartialEq)]
pub struct QueryOutcome {
    /// The route's length (`None`: no route).
    pub length: Option<f64>,
    /// The route's paper cost, length + fuzzy weight ([`crate::experiment::paper_cost`]).
    pub cost: Option<f64>,
    /// Planning time in ms, measured around the query.
    pub ms: f64,
    /// Why no route was found.
    pub why: Option<String>,
    /// Ant steps walked.
    pub steps: u64,
}

struct Deadline {
    t0: Instant,
    ms: Option<f64>,
}

impl aco::Observer for Deadline {
    fn epoch(&mut self, _r: &aco::EpochRecord) -> aco::Control {
        match self.ms {
            Some(ms) if self.t0.elapsed().as_secs_f64() * 1e3 > ms => aco::Control::Stop,
            _ => aco::Control::Continue,
        }
    }
}

/// Runs the colony once on `map` from `start` to `goal` with `seed`; with `query_ms`, the colony
/// stops after the first epoch that ends past that many ms.
pub fn run_query(
    map: &GridMap,
    params: &Params,
    start: Cell,
    goal: Cell,
    seed: u64,
    query_ms: Option<f64>,
) -> QueryOutcome {
    let t0 = Instant::now();
    let (length, cost, why, steps) = if start == goal {
        (Some(0.0), Some(0.0), None, 0)
    } else {
        let mut m = map.clone();
        m.set_start(start);
        m.set_target(goal);
        let mut rng = crate::experiment::rng(seed);
        match aco::run(&m, params, &mut rng, &mut Deadline { t0, ms: query_ms }) {
            Ok(r) if !r.path.is_empty() => match valid_route(&m, &r.path, r.cost.length) {
                Ok(()) => (Some(r.cost.length), Some(crate::experiment::paper_cost(&r.cost)), None, r.total_steps),
                Err(why) => (None, None, Some(format!("invalid route: {why}")), r.total_steps),
            },
            Ok(r) => (None, None, Some("no ant reached the goal".into()), r.total_steps),
            Err(e) => (None, None, Some(e.to_string()), 0),
        }
    };
    QueryOutcome { length, cost, ms: t0.elapsed().as_secs_f64() * 1e3, why, steps }
}

/// Checks a planner's route on `map` (its start and target, robot radius and movement rule): it
/// runs from the start to the target through the C-space with legal moves, and is as long as the
/// planner says. A benchmark counts a route that fails as unanswered.
fn valid_route(map: &GridMap, path: &[Cell], length: f64) -> Result<(), String> {
    if path.first() != Some(&map.start()) || path.last() != Some(&map.target()) {
        return Err(format!("it does not run from {:?} to {:?}", map.start(), map.target()));
    }
    let walked = crate::map::CSpace::new(map).route_length(path).map_err(|e| e.to_string())?;
    if (walked - length).abs() > 1e-6 * walked.max(1.0) {
        return Err(format!("reported length {length} but the route is {walked} long"));
    }
    Ok(())
}

/// Runs every query of `set` on `jobs` threads (query `q` with seed `seed + q.index`); the
/// results do not depend on `jobs`. `on_done` hears of each finished query; when `cancelled`
/// says so, the queries not started are left `None`.
pub fn evaluate(
    set: &QuerySet,
    params: &Params,
    seed: u64,
    jobs: usize,
    mut on_done: impl FnMut(usize),
    cancelled: impl FnMut() -> bool,
) -> Vec<Option<QueryOutcome>> {
    let mut params = params.clone();
    params.keep_routes = false;
    let work = |j: usize, _stop: &AtomicBool| {
        let q = &set.queries[j];
        let map = &set.maps[q.map].1;
        run_query(map, &params, q.start, q.goal, seed.wrapping_add(q.index as u64), None)
    };
    crate::experiment::batch(set.queries.len(), jobs, work, |i, _| on_done(i), cancelled)
}

/// A failed query counts as this ratio in [`Figures::score`].
pub const UNANSWERED_RATIO: f64 = 3.0;

/// The figures of a set of outcomes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Figures {
    /// Queries.
    pub queries: usize,
    /// Queries answered with a route.
    pub answered: usize,
    /// Mean length / optimal over the answered queries (as `acotc scen` reports it).
    pub mean_ratio: Option<f64>,
    /// Mean planning time per query, ms.
    pub mean_ms: f64,
    /// Mean ant steps per query.
    pub mean_steps: f64,
    /// What the search minimises: the mean ratio over all queries, a failed one counting as
    /// [`UNANSWERED_RATIO`].
    pub score: f64,
}

impl Figures {
    /// The figures of `outcomes` of `queries` (same order); `None` when any is missing.
    pub fn of(queries: &[Query], outcomes: &[Option<QueryOutcome>]) -> Option<Figures> {
        let n = queries.len();
        let (mut answered, mut sum, mut ms, mut steps, mut score) = (0, 0.0, 0.0, 0.0, 0.0);
        for (q, o) in queries.iter().zip(outcomes) {
            let o = o.as_ref()?;
            ms += o.ms;
            steps += o.steps as f64;
            match o.length {
                Some(d) => {
                    let r = BesideOptimum::new(d, q.optimal).ratio;
                    answered += 1;
                    sum += r;
                    score += r.min(UNANSWERED_RATIO);
                }
                None => score += UNANSWERED_RATIO,
            }
        }
        let per = |x: f64| if n > 0 { x / n as f64 } else { 0.0 };
        Some(Figures {
            queries: n,
            answered,
            mean_ratio: (answered > 0).then(|| sum / answered as f64),
            mean_ms: per(ms),
            mean_steps: per(steps),
            score: if n > 0 { score / n as f64 } else { 1.0 },
        })
    }

    /// As the parameter file stores them.
    pub fn to_split(self) -> crate::params_file::SplitFigures {
        crate::params_file::SplitFigures {
            queries: self.queries,
            answered: self.answered,
            mean_ratio: self.mean_ratio,
            mean_ms: self.mean_ms,
        }
    }
}

/// `n` random queries on `map` (its robot radius included): start and goal drawn among the free
/// cells with `seed`, kept when a route joins them, each with its optimal length. Fewer than `n`
/// when the map has too few joined pairs (at most `20 n` draws).
pub fn random_queries(map: &GridMap, n: usize, seed: u64) -> QuerySet {
    use rand::RngExt;
    let cs = crate::map::CSpace::new(map);
    let w = cs.width();
    let free: Vec<Cell> =
        cs.free_mask().iter().enumerate().filter(|(_, f)| **f).map(|(i, _)| ((i % w) as i32, (i / w) as i32)).collect();
    let mut queries = Vec::new();
    let mut rng = crate::experiment::rng(seed);
    if free.len() >= 2 {
        for _ in 0..20 * n {
            if queries.len() == n {
                break;
            }
            let (a, b) = (free[rng.random_range(0..free.len())], free[rng.random_range(0..free.len())]);
            if a == b {
                continue;
            }
            if let Some(o) = crate::baseline::optimal(&cs, a, b) {
                let index = queries.len();
                queries.push(Query { map: 0, index, line: 0, bucket: 0, start: a, goal: b, optimal: o.length });
            }
        }
    }
    QuerySet { maps: vec![(PathBuf::from(map.name()), map.clone())], queries }
}
