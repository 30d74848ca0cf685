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
    // Nothing to report: it only ever waits at (10, 10) cm.
    let mut robot = Stopper::new(vec![], [10, 10], 0);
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

/// A robot that says hello, then stops again and again where it stands: each stop is `stop`
/// (its `OBST` lines) and a pose report, waiting, at `at` (cm, heading 0), at most `max_stops`
/// times; between stops, and after them, it reports that pose waiting. It keeps what the host
/// replied.
struct Stopper {
    seq: u8,
    requests: usize,
    stop: Vec<[i32; 2]>,
    at: [i32; 2],
    stops: usize,
    max_stops: usize,
    replies: Vec<ToRobot>,
}

impl Stopper {
    fn new(stop: Vec<[i32; 2]>, at: [i32; 2], max_stops: usize) -> Self {
        Self { seq: 0, requests: 0, stop, at, stops: 0, max_stops, replies: Vec::new() }
    }
}

impl RobotLink for Stopper {
    fn send(&mut self, frame: &Frame<ToRobot>) -> Result<(), LinkError> {
        self.replies.push(frame.msg.clone());
        Ok(())
    }
    fn poll(&mut self, _timeout: Duration) -> Result<Option<Frame<FromRobot>>, LinkError> {
        self.requests += 1;
        self.seq = self.seq.wrapping_add(1);
        let cycle = self.stop.len() + 4;
        let k = self.requests.saturating_sub(2) % cycle;
        let [x_cm, y_cm] = self.at;
        let waiting = FromRobot::Pose { x_cm, y_cm, heading_deg: 0, state: RobotState::Waiting };
        let msg = if self.requests == 1 {
            FromRobot::Hello { version: VERSION, name: "scripted".into() }
        } else if k < self.stop.len() && self.stops < self.max_stops {
            let [x_cm, y_cm] = self.stop[k];
            FromRobot::Obstacle { x_cm, y_cm }
        } else {
            if k == self.stop.len() {
                self.stops += 1;
            }
            waiting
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

fn narrow_gap() -> GridMap {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/narrow_gap50.json");
    acotc::map::formats::load(&path).expect("a shipped map")
}

/// The navigation of `robot` on the narrow gap (a wall at x = 24..25 with a one-cell gap at
/// y = 30, 4 cm cells), with its events.
fn stop_at_the_gap(robot: &mut Stopper) -> (acotc::robot::navigator::NavReport, Vec<NavEvent>) {
    let nav = NavConfig {
        link_timeout: Duration::from_millis(500),
        stop_timeout: Duration::from_millis(300),
        deadline: Duration::from_secs(60),
        ..NavConfig::default()
    };
    let navigator = Navigator::new(&narrow_gap(), &Preset::Exp2.params(), 3, nav).expect("valid parameters");
    let mut events = Vec::new();
    let report = navigator.run(robot, &AtomicBool::new(false), &mut |e| events.push(e.clone()));
    (report, events)
}

#[test]
fn a_reading_a_little_off_a_known_jamb_does_not_close_the_gap_beside_it() {
    // The robot stands before the gap, at (92, 122) cm in cell (23, 30), and reports one point
    // at (97, 121): in the gap's cell (24, 30), 1 cm from the face of the jamb (24, 29) below it.
    // That is the jamb seen from a pose 1 cm off; filed, it would seal the only way through.
    let mut robot = Stopper::new(vec![[97, 121]], [92, 122], 1);
    let (report, events) = stop_at_the_gap(&mut robot);
    let filed: Vec<_> = events.iter().filter(|e| matches!(e, NavEvent::Obstacle { new: true, .. })).collect();
    assert!(filed.is_empty(), "filed: {filed:?}");
    assert_eq!(report.obstacles_reported, 0);
    // The route planned at the stop still goes through the gap.
    let replanned = events
        .iter()
        .skip_while(|e| !matches!(e, NavEvent::Replanning { .. }))
        .find_map(|e| match e {
            NavEvent::Planned { cells, .. } => Some(cells.clone()),
            _ => None,
        })
        .expect("a route after the stop");
    assert!(replanned.contains(&(24, 30)) && replanned.contains(&(25, 30)), "{replanned:?}");
}

#[test]
fn cells_given_up_as_too_tight_are_tried_again_rather_than_sealed_for_good() {
    // Stop after stop before the gap for a jamb the map holds, (24, 31) at (97, 125): the route
    // cells beside it are given up as too tight, which leaves no route, so they are forgotten
    // and tried again. They are free on the map: however often that happens, they never become
    // a permanent obstacle, and the navigation ends because the robot keeps stopping, not
    // because the gap was sealed.
    let mut robot = Stopper::new(vec![[97, 125]], [92, 122], 100);
    let (report, events) = stop_at_the_gap(&mut robot);
    let forgotten = events.iter().filter(|e| matches!(e, NavEvent::Forgotten { .. })).count();
    assert!(forgotten >= 2, "{forgotten} forgettings");
    assert!(matches!(report.outcome, Outcome::NoRoute(ref why) if why.contains("in a row")), "{:?}", report.outcome);
}
