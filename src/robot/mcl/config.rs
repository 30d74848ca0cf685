//! The filter's settings: the sensor model, the recovery from a kidnapping, the particle count,
//! the start's uncertainty and the seed.

use super::super::sim::DEFAULT_SENSOR_RANGE_CM;
use super::motion::MotionNoise;
use super::{DEFAULT_PARTICLES, MAX_PARTICLES, MclError, RANGE_SLACK_CM};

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
    /// Negative information: the probability that a beam reports nothing (or something farther)
    /// where the map holds an obstacle on its way. A free stretch ([`super::Mcl::correct_beams`])
    /// that a pose's map blocks costs `ln(free_miss)` once the obstacle stands [`FREE_RAMP_CM`]
    /// inside it, proportionally less before (1: free stretches weigh nothing).
    pub free_miss: f64,
}

/// An obstacle standing this far inside a free stretch costs the whole `ln(free_miss)`, cm (the
/// ranges are whole cm; the simulator samples a beam every fraction of a cm).
pub const FREE_RAMP_CM: f64 = 1.0;

impl SensorModel {
    /// The model for a robot whose IR reaches `sensor_range_cm` beyond its body of radius
    /// `body_radius_cm`: σ = 1 cm (a report is rounded to whole cm and lies about half a cm
    /// inside what it met), 90 % hit, 10 % random, a field of 0.5 cm; a beam misses a mapped
    /// obstacle on its way 5 % of the time.
    pub fn for_robot(sensor_range_cm: f64, body_radius_cm: f64) -> Self {
        Self {
            sigma_cm: 1.0,
            z_hit: 0.9,
            z_rand: 0.1,
            max_range_cm: sensor_range_cm + body_radius_cm + RANGE_SLACK_CM,
            resolution_cm: 0.5,
            free_miss: 0.05,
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

/// The least wheel noise the motion model is given, relative: the robot's pose reports are whole
/// cm and whole degrees, so even a noiseless robot's increments are never exact.
pub const MIN_WHEEL_NOISE: f64 = 0.01;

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
        check("free_miss", s.free_miss, s.free_miss > 0.0 && s.free_miss <= 1.0, "(0, 1]")?;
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
