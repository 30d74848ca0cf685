//! Start and target cells the robot can stand on: the nearest free C-space cell to a given one, and
//! moving a blocked start or target there (a format's default corner on a maze, say).

use std::collections::VecDeque;
use std::fmt;

use super::{CSpace, Cell, GridMap};

/// The free cell of `cs` nearest to `from` in 4-connected grid steps, other than `avoid`.
///
/// - `cs`: the configuration space whose free cells count.
/// - `from`: where to search from; a cell outside the grid is clamped onto its border first.
/// - `avoid`: a cell not to return (the other endpoint, so start and target stay apart).
///
/// Returns `None` when no free cell other than `avoid` exists.
///
/// ```
/// use acotc::map::{CSpace, GridMap, nearest_free};
/// let mut map = GridMap::new(5, 5).unwrap();
/// map.set_robot_radius(0.0).unwrap();
/// map.set_obstacle((2, 2), true);
/// let cs = CSpace::new(&map);
/// let c = nearest_free(&cs, (2, 2), None).unwrap();
/// assert_eq!((c.0 - 2).abs() + (c.1 - 2).abs(), 1);
/// ```
pub fn nearest_free(cs: &CSpace, from: Cell, avoid: Option<Cell>) -> Option<Cell> {
    let (w, h) = (cs.width() as i32, cs.height() as i32);
    if w == 0 || h == 0 {
        return None;
    }
    let index = |c: Cell| c.1 as usize * cs.width() + c.0 as usize;
    let mut seen = vec![false; cs.width() * cs.height()];
    let mut queue = VecDeque::new();
    let from = (from.0.clamp(0, w - 1), from.1.clamp(0, h - 1));
    seen[index(from)] = true;
    queue.push_back(from);
    while let Some(c) = queue.pop_front() {
        if cs.is_free(c) && Some(c) != avoid {
            return Some(c);
        }
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            let n = (c.0 + dx, c.1 + dy);
            if n.0 >= 0 && n.1 >= 0 && n.0 < w && n.1 < h && !seen[index(n)] {
                seen[index(n)] = true;
                queue.push_back(n);
            }
        }
    }
    None
}

/// Which end of the route.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Endpoint {
    /// The start cell.
    Start,
    /// The target cell.
    Target,
}

impl fmt::Display for Endpoint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Endpoint::Start => "start",
            Endpoint::Target => "target",
        })
    }
}

/// An endpoint moved off a blocked cell by [`fix_endpoints`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EndpointMove {
    /// Start or target.
    pub which: Endpoint,
    /// The blocked cell it was on.
    pub from: Cell,
    /// The free cell it is on now.
    pub to: Cell,
}

impl fmt::Display for EndpointMove {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} moved from ({}, {}) to ({}, {})", self.which, self.from.0, self.from.1, self.to.0, self.to.1)
    }
}

/// Moves a start or target the robot cannot stand on (in the map's own C-space) to the nearest cell
/// it can, never onto the other endpoint; returns what moved (empty when both were usable).
///
/// An endpoint stays where it is when the map has no other free cell at all.
///
/// - `map`: the map whose start and target are checked and, where blocked, changed.
pub fn fix_endpoints(map: &mut GridMap) -> Vec<EndpointMove> {
    let cs = CSpace::new(map);
    let mut moves = Vec::new();
    let start = map.start();
    if !cs.is_free(start)
        && let Some(to) = nearest_free(&cs, start, Some(map.target()))
    {
        map.set_start(to);
        moves.push(EndpointMove { which: Endpoint::Start, from: start, to });
    }
    let target = map.target();
    if !cs.is_free(target)
        && let Some(to) = nearest_free(&cs, target, Some(map.start()))
    {
        map.set_target(to);
        moves.push(EndpointMove { which: Endpoint::Target, from: target, to });
    }
    moves
}

#[cfg(test)]
mod tests {
    use super::*;

    fn open(w: usize, h: usize) -> GridMap {
        let mut m = GridMap::new(w, h).unwrap();
        m.set_robot_radius(0.0).unwrap();
        m
    }

    #[test]
    fn a_free_cell_is_its_own_nearest() {
        let m = open(6, 4);
        assert_eq!(nearest_free(&CSpace::new(&m), (3, 2), None), Some((3, 2)));
    }

    #[test]
    fn the_nearest_is_counted_in_grid_steps_and_skips_avoid() {
        let mut m = open(7, 2);
        for x in 0..=4 {
            m.set_obstacle((x, 0), true);
            m.set_obstacle((x, 1), true);
        }
        let cs = CSpace::new(&m);
        assert_eq!(nearest_free(&cs, (1, 0), None), Some((5, 0)));
        let next = nearest_free(&cs, (1, 0), Some((5, 0))).unwrap();
        assert!(next == (6, 0) || next == (5, 1), "{next:?} is not five steps away");
    }

    #[test]
    fn outside_cells_are_clamped_and_a_full_map_has_none() {
        let m = open(4, 4);
        assert_eq!(nearest_free(&CSpace::new(&m), (-5, 99), None), Some((0, 3)));
        let mut full = open(3, 3);
        for i in 0..full.len() {
            let c = full.cell(i);
            full.set_obstacle(c, true);
        }
        assert_eq!(nearest_free(&CSpace::new(&full), (1, 1), None), None);
    }

    #[test]
    fn blocked_endpoints_move_and_usable_ones_stay() {
        let mut m = open(10, 10);
        m.set_start((0, 0));
        m.set_target((9, 9));
        assert!(fix_endpoints(&mut m).is_empty());
        m.set_obstacle((0, 0), true);
        m.set_obstacle((9, 9), true);
        let moves = fix_endpoints(&mut m);
        assert_eq!(moves.len(), 2);
        assert_eq!(moves[0].which, Endpoint::Start);
        assert_eq!(moves[0].from, (0, 0));
        assert_eq!(moves[1].which, Endpoint::Target);
        let cs = CSpace::new(&m);
        assert!(cs.is_free(m.start()) && cs.is_free(m.target()));
        assert_ne!(m.start(), m.target());
        assert_eq!(moves[0].to, m.start());
        assert_eq!(moves[0].to_string(), format!("start moved from (0, 0) to ({}, {})", m.start().0, m.start().1));
    }

    #[test]
    fn the_robot_radius_counts() {
        let mut m = GridMap::new(20, 20).unwrap();
        m.set_robot_radius(2.0).unwrap();
        m.set_start((0, 0));
        m.set_target((19, 19));
        fix_endpoints(&mut m);
        let cs = CSpace::new(&m);
        assert!(cs.is_free(m.start()), "{:?}", m.start());
        assert!(cs.is_free(m.target()), "{:?}", m.target());
    }

    #[test]
    fn a_map_with_one_free_cell_keeps_the_endpoints_apart() {
        let mut m = open(3, 2);
        for c in [(0, 0), (2, 0), (0, 1), (1, 1), (2, 1)] {
            m.set_obstacle(c, true);
        }
        m.set_start((0, 0));
        m.set_target((2, 0));
        let moves = fix_endpoints(&mut m);
        assert_eq!(moves.len(), 1);
        assert_eq!(m.start(), (1, 0));
        assert_eq!(m.target(), (2, 0), "the target cannot share the start's cell");
    }
}
