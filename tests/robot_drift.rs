//! Mode II on an imperfect robot, end to end over a pseudo-terminal with the real
//! binaries: a drifting simulated Boe-Bot (`sim-robot --noise`) that reaches the target without
//! touching anything, and Ctrl-C during `acotc navigate` that sends `STOP` before exiting 130.

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

mod common;
use common::EXE;

/// Starts `acotc sim-robot --verbose` with `args`; returns the child, its pty path and a channel
/// with every stderr line it writes.
fn sim_robot(args: &[&str]) -> (Child, String, mpsc::Receiver<String>) {
    let verbose: Vec<&str> = std::iter::once("--verbose").chain(args.iter().copied()).collect();
    let (mut sim, dev) = common::sim_robot(&verbose, Stdio::piped());
    let log = lines(sim.stderr.take().expect("piped"));
    (sim, dev, log)
}

fn lines(r: impl std::io::Read + Send + 'static) -> mpsc::Receiver<String> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for l in BufReader::new(r).lines().map_while(Result::ok) {
            if tx.send(l).is_err() {
                break;
            }
        }
    });
    rx
}

/// Waits (with a generous hang guard) for a line that satisfies `want`; returns it.
fn wait_for(rx: &mpsc::Receiver<String>, seen: &mut Vec<String>, want: impl Fn(&str) -> bool) -> Option<String> {
    let until = Instant::now() + Duration::from_secs(120);
    while Instant::now() < until {
        match rx.recv_timeout(Duration::from_millis(200)) {
            Ok(l) => {
                let hit = want(&l);
                seen.push(l.clone());
                if hit {
                    return Some(l);
                }
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => return None,
        }
    }
    None
}

fn stop(mut c: Child) {
    let _ = c.kill();
    let _ = c.wait();
}

/// Runs `sim-robot --noise 0.05 --seed SEED` on the cluttered world against `navigate` on the
/// free map over the pty; returns navigate's exit code, its JSON and stderr, and the robot's log.
fn drifting_run(seed: &str) -> (Option<i32>, serde_json::Value, String, Vec<String>) {
    let (sim, dev, sim_log) =
        sim_robot(&["--world", "maps/cluttered50.json", "--noise", "0.05", "--seed", seed, "--time-scale", "40"]);
    let out = Command::new(EXE)
        .args(["navigate", "maps/free50.json", "--robot", &format!("serial:{dev}"), "--seed", seed, "--json"])
        .output()
        .expect("navigate runs");
    stop(sim);
    // The robot's stderr closed with it: every line it logged is in the channel.
    let log: Vec<String> = sim_log.iter().collect();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let v = stdout.lines().last().and_then(|l| serde_json::from_str(l).ok()).unwrap_or_default();
    (out.status.code(), v, stderr, log)
}

#[test]
fn a_drifting_robot_reaches_the_target() {
    let (code, v, stderr, log) = drifting_run("1");
    assert_eq!(code, Some(0), "{stderr}");
    assert_eq!(v["reached"], true, "{stderr}");
    assert!(v["obstacles_reported"].as_u64() > Some(0), "the world hides obstacles: {stderr}");
    // The robot logged the lines it exchanged, among them the route's waypoints and its readings.
    assert!(log.iter().any(|l| l.contains("<- $") && l.contains(",WP,")), "{:?}", log.first());
    assert!(log.iter().any(|l| l.contains("-> $") && l.contains(",OBST,")), "no obstacle reported");
}

/// The target: no contact in any run (docs/BENCHMARKS.md, "Mode II under drift").
#[test]
fn a_drifting_robot_never_touches_an_obstacle() {
    let (code, _, stderr, log) = drifting_run("1");
    assert_eq!(code, Some(0), "{stderr}");
    // The robot logs every contact of its body with an obstacle.
    let contacts: Vec<&String> = log.iter().filter(|l| l.contains("collision")).collect();
    assert!(contacts.is_empty(), "{contacts:?}");
}

#[test]
fn ctrl_c_sends_stop_to_the_robot_and_exits_130() {
    // Real time, so the route is still being driven when Ctrl-C arrives.
    let (sim, dev, sim_log) = sim_robot(&["--world", "maps/free50.json", "--time-scale", "1"]);
    let mut nav = Command::new(EXE)
        .args(["navigate", "maps/free50.json", "--robot", &format!("serial:{dev}")])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("navigate starts");
    let nav_log = lines(nav.stderr.take().expect("piped"));
    let mut seen = Vec::new();
    let go = wait_for(&nav_log, &mut seen, |l| l.contains("connected to"));
    assert!(go.is_some(), "navigate never connected: {seen:?}");
    // Wait until the robot drives (it has received GO), then press Ctrl-C.
    let mut robot_seen = Vec::new();
    let driving = wait_for(&sim_log, &mut robot_seen, |l| l.contains("<- $") && l.contains(",GO,"));
    assert!(driving.is_some(), "the robot never got GO: {robot_seen:?}");
    let pid = nav.id().to_string();
    let kill = Command::new("kill").args(["-INT", &pid]).status().expect("kill runs");
    assert!(kill.success());
    let stopped = wait_for(&sim_log, &mut robot_seen, |l| l.contains("<- $") && l.contains(",STOP,0,0,0,0*"));
    // A hang guard only: navigate must exit by itself.
    let until = Instant::now() + Duration::from_secs(60);
    let status = loop {
        if let Some(s) = nav.try_wait().expect("wait works") {
            break Some(s);
        }
        if Instant::now() > until {
            break None;
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let _ = wait_for(&nav_log, &mut seen, |_| false);
    if status.is_none() {
        let _ = nav.kill();
    }
    stop(sim);
    assert!(
        stopped.is_some(),
        "the robot never logged STOP: {:?}",
        robot_seen.iter().rev().take(10).collect::<Vec<_>>()
    );
    assert_eq!(status.and_then(|s| s.code()), Some(130), "{seen:?}");
    assert!(seen.iter().any(|l| l.contains("cancelled")), "{seen:?}");
}
