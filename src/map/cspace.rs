//! Configuration space by inflation, and the moves of the map's movement rule ([`Moves`]).

use super::{Cell, GridMap, Moves};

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

/// True when a cell off the map lies within `radius` of cell `(x, y)`: the nearest off-map cells
/// are the ones just past each edge.
fn near_border(x: usize, y: usize, w: usize, h: usize, radius: f64) -> bool {
    let nearest = (x + 1).min(y + 1).min(w - x).min(h - y);
    nearest as f64 <= radius.floor()
}

/// The configuration space: the cells where the robot centre may stand, and the feasible moves.
///
/// A cell is free when no obstacle cell and no cell outside the map lies within Euclidean distance
/// ≤ radius (in cells) of it. A move goes from a free cell to a free neighbour as the map's
/// movement rule allows ([`Moves`]): under the default [`Moves::Eight`] to one of the 8 neighbours,
/// a diagonal move also needing both orthogonal neighbours free (no corner cutting); under
/// [`Moves::EightCorner`] to any free 8-neighbour; under [`Moves::Four`] to the 4 orthogonal ones.
#[derive(Clone, Debug)]
pub struct CSpace {
    width: usize,
    height: usize,
    radius: f64,
    rule: Moves,
    free: Vec<bool>,
    moves: Vec<u8>,
}

/// The squared Euclidean distance from every cell to the nearest obstacle cell (`f64::INFINITY`
/// on a map without obstacles), row-major: the exact distance transform of Felzenszwalb and
/// Huttenlocher, two passes of lower parabola envelopes, O(cells) for any radius.
pub(crate) fn squared_distance_to_obstacles(obstacles: &[bool], w: usize, h: usize) -> Vec<f64> {
    let mut d: Vec<f64> = obstacles.iter().map(|&b| if b { 0.0 } else { f64::INFINITY }).collect();
    let n = w.max(h);
    let (mut f, mut out) = (vec![0.0; n], vec![0.0; n]);
    let (mut v, mut z) = (vec![0usize; n], vec![0.0f64; n + 1]);
    let mut pass = |d: &mut Vec<f64>, len: usize, lines: usize, at: &dyn Fn(usize, usize) -> usize| {
        for line in 0..lines {
            for (q, fq) in f.iter_mut().enumerate().take(len) {
                *fq = d[at(line, q)];
            }
            envelope(&f[..len], &mut out[..len], &mut v, &mut z);
            for (q, &o) in out.iter().enumerate().take(len) {
                d[at(line, q)] = o;
            }
        }
    };
    pass(&mut d, h, w, &|x, y| y * w + x);
    pass(&mut d, w, h, &|y, x| y * w + x);
    d
}

/// One-dimensional squared distance transform of `f` into `out` (`v`, `z` are scratch).
fn envelope(f: &[f64], out: &mut [f64], v: &mut [usize], z: &mut [f64]) {
    let n = f.len();
    let Some(first) = f.iter().position(|x| x.is_finite()) else {
        out.fill(f64::INFINITY);
        return;
    };
    let mut k = 0usize;
    v[0] = first;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    for q in first + 1..n {
        if !f[q].is_finite() {
            continue;
        }
        let qf = q as f64;
        let cut = |p: usize| ((f[q] + qf * qf) - (f[p] + (p as f64) * (p as f64))) / (2.0 * (qf - p as f64));
        let mut s = cut(v[k]);
        // z[0] is −∞, so this stops at k = 0 at the latest.
        while s <= z[k] {
            k -= 1;
            s = cut(v[k]);
        }
        k += 1;
        v[k] = q;
        z[k] = s;
        z[k + 1] = f64::INFINITY;
    }
    let mut k = 0usize;
    for (q, o) in out.iter_mut().enumerate() {
        let qf = q as f64;
        while z[k + 1] < qf {
            k += 1;
        }
        let p = v[k] as f64;
        *o = (qf - p) * (qf - p) + f[v[k]];
    }
}

/// Why [`CSpace::route_length`] refuses a route.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum RouteStepError {
    /// The route has no cell.
    #[error("empty route")]
    Empty,
    /// Its first cell is not free in the C-space.
    #[error("route starts on blocked cell {0:?}")]
    BlockedStart(Cell),
    /// A step is not a move of the movement rule through free cells.
    #[error("illegal step {0:?} -> {1:?}")]
    IllegalStep(Cell, Cell),
}

impl CSpace {
    /// Inflates the map's obstacles (and its border) by the map's robot radius; the moves follow
    /// the map's movement rule.
    pub fn new(map: &GridMap) -> Self {
        Self::with_radius(map, map.robot_radius())
    }

    /// Inflates the map's obstacles (and its border) by `radius` cells; the moves follow the map's
    /// movement rule ([`GridMap::moves`]).
    ///
    /// A cell is blocked when an obstacle lies within the radius (from the exact distance
    /// transform, so the cost is O(cells) whatever the radius) or an off-map cell does. A
    /// non-finite or negative radius counts as 0.
    pub fn with_radius(map: &GridMap, radius: f64) -> Self {
        let (w, h) = (map.width(), map.height());
        let radius = if radius.is_finite() { radius.max(0.0) } else { 0.0 };
        let mut free: Vec<bool> = map.obstacles().iter().map(|&b| !b).collect();
        if radius > 0.0 {
            let r2 = radius * radius + 1e-9;
            let d2 = squared_distance_to_obstacles(map.obstacles(), w, h);
            for (i, f) in free.iter_mut().enumerate() {
                let (x, y) = (i % w, i / w);
                if d2[i] <= r2 || near_border(x, y, w, h, radius) {
                    *f = false;
                }
            }
        }
        let mut cs = Self { width: w, height: h, radius, rule: map.moves(), free, moves: vec![0; w * h] };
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
                && self.rule.admits(dx, dy, || self.is_free((x + dx, y)) && self.is_free((x, y + dy)));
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
    /// The movement rule the moves follow.
    pub fn rule(&self) -> Moves {
        self.rule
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
        let mut nearest: Option<(i64, Cell)> = None;
        for (n, d2) in self.disc_on_map(c) {
            if map.is_obstacle(n) && nearest.is_none_or(|(b, _)| d2 < b) {
                nearest = Some((d2, n));
            }
        }
        match nearest {
            Some((_, n)) => Some(Blocked::NearObstacle(n)),
            None => Some(Blocked::NearBorder),
        }
    }

    /// The on-map cells within the radius of `c`, row by row, with their squared distance to `c`:
    /// at most the map's cells, however large the radius.
    fn disc_on_map(&self, c: Cell) -> impl Iterator<Item = (Cell, i64)> + '_ {
        let k = self.radius.floor().min((self.width.max(self.height)) as f64) as i64;
        let r2 = self.radius * self.radius + 1e-9;
        let (cx, cy) = (i64::from(c.0), i64::from(c.1));
        let (x0, x1) = ((cx - k).max(0), (cx + k).min(self.width as i64 - 1));
        let (y0, y1) = ((cy - k).max(0), (cy + k).min(self.height as i64 - 1));
        (y0..=y1).flat_map(move |y| (x0..=x1).map(move |x| (x, y))).filter_map(move |(x, y)| {
            let d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
            ((d2 as f64) <= r2).then_some(((x as i32, y as i32), d2))
        })
    }

    /// Validates a route: non-empty, every step a feasible move. Returns its length.
    ///
    /// # Errors
    /// A [`RouteStepError`] naming the first bad cell or step.
    pub fn route_length(&self, route: &[Cell]) -> Result<f64, RouteStepError> {
        let first = *route.first().ok_or(RouteStepError::Empty)?;
        if !self.is_free(first) {
            return Err(RouteStepError::BlockedStart(first));
        }
        for w in route.windows(2) {
            if !self.step_ok(w[0], w[1]) {
                return Err(RouteStepError::IllegalStep(w[0], w[1]));
            }
        }
        Ok(super::route_length(route))
    }

    /// Marks cells as blocked after new obstacle cells appear (inflating them by the radius) and
    /// updates the move masks around them. Returns the cells that became blocked.
    pub fn block(&mut self, obstacles: &[Cell]) -> Vec<Cell> {
        let mut newly = Vec::new();
        for &o in obstacles {
            let cells: Vec<Cell> = self.disc_on_map(o).map(|(c, _)| c).filter(|&c| self.is_free(c)).collect();
            for c in cells {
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
    fn each_rule_has_its_moves() {
        // (1, 0) and (0, 1) blocked: the diagonal (0, 0) → (1, 1) passes between them.
        let mut m = GridMap::new(3, 3).expect("size");
        m.set_obstacle((1, 0), true);
        m.set_obstacle((0, 1), true);
        let cs = |rule| CSpace::new(&m.clone().with_moves(rule));
        let (eight, corner, four) = (cs(Moves::Eight), cs(Moves::EightCorner), cs(Moves::Four));
        assert_eq!(eight.rule(), Moves::Eight);
        assert!(!eight.step_ok((0, 0), (1, 1)));
        assert!(corner.step_ok((0, 0), (1, 1)) && corner.step_ok((1, 1), (0, 0)));
        assert!(!four.step_ok((0, 0), (1, 1)));
        assert!(!corner.step_ok((0, 0), (1, 0)), "the target cell must be free");
        // 4-connected: never a diagonal bit.
        let open = CSpace::new(&GridMap::new(4, 4).expect("size").with_moves(Moves::Four));
        assert!(open.move_masks().iter().all(|&b| b & 0b1010_1010 == 0));
        assert_eq!(open.moves(open.width() + 1), 0b0101_0101);
        // Blocking keeps the rule.
        let mut c = CSpace::new(&GridMap::new(5, 5).expect("size").with_moves(Moves::EightCorner));
        c.block(&[(2, 1)]);
        assert!(c.step_ok((1, 1), (2, 2)), "corner cutting past a new obstacle");
        assert!(!c.step_ok((1, 1), (2, 1)));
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
    fn huge_radius_blocks_everything_without_looping() {
        let mut m = GridMap::new(50, 50).expect("size");
        m.set_obstacle((10, 10), true);
        for r in [1e6, 1e300, f64::MAX] {
            let mut cs = CSpace::with_radius(&m, r);
            assert!(cs.free_mask().iter().all(|f| !f), "radius {r}");
            assert_eq!(cs.why_blocked(&m, (20, 20)), Some(Blocked::NearObstacle((10, 10))));
            assert!(cs.block(&[(30, 30)]).is_empty());
        }
        let cs = CSpace::with_radius(&m, f64::NAN);
        assert_eq!(cs.radius(), 0.0);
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
