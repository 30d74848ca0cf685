//! The clearance layer (issue 10): a cost that decays with the distance to the nearest obstacle,
//! and its weight `clearance` in the colony parameters (0 = as before).

use acotc::aco::Params;
use acotc::map::{CSpace, ClearanceLayer, formats};

#[test]
fn the_penalty_is_one_at_the_cspace_border_and_falls_away_from_it() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/cluttered50.json");
    let mut map = formats::load(&path).expect("map");
    map.set_robot_radius(1.0).expect("radius");
    let cs = CSpace::new(&map);
    let layer = ClearanceLayer::new(&map, 1.0);
    for i in 0..map.len() {
        let c = map.cell(i);
        let p = layer.penalty(c);
        assert!((0.0..=1.0).contains(&p), "{c:?}: {p}");
        if !cs.is_free(c) {
            assert_eq!(p, 1.0, "{c:?} is inside the C-space border");
        }
        for n in [(c.0 + 1, c.1), (c.0, c.1 + 1)] {
            if map.contains(n) && layer.distance(n) > layer.distance(c) {
                assert!(layer.penalty(n) <= layer.penalty(c), "{c:?} → {n:?}");
            }
        }
    }
}

#[test]
fn the_weight_defaults_to_zero_and_is_checked() {
    assert_eq!(Params::default().clearance, 0.0);
    for p in acotc::aco::Preset::ALL {
        assert_eq!(p.params().clearance, 0.0, "{p:?}");
    }
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let e = Params { clearance: bad, ..Params::default() }.validate().expect_err("rejected");
        assert!(e.to_string().contains("clearance"), "{e}");
    }
    assert!(Params { clearance: 2.5, ..Params::default() }.validate().is_ok());
    // The cost term: weight 0 leaves the parts as they were, bit for bit.
    let cost = acotc::fuzzy::PathCost::default();
    let parts = cost.evaluate(&[(0, 0), (1, 1), (2, 1)], 2.2);
    assert_eq!(parts.with_clearance(0.0, 3.0), parts);
    assert_eq!(parts.with_clearance(2.0, 3.0).cost, parts.cost + 6.0);
}
