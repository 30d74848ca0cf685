//! The robot protocol on its own: round trips, arbitrary bytes, corrupted lines; and the side
//! readings of version 2 end to end: an old (version 1) simulated robot that never sends them
//! still arrives, a new one sends them while it drives and the navigator counts them.

use std::sync::atomic::AtomicBool;
use std::time::Duration;

use acotc::aco::Preset;
use acotc::map::GridMap;
use acotc::robot::link::{Framed, LinkError, RobotLink, mem_pair};
use acotc::robot::mission::{self, Mission, MissionEvent, MissionReport, RobotSpec};
use acotc::robot::navigator::{NavConfig, NavEvent, Navigator, Outcome};
use acotc::robot::protocol::{
    Decoder, Frame, FromRobot, MAX_LINE, MAX_SIDE_CM, ProtocolError, RobotState, SideReadings, ToRobot, VERSION,
    checksum, decode_line, encode,
};
use acotc::robot::sim::{self, SimConfig};
use proptest::prelude::*;

fn coord() -> impl Strategy<Value = i32> {
    -32768i32..=32767
}

fn from_robot() -> impl Strategy<Value = FromRobot> {
    let state = prop_oneof![
        Just(RobotState::Idle),
        Just(RobotState::Following),
        Just(RobotState::Waiting),
        Just(RobotState::Halted)
    ];
    prop_oneof![
        (any::<u16>(), "[A-Za-z0-9_-]{1,12}").prop_map(|(version, name)| FromRobot::Hello { version, name }),
        (coord(), coord(), 0i32..360, state).prop_map(|(x_cm, y_cm, heading_deg, state)| FromRobot::Pose {
            x_cm,
            y_cm,
            heading_deg,
            state
        }),
        (any::<u8>(), any::<u16>()).prop_map(|(route, index)| FromRobot::Next { route, index }),
        (any::<u8>(), any::<u16>(), coord(), coord()).prop_map(|(route, index, x_cm, y_cm)| FromRobot::Reached {
            route,
            index,
            x_cm,
            y_cm
        }),
        (coord(), coord()).prop_map(|(x_cm, y_cm)| FromRobot::Obstacle { x_cm, y_cm }),
        any::<u8>().prop_map(|route| FromRobot::Done { route }),
        any::<u8>().prop_map(|code| FromRobot::Error { code }),
        side().prop_map(FromRobot::Side),
    ]
}

fn side_range() -> impl Strategy<Value = Option<u16>> {
    prop::option::of(0..=MAX_SIDE_CM)
}

fn side() -> impl Strategy<Value = SideReadings> {
    (coord(), coord(), 0i32..360, side_range(), side_range()).prop_map(
        |(x_cm, y_cm, heading_deg, left_cm, right_cm)| SideReadings { x_cm, y_cm, heading_deg, left_cm, right_cm },
    )
}

/// `body` as a line with a correct checksum.
fn line(body: &str) -> String {
    format!("${body}*{:02X}", checksum(body.as_bytes()))
}

fn to_robot() -> impl Strategy<Value = ToRobot> {
    prop_oneof![
        any::<u16>().prop_map(|version| ToRobot::Welcome { version }),
        Just(ToRobot::Ok),
        Just(ToRobot::Stop),
        (any::<u8>(), any::<u16>()).prop_map(|(route, count)| ToRobot::Route { route, count }),
        (any::<u8>(), any::<u16>(), coord(), coord()).prop_map(|(route, index, x_cm, y_cm)| ToRobot::Waypoint {
            route,
            index,
            x_cm,
            y_cm
        }),
        any::<u8>().prop_map(|route| ToRobot::Go { route }),
        (coord(), coord(), 0i32..360).prop_map(|(x_cm, y_cm, heading_deg)| ToRobot::SetPose {
            x_cm,
            y_cm,
            heading_deg
        }),
        any::<u8>().prop_map(|code| ToRobot::Error { code }),
    ]
}

proptest! {
    #[test]
    fn requests_round_trip(seq in any::<u8>(), msg in from_robot()) {
        let f = Frame { seq, msg };
        let line = encode(&f);
        prop_assert!(line.len() <= MAX_LINE, "{line}");
        prop_assert_eq!(decode_line::<FromRobot>(line.trim_end().as_bytes()), Ok(f.clone()));
        let mut d = Decoder::<FromRobot>::new();
        prop_assert_eq!(d.feed(line.as_bytes()), vec![f]);
    }

    #[test]
    fn replies_round_trip_in_any_chunks(frames in proptest::collection::vec((any::<u8>(), to_robot()), 1..8), cut in 1usize..17) {
        let frames: Vec<Frame<ToRobot>> = frames.into_iter().map(|(seq, msg)| Frame { seq, msg }).collect();
        let bytes: Vec<u8> = frames.iter().flat_map(|f| encode(f).into_bytes()).collect();
        let mut d = Decoder::<ToRobot>::new();
        let mut got = Vec::new();
        for chunk in bytes.chunks(cut) {
            got.extend(d.feed(chunk));
        }
        prop_assert_eq!(got, frames);
        prop_assert_eq!(d.rejected(), 0);
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let mut d = Decoder::<FromRobot>::new();
        let _ = d.feed(&bytes);
        let mut e = Decoder::<ToRobot>::new();
        let _ = e.feed(&bytes);
        let _ = decode_line::<FromRobot>(&bytes);
    }

    #[test]
    fn a_corrupted_line_is_rejected_and_counted(seq in any::<u8>(), msg in from_robot(), pos in any::<usize>(), flip in 1u8..=255) {
        let good = encode(&Frame { seq, msg });
        let mut line = good.clone().into_bytes();
        // Corrupt one byte of the body or checksum (not the framing `$` or the line end).
        let i = 1 + pos % (line.len() - 3);
        line[i] ^= flip;
        prop_assume!(!matches!(line[i], b'$' | b'\r' | b'\n'));
        let mut d = Decoder::<FromRobot>::new();
        let got = d.feed(&line);
        prop_assert!(got.is_empty(), "accepted a corrupted line {:?}", String::from_utf8_lossy(&line));
        prop_assert_eq!(d.rejected(), 1);
        // And the decoder is fine afterwards.
        prop_assert_eq!(d.feed(good.as_bytes()).len(), 1);
    }
}

proptest! {
    #[test]
    fn side_readings_round_trip_over_their_ranges(seq in any::<u8>(), side in side()) {
        let f = Frame { seq, msg: FromRobot::Side(side) };
        let l = encode(&f);
        prop_assert!(l.len() <= MAX_LINE, "{l}");
        let range = |r: Option<u16>| r.map_or("-1".to_string(), |r| r.to_string());
        let body = format!(
            "{seq},SIDE,{},{},{},{},{}",
            side.x_cm, side.y_cm, side.heading_deg, range(side.left_cm), range(side.right_cm)
        );
        prop_assert_eq!(&l, &format!("{}\r\n", line(&body)));
        prop_assert_eq!(Decoder::<FromRobot>::new().feed(l.as_bytes()), vec![f]);
    }

    #[test]
    fn side_readings_out_of_range_are_refused_even_with_a_good_checksum(
        side in side(),
        range in prop_oneof![(i32::from(MAX_SIDE_CM) + 1)..=999_999, -99_999i32..=-2],
        which in 0usize..3,
    ) {
        let mut f: Vec<String> = vec![
            side.x_cm.to_string(), side.y_cm.to_string(), side.heading_deg.to_string(),
            side.left_cm.map_or("-1".into(), |r| r.to_string()), side.right_cm.map_or("-1".into(), |r| r.to_string()),
        ];
        // A range out of 0..=MAX_SIDE_CM and not -1, or a heading outside 0..360.
        match which {
            0 => f[3] = range.to_string(),
            1 => f[4] = range.to_string(),
            _ => f[2] = (if range < 0 { range } else { 359 + range }).to_string(),
        }
        let l = line(&format!("3,SIDE,{}", f.join(",")));
        let e = decode_line::<FromRobot>(l.as_bytes());
        prop_assert!(matches!(e, Err(ProtocolError::BadField { .. })), "{l}: {e:?}");
        let mut d = Decoder::<FromRobot>::new();
        let got = d.feed(format!("{l}\r\n").as_bytes());
        prop_assert!(got.is_empty());
        prop_assert_eq!(d.rejected(), 1);
    }
}

#[test]
fn cut_or_corrupted_side_lines_are_rejected() {
    let good = encode(&Frame {
        seq: 9,
        msg: FromRobot::Side(SideReadings { x_cm: 60, y_cm: 62, heading_deg: 45, left_cm: Some(17), right_cm: None }),
    });
    let mut d = Decoder::<FromRobot>::new();
    // Cut short by the next line's `$`, a field dropped, a case-flipped checksum, a flipped digit.
    let cut = &good[..good.len() - 6];
    let dropped = line("9,SIDE,60,62,45,17");
    let lower =
        good.replace(&good[good.len() - 4..good.len() - 2], &good[good.len() - 4..good.len() - 2].to_lowercase());
    let flipped = good.replacen("17", "18", 1);
    let mut bytes = cut.as_bytes().to_vec();
    for l in [format!("{dropped}\r\n"), lower.clone(), flipped] {
        bytes.extend_from_slice(l.as_bytes());
    }
    bytes.extend_from_slice(good.as_bytes());
    let got = d.feed(&bytes);
    assert_eq!(got.len(), 1 + usize::from(lower == good), "{got:?}");
    assert_eq!(d.rejected(), 3 + u64::from(lower != good));
}

/// A 20 × 20 map (4 cm cells) from (2, 2) to (17, 17); the world holds a wall the planner does
/// not know, with a corridor along it so the side sensors see something.
fn scene() -> (GridMap, GridMap) {
    let mut map = GridMap::new(20, 20).expect("valid size");
    map.set_start((2, 2));
    map.set_target((17, 17));
    let mut world = map.clone();
    for y in 4..16 {
        world.set_obstacle((9, y), true);
    }
    (map, world)
}

fn simulated(protocol: u16) -> (MissionReport, Vec<NavEvent>) {
    let (map, world) = scene();
    let mut cfg = SimConfig::new(world);
    cfg.start = map.start();
    cfg.time_scale = 50.0;
    cfg.protocol = protocol;
    let nav = NavConfig { deadline: Duration::from_secs(120), ..NavConfig::default() };
    let m = Mission { map, params: Preset::Exp2.params(), seed: 5, nav, robot: RobotSpec::Simulated(Box::new(cfg)) };
    let mut events = Vec::new();
    let r = mission::run(m, &AtomicBool::new(false), &mut |e| {
        if let MissionEvent::Nav(e, _) = e {
            events.push(e.clone());
        }
    })
    .expect("the mission starts");
    (r, events)
}

#[test]
fn an_old_robot_that_never_sends_side_readings_still_arrives() {
    let (r, events) = simulated(1);
    assert_eq!(r.nav.outcome, Outcome::Reached, "{:?}", r.nav.events.last());
    assert!(r.nav.replans >= 1, "the hidden wall was reported");
    assert_eq!(r.nav.side_readings, 0);
    assert!(!events.iter().any(|e| matches!(e, NavEvent::Side(_))));
    assert!(events.iter().any(|e| matches!(e, NavEvent::Connected { version: 1, .. })));
    // It was welcomed with its own version and heard nothing a version 1 robot does not know.
    let status = r.truth.expect("simulated").status;
    assert!(status.received.contains(&ToRobot::Welcome { version: 1 }));
    assert!(!status.received.iter().any(|m| matches!(m, ToRobot::Welcome { version } if *version != 1)));
}

#[test]
fn a_new_robot_sends_side_readings_while_it_drives_and_the_navigator_counts_them() {
    let (r, events) = simulated(VERSION);
    assert_eq!(r.nav.outcome, Outcome::Reached, "{:?}", r.nav.events.last());
    let sides: Vec<SideReadings> =
        events.iter().filter_map(|e| if let NavEvent::Side(s) = e { Some(*s) } else { None }).collect();
    assert_eq!(r.nav.side_readings, sides.len() as u64);
    // The drive takes several seconds of simulated time: one reading every SIDE_MS at least.
    assert!(sides.len() >= 5, "{} side readings", sides.len());
    assert!(sides.iter().any(|s| s.left_cm.is_some() || s.right_cm.is_some()), "the wall was never seen beside");
    let reach = sim::DEFAULT_SENSOR_RANGE_CM + 1.0;
    assert!(sides.iter().flat_map(|s| [s.left_cm, s.right_cm]).flatten().all(|r| f64::from(r) <= reach));
    // Kept out of the report's event list, like the pose reports.
    assert!(!r.nav.events.iter().any(|t| matches!(t.event, NavEvent::Side(_))));
    assert!(r.truth.expect("simulated").status.received.contains(&ToRobot::Welcome { version: 2 }));
}

/// A robot (scripted) that says HELLO with `version`, then drives reporting side readings,
/// including nonsense ones (nothing on either side, the farthest range), and finally `DONE`.
struct SideChatter {
    version: u16,
    seq: u8,
    polls: usize,
    route: u8,
    replies: Vec<ToRobot>,
}

impl RobotLink for SideChatter {
    fn send(&mut self, frame: &Frame<ToRobot>) -> Result<(), LinkError> {
        if let ToRobot::Route { route, .. } = frame.msg {
            self.route = route;
        }
        self.replies.push(frame.msg.clone());
        Ok(())
    }
    fn poll(&mut self, _timeout: Duration) -> Result<Option<Frame<FromRobot>>, LinkError> {
        self.polls += 1;
        self.seq = self.seq.wrapping_add(1);
        let (x, y) = (70, 70); // the target's centre on a 4 cm grid of 20 × 20 with target (17, 17)
        let msg = match self.polls {
            1 => FromRobot::Hello { version: self.version, name: "chatty".into() },
            2..=40 if self.polls.is_multiple_of(2) => FromRobot::Side(SideReadings {
                x_cm: 10,
                y_cm: 10,
                heading_deg: 0,
                left_cm: if self.polls.is_multiple_of(4) { None } else { Some(MAX_SIDE_CM) },
                right_cm: Some(0),
            }),
            2..=40 => FromRobot::Pose { x_cm: 10, y_cm: 10, heading_deg: 0, state: RobotState::Following },
            41 => FromRobot::Pose { x_cm: x, y_cm: y, heading_deg: 0, state: RobotState::Idle },
            _ => FromRobot::Done { route: self.route },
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

fn chatter(version: u16) -> (acotc::robot::navigator::NavReport, SideChatter) {
    let mut map = GridMap::new(20, 20).expect("valid size");
    map.set_start((2, 2));
    map.set_target((17, 17));
    let nav = NavConfig { stop_timeout: Duration::from_millis(300), ..NavConfig::default() };
    let navigator = Navigator::new(&map, &Preset::Exp2.params(), 3, nav).expect("valid parameters");
    let mut robot = SideChatter { version, seq: 0, polls: 0, route: 0, replies: Vec::new() };
    let report = navigator.run(&mut robot, &AtomicBool::new(false), &mut |_| {});
    (report, robot)
}

#[test]
fn side_readings_never_make_the_navigation_replan_or_fail() {
    let (r, robot) = chatter(2);
    assert_eq!(r.outcome, Outcome::Reached, "{:?}", r.events.last());
    assert_eq!((r.side_readings, r.replans, r.obstacles_reported), (20, 0, 0));
    assert_eq!(robot.replies.first(), Some(&ToRobot::Welcome { version: 2 }));
}

#[test]
fn the_host_welcomes_versions_1_and_2_and_refuses_others() {
    let (r, robot) = chatter(1);
    assert_eq!(r.outcome, Outcome::Reached);
    assert_eq!(robot.replies.first(), Some(&ToRobot::Welcome { version: 1 }));
    for v in [0, 3] {
        let (r, robot) = chatter(v);
        assert!(
            matches!(&r.outcome, Outcome::LinkFailure(why) if why.contains(&format!("version {v}")) && why.contains("1 to 2")),
            "{:?}",
            r.outcome
        );
        assert_eq!(robot.replies, vec![ToRobot::Error { code: 3 }]);
    }
}

/// A version 1 host in front of this one: it refuses `HELLO` with any version but 1 (`ERR,3`)
/// and passes everything else through; it counts the `SIDE` lines it would not have understood.
struct OldHost {
    inner: Framed<FromRobot>,
    hellos: Vec<u16>,
    sides: usize,
}

impl RobotLink for OldHost {
    fn send(&mut self, frame: &Frame<ToRobot>) -> Result<(), LinkError> {
        self.inner.send(frame)
    }
    fn poll(&mut self, timeout: Duration) -> Result<Option<Frame<FromRobot>>, LinkError> {
        let f = self.inner.poll(timeout)?;
        match f.as_ref().map(|f| &f.msg) {
            Some(FromRobot::Hello { version, .. }) => {
                self.hellos.push(*version);
                if *version != 1 {
                    let seq = f.as_ref().map_or(0, |f| f.seq);
                    self.inner.send(&Frame { seq, msg: ToRobot::Error { code: 3 } })?;
                    return Ok(None);
                }
            }
            Some(FromRobot::Side(_)) => self.sides += 1,
            _ => {}
        }
        Ok(f)
    }
    fn rejected(&self) -> u64 {
        self.inner.rejected()
    }
    fn reconnect(&mut self) -> Result<(), LinkError> {
        self.inner.reconnect()
    }
    fn describe(&self) -> String {
        "a version 1 host".into()
    }
}

#[test]
fn a_new_robot_refused_by_an_old_host_says_hello_as_version_1_and_arrives_without_side() {
    let (map, world) = scene();
    let (host, robot_end) = mem_pair();
    let mut cfg = SimConfig::new(world);
    cfg.start = map.start();
    cfg.time_scale = 50.0;
    let (handle, join) = sim::spawn(cfg, Box::new(robot_end));
    let mut link = OldHost { inner: Framed::new(Box::new(host)), hellos: Vec::new(), sides: 0 };
    let nav = NavConfig { deadline: Duration::from_secs(120), ..NavConfig::default() };
    let navigator = Navigator::new(&map, &Preset::Exp2.params(), 5, nav).expect("valid parameters");
    let r = navigator.run(&mut link, &AtomicBool::new(false), &mut |_| {});
    handle.stop.store(true, std::sync::atomic::Ordering::Relaxed);
    let _ = join.join();
    assert_eq!(r.outcome, Outcome::Reached, "{:?}", r.events.last());
    assert_eq!(link.hellos.first(), Some(&2), "{:?}", link.hellos);
    assert!(link.hellos.iter().skip_while(|v| **v == 2).all(|v| *v == 1), "{:?}", link.hellos);
    assert_eq!((link.sides, r.side_readings), (0, 0));
}

#[test]
fn garbage_between_lines_is_skipped() {
    let mut d = Decoder::<FromRobot>::new();
    let good = encode(&Frame { seq: 1, msg: FromRobot::Done { route: 3 } });
    let mut bytes = b"\x00\xffnoise$$$*,,\n".to_vec();
    bytes.extend(vec![b'A'; 500]);
    bytes.extend_from_slice(good.as_bytes());
    bytes.extend_from_slice(b"$");
    bytes.extend(vec![b'9'; 300]);
    bytes.extend_from_slice(b"\n");
    bytes.extend_from_slice(good.as_bytes());
    let got = d.feed(&bytes);
    assert_eq!(got.len(), 2);
    assert!(d.rejected() >= 2, "{}", d.rejected());
}
