//! The paper's objective, exactly: the Pareto front of (length, effort) and the best fuzzy cost.
//!
//! The colony minimises `cost = length + D0 · FIS(effort / D0, length / D0)`
//! ([`crate::fuzzy::PathCost`]). Both length and effort ([`crate::fuzzy::effort`]) add up along a
//! route, so the routes that can be best for *any* cost that grows with both are the Pareto-optimal
//! ones: no other route is at most as long and at most as winding, and better in one. [`front`]
//! finds them all, exactly, under the same moves and configuration space as the colony;
//! [`CostReference::new`] then picks the cheapest by the fuzzy cost (the best cost `Y`) and proves
//! a lower bound `Z` on the cost of *every* route, because the FIS is not monotone and a dominated
//! route may cost a little less than every Pareto route.
//!
//! # The search (BOA*)
//! A bi-objective label-setting search in the manner of BOA* (Hernández, Yeoh, Baier, Zhang,
//! Felner, Koenig, Salvetti, *Simple and efficient bi-objective search algorithms via fast dominance
//! checks*, Artificial Intelligence 2023):
//! - **State**: what the effort's future depends on: the cell, the heading of the last step
//!   (8), and the number of steps of the current straight run up to where the run factor of
//!   [`crate::fuzzy::turn_effort`] saturates (10 straight steps = 10 cells; 8 diagonal steps
//!   = 11.3 cells, 7 are 9.9): 80 states a cell, and the start without a heading. A turn from
//!   heading `h` after `k` steps to heading `d` costs `|h − d|/45° · (1 + min(run, 10)/10)`, the
//!   same as the effort of a whole route; U-turns (stepping back onto the cell just left) are not
//!   generated, so no simple route is missed.
//! - **Exact arithmetic**: a length is `a + b√2` (straight and diagonal steps), an effort `(p +
//!   q√2)/10`; labels carry the four integers, so equal values are equal bit for bit and the
//!   front has no near-duplicates (the floating sums of √2 would differ in the last bits).
//! - **Heuristics** (both consistent): for length, the exact shortest distance to the target
//!   (one backward Dijkstra over the cells); for effort, the exact least effort to go on a
//!   relaxed graph of (cell, heading) where every turn is priced at its smallest run factor (the
//!   run before a turn is at least one step: 1.1 straight, 1 + √2/10 diagonal).
//! - **Order and pruning**: labels are expanded in lexicographic order of `(length + h₁,
//!   effort + h₂)`; a label is dropped when its effort is not below the least effort already
//!   expanded at its state (`g2min`), or when its effort plus `h₂` is not below the least effort
//!   of a route already found (the goal's `g2min`). Each route popped at the target is then
//!   Pareto-optimal, and they come out by increasing length and strictly decreasing effort.
//!
//! Complexity: `S = 80 · cells` states; the heuristics cost `O(S log S)`; the search
//! `O(N log N)` for `N` labels generated, `N ≤ S · F` with `F` the most Pareto labels one state
//! holds (in practice a few per state near the routes). Memory: one `f64` per state and 48 bytes
//! a label (the label and its heap entry). [`FrontOptions::max_labels`] bounds `N`: past it the
//! search stops with [`FrontError::LabelBudget`], never a hang.
//!
//! # The bound
//! Every route is weakly dominated by a front point `p`, so its cost is at least the least cost
//! over the quadrant `length ≥ L_p, effort ≥ E_p`. Past the FIS's universes the inputs are clamped,
//! so the quadrant shrinks to a box ([`crate::fuzzy::PathCost::saturation`]). A best-first
//! branch and bound over the boxes of all front points, each box bounded below by
//! [`crate::fuzzy::PathCost::cost_lower_bound`] (interval arithmetic on the membership degrees,
//! Karnik–Mendel for the centroid), and above by the cost at its corner, closes in on the least
//! cost over the union. `Z` is the least lower bound left; `exact` when `Y − Z ≤`
//! [`EXACT_TOLERANCE`] `· Y`.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use serde::{Deserialize, Serialize};

use crate::fuzzy::{self, PathCost};
use crate::map::{CSpace, Cell, DIRS, SQRT2};

/// Headings × run classes: the states of one cell.
const STATES_PER_CELL: usize = 80;
/// Straight steps after which the run factor saturates (10 cells).
const STRAIGHT_CAP: u32 = 10;
/// Diagonal steps after which the run factor saturates (8 √2 = 11.3 cells ≥ 10).
const DIAGONAL_CAP: u32 = 8;
/// How many labels [`front`] may generate by default: about 1 GB at most, seconds of search.
pub const DEFAULT_MAX_LABELS: usize = 20_000_000;
/// `Y` and `Z` closer than this fraction of `Y` make the best cost exact.
pub const EXACT_TOLERANCE: f64 = 1e-5;
/// The most boxes the branch and bound of the lower bound opens before it settles for the bound
/// it has (still a true bound, only looser).
pub const MAX_BOXES: usize = 200_000;

/// An exact value `a + b√2`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Surd {
    a: u32,
    b: u32,
}

impl Surd {
    const INF: Surd = Surd { a: u32::MAX, b: 0 };

    fn value(self) -> f64 {
        f64::from(self.a) + f64::from(self.b) * SQRT2
    }

    fn plus(self, o: Surd) -> Surd {
        Surd { a: self.a.saturating_add(o.a), b: self.b.saturating_add(o.b) }
    }

    fn is_inf(self) -> bool {
        self.a == u32::MAX
    }
}

/// Length of move `d`.
fn step_surd(d: usize) -> Surd {
    if d % 2 == 1 { Surd { a: 0, b: 1 } } else { Surd { a: 1, b: 0 } }
}

/// Turn units (45° each) between headings `h` and `d`.
fn units(h: usize, d: usize) -> u32 {
    let diff = h.abs_diff(d);
    diff.min(8 - diff) as u32
}

/// Ten times the effort of turning from heading `h`, after `k` steps in it, to heading `d`.
fn turn_tenths(h: usize, k: u32, d: usize) -> Surd {
    let t = units(h, d);
    if h.is_multiple_of(2) {
        Surd { a: t * (10 + k.min(STRAIGHT_CAP)), b: 0 }
    } else if k >= DIAGONAL_CAP {
        Surd { a: 20 * t, b: 0 }
    } else {
        Surd { a: 10 * t, b: t * k }
    }
}

/// The same turn at its least run factor (one step): the relaxed price of the effort heuristic.
fn least_turn_tenths(h: usize, d: usize) -> Surd {
    turn_tenths(h, 1, d)
}

/// Bounds on the search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrontOptions {
    /// The most labels the search may generate ([`DEFAULT_MAX_LABELS`]).
    pub max_labels: usize,
}

impl Default for FrontOptions {
    fn default() -> Self {
        FrontOptions { max_labels: DEFAULT_MAX_LABELS }
    }
}

/// Why there is no front.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum FrontError {
    /// The start or the target is not a free cell of the configuration space.
    #[error("the {which} {cell:?} is blocked for this robot")]
    Blocked {
        /// `"start"` or `"target"`.
        which: &'static str,
        /// The cell.
        cell: Cell,
    },
    /// No route joins start and target.
    #[error("no route joins the start and the target")]
    Unreachable,
    /// The search generated more labels than allowed.
    #[error(
        "the Pareto search stopped after {budget} labels (its label budget) without finishing; the map is too large or too open for an exact front within it"
    )]
    LabelBudget {
        /// The budget that was reached.
        budget: usize,
    },
    /// The caller asked the search to stop.
    #[error("the Pareto search was cancelled")]
    Cancelled,
}

/// One Pareto-optimal route.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrontPoint {
    /// Its length in cells.
    pub length: f64,
    /// Its turning effort ([`crate::fuzzy::effort`]).
    pub effort: f64,
    /// The route, start and target included.
    pub path: Vec<Cell>,
}

/// The Pareto front of (length, effort) and what the search did.
#[derive(Clone, Debug, PartialEq)]
pub struct Front {
    /// The Pareto-optimal routes by increasing length and strictly decreasing effort; one route
    /// for each distinct (length, effort).
    pub points: Vec<FrontPoint>,
    /// Labels generated.
    pub labels: usize,
    /// Labels expanded.
    pub expanded: usize,
}

#[derive(Clone, Copy)]
struct Label {
    len: Surd,
    eff: Surd,
    /// State index, or `u32::MAX` for the start.
    state: u32,
    parent: u32,
}

#[derive(Clone, Copy, PartialEq)]
struct Open {
    f1: f64,
    f2: f64,
    id: u32,
}

impl Eq for Open {}

impl Ord for Open {
    /// Reversed, so that the max-heap pops the lexicographically least `(f1, f2)`, then the oldest.
    fn cmp(&self, o: &Self) -> Ordering {
        o.f1.total_cmp(&self.f1).then(o.f2.total_cmp(&self.f2)).then(o.id.cmp(&self.id))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// The cells and moves a search may use: the free cells of a configuration space, or a part of
/// them (a corridor), numbered densely, with each cell's eight neighbours.
#[derive(Clone, Debug)]
pub struct Graph {
    width: usize,
    /// Row-major index of each node's cell.
    cells: Vec<u32>,
    /// Each node's neighbour by move [`DIRS`]`[d]`, `u32::MAX` where the move is not allowed.
    nbr: Vec<[u32; 8]>,
    /// Node of each row-major cell, `u32::MAX` for cells outside.
    node: Vec<u32>,
}

impl Graph {
    /// Every free cell of `cs` and every feasible move.
    #[must_use]
    pub fn new(cs: &CSpace) -> Graph {
        Graph::within(cs, |_| true)
    }

    /// The free cells `i` of `cs` (row-major indices) with `inside(i)`, and the feasible moves
    /// between them.
    #[must_use]
    pub fn within(cs: &CSpace, inside: impl Fn(usize) -> bool) -> Graph {
        let (w, n) = (cs.width(), cs.width() * cs.height());
        let mut node = vec![u32::MAX; n];
        let mut cells = Vec::new();
        for (i, &free) in cs.free_mask().iter().enumerate() {
            if free && inside(i) {
                node[i] = cells.len() as u32;
                cells.push(i as u32);
            }
        }
        let nbr = cells
            .iter()
            .map(|&i| {
                let m = cs.moves(i as usize);
                std::array::from_fn(|d| {
                    if m & (1 << d) == 0 {
                        return u32::MAX;
                    }
                    let (dx, dy) = DIRS[d];
                    let (x, y) = ((i as usize % w) as isize + dx as isize, (i as usize / w) as isize + dy as isize);
                    node[y as usize * w + x as usize]
                })
            })
            .collect();
        Graph { width: w, cells, nbr, node }
    }

    /// The number of cells.
    #[must_use]
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Whether there is no cell.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    fn node_of(&self, c: Cell) -> Option<usize> {
        let w = self.width as i32;
        if c.0 < 0 || c.1 < 0 || c.0 >= w {
            return None;
        }
        let i = c.1 as usize * self.width + c.0 as usize;
        self.node.get(i).copied().filter(|&v| v != u32::MAX).map(|v| v as usize)
    }

    fn cell(&self, v: usize) -> Cell {
        let i = self.cells[v] as usize;
        ((i % self.width) as i32, (i / self.width) as i32)
    }
}

/// A min-heap entry for the Dijkstras of the heuristics.
#[derive(Clone, Copy, PartialEq)]
struct Near(f64, usize);
impl Eq for Near {}
impl Ord for Near {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}
impl PartialOrd for Near {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// The exact shortest length from every node to `target` (moves are symmetric).
fn length_to_go(g: &Graph, target: usize) -> Vec<Surd> {
    let mut dist = vec![Surd::INF; g.len()];
    let mut heap = BinaryHeap::new();
    dist[target] = Surd::default();
    heap.push(Near(0.0, target));
    while let Some(Near(v, i)) = heap.pop() {
        if v > dist[i].value() {
            continue;
        }
        for (d, &j) in g.nbr[i].iter().enumerate() {
            if j == u32::MAX {
                continue;
            }
            let j = j as usize;
            let nd = dist[i].plus(step_surd(d));
            if dist[j].is_inf() || nd.value() < dist[j].value() {
                dist[j] = nd;
                heap.push(Near(nd.value(), j));
            }
        }
    }
    dist
}

/// The least effort (in tenths) from every (node, heading) to `target`, every turn at its least
/// run factor: a consistent lower bound on the effort still to come.
fn effort_to_go(g: &Graph, target: usize) -> Vec<Surd> {
    let mut dist = vec![Surd::INF; g.len() * 8];
    let mut heap = BinaryHeap::new();
    for h in 0..8 {
        dist[target * 8 + h] = Surd::default();
        heap.push(Near(0.0, target * 8 + h));
    }
    while let Some(Near(v, s)) = heap.pop() {
        if v > dist[s].value() {
            continue;
        }
        let (j, d) = (s / 8, s % 8);
        // Predecessors: the node one step back along d (moves are symmetric), with any heading.
        let i = g.nbr[j][(d + 4) % 8];
        if i == u32::MAX {
            continue;
        }
        for h in 0..8 {
            let cost = if h == d { Surd::default() } else { least_turn_tenths(h, d) };
            let nd = dist[s].plus(cost);
            let p = i as usize * 8 + h;
            if dist[p].is_inf() || nd.value() < dist[p].value() {
                dist[p] = nd;
                heap.push(Near(nd.value(), p));
            }
        }
    }
    dist
}

/// The exact Pareto front of (length, effort) over the routes from `start` to `target` in the
/// configuration space (8-connected, no corner cutting, the robot's radius), as described in the
/// module documentation.
///
/// - `cs`: the configuration space the colony walks.
/// - `start`, `target`: the two ends.
/// - `opts`: the label budget.
/// - `keep_going(labels)`: called every few thousand expansions with the labels generated so
///   far; `false` cancels ([`FrontError::Cancelled`]).
///
/// ```
/// use acotc::{map::{CSpace, GridMap}, pareto};
/// let map = GridMap::new(10, 10).unwrap();
/// let front = pareto::front(&CSpace::new(&map), (1, 1), (8, 8), &Default::default(), &mut |_| true).unwrap();
/// // In free space the diagonal is both the shortest and the straightest route.
/// assert_eq!(front.points.len(), 1);
/// assert_eq!(front.points[0].effort, 0.0);
/// ```
///
/// # Errors
/// [`FrontError`]: a blocked end, no route, the label budget, or a cancel.
pub fn front(
    cs: &CSpace,
    start: Cell,
    target: Cell,
    opts: &FrontOptions,
    keep_going: &mut dyn FnMut(usize) -> bool,
) -> Result<Front, FrontError> {
    for (which, cell) in [("start", start), ("target", target)] {
        if !cs.is_free(cell) {
            return Err(FrontError::Blocked { which, cell });
        }
    }
    front_in(&Graph::new(cs), start, target, opts, keep_going)
}

/// [`front`] over the cells and moves of `graph` only (a corridor, say): the Pareto front of the
/// routes that stay inside it.
///
/// # Errors
/// As [`front`]; an end outside `graph` is [`FrontError::Blocked`].
pub fn front_in(
    graph: &Graph,
    start: Cell,
    target: Cell,
    opts: &FrontOptions,
    keep_going: &mut dyn FnMut(usize) -> bool,
) -> Result<Front, FrontError> {
    let s_idx = graph.node_of(start).ok_or(FrontError::Blocked { which: "start", cell: start })?;
    let t_idx = graph.node_of(target).ok_or(FrontError::Blocked { which: "target", cell: target })?;
    let h1 = length_to_go(graph, t_idx);
    if h1[s_idx].is_inf() {
        return Err(FrontError::Unreachable);
    }
    if s_idx == t_idx {
        return Ok(Front {
            points: vec![FrontPoint { length: 0.0, effort: 0.0, path: vec![start] }],
            labels: 1,
            expanded: 1,
        });
    }
    let h2 = effort_to_go(graph, t_idx);
    let mut g2min = vec![f64::INFINITY; graph.len() * STATES_PER_CELL];
    let mut goal_min = f64::INFINITY;
    let mut labels: Vec<Label> =
        vec![Label { len: Surd::default(), eff: Surd::default(), state: u32::MAX, parent: u32::MAX }];
    let mut open = BinaryHeap::new();
    open.push(Open { f1: h1[s_idx].value(), f2: 0.0, id: 0 });
    let mut solutions: Vec<u32> = Vec::new();
    let mut expanded = 0usize;
    while let Some(Open { f2, id, .. }) = open.pop() {
        let x = labels[id as usize];
        let g2 = x.eff.value();
        if f2 >= goal_min {
            continue;
        }
        let (node, heading, run) = if x.state == u32::MAX {
            (s_idx, None, 0)
        } else {
            let s = x.state as usize;
            if g2 >= g2min[s] {
                continue;
            }
            g2min[s] = g2;
            (s / STATES_PER_CELL, Some((s % STATES_PER_CELL) / 10), (s % 10) as u32 + 1)
        };
        if node == t_idx {
            goal_min = g2;
            solutions.push(id);
            continue;
        }
        expanded += 1;
        if expanded % 4096 == 1 && !keep_going(labels.len()) {
            return Err(FrontError::Cancelled);
        }
        for (d, &j) in graph.nbr[node].iter().enumerate() {
            if j == u32::MAX {
                continue;
            }
            let (eff, k) = match heading {
                Some(h) if h == d => {
                    (x.eff, (run + 1).min(if d.is_multiple_of(2) { STRAIGHT_CAP } else { DIAGONAL_CAP }))
                }
                Some(h) if units(h, d) == 4 => continue,
                Some(h) => (x.eff.plus(turn_tenths(h, run, d)), 1),
                None => (x.eff, 1),
            };
            let j = j as usize;
            let (hl, he) = (h1[j], h2[j * 8 + d]);
            if hl.is_inf() || he.is_inf() {
                continue;
            }
            let state = j * STATES_PER_CELL + d * 10 + (k as usize - 1);
            let (g2, f2) = (eff.value(), eff.plus(he).value());
            if g2 >= g2min[state] || f2 >= goal_min {
                continue;
            }
            if labels.len() >= opts.max_labels {
                return Err(FrontError::LabelBudget { budget: opts.max_labels });
            }
            let len = x.len.plus(step_surd(d));
            let y = Label { len, eff, state: state as u32, parent: id };
            open.push(Open { f1: len.plus(hl).value(), f2, id: labels.len() as u32 });
            labels.push(y);
        }
    }
    let points = solutions
        .iter()
        .map(|&id| {
            let x = labels[id as usize];
            let mut path = Vec::new();
            let mut at = id;
            while at != u32::MAX {
                let l = labels[at as usize];
                path.push(if l.state == u32::MAX { start } else { graph.cell(l.state as usize / STATES_PER_CELL) });
                at = l.parent;
            }
            path.reverse();
            FrontPoint { length: x.len.value(), effort: x.eff.value() / 10.0, path }
        })
        .collect();
    Ok(Front { points, labels: labels.len(), expanded })
}

/// The route of least fuzzy cost among the Pareto routes inside `graph` (a corridor, say), with
/// its cost parts: the exact best-cost route of that region (without a bound: the region's
/// front is all it looks at).
///
/// # Errors
/// As [`front_in`].
pub fn best_cost_in(
    graph: &Graph,
    start: Cell,
    target: Cell,
    cost: &PathCost,
    opts: &FrontOptions,
) -> Result<(Vec<Cell>, fuzzy::CostParts), FrontError> {
    let f = front_in(graph, start, target, opts, &mut |_| true)?;
    let d0 = fuzzy::straight_line(start, target);
    f.points
        .into_iter()
        .map(|p| {
            let c = cost.evaluate(&p.path, d0);
            (p.path, c)
        })
        .min_by(|a, b| a.1.cost.total_cmp(&b.1.cost))
        .ok_or(FrontError::Unreachable)
}

/// The best fuzzy cost beside the front, and a proven lower bound on the cost of any route.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CostReference {
    /// `Y`: the least cost (length + fuzzy weight) over the front, the cost of [`Self::path`].
    pub best_cost: f64,
    /// `Z`: no route of any length and effort costs less (see the module documentation).
    pub lower_bound: f64,
    /// `Y − Z ≤` [`EXACT_TOLERANCE`] `· Y`: no route is cheaper than the best-cost route.
    pub exact: bool,
    /// The best-cost route's length.
    pub length: f64,
    /// Its effort.
    pub effort: f64,
    /// Its fuzzy weight.
    pub fuzzy_weight: f64,
    /// How many Pareto-optimal routes there are.
    pub front_size: usize,
    /// The best-cost route.
    #[serde(skip)]
    pub path: Vec<Cell>,
}

impl CostReference {
    /// The best cost over `front` by `cost` (a task of straight-line distance `d0`), and the lower
    /// bound on any route's cost. `None` for an empty front.
    #[must_use]
    pub fn new(front: &Front, cost: &PathCost, d0: f64) -> Option<CostReference> {
        let best = front
            .points
            .iter()
            .map(|p| (p, cost.evaluate(&p.path, d0)))
            .min_by(|a, b| a.1.cost.total_cmp(&b.1.cost))?;
        let (p, parts) = best;
        let lower = lower_bound(front, cost, d0, parts.cost).min(parts.cost);
        Some(CostReference {
            best_cost: parts.cost,
            lower_bound: lower,
            exact: parts.cost - lower <= EXACT_TOLERANCE * parts.cost.max(1.0),
            length: p.length,
            effort: p.effort,
            fuzzy_weight: parts.fuzzy_weight,
            front_size: front.points.len(),
            path: p.path.clone(),
        })
    }

    /// `cost / best_cost` ([`cost_ratio`]).
    #[must_use]
    pub fn ratio(&self, cost: f64) -> f64 {
        cost_ratio(cost, self.best_cost)
    }

    /// `100 × (ratio − 1)`.
    #[must_use]
    pub fn gap_percent(&self, cost: f64) -> f64 {
        100.0 * (self.ratio(cost) - 1.0)
    }
}

/// A route's cost beside the best cost: `cost / best_cost` (1 when the best cost is 0, a route
/// of no length): the one definition of the cost ratio.
#[must_use]
pub fn cost_ratio(cost: f64, best_cost: f64) -> f64 {
    if best_cost > 0.0 { cost / best_cost } else { 1.0 }
}

/// A box of (length, effort) and a lower bound on the cost over it.
#[derive(Clone, Copy, PartialEq)]
struct CostBox {
    bound: f64,
    len: (f64, f64),
    eff: (f64, f64),
}
impl Eq for CostBox {}
impl Ord for CostBox {
    fn cmp(&self, o: &Self) -> Ordering {
        o.bound.total_cmp(&self.bound)
    }
}
impl PartialOrd for CostBox {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// A lower bound on the cost of any route whose (length, effort) is weakly dominated by a front
/// point: best-first branch and bound over the points' quadrants (module documentation).
/// `best` is a cost some route reaches (it starts the upper bound).
fn lower_bound(front: &Front, cost: &PathCost, d0: f64, best: f64) -> f64 {
    let (l_sat, e_sat) = cost.saturation(d0);
    let tol = 0.5 * EXACT_TOLERANCE * best.max(1.0);
    let mut upper = best;
    let mut heap = BinaryHeap::new();
    let bounded = |len: (f64, f64), eff: (f64, f64)| CostBox { bound: cost.cost_lower_bound(len, eff, d0), len, eff };
    for p in &front.points {
        let b = bounded((p.length, p.length.max(l_sat)), (p.effort, p.effort.max(e_sat)));
        if b.bound < upper - tol {
            heap.push(b);
        }
    }
    // Boxes are split across their longer side, each measured in its universe's width.
    let scale = d0.max(1.0);
    let width = |v: &fuzzy::Variable| ((v.range.1 - v.range.0) * scale).max(1e-12);
    let (lw, ew) = (width(&cost.fis().inputs()[1]), width(&cost.fis().inputs()[0]));
    let mut floor = f64::INFINITY;
    let mut opened = 0usize;
    while let Some(b) = heap.pop() {
        if b.bound >= upper - tol || opened >= MAX_BOXES {
            return b.bound.min(floor).min(upper);
        }
        opened += 1;
        upper = upper.min(cost.evaluate_parts(b.len.0, b.eff.0, d0).cost);
        let (dl, de) = ((b.len.1 - b.len.0) / lw, (b.eff.1 - b.eff.0) / ew);
        if dl.max(de) < 1e-12 {
            floor = floor.min(b.bound);
            continue;
        }
        let halves = if dl >= de {
            let m = 0.5 * (b.len.0 + b.len.1);
            [((b.len.0, m), b.eff), ((m, b.len.1), b.eff)]
        } else {
            let m = 0.5 * (b.eff.0 + b.eff.1);
            [(b.len, (b.eff.0, m)), (b.len, (m, b.eff.1))]
        };
        for (len, eff) in halves {
            let c = bounded(len, eff);
            if c.bound < upper - tol {
                heap.push(c);
            }
        }
    }
    floor.min(upper)
}

/// The front and the cost reference in one call (see [`front`] and [`CostReference::new`]).
///
/// # Errors
/// As [`front`].
pub fn reference(
    cs: &CSpace,
    start: Cell,
    target: Cell,
    cost: &PathCost,
    opts: &FrontOptions,
    keep_going: &mut dyn FnMut(usize) -> bool,
) -> Result<(Front, CostReference), FrontError> {
    let f = front(cs, start, target, opts, keep_going)?;
    let r = CostReference::new(&f, cost, fuzzy::straight_line(start, target)).ok_or(FrontError::Unreachable)?;
    Ok((f, r))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::GridMap;

    #[test]
    fn turn_prices_match_the_effort_of_a_route() {
        // East 3 steps, then north: 2 units after a run of 3.
        let r = [(0, 5), (1, 5), (2, 5), (3, 5), (3, 4)];
        assert!((fuzzy::effort(&r) - turn_tenths(2, 3, 0).value() / 10.0).abs() < 1e-12);
        // Seven diagonal steps then east: 1 unit after 7√2 < 10.
        let r: Vec<Cell> = (0..=7).map(|i| (i, i)).chain([(8, 7)]).collect();
        assert!((fuzzy::effort(&r) - turn_tenths(3, 7, 2).value() / 10.0).abs() < 1e-12);
        let r: Vec<Cell> = (0..=8).map(|i| (i, i)).chain([(9, 8)]).collect();
        assert!((fuzzy::effort(&r) - turn_tenths(3, 8, 2).value() / 10.0).abs() < 1e-12);
        let r: Vec<Cell> = (0..=12).map(|i| (i, 0)).chain([(12, 1)]).collect();
        assert!((fuzzy::effort(&r) - turn_tenths(2, 12, 4).value() / 10.0).abs() < 1e-12);
    }

    #[test]
    fn a_wall_gives_a_trade_between_length_and_effort() {
        let mut m = GridMap::new(12, 12).expect("size");
        for y in 0..9 {
            m.set_obstacle((6, y), true);
        }
        let f = front(&CSpace::new(&m), (1, 1), (10, 1), &FrontOptions::default(), &mut |_| true).expect("front");
        assert!(!f.points.is_empty());
        for w in f.points.windows(2) {
            assert!(w[0].length < w[1].length && w[0].effort > w[1].effort);
        }
        let cs = CSpace::new(&m);
        for p in &f.points {
            let len = cs.route_length(&p.path).expect("valid");
            assert!((len - p.length).abs() < 1e-9);
            assert!((fuzzy::effort(&p.path) - p.effort).abs() < 1e-9);
        }
        let r = CostReference::new(&f, &PathCost::default(), fuzzy::straight_line((1, 1), (10, 1))).expect("ref");
        assert!(r.lower_bound <= r.best_cost);
    }

    #[test]
    fn budget_and_cancel_stop_the_search() {
        let m = GridMap::new(40, 40).expect("size");
        let cs = CSpace::new(&m);
        let tight = FrontOptions { max_labels: 10 };
        assert_eq!(front(&cs, (1, 1), (38, 20), &tight, &mut |_| true), Err(FrontError::LabelBudget { budget: 10 }));
        let mut m = GridMap::new(60, 60).expect("size");
        for y in 5..60 {
            m.set_obstacle((30, y), true);
        }
        let cs = CSpace::new(&m);
        assert_eq!(front(&cs, (1, 58), (58, 58), &FrontOptions::default(), &mut |_| false), Err(FrontError::Cancelled));
    }
}
