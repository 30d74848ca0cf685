//! The exact optimal route under the same moves and configuration space as the ant colony: the
//! map's movement rule ([`crate::map::Moves`]; by default 8-connected, straight step 1, diagonal
//! √2, no corner cutting), the robot inflated by its radius.
//!
//! A* from the [`pathfinding`] crate with the free-space distance of the rule as heuristic (the
//! octile distance for the 8-connected rules, with or without corner cutting; the Manhattan
//! distance for 4-connected moves), admissible and consistent under each. Costs are fixed-point
//! integers (`SCALE` units per cell) so that they are totally ordered; the reported length is
//! recomputed exactly from the route (straight steps + √2 · diagonal steps).

use pathfinding::prelude::{astar, bfs_reach};

use crate::map::{CSpace, Cell, DIRS, Moves, SQRT2};

pub(crate) const SCALE: f64 = 1_000_000_000.0;
pub(crate) const STRAIGHT: u64 = SCALE as u64;
pub(crate) const DIAGONAL: u64 = 1_414_213_562; // round(√2 · SCALE)

/// An optimal route and its length.
#[derive(Clone, Debug, PartialEq)]
pub struct Optimal {
    /// The route from start to target, both included.
    pub path: Vec<Cell>,
    /// Its length in cells.
    pub length: f64,
}

/// The octile distance between two cells: the free-space optimum under 8-connected moves (and a
/// lower bound of every route's length under any [`Moves`] rule).
pub fn octile(a: Cell, b: Cell) -> f64 {
    let (dx, dy) = ((a.0 - b.0).unsigned_abs(), (a.1 - b.1).unsigned_abs());
    let (lo, hi) = (dx.min(dy), dx.max(dy));
    f64::from(hi - lo) + SQRT2 * f64::from(lo)
}

/// The free-space distance under `rule` in fixed point: octile for 8-connected moves, Manhattan
/// for 4-connected ones.
fn heuristic_fixed(rule: Moves, a: Cell, b: Cell) -> u64 {
    let (dx, dy) = ((a.0 - b.0).unsigned_abs(), (a.1 - b.1).unsigned_abs());
    if !rule.diagonal() {
        return (u64::from(dx) + u64::from(dy)) * STRAIGHT;
    }
    let (lo, hi) = (u64::from(dx.min(dy)), u64::from(dx.max(dy)));
    (hi - lo) * STRAIGHT + lo * DIAGONAL
}

fn successors(cs: &CSpace, c: Cell) -> impl Iterator<Item = (Cell, u64)> + '_ {
    let m = cs.moves(c.1 as usize * cs.width() + c.0 as usize);
    DIRS.iter()
        .enumerate()
        .filter(move |(d, _)| m & (1 << d) != 0)
        .map(move |(d, &(dx, dy))| ((c.0 + dx, c.1 + dy), if d % 2 == 1 { DIAGONAL } else { STRAIGHT }))
}

/// The length of a route of 8-neighbour steps (not checked for feasibility): the one
/// definition, [`crate::map::route_length`].
pub use crate::map::route_length as path_length;

/// The optimal route from `start` to `target` in the configuration space, or `None` when the
/// target cannot be reached (or either end is blocked).
///
/// - `cs`: the configuration space (the map inflated by the robot radius).
/// - `start`, `target`: the two ends.
///
/// ```
/// use acotc::{baseline, map::{CSpace, GridMap}};
/// let map = GridMap::new(50, 50).unwrap();
/// let best = baseline::optimal(&CSpace::new(&map), (2, 2), (48, 48)).unwrap();
/// assert!((best.length - 46.0 * std::f64::consts::SQRT_2).abs() < 1e-9);
/// ```
pub fn optimal(cs: &CSpace, start: Cell, target: Cell) -> Option<Optimal> {
    if !cs.is_free(start) || !cs.is_free(target) {
        return None;
    }
    let rule = cs.rule();
    let (path, _) = astar(&start, |&c| successors(cs, c), |&c| heuristic_fixed(rule, c, target), |&c| c == target)?;
    let length = path_length(&path);
    Some(Optimal { path, length })
}

/// The route of least clearance-weighted length from `start` to `target` (the cost the colony
/// minimises with `Params::clearance` = `weight`): every step of length `l` from `a` to `b` costs
/// `l · (1 + weight · (p(a) + p(b)) / 2)`, `p` the [`crate::map::ClearanceLayer::penalty`]. A*
/// with the rule's free-space distance (a lower bound, the penalty is never negative), fixed-point
/// costs;
/// `length` is the route's plain length. Weight 0 is [`optimal`]. `None` as for [`optimal`].
pub fn optimal_with_clearance(
    cs: &CSpace,
    layer: &crate::map::ClearanceLayer,
    weight: f64,
    start: Cell,
    target: Cell,
) -> Option<Optimal> {
    if weight <= 0.0 || !weight.is_finite() {
        return optimal(cs, start, target);
    }
    if !cs.is_free(start) || !cs.is_free(target) {
        return None;
    }
    let step = |a: Cell, b: Cell, base: u64| -> u64 {
        let f = 1.0 + weight * 0.5 * (layer.penalty(a) + layer.penalty(b));
        (base as f64 * f).round() as u64
    };
    let rule = cs.rule();
    let (path, _) = astar(
        &start,
        |&c| successors(cs, c).map(move |(n, base)| (n, step(c, n, base))),
        |&c| heuristic_fixed(rule, c, target),
        |&c| c == target,
    )?;
    let length = path_length(&path);
    Some(Optimal { path, length })
}

/// The cells reachable from `start` in the configuration space (a flood fill), row-major.
pub fn reachable(cs: &CSpace, start: Cell) -> Vec<bool> {
    let mut seen = vec![false; cs.width() * cs.height()];
    if cs.is_free(start) {
        for c in bfs_reach(start, |&c| successors(cs, c).map(|(n, _)| n)) {
            seen[c.1 as usize * cs.width() + c.0 as usize] = true;
        }
    }
    seen
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::GridMap;

    #[test]
    fn free_space_is_octile() {
        let m = GridMap::new(20, 10).expect("size");
        let cs = CSpace::new(&m);
        let o = optimal(&cs, (1, 1), (15, 8)).expect("route");
        assert!((o.length - octile((1, 1), (15, 8))).abs() < 1e-12);
        assert_eq!(cs.route_length(&o.path).expect("valid"), o.length);
    }

    #[test]
    fn wall_means_no_route() {
        let mut m = GridMap::new(10, 10).expect("size");
        for y in 0..10 {
            m.set_obstacle((5, y), true);
        }
        let cs = CSpace::new(&m);
        assert!(optimal(&cs, (1, 1), (8, 8)).is_none());
        let r = reachable(&cs, (1, 1));
        assert!(r[m.index((4, 9))] && !r[m.index((6, 0))]);
    }

    #[test]
    fn each_rule_has_its_free_space_optimum() {
        for rule in Moves::ALL {
            let m = GridMap::new(20, 10).expect("size").with_moves(rule);
            let cs = CSpace::new(&m);
            let o = optimal(&cs, (1, 1), (15, 8)).expect("route");
            assert!((o.length - rule.free_distance((1, 1), (15, 8))).abs() < 1e-12, "{rule}: {}", o.length);
            assert_eq!(cs.route_length(&o.path).expect("valid"), o.length);
        }
    }

    #[test]
    fn corner_cutting_is_forbidden() {
        // Two obstacles touching diagonally: the diagonal gap between them is closed.
        let mut m = GridMap::new(2, 2).expect("size");
        m.set_obstacle((1, 0), true);
        m.set_obstacle((0, 1), true);
        assert!(optimal(&CSpace::new(&m), (0, 0), (1, 1)).is_none());
        let o = optimal(&CSpace::new(&m.clone().with_moves(Moves::EightCorner)), (0, 0), (1, 1)).expect("cut");
        assert_eq!(o.path, vec![(0, 0), (1, 1)]);
        assert!(optimal(&CSpace::new(&m.with_moves(Moves::Four)), (0, 0), (1, 1)).is_none());
    }
}
