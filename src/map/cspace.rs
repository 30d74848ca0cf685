//! Configuration space by inflation, and the 8-connected move rules.

use super::{Cell, GridMap};

/// The eight moves, clockwise from north: `(dx, dy)` with `y` growing downwards.
pub const DIRS: [(i32, i32); 8] = [(0, -1), (1, -1), (1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1)];

/// Length of a diagonal step.
pub const SQRT2: f64 = std::f64::consts::SQRT_2;

/// Length of move `d` (an index into [`DIRS`]): 1 straight, √2 diagonal.
pub fn step_len(d: usize) -> f64 {
    if d % 2 == 1 { SQRT2 } else { 1.0 }
}

/// Why the robot centre may not stand on a cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Blocked {
    /// The cell is off the map.
    OffMap,
    /// The cell itself is an obstacle.
    Obstacle,
    /// An obstacle cell lies within the robot radius.
    NearObstacle(Cell),
    /// The map border lies within the robot radius.
    NearBorder,
}

impl std::fmt::Display for Blocked {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Blocked::OffMap => write!(f, "it is off the map"),
            Blocked::Obstacle => write!(f, "it is an obstacle"),
            Blocked::NearObstacle((x, y)) => {
                write!(f, "the robot does not fit there: obstacle cell ({x},{y}) is within its radius")
            }
            Blocked::NearBorder => write!(f, "the robot does not fit there: the map border is within its radius"),
        }
    }
}

/// The configuration space: the cells where the robot centre may stand, and the feasible moves.
///
/// A cell is free when no obstacle cell and no cell outside the map lies within Euclidean distance
/// ≤ radius (in cells) of it. A move goes to one of the 8 neighbours; a diagonal move also needs both
/// orthogonal neighbours free (no corner cutting).
#[derive(Clone, Debug)]
pub struct CSpace {
    width: usize,
    height: usize,
    radius: f64,
    free: Vec<bool>,
    moves: Vec<u8>,
}

/// The integer offsets within Euclidean distance ≤ `radius`, the centre included.
pub fn disc_offsets(radius: f64) -> Vec<(i32, i32)> {
    let k = radius.floor() as i32;
    let r2 = radius * radius + 1e-9;
    let mut v = Vec::new();
    for dy in -k..=k {
        for dx in -k..=k {
            if f64::from(dx * dx + dy * dy) <= r2 {
                v.push((dx, dy));
            }
        }
    }
    v
}

impl CSpace {
    /// Inflates the map's obstacles (and its border) by the map's robot radius.
    pub fn new(map: &GridMap) -> Self {
        Self::with_radius(map, map.robot_radius())
    }

    /// Inflates the map's obstacles (and its border) by `radius` cells.
    pub fn with_radius(map: &GridMap, radius: f64) -> Self {
        let (w, h) = (map.width(), map.height());
        let radius = radius.max(0.0);
        let mut free: Vec<bool> = map.obstacles().iter().map(|&b| !b).collect();
        if radius > 0.0 {
            let offs = disc_offsets(radius);
            let k = radius.floor() as usize;
            // The border: cells within k of an edge see an off-map cell within the radius.
            for y in 0..h {
                for x in 0..w {
                    if x < k || y < k || x + k >= w || y + k >= h {
                        free[y * w + x] = false;
                    }
                }
            }
            for (i, _) in map.obstacles().iter().enumerate().filter(|(_, b)| **b) {
                let (ox, oy) = ((i % w) as i32, (i / w) as i32);
                for &(dx, dy) in &offs {
                    let (x, y) = (ox + dx, oy + dy);
                    if x >= 0 && y >= 0 && (x as usize) < w && (y as usize) < h {
                        free[y as usize * w + x as usize] = false;
                    }
                }
            }
        }
        let mut cs = Self { width: w, height: h, radius, free, moves: vec![0; w * h] };
        cs.recompute_moves();
        cs
    }

    fn recompute_moves(&mut self) {
        for i in 0..self.free.len() {
            self.moves[i] = self.moves_of(i);
        }
    }

    fn moves_of(&self, i: usize) -> u8 {
        if !self.free[i] {
            return 0;
        }
        let (x, y) = ((i % self.width) as i32, (i / self.width) as i32);
        let mut m = 0u8;
        for (d, &(dx, dy)) in DIRS.iter().enumerate() {
            let ok = self.is_free((x + dx, y + dy))
                && (dx == 0 || dy == 0 || (self.is_free((x + dx, y)) && self.is_free((x, y + dy))));
            if ok {
                m |= 1 << d;
            }
        }
        m
    }

    /// Width in cells.
    pub fn width(&self) -> usize {
        self.width
    }
    /// Height in cells.
    pub fn height(&self) -> usize {
        self.height
    }
    /// The inflation radius in cells.
    pub fn radius(&self) -> f64 {
        self.radius
    }
    /// True when the robot centre may stand on `c`.
    pub fn is_free(&self, c: Cell) -> bool {
        c.0 >= 0
            && c.1 >= 0
            && (c.0 as usize) < self.width
            && (c.1 as usize) < self.height
            && self.free[c.1 as usize * self.width + c.0 as usize]
    }
    /// The free mask, row-major.
    pub fn free_mask(&self) -> &[bool] {
        &self.free
    }
    /// Bit `d` set when move [`DIRS`]`[d]` from cell index `i` is feasible.
    pub fn moves(&self, i: usize) -> u8 {
        self.moves[i]
    }
    /// The feasible-move masks of every cell, row-major.
    pub fn move_masks(&self) -> &[u8] {
        &self.moves
    }
    /// True when the step `a → b` is one feasible move.
    pub fn step_ok(&self, a: Cell, b: Cell) -> bool {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        if !self.is_free(a) {
            return false;
        }
        DIRS.iter()
            .position(|&d| d == (dx, dy))
            .is_some_and(|d| self.moves[a.1 as usize * self.width + a.0 as usize] & (1 << d) != 0)
    }

    /// Why the robot may not stand on `c`, or `None` when it may.
    pub fn why_blocked(&self, map: &GridMap, c: Cell) -> Option<Blocked> {
        if !map.contains(c) {
            return Some(Blocked::OffMap);
        }
        if map.is_obstacle(c) {
            return Some(Blocked::Obstacle);
        }
        if self.is_free(c) {
            return None;
        }
        let mut nearest: Option<(i32, Cell)> = None;
        let mut border = false;
        for (dx, dy) in disc_offsets(self.radius) {
            let n = (c.0 + dx, c.1 + dy);
            if !map.contains(n) {
                border = true;
            } else if map.is_obstacle(n) {
                let d2 = dx * dx + dy * dy;
                if nearest.is_none_or(|(b, _)| d2 < b) {
                    nearest = Some((d2, n));
                }
            }
        }
        match (nearest, border) {
            (Some((_, n)), _) => Some(Blocked::NearObstacle(n)),
            (None, _) => Some(Blocked::NearBorder),
        }
    }

    /// Validates a route: non-empty, every step a feasible move. Returns its length.
    ///
    /// # Errors
    /// A message naming the first bad cell or step.
    pub fn route_length(&self, route: &[Cell]) -> Result<f64, String> {
        let first = route.first().ok_or("empty route")?;
        if !self.is_free(*first) {
            return Err(format!("route starts on blocked cell {first:?}"));
        }
        let mut len = 0.0;
        for w in route.windows(2) {
            if !self.step_ok(w[0], w[1]) {
                return Err(format!("illegal step {:?} -> {:?}", w[0], w[1]));
            }
            len += if w[0].0 != w[1].0 && w[0].1 != w[1].1 { SQRT2 } else { 1.0 };
        }
        Ok(len)
    }

    /// Marks cells as blocked after new obstacle cells appear (inflating them by the radius) and
    /// updates the move masks around them. Returns the cells that became blocked.
    pub fn block(&mut self, obstacles: &[Cell]) -> Vec<Cell> {
        let offs = disc_offsets(self.radius);
        let mut newly = Vec::new();
        for &(ox, oy) in obstacles {
            for &(dx, dy) in &offs {
                let c = (ox + dx, oy + dy);
                if self.is_free(c) {
                    let i = c.1 as usize * self.width + c.0 as usize;
                    self.free[i] = false;
                    newly.push(c);
                }
            }
        }
        for &(x, y) in &newly {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let (nx, ny) = (x + dx, y + dy);
                    if nx >= 0 && ny >= 0 && (nx as usize) < self.width && (ny as usize) < self.height {
                        let i = ny as usize * self.width + nx as usize;
                        self.moves[i] = self.moves_of(i);
                    }
                }
            }
        }
        newly
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_robot_no_corner_cutting() {
        let mut m = GridMap::new(3, 3).expect("size");
        m.set_obstacle((1, 0), true);
        let cs = CSpace::new(&m);
        assert!(!cs.step_ok((0, 0), (1, 1)), "diagonal past an obstacle corner");
        assert!(cs.step_ok((0, 0), (0, 1)));
        assert!(cs.step_ok((0, 1), (1, 2)));
        assert!(!cs.step_ok((0, 0), (2, 2)), "not a single move");
    }

    #[test]
    fn inflation_blocks_border_and_obstacle_disc() {
        let mut m = GridMap::new(9, 9).expect("size");
        m.set_obstacle((4, 4), true);
        let cs = CSpace::with_radius(&m, 1.5);
        assert!(!cs.is_free((0, 4)), "border within radius");
        assert!(cs.is_free((1, 1)));
        assert!(!cs.is_free((5, 5)), "diagonal neighbour at √2 ≤ 1.5");
        assert!(cs.is_free((6, 4)), "distance 2 > 1.5");
        assert_eq!(cs.why_blocked(&m, (5, 5)), Some(Blocked::NearObstacle((4, 4))));
        assert_eq!(cs.why_blocked(&m, (0, 3)), Some(Blocked::NearBorder));
        assert_eq!(cs.why_blocked(&m, (4, 4)), Some(Blocked::Obstacle));
        assert_eq!(cs.why_blocked(&m, (9, 4)), Some(Blocked::OffMap));
    }

    #[test]
    fn narrow_gap_rejects_big_robot() {
        // A wall at x = 5 with a one-cell gap at y = 5.
        let mut m = GridMap::new(11, 11).expect("size");
        for y in 0..11 {
            if y != 5 {
                m.set_obstacle((5, y), true);
            }
        }
        assert!(CSpace::with_radius(&m, 0.0).is_free((5, 5)));
        assert!(!CSpace::with_radius(&m, 1.0).is_free((5, 5)));
    }

    #[test]
    fn blocking_updates_moves() {
        let m = GridMap::new(5, 5).expect("size");
        let mut cs = CSpace::new(&m);
        assert!(cs.step_ok((1, 1), (2, 2)));
        let newly = cs.block(&[(2, 1)]);
        assert_eq!(newly, vec![(2, 1)]);
        assert!(!cs.step_ok((1, 1), (2, 2)), "corner now cut");
        assert!(!cs.step_ok((1, 1), (2, 1)));
    }
}
