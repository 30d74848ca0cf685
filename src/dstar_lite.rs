//! D* Lite: incremental replanning for a robot that discovers obstacles as it drives (Mode II),
//! on exactly the grid of the colony and of the exact A* ([`crate::baseline::optimal`]).
//!
//! The algorithm is the optimised D* Lite of S. Koenig and M. Likhachev, "D* Lite", AAAI 2002
//! (Fig. 4 of the paper): an LPA*-style search from the goal towards the robot, so that the
//! distances to the goal (`g`, and the one-step look-ahead `rhs`) stay valid as the robot moves,
//! and a change of a few edge costs only repairs the part of the search it affects. The priority
//! of a vertex `s` is the integer pair `[min(g, rhs) + h(s_start, s) + k_m, min(g, rhs)]`; the key
//! modifier `k_m` grows by `h(s_old, s_new)` whenever the robot moves ([`DStarLite::move_to`]),
//! which keeps every key still in the queue a lower bound, so the queue is never re-sorted.
//!
//! Complexity: the first [`DStarLite::compute`] is an A* from the goal (O(n log n) for the n cells
//! it expands, each with at most 8 neighbours); a replan after a change costs O(k log k) for the k
//! vertices whose distance to the goal changed, or that lie inside the repaired region's key bound
//! — typically far fewer than a fresh search expands ([`DStarLite::expansions`] counts them).
//! Memory is O(cells): `g`, `rhs`, the queued key and a copy of the move masks per cell. The
//! queue is a [`BinaryHeap`] with lazy deletion (an entry whose key is no longer the vertex's
//! queued key is skipped when it reaches the top).
//!
//! Grid semantics: the vertices are the cells of a [`CSpace`] (the robot inflated by its radius),
//! index `y · width + x`; an edge `s → s + DIRS[d]` exists when bit `d` of [`CSpace::moves`] is set
//! (the map's [`crate::map::Moves`] rule: 8-connected without corner cutting, with it, or
//! 4-connected) and costs 1 (straight) or √2 (diagonal) in the same fixed-point units as the
//! exact A* (`baseline::STRAIGHT`, `baseline::DIAGONAL`), so route costs are totally ordered and
//! equal A*'s exactly. The heuristic is the rule's free-space distance (octile, or Manhattan for
//! 4-connected moves) in those units: consistent. After [`CSpace::block`] (or any other change of
//! the C-space, cells becoming free again included) [`DStarLite::update`] re-reads the move masks
//! of the 3 × 3 neighbourhood of every changed cell — the only masks a cell's freedom enters, the
//! diagonals passing beside it included — and repairs `rhs` of every vertex whose outgoing edges
//! changed.
//!
//! Checked by the unit tests below and by `tests/dstar_lite.rs`: after every change (blocked
//! cells, freed cells, robot moves) the route is a valid route of the C-space and its fixed-point
//! cost equals that of [`crate::baseline::optimal`] on the same C-space, on the shipped maps and
//! in a proptest over random maps, every movement rule and robot radius 0 and 1; unreachable goals
//! give `None`; a small change expands fewer vertices than a fresh search.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use crate::baseline::{DIAGONAL, STRAIGHT};
use crate::map::{CSpace, Cell, DIRS, Moves};

/// The cost of no route (and the distance of a vertex not yet reached).
const INF: u64 = u64::MAX;

/// A priority: the integer pair `[min(g, rhs) + h + k_m, min(g, rhs)]`, compared lexically.
type Key = (u64, u64);

/// The rule's free-space distance from `a` to `b` in fixed point (octile for the 8-connected
/// rules, Manhattan for 4-connected moves): the heuristic, the same as the exact A*'s.
pub fn heuristic(rule: Moves, a: Cell, b: Cell) -> u64 {
    let (dx, dy) = (u64::from((a.0 - b.0).unsigned_abs()), u64::from((a.1 - b.1).unsigned_abs()));
    if !rule.diagonal() {
        return (dx + dy) * STRAIGHT;
    }
    let (lo, hi) = (dx.min(dy), dx.max(dy));
    (hi - lo) * STRAIGHT + lo * DIAGONAL
}

/// The fixed-point cost of a route of 8-neighbour steps (not checked for feasibility): straight
/// steps cost `SCALE`, diagonal ones `round(√2 · SCALE)`, as in [`crate::baseline`]. Two routes
/// have the same cost exactly when they have the same numbers of straight and diagonal steps.
pub fn fixed_cost(route: &[Cell]) -> u64 {
    route.windows(2).map(|w| if w[0].0 != w[1].0 && w[0].1 != w[1].1 { DIAGONAL } else { STRAIGHT }).sum()
}

/// Cost of move `d` (an index into [`DIRS`]).
fn step_cost(d: usize) -> u64 {
    if d % 2 == 1 { DIAGONAL } else { STRAIGHT }
}

/// Vertices expanded (popped from the queue and made consistent or reset), cumulative and in the
/// last [`DStarLite::compute`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Expansions {
    /// Since [`DStarLite::new`].
    pub total: u64,
    /// In the last call of [`DStarLite::compute`].
    pub last: u64,
}

/// The D* Lite planner on one C-space: the search state from the goal, the robot's cell and a
/// copy of the move masks it has seen (so [`DStarLite::update`] can tell which edges changed).
#[derive(Clone, Debug)]
pub struct DStarLite {
    width: usize,
    height: usize,
    rule: Moves,
    masks: Vec<u8>,
    free: Vec<bool>,
    g: Vec<u64>,
    rhs: Vec<u64>,
    /// The key a vertex has in the queue, `None` when it is not queued (lazy deletion).
    queued: Vec<Option<Key>>,
    heap: BinaryHeap<Reverse<(u64, u64, u32)>>,
    start: Cell,
    goal: Cell,
    k_m: u64,
    expansions: Expansions,
}

impl DStarLite {
    /// A planner for the robot at `start` heading for `goal` in `cs`: the goal is queued (rhs 0),
    /// nothing is searched until [`DStarLite::compute`]. Cells off the map are allowed and give
    /// no route.
    pub fn new(cs: &CSpace, start: Cell, goal: Cell) -> Self {
        let (width, height) = (cs.width(), cs.height());
        let n = width * height;
        let mut me = Self {
            width,
            height,
            rule: cs.rule(),
            masks: cs.move_masks().to_vec(),
            free: cs.free_mask().to_vec(),
            g: vec![INF; n],
            rhs: vec![INF; n],
            queued: vec![None; n],
            heap: BinaryHeap::new(),
            start,
            goal,
            k_m: 0,
            expansions: Expansions::default(),
        };
        if let Some(t) = me.index(goal) {
            me.rhs[t] = 0;
            let k = (heuristic(me.rule, start, goal), 0);
            me.push(t, k);
        }
        me
    }

    /// The robot's cell (`s_start` of the paper).
    pub fn start(&self) -> Cell {
        self.start
    }

    /// The goal cell.
    pub fn goal(&self) -> Cell {
        self.goal
    }

    /// The key modifier `k_m`: the sum of the heuristic distances of the robot's moves.
    pub fn key_modifier(&self) -> u64 {
        self.k_m
    }

    /// The vertices expanded so far, and in the last [`DStarLite::compute`].
    pub fn expansions(&self) -> Expansions {
        self.expansions
    }

    /// The robot moved to `cell` (any cell, usually the next of [`DStarLite::path`]): `s_start`
    /// becomes `cell` and `k_m` grows by `h(s_start, cell)`. The paper adds the moves up lazily,
    /// `h(s_last, s_start)` when edge costs change; adding each move at once gives a `k_m` at least
    /// as large (triangle inequality), so the queued keys stay lower bounds after any sequence of
    /// moves, with or without a [`DStarLite::compute`] between them.
    pub fn move_to(&mut self, cell: Cell) {
        self.k_m = self.k_m.saturating_add(heuristic(self.rule, self.start, cell));
        self.start = cell;
    }

    /// The C-space changed near the cells `changed` (the cells [`CSpace::block`] returned, or cells
    /// that became free again): re-reads the freedom and the move masks of their 3 × 3
    /// neighbourhoods from `cs` and repairs `rhs` of every vertex whose outgoing edges changed.
    /// Returns the number of such vertices. Call [`DStarLite::compute`] afterwards.
    ///
    /// # Panics
    /// When `cs` has not the size of the C-space the planner was made for.
    pub fn update(&mut self, cs: &CSpace, changed: &[Cell]) -> usize {
        assert_eq!((cs.width(), cs.height()), (self.width, self.height), "the C-space changed size");
        let mut cells: Vec<usize> = Vec::with_capacity(changed.len() * 9);
        for &(x, y) in changed {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    cells.extend(self.index((x + dx, y + dy)));
                }
            }
        }
        cells.sort_unstable();
        cells.dedup();
        self.reread(cs, cells)
    }

    /// Like [`DStarLite::update`] but compares every cell's move mask with `cs`: O(cells), for a
    /// C-space changed anywhere (for instance rebuilt from an edited map).
    ///
    /// # Panics
    /// When `cs` has not the size of the C-space the planner was made for.
    pub fn update_all(&mut self, cs: &CSpace) -> usize {
        assert_eq!((cs.width(), cs.height()), (self.width, self.height), "the C-space changed size");
        self.reread(cs, 0..self.masks.len())
    }

    fn reread(&mut self, cs: &CSpace, cells: impl IntoIterator<Item = usize>) -> usize {
        let goal = self.index(self.goal);
        let mut changed = 0;
        for i in cells {
            self.free[i] = cs.free_mask()[i];
            let m = cs.moves(i);
            if m == self.masks[i] {
                continue;
            }
            self.masks[i] = m;
            changed += 1;
            // rhs(u) = min over the successors with the new costs: both branches of the paper's
            // edge update (cost decreased, or increased on the edge rhs(u) came from) in one.
            if Some(i) != goal {
                self.rhs[i] = self.best_successor(i).map_or(INF, |(_, c)| c);
            }
            self.update_vertex(i);
        }
        changed
    }

    /// ComputeShortestPath of Fig. 4: expands vertices until the robot's cell is consistent and
    /// no queued key is below its key. Returns the length of the shortest route from the robot's
    /// cell to the goal ([`DStarLite::path`]'s), `None` when there is none.
    pub fn compute(&mut self) -> Option<f64> {
        self.expansions.last = 0;
        let s = self.index(self.start)?;
        let t = self.index(self.goal)?;
        // A blocked end has no route; searching on would only raise every g to ∞ (the whole
        // component). Stopping here keeps the invariants (the queue holds every inconsistent
        // vertex), so a later call carries on where this one would have.
        if !self.free[t] || (s != t && self.masks[s] == 0) {
            return None;
        }
        while let Some((k_old, u)) = self.top() {
            if !(k_old < self.key(s) || self.rhs[s] > self.g[s]) {
                break;
            }
            self.heap.pop();
            self.queued[u] = None;
            let k_new = self.key(u);
            if k_old < k_new {
                self.push(u, k_new);
            } else if self.g[u] > self.rhs[u] {
                self.expansions.last += 1;
                self.g[u] = self.rhs[u];
                self.lower_predecessors(u);
            } else {
                self.expansions.last += 1;
                let g_old = self.g[u];
                self.g[u] = INF;
                self.raise_predecessors(u, g_old);
                self.update_vertex(u);
            }
        }
        self.expansions.total += self.expansions.last;
        self.path().map(|p| crate::map::route_length(&p))
    }

    /// The fixed-point cost of the current shortest route (`rhs(s_start)` after
    /// [`DStarLite::compute`]), `None` when there is none.
    pub fn cost(&self) -> Option<u64> {
        let s = self.index(self.start)?;
        let t = self.index(self.goal)?;
        if !self.free[s] || !self.free[t] {
            return None;
        }
        let c = if s == t { 0 } else { self.rhs[s] };
        (c != INF).then_some(c)
    }

    /// The current shortest route from the robot's cell to the goal, both included, following
    /// `argmin c(s, s') + g(s')` from the robot (valid after [`DStarLite::compute`]); `None` when
    /// the goal cannot be reached or either end is blocked, as for [`crate::baseline::optimal`].
    pub fn path(&self) -> Option<Vec<Cell>> {
        self.cost()?;
        let (mut s, t) = (self.index(self.start)?, self.index(self.goal)?);
        let mut route = vec![self.cell(s)];
        while s != t {
            let (next, c) = self.best_successor(s)?;
            if c == INF || route.len() > self.masks.len() {
                return None;
            }
            s = next;
            route.push(self.cell(s));
        }
        Some(route)
    }

    /// Rows 19–20'' of Fig. 4: `u` became consistent with a lower `g`; its predecessors may now
    /// reach the goal more cheaply through it.
    fn lower_predecessors(&mut self, u: usize) {
        let goal = self.index(self.goal);
        for (p, c) in self.predecessors(u).into_iter().flatten() {
            if Some(p) != goal {
                self.rhs[p] = self.rhs[p].min(c.saturating_add(self.g[u]));
            }
            self.update_vertex(p);
        }
    }

    /// Rows 26–31'' of Fig. 4: `g(u)` was raised from `g_old` to ∞; predecessors whose `rhs` came
    /// through `u` look for their best successor again.
    fn raise_predecessors(&mut self, u: usize, g_old: u64) {
        let goal = self.index(self.goal);
        for (p, c) in self.predecessors(u).into_iter().flatten() {
            if self.rhs[p] == c.saturating_add(g_old) && Some(p) != goal {
                self.rhs[p] = self.best_successor(p).map_or(INF, |(_, c)| c);
            }
            self.update_vertex(p);
        }
    }

    /// UpdateVertex of Fig. 4: queues an inconsistent vertex under its current key, dequeues a
    /// consistent one.
    fn update_vertex(&mut self, u: usize) {
        if self.g[u] != self.rhs[u] {
            let k = self.key(u);
            self.push(u, k);
        } else {
            self.queued[u] = None;
        }
    }

    fn push(&mut self, u: usize, k: Key) {
        if self.queued[u] != Some(k) {
            self.queued[u] = Some(k);
            self.heap.push(Reverse((k.0, k.1, u as u32)));
        }
    }

    /// The smallest queued key and its vertex, dropping stale heap entries on the way.
    fn top(&mut self) -> Option<(Key, usize)> {
        while let Some(&Reverse((k0, k1, u))) = self.heap.peek() {
            let u = u as usize;
            if self.queued[u] == Some((k0, k1)) {
                return Some(((k0, k1), u));
            }
            self.heap.pop();
        }
        None
    }

    fn key(&self, u: usize) -> Key {
        let m = self.g[u].min(self.rhs[u]);
        (m.saturating_add(heuristic(self.rule, self.start, self.cell(u))).saturating_add(self.k_m), m)
    }

    /// The successor `s'` of `u` with the least `c(u, s') + g(s')`, and that sum (∞ when no
    /// successor reaches the goal); `None` when `u` has no move.
    fn best_successor(&self, u: usize) -> Option<(usize, u64)> {
        let (x, y) = self.cell(u);
        let m = self.masks[u];
        DIRS.iter()
            .enumerate()
            .filter(|&(d, _)| m & (1 << d) != 0)
            .map(|(d, &(dx, dy))| {
                let v = (y + dy) as usize * self.width + (x + dx) as usize;
                (v, step_cost(d).saturating_add(self.g[v]))
            })
            .min_by_key(|&(_, c)| c)
    }

    /// The vertices with an edge into `u`, and its cost.
    fn predecessors(&self, u: usize) -> [Option<(usize, u64)>; 8] {
        let (x, y) = self.cell(u);
        let mut out = [None; 8];
        for (d, &(dx, dy)) in DIRS.iter().enumerate() {
            if let Some(p) = self.index((x - dx, y - dy))
                && self.masks[p] & (1 << d) != 0
            {
                out[d] = Some((p, step_cost(d)));
            }
        }
        out
    }

    fn index(&self, c: Cell) -> Option<usize> {
        (c.0 >= 0 && c.1 >= 0 && (c.0 as usize) < self.width && (c.1 as usize) < self.height)
            .then(|| c.1 as usize * self.width + c.0 as usize)
    }

    fn cell(&self, i: usize) -> Cell {
        ((i % self.width) as i32, (i / self.width) as i32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::baseline;
    use crate::map::GridMap;

    /// D* Lite's route is valid and exactly as long as A*'s (or both have none).
    fn agrees(d: &DStarLite, cs: &CSpace) {
        let a = baseline::optimal(cs, d.start(), d.goal());
        let p = d.path();
        match (&a, &p) {
            (None, None) => assert_eq!(d.cost(), None),
            (Some(a), Some(p)) => {
                assert_eq!(fixed_cost(p), fixed_cost(&a.path), "{p:?} vs {:?}", a.path);
                assert_eq!(d.cost(), Some(fixed_cost(p)));
                assert!((cs.route_length(p).expect("valid") - a.length).abs() < 1e-9);
                assert_eq!((p[0], p[p.len() - 1]), (d.start(), d.goal()));
            }
            _ => panic!("A* {a:?}, D* Lite {p:?}"),
        }
    }

    #[test]
    fn free_grid_is_the_free_distance() {
        for rule in Moves::ALL {
            let cs = CSpace::new(&GridMap::new(20, 10).expect("size").with_moves(rule));
            let mut d = DStarLite::new(&cs, (1, 1), (15, 8));
            let len = d.compute().expect("route");
            assert!((len - rule.free_distance((1, 1), (15, 8))).abs() < 1e-9, "{rule}");
            agrees(&d, &cs);
        }
    }

    #[test]
    fn start_is_goal() {
        let cs = CSpace::new(&GridMap::new(5, 5).expect("size"));
        let mut d = DStarLite::new(&cs, (2, 2), (2, 2));
        assert_eq!(d.compute(), Some(0.0));
        assert_eq!(d.path(), Some(vec![(2, 2)]));
    }

    #[test]
    fn off_map_ends_give_none() {
        let cs = CSpace::new(&GridMap::new(5, 5).expect("size"));
        assert_eq!(DStarLite::new(&cs, (-1, 2), (2, 2)).compute(), None);
        assert_eq!(DStarLite::new(&cs, (1, 2), (5, 2)).compute(), None);
    }

    #[test]
    fn wall_closes_and_opens() {
        let mut m = GridMap::new(10, 10).expect("size");
        for y in 1..10 {
            m.set_obstacle((5, y), true);
        }
        let mut cs = CSpace::new(&m);
        let mut d = DStarLite::new(&cs, (1, 8), (8, 8));
        d.compute().expect("round the top");
        agrees(&d, &cs);
        // Close the gap: no route.
        let changed = cs.block(&[(5, 0)]);
        assert_eq!(d.update(&cs, &changed), 3, "(5, 0) and its two free neighbours");
        assert_eq!(d.compute(), None);
        agrees(&d, &cs);
        // Open the wall lower down: a shorter route than before.
        m.set_obstacle((5, 0), true);
        m.set_obstacle((5, 7), false);
        let cs = CSpace::new(&m);
        assert!(d.update(&cs, &[(5, 7)]) > 0);
        assert!(d.compute().is_some());
        agrees(&d, &cs);
    }

    #[test]
    fn replanning_while_moving_agrees_with_astar() {
        let mut m = GridMap::new(30, 30).expect("size");
        m.randomize(0.2, 7);
        let (s, t) = ((0, 0), (29, 29));
        m.set_obstacle(s, false);
        m.set_obstacle(t, false);
        let mut cs = CSpace::new(&m);
        let mut d = DStarLite::new(&cs, s, t);
        d.compute();
        agrees(&d, &cs);
        for _ in 0..10 {
            let Some(p) = d.path() else { break };
            if p.len() < 6 {
                break;
            }
            d.move_to(p[2]);
            let changed = cs.block(&[p[4]]);
            d.update(&cs, &changed);
            d.compute();
            agrees(&d, &cs);
        }
        assert!(d.expansions().total >= d.expansions().last);
    }
}
