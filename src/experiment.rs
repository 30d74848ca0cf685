//! Repeated seeded runs and the statistics the paper reports, shared by the CLI and the GUI.
//!
//! Run `i` of an experiment uses seed `seed + i`, so any single run can be replayed with
//! `acotc run … --seed S`. Runs may go on several threads ([`batch`]): each run still uses its own
//! seed and the results come back in index order, so any number of jobs gives the same results.
//!
//! Every route is judged twice: its length beside the shortest route ([`BesideOptimum`]), and its
//! paper cost ([`paper_cost`]) beside the best cost `Y` over the Pareto front of (length, effort)
//! ([`BestCost`], computed once per query by [`best_cost`]).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use rand::SeedableRng;
use serde::{Deserialize, Serialize};

use crate::aco::{self, Observer, Params, PlanError};
use crate::baseline;
use crate::fuzzy::{CostParts, PathCost};
use crate::map::{CSpace, Cell, GridMap};
use crate::pareto::{self, CostReference, FrontError, FrontOptions};

/// The generator behind every seeded run: PCG64, seeded with `seed_from_u64`.
pub type SeededRng = rand_pcg::Pcg64;

/// The generator for `seed`.
pub fn rng(seed: u64) -> SeededRng {
    SeededRng::seed_from_u64(seed)
}

/// Two lengths closer than this count as equal (routes are sums of 1 and √2).
pub const LENGTH_EPS: f64 = 1e-6;

/// A route's length beside the optimal length under the same rules: the one place this is computed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BesideOptimum {
    /// The route's length.
    pub length: f64,
    /// The optimal length.
    pub optimal_length: f64,
    /// `length / optimal_length` (1 when both are 0, infinite when only the optimum is 0).
    pub ratio: f64,
    /// `100 × (ratio − 1)`.
    pub gap_percent: f64,
    /// Whether the route is as short as the optimum (within [`LENGTH_EPS`]).
    pub optimal: bool,
}

impl BesideOptimum {
    /// `length` beside `optimal_length`.
    pub fn new(length: f64, optimal_length: f64) -> Self {
        let ratio = if optimal_length > 0.0 {
            length / optimal_length
        } else if length <= LENGTH_EPS {
            1.0
        } else {
            f64::INFINITY
        };
        Self {
            length,
            optimal_length,
            ratio,
            gap_percent: 100.0 * (ratio - 1.0),
            optimal: length <= optimal_length + LENGTH_EPS,
        }
    }
}

/// The paper's cost of a route: `length + fuzzy weight`, without the clearance term (which is not
/// in the paper): what [`BestCost::best_cost`] bounds.
#[must_use]
pub fn paper_cost(c: &CostParts) -> f64 {
    c.length + c.fuzzy_weight
}

/// The best fuzzy cost of a query, beside which routes are judged: the cheapest route of the
/// Pareto front of (length, effort) and a proven bound below every route ([`CostReference`], whose
/// fields and [`CostReference::ratio`] it shows through `Deref`), and what finding it took.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BestCost {
    /// `Y`, `Z`, exactness and the best-cost route's figures (serialised inline; the route itself
    /// is not kept).
    #[serde(flatten)]
    pub reference: CostReference,
    /// Labels the search generated.
    pub labels: usize,
    /// Time of the search and the bound, in ms.
    pub elapsed_ms: f64,
}

impl BestCost {
    /// The figures of `r`, found in `elapsed_ms` with `labels` labels, without its route (a summary
    /// keeps the figures only, so that it reads back from its JSON as it was).
    #[must_use]
    pub fn from_reference(r: &CostReference, labels: usize, elapsed_ms: f64) -> BestCost {
        BestCost { reference: CostReference { path: Vec::new(), ..r.clone() }, labels, elapsed_ms }
    }
}

impl std::ops::Deref for BestCost {
    type Target = CostReference;
    fn deref(&self) -> &CostReference {
        &self.reference
    }
}

/// The best cost from `start` to `target` by `cost` ([`pareto::reference`], `D0` the straight
/// line between them), timed; `keep_going(labels)` may cancel it.
///
/// # Errors
/// [`FrontError`]: a blocked end, no route, the label budget, a cancel.
pub fn best_cost(
    cs: &CSpace,
    start: Cell,
    target: Cell,
    cost: &PathCost,
    opts: &FrontOptions,
    keep_going: &mut dyn FnMut(usize) -> bool,
) -> Result<(BestCost, CostReference), FrontError> {
    let t0 = Instant::now();
    let (front, r) = pareto::reference(cs, start, target, cost, opts, keep_going)?;
    Ok((BestCost::from_reference(&r, front.labels, t0.elapsed().as_secs_f64() * 1e3), r))
}

/// The label budget of the best cost beside a colony's routes ([`run_experiment_jobs`],
/// [`crate::compare::compare`], `acotc run` and `scen`), smaller than the one of an explicit
/// search ([`pareto::DEFAULT_MAX_LABELS`]): past it the search costs about 2–4 s and 250 MB on a
/// 512 × 512 map (the heuristics alone take about 1 s there), and the cost ratio is left out.
pub const REFERENCE_MAX_LABELS: usize = 2_000_000;

/// Mean and worst (largest) of `ratios`, `None` for none.
#[must_use]
pub fn mean_and_worst(ratios: &[f64]) -> (Option<f64>, Option<f64>) {
    let mean = (!ratios.is_empty()).then(|| ratios.iter().sum::<f64>() / ratios.len() as f64);
    (mean, ratios.iter().copied().reduce(f64::max))
}

/// The number of jobs `--jobs` means by default: every core.
pub fn all_cores() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZero::get)
}

/// Runs `work(i, stop)` for `i in 0..n` on `jobs` threads (a rayon pool of its own) and returns the
/// results in index order; `None` for runs skipped after a cancel.
///
/// - `on_done(i, &result)` is called on the calling thread as each run finishes (in finishing order).
/// - `cancelled()` is polled on the calling thread between finishes (at least every 50 ms);
///   once it says `true`, `stop` is set for the running work and no new run starts.
///
/// Neither callback needs to be `Send`, so a GUI worker thread can pass its own state.
pub fn batch<T, W, D, C>(n: usize, jobs: usize, work: W, mut on_done: D, mut cancelled: C) -> Vec<Option<T>>
where
    T: Send,
    W: Fn(usize, &AtomicBool) -> T + Sync,
    D: FnMut(usize, &T),
    C: FnMut() -> bool,
{
    let mut out: Vec<Option<T>> = (0..n).map(|_| None).collect();
    if n == 0 {
        return out;
    }
    let stop = AtomicBool::new(false);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs.clamp(1, n)).build();
    let (tx, rx) = mpsc::channel::<(usize, T)>();
    std::thread::scope(|scope| {
        let (stop, work) = (&stop, &work);
        let runner = scope.spawn(move || {
            let each = |i: usize| {
                if !stop.load(Ordering::Relaxed) {
                    let _ = tx.send((i, work(i, stop)));
                }
            };
            match pool {
                Ok(pool) => pool.install(|| {
                    use rayon::prelude::*;
                    (0..n).into_par_iter().for_each_with(each, |each, i| each(i));
                }),
                // No pool (threads unavailable): run here, one after another.
                Err(_) => (0..n).for_each(each),
            }
        });
        loop {
            match rx.recv_timeout(Duration::from_millis(50)) {
                Ok((i, r)) => {
                    on_done(i, &r);
                    out[i] = Some(r);
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {}
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
            }
            if !stop.load(Ordering::Relaxed) && cancelled() {
                stop.store(true, Ordering::Relaxed);
            }
        }
        if let Err(panic) = runner.join() {
            std::panic::resume_unwind(panic);
        }
    });
    out
}

/// An observer that stops a run when a batch's `stop` flag is set.
pub struct StopFlag<'a>(pub &'a AtomicBool);
impl Observer for StopFlag<'_> {
    fn cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// One run of an experiment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Its seed.
    pub seed: u64,
    /// Route cost (length + fuzzy weight).
    pub cost: f64,
    /// Route length.
    pub length: f64,
    /// Route Effort.
    pub effort: f64,
    /// Fuzzy weight.
    pub fuzzy_weight: f64,
    /// Epochs run.
    pub epochs_run: usize,
    /// Wall time of the run in ms.
    pub elapsed_ms: f64,
    /// Whether the route is as short as the optimal route.
    pub optimal: bool,
    /// Ant steps walked in the run (the work behind the time).
    pub total_steps: u64,
    /// The route's paper cost ([`paper_cost`]) over the best cost [`Summary::cost_reference`]
    /// (`None` without a reference).
    #[serde(default)]
    pub cost_ratio: Option<f64>,
    /// How the run learned ([`Learning`]: `improvement`, `epochs_to_within_1pct`).
    #[serde(flatten)]
    pub learning: Learning,
    /// The epoch (1-based) in which the best route was found.
    #[serde(default)]
    pub epochs_to_best: usize,
    /// Best-so-far cost after each epoch (`None` before the first route); kept for the benchmark
    /// logs ([`crate::ompl`]), not in the JSON.
    #[serde(default, skip_serializing)]
    pub best_so_far: Vec<Option<f64>>,
}

/// A route within this share of the shortest length counts as found by
/// [`Learning::epochs_to_within_1pct`].
pub const NEAR_OPTIMUM: f64 = 0.01;

/// How much a run learned: how far its routes got beyond what the first epoch's ants walked.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Learning {
    /// `1 − final length / first-epoch length`: the final length is the returned route's; the
    /// first-epoch length is the shortest route an ant of the first epoch with any arrival (epoch 0
    /// unless no ant arrived in it) returned, after the helpers that work on each ant's route (the
    /// shortcut, the corridor search) but before relinking. 0: no better than the first epoch; it
    /// can be below 0 when the fuzzy objective prefers a longer, less winding route. `None` without
    /// a route or when the first length is 0.
    pub improvement: Option<f64>,
    /// The first epoch, counted from 1, after which the shortest route walked so far (any ant's
    /// route, or the returned route from the epoch that found it) is within [`NEAR_OPTIMUM`] of
    /// the shortest length; `None` when no epoch got there. The length, not the colony's
    /// objective, decides, so a colony ranking by the fuzzy cost counts as soon as it walked such
    /// a route.
    pub epochs_to_within_1pct: Option<usize>,
}

impl Learning {
    /// The learning figures of `r` beside the shortest length `optimal_length`.
    #[must_use]
    pub fn of(r: &aco::RunResult, optimal_length: f64) -> Learning {
        let first = r
            .history
            .iter()
            .map(|h| h.ants.iter().filter_map(|a| a.cost.map(|c| c.length)).reduce(f64::min))
            .find(Option::is_some)
            .flatten();
        let improvement = first.filter(|&f| f > 0.0 && !r.path.is_empty()).map(|f| 1.0 - r.cost.length / f);
        let limit = optimal_length * (1.0 + NEAR_OPTIMUM) + LENGTH_EPS;
        let epochs_to_within_1pct =
            shortest_so_far(r).iter().position(|l| l.is_some_and(|l| l <= limit)).map(|e| e + 1);
        Learning { improvement, epochs_to_within_1pct }
    }
}

/// The length of the shortest route walked up to each epoch of `r`'s history: every ant's route
/// (as judged, after the per-ant helpers) and, from the epoch that found it on, the returned route
/// (which relinking may have made without any ant walking it); `None` before the first route.
#[must_use]
pub fn shortest_so_far(r: &aco::RunResult) -> Vec<Option<f64>> {
    let mut best: Option<f64> = None;
    r.history
        .iter()
        .map(|h| {
            let returned = (h.epoch >= r.best_epoch && !r.path.is_empty()).then_some(r.cost.length);
            for l in h.ants.iter().filter_map(|a| a.cost.map(|c| c.length)).chain(returned) {
                best = Some(best.map_or(l, |b| b.min(l)));
            }
            best
        })
        .collect()
}

/// The learning figures of a set of runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct LearningSummary {
    /// Mean [`Learning::improvement`] over the runs that have one.
    pub improvement: Option<f64>,
    /// Mean [`Learning::epochs_to_within_1pct`] over the runs that got within 1 % of the shortest
    /// length (`None`: none did).
    pub epochs_to_within_1pct: Option<f64>,
    /// How many runs got within 1 % of the shortest length.
    pub reached_within_1pct: usize,
}

impl LearningSummary {
    /// The means of `runs`.
    #[must_use]
    pub fn of(runs: impl IntoIterator<Item = Learning>) -> LearningSummary {
        let (mut improvements, mut epochs) = (Vec::new(), Vec::new());
        for l in runs {
            improvements.extend(l.improvement);
            epochs.extend(l.epochs_to_within_1pct.map(|e| e as f64));
        }
        LearningSummary {
            improvement: mean_and_worst(&improvements).0,
            epochs_to_within_1pct: mean_and_worst(&epochs).0,
            reached_within_1pct: epochs.len(),
        }
    }
}

/// Mean, standard deviation (population), minimum and maximum of a sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    /// Mean.
    pub mean: f64,
    /// Standard deviation (population, as over the paper's 20 runs).
    pub std: f64,
    /// Minimum.
    pub min: f64,
    /// Maximum.
    pub max: f64,
}

impl Stats {
    /// The statistics of `xs` (all zero for an empty sample).
    pub fn of(xs: &[f64]) -> Self {
        if xs.is_empty() {
            return Self::default();
        }
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
        Self {
            mean,
            std: var.sqrt(),
            min: xs.iter().copied().fold(f64::INFINITY, f64::min),
            max: xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }

    /// The median of `xs` (0 for an empty sample).
    pub fn median(xs: &[f64]) -> f64 {
        if xs.is_empty() {
            return 0.0;
        }
        let mut v = xs.to_vec();
        v.sort_by(f64::total_cmp);
        let m = v.len() / 2;
        if v.len().is_multiple_of(2) { (v[m - 1] + v[m]) / 2.0 } else { v[m] }
    }
}

/// The statistics of an experiment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Runs asked for.
    pub runs: usize,
    /// Runs that found a route.
    pub succeeded: usize,
    /// Time per run in ms.
    pub time_ms: Stats,
    /// Route cost.
    pub cost: Stats,
    /// Route length.
    pub length: Stats,
    /// Median route length.
    pub median_length: f64,
    /// How many runs found the cheapest route of the experiment (the paper's "best route found").
    pub best_found: usize,
    /// How many runs found a route as short as the optimal one.
    pub optimum_found: usize,
    /// The optimal length under the same rules.
    pub optimal_length: f64,
    /// Time of the optimal planner on the same map in ms.
    pub optimal_ms: f64,
    /// Mean gap of the route length to the optimum, in percent.
    pub mean_gap_percent: f64,
    /// Median gap of the route length to the optimum, in percent.
    pub median_gap_percent: f64,
    /// The best cost of the query, beside which [`RunSummary::cost_ratio`] is measured (`None`:
    /// not computed, or it failed: see `cost_reference_error`).
    #[serde(default)]
    pub cost_reference: Option<BestCost>,
    /// Why there is no `cost_reference` (e.g. the label budget), when it was asked for.
    #[serde(default)]
    pub cost_reference_error: Option<String>,
    /// Mean cost ratio (paper cost / best cost) over the runs that have one.
    #[serde(default)]
    pub mean_cost_ratio: Option<f64>,
    /// Worst (largest) cost ratio.
    #[serde(default)]
    pub worst_cost_ratio: Option<f64>,
    /// How the runs learned (`improvement`, `epochs_to_within_1pct`, `reached_within_1pct`).
    #[serde(flatten)]
    pub learning: LearningSummary,
}

/// An experiment's runs and their summary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Experiment {
    /// Every run that found a route, in seed order.
    pub runs: Vec<RunSummary>,
    /// Seeds of the runs that found no route, with why.
    pub failures: Vec<(u64, String)>,
    /// The statistics.
    pub summary: Summary,
    /// The map's movement rule the runs followed.
    #[serde(default)]
    pub moves: crate::map::Moves,
}

/// Told about each finished run; may cancel the rest.
pub trait Progress {
    /// Run `done` of `total` has finished.
    fn run_done(&mut self, done: usize, total: usize, run: Option<&RunSummary>) {
        let _ = (done, total, run);
    }
    /// `true` stops the experiment (the finished runs are kept).
    fn cancelled(&self) -> bool {
        false
    }
}

impl Progress for () {}

/// Runs `runs` seeded runs (seeds `seed..seed + runs`) one after another and summarises them
/// beside the optimum; [`run_experiment_jobs`] with one job.
///
/// # Errors
/// See [`run_experiment_jobs`].
pub fn run_experiment<P: Progress + ?Sized>(
    map: &GridMap,
    params: &Params,
    seed: u64,
    runs: usize,
    progress: &mut P,
) -> Result<Experiment, PlanError> {
    run_experiment_jobs(map, params, seed, runs, 1, progress)
}

/// Runs `runs` seeded runs (seeds `seed..seed + runs`) on `jobs` threads and summarises them
/// beside the optimum and the best cost ([`run_experiment_beside`] with [`REFERENCE_MAX_LABELS`]).
/// The runs and the summary are the same for any `jobs`, except the times.
///
/// `progress` hears of each finished run on the calling thread, in finishing order; `done` counts
/// the finished runs. Each run's `elapsed_ms` is measured inside the run.
///
/// # Errors
/// Problems that no run can get past (blocked or unreachable ends, bad parameters) are returned
/// before the first run; a run that fails otherwise is listed in `failures`.
pub fn run_experiment_jobs<P: Progress + ?Sized>(
    map: &GridMap,
    params: &Params,
    seed: u64,
    runs: usize,
    jobs: usize,
    progress: &mut P,
) -> Result<Experiment, PlanError> {
    let reference = FrontOptions { max_labels: REFERENCE_MAX_LABELS };
    run_experiment_beside(map, params, seed, runs, jobs, Some(reference), progress)
}

/// As [`run_experiment_jobs`], with the best cost ([`best_cost`], once, before the runs) computed
/// within `reference`'s label budget, or not at all with `None`. A reference that fails (the
/// label budget, a cancel) leaves [`Summary::cost_reference`] `None` and says why in
/// [`Summary::cost_reference_error`]; the runs go on.
///
/// # Errors
/// As [`run_experiment_jobs`].
pub fn run_experiment_beside<P: Progress + ?Sized>(
    map: &GridMap,
    params: &Params,
    seed: u64,
    runs: usize,
    jobs: usize,
    reference: Option<FrontOptions>,
    progress: &mut P,
) -> Result<Experiment, PlanError> {
    let mut colony = aco::Colony::new(map, params)?;
    colony.check_endpoints(map.start(), map.target())?;
    let cs = CSpace::new(map);
    let t0 = Instant::now();
    let optimal = baseline::optimal(&cs, map.start(), map.target())
        .ok_or(PlanError::Unreachable { start: map.start(), target: map.target() })?;
    let optimal_ms = t0.elapsed().as_secs_f64() * 1e3;
    let (best, best_error) = match reference {
        None => (None, None),
        Some(opts) => {
            match best_cost(&cs, map.start(), map.target(), colony.path_cost(), &opts, &mut |_| !progress.cancelled()) {
                Ok((b, _)) => (Some(b), None),
                Err(e) => (None, Some(e.to_string())),
            }
        }
    };
    let colony = &colony;
    let best_ref = best.as_ref();
    let work = |i: usize, stop: &AtomicBool| {
        let s = seed.wrapping_add(i as u64);
        let t = Instant::now();
        let result = colony.clone().run(map.start(), &mut rng(s), &mut StopFlag(stop));
        let elapsed_ms = t.elapsed().as_secs_f64() * 1e3;
        result.map(|r| RunSummary {
            seed: s,
            cost: r.cost.cost,
            length: r.cost.length,
            effort: r.cost.effort,
            fuzzy_weight: r.cost.fuzzy_weight,
            epochs_run: r.epochs_run,
            elapsed_ms,
            optimal: BesideOptimum::new(r.cost.length, optimal.length).optimal,
            total_steps: r.total_steps,
            cost_ratio: best_ref.map(|b| b.ratio(paper_cost(&r.cost))),
            learning: Learning::of(&r, optimal.length),
            epochs_to_best: r.best_epoch + 1,
            best_so_far: r.history.iter().map(|h| h.best_so_far).collect(),
        })
    };
    let progress = std::cell::RefCell::new(progress);
    let mut done = 0;
    let results = batch(
        runs,
        jobs,
        work,
        |_, r: &Result<RunSummary, PlanError>| {
            if !matches!(r, Err(PlanError::Cancelled)) {
                done += 1;
                progress.borrow_mut().run_done(done, runs, r.as_ref().ok());
            }
        },
        || progress.borrow().cancelled(),
    );
    let mut out = Vec::with_capacity(runs);
    let mut failures = Vec::new();
    for (i, r) in results.into_iter().enumerate() {
        match r {
            Some(Ok(summary)) => out.push(summary),
            Some(Err(PlanError::Cancelled)) | None => {}
            Some(Err(e)) => failures.push((seed.wrapping_add(i as u64), e.to_string())),
        }
    }
    let mut summary = summarise(&out, runs, optimal.length, optimal_ms);
    summary.cost_reference = best;
    summary.cost_reference_error = best_error;
    Ok(Experiment { runs: out, failures, summary, moves: map.moves() })
}

/// Experiments as CSV, one line per run (and one per failed run): the export of the CLI's
/// `experiment --csv` and the window's Experiments tab.
pub fn to_csv(results: &[(aco::Algorithm, Experiment)]) -> String {
    use std::fmt::Write as _;
    let mut s =
        String::from("algorithm,seed,cost,length,effort,fuzzy_weight,epochs_run,elapsed_ms,optimal,cost_ratio,moves\n");
    for (alg, e) in results {
        for r in &e.runs {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{}",
                alg.name(),
                r.seed,
                r.cost,
                r.length,
                r.effort,
                r.fuzzy_weight,
                r.epochs_run,
                r.elapsed_ms,
                r.optimal,
                r.cost_ratio.map_or_else(String::new, |c| c.to_string()),
                e.moves
            );
        }
        for (seed, why) in &e.failures {
            let _ = writeln!(s, "{},{seed},,,,,,,\"failed: {}\",,{}", alg.name(), why.replace('"', "'"), e.moves);
        }
    }
    s
}

/// Experiments as JSON: `[{"algorithm": …, "experiment": …}, …]`.
pub fn to_json(results: &[(aco::Algorithm, Experiment)]) -> String {
    #[derive(Serialize)]
    struct Entry<'a> {
        algorithm: aco::Algorithm,
        experiment: &'a Experiment,
    }
    let v: Vec<Entry<'_>> = results.iter().map(|(a, e)| Entry { algorithm: *a, experiment: e }).collect();
    serde_json::to_string_pretty(&v).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}

/// Writes [`to_json`] (a `.json` path) or [`to_csv`] (any other) to `path`.
///
/// # Errors
/// The I/O error ([`crate::map::MapError::Io`]), naming the file.
pub fn export(results: &[(aco::Algorithm, Experiment)], path: &std::path::Path) -> Result<(), crate::map::MapError> {
    let json = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
    let text = if json { to_json(results) } else { to_csv(results) };
    crate::map::formats::write_atomic(path, text.as_bytes())
}

/// The statistics of a set of runs against the optimal length (and their cost ratios; the
/// reference itself is left `None` for the caller to fill in).
pub fn summarise(runs: &[RunSummary], asked: usize, optimal_length: f64, optimal_ms: f64) -> Summary {
    let col = |f: fn(&RunSummary) -> f64| runs.iter().map(f).collect::<Vec<_>>();
    let (times, costs, lengths) = (col(|r| r.elapsed_ms), col(|r| r.cost), col(|r| r.length));
    let cost = Stats::of(&costs);
    let gaps: Vec<f64> = lengths.iter().map(|&l| BesideOptimum::new(l, optimal_length).gap_percent).collect();
    let cost_ratios: Vec<f64> = runs.iter().filter_map(|r| r.cost_ratio).collect();
    let (mean_cost_ratio, worst_cost_ratio) = mean_and_worst(&cost_ratios);
    Summary {
        runs: asked,
        succeeded: runs.len(),
        time_ms: Stats::of(&times),
        cost,
        length: Stats::of(&lengths),
        median_length: Stats::median(&lengths),
        best_found: costs.iter().filter(|&&c| c <= cost.min + LENGTH_EPS).count(),
        optimum_found: runs.iter().filter(|r| r.optimal).count(),
        optimal_length,
        optimal_ms,
        mean_gap_percent: Stats::of(&gaps).mean,
        median_gap_percent: Stats::median(&gaps),
        cost_reference: None,
        cost_reference_error: None,
        mean_cost_ratio,
        worst_cost_ratio,
        learning: LearningSummary::of(runs.iter().map(|r| r.learning)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stats_are_right() {
        let s = Stats::of(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!((s.mean, s.min, s.max), (2.5, 1.0, 4.0));
        assert!((s.std - 1.25f64.sqrt()).abs() < 1e-12);
        assert_eq!(Stats::median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(Stats::median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
    }

    /// A run whose epochs' ants returned routes of these lengths (`None`: did not arrive), and
    /// which returned a route of length `returned` found in epoch `best_epoch`.
    fn history(epochs: &[&[Option<f64>]], returned: f64, best_epoch: usize) -> aco::RunResult {
        let parts = |length: f64| CostParts { length, effort: 0.0, fuzzy_weight: 0.0, clearance: 0.0, cost: length };
        let ants = |ls: &[Option<f64>]| {
            ls.iter().map(|l| aco::AntRecord { path: None, cost: l.map(parts), steps: 1, escaped: false }).collect()
        };
        let history: Vec<aco::EpochRecord> = epochs
            .iter()
            .enumerate()
            .map(|(epoch, ls)| aco::EpochRecord {
                epoch,
                best_cost: None,
                mean_cost: None,
                best_so_far: None,
                reached: ls.iter().flatten().count(),
                ants: ants(ls),
            })
            .collect();
        aco::RunResult {
            path: vec![(0, 0), (1, 1)],
            cost: parts(returned),
            start: (0, 0),
            target: (1, 1),
            epochs_run: history.len(),
            best_epoch,
            stop: aco::StopReason::MaxEpochs,
            total_steps: 0,
            escapes: 0,
            restarts: 0,
            helper_calls: aco::HelperCalls::default(),
            history,
        }
    }

    #[test]
    fn learning_starts_at_the_first_epochs_shortest_route() {
        // Epoch 0: 20 and 16; epoch 1: 12.5 (within 1 % of 12.4); returned: 12.5 from epoch 1.
        let r = history(&[&[Some(20.0), Some(16.0)], &[None, Some(12.5)], &[Some(14.0), None]], 12.5, 1);
        assert_eq!(shortest_so_far(&r), vec![Some(16.0), Some(12.5), Some(12.5)]);
        let l = Learning::of(&r, 12.4);
        assert!((l.improvement.expect("a route") - (1.0 - 12.5 / 16.0)).abs() < 1e-12);
        assert_eq!(l.epochs_to_within_1pct, Some(2), "counted from 1");
        // Never within 1 % of 10.
        assert_eq!(Learning::of(&r, 10.0).epochs_to_within_1pct, None);
        // No ant arrived in epoch 0: the first epoch with an arrival is the start.
        let late = history(&[&[None], &[Some(30.0)], &[Some(24.0)]], 24.0, 2);
        assert!((Learning::of(&late, 24.0).improvement.expect("a route") - 0.2).abs() < 1e-12);
        assert_eq!(Learning::of(&late, 24.0).epochs_to_within_1pct, Some(3));
    }

    #[test]
    fn a_relinked_route_counts_from_the_epoch_that_found_it() {
        // No ant walked 10, the returned route (relinked in epoch 1) is 10 long.
        let r = history(&[&[Some(14.0)], &[Some(13.0)], &[Some(13.0)]], 10.0, 1);
        assert_eq!(shortest_so_far(&r), vec![Some(14.0), Some(10.0), Some(10.0)]);
        assert_eq!(Learning::of(&r, 10.0).epochs_to_within_1pct, Some(2));
    }

    #[test]
    fn learning_summary_means_over_the_runs_that_have_a_figure() {
        let runs = [
            Learning { improvement: Some(0.2), epochs_to_within_1pct: Some(3) },
            Learning { improvement: Some(0.0), epochs_to_within_1pct: None },
            Learning { improvement: None, epochs_to_within_1pct: Some(1) },
        ];
        let s = LearningSummary::of(runs);
        assert!((s.improvement.expect("two runs") - 0.1).abs() < 1e-12);
        assert_eq!((s.epochs_to_within_1pct, s.reached_within_1pct), (Some(2.0), 2));
        assert_eq!(LearningSummary::of([]), LearningSummary::default());
        let json = serde_json::to_value(s).expect("serialises");
        assert_eq!(json["reached_within_1pct"], 2);
    }

    #[test]
    fn experiment_counts_runs_and_optimum() {
        let map = GridMap::new(20, 20).expect("size");
        let e = run_experiment(&map, &aco::Preset::Exp2.params(), 7, 5, &mut ()).expect("runs");
        assert_eq!(e.runs.len(), 5);
        assert_eq!(e.runs.iter().map(|r| r.seed).collect::<Vec<_>>(), vec![7, 8, 9, 10, 11]);
        assert!(e.summary.optimum_found <= 5 && e.summary.best_found >= 1);
        assert!(e.runs.iter().all(|r| r.length >= e.summary.optimal_length - LENGTH_EPS));
        let best = e.summary.cost_reference.as_ref().expect("a reference on a free 20 × 20 map");
        assert!(best.lower_bound <= best.best_cost);
        for r in &e.runs {
            let ratio = r.cost_ratio.expect("a cost ratio");
            assert!(ratio >= best.lower_bound / best.best_cost - 1e-9, "{ratio}");
        }
        assert!(e.summary.worst_cost_ratio >= e.summary.mean_cost_ratio);
        for r in &e.runs {
            let i = r.learning.improvement.expect("a route");
            assert!((-1.0..1.0).contains(&i), "{i}");
            assert!(r.learning.epochs_to_within_1pct.is_none_or(|n| (1..=r.epochs_run).contains(&n)));
        }
        let l = e.summary.learning;
        assert_eq!(l.reached_within_1pct, e.runs.iter().filter(|r| r.learning.epochs_to_within_1pct.is_some()).count());
    }
}
