//! `acotc cost MAP ROUTE`: any route, checked against the map's C-space and movement rule
//! ([`crate::route`]) and scored as `acotc run` scores the colony's route, beside the shortest
//! route and the best fuzzy cost.

use std::io::{Read, Write};
use std::path::PathBuf;
use std::time::Instant;

use anyhow::anyhow;
use clap::Args;
use serde_json::json;

use super::run::{BesideBest, write_optimal, write_parts};
use super::{Failure, MapArgs, bad, io, limits, pareto};
use crate::aco::{Algorithm, Params};
use crate::experiment::{self, BesideOptimum};
use crate::fuzzy::PathCost;
use crate::map::{self, CSpace, Cell};
use crate::{baseline, route};

/// `acotc cost`.
#[derive(Debug, Args)]
pub struct CostArgs {
    #[command(flatten)]
    map: MapArgs,
    /// The route: a JSON list of [x, y] cells (or `run --json`'s output), a CSV of x,y rows (an
    /// optional header), or `-` for standard input. Its first and last cells are the start and
    /// target, unless --start / --target are given: then they must match.
    route: PathBuf,
    /// STA tuning factor k of the fuzzy cost.
    #[arg(long, value_parser = limits::k, help = limits::K.help("STA tuning factor k of the fuzzy cost (default: the colony's, 0.75)."))]
    k: Option<f64>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    reference: pareto::ReferenceArgs,
}

/// Reads the route file (or standard input for `-`).
fn read_route(path: &PathBuf) -> Result<Vec<Cell>, Failure> {
    let (text, name) = if path.as_os_str() == "-" {
        let mut s = String::new();
        std::io::stdin()
            .read_to_string(&mut s)
            .map_err(|e| bad(anyhow!("reading the route from standard input: {e}")))?;
        (s, "standard input".to_string())
    } else {
        let name = path.display().to_string();
        let s = std::fs::read_to_string(path).map_err(|e| bad(anyhow!("reading the route {name}: {e}")))?;
        (s, name)
    };
    route::parse(&text, &name).map_err(|e| match e {
        route::RouteError::Empty => bad(anyhow!("{name}: the route is empty")),
        e => bad(e),
    })
}

/// Runs `acotc cost`.
///
/// # Errors
/// Bad input (exit 2): the map, the route file, or a route that is not one of the map (the
/// message names the first bad cell or step).
pub fn cost(a: CostArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let mut map = a.map.load_any_ends()?;
    let path = read_route(&a.route)?;
    let (first, last) = (path[0], path[path.len() - 1]);
    if a.map.start.is_none() {
        map.set_start(first);
    }
    if a.map.target.is_none() {
        map.set_target(last);
    }
    let (start, target) = (map.start(), map.target());
    let k = a.k.unwrap_or_else(|| Params::recommended(Algorithm::default()).k);
    let pc = PathCost::paper(k);
    let cs = CSpace::new(&map);
    let name = if a.route.as_os_str() == "-" { "standard input".to_string() } else { a.route.display().to_string() };
    let c = route::score(&map, &cs, &path, start, target, &pc).map_err(|e| bad(anyhow!("{name}: {e}")))?;
    let t0 = Instant::now();
    let optimal = baseline::optimal(&cs, start, target);
    let optimal_ms = t0.elapsed().as_secs_f64() * 1e3;
    let d0 = map::distance(start, target);
    let opt_len = optimal.as_ref().map(|o| o.length);
    let opt_cost = optimal.as_ref().map(|o| pc.evaluate(&o.path, d0));
    let gap = opt_len.map(|o| BesideOptimum::new(c.length, o).gap_percent);
    let paper_cost = experiment::paper_cost(&c);
    let beside = BesideBest::new(a.reference.front_options(), &cs, (start, target), &pc, Some(paper_cost));
    let BesideBest { best, error: best_error, ms: reference_ms, ratio: cost_ratio, gap: cost_gap } = &beside;
    if a.json {
        let v = json!({
            "map": map.name(), "moves": map.moves(), "start": start, "target": target,
            "robot_radius": map.robot_radius(), "k": pc.k(), "path": path, "cells": path.len(),
            "length": c.length, "effort": c.effort, "fuzzy_weight": c.fuzzy_weight, "cost": c.cost,
            "paper_cost": paper_cost, "optimal_length": opt_len, "optimal_ms": optimal_ms,
            "shortest_route_cost": opt_cost.map(|o| o.cost), "shortest_route_effort": opt_cost.map(|o| o.effort),
            "gap_percent": gap, "cost_reference": best, "cost_reference_error": best_error,
            "reference_ms": reference_ms, "cost_ratio": cost_ratio, "cost_gap_percent": cost_gap,
        });
        return writeln!(out, "{v}").map_err(io);
    }
    writeln!(
        out,
        "route of {} cells on {} ({}×{}), {}, from ({},{}) to ({},{}), k {}",
        path.len(),
        map.name(),
        map.width(),
        map.height(),
        map.moves().label(),
        start.0,
        start.1,
        target.0,
        target.1,
        pc.k()
    )
    .map_err(io)?;
    write_parts(out, &c)?;
    write_optimal(out, opt_len.zip(gap), optimal_ms, opt_cost.as_ref())?;
    beside.write(out, "")?;
    Ok(())
}
