//! Public-API tests of `acotc::fuzzy`: invariants checked with proptest.

use acotc::fuzzy::{
    Fis, FuzzyError, Mf, PathCost, Rule, Term, Variable, effort, paper_fis, r, reshape, route_length, sample_variable,
    straight_line, surface,
};
use proptest::prelude::*;

/// Any f64, including NaN and the infinities.
fn any_x() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -1e6..1e6_f64,
        1 => prop::num::f64::ANY,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
    ]
}

/// `n` ordered finite points.
fn sorted(n: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-1e6..1e6_f64, n).prop_map(|mut v| {
        v.sort_by(f64::total_cmp);
        v
    })
}

fn any_mf() -> impl Strategy<Value = Mf> {
    prop_oneof![
        sorted(3).prop_map(|p| Mf::Triangle { a: p[0], b: p[1], c: p[2] }),
        sorted(4).prop_map(|p| Mf::Trapezoid { a: p[0], b: p[1], c: p[2], d: p[3] }),
    ]
}

/// An 8-connected route: a start cell and a list of direction indices.
fn any_route() -> impl Strategy<Value = Vec<(i32, i32)>> {
    const DIRS: [(i32, i32); 8] = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)];
    ((-100..100_i32), (-100..100_i32), prop::collection::vec(0..8_usize, 0..200)).prop_map(|(x0, y0, dirs)| {
        let mut route = vec![(x0, y0)];
        let (mut x, mut y) = (x0, y0);
        for d in dirs {
            x += DIRS[d].0;
            y += DIRS[d].1;
            route.push((x, y));
        }
        route
    })
}

proptest! {
    // Pure tests: no regression files are written.
    #![proptest_config(ProptestConfig { failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mf_degree_in_unit_interval(mf in any_mf(), x in any_x()) {
        mf.validate().expect("ordered finite points are valid");
        let d = mf.degree(x);
        prop_assert!((0.0..=1.0).contains(&d), "{mf:?} at {x}: {d}");
        let (lo, hi) = mf.support();
        if !(x >= lo && x <= hi) {
            prop_assert_eq!(d, 0.0);
        }
    }

    #[test]
    fn fis_output_in_universe(e in any_x(), d in any_x(), k in 0.0..=1.0_f64) {
        let base = paper_fis();
        let tuned = reshape(&base, k);
        for f in [&base, &tuned] {
            let (lo, hi) = f.output().range;
            let y = f.evaluate(&[e, d]);
            prop_assert!(y >= lo && y <= hi, "k = {k}, inputs ({e}, {d}) gave {y}");
        }
    }

    #[test]
    fn tuned_mfs_stay_valid_and_in_order(k in -1.0..2.0_f64) {
        let base = paper_fis();
        let tuned = reshape(&base, k);
        prop_assert_eq!(tuned.output(), base.output());
        for (a, b) in base.inputs().iter().zip(tuned.inputs()) {
            prop_assert_eq!(a.range, b.range);
            for (ta, tb) in a.terms.iter().zip(&b.terms) {
                prop_assert!(tb.mf.validate().is_ok());
                // Points inside the range stay inside it.
                for p in tb.mf.points() {
                    prop_assert!(p >= a.range.0 && p <= a.range.1);
                }
                prop_assert_eq!(ta.name.clone(), tb.name.clone());
            }
        }
    }

    #[test]
    fn effort_non_negative(route in any_route()) {
        let e = effort(&route);
        prop_assert!(e.is_finite() && e >= 0.0);
        // A turn costs at most 4 · 2 = 8, and a route of n cells has at most n − 2 turns.
        prop_assert!(e <= 8.0 * route.len().saturating_sub(2) as f64 + 1e-9);
    }

    #[test]
    fn cost_at_least_length(route in any_route(), k in 0.0..=1.0_f64) {
        let pc = PathCost::paper(k);
        let d0 = straight_line(route[0], *route.last().expect("routes have a start cell"));
        let parts = pc.evaluate(&route, d0);
        prop_assert!(parts.cost >= parts.length);
        prop_assert!((parts.length - route_length(&route)).abs() < 1e-9);
        prop_assert!(parts.fuzzy_weight >= 0.0);
        prop_assert!(parts.fuzzy_weight <= 0.5 * d0.max(1.0) + 1e-9);
        prop_assert!(parts.cost.is_finite());
    }

    #[test]
    fn route_never_shorter_than_straight_line(route in any_route()) {
        let d0 = straight_line(route[0], *route.last().expect("routes have a start cell"));
        prop_assert!(route_length(&route) >= d0 - 1e-9);
    }
}

#[test]
fn k_half_is_identity_through_public_api() {
    let base = paper_fis();
    assert_eq!(reshape(&base, 0.5), base);
    assert_eq!(r(0.5), 1.0);
    assert!((r(0.75) - 1.836_718_75).abs() < 1e-12);
    assert_eq!(r(1.0), 3.0);
}

#[test]
fn custom_fis_and_path_cost_errors() {
    let tri = |a, b, c| Mf::triangle(a, b, c).expect("ordered");
    let x = Variable::new("x", (0.0, 1.0), vec![Term::new("all", tri(0.0, 0.5, 1.0))]);
    let y = Variable::new("y", (0.0, 1.0), vec![Term::new("mid", tri(0.0, 0.5, 1.0))]);
    let one = Fis::new(vec![x], y, vec![Rule::new(vec![0], 0)]).expect("valid");
    assert!((one.evaluate(&[0.3]) - 0.5).abs() < 1e-9);
    assert_eq!(PathCost::new(one.clone(), 0.75), Err(FuzzyError::NotPathCost { found: 1 }));
    // A one-input surface has a single row.
    let s = surface(&one, 5, 5);
    assert_eq!((s.xs.len(), s.ys.len(), s.z.len()), (5, 1, 5));
}

#[test]
fn plots_sample_every_term() {
    let pc = PathCost::default();
    for (base, tuned) in pc.base_fis().inputs().iter().zip(pc.fis().inputs()) {
        assert_eq!(sample_variable(base, 101).len(), 5);
        assert_eq!(sample_variable(tuned, 101).len(), 5);
    }
    let before = surface(pc.base_fis(), 21, 21);
    let after = surface(pc.fis(), 21, 21);
    assert_eq!(before.z.len(), 441);
    assert_ne!(before, after, "STA with k = 0.75 changes the surface (Figs. 9, 10)");
}

#[test]
fn json_roundtrip_of_the_paper_fis() {
    let f = PathCost::default().fis().clone();
    let json = serde_json::to_string(&f).expect("serialisable");
    let g: Fis = serde_json::from_str(&json).expect("valid");
    // serde_json's default float parsing may differ from the printed value in the last bit.
    assert_eq!(g.rules(), f.rules());
    for (a, b) in f.inputs().iter().zip(g.inputs()) {
        for (ta, tb) in a.terms.iter().zip(&b.terms) {
            for (pa, pb) in ta.mf.points().iter().zip(tb.mf.points()) {
                assert!((pa - pb).abs() < 1e-12);
            }
        }
    }
    for &(e, d) in &[(0.0, 1.0), (0.2, 1.4), (0.5, 2.7)] {
        assert!((f.evaluate(&[e, d]) - g.evaluate(&[e, d])).abs() < 1e-9);
    }
}
