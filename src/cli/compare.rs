//! `acotc compare`: algorithms side by side on one map (or each one's ablation ladder), as a
//! table with the pair tests, JSON, CSV, a plot and OMPL's logs.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

use anyhow::anyhow;
use clap::Args;
use serde_json::json;

use super::batch::{BatchArgs, cancelled_after, parse_shard, progress_bar};
use super::{AcoArgs, Failure, MapArgs, bad, choice, io};
use crate::aco::Algorithm;
use crate::compare::{self, CompareOptions, Comparison};
use crate::experiment;

/// `acotc compare MAP`.
#[derive(Debug, Args)]
#[command(mut_arg("algo", |a| a.hide(true)))]
pub struct CompareArgs {
    #[command(flatten)]
    map: MapArgs,
    /// The algorithms, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "saco,sacodm,mmas,acs",
          value_parser = choice::<Algorithm>(Algorithm::ALL.map(Algorithm::name)))]
    algos: Vec<Algorithm>,
    /// The shared colony options (`--seed` is the first seed).
    #[command(flatten)]
    aco: AcoArgs,
    /// Seeded runs per algorithm (seeds seed..seed+N−1).
    #[arg(long, default_value_t = 20, value_parser = super::limits::runs, help = super::limits::RUNS.help("Seeded runs per algorithm (seeds seed..seed+N−1)."))]
    runs: usize,
    #[command(flatten)]
    batch: BatchArgs,
    /// Run only share K of N (run indices K, K+N, …; K from 0); `acotc merge` joins the JSON outputs.
    #[arg(long, value_parser = parse_shard)]
    shard: Option<(usize, usize)>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Significance level of the pair tests (Mann–Whitney U, Holm over the pairs of a metric).
    #[arg(long, default_value_t = compare::DEFAULT_ALPHA, value_parser = super::limits::significance,
          help = super::limits::SIGNIFICANCE.help("Significance level of the pair tests (Mann–Whitney U with Holm's correction over the pairs of a metric)."))]
    significance: f64,
    /// Also write every run as CSV to this file (columns: algorithm, label, row, run, seed,
    /// length, cost, ratio, cost_ratio, elapsed_ms, epochs_run, epochs_to_best, improvement,
    /// epochs_to_within_1pct, error, moves; `row` names the ablation's row).
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Also write a PNG of the mean best-so-far cost per epoch, one curve per algorithm (per row
    /// with --ablation).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// The ablation ladder of each algorithm instead: its recommended settings (with the options
    /// given) with the ants alone, then + straightening, + corridor search, + relinking,
    /// + backward ants (the recommended hybrid), each row with the same seeds.
    #[arg(long, conflicts_with_all = ["pure", "shard"])]
    ablation: bool,
    #[command(flatten)]
    reference: super::pareto::ReferenceArgs,
    #[command(flatten)]
    ompl: super::bench_log::OmplArgs,
}

/// Runs `acotc compare`.
///
/// # Errors
/// Bad input (exit 2), no route in any run (exit 1).
pub fn compare(a: CompareArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let started = super::bench_log::Started::now();
    let map = a.map.load()?;
    let mut algorithms = a.algos.clone();
    algorithms.dedup();
    // Each algorithm at its recommended settings (its pure ones with --pure, or the preset's),
    // with the options given.
    let params = algorithms.iter().map(|&algo| a.aco.params_for(Some(algo))).collect();
    if a.ablation {
        let options =
            CompareOptions { algorithms, params, runs: a.runs, seed: a.aco.seed, jobs: a.batch.jobs(), shard: (0, 1) };
        return ablation(&a, &map, &options, started, out);
    }
    let options = CompareOptions {
        algorithms,
        params,
        runs: a.runs,
        seed: a.aco.seed,
        jobs: a.batch.jobs(),
        shard: a.shard.unwrap_or((0, 1)),
    };
    let (k, n) = options.shard;
    let total = options.algorithms.len() * (k..a.runs).step_by(n).len();
    let bar = progress_bar(total, a.batch.quiet, "compare");
    let cancel = super::interrupt::on_ctrl_c("compare: Ctrl-C: stopping; the finished runs are reported");
    let c = compare::compare_beside(&map, &options, a.reference.front_options(), tick(&bar), || {
        cancel.load(Ordering::Relaxed)
    })?;
    bar.finish_and_clear();
    let finished = c.algorithms.iter().map(|r| r.runs).sum::<usize>();
    let cancelled = cancelled_after(&cancel, finished, total, "runs");
    if c.algorithms.iter().all(|r| r.success == 0) && (cancelled.is_some() || !c.algorithms.iter().all(|r| r.runs == 0))
    {
        return Err(cancelled.unwrap_or_else(|| super::no_route(anyhow!("no route in any run of any algorithm"))));
    }
    if let Some(p) = &a.csv {
        crate::map::formats::write_atomic(p, c.to_csv().as_bytes()).map_err(bad)?;
    }
    a.ompl.write(|| crate::ompl::from_comparison(&map, &c, &started.context()))?;
    if let Some(p) = &a.plot {
        plot_curves(&c, p).map_err(bad)?;
    }
    if a.json {
        let mut v = serde_json::to_value(&c).map_err(|e| bad(anyhow!(e)))?;
        v["kind"] = json!("compare");
        v["shard"] = json!([k, n]);
        add_pairs(&mut v, &c, a.significance)?;
        writeln!(out, "{v}").map_err(io)?;
    } else {
        write!(out, "{}", table_at(&c, a.significance)).map_err(io)?;
    }
    cancelled.map_or(Ok(()), Err)
}

/// The progress bar's step after each finished run: the algorithm and seed, one more done.
fn tick(bar: &indicatif::ProgressBar) -> impl FnMut(usize, usize, Algorithm, &compare::CompareRun) + '_ {
    |_, _, alg, r| {
        bar.set_message(format!("{} seed {}", alg.name(), r.seed));
        bar.inc(1);
    }
}

/// Runs `acotc compare --ablation`: each algorithm's ladder, printed as a table or JSON, and
/// the rows' mean convergence curves with `--plot`.
fn ablation(
    a: &CompareArgs,
    map: &crate::map::GridMap,
    options: &CompareOptions,
    started: super::bench_log::Started,
    out: &mut dyn Write,
) -> Result<(), Failure> {
    let rows = options.algorithms.len() * crate::aco::Params::ablation(&crate::aco::Params::default()).len();
    let bar = progress_bar(rows * options.runs, a.batch.quiet, "ablation");
    let cancel = super::interrupt::on_ctrl_c("compare: Ctrl-C: stopping; the finished runs are reported");
    let c =
        compare::ablation(map, options, a.reference.front_options(), tick(&bar), || cancel.load(Ordering::Relaxed))?;
    bar.finish_and_clear();
    let finished = c.ablation.iter().map(|r| r.result.runs).sum::<usize>();
    let cancelled = cancelled_after(&cancel, finished, rows * options.runs, "runs");
    if c.ablation.iter().all(|r| r.result.success == 0) {
        return Err(cancelled.unwrap_or_else(|| super::no_route(anyhow!("no route in any run of any row"))));
    }
    if let Some(p) = &a.csv {
        crate::map::formats::write_atomic(p, c.to_csv().as_bytes()).map_err(bad)?;
    }
    a.ompl.write(|| crate::ompl::from_ablation(map, &c, &started.context()))?;
    if let Some(p) = &a.plot {
        let title = format!("{}: mean best-so-far cost per epoch, helper by helper", c.query.map);
        let curves: Vec<(String, &[Option<f64>])> = c
            .ablation
            .iter()
            .map(|r| {
                (
                    format!(
                        "{}: {}",
                        r.result.algorithm.parse::<Algorithm>().map_or(r.result.algorithm.as_str(), |a| a.label()),
                        r.row
                    ),
                    r.result.mean_best_so_far.as_slice(),
                )
            })
            .collect();
        plot_series(title, &curves, p).map_err(bad)?;
    }
    if a.json {
        let mut v = serde_json::to_value(&c).map_err(|e| bad(anyhow!(e)))?;
        v["kind"] = json!("ablation");
        writeln!(out, "{v}").map_err(io)?;
    } else {
        write!(out, "{}", ablation_table(&c)).map_err(io)?;
    }
    cancelled.map_or(Ok(()), Err)
}

/// The first line of a table: the query, the optimum, the best cost and the seeds.
fn query_line(
    map: &str,
    ends: (crate::map::Cell, crate::map::Cell),
    optimum: f64,
    best: (Option<&experiment::BestCost>, Option<&str>),
    seeds: (u64, usize),
) -> String {
    let best = match best {
        (Some(b), _) if b.exact => format!(", best cost {:.3} (exact)", b.best_cost),
        (Some(b), _) => format!(", best cost {:.3} (≥ {:.3})", b.best_cost, b.lower_bound),
        (None, Some(e)) => format!("; best cost not computed: {e}"),
        (None, None) => String::new(),
    };
    let ((sx, sy), (tx, ty)) = ends;
    let last = seeds.0.saturating_add(seeds.1.max(1) as u64 - 1);
    format!("{map} from ({sx},{sy}) to ({tx},{ty}), optimum {optimum:.3}{best}, seeds {}..{last}\n", seeds.0)
}

/// The header of the figures' columns, after a first column `width` wide.
fn header(width: usize) -> String {
    format!(
        "  {:<width$} {:>7} {:>10} {:>11} {:>10} {:>10} {:>10} {:>10} {:>14} {:>8} {:>12}\n",
        "",
        "runs",
        "success",
        "mean ratio",
        "worst",
        "mean cost",
        "worst cost",
        "mean ms",
        "epochs to best",
        "improve",
        "1% epoch (n)"
    )
}

/// One row of figures, named `name` in a first column `width` wide.
fn figures_row(name: &str, width: usize, r: &compare::AlgorithmResult) -> String {
    let opt = |v: Option<f64>, p: usize| v.map_or_else(|| "-".to_string(), |x| format!("{x:.p$}"));
    let l = &r.learning;
    format!(
        "  {:<width$} {:>7} {:>10} {:>11} {:>10} {:>10} {:>10} {:>10.2} {:>14} {:>8} {:>12}\n",
        name,
        r.runs,
        format!("{}/{}", r.success, r.runs),
        opt(r.mean_ratio, 4),
        opt(r.worst_ratio, 4),
        opt(r.mean_cost_ratio, 4),
        opt(r.worst_cost_ratio, 4),
        r.mean_ms,
        opt(r.epochs_to_best, 1),
        l.improvement.map_or_else(|| "-".to_string(), |i| format!("{:.1}%", 100.0 * i)),
        format!("{} ({})", opt(l.epochs_to_within_1pct, 1), l.reached_within_1pct)
    )
}

/// The colony's label, or its algorithm's name in an output without labels.
fn colony_name(r: &compare::AlgorithmResult) -> String {
    if r.label.is_empty() { r.algorithm.clone() } else { r.label.clone() }
}

/// The legend below a table.
const LEGEND: &str = "  (ratio: length over the optimum's; cost: length + fuzzy weight over the best cost; improve: mean of 1 − final length / the first epoch's shortest; 1% epoch: mean first epoch, from 1, whose shortest route so far is within 1% of the optimum, over the n runs that got there)\n";

/// Adds `alpha` and `pairs` ([`Comparison::pairs`] at `alpha`) to a comparison's JSON.
///
/// # Errors
/// Exit 2 if the pairs do not serialise (they always do).
pub fn add_pairs(v: &mut serde_json::Value, c: &Comparison, alpha: f64) -> Result<(), Failure> {
    v["alpha"] = json!(alpha);
    v["pairs"] = serde_json::to_value(c.pairs(alpha)).map_err(|e| bad(anyhow!(e)))?;
    Ok(())
}

/// The pairs block under a comparison's table: for each metric and pair of colonies, the better
/// one (lower ratios), p, Holm's p, A₁₂ and its magnitude; `*` marks Holm's p ≤ `alpha`.
pub fn pairs_block(c: &Comparison, alpha: f64) -> String {
    let pairs = c.pairs(alpha);
    if pairs.is_empty() {
        return String::new();
    }
    // The algorithms' short names: the colonies' helpers are in the rows above.
    let name = |alg: &str| alg.parse::<Algorithm>().map_or(alg, |a| a.label()).to_string();
    let width = c.algorithms.iter().map(|r| name(&r.algorithm).chars().count()).max().unwrap_or(0).max(6);
    let p_text = |p: f64| if p < 1e-4 { format!("{p:.1e}") } else { format!("{p:.4}") };
    let ci = |v: Option<[f64; 2]>| v.map_or_else(|| "-".to_string(), |[lo, hi]| format!("[{lo:.4}, {hi:.4}]"));
    let mut s = String::from("  95% bootstrap intervals of the mean ratios:\n");
    for r in &c.algorithms {
        s += &format!(
            "  {:<width$} length {}, cost {}\n",
            name(&r.algorithm),
            ci(r.mean_ratio_ci),
            ci(r.mean_cost_ratio_ci)
        );
    }
    s += &format!(
        "  pairs (two-sided Mann–Whitney U; Holm over the pairs of each metric; * Holm p ≤ {alpha}):\n  {:<10} \
         {:<width$} {:<width$} {:<width$} {:>9} {:>9} {:>6}  magnitude\n",
        "metric", "a", "b", "better", "p", "p_holm", "A12"
    );
    for t in &pairs {
        let better = t.better.as_deref().map_or_else(|| "-".to_string(), name);
        s += &format!(
            "  {:<10} {:<width$} {:<width$} {:<width$} {:>9} {:>9} {:>6.3}  {}{}\n",
            t.metric,
            name(&t.a),
            name(&t.b),
            better,
            p_text(t.p_value),
            p_text(t.p_holm),
            t.a12,
            t.magnitude.name(),
            if t.significant { " *" } else { "" }
        );
    }
    s + "  (A12: chance that a's ratio exceeds b's, ties one half; below 0.5 a is better; negligible < 0.56 ≤ small < 0.64 ≤ medium < 0.71 ≤ large, on max(A, 1 − A))\n"
}

/// [`table`] with the pairs block at significance level `alpha` ([`pairs_block`]).
pub fn table_at(c: &Comparison, alpha: f64) -> String {
    table_rows(c) + &pairs_block(c, alpha)
}

/// The comparison as a text table: each colony by its label ([`crate::aco::Params::label`]),
/// length ratios to the optimum, cost ratios to the best cost, how the runs learned, and the
/// pairs block at [`compare::DEFAULT_ALPHA`].
pub fn table(c: &Comparison) -> String {
    table_at(c, compare::DEFAULT_ALPHA)
}

/// The rows of [`table`] without its pairs block.
fn table_rows(c: &Comparison) -> String {
    let name = colony_name;
    let width = c.algorithms.iter().map(|r| name(r).chars().count()).max().unwrap_or(0).max(8);
    let mut s = query_header(&c.query, c.runs_per_algorithm, c.algorithms.iter().map(|r| r.runs));
    s += &header(width);
    for r in &c.algorithms {
        s += &figures_row(&name(r), width, r);
    }
    s + LEGEND
}

/// The query's line above a table: the map and its movement rule, the ends, the optimum, the best
/// cost and the seeds of `runs` (per colony or per row); when a row `finished` fewer (a batch
/// stopped early), the seeds that did run.
fn query_header(q: &compare::Query, runs: usize, finished: impl Iterator<Item = usize>) -> String {
    let best = (q.cost_reference.as_ref(), q.cost_reference_error.as_deref());
    let map = format!("{}, {}", q.map, q.moves.label());
    let done = finished.max().unwrap_or(0).min(runs);
    let mut s = query_line(&map, (q.start, q.target), q.optimal_length, best, (q.seed, done.max(1)));
    if done < runs {
        s.insert_str(
            s.len() - 1,
            &format!(" (stopped early: at most {done} of the {runs} runs asked per row finished)"),
        );
    }
    s
}

/// The ablation as a text table: per algorithm its label at the ants alone and at the last row,
/// then one line per row of the ladder.
pub fn ablation_table(c: &compare::Ablation) -> String {
    let width = c.ablation.iter().map(|r| r.row.chars().count() + 2).max().unwrap_or(0).max(8);
    let mut s = query_header(&c.query, c.runs_per_row, c.ablation.iter().map(|r| r.result.runs));
    s += &header(width);
    let mut last = "";
    for (i, r) in c.ablation.iter().enumerate() {
        if r.result.algorithm != last {
            last = &r.result.algorithm;
            let end = c.ablation[i..]
                .iter()
                .take_while(|q| q.result.algorithm == last)
                .last()
                .map_or("", |q| q.result.label.as_str());
            s += &format!("  {} → {end}\n", r.result.label);
        }
        s += &figures_row(&format!("  {}", r.row), width, &r.result);
    }
    s + LEGEND
}

/// Writes a PNG of the mean best-so-far cost per epoch, one curve per algorithm (drawn by
/// [`crate::plot::draw_line_chart`]).
///
/// # Errors
/// A message naming the file when it cannot be drawn or written.
pub fn plot_curves(c: &Comparison, path: &Path) -> anyhow::Result<()> {
    let curves: Vec<(String, &[Option<f64>])> =
        c.algorithms.iter().map(|a| (colony_name(a), a.mean_best_so_far.as_slice())).collect();
    plot_series(format!("{}: mean best-so-far cost per epoch", c.query.map), &curves, path)
}

/// Curve `i` of `n` drawn apart from the others, so that one lying on another still shows: every
/// other curve dashed, and a marker shape of its own on every `n`-th point from point `i` (curves
/// sharing the epochs never put a marker on the same one).
fn distinct(s: crate::plot::Series, i: usize, n: usize) -> crate::plot::Series {
    use crate::plot::MarkerShape;
    const SHAPES: [MarkerShape; 5] =
        [MarkerShape::Circle, MarkerShape::Square, MarkerShape::Triangle, MarkerShape::Diamond, MarkerShape::Cross];
    let len = s.points.len();
    // About eight markers per curve, at least n points apart so the offsets stay distinct.
    let every = (len / 8).max(n).max(1);
    let s = s.marked(SHAPES[i % SHAPES.len()], every, i % every);
    if i % 2 == 1 { s.dashed() } else { s }
}

/// Writes a PNG of named curves of a value per epoch (`None`: no point), one colour each.
///
/// # Errors
/// A message naming the file when it cannot be drawn or written, or when no curve has a point.
pub fn plot_series(title: String, curves: &[(String, &[Option<f64>])], path: &Path) -> anyhow::Result<()> {
    use crate::plot::{self, LineChart, Series};
    let mut chart = LineChart::new(title, "epoch", "cost");
    for (i, (name, values)) in curves.iter().enumerate() {
        let pts = values.iter().enumerate().filter_map(|(e, v)| v.map(|v| ((e + 1) as f64, v))).collect();
        chart = chart.series(distinct(Series::new(name.as_str(), pts, plot::palette(i)), i, curves.len()));
    }
    let Some(x1) = chart.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)).reduce(f64::max) else {
        return Err(anyhow!("{}: no run found a route, nothing to plot", path.display()));
    };
    chart.x_range = Some((1.0, x1.max(2.0)));
    plot::write_png(path, (900, 560), |area| plot::draw_line_chart(area, &chart)).map_err(|e| match e {
        plot::PlotError::Write { .. } => anyhow!(e),
        e => anyhow!("{}: cannot draw the plot: {e}", path.display()),
    })
}
