//! Monte Carlo localisation: a particle filter over the robot's pose in the map frame (Thrun,
//! Burgard & Fox, *Probabilistic Robotics*, ch. 4.3, 5.4, 6.4 and 8.3).
//!
//! The navigator runs it when asked (`navigate --localize mcl`,
//! [`super::navigator::NavConfig::mcl`]). Its inputs are what the robot reports over
//! [`super::protocol`]:
//!
//! - **Odometry**: two successive odometry poses (`POSE,x,y,heading`, cm and degrees, or the
//!   simulator's [`Pose`] in cm and radians); [`Mcl::predict`] moves every particle by the
//!   increment between them with [`sample_motion_model_odometry`] (ch. 5.4: a first turn `rot1`,
//!   a translation `trans`, a second turn `rot2`, each with Gaussian noise). The noise is derived
//!   from the simulator's wheel noise ([`MotionNoise::from_wheel_noise`]).
//! - **Readings**: the `OBST x,y` points where an IR beam or a whisker met an obstacle, in the
//!   odometry frame. [`Reading::from_odometry_point`] turns one into a range and a bearing relative
//!   to the robot, seen from the odometry pose it was reported at; [`Mcl::correct`] weighs the
//!   particles by a likelihood field (ch. 6.4) and resamples (low variance, ch. 4.3) when the
//!   effective sample size drops below a fraction of the particles, injecting random particles
//!   when the readings' likelihood falls (augmented MCL, ch. 8.3.5).
//! - **Free stretches**: a beam that met nothing, or met something only at its end, passed free
//!   space before; [`Mcl::correct_beams`] weighs the poses whose map blocks that stretch down
//!   (the beam model's negative information, ch. 6.3, which the likelihood field lacks). It
//!   holds whatever the beam met, known or not: a pose that puts a mapped wall across a free
//!   beam is wrong.
//!
//! The likelihood field is the distance (cm) from a point to the nearest boundary between
//! obstacle and free space: outside an obstacle the distance to it, inside the distance to free
//! space (a reading lies on the face of what the beam met, so a point deep inside a wall is as
//! wrong as one far from it). Cells off the map are obstacles. It is computed once, exactly
//! (Felzenszwalb and Huttenlocher's Euclidean distance transform of sampled functions) on a grid
//! finer than the map's cells, capped at a few standard deviations of the sensor model, and
//! repaired locally when [`Mcl::add_obstacle`] files a reported obstacle. No I/O; the filter
//! owns a generator seeded from [`MclConfig::seed`], so a seed reproduces a run exactly.

mod config;
mod field;
mod motion;
mod resample;

use std::f64::consts::PI;

use rand::RngExt;

pub use self::config::{FREE_RAMP_CM, MIN_WHEEL_NOISE, MclConfig, Recovery, SensorModel};
use self::field::{FIELD_STEP_CM, Field, Occupancy, free_log_likelihood, log_likelihood};
pub use self::motion::{MotionNoise, OdometryStep, sample_motion_model_odometry, wrap};
use self::motion::{gauss, sample_with};
use super::sim::Pose;
use crate::experiment::SeededRng;
use crate::map::{Cell, GridMap};

/// Particles by default.
pub const DEFAULT_PARTICLES: usize = 1000;
/// Most particles accepted.
pub const MAX_PARTICLES: usize = 1_000_000;
/// Most points of the likelihood field (its grid with the padding around the map).
pub const MAX_FIELD_POINTS: usize = 1 << 26;
/// How far beyond the IR range a report can lie, cm: the simulator keeps a point 0.6 cm inside
/// the cell it hit, and the point and the pose it is seen from are each rounded to whole cm.
pub const RANGE_SLACK_CM: f64 = 2.0;
/// Tries to find a free pose for a particle before it keeps the one it has.
const TRIES: usize = 4;

/// Why the filter refuses its settings or an input.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MclError {
    /// A setting outside its range.
    #[error("mcl setting {field} {value}: accepted {range}")]
    Range {
        /// The setting.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The accepted range, as text.
        range: &'static str,
    },
    /// An input number that is not finite (or a negative range).
    #[error("{what} is not a finite number (or is negative where it cannot be): {value}")]
    NotFinite {
        /// Which input.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// A pose off the map or on an obstacle where the robot must stand.
    #[error("the pose ({x:.1}, {y:.1}) cm is off the map or on an obstacle")]
    Blocked {
        /// x, cm.
        x: f64,
        /// y, cm.
        y: f64,
    },
    /// The map has no free cell to spread particles over.
    #[error("the map has no free cell")]
    NoFreeSpace,
    /// The likelihood field would be too large.
    #[error("the likelihood field would hold {points} points (at most {MAX_FIELD_POINTS})")]
    FieldTooLarge {
        /// Points it would hold.
        points: usize,
    },
}

impl crate::error::Kind for MclError {
    /// Every filter error is bad input: a setting or a reading out of its range.
    fn kind(&self) -> crate::error::ErrorKind {
        crate::error::ErrorKind::BadInput
    }
}

/// One reading relative to the robot: where a beam or a whisker met an obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reading {
    /// Distance from the robot's centre, cm.
    pub range_cm: f64,
    /// Direction relative to the robot's heading, rad (same sense as headings: +x towards +y).
    pub bearing_rad: f64,
}

impl Reading {
    /// The reading of an `OBST x,y` point (`point`, odometry frame, cm) reported while the
    /// robot's odometry pose was `odometry`.
    pub fn from_odometry_point(odometry: Pose, point: [f64; 2]) -> Self {
        let (dx, dy) = (point[0] - odometry.x, point[1] - odometry.y);
        Self { range_cm: dx.hypot(dy), bearing_rad: wrap(dy.atan2(dx) - odometry.theta) }
    }
}

/// One particle: a pose hypothesis (map frame) and its normalised weight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Particle {
    /// The pose, cm and radians.
    pub pose: Pose,
    /// The weight; the weights of all particles sum to 1.
    pub weight: f64,
}

/// The filter's estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Weighted mean position and circular mean heading.
    pub pose: Pose,
    /// Weighted standard deviation of x, cm.
    pub std_x_cm: f64,
    /// Weighted standard deviation of y, cm.
    pub std_y_cm: f64,
    /// Circular standard deviation of the heading, rad (`√(−2 ln R)`, R the mean resultant length).
    pub std_theta_rad: f64,
    /// Effective sample size `1/Σw²`, between 1 and the number of particles.
    pub n_eff: f64,
}

impl Estimate {
    /// How sure the filter is of the position: the radial spread `√(σx² + σy²)`, cm.
    pub fn spread_cm(&self) -> f64 {
        self.std_x_cm.hypot(self.std_y_cm)
    }
}

/// What one [`Mcl::correct`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Correction {
    /// Hits used (within the maximum range).
    pub used: usize,
    /// Free stretches used.
    pub free_used: usize,
    /// The hits' likelihood, per hit (the geometric mean over the batch, averaged over the
    /// particles by weight): what the recovery's averages follow; 0 with no hits.
    pub likelihood: f64,
    /// Effective sample size after weighting.
    pub n_eff: f64,
    /// True when the particles were resampled.
    pub resampled: bool,
    /// Random particles injected by the resampling.
    pub injected: usize,
}

/// The particle filter.
#[derive(Clone, Debug)]
pub struct Mcl {
    config: MclConfig,
    occ: Occupancy,
    field: Field,
    /// Log-likelihood of a reading by its field distance (in units of [`FIELD_STEP_CM`]).
    table: Vec<f64>,
    free: Vec<Cell>,
    particles: Vec<Particle>,
    /// Scratch: the particles' log-likelihoods in a correction, or the resampled set.
    scratch: Vec<f64>,
    spare: Vec<Particle>,
    w_slow: Option<f64>,
    w_fast: f64,
    rng: SeededRng,
}

impl Mcl {
    /// A filter over `map` (its obstacles; cells off the map count as obstacles) whose robot
    /// starts at `start` (map frame), known to [`MclConfig::initial_std_cm`] and
    /// [`MclConfig::initial_std_rad`].
    ///
    /// # Errors
    /// [`MclError::Range`] for a bad setting, [`MclError::NotFinite`] or [`MclError::Blocked`] for
    /// a bad start, [`MclError::NoFreeSpace`] and [`MclError::FieldTooLarge`] for a map it cannot
    /// work on.
    pub fn new(map: &GridMap, config: MclConfig, start: Pose) -> Result<Self, MclError> {
        let mut f = Self::empty(map, config)?;
        f.reset(start, config.initial_std_cm, config.initial_std_rad)?;
        Ok(f)
    }

    /// A filter over `map` that knows nothing of the pose: particles spread uniformly over the
    /// free space with uniform headings (global localisation).
    ///
    /// # Errors
    /// As [`Mcl::new`], without the start's.
    pub fn global(map: &GridMap, config: MclConfig) -> Result<Self, MclError> {
        let mut f = Self::empty(map, config)?;
        f.reset_global();
        Ok(f)
    }

    fn empty(map: &GridMap, config: MclConfig) -> Result<Self, MclError> {
        config.validate()?;
        let occ = Occupancy {
            width: map.width(),
            height: map.height(),
            cell_cm: map.cell_size_cm(),
            blocked: map.obstacles().to_vec(),
        };
        let free: Vec<Cell> = (0..map.len()).filter(|&i| !occ.blocked[i]).map(|i| map.cell(i)).collect();
        if free.is_empty() {
            return Err(MclError::NoFreeSpace);
        }
        let s = &config.sensor;
        let cap = (5.0 * s.sigma_cm).max(s.resolution_cm);
        let field = Field::new(&occ, s.resolution_cm, cap)?;
        let norm = 1.0 / (s.sigma_cm * (2.0 * PI).sqrt());
        let table = (0..=(cap / FIELD_STEP_CM).round() as usize)
            .map(|q| {
                let d = q as f64 * FIELD_STEP_CM;
                let hit = s.z_hit * norm * (-0.5 * (d / s.sigma_cm).powi(2)).exp();
                (hit + s.z_rand / s.max_range_cm).max(1e-300).ln()
            })
            .collect();
        Ok(Self {
            config,
            occ,
            field,
            table,
            free,
            particles: Vec::with_capacity(config.particles),
            scratch: Vec::with_capacity(config.particles),
            spare: Vec::with_capacity(config.particles),
            w_slow: None,
            w_fast: 0.0,
            rng: crate::experiment::rng(config.seed),
        })
    }

    /// Places the particles around `pose` (map frame) with standard deviations `std_cm` and
    /// `std_rad`, equally weighted; a particle that would land on a blocked cell is put on `pose`
    /// itself. Forgets the recovery's averages.
    ///
    /// # Errors
    /// [`MclError::NotFinite`] for a non-finite number or a negative deviation,
    /// [`MclError::Blocked`] when `pose` is off the map or on an obstacle.
    pub fn reset(&mut self, pose: Pose, std_cm: f64, std_rad: f64) -> Result<(), MclError> {
        finite("start x", pose.x)?;
        finite("start y", pose.y)?;
        finite("start heading", pose.theta)?;
        nonnegative("start spread", std_cm)?;
        nonnegative("start heading spread", std_rad)?;
        if self.occ.blocked_at(pose.x, pose.y) {
            return Err(MclError::Blocked { x: pose.x, y: pose.y });
        }
        let n = self.config.particles;
        let w = 1.0 / n as f64;
        self.particles.clear();
        for _ in 0..n {
            let mut p = pose;
            for _ in 0..TRIES {
                let q = Pose {
                    x: pose.x + std_cm * gauss(&mut self.rng),
                    y: pose.y + std_cm * gauss(&mut self.rng),
                    theta: wrap(pose.theta + std_rad * gauss(&mut self.rng)),
                };
                if !self.occ.blocked_at(q.x, q.y) {
                    p = q;
                    break;
                }
            }
            self.particles.push(Particle { pose: p, weight: w });
        }
        self.w_slow = None;
        Ok(())
    }

    /// Spreads the particles uniformly over the free space, equally weighted, and forgets the
    /// recovery's averages.
    pub fn reset_global(&mut self) {
        let n = self.config.particles;
        self.particles.clear();
        for _ in 0..n {
            let pose = self.random_free_pose();
            self.particles.push(Particle { pose, weight: 1.0 / n as f64 });
        }
        self.w_slow = None;
    }

    /// Moves the whole cloud rigidly so that its estimate lands on `to`: every particle keeps
    /// its offset and heading relative to the estimate (a correction from elsewhere, a scan
    /// match, moves the hypothesis and keeps how unsure the filter is in every direction). A
    /// particle that lands on a blocked cell becomes a copy of one that did not.
    ///
    /// # Errors
    /// [`MclError::NotFinite`] when `to` holds a non-finite number.
    pub fn move_to(&mut self, to: Pose) -> Result<(), MclError> {
        finite("pose x", to.x)?;
        finite("pose y", to.y)?;
        finite("pose heading", to.theta)?;
        let e = self.estimate().pose;
        let dtheta = wrap(to.theta - e.theta);
        let (s, c) = dtheta.sin_cos();
        let mut stuck = Vec::new();
        for (i, p) in self.particles.iter_mut().enumerate() {
            let (rx, ry) = (p.pose.x - e.x, p.pose.y - e.y);
            let q = Pose { x: to.x + c * rx - s * ry, y: to.y + s * rx + c * ry, theta: wrap(p.pose.theta + dtheta) };
            if self.occ.blocked_at(q.x, q.y) {
                stuck.push(i);
            }
            p.pose = q;
        }
        self.replace_stuck(&stuck);
        Ok(())
    }

    /// The settings.
    pub fn config(&self) -> &MclConfig {
        &self.config
    }

    /// The particles, for plotting.
    pub fn particles(&self) -> &[Particle] {
        &self.particles
    }

    /// True when the filter counts (x, y) cm as blocked: off the map, on a map obstacle or on a
    /// filed one.
    pub fn is_blocked(&self, x: f64, y: f64) -> bool {
        self.occ.blocked_at(x, y)
    }

    /// The likelihood field at (x, y) cm: the distance to the nearest boundary between obstacle
    /// and free space, capped at five σ of the sensor model (and at the cap beyond the field).
    pub fn field_distance_cm(&self, x: f64, y: f64) -> f64 {
        f64::from(self.field.at(x, y)) * FIELD_STEP_CM
    }

    /// Files an obstacle the robot reported: cell `c` is blocked from now on, and the
    /// likelihood field is repaired around it (only the points within its cap of the cell).
    /// Returns false when the cell was blocked already (cells off the map always are).
    pub fn add_obstacle(&mut self, c: Cell) -> bool {
        if self.occ.cell_blocked(c) {
            return false;
        }
        let i = c.1 as usize * self.occ.width + c.0 as usize;
        self.occ.blocked[i] = true;
        self.field.block(&self.occ, c);
        true
    }

    /// Moves every particle by the odometry increment from odometry pose `from` to `to` (the
    /// robot's own frame: only the increment matters), sampling the motion model. A particle
    /// whose sample lands on a blocked cell samples again (up to four times); one that still finds
    /// no free pose is a hypothesis the motion ruled out and becomes a copy of a particle that
    /// moved, drawn by weight (left behind, it would trail the robot and drag the estimate back).
    /// A robot that did not move leaves the particles alone.
    ///
    /// # Errors
    /// [`MclError::NotFinite`] when a pose holds a non-finite number.
    pub fn predict(&mut self, from: Pose, to: Pose) -> Result<(), MclError> {
        for (what, v) in [("odometry x", from.x), ("odometry y", from.y), ("odometry heading", from.theta)]
            .into_iter()
            .chain([("odometry x", to.x), ("odometry y", to.y), ("odometry heading", to.theta)])
        {
            finite(what, v)?;
        }
        let step = OdometryStep::between(from, to);
        if step.trans == 0.0 && step.rot1 == 0.0 && step.rot2 == 0.0 {
            return Ok(());
        }
        let stds = step.stds(&self.config.motion);
        let mut stuck = Vec::new();
        for (i, p) in self.particles.iter_mut().enumerate() {
            let old = p.pose;
            let free_before = !self.occ.blocked_at(old.x, old.y);
            let moved = (0..TRIES).any(|_| {
                let q = sample_with(old, step, stds, &mut self.rng);
                let ok = !free_before || !self.occ.blocked_at(q.x, q.y);
                if ok {
                    p.pose = q;
                }
                ok
            });
            if !moved {
                stuck.push(i);
            }
        }
        self.replace_stuck(&stuck);
        Ok(())
    }

    /// Replaces the particles at `stuck` by copies of the others, drawn in proportion to their
    /// weights (each copy takes the drawn particle's weight); with no other particle, nothing.
    fn replace_stuck(&mut self, stuck: &[usize]) {
        if stuck.is_empty() || stuck.len() == self.particles.len() {
            return;
        }
        let mut is_stuck = vec![false; self.particles.len()];
        for &i in stuck {
            is_stuck[i] = true;
        }
        let mut cum = Vec::with_capacity(self.particles.len());
        let mut total = 0.0;
        for (p, &s) in self.particles.iter().zip(&is_stuck) {
            total += if s { 0.0 } else { p.weight };
            cum.push(total);
        }
        for &i in stuck {
            let r = self.rng.random::<f64>() * total;
            let j = cum.partition_point(|&c| c <= r).min(cum.len() - 1);
            // A zero-weight tail cannot be drawn; fall back to the last free particle.
            let j = if is_stuck[j] { is_stuck.iter().rposition(|&s| !s).unwrap_or(j) } else { j };
            self.particles[i] = self.particles[j];
        }
        let sum = self.particles.iter().map(|p| p.weight).sum();
        self.normalise(sum);
    }

    /// Weighs the particles by a batch of readings (the likelihood field) and resamples when the
    /// effective sample size dropped below [`MclConfig::resample_below`] of the particles.
    /// Readings beyond the maximum range are ignored; with none left nothing changes. The same as
    /// [`Mcl::correct_beams`] with no free stretches.
    ///
    /// # Errors
    /// [`MclError::NotFinite`] when a reading holds a non-finite number or a negative range.
    pub fn correct(&mut self, readings: &[Reading]) -> Result<Correction, MclError> {
        self.correct_beams(readings, &[])
    }

    /// Weighs the particles by a batch of readings (`hits`: where beams met something; the
    /// likelihood field) and of free stretches (`free`: a beam passed `range_cm` from the
    /// robot's centre without meeting anything; a pose whose map blocks the stretch costs up to
    /// `ln(`[`SensorModel::free_miss`]`)`, the beam model's negative information that the
    /// likelihood field lacks), and resamples when the effective sample size dropped below
    /// [`MclConfig::resample_below`] of the particles. Hits beyond the maximum range are ignored,
    /// free stretches are cut to it; with nothing left nothing changes.
    ///
    /// The recovery (augmented MCL) comes first, as in Thrun's Table 8.3 where the random
    /// particles are drawn before the measurement weighs them: the hits' likelihood under the
    /// particles as they are updates `w_slow` and `w_fast`; when they ask for random particles the
    /// particles are resampled with that fraction replaced by random ones, and then every
    /// particle, drawn or random, is weighed by the batch on the same footing. The free stretches
    /// leave the averages alone: most of them say little (a beam into open space), and a lost
    /// filter shows in its hits.
    ///
    /// Feed each batch once: readings taken again from the same pose are not independent of the
    /// first ones (the simulator's are exactly the same), and weighing them twice makes the filter
    /// surer than it is.
    ///
    /// # Errors
    /// [`MclError::NotFinite`] when a reading or a stretch holds a non-finite number or a
    /// negative range.
    pub fn correct_beams(&mut self, hits: &[Reading], free: &[Reading]) -> Result<Correction, MclError> {
        for r in hits.iter().chain(free) {
            nonnegative("reading range", r.range_cm)?;
            finite("reading bearing", r.bearing_rad)?;
        }
        let max = self.config.sensor.max_range_cm;
        let local: Vec<(f64, f64)> = hits
            .iter()
            .filter(|r| r.range_cm <= max)
            .map(|r| (r.range_cm * r.bearing_rad.cos(), r.range_cm * r.bearing_rad.sin()))
            .collect();
        let stretches: Vec<(f64, f64, f64)> = if self.config.sensor.free_miss < 1.0 {
            free.iter()
                .filter(|r| r.range_cm > 0.0)
                .map(|r| (r.bearing_rad.cos(), r.bearing_rad.sin(), r.range_cm.min(max)))
                .collect()
        } else {
            Vec::new()
        };
        if local.is_empty() && stretches.is_empty() {
            return Ok(Correction { n_eff: self.n_eff(), ..Correction::default() });
        }
        self.scratch.clear();
        for p in &self.particles {
            self.scratch.push(log_likelihood(&self.field, &self.table, p.pose, &local));
        }
        let n = local.len().max(1) as f64;
        let likelihood: f64 = if local.is_empty() {
            0.0
        } else {
            self.particles.iter().zip(&self.scratch).map(|(p, ll)| p.weight * (ll / n).exp()).sum()
        };
        if !stretches.is_empty() {
            let log_miss = self.config.sensor.free_miss.ln();
            for (p, ll) in self.particles.iter().zip(self.scratch.iter_mut()) {
                *ll += free_log_likelihood(&self.occ, log_miss, p.pose, &stretches);
            }
        }
        let inject =
            if local.len() >= self.config.recovery.min_readings { self.recovery_fraction(likelihood) } else { 0.0 };
        let injected = if inject > 0.0 { self.resample_injecting(inject, &local, &stretches) } else { 0 };
        let top = self
            .particles
            .iter()
            .zip(&self.scratch)
            .map(|(p, ll)| p.weight.ln() + ll)
            .fold(f64::NEG_INFINITY, f64::max);
        let mut sum = 0.0;
        for (p, ll) in self.particles.iter_mut().zip(&self.scratch) {
            p.weight = (p.weight.ln() + ll - top).exp();
            sum += p.weight;
        }
        self.normalise(sum);
        let n_eff = self.n_eff();
        let resample = n_eff < self.config.resample_below * self.particles.len() as f64;
        if resample {
            self.resample();
        }
        Ok(Correction {
            used: local.len(),
            free_used: stretches.len(),
            likelihood,
            n_eff,
            resampled: resample || injected > 0,
            injected,
        })
    }

    fn normalise(&mut self, sum: f64) {
        let n = self.particles.len() as f64;
        for p in &mut self.particles {
            p.weight = if sum > 0.0 && sum.is_finite() { p.weight / sum } else { 1.0 / n };
        }
    }

    /// The estimate: weighted mean position, circular mean heading, their spreads and the
    /// effective sample size.
    pub fn estimate(&self) -> Estimate {
        let (mut x, mut y, mut s, mut c) = (0.0, 0.0, 0.0, 0.0);
        for p in &self.particles {
            x += p.weight * p.pose.x;
            y += p.weight * p.pose.y;
            let (sn, cs) = p.pose.theta.sin_cos();
            s += p.weight * sn;
            c += p.weight * cs;
        }
        let (mut vx, mut vy) = (0.0, 0.0);
        for p in &self.particles {
            vx += p.weight * (p.pose.x - x).powi(2);
            vy += p.weight * (p.pose.y - y).powi(2);
        }
        let resultant = s.hypot(c).clamp(1e-12, 1.0);
        Estimate {
            pose: Pose { x, y, theta: s.atan2(c) },
            std_x_cm: vx.sqrt(),
            std_y_cm: vy.sqrt(),
            std_theta_rad: (-2.0 * resultant.ln()).sqrt(),
            n_eff: self.n_eff(),
        }
    }
}

fn finite(what: &'static str, value: f64) -> Result<(), MclError> {
    if value.is_finite() { Ok(()) } else { Err(MclError::NotFinite { what, value }) }
}

fn nonnegative(what: &'static str, value: f64) -> Result<(), MclError> {
    if value.is_finite() && value >= 0.0 { Ok(()) } else { Err(MclError::NotFinite { what, value }) }
}

#[cfg(test)]
mod tests;
