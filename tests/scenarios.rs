//! The optimal baseline reproduces the optimal lengths of Moving AI scenario files.

use std::path::{Path, PathBuf};

use acotc::baseline;
use acotc::map::{CSpace, formats};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

fn check(map_file: &str, scen_file: &str) -> usize {
    let map = formats::load(&data(map_file)).expect("map loads");
    let cs = CSpace::new(&map);
    let scens = formats::scen::load(&data(scen_file)).expect("scen loads");
    assert!(!scens.is_empty());
    for s in &scens {
        assert_eq!((s.width, s.height), (map.width(), map.height()), "line {}", s.line);
        let o = baseline::optimal(&cs, s.start, s.goal).unwrap_or_else(|| panic!("line {}: no route", s.line));
        assert!(
            (o.length - s.optimal).abs() <= 1e-4 * s.optimal.max(1.0),
            "{scen_file} line {}: {} vs {}",
            s.line,
            o.length,
            s.optimal
        );
        assert_eq!(cs.route_length(&o.path).expect("valid"), o.length);
    }
    scens.len()
}

#[test]
fn mapf_32x32_maps() {
    assert!(check("empty-8-8.map", "empty-8-8-random-1.scen") > 0);
    assert!(check("maze-32-32-2.map", "maze-32-32-2-random-1.scen") > 0);
    assert!(check("random-32-32-20.map", "random-32-32-20-random-1.scen") > 0);
    assert!(check("room-32-32-4.map", "room-32-32-4-random-1.scen") > 0);
}

#[test]
fn dragon_age_maps() {
    assert!(check("arena.map", "arena.map.scen") > 100);
    assert!(check("den312d.map", "den312d.map.scen") > 100);
}
