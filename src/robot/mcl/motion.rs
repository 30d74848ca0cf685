//! The odometry motion model (Thrun, Burgard & Fox, ch. 5.4): an increment as two turns and a
//! translation, its noise from the simulator's wheel noise, and sampling a moved pose.

use std::f64::consts::PI;

use rand::RngExt;

use super::super::sim::{Pose, TICK_S, TOP_SPEED_CM_S, TRACK_CM};
use crate::experiment::SeededRng;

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

/// An angle wrapped to (−π, π].
pub fn wrap(a: f64) -> f64 {
    let a = (a + PI).rem_euclid(2.0 * PI) - PI;
    if a <= -PI { a + 2.0 * PI } else { a }
}

/// A standard normal draw (Box–Muller).
pub(super) fn gauss(rng: &mut SeededRng) -> f64 {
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
    pub(super) fn stds(&self, m: &MotionNoise) -> (f64, f64, f64) {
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

pub(super) fn sample_with(pose: Pose, step: OdometryStep, (s1, st, s2): (f64, f64, f64), rng: &mut SeededRng) -> Pose {
    let r1 = step.rot1 + s1 * gauss(rng);
    let t = step.trans + st * gauss(rng);
    let r2 = step.rot2 + s2 * gauss(rng);
    let a = pose.theta + r1;
    Pose { x: pose.x + t * a.cos(), y: pose.y + t * a.sin(), theta: wrap(a + r2) }
}
