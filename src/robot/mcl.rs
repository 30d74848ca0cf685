//! Monte Carlo localisation: a particle filter over the robot's pose in the map frame (Thrun,
//! Burgard & Fox, *Probabilistic Robotics*, ch. 4.3, 5.4, 6.4 and 8.3).
//!
//! Standalone: the navigator does not call it yet. Its inputs are what the robot reports over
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
//!
//! The likelihood field is the distance (cm) from a point to the nearest boundary between
//! obstacle and free space: outside an obstacle the distance to it, inside the distance to free
//! space (a reading lies on the face of what the beam met, so a point deep inside a wall is as
//! wrong as one far from it). Cells off the map are obstacles. It is computed once, exactly
//! (Felzenszwalb and Huttenlocher's Euclidean distance transform of sampled functions) on a grid
//! finer than the map's cells, capped at a few standard deviations of the sensor model, and
//! repaired locally when [`Mcl::add_obstacle`] files a reported obstacle. No I/O; the filter
//! owns a generator seeded from [`MclConfig::seed`], so a seed reproduces a run exactly.

use std::f64::consts::PI;

use rand::RngExt;

use super::sim::{DEFAULT_SENSOR_RANGE_CM, Pose, TICK_S, TOP_SPEED_CM_S, TRACK_CM};
use crate::experiment::SeededRng;
use crate::map::{Cell, GridMap, cell_of_cm};

/// Particles by default.
pub const DEFAULT_PARTICLES: usize = 1000;
/// Most particles accepted.
pub const MAX_PARTICLES: usize = 1_000_000;
/// Most points of the likelihood field (its grid with the padding around the map).
pub const MAX_FIELD_POINTS: usize = 1 << 26;
/// Resolution of the stored field distances, cm.
const FIELD_STEP_CM: f64 = 0.01;
/// A squared distance that stands for "no source".
const FAR: f64 = 1e30;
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

/// Noise of the odometry motion model: variances that grow linearly with the motion (the
/// simulator's wheel errors are independent from one 20 ms tick to the next, so their variances
/// add up like a random walk), a proportional part (Thrun's α: a standard deviation proportional
/// to each component, for systematic wheel errors) and a floor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionNoise {
    /// Variance of a turn per radian turned, rad²/rad.
    pub rot_var_per_rad: f64,
    /// Variance of the heading per cm driven, rad²/cm (a third goes to `rot1`, two thirds to
    /// `rot2`: a heading that drifts as a random walk along the drive leaves that lateral error).
    pub rot_var_per_cm: f64,
    /// Variance of the distance per cm driven, cm²/cm.
    pub trans_var_per_cm: f64,
    /// Variance of the distance per radian turned, cm²/rad.
    pub trans_var_per_rad: f64,
    /// Standard deviation of each component in proportion to its size (Thrun's α₁ = α₃).
    pub proportional: f64,
    /// Smallest standard deviation of a turn of a moving robot, rad.
    pub floor_rot_rad: f64,
    /// Smallest standard deviation of a translation of a moving robot, cm.
    pub floor_trans_cm: f64,
}

impl MotionNoise {
    /// The noise of the simulated Boe-Bot whose wheels err by `wheel_noise` (relative standard
    /// deviation of each wheel's speed, drawn afresh every [`TICK_S`]: `--noise` of `navigate`
    /// and `exp4`, 0.05 = 5 %).
    ///
    /// Per tick a wheel at speed `v` moves `v·dt·(1 + n·g)`. Driving straight at top speed `v`,
    /// the distance errs by `v·dt·n·(g₁ + g₂)/2` and the heading by `v·dt·n·(g₂ − g₁)/T` per tick
    /// (`T` the track), so per cm driven (`1/(v·dt)` ticks) the variances are `n²·v·dt/2` cm² and
    /// `2·n²·v·dt/T²` rad². Turning on the spot at `ω = v/T` the turn errs by `ω·dt·n·(g₁ + g₂)/2`
    /// per tick: `n²·ω·dt/2` rad² per radian, and the position by `n²·ω·T²·dt/8` cm² per radian.
    /// Top speed bounds the variance from above (a slower wheel errs less per cm).
    pub fn from_wheel_noise(wheel_noise: f64) -> Self {
        let n2 = wheel_noise * wheel_noise;
        let (v, w) = (TOP_SPEED_CM_S, TOP_SPEED_CM_S / TRACK_CM);
        Self {
            rot_var_per_rad: n2 * w * TICK_S / 2.0,
            rot_var_per_cm: 2.0 * n2 * v * TICK_S / (TRACK_CM * TRACK_CM),
            trans_var_per_cm: n2 * v * TICK_S / 2.0,
            trans_var_per_rad: n2 * w * TRACK_CM * TRACK_CM * TICK_S / 8.0,
            proportional: wheel_noise / 10.0,
            floor_rot_rad: 0.25f64.to_radians(),
            floor_trans_cm: 0.1,
        }
    }
}

/// The likelihood-field sensor model (ch. 6.4): a reading at distance `d` from the nearest
/// obstacle boundary has the density `z_hit·N(d; 0, σ) + z_rand/max_range`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorModel {
    /// σ of the Gaussian hit, cm.
    pub sigma_cm: f64,
    /// Weight of the hit.
    pub z_hit: f64,
    /// Weight of the uniform random reading.
    pub z_rand: f64,
    /// Readings farther from the robot's centre are ignored, cm (the IR range plus the body's
    /// radius plus [`RANGE_SLACK_CM`]).
    pub max_range_cm: f64,
    /// Side of the likelihood field's grid, cm (the map's cells are split evenly into pieces at
    /// most this long).
    pub resolution_cm: f64,
}

impl SensorModel {
    /// The model for a robot whose IR reaches `sensor_range_cm` beyond its body of radius
    /// `body_radius_cm`: σ = 1 cm (a report is rounded to whole cm and lies about half a cm
    /// inside what it met), 90 % hit, 10 % random, a field of 0.5 cm.
    pub fn for_robot(sensor_range_cm: f64, body_radius_cm: f64) -> Self {
        Self {
            sigma_cm: 1.0,
            z_hit: 0.9,
            z_rand: 0.1,
            max_range_cm: sensor_range_cm + body_radius_cm + RANGE_SLACK_CM,
            resolution_cm: 0.5,
        }
    }
}

/// Recovery from a kidnap (augmented MCL, ch. 8.3.5): short- and long-term averages of the
/// readings' likelihood; while the short one is below `ratio` times the long one, a resampling
/// replaces a fraction `1 − w_fast/(ratio·w_slow)` (at most `max_fraction`) of the particles by
/// random ones, most near the estimate and the rest anywhere in free space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Recovery {
    /// Rate of the long-term average (0: no recovery).
    pub alpha_slow: f64,
    /// Rate of the short-term average.
    pub alpha_fast: f64,
    /// Injection starts when `w_fast < ratio·w_slow` (Thrun's rule is `ratio` = 1; below 1 the
    /// ordinary ups and downs of the readings inject nothing).
    pub ratio: f64,
    /// Largest fraction of particles injected by one resampling.
    pub max_fraction: f64,
    /// Fraction of the injected particles placed near the estimate (the rest anywhere free).
    pub near_fraction: f64,
    /// Radius of the disc around the estimate they are placed in, cm.
    pub near_radius_cm: f64,
    /// Standard deviation of their heading about the estimate's, rad.
    pub near_heading_rad: f64,
    /// Batches of fewer readings leave the averages alone and inject nothing (one or two
    /// readings say too little to tell a lost filter from a reading that fits less well).
    pub min_readings: usize,
}

impl Default for Recovery {
    fn default() -> Self {
        Self {
            alpha_slow: 0.05,
            alpha_fast: 0.5,
            ratio: 1.0,
            max_fraction: 0.2,
            near_fraction: 0.9,
            near_radius_cm: 25.0,
            near_heading_rad: 0.1,
            min_readings: 3,
        }
    }
}

/// The filter's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MclConfig {
    /// Number of particles.
    pub particles: usize,
    /// The motion model's noise.
    pub motion: MotionNoise,
    /// The sensor model.
    pub sensor: SensorModel,
    /// Kidnap recovery.
    pub recovery: Recovery,
    /// Resample when the effective sample size drops below this fraction of the particles.
    pub resample_below: f64,
    /// Standard deviation of the particles around a known start position, cm.
    pub initial_std_cm: f64,
    /// Standard deviation of the particles around a known start heading, rad.
    pub initial_std_rad: f64,
    /// Seed of the filter's generator.
    pub seed: u64,
}

impl MclConfig {
    /// The settings for a robot with wheel noise `wheel_noise` (relative, 0.05 = 5 %), IR range
    /// `sensor_range_cm` beyond a body of radius `body_radius_cm`: [`DEFAULT_PARTICLES`]
    /// particles, resampling below half of them, a start known to 1 cm and 1°.
    pub fn for_robot(wheel_noise: f64, sensor_range_cm: f64, body_radius_cm: f64) -> Self {
        Self {
            particles: DEFAULT_PARTICLES,
            motion: MotionNoise::from_wheel_noise(wheel_noise),
            sensor: SensorModel::for_robot(sensor_range_cm, body_radius_cm),
            recovery: Recovery::default(),
            resample_below: 0.5,
            initial_std_cm: 1.0,
            initial_std_rad: 1f64.to_radians(),
            seed: 1,
        }
    }

    /// Checks every number.
    ///
    /// # Errors
    /// [`MclError::Range`] naming the first setting out of its range.
    pub fn validate(&self) -> Result<(), MclError> {
        let check = |field: &'static str, value: f64, ok: bool, range: &'static str| {
            if ok && value.is_finite() { Ok(()) } else { Err(MclError::Range { field, value, range }) }
        };
        let nonneg = |v: f64| v >= 0.0;
        let unit = |v: f64| (0.0..=1.0).contains(&v);
        let n = self.particles;
        check("particles", n as f64, (1..=MAX_PARTICLES).contains(&n), "1..=1000000")?;
        let m = &self.motion;
        check("rot_var_per_rad", m.rot_var_per_rad, nonneg(m.rot_var_per_rad), "[0, inf)")?;
        check("rot_var_per_cm", m.rot_var_per_cm, nonneg(m.rot_var_per_cm), "[0, inf)")?;
        check("trans_var_per_cm", m.trans_var_per_cm, nonneg(m.trans_var_per_cm), "[0, inf)")?;
        check("trans_var_per_rad", m.trans_var_per_rad, nonneg(m.trans_var_per_rad), "[0, inf)")?;
        check("proportional", m.proportional, unit(m.proportional), "[0, 1]")?;
        check("floor_rot_rad", m.floor_rot_rad, nonneg(m.floor_rot_rad), "[0, inf)")?;
        check("floor_trans_cm", m.floor_trans_cm, nonneg(m.floor_trans_cm), "[0, inf)")?;
        let s = &self.sensor;
        check("sigma_cm", s.sigma_cm, (0.01..=100.0).contains(&s.sigma_cm), "[0.01, 100] cm")?;
        check("z_hit", s.z_hit, unit(s.z_hit), "[0, 1]")?;
        check("z_rand", s.z_rand, unit(s.z_rand) && s.z_hit + s.z_rand > 0.0, "[0, 1], z_hit + z_rand > 0")?;
        check("max_range_cm", s.max_range_cm, s.max_range_cm > 0.0, "(0, inf) cm")?;
        check("resolution_cm", s.resolution_cm, s.resolution_cm >= 0.01, "[0.01, inf) cm")?;
        let r = &self.recovery;
        check("alpha_slow", r.alpha_slow, unit(r.alpha_slow), "[0, 1]")?;
        check("alpha_fast", r.alpha_fast, unit(r.alpha_fast) && r.alpha_fast >= r.alpha_slow, "[alpha_slow, 1]")?;
        check("ratio", r.ratio, (0.0..=1.0).contains(&r.ratio) && r.ratio > 0.0, "(0, 1]")?;
        check("max_fraction", r.max_fraction, unit(r.max_fraction), "[0, 1]")?;
        check("near_fraction", r.near_fraction, unit(r.near_fraction), "[0, 1]")?;
        check("near_radius_cm", r.near_radius_cm, nonneg(r.near_radius_cm), "[0, inf) cm")?;
        check("near_heading_rad", r.near_heading_rad, nonneg(r.near_heading_rad), "[0, inf) rad")?;
        check("resample_below", self.resample_below, unit(self.resample_below), "[0, 1]")?;
        check("initial_std_cm", self.initial_std_cm, nonneg(self.initial_std_cm), "[0, inf) cm")?;
        check("initial_std_rad", self.initial_std_rad, nonneg(self.initial_std_rad), "[0, inf) rad")?;
        Ok(())
    }
}

impl Default for MclConfig {
    /// The simulated Boe-Bot's defaults: 5 % wheel noise, the default IR range, a point robot.
    fn default() -> Self {
        Self::for_robot(0.05, DEFAULT_SENSOR_RANGE_CM, 0.0)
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
    /// Readings used (within the maximum range).
    pub used: usize,
    /// The readings' likelihood, per reading (the geometric mean over the batch, averaged over the
    /// particles by weight): what the recovery's averages follow.
    pub likelihood: f64,
    /// Effective sample size after weighting.
    pub n_eff: f64,
    /// True when the particles were resampled.
    pub resampled: bool,
    /// Random particles injected by the resampling.
    pub injected: usize,
}

/// The grid of cells the filter knows blocked: the map's obstacles and the reported ones.
#[derive(Clone, Debug)]
struct Occupancy {
    width: usize,
    height: usize,
    cell_cm: f64,
    blocked: Vec<bool>,
}

impl Occupancy {
    fn cell_blocked(&self, (x, y): Cell) -> bool {
        x < 0
            || y < 0
            || x as usize >= self.width
            || y as usize >= self.height
            || self.blocked[y as usize * self.width + x as usize]
    }
    fn blocked_at(&self, x: f64, y: f64) -> bool {
        self.cell_blocked(cell_of_cm(x, y, self.cell_cm))
    }
}

/// The likelihood field: the distance to the nearest obstacle boundary on a grid `k` times finer
/// than the map's, with `pad` points of obstacle around the map, capped at `cap` cm; stored in
/// units of [`FIELD_STEP_CM`].
#[derive(Clone, Debug)]
struct Field {
    k: usize,
    h: f64,
    pad: usize,
    w: usize,
    hgt: usize,
    cap: f64,
    dist: Vec<u16>,
}

/// A window of field points, `[x0, x1) × [y0, y1)`.
#[derive(Clone, Copy, Debug)]
struct Rect {
    x0: usize,
    y0: usize,
    x1: usize,
    y1: usize,
}

impl Field {
    fn new(occ: &Occupancy, resolution_cm: f64, cap: f64) -> Result<Self, MclError> {
        let k = (occ.cell_cm / resolution_cm).ceil().clamp(1.0, 64.0) as usize;
        let h = occ.cell_cm / k as f64;
        let pad = (cap / h).ceil() as usize + 2;
        let (w, hgt) = (occ.width * k + 2 * pad, occ.height * k + 2 * pad);
        let points = w.saturating_mul(hgt);
        if points > MAX_FIELD_POINTS {
            return Err(MclError::FieldTooLarge { points });
        }
        let mut f = Self { k, h, pad, w, hgt, cap, dist: vec![0; points] };
        let all = Rect { x0: 0, y0: 0, x1: w, y1: hgt };
        f.recompute(occ, all, all);
        Ok(f)
    }

    /// True when field point (i, j) lies in a blocked cell (the padding is blocked).
    fn point_blocked(&self, occ: &Occupancy, i: usize, j: usize) -> bool {
        let cell = |a: usize| (a as i64 - self.pad as i64).div_euclid(self.k as i64) as i32;
        occ.cell_blocked((cell(i), cell(j)))
    }

    /// Recomputes the field inside `inner` from the sources inside `outer` (which must hold every
    /// point within `cap` of `inner`).
    fn recompute(&mut self, occ: &Occupancy, outer: Rect, inner: Rect) {
        let (ww, wh) = (outer.x1 - outer.x0, outer.y1 - outer.y0);
        let mut to_obstacle = vec![FAR; ww * wh];
        let mut to_free = vec![FAR; ww * wh];
        let mut blocked = vec![false; ww * wh];
        for b in 0..wh {
            for a in 0..ww {
                let i = b * ww + a;
                blocked[i] = self.point_blocked(occ, outer.x0 + a, outer.y0 + b);
                if blocked[i] { to_obstacle[i] = 0.0 } else { to_free[i] = 0.0 }
            }
        }
        edt_2d(&mut to_obstacle, ww, wh);
        edt_2d(&mut to_free, ww, wh);
        for j in inner.y0..inner.y1 {
            for i in inner.x0..inner.x1 {
                let o = (j - outer.y0) * ww + (i - outer.x0);
                let d2 = if blocked[o] { to_free[o] } else { to_obstacle[o] };
                // From the point's centre to the boundary: half a point short of the nearest
                // other-side point's centre.
                let d = ((d2.sqrt() - 0.5) * self.h).clamp(0.0, self.cap);
                self.dist[j * self.w + i] = (d / FIELD_STEP_CM).round() as u16;
            }
        }
    }

    /// The stored distance at (x, y) cm, in units of [`FIELD_STEP_CM`]; the cap beyond the field.
    #[inline]
    fn at(&self, x: f64, y: f64) -> u16 {
        let i = (x / self.h).floor() + self.pad as f64;
        let j = (y / self.h).floor() + self.pad as f64;
        if i >= 0.0 && j >= 0.0 && (i as usize) < self.w && (j as usize) < self.hgt {
            self.dist[j as usize * self.w + i as usize]
        } else {
            (self.cap / FIELD_STEP_CM).round() as u16
        }
    }

    /// Repairs the field around cell `c` after it became blocked.
    fn block(&mut self, occ: &Occupancy, c: Cell) {
        let reach = (self.cap / self.h).ceil() as i64 + 1;
        let (k, pad) = (self.k as i64, self.pad as i64);
        let clip = |v: i64, hi: usize| v.clamp(0, hi as i64) as usize;
        let (x0, y0) = (i64::from(c.0) * k + pad, i64::from(c.1) * k + pad);
        let (x1, y1) = (x0 + k, y0 + k);
        let inner = Rect {
            x0: clip(x0 - reach, self.w),
            y0: clip(y0 - reach, self.hgt),
            x1: clip(x1 + reach, self.w),
            y1: clip(y1 + reach, self.hgt),
        };
        let outer = Rect {
            x0: clip(x0 - 2 * reach, self.w),
            y0: clip(y0 - 2 * reach, self.hgt),
            x1: clip(x1 + 2 * reach, self.w),
            y1: clip(y1 + 2 * reach, self.hgt),
        };
        self.recompute(occ, outer, inner);
    }
}

/// Squared Euclidean distance transform of a row-major `w × h` grid in place (0 at a source,
/// [`FAR`] elsewhere), in grid units: columns, then rows.
fn edt_2d(g: &mut [f64], w: usize, h: usize) {
    let n = w.max(h);
    let (mut f, mut d) = (vec![0.0; n], vec![0.0; n]);
    let (mut v, mut z) = (Vec::with_capacity(n), Vec::with_capacity(n + 1));
    for x in 0..w {
        for y in 0..h {
            f[y] = g[y * w + x];
        }
        edt_1d(&f[..h], &mut d[..h], &mut v, &mut z);
        for y in 0..h {
            g[y * w + x] = d[y];
        }
    }
    for y in 0..h {
        f[..w].copy_from_slice(&g[y * w..(y + 1) * w]);
        edt_1d(&f[..w], &mut d[..w], &mut v, &mut z);
        g[y * w..(y + 1) * w].copy_from_slice(&d[..w]);
    }
}

/// The lower envelope of the parabolas `(q − p)² + f(p)` over the points `p` with a finite `f`
/// (Felzenszwalb & Huttenlocher 2012), evaluated at every `q`.
fn edt_1d(f: &[f64], d: &mut [f64], v: &mut Vec<usize>, z: &mut Vec<f64>) {
    v.clear();
    z.clear();
    let meet = |p: usize, q: usize| {
        let (pf, qf) = (p as f64, q as f64);
        ((f[q] + qf * qf) - (f[p] + pf * pf)) / (2.0 * (qf - pf))
    };
    for q in (0..f.len()).filter(|&q| f[q] < FAR) {
        // Drop the parabolas the new one hides; the first one's region starts at −∞, so it is
        // never dropped (a finite meeting point lies right of it).
        let mut s = f64::NEG_INFINITY;
        while let (Some(&p), Some(&zl)) = (v.last(), z.last()) {
            s = meet(p, q);
            if s > zl {
                break;
            }
            v.pop();
            z.pop();
            s = f64::NEG_INFINITY;
        }
        v.push(q);
        z.push(s);
    }
    if v.is_empty() {
        d.fill(FAR);
        return;
    }
    let mut k = 0;
    for (q, out) in d.iter_mut().enumerate() {
        while k + 1 < v.len() && z[k + 1] < q as f64 {
            k += 1;
        }
        let p = v[k];
        *out = (q as f64 - p as f64).powi(2) + f[p];
    }
}

/// An angle wrapped to (−π, π].
fn wrap(a: f64) -> f64 {
    let a = (a + PI).rem_euclid(2.0 * PI) - PI;
    if a <= -PI { a + 2.0 * PI } else { a }
}

/// A standard normal draw (Box–Muller).
fn gauss(rng: &mut SeededRng) -> f64 {
    let u1: f64 = rng.random::<f64>().max(1e-300);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
}

/// An odometry increment in Thrun's terms: turn `rot1`, drive `trans` (negative: backwards),
/// turn `rot2`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OdometryStep {
    /// First turn, rad.
    pub rot1: f64,
    /// Translation, cm (negative when the robot moved backwards).
    pub trans: f64,
    /// Second turn, rad.
    pub rot2: f64,
}

impl OdometryStep {
    /// The increment from odometry pose `from` to `to`. A motion that points backwards is a
    /// backward translation with small turns, not a half turn (Thrun's remark to Table 5.6).
    pub fn between(from: Pose, to: Pose) -> Self {
        let (dx, dy) = (to.x - from.x, to.y - from.y);
        let mut trans = dx.hypot(dy);
        let mut rot1 = if trans < 1e-9 { 0.0 } else { wrap(dy.atan2(dx) - from.theta) };
        if rot1.abs() > PI / 2.0 {
            rot1 = wrap(rot1 + PI);
            trans = -trans;
        }
        Self { rot1, trans, rot2: wrap(wrap(to.theta - from.theta) - rot1) }
    }

    /// Standard deviations of (rot1, trans, rot2) under `m`.
    fn stds(&self, m: &MotionNoise) -> (f64, f64, f64) {
        let (r1, t, r2) = (self.rot1.abs(), self.trans.abs(), self.rot2.abs());
        let p2 = m.proportional * m.proportional;
        let v1 = m.rot_var_per_rad * r1 + m.rot_var_per_cm * t / 3.0 + p2 * r1 * r1;
        let vt = m.trans_var_per_cm * t + m.trans_var_per_rad * (r1 + r2) + p2 * t * t;
        let v2 = m.rot_var_per_rad * r2 + m.rot_var_per_cm * t * 2.0 / 3.0 + p2 * r2 * r2;
        (v1.sqrt().max(m.floor_rot_rad), vt.sqrt().max(m.floor_trans_cm), v2.sqrt().max(m.floor_rot_rad))
    }
}

/// Thrun's `sample_motion_model_odometry` (Table 5.6): `pose` moved by `step` with its turns and
/// translation perturbed by zero-mean Gaussians of the standard deviations `m` gives them.
pub fn sample_motion_model_odometry(pose: Pose, step: OdometryStep, m: &MotionNoise, rng: &mut SeededRng) -> Pose {
    let (s1, st, s2) = step.stds(m);
    sample_with(pose, step, (s1, st, s2), rng)
}

fn sample_with(pose: Pose, step: OdometryStep, (s1, st, s2): (f64, f64, f64), rng: &mut SeededRng) -> Pose {
    let r1 = step.rot1 + s1 * gauss(rng);
    let t = step.trans + st * gauss(rng);
    let r2 = step.rot2 + s2 * gauss(rng);
    let a = pose.theta + r1;
    Pose { x: pose.x + t * a.cos(), y: pose.y + t * a.sin(), theta: wrap(a + r2) }
}

/// The log-likelihood of a batch of readings (`local`, robot frame, cm) seen from `pose`: the
/// sum of the table's values at the field distances of their end points.
#[inline]
fn log_likelihood(field: &Field, table: &[f64], pose: Pose, local: &[(f64, f64)]) -> f64 {
    let (s, c) = pose.theta.sin_cos();
    local.iter().map(|&(rx, ry)| table[usize::from(field.at(pose.x + c * rx - s * ry, pose.y + s * rx + c * ry))]).sum()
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
    /// whose sample lands on a blocked cell samples again (up to four times), then stays where
    /// it was; a robot that did not move leaves the particles alone.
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
        for p in &mut self.particles {
            let old = p.pose;
            let free_before = !self.occ.blocked_at(old.x, old.y);
            for _ in 0..TRIES {
                let q = sample_with(old, step, stds, &mut self.rng);
                if !free_before || !self.occ.blocked_at(q.x, q.y) {
                    p.pose = q;
                    break;
                }
            }
        }
        Ok(())
    }

    /// Weighs the particles by a batch of readings (the likelihood field) and resamples when the
    /// effective sample size dropped below [`MclConfig::resample_below`] of the particles.
    /// Readings beyond the maximum range are ignored; with none left nothing changes.
    ///
    /// The recovery (augmented MCL) comes first, as in Thrun's Table 8.3 where the random
    /// particles are drawn before the measurement weighs them: the batch's likelihood under the
    /// particles as they are updates `w_slow` and `w_fast`; when they ask for random particles the
    /// particles are resampled with that fraction replaced by random ones, and then every
    /// particle, drawn or random, is weighed by the batch on the same footing.
    ///
    /// Feed each batch once: readings taken again from the same pose are not independent of the
    /// first ones (the simulator's are exactly the same), and weighing them twice makes the filter
    /// surer than it is.
    ///
    /// # Errors
    /// [`MclError::NotFinite`] when a reading holds a non-finite number or a negative range.
    pub fn correct(&mut self, readings: &[Reading]) -> Result<Correction, MclError> {
        for r in readings {
            nonnegative("reading range", r.range_cm)?;
            finite("reading bearing", r.bearing_rad)?;
        }
        let max = self.config.sensor.max_range_cm;
        let local: Vec<(f64, f64)> = readings
            .iter()
            .filter(|r| r.range_cm <= max)
            .map(|r| (r.range_cm * r.bearing_rad.cos(), r.range_cm * r.bearing_rad.sin()))
            .collect();
        if local.is_empty() {
            return Ok(Correction { n_eff: self.n_eff(), ..Correction::default() });
        }
        self.scratch.clear();
        for p in &self.particles {
            self.scratch.push(log_likelihood(&self.field, &self.table, p.pose, &local));
        }
        let n = local.len() as f64;
        let likelihood: f64 = self.particles.iter().zip(&self.scratch).map(|(p, ll)| p.weight * (ll / n).exp()).sum();
        let inject =
            if local.len() >= self.config.recovery.min_readings { self.recovery_fraction(likelihood) } else { 0.0 };
        let injected = if inject > 0.0 { self.resample_injecting(inject, &local) } else { 0 };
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
        Ok(Correction { used: local.len(), likelihood, n_eff, resampled: resample || injected > 0, injected })
    }

    fn normalise(&mut self, sum: f64) {
        let n = self.particles.len() as f64;
        for p in &mut self.particles {
            p.weight = if sum > 0.0 && sum.is_finite() { p.weight / sum } else { 1.0 / n };
        }
    }

    /// Updates `w_slow` and `w_fast` with a batch's likelihood; the fraction of random particles
    /// to inject.
    fn recovery_fraction(&mut self, likelihood: f64) -> f64 {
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
    /// probability `inject`, keeping each particle's log-likelihood of the batch `local` in
    /// `scratch` (a random one's computed afresh); returns how many were replaced.
    fn resample_injecting(&mut self, inject: f64, local: &[(f64, f64)]) -> usize {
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
                lls.push(log_likelihood(&self.field, &self.table, pose, local));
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
    fn random_free_pose(&mut self) -> Pose {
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
mod tests {
    use super::*;

    fn open_map() -> GridMap {
        GridMap::new(20, 20).expect("valid size")
    }

    #[test]
    fn the_distance_transform_is_exact_against_brute_force() {
        // Random sources on a 23 × 17 grid: every squared distance equals the brute-force one.
        let (w, h) = (23, 17);
        let mut rng = crate::experiment::rng(7);
        let src: Vec<bool> = (0..w * h).map(|_| rng.random::<f64>() < 0.08).collect();
        let mut g: Vec<f64> = src.iter().map(|&s| if s { 0.0 } else { FAR }).collect();
        edt_2d(&mut g, w, h);
        for y in 0..h {
            for x in 0..w {
                let best = (0..w * h)
                    .filter(|&i| src[i])
                    .map(|i| ((i % w) as f64 - x as f64).powi(2) + ((i / w) as f64 - y as f64).powi(2))
                    .fold(FAR, f64::min);
                assert_eq!(g[y * w + x], best, "({x}, {y})");
            }
        }
    }

    #[test]
    fn the_field_measures_to_walls_and_the_map_edge() {
        let mut map = open_map();
        map.set_obstacle((10, 10), true);
        let f = Mcl::new(&map, MclConfig::default(), Pose { x: 20.0, y: 20.0, theta: 0.0 }).expect("a filter");
        // 4 cm cells: cell (10, 10) spans [40, 44]²; 2 cm left of its face, the field says 2 cm
        // (to half a field point).
        assert!((f.field_distance_cm(38.1, 42.1) - 2.0).abs() <= 0.3, "{}", f.field_distance_cm(38.1, 42.1));
        // Inside the obstacle, the distance to free space.
        assert!((f.field_distance_cm(41.1, 42.1) - 1.0).abs() <= 0.3);
        // The map's edge is a wall: 1.5 cm from it, and 1.5 cm beyond it.
        assert!((f.field_distance_cm(1.6, 30.0) - 1.5).abs() <= 0.3);
        assert!((f.field_distance_cm(-1.4, 30.0) - 1.5).abs() <= 0.3);
        // Far from everything: the cap.
        assert!((f.field_distance_cm(20.0, 20.0) - 5.0).abs() < 1e-9);
    }

    #[test]
    fn a_filed_obstacle_repairs_the_field_as_a_full_recompute_would() {
        let mut map = open_map();
        map.set_obstacle((5, 5), true);
        let start = Pose { x: 60.0, y: 60.0, theta: 0.0 };
        let mut f = Mcl::new(&map, MclConfig::default(), start).expect("a filter");
        for c in [(6, 5), (12, 12), (0, 0), (19, 3)] {
            assert!(f.add_obstacle(c));
            map.set_obstacle(c, true);
        }
        assert!(!f.add_obstacle((6, 5)), "already blocked");
        assert!(!f.add_obstacle((-1, 3)), "off the map");
        let fresh = Mcl::new(&map, MclConfig::default(), start).expect("a filter");
        assert_eq!(f.field.dist, fresh.field.dist);
    }

    #[test]
    fn odometry_steps_recompose_the_motion() {
        let from = Pose { x: 3.0, y: -2.0, theta: 0.4 };
        for to in [
            Pose { x: 8.0, y: 1.0, theta: 1.0 },
            Pose { x: -1.0, y: -4.0, theta: 0.5 },
            Pose { x: 3.0, y: -2.0, theta: -2.0 },
        ] {
            let s = OdometryStep::between(from, to);
            let m = MotionNoise {
                proportional: 0.0,
                floor_rot_rad: 0.0,
                floor_trans_cm: 0.0,
                ..MotionNoise::from_wheel_noise(0.0)
            };
            let mut rng = crate::experiment::rng(1);
            let q = sample_motion_model_odometry(from, s, &m, &mut rng);
            assert!((q.x - to.x).abs() < 1e-9 && (q.y - to.y).abs() < 1e-9, "{q:?} {to:?}");
            assert!(wrap(q.theta - to.theta).abs() < 1e-9);
            assert!(s.rot1.abs() <= PI / 2.0);
        }
    }

    #[test]
    fn the_motion_noise_matches_the_simulated_wheels() {
        // 100 cm straight at 5 %: the heading's deviation is 0.05·√2·√(100·v·dt)/T.
        let m = MotionNoise::from_wheel_noise(0.05);
        let expected = 0.05 * 2f64.sqrt() * (100.0 * TOP_SPEED_CM_S * TICK_S).sqrt() / TRACK_CM;
        assert!(((m.rot_var_per_cm * 100.0).sqrt() - expected).abs() < 1e-12);
    }

    #[test]
    fn bad_settings_and_inputs_are_errors_not_panics() {
        let map = open_map();
        let start = Pose { x: 20.0, y: 20.0, theta: 0.0 };
        let c = MclConfig { particles: 0, ..MclConfig::default() };
        assert!(matches!(Mcl::new(&map, c, start), Err(MclError::Range { field: "particles", .. })));
        let mut c = MclConfig::default();
        c.sensor.sigma_cm = f64::NAN;
        assert!(matches!(Mcl::new(&map, c, start), Err(MclError::Range { field: "sigma_cm", .. })));
        let bad = Pose { x: f64::NAN, ..start };
        assert!(matches!(Mcl::new(&map, MclConfig::default(), bad), Err(MclError::NotFinite { .. })));
        let off = Pose { x: -5.0, ..start };
        assert!(matches!(Mcl::new(&map, MclConfig::default(), off), Err(MclError::Blocked { .. })));
        let mut f = Mcl::new(&map, MclConfig::default(), start).expect("a filter");
        assert!(f.predict(start, Pose { theta: f64::INFINITY, ..start }).is_err());
        assert!(f.correct(&[Reading { range_cm: -1.0, bearing_rad: 0.0 }]).is_err());
        assert!(f.correct(&[Reading { range_cm: 1.0, bearing_rad: f64::NAN }]).is_err());
        let mut full = open_map();
        for i in 0..full.len() {
            full.set_obstacle(full.cell(i), true);
        }
        assert!(matches!(Mcl::global(&full, MclConfig::default()), Err(MclError::NoFreeSpace)));
        assert_eq!(crate::error::Kind::kind(&MclError::NoFreeSpace), crate::error::ErrorKind::BadInput);
    }

    #[test]
    fn global_localisation_spreads_over_the_free_space() {
        let mut map = open_map();
        for y in 0..20 {
            map.set_obstacle((10, y), true);
        }
        let f = Mcl::global(&map, MclConfig::default()).expect("a filter");
        assert_eq!(f.particles().len(), DEFAULT_PARTICLES);
        assert!(f.particles().iter().all(|p| !f.is_blocked(p.pose.x, p.pose.y)));
        // Both halves get particles, and the spread is the room's.
        let left = f.particles().iter().filter(|p| p.pose.x < 40.0).count();
        assert!((350..650).contains(&left), "{left}");
        assert!(f.estimate().spread_cm() > 20.0);
    }

    #[test]
    fn wrap_stays_in_the_half_open_circle() {
        for a in [-7.0, -PI, -1.0, 0.0, 1.0, PI, 4.0, 100.0] {
            let w = wrap(a);
            assert!(w > -PI - 1e-12 && w <= PI + 1e-12, "{a} -> {w}");
            assert!(((w - a) / (2.0 * PI)).round() * 2.0 * PI - (w - a) < 1e-9);
        }
    }
}
