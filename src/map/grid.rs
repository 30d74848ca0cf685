//! The grid map: obstacles, start, target, scale and robot size.

use serde::{Deserialize, Serialize};

use super::{MapError, Moves};

/// A cell `(x, y)`: `x` is the column, `y` the row, both 0-based, `(0, 0)` the top-left cell.
pub type Cell = (i32, i32);

/// Smallest supported side of a map, in cells.
pub const MIN_SIDE: usize = 2;
/// Largest supported side of a map, in cells.
pub const MAX_SIDE: usize = 8192;
/// Default side of a new map (the paper's 50 × 50 workspace).
pub const DEFAULT_SIDE: usize = 50;
/// Default cell size: the paper's 50 × 50 cells over 2 m × 2 m.
pub const DEFAULT_CELL_CM: f64 = 4.0;
/// Smallest supported cell size, cm (0.1 mm).
pub const MIN_CELL_CM: f64 = 0.01;
/// Largest supported cell size, cm (100 m).
pub const MAX_CELL_CM: f64 = 10_000.0;

/// A W × H occupancy grid with a start, a target, a cell size, a robot radius and a movement rule.
///
/// The robot radius is measured in cells; `0` is the point robot. Which cells the robot centre may
/// occupy, and which steps between them are moves ([`Moves`]), is the configuration space, see
/// [`crate::map::CSpace`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GridMap {
    name: String,
    width: usize,
    height: usize,
    obstacles: Vec<bool>,
    start: Cell,
    target: Cell,
    cell_size_cm: f64,
    robot_radius: f64,
    #[serde(default)]
    moves: Moves,
}

impl GridMap {
    /// An obstacle-free map of `width` × `height` cells with the paper's defaults for everything
    /// else: start (2, 2) and target (W−2, H−2) when the map is large enough (the paper's (2, 2) and
    /// (48, 48) on 50 × 50), otherwise the two opposite corners; 4 cm cells; point robot; 8-connected
    /// moves without corner cutting ([`Moves::Eight`]).
    ///
    /// # Errors
    /// [`MapError::Size`] when a side is outside [`MIN_SIDE`]..=[`MAX_SIDE`].
    pub fn new(width: usize, height: usize) -> Result<Self, MapError> {
        check_size(width, height)?;
        let (start, target) = default_endpoints(width, height);
        Ok(Self {
            name: String::from("untitled"),
            width,
            height,
            obstacles: vec![false; width * height],
            start,
            target,
            cell_size_cm: DEFAULT_CELL_CM,
            robot_radius: 0.0,
            moves: Moves::default(),
        })
    }

    /// A map from a row-major obstacle mask (`true` = obstacle).
    ///
    /// # Errors
    /// [`MapError::Size`] for a bad size, [`MapError::Invalid`] when the mask length is not W × H.
    pub fn from_obstacles(width: usize, height: usize, obstacles: Vec<bool>) -> Result<Self, MapError> {
        let mut map = Self::new(width, height)?;
        if obstacles.len() != width * height {
            return Err(MapError::Invalid(format!(
                "obstacle mask has {} cells, expected {width} × {height} = {}",
                obstacles.len(),
                width * height
            )));
        }
        map.obstacles = obstacles;
        Ok(map)
    }

    /// The map's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Sets the map's name.
    pub fn set_name(&mut self, name: impl Into<String>) {
        self.name = name.into();
    }
    /// Width in cells.
    pub fn width(&self) -> usize {
        self.width
    }
    /// Height in cells.
    pub fn height(&self) -> usize {
        self.height
    }
    /// Number of cells, W × H.
    pub fn len(&self) -> usize {
        self.obstacles.len()
    }
    /// Always false: a map has at least 2 × 2 cells.
    pub fn is_empty(&self) -> bool {
        self.obstacles.is_empty()
    }
    /// The start cell.
    pub fn start(&self) -> Cell {
        self.start
    }
    /// The target cell.
    pub fn target(&self) -> Cell {
        self.target
    }
    /// Sets the start cell (not checked against obstacles: planning does that, with a clear error).
    pub fn set_start(&mut self, c: Cell) {
        self.start = c;
    }
    /// Sets the target cell.
    pub fn set_target(&mut self, c: Cell) {
        self.target = c;
    }
    /// Cell size in cm.
    pub fn cell_size_cm(&self) -> f64 {
        self.cell_size_cm
    }
    /// Sets the cell size in cm.
    ///
    /// # Errors
    /// [`MapError::Invalid`] unless the size lies in [`MIN_CELL_CM`]..=[`MAX_CELL_CM`].
    pub fn set_cell_size_cm(&mut self, cm: f64) -> Result<(), MapError> {
        if !(MIN_CELL_CM..=MAX_CELL_CM).contains(&cm) {
            return Err(MapError::Invalid(format!(
                "cell size {cm} cm is outside the supported {MIN_CELL_CM}..={MAX_CELL_CM} cm"
            )));
        }
        self.cell_size_cm = cm;
        Ok(())
    }
    /// Robot radius in cells (0 = point robot).
    pub fn robot_radius(&self) -> f64 {
        self.robot_radius
    }
    /// The largest robot radius this map accepts, in cells: half its diagonal. A robot that
    /// large (or half the shorter side, already) has no cell to stand on, so planning then says
    /// "no route" with the reason; anything larger is rejected as bad input.
    pub fn max_robot_radius(&self) -> f64 {
        max_robot_radius(self.width, self.height)
    }

    /// Sets the robot radius in cells.
    ///
    /// # Errors
    /// [`MapError::Invalid`] unless the radius lies in `0..=`[`GridMap::max_robot_radius`].
    pub fn set_robot_radius(&mut self, r: f64) -> Result<(), MapError> {
        let max = self.max_robot_radius();
        if !(0.0..=max).contains(&r) {
            return Err(MapError::Invalid(format!(
                "robot radius {r} cells is outside 0..={max:.1} (half the diagonal of this {} × {} map)",
                self.width, self.height
            )));
        }
        self.robot_radius = r;
        Ok(())
    }

    /// The movement rule.
    pub fn moves(&self) -> Moves {
        self.moves
    }

    /// Sets the movement rule.
    pub fn set_moves(&mut self, moves: Moves) {
        self.moves = moves;
    }

    /// The map with movement rule `moves` (a builder form of [`GridMap::set_moves`]).
    #[must_use]
    pub fn with_moves(mut self, moves: Moves) -> Self {
        self.moves = moves;
        self
    }

    /// Checks that `c` lies on the map; `what` names it in the message ("start", "--target").
    ///
    /// # Errors
    /// [`MapError::Invalid`] naming the cell and the accepted ranges.
    pub fn check_on_map(&self, what: &str, c: Cell) -> Result<(), MapError> {
        if self.contains(c) {
            return Ok(());
        }
        Err(MapError::Invalid(format!(
            "{what} ({},{}) is off the map: x must lie in 0..={}, y in 0..={}",
            c.0,
            c.1,
            self.width - 1,
            self.height - 1
        )))
    }
    /// True when `c` lies on the map.
    pub fn contains(&self, c: Cell) -> bool {
        c.0 >= 0 && c.1 >= 0 && (c.0 as usize) < self.width && (c.1 as usize) < self.height
    }
    /// Row-major index of an on-map cell.
    pub fn index(&self, c: Cell) -> usize {
        c.1 as usize * self.width + c.0 as usize
    }
    /// The cell at a row-major index.
    pub fn cell(&self, i: usize) -> Cell {
        ((i % self.width) as i32, (i / self.width) as i32)
    }
    /// True when `c` is an obstacle; cells off the map count as obstacles.
    pub fn is_obstacle(&self, c: Cell) -> bool {
        !self.contains(c) || self.obstacles[self.index(c)]
    }
    /// Marks or clears an obstacle; cells off the map are ignored.
    pub fn set_obstacle(&mut self, c: Cell, blocked: bool) {
        if self.contains(c) {
            let i = self.index(c);
            self.obstacles[i] = blocked;
        }
    }
    /// The row-major obstacle mask.
    pub fn obstacles(&self) -> &[bool] {
        &self.obstacles
    }
    /// Number of obstacle cells.
    pub fn obstacle_count(&self) -> usize {
        self.obstacles.iter().filter(|&&b| b).count()
    }
    /// Removes every obstacle.
    pub fn clear(&mut self) {
        self.obstacles.fill(false);
    }

    /// Replaces the obstacles by random ones: each cell is an obstacle with probability
    /// `density`, except the start and the target. The same seed gives the same map.
    pub fn randomize(&mut self, density: f64, seed: u64) {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        let (start, target) = (self.start, self.target);
        for i in 0..self.obstacles.len() {
            let c = self.cell(i);
            let u: f64 = rng.random();
            self.obstacles[i] = u < density && c != start && c != target;
        }
    }
}

/// Half the diagonal of a `width` × `height` map, in cells: the largest robot radius it accepts.
pub fn max_robot_radius(width: usize, height: usize) -> f64 {
    (width as f64).hypot(height as f64) / 2.0
}

/// The paper's start and target for a map of this size.
pub fn default_endpoints(width: usize, height: usize) -> (Cell, Cell) {
    if width >= 5 && height >= 5 {
        ((2, 2), (width as i32 - 2, height as i32 - 2))
    } else {
        ((0, 0), (width as i32 - 1, height as i32 - 1))
    }
}

pub(crate) fn check_size(width: usize, height: usize) -> Result<(), MapError> {
    let ok = |s: usize| (MIN_SIDE..=MAX_SIDE).contains(&s);
    if ok(width) && ok(height) { Ok(()) } else { Err(MapError::Size { width, height }) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_map_is_the_papers() {
        let m = GridMap::new(50, 50).expect("valid size");
        assert_eq!((m.start(), m.target()), ((2, 2), (48, 48)));
        assert_eq!(m.cell_size_cm(), 4.0);
        assert_eq!(m.obstacle_count(), 0);
    }

    #[test]
    fn off_map_is_obstacle_and_index_round_trips() {
        let mut m = GridMap::new(7, 3).expect("valid size");
        assert!(m.is_obstacle((-1, 0)) && m.is_obstacle((7, 0)) && m.is_obstacle((0, 3)));
        m.set_obstacle((6, 2), true);
        assert!(m.is_obstacle((6, 2)));
        for i in 0..m.len() {
            assert_eq!(m.index(m.cell(i)), i);
        }
    }

    #[test]
    fn random_maps_repeat_by_seed_and_keep_the_ends_free() {
        let mut a = GridMap::new(40, 30).expect("size");
        let mut b = a.clone();
        a.randomize(0.3, 7);
        b.randomize(0.3, 7);
        assert_eq!(a, b);
        assert!(!a.is_obstacle(a.start()) && !a.is_obstacle(a.target()));
        let share = a.obstacle_count() as f64 / a.len() as f64;
        assert!((0.25..0.35).contains(&share), "{share}");
        b.randomize(0.3, 8);
        assert_ne!(a, b);
    }

    #[test]
    fn sizes_are_checked() {
        assert!(GridMap::new(1, 5).is_err());
        assert!(GridMap::new(2, 2).is_ok());
        assert!(GridMap::new(1024, 1024).is_ok());
        assert!(GridMap::new(MAX_SIDE + 1, 2).is_err());
        assert!(GridMap::from_obstacles(3, 3, vec![false; 8]).is_err());
    }

    #[test]
    fn fields_are_bounded() {
        let mut m = GridMap::new(30, 40).expect("size");
        assert_eq!(m.max_robot_radius(), 25.0);
        for bad in [f64::NAN, f64::INFINITY, -0.5, 25.01, 1e6] {
            let e = m.set_robot_radius(bad).expect_err("rejected").to_string();
            assert!(e.contains("0..=25.0"), "{e}");
        }
        assert!(m.set_robot_radius(25.0).is_ok());
        for bad in [0.0, -1.0, f64::NAN, 1e300, 0.001] {
            assert!(m.set_cell_size_cm(bad).is_err(), "{bad}");
        }
        let e = m.check_on_map("--start", (30, 0)).expect_err("off").to_string();
        assert_eq!(e, "--start (30,0) is off the map: x must lie in 0..=29, y in 0..=39");
        assert!(m.check_on_map("start", (29, 39)).is_ok());
    }
}
