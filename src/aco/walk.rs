//! One ant's walk (§3 steps 2–5, §4): transition rule, memory γ, dead ends, loop erasure and the
//! stagnation escape; the distance influence η; the convergence measure.

use rand::{Rng, RngExt};

use super::params::{DETOUR_SIGMA, DistanceForm};
use super::state::Colony;
use super::{Algorithm, Observer};
use crate::map::{DIRS, step_len};

/// How often (in ant steps) a walk asks the observer whether to cancel.
const CANCEL_POLL: usize = 4096;

/// How one walk ended.
pub(super) struct Walk {
    pub(super) reached: bool,
    pub(super) escaped: bool,
    pub(super) cancelled: bool,
    pub(super) steps: usize,
}

impl Colony {
    /// One ant's walk from `s` to `t`, leaving its loop-free route in `self.paths[k]`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn walk<R: Rng + ?Sized, O: Observer + ?Sized>(
        &mut self,
        k: usize,
        s: usize,
        t: usize,
        gamma: usize,
        budget: usize,
        rng: &mut R,
        observer: &mut O,
    ) -> Walk {
        let mut path = std::mem::take(&mut self.paths[k]);
        path.clear();
        path.push(s as u32);
        self.in_path[s] = 1;
        // A fresh memory: marks from earlier ants carry an older stamp.
        self.next_stamp();
        let mut marks = 0usize;
        let mut cur = s;
        let mut steps = 0usize;
        let mut weights = [0.0f64; 8];
        // Heading persistence: row `h` holds each move's factor after a move in direction `h`
        // (row 8: no heading yet, or a step back out of a dead end), so the inner loop multiplies
        // by a table entry instead of branching.
        let turn = turn_table(self.params.persistence);
        let persist = self.params.persistence > 0.0;
        let mut heading = NO_HEADING;
        let mut result = Walk { reached: false, cancelled: false, escaped: false, steps: 0 };
        let escape_at = self.escape_step(budget);
        while cur != t {
            if steps >= budget {
                break;
            }
            if steps == escape_at && !result.escaped {
                // Stagnation escape: half the budget is gone, so the rest of the walk is a
                // depth-first search with the same weights. Every node of the route so far, and
                // each node entered from now on, stays marked; a dead end steps back along the
                // route. That reaches the target within 2 × (free cells) further steps.
                result.escaped = true;
                self.next_stamp();
                for &i in &path {
                    self.mark[i as usize] = self.stamp;
                }
            }
            if steps % CANCEL_POLL == CANCEL_POLL - 1 && observer.cancelled() {
                result.cancelled = true;
                break;
            }
            steps += 1;
            if self.heur_version[cur] != self.version {
                self.fill_heuristic(cur);
            }
            let marked_only = gamma > 0 || result.escaped;
            let (total, count) = self.move_weights(cur, marked_only, &turn[heading], &mut weights);
            // The move taken (`NO_HEADING` for a step back out of a dead end).
            let mut taken = NO_HEADING;
            let next = if count == 0 {
                if path.len() >= 2 {
                    // Dead end (§3 step 4): step back to the predecessor.
                    path[path.len() - 2] as usize
                } else if result.escaped {
                    // The search has exhausted everything reachable: cannot happen when the
                    // target is reachable, which `check_endpoints` made sure of.
                    break;
                } else {
                    // Boxed in at the start by its own memory: release the marks and retry.
                    self.next_stamp();
                    marks = 0;
                    continue;
                }
            } else {
                taken = self.choose_move(&weights, total, rng);
                (cur as isize + self.offsets[taken]) as usize
            };
            if persist {
                heading = if taken == NO_HEADING {
                    // A step back keeps its direction as the heading, as every other move does.
                    self.offsets.iter().position(|&o| cur as isize + o == next as isize).unwrap_or(NO_HEADING)
                } else {
                    taken
                };
            }
            // Memory (§4): the node just left is marked as an obstacle; once γ nodes are marked,
            // the marks are released before a new one is made.
            if result.escaped {
                self.mark[next] = self.stamp;
            } else if gamma > 0 {
                if marks >= gamma {
                    self.next_stamp();
                    marks = 0;
                }
                self.mark[cur] = self.stamp;
                marks += 1;
            }
            self.enter(&mut path, next);
            cur = next;
        }
        result.reached = cur == t && !result.cancelled;
        result.steps = steps;
        for &i in &path {
            self.in_path[i as usize] = 0;
        }
        self.paths[k] = path;
        result
    }

    /// The step at which a walk turns into the stagnation escape's depth-first search (see
    /// [`crate::aco::Params::escape_after`]).
    fn escape_step(&self, budget: usize) -> usize {
        match self.params.escape_after {
            0 if self.params.effective_beta() > 0.0 => {
                (self.params.escape_scale * (self.map.width() + self.map.height())).min(budget / 2)
            }
            0 => budget / 2,
            n => n.min(budget),
        }
    }

    /// The transition rule's weights `τ_j^α η_ij · turn_d` of the eight moves out of `cur` into
    /// `weights` (0 for a move the C-space forbids, or onto a node the memory marks when
    /// `marked_only`); returns their sum and how many are positive.
    #[inline(always)]
    fn move_weights(&self, cur: usize, marked_only: bool, turn: &[f64; 8], weights: &mut [f64; 8]) -> (f64, usize) {
        let m = self.cs.moves(cur);
        let mut total = 0.0;
        let mut count = 0;
        for (d, wd) in weights.iter_mut().enumerate() {
            *wd = 0.0;
            if m & (1 << d) == 0 {
                continue;
            }
            let j = (cur as isize + self.offsets[d]) as usize;
            if marked_only && self.mark[j] == self.stamp {
                continue;
            }
            let w = self.heur[8 * cur + d] * self.tau_alpha[j] * turn[d];
            *wd = if w > 0.0 && w.is_finite() { w } else { f64::MIN_POSITIVE };
            total += *wd;
            count += 1;
        }
        (total, count)
    }

    /// The move an ant takes given the weights (`total` their sum, some positive): ACS's
    /// pseudo-random-proportional rule takes the heaviest with probability q0; otherwise a move
    /// is drawn in proportion to its weight.
    #[inline(always)]
    fn choose_move<R: Rng + ?Sized>(&self, weights: &[f64; 8], total: f64, rng: &mut R) -> usize {
        if self.params.algorithm == Algorithm::Acs && rng.random::<f64>() < self.params.q0 {
            // ACS: the pseudo-random-proportional rule's greedy branch.
            let mut d = 0;
            for (e, &we) in weights.iter().enumerate() {
                if we > weights[d] {
                    d = e;
                }
            }
            return d;
        }
        let mut u = rng.random::<f64>() * total;
        let mut pick = None;
        for (d, &wd) in weights.iter().enumerate() {
            if wd > 0.0 {
                pick = Some(d);
                if u < wd {
                    break;
                }
                u -= wd;
            }
        }
        pick.expect("count > 0 means some weight is positive")
    }

    /// The ant enters node `next`: ACS's local update lowers its pheromone towards τ0, and the
    /// route grows by it or, when the route already holds it, loses the loop back to it (cycle
    /// removal).
    #[inline(always)]
    fn enter(&mut self, path: &mut Vec<u32>, next: usize) {
        if self.params.algorithm == Algorithm::Acs {
            // ACS local update: the node entered loses some pheromone towards τ0.
            let xi = self.params.local_rho;
            let t = (1.0 - xi) * self.tau[next] + xi * self.params.tau0;
            self.tau[next] = t;
            self.tau_alpha[next] = super::state::tau_pow(t, self.params.alpha);
        }
        let pos = self.in_path[next];
        if pos != 0 {
            for &i in &path[pos as usize..] {
                self.in_path[i as usize] = 0;
            }
            path.truncate(pos as usize);
        } else {
            path.push(next as u32);
            self.in_path[next] = path.len() as u32;
        }
    }

    /// Computes `η` for the eight moves out of cell `i` (see [`DistanceForm`]).
    fn fill_heuristic(&mut self, i: usize) {
        self.heur_version[i] = self.version;
        let target = self.heur_target.unwrap_or(self.map.target());
        let w = self.map.width();
        let beta = self.beta_now;
        let xi = |x: i32, y: i32| f64::from(x - target.0).hypot(f64::from(y - target.1));
        let (x, y) = ((i % w) as i32, (i / w) as i32);
        let xi_i = xi(x, y);
        for (d, &(dx, dy)) in DIRS.iter().enumerate() {
            self.heur[8 * i + d] = if beta == 0.0 {
                1.0
            } else {
                let xi_j = xi(x + dx, y + dy);
                match self.params.distance {
                    DistanceForm::Inverse => xi_j.max(0.5).powf(-beta),
                    DistanceForm::Detour => {
                        let detour = (step_len(d) + xi_j - xi_i).max(0.0);
                        (-beta * detour / DETOUR_SIGMA).exp()
                    }
                }
            };
        }
    }

    pub(super) fn next_stamp(&mut self) {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.mark.fill(0);
            self.stamp = 1;
        }
    }

    /// The probability that a fresh ant rebuilds `route` step by step under the current pheromone
    /// and distance influence (memory γ applied as it walks, loops and escapes ignored): the
    /// product over its steps of `τ_j^α η_ij / Σ_l τ_l^α η_il`. ACS's greedy branch counts when
    /// the route's step is the best one. Used by [`crate::aco::Convergence::Pheromone`].
    pub(super) fn repeat_probability(&mut self, route: &[u32], gamma: usize) -> f64 {
        let acs = self.params.algorithm == Algorithm::Acs;
        let mut p = 1.0f64;
        self.next_stamp();
        let mut marks = 0usize;
        let turn = turn_factors(self.params.persistence);
        let mut heading: Option<usize> = None;
        for pair in route.windows(2) {
            let (cur, next) = (pair[0] as usize, pair[1] as usize);
            if self.heur_version[cur] != self.version {
                self.fill_heuristic(cur);
            }
            let m = self.cs.moves(cur);
            let (mut total, mut chosen, mut top) = (0.0, 0.0, 0.0f64);
            let mut taken = None;
            for d in 0..8 {
                if m & (1 << d) == 0 {
                    continue;
                }
                let j = (cur as isize + self.offsets[d]) as usize;
                if gamma > 0 && self.mark[j] == self.stamp {
                    continue;
                }
                let w = self.heur[8 * cur + d] * self.tau_alpha[j] * heading.map_or(1.0, |h| turn[turn_steps(h, d)]);
                let w = if w > 0.0 && w.is_finite() { w } else { f64::MIN_POSITIVE };
                total += w;
                top = top.max(w);
                if j == next {
                    chosen = w;
                    taken = Some(d);
                }
            }
            if total <= 0.0 {
                return 0.0;
            }
            heading = taken;
            let share = chosen / total;
            p *= if acs {
                let q0 = self.params.q0;
                q0 * f64::from(u8::from(chosen >= top)) + (1.0 - q0) * share
            } else {
                share
            };
            if gamma > 0 {
                if marks >= gamma {
                    self.next_stamp();
                    marks = 0;
                }
                self.mark[cur] = self.stamp;
                marks += 1;
            }
            if p < 1e-6 {
                break;
            }
        }
        p
    }
}

/// The row of [`turn_table`] for an ant without a heading.
const NO_HEADING: usize = 8;

/// Row `h` < 8: each move's persistence factor after a move in direction `h`
/// (`turn_factors[turn_steps(h, d)]`); row 8: all 1 (no heading yet).
fn turn_table(persistence: f64) -> [[f64; 8]; 9] {
    let turn = turn_factors(persistence);
    std::array::from_fn(|h| std::array::from_fn(|d| if h == NO_HEADING { 1.0 } else { turn[turn_steps(h, d)] }))
}

/// `exp(−persistence · t)` for a move that turns `t` ∈ 0..=4 eighths of a circle from the ant's
/// last move (see [`crate::aco::Params::persistence`]).
fn turn_factors(persistence: f64) -> [f64; 5] {
    std::array::from_fn(|t| (-persistence * t as f64).exp())
}

/// How many eighths of a circle move `d` turns from move `h` (indices into [`DIRS`], which lists
/// the moves in circular order): 0 straight on, 4 back.
#[inline]
fn turn_steps(h: usize, d: usize) -> usize {
    let t = (d + 8 - h) % 8;
    t.min(8 - t)
}
