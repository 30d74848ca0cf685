//! The clearance layer: a cost that decays with the distance to the nearest obstacle,
//! and its weight `clearance` in the colony parameters (0 = as before).

use acotc::aco::{self, Params};
use acotc::map::{CSpace, ClearanceLayer, GridMap, formats};
use rand::SeedableRng;

fn shipped(name: &str) -> GridMap {
    formats::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("maps").join(name)).expect("map")
}

/// The recommended colony, length first: the clearance term is weighed against the length (with
/// the fuzzy objective the weight-0 route is the best-cost one, which already turns away from
/// some walls, so the comparison would measure the objective, not the weight).
fn plan(map: &GridMap, clearance: f64, seed: u64) -> aco::RunResult {
    let params = Params { clearance, objective: aco::Objective::Length, ..Params::recommended(aco::Algorithm::Mmas) };
    aco::run(map, &params, &mut rand_pcg::Pcg64::seed_from_u64(seed), &mut ()).expect("a route")
}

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

/// With a weight the colony's routes keep off the walls: on the shipped cluttered and random
/// maps (radius 0 and 1) and several seeds, a weight of 1 leaves at most half the length beside
/// an obstacle that weight 0 does, every route stays valid in the C-space, at most 15 % longer
/// than the optimum, and the cost's clearance part is the weight times the layer's penalty.
#[test]
fn a_weight_keeps_the_route_off_the_walls_at_a_small_price() {
    for name in ["cluttered50.json", "random50.json"] {
        for radius in [0.0, 1.0] {
            let mut map = shipped(name);
            map.set_robot_radius(radius).expect("radius");
            let cs = CSpace::new(&map);
            let layer = ClearanceLayer::new(&map, acotc::map::DEFAULT_DECAY_CELLS);
            let Some(optimum) = acotc::baseline::optimal(&cs, map.start(), map.target()).map(|o| o.length) else {
                assert!(radius > 0.0, "{name} is reachable for a point robot");
                continue;
            };
            let (mut tight0, mut tight1) = (0.0, 0.0);
            for seed in 1..=4 {
                let plain = plan(&map, 0.0, seed);
                let kept = plan(&map, 1.0, seed);
                assert_eq!(plain.cost.clearance, 0.0);
                for r in [&plain, &kept] {
                    let len = cs.route_length(&r.path).expect("a valid route");
                    assert!((len - r.cost.length).abs() < 1e-9);
                    assert!(len <= 1.15 * optimum, "{name} r {radius} seed {seed}: {len} against {optimum}");
                }
                // The exact optimum of the weighted length bounds the colony from below, and is
                // no worse than the shortest route judged the same way.
                let best = acotc::baseline::optimal_with_clearance(&cs, &layer, 1.0, map.start(), map.target())
                    .expect("reachable");
                let weighted = |p: &[acotc::map::Cell]| acotc::map::route_length(p) + layer.route_penalty(p);
                let shortest = acotc::baseline::optimal(&cs, map.start(), map.target()).expect("reachable");
                assert!(cs.route_length(&best.path).is_ok());
                assert!(weighted(&best.path) <= weighted(&shortest.path) + 1e-6);
                assert!(kept.cost.length + kept.cost.clearance >= weighted(&best.path) - 1e-6, "{name} seed {seed}");
                let expected = layer.route_penalty(&kept.path);
                assert!((kept.cost.clearance - expected).abs() < 1e-6, "{} against {expected}", kept.cost.clearance);
                tight0 += layer.tight_share(&plain.path);
                tight1 += layer.tight_share(&kept.path);
            }
            assert!(
                tight1 <= 0.5 * tight0 + 1e-9,
                "{name} radius {radius}: beside the walls {tight1} against {tight0}"
            );
        }
    }
}

/// Replanning keeps the layer up to date: an obstacle added on the route pushes the clearance
/// penalty up around it, and the replanned route's clearance part still matches the layer of
/// the map as it is now.
#[test]
fn the_layer_follows_added_and_removed_obstacles() {
    let map = shipped("random50.json");
    let params = Params { clearance: 1.0, ..Params::recommended(aco::Algorithm::Mmas) };
    let mut colony = aco::Colony::new(&map, &params).expect("colony");
    let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
    let first = colony.run(map.start(), &mut rng, &mut ()).expect("route");
    let block: Vec<_> = first.path[first.path.len() / 2..].iter().take(2).copied().collect();
    colony.add_obstacles(&block);
    let again = colony.run(map.start(), &mut rng, &mut ()).expect("route");
    assert!(again.path.iter().all(|c| !block.contains(c)));
    let layer = ClearanceLayer::new(colony.map(), acotc::map::DEFAULT_DECAY_CELLS);
    assert!((again.cost.clearance - layer.route_penalty(&again.path)).abs() < 1e-6);
    colony.remove_obstacles(&block);
    let back = colony.run(map.start(), &mut rng, &mut ()).expect("route");
    let layer = ClearanceLayer::new(&map, acotc::map::DEFAULT_DECAY_CELLS);
    assert!((back.cost.clearance - layer.route_penalty(&back.path)).abs() < 1e-6);
}

/// `acotc run --clearance W`: the JSON has the clearance part and the share beside the walls
/// (of the colony's route and of the optimal one); a bad weight is refused with its range.
#[test]
fn the_run_command_takes_a_clearance_weight() {
    let exe = env!("CARGO_BIN_EXE_acotc");
    let map = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/cluttered50.json");
    let run = |w: &str| -> serde_json::Value {
        let out = std::process::Command::new(exe)
            .args(["run", map.to_str().expect("utf-8"), "--seed", "3", "--json", "--clearance", w])
            .output()
            .expect("runs");
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).expect("json")
    };
    let (plain, kept) = (run("0"), run("2"));
    assert_eq!(plain["clearance"], 0.0);
    assert!(kept["clearance"].as_f64().expect("number") > 0.0);
    assert_eq!(kept["params"]["clearance"], 2.0);
    let share = |v: &serde_json::Value| v["tight_share"].as_f64().expect("number");
    assert!(share(&kept) < share(&plain), "{} against {}", share(&kept), share(&plain));
    assert!(plain["optimal_tight_share"].as_f64().is_some());
    assert!(plain["weighted_gap_percent"].is_null());
    let gap = kept["weighted_gap_percent"].as_f64().expect("a weighted optimum");
    assert!(gap >= -1e-6, "the colony beat the exact optimum: {gap}");
    for bad in ["-1", "nan", "101"] {
        let out = std::process::Command::new(exe)
            .args(["run", map.to_str().expect("utf-8"), &format!("--clearance={bad}")])
            .output()
            .expect("runs");
        assert_eq!(out.status.code(), Some(2), "{bad}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--clearance") && err.contains("[0, 100]"), "{bad}: {err}");
    }
}
