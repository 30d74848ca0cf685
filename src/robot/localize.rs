//! Correcting the robot's pose estimate from what it senses against the known map.
//!
//! The robot reports the obstacle cells its IR fan and whiskers see as points in its *odometry*
//! frame (`OBST x,y`: where the beam or whisker met the obstacle, as seen from the odometry pose). When the
//! odometry drifted, known obstacles come back displaced: next to where the map holds them, or on
//! them while the robot believes it is elsewhere. [`match_scan`] searches the small rigid
//! transforms of the odometry frame (a rotation about the robot's estimated position and a
//! translation) for the one that lays the reported points best onto the map's obstacle cells: a scan match against the map. It uses only the map, the robot's pose estimate
//! and its readings, never the simulator's true pose.

use std::collections::HashMap;

use crate::map::{CSpace, Cell, DIRS, GridMap, cell_of_cm, nearest_point_of_cell_cm};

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

/// Distance (cm) from `p` to the nearest of the 8 cells around the cell `p` lies in that `pick`
/// chooses, capped at `cap`.
fn nearest_neighbour_cm(map: &GridMap, p: [f64; 2], cap: f64, pick: impl Fn(Cell) -> bool) -> f64 {
    let s = map.cell_size_cm();
    let (cx, cy) = cell_of_cm(p[0], p[1], s);
    let mut best = cap;
    for dy in -1..=1 {
        for dx in -1..=1 {
            let c = (cx + dx, cy + dy);
            if (dx, dy) != (0, 0) && pick(c) {
                let (nx, ny) = nearest_point_of_cell_cm(p[0], p[1], c, s);
                best = best.min((p[0] - nx).hypot(p[1] - ny));
            }
        }
    }
    best
}

/// Distance (cm) from the reading `p`, on a free cell, to the nearest obstacle cell of `map`
/// within one cell of it, capped at `cap`. Not to the map's edge: nothing lies beyond the edge,
/// but an obstacle the map lacks may stand right beside it.
pub fn distance_to_obstacles(map: &GridMap, p: [f64; 2], cap: f64) -> f64 {
    nearest_neighbour_cm(map, p, cap, |c| map.contains(c) && map.is_obstacle(c))
}

/// Distance (cm) from `p` to the nearest face between an obstacle cell of `map` and a free one
/// (the cells beyond the map's edge count as obstacles) within one cell of the cell `p` lies
/// in, capped at `cap`. A reading is where the IR beam or the whisker met an
/// obstacle: on an obstacle cell's face.
fn residual(map: &GridMap, p: [f64; 2], cap: f64) -> f64 {
    // The map's edge is a wall too: the world ends there.
    let blocked = |c: Cell| !map.contains(c) || map.is_obstacle(c);
    // Inside an obstacle, how deep: the distance to the nearest free cell (a reading lies on a
    // face, so deep inside is as wrong as far outside). Outside, the distance to the nearest
    // obstacle.
    let inside = blocked(cell_of_cm(p[0], p[1], map.cell_size_cm()));
    nearest_neighbour_cm(map, p, cap, |c| blocked(c) != inside)
}

/// The prior on the pose error: standard deviations `(shift_cm, turn_deg)`, half the plausible
/// bound (see [`plausible_error`]).
#[derive(Clone, Copy)]
struct Prior(f64, f64);

/// The negative log-posterior of a correction, up to a constant: the squared capped residuals
/// of the points (in units of [`READING_SIGMA_CM`]) plus the squared correction in units of the
/// prior's deviations. Of transforms that lay the points equally well the smallest wins (an error
/// along a wall cannot be seen from it), and a large correction must buy a much better fit.
fn score(map: &GridMap, pts: &[[f64; 2]], k: &Correction, cap: f64, prior: Prior) -> f64 {
    let sum: f64 = pts.iter().map(|&p| residual(map, k.apply(p), cap).powi(2)).sum();
    sum / (READING_SIGMA_CM * READING_SIGMA_CM)
        + (k.shift_cm() / prior.0).powi(2)
        + (k.dtheta.to_degrees() / prior.1).powi(2)
}

/// How far a reading may lie from the face it reports, cm (the robot rounds to whole cm and
/// reports a point a little inside the cell it hit).
pub const READING_SIGMA_CM: f64 = 1.0;

/// Fewest readings that must land on known obstacles for a correction.
pub const MIN_MATCHED: usize = 3;

/// Searches the rigid transform of the odometry frame that lays the reported obstacle points
/// `pts` (odometry frame, cm) onto the known obstacles of `map`, rotating about the robot's
/// estimated position `pivot`. Returns it when it explains the readings clearly better than the
/// estimate does: at least [`MIN_MATCHED`] points (and at least three quarters of them) land
/// within a quarter cell of an obstacle cell, more than without the correction or clearly closer
/// to their faces. The search minimises the negative log-posterior: the readings' squared
/// residuals plus the correction under a prior whose deviations are half of `bound`, so that a
/// large correction must buy a much better fit and the smallest of equally good ones wins.
/// `None` when the readings say nothing about the pose (too few points, only unknown
/// obstacles, or the estimate already fits).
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
    let prior = Prior((bound.0 / 2.0).max(0.5), (bound.1 / 2.0).max(0.5));
    let base = score(map, pts, &none, cap, prior);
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
                let v = score(map, pts, &k, cap, prior);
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
                let v = score(map, pts, &k, cap, prior);
                if v < best.0 {
                    best = (v, k);
                }
            }
        }
    }
    let mut k = best.1;
    k.matched = matched(&k);
    // Better: more readings on known cells, or the same ones laid clearly closer to their
    // faces (a posterior at least one unit per reading more likely).
    let better = k.matched > base_matched || base - best.0 >= pts.len() as f64;
    let clear = k.matched >= MIN_MATCHED && 4 * k.matched >= 3 * pts.len() && better;
    // The robot itself must stand on a free cell of the map after the correction.
    let robot = cell_of_cm(pivot[0] + k.dx, pivot[1] + k.dy, s);
    let free = map.contains(robot) && !map.is_obstacle(robot);
    (clear && free && k.shift_cm() + k.dtheta.abs() > 0.0).then_some(k)
}

/// The cell a reading at `p` reports, seen from `eye` (cm, one frame): a reading lies on the face
/// of what the beam or whisker met, so its cell is a quarter cell further along the line of sight.
pub fn reading_cell(p: [f64; 2], eye: [f64; 2], cell_cm: f64) -> Cell {
    let (dx, dy) = (p[0] - eye[0], p[1] - eye[1]);
    let d = dx.hypot(dy).max(1e-9);
    let deeper = 0.25 * cell_cm;
    cell_of_cm(p[0] + deeper * dx / d, p[1] + deeper * dy / d, cell_cm)
}

/// A correction from readings too few for [`match_scan`]: the ones that would take the target
/// away. The target is free by definition, and the map's edge is the one wall known for certain
/// (nothing hidden lies beyond it); a reading inside the map whose cell would put the target
/// within the robot's C-space radius (`radius`, cells), and that lies within 1.5 times the
/// plausible shift (`bound.0`, cm) of the edge, is the edge seen from a pose estimate that is off
/// along the edge's normal. Returns the shift that lays every such reading onto its edge (one per axis;
/// `None` when they disagree by more than half a cell, when a shift exceeds the bound, or when the
/// robot would not stand on a free cell after it). `pts` and `pivot` are in the odometry frame, cm.
pub fn edge_snap(
    map: &GridMap,
    pts: &[[f64; 2]],
    pivot: [f64; 2],
    bound: (f64, f64),
    target: Cell,
    radius: f64,
) -> Option<Correction> {
    let s = map.cell_size_cm();
    let (w, h) = (map.width() as f64 * s, map.height() as f64 * s);
    // (A reading on the target cell itself is not filed, so it takes nothing away.)
    let seals = |c: Cell| {
        map.contains(c)
            && c != target
            && f64::from((c.0 - target.0).pow(2) + (c.1 - target.1).pow(2)) <= radius * radius + 1e-9
    };
    // The edge is certain and the shift one-dimensional: half as much again as the plausible
    // error of a 2-D match (the error along a straight drive grows faster than the bound's
    // linear rule once the heading is off).
    let reach = (1.5 * bound.0).min(MAX_SHIFT_CM);
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for &p in pts.iter().filter(|&&p| seals(reading_cell(p, pivot, s))) {
        // The nearest edge and the shift that puts the reading on it.
        let edges =
            [(p[0], -p[0], true), (w - p[0], w - p[0], true), (p[1], -p[1], false), (h - p[1], h - p[1], false)];
        let (dist, shift, along_x) = edges.into_iter().min_by(|a, b| a.0.total_cmp(&b.0))?;
        if dist > reach {
            return None;
        }
        if along_x { xs.push(shift) } else { ys.push(shift) }
    }
    let agree = |v: &[f64]| -> Option<f64> {
        let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| (l.min(x), h.max(x)));
        if v.is_empty() {
            Some(0.0)
        } else if hi - lo <= s / 2.0 {
            Some(v.iter().sum::<f64>() / v.len() as f64)
        } else {
            None
        }
    };
    let (dx, dy) = (agree(&xs)?, agree(&ys)?);
    let n = xs.len() + ys.len();
    let k = Correction { dx, dy, dtheta: 0.0, pivot, matched: n, points: pts.len() };
    let robot = cell_of_cm(pivot[0] + dx, pivot[1] + dy, s);
    let free = map.contains(robot) && !map.is_obstacle(robot);
    (n > 0 && free && k.shift_cm() > 0.0 && k.shift_cm() <= reach).then_some(k)
}

/// The reported obstacles to take off the map so that a route exists again: when the obstacles
/// a drifting robot reported seal every route, some of them were misplaced by its pose error.
///
/// `base` is the map before any report (its obstacles and robot radius stay), `filed` the
/// reported obstacle cells with a weight each (how much evidence holds them: the ones just seen
/// weigh more than old ones). Finds the route from `from` to `target` in `base`'s C-space that
/// passes the lightest set of reported obstacles (a cell blocked by a reported obstacle, or a
/// diagonal step past one, costs its weight, far more than any detour; length breaks ties) and
/// returns those obstacles. Empty when a route exists without forgetting any, or none exists
/// even without the reported obstacles.
pub fn obstacles_to_forget(base: &GridMap, filed: &[(Cell, u32)], from: Cell, target: Cell) -> Vec<Cell> {
    let cs = CSpace::new(base);
    if !cs.is_free(from) || !cs.is_free(target) || filed.is_empty() {
        return Vec::new();
    }
    // Which reported obstacles block each cell for the robot (within its C-space radius).
    let r = base.robot_radius();
    let k = r.floor() as i32;
    let mut blockers: HashMap<Cell, Vec<usize>> = HashMap::new();
    for (j, &(c, _)) in filed.iter().enumerate() {
        for dy in -k..=k {
            for dx in -k..=k {
                let n = (c.0 + dx, c.1 + dy);
                if f64::from(dx * dx + dy * dy) <= r * r + 1e-9 && base.contains(n) {
                    blockers.entry(n).or_default().push(j);
                }
            }
        }
    }
    const STEP: u64 = 1_000;
    const DIAG: u64 = 1_414;
    const PER_WEIGHT: u64 = 10_000_000; // ten thousand cells of detour
    let weight = |c: Cell| -> u64 {
        blockers.get(&c).map_or(0, |js| js.iter().map(|&j| u64::from(filed[j].1.max(1))).sum::<u64>() * PER_WEIGHT)
    };
    // Moves of the base C-space (corner cutting ruled out as there).
    let successors = |&c: &Cell| -> Vec<(Cell, u64)> {
        let m = cs.moves(c.1 as usize * cs.width() + c.0 as usize);
        DIRS.iter()
            .enumerate()
            .filter(|(d, _)| m & (1 << d) != 0)
            .map(|(_, &(dx, dy))| {
                let n = (c.0 + dx, c.1 + dy);
                let mut cost = if dx != 0 && dy != 0 { DIAG } else { STEP } + weight(n);
                if dx != 0 && dy != 0 {
                    cost += weight((c.0 + dx, c.1)) + weight((c.0, c.1 + dy));
                }
                (n, cost)
            })
            .collect()
    };
    let Some((path, _)) = pathfinding::prelude::dijkstra(&from, successors, |&c| c == target) else {
        return Vec::new();
    };
    let mut forget: Vec<usize> = Vec::new();
    let mut take = |c: Cell| {
        for &j in blockers.get(&c).map_or(&[][..], |v| v.as_slice()) {
            if !forget.contains(&j) {
                forget.push(j);
            }
        }
    };
    take(from);
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        take(b);
        if a.0 != b.0 && a.1 != b.1 {
            take((b.0, a.1));
            take((a.0, b.1));
        }
    }
    forget.sort_unstable();
    forget.into_iter().map(|j| filed[j].0).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::cell_centre_cm;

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
        // Readings that already sit on the wall's face (half a cm inside): nothing to correct.
        let on: Vec<[f64; 2]> = (10..14).map(|y| [20.0 * s + 0.5, cell_centre_cm((20, y), s).1]).collect();
        assert_eq!(match_scan(&map, &on, [70.0, 46.0], (MAX_SHIFT_CM, MAX_TURN_DEG)), None);
        // Readings of an obstacle far from anything known (the wall and the map's edge lie 40 cm
        // away): nothing to match.
        let far: Vec<[f64; 2]> = (2..6).map(|y| cell_centre_cm((30, y), s)).map(|(x, y)| [x, y]).collect();
        assert_eq!(match_scan(&map, &far, [110.0, 14.0], (MAX_SHIFT_CM, MAX_TURN_DEG)), None);
        assert_eq!(match_scan(&map, &on[..1], [70.0, 46.0], (MAX_SHIFT_CM, MAX_TURN_DEG)), None);
    }

    #[test]
    fn the_map_edge_is_a_known_wall() {
        // No obstacle inside the map: readings 8 cm short of the bottom edge (y = 160 cm) are
        // explained by a pose 8 cm off, not by a new wall.
        let map = GridMap::new(40, 40).expect("valid size");
        let edge = 40.0 * map.cell_size_cm();
        let seen: Vec<[f64; 2]> = (0..5).map(|i| [60.0 + 3.0 * f64::from(i), edge - 8.0 + 0.3]).collect();
        let k = match_scan(&map, &seen, [66.0, edge - 20.0], (MAX_SHIFT_CM, MAX_TURN_DEG)).expect("a correction");
        assert!((k.dy - 8.0).abs() < 1.0 && k.dx.abs() < 1.5, "{k:?}");
    }

    #[test]
    fn one_reading_that_would_take_the_target_away_is_the_edge_seen_from_a_pose_off() {
        // Experiment 4's end: 40 × 40 cells of 5 cm, the target (36, 36) 17.5 cm from the top
        // edge (y = 200 cm), a robot of C-space radius 2.5 cells. Its estimate is 16 cm short of
        // where it stands, so the edge it sees comes back at y = 184, on cell (36, 36 + 1).
        let mut map = GridMap::new(40, 40).expect("valid size");
        map.set_cell_size_cm(5.0).expect("valid cell size");
        let (target, radius) = ((36, 36), 2.5);
        let (pivot, seen) = ([179.0, 161.0], [[183.0, 184.0]]);
        let bound = (15.7, 7.5);
        assert_eq!(match_scan(&map, &seen, pivot, bound), None, "one reading is too few to match");
        let k = edge_snap(&map, &seen, pivot, bound, target, radius).expect("a snap onto the edge");
        assert!(k.dx.abs() < 1e-9 && (k.dy - 16.0).abs() < 1e-9 && k.dtheta == 0.0, "{k:?}");
        assert_eq!(k.apply(seen[0])[1], 200.0);
        // The same reading away from the target is a new obstacle, not a pose error.
        assert_eq!(edge_snap(&map, &seen, pivot, bound, (20, 20), radius), None);
        // A point robot: a reading on the target cell is not filed, so nothing is taken away.
        assert_eq!(edge_snap(&map, &[[183.0, 183.0]], pivot, bound, target, 0.0), None);
        // Further from the edge than the plausible error allows (1.5 × 8 cm < 16 cm): no snap.
        assert_eq!(edge_snap(&map, &seen, pivot, (8.0, 4.0), target, radius), None);
        // Readings that disagree about the shift by more than half a cell: no snap.
        let torn = [[183.0, 184.0], [178.0, 190.0]];
        assert_eq!(edge_snap(&map, &torn, pivot, bound, target, radius), None);
    }

    #[test]
    fn forgets_the_fewest_reported_obstacles_that_open_a_route() {
        // A 20 × 9 map; reported obstacles seal column 10 except where two old ones sit at rows
        // 7 and 8; the fresh ones (weight 5) on rows 0..7 are kept.
        let map = GridMap::new(20, 9).expect("valid size");
        let mut filed: Vec<(Cell, u32)> = (0..7).map(|y| ((10, y), 5)).collect();
        filed.push(((10, 7), 1));
        filed.push(((10, 8), 1));
        let forget = obstacles_to_forget(&map, &filed, (2, 4), (18, 4));
        assert_eq!(forget.len(), 1, "{forget:?}");
        assert!(forget[0] == (10, 7) || forget[0] == (10, 8), "{forget:?}");
        // With a gap left open nothing needs forgetting.
        assert!(obstacles_to_forget(&map, &filed[..8], (2, 4), (18, 4)).is_empty());
        // A wall of the map itself is never forgotten: no route even without the reports.
        let mut walled = map.clone();
        for y in 0..9 {
            walled.set_obstacle((5, y), true);
        }
        assert!(obstacles_to_forget(&walled, &filed, (2, 4), (18, 4)).is_empty());
    }
}
