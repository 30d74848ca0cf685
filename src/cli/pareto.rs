//! `acotc pareto MAP` and `acotc optimal MAP --objective fuzzy`: the paper's objective exactly
//! ([`crate::pareto`]): the Pareto front of (length, effort), the best fuzzy cost `Y`
//! over it and a proven lower bound `Z` on the cost of every route; `--plot` draws the front
//! ([`crate::plot::pareto`]). And what the other commands share to judge a colony's routes by
//! that best cost: `--max-labels` ([`ReferenceArgs`]) and the error of a failed search.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::anyhow;
use clap::Args;
use serde_json::json;

use super::{Failure, MapArgs, bad, check_ends, io, limits, no_route};
use crate::aco::{Algorithm, Params};
use crate::error::ErrorKind;
use crate::experiment::{self, BestCost};
use crate::fuzzy::PathCost;
use crate::map::{self, CSpace, GridMap};
use crate::pareto::{CostReference, Front, FrontError, FrontOptions};
use crate::plot::pareto::{CostGrid, ParetoChart};

/// `--max-labels` of the commands that judge a colony's routes by the best cost.
#[derive(Debug, Args)]
pub struct ReferenceArgs {
    /// Label budget of the Pareto search behind the best cost.
    #[arg(long = "max-labels", value_name = "N", value_parser = limits::reference_labels,
          help = limits::REFERENCE_LABELS.help(&format!("Label budget of the exact Pareto search behind the best cost Y that each route's cost ratio (length + fuzzy weight over Y) is measured against, once per query (default {}; 0 = do not compute it). Past it, the cost ratio is left out.", experiment::REFERENCE_MAX_LABELS)))]
    pub max_labels: Option<usize>,
}

impl ReferenceArgs {
    /// The search's bounds, `None` for `--max-labels 0`.
    pub fn front_options(&self) -> Option<FrontOptions> {
        match self.max_labels {
            Some(0) => None,
            Some(n) => Some(FrontOptions { max_labels: n }),
            None => Some(FrontOptions { max_labels: experiment::REFERENCE_MAX_LABELS }),
        }
    }
}

/// `acotc pareto MAP`.
#[derive(Debug, Args)]
pub struct ParetoArgs {
    #[command(flatten)]
    map: MapArgs,
    /// STA tuning factor k of the cost.
    #[arg(long, value_parser = limits::k, help = limits::K.help("STA tuning factor k of the fuzzy cost (default: the colony's, 0.75)."))]
    k: Option<f64>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// Also draw the front (effort against length, iso-cost lines, the best cost) as a PNG.
    #[arg(long, value_name = "FILE.png")]
    plot: Option<PathBuf>,
    /// Label budget.
    #[arg(long, value_name = "N", value_parser = limits::max_labels, help = limits::MAX_LABELS.help(&format!("The most labels the Pareto search may generate (32 bytes each; default {}); past it the command stops with exit 1.", crate::pareto::DEFAULT_MAX_LABELS)))]
    max_labels: Option<usize>,
    /// Colony runs beside the front.
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = limits::colony_runs, help = limits::COLONY_RUNS.help("Also run the colony at its recommended settings (with this k) with seeds 1..N and report (and plot) each route's length, effort and cost ratio."))]
    colony_runs: usize,
}

/// The [`Failure`] of a Pareto search that did not finish: no route (exit 1) for a blocked end, an
/// unreachable target or the label budget, 130 for a cancel.
pub fn front_failure(e: FrontError, map: &GridMap) -> Failure {
    match e {
        FrontError::Unreachable => {
            let (s, t) = (map.start(), map.target());
            no_route(anyhow!("no route exists from ({},{}) to ({},{}) for this robot size", s.0, s.1, t.0, t.1))
        }
        FrontError::LabelBudget { .. } => no_route(anyhow!("no Pareto front: {e}; raise --max-labels")),
        FrontError::Blocked { .. } => no_route(anyhow!("no route: {e}")),
        FrontError::Cancelled => Failure::new(ErrorKind::Cancelled, anyhow!("{e}")),
    }
}

/// What one exact search gives: the front, the best cost and the time.
pub struct Exact {
    /// The cost used.
    pub cost: PathCost,
    /// `D0`.
    pub d0: f64,
    /// The front.
    pub front: Front,
    /// The best cost and the bound.
    pub reference: CostReference,
    /// Time of the search and the bound, in ms.
    pub elapsed_ms: f64,
}

/// The front and best cost of `map`'s query by the paper's cost with factor `k`.
///
/// # Errors
/// A [`Failure`]: an end off the map or blocked, no route, the label budget.
pub fn exact(map: &GridMap, k: f64, max_labels: Option<usize>) -> Result<Exact, Failure> {
    let cs = CSpace::new(map);
    check_ends(map, &cs)?;
    let cost = PathCost::paper(k);
    let opts = max_labels.map_or_else(FrontOptions::default, |n| FrontOptions { max_labels: n });
    let (s, t) = (map.start(), map.target());
    let t0 = Instant::now();
    let front = crate::pareto::front(&cs, s, t, &opts, &mut |_| true).map_err(|e| front_failure(e, map))?;
    let d0 = map::distance(s, t);
    let reference = CostReference::new(&front, &cost, d0).ok_or_else(|| front_failure(FrontError::Unreachable, map))?;
    Ok(Exact { cost, d0, front, reference, elapsed_ms: t0.elapsed().as_secs_f64() * 1e3 })
}

/// The colony's parameters for `pareto --colony-runs`: the recommended settings with this `k`.
fn colony_params(k: f64) -> Params {
    Params { k, keep_routes: false, ..Params::recommended(Algorithm::default()) }
}

/// Runs `acotc pareto`.
///
/// # Errors
/// Bad input (exit 2), no route or the label budget (exit 1).
pub fn pareto(a: ParetoArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let map = a.map.load()?;
    let k = a.k.unwrap_or_else(|| Params::recommended(Algorithm::default()).k);
    let x = exact(&map, k, a.max_labels)?;
    let r = &x.reference;
    let points: Vec<_> = x
        .front
        .points
        .iter()
        .map(|p| {
            let c = x.cost.evaluate_parts(p.length, p.effort, x.d0);
            (p, c.fuzzy_weight, c.length + c.fuzzy_weight)
        })
        .collect();
    let colony = if a.colony_runs > 0 {
        let params = colony_params(k);
        let e =
            experiment::run_experiment_beside(&map, &params, 1, a.colony_runs, super::batch::jobs(None), None, &mut ())
                .map_err(Failure::from)?;
        let best = BestCost::from_reference(r, x.front.labels, x.elapsed_ms);
        e.runs
            .iter()
            .map(|run| {
                let c = run.length + run.fuzzy_weight;
                json!({"seed": run.seed, "length": run.length, "effort": run.effort, "cost": c, "cost_ratio": best.ratio(c)})
            })
            .collect()
    } else {
        Vec::new()
    };
    if let Some(p) = &a.plot {
        plot(&map, &x, &colony, p).map_err(bad)?;
    }
    let (s, t) = (map.start(), map.target());
    if a.json {
        let front: Vec<_> = points
            .iter()
            .map(|(p, w, c)| json!({"length": p.length, "effort": p.effort, "fuzzy_weight": w, "cost": c, "path": p.path}))
            .collect();
        let v = json!({
            "map": map.name(), "start": s, "target": t, "radius": map.robot_radius(), "moves": map.moves(),
            "k": x.cost.k(), "front": front,
            "best_cost": r.best_cost, "lower_bound": r.lower_bound, "exact": r.exact,
            "best": {"length": r.length, "effort": r.effort, "fuzzy_weight": r.fuzzy_weight, "path": r.path},
            "front_size": r.front_size, "labels": x.front.labels, "expanded": x.front.expanded,
            "elapsed_ms": x.elapsed_ms, "colony": colony,
        });
        writeln!(out, "{v}").map_err(io)?;
        return Ok(());
    }
    let mut text = format!(
        "Pareto front of (length, effort) on {} from ({},{}) to ({},{}), robot radius {}, {}, k {}: {} routes\n",
        map.name(),
        s.0,
        s.1,
        t.0,
        t.1,
        map.robot_radius(),
        map.moves().label(),
        x.cost.k(),
        points.len()
    );
    text += &format!("  {:>4} {:>10} {:>10} {:>13} {:>10}\n", "", "length", "effort", "fuzzy weight", "cost");
    for (i, (p, w, c)) in points.iter().enumerate() {
        let best = if p.path == r.path { "*" } else { " " };
        text += &format!("  {best}{:>3} {:>10.3} {:>10.3} {:>13.3} {:>10.3}\n", i + 1, p.length, p.effort, w, c);
    }
    text += &format!(
        "  best cost Y {:.4} (*: length {:.3}, effort {:.3}, fuzzy weight {:.3})\n",
        r.best_cost, r.length, r.effort, r.fuzzy_weight
    );
    text += &if r.exact {
        format!("  lower bound Z {:.4}: exact, no route costs less\n", r.lower_bound)
    } else {
        format!("  lower bound Z {:.4}: Y − Z = {:.4}\n", r.lower_bound, r.best_cost - r.lower_bound)
    };
    text += &format!("  {:.1} ms, {} labels ({} expanded)\n", x.elapsed_ms, x.front.labels, x.front.expanded);
    if !colony.is_empty() {
        let ratios: Vec<f64> = colony.iter().filter_map(|c| c["cost_ratio"].as_f64()).collect();
        let (mean, worst) = experiment::mean_and_worst(&ratios);
        text += &format!(
            "  colony ({} seeds): cost ratio mean {:.4}, worst {:.4}\n",
            colony.len(),
            mean.unwrap_or(f64::NAN),
            worst.unwrap_or(f64::NAN)
        );
    }
    write!(out, "{text}").map_err(io)
}

/// Draws the front of `x` with the colony's routes (`{length, effort}` objects) to `path`.
fn plot(map: &GridMap, x: &Exact, colony: &[serde_json::Value], path: &Path) -> anyhow::Result<()> {
    let r = &x.reference;
    let mut chart = ParetoChart {
        title: format!("{}: Pareto front of (length, effort), k {}, {}", map.name(), x.cost.k(), map.moves().label()),
        front: x.front.points.iter().map(|p| (p.length, p.effort)).collect(),
        best: (r.length, r.effort),
        best_cost: r.best_cost,
        lower_bound: r.lower_bound,
        exact: r.exact,
        colony: colony.iter().filter_map(|c| Some((c["length"].as_f64()?, c["effort"].as_f64()?))).collect(),
        iso: None,
    };
    chart.iso = Some(iso_grid(&chart, &x.cost, x.d0));
    crate::plot::write_png(path, (1100, 640), |area| crate::plot::pareto::draw_pareto(area, &chart)).map_err(
        |e| match e {
            crate::plot::PlotError::Write { .. } => anyhow!(e),
            e => anyhow!("{}: cannot draw the plot: {e}", path.display()),
        },
    )
}

/// The cost over the chart's view on a 121 × 81 grid, with five levels around the best cost:
/// one below it, itself, and three above, spaced by a quarter of the spread of the plotted costs.
fn iso_grid(chart: &ParetoChart, cost: &PathCost, d0: f64) -> CostGrid {
    let ((l0, l1), (e0, e1)) = chart.view();
    let (nl, ne) = (121, 81);
    let lengths: Vec<f64> = (0..nl).map(|i| l0 + (l1 - l0) * i as f64 / (nl - 1) as f64).collect();
    let efforts: Vec<f64> = (0..ne).map(|i| e0 + (e1 - e0) * i as f64 / (ne - 1) as f64).collect();
    let paper = |l: f64, e: f64| {
        let c = cost.evaluate_parts(l, e, d0);
        c.length + c.fuzzy_weight
    };
    let values: Vec<f64> = efforts.iter().flat_map(|&e| lengths.iter().map(move |&l| paper(l, e))).collect();
    let y = chart.best_cost;
    let spread = chart.front.iter().chain(&chart.colony).map(|&(l, e)| paper(l, e) - y).fold(0.0f64, f64::max);
    let step = (spread / 4.0).max(0.01 * y.abs()).max(0.1);
    let levels = [-1.0, 0.0, 1.0, 2.0, 4.0].iter().map(|m| y + m * step).filter(|v| *v > 0.0).collect();
    CostGrid { lengths, efforts, cost: values, levels }
}
