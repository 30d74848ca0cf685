//! Replanning measured: a robot drives from the start to the target through a world it only
//! partly knows, and three planners replan on what it discovers (`acotc replan-bench`).
//!
//! What it measures: for each planner, how often it has to replan, how long each replan takes
//! (the planner's own work only, with [`Instant`]), how many vertices D* Lite expands per replan,
//! and how long the route the robot actually drove is (in cells and cm), beside the optimum with
//! full knowledge of the world.
//!
//! The planners, all on the same grid, C-space and movement rule:
//! - `aco`: the colony's warm-started replanning, as [`super::navigator`] does it: one
//!   [`Colony`] kept for the whole drive, told about new obstacles with [`Colony::add_obstacles`]
//!   (which also lowers the pheromone around them) and rerun with [`Colony::run`] from the
//!   robot's cell, keeping the pheromone field; [`Params::recommended_for_robot`] by default.
//! - `dstar-lite`: [`DStarLite`], one search state for the whole drive: [`DStarLite::update`] with
//!   the newly blocked C-space cells, [`DStarLite::move_to`] at every step,
//!   [`DStarLite::compute`] and [`DStarLite::path`] to replan.
//! - `astar`: [`crate::baseline::optimal`] from scratch on the updated C-space at every replan.
//!
//! The drive model, at grid level: the robot stands on a cell and steps cell by cell along its
//! planner's current route. Before each step it senses the world's obstacle cells within the
//! sensing radius (Euclidean, in cells) that the known map lacks; if there are any, they go onto
//! the known map and into the known C-space ([`CSpace::block`], which inflates them by the robot
//! radius), and the planner is told. The sensing radius is at least the robot radius + √2: the
//! robot always sees every obstacle its next step could touch, so every step it drives is a
//! feasible move of the world's C-space (a smaller `sensor_cells` is raised to that). Obstacles
//! of the planning map that the world lacks stay on the known map (nothing is ever freed).
//!
//! A *replan* is a new plan from the robot's current cell, made because the current route (the
//! part still ahead) is now blocked in the known C-space; discoveries that leave the route
//! feasible cost no replan (an exact route stays optimal then: blocking only raises costs). The
//! time of one replan is the planner's work for it: A*'s search; D* Lite's updates since the
//! previous plan plus its repair; the colony's [`Colony::add_obstacles`] since the previous plan
//! plus its run. The drive stops when the target is reached, when no route is left (`reached`
//! false), or after a step budget of 20 × the map's cells.
//!
//! Each planner drives its own route, so the obstacle sequence each planner sees follows its own
//! route: two exact planners that break ties between equally short routes differently discover
//! different obstacles, and their replans and driven lengths may differ. What is guaranteed: their
//! first plans have the same (optimal) length, and every driven route is at least the
//! full-knowledge optimum long. The seed changes the colony only; A* and D* Lite are
//! deterministic and are driven once per seed too (the same drive, more timing samples).

use std::time::Instant;

use crate::aco::{Colony, Params, PlanError};
use crate::dstar_lite::DStarLite;
use crate::map::{CSpace, Cell, GridMap, SQRT2, route_length};

/// The planners, in the order they are reported.
pub const PLANNERS: [&str; 3] = ["aco", "dstar-lite", "astar"];

/// Why a benchmark cannot run.
#[derive(Debug)]
pub enum ReplanError {
    /// The planning map has not the world's size.
    SizeMismatch {
        /// The world's width and height.
        world: (usize, usize),
        /// The planning map's.
        plan: (usize, usize),
    },
    /// The colony's parameters are invalid.
    Params(PlanError),
}

impl std::fmt::Display for ReplanError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReplanError::SizeMismatch { world, plan } => write!(
                f,
                "the planning map is {}×{} cells, the world {}×{}: they must have the same size",
                plan.0, plan.1, world.0, world.1
            ),
            ReplanError::Params(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ReplanError {}

/// One drive of one planner.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannerResult {
    /// `aco`, `dstar-lite` or `astar`.
    pub planner: String,
    /// The seed of the drive (it changes the colony only).
    pub seed: u64,
    /// Replans after the first plan.
    pub replans: usize,
    /// Mean time of a replan in ms (0 without replans).
    pub mean_replan_ms: f64,
    /// Longest replan in ms (0 without replans).
    pub max_replan_ms: f64,
    /// D* Lite: vertices expanded per replan (`None` for the others, or without replans).
    pub expansions_per_replan: Option<f64>,
    /// D* Lite: vertices its first plan expanded.
    pub first_plan_expansions: Option<u64>,
    /// Length of the route the robot drove, in cells (partial when it did not arrive).
    pub executed_length_cells: f64,
    /// The same in cm.
    pub executed_length_cm: f64,
    /// True when the robot reached the target.
    pub reached: bool,
    /// Time of the first plan (from the start on the planning map) in ms.
    pub first_plan_ms: f64,
    /// Length of the first plan in cells (`None`: no route on the planning map).
    pub first_plan_length_cells: Option<f64>,
    /// Every bit of the planner's work, first plan included, in ms.
    pub total_planner_ms: f64,
    /// Steps driven.
    pub steps: usize,
    /// Obstacle cells discovered.
    pub discovered: usize,
    /// The cells the robot stood on, from the start.
    pub driven: Vec<Cell>,
}

/// A planner under test: plans on the known C-space and is told about every change.
trait Replanner {
    /// A route from `from` to the target on `cs`, `from` first; `None` when there is none.
    fn plan(&mut self, cs: &CSpace, from: Cell) -> Option<Vec<Cell>>;
    /// New obstacle cells (already on the known map and in `cs`) and the C-space cells they blocked.
    fn learn(&mut self, cs: &CSpace, obstacles: &[Cell], blocked: &[Cell]);
    /// The robot stepped onto `to`.
    fn moved(&mut self, _to: Cell) {}
    /// Vertices the last plan expanded, for planners that count them.
    fn expansions(&self) -> Option<u64> {
        None
    }
}

struct AStar {
    target: Cell,
}

impl Replanner for AStar {
    fn plan(&mut self, cs: &CSpace, from: Cell) -> Option<Vec<Cell>> {
        crate::baseline::optimal(cs, from, self.target).map(|o| o.path)
    }
    fn learn(&mut self, _: &CSpace, _: &[Cell], _: &[Cell]) {}
}

struct DStar {
    target: Cell,
    search: Option<DStarLite>,
}

impl Replanner for DStar {
    fn plan(&mut self, cs: &CSpace, from: Cell) -> Option<Vec<Cell>> {
        let search = self.search.get_or_insert_with(|| DStarLite::new(cs, from, self.target));
        search.compute()?;
        search.path()
    }
    fn learn(&mut self, cs: &CSpace, _: &[Cell], blocked: &[Cell]) {
        if let Some(s) = &mut self.search {
            s.update(cs, blocked);
        }
    }
    fn moved(&mut self, to: Cell) {
        if let Some(s) = &mut self.search {
            s.move_to(to);
        }
    }
    fn expansions(&self) -> Option<u64> {
        self.search.as_ref().map(|s| s.expansions().last)
    }
}

struct Aco {
    colony: Colony,
    rng: crate::experiment::SeededRng,
}

impl Replanner for Aco {
    fn plan(&mut self, _: &CSpace, from: Cell) -> Option<Vec<Cell>> {
        self.colony.run(from, &mut self.rng, &mut ()).ok().map(|r| r.path)
    }
    fn learn(&mut self, _: &CSpace, obstacles: &[Cell], _: &[Cell]) {
        self.colony.add_obstacles(obstacles);
    }
}

/// The default planning map: the world's size, ends, cell size, movement rule and robot radius,
/// without obstacles.
pub fn empty_like(world: &GridMap) -> GridMap {
    let mut m = world.clone();
    m.clear();
    m.set_name(format!("{} (no obstacles)", world.name()));
    m
}

/// The most appearing obstacles [`appearing`] places.
pub const MAX_APPEARING: usize = 1000;

/// A world in which `n` obstacles appear on the way: `plan` (all of it known to the robot) with
/// `n` square blocks of `size` × `size` cells centred on its shortest route at even spacing
/// (away from both ends by the block, the robot radius and two cells). A block that would leave
/// no route from the start to the target, or that cannot be placed, moves on along the route to
/// the next place that keeps one; so every planner can still arrive, by a detour it has to
/// discover. Returns the world and how many blocks it holds (fewer than `n` when the route is too
/// short or too tight for them). Deterministic.
pub fn appearing(plan: &GridMap, n: usize, size: i32) -> (GridMap, usize) {
    let mut world = plan.clone();
    world.set_name(format!("{} + obstacles appearing on its shortest route", plan.name()));
    let (start, target) = (plan.start(), plan.target());
    let Some(route) = crate::baseline::optimal(&CSpace::new(plan), start, target).map(|o| o.path) else {
        return (world, 0);
    };
    let size = size.max(1);
    let keep = size + plan.robot_radius().ceil() as i32 + 2;
    let far = |c: Cell, e: Cell| (c.0 - e.0).abs().max((c.1 - e.1).abs()) > keep;
    let places: Vec<Cell> = route.iter().copied().filter(|&c| far(c, start) && far(c, target)).collect();
    let n = n.min(MAX_APPEARING).min(places.len());
    let mut placed = 0;
    let mut next = 0;
    for k in 0..n {
        let ideal = places.len() * (2 * k + 1) / (2 * n);
        for (i, &c) in places.iter().enumerate().skip(ideal.max(next)) {
            let block: Vec<Cell> = (0..size * size)
                .map(|j| (c.0 - size / 2 + j % size, c.1 - size / 2 + j / size))
                .filter(|&b| world.contains(b) && !world.is_obstacle(b) && b != start && b != target)
                .collect();
            for &b in &block {
                world.set_obstacle(b, true);
            }
            if !block.is_empty() && crate::baseline::optimal(&CSpace::new(&world), start, target).is_some() {
                placed += 1;
                // The next block starts beyond this one's cells of the route.
                next = i + size as usize + 1;
                break;
            }
            for &b in &block {
                world.set_obstacle(b, false);
            }
        }
    }
    (world, placed)
}

/// The map the robot knows at the start: `plan`'s obstacles with everything else from `world`.
fn known_map(world: &GridMap, plan: &GridMap) -> Result<GridMap, ReplanError> {
    if (plan.width(), plan.height()) != (world.width(), world.height()) {
        return Err(ReplanError::SizeMismatch {
            world: (world.width(), world.height()),
            plan: (plan.width(), plan.height()),
        });
    }
    let mut known = empty_like(world);
    for i in 0..plan.len() {
        if plan.obstacles()[i] {
            known.set_obstacle(plan.cell(i), true);
        }
    }
    Ok(known)
}

/// The sensing radius used with `sensor_cells` for a robot of `radius` cells: at least
/// `radius + √2`, so that the robot sees every obstacle its next step could touch.
pub fn sensing_radius(sensor_cells: f64, radius: f64) -> f64 {
    sensor_cells.max(radius + SQRT2)
}

/// The world's obstacle cells within `r` of `at` (Euclidean) that `known` lacks.
fn sense(world: &GridMap, known: &GridMap, at: Cell, r: f64) -> Vec<Cell> {
    let k = r.floor() as i32;
    let r2 = r * r + 1e-9;
    let mut seen = Vec::new();
    for dy in -k..=k {
        for dx in -k..=k {
            let c = (at.0 + dx, at.1 + dy);
            if f64::from(dx * dx + dy * dy) <= r2 && world.contains(c) && world.is_obstacle(c) && !known.is_obstacle(c)
            {
                seen.push(c);
            }
        }
    }
    seen
}

/// True when the route ahead (`route[at..]`) is still a feasible route of `cs`.
fn route_open(cs: &CSpace, route: &[Cell], at: usize) -> bool {
    let ahead = &route[at.min(route.len())..];
    ahead.iter().all(|&c| cs.is_free(c)) && ahead.windows(2).all(|w| cs.step_ok(w[0], w[1]))
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// Drives the robot through `world` with `planner`, planning on `known` (see the module docs).
fn drive(world: &GridMap, mut known: GridMap, planner: &mut dyn Replanner, name: &str, sense_r: f64) -> PlannerResult {
    let (start, target) = (world.start(), world.target());
    let mut cs = CSpace::new(&known);
    let mut r = PlannerResult {
        planner: name.to_string(),
        seed: 0,
        replans: 0,
        mean_replan_ms: 0.0,
        max_replan_ms: 0.0,
        expansions_per_replan: None,
        first_plan_expansions: None,
        executed_length_cells: 0.0,
        executed_length_cm: 0.0,
        reached: false,
        first_plan_ms: 0.0,
        first_plan_length_cells: None,
        total_planner_ms: 0.0,
        steps: 0,
        discovered: 0,
        driven: vec![start],
    };
    let t = Instant::now();
    let mut route = planner.plan(&cs, start).filter(|p| p.first() == Some(&start));
    r.first_plan_ms = ms(t);
    r.total_planner_ms = r.first_plan_ms;
    r.first_plan_length_cells = route.as_deref().map(route_length);
    r.first_plan_expansions = planner.expansions();
    let (mut replan_ms, mut expansions) = (Vec::new(), Vec::new());
    let (mut at, mut pos, mut pending) = (0usize, start, 0.0);
    let budget = 20 * world.len();
    while let Some(current) = route.as_ref() {
        if pos == target {
            r.reached = true;
            break;
        }
        let seen = sense(world, &known, pos, sense_r);
        let mut current_ok = true;
        if !seen.is_empty() {
            for &c in &seen {
                known.set_obstacle(c, true);
            }
            let blocked = cs.block(&seen);
            r.discovered += seen.len();
            let t = Instant::now();
            planner.learn(&cs, &seen, &blocked);
            let learn_ms = ms(t);
            pending += learn_ms;
            r.total_planner_ms += learn_ms;
            current_ok = route_open(&cs, current, at);
        }
        if !current_ok {
            let t = Instant::now();
            route = planner.plan(&cs, pos).filter(|p| p.first() == Some(&pos));
            let plan_ms = ms(t);
            r.total_planner_ms += plan_ms;
            replan_ms.push(plan_ms + pending);
            pending = 0.0;
            expansions.extend(planner.expansions());
            r.replans += 1;
            at = 0;
            continue;
        }
        if r.steps >= budget || at + 1 >= current.len() {
            break;
        }
        at += 1;
        pos = current[at];
        r.steps += 1;
        r.driven.push(pos);
        planner.moved(pos);
    }
    if !replan_ms.is_empty() {
        r.mean_replan_ms = replan_ms.iter().sum::<f64>() / replan_ms.len() as f64;
        r.max_replan_ms = replan_ms.iter().copied().fold(0.0, f64::max);
    }
    if !expansions.is_empty() {
        r.expansions_per_replan = Some(expansions.iter().sum::<u64>() as f64 / expansions.len() as f64);
    }
    r.executed_length_cells = route_length(&r.driven);
    r.executed_length_cm = r.executed_length_cells * world.cell_size_cm();
    r
}

/// One drive of the planner `name` (one of [`PLANNERS`]) through `world`, knowing `plan`'s
/// obstacles at the start; `params` and `seed` are the colony's (`aco` only).
///
/// # Errors
/// [`ReplanError::SizeMismatch`] when `plan` has not `world`'s size; [`ReplanError::Params`] for
/// invalid colony parameters.
///
/// # Panics
/// For a planner name not in [`PLANNERS`].
pub fn drive_one(
    world: &GridMap,
    plan: &GridMap,
    name: &str,
    params: &Params,
    seed: u64,
    sensor_cells: f64,
) -> Result<PlannerResult, ReplanError> {
    let known = known_map(world, plan)?;
    let sense_r = sensing_radius(sensor_cells, world.robot_radius());
    let target = world.target();
    let mut planner: Box<dyn Replanner> = match name {
        "aco" => Box::new(Aco {
            colony: Colony::new(&known, params).map_err(ReplanError::Params)?,
            rng: crate::experiment::rng(seed),
        }),
        "dstar-lite" => Box::new(DStar { target, search: None }),
        "astar" => Box::new(AStar { target }),
        other => panic!("unknown planner {other:?}"),
    };
    let mut r = drive(world, known, planner.as_mut(), name, sense_r);
    r.seed = seed;
    Ok(r)
}

/// One planner over all seeds.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannerSummary {
    /// `aco`, `dstar-lite` or `astar`.
    pub planner: String,
    /// Drives (one per seed).
    pub runs: usize,
    /// Drives that reached the target.
    pub reached: usize,
    /// Mean replans per drive.
    pub replans: f64,
    /// Mean time of a replan in ms, over every replan of every drive (`None` without replans).
    pub mean_replan_ms: Option<f64>,
    /// Longest replan of any drive in ms.
    pub max_replan_ms: f64,
    /// D* Lite: mean vertices expanded per replan, over every replan.
    pub expansions_per_replan: Option<f64>,
    /// Mean driven length in cells over the drives that arrived (`None` when none did).
    pub executed_length_cells: Option<f64>,
    /// The same in cm.
    pub executed_length_cm: Option<f64>,
    /// Mean time of the first plan in ms.
    pub first_plan_ms: f64,
    /// Mean length of the first plan in cells, over the drives that had one.
    pub first_plan_length_cells: Option<f64>,
}

fn mean(v: impl IntoIterator<Item = f64>) -> Option<f64> {
    let (s, n) = v.into_iter().fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    (n > 0).then(|| s / n as f64)
}

/// The summary of one planner's drives (all of the same planner).
pub fn summarise(name: &str, runs: &[PlannerResult]) -> PlannerSummary {
    let replans: usize = runs.iter().map(|r| r.replans).sum();
    let replan_ms: f64 = runs.iter().map(|r| r.mean_replan_ms * r.replans as f64).sum();
    let expanded: Vec<&PlannerResult> = runs.iter().filter(|r| r.expansions_per_replan.is_some()).collect();
    let exp_replans: usize = expanded.iter().map(|r| r.replans).sum();
    let exp_sum: f64 = expanded.iter().map(|r| r.expansions_per_replan.unwrap_or(0.0) * r.replans as f64).sum();
    let arrived = || runs.iter().filter(|r| r.reached);
    PlannerSummary {
        planner: name.to_string(),
        runs: runs.len(),
        reached: arrived().count(),
        replans: mean(runs.iter().map(|r| r.replans as f64)).unwrap_or(0.0),
        mean_replan_ms: (replans > 0).then(|| replan_ms / replans as f64),
        max_replan_ms: runs.iter().map(|r| r.max_replan_ms).fold(0.0, f64::max),
        expansions_per_replan: (exp_replans > 0).then(|| exp_sum / exp_replans as f64),
        executed_length_cells: mean(arrived().map(|r| r.executed_length_cells)),
        executed_length_cm: mean(arrived().map(|r| r.executed_length_cm)),
        first_plan_ms: mean(runs.iter().map(|r| r.first_plan_ms)).unwrap_or(0.0),
        first_plan_length_cells: mean(runs.iter().filter_map(|r| r.first_plan_length_cells)),
    }
}

/// The benchmark: every planner driven once per seed.
#[derive(Clone, Debug, PartialEq)]
pub struct Bench {
    /// The sensing radius used, in cells ([`sensing_radius`]).
    pub sensing_radius: f64,
    /// The optimal length with full knowledge of the world, in cells (`None`: no route).
    pub world_optimum_cells: Option<f64>,
    /// One summary per planner, in the order of [`PLANNERS`].
    pub planners: Vec<PlannerSummary>,
    /// Every drive, planner by planner, seed by seed.
    pub runs: Vec<PlannerResult>,
    /// Mean A* ms per replan over mean D* Lite ms per replan.
    pub dstar_speedup_over_astar: Option<f64>,
    /// The colony's mean driven length over D* Lite's.
    pub aco_length_over_dstar: Option<f64>,
}

/// Drives every planner of [`PLANNERS`] once per seed of `seeds` through `world`, knowing
/// `plan`'s obstacles at the start; `params` are the colony's.
///
/// # Errors
/// As [`drive_one`].
pub fn bench(
    world: &GridMap,
    plan: &GridMap,
    params: &Params,
    seeds: &[u64],
    sensor_cells: f64,
) -> Result<Bench, ReplanError> {
    let mut runs = Vec::new();
    let mut planners = Vec::new();
    for name in PLANNERS {
        let mine: Vec<PlannerResult> =
            seeds.iter().map(|&s| drive_one(world, plan, name, params, s, sensor_cells)).collect::<Result<_, _>>()?;
        planners.push(summarise(name, &mine));
        runs.extend(mine);
    }
    let by = |n: &str| planners.iter().find(|p| p.planner == n);
    let ratio = |a: Option<f64>, b: Option<f64>| a.zip(b).filter(|(_, b)| *b > 0.0).map(|(a, b)| a / b);
    let dstar_speedup_over_astar =
        ratio(by("astar").and_then(|p| p.mean_replan_ms), by("dstar-lite").and_then(|p| p.mean_replan_ms));
    let aco_length_over_dstar =
        ratio(by("aco").and_then(|p| p.executed_length_cells), by("dstar-lite").and_then(|p| p.executed_length_cells));
    let world_cs = CSpace::new(world);
    Ok(Bench {
        sensing_radius: sensing_radius(sensor_cells, world.robot_radius()),
        world_optimum_cells: crate::baseline::optimal(&world_cs, world.start(), world.target()).map(|o| o.length),
        planners,
        runs,
        dstar_speedup_over_astar,
        aco_length_over_dstar,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aco::Algorithm;

    /// A 12 × 8 world with a wall across x = 6 from y = 0 to y = 5: the route along the bottom rows.
    fn walled() -> GridMap {
        let mut m = GridMap::new(12, 8).unwrap();
        m.set_start((1, 1));
        m.set_target((10, 1));
        for y in 0..=5 {
            m.set_obstacle((6, y), true);
        }
        m
    }

    fn params() -> Params {
        Params::recommended_for_robot(Algorithm::default())
    }

    #[test]
    fn appearing_obstacles_lie_on_the_shortest_route_and_leave_a_way() {
        let plan = crate::map::formats::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/maps/cluttered50.json"
        )))
        .unwrap();
        let route = crate::baseline::optimal(&CSpace::new(&plan), plan.start(), plan.target()).unwrap().path;
        let (world, placed) = appearing(&plan, 6, 3);
        assert_eq!(placed, 6);
        let new: Vec<Cell> =
            (0..world.len()).filter(|&i| world.obstacles()[i] && !plan.obstacles()[i]).map(|i| world.cell(i)).collect();
        assert!(!new.is_empty() && new.len() <= 6 * 9, "{} new cells", new.len());
        // Every block stands on the route: each new cell is within one cell of a route cell.
        assert!(new.iter().all(|c| route.iter().any(|r| (r.0 - c.0).abs() <= 1 && (r.1 - c.1).abs() <= 1)));
        // The world keeps a way, longer than the plan's shortest route, and its ends.
        let detour = crate::baseline::optimal(&CSpace::new(&world), world.start(), world.target()).unwrap().length;
        assert!(detour > crate::baseline::optimal(&CSpace::new(&plan), plan.start(), plan.target()).unwrap().length);
        assert!(!world.is_obstacle(world.start()) && !world.is_obstacle(world.target()));
        // Deterministic, and nothing placed where the route is too short.
        assert_eq!(appearing(&plan, 6, 3).0.obstacles(), world.obstacles());
        let (_, none) = appearing(&walled(), 3, 3);
        assert!(none <= 3);
        // Every planner drives through the appearing obstacles, knowing the rest.
        for name in PLANNERS {
            let r = drive_one(&world, &plan, name, &params(), 1, 2.0).unwrap();
            assert!(r.reached && r.replans >= 1, "{name}: {r:?}");
        }
    }

    #[test]
    fn every_planner_discovers_the_wall_and_drives_around_it() {
        let world = walled();
        let plan = empty_like(&world);
        let world_cs = CSpace::new(&world);
        let best = crate::baseline::optimal(&world_cs, world.start(), world.target()).unwrap().length;
        for name in PLANNERS {
            let r = drive_one(&world, &plan, name, &params(), 3, 2.0).unwrap();
            assert!(r.reached, "{name}: {r:?}");
            assert!(r.replans >= 1, "{name} never replanned");
            assert!(r.discovered >= 1);
            assert_eq!(r.driven.first(), Some(&world.start()));
            assert_eq!(r.driven.last(), Some(&world.target()));
            let len = world_cs.route_length(&r.driven).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(len + 1e-9 >= best, "{name}: {len} < optimum {best}");
            assert!((r.executed_length_cm - 4.0 * len).abs() < 1e-9);
            assert_eq!(r.expansions_per_replan.is_some(), name == "dstar-lite");
        }
        let a = drive_one(&world, &plan, "astar", &params(), 1, 2.0).unwrap();
        let d = drive_one(&world, &plan, "dstar-lite", &params(), 1, 2.0).unwrap();
        assert_eq!(a.first_plan_length_cells, d.first_plan_length_cells);
        assert_eq!(a.first_plan_length_cells, Some(9.0));
    }

    #[test]
    fn full_knowledge_needs_no_replan_and_exact_planners_drive_the_optimum() {
        let world = walled();
        let best = crate::baseline::optimal(&CSpace::new(&world), world.start(), world.target()).unwrap().length;
        for name in PLANNERS {
            let r = drive_one(&world, &world, name, &params(), 1, 2.0).unwrap();
            assert!(r.reached && r.replans == 0 && r.discovered == 0, "{name}: {r:?}");
            if name != "aco" {
                assert!((r.executed_length_cells - best).abs() < 1e-9, "{name}");
            }
        }
    }

    #[test]
    fn a_closed_wall_ends_the_drive_without_arrival() {
        let mut world = walled();
        world.set_obstacle((6, 6), true);
        world.set_obstacle((6, 7), true);
        for name in PLANNERS {
            let r = drive_one(&world, &empty_like(&world), name, &params(), 1, 2.0).unwrap();
            assert!(!r.reached, "{name}");
            assert!(r.replans >= 1);
        }
    }

    #[test]
    fn sensing_covers_the_next_step_and_sizes_must_match() {
        assert!((sensing_radius(1.0, 0.0) - SQRT2).abs() < 1e-12);
        assert_eq!(sensing_radius(5.0, 1.0), 5.0);
        let world = walled();
        let small = GridMap::new(10, 8).unwrap();
        let e = drive_one(&world, &small, "astar", &params(), 1, 2.0).unwrap_err();
        assert!(matches!(e, ReplanError::SizeMismatch { .. }), "{e}");
        let b = bench(&world, &empty_like(&world), &params(), &[1, 2], 2.0).unwrap();
        assert_eq!(b.planners.iter().map(|p| p.planner.as_str()).collect::<Vec<_>>(), PLANNERS);
        assert_eq!(b.runs.len(), 6);
        assert!(b.planners.iter().all(|p| p.reached == 2 && p.runs == 2));
        let best = b.world_optimum_cells.unwrap();
        assert!(b.planners.iter().all(|p| p.executed_length_cells.unwrap() + 1e-9 >= best));
        assert!(b.aco_length_over_dstar.is_some() && b.dstar_speedup_over_astar.is_some());
    }
}
