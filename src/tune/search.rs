//! The trial loop of `acotc tune`: the defaults first, then TPE-chosen points, each scored on
//! the training queries with fixed seeds; stops early on the cancel flag, keeping the best so far.

use std::sync::atomic::{AtomicBool, Ordering};

use rand::SeedableRng;

use super::eval::{self, Figures, QuerySet};
use super::space::Space;
use crate::aco::{Algorithm, Params};

/// What to search and how.
#[derive(Clone, Debug)]
pub struct TuneConfig {
    /// The algorithms searched (all four when empty).
    pub algorithms: Vec<Algorithm>,
    /// Trials after the defaults.
    pub trials: usize,
    /// The budget: the mean planning time per query must be at most this (ms).
    pub budget_ms: Option<f64>,
    /// Instead of `budget_ms`: at most this many times the defaults' mean time per query,
    /// measured in the same search (trial 0), so both are timed under the same load.
    pub budget_defaults: Option<f64>,
    /// Seed of the search and of the colonies (query `i` runs with `seed + i`).
    pub seed: u64,
    /// Threads for the queries of a trial.
    pub jobs: usize,
}

/// One evaluated trial.
#[derive(Clone, Debug)]
pub struct Trial {
    /// 0 for the defaults, then 1, 2, …
    pub number: usize,
    /// Its parameters.
    pub params: Params,
    /// Its figures on the training queries.
    pub figures: Figures,
    /// Whether its mean time per query is within the budget.
    pub within_budget: bool,
}

impl Trial {
    /// What the samplers are told: the score, plus a penalty over the budget.
    fn value(&self, budget_ms: Option<f64>) -> f64 {
        match budget_ms {
            Some(b) if !self.within_budget => self.figures.score + 1.0 + (self.figures.mean_ms / b - 1.0).min(100.0),
            _ => self.figures.score,
        }
    }
}

/// What the search heard, for a progress display.
#[derive(Debug)]
pub enum Event<'a> {
    /// A query of trial `trial` finished (`done` of `total`).
    Query {
        /// The trial number.
        trial: usize,
        /// Queries finished.
        done: usize,
        /// Queries in the trial.
        total: usize,
    },
    /// A trial finished; `best` is the choice so far.
    Trial {
        /// The trial.
        trial: &'a Trial,
        /// The parameters that would be chosen now.
        best: &'a Trial,
    },
}

/// The outcome of a search.
#[derive(Clone, Debug)]
pub struct TuneReport {
    /// The defaults' trial (number 0).
    pub defaults: Trial,
    /// The other trials, in order.
    pub trials: Vec<Trial>,
    /// The chosen trial (the defaults unless a trial within the budget scored better).
    pub chosen: Trial,
    /// Whether the search was cancelled before its last trial.
    pub cancelled: bool,
    /// The budget used, ms per query.
    pub budget_ms: Option<f64>,
}

impl TuneReport {
    /// Why the chosen parameters were chosen, in one line.
    pub fn why(&self) -> String {
        let budget_ms = self.budget_ms;
        let d = &self.defaults;
        if self.chosen.number == 0 {
            match budget_ms {
                Some(b) if !d.within_budget => format!(
                    "kept the defaults: over the budget ({:.3} ms > {b} ms per query), but no trial within it scored as well on the training queries",
                    d.figures.mean_ms
                ),
                _ => "kept the defaults: no trial within the budget scored better on the training queries".to_string(),
            }
        } else if self.chosen.figures.score >= d.figures.score {
            format!(
                "trial {} ties the defaults on the training queries ({:.4}) within the budget, which the defaults exceed",
                self.chosen.number, d.figures.score
            )
        } else {
            format!(
                "trial {} scored {:.4} on the training queries against the defaults' {:.4}",
                self.chosen.number, self.chosen.figures.score, d.figures.score
            )
        }
    }
}

/// The better of the choice so far and `t`: `t` when it is within the budget, never worse than
/// the defaults on the training queries, and either scores lower than the choice or the choice
/// (the defaults) is over the budget.
fn better<'a>(chosen: &'a Trial, t: &'a Trial, defaults: &Trial) -> &'a Trial {
    let lower =
        t.figures.score < chosen.figures.score || (!chosen.within_budget && t.figures.score <= chosen.figures.score);
    if t.within_budget && lower && t.figures.score <= defaults.figures.score { t } else { chosen }
}

/// Evaluates `params` on every query of `set`; `None` when cancelled before the end.
pub fn evaluate_figures(
    set: &QuerySet,
    params: &Params,
    seed: u64,
    jobs: usize,
    cancel: &AtomicBool,
    on_query: &mut dyn FnMut(usize),
) -> Option<Figures> {
    let mut done = 0;
    let outcomes = eval::evaluate(
        set,
        params,
        seed,
        jobs,
        |_| {
            done += 1;
            on_query(done);
        },
        || cancel.load(Ordering::Relaxed),
    );
    Figures::of(&set.queries, &outcomes)
}

/// Searches for the parameters with the lowest score on `train` within the budget.
/// `None` when cancelled before the defaults were measured.
pub fn tune(
    train: &QuerySet,
    cfg: &TuneConfig,
    cancel: &AtomicBool,
    progress: &mut dyn FnMut(Event<'_>),
) -> Option<TuneReport> {
    let mut space = Space::new(&cfg.algorithms);
    let mut rng = rand_pcg::Pcg64::seed_from_u64(cfg.seed);
    let total = train.queries.len();
    let measure = |number: usize, params: &Params, progress: &mut dyn FnMut(Event<'_>)| {
        let mut on_query = |done| progress(Event::Query { trial: number, done, total });
        let figures = evaluate_figures(train, params, cfg.seed, cfg.jobs, cancel, &mut on_query)?;
        Some(Trial { number, params: params.clone(), figures, within_budget: true })
    };
    let mut defaults = measure(0, &Params::default(), progress)?;
    let budget_ms = cfg.budget_defaults.map(|f| f * defaults.figures.mean_ms).or(cfg.budget_ms);
    let within = |t: &mut Trial| t.within_budget = budget_ms.is_none_or(|b| t.figures.mean_ms <= b);
    within(&mut defaults);
    if space.algorithms().contains(&defaults.params.algorithm) {
        space.tell(&space.point(&defaults.params), defaults.value(budget_ms));
    }
    progress(Event::Trial { trial: &defaults, best: &defaults });
    let mut trials: Vec<Trial> = Vec::new();
    let mut chosen = defaults.clone();
    let mut cancelled = false;
    for number in 1..=cfg.trials {
        if cancel.load(Ordering::Relaxed) {
            cancelled = true;
            break;
        }
        let point = space.ask(&mut rng);
        let params = space.params(&point);
        let Some(mut t) = measure(number, &params, progress) else {
            cancelled = true;
            break;
        };
        within(&mut t);
        space.tell(&point, t.value(budget_ms));
        chosen = better(&chosen, &t, &defaults).clone();
        progress(Event::Trial { trial: &t, best: &chosen });
        trials.push(t);
    }
    Some(TuneReport { defaults, trials, chosen, cancelled, budget_ms })
}
