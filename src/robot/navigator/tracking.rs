//! Mode II with Monte Carlo localisation ([`crate::robot::mcl`]): the navigator keeps a particle
//! filter over the robot's pose in the map frame beside the robot's own odometry.
//!
//! - Every pose report (`POSE`, and the odometry pose in `SIDE`) moves the particles by the
//!   odometry increment since the previous one (the increment is the same in any odometry frame,
//!   so a report is used whichever `SETPOSE` the robot last applied; the first report after a
//!   `SETPOSE` counts from the pose it set).
//! - Every `SIDE` message's ranges (left at −90°, right at +90° of the heading), and once each
//!   stop's batch of `OBST` readings, weigh the particles against the map as it was planned on
//!   (its obstacles and its edge). Not against the obstacles the robot reported: they were
//!   placed from the estimate itself, so readings that fit them pull the filter along its own
//!   error (measured: the half-known random world at noise 0.10 reached 5 of 10 with them, 19 of
//!   20 without).
//! - Every beam of those, and a side sensor that met nothing within its reach, also passed free
//!   space: the free stretches weigh the particles too, whatever the beam met, known or not
//!   ([`Mcl::correct_beams`]).
//! - At a stop where the filter has no correction (it is not sure, or it is sure of a pose the
//!   readings do not fit, so they were gated out), the scan match of the stop's readings against
//!   the map (bounded by the plausible drift, as without a filter) corrects the pose, the cloud
//!   moves rigidly onto the corrected pose ([`Mcl::move_to`]: it keeps its spread in every
//!   direction, since a match against one wall says nothing along it) and the stop's readings
//!   are weighed again from there.
//! - At the target by its estimate, the robot looks around before it counts as arrived
//!   ([`super::NavConfig::looks`], [`NavEvent::LookingAround`]): a small loop around the target's
//!   centre turns it on the spot so that its side sensors sweep every direction, and the filter
//!   weighs what they see of the map's walls and edge (or that they see none within reach);
//!   when that moves the estimate off the target, the robot drives there again.
//! - When the filter is sure of the pose ([`SURE_SPREAD_CM`]) and the robot's odometry is off
//!   its estimate by more than [`FIX_CM`] or [`FIX_DEG`], the robot is given the estimate with
//!   `SETPOSE`: while it drives (as the reply to its `SIDE`), and at a stop (before the new
//!   route), where the stop's readings move with it onto the map. The navigator plans and
//!   replans from that estimate, and reports how sure it was ([`Localization`]).

use serde::Serialize;

use super::{NavEvent, Navigator};
use crate::map::{Cell, nearest_point_of_cell_cm};
pub use crate::robot::events::Cloud;
use crate::robot::localize::Correction;
use crate::robot::mcl::{Estimate, Mcl, MclConfig, MclError, RANGE_SLACK_CM, Reading, wrap};
use crate::robot::protocol::{SIDE_VERSION, SideReadings, ToRobot};
use crate::robot::sim::Pose;

/// The filter counts as sure of the position while the particles' radial spread is below this, cm.
pub const SURE_SPREAD_CM: f64 = 3.0;
/// The robot's odometry is given the estimate when it is off by more than this, cm …
pub const FIX_CM: f64 = 1.0;
/// … or by more than this, degrees.
pub const FIX_DEG: f64 = 1.5;
/// A reading counts as one of the map's obstacles when its end, seen from the estimate, is within
/// this plus the estimate's spread of a boundary, cm …
pub const GATE_CM: f64 = 3.0;
/// … and never farther than this (the likelihood field stops at 5 cm).
pub const GATE_MAX_CM: f64 = 4.5;
/// A report lies this far beyond the face its beam met, cm: the simulator's `OBST` point 0.6 cm
/// inside the cell it met, its side range at its first sample more than 0.4 cm deep (every
/// 0.2 cm), each rounded to whole cm. The filter weighs the face (without this, at noise 0 a
/// side range of 9 cm to a wall 8.2 cm away moved a perfect odometry by 2.3 cm).
pub const REPORT_DEPTH_CM: f64 = 0.5;
/// A beam passed free up to this short of the point it reports, cm (a report lies about half a
/// cm inside what it met and is rounded to whole cm).
pub const FREE_MARGIN_CM: f64 = 1.5;
/// The look-around loop's waypoints lie this far from the target's centre, cm (at most 3/4 of a
/// cell, so that they stay in the target's cell and its four neighbours) …
pub const LOOK_CM: f64 = 3.0;
/// … and never nearer than this (the BS2 counts a waypoint within 2 cm as reached).
pub const LOOK_MIN_CM: f64 = 2.0;
/// A look around that moved the filter's estimate by no more than this counts as settled: the
/// robot has arrived, cm.
pub const LOOK_SETTLED_CM: f64 = 1.0;
/// Looks at the target at most by default ([`super::NavConfig::looks`]): after one moved the
/// estimate off the target, the robot drives there again and looks again.
pub const DEFAULT_LOOKS: usize = 5;
/// At the start of a look the cloud widens to at least this radial spread around its estimate,
/// cm …
pub const LOOK_WIDEN_CM: f64 = 8.0;
/// … and this heading spread, degrees.
pub const LOOK_WIDEN_DEG: f64 = 5.0;
/// While the robot drives, a cloud is kept every this many weighings (besides one at each stop).
pub const CLOUD_EVERY: usize = 20;
/// Particles kept per stop for the report's clouds (a plot needs no more).
pub const CLOUD_POINTS: usize = 300;

/// The filter's state in a navigation.
pub(super) struct Tracker {
    mcl: Mcl,
    /// The latest odometry pose the filter moved the particles to (the robot's frame).
    odo: Option<Pose>,
}

impl Tracker {
    pub(super) fn new(map: &crate::map::GridMap, config: MclConfig) -> Result<Self, MclError> {
        let (x, y) = crate::map::cell_centre_cm(map.start(), map.cell_size_cm());
        let start = Pose { x: x.round(), y: y.round(), theta: 0.0 };
        Ok(Self { mcl: Mcl::new(map, config, start)?, odo: None })
    }
}

/// How sure the filter was over a navigation (`navigate --json`: `localization`).
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct Localization {
    /// The filter's particles.
    pub particles: usize,
    /// Batches of readings weighed (`SIDE` messages and stops).
    pub corrections: usize,
    /// `SETPOSE`s sent from the estimate while the robot drove.
    pub fixes_driving: usize,
    /// Mean radial spread of the particles after each weighing, cm.
    pub mean_spread_cm: f64,
    /// Readings left out because they met something the filter's map does not hold.
    pub unmapped_readings: usize,
    /// The spread at the end, cm.
    pub final_spread_cm: f64,
    /// Weighings after which the filter was not sure of the position (spread ≥ [`SURE_SPREAD_CM`]).
    pub unsure: usize,
    /// Loops driven at the target to localise before arriving ([`NavEvent::LookingAround`]).
    pub looks: usize,
    /// The particles at each stop after its readings were weighed, and every [`CLOUD_EVERY`]
    /// weighings while driving (at most [`CLOUD_POINTS`] each); for plots, not in the JSON.
    #[serde(skip)]
    pub clouds: Vec<Cloud>,
}

fn pose_of(x: f64, y: f64, heading_deg: f64) -> Pose {
    Pose { x, y, theta: heading_deg.to_radians() }
}

fn degrees(rad: f64) -> f64 {
    rad.to_degrees().rem_euclid(360.0)
}

impl Navigator {
    /// Whether the navigator localises with the particle filter.
    pub(super) fn tracking(&self) -> bool {
        self.tracker.is_some()
    }

    /// A pose report in the robot's odometry frame: the particles follow the increment.
    pub(super) fn track_odometry(&mut self, x: f64, y: f64, heading_deg: f64) {
        let Some(t) = &mut self.tracker else { return };
        let now = pose_of(x, y, heading_deg);
        if let Some(from) = t.odo {
            // Poses are finite whole numbers from the parser: predict cannot fail on them.
            let _ = t.mcl.predict(from, now);
        }
        t.odo = Some(now);
    }

    /// The robot reset: its odometry starts again from its power-up pose, so its next report is
    /// no increment from the last one; the chain restarts from the `SETPOSE` that restores it
    /// (the robot stopped where it was: the particles stay).
    pub(super) fn track_reset(&mut self) {
        if let Some(t) = &mut self.tracker {
            t.odo = None;
        }
    }

    /// The robot is sent `SETPOSE` (x, y, heading): its odometry counts from there.
    pub(super) fn track_set_pose(&mut self, x: i32, y: i32, heading_deg: i32) {
        if let Some(t) = &mut self.tracker {
            t.odo = Some(pose_of(f64::from(x), f64::from(y), f64::from(heading_deg)));
        }
    }

    /// Weighs the readings that fit the filter's map seen from the current estimate (within
    /// [`GATE_CM`] plus the spread of a boundary); the rest met obstacles the map does not hold
    /// (yet) and would pull the particles towards whatever known wall they happen to resemble.
    ///
    /// Every beam also passed free up to [`FREE_MARGIN_CM`] short of what it met, and a side
    /// sensor that met nothing (`nothing`, bearings) passed free over its whole reach: those
    /// stretches weigh whatever they met, known or not (a pose whose map blocks them is wrong).
    fn weigh(&mut self, readings: &[Reading], nothing: &[f64]) -> Option<Estimate> {
        let t = self.tracker.as_mut()?;
        let reach = t.mcl.config().sensor.max_range_cm - RANGE_SLACK_CM - FREE_MARGIN_CM;
        let free: Vec<Reading> = readings
            .iter()
            .map(|r| Reading { range_cm: r.range_cm - FREE_MARGIN_CM, bearing_rad: r.bearing_rad })
            .chain(nothing.iter().map(|&b| Reading { range_cm: reach, bearing_rad: b }))
            .filter(|r| r.range_cm > 0.0)
            .collect();
        let before = t.mcl.estimate();
        let gate = (GATE_CM + before.spread_cm()).min(GATE_MAX_CM);
        let p = before.pose;
        // Weighed where the beam met the face, not where the report lies.
        let hits = readings
            .iter()
            .map(|r| Reading { range_cm: (r.range_cm - REPORT_DEPTH_CM).max(0.0), bearing_rad: r.bearing_rad });
        let known: Vec<Reading> = hits
            .filter(|r| {
                let a = p.theta + r.bearing_rad;
                t.mcl.field_distance_cm(p.x + r.range_cm * a.cos(), p.y + r.range_cm * a.sin()) <= gate
            })
            .collect();
        self.report.localization.unmapped_readings += readings.len() - known.len();
        let c = t.mcl.correct_beams(&known, &free).ok()?;
        if c.used + c.free_used == 0 {
            return None;
        }
        let e = t.mcl.estimate();
        let l = &mut self.report.localization;
        l.corrections += 1;
        l.mean_spread_cm += (e.spread_cm() - l.mean_spread_cm) / l.corrections as f64;
        l.final_spread_cm = e.spread_cm();
        if e.spread_cm() >= SURE_SPREAD_CM {
            l.unsure += 1;
        }
        Some(e)
    }

    /// The estimate, when the filter is sure of it and the odometry `odo` is off it by more than
    /// [`FIX_CM`] or [`FIX_DEG`].
    fn fix_for(e: &Estimate, odo: Pose) -> Option<Pose> {
        if e.spread_cm() >= SURE_SPREAD_CM {
            return None;
        }
        let off = (e.pose.x - odo.x).hypot(e.pose.y - odo.y);
        let turn = wrap(e.pose.theta - odo.theta).abs().to_degrees();
        (off > FIX_CM || turn > FIX_DEG).then_some(e.pose)
    }

    /// `SIDE`: predict to its odometry pose and weigh its ranges; `Some(SETPOSE)` to send as the
    /// reply when the robot's odometry should take the estimate.
    pub(super) fn track_side(&mut self, side: &SideReadings, on_event: &mut dyn FnMut(&NavEvent)) -> Option<ToRobot> {
        if !self.tracking() || self.pending.iter().any(|m| matches!(m, ToRobot::SetPose { .. })) {
            return None;
        }
        let (x, y, h) = (f64::from(side.x_cm), f64::from(side.y_cm), f64::from(side.heading_deg));
        self.track_odometry(x, y, h);
        let ranges = [(side.left_cm, -std::f64::consts::FRAC_PI_2), (side.right_cm, std::f64::consts::FRAC_PI_2)];
        let readings: Vec<Reading> =
            ranges.iter().filter_map(|&(r, b)| r.map(|r| Reading { range_cm: f64::from(r), bearing_rad: b })).collect();
        let nothing: Vec<f64> = ranges.iter().filter(|(r, _)| r.is_none()).map(|&(_, b)| b).collect();
        let e = self.weigh(&readings, &nothing)?;
        let keep = self.report.localization.corrections.is_multiple_of(CLOUD_EVERY);
        self.send_cloud(&e, keep, on_event);
        let to = Self::fix_for(&e, pose_of(x, y, h))?;
        let set = ToRobot::SetPose {
            x_cm: to.x.round() as i32,
            y_cm: to.y.round() as i32,
            heading_deg: degrees(to.theta).round() as i32,
        };
        // The estimate jumps: no distance is driven by it.
        self.pose = Some([to.x.round(), to.y.round()]);
        self.heading = degrees(to.theta).round();
        self.report.localization.fixes_driving += 1;
        Some(set)
    }

    /// A stop: predict to the pose `at` (heading in the navigator's `heading`) the robot reported
    /// there and weigh the stop's readings (odometry frame); the correction that takes the
    /// odometry onto the estimate when the filter is sure of it and the odometry is off.
    pub(super) fn track_stop(
        &mut self,
        at: [f64; 2],
        readings: &[[f64; 2]],
        on_event: &mut dyn FnMut(&NavEvent),
    ) -> Option<Correction> {
        self.tracker.as_ref()?;
        let heading = self.heading;
        self.track_odometry(at[0], at[1], heading);
        let odo = pose_of(at[0], at[1], heading);
        let batch: Vec<Reading> = readings.iter().map(|&p| Reading::from_odometry_point(odo, p)).collect();
        let e = self.weigh(&batch, &[])?;
        self.send_cloud(&e, true, on_event);
        let to = Self::fix_for(&e, odo)?;
        Some(Correction {
            dx: to.x - odo.x,
            dy: to.y - odo.y,
            dtheta: wrap(to.theta - odo.theta),
            pivot: at,
            matched: batch.len(),
            points: batch.len(),
        })
    }

    /// The filter's spread, cm (`None` without a filter).
    pub(super) fn filter_spread(&self) -> Option<f64> {
        self.tracker.as_ref().map(|t| t.mcl.estimate().spread_cm())
    }

    /// The scan match corrected the odometry pose `at` (the navigator's heading) by `k` where the
    /// filter had no correction: the cloud moves rigidly onto the corrected pose, keeping its
    /// spread in every direction (a match against one wall says nothing along it), and the
    /// stop's `readings` (odometry frame) are weighed again from there.
    pub(super) fn track_restart(
        &mut self,
        at: [f64; 2],
        k: &Correction,
        readings: &[[f64; 2]],
        on_event: &mut dyn FnMut(&NavEvent),
    ) {
        let heading = self.heading;
        let Some(t) = &mut self.tracker else { return };
        let to = k.apply(at);
        let pose = pose_of(to[0], to[1], heading + k.dtheta.to_degrees());
        let _ = t.mcl.move_to(pose);
        let odo = pose_of(at[0], at[1], heading);
        let batch: Vec<Reading> = readings.iter().map(|&p| Reading::from_odometry_point(odo, p)).collect();
        if let Some(e) = self.weigh(&batch, &[]) {
            self.send_cloud(&e, true, on_event);
        }
    }

    /// The cloud after a weighing, as [`NavEvent::Particles`] (after every weighing, for a live
    /// view), kept in the report when `keep`.
    fn send_cloud(&mut self, e: &Estimate, keep: bool, on_event: &mut dyn FnMut(&NavEvent)) {
        let Some(t) = &self.tracker else { return };
        let ps = t.mcl.particles();
        let every = ps.len().div_ceil(CLOUD_POINTS).max(1);
        let points = ps.iter().step_by(every).map(|p| [p.pose.x as f32, p.pose.y as f32]).collect();
        let cloud = Cloud { estimate: [e.pose.x, e.pose.y, degrees(e.pose.theta)], spread_cm: e.spread_cm(), points };
        if keep {
            self.report.localization.clouds.push(cloud.clone());
        }
        self.emit(on_event, NavEvent::Particles(cloud));
    }

    /// At the target by its estimate: sends the look-around route (waypoints [`LOOK_CM`] from the
    /// target's centre in the four axis directions where the C-space is free, then the centre),
    /// so that the side sensors sweep every direction while the robot turns, when the filter can
    /// learn something there: it localises, the robot speaks `SIDE`, fewer than [`super::NavConfig::looks`]
    /// looks were driven, and the map the filter holds has an obstacle or its edge within the
    /// side sensors' reach of the target. The cloud widens first to at least [`LOOK_WIDEN_CM`]
    /// and [`LOOK_WIDEN_DEG`] around its estimate. `false`: no look, the robot counts as arrived.
    pub(super) fn look_around(&mut self, on_event: &mut dyn FnMut(&NavEvent)) -> bool {
        let Some(t) = &self.tracker else { return false };
        let from = t.mcl.estimate().pose;
        let reach = t.mcl.config().sensor.max_range_cm - RANGE_SLACK_CM;
        let d = LOOK_CM.min(0.75 * self.cell_cm()).round();
        let target = self.colony.map().target();
        if self.protocol < SIDE_VERSION
            || self.report.localization.looks >= self.cfg.looks
            || d < LOOK_MIN_CM
            || !self.known_within(target, reach)
        {
            return false;
        }
        let c = self.centre_cm(target);
        let d = d as i32;
        let mut loop_cm: Vec<[i32; 2]> = [[d, 0], [0, d], [-d, 0], [0, -d]]
            .iter()
            .map(|o| [c[0] + o[0], c[1] + o[1]])
            .filter(|&[x, y]| self.colony.cspace().is_free(self.cell_of(f64::from(x), f64::from(y))))
            .collect();
        if loop_cm.len() < 2 {
            return false;
        }
        loop_cm.push(c);
        self.report.localization.looks += 1;
        if let Some(t) = &mut self.tracker {
            // A cloud that saw no wall for metres may be sure of a pose it never observed: it
            // widens, so that what the loop sees can move it.
            let e = t.mcl.estimate();
            if e.spread_cm() < LOOK_WIDEN_CM {
                let heading = e.std_theta_rad.max(LOOK_WIDEN_DEG.to_radians());
                // (An estimate on what the filter's map holds blocked keeps the cloud as it is.)
                let _ = t.mcl.reset(e.pose, LOOK_WIDEN_CM / std::f64::consts::SQRT_2, heading);
            }
        }
        self.route_id = self.route_id.wrapping_add(1);
        self.look_route = Some((self.route_id, [from.x, from.y]));
        self.waypoints = loop_cm.clone();
        self.pending.retain(|m| !matches!(m, ToRobot::Route { .. } | ToRobot::Go { .. }));
        self.pending.push_back(ToRobot::Route { route: self.route_id, count: loop_cm.len() as u16 });
        self.pending.push_back(ToRobot::Go { route: self.route_id });
        self.route_active = true;
        let look = self.report.localization.looks;
        self.emit(on_event, NavEvent::LookingAround { route: self.route_id, waypoints: loop_cm, look });
        true
    }

    /// Whether a look around that started with the filter's estimate at `from` left it there
    /// (within [`LOOK_SETTLED_CM`]) and sure of it ([`SURE_SPREAD_CM`]).
    pub(super) fn look_settled(&self, from: [f64; 2]) -> bool {
        self.tracker.as_ref().is_some_and(|t| {
            let e = t.mcl.estimate();
            (e.pose.x - from[0]).hypot(e.pose.y - from[1]) <= LOOK_SETTLED_CM && e.spread_cm() < SURE_SPREAD_CM
        })
    }

    /// Whether the planner's map as it was planned on (the filter's map) has an obstacle, or its
    /// edge, within `reach_cm` of the centre of `cell`.
    fn known_within(&self, cell: Cell, reach_cm: f64) -> bool {
        let cm = self.cell_cm();
        let (x, y) = crate::map::cell_centre_cm(cell, cm);
        let k = (reach_cm / cm).ceil() as i32 + 1;
        (cell.1 - k..=cell.1 + k).any(|gy| {
            (cell.0 - k..=cell.0 + k).any(|gx| {
                let (px, py) = nearest_point_of_cell_cm(x, y, (gx, gy), cm);
                self.base.is_obstacle((gx, gy)) && (x - px).hypot(y - py) <= reach_cm
            })
        })
    }
}
