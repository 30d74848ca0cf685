//! The filter's resampling: low variance (Table 4.4), the recovery's averages and the random
//! particles it injects (augmented MCL, Table 8.3).

use std::f64::consts::PI;

use rand::RngExt;

use super::field::{free_log_likelihood, log_likelihood};
use super::motion::gauss;
use super::{Mcl, Particle, TRIES, wrap};
use crate::robot::sim::Pose;

impl Mcl {
    /// Updates `w_slow` and `w_fast` with a batch's likelihood; the fraction of random particles
    /// to inject.
    pub(super) fn recovery_fraction(&mut self, likelihood: f64) -> f64 {
        let r = self.config.recovery;
        let slow = match self.w_slow {
            None => {
                self.w_fast = likelihood;
                likelihood
            }
            Some(s) => {
                self.w_fast += r.alpha_fast * (likelihood - self.w_fast);
                s + r.alpha_slow * (likelihood - s)
            }
        };
        self.w_slow = Some(slow);
        if r.alpha_slow == 0.0 || slow <= 0.0 {
            return 0.0;
        }
        (1.0 - self.w_fast / (r.ratio * slow)).clamp(0.0, r.max_fraction)
    }

    /// Effective sample size `1/Σw²`.
    pub fn n_eff(&self) -> f64 {
        1.0 / self.particles.iter().map(|p| p.weight * p.weight).sum::<f64>()
    }

    /// Low-variance resampling (Table 4.4): the particles drawn in proportion to their weights
    /// with one random offset, then equally weighted.
    pub fn resample(&mut self) {
        let n = self.particles.len();
        let step = 1.0 / n as f64;
        let mut r = self.rng.random::<f64>() * step;
        let (mut i, mut c) = (0, self.particles[0].weight);
        self.spare.clear();
        for _ in 0..n {
            while r > c && i + 1 < n {
                i += 1;
                c += self.particles[i].weight;
            }
            r += step;
            self.spare.push(Particle { pose: self.particles[i].pose, weight: step });
        }
        std::mem::swap(&mut self.particles, &mut self.spare);
    }

    /// Low-variance resampling that replaces each drawn particle by a random one with
    /// probability `inject`, keeping each particle's log-likelihood of the batch (hits `local`,
    /// free stretches `free`) in `scratch` (a random one's computed afresh); returns how many
    /// were replaced.
    pub(super) fn resample_injecting(&mut self, inject: f64, local: &[(f64, f64)], free: &[(f64, f64, f64)]) -> usize {
        let log_miss = self.config.sensor.free_miss.ln();
        let n = self.particles.len();
        let step = 1.0 / n as f64;
        let est = self.estimate();
        let mut r = self.rng.random::<f64>() * step;
        let (mut i, mut c) = (0, self.particles[0].weight);
        self.spare.clear();
        let mut lls = Vec::with_capacity(n);
        let mut injected = 0;
        for _ in 0..n {
            while r > c && i + 1 < n {
                i += 1;
                c += self.particles[i].weight;
            }
            r += step;
            if self.rng.random::<f64>() < inject {
                injected += 1;
                let pose = self.random_pose_near(est.pose);
                lls.push(
                    log_likelihood(&self.field, &self.table, pose, local)
                        + free_log_likelihood(&self.occ, log_miss, pose, free),
                );
                self.spare.push(Particle { pose, weight: step });
            } else {
                lls.push(self.scratch[i]);
                self.spare.push(Particle { pose: self.particles[i].pose, weight: step });
            }
        }
        std::mem::swap(&mut self.particles, &mut self.spare);
        self.scratch = lls;
        injected
    }

    /// A random particle for the recovery: near `centre` ([`Recovery::near_fraction`] of the
    /// time, uniform in the disc), else anywhere in free space.
    fn random_pose_near(&mut self, centre: Pose) -> Pose {
        let r = self.config.recovery;
        if self.rng.random::<f64>() < r.near_fraction {
            for _ in 0..TRIES {
                let rad = r.near_radius_cm * self.rng.random::<f64>().sqrt();
                let a = 2.0 * PI * self.rng.random::<f64>();
                let theta = wrap(centre.theta + r.near_heading_rad * gauss(&mut self.rng));
                let q = Pose { x: centre.x + rad * a.cos(), y: centre.y + rad * a.sin(), theta };
                if !self.occ.blocked_at(q.x, q.y) {
                    return q;
                }
            }
        }
        self.random_free_pose()
    }

    /// A pose uniform over the free cells (the ones free when the filter was made and still
    /// free), with a uniform heading.
    pub(super) fn random_free_pose(&mut self) -> Pose {
        let s = self.occ.cell_cm;
        let mut cell = self.free[0];
        for _ in 0..4 * TRIES {
            cell = self.free[self.rng.random_range(0..self.free.len())];
            if !self.occ.cell_blocked(cell) {
                break;
            }
        }
        Pose {
            x: (f64::from(cell.0) + self.rng.random::<f64>()) * s,
            y: (f64::from(cell.1) + self.rng.random::<f64>()) * s,
            theta: wrap(2.0 * PI * self.rng.random::<f64>()),
        }
    }
}
