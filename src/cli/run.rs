//! `acotc run` (one seeded colony run beside the shortest route and the best cost) and `acotc
//! optimal` (the shortest route, or with `--objective fuzzy` the best cost and its bound).

use std::io::Write;
use std::time::Instant;

use serde_json::json;

use super::*;

pub(super) fn cmd_run(a: RunArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let map = a.map.load()?;
    let params = a.aco.params();
    let t0 = Instant::now();
    let cs = CSpace::new(&map);
    let optimal = baseline::optimal(&cs, map.start(), map.target());
    let optimal_ms = t0.elapsed().as_secs_f64() * 1e3;
    struct Lines(bool);
    impl aco::Observer for Lines {
        fn epoch(&mut self, r: &aco::EpochRecord) -> aco::Control {
            if self.0 {
                eprintln!(
                    "epoch {:>4}: {} ants reached, best {:.3}, mean {:.3}, best so far {:.3}",
                    r.epoch + 1,
                    r.reached,
                    r.best_cost.unwrap_or(f64::NAN),
                    r.mean_cost.unwrap_or(f64::NAN),
                    r.best_so_far.unwrap_or(f64::NAN)
                );
            }
            aco::Control::Continue
        }
    }
    let t1 = Instant::now();
    let result = aco::run(&map, &params, &mut experiment::rng(a.aco.seed), &mut Lines(a.progress))?;
    let elapsed_ms = t1.elapsed().as_secs_f64() * 1e3;
    let opt_len = optimal.as_ref().map(|o| o.length);
    let d0 = map::distance(map.start(), map.target());
    let opt_cost = optimal.as_ref().map(|o| crate::fuzzy::PathCost::paper(params.k).evaluate(&o.path, d0));
    let gap = opt_len.map(|o| experiment::BesideOptimum::new(result.cost.length, o).gap_percent);
    let layer = map::ClearanceLayer::new(&map, map::DEFAULT_DECAY_CELLS);
    let tight = layer.tight_share(&result.path);
    let opt_tight = optimal.as_ref().map(|o| layer.tight_share(&o.path));
    // With a clearance weight, the exact optimum of the cost the colony minimises too.
    let weighted = (params.clearance > 0.0)
        .then(|| baseline::optimal_with_clearance(&cs, &layer, params.clearance, map.start(), map.target()))
        .flatten()
        .map(|o| o.length + params.clearance * layer.route_penalty(&o.path));
    let ours_weighted = result.cost.length + result.cost.clearance;
    let weighted_gap = weighted.map(|w| 100.0 * (ours_weighted / w - 1.0));
    // The best cost over the exact Pareto front, timed apart from the A* optimum.
    let paper_cost = experiment::paper_cost(&result.cost);
    let t2 = Instant::now();
    let reference = a.reference.front_options().map(|opts| {
        let pc = crate::fuzzy::PathCost::paper(params.k);
        experiment::best_cost(&cs, map.start(), map.target(), &pc, &opts, &mut |_| true).map(|(b, _)| b)
    });
    let reference_ms = reference.as_ref().map(|_| t2.elapsed().as_secs_f64() * 1e3);
    let (best, best_error) = match reference {
        Some(Ok(b)) => (Some(b), None),
        Some(Err(e)) => (None, Some(e.to_string())),
        None => (None, None),
    };
    let cost_ratio = best.as_ref().filter(|_| !result.path.is_empty()).map(|b| b.ratio(paper_cost));
    let cost_gap = cost_ratio.map(|r| 100.0 * (r - 1.0));
    if a.json {
        let v = json!({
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
            "tight_share": tight,
            "optimal_tight_share": opt_tight,
            "weighted_length": ours_weighted,
            "optimal_weighted_length": weighted,
            "weighted_gap_percent": weighted_gap,
            "epochs_run": result.epochs_run,
            "best_epoch": result.best_epoch,
            "stop": result.stop,
            "total_steps": result.total_steps,
            "escapes": result.escapes,
            "elapsed_ms": elapsed_ms,
            "optimal_length": opt_len,
            "optimal_ms": optimal_ms,
            "shortest_route_cost": opt_cost.map(|c| c.cost),
            "shortest_route_effort": opt_cost.map(|c| c.effort),
            "gap_percent": gap,
            "paper_cost": paper_cost,
            "cost_reference": best,
            "cost_reference_error": best_error,
            "reference_ms": reference_ms,
            "cost_ratio": cost_ratio,
            "cost_gap_percent": cost_gap,
            "history": result.history.iter().map(|h| json!({
                "epoch": h.epoch, "best_cost": h.best_cost, "mean_cost": h.mean_cost,
                "best_so_far": h.best_so_far, "reached": h.reached})).collect::<Vec<_>>(),
            "params": params,
        });
        writeln!(out, "{v}").map_err(io)?;
    } else {
        let c = result.cost;
        writeln!(
            out,
            "{} on {} ({}×{}), seed {}: {} from ({},{}) to ({},{})",
            params.algorithm.name(),
            map.name(),
            map.width(),
            map.height(),
            a.aco.seed,
            if result.path.is_empty() { "no route" } else { "route" },
            result.start.0,
            result.start.1,
            result.target.0,
            result.target.1
        )
        .map_err(io)?;
        writeln!(
            out,
            "  length {:.3}  effort {:.3}  fuzzy weight {:.3}  cost {:.3}",
            c.length, c.effort, c.fuzzy_weight, c.cost
        )
        .map_err(io)?;
        if params.clearance > 0.0 {
            writeln!(out, "  clearance term {:.3} (weight {})", c.clearance, params.clearance).map_err(io)?;
            if let (Some(w), Some(g)) = (weighted, weighted_gap) {
                writeln!(out, "  length + clearance {ours_weighted:.3}; the least possible {w:.3}, gap {g:.2}%")
                    .map_err(io)?;
            }
        }
        writeln!(
            out,
            "  {:.0}% of the route runs beside an obstacle or the edge{}",
            (100.0 * tight).max(0.0),
            opt_tight.map_or(String::new(), |o| format!(" (a shortest route: {:.0}%)", 100.0 * o))
        )
        .map_err(io)?;
        writeln!(
            out,
            "  epochs {} (best in epoch {}, stopped: {}), {:.2} ms",
            result.epochs_run,
            result.best_epoch + 1,
            result.stop.describe(),
            elapsed_ms
        )
        .map_err(io)?;
        if let (Some(o), Some(g)) = (opt_len, gap) {
            // A route as short as the optimum up to the rounding of √2 sums has no gap, not "-0.00%".
            let g = if g.abs() < 5e-3 { 0.0 } else { g };
            writeln!(out, "  optimal length {o:.3} ({optimal_ms:.2} ms), gap {g:.2}%").map_err(io)?;
            if let Some(oc) = opt_cost {
                writeln!(out, "  a shortest route's effort {:.3}, cost {:.3}", oc.effort, oc.cost).map_err(io)?;
            }
        }
        match (&best, &best_error) {
            (Some(b), _) => {
                let bound = if b.exact {
                    "exact".to_string()
                } else {
                    format!("≥ {:.3}, Y − Z = {:.3}", b.lower_bound, b.best_cost - b.lower_bound)
                };
                let paper = if params.clearance > 0.0 {
                    format!(" (of length + fuzzy weight {paper_cost:.3}, without the clearance term)")
                } else {
                    String::new()
                };
                writeln!(
                    out,
                    "  best cost Y {:.3} ({bound}; {:.2} ms), cost gap {:.2}%{paper}",
                    b.best_cost,
                    reference_ms.unwrap_or(0.0),
                    cost_gap.unwrap_or(f64::NAN)
                )
                .map_err(io)?;
            }
            (None, Some(e)) => writeln!(out, "  best cost: not computed: {e}").map_err(io)?,
            (None, None) => {}
        }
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
        writeln!(out, "{}", json!({"map": map.name(), "start": map.start(), "target": map.target(), "path": o.path, "length": o.length, "elapsed_ms": ms}))
            .map_err(io)?;
    } else {
        writeln!(out, "optimal route on {}: length {:.6}, {} cells, {:.3} ms", map.name(), o.length, o.path.len(), ms)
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
            "objective": "fuzzy", "k": x.cost.k(),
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
            "least-cost route on {} (k {}): cost {:.6} = length {:.6} + fuzzy weight {:.6}, effort {:.3}, {} cells; {bound}; {} Pareto routes, {:.3} ms",
            map.name(),
            x.cost.k(),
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
