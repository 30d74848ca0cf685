//! Mode II under drift: what the navigator does when the robot stops for an obstacle, and when
//! its pose estimate drifts. At each stop ([`Navigator::replan_at_stop`]) it corrects the pose
//! from the stop's readings (the particle filter's estimate, or the scan match against the map as
//! it was before any report, [`crate::robot::localize::match_scan`]), files the readings as
//! obstacles, gives up route cells too tight for the robot, forgets reports that seal every
//! route, backs off after stopping again for what the map holds, and replans from where the robot
//! stands.

use super::{NavEvent, Navigator};
use crate::map::Cell;
use crate::robot::protocol::ToRobot;
use std::sync::atomic::{AtomicBool, Ordering};

/// How often a navigation may forget reported obstacles that sealed every route.
const MAX_FORGET_ROUNDS: usize = 40;
/// What a reported obstacle that was forgotten once and reported again weighs on top of its
/// sightings, when only forgetting it too opens a route.
const PERMANENT_WEIGHT: u32 = 8;

/// Whether cell `a` lies within `r` cells of cell `b` (centre to centre): an obstacle there
/// blocks `b` for a robot of C-space radius `r`.
fn within_radius(a: Cell, b: Cell, r: f64) -> bool {
    f64::from((a.0 - b.0).pow(2) + (a.1 - b.1).pow(2)) <= r * r + 1e-9
}

impl Navigator {
    /// The robot's cell, or the nearest cell it may stand on (within 3 cells).
    pub(super) fn plan_from(&self) -> Cell {
        let Some([x, y]) = self.pose else { return self.colony.map().start() };
        let c = self.cell_of(x, y);
        let cs = self.colony.cspace();
        if cs.is_free(c) {
            return c;
        }
        // The free cell whose centre lies nearest to where the robot stands (in cm: a robot at
        // an obstacle's face is planned from the side it is on).
        let mut best = c;
        let mut best_d = f64::INFINITY;
        for dy in -3..=3 {
            for dx in -3..=3 {
                let n = (c.0 + dx, c.1 + dy);
                let (nx, ny) = crate::map::cell_centre_cm(n, self.cell_cm());
                let d = (nx - x).hypot(ny - y);
                if cs.is_free(n) && d < best_d {
                    best = n;
                    best_d = d;
                }
            }
        }
        best
    }

    /// After stopping again and again for what the map holds: the robot stands on its cell, so
    /// no reported obstacle blocks it there. When reports (filed from drifting pose estimates)
    /// block the robot's cell for it while the map before them did not, they are forgotten and
    /// the robot is planned from where it stands rather than sent to a free cell through them.
    /// (Not at the first stop: a point robot stands right at the face of what it touched, and
    /// that cell is an obstacle.)
    pub(super) fn free_robot_cell(&mut self, on_event: &mut dyn FnMut(&NavEvent)) {
        let Some([x, y]) = self.pose else { return };
        let rc = self.cell_of(x, y);
        if self.colony.cspace().is_free(rc) || !crate::map::CSpace::new(&self.base).is_free(rc) {
            return;
        }
        let r = self.base.robot_radius();
        let forget: Vec<Cell> = self.filed.iter().map(|f| f.0).filter(|&c| within_radius(c, rc, r)).collect();
        if !forget.is_empty() {
            self.forget(forget, on_event);
        }
    }

    /// How far a stop's reading may lie from an obstacle the map held before any report and
    /// still be that obstacle, cm: [`super::GATE_CM`] plus the pose's uncertainty (the filter's spread, or
    /// the plausible drift `drift_cm` without a sure filter), at most [`super::GATE_MAX_CM`].
    fn explained_within(&self, drift_cm: f64) -> f64 {
        let u = self.filter_spread().filter(|&s| s < super::SURE_SPREAD_CM).unwrap_or(drift_cm);
        (super::GATE_CM + u).min(super::GATE_MAX_CM)
    }

    pub(super) fn forget(&mut self, cells: Vec<Cell>, on_event: &mut dyn FnMut(&NavEvent)) {
        self.forget_rounds += 1;
        self.forgotten_cells.extend(&cells);
        self.colony.remove_obstacles(&cells);
        self.filed.retain(|f| !cells.contains(&f.0));
        self.report.tight_cells.retain(|c| !cells.contains(c));
        self.report.forgotten += cells.len();
        self.emit(on_event, NavEvent::Forgotten { cells });
    }

    /// A cell within `reach` cells of the robot that keeps clearly further from the obstacles
    /// around it than the robot's own cell (free for the robot, the nearest such one when several
    /// keep as far): where to back off to after stopping again for obstacles the map holds.
    pub(super) fn backoff_from(&self, reach: i32) -> Option<Cell> {
        let [x, y] = self.pose?;
        let rc = self.cell_of(x, y);
        let (map, cs) = (self.colony.map(), self.colony.cspace());
        let look = reach + 3;
        let clearance = |c: Cell| -> f64 {
            let mut best = f64::from(look);
            for dy in -look..=look {
                for dx in -look..=look {
                    let n = (c.0 + dx, c.1 + dy);
                    if !map.contains(n) || map.is_obstacle(n) {
                        best = best.min(f64::from(dx * dx + dy * dy).sqrt());
                    }
                }
            }
            best
        };
        let here = clearance(rc);
        let mut best: Option<(f64, i32, Cell)> = None;
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let c = (rc.0 + dx, rc.1 + dy);
                if (dx, dy) == (0, 0) || !cs.is_free(c) {
                    continue;
                }
                let (k, d) = (clearance(c), dx * dx + dy * dy);
                if k > here + 0.5 && best.is_none_or(|(bk, bd, _)| k > bk + 1e-9 || ((k - bk).abs() < 1e-9 && d < bd)) {
                    best = Some((k, d, c));
                }
            }
        }
        best.map(|b| b.2)
    }

    /// Replans from `from`; when no route exists with every reported obstacle, forgets the
    /// lightest set of them that opens one ([`crate::robot::localize::obstacles_to_forget`]: a drifting
    /// robot files obstacles where they are not) and plans again, a few times at most.
    pub(super) fn plan_or_forget(
        &mut self,
        mut from: Cell,
        cancel: &AtomicBool,
        on_event: &mut dyn FnMut(&NavEvent),
    ) -> Result<(), String> {
        let mut tries = 0;
        loop {
            let why = match self.plan(from, true, cancel, on_event) {
                Ok(()) => return Ok(()),
                Err(why) => why,
            };
            tries += 1;
            // A robot without drift files obstacles where they are; and a navigation forgets
            // only so often (a world that is truly closed is not explored forever).
            if tries > 4
                || self.cfg.drift <= 0.0
                || self.forget_rounds >= MAX_FORGET_ROUNDS
                || cancel.load(Ordering::Relaxed)
            {
                return Err(why);
            }
            // What was forgotten once and reported again where it was is there: it stays.
            let mut permanent = self.base.clone();
            // (Not the cells given up as too tight: they are free, only hard to pass.)
            let tight = |c: &Cell| self.tight_ever.contains(c);
            for &(c, _, _) in self.filed.iter().filter(|f| self.forgotten_cells.contains(&f.0) && !tight(&f.0)) {
                permanent.set_obstacle(c, true);
            }
            let stop = self.stops.saturating_sub(1);
            let weighted: Vec<(Cell, u32)> = self
                .filed
                .iter()
                .filter(|f| !self.forgotten_cells.contains(&f.0) || tight(&f.0))
                .map(|&(c, at, hits)| (c, hits + if at == stop { 4 } else { 0 }))
                .collect();
            // Last, when even that leaves no route: the permanent ones too, weighing more. A
            // robot whose estimate stays off by a cell or more reports the same misplaced cells
            // again from there, so "reported again" is not proof enough to seal the last way.
            let everything: Vec<(Cell, u32)> = self
                .filed
                .iter()
                .map(|&(c, at, hits)| {
                    let again = self.forgotten_cells.contains(&c) && !tight(&c);
                    (c, hits + if at == stop { 4 } else { 0 } + if again { PERMANENT_WEIGHT } else { 0 })
                })
                .collect();
            let target = self.colony.map().target();
            // The robot's cell itself may be walled in by reports: plan from its cell as the map
            // was before them.
            let robot = self.pose.map_or(from, |[x, y]| self.cell_of(x, y));
            let tries =
                [(&permanent, &weighted, from), (&permanent, &weighted, robot), (&self.base, &everything, from)];
            let forget = tries
                .iter()
                .map(|&(map, filed, at)| crate::robot::localize::obstacles_to_forget(map, filed, at, target))
                .find(|f| !f.is_empty());
            let Some(forget) = forget else { return Err(why) };
            self.forget(forget, on_event);
            from = self.plan_from();
        }
    }

    /// The robot stopped for obstacles and reported its pose `at` (cm) there: correct the pose
    /// from the stop's readings, file the new obstacles (or, on the second stop in a row for
    /// known ones, the tight route cells beside them), and replan. `Some` reply when the
    /// navigation ends here.
    pub(super) fn replan_at_stop(
        &mut self,
        at: [f64; 2],
        heading_deg: i32,
        cancel: &AtomicBool,
        on_event: &mut dyn FnMut(&NavEvent),
    ) -> Option<super::Reply> {
        self.replan_needed = false;
        self.waiting_resumes = 0;
        self.heading = f64::from(heading_deg);
        let corrected = self.correct_pose(at, on_event);
        let mut cells = std::mem::take(&mut self.new_obstacles);
        let stale = cells.is_empty() && !corrected;
        if stale && self.stale_reports >= 1 {
            // Back off from a squeeze: the second stop in a row for known obstacles with the
            // pose as good as the readings tell. The route cells beside what it saw are too
            // tight for this robot's drift; plan without them.
            let tight = self.tight_route_cells();
            self.report.tight_cells.extend(&tight);
            for &c in &tight {
                if !self.tight_ever.contains(&c) {
                    self.tight_ever.push(c);
                }
            }
            cells = tight;
        }
        let blocked = self.colony.add_obstacles(&cells).len();
        self.filed.extend(cells.iter().map(|&c| (c, self.stops, 1)));
        self.stops += 1;
        self.report.replans += 1;
        self.stale_reports = if stale { self.stale_reports + 1 } else { 0 };
        if self.stale_reports >= super::STALE_LIMIT {
            let why = format!(
                "the robot stopped {} times in a row for obstacles the map already holds (is its pose estimate off?)",
                super::STALE_LIMIT
            );
            return Some(self.end_without_route(why));
        }
        if self.stale_reports >= 2 {
            self.free_robot_cell(on_event);
        }
        // Stopped again for what the map holds: back off, away from it, before going on.
        let backoff = if stale { self.backoff_from(1 + self.stale_reports as i32 / 2) } else { None };
        let from = backoff.unwrap_or_else(|| self.plan_from());
        self.emit(on_event, NavEvent::Replanning { from, blocked });
        if self.report.replans > self.cfg.max_replans {
            return Some(self.end_without_route(format!(
                "gave up after {}",
                crate::robot::events::count(self.cfg.max_replans, "replan")
            )));
        }
        if let Err(why) = self.plan_or_forget(from, cancel, on_event) {
            return Some(self.end_without_route(format!("after the reported obstacles: {why}")));
        }
        None
    }

    /// The route's cells (but where the plan starts and the target) next to a known obstacle the
    /// robot saw at this stop.
    fn tight_route_cells(&self) -> Vec<Cell> {
        let (from, target) = (self.plan_from(), self.colony.map().target());
        let seen = &self.seen_known;
        self.route_cells
            .iter()
            .copied()
            .filter(|&c| c != from && c != target)
            .filter(|c| seen.iter().any(|k| (k.0 - c.0).abs() <= 1 && (k.1 - c.1).abs() <= 1))
            .collect()
    }

    /// Matches the readings of a stop against the map; when they show the pose estimate is off,
    /// queues `SETPOSE` with the corrected pose (before the new route) and moves the readings
    /// with it. Then files every reading on a cell the map lacks as a new obstacle. Returns
    /// whether the pose was corrected.
    pub(super) fn correct_pose(&mut self, at: [f64; 2], on_event: &mut dyn FnMut(&NavEvent)) -> bool {
        let mut readings = std::mem::take(&mut self.readings);
        self.seen_known.clear();
        let bound =
            crate::robot::localize::plausible_error(self.report.distance_cm - self.driven_at_fix, self.cfg.drift);
        // Against the map as it was before any report (its obstacles and its edge): the
        // obstacles the robot reported were filed from drifting pose estimates themselves, so
        // readings that fit them say nothing about the pose.
        let scan = |nav: &Self, readings: &[[f64; 2]]| {
            crate::robot::localize::match_scan(&nav.base, readings, at, bound).or_else(|| {
                // Too few readings to match, but they would take the target away: the map's edge
                // seen from an estimate that is off along its normal.
                let (target, r) = (nav.base.target(), nav.base.robot_radius());
                crate::robot::localize::edge_snap(&nav.base, readings, at, bound, target, r)
            })
        };
        let k = if self.tracking() {
            // The particle filter's estimate, weighed by these readings too. When it has no
            // correction (not sure, or sure of a pose the readings do not fit: they were gated
            // out as unmapped, which a cloud that is sure of a pose a few cm off cannot leave by
            // itself), the scan match (bounded by the drift) corrects, and the filter restarts
            // there.
            match self.track_stop(at, &readings, on_event) {
                Some(k) => Some(k),
                None => {
                    let k = scan(self, &readings);
                    if let Some(k) = &k {
                        self.track_restart(at, k, &readings, on_event);
                    }
                    k
                }
            }
        } else {
            scan(self, &readings)
        };
        if let Some(k) = &k {
            let to = k.apply(at);
            let heading = (self.heading + k.dtheta.to_degrees()).rem_euclid(360.0);
            let from = [at[0], at[1], self.heading];
            self.pending.retain(|m| !matches!(m, ToRobot::SetPose { .. }));
            self.pending.push_front(ToRobot::SetPose {
                x_cm: to[0].round() as i32,
                y_cm: to[1].round() as i32,
                heading_deg: heading.round() as i32,
            });
            // The estimate jumps: no distance is driven by it.
            self.pose = Some([to[0].round(), to[1].round()]);
            self.heading = heading.round();
            self.report.pose_corrections += 1;
            self.driven_at_fix = self.report.distance_cm;
            let e = NavEvent::PoseCorrected {
                from,
                to: [to[0].round(), to[1].round(), self.heading],
                matched: k.matched,
                readings: k.points,
            };
            self.emit(on_event, e);
            for r in &mut readings {
                *r = k.apply(*r);
            }
        } else {
            self.record_pose(at[0], at[1]);
        }
        // Each reading's cell is a little further along the line of sight from the robot.
        let eye = k.as_ref().map_or(at, |k| k.apply(at));
        let explained_within = self.explained_within(bound.0);
        for p in readings {
            let cell = crate::robot::localize::reading_cell(p, eye, self.cell_cm());
            // A reading this close to an obstacle the map held before any report is that
            // obstacle seen from a pose a little off: filed, it would close the passage beside
            // it. (Not the map's edge: a hidden wall may reach it.)
            if !self.base.is_obstacle(cell)
                && crate::robot::localize::distance_to_obstacles(&self.base, p, explained_within) < explained_within
            {
                if !self.seen_known.contains(&cell) {
                    self.seen_known.push(cell);
                }
                continue;
            }
            // The target is free by definition, for the robot's whole body: a reading that would
            // block it (on its cell, or within the robot's radius of it) is misplaced by the pose
            // error. A reading on the robot's own cell is kept: a point robot stands right at the
            // face of what it touched (it is planned from the nearest free cell then).
            let (t, r) = (self.colony.map().target(), self.base.robot_radius());
            if within_radius(cell, t, r) {
                continue;
            }
            let map = self.colony.map();
            if map.contains(cell) && map.is_obstacle(cell) && !self.seen_known.contains(&cell) {
                self.seen_known.push(cell);
                let stop = self.stops;
                if let Some(f) = self.filed.iter_mut().find(|f| f.0 == cell && f.1 != stop) {
                    f.1 = stop;
                    f.2 += 1;
                }
            }
            let new = map.contains(cell) && !map.is_obstacle(cell) && !self.new_obstacles.contains(&cell);
            if new {
                self.new_obstacles.push(cell);
                self.report.obstacles_reported += 1;
            }
            self.emit(on_event, NavEvent::Obstacle { cell, new });
        }
        k.is_some()
    }
}
