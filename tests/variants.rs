//! The colony variants (SACO, SACOdm, MMAS, ACS) at their recommended settings: valid routes on
//! maps with rooms, walls and traps, seeded determinism, exploration that does not collapse, and
//! more budget never buying a worse set of routes. Pure colonies (the ants alone,
//! [`Params::pure`]): no helper runs (the colony's own counter says so), their routes are valid on
//! the same maps, a larger budget does not buy a worse mean, and the ablation ladder adds one
//! helper per row in the configured order.

use std::path::{Path, PathBuf};

use acotc::aco::{self, Algorithm, Colony, Convergence, HELPER_NAMES, Params, Preset};
use acotc::baseline;
use acotc::experiment::rng;
use acotc::map::formats::{self, scen};
use acotc::map::{CSpace, Cell, GridMap};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests").join("data").join(name)
}

/// Every `step`-th query of a scenario file, on its map.
fn queries(map: &str, scen_file: &str, step: usize) -> (GridMap, Vec<(Cell, Cell, f64)>) {
    let m = formats::load(&data(map)).expect("map loads");
    let text = std::fs::read_to_string(data(scen_file)).expect("scenario file");
    let qs = scen::parse(&text, &data(scen_file)).expect("scenarios parse");
    (m, qs.iter().step_by(step).map(|s| (s.start, s.goal, s.optimal)).collect())
}

/// Runs `params` from `s` to `t`; checks the route against the C-space, and that no helper ran
/// when the settings are pure; returns the run and length / optimum.
fn checked_run(map: &GridMap, s: Cell, t: Cell, optimal: f64, params: &Params, seed: u64) -> (aco::RunResult, f64) {
    let mut m = map.clone();
    m.set_start(s);
    m.set_target(t);
    let r = aco::run(&m, params, &mut rng(seed), &mut ()).unwrap_or_else(|e| panic!("{s:?} → {t:?}: {e}"));
    let cs = CSpace::new(&m);
    assert_eq!(r.path.first(), Some(&s));
    assert_eq!(r.path.last(), Some(&t));
    let len = cs.route_length(&r.path).unwrap_or_else(|e| panic!("invalid route {s:?} → {t:?}: {e}"));
    assert!((len - r.cost.length).abs() < 1e-6, "reported length {} vs walked {len}", r.cost.length);
    assert!(len >= optimal - 1e-6, "route {len} shorter than the optimum {optimal}");
    let mut seen = std::collections::HashSet::new();
    assert!(r.path.iter().all(|c| seen.insert(*c)), "route has no cycles");
    if params.is_pure() {
        assert_eq!(r.helper_calls, aco::HelperCalls::default(), "a pure run calls no helper ({s:?} → {t:?})");
    }
    (r, len / optimal)
}

/// [`checked_run`]'s length / optimum.
fn ratio(map: &GridMap, s: Cell, t: Cell, optimal: f64, params: &Params, seed: u64) -> f64 {
    checked_run(map, s, t, optimal, params, seed).1
}

fn mean(xs: &[f64]) -> f64 {
    xs.iter().sum::<f64>() / xs.len() as f64
}

/// Maps with rooms, walls, traps and mazes: (map, scenario file, every n-th query).
const SETS: [(&str, &str, usize); 5] = [
    ("traps/rooms64.map", "traps/rooms64.map.scen", 8),
    ("traps/walls50.map", "traps/walls50.map.scen", 8),
    ("traps/traps50.map", "traps/traps50.map.scen", 8),
    ("maze-32-32-2.map", "maze-32-32-2-random-1.scen", 60),
    ("room-32-32-4.map", "room-32-32-4-random-1.scen", 60),
];

#[test]
fn every_variant_gives_valid_routes_on_rooms_walls_traps_and_mazes() {
    for algo in Algorithm::ALL {
        let params = Params { epochs: 6, ..Params::recommended(algo) };
        for (map, sc, step) in SETS {
            let (m, qs) = queries(map, sc, step);
            for (i, &(s, t, opt)) in qs.iter().enumerate() {
                let r = ratio(&m, s, t, opt, &params, i as u64);
                assert!(r.is_finite(), "{} on {map}", algo.name());
            }
        }
    }
}

#[test]
fn seeded_runs_of_every_variant_are_deterministic() {
    let (m, qs) = queries("traps/traps50.map", "traps/traps50.map.scen", 10);
    let (s, t, _) = qs[0];
    let mut map = m.clone();
    map.set_start(s);
    map.set_target(t);
    for algo in Algorithm::ALL {
        let p = Params { epochs: 5, ..Params::recommended(algo) };
        let a = aco::run(&map, &p, &mut rng(7), &mut ()).expect("route");
        let b = aco::run(&map, &p, &mut rng(7), &mut ()).expect("route");
        assert_eq!(a, b, "{} is not deterministic", algo.name());
    }
}

#[test]
fn a_larger_budget_never_gives_a_worse_set_of_routes() {
    let (m, qs) = queries("traps/rooms64.map", "traps/rooms64.map.scen", 4);
    let small = Params::default();
    let large = Params { ants: 10, epochs: 30, ..Params::default() };
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for (i, &(s, t, opt)) in qs.iter().enumerate() {
        a.push(ratio(&m, s, t, opt, &small, i as u64));
        b.push(ratio(&m, s, t, opt, &large, i as u64));
    }
    let (ma, mb) = (mean(&a), mean(&b));
    assert!(mb <= ma + 1e-9, "larger budget mean ratio {mb} vs defaults {ma}");
    let (wa, wb) = (a.iter().copied().fold(0.0, f64::max), b.iter().copied().fold(0.0, f64::max));
    assert!(wb <= wa + 1e-9, "larger budget worst ratio {wb} vs defaults {wa}");
}

#[test]
fn the_recommended_colony_beats_the_paper_setting_on_traps() {
    // The paper's Exp. 3(b) colony on generated walls and traps, against the recommended MMAS.
    let mut paper = Vec::new();
    let mut ours = Vec::new();
    for (map, sc) in [("traps/walls50.map", "traps/walls50.map.scen"), ("traps/traps50.map", "traps/traps50.map.scen")]
    {
        let (m, qs) = queries(map, sc, 4);
        for (i, &(s, t, opt)) in qs.iter().enumerate() {
            paper.push(ratio(&m, s, t, opt, &Preset::Exp3b.params(), i as u64));
            ours.push(ratio(&m, s, t, opt, &Params::default(), i as u64));
        }
    }
    assert!(mean(&ours) < mean(&paper), "recommended {} vs Exp. 3(b) {}", mean(&ours), mean(&paper));
    assert!(mean(&ours) < 1.02, "recommended mean ratio {} on walls and traps", mean(&ours));
}

#[test]
fn exploration_does_not_collapse_after_the_first_epoch() {
    // The paper's literal criterion stops as soon as all ants agree; the pheromone rule waits
    // until the field has converged, so a soft colony keeps exploring.
    let (m, qs) = queries("traps/walls50.map", "traps/walls50.map.scen", 5);
    let (s, t, _) = qs[1];
    let mut map = m.clone();
    map.set_start(s);
    map.set_target(t);
    let p = Params { algorithm: Algorithm::Sacodm, epochs: 20, ..Params::recommended(Algorithm::Sacodm) };
    assert_eq!(p.convergence, Convergence::Pheromone);
    let r = aco::run(&map, &p, &mut rng(3), &mut ()).expect("route");
    assert!(r.epochs_run > 1, "stopped after {} epoch(s): {:?}", r.epochs_run, r.stop);
    // The walks themselves (before the shortcut and the local search straighten them) differ
    // between ants, also when they escape a dead end.
    let keep = Params { keep_routes: true, ants: 6, epochs: 1, local_search: 0, smooth: false, ..p };
    let r = aco::run(&map, &keep, &mut rng(3), &mut ()).expect("route");
    let routes: Vec<_> = r.history[0].ants.iter().filter_map(|a| a.path.clone()).collect();
    assert!(routes.len() >= 2, "ants reached the target");
    assert!(routes.iter().any(|q| *q != routes[0]), "all six ants walked the same route");
}

#[test]
fn mmas_keeps_the_pheromone_between_its_bounds() {
    let (m, qs) = queries("traps/rooms64.map", "traps/rooms64.map.scen", 10);
    let (s, t, _) = qs[0];
    let mut map = m.clone();
    map.set_start(s);
    map.set_target(t);
    let p = Params::recommended(Algorithm::Mmas);
    let mut colony = Colony::new(&map, &p).expect("colony");
    colony.run(s, &mut rng(1), &mut ()).expect("route");
    let free = colony.cspace().free_mask();
    let taus: Vec<f64> = colony.pheromone().iter().zip(free).filter(|(_, f)| **f).map(|(t, _)| *t).collect();
    let (lo, hi) = taus.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &t| (lo.min(t), hi.max(t)));
    assert!(lo > 0.0 && hi.is_finite());
    // τmax / τmin from p_best = 0.05: bounded, far from the 1e-12 floor of unbounded evaporation.
    assert!(hi / lo < 1e4, "τ spans {lo} … {hi}");
}

#[test]
fn acs_local_update_pulls_walked_nodes_towards_tau0() {
    let mut map = GridMap::new(20, 20).expect("size");
    map.set_start((1, 1));
    map.set_target((18, 18));
    let p = Params { epochs: 1, ants: 1, tau0: 0.5, ..Params::recommended(Algorithm::Acs) };
    let mut colony = Colony::new(&map, &p).expect("colony");
    let r = colony.run((1, 1), &mut rng(1), &mut ()).expect("route");
    // One ant, one epoch: its nodes were pulled towards τ0 (a no-op at τ0) and then the global
    // update moved the best route's nodes to (1 − ρ) τ + ρ Δ; everything else stays at τ0.
    let tau = colony.pheromone();
    let on_route: Vec<usize> = r.path.iter().map(|&c| map.index(c)).collect();
    for (i, &t) in tau.iter().enumerate() {
        if !on_route.contains(&i) {
            assert!((t - 0.5).abs() < 1e-12, "node {i} off the route changed to {t}");
        }
    }
    assert!(on_route.iter().any(|&i| (tau[i] - 0.5).abs() > 1e-9), "the global update changed the route");
}

#[test]
fn the_paper_presets_keep_the_paper_algorithm() {
    for preset in Preset::ALL {
        let p = preset.params();
        assert_eq!(p.convergence, Convergence::SameRoute, "{}", preset.name());
        assert_eq!((p.local_search, p.beta_decay, p.smooth), (0, 0.0, false), "{}", preset.name());
        assert!(matches!(p.algorithm, Algorithm::Saco | Algorithm::Sacodm));
    }
    // Fig. 11: the first epoch's routes get shorter as β grows (β = 0, 0.1, 0.5, γ = 1).
    let map = formats::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("maps").join("free50.json")).expect("map");
    let opt = baseline::optimal(&CSpace::new(&map), map.start(), map.target()).expect("route").length;
    let first_epoch = |beta: f64| {
        let p = Params { beta, gamma: 1, epochs: 1, ants: 3, ..Preset::Exp3b.params() };
        let lens: Vec<f64> =
            (0..10).map(|seed| aco::run(&map, &p, &mut rng(seed), &mut ()).expect("route").cost.length).collect();
        mean(&lens) / opt
    };
    let (b0, b1, b5) = (first_epoch(0.0), first_epoch(0.1), first_epoch(0.5));
    assert!(b0 > b1 && b1 > b5, "first-epoch length ratios β=0: {b0}, β=0.1: {b1}, β=0.5: {b5}");
}

#[test]
fn escaping_walks_differ_between_ants() {
    // A cup open towards the start with the target behind it: a goal-directed ant walks in, and
    // after `escape_after` steps finishes as a depth-first search. Those searches must not all
    // be the same walk (they draw their moves at random, weighted like the walk).
    let mut map = GridMap::new(40, 40).expect("size");
    for k in 10..30 {
        map.set_obstacle((28, k), true); // the cup's bottom, across the way to the target
        map.set_obstacle((k, 10), true);
        map.set_obstacle((k, 29), true);
    }
    map.set_start((5, 20));
    map.set_target((36, 20));
    let p = Params {
        keep_routes: true,
        ants: 6,
        epochs: 1,
        beta: 0.5,
        escape_after: 150,
        local_search: 0,
        bidirectional: false,
        smooth: false,
        ..Params::recommended(Algorithm::Sacodm)
    };
    let r = aco::run(&map, &p, &mut rng(5), &mut ()).expect("route");
    let escaped: Vec<_> = r.history[0].ants.iter().filter(|a| a.escaped).filter_map(|a| a.path.clone()).collect();
    assert!(escaped.len() >= 2, "{} of 6 ants escaped", escaped.len());
    assert!(escaped.iter().any(|q| *q != escaped[0]), "every escaping ant walked the same route");
}

#[test]
fn backward_ants_find_the_other_way_round_a_street_canyon() {
    // Berlin_1_256, (169, 201) → (42, 114): the straight line leads every forward ant into a street
    // canyon going north, 30 % longer than the optimum, which leaves west first. An ant walking
    // back from the target makes the other first choices (measured: docs/BENCHMARKS.md).
    let mut map = formats::load(&data("Berlin_1_256.map")).expect("map");
    let (s, t) = ((169, 201), (42, 114));
    map.set_start(s);
    map.set_target(t);
    let opt = baseline::optimal(&CSpace::new(&map), s, t).expect("route").length;
    let forward = Params { bidirectional: false, ..Params::default() };
    for seed in 0..2 {
        let both = ratio(&map, s, t, opt, &Params::default(), seed);
        let one_way = ratio(&map, s, t, opt, &forward, seed);
        assert!(both < 1.05, "seed {seed}: with backward ants {both}");
        assert!(one_way > 1.2, "seed {seed}: forward ants only {one_way} (the trap this test is about is gone)");
    }
}

#[test]
fn patience_ends_a_run_whose_route_is_settled() {
    let map = formats::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("maps").join("free50.json")).expect("map");
    let p = Params { epochs: 30, ..Params::default() };
    let r = aco::run(&map, &p, &mut rng(3), &mut ()).expect("route");
    assert_eq!(r.stop, aco::StopReason::Stalled, "{:?} after {} epochs", r.stop, r.epochs_run);
    // A third of 30 epochs without a better route: epochs best+1 ..= best+10 ran, then it stopped.
    assert_eq!(r.epochs_run, r.best_epoch + 11);
    let off = aco::run(&map, &Params { patience: 0.0, ..p.clone() }, &mut rng(3), &mut ()).expect("route");
    assert!(off.epochs_run > r.epochs_run, "without patience {} epochs", off.epochs_run);
    assert!(off.cost.cost <= r.cost.cost + 1e-9, "more epochs gave a worse route");
}

#[test]
fn pure_colonies_run_no_helper_and_give_valid_routes_on_rooms_walls_traps_and_mazes() {
    for algo in Algorithm::ALL {
        let params = Params { epochs: 8, ..Params::pure(algo) };
        assert!(params.is_pure() && params.helpers().is_empty(), "{algo:?}");
        assert!(params.label().ends_with("(pure)"), "{}", params.label());
        for (map, sc, step) in SETS {
            let (m, qs) = queries(map, sc, step);
            for (i, &(s, t, opt)) in qs.iter().enumerate() {
                checked_run(&m, s, t, opt, &params, i as u64);
            }
        }
    }
}

#[test]
fn the_counter_sees_the_helpers_of_a_hybrid() {
    let (m, qs) = queries("traps/walls50.map", "traps/walls50.map.scen", 10);
    let (s, t, opt) = qs[0];
    let (r, _) = checked_run(&m, s, t, opt, &Params::recommended(Algorithm::Mmas), 1);
    assert!(r.helper_calls.region_searches > 0, "the corridor search and the relinking search regions");
    let straight = Params { smooth: true, ..Params::pure(Algorithm::Mmas) };
    let (r, _) = checked_run(&m, s, t, opt, &straight, 1);
    assert_eq!(r.helper_calls.region_searches, 0, "straightening searches no region");
    assert!(r.helper_calls.route_rewrites > 0, "it rewrites routes");
}

#[test]
fn more_epochs_do_not_worsen_the_mean_on_a_fixed_set() {
    // Walls and traps: where a pure colony must learn. A fixed set of queries and seeds.
    let mut means = Vec::new();
    for epochs in [5, 40] {
        let params = Params { epochs, patience: 0.0, ..Params::pure(Algorithm::Mmas) };
        let mut ratios = Vec::new();
        for (map, sc, step) in [SETS[1], SETS[2]] {
            let (m, qs) = queries(map, sc, step);
            for (i, &(s, t, opt)) in qs.iter().enumerate() {
                ratios.push(ratio(&m, s, t, opt, &params, 7 + i as u64));
            }
        }
        means.push(ratios.iter().sum::<f64>() / ratios.len() as f64);
    }
    assert!(means[1] <= means[0] + 1e-9, "mean ratio at 5 epochs {} vs at 40 {}", means[0], means[1]);
    assert!(means[1] < means[0], "the colony learns: {means:?}");
}

#[test]
fn the_ablation_adds_one_helper_per_row_in_order() {
    for algo in Algorithm::ALL {
        let base = Params::recommended(algo);
        let rows = Params::ablation(&base);
        let names: Vec<&str> = rows.iter().map(|(n, _)| *n).collect();
        assert_eq!(names, ["ants alone", "+ straightening", "+ corridor search", "+ relinking", "+ backward ants"]);
        assert!(rows[0].1.is_pure());
        assert_eq!(rows[1].1.helpers(), [HELPER_NAMES[0]]);
        assert_eq!(rows[1].1.smooth_window, aco::ABLATION_SMOOTH_WINDOW);
        assert_eq!(rows[2].1.helpers(), [HELPER_NAMES[1]]);
        assert_eq!(rows[3].1.helpers(), [HELPER_NAMES[1], HELPER_NAMES[2]]);
        assert_eq!(rows[4].1, base, "the last row is the recommended hybrid");
        for (_, p) in &rows {
            assert_eq!((p.ants, p.epochs, p.beta, p.algorithm), (base.ants, base.epochs, base.beta, algo));
        }
        assert_eq!(base.label(), format!("{} + corridor search + relinking + backward ants", algo.label()));
    }
}

#[test]
fn persistence_zero_leaves_the_walk_as_it_was() {
    // The paper's presets have no persistence; a run with it explicitly 0 is the same run.
    let (m, qs) = queries("traps/rooms64.map", "traps/rooms64.map.scen", 10);
    let (s, t, opt) = qs[1];
    let p = aco::Preset::Exp3b.params();
    assert_eq!(p.persistence, 0.0);
    let a = checked_run(&m, s, t, opt, &p, 3).0;
    let b = checked_run(&m, s, t, opt, &Params { persistence: 0.0, ..p }, 3).0;
    assert_eq!(a.path, b.path);
    let c = checked_run(&m, s, t, opt, &Params { persistence: 1.0, ..aco::Preset::Exp3b.params() }, 3).0;
    assert_ne!(a.history, c.history, "persistence changes the walk");
}
