//! The colony: pheromone field, ant walks, evaporation and deposit, stop criteria, replanning.

use rand::{Rng, RngExt};

use super::params::{DETOUR_SIGMA, DistanceForm};
use super::{AntRecord, Control, EpochRecord, Observer, Params, PlanError, RunResult, StopReason};
use crate::fuzzy::{CostParts, PathCost};
use crate::map::{CSpace, Cell, DIRS, GridMap, step_len};

/// Lowest pheromone a node keeps, so that `τ^α` never underflows to zero on long runs.
pub const TAU_FLOOR: f64 = 1e-12;

/// How far ahead (in route nodes) the route shortcut looks.
pub const SHORTCUT_WINDOW: usize = 48;

/// How often (in ant steps) a walk asks the observer whether to cancel.
const CANCEL_POLL: usize = 4096;

/// A colony on one map: the configuration space, the pheromone field and the walk buffers.
///
/// The pheromone field survives between [`Colony::run`] calls, so a replan after
/// [`Colony::add_obstacles`] starts warm from what earlier epochs learned (§4.4).
#[derive(Clone, Debug)]
pub struct Colony {
    map: GridMap,
    cs: CSpace,
    params: Params,
    cost: PathCost,
    tau: Vec<f64>,
    tau_alpha: Vec<f64>,
    /// Distance influence per (cell, move): `heur[8 i + d]`.
    heur: Vec<f64>,
    heur_target: Option<Cell>,
    offsets: [isize; 8],
    // Walk buffers, reused by every ant.
    in_path: Vec<u32>,
    mark: Vec<u32>,
    stamp: u32,
    paths: Vec<Vec<u32>>,
    /// Connected-component label per cell (0 = blocked), computed on first use.
    components: Option<Vec<u32>>,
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
            heur_target: None,
            offsets,
            in_path: vec![0; n],
            mark: vec![0; n],
            stamp: 0,
            paths: Vec::new(),
            components: None,
        };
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

    fn refresh_tau_alpha(&mut self) {
        let a = self.params.alpha;
        self.tau_alpha.clear();
        self.tau_alpha.extend(self.tau.iter().map(|&t| {
            if a == 2.0 {
                t * t
            } else if a == 1.0 {
                t
            } else {
                t.powf(a)
            }
        }));
    }

    /// Prepares the distance influence for `target`: filled in lazily, cell by cell, the first
    /// time an ant stands on a cell, so a short run pays only for the cells it visits.
    fn refresh_heuristic(&mut self, target: Cell) {
        if self.heur_target == Some(target) && self.heur.len() == 8 * self.map.len() {
            return;
        }
        self.heur.clear();
        self.heur.resize(8 * self.map.len(), f64::NAN);
        self.heur_target = Some(target);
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
        self.refresh_heuristic(target);
        let p = self.params.clone();
        let gamma = p.effective_gamma();
        let free_cells = self.cs.free_mask().iter().filter(|&&f| f).count();
        let budget = if p.max_steps > 0 { p.max_steps } else { (100 * free_cells).max(10_000) };
        let d0 = {
            let (dx, dy) = (f64::from(start.0 - target.0), f64::from(start.1 - target.1));
            (dx * dx + dy * dy).sqrt()
        };
        let (s, t) = (self.map.index(start), self.map.index(target));
        self.paths.resize_with(p.ants, Vec::new);

        let mut best: Option<(Vec<u32>, CostParts, usize)> = None;
        let mut history = Vec::with_capacity(p.epochs);
        let mut total_steps = 0u64;
        let mut escapes = 0usize;
        let mut stop = StopReason::MaxEpochs;
        let mut cells: Vec<Cell> = Vec::new();
        let mut costs: Vec<Option<CostParts>> = vec![None; p.ants];
        let mut cancelled = false;

        #[allow(clippy::needless_range_loop)] // `k` also names the ant's walk buffer
        for epoch in 0..p.epochs {
            let mut ants = Vec::with_capacity(p.ants);
            for k in 0..p.ants {
                let walk = self.walk(k, s, t, gamma, budget, rng, observer);
                total_steps += walk.steps as u64;
                escapes += usize::from(walk.escaped);
                if walk.cancelled {
                    cancelled = true;
                    break;
                }
                if walk.reached && p.smooth {
                    self.shortcut(k);
                }
                costs[k] = if walk.reached {
                    cells.clear();
                    cells.extend(self.paths[k].iter().map(|&i| self.map.cell(i as usize)));
                    let length = crate::fuzzy::route_length(&cells);
                    let effort = crate::fuzzy::effort(&cells);
                    Some(self.cost.evaluate_parts(length, effort, d0))
                } else {
                    None
                };
                if let Some(c) = costs[k]
                    && best.as_ref().is_none_or(|(_, b, _)| c.cost < b.cost)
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
            // Evaporation (eq. 8), then deposit (eq. 9) by every ant that reached the target.
            let keep = 1.0 - p.rho;
            for tau in &mut self.tau {
                *tau = (*tau * keep).max(TAU_FLOOR);
            }
            for (k, c) in costs.iter().enumerate() {
                if let Some(c) = c {
                    let delta = p.deposit * d0.max(1.0) / c.cost;
                    for &i in &self.paths[k] {
                        self.tau[i as usize] += delta;
                    }
                }
            }
            self.refresh_tau_alpha();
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
            if p.stop_when_converged
                && p.ants >= 2
                && done.len() == p.ants
                && self.paths[1..].iter().all(|q| *q == self.paths[0])
            {
                stop = StopReason::Converged;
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
                history,
            }),
            None if cancelled => Err(PlanError::Cancelled),
            None => Err(PlanError::BudgetExhausted { ants: p.ants * epochs_run, steps: budget }),
        }
    }

    /// One ant's walk from `s` to `t`, leaving its loop-free route in `self.paths[k]`.
    #[allow(clippy::too_many_arguments)]
    fn walk<R: Rng + ?Sized, O: Observer + ?Sized>(
        &mut self,
        k: usize,
        s: usize,
        t: usize,
        gamma: usize,
        budget: usize,
        rng: &mut R,
        observer: &mut O,
    ) -> Walk {
        let mut path = std::mem::take(&mut self.paths[k]);
        path.clear();
        path.push(s as u32);
        self.in_path[s] = 1;
        // A fresh memory: marks from earlier ants carry an older stamp.
        self.next_stamp();
        let mut marks = 0usize;
        let mut cur = s;
        let mut steps = 0usize;
        let mut weights = [0.0f64; 8];
        let mut result = Walk { reached: false, cancelled: false, escaped: false, steps: 0 };
        let escape_at = match self.params.escape_after {
            0 if self.params.effective_beta() > 0.0 => (20 * (self.map.width() + self.map.height())).min(budget / 2),
            0 => budget / 2,
            n => n.min(budget),
        };
        while cur != t {
            if steps >= budget {
                break;
            }
            if steps == escape_at && !result.escaped {
                // Stagnation escape: half the budget is gone, so the rest of the walk is a
                // depth-first search with the same weights. Every node of the route so far, and
                // each node entered from now on, stays marked; a dead end steps back along the
                // route. That reaches the target within 2 × (free cells) further steps.
                result.escaped = true;
                self.next_stamp();
                for &i in &path {
                    self.mark[i as usize] = self.stamp;
                }
            }
            if steps % CANCEL_POLL == CANCEL_POLL - 1 && observer.cancelled() {
                result.cancelled = true;
                break;
            }
            steps += 1;
            let m = self.cs.moves(cur);
            if self.heur[8 * cur].is_nan() {
                self.fill_heuristic(cur);
            }
            let mut total = 0.0;
            let mut count = 0;
            for (d, wd) in weights.iter_mut().enumerate() {
                *wd = 0.0;
                if m & (1 << d) == 0 {
                    continue;
                }
                let j = (cur as isize + self.offsets[d]) as usize;
                if (gamma > 0 || result.escaped) && self.mark[j] == self.stamp {
                    continue;
                }
                let w = self.heur[8 * cur + d] * self.tau_alpha[j];
                *wd = if w > 0.0 && w.is_finite() { w } else { f64::MIN_POSITIVE };
                total += *wd;
                count += 1;
            }
            let next = if count == 0 {
                if path.len() >= 2 {
                    // Dead end (§3 step 4): step back to the predecessor.
                    path[path.len() - 2] as usize
                } else if result.escaped {
                    // The search has exhausted everything reachable: cannot happen when the
                    // target is reachable, which `check_endpoints` made sure of.
                    break;
                } else {
                    // Boxed in at the start by its own memory: release the marks and retry.
                    self.next_stamp();
                    marks = 0;
                    continue;
                }
            } else {
                let mut u = rng.random::<f64>() * total;
                let mut pick = None;
                for (d, &wd) in weights.iter().enumerate() {
                    if wd > 0.0 {
                        pick = Some(d);
                        if u < wd {
                            break;
                        }
                        u -= wd;
                    }
                }
                let d = pick.expect("count > 0 means some weight is positive");
                (cur as isize + self.offsets[d]) as usize
            };
            // Memory (§4): the node just left is marked as an obstacle; once γ nodes are marked,
            // the marks are released before a new one is made.
            if result.escaped {
                self.mark[next] = self.stamp;
            } else if gamma > 0 {
                if marks >= gamma {
                    self.next_stamp();
                    marks = 0;
                }
                self.mark[cur] = self.stamp;
                marks += 1;
            }
            // Cycle removal: coming back to a node of the route erases the loop.
            let pos = self.in_path[next];
            if pos != 0 {
                for &i in &path[pos as usize..] {
                    self.in_path[i as usize] = 0;
                }
                path.truncate(pos as usize);
            } else {
                path.push(next as u32);
                self.in_path[next] = path.len() as u32;
            }
            cur = next;
        }
        result.reached = cur == t && !result.cancelled;
        result.steps = steps;
        for &i in &path {
            self.in_path[i as usize] = 0;
        }
        self.paths[k] = path;
        result
    }

    /// Shortens ant `k`'s route: from each node, the farthest node within [`SHORTCUT_WINDOW`]
    /// steps ahead that a free octile stretch (diagonal then straight, or straight then diagonal)
    /// reaches more briefly than the route does replaces the stretch between them.
    fn shortcut(&mut self, k: usize) {
        let path = std::mem::take(&mut self.paths[k]);
        let n = path.len();
        if n < 3 {
            self.paths[k] = path;
            return;
        }
        let w = self.map.width();
        let cell = |i: u32| ((i as usize % w) as i32, (i as usize / w) as i32);
        let mut cum = Vec::with_capacity(n);
        cum.push(0.0);
        for pair in path.windows(2) {
            let (a, b) = (cell(pair[0]), cell(pair[1]));
            let diag = a.0 != b.0 && a.1 != b.1;
            cum.push(cum.last().copied().unwrap_or(0.0) + if diag { crate::map::SQRT2 } else { 1.0 });
        }
        let mut out: Vec<u32> = Vec::with_capacity(n);
        let mut line: Vec<u32> = Vec::new();
        out.push(path[0]);
        let mut i = 0;
        while i + 1 < n {
            let mut jumped = false;
            for j in (i + 2..=(i + SHORTCUT_WINDOW).min(n - 1)).rev() {
                let (a, b) = (cell(path[i]), cell(path[j]));
                if crate::baseline::octile(a, b) + 1e-9 >= cum[j] - cum[i] {
                    continue;
                }
                if self.octile_stretch(a, b, true, &mut line) || self.octile_stretch(a, b, false, &mut line) {
                    out.extend_from_slice(&line);
                    i = j;
                    jumped = true;
                    break;
                }
            }
            if !jumped {
                out.push(path[i + 1]);
                i += 1;
            }
        }
        // A stretch may cross the rest of the route: erase the loops it makes.
        let mut clean: Vec<u32> = Vec::with_capacity(out.len());
        for &c in &out {
            let pos = self.in_path[c as usize];
            if pos != 0 {
                for &r in &clean[pos as usize..] {
                    self.in_path[r as usize] = 0;
                }
                clean.truncate(pos as usize);
            } else {
                clean.push(c);
                self.in_path[c as usize] = clean.len() as u32;
            }
        }
        for &c in &clean {
            self.in_path[c as usize] = 0;
        }
        self.paths[k] = clean;
    }

    /// The octile stretch from `a` to `b` (excluding `a`) into `line`, diagonal steps first when
    /// `diagonal_first`; `false` when a step of it is not a feasible move.
    fn octile_stretch(&self, a: Cell, b: Cell, diagonal_first: bool, line: &mut Vec<u32>) -> bool {
        line.clear();
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let diag = dx.abs().min(dy.abs());
        let straight = dx.abs().max(dy.abs()) - diag;
        let ds = (dx.signum(), dy.signum());
        let ss = if dx.abs() > dy.abs() { (dx.signum(), 0) } else { (0, dy.signum()) };
        let (first, n1, second, n2) = if diagonal_first { (ds, diag, ss, straight) } else { (ss, straight, ds, diag) };
        let w = self.map.width();
        let mut c = a;
        for (step, count) in [(first, n1), (second, n2)] {
            for _ in 0..count {
                let next = (c.0 + step.0, c.1 + step.1);
                if !self.cs.step_ok(c, next) {
                    return false;
                }
                c = next;
                line.push((c.1 as usize * w + c.0 as usize) as u32);
            }
        }
        true
    }

    /// Computes `η` for the eight moves out of cell `i` (see [`DistanceForm`]).
    fn fill_heuristic(&mut self, i: usize) {
        let target = self.heur_target.unwrap_or(self.map.target());
        let w = self.map.width();
        let beta = self.params.effective_beta();
        let xi = |x: i32, y: i32| f64::from(x - target.0).hypot(f64::from(y - target.1));
        let (x, y) = ((i % w) as i32, (i / w) as i32);
        let xi_i = xi(x, y);
        for (d, &(dx, dy)) in DIRS.iter().enumerate() {
            self.heur[8 * i + d] = if beta == 0.0 {
                1.0
            } else {
                let xi_j = xi(x + dx, y + dy);
                match self.params.distance {
                    DistanceForm::Inverse => xi_j.max(0.5).powf(-beta),
                    DistanceForm::Detour => {
                        let detour = (step_len(d) + xi_j - xi_i).max(0.0);
                        (-beta * detour / DETOUR_SIGMA).exp()
                    }
                }
            };
        }
    }

    fn next_stamp(&mut self) {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.mark.fill(0);
            self.stamp = 1;
        }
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

struct Walk {
    reached: bool,
    escaped: bool,
    cancelled: bool,
    steps: usize,
}
