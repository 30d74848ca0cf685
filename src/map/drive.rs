//! A drivable path: the grid route shortened to line-of-sight segments in the C-space (any-angle,
//! the string pulling of Theta* applied to a finished route) and reduced to the waypoints a robot
//! needs, each with the turn it makes there, in cm.
//!
//! A segment between two cell centres is in line of sight when it keeps at least `margin` cells
//! from every cell the robot centre may not stand on (an obstacle inflated by the robot radius, or
//! a cell off the map). With `margin` = 0.5 every step of a grid route without corner cutting
//! passes ([`line_of_sight`] of two neighbours on a route of free cells holds), so the driven path
//! keeps at least the clearance of the grid route it came from; a larger margin keeps the long
//! segments further from walls where it can.

use super::{CSpace, Cell};

/// The margin every step of a grid route keeps from a blocked cell: half a cell.
pub const GRID_MARGIN: f64 = 0.5;

/// One waypoint of a drivable path.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Waypoint {
    /// The route cell it stands on.
    pub cell: Cell,
    /// x of the cell centre, cm (map frame: origin at the top-left corner of cell (0, 0)).
    pub x_cm: f64,
    /// y of the cell centre, cm (grows with the cell row).
    pub y_cm: f64,
    /// The heading change at this waypoint, degrees in (−180, 180]: positive turns from +x
    /// towards +y (the robot's heading convention). 0 at the first and the last waypoint.
    pub turn_deg: f64,
}

/// A route the robot can drive: straight segments between its waypoints.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct DrivenPath {
    /// The waypoints, first = the route's first cell, last = its target.
    pub waypoints: Vec<Waypoint>,
    /// The length of the segments, cm.
    pub length_cm: f64,
}

impl DrivenPath {
    /// The waypoint cells.
    pub fn cells(&self) -> Vec<Cell> {
        self.waypoints.iter().map(|w| w.cell).collect()
    }
    /// The sum of the absolute turns, degrees.
    pub fn total_turn_deg(&self) -> f64 {
        self.waypoints.iter().map(|w| w.turn_deg.abs()).sum()
    }
}

/// The distance from the segment `p`–`q` to the unit square with top-left corner `(x0, y0)`, in
/// cells (0 when they meet).
fn segment_to_square(p: (f64, f64), q: (f64, f64), x0: f64, y0: f64) -> f64 {
    let (x1, y1) = (x0 + 1.0, y0 + 1.0);
    // Liang–Barsky: does the segment enter the square?
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let mut meets = true;
    for (num, den) in [(p.0 - x0, -dx), (x1 - p.0, dx), (p.1 - y0, -dy), (y1 - p.1, dy)] {
        if den == 0.0 {
            if num < 0.0 {
                meets = false;
            }
        } else {
            let t = num / den;
            if den < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if meets && t0 <= t1 {
        return 0.0;
    }
    let to_square = |(x, y): (f64, f64)| (x - x.clamp(x0, x1)).hypot(y - y.clamp(y0, y1));
    let to_segment = |(x, y): (f64, f64)| {
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 { (((x - p.0) * dx + (y - p.1) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
        (x - (p.0 + t * dx)).hypot(y - (p.1 + t * dy))
    };
    let corners = [(x0, y0), (x1, y0), (x0, y1), (x1, y1)];
    corners.iter().map(|&c| to_segment(c)).fold(to_square(p).min(to_square(q)), f64::min)
}

/// The clearance of the straight segment between the centres of `a` and `b`: its distance in
/// cells to the nearest cell of `cs` that is not free (off-map cells included), at most `cap`.
pub fn segment_clearance(cs: &CSpace, a: Cell, b: Cell, cap: f64) -> f64 {
    let cap = cap.max(0.0);
    let p = (f64::from(a.0) + 0.5, f64::from(a.1) + 0.5);
    let q = (f64::from(b.0) + 0.5, f64::from(b.1) + 0.5);
    let reach = cap.ceil() as i32 + 1;
    let (xa, xb) = (a.0.min(b.0) - reach, a.0.max(b.0) + reach);
    let (ya, yb) = (a.1.min(b.1) - reach, a.1.max(b.1) + reach);
    let mut best = cap;
    for y in ya..=yb {
        for x in xa..=xb {
            if !cs.is_free((x, y)) {
                best = best.min(segment_to_square(p, q, f64::from(x), f64::from(y)));
                if best == 0.0 {
                    return 0.0;
                }
            }
        }
    }
    best
}

/// True when the straight segment between the centres of `a` and `b` keeps at least `margin`
/// cells (less a rounding tolerance) from every cell of `cs` that is not free, off-map cells
/// included.
pub fn line_of_sight(cs: &CSpace, a: Cell, b: Cell, margin: f64) -> bool {
    segment_clearance(cs, a, b, margin.max(0.0)) >= margin.max(0.0) - 1e-9
}

/// Moves every interior waypoint by up to `reach` cells to where its two segments keep further
/// from the C-space border (up to `margin` cells, the clearance wanted), never closer than
/// before; among equally clear places the shorter detour wins. The first and the last waypoint
/// stay. This is what keeps a route that rounds an obstacle's corner off that corner.
pub fn ease_off(cs: &CSpace, waypoints: &[Cell], margin: f64, reach: i32) -> Vec<Cell> {
    let mut out = waypoints.to_vec();
    let len = |a: Cell, b: Cell| crate::map::distance(a, b);
    for i in 1..out.len().saturating_sub(1) {
        let (p, w, n) = (out[i - 1], out[i], out[i + 1]);
        let clear = |c: Cell| segment_clearance(cs, p, c, margin).min(segment_clearance(cs, c, n, margin));
        let mut best = (clear(w), -(len(p, w) + len(w, n)), w);
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let c = (w.0 + dx, w.1 + dy);
                // Onto a neighbouring waypoint would make a segment of length 0 (a turn to
                // nowhere and back).
                if c == w || c == p || c == n || !cs.is_free(c) {
                    continue;
                }
                let cand = (clear(c), -(len(p, c) + len(c, n)), c);
                if cand.0 > best.0 + 1e-9 || (cand.0 >= best.0 - 1e-9 && cand.1 > best.1 + 1e-9) {
                    best = cand;
                }
            }
        }
        out[i] = best.2;
    }
    out.dedup();
    out
}

/// The route's cells kept as waypoints: string pulling from each waypoint to the furthest route
/// cell still in [`line_of_sight`] with `margin`. Two consecutive route cells are always joined,
/// so the result exists for any route; the first and the last cell are always kept.
pub fn pull_string(cs: &CSpace, route: &[Cell], margin: f64) -> Vec<Cell> {
    let Some(&first) = route.first() else { return Vec::new() };
    let mut out = vec![first];
    let mut anchor = 0usize;
    let mut i = 1usize;
    while i < route.len() {
        if i > anchor + 1 && !line_of_sight(cs, route[anchor], route[i], margin) {
            anchor = i - 1;
            out.push(route[anchor]);
            continue;
        }
        i += 1;
    }
    if route.len() > 1 {
        out.push(route[route.len() - 1]);
    }
    // Waypoints on one straight line (a margin wider than the space left near a wall keeps
    // every step): only the ends are needed.
    let mut reduced: Vec<Cell> = Vec::with_capacity(out.len());
    for (k, &c) in out.iter().enumerate() {
        if k > 0 && k + 1 < out.len() {
            let (p, n) = (reduced[reduced.len() - 1], out[k + 1]);
            let cross = i64::from(c.0 - p.0) * i64::from(n.1 - c.1) - i64::from(c.1 - p.1) * i64::from(n.0 - c.0);
            let ahead = i64::from(c.0 - p.0) * i64::from(n.0 - c.0) + i64::from(c.1 - p.1) * i64::from(n.1 - c.1);
            if cross == 0 && ahead > 0 {
                continue;
            }
        }
        reduced.push(c);
    }
    reduced
}

/// The drivable path of a grid route: [`pull_string`] with `margin` (at least [`GRID_MARGIN`]),
/// each corner eased off the walls by up to one cell ([`ease_off`]), the waypoints at their cell
/// centres in cm on `cell_cm` cells, and the turn at each.
pub fn drivable(cs: &CSpace, route: &[Cell], margin: f64, cell_cm: f64) -> DrivenPath {
    let margin = margin.max(GRID_MARGIN);
    let cells = ease_off(cs, &pull_string(cs, route, margin), margin, 1);
    let centre = |c: Cell| ((f64::from(c.0) + 0.5) * cell_cm, (f64::from(c.1) + 0.5) * cell_cm);
    let mut waypoints: Vec<Waypoint> = cells
        .iter()
        .map(|&c| {
            let (x, y) = centre(c);
            Waypoint { cell: c, x_cm: x, y_cm: y, turn_deg: 0.0 }
        })
        .collect();
    let mut length_cm = 0.0;
    for k in 1..waypoints.len() {
        let (p, c) = (waypoints[k - 1], waypoints[k]);
        length_cm += (c.x_cm - p.x_cm).hypot(c.y_cm - p.y_cm);
        if let Some(&n) = waypoints.get(k + 1) {
            let inb = (c.y_cm - p.y_cm).atan2(c.x_cm - p.x_cm);
            let out = (n.y_cm - c.y_cm).atan2(n.x_cm - c.x_cm);
            let mut t = (out - inb).to_degrees();
            while t <= -180.0 {
                t += 360.0;
            }
            while t > 180.0 {
                t -= 360.0;
            }
            waypoints[k].turn_deg = t;
        }
    }
    DrivenPath { waypoints, length_cm }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::GridMap;

    fn map_with(w: usize, h: usize, blocked: &[Cell]) -> CSpace {
        let mut m = GridMap::new(w, h).expect("map");
        for &c in blocked {
            m.set_obstacle(c, true);
        }
        CSpace::new(&m)
    }

    #[test]
    fn squares_and_segments() {
        assert_eq!(segment_to_square((0.5, 0.5), (3.5, 0.5), 1.0, 0.0), 0.0);
        assert!((segment_to_square((0.5, 0.5), (3.5, 0.5), 1.0, 1.0) - 0.5).abs() < 1e-12);
        // The diagonal through (1,1) touches the corner of the square at (1,0).
        assert!(segment_to_square((0.5, 0.5), (1.5, 1.5), 1.0, 0.0).abs() < 1e-12);
        assert!((segment_to_square((0.5, 0.5), (0.5, 0.5), 2.0, 0.0) - 1.5).abs() < 1e-12);
    }

    #[test]
    fn an_open_route_becomes_one_segment() {
        let cs = map_with(10, 10, &[]);
        let route: Vec<Cell> = vec![(1, 1), (2, 1), (3, 2), (4, 3), (5, 3), (6, 4), (7, 4)];
        let p = drivable(&cs, &route, 0.5, 4.0);
        assert_eq!(p.cells(), vec![(1, 1), (7, 4)]);
        assert!((p.length_cm - 4.0 * 6f64.hypot(3.0)).abs() < 1e-9);
        assert_eq!(p.waypoints[0].x_cm, 6.0);
        assert_eq!(p.total_turn_deg(), 0.0);
    }

    #[test]
    fn a_wall_keeps_a_corner_with_its_turn() {
        // A wall at x = 3 from y = 0 to 5: the route goes down, round its end, and up again.
        let wall: Vec<Cell> = (0..6).map(|y| (3, y)).collect();
        let cs = map_with(8, 10, &wall);
        let mut route: Vec<Cell> = (1..=6).map(|y| (1, y)).collect();
        route.extend([(2, 7), (3, 7), (4, 7), (5, 6)]);
        route.extend((1..=5).rev().map(|y| (5, y)));
        route.dedup();
        let p = drivable(&cs, &route, 0.5, 1.0);
        assert!(p.waypoints.len() >= 3 && p.waypoints.len() < route.len(), "{:?}", p.cells());
        for w in p.cells().windows(2) {
            assert!(line_of_sight(&cs, w[0], w[1], GRID_MARGIN), "{w:?}");
        }
        // The turns add up to the change of heading from the first leg to the last (the route
        // goes down, round the wall's end and up again: more than a right angle).
        let sum: f64 = p.waypoints.iter().map(|w| w.turn_deg).sum();
        let c = p.cells();
        let heading = |a: Cell, b: Cell| f64::from(b.1 - a.1).atan2(f64::from(b.0 - a.0)).to_degrees();
        let mut change = heading(c[c.len() - 2], c[c.len() - 1]) - heading(c[0], c[1]);
        if change > 180.0 {
            change -= 360.0;
        } else if change <= -180.0 {
            change += 360.0;
        }
        assert!((sum.abs() - change.abs()).abs() < 1e-6, "turns {sum}, heading change {change}");
        assert!(sum.abs() > 90.0, "{sum}");
        assert_eq!(p.waypoints[0].turn_deg, 0.0);
        assert_eq!(p.waypoints.last().map(|w| w.turn_deg), Some(0.0));
    }

    #[test]
    fn every_step_of_a_grid_route_is_in_sight() {
        let cs = map_with(6, 6, &[(2, 2), (3, 3), (0, 5)]);
        for y in 0..6 {
            for x in 0..6 {
                for &(dx, dy) in &crate::map::DIRS {
                    let (a, b) = ((x, y), (x + dx, y + dy));
                    let ok = cs.is_free(a)
                        && cs.is_free(b)
                        && (dx == 0 || dy == 0 || (cs.is_free((x + dx, y)) && cs.is_free((x, y + dy))));
                    if ok {
                        assert!(line_of_sight(&cs, a, b, GRID_MARGIN), "{a:?} → {b:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn corners_ease_off_the_walls() {
        // A wall just beyond the corner of a V-shaped route: the corner (4, 6) is one cell from it.
        let cs = map_with(12, 12, &[(3, 5), (4, 5), (5, 5)]);
        let wps = vec![(1, 9), (4, 6), (7, 9)];
        let before = segment_clearance(&cs, wps[0], wps[1], 2.0).min(segment_clearance(&cs, wps[1], wps[2], 2.0));
        let eased = ease_off(&cs, &wps, 1.5, 1);
        let after =
            segment_clearance(&cs, eased[0], eased[1], 2.0).min(segment_clearance(&cs, eased[1], eased[2], 2.0));
        assert!(after > before, "{before} → {after}: {eased:?}");
        assert_eq!((eased[0], eased[2]), ((1, 9), (7, 9)));
        // In the open a waypoint on the straight line stays; one off it moves towards it.
        let open = map_with(12, 12, &[]);
        assert_eq!(ease_off(&open, &[(3, 3), (5, 5), (8, 8)], 1.0, 1), vec![(3, 3), (5, 5), (8, 8)]);
        let e = ease_off(&open, &[(3, 3), (6, 4), (9, 3)], 1.0, 1);
        assert_eq!((e[0], e[2]), ((3, 3), (9, 3)));
        assert_eq!(e[1].1, 3, "the corner moves onto the straight line between its neighbours: {e:?}");
    }

    #[test]
    fn a_wider_margin_keeps_more_waypoints_near_walls() {
        let cs = map_with(12, 12, &[(5, 4), (5, 5), (6, 4), (6, 5)]);
        let route: Vec<Cell> = vec![(1, 6), (2, 6), (3, 6), (4, 6), (5, 6), (6, 6), (7, 6), (8, 5), (9, 4), (10, 3)];
        let tight = pull_string(&cs, &route, 0.5);
        let wide = pull_string(&cs, &route, 1.5);
        assert!(tight.len() <= wide.len(), "{tight:?} {wide:?}");
        assert_eq!((tight[0], tight[tight.len() - 1]), ((1, 6), (10, 3)));
        assert!(pull_string(&cs, &[], 0.5).is_empty());
        assert_eq!(pull_string(&cs, &[(1, 1)], 0.5), vec![(1, 1)]);
    }
}
