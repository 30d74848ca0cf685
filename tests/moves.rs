//! The movement rules (`8`, `8-corner`, `4`): each rule's moves on hand-made maps, the exact optimum
//! under each against a brute-force Dijkstra written here, the order of the optima, the colony's
//! routes under each rule, the map file's field, the CLI, and the published optima of
//! Antran1998/ACO-Shortest-Path's maps (tests/data/aco-literature).

use std::collections::BinaryHeap;
use std::path::Path;
use std::process::Output;

use acotc::aco::{self, Params, PlanError};
use acotc::baseline;
use acotc::experiment::rng;
use acotc::map::{CSpace, Cell, GridMap, Moves, formats};
use proptest::prelude::*;
use serde_json::Value;

mod common;
use common::acotc;

const SQRT2: f64 = std::f64::consts::SQRT_2;

fn map_from(rows: &[&str]) -> GridMap {
    let mut m = GridMap::new(rows[0].len(), rows.len()).expect("size");
    for (y, row) in rows.iter().enumerate() {
        for (x, ch) in row.chars().enumerate() {
            m.set_obstacle((x as i32, y as i32), ch == '#');
        }
    }
    m
}

/// The rule read from the words of the literature, on the obstacle grid alone (point robot): a
/// step to a free 8-neighbour; `8` also needs both side cells of a diagonal free, `8-corner`
/// nothing more, `4` no diagonal at all.
fn legal(m: &GridMap, rule: Moves, a: Cell, b: Cell) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    if (dx, dy) == (0, 0) || dx.abs() > 1 || dy.abs() > 1 || m.is_obstacle(a) || m.is_obstacle(b) {
        return false;
    }
    let diagonal = dx != 0 && dy != 0;
    match rule {
        Moves::Eight => !diagonal || (!m.is_obstacle((a.0 + dx, a.1)) && !m.is_obstacle((a.0, a.1 + dy))),
        Moves::EightCorner => true,
        Moves::Four => !diagonal,
    }
}

/// Brute-force Dijkstra over [`legal`] steps.
fn dijkstra(m: &GridMap, rule: Moves, s: Cell, t: Cell) -> Option<f64> {
    #[derive(PartialEq)]
    struct E(f64, Cell);
    impl Eq for E {}
    impl Ord for E {
        fn cmp(&self, o: &Self) -> std::cmp::Ordering {
            o.0.total_cmp(&self.0)
        }
    }
    impl PartialOrd for E {
        fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
            Some(self.cmp(o))
        }
    }
    if m.is_obstacle(s) || m.is_obstacle(t) {
        return None;
    }
    let mut dist = vec![f64::INFINITY; m.len()];
    let mut heap = BinaryHeap::new();
    dist[m.index(s)] = 0.0;
    heap.push(E(0.0, s));
    while let Some(E(d, c)) = heap.pop() {
        if c == t {
            return Some(d);
        }
        if d > dist[m.index(c)] {
            continue;
        }
        for dy in -1..=1 {
            for dx in -1..=1 {
                let n = (c.0 + dx, c.1 + dy);
                if !legal(m, rule, c, n) {
                    continue;
                }
                let nd = d + if dx != 0 && dy != 0 { SQRT2 } else { 1.0 };
                if nd < dist[m.index(n)] {
                    dist[m.index(n)] = nd;
                    heap.push(E(nd, n));
                }
            }
        }
    }
    None
}

#[test]
fn each_rule_moves_as_the_literature_says() {
    // Two blocked side cells (1,0) and (0,1): the diagonal (0,0) → (1,1) passes between them only
    // with corner cutting; so does (2,2) → (3,3) between (3,2) and (2,3). (2,2) → (3,1) has one
    // blocked side cell, (3,2); (2,1) → (3,0) none.
    let m = map_from(&[".#..", "#...", "...#", "..#."]);
    for rule in Moves::ALL {
        let cs = CSpace::new(&m.clone().with_moves(rule));
        assert_eq!(cs.rule(), rule);
        for y in 0..4 {
            for x in 0..4 {
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        let (a, b) = ((x, y), (x + dx, y + dy));
                        assert_eq!(cs.step_ok(a, b), legal(&m, rule, a, b), "{rule}: {a:?} → {b:?}");
                    }
                }
            }
        }
    }
    let cs = |rule| CSpace::new(&m.clone().with_moves(rule));
    assert!(!cs(Moves::Eight).step_ok((0, 0), (1, 1)), "8: no corner cutting");
    assert!(cs(Moves::EightCorner).step_ok((0, 0), (1, 1)), "8-corner: between two blocked cells");
    assert!(!cs(Moves::Four).step_ok((0, 0), (1, 1)));
    assert!(cs(Moves::Eight).step_ok((2, 1), (3, 0)) && cs(Moves::EightCorner).step_ok((2, 1), (3, 0)));
    assert!(!cs(Moves::Eight).step_ok((2, 2), (3, 3)) && cs(Moves::EightCorner).step_ok((2, 2), (3, 3)));
    assert!(!cs(Moves::Eight).step_ok((2, 2), (3, 1)) && cs(Moves::EightCorner).step_ok((2, 2), (3, 1)));
    assert!(!cs(Moves::EightCorner).step_ok((0, 0), (1, 0)), "the target cell must be free");
    // 4-connected: never a diagonal bit, on any map.
    let four = cs(Moves::Four);
    assert!(four.move_masks().iter().all(|&b| b & 0b1010_1010 == 0));
    // The route check follows the rule.
    let cut = [(0, 0), (1, 1), (2, 2), (3, 3)];
    assert!(cs(Moves::Eight).route_length(&cut).is_err());
    assert!((cs(Moves::EightCorner).route_length(&cut).expect("legal") - 3.0 * SQRT2).abs() < 1e-12);
    assert!(four.route_length(&cut).is_err());
}

#[test]
fn the_optimum_follows_the_rule_on_hand_made_maps() {
    // A diagonal wall from (4,0) to (1,3): 8 and 4 go round its lower end, 8-corner slips through
    // between (4,0) and (3,1).
    let m = map_from(&["....#.", "...#..", "..#...", ".#....", "......", "......"]);
    let (s, t) = ((0, 0), (5, 0));
    for rule in Moves::ALL {
        let cs = CSpace::new(&m.clone().with_moves(rule));
        let got = baseline::optimal(&cs, s, t).map(|o| o.length);
        let want = dijkstra(&m, rule, s, t);
        assert_eq!(got.is_some(), want.is_some(), "{rule}");
        if let (Some(g), Some(w)) = (got, want) {
            assert!((g - w).abs() < 1e-9, "{rule}: {g} vs {w}");
        }
    }
    let len = |rule| baseline::optimal(&CSpace::new(&m.clone().with_moves(rule)), s, t).map(|o| o.length);
    assert!((len(Moves::EightCorner).expect("through the gap") - (3.0 + 2.0 * SQRT2)).abs() < 1e-9);
    assert!(len(Moves::Eight).expect("round the wall") > 8.0);
    // Only diagonal steps join the two halves: unreachable under 4 and under 8, reachable under
    // 8-corner; the colony says so at once (connected components), never walks forever.
    let mut m = map_from(&["..#", "..#", "##."]);
    m.set_start((0, 0));
    m.set_target((2, 2));
    for rule in Moves::ALL {
        let m = m.clone().with_moves(rule);
        let r = aco::run(&m, &Params::default(), &mut rng(1), &mut ());
        if rule == Moves::EightCorner {
            let r = r.expect("a route through the corner");
            assert_eq!(r.path.last(), Some(&(2, 2)));
        } else {
            assert!(matches!(r, Err(PlanError::Unreachable { .. })), "{rule}: {r:?}");
        }
    }
}

fn arb_map() -> impl Strategy<Value = GridMap> {
    (4usize..=12, 4usize..=12, proptest::collection::vec(0u8..10, 144), 0u8..5).prop_map(|(w, h, cells, dense)| {
        let mut m = GridMap::new(w, h).expect("size");
        for y in 0..h {
            for x in 0..w {
                m.set_obstacle((x as i32, y as i32), cells[y * 12 + x] < dense);
            }
        }
        m.set_obstacle((0, 0), false);
        m.set_obstacle((w as i32 - 1, h as i32 - 1), false);
        m
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn the_optimum_is_the_brute_force_one_and_corner_cutting_is_never_longer(m in arb_map()) {
        let (s, t) = ((0, 0), (m.width() as i32 - 1, m.height() as i32 - 1));
        let mut len = Vec::new();
        for rule in Moves::ALL {
            let cs = CSpace::new(&m.clone().with_moves(rule));
            let got = baseline::optimal(&cs, s, t);
            let want = dijkstra(&m, rule, s, t);
            prop_assert_eq!(got.is_some(), want.is_some(), "{}", rule);
            if let (Some(g), Some(w)) = (&got, want) {
                prop_assert!((g.length - w).abs() < 1e-9, "{}: A* {} vs Dijkstra {}", rule, g.length, w);
                prop_assert!((cs.route_length(&g.path).map_err(|e| TestCaseError::fail(e.to_string()))? - g.length).abs() < 1e-9);
            }
            len.push(got.map_or(f64::INFINITY, |o| o.length));
        }
        let (eight, corner, four) = (len[0], len[1], len[2]);
        prop_assert!(corner <= eight + 1e-9 && eight <= four + 1e-9, "8-corner {} ≤ 8 {} ≤ 4 {}", corner, eight, four);
        // The free-space distance is a lower bound under each rule (the A* heuristic is admissible).
        for (rule, l) in Moves::ALL.into_iter().zip(&len) {
            prop_assert!(rule.free_distance(s, t) <= l + 1e-9);
        }
    }

    #[test]
    fn radius_and_rule_together(m in arb_map(), r in prop_oneof![Just(0.0), Just(0.5), Just(1.0)]) {
        // With a robot radius the rule applies to the inflated C-space: every move of a cell joins
        // two free cells, and a diagonal one needs its side cells free only under 8.
        for rule in Moves::ALL {
            let cs = CSpace::with_radius(&m.clone().with_moves(rule), r);
            for i in 0..m.len() {
                let (x, y) = ((i % m.width()) as i32, (i / m.width()) as i32);
                for (d, (dx, dy)) in acotc::map::DIRS.into_iter().enumerate() {
                    let b = (x + dx, y + dy);
                    let ok = cs.moves(i) & (1 << d) != 0;
                    let want = cs.is_free((x, y)) && cs.is_free(b) && match rule {
                        Moves::Eight => dx == 0 || dy == 0 || (cs.is_free((x + dx, y)) && cs.is_free((x, y + dy))),
                        Moves::EightCorner => true,
                        Moves::Four => dx == 0 || dy == 0,
                    };
                    prop_assert_eq!(ok, want, "{} r {} {:?} → {:?}", rule, r, (x, y), b);
                }
            }
        }
    }
}

#[test]
fn colony_routes_are_valid_under_each_rule() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut maze = formats::load(&root.join("tests/data/maze-32-32-2.map")).expect("maze");
    maze.set_start((15, 2));
    maze.set_target((1, 27));
    let mut lengths = Vec::new();
    for rule in Moves::ALL {
        let m = maze.clone().with_moves(rule);
        let cs = CSpace::new(&m);
        let opt = baseline::optimal(&cs, m.start(), m.target()).expect("a route");
        for seed in 1..=2 {
            let r = aco::run(&m, &Params::default(), &mut rng(seed), &mut ()).expect("a route");
            assert_eq!((r.path.first(), r.path.last()), (Some(&m.start()), Some(&m.target())), "{rule}");
            for w in r.path.windows(2) {
                assert!(cs.step_ok(w[0], w[1]), "{rule}, seed {seed}: illegal step {:?} → {:?}", w[0], w[1]);
            }
            let len = cs.route_length(&r.path).expect("valid");
            assert!((len - r.cost.length).abs() < 1e-9);
            assert!(len >= opt.length - 1e-9, "{rule}: route {len} shorter than the optimum {}", opt.length);
            if rule == Moves::Four {
                assert!(r.path.windows(2).all(|w| w[0].0 == w[1].0 || w[0].1 == w[1].1), "a diagonal step under 4");
            }
        }
        lengths.push(opt.length);
    }
    assert!(lengths[1] <= lengths[0] && lengths[0] <= lengths[2], "{lengths:?}");
}

#[test]
fn the_map_file_stores_the_rule() {
    let dir = std::env::temp_dir().join(format!("acotc-moves-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let mut m = map_from(&["....", ".#..", "...."]);
    m.set_start((0, 0));
    m.set_target((3, 2));
    for rule in Moves::ALL {
        let p = dir.join(format!("m{rule}.json"));
        formats::save(&m.clone().with_moves(rule), &p).expect("saves");
        let text = std::fs::read_to_string(&p).expect("reads");
        assert!(text.contains(&format!("\"moves\": \"{rule}\"")), "{text}");
        let back = formats::load(&p).expect("loads");
        assert_eq!(back.moves(), rule);
        assert_eq!(back, m.clone().with_moves(rule));
    }
    // The shipped maps have no field: the default rule, today's behaviour.
    let free = formats::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/free50.json")).expect("map");
    assert_eq!(free.moves(), Moves::Eight);
    let _ = std::fs::remove_dir_all(&dir);
}

fn json(out: &Output) -> Value {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("stdout is JSON ({e}): {}", String::from_utf8_lossy(&out.stdout)))
}

fn text(out: &Output) -> String {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn the_cli_prints_and_stores_the_rule() {
    let free = "maps/free50.json";
    for (rule, want, words) in [
        ("8", 46.0 * SQRT2, "moves 8 (no corner cutting)"),
        ("8-corner", 46.0 * SQRT2, "moves 8-corner (corner cutting)"),
        ("4", 92.0, "moves 4 (4-connected)"),
    ] {
        let v = json(&acotc(&["optimal", free, "--moves", rule, "--json"]));
        assert_eq!(v["moves"], rule);
        assert!((v["length"].as_f64().expect("length") - want).abs() < 1e-9, "{v}");
        assert!(text(&acotc(&["optimal", free, "--moves", rule])).contains(words));
    }
    // Without --moves: the map's rule (the default 8), as before.
    assert_eq!(json(&acotc(&["optimal", "maps/cluttered50.json", "--json"]))["moves"], "8");
    let run = json(&acotc(&["run", "maps/cluttered50.json", "--moves", "4", "--max-labels", "0", "--json"]));
    assert_eq!(run["moves"], "4");
    let path: Vec<(i64, i64)> = run["path"]
        .as_array()
        .expect("path")
        .iter()
        .map(|c| (c[0].as_i64().expect("x"), c[1].as_i64().expect("y")))
        .collect();
    assert!(path.windows(2).all(|w| (w[0].0 - w[1].0).abs() + (w[0].1 - w[1].1).abs() == 1), "4-connected route");
    assert!(text(&acotc(&["run", "maps/cluttered50.json", "--moves", "4", "--max-labels", "0"])).contains("moves 4"));
    let e = json(&acotc(&["experiment", free, "--moves", "8-corner", "--runs", "2", "--max-labels", "0", "--json"]));
    assert_eq!(e["moves"], "8-corner");
    let p = json(&acotc(&["pareto", "maps/rooms50.json", "--moves", "8-corner", "--json"]));
    assert_eq!(p["moves"], "8-corner");
    let o = json(&acotc(&["optimal", "maps/rooms50.json", "--objective", "fuzzy", "--moves", "4", "--json"]));
    assert_eq!(o["moves"], "4");
    // convert keeps the rule of a JSON map; --moves overrides a map's own.
    let dir = std::env::temp_dir().join(format!("acotc-moves-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let four = dir.join("four.json");
    let m = formats::load(Path::new(&format!("{}/{free}", env!("CARGO_MANIFEST_DIR")))).expect("map");
    formats::save(&m.with_moves(Moves::Four), &four).expect("saves");
    let four = four.to_string_lossy().into_owned();
    assert_eq!(json(&acotc(&["optimal", &four, "--json"]))["length"], 92.0);
    let back = dir.join("back.json");
    let _ = text(&acotc(&["convert", &four, &back.to_string_lossy()]));
    assert_eq!(formats::load(&back).expect("loads").moves(), Moves::Four);
    assert_eq!(json(&acotc(&["optimal", &four, "--moves", "8", "--json"]))["moves"], "8");
    let _ = std::fs::remove_dir_all(&dir);
    // A bad name: bad input, and the message lists the valid names.
    let bad = acotc(&["optimal", free, "--moves", "6"]);
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("'6'") && err.contains("8-corner") && err.contains('4') && !err.contains("panicked"), "{err}");
}

#[test]
fn csv_outputs_carry_the_rule() {
    let dir = std::env::temp_dir().join(format!("acotc-moves-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let csv = dir.join("e.csv");
    let csv_s = csv.to_string_lossy().into_owned();
    let _ = text(&acotc(&[
        "experiment",
        "maps/free50.json",
        "--moves",
        "4",
        "--runs",
        "2",
        "--max-labels",
        "0",
        "--csv",
        &csv_s,
    ]));
    let t = std::fs::read_to_string(&csv).expect("csv");
    let mut lines = t.lines();
    assert!(lines.next().expect("header").ends_with(",moves"));
    assert!(lines.all(|l| l.ends_with(",4")), "{t}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Antran1998/ACO-Shortest-Path's maps 3, 7 and 8 (tests/data/README.md): the published optima
/// with corner cutting (`8-corner`) and without (`8`).
#[test]
fn the_literature_optima() {
    for (name, corner, no_corner) in
        [("antran_map3", 46.1127, 48.4558), ("antran_map7", 44.2132, 53.0000), ("antran_map8", 22.9706, 26.4853)]
    {
        let map = format!("tests/data/aco-literature/{name}.map");
        let scen = format!("{map}.scen");
        let q = formats::scen::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(&scen)).expect("scen");
        assert_eq!(q.len(), 1);
        let (s, t) = (format!("{},{}", q[0].start.0, q[0].start.1), format!("{},{}", q[0].goal.0, q[0].goal.1));
        for (rule, want) in [("8-corner", corner), ("8", no_corner)] {
            let v = json(&acotc(&["optimal", &map, "--start", &s, "--target", &t, "--moves", rule, "--json"]));
            let got = v["length"].as_f64().expect("length");
            assert!((got - want).abs() < 1e-3, "{name} under {rule}: {got}, published {want}");
        }
        // The file's optimum is Moving AI's rule, and scen checks it.
        let v = json(&acotc(&["scen", &scen, "--json", "--quiet"]));
        assert_eq!((v["mismatches"].as_u64(), v["moves"].as_str()), (Some(0), Some("8")), "{v}");
        assert!((q[0].optimal - no_corner).abs() < 1e-3);
    }
}

#[test]
fn scen_under_another_rule_measures_against_that_rules_optimum() {
    let scen = "tests/data/aco-literature/antran_map7.map.scen";
    let v = json(&acotc(&["scen", scen, "--moves", "8-corner", "--json", "--quiet"]));
    assert_eq!(v["moves"], "8-corner");
    assert_eq!(v["mismatches"], 0);
    let q = &v["queries"][0];
    assert!((q["optimal"].as_f64().expect("optimal") - 44.2132).abs() < 1e-3, "{q}");
    assert!((q["length"].as_f64().expect("length") - 44.2132).abs() < 1e-3, "{q}");
    let colony = json(&acotc(&["scen", scen, "--moves", "8-corner", "--algo", "mmas", "--json", "--quiet"]));
    assert!(colony["mean_ratio"].as_f64().expect("ratio") >= 1.0 - 1e-9, "{colony}");
    assert!(text(&acotc(&["scen", scen, "--moves", "4"])).contains("moves 4 (4-connected)"));
}
