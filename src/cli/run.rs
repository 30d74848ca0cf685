//! `acotc run` (one seeded colony run beside the shortest route and the best cost) and `acotc
//! optimal` (the shortest route, or with `--objective fuzzy` the best cost and its bound).

use std::io::Write;
use std::time::Instant;

use serde_json::json;

use super::*;
use crate::plot::anim::{AnimOptions, Recorder};

/// The observer of `run`: a line per epoch on stderr (`--progress`), the frames of `--gif`.
struct Lines {
    progress: bool,
    gif: Option<Recorder>,
}

impl aco::Observer for Lines {
    fn epoch(&mut self, r: &aco::EpochRecord) -> aco::Control {
        if self.progress {
            eprintln!(
                "epoch {:>4}: {} ants reached, best {:.3}, mean {:.3}, best so far {:.3}",
                r.epoch + 1,
                r.reached,
                r.best_cost.unwrap_or(f64::NAN),
                r.mean_cost.unwrap_or(f64::NAN),
                r.best_so_far.unwrap_or(f64::NAN)
            );
        }
        if let Some(g) = &mut self.gif {
            g.epoch(r);
        }
        aco::Control::Continue
    }

    fn pheromone(&mut self, epoch: usize, tau: &[f64]) {
        if let Some(g) = &mut self.gif {
            g.pheromone(epoch, tau);
        }
    }
}

/// `--gif FILE.gif` and `--gif-every N` of `acotc run`.
#[derive(Debug, Args)]
pub struct GifArgs {
    /// Also write the run as an animated GIF: the map, the pheromone heat map, each epoch's ants'
    /// routes, the best route so far, a legend and the epoch number (maps above 512 cells a side
    /// are pooled to 512 pixels; at most 120 frames, spaced further apart on long runs).
    #[arg(long = "gif", value_name = "FILE.gif")]
    pub path: Option<PathBuf>,
    /// A frame every N epochs (the last epoch always has one). Accepted: [1, 1000000].
    #[arg(long = "gif-every", value_name = "N", default_value_t = 1, requires = "path",
          value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=1_000_000))]
    pub every: usize,
}

impl GifArgs {
    /// The recorder for a run on `map`, when a GIF is wanted.
    fn recorder(&self, map: &GridMap, cs: &CSpace, params: &Params) -> Option<Recorder> {
        let opts = AnimOptions { every: self.every, ..AnimOptions::default() };
        self.path.as_ref().map(|_| Recorder::new(map, cs, params.epochs, &opts))
    }

    /// Writes the GIF of `rec` to the file.
    fn write(&self, rec: Option<&Recorder>) -> Result<(), Failure> {
        let (Some(path), Some(rec)) = (&self.path, rec) else { return Ok(()) };
        let bytes = rec.gif().map_err(|e| bad(anyhow!("{}: {e}", path.display())))?;
        crate::plot::write_atomic(path, &bytes).map_err(|e| bad(anyhow!(e)))
    }
}

pub(super) fn cmd_run(a: RunArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let map = a.map.load()?;
    let mut params = a.aco.params();
    params.keep_routes |= a.gif.path.is_some();
    let t0 = Instant::now();
    let cs = CSpace::new(&map);
    let optimal = baseline::optimal(&cs, map.start(), map.target());
    let optimal_ms = t0.elapsed().as_secs_f64() * 1e3;
    let mut watch = Lines { progress: a.progress, gif: a.gif.recorder(&map, &cs, &params) };
    let t1 = Instant::now();
    let result = aco::run(&map, &params, &mut experiment::rng(a.aco.seed), &mut watch)?;
    let elapsed_ms = t1.elapsed().as_secs_f64() * 1e3;
    a.gif.write(watch.gif.as_ref())?;
    let f = RunFigures::new(&a, (&map, &cs), &params, (&result, elapsed_ms), (optimal.as_ref(), optimal_ms));
    if a.json {
        writeln!(out, "{}", run_json(&a, &map, &params, &result, &f)).map_err(io)?;
    } else {
        run_text(&a, &map, &params, &result, &f, out)?;
    }
    Ok(())
}

/// What `run` reports beside the route: the optimum, the clearance figures, the best cost and
/// how the run learned.
struct RunFigures {
    elapsed_ms: f64,
    optimal_ms: f64,
    opt_len: Option<f64>,
    opt_cost: Option<crate::fuzzy::CostParts>,
    gap: Option<f64>,
    tight: f64,
    opt_tight: Option<f64>,
    /// With a clearance weight: the exact optimum of length + clearance term, ours, and the gap.
    weighted: Option<f64>,
    ours_weighted: f64,
    weighted_gap: Option<f64>,
    paper_cost: f64,
    beside: BesideBest,
    learning: experiment::Learning,
}

impl RunFigures {
    fn new(
        a: &RunArgs,
        (map, cs): (&map::GridMap, &CSpace),
        params: &aco::Params,
        (result, elapsed_ms): (&aco::RunResult, f64),
        (optimal, optimal_ms): (Option<&baseline::Optimal>, f64),
    ) -> Self {
        let opt_len = optimal.map(|o| o.length);
        let d0 = map::distance(map.start(), map.target());
        let opt_cost = optimal.map(|o| crate::fuzzy::PathCost::paper(params.k).evaluate(&o.path, d0));
        let gap = opt_len.map(|o| experiment::BesideOptimum::new(result.cost.length, o).gap_percent);
        let layer = map::ClearanceLayer::new(map, map::DEFAULT_DECAY_CELLS);
        let weighted = (params.clearance > 0.0)
            .then(|| baseline::optimal_with_clearance(cs, &layer, params.clearance, map.start(), map.target()))
            .flatten()
            .map(|o| o.length + params.clearance * layer.route_penalty(&o.path));
        let ours_weighted = result.cost.length + result.cost.clearance;
        // The best cost over the exact Pareto front, timed apart from the A* optimum.
        let paper_cost = experiment::paper_cost(&result.cost);
        let beside = BesideBest::new(
            a.reference.front_options(),
            cs,
            (map.start(), map.target()),
            &crate::fuzzy::PathCost::paper(params.k),
            (!result.path.is_empty()).then_some(paper_cost),
        );
        Self {
            elapsed_ms,
            optimal_ms,
            opt_len,
            opt_cost,
            gap,
            tight: layer.tight_share(&result.path),
            opt_tight: optimal.map(|o| layer.tight_share(&o.path)),
            weighted,
            ours_weighted,
            weighted_gap: weighted.map(|w| 100.0 * (ours_weighted / w - 1.0)),
            paper_cost,
            beside,
            learning: opt_len.map(|o| experiment::Learning::of(result, o)).unwrap_or_default(),
        }
    }
}

/// `run --json`: one object.
fn run_json(
    a: &RunArgs,
    map: &map::GridMap,
    params: &aco::Params,
    result: &aco::RunResult,
    f: &RunFigures,
) -> serde_json::Value {
    let b = &f.beside;
    let mut v = json!({
        "map": map.name(),
        "algorithm": params.algorithm.name(),
        "seed": a.aco.seed,
        "start": result.start,
        "target": result.target,
        "robot_radius": map.robot_radius(),
        "path": result.path,
        "length": result.cost.length,
        "effort": result.cost.effort,
        "fuzzy_weight": result.cost.fuzzy_weight,
        "clearance": result.cost.clearance,
        "cost": result.cost.cost,
        "tight_share": f.tight,
        "optimal_tight_share": f.opt_tight,
        "weighted_length": f.ours_weighted,
        "optimal_weighted_length": f.weighted,
        "weighted_gap_percent": f.weighted_gap,
        "epochs_run": result.epochs_run,
        // Epochs are numbered from 1 wherever a person reads them (the text, the progress
        // lines, the GIF, `epochs_to_best` in experiment and compare).
        "best_epoch": result.best_epoch + 1,
        "stop": result.stop,
        "total_steps": result.total_steps,
        "escapes": result.escapes,
        "elapsed_ms": f.elapsed_ms,
        "optimal_length": f.opt_len,
        "optimal_ms": f.optimal_ms,
        "shortest_route_cost": f.opt_cost.map(|c| c.cost),
        "shortest_route_effort": f.opt_cost.map(|c| c.effort),
        "gap_percent": f.gap,
        "paper_cost": f.paper_cost,
        "cost_reference": b.best,
        "cost_reference_error": b.error,
        "reference_ms": b.ms,
        "cost_ratio": b.ratio,
        "cost_gap_percent": b.gap,
        "history": result.history.iter().map(|h| json!({
            "epoch": h.epoch, "best_cost": h.best_cost, "mean_cost": h.mean_cost,
            "best_so_far": h.best_so_far, "reached": h.reached})).collect::<Vec<_>>(),
        "params": params,
    });
    // The colony's name with its helpers, what the helpers did and how the run learned.
    v["moves"] = json!(map.moves());
    v["label"] = json!(params.label());
    v["pure"] = json!(params.is_pure());
    v["helper_calls"] = json!(result.helper_calls);
    v["improvement"] = json!(f.learning.improvement);
    v["epochs_to_within_1pct"] = json!(f.learning.epochs_to_within_1pct);
    v
}

/// `run`'s text.
fn run_text(
    a: &RunArgs,
    map: &map::GridMap,
    params: &aco::Params,
    result: &aco::RunResult,
    f: &RunFigures,
    out: &mut dyn Write,
) -> Result<(), Failure> {
    let c = result.cost;
    writeln!(
        out,
        "{} on {} ({}×{}), {}, seed {}: {} from ({},{}) to ({},{})",
        params.label(),
        map.name(),
        map.width(),
        map.height(),
        map.moves().label(),
        a.aco.seed,
        if result.path.is_empty() { "no route" } else { "route" },
        result.start.0,
        result.start.1,
        result.target.0,
        result.target.1
    )
    .map_err(io)?;
    write_parts(out, &c)?;
    if params.clearance > 0.0 {
        writeln!(out, "  clearance term {:.3} (weight {})", c.clearance, params.clearance).map_err(io)?;
        if let (Some(w), Some(g)) = (f.weighted, f.weighted_gap) {
            let ours = f.ours_weighted;
            writeln!(out, "  length + clearance {ours:.3}; the least possible {w:.3}, gap {g:.2}%").map_err(io)?;
        }
    }
    writeln!(
        out,
        "  {:.0}% of the route runs beside an obstacle or the edge{}",
        (100.0 * f.tight).max(0.0),
        f.opt_tight.map_or(String::new(), |o| format!(" (a shortest route: {:.0}%)", 100.0 * o))
    )
    .map_err(io)?;
    writeln!(
        out,
        "  epochs {} (best in epoch {}, stopped: {}), {:.2} ms",
        result.epochs_run,
        result.best_epoch + 1,
        result.stop.describe(),
        f.elapsed_ms
    )
    .map_err(io)?;
    if !params.is_pure() {
        let h = result.helper_calls;
        writeln!(out, "  helpers: {} region searches, {} route rewrites", h.region_searches, h.route_rewrites)
            .map_err(io)?;
    }
    write_optimal(out, f.opt_len.zip(f.gap), f.optimal_ms, f.opt_cost.as_ref())?;
    let paper = if params.clearance > 0.0 {
        format!(" (of length + fuzzy weight {:.3}, without the clearance term)", f.paper_cost)
    } else {
        String::new()
    };
    f.beside.write(out, &paper)
}

/// A route's length, effort, fuzzy weight and cost, on one line (`run` and `cost`).
pub(super) fn write_parts(out: &mut dyn Write, c: &crate::fuzzy::CostParts) -> Result<(), Failure> {
    writeln!(
        out,
        "  length {:.3}  effort {:.3}  fuzzy weight {:.3}  cost {:.3}",
        c.length, c.effort, c.fuzzy_weight, c.cost
    )
    .map_err(io)
}

/// A route's cost beside the best cost Y of its ends: the reference (timed; its error when it
/// could not be had) and the route's ratio and gap to it. `run` and `cost` report it alike.
pub(super) struct BesideBest {
    pub(super) best: Option<experiment::BestCost>,
    pub(super) error: Option<String>,
    pub(super) ms: Option<f64>,
    pub(super) ratio: Option<f64>,
    pub(super) gap: Option<f64>,
}

impl BesideBest {
    /// The best cost from `ends.0` to `ends.1` by `pc` within `opts`' label budget (`None`: not
    /// asked for), beside a route of paper cost `route_cost` (`None`: no route).
    pub(super) fn new(
        opts: Option<crate::pareto::FrontOptions>,
        cs: &CSpace,
        ends: (Cell, Cell),
        pc: &crate::fuzzy::PathCost,
        route_cost: Option<f64>,
    ) -> Self {
        let t0 = Instant::now();
        let reference = opts.map(|o| experiment::best_cost(cs, ends.0, ends.1, pc, &o, &mut |_| true).map(|(b, _)| b));
        let ms = reference.as_ref().map(|_| t0.elapsed().as_secs_f64() * 1e3);
        let (best, error) = match reference {
            Some(Ok(b)) => (Some(b), None),
            Some(Err(e)) => (None, Some(e.to_string())),
            None => (None, None),
        };
        let ratio = best.as_ref().zip(route_cost).map(|(b, c)| b.ratio(c));
        BesideBest { best, error, ms, ratio, gap: ratio.map(|r| 100.0 * (r - 1.0)) }
    }

    /// The text line: Y, its bound, the time and the route's cost gap, `note` after it.
    pub(super) fn write(&self, out: &mut dyn Write, note: &str) -> Result<(), Failure> {
        match (&self.best, &self.error) {
            (Some(b), _) => {
                let bound = if b.exact {
                    "exact".to_string()
                } else {
                    format!("≥ {:.3}, Y − Z = {:.3}", b.lower_bound, b.best_cost - b.lower_bound)
                };
                writeln!(
                    out,
                    "  best cost Y {:.3} ({bound}; {:.2} ms), cost gap {:.2}%{note}",
                    b.best_cost,
                    self.ms.unwrap_or(0.0),
                    self.gap.unwrap_or(f64::NAN)
                )
                .map_err(io)
            }
            (None, Some(e)) => writeln!(out, "  best cost: not computed: {e}").map_err(io),
            (None, None) => Ok(()),
        }
    }
}

/// The text lines of a route beside the shortest: the optimum and the gap (`opt`), and a
/// shortest route's effort and cost.
pub(super) fn write_optimal(
    out: &mut dyn Write,
    opt: Option<(f64, f64)>,
    optimal_ms: f64,
    shortest: Option<&crate::fuzzy::CostParts>,
) -> Result<(), Failure> {
    let Some((o, g)) = opt else {
        return Ok(());
    };
    // A route as short as the optimum up to the rounding of √2 sums has no gap, not "-0.00%".
    let g = if g.abs() < 5e-3 { 0.0 } else { g };
    writeln!(out, "  optimal length {o:.3} ({optimal_ms:.2} ms), gap {g:.2}%").map_err(io)?;
    if let Some(oc) = shortest {
        writeln!(out, "  a shortest route's effort {:.3}, cost {:.3}", oc.effort, oc.cost).map_err(io)?;
    }
    Ok(())
}

pub(super) fn cmd_optimal(a: OptimalArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let map = a.map.load()?;
    if a.objective == Objective::Fuzzy {
        return optimal_fuzzy(&a, &map, out);
    }
    let cs = CSpace::new(&map);
    check_ends(&map, &cs)?;
    let t0 = Instant::now();
    let o = baseline::optimal(&cs, map.start(), map.target()).ok_or_else(|| {
        let (s, t) = (map.start(), map.target());
        no_route(anyhow!("no route exists from ({},{}) to ({},{}) for this robot size", s.0, s.1, t.0, t.1))
    })?;
    let ms = t0.elapsed().as_secs_f64() * 1e3;
    if a.json {
        writeln!(out, "{}", json!({"map": map.name(), "moves": map.moves(), "start": map.start(), "target": map.target(), "path": o.path, "length": o.length, "elapsed_ms": ms}))
            .map_err(io)?;
    } else {
        writeln!(
            out,
            "optimal route on {}, {}: length {:.6}, {} cells, {:.3} ms",
            map.name(),
            map.moves().label(),
            o.length,
            o.path.len(),
            ms
        )
        .map_err(io)?;
    }
    Ok(())
}

/// `optimal --objective fuzzy`: the route of least paper cost over the exact Pareto front.
fn optimal_fuzzy(a: &OptimalArgs, map: &GridMap, out: &mut dyn Write) -> Result<(), Failure> {
    let k = a.k.unwrap_or_else(|| Params::recommended(Algorithm::default()).k);
    let x = pareto::exact(map, k, a.max_labels)?;
    let r = &x.reference;
    if a.json {
        let v = json!({
            "map": map.name(), "start": map.start(), "target": map.target(), "radius": map.robot_radius(),
            "moves": map.moves(), "objective": "fuzzy", "k": x.cost.k(),
            "best_cost": r.best_cost, "lower_bound": r.lower_bound, "exact": r.exact,
            "length": r.length, "effort": r.effort, "fuzzy_weight": r.fuzzy_weight, "path": r.path,
            "front_size": r.front_size, "labels": x.front.labels, "elapsed_ms": x.elapsed_ms,
        });
        writeln!(out, "{v}").map_err(io)?;
    } else {
        let bound = if r.exact {
            "exact: no route costs less".to_string()
        } else {
            format!("no route costs less than {:.6} (Y − Z = {:.6})", r.lower_bound, r.best_cost - r.lower_bound)
        };
        writeln!(
            out,
            "least-cost route on {} (k {}), {}: cost {:.6} = length {:.6} + fuzzy weight {:.6}, effort {:.3}, {} cells; {bound}; {} Pareto routes, {:.3} ms",
            map.name(),
            x.cost.k(),
            map.moves().label(),
            r.best_cost,
            r.length,
            r.fuzzy_weight,
            r.effort,
            r.path.len(),
            r.front_size,
            x.elapsed_ms
        )
        .map_err(io)?;
    }
    Ok(())
}
