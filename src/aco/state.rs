//! The colony's state: the map and its configuration space, the pheromone field, the distance
//! influence, the walk and search buffers, and what changes them outside a run (obstacles added
//! or removed, pheromone reset). The epoch loop is in `colony.rs`, the walk in `walk.rs`, the
//! route helpers in `local.rs`, the pheromone updates in `update.rs`.

use super::scratch::Scratch;
use super::{Params, PlanError};
use crate::fuzzy::{CostParts, PathCost};
use crate::map::{CSpace, Cell, DIRS, GridMap};

/// Lowest pheromone a node keeps, so that `τ^α` never underflows to zero on long runs.
pub const TAU_FLOOR: f64 = 1e-12;

/// A colony on one map: the configuration space, the pheromone field and the walk buffers.
///
/// The pheromone field survives between [`Colony::run`] calls, so a replan after
/// [`Colony::add_obstacles`] starts warm from what earlier epochs learned (§4.4).
#[derive(Clone, Debug)]
pub struct Colony {
    pub(super) map: GridMap,
    pub(super) cs: CSpace,
    pub(super) params: Params,
    pub(super) cost: PathCost,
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
    pub(super) scratch: Scratch,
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
            scratch: Scratch::default(),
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
    pub(super) fn refresh_heuristic(&mut self, target: Cell, beta: f64) {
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
    pub(super) fn swap_heuristic(&mut self) {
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
