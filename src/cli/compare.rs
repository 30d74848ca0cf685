//! `acotc compare`: algorithms side by side on one map (issue 9), and what every batch command
//! shares: `--jobs N`, `--quiet`, the parsing of `--shard K/N` and the progress bar.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::anyhow;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;

use super::{AcoArgs, Failure, MapArgs, bad, choice, io};
use crate::aco::Algorithm;
use crate::compare::{self, CompareOptions, Comparison};
use crate::experiment;

/// `--jobs`, `--quiet`: how a batch runs.
#[derive(Debug, Args)]
pub struct BatchArgs {
    /// Threads for the runs (default: every core); the results are the same for any number.
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    pub jobs: Option<u16>,
    /// No progress bar (there is none when stderr is not a terminal either).
    #[arg(long)]
    pub quiet: bool,
}

impl BatchArgs {
    /// The number of threads.
    pub fn jobs(&self) -> usize {
        jobs(self.jobs)
    }
}

/// `--jobs N`, or every core.
pub fn jobs(n: Option<u16>) -> usize {
    n.map_or_else(experiment::all_cores, usize::from)
}

/// Parses `K/N` with `K < N`.
///
/// # Errors
/// A message naming the bad text.
pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let (k, n) = s.split_once('/').ok_or_else(|| format!("'{s}' is not K/N"))?;
    let num = |t: &str| t.trim().parse::<usize>().map_err(|_| format!("'{t}' in '{s}' is not a whole number ≥ 0"));
    let (k, n) = (num(k)?, num(n)?);
    if n == 0 || k >= n {
        return Err(format!("'{s}': need N ≥ 1 and 0 ≤ K < N"));
    }
    Ok((k, n))
}

/// A progress bar of `total` steps on stderr: hidden with `quiet`, and by indicatif when stderr
/// is not a terminal.
pub fn progress_bar(total: usize, quiet: bool, what: &str) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total as u64);
    if let Ok(style) = ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} {msg} ({elapsed}, ~{eta} left)") {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_prefix(what.to_string());
    bar
}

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
    #[arg(long, default_value_t = 20)]
    runs: usize,
    #[command(flatten)]
    batch: BatchArgs,
    /// Run only share K of N (run indices K, K+N, …; K from 0); `acotc merge` joins the JSON outputs.
    #[arg(long, value_parser = parse_shard)]
    shard: Option<(usize, usize)>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Also write every run as CSV to this file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Also write a PNG of the mean best-so-far cost per epoch, one curve per algorithm.
    #[arg(long)]
    plot: Option<PathBuf>,
    #[command(flatten)]
    reference: super::pareto::ReferenceArgs,
}

/// Runs `acotc compare`.
///
/// # Errors
/// Bad input (exit 2), no route in any run (exit 1).
pub fn compare(a: CompareArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let map = a.map.load()?;
    if a.runs == 0 {
        return Err(bad(anyhow!("--runs 0: need at least one run")));
    }
    let mut algorithms = a.algos.clone();
    algorithms.dedup();
    // Each algorithm at its recommended settings (or the preset's), with the options given.
    let params = algorithms.iter().map(|&algo| a.aco.params_for(Some(algo))).collect();
    let options = CompareOptions {
        algorithms,
        params,
        runs: a.runs,
        seed: a.aco.seed,
        jobs: a.batch.jobs(),
        shard: a.shard.unwrap_or((0, 1)),
    };
    let (k, n) = options.shard;
    let bar = progress_bar(options.algorithms.len() * (k..a.runs).step_by(n).len(), a.batch.quiet, "compare");
    let c = compare::compare_beside(
        &map,
        &options,
        a.reference.front_options(),
        |_, _, alg, r| {
            bar.set_message(format!("{} seed {}", alg.name(), r.seed));
            bar.inc(1);
        },
        || false,
    )?;
    bar.finish_and_clear();
    if c.algorithms.iter().all(|r| r.success == 0) && !c.algorithms.iter().all(|r| r.runs == 0) {
        return Err(super::no_route(anyhow!("no route in any run of any algorithm")));
    }
    if let Some(p) = &a.csv {
        crate::map::formats::write_atomic(p, to_csv(&c).as_bytes()).map_err(bad)?;
    }
    if let Some(p) = &a.plot {
        plot_curves(&c, p).map_err(bad)?;
    }
    if a.json {
        let mut v = serde_json::to_value(&c).map_err(|e| bad(anyhow!(e)))?;
        v["kind"] = json!("compare");
        v["shard"] = json!([k, n]);
        writeln!(out, "{v}").map_err(io)?;
    } else {
        write!(out, "{}", table(&c)).map_err(io)?;
    }
    Ok(())
}

/// The comparison as a text table: length ratios to the optimum, cost ratios to the best cost.
pub fn table(c: &Comparison) -> String {
    let opt = |v: Option<f64>, p: usize| v.map_or_else(|| "-".to_string(), |x| format!("{x:.p$}"));
    let best = match (&c.cost_reference, &c.cost_reference_error) {
        (Some(b), _) if b.exact => format!(", best cost {:.3} (exact)", b.best_cost),
        (Some(b), _) => format!(", best cost {:.3} (≥ {:.3})", b.best_cost, b.lower_bound),
        (None, Some(e)) => format!("; best cost not computed: {e}"),
        (None, None) => String::new(),
    };
    let mut s = format!(
        "{} from ({},{}) to ({},{}), optimum {:.3}{best}, seeds {}..{}\n  {:<8} {:>7} {:>10} {:>11} {:>10} {:>10} {:>10} {:>10} {:>14}\n",
        c.map,
        c.start.0,
        c.start.1,
        c.target.0,
        c.target.1,
        c.optimal_length,
        c.seed,
        c.seed + c.runs_per_algorithm as u64 - 1,
        "",
        "runs",
        "success",
        "mean ratio",
        "worst",
        "mean cost",
        "worst cost",
        "mean ms",
        "epochs to best"
    );
    for r in &c.algorithms {
        s += &format!(
            "  {:<8} {:>7} {:>10} {:>11} {:>10} {:>10} {:>10} {:>10.2} {:>14}\n",
            r.algorithm,
            r.runs,
            format!("{}/{}", r.success, r.runs),
            opt(r.mean_ratio, 4),
            opt(r.worst_ratio, 4),
            opt(r.mean_cost_ratio, 4),
            opt(r.worst_cost_ratio, 4),
            r.mean_ms,
            opt(r.epochs_to_best, 1)
        );
    }
    s += "  (ratio: length over the optimum's; cost: length + fuzzy weight over the best cost)\n";
    s
}

/// Every run as CSV.
pub fn to_csv(c: &Comparison) -> String {
    let f = |v: Option<f64>| v.map_or_else(String::new, |x| x.to_string());
    let mut s =
        String::from("algorithm,seed,length,cost,ratio,cost_ratio,elapsed_ms,epochs_run,epochs_to_best,error\n");
    for a in &c.algorithms {
        for r in &a.run_rows {
            s += &format!(
                "{},{},{},{},{},{},{},{},{},{}\n",
                a.algorithm,
                r.seed,
                f(r.length),
                f(r.cost),
                f(r.ratio),
                f(r.cost_ratio),
                r.elapsed_ms,
                r.epochs_run,
                r.epochs_to_best,
                r.error.as_deref().map_or(String::new(), |e| format!("\"{}\"", e.replace('"', "'")))
            );
        }
    }
    s
}

/// Writes a PNG of the mean best-so-far cost per epoch, one curve per algorithm (drawn by
/// [`crate::plot::draw_line_chart`]).
///
/// # Errors
/// A message naming the file when it cannot be drawn or written.
pub fn plot_curves(c: &Comparison, path: &Path) -> anyhow::Result<()> {
    use crate::plot::{self, LineChart, Series};
    let mut chart = LineChart::new(format!("{}: mean best-so-far cost per epoch", c.map), "epoch", "cost");
    for (i, a) in c.algorithms.iter().enumerate() {
        let pts = a.mean_best_so_far.iter().enumerate().filter_map(|(e, v)| v.map(|v| ((e + 1) as f64, v))).collect();
        chart = chart.series(Series::new(a.algorithm.as_str(), pts, plot::palette(i)));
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
