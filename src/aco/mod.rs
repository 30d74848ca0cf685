//! The ant colony planner: SACO and SACOdm as one engine (paper §3–4).
//!
//! Pheromone lives on the nodes (§4.1). An ant at node `i` chooses among the feasible 8-neighbours
//! `j` in the configuration space with probability ∝ `τ_j^α · η_ij` (eq. 7 / eq. 10; `η` is the
//! distance influence, see [`DistanceForm`]), skipping the nodes its memory γ holds as obstacles;
//! in a dead end it steps back to its predecessor; revisiting a node of its route erases the loop.
//! After every epoch the pheromone evaporates (eq. 8) and each ant that reached the target
//! deposits `Q · ξ0 / f` on its route (eq. 9), `f` the route's fuzzy cost. A run stops after the
//! last epoch, when a route costs less than ε, or when all ants follow the same route (§3 step 7).
//!
//! ```
//! use acotc::{aco, map::GridMap};
//! use rand::SeedableRng;
//! let map = GridMap::new(50, 50).unwrap();
//! let params = aco::Preset::Exp2.params();
//! let mut rng = rand_pcg::Pcg64::seed_from_u64(1);
//! let result = aco::run(&map, &params, &mut rng, &mut ()).unwrap();
//! assert_eq!(result.path.first(), Some(&(2, 2)));
//! assert_eq!(result.path.last(), Some(&(48, 48)));
//! ```

mod colony;
mod local;
mod params;
mod scratch;
mod state;
mod update;
mod walk;

pub use params::{
    ABLATION_SMOOTH_WINDOW, Algorithm, CONVERGED_SHARE, Convergence, DETOUR_SIGMA, DistanceForm, HELPER_NAMES,
    MAX_ESCAPE_SCALE, MAX_LOCAL_SEARCH, MAX_PERSISTENCE, MAX_SMOOTH_WINDOW, MIN_PATIENCE, Objective, PURE_ACS_Q0,
    PURE_ACS_TAU0, PURE_ANTS, PURE_BETA, PURE_EPOCHS, PURE_ESCAPE_SCALE, PURE_MMAS_RESTART, PURE_PERSISTENCE, Params,
    Preset, RECOMMENDED_CORRIDOR, RECOMMENDED_PERSISTENCE,
};
pub use state::{Colony, TAU_FLOOR};

use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::fuzzy::CostParts;
use crate::map::{Cell, GridMap};

/// Errors from planning.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// A parameter has a value that is not allowed.
    #[error("bad parameter {0}")]
    BadParams(String),
    /// The robot cannot stand on the start cell.
    #[error("start ({},{}) is blocked: {why}", cell.0, cell.1)]
    StartBlocked {
        /// The start cell.
        cell: Cell,
        /// Why it is blocked.
        why: String,
    },
    /// The robot cannot stand on the target cell.
    #[error("target ({},{}) is blocked: {why}", cell.0, cell.1)]
    TargetBlocked {
        /// The target cell.
        cell: Cell,
        /// Why it is blocked.
        why: String,
    },
    /// No route exists between start and target for this robot.
    #[error("no route exists from ({},{}) to ({},{}) for this robot size", start.0, start.1, target.0, target.1)]
    Unreachable {
        /// The start cell.
        start: Cell,
        /// The target cell.
        target: Cell,
    },
    /// Every ant ran out of steps before reaching the target.
    #[error("no ant reached the target: all {ants} ants ran out of their budget of {steps} steps")]
    BudgetExhausted {
        /// How many ant walks failed.
        ants: usize,
        /// The step budget of each.
        steps: usize,
    },
    /// The run was cancelled before any route was found.
    #[error("cancelled before any route was found")]
    Cancelled,
}

/// What an observer tells the run after an epoch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    /// Go on.
    Continue,
    /// Stop after this epoch, keeping the best route so far.
    Stop,
}

/// Watches a run: progress after every epoch, cancellation during long walks.
pub trait Observer {
    /// Called after every epoch; return [`Control::Stop`] to end the run there.
    fn epoch(&mut self, record: &EpochRecord) -> Control {
        let _ = record;
        Control::Continue
    }
    /// Polled every few thousand ant steps; `true` abandons the current epoch.
    fn cancelled(&self) -> bool {
        false
    }
    /// Called after every epoch's pheromone update (before [`Observer::epoch`]) with the field
    /// per cell, row-major, for live heat maps; copy what you need.
    fn pheromone(&mut self, epoch: usize, tau: &[f64]) {
        let _ = (epoch, tau);
    }
}

/// The observer that watches nothing.
impl Observer for () {}

/// Why a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The maximum number of epochs ran (criterion a).
    MaxEpochs,
    /// A route cost less than the acceptable cost ε (criterion b).
    Acceptable,
    /// The pheromone converged ([`Convergence::Pheromone`]): every ant of the epoch followed the
    /// best route so far and a fresh ant would repeat it with probability ≥ [`CONVERGED_SHARE`];
    /// for MMAS, after a restart that found nothing better.
    Converged,
    /// All ants of one epoch followed the same route ([`Convergence::SameRoute`], the paper's
    /// criterion c); for MMAS, after a restart that found nothing better.
    SameRoute,
    /// The best route did not improve for the patience ([`Params::patience`]; not in the paper).
    Stalled,
    /// The observer asked to stop.
    Observer,
    /// The observer cancelled mid-epoch.
    Cancelled,
}

impl StopReason {
    /// Why the run ended, in words (the CLI's text output, the window's status).
    pub fn describe(self) -> &'static str {
        match self {
            StopReason::MaxEpochs => "the last epoch ran",
            StopReason::Acceptable => "a route cost less than ε",
            StopReason::Converged => "the pheromone converged (all ants on the best route, a new ant would repeat it)",
            StopReason::SameRoute => "all ants of the epoch followed the same route",
            StopReason::Stalled => "the best route stopped improving (patience)",
            StopReason::Observer => "stopped by the caller",
            StopReason::Cancelled => "cancelled",
        }
    }
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.describe())
    }
}

/// One ant's walk in one epoch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AntRecord {
    /// Its loop-free route, when it reached the target and routes are kept.
    pub path: Option<Vec<Cell>>,
    /// Its route's cost, when it reached the target.
    pub cost: Option<CostParts>,
    /// How many steps it walked (loops included).
    pub steps: usize,
    /// Whether it used up half its step budget and finished by the stagnation escape.
    pub escaped: bool,
}

/// One epoch of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpochRecord {
    /// 0-based epoch number.
    pub epoch: usize,
    /// The cheapest route of this epoch.
    pub best_cost: Option<f64>,
    /// The mean cost of this epoch's routes.
    pub mean_cost: Option<f64>,
    /// The cheapest route so far.
    pub best_so_far: Option<f64>,
    /// How many ants reached the target.
    pub reached: usize,
    /// Every ant of the epoch.
    pub ants: Vec<AntRecord>,
}

/// The outcome of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// The best route, start and target included.
    pub path: Vec<Cell>,
    /// Its length, Effort, fuzzy weight and cost.
    pub cost: CostParts,
    /// Where the ants started.
    pub start: Cell,
    /// The target.
    pub target: Cell,
    /// Epochs run.
    pub epochs_run: usize,
    /// The epoch (0-based) that found the best route.
    pub best_epoch: usize,
    /// Why the run ended.
    pub stop: StopReason,
    /// Ant steps walked in all.
    pub total_steps: u64,
    /// Ant walks that finished by the stagnation escape (see [`Params::max_steps`]).
    pub escapes: usize,
    /// MMAS pheromone re-initialisations (0 for the other algorithms).
    #[serde(default)]
    pub restarts: usize,
    /// What the helpers (route rewrites and region searches, not the ants) did in this run; all
    /// zero for a pure colony ([`Params::is_pure`]).
    #[serde(default)]
    pub helper_calls: HelperCalls,
    /// Every epoch.
    pub history: Vec<EpochRecord>,
}

/// How often a run called each kind of helper: the work done on routes after the ants walked them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct HelperCalls {
    /// Exact searches over a region of the map: the corridor search's and the relinking's
    /// shortest-route and best-cost searches.
    pub region_searches: u64,
    /// Passes of the octile shortcut or the equal-length straightening over a route.
    pub route_rewrites: u64,
}

/// Plans on `map` from its start to its target with a fresh colony.
///
/// - `map`: the grid, with start, target and robot radius.
/// - `params`: the colony's parameters.
/// - `rng`: the caller's generator (a seeded one makes the run reproducible).
/// - `observer`: progress and cancellation (`&mut ()` for none).
///
/// # Errors
/// See [`Colony::run`].
pub fn run<R: Rng + ?Sized, O: Observer + ?Sized>(
    map: &GridMap,
    params: &Params,
    rng: &mut R,
    observer: &mut O,
) -> Result<RunResult, PlanError> {
    Colony::new(map, params)?.run(map.start(), rng, observer)
}

impl crate::error::Kind for PlanError {
    /// Bad parameters are bad input; a blocked end, an unreachable target or an exhausted step
    /// budget mean no route; a cancel is a cancel. A start or target off the map is bad input, but
    /// front ends check that before planning ([`crate::map::GridMap::check_on_map`]), so a blocked
    /// end here is one the robot cannot stand on.
    fn kind(&self) -> crate::error::ErrorKind {
        use crate::error::ErrorKind;
        match self {
            PlanError::BadParams(_) => ErrorKind::BadInput,
            PlanError::StartBlocked { .. }
            | PlanError::TargetBlocked { .. }
            | PlanError::Unreachable { .. }
            | PlanError::BudgetExhausted { .. } => ErrorKind::NoRoute,
            PlanError::Cancelled => ErrorKind::Cancelled,
        }
    }
}
