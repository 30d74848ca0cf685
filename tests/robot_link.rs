//! Mode II end to end over a real pseudo-terminal: the navigator with the serial transport on one
//! side, the simulated Boe-Bot on the other, with hidden obstacles and every injected fault.

use std::process::{Command, Stdio};
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

mod common;

use acotc::aco::Preset;
use acotc::map::GridMap;
use acotc::robot::link::{Framed, LinkError, RobotLink};
use acotc::robot::navigator::{NavConfig, NavEvent, NavReport, Navigator, Outcome};
use acotc::robot::protocol::{RobotState, ToRobot};
use acotc::robot::serial::SerialTransport;
use acotc::robot::sim::{self, FaultKind, FaultPlan, SimConfig, SimStatus};
use serialport::SerialPort as _;

/// The contract's scene: a free 50 × 50 map for the planner; the world holds a 17 × 13 block
/// across the diagonal that the planner does not know.
fn scene() -> (GridMap, GridMap) {
    let map = GridMap::new(50, 50).expect("50 x 50 is a valid size");
    let mut world = map.clone();
    for y in 18..31 {
        for x in 16..33 {
            world.set_obstacle((x, y), true);
        }
    }
    (map, world)
}

fn quick() -> NavConfig {
    NavConfig {
        link_timeout: Duration::from_millis(1000),
        reconnect_window: Duration::from_millis(2000),
        stop_timeout: Duration::from_millis(1500),
        deadline: Duration::from_secs(60),
        ..NavConfig::default()
    }
}

/// Runs a navigation over a pty against an in-process simulated robot.
fn run(map: &GridMap, world: GridMap, faults: FaultPlan, nav: NavConfig) -> (NavReport, SimStatus, Vec<NavEvent>) {
    run_with(map, world, faults, nav, sim::DEFAULT_SENSOR_RANGE_CM)
}

fn run_with(
    map: &GridMap,
    world: GridMap,
    faults: FaultPlan,
    nav: NavConfig,
    range_cm: f64,
) -> (NavReport, SimStatus, Vec<NavEvent>) {
    let (master, slave) = serialport::TTYPort::pair().expect("a pseudo-terminal");
    let path = slave.name().expect("the pty has a path");
    let mut cfg = SimConfig::new(world);
    cfg.start = map.start();
    cfg.time_scale = 40.0;
    cfg.faults = faults;
    cfg.sensor_range_cm = range_cm;
    let (handle, robot) = sim::spawn(cfg, Box::new(SerialTransport::from_port(Box::new(master), &path)));
    let transport = SerialTransport::open(&path, 9600).expect("the pty opens like /dev/rfcomm0");
    let mut link: Box<dyn RobotLink> = Box::new(Framed::new(Box::new(transport)));
    let navigator = Navigator::new(map, &Preset::Exp2.params(), 7, nav).expect("valid parameters");
    let mut events = Vec::new();
    let report = navigator.run(link.as_mut(), &AtomicBool::new(false), &mut |e| events.push(e.clone()));
    // Give the robot time to notice a lost heartbeat, then stop it.
    std::thread::sleep(Duration::from_millis(400));
    handle.stop.store(true, std::sync::atomic::Ordering::Relaxed);
    let _ = robot.join();
    drop(slave);
    (report, handle.snapshot(), events)
}

fn assert_arrived(r: &NavReport, what: &str) {
    assert_eq!(r.outcome, Outcome::Reached, "{what}: {:?}", r.events.last());
    assert!(r.reached && r.replans >= 1, "{what}: replans {}", r.replans);
    let [x, y] = *r.trajectory.last().expect("poses were reported");
    assert!((x - 194.0).hypot(y - 194.0) < 6.0, "{what}: ended at ({x}, {y})");
    // The reported obstacles are on the kept map.
    assert!(r.map.obstacle_count() >= r.obstacles_reported && r.obstacles_reported > 0, "{what}");
}

#[test]
fn hidden_obstacle_forces_a_replan_and_the_robot_arrives() {
    let (map, world) = scene();
    let (r, s, events) = run(&map, world, FaultPlan::default(), quick());
    assert_arrived(&r, "no fault");
    assert!(events.iter().any(|e| matches!(e, NavEvent::Planned { replan: true, .. })));
    assert!(s.received.iter().any(|m| matches!(m, ToRobot::Route { route, .. } if *route >= 2)));
    assert_eq!(r.rejected_lines, 0);
    // Every obstacle the planner learnt is a real one in the world.
    let (_, world) = scene();
    for i in 0..r.map.len() {
        if r.map.obstacles()[i] {
            assert!(world.obstacles()[i], "ghost obstacle at {:?}", r.map.cell(i));
        }
    }
}

fn fault(kind: FaultKind, rate: f64) -> FaultPlan {
    FaultPlan { kind: Some(kind), rate, ..FaultPlan::default() }
}

#[test]
fn recovers_from_corrupted_bytes() {
    let (map, world) = scene();
    let (r, s, _) = run(&map, world, fault(FaultKind::Corrupt, 0.15), quick());
    assert_arrived(&r, "corrupt");
    assert!(r.rejected_lines > 0 || s.rejected > 0, "nothing was corrupted");
    assert!(s.retransmissions > 0);
}

#[test]
fn recovers_from_lost_lines() {
    let (map, world) = scene();
    let (r, s, _) = run(&map, world, fault(FaultKind::Drop, 0.15), quick());
    assert_arrived(&r, "drop");
    assert!(s.retransmissions > 0 && r.repeated_requests > 0);
}

#[test]
fn recovers_from_a_garbage_flood() {
    let (map, world) = scene();
    let (r, _, _) = run(&map, world, fault(FaultKind::Garbage, 0.5), quick());
    assert_arrived(&r, "garbage");
    assert!(r.rejected_lines > 20, "rejected {}", r.rejected_lines);
}

#[test]
fn recovers_from_a_robot_reset() {
    let (map, world) = scene();
    let (r, s, events) =
        run(&map, world, FaultPlan { kind: Some(FaultKind::Reset), after: 3, ..FaultPlan::default() }, quick());
    assert_arrived(&r, "reset");
    assert_eq!((s.resets, r.recoveries), (1, 1));
    assert!(events.contains(&NavEvent::RobotReset));
    assert!(s.received.iter().any(|m| matches!(m, ToRobot::SetPose { x_cm, .. } if *x_cm > 10)));
}

#[test]
fn recovers_from_a_link_dropped_mid_route() {
    let (map, world) = scene();
    // Silent for longer than the link timeout: the host sees trouble, reopens, resumes.
    let plan = FaultPlan { kind: Some(FaultKind::Disconnect), after: 2, duration_s: 1.6, ..FaultPlan::default() };
    let (r, s, events) = run(&map, world, plan, quick());
    assert_arrived(&r, "disconnect");
    assert!(events.iter().any(|e| matches!(e, NavEvent::LinkTrouble { .. })));
    assert!(events.contains(&NavEvent::LinkRecovered));
    assert!(s.heartbeat_halts >= 1, "the robot should have halted by itself");
    assert!(events.iter().any(|e| matches!(e, NavEvent::Resumed { .. })));
}

#[test]
fn a_link_gone_for_good_ends_in_an_explained_stop() {
    let (map, world) = scene();
    let plan = FaultPlan { kind: Some(FaultKind::Disconnect), after: 2, duration_s: 0.0, ..FaultPlan::default() };
    let t0 = Instant::now();
    let (r, s, _) = run(&map, world, plan, quick());
    let Outcome::LinkFailure(why) = &r.outcome else { panic!("{:?}", r.outcome) };
    assert!(why.contains("gave up") && why.contains("halts by itself"), "{why}");
    assert!(!r.reached && t0.elapsed() < Duration::from_secs(20));
    assert_ne!(s.state, Some(RobotState::Following), "the robot must not drive on");
    // The map and the obstacles reported before the drop are kept.
    assert!(r.map.obstacle_count() >= r.obstacles_reported);
}

#[test]
fn no_route_left_stops_the_robot_and_says_why() {
    let map = GridMap::new(20, 20).expect("valid size");
    let mut world = map.clone();
    for y in 0..20 {
        for x in 9..11 {
            world.set_obstacle((x, y), true);
        }
    }
    let (r, s, _) = run_with(&map, world, FaultPlan::default(), quick(), 40.0);
    let Outcome::NoRoute(why) = &r.outcome else { panic!("{:?}", r.outcome) };
    assert!(why.contains("no route"), "{why}");
    assert_eq!(s.received.last(), Some(&ToRobot::Stop), "the robot was not told to stop");
    assert_eq!(s.state, Some(RobotState::Idle));
    assert!(r.replans >= 1 && r.map.obstacle_count() > 0);
}

#[test]
fn the_sim_robot_binary_on_a_pty_and_the_navigate_command() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let (map, world) = scene();
    let map_path = dir.path().join("free.json");
    let world_path = dir.path().join("world.json");
    acotc::map::formats::save(&map, &map_path).expect("saves");
    acotc::map::formats::save(&world, &world_path).expect("saves");
    let exe = common::EXE;
    let world_arg = world_path.display().to_string();
    let (mut sim, dev) =
        common::sim_robot(&["--world", &world_arg, "--start", "2,2", "--time-scale", "40"], Stdio::null());
    let out = Command::new(exe)
        .arg("navigate")
        .arg(&map_path)
        .args(["--robot", &format!("serial:{dev}"), "--start", "2,2", "--target", "48,48", "--json"])
        .output()
        .expect("navigate runs");
    let _ = sim.kill();
    let _ = sim.wait();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_str(stdout.lines().last().expect("a JSON line")).expect("JSON");
    for k in ["reached", "replans", "obstacles_reported", "distance_cm", "waypoints_sent", "trajectory", "events"] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    assert_eq!(v["reached"], true);
    assert!(v["replans"].as_u64() >= Some(1));
}

#[test]
fn navigate_exit_codes_for_bad_input_and_a_missing_port() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let map_path = dir.path().join("m.json");
    acotc::map::formats::save(&GridMap::new(10, 10).expect("valid"), &map_path).expect("saves");
    let exe = env!("CARGO_BIN_EXE_acotc");
    let code = |robot: &str| {
        let o = Command::new(exe).arg("navigate").arg(&map_path).args(["--robot", robot]).output().expect("runs");
        (o.status.code(), String::from_utf8_lossy(&o.stderr).into_owned())
    };
    let (c, e) = code("carrier-pigeon");
    assert_eq!(c, Some(2), "{e}");
    let (c, e) = code("serial:/dev/does-not-exist@9600");
    assert_eq!(c, Some(3), "{e}");
    assert!(e.contains("/dev/does-not-exist"), "{e}");
    let (c, e) = code("serial:/dev/ttyS0@fast");
    assert_eq!(c, Some(2), "{e}");
}

#[test]
fn ble_without_an_adapter_fails_fast_and_clearly() {
    let t0 = Instant::now();
    // A name no robot in range has: the connection fails on every machine, with an adapter or not.
    let r = acotc::robot::ble::BleTransport::connect("acotc-test-no-such-robot-7f3a");
    let took = t0.elapsed();
    match r {
        Err(LinkError::BleUnavailable(why)) => {
            assert!(took < Duration::from_millis(3500), "took {took:?}");
            let msg = LinkError::BleUnavailable(why).to_string();
            assert!(msg.starts_with("Bluetooth LE unavailable: "), "{msg}");
        }
        Err(e) => {
            assert!(took < Duration::from_secs(25), "{e} after {took:?}");
            assert!(e.to_string().contains("acotc-test-no-such-robot-7f3a"), "the message names the robot: {e}");
        }
        Ok(_) => panic!("connected to a robot that does not exist"),
    }
    let t0 = Instant::now();
    let _ = acotc::robot::ble::scan(Duration::from_millis(200));
    assert!(t0.elapsed() < Duration::from_millis(3600));
}
