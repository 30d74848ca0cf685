//! The colony: pheromone field, the epoch loop, stop criteria, replanning.
//!
//! The ants' walk is in `walk.rs`, the route shortcut and the corridor local search in
//! `local.rs`, the pheromone update of each algorithm (SACO/SACOdm, MMAS, ACS) in `update.rs`.

use rand::Rng;

use super::params::{CONVERGED_SHARE, Convergence};
use super::{AntRecord, Control, EpochRecord, Observer, Params, PlanError, RunResult, StopReason};
use crate::aco::Algorithm;
use crate::fuzzy::{CostParts, PathCost};
use crate::map::{CSpace, Cell, DIRS, GridMap};

/// Lowest pheromone a node keeps, so that `τ^α` never underflows to zero on long runs.
pub const TAU_FLOOR: f64 = 1e-12;

/// How far ahead (in route nodes) the route shortcut looks.
pub const SHORTCUT_WINDOW: usize = 48;

/// A colony on one map: the configuration space, the pheromone field and the walk buffers.
///
/// The pheromone field survives between [`Colony::run`] calls, so a replan after
/// [`Colony::add_obstacles`] starts warm from what earlier epochs learned (§4.4).
#[derive(Clone, Debug)]
pub struct Colony {
    pub(super) map: GridMap,
    pub(super) cs: CSpace,
    pub(super) params: Params,
    cost: PathCost,
    pub(super) tau: Vec<f64>,
    pub(super) tau_alpha: Vec<f64>,
    /// Distance influence per (cell, move): `heur[8 i + d]`, valid where `heur_version[i]` is
    /// the current `version` (filled lazily; a new β or target bumps the version).
    pub(super) heur: Vec<f64>,
    pub(super) heur_version: Vec<u32>,
    pub(super) version: u32,
    pub(super) heur_target: Option<Cell>,
    /// β of the current epoch (see [`Params::beta_decay`]).
    pub(super) beta_now: f64,
    pub(super) offsets: [isize; 8],
    // Walk buffers, reused by every ant.
    pub(super) in_path: Vec<u32>,
    pub(super) mark: Vec<u32>,
    pub(super) stamp: u32,
    pub(super) paths: Vec<Vec<u32>>,
    /// The distance influence towards the start, for the ants that walk backwards
    /// ([`Params::bidirectional`]): swapped with `heur`, `heur_version`, `version`, `heur_target`
    /// and `beta_now` around such a walk.
    back: Box<HeurCache>,
    // Local-search buffers.
    pub(super) scratch: super::local::Scratch,
    /// Connected-component label per cell (0 = blocked), computed on first use.
    components: Option<Vec<u32>>,
    /// `Params::clearance` × [`crate::map::ClearanceLayer::penalty`] per cell, row-major; empty
    /// when the weight is 0 (the paper), so nothing changes then.
    pub(super) clear: Vec<f64>,
    /// What the helpers did in the current run (see [`super::HelperCalls`]).
    pub(super) helper_calls: super::HelperCalls,
}

impl Colony {
    /// A colony on `map` (its robot radius gives the configuration space), every node at τ0.
    ///
    /// # Errors
    /// [`PlanError::BadParams`] for an invalid parameter.
    pub fn new(map: &GridMap, params: &Params) -> Result<Self, PlanError> {
        params.validate()?;
        let cs = CSpace::new(map);
        let n = map.len();
        let w = map.width() as isize;
        let offsets = DIRS.map(|(dx, dy)| dy as isize * w + dx as isize);
        let mut colony = Self {
            map: map.clone(),
            cs,
            params: params.clone(),
            cost: PathCost::paper(params.k),
            tau: vec![params.tau0; n],
            tau_alpha: Vec::new(),
            heur: Vec::new(),
            heur_version: Vec::new(),
            version: 0,
            heur_target: None,
            beta_now: params.effective_beta(),
            offsets,
            in_path: vec![0; n],
            mark: vec![0; n],
            stamp: 0,
            paths: Vec::new(),
            back: Box::default(),
            scratch: super::local::Scratch::default(),
            components: None,
            clear: Vec::new(),
            helper_calls: super::HelperCalls::default(),
        };
        colony.refresh_clearance();
        colony.refresh_tau_alpha();
        Ok(colony)
    }

    /// The map as the colony knows it (with any obstacles added since).
    pub fn map(&self) -> &GridMap {
        &self.map
    }
    /// The configuration space the ants walk in.
    pub fn cspace(&self) -> &CSpace {
        &self.cs
    }
    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }
    /// The route-cost FIS (tuned with the parameters' k).
    pub fn path_cost(&self) -> &PathCost {
        &self.cost
    }
    /// The pheromone per cell, row-major.
    pub fn pheromone(&self) -> &[f64] {
        &self.tau
    }

    /// Resets every node's pheromone to τ0.
    pub fn reset_pheromone(&mut self) {
        self.tau.fill(self.params.tau0);
        self.refresh_tau_alpha();
    }

    /// Puts new obstacles on the map (§4.4): the configuration space loses the cells the robot no
    /// longer fits on, and the pheromone around each new obstacle (within the robot radius plus two
    /// cells) is set to the minimum pheromone over the map's free cells, so that the ants do not
    /// stagnate against it. Returns the cells that became blocked for the robot.
    pub fn add_obstacles(&mut self, cells: &[Cell]) -> Vec<Cell> {
        let cells: Vec<Cell> = cells.iter().copied().filter(|&c| self.map.contains(c)).collect();
        for &c in &cells {
            self.map.set_obstacle(c, true);
        }
        let newly = self.cs.block(&cells);
        self.components = None;
        self.refresh_clearance();
        let free = self.cs.free_mask();
        let min = self.tau.iter().zip(free).filter(|(_, f)| **f).map(|(t, _)| *t).fold(f64::INFINITY, f64::min);
        let min = if min.is_finite() { min } else { self.params.tau0 };
        let reach = self.cs.radius().ceil() as i32 + 2;
        for &(ox, oy) in &cells {
            for dy in -reach..=reach {
                for dx in -reach..=reach {
                    let c = (ox + dx, oy + dy);
                    if self.map.contains(c) {
                        let i = self.map.index(c);
                        self.tau[i] = min;
                    }
                }
            }
        }
        self.refresh_tau_alpha();
        newly
    }

    /// Takes obstacles off the map again (cells an earlier [`Colony::add_obstacles`] put there and
    /// that turned out to be misplaced, e.g. reported by a robot whose pose estimate was off): the
    /// configuration space is rebuilt from the map; the pheromone stays as it is (the minimum
    /// around them), so the ants come back to those cells only as the heuristic leads them.
    /// Returns the cells that were obstacles and are free now.
    pub fn remove_obstacles(&mut self, cells: &[Cell]) -> Vec<Cell> {
        let freed: Vec<Cell> =
            cells.iter().copied().filter(|&c| self.map.contains(c) && self.map.is_obstacle(c)).collect();
        if freed.is_empty() {
            return freed;
        }
        for &c in &freed {
            self.map.set_obstacle(c, false);
        }
        self.cs = CSpace::new(&self.map);
        self.components = None;
        self.refresh_clearance();
        freed
    }

    /// The clearance cost per cell of the current map (see `clear`).
    fn refresh_clearance(&mut self) {
        let w = self.params.clearance;
        self.clear.clear();
        if w > 0.0 {
            let layer = crate::map::ClearanceLayer::new(&self.map, crate::map::DEFAULT_DECAY_CELLS);
            self.clear.extend((0..self.map.len()).map(|i| w * layer.penalty(self.map.cell(i))));
        }
    }

    /// The cost of the step from node `a` to its neighbour `b`, `len` long: the length, and with a
    /// clearance weight the length times the mean clearance cost of both cells on top (what
    /// [`crate::map::ClearanceLayer::route_penalty`] sums).
    #[inline]
    pub(super) fn step_cost(&self, a: usize, b: usize, len: f64) -> f64 {
        weighted_step(&self.clear, a, b, len)
    }

    /// A route's cost parts: its length and Effort through the FIS, and the clearance term.
    pub(super) fn judge(&self, route: &[u32], cells: &[Cell], d0: f64) -> CostParts {
        let parts = self.cost.evaluate_parts(crate::fuzzy::route_length(cells), crate::fuzzy::effort(cells), d0);
        if self.clear.is_empty() {
            return parts;
        }
        let extra: f64 = route
            .windows(2)
            .zip(cells.windows(2))
            .map(|(i, c)| {
                clearance_part(&self.clear, i[0] as usize, i[1] as usize, crate::map::step_length(c[0], c[1]))
            })
            .sum();
        parts.with_clearance(1.0, extra)
    }

    pub(super) fn refresh_tau_alpha(&mut self) {
        let a = self.params.alpha;
        self.tau_alpha.clear();
        self.tau_alpha.extend(self.tau.iter().map(|&t| tau_pow(t, a)));
    }

    /// Prepares the distance influence for `target` and the epoch's β: filled in lazily, cell by
    /// cell, the first time an ant stands on a cell, so a short run pays only for the cells it visits.
    fn refresh_heuristic(&mut self, target: Cell, beta: f64) {
        let n = self.map.len();
        if self.heur.len() != 8 * n {
            self.heur = vec![0.0; 8 * n]; // zeroed pages come lazily; `heur_version` says what is valid
            self.heur_version = vec![0; n];
            self.version = 0;
        }
        if self.heur_target != Some(target) || self.beta_now != beta || self.version == 0 {
            self.version = self.version.wrapping_add(1);
            if self.version == 0 {
                self.heur_version.fill(0);
                self.version = 1;
            }
            self.heur_target = Some(target);
            self.beta_now = beta;
        }
    }

    /// Swaps the distance influence in use with the other direction's ([`HeurCache`]).
    fn swap_heuristic(&mut self) {
        let b = &mut *self.back;
        std::mem::swap(&mut self.heur, &mut b.heur);
        std::mem::swap(&mut self.heur_version, &mut b.heur_version);
        std::mem::swap(&mut self.version, &mut b.version);
        std::mem::swap(&mut self.heur_target, &mut b.target);
        std::mem::swap(&mut self.beta_now, &mut b.beta);
    }

    /// Checks that both ends are usable and connected.
    ///
    /// # Errors
    /// [`PlanError::StartBlocked`], [`PlanError::TargetBlocked`] or [`PlanError::Unreachable`].
    pub fn check_endpoints(&mut self, start: Cell, target: Cell) -> Result<(), PlanError> {
        if let Some(why) = self.cs.why_blocked(&self.map, start) {
            return Err(PlanError::StartBlocked { cell: start, why: why.to_string() });
        }
        if let Some(why) = self.cs.why_blocked(&self.map, target) {
            return Err(PlanError::TargetBlocked { cell: target, why: why.to_string() });
        }
        let labels = self.components.get_or_insert_with(|| component_labels(&self.cs));
        if labels[self.map.index(start)] != labels[self.map.index(target)] {
            return Err(PlanError::Unreachable { start, target });
        }
        Ok(())
    }

    /// Runs the colony from `start` to the map's target, keeping the pheromone field from any
    /// earlier run.
    ///
    /// - `start`: where the ants leave from (the map's start, or the robot's cell on a replan).
    /// - `rng`: the caller's generator; the same seed gives the same run.
    /// - `observer`: told about every epoch; may stop the run or cancel it mid-epoch.
    ///
    /// # Errors
    /// A blocked or unreachable end (detected before any ant walks), or
    /// [`PlanError::BudgetExhausted`] when no ant reached the target within its step budget, or
    /// [`PlanError::Cancelled`] when cancelled before any route was found.
    pub fn run<R: Rng + ?Sized, O: Observer + ?Sized>(
        &mut self,
        start: Cell,
        rng: &mut R,
        observer: &mut O,
    ) -> Result<RunResult, PlanError> {
        let target = self.map.target();
        self.check_endpoints(start, target)?;
        let p = self.params.clone();
        let gamma = p.effective_gamma();
        let free_cells = self.cs.free_mask().iter().filter(|&&f| f).count();
        let budget = if p.max_steps > 0 { p.max_steps } else { (100 * free_cells).max(10_000) };
        let d0 = crate::map::distance(start, target);
        let (s, t) = (self.map.index(start), self.map.index(target));
        self.paths.resize_with(p.ants, Vec::new);

        let mut best: Option<(Vec<u32>, CostParts, usize)> = None;
        let mut history = Vec::with_capacity(p.epochs.min(4096));
        let mut total_steps = 0u64;
        let mut escapes = 0usize;
        let mut restarts = 0usize;
        let mut stop = StopReason::MaxEpochs;
        let mut cells: Vec<Cell> = Vec::new();
        let mut costs: Vec<Option<CostParts>> = vec![None; p.ants];
        let mut cancelled = false;
        let mut mmas = super::update::MmasState::default();
        // The ants' routes as walked (before any local search), for relinking.
        let mut walked: Vec<Vec<u32>> = vec![Vec::new(); p.ants];
        self.helper_calls = super::HelperCalls::default();
        if p.relink {
            self.forget_routes();
        }

        #[allow(clippy::needless_range_loop)] // `k` also names the ant's walk buffer
        for epoch in 0..p.epochs {
            let beta = p.effective_beta() * (1.0 - p.beta_decay).powi(epoch.min(i32::MAX as usize) as i32);
            self.refresh_heuristic(target, beta);
            let mut ants = Vec::with_capacity(p.ants);
            for k in 0..p.ants {
                let walk = if p.bidirectional && k % 2 == 1 {
                    // A backward ant: from the target to the start, guided towards the start; its
                    // route, reversed, is judged and deposited like any other (pheromone is on nodes).
                    self.swap_heuristic();
                    self.refresh_heuristic(start, beta);
                    let walk = self.walk(k, t, s, gamma, budget, rng, observer);
                    self.swap_heuristic();
                    self.paths[k].reverse();
                    walk
                } else {
                    self.walk(k, s, t, gamma, budget, rng, observer)
                };
                total_steps += walk.steps as u64;
                escapes += usize::from(walk.escaped);
                if walk.cancelled {
                    cancelled = true;
                    break;
                }
                walked[k].clear();
                if walk.reached && p.relink {
                    walked[k].extend_from_slice(&self.paths[k]);
                }
                if walk.reached && p.smooth {
                    self.shortcut(k);
                }
                if walk.reached && p.local_search > 0 {
                    self.corridor_search(k, p.local_search);
                }
                costs[k] = if walk.reached {
                    cells.clear();
                    cells.extend(self.paths[k].iter().map(|&i| self.map.cell(i as usize)));
                    Some(self.judge(&self.paths[k], &cells, d0))
                } else {
                    None
                };
                if let Some(c) = costs[k]
                    && best.as_ref().is_none_or(|(_, b, _)| p.objective.better(&c, b))
                {
                    best = Some((self.paths[k].clone(), c, epoch));
                }
                ants.push(AntRecord {
                    path: (p.keep_routes && walk.reached).then(|| cells.clone()),
                    cost: costs[k],
                    steps: walk.steps,
                    escaped: walk.escaped,
                });
            }
            if cancelled {
                stop = StopReason::Cancelled;
                break;
            }
            if p.relink {
                self.relink_epoch(&walked, &mut costs, &mut best, (s, t), d0, epoch);
            }
            let best_ref = best.as_ref().map(|(path, c, e)| (path.as_slice(), c.cost, *e));
            match p.algorithm {
                Algorithm::Saco | Algorithm::Sacodm => self.update_ant_system(&costs, d0),
                Algorithm::Mmas => self.update_mmas(&costs, best_ref, d0, epoch, &mut mmas),
                Algorithm::Acs => self.update_acs(best_ref, d0),
            }
            observer.pheromone(epoch, &self.tau);

            let done: Vec<f64> = costs.iter().flatten().map(|c| c.cost).collect();
            let record = EpochRecord {
                epoch,
                best_cost: done.iter().copied().reduce(f64::min),
                mean_cost: (!done.is_empty()).then(|| done.iter().sum::<f64>() / done.len() as f64),
                best_so_far: best.as_ref().map(|(_, c, _)| c.cost),
                reached: done.len(),
                ants,
            };
            let control = observer.epoch(&record);
            history.push(record);
            if control == Control::Stop {
                stop = StopReason::Observer;
                break;
            }
            if let (Some(eps), Some((_, b, _))) = (p.acceptable_cost, &best)
                && b.cost < eps
            {
                stop = StopReason::Acceptable;
                break;
            }
            if p.patience > 0.0
                && let Some((_, _, e)) = &best
            {
                let limit = ((p.patience * p.epochs as f64).ceil() as usize).max(super::params::MIN_PATIENCE);
                if epoch >= e + limit {
                    stop = StopReason::Stalled;
                    break;
                }
            }
            let same_route = p.stop_when_converged
                && p.ants >= 2
                && done.len() == p.ants
                && self.paths[1..].iter().all(|q| *q == self.paths[0]);
            let converged = same_route
                && match p.convergence {
                    Convergence::SameRoute => true,
                    Convergence::Pheromone => {
                        best.as_ref().is_some_and(|(b, _, _)| *b == self.paths[0])
                            && self.repeat_probability(&self.paths[0].clone(), gamma) >= CONVERGED_SHARE
                    }
                };
            let stagnant = p.algorithm == Algorithm::Mmas
                && p.restart_after > 0
                && best.as_ref().is_some_and(|(_, _, e)| epoch >= e + p.restart_after)
                && epoch >= mmas.restarted_at + p.restart_after;
            if p.algorithm == Algorithm::Mmas && (converged || stagnant) {
                // MMAS: re-initialise instead of stopping, unless the last restart found nothing better.
                let improved = best.as_ref().is_some_and(|(_, _, e)| *e > mmas.restarted_at || restarts == 0);
                if converged && !improved {
                    stop = converged_stop(p.convergence);
                    break;
                }
                self.restart_mmas(&mmas);
                mmas.restarted_at = epoch;
                restarts += 1;
            } else if converged {
                stop = converged_stop(p.convergence);
                break;
            }
        }
        let epochs_run = history.len();
        match best {
            Some((path, cost, best_epoch)) => Ok(RunResult {
                path: path.iter().map(|&i| self.map.cell(i as usize)).collect(),
                cost,
                start,
                target,
                epochs_run,
                best_epoch,
                stop,
                total_steps,
                escapes,
                restarts,
                helper_calls: self.helper_calls,
                history,
            }),
            None if cancelled => Err(PlanError::Cancelled),
            None => Err(PlanError::BudgetExhausted { ants: p.ants * epochs_run, steps: budget }),
        }
    }
}

impl Colony {
    /// Path relinking after an epoch ([`Params::relink`]): the epoch's routes (as walked and as
    /// improved) and the best so far join the run's memory (corridors of the local search's
    /// radius, at least 1); the shortest route inside the memory, when it costs less than the
    /// epoch's best route, replaces that ant's route, so the pheromone update rewards it, and it
    /// becomes the best so far when it beats that.
    fn relink_epoch(
        &mut self,
        walked: &[Vec<u32>],
        costs: &mut [Option<CostParts>],
        best: &mut Option<(Vec<u32>, CostParts, usize)>,
        (s, t): (usize, usize),
        d0: f64,
        epoch: usize,
    ) {
        let Some(kb) = (0..costs.len()).filter(|&k| costs[k].is_some()).min_by(|&a, &b| match (&costs[a], &costs[b]) {
            (Some(x), Some(y)) => self.params.objective.compare(x, y),
            _ => std::cmp::Ordering::Equal,
        }) else {
            return;
        };
        let mut routes: Vec<&[u32]> = Vec::with_capacity(2 * costs.len() + 1);
        for (k, c) in costs.iter().enumerate() {
            if c.is_some() {
                routes.push(&walked[k]);
            }
        }
        let improved: Vec<Vec<u32>> = (0..costs.len())
            .filter(|&k| costs[k].is_some() && walked[k] != self.paths[k])
            .map(|k| self.paths[k].clone())
            .collect();
        routes.extend(improved.iter().map(Vec::as_slice));
        if let Some((b, _, _)) = best.as_ref() {
            routes.push(b);
        }
        self.remember_routes(&routes, self.params.local_search.max(1));
        let Some((route, _)) = self.shortest_in_memory(s as u32, t as u32) else {
            return;
        };
        let own = std::mem::replace(&mut self.paths[kb], route);
        self.straighten(kb);
        if self.best_cost_local() {
            let route = std::mem::take(&mut self.paths[kb]);
            let found = self.best_cost_in_tube(&route, 0, true);
            self.paths[kb] = self.cheaper(route, found);
        }
        let cells: Vec<Cell> = self.paths[kb].iter().map(|&i| self.map.cell(i as usize)).collect();
        let c = self.judge(&self.paths[kb], &cells, d0);
        let objective = self.params.objective;
        if costs[kb].is_some_and(|own_cost| objective.better(&c, &own_cost)) {
            costs[kb] = Some(c);
            if best.as_ref().is_none_or(|(_, b, _)| objective.better(&c, b)) {
                *best = Some((self.paths[kb].clone(), c, epoch));
            }
        } else {
            self.paths[kb] = own;
        }
    }
}

/// A distance-influence table for one direction (see `Colony::back`).
#[derive(Clone, Debug, Default)]
struct HeurCache {
    heur: Vec<f64>,
    heur_version: Vec<u32>,
    version: u32,
    target: Option<Cell>,
    beta: f64,
}

/// [`Colony::step_cost`] over a clearance cost per cell (`clear`, empty for none), for callers
/// that hold other parts of the colony mutably.
#[inline]
pub(super) fn weighted_step(clear: &[f64], a: usize, b: usize, len: f64) -> f64 {
    if clear.is_empty() { len } else { len + clearance_part(clear, a, b, len) }
}

/// The stop reason of a run that converged under `rule`.
fn converged_stop(rule: Convergence) -> StopReason {
    match rule {
        Convergence::Pheromone => StopReason::Converged,
        Convergence::SameRoute => StopReason::SameRoute,
    }
}

/// The clearance term of one step, `len` × the mean clearance cost of its two cells (`clear`
/// must not be empty).
#[inline]
fn clearance_part(clear: &[f64], a: usize, b: usize, len: f64) -> f64 {
    len * 0.5 * (clear[a] + clear[b])
}

/// `t^a`, with the common exponents exact and fast.
pub(super) fn tau_pow(t: f64, a: f64) -> f64 {
    if a == 2.0 {
        t * t
    } else if a == 1.0 {
        t
    } else {
        t.powf(a)
    }
}

/// Labels the connected components of the configuration space (moves are symmetric, so
/// reachability is component membership): one flood fill over flat arrays, O(cells).
fn component_labels(cs: &CSpace) -> Vec<u32> {
    let (w, n) = (cs.width() as isize, cs.width() * cs.height());
    let offsets = DIRS.map(|(dx, dy)| dy as isize * w + dx as isize);
    let mut label = vec![0u32; n];
    let mut next = 0u32;
    let mut stack = Vec::new();
    for seed in 0..n {
        if label[seed] != 0 || !cs.free_mask()[seed] {
            continue;
        }
        next += 1;
        label[seed] = next;
        stack.push(seed);
        while let Some(i) = stack.pop() {
            let m = cs.moves(i);
            for (d, off) in offsets.iter().enumerate() {
                if m & (1 << d) != 0 {
                    let j = (i as isize + off) as usize;
                    if label[j] == 0 {
                        label[j] = next;
                        stack.push(j);
                    }
                }
            }
        }
    }
    label
}
