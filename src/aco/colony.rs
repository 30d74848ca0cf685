//! The colony's epoch loop: the ants walk, the helpers the parameters switch on improve their
//! routes, the pheromone is updated, and the stop criteria are checked.
//!
//! The colony's state is in `state.rs`, the ants' walk in `walk.rs`, the route shortcut, the
//! corridor search and the relinking's memory in `local.rs`, the pheromone update of each
//! algorithm (SACO/SACOdm, MMAS, ACS) in `update.rs`.

use rand::Rng;

use super::params::{CONVERGED_SHARE, Convergence};
use super::state::Colony;
use super::{AntRecord, Control, EpochRecord, Observer, PlanError, RunResult, StopReason};
use crate::aco::Algorithm;
use crate::fuzzy::CostParts;
use crate::map::Cell;

impl Colony {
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
        let free_cells = self.cs.free_mask().iter().filter(|&&f| f).count();
        let budget = if p.max_steps > 0 { p.max_steps } else { (100 * free_cells).max(10_000) };
        let ends = Ends {
            start,
            s: self.map.index(start),
            t: self.map.index(target),
            d0: crate::map::distance(start, target),
            gamma: p.effective_gamma(),
            budget,
        };
        self.paths.resize_with(p.ants, Vec::new);
        let mut run = RunState {
            best: None,
            history: Vec::with_capacity(p.epochs.min(4096)),
            total_steps: 0,
            escapes: 0,
            restarts: 0,
            cells: Vec::new(),
            costs: vec![None; p.ants],
            walked: vec![Vec::new(); p.ants],
            mmas: super::update::MmasState::default(),
        };
        self.helper_calls = super::HelperCalls::default();
        if p.relink {
            self.forget_routes();
        }
        let mut stop = StopReason::MaxEpochs;
        let mut cancelled = false;
        for epoch in 0..p.epochs {
            let beta = p.effective_beta() * (1.0 - p.beta_decay).powi(epoch.min(i32::MAX as usize) as i32);
            self.refresh_heuristic(target, beta);
            let mut ants = Vec::with_capacity(p.ants);
            for k in 0..p.ants {
                match self.one_ant(k, epoch, beta, &ends, &mut run, rng, observer) {
                    Some(ant) => ants.push(ant),
                    None => {
                        cancelled = true;
                        break;
                    }
                }
            }
            if cancelled {
                stop = StopReason::Cancelled;
                break;
            }
            if p.relink {
                self.relink_epoch(&run.walked, &mut run.costs, &mut run.best, (ends.s, ends.t), ends.d0, epoch);
            }
            let best_ref = run.best.as_ref().map(|(path, c, e)| (path.as_slice(), c.cost, *e));
            match p.algorithm {
                Algorithm::Saco | Algorithm::Sacodm => self.update_ant_system(&run.costs, ends.d0),
                Algorithm::Mmas => self.update_mmas(&run.costs, best_ref, ends.d0, epoch, &mut run.mmas),
                Algorithm::Acs => self.update_acs(best_ref, ends.d0),
            }
            observer.pheromone(epoch, &self.tau);
            let done: Vec<f64> = run.costs.iter().flatten().map(|c| c.cost).collect();
            let record = EpochRecord {
                epoch,
                best_cost: done.iter().copied().reduce(f64::min),
                mean_cost: (!done.is_empty()).then(|| done.iter().sum::<f64>() / done.len() as f64),
                best_so_far: run.best.as_ref().map(|(_, c, _)| c.cost),
                reached: done.len(),
                ants,
            };
            let control = observer.epoch(&record);
            run.history.push(record);
            if control == Control::Stop {
                stop = StopReason::Observer;
                break;
            }
            if let Some(why) = self.after_epoch(epoch, done.len(), ends.gamma, &mut run) {
                stop = why;
                break;
            }
        }
        let epochs_run = run.history.len();
        match run.best {
            Some((path, cost, best_epoch)) => Ok(RunResult {
                path: path.iter().map(|&i| self.map.cell(i as usize)).collect(),
                cost,
                start,
                target,
                epochs_run,
                best_epoch,
                stop,
                total_steps: run.total_steps,
                escapes: run.escapes,
                restarts: run.restarts,
                helper_calls: self.helper_calls,
                history: run.history,
            }),
            None if cancelled => Err(PlanError::Cancelled),
            None => Err(PlanError::BudgetExhausted { ants: p.ants * epochs_run, steps: budget }),
        }
    }

    /// Ant `k` of `epoch` walks (a backward ant from the target, when the parameters have them),
    /// the helpers the parameters switch on improve its route, and the route is judged and
    /// compared with the best so far. `None` when the walk was cancelled.
    #[allow(clippy::too_many_arguments)]
    fn one_ant<R: Rng + ?Sized, O: Observer + ?Sized>(
        &mut self,
        k: usize,
        epoch: usize,
        beta: f64,
        ends: &Ends,
        run: &mut RunState,
        rng: &mut R,
        observer: &mut O,
    ) -> Option<AntRecord> {
        let p = &self.params;
        let (smooth, local_search, relink, objective, keep) =
            (p.smooth, p.local_search, p.relink, p.objective, p.keep_routes);
        let (s, t) = (ends.s, ends.t);
        let walk = if p.bidirectional && k % 2 == 1 {
            // A backward ant: from the target to the start, guided towards the start; its
            // route, reversed, is judged and deposited like any other (pheromone is on nodes).
            self.swap_heuristic();
            self.refresh_heuristic(ends.start, beta);
            let walk = self.walk(k, t, s, ends.gamma, ends.budget, rng, observer);
            self.swap_heuristic();
            self.paths[k].reverse();
            walk
        } else {
            self.walk(k, s, t, ends.gamma, ends.budget, rng, observer)
        };
        run.total_steps += walk.steps as u64;
        run.escapes += usize::from(walk.escaped);
        if walk.cancelled {
            return None;
        }
        run.walked[k].clear();
        if walk.reached && relink {
            run.walked[k].extend_from_slice(&self.paths[k]);
        }
        if walk.reached && smooth {
            self.shortcut(k);
        }
        if walk.reached && local_search > 0 {
            self.corridor_search(k, local_search);
        }
        run.costs[k] = if walk.reached {
            run.cells.clear();
            run.cells.extend(self.paths[k].iter().map(|&i| self.map.cell(i as usize)));
            Some(self.judge(&self.paths[k], &run.cells, ends.d0))
        } else {
            None
        };
        if let Some(c) = run.costs[k]
            && run.best.as_ref().is_none_or(|(_, b, _)| objective.better(&c, b))
        {
            run.best = Some((self.paths[k].clone(), c, epoch));
        }
        Some(AntRecord {
            path: (keep && walk.reached).then(|| run.cells.clone()),
            cost: run.costs[k],
            steps: walk.steps,
            escaped: walk.escaped,
        })
    }

    /// The stop criteria after `epoch` (`reached` ants reached the target): an acceptable cost,
    /// the patience, convergence; MMAS restarts instead of stopping when it stagnated or converged
    /// after an improving restart. `Some` reason when the run ends here.
    fn after_epoch(&mut self, epoch: usize, reached: usize, gamma: usize, run: &mut RunState) -> Option<StopReason> {
        let p = &self.params;
        let best = &run.best;
        if let (Some(eps), Some((_, b, _))) = (p.acceptable_cost, best)
            && b.cost < eps
        {
            return Some(StopReason::Acceptable);
        }
        if p.patience > 0.0
            && let Some((_, _, e)) = best
        {
            let limit = ((p.patience * p.epochs as f64).ceil() as usize).max(super::params::MIN_PATIENCE);
            if epoch >= e + limit {
                return Some(StopReason::Stalled);
            }
        }
        let same_route = p.stop_when_converged
            && p.ants >= 2
            && reached == p.ants
            && self.paths[1..].iter().all(|q| *q == self.paths[0]);
        let (convergence, algorithm, restart_after) = (p.convergence, p.algorithm, p.restart_after);
        let converged = same_route
            && match convergence {
                Convergence::SameRoute => true,
                Convergence::Pheromone => {
                    best.as_ref().is_some_and(|(b, _, _)| *b == self.paths[0])
                        && self.repeat_probability(&self.paths[0].clone(), gamma) >= CONVERGED_SHARE
                }
            };
        let mmas = &mut run.mmas;
        let stagnant = algorithm == Algorithm::Mmas
            && restart_after > 0
            && run.best.as_ref().is_some_and(|(_, _, e)| epoch >= e + restart_after)
            && epoch >= mmas.restarted_at + restart_after;
        if algorithm == Algorithm::Mmas && (converged || stagnant) {
            // MMAS: re-initialise instead of stopping, unless the last restart found nothing better.
            let improved = run.best.as_ref().is_some_and(|(_, _, e)| *e > mmas.restarted_at || run.restarts == 0);
            if converged && !improved {
                return Some(converged_stop(convergence));
            }
            self.restart_mmas(mmas);
            mmas.restarted_at = epoch;
            run.restarts += 1;
        } else if converged {
            return Some(converged_stop(convergence));
        }
        None
    }
}

/// What a run keeps fixed: its ends and the walk's memory and step budget.
struct Ends {
    start: Cell,
    /// The start's and the target's node.
    s: usize,
    t: usize,
    /// The straight-line distance start–target (the FIS's `D0`).
    d0: f64,
    /// Memory γ as used.
    gamma: usize,
    /// An ant's step budget.
    budget: usize,
}

/// What a run accumulates over its epochs.
struct RunState {
    /// The best route so far (nodes), its cost parts and the epoch that found it.
    best: Option<(Vec<u32>, CostParts, usize)>,
    history: Vec<EpochRecord>,
    total_steps: u64,
    escapes: usize,
    restarts: usize,
    /// A buffer for a route's cells.
    cells: Vec<Cell>,
    /// The epoch's ants' route costs (`None` for an ant that did not reach the target).
    costs: Vec<Option<CostParts>>,
    /// The ants' routes as walked (before any local search), for relinking.
    walked: Vec<Vec<u32>>,
    mmas: super::update::MmasState,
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

/// The stop reason of a run that converged under `rule`.
fn converged_stop(rule: Convergence) -> StopReason {
    match rule {
        Convergence::Pheromone => StopReason::Converged,
        Convergence::SameRoute => StopReason::SameRoute,
    }
}
