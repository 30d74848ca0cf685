//! Public-API tests of the planner: every route valid in the C-space and never shorter than the
//! optimum; seeded runs deterministic; the paper's claims; dynamic obstacles.

use std::path::Path;

use acotc::aco::{self, Algorithm, Colony, Params, PlanError, Preset};
use acotc::baseline;
use acotc::experiment::rng;
use acotc::map::{CSpace, Cell, GridMap, formats};
use proptest::prelude::*;

fn shipped(name: &str) -> GridMap {
    formats::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("maps").join(name)).expect("shipped map loads")
}

/// Checks a route against the C-space and the optimum; returns its length.
fn check_route(map: &GridMap, path: &[Cell], start: Cell) -> f64 {
    let cs = CSpace::new(map);
    assert_eq!(path.first(), Some(&start), "route starts at the start");
    assert_eq!(path.last(), Some(&map.target()), "route ends at the target");
    let len = cs.route_length(path).unwrap_or_else(|e| panic!("invalid route: {e}"));
    let opt = baseline::optimal(&cs, start, map.target()).expect("a route exists");
    assert!(len >= opt.length - 1e-9, "route {len} shorter than the optimum {}", opt.length);
    let mut seen = std::collections::HashSet::new();
    assert!(path.iter().all(|c| seen.insert(*c)), "route has no cycles");
    len
}

fn random_map(w: usize, h: usize, density: f64, seed: u64, radius: f64) -> GridMap {
    use rand::RngExt;
    let mut r = rng(seed);
    let mut m = GridMap::new(w, h).expect("size");
    for i in 0..m.len() {
        if r.random::<f64>() < density {
            let c = m.cell(i);
            m.set_obstacle(c, true);
        }
    }
    m.set_start((0, 0));
    m.set_target((w as i32 - 1, h as i32 - 1));
    m.set_obstacle((0, 0), false);
    m.set_obstacle((w as i32 - 1, h as i32 - 1), false);
    m.set_robot_radius(radius).expect("radius");
    m
}

fn small_params(algo: Algorithm, smooth: bool) -> Params {
    let mut p = Preset::Exp3b.params();
    p.algorithm = algo;
    p.epochs = 4;
    p.smooth = smooth;
    p
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn routes_are_valid_and_never_beat_the_optimum(
        w in 4usize..24, h in 4usize..24, density in 0.0f64..0.35, seed in 0u64..1000,
        radius in prop::sample::select(vec![0.0, 0.0, 1.0]), saco in any::<bool>(), smooth in any::<bool>(),
    ) {
        let mut map = random_map(w, h, density, seed, 0.0);
        if radius > 0.0 {
            map.set_start((1, 1));
            map.set_target((w as i32 - 2, h as i32 - 2));
            map.set_robot_radius(radius).expect("radius");
        }
        let algo = if saco { Algorithm::Saco } else { Algorithm::Sacodm };
        let params = small_params(algo, smooth);
        let reachable = baseline::optimal(&CSpace::new(&map), map.start(), map.target()).is_some();
        match aco::run(&map, &params, &mut rng(seed), &mut ()) {
            Ok(r) => {
                prop_assert!(reachable);
                let len = check_route(&map, &r.path, map.start());
                prop_assert!((len - r.cost.length).abs() < 1e-9);
                prop_assert!(r.cost.cost >= r.cost.length);
            }
            Err(PlanError::Unreachable { .. } | PlanError::StartBlocked { .. } | PlanError::TargetBlocked { .. }) => {
                prop_assert!(!reachable);
            }
            Err(e) => prop_assert!(false, "unexpected error {e}"),
        }
    }

    #[test]
    fn same_seed_same_run(seed in 0u64..10_000, saco in any::<bool>()) {
        let map = random_map(16, 16, 0.2, seed, 0.0);
        let params = small_params(if saco { Algorithm::Saco } else { Algorithm::Sacodm }, false);
        let a = aco::run(&map, &params, &mut rng(seed), &mut ());
        let b = aco::run(&map, &params, &mut rng(seed), &mut ());
        prop_assert_eq!(a, b);
    }
}

#[test]
fn every_preset_on_every_shipped_map_gives_valid_routes() {
    for name in ["free50.json", "cluttered50.json", "random50.json", "narrow_gap50.json"] {
        let map = shipped(name);
        for preset in Preset::ALL {
            for seed in 0..3 {
                let r = aco::run(&map, &preset.params(), &mut rng(seed), &mut ())
                    .unwrap_or_else(|e| panic!("{name} {preset:?}: {e}"));
                check_route(&map, &r.path, map.start());
                assert!(r.epochs_run >= 1 && r.epochs_run <= preset.params().epochs);
            }
        }
    }
}

#[test]
fn experiment_2_finds_the_free_space_optimum_in_20_of_20() {
    let map = shipped("free50.json");
    let e = acotc::experiment::run_experiment(&map, &Preset::Exp2.params(), 1, 20, &mut ()).expect("runs");
    assert_eq!(e.summary.optimum_found, 20, "{:?}", e.summary);
    // The free-space optimum is the pure diagonal, 46 √2.
    assert!((e.summary.optimal_length - 46.0 * std::f64::consts::SQRT_2).abs() < 1e-9);
}

#[test]
fn saco_walks_far_more_than_sacodm_in_free_space() {
    // Work, not time: ant steps are what the speed-up of §5 is made of.
    let map = shipped("free50.json");
    let steps = |p: Preset| -> u64 {
        (0..10).map(|s| aco::run(&map, &p.params(), &mut rng(s), &mut ()).expect("route").total_steps).sum()
    };
    let (saco, sacodm) = (steps(Preset::Exp1), steps(Preset::Exp2));
    assert!(saco > 10 * sacodm, "SACO {saco} steps vs SACOdm {sacodm}");
}

#[test]
fn unreachable_and_blocked_ends_fail_up_front() {
    let map = shipped("unreachable50.json");
    assert_eq!(
        aco::run(&map, &Preset::Exp1.params(), &mut rng(0), &mut ()),
        Err(PlanError::Unreachable { start: (2, 2), target: (48, 48) })
    );
    let mut map = shipped("narrow_gap50.json");
    assert!(aco::run(&map, &Preset::Exp2.params(), &mut rng(0), &mut ()).is_ok(), "a point robot fits");
    map.set_robot_radius(1.0).expect("radius");
    assert!(matches!(aco::run(&map, &Preset::Exp2.params(), &mut rng(0), &mut ()), Err(PlanError::Unreachable { .. })));
    let mut map = shipped("free50.json");
    map.set_obstacle((2, 2), true);
    let e = aco::run(&map, &Preset::Exp2.params(), &mut rng(0), &mut ()).expect_err("start blocked");
    assert_eq!(e.to_string(), "start (2,2) is blocked: it is an obstacle");
    map.set_obstacle((2, 2), false);
    map.set_robot_radius(3.0).expect("radius");
    let e = aco::run(&map, &Preset::Exp2.params(), &mut rng(0), &mut ()).expect_err("start near border");
    assert!(e.to_string().contains("map border is within its radius"), "{e}");
}

#[test]
fn budget_exhaustion_is_a_clear_error() {
    let map = shipped("cluttered50.json");
    let mut p = Preset::Exp1.params();
    p.max_steps = 10;
    let e = aco::run(&map, &p, &mut rng(0), &mut ()).expect_err("10 steps are not enough");
    assert!(matches!(e, PlanError::BudgetExhausted { steps: 10, .. }), "{e}");
}

#[test]
fn stop_criteria() {
    let map = shipped("free50.json");
    let mut p = Preset::Exp2.params();
    p.epochs = 50;
    let r = aco::run(&map, &p, &mut rng(3), &mut ()).expect("route");
    // The paper's presets stop on criterion c: all ants on one route.
    assert_eq!(r.stop, aco::StopReason::SameRoute);
    p.stop_when_converged = false;
    p.acceptable_cost = Some(1e9);
    let r = aco::run(&map, &p, &mut rng(3), &mut ()).expect("route");
    assert_eq!((r.stop, r.epochs_run), (aco::StopReason::Acceptable, 1));
    p.acceptable_cost = None;
    let r = aco::run(&map, &p, &mut rng(3), &mut ()).expect("route");
    assert_eq!((r.stop, r.epochs_run, r.history.len()), (aco::StopReason::MaxEpochs, 50, 50));
}

#[test]
fn observer_stops_and_cancels() {
    struct StopAfter(usize);
    impl aco::Observer for StopAfter {
        fn epoch(&mut self, r: &aco::EpochRecord) -> aco::Control {
            if r.epoch + 1 >= self.0 { aco::Control::Stop } else { aco::Control::Continue }
        }
    }
    let map = shipped("cluttered50.json");
    let r = aco::run(&map, &Preset::Exp3a.params(), &mut rng(1), &mut StopAfter(2)).expect("route");
    assert_eq!((r.epochs_run, r.stop), (2, aco::StopReason::Observer));
    struct Cancelled;
    impl aco::Observer for Cancelled {
        fn cancelled(&self) -> bool {
            true
        }
    }
    assert_eq!(aco::run(&map, &Preset::Exp1.params(), &mut rng(1), &mut Cancelled), Err(PlanError::Cancelled));
}

#[test]
fn history_keeps_every_ants_route_when_asked() {
    let map = shipped("cluttered50.json");
    let mut p = Preset::Exp3b.params();
    p.keep_routes = true;
    let r = aco::run(&map, &p, &mut rng(5), &mut ()).expect("route");
    for e in &r.history {
        assert_eq!(e.ants.len(), 3);
        for a in &e.ants {
            let path = a.path.as_ref().expect("kept");
            check_route(&map, path, map.start());
            assert!((a.cost.expect("reached").length - baseline::path_length(path)).abs() < 1e-9);
        }
    }
}

#[test]
fn dynamic_obstacle_replans_from_the_robot_cell_with_the_pheromone_kept() {
    let map = shipped("free50.json");
    let params = Preset::Exp2.params();
    let mut colony = Colony::new(&map, &params).expect("colony");
    let first = colony.run(map.start(), &mut rng(1), &mut ()).expect("route");
    // The robot has driven to the 10th cell; an obstacle appears on the route ahead of it.
    let here = first.path[10];
    let ahead: Vec<Cell> = first.path[20..24].to_vec();
    let before = colony.pheromone().to_vec();
    let newly = colony.add_obstacles(&ahead);
    assert!(newly.iter().all(|c| !colony.cspace().is_free(*c)) && !newly.is_empty());
    let free_min = before.iter().copied().fold(f64::INFINITY, f64::min);
    let i = map.index((ahead[0].0 + 1, ahead[0].1));
    assert_eq!(colony.pheromone()[i], free_min, "pheromone around the obstacle set to the map minimum");
    let far = map.index((45, 5));
    assert_eq!(colony.pheromone()[far], before[far], "pheromone elsewhere kept");
    let second = colony.run(here, &mut rng(2), &mut ()).expect("replanned");
    check_route(colony.map(), &second.path, here);
    assert!(second.path.iter().all(|c| !ahead.contains(c)), "the new route avoids the obstacle");
}

#[test]
fn misplaced_obstacles_can_be_taken_off_again() {
    // A robot radius of one cell: an obstacle blocks a disc of cells for it.
    let mut map = shipped("free50.json");
    map.set_robot_radius(1.0).expect("valid radius");
    let params = Preset::Exp2.params();
    let mut colony = Colony::new(&map, &params).expect("colony");
    let fresh = colony.cspace().clone();
    // A reported wall across the whole map seals the target off.
    let wall: Vec<Cell> = (0..50).map(|y| (25, y)).collect();
    colony.add_obstacles(&wall);
    assert!(colony.run((5, 5), &mut rng(1), &mut ()).is_err(), "sealed");
    // Three of its cells were misplaced: taken off, the C-space opens a gap the robot fits.
    let freed = colony.remove_obstacles(&[(25, 29), (25, 30), (25, 31), (10, 10)]);
    assert_eq!(freed, vec![(25, 29), (25, 30), (25, 31)], "only cells that were obstacles are freed");
    assert!(colony.cspace().is_free((25, 30)), "the gap's middle is free for the robot");
    assert!(!colony.cspace().is_free((25, 29)), "its sides are still within the radius of the wall");
    assert!(!colony.cspace().is_free((25, 20)) && !colony.cspace().is_free((24, 20)), "the rest of the wall stays");
    let r = colony.run((5, 5), &mut rng(1), &mut ()).expect("a route through the gap");
    check_route(colony.map(), &r.path, (5, 5));
    // Taking everything off gives back the C-space the map started with.
    colony.remove_obstacles(&wall);
    assert_eq!(colony.cspace().free_mask(), fresh.free_mask());
}

#[test]
fn observer_sees_the_pheromone_after_every_epoch() {
    struct Field(Vec<Vec<f64>>);
    impl aco::Observer for Field {
        fn pheromone(&mut self, epoch: usize, tau: &[f64]) {
            assert_eq!(epoch, self.0.len());
            self.0.push(tau.to_vec());
        }
    }
    let map = shipped("cluttered50.json");
    let mut colony = Colony::new(&map, &Preset::Exp3a.params()).expect("colony");
    let mut seen = Field(Vec::new());
    let r = colony.run(map.start(), &mut rng(2), &mut seen).expect("route");
    assert_eq!(seen.0.len(), r.epochs_run);
    assert_eq!(seen.0.last().map(Vec::as_slice), Some(colony.pheromone()));
    // Evaporation: a cell no ant visited keeps τ0 · (1 − ρ)^epochs.
    let untouched = map.index((49, 0));
    let p = Preset::Exp3a.params();
    let want = p.tau0 * (1.0 - p.rho).powi(r.epochs_run as i32);
    assert!((colony.pheromone()[untouched] - want).abs() < 1e-12 || colony.pheromone()[untouched] > want);
}
