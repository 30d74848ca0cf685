//! The pheromone update after each epoch, one rule per algorithm.
//!
//! - SACO / SACOdm (the paper, eq. 8–9): every node evaporates, `τ ← (1 − ρ) τ`; each ant that
//!   reached the target adds `Q · ξ0 / f` to every node of its route.
//! - MMAS (Stützle & Hoos 2000): evaporation as above; only one ant deposits — the iteration-best,
//!   or the best-so-far on a schedule that grows from every 5th epoch to every epoch over the run;
//!   τ is clamped to `[τmin, τmax]` with `τmax = Q · ξ0 / (ρ · f_best)` and
//!   `τmin = τmax (1 − p_best^(1/n)) / ((avg − 1) p_best^(1/n))`, `n` the best route's node count
//!   and `avg` = 4 (half the eight moves); the field starts at τmax once a first route exists and
//!   is re-initialised to τmax on stagnation (see `Colony::run`).
//! - ACS (Dorigo & Gambardella 1997): the local update happens while walking (`walk.rs`); after
//!   the epoch only the nodes of the best-so-far route change, `τ ← (1 − ρ) τ + ρ · Q · ξ0 / f_best`.

use super::state::{Colony, TAU_FLOOR};
use crate::fuzzy::CostParts;

/// The MMAS bounds and restart bookkeeping of one run.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct MmasState {
    /// `[τmin, τmax]` once a first route exists.
    pub(super) bounds: Option<(f64, f64)>,
    /// The epoch of the last re-initialisation (0 at the start).
    pub(super) restarted_at: usize,
}

/// Average branching used by τmin: half of the eight moves.
const MMAS_AVG: f64 = 4.0;

impl Colony {
    fn evaporate(&mut self) {
        let keep = 1.0 - self.params.rho;
        for tau in &mut self.tau {
            *tau = (*tau * keep).max(TAU_FLOOR);
        }
    }

    /// The paper's update (eq. 8, eq. 9).
    pub(super) fn update_ant_system(&mut self, costs: &[Option<CostParts>], d0: f64) {
        self.evaporate();
        for (k, c) in costs.iter().enumerate() {
            if let Some(c) = c {
                let delta = self.params.deposit * d0.max(1.0) / c.cost;
                for &i in &self.paths[k] {
                    self.tau[i as usize] += delta;
                }
            }
        }
        self.refresh_tau_alpha();
    }

    /// MMAS: one depositing ant, bounded pheromone.
    pub(super) fn update_mmas(
        &mut self,
        costs: &[Option<CostParts>],
        best: Option<(&[u32], f64, usize)>,
        d0: f64,
        epoch: usize,
        state: &mut MmasState,
    ) {
        let Some((best_route, best_cost, _)) = best else {
            self.evaporate();
            self.refresh_tau_alpha();
            return;
        };
        let q = self.params.deposit * d0.max(1.0);
        let rho = self.params.rho.max(1e-6);
        let tau_max = q / (rho * best_cost);
        let root = self.params.p_best.powf(1.0 / best_route.len().max(2) as f64);
        let tau_min = (tau_max * (1.0 - root) / ((MMAS_AVG - 1.0) * root)).clamp(TAU_FLOOR, tau_max);
        if state.bounds.is_none() {
            // The first route: start the field at τmax (MMAS's optimistic initialisation).
            self.tau.fill(tau_max);
        }
        state.bounds = Some((tau_min, tau_max));
        // Schedule: the best-so-far ant deposits every `f`-th epoch, f shrinking from 5 to 1.
        let frac = epoch as f64 / self.params.epochs.max(1) as f64;
        let every = (5.0 * (1.0 - frac)).ceil().max(1.0) as usize;
        let objective = self.params.objective;
        let iteration_best = costs
            .iter()
            .enumerate()
            .filter_map(|(k, c)| c.map(|c| (k, c)))
            .min_by(|a, b| objective.compare(&a.1, &b.1))
            .map(|(k, c)| (k, c.cost));
        let use_best_so_far = epoch.is_multiple_of(every) || iteration_best.is_none();
        let (route, cost): (&[u32], f64) = match iteration_best {
            Some((k, c)) if !use_best_so_far => (&self.paths[k], c),
            _ => (best_route, best_cost),
        };
        // One pass: evaporate, clamp, and τ^α; then the deposit on the route's nodes.
        let (keep, a) = (1.0 - self.params.rho, self.params.alpha);
        for (t, ta) in self.tau.iter_mut().zip(self.tau_alpha.iter_mut()) {
            *t = (*t * keep).clamp(tau_min, tau_max);
            *ta = super::state::tau_pow(*t, a);
        }
        let delta = q / cost;
        for &i in route {
            let t = &mut self.tau[i as usize];
            *t = (*t + delta).clamp(tau_min, tau_max);
            self.tau_alpha[i as usize] = super::state::tau_pow(*t, a);
        }
    }

    /// MMAS re-initialisation: every node back to τmax (τ0 before any route exists).
    pub(super) fn restart_mmas(&mut self, state: &MmasState) {
        let top = state.bounds.map_or(self.params.tau0, |(_, hi)| hi);
        self.tau.fill(top);
        self.refresh_tau_alpha();
    }

    /// ACS global update on the best-so-far route.
    pub(super) fn update_acs(&mut self, best: Option<(&[u32], f64, usize)>, d0: f64) {
        if let Some((route, cost, _)) = best {
            let rho = self.params.rho;
            let delta = self.params.deposit * d0.max(1.0) / cost;
            for &i in route {
                let t = &mut self.tau[i as usize];
                *t = ((1.0 - rho) * *t + rho * delta).max(TAU_FLOOR);
            }
        }
        self.refresh_tau_alpha();
    }
}
