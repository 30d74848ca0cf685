//! The configuration space by distance transform against the definition (brute force over every
//! obstacle disc and the border), for any radius, and the incremental `block` against a fresh
//! inflation.

use acotc::map::{Blocked, CSpace, GridMap};
use proptest::prelude::*;

/// Free means: no obstacle cell and no off-map cell within Euclidean distance ≤ r.
fn brute_free(m: &GridMap, r: f64) -> Vec<bool> {
    let (w, h) = (m.width() as i32, m.height() as i32);
    let k = r.floor().min(64.0) as i32;
    (0..m.len())
        .map(|i| {
            let (x, y) = m.cell(i);
            (-k..=k).all(|dy| {
                (-k..=k).all(|dx| {
                    let inside = f64::from(dx * dx + dy * dy) <= r * r + 1e-9;
                    let (nx, ny) = (x + dx, y + dy);
                    let on = nx >= 0 && ny >= 0 && nx < w && ny < h;
                    !inside || (on && !m.is_obstacle((nx, ny)))
                })
            })
        })
        .collect()
}

#[test]
fn distance_transform_inflation_matches_brute_force_at_the_awkward_radii() {
    for (seed, (w, h)) in [(1u64, (9usize, 7usize)), (2, (13, 13)), (3, (20, 6)), (4, (5, 17))] {
        let mut m = GridMap::new(w, h).expect("size");
        m.randomize(0.15, seed);
        for r in [0.0, 0.5, 1.0, 1.42, 2.0, 2.5, 2.9999, 3.0, 3.61, 4.5] {
            let cs = CSpace::with_radius(&m, r);
            assert_eq!(cs.free_mask(), brute_free(&m, r).as_slice(), "{w}×{h} seed {seed} radius {r}");
        }
    }
}

fn arb_map() -> impl Strategy<Value = GridMap> {
    (2usize..14, 2usize..14, 0.0f64..0.3, any::<u64>()).prop_map(|(w, h, density, seed)| {
        let mut m = GridMap::new(w, h).expect("size");
        m.randomize(density, seed);
        m
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn inflation_is_the_definition(m in arb_map(), r in prop_oneof![0.0f64..9.0, Just(1.0), Just(2.0), Just(1e9)]) {
        let cs = CSpace::with_radius(&m, r);
        let want = brute_free(&m, r);
        prop_assert_eq!(cs.free_mask(), want.as_slice());
        for i in 0..m.len() {
            let c = m.cell(i);
            let why = cs.why_blocked(&m, c);
            prop_assert_eq!(why.is_none(), cs.is_free(c));
            if let Some(Blocked::NearObstacle(o)) = why {
                prop_assert!(m.is_obstacle(o));
                let d2 = f64::from((o.0 - c.0).pow(2) + (o.1 - c.1).pow(2));
                prop_assert!(d2 <= r * r + 1e-9);
            }
        }
    }

    #[test]
    fn blocking_equals_inflating_afresh(
        m in arb_map(), r in 0.0f64..4.0, new in prop::collection::vec((0i32..14, 0i32..14), 0..6),
    ) {
        let mut cs = CSpace::with_radius(&m, r);
        let mut with = m.clone();
        let new: Vec<(i32, i32)> = new.into_iter().filter(|&c| m.contains(c)).collect();
        for &c in &new {
            with.set_obstacle(c, true);
        }
        let newly = cs.block(&new);
        let fresh = CSpace::with_radius(&with, r);
        prop_assert_eq!(cs.free_mask(), fresh.free_mask());
        prop_assert_eq!(cs.move_masks(), fresh.move_masks());
        for c in newly {
            prop_assert!(!fresh.is_free(c));
        }
    }
}
