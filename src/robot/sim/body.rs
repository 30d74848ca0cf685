//! The simulated Boe-Bot's body: differential-drive kinematics, the waypoint controller, the
//! IR look-ahead and fan, whisker contacts against the world, and the odometry noise. The
//! protocol side (requests, replies, faults) is in the parent module.

use std::f64::consts::PI;

use rand::RngExt;

use super::{Pose, REACH_TOL_CM, SimRobot, TICK_S, TOP_SPEED_CM_S, TRACK_CM, wrap};
use crate::map::{Cell, cell_of_cm, nearest_point_of_cell_cm};
use crate::robot::protocol::{FromRobot, RobotState};

impl SimRobot {
    /// The grace of a contact: grazing a cell by this much (rounding) is not a collision, cm.
    pub fn grace(&self) -> f64 {
        (self.cfg.world.cell_size_cm() / 10.0).min(0.4)
    }

    /// True when (x, y) lies in an obstacle cell of the world, more than a few mm inside it (so
    /// that grazing a cell's corner or edge by rounding is not a collision).
    pub fn world_blocked(&self, x: f64, y: f64) -> bool {
        self.nearest_obstacle(x, y, 0.0).is_some_and(|(_, d, _)| d < -self.grace())
    }

    /// How far the body centred on (x, y) overlaps the nearest obstacle cell, cm (0 when clear).
    pub(super) fn body_depth(&self, x: f64, y: f64) -> f64 {
        let body = self.cfg.body_radius_cm;
        self.nearest_obstacle(x, y, body).map_or(0.0, |(_, d, _)| (body - d).max(0.0))
    }

    /// True when the body centred on (x, y) overlaps an obstacle cell by more than the grace.
    pub(super) fn body_blocked(&self, x: f64, y: f64) -> bool {
        self.body_depth(x, y) > self.grace()
    }

    /// How deep (x, y), inside the obstacle cell `g`, lies in the obstacle: the distance to the
    /// nearest free cell around (not to the cell's own faces, which may be shared with more
    /// obstacle: a point beside the seam of two obstacle cells is deep inside), at most a cell.
    pub(super) fn depth(&self, x: f64, y: f64, g: Cell) -> f64 {
        let c = self.cfg.world.cell_size_cm();
        let mut best = c;
        for dy in -1..=1 {
            for dx in -1..=1 {
                let n = (g.0 + dx, g.1 + dy);
                if (dx, dy) == (0, 0) || self.cfg.world.is_obstacle(n) {
                    continue;
                }
                let (px, py) = nearest_point_of_cell_cm(x, y, n, c);
                best = best.min((x - px).hypot(y - py));
            }
        }
        best
    }

    /// The obstacle cell (off-map cells count) nearest to (x, y) within `reach` cm: the cell, the
    /// signed distance to it (negative inside) and its point nearest to (x, y).
    pub(super) fn nearest_obstacle(&self, x: f64, y: f64, reach: f64) -> Option<(Cell, f64, (f64, f64))> {
        let c = self.cfg.world.cell_size_cm();
        let (cx, cy) = ((x / c).floor() as i32, (y / c).floor() as i32);
        let k = (reach / c).ceil() as i32;
        let mut best: Option<(Cell, f64, (f64, f64))> = None;
        for gy in cy - k..=cy + k {
            for gx in cx - k..=cx + k {
                if !self.cfg.world.is_obstacle((gx, gy)) {
                    continue;
                }
                let (px, py) = nearest_point_of_cell_cm(x, y, (gx, gy), c);
                let out = (x - px).hypot(y - py);
                let d = if out > 0.0 { out } else { -self.depth(x, y, (gx, gy)) };
                if best.is_none_or(|(_, b, _)| d < b) {
                    best = Some(((gx, gy), d, (px, py)));
                }
            }
        }
        best
    }

    /// One 20 ms control step: sense, steer, move.
    pub(super) fn physics_tick(&mut self) {
        if self.state != RobotState::Following || !self.go {
            return;
        }
        let Some(&(index, wx, wy)) = self.queue.front() else {
            return; // waiting for the next waypoint
        };
        let (dx, dy) = (wx - self.odo.x, wy - self.odo.y);
        let dist = dx.hypot(dy);
        let Some((route, count)) = self.route else { return };
        if dist <= REACH_TOL_CM {
            self.queue.pop_front();
            self.reached_count += 1;
            self.events.push_back(FromRobot::Reached {
                route,
                index,
                x_cm: self.odo.x.round() as i32,
                y_cm: self.odo.y.round() as i32,
            });
            if index + 1 >= count {
                self.events.push_back(FromRobot::Done { route });
                self.route = None;
                self.go = false;
                self.state = RobotState::Idle;
            }
            return;
        }
        let bearing = dy.atan2(dx);
        let err = wrap(bearing - self.odo.theta);
        // Sense: is an obstacle on the way to the waypoint, within range? The IR LEDs sit on the
        // body, so they look at the waypoint's bearing relative to the body's true heading.
        if self.sense_ahead(wrap(self.truth.theta + err), dist) {
            return;
        }
        // Turn on the spot first, then drive with a proportional heading correction.
        let (v, w) = if err.abs() > 8f64.to_radians() {
            (0.0, err.signum() * (TOP_SPEED_CM_S / TRACK_CM).min(6.0 * err.abs()))
        } else {
            ((2.0 * dist + 2.0).min(TOP_SPEED_CM_S), 6.0 * err)
        };
        let mut vl = v - w * TRACK_CM / 2.0;
        let mut vr = v + w * TRACK_CM / 2.0;
        let m = vl.abs().max(vr.abs());
        if m > TOP_SPEED_CM_S {
            vl *= TOP_SPEED_CM_S / m;
            vr *= TOP_SPEED_CM_S / m;
        }
        let (tl, tr) = if self.cfg.noise > 0.0 {
            (vl * (1.0 + self.gauss() * self.cfg.noise), vr * (1.0 + self.gauss() * self.cfg.noise))
        } else {
            (vl, vr)
        };
        let before = self.truth;
        let odo_before = self.odo;
        integrate(&mut self.odo, vl, vr);
        integrate(&mut self.truth, tl, tr);
        if self.body_blocked(self.truth.x, self.truth.y) {
            // Whiskers: contact. Back to where it was and report the contact point.
            let new_touch = !self.touching;
            self.touching = true;
            if new_touch && let Ok(mut s) = self.handle.status.lock() {
                s.collisions += 1;
            }
            if new_touch && self.cfg.verbose {
                eprintln!(
                    "sim-robot: collision: the body touched an obstacle at ({:.0}, {:.0}) cm",
                    self.truth.x, self.truth.y
                );
            }
            let (tx, ty) = (self.truth.x, self.truth.y);
            let (cell, _, contact) = self.nearest_obstacle(tx, ty, self.cfg.body_radius_cm).unwrap_or((
                cell_of_cm(tx, ty, self.cfg.world.cell_size_cm()),
                0.0,
                (tx, ty),
            ));
            self.truth = before;
            self.odo = odo_before;
            let c = self.cfg.world.cell_size_cm();
            let (x, y) = self.to_odo(inside(cell, contact, c));
            self.events.push_back(FromRobot::Obstacle { x_cm: x.round() as i32, y_cm: y.round() as i32 });
            self.go = false;
            self.state = RobotState::Waiting;
        } else {
            if self.touching && self.body_depth(self.truth.x, self.truth.y) <= 0.0 {
                self.touching = false;
            }
            if let Ok(mut s) = self.handle.status.lock() {
                s.distance_cm += (self.truth.x - before.x).hypot(self.truth.y - before.y);
            }
        }
    }

    /// Looks along `bearing` up to the waypoint (`dist`) or the sensor range: would the body meet
    /// an obstacle? On a hit, stops and queues an `OBST` for every obstacle cell its IR fan (±45°,
    /// the range counted from the body's edge) sees.
    pub(super) fn sense_ahead(&mut self, bearing: f64, dist: f64) -> bool {
        let (body, range) = (self.cfg.body_radius_cm, self.cfg.sensor_range_cm);
        // Samples half a contact grace apart: a line that cuts an obstacle's corner deeper than
        // the grace and a tenth of a mm more meets a sample (with 1 cm samples, lines that cut a
        // corner half a cm deep were missed, and the body touched corners it had not seen).
        let step = self.grace() / 2.0;
        // At least the last cm before a waypoint is driven too.
        let look = dist.min(range).max(1.0f64.min(self.cfg.world.cell_size_cm() / 4.0));
        // A hit: the body would touch an obstacle at all, and deeper than it does now (so a body
        // already touching, within the grace, may drive or turn away); or it would go in deeper
        // than the grace (a collision). The grace is left for the wheels' jitter.
        let here = self.body_depth(self.truth.x, self.truth.y);
        let mut s = step;
        let mut hit = false;
        while s <= look {
            let d = self.body_depth(self.truth.x + s * bearing.cos(), self.truth.y + s * bearing.sin());
            if d > self.grace() || (d > 0.0 && d > here + 0.01) {
                hit = true;
                break;
            }
            s += step;
        }
        if !hit {
            return false;
        }
        let c = self.cfg.world.cell_size_cm();
        let mut cells: Vec<(i32, i32)> = Vec::new();
        let mut points = Vec::new();
        for k in -6..=6 {
            let a = bearing + f64::from(k) * 7.5f64.to_radians();
            let mut s = step;
            while s <= range + body {
                let (x, y) = (self.truth.x + s * a.cos(), self.truth.y + s * a.sin());
                if self.world_blocked(x, y) {
                    let cell = cell_of_cm(x, y, c);
                    if !cells.contains(&cell) {
                        cells.push(cell);
                        points.push(self.to_odo(inside(cell, (x, y), c)));
                    }
                    break;
                }
                s += step;
            }
        }
        if points.is_empty() {
            // The body would graze something beside the IR fan: report the point it would touch
            // (the whisker on that side), so the host learns why the robot waits.
            let (hx, hy) = (self.truth.x + s * bearing.cos(), self.truth.y + s * bearing.sin());
            if let Some((cell, _, touch)) = self.nearest_obstacle(hx, hy, body) {
                points.push(self.to_odo(inside(cell, touch, c)));
            }
        }
        for (x, y) in points.into_iter().take(12) {
            self.events.push_back(FromRobot::Obstacle { x_cm: x.round() as i32, y_cm: y.round() as i32 });
        }
        self.go = false;
        self.state = RobotState::Waiting;
        true
    }

    /// Where a point of the world appears to the robot: the same offset from its body, seen from
    /// its odometry pose (what it reports; it cannot know where it truly is).
    pub(super) fn to_odo(&self, (x, y): (f64, f64)) -> (f64, f64) {
        let (rx, ry) = (x - self.truth.x, y - self.truth.y);
        let (s, c) = wrap(self.odo.theta - self.truth.theta).sin_cos();
        (self.odo.x + c * rx - s * ry, self.odo.y + s * rx + c * ry)
    }

    pub(super) fn gauss(&mut self) -> f64 {
        let u1: f64 = self.rng.random::<f64>().max(1e-12);
        let u2: f64 = self.rng.random();
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    }
}

/// The point where a beam or whisker met `cell`, kept 0.6 cm inside the cell's faces (the
/// sensor's resolution), so that rounding the report to whole cm never moves it to a neighbour.
pub(super) fn inside(cell: Cell, (x, y): (f64, f64), c: f64) -> (f64, f64) {
    let m = (0.6f64).min(c / 4.0);
    let (x0, y0) = (f64::from(cell.0) * c, f64::from(cell.1) * c);
    (x.clamp(x0 + m, x0 + c - m), y.clamp(y0 + m, y0 + c - m))
}

pub(super) fn integrate(p: &mut Pose, vl: f64, vr: f64) {
    let v = (vl + vr) / 2.0;
    let w = (vr - vl) / TRACK_CM;
    p.x += v * p.theta.cos() * TICK_S;
    p.y += v * p.theta.sin() * TICK_S;
    p.theta = wrap(p.theta + w * TICK_S);
}

#[cfg(test)]
mod tests {
    use super::super::SimConfig;
    use super::*;
    use crate::map::GridMap;

    #[test]
    fn a_point_beside_the_seam_of_two_obstacle_cells_is_deep_inside() {
        // Cells (5, 5) and (5, 6) are obstacles (4 cm cells): a point 0.2 cm above their shared
        // face lies 1 cm inside the block, not 0.2 cm.
        let mut world = GridMap::new(10, 10).expect("valid size");
        world.set_obstacle((5, 5), true);
        world.set_obstacle((5, 6), true);
        let robot = SimRobot::new(SimConfig::new(world));
        assert!(robot.world_blocked(21.0, 23.8), "1 cm inside, beside the seam");
        assert!(!robot.world_blocked(20.2, 23.8), "0.2 cm inside the block's face: within the grace");
        assert!(!robot.world_blocked(19.0, 23.8), "outside");
        // The map's edge is a wall of the same kind: just past it along another edge cell.
        assert!(robot.world_blocked(41.0, 10.1));
    }

    #[test]
    fn the_look_ahead_misses_no_real_contact_on_its_line() {
        // A point robot beside one obstacle cell, (5, 5) on 4 cm cells, looking along many lines
        // that pass by or clip its corners: when the look-ahead sees nothing, no point of the line
        // (every 0.01 cm, within the sensor range) lies deeper in the obstacle than the grace and
        // half a sample. With 1 cm samples, lines that cut a corner 0.5 cm deep were missed.
        let mut world = GridMap::new(10, 10).expect("valid size");
        world.set_obstacle((5, 5), true);
        let mut missed = Vec::new();
        for i in 0..40 {
            for k in 0..36 {
                let mut robot = SimRobot::new(SimConfig::new(world.clone()));
                let (x, y) = (15.0 + 0.37 * f64::from(i % 8), 15.0 + 0.41 * f64::from(i / 8));
                robot.truth = Pose { x, y, theta: 0.0 };
                let bearing = f64::from(k) * 2.5f64.to_radians();
                let range = robot.cfg.sensor_range_cm.min(12.0);
                if robot.sense_ahead(bearing, range) {
                    continue;
                }
                let deepest = (1..=(range * 100.0) as i32)
                    .filter_map(|j| {
                        let s = f64::from(j) * 0.01;
                        robot.nearest_obstacle(x + s * bearing.cos(), y + s * bearing.sin(), 0.0).map(|(_, d, _)| -d)
                    })
                    .fold(0.0f64, f64::max);
                if deepest > robot.grace() + 0.11 {
                    missed.push((x, y, k, deepest));
                }
            }
        }
        assert!(missed.is_empty(), "contacts the look-ahead did not see: {missed:?}");
    }

    #[test]
    fn drives_straight_at_top_speed() {
        let mut p = Pose::default();
        for _ in 0..50 {
            integrate(&mut p, TOP_SPEED_CM_S, TOP_SPEED_CM_S);
        }
        assert!((p.x - TOP_SPEED_CM_S).abs() < 1e-9 && p.y.abs() < 1e-9);
        let mut q = Pose::default();
        // Spinning in place at full speed: a quarter turn takes π/2 · track/2 / v seconds.
        let ticks = ((PI / 2.0) * TRACK_CM / 2.0 / TOP_SPEED_CM_S / TICK_S).round() as usize;
        for _ in 0..ticks {
            integrate(&mut q, -TOP_SPEED_CM_S, TOP_SPEED_CM_S);
        }
        assert!((q.theta - PI / 2.0).abs() < 0.1, "{}", q.theta);
    }
}
