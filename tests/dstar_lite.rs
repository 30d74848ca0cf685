//! D* Lite against the exact A* on the same C-space after every change: the shipped maps under
//! every movement rule and robot radius 0 and 1, a proptest over random maps with random
//! sequences of blocked cells, freed cells and robot moves, and the point of the algorithm (a
//! small change near the robot costs fewer expansions than a fresh search).

use std::path::{Path, PathBuf};

use acotc::baseline;
use acotc::dstar_lite::{DStarLite, fixed_cost};
use acotc::map::{CSpace, Cell, GridMap, Moves, formats};
use proptest::prelude::*;

fn shipped_maps() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("maps/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    assert!(files.len() >= 5, "shipped maps: {files:?}");
    files
}

/// D* Lite's route is a valid route of `cs` exactly as long as A*'s (the same fixed-point cost,
/// so the same numbers of straight and diagonal steps), or both have none. Returns whether there
/// is a route.
fn agrees(d: &DStarLite, cs: &CSpace, what: &str) -> bool {
    let a = baseline::optimal(cs, d.start(), d.goal());
    let p = d.path();
    match (a, p) {
        (None, None) => {
            assert_eq!(d.cost(), None, "{what}");
            false
        }
        (Some(a), Some(p)) => {
            assert_eq!(fixed_cost(&p), fixed_cost(&a.path), "{what}: {p:?} vs A* {:?}", a.path);
            assert_eq!(d.cost(), Some(fixed_cost(&p)), "{what}");
            let len = cs.route_length(&p).unwrap_or_else(|e| panic!("{what}: {e}"));
            assert!((len - a.length).abs() <= 1e-9 * a.length.max(1.0), "{what}: {len} vs {}", a.length);
            assert_eq!((p[0], p[p.len() - 1]), (d.start(), d.goal()), "{what}");
            true
        }
        (a, p) => panic!("{what}: A* {a:?}, D* Lite {p:?}"),
    }
}

#[test]
fn shipped_maps_agree_with_astar_while_obstacles_appear() {
    let mut routes = 0;
    for file in shipped_maps() {
        let map = formats::load(&file).expect("shipped map loads");
        for rule in Moves::ALL {
            for radius in [0.0, 1.0] {
                let what = format!("{} {rule} r={radius}", file.display());
                let mut cs = CSpace::with_radius(&map.clone().with_moves(rule), radius);
                let mut d = DStarLite::new(&cs, map.start(), map.target());
                let first = d.compute();
                if !agrees(&d, &cs, &what) {
                    assert_eq!(first, None);
                    continue;
                }
                routes += 1;
                // Obstacles reported five cells ahead of the robot, which drives two cells between
                // reports, until the goal is near or cut off.
                for step in 0..12 {
                    let Some(p) = d.path() else { break };
                    if p.len() < 8 {
                        break;
                    }
                    d.move_to(p[2]);
                    let changed = cs.block(&[p[7]]);
                    d.update(&cs, &changed);
                    d.compute();
                    if !agrees(&d, &cs, &format!("{what} report {step}")) {
                        break;
                    }
                }
            }
        }
    }
    assert!(routes >= 30, "{routes} scenarios with a route");
}

#[test]
fn goal_cut_off_and_reopened() {
    // A wall across a 12 × 12 map with one gap; blocking the gap cuts the goal off, rebuilding the
    // C-space without that obstacle opens it again, a second gap elsewhere too.
    let mut m = GridMap::new(12, 12).expect("size");
    for x in 0..12 {
        if x != 3 {
            m.set_obstacle((x, 6), true);
        }
    }
    for rule in Moves::ALL {
        let mut m = m.clone().with_moves(rule);
        let mut cs = CSpace::new(&m);
        let mut d = DStarLite::new(&cs, (10, 1), (10, 10));
        assert!(d.compute().is_some());
        agrees(&d, &cs, "gap");
        let changed = cs.block(&[(3, 6)]);
        d.update(&cs, &changed);
        assert_eq!(d.compute(), None, "{rule}: cut off");
        agrees(&d, &cs, "cut off");
        d.move_to((9, 2));
        assert_eq!(d.compute(), None, "{rule}: still cut off after a move");
        m.set_obstacle((3, 6), true);
        m.set_obstacle((9, 6), false);
        let cs = CSpace::new(&m);
        assert!(d.update(&cs, &[(9, 6)]) > 0);
        let len = d.compute().expect("open again");
        assert!(agrees(&d, &cs, "reopened"));
        assert!(len < 10.0, "{rule}: the new gap is on the way ({len})");
    }
}

#[test]
fn a_small_change_near_the_robot_expands_fewer_vertices_than_a_fresh_search() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let cases =
        [dir.join("maps/cluttered50.json"), dir.join("maps/rooms50.json"), dir.join("tests/data/Berlin_1_256.map")];
    for file in cases {
        let mut map = formats::load(&file).expect("map");
        if file.ends_with("Berlin_1_256.map") {
            map.set_start((169, 201));
            map.set_target((42, 114));
        }
        let mut cs = CSpace::new(&map);
        let mut d = DStarLite::new(&cs, map.start(), map.target());
        d.compute().expect("route");
        let first = d.expansions().last;
        let (mut replanned, mut fresh) = (0, 0);
        for _ in 0..5 {
            let p = d.path().expect("route");
            d.move_to(p[1]);
            let changed = cs.block(&[p[4]]);
            d.update(&cs, &changed);
            d.compute().expect("a way round");
            agrees(&d, &cs, "replan");
            let mut scratch = DStarLite::new(&cs, d.start(), d.goal());
            scratch.compute();
            assert!(
                d.expansions().last < scratch.expansions().last,
                "{}: replan {} vs fresh {}",
                file.display(),
                d.expansions().last,
                scratch.expansions().last
            );
            replanned += d.expansions().last;
            fresh += scratch.expansions().last;
        }
        assert!(first > 0 && d.expansions().total == first + replanned);
        assert!(replanned * 2 < fresh, "{}: {replanned} vs {fresh}", file.display());
    }
}

/// One event of a random scenario.
#[derive(Clone, Debug)]
enum Event {
    /// New obstacle cells (`CSpace::block`).
    Block(Vec<(u8, u8)>),
    /// Obstacle cells removed (the C-space rebuilt from the map).
    Free(Vec<(u8, u8)>),
    /// The robot drives this many cells along its route (each a `move_to`).
    Drive(u8),
}

fn arb_event() -> impl Strategy<Value = Event> {
    let cells = || prop::collection::vec((any::<u8>(), any::<u8>()), 1..4);
    prop_oneof![3 => cells().prop_map(Event::Block), 1 => cells().prop_map(Event::Free), 3 => (1u8..5).prop_map(Event::Drive)]
}

fn on(m: &GridMap, (x, y): (u8, u8)) -> Cell {
    ((x as usize % m.width()) as i32, (y as usize % m.height()) as i32)
}

/// The cells whose freedom differs between two C-spaces of one map.
fn diff(a: &CSpace, b: &CSpace) -> Vec<Cell> {
    let w = a.width();
    (0..a.free_mask().len())
        .filter(|&i| a.free_mask()[i] != b.free_mask()[i])
        .map(|i| ((i % w) as i32, (i / w) as i32))
        .collect()
}

/// Applies one event to the map, the C-space and the planner (not yet recomputed).
fn apply(event: &Event, m: &mut GridMap, cs: &mut CSpace, d: &mut DStarLite, radius: f64, every_mask: bool) {
    match event {
        Event::Block(cells) => {
            let cells: Vec<Cell> = cells.iter().map(|&c| on(m, c)).collect();
            for &c in &cells {
                m.set_obstacle(c, true);
            }
            let changed = cs.block(&cells);
            if every_mask {
                d.update_all(cs);
            } else {
                d.update(cs, &changed);
            }
        }
        Event::Free(cells) => {
            for &c in cells {
                m.set_obstacle(on(m, c), false);
            }
            let fresh = CSpace::with_radius(m, radius);
            let changed = diff(cs, &fresh);
            *cs = fresh;
            d.update(cs, &changed);
        }
        Event::Drive(k) => {
            if let Some(p) = d.path() {
                for &c in p.iter().skip(1).take(usize::from(*k)) {
                    d.move_to(c);
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

    #[test]
    fn random_changes_keep_the_astar_optimum(
        (w, h) in (3usize..16, 3usize..16),
        density in 0.0f64..0.35,
        seed in any::<u64>(),
        rule in 0usize..3,
        radius in prop::sample::select(vec![0.0, 1.0]),
        ends in ((any::<u8>(), any::<u8>()), (any::<u8>(), any::<u8>())),
        events in prop::collection::vec(arb_event(), 1..12),
        every_mask in any::<bool>(),
    ) {
        let mut m = GridMap::new(w, h).expect("size").with_moves(Moves::ALL[rule]);
        m.randomize(density, seed);
        let (s, t) = (on(&m, ends.0), on(&m, ends.1));
        m.set_obstacle(s, false);
        m.set_obstacle(t, false);
        let mut cs = CSpace::with_radius(&m, radius);
        let mut d = DStarLite::new(&cs, s, t);
        d.compute();
        agrees(&d, &cs, "initial");
        for (k, e) in events.iter().enumerate() {
            apply(e, &mut m, &mut cs, &mut d, radius, every_mask);
            let len = d.compute();
            let routed = agrees(&d, &cs, &format!("event {k} {e:?}"));
            prop_assert_eq!(len.is_some(), routed);
        }
    }
}
