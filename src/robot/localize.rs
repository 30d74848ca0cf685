//! Correcting the robot's pose estimate from what it senses against the known map (issue 10).
//!
//! The robot reports the obstacle cells its IR fan and whiskers see as points in its *odometry*
//! frame (`OBST x,y`: where the beam or whisker met the obstacle, as seen from the odometry pose). When the
//! odometry drifted, known obstacles come back displaced: next to where the map holds them, or on
//! them while the robot believes it is elsewhere. [`match_scan`] searches the small rigid
//! transforms of the odometry frame (a rotation about the robot's estimated position and a
//! translation) for the one that lays the reported points best onto the map's obstacle cells: a scan match against the map. It uses only the map, the robot's pose estimate
//! and its readings, never the simulator's true pose.

use crate::map::{GridMap, cell_centre_cm, cell_of_cm};

/// Largest translation ever searched, cm.
pub const MAX_SHIFT_CM: f64 = 24.0;
/// Largest rotation ever searched, degrees.
pub const MAX_TURN_DEG: f64 = 10.0;

/// How far the pose estimate can plausibly be off after driving `driven_cm` since it was last
/// set or corrected, for a robot whose odometry drifts by `drift` (relative, e.g. 0.05 for 5 %):
/// `(shift_cm, turn_deg)`, bounded by [`MAX_SHIFT_CM`] and [`MAX_TURN_DEG`]. A correction larger
/// than that explains the readings by an error the robot cannot have made; an obstacle the map
/// lacks explains them better.
pub fn plausible_error(driven_cm: f64, drift: f64) -> (f64, f64) {
    let shift = 2.0 + drift * driven_cm.max(0.0);
    let turn = 2.0 + drift * driven_cm.max(0.0) * 0.4;
    (shift.min(MAX_SHIFT_CM), turn.min(MAX_TURN_DEG))
}

/// A rigid correction of the odometry frame: rotate by `dtheta` about `pivot`, then shift.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Correction {
    /// Shift along x, cm.
    pub dx: f64,
    /// Shift along y, cm.
    pub dy: f64,
    /// Rotation, radians (same sense as the headings: +x towards +y).
    pub dtheta: f64,
    /// The point rotated about (the robot's estimated position), cm.
    pub pivot: [f64; 2],
    /// Reported points that land on a known obstacle cell after the correction.
    pub matched: usize,
    /// Of how many points.
    pub points: usize,
}

impl Correction {
    /// Applies the correction to a point of the odometry frame.
    pub fn apply(&self, [x, y]: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.dtheta.sin_cos();
        let (rx, ry) = (x - self.pivot[0], y - self.pivot[1]);
        [self.pivot[0] + c * rx - s * ry + self.dx, self.pivot[1] + s * rx + c * ry + self.dy]
    }
    /// How far the robot's position moves, cm.
    pub fn shift_cm(&self) -> f64 {
        self.dx.hypot(self.dy)
    }
}

/// Distance (cm) from `p` to the nearest obstacle cell of `map` (0 inside one) within one cell
/// of the cell `p` lies in, capped at `cap`. A reading is where the IR beam or the whisker met an
/// obstacle: on an obstacle cell's face.
fn residual(map: &GridMap, p: [f64; 2], cap: f64) -> f64 {
    let s = map.cell_size_cm();
    let (cx, cy) = cell_of_cm(p[0], p[1], s);
    let mut best = cap;
    for dy in -1..=1 {
        for dx in -1..=1 {
            let c = (cx + dx, cy + dy);
            if map.contains(c) && map.is_obstacle(c) {
                let (ox, oy) = cell_centre_cm(c, s);
                let ex = ((p[0] - ox).abs() - s / 2.0).max(0.0);
                let ey = ((p[1] - oy).abs() - s / 2.0).max(0.0);
                best = best.min(ex.hypot(ey));
            }
        }
    }
    best
}

/// Mean squared capped residual of the points under a correction, plus a small penalty on the
/// correction's size (so that of equally good transforms the smallest wins: an error along a
/// wall cannot be seen from it).
fn score(map: &GridMap, pts: &[[f64; 2]], k: &Correction, cap: f64) -> f64 {
    let sum: f64 = pts.iter().map(|&p| residual(map, k.apply(p), cap).powi(2)).sum();
    let size = k.shift_cm().powi(2) + (k.dtheta * 10.0).powi(2);
    sum / pts.len() as f64 + 1e-3 * size
}

/// Searches the rigid transform of the odometry frame that lays the reported obstacle points
/// `pts` (odometry frame, cm) onto the known obstacles of `map`, rotating about the robot's
/// estimated position `pivot`. Returns it when it explains the readings clearly better than the
/// estimate does: at least two points (and at least three quarters of them) land within a quarter cell of
/// an obstacle cell, more than without the correction or clearly closer to their
/// centres. `None` when the readings say
/// nothing about the pose (too few points, only unknown obstacles, or the estimate already fits).
///
/// `bound` is the largest `(shift_cm, turn_deg)` searched (see [`plausible_error`]).
pub fn match_scan(map: &GridMap, pts: &[[f64; 2]], pivot: [f64; 2], bound: (f64, f64)) -> Option<Correction> {
    if pts.len() < 2 {
        return None;
    }
    let s = map.cell_size_cm();
    let cap = s;
    let tol = (s / 4.0).max(0.8);
    let matched = |k: &Correction| pts.iter().filter(|&&p| residual(map, k.apply(p), cap) <= tol).count();
    let none = Correction { dx: 0.0, dy: 0.0, dtheta: 0.0, pivot, matched: 0, points: pts.len() };
    let base_matched = matched(&none);
    let base = score(map, pts, &none, cap);
    let mut best = (base, none);
    // Coarse: 1° and 1 cm steps; then a finer pass around the best.
    let (max_shift, max_turn) = (bound.0.clamp(0.0, MAX_SHIFT_CM), bound.1.clamp(0.0, MAX_TURN_DEG));
    let turns = max_turn.floor() as i32;
    let shifts = max_shift.floor() as i32;
    for t in -turns..=turns {
        for iy in -shifts..=shifts {
            for ix in -shifts..=shifts {
                let k = Correction { dx: f64::from(ix), dy: f64::from(iy), dtheta: f64::from(t).to_radians(), ..none };
                if k.shift_cm() > max_shift {
                    continue;
                }
                let v = score(map, pts, &k, cap);
                if v < best.0 {
                    best = (v, k);
                }
            }
        }
    }
    let coarse = best.1;
    for t in -4..=4 {
        for iy in -4..=4 {
            for ix in -4..=4 {
                let k = Correction {
                    dx: coarse.dx + f64::from(ix) * 0.25,
                    dy: coarse.dy + f64::from(iy) * 0.25,
                    dtheta: coarse.dtheta + (f64::from(t) * 0.25).to_radians(),
                    ..none
                };
                if k.shift_cm() > max_shift || k.dtheta.to_degrees().abs() > max_turn {
                    continue;
                }
                let v = score(map, pts, &k, cap);
                if v < best.0 {
                    best = (v, k);
                }
            }
        }
    }
    let mut k = best.1;
    k.matched = matched(&k);
    // Better: more readings on known cells, or the same ones laid clearly closer to their
    // centres (a mean squared residual at least 1 cm² smaller).
    let better = k.matched > base_matched || base - best.0 >= 1.0;
    let clear = k.matched >= 2 && 4 * k.matched >= 3 * pts.len() && better;
    // The robot itself must stand on a free cell of the map after the correction.
    let robot = cell_of_cm(pivot[0] + k.dx, pivot[1] + k.dy, s);
    let free = map.contains(robot) && !map.is_obstacle(robot);
    (clear && free && k.shift_cm() + k.dtheta.abs() > 0.0).then_some(k)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wall_map() -> GridMap {
        // An L-shaped known wall: column 20 for rows 5..25 and row 25 for columns 5..21.
        let mut m = GridMap::new(40, 40).expect("valid size");
        for y in 5..26 {
            m.set_obstacle((20, y), true);
        }
        for x in 5..21 {
            m.set_obstacle((x, 25), true);
        }
        m
    }

    #[test]
    fn recovers_a_known_shift_and_turn() {
        let map = wall_map();
        let s = map.cell_size_cm();
        // True robot at (70, 90) cm; the cells it sees on the wall, as their centres.
        let truth = [70.0, 90.0];
        // Where the beams meet the faces of the wall: x = 80 cm (column 20) and y = 100 cm (row 25).
        let seen: Vec<[f64; 2]> = (18..24)
            .map(|y| [20.0 * s + 0.5, cell_centre_cm((20, y), s).1 + 0.7])
            .chain((15..19).map(|x| [cell_centre_cm((x, 25), s).0 - 0.9, 25.0 * s + 0.5]))
            .collect();
        // The odometry believes the robot is 6 cm left, 3 cm up and turned by -3°: every reading
        // comes back through the inverse of that error.
        let err = Correction { dx: -6.0, dy: -3.0, dtheta: -3f64.to_radians(), pivot: truth, matched: 0, points: 0 };
        let odo_pts: Vec<[f64; 2]> = seen.iter().map(|&p| err.apply(p)).collect();
        let odo_robot = err.apply(truth);
        let k = match_scan(&map, &odo_pts, odo_robot, (MAX_SHIFT_CM, MAX_TURN_DEG)).expect("a clear correction");
        let fixed = k.apply(odo_robot);
        assert!((fixed[0] - truth[0]).hypot(fixed[1] - truth[1]) < 1.5, "{fixed:?} {k:?}");
        assert!((k.dtheta - 3f64.to_radians()).abs() < 1.5f64.to_radians(), "{k:?}");
        assert_eq!(k.matched, seen.len());
    }

    #[test]
    fn an_implausibly_large_correction_is_not_searched() {
        let map = wall_map();
        let s = map.cell_size_cm();
        let seen: Vec<[f64; 2]> = (10..14).map(|y| [20.0 * s + 0.5 + 8.0, cell_centre_cm((20, y), s).1]).collect();
        // 8 cm off: found when the bound allows it, not after 20 cm of driving at 5 % drift.
        assert!(match_scan(&map, &seen, [70.0, 46.0], (MAX_SHIFT_CM, MAX_TURN_DEG)).is_some());
        assert_eq!(match_scan(&map, &seen, [70.0, 46.0], plausible_error(20.0, 0.05)), None);
        assert!(plausible_error(1e6, 0.05).0 <= MAX_SHIFT_CM);
    }

    #[test]
    fn no_correction_without_evidence() {
        let map = wall_map();
        let s = map.cell_size_cm();
        // Readings that already sit on the wall: nothing to correct.
        let on: Vec<[f64; 2]> = (10..14).map(|y| cell_centre_cm((20, y), s)).map(|(x, y)| [x, y]).collect();
        assert_eq!(match_scan(&map, &on, [70.0, 46.0], (MAX_SHIFT_CM, MAX_TURN_DEG)), None);
        // Readings of an obstacle far from anything known: nothing to match.
        let far: Vec<[f64; 2]> = (2..6).map(|y| cell_centre_cm((35, y), s)).map(|(x, y)| [x, y]).collect();
        assert_eq!(match_scan(&map, &far, [130.0, 14.0], (MAX_SHIFT_CM, MAX_TURN_DEG)), None);
        assert_eq!(match_scan(&map, &on[..1], [70.0, 46.0], (MAX_SHIFT_CM, MAX_TURN_DEG)), None);
    }
}
