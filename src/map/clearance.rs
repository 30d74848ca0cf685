//! Clearance: how close each cell lies to the nearest obstacle, as a cost that decays with the
//! distance (the inflation layer of nav2's costmap: `exp(−(d − r) / decay)` outside the robot's
//! inscribed radius `r`, 1 where the robot just fits).
//!
//! The planner adds `Params::clearance` × [`ClearanceLayer::penalty`] of every route cell to the
//! route's length (weighted by the step), so that a route keeps away from walls where that costs
//! little; with weight 0 nothing changes.

use super::{Cell, GridMap};

/// The default decay length of the penalty, in cells: at one cell further out than the robot
/// radius a cell costs e⁻¹ ≈ 0.37 of a cell at the C-space border.
pub const DEFAULT_DECAY_CELLS: f64 = 1.0;

/// Distance to the nearest obstacle (or the map border) for every cell, and the penalty it gives.
#[derive(Clone, Debug)]
pub struct ClearanceLayer {
    width: usize,
    height: usize,
    radius: f64,
    decay: f64,
    distance: Vec<f64>,
}

impl ClearanceLayer {
    /// The layer of `map` for its robot radius, decaying over `decay` cells (a non-finite or
    /// non-positive decay counts as [`DEFAULT_DECAY_CELLS`]).
    pub fn new(map: &GridMap, decay: f64) -> Self {
        let (w, h) = (map.width(), map.height());
        let d2 = super::cspace::squared_distance_to_obstacles(map.obstacles(), w, h);
        let distance = d2
            .iter()
            .enumerate()
            .map(|(i, &d)| {
                let (x, y) = (i % w, i / w);
                // The nearest off-map cell centre lies one cell past the nearest edge cell.
                let border = (x + 1).min(y + 1).min(w - x).min(h - y) as f64;
                d.sqrt().min(border)
            })
            .collect();
        let decay = if decay.is_finite() && decay > 0.0 { decay } else { DEFAULT_DECAY_CELLS };
        Self { width: w, height: h, radius: map.robot_radius(), decay, distance }
    }

    /// The distance in cells from the centre of `c` to the nearest obstacle cell's centre or the
    /// nearest cell off the map (0 on an obstacle or off the map).
    pub fn distance(&self, c: Cell) -> f64 {
        self.index(c).map_or(0.0, |i| self.distance[i])
    }

    fn index(&self, c: Cell) -> Option<usize> {
        let ok = c.0 >= 0 && c.1 >= 0 && (c.0 as usize) < self.width && (c.1 as usize) < self.height;
        ok.then(|| c.1 as usize * self.width + c.0 as usize)
    }

    /// The per-cell penalty in [0, 1]: 1 on and inside the C-space border (distance ≤ robot
    /// radius + 1 cell, the nearest a robot centre may come), decaying as `exp(−(d − r − 1) /
    /// decay)` further out, 0 where no obstacle exists at all. The corridor local search and the
    /// route cost call this.
    pub fn penalty(&self, c: Cell) -> f64 {
        let d = self.distance(c);
        if !d.is_finite() {
            return 0.0;
        }
        (-(d - self.radius - 1.0).max(0.0) / self.decay).exp()
    }

    /// The clearance cost of a route: the sum over its steps of the step length times the mean
    /// penalty of its two cells, in cells (what `clearance` multiplies).
    pub fn route_penalty(&self, route: &[Cell]) -> f64 {
        route.windows(2).map(|s| super::step_length(s[0], s[1]) * 0.5 * (self.penalty(s[0]) + self.penalty(s[1]))).sum()
    }

    /// The share of a route's length that runs along the C-space border, where the robot just
    /// fits beside an obstacle or the map's edge (steps whose both cells have penalty 1): how
    /// much of it hugs the walls. 0 for a route without steps.
    pub fn tight_share(&self, route: &[Cell]) -> f64 {
        let total = super::route_length(route);
        if total <= 0.0 {
            return 0.0;
        }
        let tight: f64 = route
            .windows(2)
            .filter(|s| self.penalty(s[0]) >= 1.0 && self.penalty(s[1]) >= 1.0)
            .map(|s| super::step_length(s[0], s[1]))
            .sum();
        (tight / total).max(0.0) // an empty sum is −0
    }

    /// The smallest distance to an obstacle along a route, in cells (∞ for an empty route).
    pub fn min_distance(&self, route: &[Cell]) -> f64 {
        route.iter().map(|&c| self.distance(c)).fold(f64::INFINITY, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_penalty_decays_away_from_a_wall() {
        let mut m = GridMap::new(20, 20).expect("map");
        for y in 0..20 {
            m.set_obstacle((5, y), true);
        }
        let l = ClearanceLayer::new(&m, 1.0);
        assert_eq!(l.distance((5, 3)), 0.0);
        assert_eq!(l.distance((6, 10)), 1.0);
        assert_eq!(l.distance((9, 10)), 4.0);
        // The border: (19, 10) is one cell from the outside.
        assert_eq!(l.distance((19, 10)), 1.0);
        assert_eq!(l.penalty((6, 10)), 1.0);
        let (p2, p3, p4) = (l.penalty((7, 10)), l.penalty((8, 10)), l.penalty((9, 10)));
        assert!(p2 > p3 && p3 > p4 && p4 > 0.0, "{p2} {p3} {p4}");
        assert!((p3 - (-2.0f64).exp()).abs() < 1e-12);
        assert_eq!(l.penalty((-1, 0)), 1.0);
        let near: Vec<Cell> = (0..10).map(|y| (6, y)).collect();
        let far: Vec<Cell> = (0..10).map(|y| (12, y)).collect();
        assert!(l.route_penalty(&near) > l.route_penalty(&far));
        assert_eq!(l.min_distance(&far), 1.0); // (12, 0) lies on the top edge
        assert_eq!(l.tight_share(&near), 1.0);
        // A step counts when both its cells lie at the border: only the first one here runs
        // along the top edge.
        assert_eq!(l.tight_share(&far), 0.0);
        let mixed = [(13, 0), (12, 0), (12, 1), (12, 2)];
        assert!((l.tight_share(&mixed) - 1.0 / 3.0).abs() < 1e-12);
        assert_eq!(l.tight_share(&far[..1]), 0.0);
    }

    #[test]
    fn the_radius_shifts_the_penalty() {
        let mut m = GridMap::new(20, 20).expect("map");
        m.set_obstacle((10, 10), true);
        let point = ClearanceLayer::new(&m, 2.0);
        m.set_robot_radius(2.0).expect("radius");
        let wide = ClearanceLayer::new(&m, 2.0);
        assert!(wide.penalty((10, 14)) > point.penalty((10, 14)));
        assert_eq!(wide.penalty((10, 13)), 1.0);
    }
}
