//! Colonies side by side: every algorithm's seeded runs on the same map, beside the optimum.
//!
//! `acotc compare` prints this, and the window's Experiments tab can drive it from a worker
//! thread: [`compare`] reports each finished run and polls a cancel flag, and each
//! [`AlgorithmResult`] carries the mean best-so-far cost per epoch for a plot.
//!
//! Run `i` of every algorithm uses seed `seed + i`; all runs of all algorithms share one batch of
//! `jobs` threads, and the results are the same for any number of jobs.
//!
//! Each run's length is measured beside the shortest route (`ratio`) and its paper cost beside the
//! best cost of the query (`cost_ratio`, [`crate::experiment::BestCost`], computed once).
//!
//! Which colony is better: [`Comparison::pairs`] tests every pair of colonies on both ratios
//! ([`crate::stats`]: Mann–Whitney U, Vargha–Delaney A₁₂, Holm over the pairs of one metric), and
//! each [`AlgorithmResult`] carries a bootstrap interval of its mean ratios.

use std::sync::atomic::AtomicBool;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::aco::{self, Algorithm, Params, PlanError};
use crate::baseline;
use crate::experiment::{self, BesideOptimum, BestCost, Learning, LearningSummary, StopFlag};
use crate::map::{CSpace, Cell, GridMap};
use crate::pareto::FrontOptions;
use crate::stats::{self, Magnitude, UMethod};

/// The significance level of [`Comparison::pairs`] unless told otherwise.
pub const DEFAULT_ALPHA: f64 = 0.05;

/// Seeds the bootstrap intervals of [`summarise`], so the same runs give the same interval.
pub const BOOTSTRAP_SEED: u64 = 0x5EED_B007;

/// Confidence level of the bootstrap intervals.
pub const CI_LEVEL: f64 = 0.95;

/// One pair of colonies tested on one metric ([`pair_tests`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairTest {
    /// The first colony's algorithm name.
    pub a: String,
    /// The second colony's algorithm name.
    pub b: String,
    /// `ratio` (length over the optimum's) or `cost_ratio` (paper cost over the best cost).
    pub metric: String,
    /// Mann–Whitney U of `a`'s runs against `b`'s.
    pub u: f64,
    /// How the p-value was computed (SciPy's `auto` rule: exact for a sample of at most 8 runs
    /// without ties, else the normal approximation with tie and continuity corrections).
    pub method: UMethod,
    /// The two-sided p-value.
    pub p_value: f64,
    /// The p-value after Holm's correction over every pair of this metric.
    pub p_holm: f64,
    /// Vargha–Delaney A₁₂ of `a` against `b`: below 0.5, `a`'s ratios tend to be lower (better).
    pub a12: f64,
    /// The reading of A₁₂ (on max(A, 1 − A)).
    pub magnitude: Magnitude,
    /// `p_holm ≤ alpha`.
    pub significant: bool,
    /// The algorithm whose ratios tend to be lower (`None`: A₁₂ = 0.5).
    pub better: Option<String>,
}

/// What to compare.
#[derive(Clone, Debug)]
pub struct CompareOptions {
    /// The algorithms, in this order.
    pub algorithms: Vec<Algorithm>,
    /// The parameters: one set shared by every algorithm (each runs with
    /// `Params { algorithm, ..params }`), or one set per algorithm in the same order (e.g. each
    /// algorithm's [`Params::recommended`] with the user's overrides).
    pub params: Vec<Params>,
    /// Seeded runs per algorithm (seeds `seed..seed + runs`).
    pub runs: usize,
    /// First seed.
    pub seed: u64,
    /// Threads (at least 1).
    pub jobs: usize,
    /// Run only run indices `i` with `i % of == index` (`(0, 1)` runs all): one shard of a study.
    pub shard: (usize, usize),
}

/// One seeded run of one algorithm.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CompareRun {
    /// The run's index in the batch (its seed is `seed + index`).
    pub index: usize,
    /// Its seed.
    pub seed: u64,
    /// Route length (`None`: no route).
    pub length: Option<f64>,
    /// Route cost.
    pub cost: Option<f64>,
    /// Length over the optimal length.
    pub ratio: Option<f64>,
    /// Paper cost (length + fuzzy weight, [`experiment::paper_cost`]) over the best cost
    /// [`Comparison::cost_reference`] (`None`: no route, or no reference).
    #[serde(default)]
    pub cost_ratio: Option<f64>,
    /// Planning time measured inside the run, in ms.
    pub elapsed_ms: f64,
    /// Epochs run.
    pub epochs_run: usize,
    /// The epoch (1-based) in which the best route was found.
    pub epochs_to_best: usize,
    /// Best-so-far cost after each epoch (`None` before the first route).
    pub best_so_far: Vec<Option<f64>>,
    /// How the run learned ([`experiment::Learning`]: `improvement`, `epochs_to_within_1pct`).
    #[serde(flatten)]
    pub learning: Learning,
    /// Why the run found no route.
    pub error: Option<String>,
}

/// One algorithm's runs and their statistics.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AlgorithmResult {
    /// Algorithm name (`saco`, `sacodm`, `mmas`, `acs`).
    pub algorithm: String,
    /// The colony with its helpers ([`Params::label`]: "MMAS (pure)", "MMAS + corridor search + …").
    #[serde(default)]
    pub label: String,
    /// Whether no helper was on ([`Params::is_pure`]).
    #[serde(default)]
    pub pure: bool,
    /// Runs done.
    pub runs: usize,
    /// Runs that found a route.
    pub success: usize,
    /// `success / runs`.
    pub success_rate: f64,
    /// Mean length ratio to the optimum over the successful runs.
    pub mean_ratio: Option<f64>,
    /// Worst (largest) length ratio.
    pub worst_ratio: Option<f64>,
    /// Mean cost ratio (paper cost / best cost) over the runs that have one.
    #[serde(default)]
    pub mean_cost_ratio: Option<f64>,
    /// Worst (largest) cost ratio.
    #[serde(default)]
    pub worst_cost_ratio: Option<f64>,
    /// Percentile bootstrap 95 % interval `[lo, hi]` of `mean_ratio` ([`stats::bootstrap_mean_ci`],
    /// 10 000 resamples seeded with [`BOOTSTRAP_SEED`]).
    #[serde(default)]
    pub mean_ratio_ci: Option<[f64; 2]>,
    /// The same for `mean_cost_ratio`.
    #[serde(default)]
    pub mean_cost_ratio_ci: Option<[f64; 2]>,
    /// Runs whose route is as short as the optimum.
    pub optimum_found: usize,
    /// Mean planning time per run in ms.
    pub mean_ms: f64,
    /// Mean epoch (1-based) of the best route over the successful runs.
    pub epochs_to_best: Option<f64>,
    /// Mean best-so-far cost per epoch over the runs that have a route by then; a run that
    /// stopped early keeps its last value.
    pub mean_best_so_far: Vec<Option<f64>>,
    /// How the runs learned (`improvement`, `epochs_to_within_1pct`, `reached_within_1pct`;
    /// [`experiment::LearningSummary`]).
    #[serde(flatten)]
    pub learning: LearningSummary,
    /// Every run, in index order.
    pub run_rows: Vec<CompareRun>,
}

/// The comparison.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// The query and its references.
    #[serde(flatten)]
    pub query: Query,
    /// Runs asked per algorithm (over all shards).
    pub runs_per_algorithm: usize,
    /// The parameters as run, one set per algorithm in the order of `algorithms`.
    pub params: Vec<Params>,
    /// One result per algorithm, in the order asked.
    pub algorithms: Vec<AlgorithmResult>,
}

/// What a comparison or an ablation ran on: the query, its references and the seeds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Query {
    /// Map name.
    pub map: String,
    /// Start cell.
    pub start: Cell,
    /// Target cell.
    pub target: Cell,
    /// The optimal length under the same rules.
    pub optimal_length: f64,
    /// The best cost of the query, beside which each run's `cost_ratio` is measured (`None`:
    /// not asked for, or it failed: see `cost_reference_error`). Computed with the first
    /// algorithm's parameters' `k`.
    #[serde(default)]
    pub cost_reference: Option<BestCost>,
    /// Why there is no `cost_reference` (e.g. the label budget), when it was asked for.
    #[serde(default)]
    pub cost_reference_error: Option<String>,
    /// First seed (every colony, every row, runs with the same seeds).
    pub seed: u64,
    /// The map's movement rule the runs followed.
    #[serde(default)]
    pub moves: crate::map::Moves,
}

impl Comparison {
    /// Every pair of colonies on each metric at significance level `alpha` ([`pair_tests`]),
    /// the length ratio's pairs first.
    pub fn pairs(&self, alpha: f64) -> Vec<PairTest> {
        pair_tests(&self.algorithms, alpha)
    }

    /// Every run as CSV ([`CSV_COLUMNS`], `row` empty): the one export of `compare --csv` and of
    /// the window's Experiments tab.
    pub fn to_csv(&self) -> String {
        let mut s = format!("{CSV_COLUMNS}\n");
        for a in &self.algorithms {
            csv_rows(&mut s, a, "", self.query.moves);
        }
        s
    }
}

/// The columns of [`Comparison::to_csv`] and [`Ablation::to_csv`]: one line per run.
pub const CSV_COLUMNS: &str = "algorithm,label,row,run,seed,length,cost,ratio,cost_ratio,elapsed_ms,epochs_run,\
                               epochs_to_best,improvement,epochs_to_within_1pct,error,moves";

/// Appends one CSV line per run of `a` ([`CSV_COLUMNS`]).
fn csv_rows(s: &mut String, a: &AlgorithmResult, row: &str, moves: crate::map::Moves) {
    use std::fmt::Write as _;
    let f = |v: Option<f64>| v.map_or_else(String::new, |x| x.to_string());
    let quoted = |t: &str| format!("\"{}\"", t.replace('"', "'"));
    for r in &a.run_rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            a.algorithm,
            quoted(&a.label),
            if row.is_empty() { String::new() } else { quoted(row) },
            r.index,
            r.seed,
            f(r.length),
            f(r.cost),
            f(r.ratio),
            f(r.cost_ratio),
            r.elapsed_ms,
            r.epochs_run,
            r.epochs_to_best,
            f(r.learning.improvement),
            r.learning.epochs_to_within_1pct.map_or_else(String::new, |e| e.to_string()),
            r.error.as_deref().map_or_else(String::new, quoted),
            moves.name()
        );
    }
}

/// Every pair of colonies (in the order given, `a` before `b`) tested on the length ratio and on
/// the cost ratio of their successful runs: a two-sided Mann–Whitney U test ([`UMethod::Auto`]),
/// A₁₂ and Holm's correction over the pairs of one metric; a pair is significant when its Holm
/// p-value is at most `alpha`. A pair where either colony has no value of a metric is left out.
pub fn pair_tests(algorithms: &[AlgorithmResult], alpha: f64) -> Vec<PairTest> {
    let mut out = Vec::new();
    for metric in ["ratio", "cost_ratio"] {
        let sample = |a: &AlgorithmResult| -> Vec<f64> {
            a.run_rows.iter().filter_map(|r| if metric == "ratio" { r.ratio } else { r.cost_ratio }).collect()
        };
        let mut family = Vec::new();
        for (i, a) in algorithms.iter().enumerate() {
            for b in &algorithms[i + 1..] {
                let (x, y) = (sample(a), sample(b));
                let (Some(t), Some(a12)) =
                    (stats::mann_whitney_u(&x, &y, UMethod::Auto), stats::vargha_delaney_a12(&x, &y))
                else {
                    continue;
                };
                let better = if a12 < 0.5 {
                    Some(a.algorithm.clone())
                } else if a12 > 0.5 {
                    Some(b.algorithm.clone())
                } else {
                    None
                };
                family.push(PairTest {
                    a: a.algorithm.clone(),
                    b: b.algorithm.clone(),
                    metric: metric.to_string(),
                    u: t.u,
                    method: t.method,
                    p_value: t.p_value,
                    p_holm: t.p_value,
                    a12,
                    magnitude: Magnitude::of(a12),
                    significant: false,
                    better,
                });
            }
        }
        let p: Vec<f64> = family.iter().map(|t| t.p_value).collect();
        for (t, h) in family.iter_mut().zip(stats::holm(&p)) {
            t.p_holm = h;
            t.significant = h <= alpha;
        }
        out.extend(family);
    }
    out
}

/// Runs the comparison, beside the optimum and the best cost ([`compare_beside`] with
/// [`experiment::REFERENCE_MAX_LABELS`]).
///
/// - `on_run(done, total, algorithm, run)`: after each finished run, on the calling thread.
/// - `cancelled()`: polled on the calling thread; `true` stops (finished runs are kept).
///
/// # Errors
/// Bad parameters, blocked or unreachable ends: returned before any run.
pub fn compare(
    map: &GridMap,
    options: &CompareOptions,
    on_run: impl FnMut(usize, usize, Algorithm, &CompareRun),
    cancelled: impl FnMut() -> bool,
) -> Result<Comparison, PlanError> {
    let reference = FrontOptions { max_labels: experiment::REFERENCE_MAX_LABELS };
    compare_beside(map, options, Some(reference), on_run, cancelled)
}

/// As [`compare`], with the best cost ([`experiment::best_cost`], once, before the runs; with the
/// first algorithm's cost, as every algorithm's `k` is the same unless set apart) computed within
/// `reference`'s label budget, or not at all with `None`. A reference that fails (the label
/// budget, a cancel) leaves [`Comparison::cost_reference`] `None` and says why; the runs go on.
/// `cancelled()` is polled during the reference too.
///
/// # Errors
/// As [`compare`].
pub fn compare_beside(
    map: &GridMap,
    options: &CompareOptions,
    reference: Option<FrontOptions>,
    mut on_run: impl FnMut(usize, usize, Algorithm, &CompareRun),
    mut cancelled: impl FnMut() -> bool,
) -> Result<Comparison, PlanError> {
    let (k, n) = options.shard;
    if n == 0 || k >= n {
        return Err(PlanError::BadParams(format!("shard {k}/{n}: need K < N")));
    }
    if options.params.len() != 1 && options.params.len() != options.algorithms.len() {
        return Err(PlanError::BadParams(format!(
            "{} parameter sets for {} algorithms: give one shared set or one per algorithm",
            options.params.len(),
            options.algorithms.len()
        )));
    }
    let mut colonies = Vec::new();
    let mut used = Vec::new();
    for (a, &algorithm) in options.algorithms.iter().enumerate() {
        let base = options.params.get(a).or(options.params.first()).cloned().unwrap_or_default();
        let params = Params { algorithm, keep_routes: false, ..base };
        used.push(params.clone());
        let mut c = aco::Colony::new(map, &params)?;
        c.check_endpoints(map.start(), map.target())?;
        colonies.push(c);
    }
    let cs = CSpace::new(map);
    let optimal = baseline::optimal(&cs, map.start(), map.target())
        .ok_or(PlanError::Unreachable { start: map.start(), target: map.target() })?;
    // One reference per colony cost (the algorithms may differ in k); usually one.
    let mut references: Vec<Option<BestCost>> = Vec::with_capacity(colonies.len());
    let mut cost_reference_error = None;
    if let Some(opts) = reference {
        let mut done: Vec<(f64, Option<BestCost>)> = Vec::new();
        for c in &colonies {
            let k = c.path_cost().k();
            if let Some((_, b)) = done.iter().find(|(dk, _)| *dk == k) {
                references.push(b.clone());
                continue;
            }
            let b = match experiment::best_cost(&cs, map.start(), map.target(), c.path_cost(), &opts, &mut |_| {
                !cancelled()
            }) {
                Ok((b, _)) => Some(b),
                Err(e) => {
                    cost_reference_error.get_or_insert_with(|| e.to_string());
                    None
                }
            };
            done.push((k, b.clone()));
            references.push(b);
        }
    } else {
        references.resize(colonies.len(), None);
    }
    let indices: Vec<usize> = (k..options.runs).step_by(n).collect();
    let tasks: Vec<(usize, usize)> = (0..colonies.len()).flat_map(|a| indices.iter().map(move |&i| (a, i))).collect();
    let total = tasks.len();
    let work = |t: usize, stop: &AtomicBool| {
        let (a, i) = tasks[t];
        one_run(&colonies[a], map, options.seed, i, optimal.length, references[a].as_ref(), stop)
    };
    let mut done = 0;
    let results = experiment::batch(
        total,
        options.jobs,
        work,
        |t, r: &Option<CompareRun>| {
            if let Some(r) = r {
                done += 1;
                on_run(done, total, options.algorithms[tasks[t].0], r);
            }
        },
        cancelled,
    );
    let mut rows: Vec<Vec<CompareRun>> = vec![Vec::new(); colonies.len()];
    for (t, r) in results.into_iter().enumerate() {
        if let Some(Some(r)) = r {
            rows[tasks[t].0].push(r);
        }
    }
    let algorithms = options
        .algorithms
        .iter()
        .zip(rows)
        .zip(&used)
        .map(|((a, rows), p)| AlgorithmResult { label: p.label(), pure: p.is_pure(), ..summarise(a.name(), rows) })
        .collect();
    Ok(Comparison {
        query: Query {
            map: map.name().to_string(),
            start: map.start(),
            target: map.target(),
            optimal_length: optimal.length,
            cost_reference: references.first().cloned().flatten(),
            cost_reference_error,
            seed: options.seed,
            moves: map.moves(),
        },
        runs_per_algorithm: options.runs,
        params: used,
        algorithms,
    })
}

/// One row of an ablation ladder: one algorithm with the helpers of its row.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AblationRow {
    /// What the row adds to the one before ("ants alone", "+ straightening", …;
    /// [`Params::ablation`]).
    pub row: String,
    /// Its runs and statistics (`algorithm`, `label`, `pure`, …, serialised inline).
    #[serde(flatten)]
    pub result: AlgorithmResult,
}

/// Each algorithm's ablation ladder on one query: the ants alone, then one helper added per row,
/// the last row the colony with every helper of the recommended settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ablation {
    /// The query and its references.
    #[serde(flatten)]
    pub query: Query,
    /// Runs per row.
    pub runs_per_row: usize,
    /// The parameters as run, one set per row in the order of `ablation`.
    pub params: Vec<Params>,
    /// Every algorithm's rows, algorithm after algorithm, each ladder in its order.
    pub ablation: Vec<AblationRow>,
}

impl Ablation {
    /// Every run of every row as CSV ([`CSV_COLUMNS`], `row` the helper the row adds).
    pub fn to_csv(&self) -> String {
        let mut s = format!("{CSV_COLUMNS}\n");
        for row in &self.ablation {
            csv_rows(&mut s, &row.result, &row.row, self.query.moves);
        }
        s
    }
}

/// Runs the ablation ladder ([`Params::ablation`]) of each of `options.algorithms`, its base
/// `Params { algorithm, ..options.params[i] }` (one shared set or one per algorithm, as in
/// [`compare`]), beside the optimum and the best cost within `reference`'s label budget: every
/// row is a colony of [`compare_beside`], all in one batch, with the same seeds. `on_run` hears
/// of each finished run (`total` counts the runs of every row); `options.shard` must be `(0, 1)`.
///
/// # Errors
/// As [`compare`]; a shard other than the whole.
pub fn ablation(
    map: &GridMap,
    options: &CompareOptions,
    reference: Option<FrontOptions>,
    on_run: impl FnMut(usize, usize, Algorithm, &CompareRun),
    cancelled: impl FnMut() -> bool,
) -> Result<Ablation, PlanError> {
    if options.shard != (0, 1) {
        let (k, n) = options.shard;
        return Err(PlanError::BadParams(format!("shard {k}/{n}: an ablation runs whole")));
    }
    let mut names = Vec::new();
    let mut algorithms = Vec::new();
    let mut params = Vec::new();
    for (a, &algorithm) in options.algorithms.iter().enumerate() {
        let base = options.params.get(a).or(options.params.first()).cloned().unwrap_or_default();
        for (name, p) in Params::ablation(&Params { algorithm, ..base }) {
            names.push(name);
            algorithms.push(algorithm);
            params.push(p);
        }
    }
    let ladder = CompareOptions { algorithms, params, ..options.clone() };
    let c = compare_beside(map, &ladder, reference, on_run, cancelled)?;
    let ablation =
        names.iter().zip(c.algorithms).map(|(n, result)| AblationRow { row: n.to_string(), result }).collect();
    Ok(Ablation { query: c.query, runs_per_row: c.runs_per_algorithm, params: c.params, ablation })
}

/// One run; `None` when it was cancelled.
fn one_run(
    colony: &aco::Colony,
    map: &GridMap,
    seed: u64,
    i: usize,
    optimal_length: f64,
    best: Option<&BestCost>,
    stop: &AtomicBool,
) -> Option<CompareRun> {
    let s = seed.wrapping_add(i as u64);
    let t = Instant::now();
    let result = colony.clone().run(map.start(), &mut experiment::rng(s), &mut StopFlag(stop));
    let elapsed_ms = t.elapsed().as_secs_f64() * 1e3;
    let mut row = CompareRun {
        index: i,
        seed: s,
        length: None,
        cost: None,
        ratio: None,
        cost_ratio: None,
        elapsed_ms,
        epochs_run: 0,
        epochs_to_best: 0,
        best_so_far: Vec::new(),
        learning: Learning::default(),
        error: None,
    };
    match result {
        Ok(r) if !r.path.is_empty() => {
            row.length = Some(r.cost.length);
            row.cost = Some(r.cost.cost);
            row.ratio = Some(BesideOptimum::new(r.cost.length, optimal_length).ratio);
            row.cost_ratio = best.map(|b| b.ratio(experiment::paper_cost(&r.cost)));
            row.epochs_run = r.epochs_run;
            row.epochs_to_best = r.best_epoch + 1;
            row.best_so_far = r.history.iter().map(|h| h.best_so_far).collect();
            row.learning = Learning::of(&r, optimal_length);
        }
        Ok(r) => {
            row.epochs_run = r.epochs_run;
            row.error = Some("no ant reached the goal".into());
        }
        Err(PlanError::Cancelled) => return None,
        Err(e) => row.error = Some(e.to_string()),
    }
    Some(row)
}

/// The statistics of one algorithm's runs (any order; they are sorted by index). Merging shards
/// is concatenating their rows and calling this again.
pub fn summarise(algorithm: &str, mut rows: Vec<CompareRun>) -> AlgorithmResult {
    rows.sort_by_key(|r| r.index);
    let ok: Vec<&CompareRun> = rows.iter().filter(|r| r.length.is_some()).collect();
    let ratios: Vec<f64> = ok.iter().filter_map(|r| r.ratio).collect();
    let cost_ratios: Vec<f64> = ok.iter().filter_map(|r| r.cost_ratio).collect();
    let (mean_cost_ratio, worst_cost_ratio) = experiment::mean_and_worst(&cost_ratios);
    let mean = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    let epochs: Vec<f64> = ok.iter().map(|r| r.epochs_to_best as f64).collect();
    let ci = |v: &[f64]| stats::bootstrap_mean_ci(v, stats::BOOTSTRAP_RESAMPLES, CI_LEVEL, BOOTSTRAP_SEED);
    let times: Vec<f64> = rows.iter().map(|r| r.elapsed_ms).collect();
    AlgorithmResult {
        algorithm: algorithm.to_string(),
        label: String::new(),
        pure: false,
        runs: rows.len(),
        success: ok.len(),
        success_rate: if rows.is_empty() { 0.0 } else { ok.len() as f64 / rows.len() as f64 },
        mean_ratio: mean(&ratios),
        worst_ratio: ratios.iter().copied().reduce(f64::max),
        mean_cost_ratio,
        worst_cost_ratio,
        mean_ratio_ci: ci(&ratios),
        mean_cost_ratio_ci: ci(&cost_ratios),
        optimum_found: ratios.iter().filter(|&&r| r <= 1.0 + 1e-9).count(),
        mean_ms: mean(&times).unwrap_or(0.0),
        epochs_to_best: mean(&epochs),
        mean_best_so_far: mean_curve(&rows),
        learning: LearningSummary::of(ok.iter().map(|r| r.learning)),
        run_rows: rows,
    }
}

/// The mean best-so-far cost per epoch over the runs that have a route by then.
pub fn mean_curve(rows: &[CompareRun]) -> Vec<Option<f64>> {
    let len = rows.iter().map(|r| r.best_so_far.len()).max().unwrap_or(0);
    (0..len)
        .map(|e| {
            let vals: Vec<f64> =
                rows.iter().filter_map(|r| r.best_so_far.get(e).or(r.best_so_far.last()).copied().flatten()).collect();
            (!vals.is_empty()).then(|| vals.iter().sum::<f64>() / vals.len() as f64)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(index: usize, curve: &[Option<f64>]) -> CompareRun {
        CompareRun {
            index,
            seed: index as u64,
            length: curve.last().copied().flatten(),
            cost: curve.last().copied().flatten(),
            ratio: curve.last().copied().flatten().map(|c| c / 10.0),
            cost_ratio: curve.last().copied().flatten().map(|c| c / 9.0),
            elapsed_ms: 1.0,
            epochs_run: curve.len(),
            epochs_to_best: curve.len(),
            best_so_far: curve.to_vec(),
            learning: Learning::default(),
            error: None,
        }
    }

    #[test]
    fn the_mean_curve_carries_a_stopped_run_forward() {
        let rows = [row(0, &[None, Some(14.0), Some(12.0)]), row(1, &[Some(10.0)])];
        assert_eq!(mean_curve(&rows), vec![Some(10.0), Some(12.0), Some(11.0)]);
    }

    #[test]
    fn summarise_sorts_rows_and_counts() {
        let r = summarise("saco", vec![row(1, &[Some(12.0)]), row(0, &[Some(10.0)])]);
        assert_eq!(r.run_rows.iter().map(|r| r.index).collect::<Vec<_>>(), vec![0, 1]);
        assert_eq!((r.runs, r.success, r.optimum_found), (2, 2, 1));
        assert_eq!(r.worst_ratio, Some(1.2));
        assert_eq!(r.worst_cost_ratio, Some(12.0 / 9.0));
        assert!((r.mean_cost_ratio.expect("a mean") - 11.0 / 9.0).abs() < 1e-12);
        assert_eq!(r.epochs_to_best, Some(1.0));
    }

    #[test]
    fn the_ablation_runs_every_row_in_the_ladders_order() {
        let map = GridMap::new(12, 12).expect("size");
        let o = CompareOptions {
            algorithms: vec![Algorithm::Mmas, Algorithm::Saco],
            params: vec![Params::default()],
            runs: 2,
            seed: 1,
            jobs: 2,
            shard: (0, 1),
        };
        let a = ablation(&map, &o, None, |_, _, _, _| {}, || false).expect("runs");
        let ladder: Vec<&str> = Params::ablation(&Params::default()).iter().map(|(n, _)| *n).collect();
        let rows: Vec<(&str, &str)> =
            a.ablation.iter().map(|r| (r.result.algorithm.as_str(), r.row.as_str())).collect();
        let expected: Vec<(&str, &str)> =
            ["mmas", "saco"].iter().flat_map(|alg| ladder.iter().map(move |n| (*alg, *n))).collect();
        assert_eq!(rows, expected);
        assert!(a.ablation[0].result.pure && a.ablation[0].result.label == "MMAS (pure)");
        assert_eq!(a.params[ladder.len() - 1], Params::recommended(Algorithm::Mmas), "the ladder ends at the hybrid");
        assert!(a.ablation.iter().all(|r| r.result.runs == 2 && r.result.success == 2));
        let v = serde_json::to_value(&a).expect("serialises");
        assert_eq!(v["ablation"][1]["row"], "+ straightening");
        assert!(v["ablation"][0]["improvement"].is_number() && v["ablation"][0]["label"].is_string());
        let shard = CompareOptions { shard: (0, 2), ..o };
        assert!(ablation(&map, &shard, None, |_, _, _, _| {}, || false).is_err());
    }

    #[test]
    fn a_bad_shard_is_refused() {
        let map = GridMap::new(10, 10).expect("size");
        let o = CompareOptions {
            algorithms: vec![Algorithm::Saco],
            params: vec![Params::default()],
            runs: 2,
            seed: 1,
            jobs: 1,
            shard: (2, 2),
        };
        assert!(matches!(compare(&map, &o, |_, _, _, _| {}, || false), Err(PlanError::BadParams(_))));
    }
}
