//! The filter's unit tests: the field, the free stretches, the motion model, bad input.

use super::field::{FAR, edt_2d};
use super::*;
use crate::robot::sim::{TICK_S, TOP_SPEED_CM_S, TRACK_CM};
use std::f64::consts::FRAC_PI_2;

fn open_map() -> GridMap {
    GridMap::new(20, 20).expect("valid size")
}

#[test]
fn the_distance_transform_is_exact_against_brute_force() {
    // Random sources on a 23 × 17 grid: every squared distance equals the brute-force one.
    let (w, h) = (23, 17);
    let mut rng = crate::experiment::rng(7);
    let src: Vec<bool> = (0..w * h).map(|_| rng.random::<f64>() < 0.08).collect();
    let mut g: Vec<f64> = src.iter().map(|&s| if s { 0.0 } else { FAR }).collect();
    edt_2d(&mut g, w, h);
    for y in 0..h {
        for x in 0..w {
            let best = (0..w * h)
                .filter(|&i| src[i])
                .map(|i| ((i % w) as f64 - x as f64).powi(2) + ((i / w) as f64 - y as f64).powi(2))
                .fold(FAR, f64::min);
            assert_eq!(g[y * w + x], best, "({x}, {y})");
        }
    }
}

#[test]
fn the_field_measures_to_walls_and_the_map_edge() {
    let mut map = open_map();
    map.set_obstacle((10, 10), true);
    let f = Mcl::new(&map, MclConfig::default(), Pose { x: 20.0, y: 20.0, theta: 0.0 }).expect("a filter");
    // 4 cm cells: cell (10, 10) spans [40, 44]²; 2 cm left of its face, the field says 2 cm
    // (to half a field point).
    assert!((f.field_distance_cm(38.1, 42.1) - 2.0).abs() <= 0.3, "{}", f.field_distance_cm(38.1, 42.1));
    // Inside the obstacle, the distance to free space.
    assert!((f.field_distance_cm(41.1, 42.1) - 1.0).abs() <= 0.3);
    // The map's edge is a wall: 1.5 cm from it, and 1.5 cm beyond it.
    assert!((f.field_distance_cm(1.6, 30.0) - 1.5).abs() <= 0.3);
    assert!((f.field_distance_cm(-1.4, 30.0) - 1.5).abs() <= 0.3);
    // Far from everything: the cap.
    assert!((f.field_distance_cm(20.0, 20.0) - 5.0).abs() < 1e-9);
}

#[test]
fn a_filed_obstacle_repairs_the_field_as_a_full_recompute_would() {
    let mut map = open_map();
    map.set_obstacle((5, 5), true);
    let start = Pose { x: 60.0, y: 60.0, theta: 0.0 };
    let mut f = Mcl::new(&map, MclConfig::default(), start).expect("a filter");
    for c in [(6, 5), (12, 12), (0, 0), (19, 3)] {
        assert!(f.add_obstacle(c));
        map.set_obstacle(c, true);
    }
    assert!(!f.add_obstacle((6, 5)), "already blocked");
    assert!(!f.add_obstacle((-1, 3)), "off the map");
    let fresh = Mcl::new(&map, MclConfig::default(), start).expect("a filter");
    assert_eq!(f.field.dist, fresh.field.dist);
}

#[test]
fn the_ray_walk_finds_the_first_blocked_cell_as_fine_sampling_does() {
    // Random walls on 20 × 20 cells of 4 cm and random rays from free points: the walk over
    // the cells meets the first blocked one where sampling every 0.001 cm first lands in it.
    let mut rng = crate::experiment::rng(11);
    let mut map = open_map();
    for _ in 0..60 {
        map.set_obstacle((rng.random_range(0..20), rng.random_range(0..20)), true);
    }
    let f = Mcl::new(&map, MclConfig::default(), Pose { x: 2.0, y: 2.0, theta: 0.0 }).expect("a filter");
    let mut met = 0;
    for _ in 0..400 {
        let (x, y) = (rng.random::<f64>() * 80.0, rng.random::<f64>() * 80.0);
        let a = 2.0 * PI * rng.random::<f64>();
        let (dx, dy) = (a.cos(), a.sin());
        let len = 30.0;
        let sampled = (0..=(len * 1000.0) as usize)
            .map(|k| k as f64 / 1000.0)
            .find(|&t| f.occ.blocked_at(x + t * dx, y + t * dy));
        let walked = f.occ.first_blocked(x, y, dx, dy, len);
        match (sampled, walked) {
            (Some(s), Some(w)) => {
                assert!((s - w).abs() < 0.002, "({x}, {y}) at {a}: sampled {s}, walked {w}");
                met += 1;
            }
            (None, None) => {}
            // A ray ending within a sample of a cell's face.
            (s, w) => assert!(s.or(w).is_some_and(|t| len - t < 0.002), "({x}, {y}) at {a}: {s:?} {w:?}"),
        }
    }
    assert!(met > 100, "most rays meet a wall or the edge: {met}");
}

#[test]
fn a_free_stretch_rules_out_the_poses_whose_map_blocks_it() {
    // A wall on column 15 (x from 60 cm). Particles around x = 50 cm facing +x; a beam that
    // passed 10 cm free says x < 50: the particles beyond lose, and the estimate moves back.
    let mut map = open_map();
    for y in 0..20 {
        map.set_obstacle((15, y), true);
    }
    let start = Pose { x: 50.0, y: 40.0, theta: 0.0 };
    let beam = [Reading { range_cm: 10.0, bearing_rad: 0.0 }];
    let mut f = Mcl::new(&map, MclConfig::default(), start).expect("a filter");
    f.reset(start, 4.0, 0.0).expect("a free pose");
    let before = f.estimate().pose.x;
    let c = f.correct_beams(&[], &beam).expect("finite");
    assert_eq!((c.used, c.free_used), (0, 1));
    let beyond: f64 = f.particles().iter().filter(|p| p.pose.x > 51.0).map(|p| p.weight).sum();
    assert!(beyond < 0.1, "weight beyond x = 51: {beyond}");
    assert!(f.estimate().pose.x < before - 1.5, "{before} -> {}", f.estimate().pose.x);
    // Turned away from the wall the same beam says nothing; so does a filter told that beams
    // miss walls (free_miss 1).
    let mut away = Mcl::new(&map, MclConfig::default(), start).expect("a filter");
    away.reset(start, 4.0, 0.0).expect("a free pose");
    let x0 = away.estimate().pose.x;
    away.correct_beams(&[], &[Reading { range_cm: 10.0, bearing_rad: PI }]).expect("finite");
    assert!((away.estimate().pose.x - x0).abs() < 1e-9);
    let mut cfg = MclConfig::default();
    cfg.sensor.free_miss = 1.0;
    let mut blind = Mcl::new(&map, cfg, start).expect("a filter");
    blind.reset(start, 4.0, 0.0).expect("a free pose");
    let x0 = blind.estimate().pose.x;
    assert_eq!(blind.correct_beams(&[], &beam).expect("finite").free_used, 0);
    assert!((blind.estimate().pose.x - x0).abs() < 1e-9);
    cfg.sensor.free_miss = 0.0;
    assert!(matches!(Mcl::new(&map, cfg, start), Err(MclError::Range { field: "free_miss", .. })));
    assert!(f.correct_beams(&[], &[Reading { range_cm: f64::NAN, bearing_rad: 0.0 }]).is_err());
}

#[test]
fn odometry_steps_recompose_the_motion() {
    let from = Pose { x: 3.0, y: -2.0, theta: 0.4 };
    for to in [
        Pose { x: 8.0, y: 1.0, theta: 1.0 },
        Pose { x: -1.0, y: -4.0, theta: 0.5 },
        Pose { x: 3.0, y: -2.0, theta: -2.0 },
    ] {
        let s = OdometryStep::between(from, to);
        let m = MotionNoise {
            proportional: 0.0,
            floor_rot_rad: 0.0,
            floor_trans_cm: 0.0,
            ..MotionNoise::from_wheel_noise(0.0)
        };
        let mut rng = crate::experiment::rng(1);
        let q = sample_motion_model_odometry(from, s, &m, &mut rng);
        assert!((q.x - to.x).abs() < 1e-9 && (q.y - to.y).abs() < 1e-9, "{q:?} {to:?}");
        assert!(wrap(q.theta - to.theta).abs() < 1e-9);
        assert!(s.rot1.abs() <= PI / 2.0);
    }
}

#[test]
fn the_motion_noise_matches_the_simulated_wheels() {
    // 100 cm straight at 5 %: the heading's deviation is 0.05·√2·√(100·v·dt)/T.
    let m = MotionNoise::from_wheel_noise(0.05);
    let expected = 0.05 * 2f64.sqrt() * (100.0 * TOP_SPEED_CM_S * TICK_S).sqrt() / TRACK_CM;
    assert!(((m.rot_var_per_cm * 100.0).sqrt() - expected).abs() < 1e-12);
}

#[test]
fn bad_settings_and_inputs_are_errors_not_panics() {
    let map = open_map();
    let start = Pose { x: 20.0, y: 20.0, theta: 0.0 };
    let c = MclConfig { particles: 0, ..MclConfig::default() };
    assert!(matches!(Mcl::new(&map, c, start), Err(MclError::Range { field: "particles", .. })));
    let mut c = MclConfig::default();
    c.sensor.sigma_cm = f64::NAN;
    assert!(matches!(Mcl::new(&map, c, start), Err(MclError::Range { field: "sigma_cm", .. })));
    let bad = Pose { x: f64::NAN, ..start };
    assert!(matches!(Mcl::new(&map, MclConfig::default(), bad), Err(MclError::NotFinite { .. })));
    let off = Pose { x: -5.0, ..start };
    assert!(matches!(Mcl::new(&map, MclConfig::default(), off), Err(MclError::Blocked { .. })));
    let mut f = Mcl::new(&map, MclConfig::default(), start).expect("a filter");
    assert!(f.predict(start, Pose { theta: f64::INFINITY, ..start }).is_err());
    assert!(f.correct(&[Reading { range_cm: -1.0, bearing_rad: 0.0 }]).is_err());
    assert!(f.correct(&[Reading { range_cm: 1.0, bearing_rad: f64::NAN }]).is_err());
    let mut full = open_map();
    for i in 0..full.len() {
        full.set_obstacle(full.cell(i), true);
    }
    assert!(matches!(Mcl::global(&full, MclConfig::default()), Err(MclError::NoFreeSpace)));
    assert_eq!(crate::error::Kind::kind(&MclError::NoFreeSpace), crate::error::ErrorKind::BadInput);
}

#[test]
fn global_localisation_spreads_over_the_free_space() {
    let mut map = open_map();
    for y in 0..20 {
        map.set_obstacle((10, y), true);
    }
    let f = Mcl::global(&map, MclConfig::default()).expect("a filter");
    assert_eq!(f.particles().len(), DEFAULT_PARTICLES);
    assert!(f.particles().iter().all(|p| !f.is_blocked(p.pose.x, p.pose.y)));
    // Both halves get particles, and the spread is the room's.
    let left = f.particles().iter().filter(|p| p.pose.x < 40.0).count();
    assert!((350..650).contains(&left), "{left}");
    assert!(f.estimate().spread_cm() > 20.0);
}

#[test]
fn wrap_stays_in_the_half_open_circle() {
    for a in [-7.0, -PI, -1.0, 0.0, 1.0, PI, 4.0, 100.0] {
        let w = wrap(a);
        assert!(w > -PI - 1e-12 && w <= PI + 1e-12, "{a} -> {w}");
        assert!(((w - a) / (2.0 * PI)).round() * 2.0 * PI - (w - a) < 1e-9);
    }
}

#[test]
fn moving_the_cloud_keeps_its_shape_and_lands_its_estimate() {
    // A cloud long along x (a match against a wall across y says nothing along x): moved onto a
    // pose 10 cm up and turned by 90°, it is as unsure as before, now along y.
    let mut map = open_map();
    map.set_obstacle((15, 5), true);
    let start = Pose { x: 30.0, y: 30.0, theta: 0.0 };
    let mut f = Mcl::new(&map, MclConfig { particles: 500, ..MclConfig::default() }, start).expect("a filter");
    f.reset(start, 0.0, 0.0).expect("free");
    let mut rng = crate::experiment::rng(3);
    for p in &mut f.particles {
        p.pose.x += 6.0 * gauss(&mut rng);
        p.pose.y += 0.5 * gauss(&mut rng);
    }
    let before = f.estimate();
    let to = Pose { x: 32.0, y: 40.0, theta: FRAC_PI_2 };
    f.move_to(to).expect("finite");
    let after = f.estimate();
    assert!((after.pose.x - to.x).abs() < 1e-9 && (after.pose.y - to.y).abs() < 1e-9, "{after:?}");
    assert!(wrap(after.pose.theta - to.theta).abs() < 1e-9);
    assert!((after.std_y_cm - before.std_x_cm).abs() < 1e-9 && (after.std_x_cm - before.std_y_cm).abs() < 1e-9);
    assert!(f.move_to(Pose { x: f64::NAN, ..to }).is_err());
    // Moved against a wall, the particles that would land on it take the place of free ones.
    f.move_to(Pose { x: 60.0, y: 22.0, theta: 0.0 }).expect("finite");
    assert!(f.particles().iter().all(|p| !f.is_blocked(p.pose.x, p.pose.y)));
    let sum: f64 = f.particles().iter().map(|p| p.weight).sum();
    assert!((sum - 1.0).abs() < 1e-9);
}
