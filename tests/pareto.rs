//! The exact Pareto front of (length, effort) and the cost bounds, checked against brute-force
//! enumeration of every simple route on small maps.

use acotc::fuzzy::{self, PathCost};
use acotc::map::{CSpace, Cell, DIRS, GridMap, Moves};
use acotc::pareto::{self, CostReference, Front, FrontOptions};
use proptest::prelude::*;

const EPS: f64 = 1e-9;

/// Every simple route from `s` to `t` as (length, effort, cost); `None` past `cap` routes.
fn enumerate(cs: &CSpace, s: Cell, t: Cell, cost: &PathCost, cap: usize) -> Option<Vec<(f64, f64, f64)>> {
    let d0 = fuzzy::straight_line(s, t);
    let (w, h) = (cs.width() as i32, cs.height() as i32);
    let mut seen = vec![false; (w * h) as usize];
    let mut path = vec![s];
    let mut out = Vec::new();
    seen[(s.1 * w + s.0) as usize] = true;
    #[allow(clippy::too_many_arguments)]
    fn dfs(
        cs: &CSpace,
        t: Cell,
        w: i32,
        seen: &mut [bool],
        path: &mut Vec<Cell>,
        out: &mut Vec<(f64, f64, f64)>,
        cost: &PathCost,
        d0: f64,
        cap: usize,
    ) -> bool {
        let at = *path.last().expect("non-empty");
        if at == t {
            let c = cost.evaluate(path, d0);
            out.push((c.length, c.effort, c.cost));
            return out.len() <= cap;
        }
        for (dx, dy) in DIRS {
            let n = (at.0 + dx, at.1 + dy);
            if !cs.step_ok(at, n) || seen[(n.1 * w + n.0) as usize] {
                continue;
            }
            seen[(n.1 * w + n.0) as usize] = true;
            path.push(n);
            let go_on = dfs(cs, t, w, seen, path, out, cost, d0, cap);
            path.pop();
            seen[(n.1 * w + n.0) as usize] = false;
            if !go_on {
                return false;
            }
        }
        true
    }
    let _ = h;
    dfs(cs, t, w, &mut seen, &mut path, &mut out, cost, d0, cap).then_some(out)
}

fn is_simple(path: &[Cell]) -> bool {
    let mut v = path.to_vec();
    v.sort_unstable();
    v.windows(2).all(|p| p[0] != p[1])
}

/// The checks of the issue: the front against the enumeration, the bound below every route.
/// Returns whether the map was small enough to enumerate.
fn check(cs: &CSpace, s: Cell, t: Cell, cost: &PathCost) -> Result<bool, TestCaseError> {
    let Some(all) = enumerate(cs, s, t, cost, 400_000) else {
        return Ok(false); // too many routes to enumerate: not a small map
    };
    let got = pareto::front(cs, s, t, &FrontOptions::default(), &mut |_| true);
    if all.is_empty() {
        prop_assert!(got.is_err(), "no route, but a front: {got:?}");
        return Ok(true);
    }
    let front: Front = got.map_err(|e| TestCaseError::fail(e.to_string()))?;
    // Each front point: a valid simple route with the claimed length and effort.
    for p in &front.points {
        let len = cs.route_length(&p.path).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!((len - p.length).abs() < EPS);
        prop_assert!((fuzzy::effort(&p.path) - p.effort).abs() < EPS);
        prop_assert!(is_simple(&p.path), "front route revisits a cell: {:?}", p.path);
        prop_assert_eq!((p.path[0], *p.path.last().expect("ends")), (s, t));
    }
    for w in front.points.windows(2) {
        prop_assert!(w[0].length < w[1].length - EPS && w[0].effort > w[1].effort + EPS);
    }
    // Every enumerated route is dominated by or equal to a front point …
    for &(l, e, _) in &all {
        prop_assert!(
            front.points.iter().any(|p| p.length <= l + EPS && p.effort <= e + EPS),
            "route ({l}, {e}) is not dominated by the front {:?}",
            front.points.iter().map(|p| (p.length, p.effort)).collect::<Vec<_>>()
        );
    }
    // … and every front point is the (length, effort) of an enumerated route that nothing dominates.
    let pareto_set: Vec<(f64, f64)> = {
        let mut v: Vec<(f64, f64)> = all
            .iter()
            .filter(|&&(l, e, _)| {
                !all.iter().any(|&(l2, e2, _)| l2 <= l + EPS && e2 <= e + EPS && (l2 < l - EPS || e2 < e - EPS))
            })
            .map(|&(l, e, _)| (l, e))
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v.dedup_by(|a, b| (a.0 - b.0).abs() < EPS && (a.1 - b.1).abs() < EPS);
        v
    };
    prop_assert_eq!(pareto_set.len(), front.points.len());
    for (p, q) in front.points.iter().zip(&pareto_set) {
        prop_assert!((p.length - q.0).abs() < EPS && (p.effort - q.1).abs() < EPS);
    }
    // The best cost over the front, and the bound below every route.
    let d0 = fuzzy::straight_line(s, t);
    let r = CostReference::new(&front, cost, d0).expect("a front");
    let least = all.iter().map(|x| x.2).fold(f64::INFINITY, f64::min);
    prop_assert!(r.lower_bound <= least + 1e-12, "bound {} above the cheapest route {least}", r.lower_bound);
    prop_assert!(r.lower_bound <= r.best_cost);
    let front_least = front.points.iter().map(|p| cost.evaluate(&p.path, d0).cost).fold(f64::INFINITY, f64::min);
    prop_assert!((r.best_cost - front_least).abs() < 1e-12);
    prop_assert!(cs.route_length(&r.path).is_ok());
    prop_assert!((cost.evaluate(&r.path, d0).cost - r.best_cost).abs() < 1e-12);
    if r.exact {
        prop_assert!(least >= r.best_cost - 1e-6 * r.best_cost, "exact, yet a route costs {least} < {}", r.best_cost);
    }
    Ok(true)
}

fn map_from(rows: &[&str]) -> GridMap {
    let mut m = GridMap::new(rows[0].len(), rows.len()).expect("size");
    for (y, row) in rows.iter().enumerate() {
        for (x, ch) in row.chars().enumerate() {
            m.set_obstacle((x as i32, y as i32), ch == '#');
        }
    }
    m
}

#[test]
fn small_maps_match_the_enumeration() {
    let maps: [(&[&str], Cell, Cell); 4] = [
        (&["....", "....", "....", "...."], (0, 0), (3, 3)),
        (&[".....", ".##..", "...#.", ".#...", "....."], (0, 0), (4, 4)),
        (&["......", ".####.", "......", ".####.", "......"], (0, 2), (5, 2)),
        (&["..#...", "..#.#.", "....#.", "##.##.", "......"], (0, 0), (5, 0)),
    ];
    for (rows, s, t) in maps {
        for rule in Moves::ALL {
            let m = map_from(rows).with_moves(rule);
            for k in [0.0, 0.5, 0.75, 1.0] {
                let ok = check(&CSpace::new(&m), s, t, &PathCost::paper(k)).expect("front matches");
                assert!(ok, "{rows:?} enumerated under {rule}");
            }
        }
    }
}

#[test]
fn the_paper_experiment_3_front() {
    // maps/cluttered50.json, (2,2) → (48,48), k 0.75: 18 Pareto routes, the best a shortest route.
    let m = acotc::map::formats::load(std::path::Path::new("maps/cluttered50.json")).expect("map");
    let cs = CSpace::new(&m);
    let (front, r) =
        pareto::reference(&cs, (2, 2), (48, 48), &PathCost::paper(0.75), &FrontOptions::default(), &mut |_| true)
            .expect("front");
    assert_eq!(front.points.len(), 18);
    let shortest = acotc::baseline::optimal(&cs, (2, 2), (48, 48)).expect("route").length;
    assert!((front.points[0].length - shortest).abs() < EPS);
    assert!((r.length - shortest).abs() < EPS && (r.effort - 10.690).abs() < 1e-3);
    assert!((r.best_cost - 84.550).abs() < 1e-3 && r.exact, "{r:?}");
}

#[test]
fn a_loaded_fis_is_bounded_too() {
    // An FIS whose weight falls as the route gets longer: the bound must not assume monotony.
    use acotc::fuzzy::{Fis, Mf, Rule, Term, Variable};
    let tri = |a, b, c| Mf::triangle(a, b, c).expect("mf");
    let effort = Variable::new(
        "Effort",
        (0.0, 0.6),
        vec![Term::new("lo", tri(0.0, 0.0, 0.6)), Term::new("hi", tri(0.0, 0.6, 0.6))],
    );
    let distance = Variable::new(
        "Distance",
        (1.0, 3.0),
        vec![Term::new("short", tri(1.0, 1.0, 3.0)), Term::new("long", tri(1.0, 3.0, 3.0))],
    );
    let weight = Variable::new(
        "Weight",
        (0.0, 2.0),
        vec![Term::new("low", tri(0.0, 0.0, 2.0)), Term::new("high", tri(0.0, 2.0, 2.0))],
    );
    let rules =
        vec![Rule::new(vec![0, 0], 1), Rule::new(vec![0, 1], 0), Rule::new(vec![1, 0], 1), Rule::new(vec![1, 1], 0)];
    let fis = Fis::new(vec![effort, distance], weight, rules).expect("fis");
    let cost = PathCost::new(fis, 0.5).expect("cost");
    let m = map_from(&[".....", ".#...", "...#.", ".#...", "....."]);
    assert!(check(&CSpace::new(&m), (0, 0), (4, 4), &cost).expect("bounded"));
}

fn arb_map() -> impl Strategy<Value = GridMap> {
    (3usize..=5, 3usize..=5, proptest::collection::vec(0u8..10, 25)).prop_map(|(w, h, cells)| {
        let mut m = GridMap::new(w, h).expect("size");
        for y in 0..h {
            for x in 0..w {
                m.set_obstacle((x as i32, y as i32), cells[y * 5 + x] < 3);
            }
        }
        m.set_obstacle((0, 0), false);
        m.set_obstacle((w as i32 - 1, h as i32 - 1), false);
        m
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_small_maps_match_the_enumeration(
        m in arb_map(),
        k in prop_oneof![Just(0.5), Just(0.75), 0.0f64..1.0],
        rule in prop::sample::select(Moves::ALL.to_vec()),
    ) {
        let t = (m.width() as i32 - 1, m.height() as i32 - 1);
        check(&CSpace::new(&m.with_moves(rule)), (0, 0), t, &PathCost::paper(k))?;
    }
}
