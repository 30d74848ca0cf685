//! Every numeric option's accepted range, in one table: the parser that checks it (a clap value
//! parser, so a bad value is refused before anything runs, with exit 2) and the words that
//! `--help` and the error message show. Limits that depend on the map (the robot radius, cells on
//! the map) are checked by the map itself ([`crate::map::GridMap::set_robot_radius`],
//! [`crate::map::GridMap::check_on_map`]) once it is loaded.

use crate::map::{MAX_CELL_CM, MIN_CELL_CM};
use crate::robot::sim;

/// A closed or half-open interval of accepted numbers, with the unit they are in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limit {
    /// Smallest accepted value (or the open lower end, see `above`).
    pub lo: f64,
    /// Largest accepted value.
    pub hi: f64,
    /// True when `lo` itself is not accepted.
    pub above: bool,
    /// The unit, for messages ("s", "cm", "cells"; "" for none).
    pub unit: &'static str,
}

impl Limit {
    const fn closed(lo: f64, hi: f64, unit: &'static str) -> Self {
        Self { lo, hi, above: false, unit }
    }
    const fn above(lo: f64, hi: f64, unit: &'static str) -> Self {
        Self { lo, hi, above: true, unit }
    }

    /// True when `v` is accepted (NaN never is).
    pub fn contains(&self, v: f64) -> bool {
        let low_ok = if self.above { v > self.lo } else { v >= self.lo };
        low_ok && v <= self.hi
    }

    /// The interval as text: `(0, 3600] s`, `[0, 1]`.
    pub fn describe(&self) -> String {
        let open = if self.above { '(' } else { '[' };
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        format!("{open}{}, {}]{unit}", self.lo, self.hi)
    }

    /// `what` followed by the accepted range, for `--help`.
    pub fn help(&self, what: &str) -> String {
        format!("{what} Accepted: {}.", self.describe())
    }

    /// Parses `text` as a number inside the interval.
    ///
    /// # Errors
    /// A message with the accepted range (clap adds the option and the value).
    pub fn parse(&self, text: &str) -> Result<f64, String> {
        let v: f64 = text.trim().parse().map_err(|_| format!("not a number; accepted: {}", self.describe()))?;
        if self.contains(v) { Ok(v) } else { Err(format!("out of range; accepted: {}", self.describe())) }
    }

    /// Parses `text` as a whole number inside the interval.
    ///
    /// # Errors
    /// A message with the accepted range.
    pub fn parse_count(&self, text: &str) -> Result<usize, String> {
        let v: usize =
            text.trim().parse().map_err(|_| format!("not a whole number ≥ 0; accepted: {}", self.describe()))?;
        if self.contains(v as f64) { Ok(v) } else { Err(format!("out of range; accepted: {}", self.describe())) }
    }
}

/// Robot radius in cells before the map is known (the map then bounds it by half its diagonal).
pub const RADIUS: Limit = Limit::closed(0.0, 5793.0, "cells");
/// Robot radius in cm (`convert --radius-cm`), before the map bounds it.
pub const RADIUS_CM: Limit = Limit::closed(0.0, 1e8, "cm");
/// Ants per epoch.
pub const ANTS: Limit = Limit::closed(1.0, 10_000.0, "");
/// Maximum epochs.
pub const EPOCHS: Limit = Limit::closed(1.0, 100_000.0, "");
/// Initial pheromone τ0.
pub const TAU0: Limit = Limit::above(0.0, 1e6, "");
/// Evaporation rate ρ.
pub const RHO: Limit = Limit::closed(0.0, 1.0, "");
/// Pheromone gain α.
pub const ALPHA: Limit = Limit::closed(0.0, 20.0, "");
/// Distance influence β.
pub const BETA: Limit = Limit::closed(0.0, 20.0, "");
/// Memory γ, nodes.
pub const GAMMA: Limit = Limit::closed(0.0, 100_000.0, "nodes");
/// STA factor k.
pub const K: Limit = Limit::closed(0.0, 1.0, "");
/// Deposit constant Q.
pub const DEPOSIT: Limit = Limit::closed(0.0, 1e6, "");
/// Acceptable cost ε.
pub const EPSILON: Limit = Limit::closed(0.0, 1e12, "");
/// Step budget per ant (0 = automatic).
pub const MAX_STEPS: Limit = Limit::closed(0.0, 1e8, "steps");
/// Steps before the stagnation escape (0 = automatic).
pub const ESCAPE_AFTER: Limit = Limit::closed(0.0, 1e8, "steps");
/// β decay per epoch (`--beta-decay`).
pub const BETA_DECAY: Limit = Limit::closed(0.0, 0.99, "");
/// Share of the epochs without a better route that ends a run (`--patience`).
pub const PATIENCE: Limit = Limit::closed(0.0, 1.0, "");
/// Weight of the clearance term (`--clearance`).
pub const CLEARANCE: Limit = Limit::closed(0.0, 100.0, "");
/// Heading persistence (`--persistence`).
pub const PERSISTENCE: Limit = Limit::closed(0.0, 10.0, "");
/// Look-ahead of the shortcut (`--smooth-window`).
pub const SMOOTH_WINDOW: Limit = Limit::closed(2.0, 1000.0, "route nodes");
/// ACS greedy probability (`--q0`).
pub const Q0: Limit = Limit::closed(0.0, 1.0, "");
/// ACS local evaporation (`--local-rho`).
pub const LOCAL_RHO: Limit = Limit::closed(0.0, 1.0, "");
/// MMAS p_best (`--p-best`).
pub const P_BEST: Limit = Limit::closed(0.001, 0.999, "");
/// MMAS restart patience (`--restart-after`).
pub const RESTART_AFTER: Limit = Limit::closed(0.0, 100_000.0, "epochs");
/// Escape after this many × (W + H) steps (`--escape-scale`).
pub const ESCAPE_SCALE: Limit = Limit::closed(1.0, crate::aco::MAX_ESCAPE_SCALE as f64, "");
/// Corridor local search radius (`--local-search`).
pub const LOCAL_SEARCH: Limit = Limit::closed(0.0, crate::aco::MAX_LOCAL_SEARCH as f64, "cells");
/// Seeded runs of `experiment` and `bench`.
pub const RUNS: Limit = Limit::closed(1.0, 100_000.0, "");
/// Significance level of `compare`'s pair tests (`--significance`).
pub const SIGNIFICANCE: Limit = Limit::above(0.0, 0.5, "");
/// `navigate --link-timeout`.
pub const LINK_TIMEOUT: Limit = Limit::above(0.0, 3600.0, "s");
/// `navigate --timeout`.
pub const TIMEOUT: Limit = Limit::above(0.0, 86_400.0, "s");
/// Simulated seconds per real second.
pub const TIME_SCALE: Limit = Limit::above(0.0, sim::MAX_TIME_SCALE, "");
/// IR range of the simulated robot.
pub const SENSOR_RANGE: Limit = Limit::above(0.0, sim::MAX_SENSOR_RANGE_CM, "cm");
/// Odometry noise.
pub const NOISE: Limit = Limit::closed(0.0, 1.0, "");
/// Fault probability.
pub const FAULT_RATE: Limit = Limit::closed(0.0, 1.0, "");
/// Seconds a disconnect lasts (0 = for good).
pub const FAULT_DURATION: Limit = Limit::closed(0.0, sim::MAX_FAULT_DURATION_S, "s");
/// Picture threshold.
pub const THRESHOLD: Limit = Limit::closed(0.0, 1.0, "");
/// Cell or pixel size in cm.
pub const CELL_CM: Limit = Limit::closed(MIN_CELL_CM, MAX_CELL_CM, "cm");
/// A robot body's outer radius (`navigate`, `exp4 --robot-radius-cm`).
pub const BODY_RADIUS_CM: Limit = Limit::closed(0.0, sim::MAX_BODY_RADIUS_CM, "cm");
/// How far the driven segments keep from the C-space border (`navigate --margin`).
pub const MARGIN: Limit = Limit::closed(crate::map::drive::GRID_MARGIN, 10.0, "cells");
/// A GIF frame every N events (`navigate --gif-every`).
pub const GIF_EVERY: Limit = Limit::closed(1.0, 1_000_000.0, "");
/// Threads of a batch (`--jobs`).
pub const JOBS: Limit = Limit::closed(1.0, u16::MAX as f64, "");

/// Parses `--jobs` (a `u16`).
///
/// # Errors
/// The accepted range.
pub fn jobs(text: &str) -> Result<u16, String> {
    let v = JOBS.parse_count(text)?;
    u16::try_from(v).map_err(|_| format!("out of range; accepted: {}", JOBS.describe()))
}

/// Particles of the pose filter (`navigate --particles`).
pub const PARTICLES: Limit = Limit::closed(10.0, 100_000.0, "particles");
/// Look-arounds at the target (`navigate --looks`).
pub const LOOKS: Limit = Limit::closed(0.0, 20.0, "looks");
/// `scen --query-ms`.
pub const QUERY_MS: Limit = Limit::above(0.0, 1e9, "ms");

/// Labels the Pareto search may generate (`pareto --max-labels`, `optimal --objective fuzzy
/// --max-labels`): 32 bytes each, so the top is about 32 GB.
pub const MAX_LABELS: Limit = Limit::closed(1.0, 1e9, "labels");
/// The same for the best cost beside a colony's routes (`run`, `experiment`, `compare`, `scen
/// --max-labels`), where 0 skips it.
pub const REFERENCE_LABELS: Limit = Limit::closed(0.0, 1e9, "labels");
/// Colony runs drawn beside the front (`pareto --colony-runs`).
pub const COLONY_RUNS: Limit = Limit::closed(0.0, 1000.0, "");

/// Queries of a scenario file (`scen`, `tune`: `--limit`, `--sample`).
pub const QUERIES: Limit = Limit::closed(1.0, 10_000_000.0, "queries");
/// `tune --budget-defaults`: a factor of the defaults' mean time per query.
pub const BUDGET_FACTOR: Limit = Limit::above(0.0, 1000.0, "× the defaults' time");

/// Waypoints before a one-shot fault.
pub const FAULT_AFTER: Limit = Limit::closed(0.0, 65_535.0, "waypoints");

/// Parses `--fault-after` (a `u16`).
///
/// # Errors
/// The accepted range.
pub fn fault_after(text: &str) -> Result<u16, String> {
    let v = FAULT_AFTER.parse_count(text)?;
    u16::try_from(v).map_err(|_| format!("out of range; accepted: {}", FAULT_AFTER.describe()))
}

/// Protocol version of the simulated robot (`--sim-protocol`): 1 is an old robot without `SIDE`.
pub const SIM_PROTOCOL: Limit =
    Limit::closed(crate::robot::protocol::MIN_VERSION as f64, crate::robot::protocol::VERSION as f64, "");

/// Parses `--sim-protocol` (a `u16`).
///
/// # Errors
/// The accepted range.
pub fn sim_protocol(text: &str) -> Result<u16, String> {
    let v = SIM_PROTOCOL.parse_count(text)?;
    u16::try_from(v).map_err(|_| format!("out of range; accepted: {}", SIM_PROTOCOL.describe()))
}

/// The accepted seeds, as `--help` shows them.
pub const SEED_RANGE: &str = "[0, 18446744073709551615]";

/// Parses a seed: any whole number that fits in 64 bits.
///
/// # Errors
/// The accepted range.
pub fn seed(text: &str) -> Result<u64, String> {
    text.trim().parse().map_err(|_| format!("not a whole number in {SEED_RANGE}"))
}

/// Declares a clap value parser per limit: `fn name(text) -> Result<T, String>`.
macro_rules! parsers {
    ($($f:ident: $limit:ident as f64),* ; $($g:ident: $climit:ident as usize),*) => {
        $(
            #[doc = concat!("Parses a value in [`", stringify!($limit), "`].\n\n# Errors\nThe accepted range.")]
            pub fn $f(text: &str) -> Result<f64, String> {
                $limit.parse(text)
            }
        )*
        $(
            #[doc = concat!("Parses a count in [`", stringify!($climit), "`].\n\n# Errors\nThe accepted range.")]
            pub fn $g(text: &str) -> Result<usize, String> {
                $climit.parse_count(text)
            }
        )*
    };
}

parsers!(
    radius: RADIUS as f64, radius_cm: RADIUS_CM as f64, tau0: TAU0 as f64, rho: RHO as f64,
    alpha: ALPHA as f64, beta: BETA as f64, k: K as f64, deposit: DEPOSIT as f64,
    epsilon: EPSILON as f64, link_timeout: LINK_TIMEOUT as f64, timeout: TIMEOUT as f64,
    time_scale: TIME_SCALE as f64, sensor_range: SENSOR_RANGE as f64, noise: NOISE as f64,
    fault_rate: FAULT_RATE as f64, fault_duration: FAULT_DURATION as f64, threshold: THRESHOLD as f64,
    cell_cm: CELL_CM as f64, query_ms: QUERY_MS as f64, beta_decay: BETA_DECAY as f64, q0: Q0 as f64,
    local_rho: LOCAL_RHO as f64, p_best: P_BEST as f64, patience: PATIENCE as f64,
    clearance: CLEARANCE as f64, persistence: PERSISTENCE as f64, significance: SIGNIFICANCE as f64,
    budget_factor: BUDGET_FACTOR as f64, body_radius_cm: BODY_RADIUS_CM as f64, margin: MARGIN as f64;
    ants: ANTS as usize, epochs: EPOCHS as usize, gamma: GAMMA as usize, max_steps: MAX_STEPS as usize,
    escape_after: ESCAPE_AFTER as usize, runs: RUNS as usize, restart_after: RESTART_AFTER as usize,
    local_search: LOCAL_SEARCH as usize, escape_scale: ESCAPE_SCALE as usize, max_labels: MAX_LABELS as usize,
    reference_labels: REFERENCE_LABELS as usize, smooth_window: SMOOTH_WINDOW as usize, colony_runs: COLONY_RUNS as usize,
    queries: QUERIES as usize, particles: PARTICLES as usize, looks: LOOKS as usize, gif_every: GIF_EVERY as usize
);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_accept_their_ends_and_refuse_the_rest() {
        assert_eq!(timeout("86400"), Ok(86_400.0));
        for bad in ["0", "-1", "1e300", "nan", "NaN", "inf", "-inf", "", "x"] {
            let e = timeout(bad).expect_err(bad);
            assert!(e.contains("(0, 86400] s"), "{bad}: {e}");
        }
        assert_eq!(rho("0"), Ok(0.0));
        assert_eq!(rho("1"), Ok(1.0));
        assert!(rho("1.0000001").is_err());
        assert_eq!(ants("1"), Ok(1));
        for bad in ["0", "-3", "10001", "1e3", "2.5"] {
            assert!(ants(bad).expect_err(bad).contains("[1, 10000]"), "{bad}");
        }
        assert_eq!(fault_duration("0"), Ok(0.0));
        assert!(fault_duration("nan").is_err());
        assert_eq!(TAU0.help("Initial pheromone."), "Initial pheromone. Accepted: (0, 1000000].");
        assert_eq!(fault_after("65535"), Ok(65_535));
        assert_eq!((sim_protocol("1"), sim_protocol("2")), (Ok(1), Ok(2)));
        for bad in ["0", "3", "1.5", "-1"] {
            assert!(sim_protocol(bad).expect_err(bad).contains("[1, 2]"), "{bad}");
        }
        assert!(fault_after("65536").expect_err("too many").contains("[0, 65535] waypoints"));
        assert_eq!(seed("18446744073709551615"), Ok(u64::MAX));
        assert!(seed("-1").expect_err("negative").contains(SEED_RANGE));
    }

    /// Every numeric option of every subcommand shows its accepted range in `--help` (and so is
    /// parsed through this table or a ranged clap parser): a new unbounded number fails here.
    #[test]
    fn every_numeric_option_is_bounded() {
        use std::any::TypeId;
        let numeric = [
            TypeId::of::<usize>(),
            TypeId::of::<u64>(),
            TypeId::of::<u32>(),
            TypeId::of::<u16>(),
            TypeId::of::<u8>(),
            TypeId::of::<i64>(),
            TypeId::of::<i32>(),
            TypeId::of::<f64>(),
            TypeId::of::<f32>(),
        ];
        fn walk(cmd: &clap::Command, path: &str, numeric: &[TypeId], seen: &mut usize, unbounded: &mut Vec<String>) {
            for arg in cmd.get_arguments() {
                let t = arg.get_value_parser().type_id();
                if !arg.get_action().takes_values() || !numeric.iter().any(|n| t == *n) {
                    continue;
                }
                *seen += 1;
                let help = arg.get_help().map(ToString::to_string).unwrap_or_default();
                if !help.contains("Accepted: ") && !help.contains(SEED_RANGE) {
                    unbounded.push(format!("{path} --{}", arg.get_long().unwrap_or("?")));
                }
            }
            for sub in cmd.get_subcommands() {
                walk(sub, &format!("{path} {}", sub.get_name()), numeric, seen, unbounded);
            }
        }
        let (mut seen, mut unbounded) = (0, Vec::new());
        walk(&<crate::cli::Cli as clap::CommandFactory>::command(), "acotc", &numeric, &mut seen, &mut unbounded);
        assert!(seen > 50, "the walk found only {seen} numeric options");
        assert!(unbounded.is_empty(), "numeric options without an accepted range: {unbounded:?}");
    }
}
