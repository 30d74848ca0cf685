//! `acotc replan-bench WORLD`: replanning measured — the colony, D* Lite and A* driving a robot
//! through a world they discover (see [`crate::robot::replan`]), as a table or JSON.

use std::io::Write;
use std::path::PathBuf;

use anyhow::anyhow;
use clap::Args;
use serde_json::json;

use super::limits::{self, Limit};
use super::{Failure, MapArgs, bad, io};
use crate::aco::{Algorithm, Params};
use crate::map::{CSpace, GridMap};
use crate::robot::replan::{self, Bench};

/// Seeds (colony runs per planner) accepted.
pub const SEEDS: Limit = Limit { lo: 1.0, hi: 1000.0, above: false, unit: "" };
/// Appearing obstacles accepted.
pub const APPEAR: Limit = Limit { lo: 1.0, hi: replan::MAX_APPEARING as f64, above: false, unit: "" };
/// The side of an appearing obstacle accepted, in cells.
pub const APPEAR_SIZE: Limit = Limit { lo: 1.0, hi: 20.0, above: false, unit: "cells" };

fn appear(text: &str) -> Result<usize, String> {
    APPEAR.parse_count(text)
}

fn appear_size(text: &str) -> Result<usize, String> {
    APPEAR_SIZE.parse_count(text)
}

/// Sensing radius accepted, in cells.
pub const SENSOR_CELLS: Limit = Limit { lo: 1.0, hi: 20.0, above: false, unit: "cells" };

fn seeds(text: &str) -> Result<usize, String> {
    SEEDS.parse_count(text)
}

fn sensor_cells(text: &str) -> Result<f64, String> {
    SENSOR_CELLS.parse(text)
}

/// `acotc replan-bench WORLD`.
#[derive(Debug, Args)]
pub struct ReplanBenchArgs {
    /// The world (the truth the robot drives through) and the overrides of its start, target,
    /// robot radius and movement rule.
    #[command(flatten)]
    map: MapArgs,
    /// The map the robot plans on at the start (only its obstacles are used; it must have the
    /// world's size). Default: the world without obstacles, so every obstacle is discovered.
    #[arg(long, value_name = "MAP", conflicts_with = "appear")]
    plan: Option<PathBuf>,
    /// Obstacles that appear on the way: the robot knows the whole map, and the world it drives
    /// through is the map with this many square blocks on the map's shortest route, evenly spaced
    /// (each moved on along the route where it would close the way).
    #[arg(long, value_parser = appear, help = APPEAR.help("Obstacles that appear on the way: the robot knows the whole map; the world is the map with this many square blocks on its shortest route, evenly spaced (each moved on along the route where it would close the way)."))]
    appear: Option<usize>,
    /// The side of each appearing obstacle, in cells.
    #[arg(long, default_value_t = 3, value_parser = appear_size, requires = "appear", help = APPEAR_SIZE.help("The side of each appearing obstacle (--appear), in cells."))]
    appear_size: usize,
    /// Drives per planner, with the seeds seed..seed+N−1 (the seed changes the colony only).
    #[arg(long, default_value_t = 5, value_parser = seeds, help = SEEDS.help("Drives per planner, seeds seed..seed+N−1 (the seed changes the colony only; A* and D* Lite drive the same route each time)."))]
    seeds: usize,
    /// The first seed.
    #[arg(long, default_value_t = 1, value_parser = limits::seed, help = format!("The first seed. Accepted: {}.", limits::SEED_RANGE))]
    seed: u64,
    /// Sensing radius in cells.
    #[arg(long, default_value_t = 2.0, value_parser = sensor_cells, help = SENSOR_CELLS.help("Sensing radius in cells (Euclidean); raised to the robot radius + √2 when smaller, so the robot sees what its next step touches."))]
    sensor_cells: f64,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

/// Loads the planning map: `--plan`'s, of the world's size, or the world without obstacles.
fn plan_map(a: &ReplanBenchArgs, world: &GridMap) -> Result<GridMap, Failure> {
    let Some(p) = &a.plan else {
        return Ok(replan::empty_like(world));
    };
    let m = crate::map::formats::load(p).map_err(bad)?;
    if (m.width(), m.height()) != (world.width(), world.height()) {
        return Err(bad(anyhow!(
            "--plan {}: {}×{} cells, but the world {} is {}×{}: the planning map must have the world's size",
            p.display(),
            m.width(),
            m.height(),
            a.map.map.display(),
            world.width(),
            world.height()
        )));
    }
    Ok(m)
}

/// Runs `acotc replan-bench`.
///
/// # Errors
/// Bad input (exit 2); an end the robot cannot stand on, or no drive of any planner reaching the
/// target (exit 1, after the report).
pub fn replan_bench(a: ReplanBenchArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let map = a.map.load()?;
    super::check_ends(&map, &CSpace::new(&map))?;
    let (world, plan, plan_name) = match a.appear {
        Some(n) => {
            let (world, placed) = replan::appearing(&map, n, a.appear_size as i32);
            if placed < n {
                eprintln!(
                    "replan-bench: {placed} of the {n} obstacles asked fit on the shortest route (each must leave a way)"
                );
            }
            let name = format!(
                "{} (all known; {placed} obstacles of {s}×{s} cells appear)",
                a.map.map.display(),
                s = a.appear_size
            );
            (world, map, name)
        }
        None => {
            let plan = plan_map(&a, &map)?;
            let name =
                a.plan.as_ref().map_or_else(|| "(world without obstacles)".to_string(), |p| p.display().to_string());
            (map, plan, name)
        }
    };
    let params = Params::recommended_for_robot(Algorithm::default());
    let seeds: Vec<u64> = (0..a.seeds as u64).map(|i| a.seed.wrapping_add(i)).collect();
    let b = replan::bench(&world, &plan, &params, &seeds, a.sensor_cells).map_err(|e| bad(anyhow!("{e}")))?;
    if a.json {
        writeln!(out, "{}", to_json(&b, &a.map.map.display().to_string(), &plan_name, a.seeds)).map_err(io)?;
    } else {
        write!(out, "{}", table(&b, &world, &plan_name)).map_err(io)?;
    }
    if b.planners.iter().all(|p| p.reached == 0) {
        return Err(super::no_route(anyhow!("no planner reached the target in any drive")));
    }
    Ok(())
}

/// The JSON report.
pub fn to_json(b: &Bench, world: &str, plan: &str, seeds: usize) -> serde_json::Value {
    let planners: Vec<serde_json::Value> = b
        .planners
        .iter()
        .map(|p| {
            json!({
                "planner": p.planner,
                "runs": p.runs,
                "reached": p.reached,
                "replans": p.replans,
                "mean_replan_ms": p.mean_replan_ms,
                "max_replan_ms": p.max_replan_ms,
                "expansions_per_replan": p.expansions_per_replan,
                "executed_length_cells": p.executed_length_cells,
                "executed_length_cm": p.executed_length_cm,
                "first_plan_ms": p.first_plan_ms,
                "first_plan_length_cells": p.first_plan_length_cells,
            })
        })
        .collect();
    let runs: Vec<serde_json::Value> = b
        .runs
        .iter()
        .map(|r| {
            json!({
                "planner": r.planner, "seed": r.seed, "reached": r.reached, "replans": r.replans,
                "mean_replan_ms": r.mean_replan_ms, "max_replan_ms": r.max_replan_ms,
                "expansions_per_replan": r.expansions_per_replan, "first_plan_expansions": r.first_plan_expansions,
                "executed_length_cells": r.executed_length_cells, "executed_length_cm": r.executed_length_cm,
                "first_plan_ms": r.first_plan_ms, "first_plan_length_cells": r.first_plan_length_cells,
                "total_planner_ms": r.total_planner_ms, "steps": r.steps, "discovered": r.discovered,
            })
        })
        .collect();
    json!({
        "kind": "replan-bench",
        "world": world,
        "plan": plan,
        "seeds": seeds,
        "sensing_radius_cells": b.sensing_radius,
        "world_optimum_cells": b.world_optimum_cells,
        "planners": planners,
        "dstar_speedup_over_astar": b.dstar_speedup_over_astar,
        "aco_length_over_dstar": b.aco_length_over_dstar,
        "runs": runs,
    })
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "-".to_string(), |x| format!("{x:.digits$}"))
}

/// The text report: one row per planner, then the two ratios.
pub fn table(b: &Bench, world: &GridMap, plan: &str) -> String {
    let mut s = format!(
        "replan-bench: {} ({}×{}), planning on {plan}, sensing radius {:.2} cells; optimum with full knowledge {} cells\n",
        world.name(),
        world.width(),
        world.height(),
        b.sensing_radius,
        opt(b.world_optimum_cells, 2)
    );
    s += &format!(
        "{:<11} {:>8} {:>14} {:>9} {:>18} {:>22} {:>8}\n",
        "planner", "replans", "mean ms/replan", "max ms", "expansions/replan", "executed (cells, cm)", "reached"
    );
    for p in &b.planners {
        let length = format!("{}, {}", opt(p.executed_length_cells, 2), opt(p.executed_length_cm, 1));
        s += &format!(
            "{:<11} {:>8.1} {:>14} {:>9.3} {:>18} {:>22} {:>8}\n",
            p.planner,
            p.replans,
            opt(p.mean_replan_ms, 3),
            p.max_replan_ms,
            opt(p.expansions_per_replan, 1),
            length,
            format!("{}/{}", p.reached, p.runs)
        );
    }
    s += &format!(
        "D* Lite speed-up over A* (mean ms per replan): {}×\ncolony's executed length over D* Lite's: {}\n",
        opt(b.dstar_speedup_over_astar, 2),
        opt(b.aco_length_over_dstar, 3)
    );
    s
}
