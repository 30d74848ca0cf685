//! The navigator against a scripted robot (no simulator, no radio): what it does when a robot
//! misbehaves in ways the simulated Boe-Bot does not, e.g. one that keeps stopping in front of an
//! obstacle it never reports (a lost `OBST` line, a firmware that stops short).

use std::sync::atomic::AtomicBool;
use std::time::Duration;

use acotc::aco::Preset;
use acotc::map::GridMap;
use acotc::robot::link::{LinkError, RobotLink};
use acotc::robot::navigator::{NavConfig, NavEvent, Navigator, Outcome};
use acotc::robot::protocol::{Frame, FromRobot, RobotState, ToRobot, VERSION};

/// A robot that says hello, then only ever reports that it waits at one pose.
struct AlwaysWaiting {
    seq: u8,
    requests: usize,
    replies: Vec<ToRobot>,
}

impl RobotLink for AlwaysWaiting {
    fn send(&mut self, frame: &Frame<ToRobot>) -> Result<(), LinkError> {
        self.replies.push(frame.msg.clone());
        Ok(())
    }
    fn poll(&mut self, _timeout: Duration) -> Result<Option<Frame<FromRobot>>, LinkError> {
        self.requests += 1;
        self.seq = self.seq.wrapping_add(1);
        let msg = if self.requests == 1 {
            FromRobot::Hello { version: VERSION, name: "scripted".into() }
        } else {
            FromRobot::Pose { x_cm: 10, y_cm: 10, heading_deg: 0, state: RobotState::Waiting }
        };
        Ok(Some(Frame { seq: self.seq, msg }))
    }
    fn rejected(&self) -> u64 {
        0
    }
    fn reconnect(&mut self) -> Result<(), LinkError> {
        Ok(())
    }
    fn describe(&self) -> String {
        "scripted robot".into()
    }
}

#[test]
fn a_robot_that_waits_without_reporting_is_not_resumed_for_ever() {
    let map = GridMap::new(50, 50).expect("size");
    let nav = NavConfig {
        link_timeout: Duration::from_millis(500),
        stop_timeout: Duration::from_millis(300),
        deadline: Duration::from_secs(60),
        ..NavConfig::default()
    };
    let navigator = Navigator::new(&map, &Preset::Exp2.params(), 3, nav).expect("valid parameters");
    let mut robot = AlwaysWaiting { seq: 0, requests: 0, replies: Vec::new() };
    let mut events = Vec::new();
    let report = navigator.run(&mut robot, &AtomicBool::new(false), &mut |e| events.push(e.clone()));
    // It ends by itself, long before the deadline, with a reason, and stops the robot.
    assert!(matches!(report.outcome, Outcome::NoRoute(ref why) if why.contains("in a row")), "{:?}", report.outcome);
    assert!(robot.requests < 2_000, "{} requests before it gave up", robot.requests);
    assert!(robot.replies.contains(&ToRobot::Stop), "no STOP sent");
    let resumes = events.iter().filter(|e| matches!(e, NavEvent::Resumed { .. })).count();
    let replans = events.iter().filter(|e| matches!(e, NavEvent::Replanning { .. })).count();
    assert!(replans >= 2, "{replans} replans");
    assert!(resumes <= 4 * (replans + 1), "{resumes} resumes for {replans} replans");
}
