//! Automatic parameter choice (the paper's §6: "a system that automatically infers
//! these values could be for future work").
//!
//! - [`eval`]: the one evaluator of a colony on scenario queries (shared with `acotc scen`).
//! - [`space`]: the search space and its TPE samplers.
//! - [`search`]: the trial loop, with a cancel flag and a progress callback.
//!
//! The search minimises the mean length ratio to the optimum on the training queries (a failed
//! query counts as [`eval::UNANSWERED_RATIO`]) subject to a mean planning time per query within
//! the budget, measured (so it depends on the machine's load). The colony of query `i` runs with
//! seed `seed + i`, so the figures of a parameter set are repeatable; the choice of points is
//! repeatable too as long as the budget does not decide between two trials. The defaults
//! (`Params::default()`) are trial 0, and a trial replaces the choice only when it is within the
//! budget, scores no worse than the defaults on the training queries, and scores better than the
//! choice (or ties it while the choice is the defaults over the budget). When the budget allows
//! at least 1.5 × the defaults' time, the first trials are the defaults with more ants, more
//! epochs, or both ([`search::scaled_defaults`]); then TPE's points. Before the end, the best
//! [`search::CONFIRM_CANDIDATES`] such trials and the defaults are scored again with
//! [`DEFAULT_CONFIRM`] other colony seeds, and the lowest mean over all seeds is chosen (a trial
//! only when it beats the defaults' mean): the lowest of many noisy first scores is partly luck.

pub mod eval;
pub mod search;
pub mod space;

pub use eval::{Figures, Query, QueryOutcome, QuerySet};
pub use search::{Event, Trial, TuneConfig, TuneReport, tune};

/// Colony seeds beyond the first that `acotc tune` and the window's Tune panel confirm the best
/// trials with ([`TuneConfig::confirm`]).
pub const DEFAULT_CONFIRM: usize = 2;
pub use space::Space;
