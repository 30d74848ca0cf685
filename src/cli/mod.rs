//! The command-line interface: a thin shell over the library.
//!
//! Exit codes (see [`exit_code`]): 0 a route was found (or the robot arrived), 1 no route exists,
//! 2 bad input (the message names the file, the line, the option and its accepted range), 3 a
//! robot link failure, 4 the window cannot open, 130 cancelled.

pub mod batch;
pub mod bench_log;
pub mod compare;
pub mod cost;
pub mod exp4;
pub mod figures;
pub mod interop;
pub mod interrupt;
pub mod limits;
pub mod merge;
pub mod navigate;
pub mod pareto;
pub mod replan_bench;
mod run;
pub mod scen_report;
pub mod tune;

use std::io::Write;
use std::path::PathBuf;

use anyhow::anyhow;
use clap::{Args, Parser, Subcommand};
use serde_json::json;

use crate::aco::{self, Algorithm, Convergence, DistanceForm, Objective, Params, PlanError, Preset};
use crate::baseline;
use crate::error::{ErrorKind, Kind};
use crate::experiment::{self, Progress, RunSummary};
use crate::map::{self, CSpace, Cell, GridMap};

/// ACO Test Center: mobile-robot path planning with ant colonies (SACO, SACOdm, MMAS, ACS) and the paper's fuzzy route cost.
#[derive(Debug, Parser)]
#[command(name = "acotc", version, about, long_about = None)]
pub struct Cli {
    /// What to do; without a subcommand the window opens.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Plan one route with an ant colony (SACO, SACOdm, MMAS or ACS; MMAS by default), beside the optimal route.
    Run(RunArgs),
    /// N seeded runs and the statistics the paper reports.
    Experiment(ExperimentArgs),
    /// The exact optimal route under the same moves and robot size: the shortest, or (--objective
    /// fuzzy) the one of least fuzzy cost.
    Optimal(OptimalArgs),
    /// The exact Pareto front of (length, effort), the best fuzzy cost and a bound below every route.
    Pareto(pareto::ParetoArgs),
    /// Check any route (JSON, CSV or standard input) against the map and score it as `run` does.
    Cost(cost::CostArgs),
    /// Time the paper's experiments against the optimal planner on the shipped maps, and the pure colonies' ant steps per second.
    Bench(BenchArgs),
    /// Convert a map between formats, chosen by the file extensions.
    Convert(interop::ConvertArgs),
    /// Run the queries of a Moving AI scenario file.
    Scen(interop::ScenArgs),
    /// Mode II: drive a robot (simulated, serial/Bluetooth SPP or BLE) along the planned route.
    Navigate(navigate::NavigateArgs),
    /// Replanning measured: the colony, D* Lite and A* driving through a world they discover.
    ReplanBench(replan_bench::ReplanBenchArgs),
    /// A simulated Boe-Bot on a pseudo-terminal: prints its device path, then speaks the protocol.
    SimRobot(navigate::SimRobotArgs),
    /// The paper's Experiment 4 on the simulated Boe-Bot: an obstacle appears on the route.
    Exp4(exp4::Exp4Args),
    /// Algorithms side by side: seeded runs of each on one map, beside the optimum.
    Compare(compare::CompareArgs),
    /// Join the JSON outputs of `scen --shard` or `compare --shard` into one summary.
    Merge(merge::MergeArgs),
    /// Search the colony's parameters for the shortest routes on scenario queries within a time budget.
    Tune(tune::TuneArgs),
    /// Write the paper's Figs. 5–12 as PNG files into a folder.
    Figures(figures::FiguresArgs),
}

/// The map and what overrides its start, target, robot size and movement rule.
#[derive(Debug, Args)]
pub struct MapArgs {
    /// Map file: any supported format (.json, .map, .yaml, .pgm, .png, .jpg); see docs/FORMATS.md.
    pub map: PathBuf,
    /// Start cell `X,Y` (x = column, y = row, 0-based from the top-left). Default: the map file's
    /// start; a file without one (.map, .pgm, images) starts at (2,2).
    #[arg(long, value_parser = parse_cell, allow_hyphen_values = true)]
    pub start: Option<Cell>,
    /// Target cell `X,Y`. Default: the map file's target; a file without one (.map, .pgm, images)
    /// ends at (width − 2, height − 2).
    #[arg(long, value_parser = parse_cell, allow_hyphen_values = true)]
    pub target: Option<Cell>,
    /// Robot radius in cells (0 = point robot); at most half the map's diagonal.
    #[arg(long, value_parser = limits::radius, help = limits::RADIUS.help("Robot radius in cells (0 = point robot); at most half the map's diagonal."))]
    pub radius: Option<f64>,
    /// Movement rule: 8 (no corner cutting, the default of a map without one), 8-corner (a diagonal
    /// step needs only its target cell free) or 4 (4-connected); the map file's rule otherwise.
    #[arg(long, value_parser = described::<map::Moves>(map::Moves::ALL.map(|m| (m.name(), m.describe()))))]
    pub moves: Option<map::Moves>,
}

/// A clap parser for a core enum named by its lowercase names (the core stays free of clap):
/// `--help` lists the names, and a wrong one is rejected with them.
pub fn choice<T>(names: impl IntoIterator<Item = &'static str>) -> impl clap::builder::TypedValueParser<Value = T>
where
    T: std::str::FromStr + Clone + Send + Sync + 'static,
    T::Err: std::fmt::Debug,
{
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(names).map(|s| s.parse::<T>().expect("clap checked the name"))
}

/// [`choice`] with one line of `--help` per name: `(name, description)` pairs from the core's own
/// `describe()`, so the CLI and the window show the same words.
pub fn described<T>(
    values: impl IntoIterator<Item = (&'static str, &'static str)>,
) -> impl clap::builder::TypedValueParser<Value = T>
where
    T: std::str::FromStr + Clone + Send + Sync + 'static,
    T::Err: std::fmt::Debug,
{
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    let values: Vec<PossibleValue> = values.into_iter().map(|(n, h)| PossibleValue::new(n).help(h)).collect();
    PossibleValuesParser::new(values).map(|s| s.parse::<T>().expect("clap checked the name"))
}

/// The colony's parameters; a preset first, then each option given overrides it.
#[derive(Debug, Args)]
pub struct AcoArgs {
    /// Algorithm: saco, sacodm, mmas or acs.
    #[arg(long, value_parser = described::<Algorithm>(Algorithm::ALL.map(|a| (a.name(), a.describe()))))]
    pub algo: Option<Algorithm>,
    /// The paper's settings: Experiments 1, 2, 3(a–c) (exp1, exp2, exp3a, exp3b, exp3c).
    #[arg(long, value_parser = described::<Preset>(Preset::ALL.map(|p| (p.name(), p.describe()))))]
    pub preset: Option<Preset>,
    /// Ants per epoch.
    #[arg(long, value_parser = limits::ants, help = limits::ANTS.help("Ants per epoch."))]
    pub ants: Option<usize>,
    /// Maximum epochs.
    #[arg(long, value_parser = limits::epochs, help = limits::EPOCHS.help("Maximum epochs."))]
    pub epochs: Option<usize>,
    /// Initial pheromone τ0.
    #[arg(long, value_parser = limits::tau0, help = limits::TAU0.help("Initial pheromone τ0."))]
    pub tau0: Option<f64>,
    /// Evaporation rate ρ.
    #[arg(long, value_parser = limits::rho, help = limits::RHO.help("Evaporation rate ρ."))]
    pub rho: Option<f64>,
    /// Pheromone gain α.
    #[arg(long, value_parser = limits::alpha, help = limits::ALPHA.help("Pheromone gain α."))]
    pub alpha: Option<f64>,
    /// Distance influence β.
    #[arg(long, value_parser = limits::beta, help = limits::BETA.help("Distance influence β."))]
    pub beta: Option<f64>,
    /// Memory γ (nodes).
    #[arg(long, value_parser = limits::gamma, help = limits::GAMMA.help("Memory γ (nodes)."))]
    pub gamma: Option<usize>,
    /// STA tuning factor k.
    #[arg(long, value_parser = limits::k, help = limits::K.help("STA tuning factor k."))]
    pub k: Option<f64>,
    /// Deposit constant Q.
    #[arg(long, value_parser = limits::deposit, help = limits::DEPOSIT.help("Deposit constant Q."))]
    pub deposit: Option<f64>,
    /// Form of the distance influence in eq. (10): inverse or detour.
    #[arg(long, value_parser = choice::<DistanceForm>(DistanceForm::ALL.map(DistanceForm::name)))]
    pub distance: Option<DistanceForm>,
    /// Stop as soon as a route costs less than this (criterion b).
    #[arg(long, value_parser = limits::epsilon, help = limits::EPSILON.help("Stop as soon as a route costs less than this (criterion b)."))]
    pub epsilon: Option<f64>,
    /// Do not stop when all ants follow the same route (criterion c).
    #[arg(long)]
    pub no_converge_stop: bool,
    /// Step budget per ant (0 = automatic).
    #[arg(long, value_parser = limits::max_steps, help = limits::MAX_STEPS.help("Step budget per ant (0 = automatic)."))]
    pub max_steps: Option<usize>,
    /// Steps after which a stuck ant finishes as a depth-first search (0 = automatic).
    #[arg(long, value_parser = limits::escape_after, help = limits::ESCAPE_AFTER.help("Steps after which a stuck ant finishes as a depth-first search (0 = automatic)."))]
    pub escape_after: Option<usize>,
    /// Shorten each ant's route by free straight-and-diagonal shortcuts (not in the paper).
    #[arg(long)]
    pub smooth: bool,
    #[arg(long, value_parser = limits::beta_decay, help = limits::BETA_DECAY.help("β shrinks by this fraction each epoch, β_e = β (1 − d)^e (the paper's §6 proposal)."))]
    /// β decay per epoch.
    pub beta_decay: Option<f64>,
    #[arg(long, value_parser = limits::q0, help = limits::Q0.help("ACS: probability q0 of the greedy move."))]
    /// ACS greedy probability.
    pub q0: Option<f64>,
    #[arg(long, value_parser = limits::local_rho, help = limits::LOCAL_RHO.help("ACS: local evaporation ξ while walking."))]
    /// ACS local evaporation.
    pub local_rho: Option<f64>,
    #[arg(long, value_parser = limits::p_best, help = limits::P_BEST.help("MMAS: p_best, which sets τmin."))]
    /// MMAS p_best.
    pub p_best: Option<f64>,
    #[arg(long, value_parser = limits::restart_after, help = limits::RESTART_AFTER.help("MMAS: re-initialise the pheromone after this many epochs without a better route (0 = on convergence only)."))]
    /// MMAS restart patience.
    pub restart_after: Option<usize>,
    /// Escape scale.
    #[arg(long, value_parser = limits::escape_scale, help = limits::ESCAPE_SCALE.help("With --escape-after 0 and β > 0: a stuck ant finishes as a depth-first search after this many × (W + H) steps."))]
    pub escape_scale: Option<usize>,
    #[arg(long, value_parser = limits::local_search, help = limits::LOCAL_SEARCH.help("Corridor local search radius (0 = off): each route is replaced by the shortest one within this distance of it (not in the paper)."))]
    /// Corridor local search radius.
    pub local_search: Option<usize>,
    /// Path relinking after each epoch.
    #[arg(long, value_name = "true|false", action = clap::ArgAction::Set, help = "Path relinking after each epoch: the shortest route in the union of the corridors around the epoch's routes and the best so far (not in the paper; on in the recommended settings).")]
    pub relink: Option<bool>,
    /// Patience.
    #[arg(long, value_parser = limits::patience, help = limits::PATIENCE.help("Stop when the best route has not improved for this share of the epochs (at least 3 epochs; 0 = off; not in the paper)."))]
    pub patience: Option<f64>,
    /// Which route is better: fuzzy (the paper's cost) or length (shortest first, fuzzy cost between equal lengths).
    #[arg(long, value_parser = choice::<Objective>(["fuzzy", "length"]))]
    pub objective: Option<Objective>,
    /// Backward ants.
    #[arg(long, value_name = "true|false", action = clap::ArgAction::Set, help = "Every second ant walks from the target to the start (not in the paper; on in the recommended settings).")]
    pub bidirectional: Option<bool>,
    /// Shortcut look-ahead.
    #[arg(long, value_parser = limits::smooth_window, help = limits::SMOOTH_WINDOW.help("How far ahead (route nodes) the shortcut of --smooth looks (48 by default; the ablation's straightening row uses 12)."))]
    pub smooth_window: Option<usize>,
    /// Heading persistence.
    #[arg(long, value_parser = limits::persistence, help = limits::PERSISTENCE.help("Heading persistence (a pure walk mechanism, not in the paper; 0 = off): a move that turns t eighths of a circle from the ant's last move weighs exp(−persistence·t) less."))]
    pub persistence: Option<f64>,
    /// Clearance weight.
    #[arg(long, value_parser = limits::clearance, help = limits::CLEARANCE.help("Weight of the clearance term (not in the paper; 0 = off): each step near an obstacle costs this × a penalty that is 1 at the C-space border and decays by e⁻¹ per cell further out, so routes keep away from walls where that costs little (docs/ENGINE.md)."))]
    pub clearance: Option<f64>,
    /// When "all ants on one route" ends a run: same-route (the paper) or pheromone (converged field).
    #[arg(long, value_parser = choice::<Convergence>(["same-route", "pheromone"]))]
    pub convergence: Option<Convergence>,
    /// A parameter file (written by `acotc tune --out`; see README.md, "Automatic parameter choice"): its values replace the
    /// preset or recommended settings; the options given still override them.
    #[arg(long, value_name = "FILE", conflicts_with = "preset", value_parser = params_file_arg)]
    pub params: Option<Params>,
    /// A pure colony: the ants alone, no helper (no straightening, corridor search, relinking or
    /// backward ants): each algorithm's pure settings (`Params::pure`), or the preset's or the
    /// parameter file's without helpers; the options given still override them.
    #[arg(long)]
    pub pure: bool,
    /// Random seed.
    #[arg(long, default_value_t = 1, value_parser = limits::seed, help = format!("Random seed. Accepted: {}.", limits::SEED_RANGE))]
    pub seed: u64,
}

/// `acotc run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    #[command(flatten)]
    map: MapArgs,
    #[command(flatten)]
    aco: AcoArgs,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// Print a line per epoch to stderr.
    #[arg(long)]
    progress: bool,
    #[command(flatten)]
    reference: pareto::ReferenceArgs,
    #[command(flatten)]
    gif: run::GifArgs,
}

/// `acotc experiment`.
#[derive(Debug, Args)]
pub struct ExperimentArgs {
    #[command(flatten)]
    map: MapArgs,
    #[command(flatten)]
    aco: AcoArgs,
    /// Number of seeded runs (seeds seed..seed+N−1).
    #[arg(long, default_value_t = 20, value_parser = limits::runs, help = limits::RUNS.help("Number of seeded runs (seeds seed..seed+N−1)."))]
    runs: usize,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    batch: batch::BatchArgs,
    /// Also write every run as CSV to this file.
    #[arg(long)]
    csv: Option<PathBuf>,
    #[command(flatten)]
    reference: pareto::ReferenceArgs,
    #[command(flatten)]
    ompl: bench_log::OmplArgs,
}

/// `acotc optimal`.
#[derive(Debug, Args)]
pub struct OptimalArgs {
    #[command(flatten)]
    map: MapArgs,
    /// What is optimal: length (the shortest route, A*) or fuzzy (the least paper cost, length +
    /// fuzzy weight, over the exact Pareto front of length and effort, with a bound below every route).
    #[arg(long, default_value = "length", value_parser = choice::<Objective>(["length", "fuzzy"]))]
    objective: Objective,
    /// STA tuning factor k (--objective fuzzy).
    #[arg(long, value_parser = limits::k, help = limits::K.help("STA tuning factor k of the fuzzy cost (--objective fuzzy; default 0.75)."))]
    k: Option<f64>,
    /// Label budget (--objective fuzzy).
    #[arg(long, value_name = "N", value_parser = limits::max_labels, help = limits::MAX_LABELS.help("--objective fuzzy: the most labels the Pareto search may generate; past it the command stops with exit 1."))]
    max_labels: Option<usize>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

/// `acotc bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Folder with the shipped maps.
    #[arg(long, default_value = "maps")]
    maps: PathBuf,
    /// Seeded runs per experiment.
    #[arg(long, default_value_t = 20, value_parser = limits::runs, help = limits::RUNS.help("Seeded runs per experiment."))]
    runs: usize,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// No progress lines on stderr.
    #[arg(long)]
    quiet: bool,
    /// Movement rule instead of the maps' own (8, no corner cutting): 8, 8-corner or 4.
    #[arg(long, value_parser = described::<map::Moves>(map::Moves::ALL.map(|m| (m.name(), m.describe()))))]
    moves: Option<map::Moves>,
}

/// Exit code of a run that found a route (or a robot that arrived).
pub const EXIT_OK: u8 = 0;
/// Exit code when no route exists (or is left): the message says why.
pub const EXIT_NO_ROUTE: u8 = 1;
/// Exit code for bad input: a file, an option, a value out of its range.
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit code when the robot link fails.
pub const EXIT_LINK_FAILURE: u8 = 3;
/// Exit code when the window cannot open (no display).
pub const EXIT_NO_WINDOW: u8 = 4;
/// Exit code when the user cancelled (128 + SIGINT, what shells expect after Ctrl-C).
pub const EXIT_CANCELLED: u8 = 130;

/// The exit code of a failure kind.
pub fn exit_code(kind: ErrorKind) -> u8 {
    match kind {
        ErrorKind::NoRoute => EXIT_NO_ROUTE,
        ErrorKind::BadInput => EXIT_BAD_INPUT,
        ErrorKind::LinkFailure => EXIT_LINK_FAILURE,
        ErrorKind::Cancelled => EXIT_CANCELLED,
    }
}

/// An error with its kind, which gives the exit code.
#[derive(Debug)]
pub struct Failure {
    /// What kind of failure.
    pub kind: ErrorKind,
    /// What went wrong.
    pub error: anyhow::Error,
}

impl Failure {
    /// A failure of this kind.
    pub fn new(kind: ErrorKind, error: impl Into<anyhow::Error>) -> Self {
        Self { kind, error: error.into() }
    }
    /// The exit code ([`exit_code`] of the kind).
    pub fn code(&self) -> u8 {
        exit_code(self.kind)
    }
}

/// A bad-input failure (exit code 2).
pub fn bad(error: impl Into<anyhow::Error>) -> Failure {
    Failure::new(ErrorKind::BadInput, error)
}

/// A no-route failure (exit code 1).
pub fn no_route(error: impl Into<anyhow::Error>) -> Failure {
    Failure::new(ErrorKind::NoRoute, error)
}

/// A link failure (exit code 3).
pub fn link_failure(error: impl Into<anyhow::Error>) -> Failure {
    Failure::new(ErrorKind::LinkFailure, error)
}

impl From<PlanError> for Failure {
    fn from(e: PlanError) -> Self {
        let kind = e.kind();
        let error = match kind {
            ErrorKind::NoRoute => anyhow!("no route: {e}"),
            _ => anyhow!("{e}"),
        };
        Failure { kind, error }
    }
}

/// Parses `X,Y` into a cell.
///
/// # Errors
/// A message naming the bad text.
pub fn parse_cell(s: &str) -> Result<Cell, String> {
    let (x, y) = s.split_once(',').ok_or_else(|| format!("'{s}' is not X,Y"))?;
    let n = |t: &str| t.trim().parse::<i32>().map_err(|_| format!("'{t}' in '{s}' is not a whole number"));
    Ok((n(x)?, n(y)?))
}

impl MapArgs {
    /// Loads the map and applies the overrides.
    ///
    /// # Errors
    /// A bad-input [`Failure`] naming the file and the problem.
    pub fn load(&self) -> Result<GridMap, Failure> {
        let m = self.load_any_ends()?;
        self.check_default_ends(&m)?;
        Ok(m)
    }

    /// As [`MapArgs::load`], without refusing a blocked default end (`cost` takes a route's ends
    /// where the file holds none).
    ///
    /// # Errors
    /// A bad-input [`Failure`] naming the file and the problem.
    pub fn load_any_ends(&self) -> Result<GridMap, Failure> {
        let mut m = map::formats::load(&self.map).map_err(bad)?;
        let file = self.map.display();
        if let Some(s) = self.start {
            m.check_on_map("--start", s).map_err(|e| bad(anyhow!("{e} ({file})")))?;
            m.set_start(s);
        }
        if let Some(t) = self.target {
            m.check_on_map("--target", t).map_err(|e| bad(anyhow!("{e} ({file})")))?;
            m.set_target(t);
        }
        if let Some(r) = self.radius {
            m.set_robot_radius(r).map_err(|e| bad(anyhow!("--radius {r}: {e} ({file})")))?;
        }
        if let Some(rule) = self.moves {
            m.set_moves(rule);
        }
        Ok(m)
    }

    /// The ends the user never chose: not given on the command line and, in a format that holds
    /// none (everything but the native JSON and our own YAML export), the paper's defaults.
    fn default_ends(&self, m: &GridMap) -> Vec<(&'static str, Cell)> {
        let native = matches!(map::formats::Format::from_path(&self.map), Ok(map::formats::Format::Native));
        let (ds, dt) = map::default_endpoints(m.width(), m.height());
        let mut ends = Vec::new();
        if !native && self.start.is_none() && m.start() == ds {
            ends.push(("start", ds));
        }
        if !native && self.target.is_none() && m.target() == dt {
            ends.push(("target", dt));
        }
        ends
    }

    /// A default end the robot cannot stand on is named as a default, with the option that
    /// chooses another: "target (30,30) is blocked" alone speaks of a cell the user never gave.
    fn check_default_ends(&self, m: &GridMap) -> Result<(), Failure> {
        let ends = self.default_ends(m);
        if ends.is_empty() {
            return Ok(());
        }
        let cs = CSpace::new(m);
        for (what, c) in ends {
            if let Some(why) = cs.why_blocked(m, c) {
                let e = anyhow!(
                    "{what} ({},{}) is blocked: {why}. {} holds no {what}, so ({},{}) is the default {what} of a \
                     {}×{} map: choose a free cell with --{what} X,Y",
                    c.0,
                    c.1,
                    self.map.display(),
                    c.0,
                    c.1,
                    m.width(),
                    m.height()
                );
                return Err(no_route(e.context("no route")));
            }
        }
        Ok(())
    }
}

/// Checks that the map's start and target are cells the robot can stand on: off the map is bad
/// input, blocked (an obstacle, or too close to one for the robot) means no route.
///
/// # Errors
/// A [`Failure`] naming the end and why.
pub fn check_ends(map: &GridMap, cs: &CSpace) -> Result<(), Failure> {
    for (what, c) in [("start", map.start()), ("target", map.target())] {
        if let Some(why) = cs.why_blocked(map, c) {
            let e = anyhow!("{what} ({},{}) is blocked: {why}", c.0, c.1);
            return Err(if matches!(why, map::Blocked::OffMap) { bad(e) } else { no_route(e.context("no route")) });
        }
    }
    Ok(())
}

impl AcoArgs {
    /// The parameters: the preset (or the default), then every option given.
    pub fn params(&self) -> Params {
        self.params_for(self.algo)
    }

    /// The parameters for `algo` (or the preset's / the default algorithm): a preset is the
    /// paper's setting (and the algorithm only swaps in it); without one, each algorithm starts
    /// from its own recommended settings ([`Params::recommended`]), or with `--pure` from its
    /// pure settings ([`Params::pure`]); then every option given.
    pub fn params_for(&self, algo: Option<Algorithm>) -> Params {
        self.params_with(algo, if self.pure { Params::pure } else { Params::recommended })
    }

    /// As [`AcoArgs::params_for`], with `recommended(algo)` as the base when no preset is given
    /// (`navigate` plans with [`Params::recommended_for_robot`]). With `--pure` the base (preset,
    /// parameter file or `recommended(algo)`) loses its helpers ([`Params::without_helpers`])
    /// before the options given override it.
    pub fn params_with(&self, algo: Option<Algorithm>, recommended: fn(Algorithm) -> Params) -> Params {
        let mut p = match (self.preset, algo) {
            (_, algo) if let Some(file) = &self.params => {
                Params { algorithm: algo.unwrap_or(file.algorithm), ..file.clone() }
            }
            (Some(preset), algo) => Params { algorithm: algo.unwrap_or(preset.params().algorithm), ..preset.params() },
            (None, algo) => recommended(algo.unwrap_or_default()),
        };
        if self.pure {
            p = p.without_helpers();
        }
        macro_rules! set {
            ($($f:ident => $g:ident),*) => { $(if let Some(v) = self.$f { p.$g = v; })* };
        }
        set!(ants => ants, epochs => epochs, tau0 => tau0, rho => rho, alpha => alpha, beta => beta,
             gamma => gamma, k => k, deposit => deposit, distance => distance, max_steps => max_steps,
             escape_after => escape_after, escape_scale => escape_scale, beta_decay => beta_decay, q0 => q0, local_rho => local_rho,
             p_best => p_best, restart_after => restart_after, local_search => local_search,
             relink => relink, bidirectional => bidirectional, patience => patience, objective => objective, convergence => convergence,
             clearance => clearance, persistence => persistence, smooth_window => smooth_window);
        if self.epsilon.is_some() {
            p.acceptable_cost = self.epsilon;
        }
        if self.smooth {
            p.smooth = true;
        }
        if self.no_converge_stop {
            p.stop_when_converged = false;
        }
        p
    }
}

/// Parses `--params FILE`: reads the parameter file, strictly (the message names the file and
/// the field).
///
/// # Errors
/// The file, the field and what is wrong.
pub fn params_file_arg(path: &str) -> Result<Params, String> {
    crate::params_file::ParamsFile::load(std::path::Path::new(path)).map(|f| f.params).map_err(|e| e.to_string())
}

/// Runs the parsed command, writing to `out`.
///
/// # Errors
/// A [`Failure`] with its exit code.
pub fn execute(command: Command, out: &mut dyn Write) -> Result<(), Failure> {
    match command {
        Command::Run(a) => run::cmd_run(a, out),
        Command::Experiment(a) => cmd_experiment(a, out),
        Command::Optimal(a) => run::cmd_optimal(a, out),
        Command::Pareto(a) => pareto::pareto(a, out),
        Command::Cost(a) => cost::cost(a, out),
        Command::Bench(a) => cmd_bench(a, out),
        Command::Convert(a) => interop::convert(a, out),
        Command::Scen(a) => interop::scen(a, out),
        Command::Navigate(a) => navigate::navigate(a, out),
        Command::ReplanBench(a) => replan_bench::replan_bench(a, out),
        Command::SimRobot(a) => navigate::sim_robot(a, out),
        Command::Exp4(a) => exp4::exp4(a, out),
        Command::Compare(a) => compare::compare(a, out),
        Command::Merge(a) => merge::merge(a, out),
        Command::Tune(a) => tune::tune(a, out),
        Command::Figures(a) => figures::figures(a, out),
    }
}

/// A failure to write the output (exit code 2).
pub fn io(e: std::io::Error) -> Failure {
    bad(anyhow::Error::from(e).context("writing the output"))
}

/// `experiment`'s progress bar, and the flag Ctrl-C sets.
struct BarProgress(indicatif::ProgressBar, std::sync::Arc<std::sync::atomic::AtomicBool>);
impl Progress for BarProgress {
    fn run_done(&mut self, _done: usize, _total: usize, run: Option<&RunSummary>) {
        match run {
            Some(r) => self.0.set_message(format!("seed {} length {:.3}", r.seed, r.length)),
            None => self.0.set_message("no route"),
        }
        self.0.inc(1);
    }

    fn cancelled(&self) -> bool {
        self.1.load(std::sync::atomic::Ordering::Relaxed)
    }
}

fn cmd_experiment(a: ExperimentArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let map = a.map.load()?;
    let params = a.aco.params();
    if a.aco.seed.checked_add(a.runs as u64 - 1).is_none() {
        return Err(bad(anyhow!("--seed {} with --runs {}: the seeds would pass {}", a.aco.seed, a.runs, u64::MAX)));
    }
    let started = bench_log::Started::now();
    let cancel = interrupt::on_ctrl_c("experiment: Ctrl-C: stopping; the finished runs are reported");
    let mut bar = BarProgress(batch::progress_bar(a.runs, a.batch.quiet, "experiment"), cancel.clone());
    let e = experiment::run_experiment_beside(
        &map,
        &params,
        a.aco.seed,
        a.runs,
        a.batch.jobs(),
        a.reference.front_options(),
        &mut bar,
    )?;
    bar.0.finish_and_clear();
    if let Some(p) = &a.csv {
        experiment::export(&[(params.algorithm, e.clone())], p).map_err(bad)?;
    }
    a.ompl.write(|| crate::ompl::from_experiment(&map, &params, &e, a.aco.seed, a.runs, &started.context()))?;
    let finished = e.runs.len() + e.failures.len();
    let cancelled = batch::cancelled_after(&cancel, finished, a.runs, "runs");
    if e.runs.is_empty() {
        let why = e.failures.first().map_or("no run finished", |f| f.1.as_str());
        return Err(cancelled.unwrap_or_else(|| no_route(anyhow!("no route in any of {} runs: {why}", a.runs))));
    }
    if a.json {
        let v = json!({
            "map": map.name(), "algorithm": params.algorithm.name(), "label": params.label(),
            "pure": params.is_pure(), "seed": a.aco.seed, "moves": map.moves(),
            "params": params, "runs": e.runs, "failures": e.failures, "summary": e.summary,
        });
        writeln!(out, "{v}").map_err(io)?;
    } else {
        let s = &e.summary;
        writeln!(
            out,
            "{} on {}, {}: {} runs (seeds {}..{}), {} found a route",
            params.label(),
            map.name(),
            map.moves().label(),
            s.runs,
            a.aco.seed,
            a.aco.seed + a.runs as u64 - 1,
            s.succeeded
        )
        .map_err(io)?;
        writeln!(out, "  {:<10} {:>10} {:>10} {:>10} {:>10}", "", "mean", "std", "min", "max").map_err(io)?;
        for (name, st) in [("time ms", s.time_ms), ("cost", s.cost), ("length", s.length)] {
            writeln!(out, "  {:<10} {:>10.3} {:>10.3} {:>10.3} {:>10.3}", name, st.mean, st.std, st.min, st.max)
                .map_err(io)?;
        }
        writeln!(out, "  best route (cost {:.3}) found in {}/{} runs", s.cost.min, s.best_found, s.succeeded)
            .map_err(io)?;
        writeln!(
            out,
            "  optimum {:.3} ({:.2} ms) reached in {}/{} runs; gap mean {:.2}%, median {:.2}%",
            s.optimal_length, s.optimal_ms, s.optimum_found, s.succeeded, s.mean_gap_percent, s.median_gap_percent
        )
        .map_err(io)?;
        match (&s.cost_reference, &s.cost_reference_error) {
            (Some(b), _) => {
                let bound = if b.exact { "exact".to_string() } else { format!("≥ {:.3}", b.lower_bound) };
                writeln!(
                    out,
                    "  best cost Y {:.3} ({bound}; {:.2} ms); cost ratio mean {:.4}, worst {:.4}",
                    b.best_cost,
                    b.elapsed_ms,
                    s.mean_cost_ratio.unwrap_or(f64::NAN),
                    s.worst_cost_ratio.unwrap_or(f64::NAN)
                )
                .map_err(io)?;
            }
            (None, Some(e)) => writeln!(out, "  best cost: not computed: {e}").map_err(io)?,
            (None, None) => {}
        }
        writeln!(out, "  {}", learning_text(&s.learning, s.succeeded)).map_err(io)?;
    }
    cancelled.map_or(Ok(()), Err)
}

/// The learning figures of `n` runs in one line: the mean improvement over the first epoch and
/// the epoch the routes got within 1 % of the shortest length.
pub fn learning_text(l: &experiment::LearningSummary, n: usize) -> String {
    let improvement = l.improvement.map_or_else(|| "-".to_string(), |i| format!("{:.1}%", 100.0 * i));
    let within = match l.epochs_to_within_1pct {
        Some(e) => {
            format!("within 1% of the optimum in {}/{n} runs, after {e:.1} epochs on average", l.reached_within_1pct)
        }
        None => format!("within 1% of the optimum in none of {n} runs"),
    };
    format!("learning: the route {improvement} shorter than the first epoch's shortest; {within}")
}

fn cmd_bench(a: BenchArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let mut log = |msg: &str| {
        if !a.quiet {
            eprintln!("{msg}");
        }
    };
    let experiments = crate::paper_timing::paper_benchmarks(&a.maps, a.runs, a.moves, &mut log).map_err(bad)?;
    let walk_speed = crate::paper_timing::walk_speed(&a.maps, a.runs, a.moves, &mut log).map_err(bad)?;
    if a.json {
        let bench = crate::paper_timing::Bench { experiments, walk_speed };
        writeln!(out, "{}", serde_json::to_string(&bench).map_err(|e| bad(anyhow!(e)))?).map_err(io)?;
    } else {
        write!(out, "{}", crate::paper_timing::markdown_table(&experiments)).map_err(io)?;
        write!(
            out,
            "\nThe walk's speed (pure colonies, seeds 1–{}):\n\n{}",
            a.runs,
            crate::paper_timing::walk_speed_table(&walk_speed)
        )
        .map_err(io)?;
    }
    Ok(())
}
