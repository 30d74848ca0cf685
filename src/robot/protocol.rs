//! The robot link protocol (see `docs/PROTOCOL.md`): line-based ASCII, pure encoding and a
//! streaming decoder. No I/O happens here.
//!
//! Every line is `$<seq>,<KEYWORD>[,<field>…]*<HH>\r\n`: `seq` a decimal 0–255, `HH` the XOR of
//! every byte between `$` and `*` in two upper-case hex digits (NMEA style, cheap on a BASIC
//! Stamp 2). The robot is the master: it sends a request ([`FromRobot`]) and the host answers each
//! with exactly one reply ([`ToRobot`], always with [`REPLY_FIELDS`] integer fields) carrying the
//! same `seq`, which is the acknowledgement. A
//! request without a valid reply is sent again with the same `seq`; the host answers a repeated
//! request with its cached reply, so nothing is done twice. The robot polls with [`FromRobot::Pose`]
//! at least every [`POLL_MS`] ms; the replies are its heartbeat.
//!
//! ```
//! use acotc::robot::protocol::{Decoder, Frame, FromRobot, encode};
//! let line = encode(&Frame { seq: 7, msg: FromRobot::Obstacle { x_cm: 66, y_cm: 74 } });
//! assert_eq!(line, "$7,OBST,66,74*12\r\n");
//! let mut d = Decoder::<FromRobot>::new();
//! let frames = d.feed(line.as_bytes());
//! assert_eq!(frames[0].msg, FromRobot::Obstacle { x_cm: 66, y_cm: 74 });
//! ```

use std::fmt::Write as _;
use std::marker::PhantomData;

use serde::{Deserialize, Serialize};

/// The newest protocol version, the one this build's simulated robot announces in `HELLO` and
/// the highest the host welcomes. Version 2 adds [`FromRobot::Side`]; everything else is
/// version 1 unchanged.
pub const VERSION: u16 = 2;
/// The oldest protocol version the host still welcomes (a robot that never sends `SIDE`).
pub const MIN_VERSION: u16 = 1;
/// The first version whose robots send [`FromRobot::Side`] (once welcomed with it).
pub const SIDE_VERSION: u16 = 2;
/// A robot welcomed with version [`SIDE_VERSION`] or later sends [`FromRobot::Side`] this often
/// (ms) while it drives (state Following), and never while it stands.
pub const SIDE_MS: u64 = 500;
/// Longest side range on the wire, cm (a PING))) sees about 3 m, plus its offset from the centre).
pub const MAX_SIDE_CM: u16 = 500;
/// Longest accepted line, `$` to `\n` inclusive (short enough for a BS2 `SERIN … STR` buffer).
pub const MAX_LINE: usize = 64;
/// The robot sends a request at least this often (ms); the host's replies are its heartbeat.
pub const POLL_MS: u64 = 250;
/// The robot sends a request again when no valid reply came within this time (ms, real time).
pub const REPLY_TIMEOUT_MS: u64 = 200;
/// The robot halts by itself when no valid reply came for this long (ms).
pub const HEARTBEAT_TIMEOUT_MS: u64 = 1500;
/// Longest robot name in [`FromRobot::Hello`].
pub const MAX_NAME: usize = 12;

/// Every keyword of the protocol, in both directions.
pub const KEYWORDS: &[&str] = &[
    "HELLO", "POSE", "NEXT", "REACHED", "OBST", "DONE", "ERR", "SIDE", "WELCOME", "OK", "ROUTE", "WP", "GO", "STOP",
    "SETPOSE",
];

/// Errors of the protocol module.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ProtocolError {
    /// The checksum does not match the line.
    #[error("checksum mismatch in line '{line}': computed {computed:02X}")]
    Checksum {
        /// The rejected line.
        line: String,
        /// The checksum computed over its body.
        computed: u8,
    },
    /// The line is longer than [`MAX_LINE`].
    #[error("line longer than {MAX_LINE} bytes")]
    TooLong,
    /// The line does not have the `$seq,KEYWORD,…*HH` shape, or holds a byte outside printable ASCII.
    #[error("malformed line '{line}': {why}")]
    Malformed {
        /// The rejected line.
        line: String,
        /// What is wrong.
        why: String,
    },
    /// The keyword is not one this side receives.
    #[error("unknown keyword '{0}'")]
    UnknownKeyword(String),
    /// A field has the wrong count or value.
    #[error("bad fields for {keyword}: {why}")]
    BadField {
        /// The message's keyword.
        keyword: String,
        /// What is wrong.
        why: String,
    },
}

/// What the robot is doing, reported in every [`FromRobot::Pose`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RobotState {
    /// Stopped, no route to drive (after boot, `STOP` or `DONE`).
    Idle,
    /// Driving the loaded route.
    Following,
    /// Stopped in front of an obstacle it reported, waiting for a new route.
    Waiting,
    /// Stopped by itself because the heartbeat was lost; keeps its route, resumes on `GO`.
    Halted,
}

impl RobotState {
    /// The one-letter code on the wire.
    pub fn code(self) -> char {
        match self {
            RobotState::Idle => 'I',
            RobotState::Following => 'F',
            RobotState::Waiting => 'W',
            RobotState::Halted => 'H',
        }
    }
    fn from_code(s: &str) -> Option<Self> {
        Some(match s {
            "I" => RobotState::Idle,
            "F" => RobotState::Following,
            "W" => RobotState::Waiting,
            "H" => RobotState::Halted,
            _ => return None,
        })
    }
}

/// What the side sensors saw, with the odometry pose they saw it from: the payload of
/// [`FromRobot::Side`]. Ranges are whole cm from the robot's centre (its pose point) along the
/// heading ±90°; `None` (`-1` on the wire) is nothing within the sensor's range.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct SideReadings {
    /// x of the odometry pose, cm.
    pub x_cm: i32,
    /// y of the odometry pose, cm.
    pub y_cm: i32,
    /// Heading of the odometry pose, degrees, 0..360.
    pub heading_deg: i32,
    /// Range to the left (heading − 90°: towards −y at heading 0, since +90° is +y), cm, at most
    /// [`MAX_SIDE_CM`].
    pub left_cm: Option<u16>,
    /// Range to the right (heading + 90°), cm, at most [`MAX_SIDE_CM`].
    pub right_cm: Option<u16>,
}

/// Requests, robot → host. Coordinates are whole cm in the map frame (origin at the top-left
/// corner of cell (0,0), x along columns, y along rows); headings whole degrees, 0 = +x, 90 = +y.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FromRobot {
    /// `HELLO,ver,name`: sent after power-up or reset until the host answers `WELCOME`.
    Hello {
        /// The robot's protocol version.
        version: u16,
        /// Its name: 1–12 letters, digits, `-` or `_`.
        name: String,
    },
    /// `POSE,x,y,heading,state`: the pose report and heartbeat poll.
    Pose {
        /// x in cm.
        x_cm: i32,
        /// y in cm.
        y_cm: i32,
        /// Heading in degrees, 0..360.
        heading_deg: i32,
        /// What it is doing.
        state: RobotState,
    },
    /// `NEXT,route,index`: asks for waypoint `index` of route `route` (the robot pulls).
    Next {
        /// Route id from `ROUTE`.
        route: u8,
        /// 0-based waypoint index.
        index: u16,
    },
    /// `REACHED,route,index,x,y`: waypoint `index` reached, at pose (x, y).
    Reached {
        /// Route id.
        route: u8,
        /// Waypoint index.
        index: u16,
        /// x in cm.
        x_cm: i32,
        /// y in cm.
        y_cm: i32,
    },
    /// `OBST,x,y`: an obstacle detected at (x, y) on the way; the robot has stopped (state Waiting).
    Obstacle {
        /// x in cm.
        x_cm: i32,
        /// y in cm.
        y_cm: i32,
    },
    /// `DONE,route`: the last waypoint of `route` reached; the robot is idle.
    Done {
        /// Route id.
        route: u8,
    },
    /// `ERR,code`: a robot-side error (1 = bad waypoint, 2 = bumped, 3 = version).
    Error {
        /// Error code.
        code: u8,
    },
    /// `SIDE,x,y,heading,left,right` (version 2): the side sensors' ranges, every [`SIDE_MS`]
    /// while driving. Informative only: the host records it and answers as to any request.
    Side(SideReadings),
}

/// Replies, host → robot, each answering one request.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ToRobot {
    /// `WELCOME,ver`: the handshake reply.
    Welcome {
        /// The host's protocol version.
        version: u16,
    },
    /// `OK`: nothing to do (the plain acknowledgement and heartbeat).
    Ok,
    /// `ROUTE,route,count`: a new route of `count` waypoints; the robot stops, drops the old
    /// route and pulls the new one's waypoints with `NEXT`.
    Route {
        /// Route id (wraps at 256).
        route: u8,
        /// Number of waypoints.
        count: u16,
    },
    /// `WP,route,index,x,y`: waypoint `index` of `route`, the answer to `NEXT`.
    Waypoint {
        /// Route id.
        route: u8,
        /// Waypoint index.
        index: u16,
        /// x in cm.
        x_cm: i32,
        /// y in cm.
        y_cm: i32,
    },
    /// `GO,route`: start (or resume) driving `route`.
    Go {
        /// Route id.
        route: u8,
    },
    /// `STOP`: halt now and drop the route.
    Stop,
    /// `SETPOSE,x,y,heading`: the robot's odometry is set to this pose.
    SetPose {
        /// x in cm.
        x_cm: i32,
        /// y in cm.
        y_cm: i32,
        /// Heading in degrees.
        heading_deg: i32,
    },
    /// `ERR,code`: the host refuses the request (3 = protocol version mismatch).
    Error {
        /// Error code.
        code: u8,
    },
}

/// One message with its sequence number.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Frame<M> {
    /// Sequence number: the robot's request number, echoed by the host's reply.
    pub seq: u8,
    /// The message.
    pub msg: M,
}

/// A message type of one direction: its keyword, its fields, and its parser.
pub trait Message: Sized + Clone + std::fmt::Debug + PartialEq {
    /// The keyword on the wire.
    fn keyword(&self) -> &'static str;
    /// The fields after the keyword, already formatted.
    fn fields(&self) -> Vec<String>;
    /// Parses a keyword and its fields.
    ///
    /// # Errors
    /// [`ProtocolError::UnknownKeyword`] or [`ProtocolError::BadField`].
    fn parse(keyword: &str, fields: &[&str]) -> Result<Self, ProtocolError>;
}

fn want(keyword: &str, fields: &[&str], n: usize) -> Result<(), ProtocolError> {
    if fields.len() == n {
        Ok(())
    } else {
        Err(ProtocolError::BadField { keyword: keyword.into(), why: format!("{} fields, expected {n}", fields.len()) })
    }
}

fn num<T: std::str::FromStr>(keyword: &str, s: &str) -> Result<T, ProtocolError> {
    let ok = !s.is_empty()
        && s.len() <= 6
        && s.bytes().enumerate().all(|(i, b)| b.is_ascii_digit() || (i == 0 && b == b'-'));
    ok.then(|| s.parse().ok()).flatten().ok_or_else(|| ProtocolError::BadField {
        keyword: keyword.into(),
        why: format!("'{s}' is not a number in range"),
    })
}

/// True when `name` is a valid robot name (1–12 of `A-Z a-z 0-9 - _`).
pub fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= MAX_NAME
        && name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_')
}

impl Message for FromRobot {
    fn keyword(&self) -> &'static str {
        match self {
            FromRobot::Hello { .. } => "HELLO",
            FromRobot::Pose { .. } => "POSE",
            FromRobot::Next { .. } => "NEXT",
            FromRobot::Reached { .. } => "REACHED",
            FromRobot::Obstacle { .. } => "OBST",
            FromRobot::Done { .. } => "DONE",
            FromRobot::Error { .. } => "ERR",
            FromRobot::Side(_) => "SIDE",
        }
    }
    fn fields(&self) -> Vec<String> {
        match self {
            FromRobot::Hello { version, name } => vec![version.to_string(), name.clone()],
            FromRobot::Pose { x_cm, y_cm, heading_deg, state } => {
                vec![x_cm.to_string(), y_cm.to_string(), heading_deg.to_string(), state.code().to_string()]
            }
            FromRobot::Next { route, index } => vec![route.to_string(), index.to_string()],
            FromRobot::Reached { route, index, x_cm, y_cm } => {
                vec![route.to_string(), index.to_string(), x_cm.to_string(), y_cm.to_string()]
            }
            FromRobot::Obstacle { x_cm, y_cm } => vec![x_cm.to_string(), y_cm.to_string()],
            FromRobot::Done { route } => vec![route.to_string()],
            FromRobot::Error { code } => vec![code.to_string()],
            FromRobot::Side(s) => {
                let range = |r: Option<u16>| r.map_or_else(|| "-1".to_string(), |r| r.to_string());
                vec![
                    s.x_cm.to_string(),
                    s.y_cm.to_string(),
                    s.heading_deg.to_string(),
                    range(s.left_cm),
                    range(s.right_cm),
                ]
            }
        }
    }
    fn parse(k: &str, f: &[&str]) -> Result<Self, ProtocolError> {
        Ok(match k {
            "HELLO" => {
                want(k, f, 2)?;
                if !valid_name(f[1]) {
                    return Err(ProtocolError::BadField {
                        keyword: k.into(),
                        why: format!("bad robot name '{}'", f[1]),
                    });
                }
                FromRobot::Hello { version: num(k, f[0])?, name: f[1].to_string() }
            }
            "POSE" => {
                want(k, f, 4)?;
                let state = RobotState::from_code(f[3]).ok_or_else(|| ProtocolError::BadField {
                    keyword: k.into(),
                    why: format!("unknown state '{}'", f[3]),
                })?;
                FromRobot::Pose { x_cm: num(k, f[0])?, y_cm: num(k, f[1])?, heading_deg: num(k, f[2])?, state }
            }
            "NEXT" => {
                want(k, f, 2)?;
                FromRobot::Next { route: num(k, f[0])?, index: num(k, f[1])? }
            }
            "REACHED" => {
                want(k, f, 4)?;
                FromRobot::Reached {
                    route: num(k, f[0])?,
                    index: num(k, f[1])?,
                    x_cm: num(k, f[2])?,
                    y_cm: num(k, f[3])?,
                }
            }
            "OBST" => {
                want(k, f, 2)?;
                FromRobot::Obstacle { x_cm: num(k, f[0])?, y_cm: num(k, f[1])? }
            }
            "DONE" => {
                want(k, f, 1)?;
                FromRobot::Done { route: num(k, f[0])? }
            }
            "ERR" => {
                want(k, f, 1)?;
                FromRobot::Error { code: num(k, f[0])? }
            }
            "SIDE" => {
                want(k, f, 5)?;
                let heading_deg = num(k, f[2])?;
                if !(0..360).contains(&heading_deg) {
                    return Err(ProtocolError::BadField {
                        keyword: k.into(),
                        why: format!("heading {heading_deg} not in 0..360"),
                    });
                }
                FromRobot::Side(SideReadings {
                    x_cm: num(k, f[0])?,
                    y_cm: num(k, f[1])?,
                    heading_deg,
                    left_cm: side_range(k, f[3])?,
                    right_cm: side_range(k, f[4])?,
                })
            }
            other => return Err(ProtocolError::UnknownKeyword(other.to_string())),
        })
    }
}

/// A side range on the wire: `-1` (nothing within range) or whole cm in 0..=[`MAX_SIDE_CM`].
fn side_range(k: &str, s: &str) -> Result<Option<u16>, ProtocolError> {
    if s == "-1" {
        return Ok(None);
    }
    let r: u16 = num(k, s)?;
    if r > MAX_SIDE_CM {
        return Err(ProtocolError::BadField {
            keyword: k.into(),
            why: format!("side range {r} above {MAX_SIDE_CM} cm"),
        });
    }
    Ok(Some(r))
}

/// Every host reply carries exactly this many integer fields (unused ones are 0), so the robot
/// reads any reply with one fixed `SERIN` format.
pub const REPLY_FIELDS: usize = 4;

impl Message for ToRobot {
    fn keyword(&self) -> &'static str {
        match self {
            ToRobot::Welcome { .. } => "WELCOME",
            ToRobot::Ok => "OK",
            ToRobot::Route { .. } => "ROUTE",
            ToRobot::Waypoint { .. } => "WP",
            ToRobot::Go { .. } => "GO",
            ToRobot::Stop => "STOP",
            ToRobot::SetPose { .. } => "SETPOSE",
            ToRobot::Error { .. } => "ERR",
        }
    }
    fn fields(&self) -> Vec<String> {
        let mut f = self.used_fields();
        f.resize(REPLY_FIELDS, "0".into());
        f
    }
    fn parse(k: &str, f: &[&str]) -> Result<Self, ProtocolError> {
        want(k, f, REPLY_FIELDS)?;
        let n = match k {
            "OK" | "STOP" => 0,
            "WELCOME" | "GO" | "ERR" => 1,
            "ROUTE" => 2,
            "SETPOSE" => 3,
            _ => 4,
        };
        if let Some(p) = f[n..].iter().find(|v| **v != "0") {
            return Err(ProtocolError::BadField { keyword: k.into(), why: format!("padding field '{p}' is not 0") });
        }
        Self::parse_used(k, &f[..n])
    }
}

impl ToRobot {
    fn used_fields(&self) -> Vec<String> {
        match self {
            ToRobot::Welcome { version } => vec![version.to_string()],
            ToRobot::Ok | ToRobot::Stop => vec![],
            ToRobot::Route { route, count } => vec![route.to_string(), count.to_string()],
            ToRobot::Waypoint { route, index, x_cm, y_cm } => {
                vec![route.to_string(), index.to_string(), x_cm.to_string(), y_cm.to_string()]
            }
            ToRobot::Go { route } => vec![route.to_string()],
            ToRobot::SetPose { x_cm, y_cm, heading_deg } => {
                vec![x_cm.to_string(), y_cm.to_string(), heading_deg.to_string()]
            }
            ToRobot::Error { code } => vec![code.to_string()],
        }
    }
    fn parse_used(k: &str, f: &[&str]) -> Result<Self, ProtocolError> {
        Ok(match k {
            "WELCOME" => {
                want(k, f, 1)?;
                ToRobot::Welcome { version: num(k, f[0])? }
            }
            "OK" => {
                want(k, f, 0)?;
                ToRobot::Ok
            }
            "ROUTE" => {
                want(k, f, 2)?;
                ToRobot::Route { route: num(k, f[0])?, count: num(k, f[1])? }
            }
            "WP" => {
                want(k, f, 4)?;
                ToRobot::Waypoint {
                    route: num(k, f[0])?,
                    index: num(k, f[1])?,
                    x_cm: num(k, f[2])?,
                    y_cm: num(k, f[3])?,
                }
            }
            "GO" => {
                want(k, f, 1)?;
                ToRobot::Go { route: num(k, f[0])? }
            }
            "STOP" => {
                want(k, f, 0)?;
                ToRobot::Stop
            }
            "SETPOSE" => {
                want(k, f, 3)?;
                ToRobot::SetPose { x_cm: num(k, f[0])?, y_cm: num(k, f[1])?, heading_deg: num(k, f[2])? }
            }
            "ERR" => {
                want(k, f, 1)?;
                ToRobot::Error { code: num(k, f[0])? }
            }
            other => return Err(ProtocolError::UnknownKeyword(other.to_string())),
        })
    }
}

/// XOR of the bytes: the line checksum.
pub fn checksum(body: &[u8]) -> u8 {
    body.iter().fold(0, |a, b| a ^ b)
}

/// Encodes one frame as a full line, `$…*HH\r\n`.
pub fn encode<M: Message>(frame: &Frame<M>) -> String {
    let mut body = format!("{},{}", frame.seq, frame.msg.keyword());
    for f in frame.msg.fields() {
        body.push(',');
        body.push_str(&f);
    }
    let mut line = String::with_capacity(body.len() + 6);
    line.push('$');
    line.push_str(&body);
    let _ = write!(line, "*{:02X}\r\n", checksum(body.as_bytes()));
    line
}

/// Parses one line without its `\r\n` (starting with `$`).
///
/// # Errors
/// A [`ProtocolError`] naming what is wrong with the line.
pub fn decode_line<M: Message>(line: &[u8]) -> Result<Frame<M>, ProtocolError> {
    let text = || String::from_utf8_lossy(line).into_owned();
    let malformed = |why: &str| ProtocolError::Malformed { line: text(), why: why.into() };
    if line.len() > MAX_LINE {
        return Err(ProtocolError::TooLong);
    }
    if !line.iter().all(|b| (0x20..0x7f).contains(b)) {
        return Err(malformed("byte outside printable ASCII"));
    }
    let rest = line.strip_prefix(b"$").ok_or_else(|| malformed("no leading '$'"))?;
    let star = rest.iter().rposition(|&b| b == b'*').ok_or_else(|| malformed("no '*' before the checksum"))?;
    let (body, ck) = (&rest[..star], &rest[star + 1..]);
    // Exactly two upper-case hex digits: `from_str_radix` alone would take "+0" (a corrupted "00") or a
    // case-flipped "0b" for a valid checksum.
    let upper_hex = |b: &u8| b.is_ascii_digit() || (b'A'..=b'F').contains(b);
    let ck = (ck.len() == 2 && ck.iter().all(upper_hex))
        .then(|| u8::from_str_radix(std::str::from_utf8(ck).unwrap_or_default(), 16).ok())
        .flatten();
    let ck = ck.ok_or_else(|| malformed("checksum is not two upper-case hex digits"))?;
    let computed = checksum(body);
    if ck != computed {
        return Err(ProtocolError::Checksum { line: text(), computed });
    }
    let body = std::str::from_utf8(body).map_err(|_| malformed("not ASCII"))?;
    let mut parts = body.split(',');
    let seq = parts.next().unwrap_or_default();
    let seq: u8 = num("sequence", seq).map_err(|_| malformed("sequence number is not 0-255"))?;
    let keyword = parts.next().ok_or_else(|| malformed("no keyword"))?;
    let fields: Vec<&str> = parts.collect();
    Ok(Frame { seq, msg: M::parse(keyword, &fields)? })
}

/// A streaming decoder: feed it byte chunks as they arrive, get complete frames back.
///
/// Bytes outside a line (before a `$`) are noise and skipped; a `$` inside a line restarts the
/// line (the partial one is rejected); lines longer than [`MAX_LINE`], with a bad checksum or a bad
/// shape are rejected and counted.
#[derive(Debug)]
pub struct Decoder<M> {
    buf: Vec<u8>,
    in_line: bool,
    overflow: bool,
    rejected: u64,
    accepted: u64,
    noise: u64,
    last_error: Option<ProtocolError>,
    _m: PhantomData<M>,
}

impl<M: Message> Default for Decoder<M> {
    fn default() -> Self {
        Self::new()
    }
}

impl<M: Message> Decoder<M> {
    /// A decoder with nothing buffered.
    pub fn new() -> Self {
        Self {
            buf: Vec::with_capacity(MAX_LINE),
            in_line: false,
            overflow: false,
            rejected: 0,
            accepted: 0,
            noise: 0,
            last_error: None,
            _m: PhantomData,
        }
    }

    /// Feeds bytes; returns the frames completed by them, in order.
    pub fn feed(&mut self, bytes: &[u8]) -> Vec<Frame<M>> {
        let mut out = Vec::new();
        for &b in bytes {
            match b {
                b'$' => {
                    if self.in_line {
                        self.reject(ProtocolError::Malformed {
                            line: String::from_utf8_lossy(&self.buf).into_owned(),
                            why: "line cut short by a new '$'".into(),
                        });
                    }
                    self.buf.clear();
                    self.buf.push(b);
                    self.in_line = true;
                    self.overflow = false;
                }
                b'\n' | b'\r' if self.in_line => {
                    self.in_line = false;
                    if self.overflow {
                        self.reject(ProtocolError::TooLong);
                    } else {
                        match decode_line::<M>(&self.buf) {
                            Ok(f) => {
                                self.accepted += 1;
                                out.push(f);
                            }
                            Err(e) => self.reject(e),
                        }
                    }
                    self.buf.clear();
                }
                _ if self.in_line => {
                    if self.buf.len() >= MAX_LINE {
                        self.overflow = true;
                    } else {
                        self.buf.push(b);
                    }
                }
                b'\n' | b'\r' => {}
                _ => self.noise += 1,
            }
        }
        out
    }

    fn reject(&mut self, e: ProtocolError) {
        self.rejected += 1;
        self.last_error = Some(e);
    }

    /// Lines rejected so far.
    pub fn rejected(&self) -> u64 {
        self.rejected
    }
    /// Lines accepted so far.
    pub fn accepted(&self) -> u64 {
        self.accepted
    }
    /// Bytes skipped outside any line.
    pub fn noise_bytes(&self) -> u64 {
        self.noise
    }
    /// Why the last line was rejected.
    pub fn last_error(&self) -> Option<&ProtocolError> {
        self.last_error.as_ref()
    }
    /// Drops a partial line (after a reconnect).
    pub fn reset(&mut self) {
        self.buf.clear();
        self.in_line = false;
        self.overflow = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn example_lines() {
        let l = encode(&Frame { seq: 0, msg: FromRobot::Hello { version: 1, name: "BOEBOT".into() } });
        assert_eq!(l, format!("$0,HELLO,1,BOEBOT*{:02X}\r\n", checksum(b"0,HELLO,1,BOEBOT")));
        let l = encode(&Frame { seq: 255, msg: ToRobot::Stop });
        assert!(l.starts_with("$255,STOP,0,0,0,0*"));
        assert!(
            encode(&Frame { seq: 9, msg: ToRobot::Waypoint { route: 1, index: 12, x_cm: 150, y_cm: -2 } }).len()
                < MAX_LINE
        );
    }

    #[test]
    fn a_checksum_is_two_upper_case_hex_digits() {
        // "100,DONE,100" XORs to 0x00; "+0" (a corrupted "00") and "0a"/"0A" must not pass as each other.
        assert!(decode_line::<FromRobot>(b"$100,DONE,100*00").is_ok());
        for bad in ["$100,DONE,100*+0", "$100,DONE,100*-0", "$100,DONE,100* 0", "$100,DONE,100*0"] {
            let e = decode_line::<FromRobot>(bad.as_bytes()).unwrap_err();
            assert!(matches!(e, ProtocolError::Malformed { .. }), "{bad}: {e}");
        }
        let ck = checksum(b"1,DONE,3");
        let upper = format!("$1,DONE,3*{ck:02X}");
        let lower = format!("$1,DONE,3*{ck:02x}");
        assert!(decode_line::<FromRobot>(upper.as_bytes()).is_ok());
        if upper != lower {
            assert!(decode_line::<FromRobot>(lower.as_bytes()).is_err(), "{lower}");
        }
    }

    #[test]
    fn side_readings_on_the_wire() {
        let side = SideReadings { x_cm: 60, y_cm: 62, heading_deg: 45, left_cm: Some(17), right_cm: None };
        let l = encode(&Frame { seq: 12, msg: FromRobot::Side(side) });
        assert_eq!(l, format!("$12,SIDE,60,62,45,17,-1*{:02X}\r\n", checksum(b"12,SIDE,60,62,45,17,-1")));
        assert_eq!(decode_line::<FromRobot>(l.trim_end().as_bytes()).map(|f| f.msg), Ok(FromRobot::Side(side)));
        let line = |body: &str| format!("${body}*{:02X}", checksum(body.as_bytes()));
        assert!(decode_line::<FromRobot>(line("1,SIDE,0,0,0,-1,500").as_bytes()).is_ok());
        // Only "-1" stands for nothing; ranges above MAX_SIDE_CM, a heading outside 0..360 and
        // a wrong field count are refused.
        for bad in [
            "1,SIDE,0,0,0,-2,5",
            "1,SIDE,0,0,0,-0,5",
            "1,SIDE,0,0,0,501,5",
            "1,SIDE,0,0,0,5,-",
            "1,SIDE,0,0,0,5,",
            "1,SIDE,0,0,360,5,5",
            "1,SIDE,0,0,-1,5,5",
            "1,SIDE,0,0,0,5",
            "1,SIDE,0,0,0,5,5,5",
            "1,SIDE,0,0,0,+5,5",
        ] {
            let e = decode_line::<FromRobot>(line(bad).as_bytes()).unwrap_err();
            assert!(matches!(e, ProtocolError::BadField { .. }), "{bad}: {e}");
        }
        // The longest SIDE line fits.
        let worst = FromRobot::Side(SideReadings {
            x_cm: -99_999,
            y_cm: -99_999,
            heading_deg: 359,
            left_cm: Some(MAX_SIDE_CM),
            right_cm: Some(MAX_SIDE_CM),
        });
        assert!(encode(&Frame { seq: 255, msg: worst }).len() <= MAX_LINE);
        // A host reply never says SIDE.
        assert!(matches!(
            decode_line::<ToRobot>(line("1,SIDE,0,0,0,0").as_bytes()),
            Err(ProtocolError::UnknownKeyword(_))
        ));
    }

    #[test]
    fn noise_and_restarts() {
        let mut d = Decoder::<ToRobot>::new();
        let good = encode(&Frame { seq: 3, msg: ToRobot::Ok });
        let mut bytes = b"xx$1,O".to_vec();
        bytes.extend_from_slice(good.as_bytes());
        let f = d.feed(&bytes);
        assert_eq!(f, vec![Frame { seq: 3, msg: ToRobot::Ok }]);
        assert_eq!((d.rejected(), d.noise_bytes()), (1, 2));
    }
}
