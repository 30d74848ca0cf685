//! Route improvement: the octile shortcut (`--smooth`) and the corridor local search
//! (`--local-search R`): the shortest route inside a band of radius R around an ant's route.

use std::cmp::Reverse;

use super::state::Colony;
use crate::map::{Cell, step_len};

/// Marks every cell within Chebyshev distance `r` of a node of `route` (on a `w` × `h` map) in
/// `mask` with `stamp`; returns how many cells were not marked before.
fn mark_tube(mask: &mut [u32], route: &[u32], r: i32, w: usize, h: usize, stamp: u32) -> usize {
    let (wi, hi) = (w as i32, h as i32);
    let mut grew = 0;
    for &i in route {
        let (x, y) = ((i as usize % w) as i32, (i as usize / w) as i32);
        for yy in (y - r).max(0)..=(y + r).min(hi - 1) {
            let row = yy as usize * w;
            let span = &mut mask[row + (x - r).max(0) as usize..=row + (x + r).min(wi - 1) as usize];
            grew += span.iter().filter(|&&m| m != stamp).count();
            span.fill(stamp);
        }
    }
    grew
}

/// How often the corridor search re-centres the corridor on its own result at most.
const CORRIDOR_ROUNDS: usize = 4;

/// The label budget of the best-cost search in a corridor or the colony's memory (it falls back
/// to the shortest route there past it).
const REGION_FRONT_LABELS: usize = 200_000;

/// The most corridors whose best-cost route a run remembers.
const CORRIDOR_CACHE: usize = 512;

/// How far ahead the equal-length straightening after a corridor search looks.
const STRAIGHTEN_WINDOW: usize = 12;

impl Colony {
    /// Corridor local search on ant `k`'s route: the shortest route (A*, the same moves and
    /// C-space) among the cells within Chebyshev distance `radius` of the route replaces it when
    /// it is shorter; the corridor is re-centred on the result until nothing improves. Ends with
    /// an equal-length straightening pass, so the route has as few turns as its stretches allow.
    /// With the paper's objective and no relinking, the corridor's best-cost route instead.
    pub(super) fn corridor_search(&mut self, k: usize, radius: usize) {
        let r = radius as i32;
        let rounds = if self.params.relink { 1 } else { CORRIDOR_ROUNDS };
        if self.best_cost_local() && !self.params.relink {
            // The paper's objective: the best-cost route of the corridor (exact there), re-centred
            // while it gets cheaper; a shorter route of higher cost would undo what the ant found.
            // With relinking the memory holds every corridor, and its best-cost search (once an
            // epoch, in Colony::relink_epoch) finds the same for a fraction of the searches (on
            // maps/cluttered50.json 40 ms a run against 150 ms, the same cost ratios).
            for _ in 0..rounds {
                let route = std::mem::take(&mut self.paths[k]);
                let found = self.best_in_corridor(&route, r);
                let kept = route.clone();
                self.paths[k] = self.cheaper(route, found);
                if self.paths[k] == kept {
                    break;
                }
            }
            return;
        }
        for _ in 0..rounds {
            let route = std::mem::take(&mut self.paths[k]);
            let old = self.route_len(&route);
            let better = self.shortest_in_corridor(&route, r).filter(|(_, len)| *len + 1e-9 < old);
            match better {
                Some((path, _)) => self.paths[k] = path,
                None => {
                    self.paths[k] = route;
                    break;
                }
            }
        }
        self.straighten(k);
    }

    /// The best-cost route in the corridor of radius `r` around `route` (remembered for the run).
    fn best_in_corridor(&mut self, route: &[u32], r: i32) -> Option<Vec<u32>> {
        if let Some(found) = self.scratch.best_in_corridor.get(route) {
            return found.clone();
        }
        let stamp = self.scratch.next_stamp(self.map.len());
        mark_tube(&mut self.scratch.tube, route, r, self.map.width(), self.map.height(), stamp);
        let found = self.best_cost_in_tube(route, stamp, false);
        if self.scratch.best_in_corridor.len() >= CORRIDOR_CACHE {
            self.scratch.best_in_corridor.clear();
        }
        self.scratch.best_in_corridor.insert(route.to_vec(), found.clone());
        found
    }

    /// Whether the corridor search and the relinking also look for the route of least fuzzy cost
    /// in their region: with the paper's objective and no clearance term (the region's exact
    /// Pareto front of length and effort, [`crate::pareto::best_cost_in`]).
    pub(super) fn best_cost_local(&self) -> bool {
        self.params.objective == super::Objective::Fuzzy && self.clear.is_empty()
    }

    /// The route of least fuzzy cost from `route`'s first to its last node among the cells marked
    /// `stamp` in the tube (or, with `memory`, the remembered cells); `None` when the region's
    /// front exceeds its label budget.
    pub(super) fn best_cost_in_tube(&mut self, route: &[u32], stamp: u32, memory: bool) -> Option<Vec<u32>> {
        self.helper_calls.region_searches += 1;
        let (&s, &t) = (route.first()?, route.last()?);
        if memory
            && let Some((ends, found)) = &self.scratch.best_in_memory
            && *ends == (s, t)
        {
            return found.clone();
        }
        let found = if memory { self.best_cost_in_memory(route) } else { self.best_cost_in_region(s, t, stamp, false) };
        if memory {
            self.scratch.best_in_memory = Some(((s, t), found.clone()));
        }
        found
    }

    /// The best-cost route between `route`'s ends among the remembered cells. When the memory's
    /// front is beyond the label budget (a long query on a large map, where the memory holds many
    /// near-equal routes), the corridor of the search radius around `route` (the shortest route
    /// of the memory, which the memory holds) is searched instead, then corridors of half that
    /// radius down to 1: a narrower region has fewer labels, and the best-cost route often runs
    /// close to the shortest. A memory at least as large as one that was over the budget in this
    /// run is not searched again (it only grows), which also keeps such queries from paying for
    /// a failed search every epoch.
    fn best_cost_in_memory(&mut self, route: &[u32]) -> Option<Vec<u32>> {
        let (&s, &t) = (route.first()?, route.last()?);
        let sc = &self.scratch;
        if sc.memory_over_budget.is_none_or(|n| sc.memory_cells < n) {
            let found = self.best_cost_in_region(s, t, 0, true);
            if found.is_some() {
                return found;
            }
            self.scratch.memory_over_budget = Some(self.scratch.memory_cells);
        }
        let mut r = self.params.local_search.max(1);
        loop {
            let stamp = self.scratch.next_stamp(self.map.len());
            mark_tube(&mut self.scratch.tube, route, r as i32, self.map.width(), self.map.height(), stamp);
            let found = self.best_cost_in_region(s, t, stamp, false);
            if found.is_some() || r == 1 {
                return found;
            }
            r /= 2;
        }
    }

    fn best_cost_in_region(&mut self, s: u32, t: u32, stamp: u32, memory: bool) -> Option<Vec<u32>> {
        let sc = &self.scratch;
        let graph = crate::pareto::Graph::within(&self.cs, |i| {
            if memory { sc.memory[i] == sc.memory_stamp } else { sc.tube[i] == stamp }
        });
        let opts = crate::pareto::FrontOptions { max_labels: REGION_FRONT_LABELS };
        let (s, t) = (self.map.cell(s as usize), self.map.cell(t as usize));
        let (path, _) = crate::pareto::best_cost_in(&graph, s, t, self.path_cost(), &opts).ok()?;
        Some(path.iter().map(|&c| self.map.index(c) as u32).collect())
    }

    /// `found` when it costs less than `route` by the fuzzy cost, else `route`.
    pub(super) fn cheaper(&self, route: Vec<u32>, found: Option<Vec<u32>>) -> Vec<u32> {
        let Some(found) = found else { return route };
        let (Some(&s), Some(&t)) = (route.first(), route.last()) else { return route };
        let d0 = crate::map::distance(self.map.cell(s as usize), self.map.cell(t as usize));
        let judge = |r: &[u32]| {
            let cells: Vec<Cell> = r.iter().map(|&i| self.map.cell(i as usize)).collect();
            self.judge(r, &cells, d0).cost
        };
        if judge(&found) + 1e-9 < judge(&route) { found } else { route }
    }

    /// The route's length, with the clearance term when there is one ([`Colony::step_cost`]).
    pub(super) fn route_len(&self, route: &[u32]) -> f64 {
        let w = self.map.width();
        route
            .windows(2)
            .map(|p| {
                let (a, b) = (p[0] as usize, p[1] as usize);
                self.step_cost(a, b, if a % w != b % w && a / w != b / w { crate::map::SQRT2 } else { 1.0 })
            })
            .sum()
    }

    /// A* from the route's first to its last node inside the corridor around it.
    fn shortest_in_corridor(&mut self, route: &[u32], r: i32) -> Option<(Vec<u32>, f64)> {
        self.helper_calls.region_searches += 1;
        let (&s, &t) = (route.first()?, route.last()?);
        let stamp = self.scratch.next_stamp(self.map.len());
        mark_tube(&mut self.scratch.tube, route, r, self.map.width(), self.map.height(), stamp);
        self.shortest_in_tube(s, t, stamp, false)
    }

    /// Starts a new memory of walked routes (at the start of every run).
    pub(super) fn forget_routes(&mut self) {
        let sc = &mut self.scratch;
        sc.next_stamp(self.map.len());
        sc.best_in_corridor.clear();
        sc.best_in_memory = None;
        sc.memory_cells = 0;
        sc.memory_over_budget = None;
        sc.memory_stamp = sc.memory_stamp.wrapping_add(1);
        if sc.memory_stamp == 0 {
            sc.memory.fill(0);
            sc.memory_stamp = 1;
        }
    }

    /// Adds the corridor of radius `r` around each of `routes` to the run's memory.
    pub(super) fn remember_routes(&mut self, routes: &[&[u32]], r: usize) {
        let (w, h) = (self.map.width(), self.map.height());
        let sc = &mut self.scratch;
        sc.next_stamp(self.map.len());
        for route in routes {
            let grew = mark_tube(&mut sc.memory, route, r as i32, w, h, sc.memory_stamp);
            if grew > 0 {
                sc.memory_cells += grew;
                sc.best_in_memory = None;
            }
        }
    }

    /// Path relinking over the colony's memory (not in the paper): the shortest route from `s` to
    /// `t` among the cells near the routes remembered in this run ([`Colony::remember_routes`]).
    /// Where two ants' routes cross, it combines their better parts, so what one ant found is not
    /// lost because its route was worse elsewhere; it never leaves the cells the colony walked
    /// near, and it can only get better as the run goes on. `None` when no remembered route joins
    /// `s` and `t`.
    pub(super) fn shortest_in_memory(&mut self, s: u32, t: u32) -> Option<(Vec<u32>, f64)> {
        self.helper_calls.region_searches += 1;
        let stamp = self.scratch.next_stamp(self.map.len());
        self.shortest_in_tube(s, t, stamp, true)
    }

    /// A* from `s` to `t` over the cells whose tube mark is `stamp` (or, with `memory`, over the
    /// remembered cells), each step costing [`Colony::step_cost`] (the octile distance stays a
    /// lower bound).
    fn shortest_in_tube(&mut self, s: u32, t: u32, stamp: u32, memory: bool) -> Option<(Vec<u32>, f64)> {
        let w = self.map.width() as i32;
        let cell = |i: u32| -> Cell { ((i as usize % w as usize) as i32, (i as usize / w as usize) as i32) };
        let goal = cell(t);
        let hcost = |i: u32| crate::baseline::octile(cell(i), goal);
        let sc = &mut self.scratch;
        sc.heap.clear();
        sc.seen[s as usize] = stamp;
        sc.dist[s as usize] = 0.0;
        sc.prev[s as usize] = s;
        sc.heap.push(Reverse((hcost(s).to_bits(), s)));
        while let Some(Reverse((_, i))) = sc.heap.pop() {
            let iu = i as usize;
            if sc.closed[iu] == stamp {
                continue;
            }
            sc.closed[iu] = stamp;
            if i == t {
                break;
            }
            let m = self.cs.moves(iu);
            let g = sc.dist[iu];
            for d in 0..8 {
                if m & (1 << d) == 0 {
                    continue;
                }
                let j = (iu as isize + self.offsets[d]) as usize;
                let inside = if memory { sc.memory[j] == sc.memory_stamp } else { sc.tube[j] == stamp };
                if !inside || sc.closed[j] == stamp {
                    continue;
                }
                let nd = g + super::state::weighted_step(&self.clear, iu, j, step_len(d));
                if sc.seen[j] != stamp || nd + 1e-12 < sc.dist[j] {
                    sc.seen[j] = stamp;
                    sc.dist[j] = nd;
                    sc.prev[j] = i;
                    // Non-negative floats order like their bit patterns.
                    sc.heap.push(Reverse(((nd + hcost(j as u32)).to_bits(), j as u32)));
                }
            }
        }
        if sc.closed[t as usize] != stamp {
            return None;
        }
        let len = sc.dist[t as usize];
        let mut path = vec![t];
        let mut c = t;
        while c != s {
            c = sc.prev[c as usize];
            path.push(c);
        }
        path.reverse();
        Some((path, len))
    }

    /// Equal-length straightening of ant `k`'s route (fewer turns at the same length).
    pub(super) fn straighten(&mut self, k: usize) {
        self.octile_pass(k, true, STRAIGHTEN_WINDOW);
    }

    /// Shortens ant `k`'s route: from each node, the farthest node within [`crate::aco::Params::smooth_window`]
    /// steps ahead that a free octile stretch (diagonal then straight, or straight then diagonal)
    /// reaches more briefly than the route does replaces the stretch between them.
    pub(super) fn shortcut(&mut self, k: usize) {
        self.octile_pass(k, false, self.params.smooth_window);
    }

    /// [`Colony::shortcut`]; with `equal`, a stretch as long as the route's is taken too (fewer
    /// turns at the same length: the farthest such node wins); `window` nodes ahead at most.
    fn octile_pass(&mut self, k: usize, equal: bool, window: usize) {
        self.helper_calls.route_rewrites += 1;
        let path = std::mem::take(&mut self.paths[k]);
        let n = path.len();
        if n < 3 {
            self.paths[k] = path;
            return;
        }
        let w = self.map.width();
        let cell = |i: u32| ((i as usize % w) as i32, (i as usize / w) as i32);
        let mut cum = Vec::with_capacity(n);
        cum.push(0.0);
        for pair in path.windows(2) {
            let (a, b) = (cell(pair[0]), cell(pair[1]));
            let diag = a.0 != b.0 && a.1 != b.1;
            let step = self.step_cost(pair[0] as usize, pair[1] as usize, if diag { crate::map::SQRT2 } else { 1.0 });
            cum.push(cum.last().copied().unwrap_or(0.0) + step);
        }
        let mut out: Vec<u32> = Vec::with_capacity(n);
        let mut line: Vec<u32> = Vec::new();
        out.push(path[0]);
        let mut i = 0;
        while i + 1 < n {
            let mut jumped = false;
            for j in (i + 2..=(i + window).min(n - 1)).rev() {
                let (a, b) = (cell(path[i]), cell(path[j]));
                let (direct, along) = (crate::baseline::octile(a, b), cum[j] - cum[i]);
                if if equal { direct > along + 1e-9 } else { direct + 1e-9 >= along } {
                    continue;
                }
                // The octile distance is a lower bound of a stretch's cost; with a clearance term the
                // stretch itself must still beat (or, with `equal`, match) the route.
                let takes = |line: &[u32]| {
                    if self.clear.is_empty() {
                        return true;
                    }
                    let first = line.first().map_or(0.0, |&c| self.route_len(&[path[i], c]));
                    let cost = first + self.route_len(line);
                    if equal { cost <= along + 1e-9 } else { cost + 1e-9 < along }
                };
                if (self.octile_stretch(a, b, true, &mut line) && takes(&line))
                    || (self.octile_stretch(a, b, false, &mut line) && takes(&line))
                {
                    out.extend_from_slice(&line);
                    i = j;
                    jumped = true;
                    break;
                }
            }
            if !jumped {
                out.push(path[i + 1]);
                i += 1;
            }
        }
        // A stretch may cross the rest of the route: erase the loops it makes.
        let mut clean: Vec<u32> = Vec::with_capacity(out.len());
        for &c in &out {
            let pos = self.in_path[c as usize];
            if pos != 0 {
                for &r in &clean[pos as usize..] {
                    self.in_path[r as usize] = 0;
                }
                clean.truncate(pos as usize);
            } else {
                clean.push(c);
                self.in_path[c as usize] = clean.len() as u32;
            }
        }
        for &c in &clean {
            self.in_path[c as usize] = 0;
        }
        self.paths[k] = clean;
    }

    /// The octile stretch from `a` to `b` (excluding `a`) into `line`, diagonal steps first when
    /// `diagonal_first`; `false` when a step of it is not a feasible move.
    pub(super) fn octile_stretch(&self, a: Cell, b: Cell, diagonal_first: bool, line: &mut Vec<u32>) -> bool {
        line.clear();
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let diag = dx.abs().min(dy.abs());
        let straight = dx.abs().max(dy.abs()) - diag;
        let ds = (dx.signum(), dy.signum());
        let ss = if dx.abs() > dy.abs() { (dx.signum(), 0) } else { (0, dy.signum()) };
        let (first, n1, second, n2) = if diagonal_first { (ds, diag, ss, straight) } else { (ss, straight, ds, diag) };
        let w = self.map.width();
        let mut c = a;
        for (step, count) in [(first, n1), (second, n2)] {
            for _ in 0..count {
                let next = (c.0 + step.0, c.1 + step.1);
                if !self.cs.step_ok(c, next) {
                    return false;
                }
                c = next;
                line.push((c.1 as usize * w + c.0 as usize) as u32);
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aco::Params;
    use crate::map::GridMap;

    /// The node indices of a polyline through `corners` (straight or diagonal legs).
    fn polyline(map: &GridMap, corners: &[Cell]) -> Vec<u32> {
        let mut route = vec![map.index(corners[0]) as u32];
        for pair in corners.windows(2) {
            let (mut c, b) = (pair[0], pair[1]);
            while c != b {
                c = (c.0 + (b.0 - c.0).signum(), c.1 + (b.1 - c.1).signum());
                route.push(map.index(c) as u32);
            }
        }
        route
    }

    #[test]
    fn relinking_joins_the_good_halves_of_two_routes() {
        // Route A is straight for its first half and detours over the top in its second; route B
        // detours under the bottom first and is straight after. Neither corridor holds the
        // straight line, their union does.
        let map = GridMap::new(40, 21).expect("size");
        let mut colony = Colony::new(&map, &Params::default()).expect("colony");
        let a = polyline(&map, &[(0, 10), (20, 10), (20, 0), (30, 0), (30, 10), (39, 10)]);
        let b = polyline(&map, &[(0, 10), (0, 20), (10, 20), (10, 10), (39, 10)]);
        let (s, t) = (a[0], *a.last().expect("nodes"));
        for route in [&a, &b] {
            let (_, alone) = colony.shortest_in_corridor(route, 1).expect("own corridor");
            assert!(alone > 39.0 + 1e-9, "one route's corridor alone gives {alone}");
        }
        colony.forget_routes();
        colony.remember_routes(&[&a], 1);
        let (_, first) = colony.shortest_in_memory(s, t).expect("memory of A");
        assert!(first > 39.0 + 1e-9);
        colony.remember_routes(&[&b], 1);
        let (route, len) = colony.shortest_in_memory(s, t).expect("memory of A and B");
        assert!((len - 39.0).abs() < 1e-9, "relinked length {len}");
        assert_eq!((route[0], *route.last().expect("nodes")), (s, t));
        // A new run forgets: only B's corridor is left.
        colony.forget_routes();
        colony.remember_routes(&[&b], 1);
        let (_, again) = colony.shortest_in_memory(s, t).expect("memory of B");
        assert!(again > 39.0 + 1e-9, "the memory of the last run was kept: {again}");
    }

    #[test]
    fn a_memory_over_the_label_budget_falls_back_to_the_corridor() {
        // A staircase route on a free map: its corridor of radius 6 holds the straight diagonal
        // (one turn less), which the best-cost search finds when the memory is not searched.
        let map = GridMap::new(30, 30).expect("size");
        let mut colony = Colony::new(&map, &Params::default()).expect("colony");
        let route = polyline(&map, &[(0, 0), (10, 0), (10, 10), (20, 10), (20, 20), (29, 29)]);
        colony.forget_routes();
        colony.remember_routes(&[&route], 6);
        let from_memory = colony.best_cost_in_memory(&route).expect("the memory's best-cost route");
        // As if the memory had been over the budget before: it is not searched again.
        colony.scratch.memory_over_budget = Some(0);
        let from_corridor = colony.best_cost_in_memory(&route).expect("the corridor's best-cost route");
        for found in [&from_memory, &from_corridor] {
            assert_eq!((found[0], *found.last().expect("nodes")), (route[0], *route.last().expect("nodes")));
            assert!(found.windows(2).all(|p| {
                let (a, b) = (map.cell(p[0] as usize), map.cell(p[1] as usize));
                (a.0 - b.0).abs() <= 1 && (a.1 - b.1).abs() <= 1 && a != b
            }));
        }
        let cheaper = colony.cheaper(route.clone(), Some(from_corridor.clone()));
        assert_eq!(cheaper, from_corridor, "the corridor's route costs less than the staircase");
        // A new run searches its memory again.
        colony.forget_routes();
        assert_eq!(colony.scratch.memory_over_budget, None);
    }
}
