//! Colony parameters, the two algorithms, the distance influence and the paper's presets.

use serde::{Deserialize, Serialize};

use super::PlanError;

/// Which algorithm runs. SACO is SACOdm with β = 0 and γ = 0, exactly as the paper says.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Algorithm {
    /// Simple ACO (§3): pheromone only.
    Saco,
    /// SACOdm (§4): pheromone, distance influence β and memory γ.
    Sacodm,
    /// MAX–MIN Ant System (Stützle & Hoos 2000) on SACOdm's walk: only the iteration-best or
    /// best-so-far ant deposits, τ is bounded to [τmin, τmax], re-initialised on stagnation.
    /// The default (see [`Params::recommended`]).
    #[default]
    Mmas,
    /// Ant Colony System (Dorigo & Gambardella 1997) on SACOdm's walk: pseudo-random-proportional
    /// rule with q0, local pheromone update while walking, global update by the best-so-far ant.
    Acs,
}

impl Algorithm {
    /// Every algorithm, in the order the CLI and the window list them.
    pub const ALL: [Algorithm; 4] = [Algorithm::Saco, Algorithm::Sacodm, Algorithm::Mmas, Algorithm::Acs];

    /// The lowercase name used by the CLI and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Saco => "saco",
            Algorithm::Sacodm => "sacodm",
            Algorithm::Mmas => "mmas",
            Algorithm::Acs => "acs",
        }
    }

    /// The name as the paper and the literature write it (for tables and legends).
    pub fn label(self) -> &'static str {
        match self {
            Algorithm::Saco => "SACO",
            Algorithm::Sacodm => "SACOdm",
            Algorithm::Mmas => "MMAS",
            Algorithm::Acs => "ACS",
        }
    }

    /// One line on what the algorithm does (tool tips, `--help`).
    pub fn describe(self) -> &'static str {
        match self {
            Algorithm::Saco => "Simple ACO: pheromone only (β = γ = 0)",
            Algorithm::Sacodm => "SACO with distance influence β and memory γ",
            Algorithm::Mmas => "MAX–MIN Ant System: best-only deposit, bounded pheromone, restarts",
            Algorithm::Acs => "Ant Colony System: greedy choice with probability q0, local and global updates",
        }
    }
}

/// Parses the lowercase names of [`Algorithm::name`].
impl std::str::FromStr for Algorithm {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        by_name(s, &Algorithm::ALL, Algorithm::name, "algorithm")
    }
}

/// The item of `all` whose `name` is `s` (any case); else an error naming `what` and the choices.
fn by_name<T: Copy>(s: &str, all: &[T], name: fn(T) -> &'static str, what: &str) -> Result<T, String> {
    all.iter().copied().find(|&x| name(x).eq_ignore_ascii_case(s.trim())).ok_or_else(|| {
        let names: Vec<_> = all.iter().map(|&x| name(x)).collect();
        format!("unknown {what} '{s}' (choose one of {})", names.join(", "))
    })
}

impl std::fmt::Display for Algorithm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// How the distance ξ to the target weighs a candidate node in the transition rule (eq. 10).
///
/// Eq. (10) as printed puts ξ^β only in the denominator, so its probabilities do not sum to 1.
/// Both forms below are normalised over the feasible candidates `j` of the current node `i`:
/// `p_ij = τ_j^α · η_ij / Σ_l τ_l^α · η_il`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DistanceForm {
    /// The standard reading: `η_ij = ξ_j^−β`, `ξ_j` the Euclidean distance from candidate `j` to the
    /// target (taken as at least half a cell, so the target itself has a finite weight).
    Inverse,
    /// The detour form: `η_ij = exp(−β · e_ij / σ)` with `e_ij = d_ij + ξ_j − ξ_i ≥ 0` the detour
    /// that stepping to `j` adds to the straight line to the target, in units of σ = 0.05 cell.
    /// Scale-free (the same β means the same bias on any map size and at any distance), and
    /// strong enough at β = 1 to reproduce the paper's Experiment 2. See `docs/ENGINE.md`.
    #[default]
    Detour,
}

impl DistanceForm {
    /// Both forms.
    pub const ALL: [DistanceForm; 2] = [DistanceForm::Inverse, DistanceForm::Detour];
    /// The lowercase name used by the CLI and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            DistanceForm::Inverse => "inverse",
            DistanceForm::Detour => "detour",
        }
    }
}

/// Parses the lowercase names of [`DistanceForm::name`].
impl std::str::FromStr for DistanceForm {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        by_name(s, &DistanceForm::ALL, DistanceForm::name, "distance form")
    }
}

/// The detour unit σ of [`DistanceForm::Detour`], in cells.
pub const DETOUR_SIGMA: f64 = 0.05;

/// Which route the colony calls better: the one the best-so-far, the iteration-best and the
/// relinking keep (every ant still deposits by its fuzzy cost, eq. 9).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// The paper: the lower fuzzy cost (length + the FIS weight of Effort and Distance). A route
    /// with fewer turns can beat a shorter one.
    #[default]
    Fuzzy,
    /// The shorter route; between routes of the same length (within 10⁻⁹ cells), the lower fuzzy
    /// cost — the paper's Fig. 8 case, two routes of equal length and different effort. With a
    /// clearance weight, "length" is the length plus the clearance term.
    Length,
}

impl Objective {
    /// Both objectives.
    pub const ALL: [Objective; 2] = [Objective::Fuzzy, Objective::Length];

    /// The name the CLI and the parameter files use.
    pub fn name(self) -> &'static str {
        match self {
            Objective::Fuzzy => "fuzzy",
            Objective::Length => "length",
        }
    }

    /// How `a` compares with `b` (`Less`: `a` is better).
    pub fn compare(self, a: &crate::fuzzy::CostParts, b: &crate::fuzzy::CostParts) -> std::cmp::Ordering {
        let by_cost = a.cost.total_cmp(&b.cost);
        match self {
            Objective::Fuzzy => by_cost,
            Objective::Length => {
                let (la, lb) = (a.length + a.clearance, b.length + b.clearance);
                if (la - lb).abs() <= 1e-9 { by_cost } else { la.total_cmp(&lb) }
            }
        }
    }

    /// Whether `a` is strictly better than `b`.
    pub fn better(self, a: &crate::fuzzy::CostParts, b: &crate::fuzzy::CostParts) -> bool {
        self.compare(a, b) == std::cmp::Ordering::Less
    }
}

/// Parses `fuzzy` / `length`.
impl std::str::FromStr for Objective {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        by_name(s, &Objective::ALL, Objective::name, "objective")
    }
}

/// When "all ants followed the same route" (§3 step 7, criterion c) may end a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Convergence {
    /// The paper's literal criterion: all ants of one epoch followed the same route. With a sharp
    /// distance influence that can hold after the first epoch, before any pheromone was laid.
    SameRoute,
    /// The pheromone has converged: all ants of the epoch followed the best route so far *and*
    /// a fresh ant would follow it again with probability ≥ [`CONVERGED_SHARE`] under the current
    /// pheromone and distance influence (the product of its step probabilities). MMAS restarts
    /// the pheromone the first time this holds and stops only when a restart found nothing better.
    #[default]
    Pheromone,
}

/// Parses `same-route` / `pheromone` (underscores accepted).
impl std::str::FromStr for Convergence {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().replace('_', "-").to_ascii_lowercase().as_str() {
            "same-route" => Ok(Convergence::SameRoute),
            "pheromone" => Ok(Convergence::Pheromone),
            _ => Err(format!("unknown convergence rule '{s}' (choose same-route or pheromone)")),
        }
    }
}

/// The probability with which a fresh ant must repeat the best route for
/// [`Convergence::Pheromone`] to hold.
pub const CONVERGED_SHARE: f64 = 0.5;

/// Every parameter of a colony run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Params {
    /// SACO or SACOdm; SACO ignores `beta` and `gamma` (uses 0 for both).
    pub algorithm: Algorithm,
    /// Ants per epoch (≥ 1).
    pub ants: usize,
    /// Maximum number of epochs (stop criterion a, ≥ 1).
    pub epochs: usize,
    /// Initial pheromone τ0 on every node (> 0).
    pub tau0: f64,
    /// Evaporation rate ρ in [0, 1] (eq. 8).
    pub rho: f64,
    /// Pheromone gain α ≥ 0 (eq. 7).
    pub alpha: f64,
    /// Distance influence β ≥ 0 (eq. 10).
    pub beta: f64,
    /// Memory γ: how many visited nodes an ant keeps marked as obstacles (0 = none).
    pub gamma: usize,
    /// Deposit constant Q: an ant whose route costs `f` adds `Q · ξ0 / f` to each node of it
    /// (eq. 9; ξ0 is the straight-line distance start–target, so the deposit is scale-free).
    pub deposit: f64,
    /// Which form of the distance influence.
    pub distance: DistanceForm,
    /// STA tuning factor k in [0, 1] for the fuzzy route cost.
    pub k: f64,
    /// Stop criterion b: stop as soon as a route costs less than this.
    pub acceptable_cost: Option<f64>,
    /// Stop criterion c: stop when all ants (at least two) followed the same route in an epoch.
    pub stop_when_converged: bool,
    /// Step budget per ant; 0 chooses `max(10 000, 100 × free cells)`. An ant that has used half
    /// of it without reaching the target finishes as a depth-first search (stagnation escape:
    /// visited nodes stay marked, dead ends step back); an ant over budget fails.
    pub max_steps: usize,
    /// Steps after which a walk that has not reached the target continues as a depth-first search
    /// (the stagnation escape). 0 chooses: with a distance influence (β > 0),
    /// [`Params::escape_scale`] × (W + H) steps, since a goal-directed ant that has not arrived by
    /// then is trapped in a pocket; without one (SACO's random walk), half the step budget.
    pub escape_after: usize,
    /// With `escape_after` = 0 and β > 0: the escape comes after `escape_scale × (W + H)` steps
    /// (20 in the paper's presets; 4 in the recommended settings, measured faster at the same or better
    /// route quality: docs/BENCHMARKS.md). At least 1.
    pub escape_scale: usize,
    /// Keep every ant's route in the per-epoch history (for replay and animation).
    pub keep_routes: bool,
    /// The paper's proposal (§6): the distance influence shrinks over the epochs,
    /// `β_e = β · (1 − beta_decay)^e` for epoch `e` (0-based), so the first epochs are fast and
    /// goal-directed and later ones follow the pheromone. In [0, 1); 0 keeps β constant.
    pub beta_decay: f64,
    /// ACS only: probability q0 of the greedy choice (the best `τ^α · η` move) at each step, in [0, 1].
    pub q0: f64,
    /// ACS only: local evaporation ξ while walking, `τ_j ← (1 − ξ) τ_j + ξ τ0`, in [0, 1].
    pub local_rho: f64,
    /// MMAS only: the probability p_best that an ant at τ_max everywhere on the best route
    /// rebuilds it; sets τ_min (Stützle & Hoos 2000, eq. 11). In (0, 1).
    pub p_best: f64,
    /// MMAS only: re-initialise the pheromone to τ_max after this many epochs without a better
    /// route (0 = only when the pheromone converged).
    pub restart_after: usize,
    /// Local search on every route that reached the target (not in the paper): the shortest
    /// route inside a corridor of this radius (Chebyshev, in cells) around it replaces it, repeated
    /// while it improves. The colony still chooses which way round each obstacle the route goes;
    /// the local search only straightens it. 0 = off (the paper's presets).
    pub local_search: usize,
    /// Path relinking after every epoch (not in the paper): the shortest route inside the union
    /// of the corridors (radius [`Params::local_search`], at least 1) around every route the
    /// epoch's ants walked and the best route so far replaces the epoch's best route when it
    /// costs less. It combines what different ants found where their routes cross; it never
    /// leaves the cells the colony walked near. Off in the paper's presets.
    pub relink: bool,
    /// Every second ant (the 2nd, 4th, …) walks backwards, from the target to the start, guided
    /// towards the start (not in the paper). Pheromone lies on nodes, so both directions learn
    /// from one field; a backward ant makes different first choices, which finds the other way
    /// round a trap that every forward ant enters. Off in the paper's presets.
    pub bidirectional: bool,
    /// Stop criterion d (not in the paper): end the run when the best route has not improved for
    /// `patience × epochs` epochs (rounded up, at least [`MIN_PATIENCE`]), so a run whose route
    /// is settled does not walk its whole budget, while a larger budget still waits longer.
    /// In [0, 1]; 0 = off (the paper's presets).
    pub patience: f64,
    /// Heading persistence (a pure mechanism, not in the paper): a move that turns `t` eighths of a
    /// circle from the ant's last move weighs `exp(−persistence · t)` more lightly, so an ant keeps
    /// its heading unless the pheromone or the target says otherwise (fewer turns, and straight
    /// runs where the map has room). It uses only the ant's own last move. ≥ 0; 0 = off (the
    /// paper's presets).
    pub persistence: f64,
    /// Which route is better ([`Objective`]): the fuzzy cost (the paper) or the length first.
    pub objective: Objective,
    /// When criterion c may end a run (see [`Convergence`]).
    pub convergence: Convergence,
    /// Shorten every ant's route before it is judged (not in the paper): a stretch of the route
    /// is replaced by a straight-and-diagonal one between the same two nodes when that is free
    /// and shorter. Off in the paper's presets.
    pub smooth: bool,
    /// How far ahead (in route nodes) [`Params::smooth`] looks for a shorter stretch (at least 2).
    /// 48 by default; the ablation's straightening row uses [`ABLATION_SMOOTH_WINDOW`].
    pub smooth_window: usize,
    /// Weight of the clearance term (not in the paper): a route cell near an obstacle costs
    /// `clearance` × [`crate::map::ClearanceLayer::penalty`] more, like nav2's inflation layer.
    /// 0 (the default and every preset) leaves every result as it was.
    pub clearance: f64,
}

/// The recommended settings when no preset is chosen: [`Params::recommended`] for MMAS.
impl Default for Params {
    fn default() -> Self {
        Params::recommended(Algorithm::Mmas)
    }
}

impl Params {
    /// The recommended settings of each algorithm (what the window's Run and the CLI without a
    /// preset use; `compare` runs each algorithm with its own). All share the colony of the
    /// paper's Experiment 3 (15 epochs, α 2, γ 7) with 4 ants, two of them walking backwards, the
    /// corridor local search (radius 6, which makes the octile shortcut redundant: off), path
    /// relinking (which, with the paper's objective, also takes the best-cost route among the
    /// cells near the routes walked: [`crate::pareto::best_cost_in`]), heading persistence 1 (the
    /// pure colonies' walk mechanism: [`Params::persistence`]), a patience of a third of the
    /// epochs, the paper's objective (the fuzzy cost) and the pheromone convergence rule, so that
    /// a comparison is about the colonies; they differ where the literature does:
    /// - SACO: β = 0 (pheromone only), ρ 0.2, every ant deposits (the paper's eq. 9).
    /// - SACOdm: a soft distance influence, β 0.2 (detour form), ρ 0.2, every ant deposits.
    /// - MMAS: as SACOdm, but best-only deposit, τ ∈ [τmin, τmax] with p_best 0.05, restarts.
    /// - ACS: as SACOdm with q0 0.9, local ξ 0.1 and global ρ 0.1 on the best-so-far route.
    ///
    /// Measured in docs/BENCHMARKS.md ("The colony learns").
    pub fn recommended(algorithm: Algorithm) -> Params {
        let base = Params {
            algorithm,
            ants: 4,
            beta: 0.2,
            smooth: false,
            local_search: RECOMMENDED_CORRIDOR,
            relink: true,
            bidirectional: true,
            patience: 1.0 / 3.0,
            objective: Objective::Fuzzy,
            convergence: Convergence::Pheromone,
            escape_scale: 4,
            persistence: RECOMMENDED_PERSISTENCE,
            ..Preset::Exp3b.params()
        };
        match algorithm {
            Algorithm::Saco => Params { beta: 0.0, ..base },
            Algorithm::Sacodm | Algorithm::Mmas => base,
            Algorithm::Acs => Params { rho: 0.1, q0: 0.9, local_rho: 0.1, ..base },
        }
    }

    /// The recommended settings for a route a robot drives (`acotc navigate`): as
    /// [`Params::recommended`], with a narrower corridor (radius 2), the octile shortcut and the
    /// paper's escape scale (20), no heading persistence, and the length-first objective (a robot drives the shortest
    /// route; the drift measurements were made with it). Such routes lie less tightly against
    /// obstacle corners; with the simulated Boe-Bot under odometry drift they reached the target
    /// more often and touched nothing (docs/BENCHMARKS.md, "Mode II under drift": 75 % against
    /// 55 % at noise 0.05, 0 against 8 collisions in 20 runs).
    pub fn recommended_for_robot(algorithm: Algorithm) -> Params {
        Params {
            local_search: 2,
            smooth: true,
            escape_scale: 20,
            objective: Objective::Length,
            persistence: 0.0,
            ..Params::recommended(algorithm)
        }
    }

    /// The recommended settings of a **pure** colony: the ants alone — the variant's own
    /// construction and pheromone update with the walk's own mechanisms (memory, loop erasure,
    /// dead-end steps back, the stagnation escape, MMAS's bounds and restarts), and no helper: no
    /// shortcut or straightening, no corridor search, no relinking, no backward ants. The budget
    /// and the walk's settings were chosen by measurement (docs/BENCHMARKS.md, "Pure colonies").
    ///
    /// Against the recommended (hybrid) settings the ants walk with a much softer distance
    /// influence (β 0.05 instead of 0.2: a sharp pull to the target traps goal-directed ants in
    /// every pocket of a maze) and keep their heading (persistence 1), and the colony is larger
    /// (10 ants × 30 epochs), since nothing repairs its routes. ACS chooses greedily less often
    /// (q0 0.6): with a soft distance influence its greedy branch only follows the pheromone; and
    /// its τ0 is small (0.005, as ACS's τ0 = 1 / (n · L) is), since its local update pulls every
    /// walked node back to τ0 and its global update moves the best route towards a deposit
    /// `Q · ξ0 / f` ≤ 1 — with the paper's τ0 0.5 a trail hardly differs from untrodden ground.
    /// The stagnation escape comes as late as in the paper's presets (after 20 (W + H) steps, not 4):
    /// its depth-first routes wind, and a colony that learns from them learns detours.
    /// MMAS re-initialises its pheromone after 15 epochs without a better route (a colony that
    /// settled on a detour, as on the 16×16 map of a published Ant System, starts again).
    pub fn pure(algorithm: Algorithm) -> Params {
        let base = Params {
            ants: PURE_ANTS,
            epochs: PURE_EPOCHS,
            beta: PURE_BETA,
            persistence: PURE_PERSISTENCE,
            escape_scale: PURE_ESCAPE_SCALE,
            ..Params::recommended(algorithm).without_helpers()
        };
        match algorithm {
            Algorithm::Saco => Params { beta: 0.0, ..base },
            Algorithm::Sacodm => base,
            Algorithm::Mmas => Params { restart_after: PURE_MMAS_RESTART, ..base },
            Algorithm::Acs => Params { q0: PURE_ACS_Q0, tau0: PURE_ACS_TAU0, ..base },
        }
    }

    /// These settings with every helper switched off (see [`Params::pure`]).
    pub fn without_helpers(self) -> Params {
        Params { smooth: false, local_search: 0, relink: false, bidirectional: false, ..self }
    }

    /// Whether no helper is on: the routes are the ants' own.
    pub fn is_pure(&self) -> bool {
        self.helpers().is_empty()
    }

    /// The helpers that are on, in the order of [`Params::ablation`]: what the colony does to
    /// routes beyond the ants' walks.
    pub fn helpers(&self) -> Vec<&'static str> {
        let mut on = Vec::new();
        if self.smooth {
            on.push(HELPER_NAMES[0]);
        }
        if self.local_search > 0 {
            on.push(HELPER_NAMES[1]);
        }
        if self.relink {
            on.push(HELPER_NAMES[2]);
        }
        if self.bidirectional {
            on.push(HELPER_NAMES[3]);
        }
        on
    }

    /// The colony's name with its helpers: "MMAS (pure)" or "MMAS + corridor search +
    /// relinking + backward ants", so a hybrid is never shown as the colony alone.
    pub fn label(&self) -> String {
        let helpers = self.helpers();
        if helpers.is_empty() {
            format!("{} (pure)", self.algorithm.label())
        } else {
            format!("{} + {}", self.algorithm.label(), helpers.join(" + "))
        }
    }

    /// The ablation ladder of `base` (its budget, walk and update kept): the ants alone, then one
    /// helper added per row — a straightening that looks [`ABLATION_SMOOTH_WINDOW`] steps ahead,
    /// the corridor search (radius [`RECOMMENDED_CORRIDOR`]), path relinking, backward ants — so
    /// the last row is `base` with every helper of the recommended settings. Each row is named by
    /// what it adds.
    pub fn ablation(base: &Params) -> Vec<(&'static str, Params)> {
        let alone = base.clone().without_helpers();
        let straight = Params { smooth: true, smooth_window: ABLATION_SMOOTH_WINDOW, ..alone.clone() };
        // The corridor search makes the straightening redundant (the recommended settings drop it).
        let corridor = Params { smooth: false, local_search: RECOMMENDED_CORRIDOR, ..alone.clone() };
        let relink = Params { relink: true, ..corridor.clone() };
        let backward = Params { bidirectional: true, ..relink.clone() };
        vec![
            ("ants alone", alone),
            ("+ straightening", straight),
            ("+ corridor search", corridor),
            ("+ relinking", relink),
            ("+ backward ants", backward),
        ]
    }

    /// β as used: 0 for SACO.
    pub fn effective_beta(&self) -> f64 {
        match self.algorithm {
            Algorithm::Saco => 0.0,
            Algorithm::Sacodm | Algorithm::Mmas | Algorithm::Acs => self.beta,
        }
    }

    /// γ as used: 0 for SACO.
    pub fn effective_gamma(&self) -> usize {
        match self.algorithm {
            Algorithm::Saco => 0,
            Algorithm::Sacodm | Algorithm::Mmas | Algorithm::Acs => self.gamma,
        }
    }

    /// Checks every value.
    ///
    /// # Errors
    /// [`PlanError::BadParams`] naming the first bad parameter and its value.
    pub fn validate(&self) -> Result<(), PlanError> {
        let bad = |name: &str, v: String, want: &str| Err(PlanError::BadParams(format!("{name} = {v}: {want}")));
        let finite = |x: f64| x.is_finite();
        if self.ants == 0 {
            return bad("ants", self.ants.to_string(), "need at least one ant");
        }
        if self.epochs == 0 {
            return bad("epochs", self.epochs.to_string(), "need at least one epoch");
        }
        if !(finite(self.tau0) && self.tau0 > 0.0) {
            return bad("tau0", self.tau0.to_string(), "must be a number > 0");
        }
        if !(0.0..=1.0).contains(&self.rho) {
            return bad("rho", self.rho.to_string(), "must lie in [0, 1]");
        }
        if !(finite(self.alpha) && self.alpha >= 0.0) {
            return bad("alpha", self.alpha.to_string(), "must be a number ≥ 0");
        }
        if !(finite(self.beta) && self.beta >= 0.0) {
            return bad("beta", self.beta.to_string(), "must be a number ≥ 0");
        }
        if !(finite(self.deposit) && self.deposit >= 0.0) {
            return bad("deposit", self.deposit.to_string(), "must be a number ≥ 0");
        }
        if !(0.0..=1.0).contains(&self.k) {
            return bad("k", self.k.to_string(), "must lie in [0, 1]");
        }
        if let Some(e) = self.acceptable_cost
            && e.is_nan()
        {
            return bad("acceptable_cost", e.to_string(), "must be a number");
        }
        if !(1..=MAX_ESCAPE_SCALE).contains(&self.escape_scale) {
            return bad("escape_scale", self.escape_scale.to_string(), &format!("must lie in [1, {MAX_ESCAPE_SCALE}]"));
        }
        if !(0.0..1.0).contains(&self.beta_decay) {
            return bad("beta_decay", self.beta_decay.to_string(), "must lie in [0, 1)");
        }
        if !(0.0..=1.0).contains(&self.q0) {
            return bad("q0", self.q0.to_string(), "must lie in [0, 1]");
        }
        if !(0.0..=1.0).contains(&self.local_rho) {
            return bad("local_rho", self.local_rho.to_string(), "must lie in [0, 1]");
        }
        if !(self.p_best > 0.0 && self.p_best < 1.0) {
            return bad("p_best", self.p_best.to_string(), "must lie in (0, 1)");
        }
        if !(0.0..=1.0).contains(&self.patience) {
            return bad("patience", self.patience.to_string(), "must lie in [0, 1]");
        }
        if !(finite(self.clearance) && self.clearance >= 0.0) {
            return bad("clearance", self.clearance.to_string(), "must be a number ≥ 0");
        }
        if !(finite(self.persistence) && (0.0..=MAX_PERSISTENCE).contains(&self.persistence)) {
            return bad("persistence", self.persistence.to_string(), &format!("must lie in [0, {MAX_PERSISTENCE}]"));
        }
        if !(2..=MAX_SMOOTH_WINDOW).contains(&self.smooth_window) {
            return bad(
                "smooth_window",
                self.smooth_window.to_string(),
                &format!("must lie in [2, {MAX_SMOOTH_WINDOW}]"),
            );
        }
        if self.local_search > MAX_LOCAL_SEARCH {
            return bad("local_search", self.local_search.to_string(), &format!("must lie in [0, {MAX_LOCAL_SEARCH}]"));
        }
        Ok(())
    }
}

/// The largest [`Params::escape_scale`].
pub const MAX_ESCAPE_SCALE: usize = 1000;

/// The fewest epochs without a better route after which [`Params::patience`] ends a run.
pub const MIN_PATIENCE: usize = 3;

/// Ants per epoch of [`Params::pure`].
pub const PURE_ANTS: usize = 10;
/// Epochs of [`Params::pure`].
pub const PURE_EPOCHS: usize = 30;
/// The distance influence β of [`Params::pure`] (detour form).
pub const PURE_BETA: f64 = 0.05;
/// The heading persistence of [`Params::pure`].
pub const PURE_PERSISTENCE: f64 = 1.0;
/// The escape scale of [`Params::pure`] (the paper's presets' 20).
pub const PURE_ESCAPE_SCALE: usize = 20;
/// MMAS's restart patience in [`Params::pure`] (epochs without a better route).
pub const PURE_MMAS_RESTART: usize = 15;
/// ACS's initial (and local-update) pheromone τ0 in [`Params::pure`].
pub const PURE_ACS_TAU0: f64 = 0.005;
/// ACS's greedy probability q0 in [`Params::pure`].
pub const PURE_ACS_Q0: f64 = 0.6;

/// The largest [`Params::persistence`].
pub const MAX_PERSISTENCE: f64 = 10.0;

/// The farthest look-ahead [`Params::smooth_window`] accepts.
pub const MAX_SMOOTH_WINDOW: usize = 1000;

/// How far ahead (in route nodes) the route shortcut looks by default.
pub const SHORTCUT_WINDOW: usize = 48;

/// The look-ahead of the straightening row of [`Params::ablation`]: a window-bounded
/// straightening that sees no farther than a dozen steps of the route.
pub const ABLATION_SMOOTH_WINDOW: usize = 12;

/// The helpers' names, in the order of [`Params::ablation`].
pub const HELPER_NAMES: [&str; 4] = ["straightening", "corridor search", "relinking", "backward ants"];

/// The heading persistence of the recommended (hybrid) settings: measured by the cost ratio
/// (docs/BENCHMARKS.md, "The paper's objective").
pub const RECOMMENDED_PERSISTENCE: f64 = 1.0;

/// The corridor radius of the recommended settings (chosen by the cost ratio: docs/BENCHMARKS.md).
pub const RECOMMENDED_CORRIDOR: usize = 6;

/// The widest corridor [`Params::local_search`] accepts.
pub const MAX_LOCAL_SEARCH: usize = 16;

/// The paper's experiment settings (§5, Table 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    /// Experiment 1: SACO in free space; 3 ants, 10 epochs, τ0 0.5, ρ 0.2, α 2.
    Exp1,
    /// Experiment 2: SACOdm in free space; as Exp. 1 with β 1, γ 0.
    Exp2,
    /// Experiment 3(a): SACO; 3 ants, 20 epochs, ρ 0.2, α 2.
    Exp3a,
    /// Experiment 3(b): SACOdm; 3 ants, 15 epochs, ρ 0.2, α 2, β 1, γ 7.
    Exp3b,
    /// Experiment 3(c): SACOdm; 3 ants, 5 epochs, ρ 0.5, α 2, β 1, γ 1.
    Exp3c,
}

impl Preset {
    /// All presets, in the paper's order.
    pub const ALL: [Preset; 5] = [Preset::Exp1, Preset::Exp2, Preset::Exp3a, Preset::Exp3b, Preset::Exp3c];

    /// The preset's lowercase name (`exp1`, …, `exp3c`).
    pub fn name(self) -> &'static str {
        match self {
            Preset::Exp1 => "exp1",
            Preset::Exp2 => "exp2",
            Preset::Exp3a => "exp3a",
            Preset::Exp3b => "exp3b",
            Preset::Exp3c => "exp3c",
        }
    }

    /// What the paper ran with this preset (one line, for `--help`, menus and tool tips).
    pub fn describe(self) -> &'static str {
        match self {
            Preset::Exp1 => "Experiment 1: SACO in free space; 3 ants, 10 epochs, τ0 0.5, ρ 0.2, α 2",
            Preset::Exp2 => "Experiment 2: SACOdm in free space; as Exp. 1 with β 1, γ 0",
            Preset::Exp3a => "Experiment 3(a): SACO; 3 ants, 20 epochs, ρ 0.2, α 2",
            Preset::Exp3b => "Experiment 3(b): SACOdm; 3 ants, 15 epochs, ρ 0.2, α 2, β 1, γ 7",
            Preset::Exp3c => "Experiment 3(c): SACOdm; 3 ants, 5 epochs, ρ 0.5, α 2, β 1, γ 1",
        }
    }

    /// The parameters of this experiment; everything the paper does not set has its default.
    pub fn params(self) -> Params {
        let (algorithm, epochs, rho, beta, gamma) = match self {
            Preset::Exp1 => (Algorithm::Saco, 10, 0.2, 0.0, 0),
            Preset::Exp2 => (Algorithm::Sacodm, 10, 0.2, 1.0, 0),
            Preset::Exp3a => (Algorithm::Saco, 20, 0.2, 0.0, 0),
            Preset::Exp3b => (Algorithm::Sacodm, 15, 0.2, 1.0, 7),
            Preset::Exp3c => (Algorithm::Sacodm, 5, 0.5, 1.0, 1),
        };
        Params {
            algorithm,
            ants: 3,
            epochs,
            tau0: 0.5,
            rho,
            alpha: 2.0,
            beta,
            gamma,
            deposit: 1.0,
            distance: DistanceForm::default(),
            k: 0.75,
            acceptable_cost: None,
            stop_when_converged: true,
            max_steps: 0,
            escape_after: 0,
            keep_routes: false,
            smooth: false,
            smooth_window: SHORTCUT_WINDOW,
            beta_decay: 0.0,
            q0: 0.9,
            local_rho: 0.1,
            p_best: 0.05,
            restart_after: 0,
            local_search: 0,
            relink: false,
            bidirectional: false,
            patience: 0.0,
            objective: Objective::Fuzzy,
            convergence: Convergence::SameRoute,
            escape_scale: 20,
            clearance: 0.0,
            persistence: 0.0,
        }
    }
}

/// Parses the lowercase names of [`Preset::name`].
impl std::str::FromStr for Preset {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        by_name(s, &Preset::ALL, Preset::name, "preset")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_match_the_paper() {
        let p = Preset::Exp3b.params();
        assert_eq!(
            (p.algorithm, p.ants, p.epochs, p.rho, p.alpha, p.beta, p.gamma),
            (Algorithm::Sacodm, 3, 15, 0.2, 2.0, 1.0, 7)
        );
        let p = Preset::Exp1.params();
        assert_eq!((p.effective_beta(), p.effective_gamma(), p.tau0), (0.0, 0, 0.5));
        for p in Preset::ALL {
            p.params().validate().expect("presets are valid");
        }
    }

    #[test]
    fn saco_ignores_beta_and_gamma() {
        let mut p = Preset::Exp3b.params();
        p.algorithm = Algorithm::Saco;
        assert_eq!((p.effective_beta(), p.effective_gamma()), (0.0, 0));
    }

    #[test]
    fn bad_values_are_named() {
        let p = Params { rho: 1.5, ..Params::default() };
        assert_eq!(p.validate().expect_err("bad rho").to_string(), "bad parameter rho = 1.5: must lie in [0, 1]");
    }
}
