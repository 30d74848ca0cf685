//! The trial loop of `acotc tune`: the defaults first, then TPE-chosen points, each scored on
//! the training queries with fixed seeds; stops early on the cancel flag, keeping the best so far.
//! Then a confirmation: the best few trials and the defaults are scored again with other colony
//! seeds, and the choice is the one best over all its seeds (the lowest of 40 noisy scores is
//! partly luck: the winner's curse).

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
    /// Colony seeds beyond the first on which the best [`CONFIRM_CANDIDATES`] trials and the
    /// defaults are scored again before one is chosen (0: the lowest first score wins).
    pub confirm: usize,
    /// Search pure colonies only ([`Params::pure`]): the defaults are `Params::pure` of the
    /// default algorithm, and every candidate keeps every helper off.
    pub pure: bool,
}

impl TuneConfig {
    /// Trial 0: [`Params::default()`], or with [`TuneConfig::pure`] the pure settings of the
    /// default algorithm.
    pub fn defaults(&self) -> Params {
        if self.pure { Params::pure(Algorithm::default()) } else { Params::default() }
    }
}

/// How many of the best trials within the budget the confirmation scores again.
pub const CONFIRM_CANDIDATES: usize = 5;

/// The colony seed of confirmation round `round` (1, 2, …): far from the first round's
/// `seed + i`, so that no query runs with a seed it ran with before.
pub fn confirm_seed(seed: u64, round: usize) -> u64 {
    seed.wrapping_add(1_000_003 * round as u64)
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
    /// Its scores with the confirmation's other colony seeds (empty when it was not confirmed).
    pub confirmed: Vec<f64>,
}

impl Trial {
    /// Its mean score over every seed it was scored with.
    pub fn mean_score(&self) -> f64 {
        (self.figures.score + self.confirmed.iter().sum::<f64>()) / (1 + self.confirmed.len()) as f64
    }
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
    /// The chosen trial: the defaults unless a trial within the budget scored better on the
    /// training queries (with a confirmation, better on the mean over every colony seed).
    pub chosen: Trial,
    /// Whether the search was cancelled before its last trial (or during the confirmation).
    pub cancelled: bool,
    /// The trials the confirmation scored again (numbers; the defaults are 0), in the order
    /// of their first scores.
    pub confirmed: Vec<usize>,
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
                _ if !self.confirmed.is_empty() => format!(
                    "kept the defaults: the best {} trials within the budget, scored again over {} colony seeds, did not beat their {:.4}",
                    self.confirmed.len(),
                    1 + d.confirmed.len(),
                    d.mean_score()
                ),
                _ => "kept the defaults: no trial within the budget scored better on the training queries".to_string(),
            }
        } else if self.chosen.figures.score >= d.figures.score {
            format!(
                "trial {} ties the defaults on the training queries ({:.4}) within the budget, which the defaults exceed",
                self.chosen.number, d.figures.score
            )
        } else if !self.chosen.confirmed.is_empty() {
            format!(
                "trial {} scored {:.4} on the training queries against the defaults' {:.4}, and {:.4} against {:.4} over {} colony seeds",
                self.chosen.number,
                self.chosen.figures.score,
                d.figures.score,
                self.chosen.mean_score(),
                d.mean_score(),
                1 + self.chosen.confirmed.len()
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
    let mut space = if cfg.pure { Space::pure(&cfg.algorithms) } else { Space::new(&cfg.algorithms) };
    let mut rng = rand_pcg::Pcg64::seed_from_u64(cfg.seed);
    let total = train.queries.len();
    let measure = |number: usize, params: &Params, progress: &mut dyn FnMut(Event<'_>)| {
        let mut on_query = |done| progress(Event::Query { trial: number, done, total });
        let figures = evaluate_figures(train, params, cfg.seed, cfg.jobs, cancel, &mut on_query)?;
        Some(Trial { number, params: params.clone(), figures, within_budget: true, confirmed: Vec::new() })
    };
    let mut defaults = measure(0, &cfg.defaults(), progress)?;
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
    // The first trials: the defaults given more of the budget, when it allows more work (the
    // natural first guesses), then the points TPE asks for.
    let mut warm: std::collections::VecDeque<Params> =
        if space.algorithms().contains(&defaults.params.algorithm) && defaults.within_budget {
            scaled_defaults(&defaults.params, budget_ms.map(|b| b / defaults.figures.mean_ms)).into()
        } else {
            Default::default()
        };
    for number in 1..=cfg.trials {
        if cancel.load(Ordering::Relaxed) {
            cancelled = true;
            break;
        }
        let (point, params) = match warm.pop_front() {
            Some(p) => (space.point(&p), p),
            None => {
                let point = space.ask(&mut rng);
                let params = space.params(&point);
                (point, params)
            }
        };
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
    let mut confirmed = Vec::new();
    if !cancelled && cfg.confirm > 0 {
        match confirm(train, cfg, cancel, progress, &mut defaults, &mut trials) {
            Some((c, numbers)) => {
                chosen = c;
                confirmed = numbers;
            }
            None => cancelled = true,
        }
    }
    Some(TuneReport { defaults, trials, chosen, cancelled, budget_ms, confirmed })
}

/// The defaults with more ants, more epochs, or both, for a budget `factor` times their own
/// time per query (none below 1.5: no room; each scaled by 0.8 of it, since the time does not
/// grow quite linearly and a trial over the budget is wasted), inside the search space's ranges.
pub fn scaled_defaults(defaults: &Params, factor: Option<f64>) -> Vec<Params> {
    let Some(f) = factor.filter(|f| f.is_finite() && *f >= 1.5) else { return Vec::new() };
    let g = 0.8 * f;
    let (ants_hi, epochs_hi) = (super::space::Dim::Ants.range().2, super::space::Dim::Epochs.range().2);
    let scale = |n: usize, by: f64, hi: f64| ((n as f64 * by).round()).clamp(1.0, hi) as usize;
    let with = |ants: f64, epochs: f64| Params {
        ants: scale(defaults.ants, ants, ants_hi),
        epochs: scale(defaults.epochs, epochs, epochs_hi),
        ..defaults.clone()
    };
    let mut v: Vec<Params> = vec![with(1.0, g), with(g, 1.0), with(g.sqrt(), g.sqrt())];
    v.dedup_by(|a, b| a.ants == b.ants && a.epochs == b.epochs);
    v.retain(|p| p.ants != defaults.ants || p.epochs != defaults.epochs);
    v
}

/// Scores the defaults and the best [`CONFIRM_CANDIDATES`] trials (within the budget, never
/// worse than the defaults on the first seeds) again with `cfg.confirm` other colony seeds, and
/// returns the one with the lowest mean score over all its seeds — a trial only when that mean is
/// below the defaults' — with the numbers of the trials scored again. `None` when cancelled (the
/// choice so far stands).
fn confirm(
    train: &QuerySet,
    cfg: &TuneConfig,
    cancel: &AtomicBool,
    progress: &mut dyn FnMut(Event<'_>),
    defaults: &mut Trial,
    trials: &mut [Trial],
) -> Option<(Trial, Vec<usize>)> {
    let mut order: Vec<usize> = (0..trials.len())
        .filter(|&i| trials[i].within_budget && trials[i].figures.score <= defaults.figures.score)
        .collect();
    order.sort_by(|&a, &b| trials[a].figures.score.total_cmp(&trials[b].figures.score));
    order.truncate(CONFIRM_CANDIDATES);
    if order.is_empty() {
        return Some((defaults.clone(), Vec::new()));
    }
    let total = train.queries.len();
    let again = |t: &mut Trial, progress: &mut dyn FnMut(Event<'_>)| -> Option<()> {
        for round in 1..=cfg.confirm {
            let number = t.number;
            let mut on_query = |done| progress(Event::Query { trial: number, done, total });
            let f = evaluate_figures(train, &t.params, confirm_seed(cfg.seed, round), cfg.jobs, cancel, &mut on_query)?;
            t.confirmed.push(f.score);
        }
        Some(())
    };
    again(defaults, progress)?;
    for &i in &order {
        again(&mut trials[i], progress)?;
    }
    let best = order.iter().map(|&i| &trials[i]).min_by(|a, b| a.mean_score().total_cmp(&b.mean_score()));
    let chosen = match best {
        Some(t) if t.mean_score() < defaults.mean_score() || !defaults.within_budget => t.clone(),
        _ => defaults.clone(),
    };
    Some((chosen, order.iter().map(|&i| trials[i].number).collect()))
}
