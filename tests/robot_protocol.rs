//! The robot protocol on its own: round trips, arbitrary bytes, corrupted lines.

use acotc::robot::protocol::{Decoder, Frame, FromRobot, MAX_LINE, RobotState, ToRobot, decode_line, encode};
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
    ]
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
