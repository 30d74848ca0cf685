//! The drivable path: grid routes on the shipped maps shortened to line-of-sight
//! segments, every segment clear of the C-space border, the ends kept, never longer.

use acotc::map::drive::{self, GRID_MARGIN};
use acotc::map::{CSpace, formats, route_length};

fn maps() -> Vec<acotc::map::GridMap> {
    ["maps/cluttered50.json", "maps/narrow_gap50.json", "maps/random50.json", "tests/data/maze-32-32-2.map"]
        .iter()
        .map(|p| formats::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(p)).expect("map loads"))
        .collect()
}

#[test]
fn optimal_routes_become_fewer_clear_segments() {
    for map in maps() {
        for radius in [0.0, 1.0] {
            let mut m = map.clone();
            m.set_robot_radius(radius).expect("radius");
            let cs = CSpace::new(&m);
            let Some(best) = acotc::baseline::optimal(&cs, m.start(), m.target()) else { continue };
            for margin in [GRID_MARGIN, 1.0, 2.0] {
                let p = drive::drivable(&cs, &best.path, margin, m.cell_size_cm());
                let cells = p.cells();
                assert_eq!(cells.first(), best.path.first(), "{}", m.name());
                assert_eq!(cells.last(), best.path.last(), "{}", m.name());
                assert!(cells.len() <= best.path.len());
                // Every segment keeps at least the clearance of a grid step.
                for w in cells.windows(2) {
                    assert!(drive::line_of_sight(&cs, w[0], w[1], GRID_MARGIN), "{} margin {margin}: {w:?}", m.name());
                }
                // The pulled string (before easing off the corners) keeps to route cells, and
                // is never longer than the route.
                let pulled = drive::pull_string(&cs, &best.path, margin);
                assert!(pulled.iter().all(|c| best.path.contains(c)));
                assert!(route_length(&pulled) <= route_length(&best.path) + 1e-9, "{}", m.name());
                assert!(p.waypoints.iter().all(|w| w.turn_deg > -180.0 && w.turn_deg <= 180.0));
            }
            let tight = drive::drivable(&cs, &best.path, GRID_MARGIN, 1.0);
            assert!(tight.waypoints.len() < best.path.len() || best.path.len() <= 2, "{}", m.name());
        }
    }
}

/// A replan starts anywhere: from every few free cells of the shipped maps, the drivable path of
/// the optimal route to the target never has two waypoints on one cell (a segment of length 0,
/// which would make the robot turn towards nowhere and back).
#[test]
fn no_waypoint_is_repeated_from_any_start() {
    for map in maps() {
        let mut m = map.clone();
        m.set_robot_radius(1.0).expect("radius");
        let cs = CSpace::new(&m);
        for y in (0..m.height() as i32).step_by(3) {
            for x in (0..m.width() as i32).step_by(3) {
                let Some(best) = acotc::baseline::optimal(&cs, (x, y), m.target()) else { continue };
                let p = drive::drivable(&cs, &best.path, 1.0, m.cell_size_cm());
                let cells = p.cells();
                assert!(cells.windows(2).all(|w| w[0] != w[1]), "{} from ({x},{y}): {cells:?}", m.name());
                assert!(p.waypoints.iter().all(|w| w.turn_deg.is_finite()));
            }
        }
    }
}
