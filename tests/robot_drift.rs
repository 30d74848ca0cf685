//! Mode II on an imperfect robot (issue 10), end to end over a pseudo-terminal with the real
//! binaries: a drifting simulated Boe-Bot (`sim-robot --noise`) that reaches the target without
//! touching anything, and Ctrl-C during `acotc navigate` that sends `STOP` before exiting 130.

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

const EXE: &str = env!("CARGO_BIN_EXE_acotc");

/// Starts `acotc sim-robot --verbose` with `args`; returns the child, its pty path and a channel
/// with every stderr line it writes.
fn sim_robot(args: &[&str]) -> (Child, String, mpsc::Receiver<String>) {
    let mut sim = Command::new(EXE)
        .args(["sim-robot", "--verbose"])
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("sim-robot starts");
    let mut first = String::new();
    BufReader::new(sim.stdout.take().expect("piped")).read_line(&mut first).expect("a first line");
    let dev = first.trim().to_string();
    assert!(dev.starts_with("/dev/pts/"), "first line {first:?}");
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

#[test]
fn a_drifting_robot_reaches_the_target_without_a_collision() {
    let (sim, dev, sim_log) =
        sim_robot(&["--world", "maps/cluttered50.json", "--noise", "0.05", "--seed", "3", "--time-scale", "40"]);
    let out = Command::new(EXE)
        .args(["navigate", "maps/free50.json", "--robot", &format!("serial:{dev}"), "--seed", "3", "--json"])
        .output()
        .expect("navigate runs");
    stop(sim);
    // The robot's stderr closed with it: every line it logged is in the channel.
    let log: Vec<String> = sim_log.iter().collect();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let v: serde_json::Value = serde_json::from_str(stdout.lines().last().expect("a JSON line")).expect("JSON");
    assert_eq!(v["reached"], true, "{stderr}");
    assert!(v["obstacles_reported"].as_u64() > Some(0), "the world hides obstacles: {stderr}");
    // The simulated body never touched an obstacle (the robot logs every contact).
    let contacts: Vec<&String> = log.iter().filter(|l| l.contains("collision")).collect();
    assert!(contacts.is_empty(), "{contacts:?}");
    // The robot logged the lines it exchanged, among them the route's waypoints.
    assert!(log.iter().any(|l| l.contains("<- $") && l.contains(",WP,")), "{:?}", log.first());
    assert!(log.iter().any(|l| l.contains("-> $") && l.contains(",OBST,")), "no obstacle reported");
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
