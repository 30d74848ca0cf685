//! Experiment 4: an obstacle appears on the route while the simulated Boe-Bot follows
//! it; the robot reports it, the colony replans from the robot's position, the robot arrives
//! without touching anything. Once through the library, once through the binary with its figure.

use std::process::Command;
use std::sync::atomic::AtomicBool;

use acotc::robot::exp4::{self, Exp4Config};

#[test]
fn the_obstacle_on_the_route_is_reported_and_driven_around() {
    let r = exp4::run(&Exp4Config::new(1), &AtomicBool::new(false), &mut |_| {}).expect("runs");
    assert!(r.nav.reached, "{:?}", r.nav.outcome);
    assert!(!r.obstacle.is_empty());
    assert!(r.first_route.iter().any(|c| r.obstacle.contains(c)), "the obstacle lies on the first route");
    assert!(r.nav.replans >= 1 && r.nav.obstacles_reported >= 1);
    assert!(!r.replanned_route.is_empty());
    assert!(r.replanned_route.iter().all(|c| !r.obstacle.contains(c)), "the new route avoids it");
    assert_eq!(r.collisions, 0);
    assert_eq!(r.robot_radius_cm, exp4::BOEBOT_RADIUS_CM);
    // 10 cm over 5 cm cells, plus half a cell: the body clears the obstacle cells' faces.
    assert_eq!(r.cspace_radius_cells, 2.5);
    // The replanned route starts where the robot was, not at the start.
    assert_ne!(r.replanned_route[0], r.known.start());
    assert!(r.true_trajectory.len() > 10);
}

#[test]
fn the_command_prints_json_and_writes_its_figure() {
    let dir = std::env::temp_dir().join(format!("acotc-exp4-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let png = dir.join("fig12a.png");
    let out = Command::new(env!("CARGO_BIN_EXE_acotc"))
        .args(["exp4", "--json", "--quiet", "--seed", "2", "--plot"])
        .arg(&png)
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(v["reached"], true);
    assert!(v["replans"].as_u64().is_some_and(|n| n >= 1));
    assert_eq!(v["collisions"], 0);
    assert!(v["trajectory"].as_array().is_some_and(|t| t.len() > 10));
    assert!(v["paths"].as_array().is_some_and(|p| p.len() >= 2), "a drivable path per plan");
    let bytes = std::fs::read(&png).expect("the figure is written");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let (w, h) = (
        u32::from_be_bytes(bytes[16..20].try_into().expect("4")),
        u32::from_be_bytes(bytes[20..24].try_into().expect("4")),
    );
    assert!(w >= 400 && h >= 400, "{w}×{h}");
    let _ = std::fs::remove_dir_all(&dir);
}
