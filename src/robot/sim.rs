//! The simulated Boe-Bot: the executable specification of the firmware in `firmware/`.
//!
//! Differential drive with the Boe-Bot's figures ([`WHEEL_DIAMETER_CM`], [`TRACK_CM`],
//! [`TOP_SPEED_CM_S`]; sources in `docs/PROTOCOL.md`), a heading-then-drive waypoint controller,
//! optional seeded odometry noise, IR/whisker sensing of a world map that may hold obstacles the
//! planner's map lacks, and fault injection on its side of the link. It speaks
//! [`super::protocol`] as the robot (the master: it polls, the host replies) over any
//! [`super::link::Transport`]. Its body (kinematics, controller, sensing, contacts) is in
//! `sim/body.rs`, its side of the protocol here.

use std::collections::VecDeque;
use std::f64::consts::PI;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use rand::RngExt;
use serde::Serialize;

pub use super::faults::{FaultKind, FaultPlan};
use super::link::{Framed, LinkError, Transport};
use super::protocol::{self, Frame, FromRobot, MIN_VERSION, RobotState, SIDE_VERSION, ToRobot, VERSION};
use crate::experiment::SeededRng;
use crate::map::{Cell, GridMap, cell_centre_cm};

mod body;
mod side;

/// Wheel diameter (cm): the Boe-Bot's 2.6″ wheels ("Robotics with the Boe-Bot").
pub const WHEEL_DIAMETER_CM: f64 = 6.7;
/// Distance between the wheels' contact points (cm), 4.23″.
pub const TRACK_CM: f64 = 10.75;
/// Top wheel-rim speed at full servo pulse (1.3 / 1.7 ms), cm/s.
pub const TOP_SPEED_CM_S: f64 = 23.0;
/// Control period: one servo pulse frame, 20 ms.
pub const TICK_S: f64 = 0.02;
/// A waypoint counts as reached within this distance (cm).
pub const REACH_TOL_CM: f64 = 1.0;
/// Default IR detection range (cm).
pub const DEFAULT_SENSOR_RANGE_CM: f64 = 12.0;
/// Largest body radius accepted (cm).
pub const MAX_BODY_RADIUS_CM: f64 = 100.0;
/// Longest IR range accepted (cm).
pub const MAX_SENSOR_RANGE_CM: f64 = 1000.0;
/// Fastest simulated time accepted (simulated seconds per real second).
pub const MAX_TIME_SCALE: f64 = 10_000.0;
/// Longest disconnect fault accepted (s).
pub const MAX_FAULT_DURATION_S: f64 = 3600.0;

/// The simulated robot's settings.
#[derive(Clone, Debug)]
pub struct SimConfig {
    /// The world it drives in (its obstacles may be unknown to the planner); its cell size is
    /// the scale.
    pub world: GridMap,
    /// The cell it stands on at power-up (heading 0 = +x).
    pub start: Cell,
    /// Simulated seconds per real second.
    pub time_scale: f64,
    /// IR range (cm), from the body's edge.
    pub sensor_range_cm: f64,
    /// The body's outer radius (cm): a contact is any obstacle cell within it (0: a point robot).
    pub body_radius_cm: f64,
    /// Odometry noise: standard deviation of each wheel's relative speed error (0 = none).
    pub noise: f64,
    /// Seed for noise and faults.
    pub seed: u64,
    /// Fault injection.
    pub faults: FaultPlan,
    /// The name sent in `HELLO`.
    pub name: String,
    /// The protocol version it announces in `HELLO` ([`MIN_VERSION`]..=[`VERSION`]): from
    /// [`SIDE_VERSION`] on it sends `SIDE` while it drives, once welcomed with such a version;
    /// 1 simulates an old robot that never does (`--sim-protocol 1`).
    pub protocol: u16,
    /// Log every line received and sent on stderr (`sim-robot --verbose`).
    pub verbose: bool,
    /// A line on stderr per step of the navigation: a host connected, a route received, driving,
    /// a waypoint reached, an obstacle detected, told to stop (`sim-robot`).
    pub progress: bool,
    /// Lock-step: the robot stands still while a request waits for its reply, as the BS2 Boe-Bot
    /// does (its servos get no pulses while it waits), and it talks only right after a 20 ms
    /// tick. What it does then depends on its simulated clock and the host's replies alone, not on
    /// how fast the host answers or how busy the machine is: a seed repeats a navigation exactly.
    /// Off, it drives on while it waits (as the Shield-Bot does), in real time.
    pub lock_step: bool,
}

/// Why a [`SimConfig`] is refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SimConfigError {
    /// A number outside its range.
    #[error("{field} {value}: accepted {range}")]
    Range {
        /// The setting.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The accepted range, as text.
        range: String,
    },
    /// The start is off the world or on an obstacle.
    #[error("the robot's start ({},{}) is off the world map or on an obstacle", .0.0, .0.1)]
    Start(Cell),
}

impl SimConfig {
    /// Checks every number and the start cell.
    ///
    /// # Errors
    /// A [`SimConfigError`] naming the field, its value and the accepted range, or the start.
    pub fn validate(&self) -> Result<(), SimConfigError> {
        let check = |field: &'static str, value: f64, ok: bool, range: String| {
            if ok { Ok(()) } else { Err(SimConfigError::Range { field, value, range }) }
        };
        let t = self.time_scale;
        check("time scale", t, t > 0.0 && t <= MAX_TIME_SCALE, format!("(0, {MAX_TIME_SCALE}]"))?;
        let r = self.sensor_range_cm;
        check("sensor range", r, r > 0.0 && r <= MAX_SENSOR_RANGE_CM, format!("(0, {MAX_SENSOR_RANGE_CM}] cm"))?;
        let b = self.body_radius_cm;
        check("body radius", b, (0.0..=MAX_BODY_RADIUS_CM).contains(&b), format!("[0, {MAX_BODY_RADIUS_CM}] cm"))?;
        check("noise", self.noise, (0.0..=1.0).contains(&self.noise), "[0, 1]".into())?;
        let p = self.protocol;
        check(
            "protocol version",
            f64::from(p),
            (MIN_VERSION..=VERSION).contains(&p),
            format!("{MIN_VERSION} to {VERSION}"),
        )?;
        let f = &self.faults;
        check("fault rate", f.rate, (0.0..=1.0).contains(&f.rate), "[0, 1]".into())?;
        let d = f.duration_s;
        check(
            "fault duration",
            d,
            (0.0..=MAX_FAULT_DURATION_S).contains(&d),
            format!("[0, {MAX_FAULT_DURATION_S}] s"),
        )?;
        if !self.world.contains(self.start) || self.world.is_obstacle(self.start) {
            return Err(SimConfigError::Start(self.start));
        }
        Ok(())
    }

    /// A robot on `world` at its start, real time, no noise, no faults.
    pub fn new(world: GridMap) -> Self {
        let start = world.start();
        Self {
            world,
            start,
            time_scale: 1.0,
            sensor_range_cm: DEFAULT_SENSOR_RANGE_CM,
            body_radius_cm: 0.0,
            noise: 0.0,
            seed: 1,
            faults: FaultPlan::default(),
            name: "SIMBOT".into(),
            protocol: VERSION,
            verbose: false,
            progress: false,
            lock_step: false,
        }
    }
}

/// A pose in cm and radians (0 = +x, π/2 = +y), in the map frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Pose {
    /// x in cm.
    pub x: f64,
    /// y in cm.
    pub y: f64,
    /// Heading in radians.
    pub theta: f64,
}

/// What the simulated robot shares with whoever runs it (tests, the GUI).
#[derive(Clone, Debug, Default, Serialize)]
pub struct SimStatus {
    /// Its true pose.
    pub pose: Pose,
    /// Its pose estimate (odometry, what it reports); differs from `pose` by the drift.
    pub odometry: Pose,
    /// Its state.
    pub state: Option<RobotState>,
    /// Every reply it accepted.
    pub received: Vec<ToRobot>,
    /// Times it halted because the heartbeat was lost.
    pub heartbeat_halts: u32,
    /// Times it reset.
    pub resets: u32,
    /// Requests sent again after a reply timeout.
    pub retransmissions: u32,
    /// Lines it rejected.
    pub rejected: u64,
    /// Times its body touched an obstacle of the world (the whiskers closed). One touch counts
    /// once: pressing on against the same obstacle (a turn on the spot beside it) counts again only
    /// after the body was clear of every obstacle.
    pub collisions: u32,
    /// Distance its body truly drove, cm.
    pub distance_cm: f64,
    /// Set when its loop ended, with why.
    pub ended: Option<String>,
}

/// Handle to a running simulated robot.
#[derive(Clone, Debug, Default)]
pub struct SimHandle {
    /// Shared status.
    pub status: Arc<Mutex<SimStatus>>,
    /// Set to end its loop.
    pub stop: Arc<AtomicBool>,
    /// Obstacles to put into its world (a click in the GUI).
    pub new_obstacles: Arc<Mutex<Vec<Cell>>>,
}

impl SimHandle {
    /// A copy of the status.
    pub fn snapshot(&self) -> SimStatus {
        self.status.lock().map(|s| s.clone()).unwrap_or_default()
    }
    /// Puts an obstacle into the robot's world.
    pub fn add_obstacle(&self, c: Cell) {
        if let Ok(mut v) = self.new_obstacles.lock() {
            v.push(c);
        }
    }
}

struct Outstanding {
    frame: Frame<FromRobot>,
    sent: Instant,
}

/// The simulated Boe-Bot.
pub struct SimRobot {
    cfg: SimConfig,
    rng: SeededRng,
    truth: Pose,
    odo: Pose,
    state: RobotState,
    route: Option<(u8, u16)>,
    queue: VecDeque<(u16, f64, f64)>,
    next_req: u16,
    go: bool,
    events: VecDeque<FromRobot>,
    seq: u8,
    welcomed: bool,
    /// The version it says `HELLO` with: `cfg.protocol`, one lower after each refusal (`ERR 3`).
    hello_version: u16,
    /// Welcomed with [`SIDE_VERSION`] or later: it sends `SIDE` while it drives.
    sends_side: bool,
    /// Simulated time of the last `SIDE`.
    last_side_sim: f64,
    outstanding: Option<Outstanding>,
    last_reply: Instant,
    last_request_sim: f64,
    sim_t: f64,
    reached_count: u16,
    /// The body touched an obstacle and has not been clear of every obstacle since.
    touching: bool,
    one_shot_done: bool,
    silent_until: Option<Instant>,
    handle: SimHandle,
}

/// The pose `now` had the odometry been at `set` instead of `reported` when it was reported:
/// the motion from `reported` to `now`, in `reported`'s frame, composed onto `set`.
fn carry_over(now: Pose, reported: Pose, set: Pose) -> Pose {
    let (dx, dy) = (now.x - reported.x, now.y - reported.y);
    let (s, c) = (-reported.theta).sin_cos();
    let (lx, ly) = (c * dx - s * dy, s * dx + c * dy);
    let (s, c) = set.theta.sin_cos();
    Pose { x: set.x + c * lx - s * ly, y: set.y + s * lx + c * ly, theta: wrap(set.theta + now.theta - reported.theta) }
}

fn wrap(a: f64) -> f64 {
    let mut a = a % (2.0 * PI);
    if a > PI {
        a -= 2.0 * PI;
    } else if a < -PI {
        a += 2.0 * PI;
    }
    a
}

impl SimRobot {
    /// A robot at `cfg.start`, powered up (it will say `HELLO`).
    pub fn new(cfg: SimConfig) -> Self {
        let (x, y) = cell_centre_cm(cfg.start, cfg.world.cell_size_cm());
        let truth = Pose { x, y, theta: 0.0 };
        let rng = crate::experiment::rng(cfg.seed);
        let handle = SimHandle::default();
        let hello_version = cfg.protocol;
        Self {
            cfg,
            rng,
            truth,
            odo: Pose::default(),
            state: RobotState::Idle,
            route: None,
            queue: VecDeque::new(),
            next_req: 0,
            go: false,
            events: VecDeque::new(),
            seq: 0,
            welcomed: false,
            hello_version,
            sends_side: false,
            last_side_sim: f64::NEG_INFINITY,
            outstanding: None,
            last_reply: Instant::now(),
            last_request_sim: f64::NEG_INFINITY,
            sim_t: 0.0,
            reached_count: 0,
            touching: false,
            one_shot_done: false,
            silent_until: None,
            handle,
        }
    }

    /// The handle (status, stop flag, world edits) shared with the robot's loop.
    pub fn handle(&self) -> SimHandle {
        self.handle.clone()
    }

    fn scale(&self) -> f64 {
        self.cfg.time_scale.clamp(0.01, 10_000.0)
    }
    fn reply_timeout(&self) -> Duration {
        // In lock-step the robot's clock stands while it waits, so a busy host costs no driving:
        // it waits longer before it repeats a request (a repeat changes nothing but the count).
        let floor = if self.cfg.lock_step { 0.25 } else { 0.04 };
        Duration::from_secs_f64((protocol::REPLY_TIMEOUT_MS as f64 / 1000.0 / self.scale()).max(floor))
    }
    fn heartbeat_timeout(&self) -> Duration {
        Duration::from_secs_f64((protocol::HEARTBEAT_TIMEOUT_MS as f64 / 1000.0 / self.scale()).max(0.3))
    }

    /// Runs the robot on `transport` until the stop flag, a permanent disconnect, or a closed link.
    /// Returns why it ended.
    pub fn run(mut self, transport: Box<dyn Transport>) -> String {
        let mut link = Framed::<ToRobot>::new(transport);
        let mut t0 = Instant::now();
        let why = loop {
            if self.handle.stop.load(Ordering::Relaxed) {
                break "stopped".to_string();
            }
            if let Ok(mut v) = self.handle.new_obstacles.lock() {
                for c in v.drain(..) {
                    self.cfg.world.set_obstacle(c, true);
                }
            }
            let lock = self.cfg.lock_step;
            if lock && self.outstanding.is_some() {
                // Its clock stands while it waits: the wait is not made up by driving faster after.
                let behind = Duration::from_secs_f64(self.sim_t / self.scale());
                t0 = Instant::now().checked_sub(behind).unwrap_or(t0);
            }
            let target_t = t0.elapsed().as_secs_f64() * self.scale();
            let mut steps = 0;
            let mut talked = None;
            while self.sim_t + TICK_S <= target_t && steps < 500 && !(lock && self.outstanding.is_some()) {
                self.physics_tick();
                self.sim_t += TICK_S;
                steps += 1;
                // A failed write shows up again in `comms` below.
                let _ = self.garbage(&mut link);
                if lock {
                    // Its turn to talk comes after every tick; a request sent stops the clock.
                    let r = self.comms(&mut link);
                    let stop = !matches!(r, Ok(true)) || self.outstanding.is_some();
                    talked = Some(r);
                    if stop {
                        break;
                    }
                }
            }
            if steps == 500 && !lock {
                self.sim_t = target_t;
            }
            // In lock-step the robot talks only right after a tick (above), or to repeat a request
            // whose reply is late.
            let r = match talked {
                Some(r) if !matches!(r, Ok(true)) => r,
                _ if lock && self.outstanding.is_none() => Ok(true),
                _ => self.comms(&mut link),
            };
            match r {
                Ok(true) => {}
                Ok(false) => break "the radio went off for good (fault injection)".to_string(),
                Err(LinkError::Closed(w)) => break format!("link closed: {w}"),
                // A write that timed out (nobody reads the port): the line is lost, go on.
                Err(_) => {}
            }
            self.publish(&link);
            let next_tick_real = (self.sim_t + TICK_S) / self.scale();
            // In lock-step a robot waiting for a reply waits for it, whatever the clock says.
            let wait = if lock && self.outstanding.is_some() {
                0.02
            } else {
                (next_tick_real - t0.elapsed().as_secs_f64()).clamp(0.0, 0.02)
            };
            match link.read_raw(Duration::from_secs_f64(wait)) {
                Ok(bytes) => self.receive(&mut link, bytes),
                Err(LinkError::Closed(w)) => break format!("link closed: {w}"),
                Err(_) => std::thread::sleep(Duration::from_millis(5)),
            }
        };
        self.halt();
        self.publish(&link);
        if let Ok(mut s) = self.handle.status.lock() {
            s.ended = Some(why.clone());
        }
        why
    }

    fn publish(&self, link: &Framed<ToRobot>) {
        if let Ok(mut s) = self.handle.status.lock() {
            s.pose = self.truth;
            s.odometry = self.odo;
            s.state = Some(self.state);
            s.rejected = link.decoder().rejected();
        }
    }

    fn halt(&mut self) {
        self.go = false;
        if self.state == RobotState::Following {
            self.state = RobotState::Halted;
        }
    }

    fn garbage(&mut self, link: &mut Framed<ToRobot>) -> Result<(), LinkError> {
        if self.cfg.faults.kind != Some(FaultKind::Garbage) || self.silent_until.is_some() {
            return Ok(());
        }
        if self.rng.random::<f64>() < self.cfg.faults.rate {
            let n = self.rng.random_range(20..200);
            let alphabet = b"$*,0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ\r\n\x00\xff~";
            let bytes: Vec<u8> = (0..n).map(|_| alphabet[self.rng.random_range(0..alphabet.len())]).collect();
            link.send_raw(&bytes)?;
        }
        Ok(())
    }

    fn receive(&mut self, link: &mut Framed<ToRobot>, mut bytes: Vec<u8>) {
        if bytes.is_empty() {
            return;
        }
        if self.silent_until.is_some() {
            return; // radio off: everything sent to it is lost
        }
        if self.cfg.faults.kind == Some(FaultKind::Corrupt) && self.rng.random::<f64>() < self.cfg.faults.rate {
            let i = self.rng.random_range(0..bytes.len());
            if !matches!(bytes[i], b'$' | b'\r' | b'\n') {
                bytes[i] ^= 0x04;
            }
        }
        let rejected = link.decoder().rejected();
        link.feed(&bytes);
        if self.cfg.verbose && link.decoder().rejected() > rejected {
            let why = link.decoder().last_error().map_or_else(String::new, |e| e.to_string());
            eprintln!("sim-robot: <- rejected a line: {why}");
        }
        while let Some(f) = link.pop_frame() {
            let dropped =
                self.cfg.faults.kind == Some(FaultKind::Drop) && self.rng.random::<f64>() < self.cfg.faults.rate;
            if self.cfg.verbose {
                let line = protocol::encode(&f);
                eprintln!("sim-robot: <- {}{}", line.trim_end(), if dropped { " (lost: drop fault)" } else { "" });
            }
            if dropped {
                continue;
            }
            let Some(out) = &self.outstanding else { continue };
            if f.seq != out.frame.seq {
                continue; // a stale reply to an earlier copy
            }
            let answered = self.outstanding.take().map(|o| o.frame.msg);
            self.last_reply = Instant::now();
            self.seq = self.seq.wrapping_add(1);
            if let Ok(mut s) = self.handle.status.lock()
                && s.received.len() < 100_000
            {
                s.received.push(f.msg.clone());
            }
            match (answered, f.msg) {
                // The host's estimate of the pose this SIDE reported: the motion since it left
                // is carried over (the robot drove on while the host weighed the readings).
                (Some(FromRobot::Side(side)), ToRobot::SetPose { x_cm, y_cm, heading_deg }) => {
                    let reported = Pose {
                        x: f64::from(side.x_cm),
                        y: f64::from(side.y_cm),
                        theta: wrap(f64::from(side.heading_deg).to_radians()),
                    };
                    let set = Pose {
                        x: f64::from(x_cm),
                        y: f64::from(y_cm),
                        theta: wrap(f64::from(heading_deg).to_radians()),
                    };
                    self.odo = carry_over(self.odo, reported, set);
                }
                (_, msg) => self.apply(msg),
            }
        }
    }

    /// Prints a progress line (`SimConfig::progress`).
    fn progress(&self, line: impl FnOnce() -> String) {
        if self.cfg.progress {
            eprintln!("sim-robot: {}", line());
        }
    }

    fn apply(&mut self, msg: ToRobot) {
        match &msg {
            ToRobot::Welcome { version } if self.welcome_ok(*version) && !self.welcomed => {
                self.progress(|| format!("a host connected (protocol v{version})"));
            }
            ToRobot::Route { route, count } => {
                self.progress(|| {
                    format!("route {route} received: {count} waypoint{}", if *count == 1 { "" } else { "s" })
                });
            }
            ToRobot::Go { route } if self.route.map(|r| r.0) == Some(*route) => {
                self.progress(|| format!("driving route {route}"));
            }
            ToRobot::Stop => self.progress(|| "told to stop".into()),
            _ => {}
        }
        match msg {
            ToRobot::Welcome { version } => {
                self.welcomed = self.welcome_ok(version);
                self.sends_side = self.welcomed && version >= SIDE_VERSION;
            }
            // Refused for its version before the handshake: an older host; say HELLO with the
            // version below (a version 1 robot never sends SIDE).
            ToRobot::Error { code: 3 } if !self.welcomed && self.hello_version > MIN_VERSION => {
                self.hello_version -= 1;
            }
            ToRobot::Ok | ToRobot::Error { .. } => {}
            ToRobot::Route { route, count } => {
                self.route = Some((route, count));
                self.queue.clear();
                self.next_req = 0;
                self.go = false;
                self.state = RobotState::Idle;
            }
            ToRobot::Waypoint { route, index, x_cm, y_cm } => {
                if self.route.map(|r| r.0) == Some(route) && index == self.next_req {
                    self.queue.push_back((index, f64::from(x_cm), f64::from(y_cm)));
                    self.next_req += 1;
                }
            }
            ToRobot::Go { route } => {
                if self.route.map(|r| r.0) == Some(route) {
                    self.go = true;
                    self.state = RobotState::Following;
                }
            }
            ToRobot::Stop => {
                self.route = None;
                self.queue.clear();
                self.go = false;
                self.state = RobotState::Idle;
            }
            ToRobot::SetPose { x_cm, y_cm, heading_deg } => {
                self.odo =
                    Pose { x: f64::from(x_cm), y: f64::from(y_cm), theta: wrap(f64::from(heading_deg).to_radians()) };
            }
        }
    }

    /// True when a `WELCOME` with `version` is one this robot speaks: its `HELLO` version or an
    /// older one the protocol still has.
    fn welcome_ok(&self, version: u16) -> bool {
        (MIN_VERSION..=self.hello_version).contains(&version)
    }

    /// Sends the next request or repeats the outstanding one. `Ok(false)` when the link is gone
    /// for good.
    fn comms(&mut self, link: &mut Framed<ToRobot>) -> Result<bool, LinkError> {
        let now = Instant::now();
        // In lock-step a robot waiting for a reply stands, so a late reply cannot let it drive
        // blind: the heartbeat counts only while it drives between requests (a radio gone quiet).
        let heartbeat_lost = |r: &Self| {
            (!r.cfg.lock_step || r.outstanding.is_none())
                && now.duration_since(r.last_reply) > r.heartbeat_timeout()
                && r.state == RobotState::Following
        };
        if let Some(until) = self.silent_until {
            if until > now {
                if heartbeat_lost(self) {
                    self.heartbeat_lost();
                }
                return Ok(true);
            }
            self.silent_until = None;
        }
        if heartbeat_lost(self) {
            self.heartbeat_lost();
        }
        let reply_timeout = self.reply_timeout();
        if let Some(out) = &mut self.outstanding {
            if now.duration_since(out.sent) >= reply_timeout {
                out.sent = now;
                let frame = out.frame.clone();
                if let Ok(mut s) = self.handle.status.lock() {
                    s.retransmissions += 1;
                }
                self.transmit(link, &frame)?;
            }
            return Ok(true);
        }
        // The disconnect fault fires between requests.
        if !self.one_shot_done
            && self.reached_count >= self.cfg.faults.after
            && self.cfg.faults.kind == Some(FaultKind::Disconnect)
        {
            self.one_shot_done = true;
            // 0 (or anything that is not a valid duration, which `SimConfig::validate` refuses)
            // means for good.
            return match Duration::try_from_secs_f64(self.cfg.faults.duration_s) {
                Ok(d) if !d.is_zero() => {
                    self.silent_until = Some(now + d);
                    Ok(true)
                }
                _ => Ok(false),
            };
        }
        let msg = if !self.welcomed {
            FromRobot::Hello { version: self.hello_version, name: self.cfg.name.clone() }
        } else if let Some(e) = self.events.pop_front() {
            match &e {
                FromRobot::Reached { route, index, x_cm, y_cm } => {
                    self.progress(|| format!("waypoint {index} of route {route} reached at ({x_cm}, {y_cm}) cm"));
                }
                FromRobot::Obstacle { x_cm, y_cm, .. } => {
                    self.progress(|| format!("obstacle detected at ({x_cm}, {y_cm}) cm; waiting for a new route"));
                }
                _ => {}
            }
            e
        } else if let Some((route, count)) = self.route
            && self.queue.len() < 2
            && self.next_req < count
        {
            FromRobot::Next { route, index: self.next_req }
        } else if self.sends_side
            && self.go
            && self.state == RobotState::Following
            && self.sim_t - self.last_side_sim >= protocol::SIDE_MS as f64 / 1000.0
        {
            // On top of the pose polls, not instead of one.
            self.last_side_sim = self.sim_t;
            FromRobot::Side(self.side_readings())
        } else if self.sim_t - self.last_request_sim >= protocol::POLL_MS as f64 / 1000.0 {
            FromRobot::Pose {
                x_cm: self.odo.x.round() as i32,
                y_cm: self.odo.y.round() as i32,
                heading_deg: (self.odo.theta.to_degrees().round() as i32).rem_euclid(360),
                state: self.state,
            }
        } else {
            return Ok(true);
        };
        if !matches!(msg, FromRobot::Side(_)) {
            self.last_request_sim = self.sim_t;
        }
        let frame = Frame { seq: self.seq, msg };
        let was_pose = matches!(frame.msg, FromRobot::Pose { .. });
        if self.cfg.lock_step {
            // Whoever reads the status while the host handles this request sees the robot as it
            // sent it (it stands until the reply).
            self.publish(link);
        }
        self.outstanding = Some(Outstanding { frame: frame.clone(), sent: now });
        self.transmit(link, &frame)?;
        // The reset fault strikes right after a pose report left, so the host's last known pose
        // is where the robot stands (a reset robot stops; a real one would be re-placed by hand).
        if was_pose
            && !self.one_shot_done
            && self.cfg.faults.kind == Some(FaultKind::Reset)
            && self.reached_count >= self.cfg.faults.after
        {
            self.one_shot_done = true;
            self.reset();
        }
        Ok(true)
    }

    fn heartbeat_lost(&mut self) {
        self.go = false;
        self.state = RobotState::Halted;
        if let Ok(mut s) = self.handle.status.lock() {
            s.heartbeat_halts += 1;
        }
    }

    fn reset(&mut self) {
        self.odo = Pose::default();
        self.state = RobotState::Idle;
        self.route = None;
        self.queue.clear();
        self.next_req = 0;
        self.go = false;
        self.events.clear();
        self.seq = 0;
        self.welcomed = false;
        self.hello_version = self.cfg.protocol;
        self.sends_side = false;
        self.outstanding = None;
        if let Ok(mut s) = self.handle.status.lock() {
            s.resets += 1;
        }
    }

    fn transmit(&mut self, link: &mut Framed<ToRobot>, frame: &Frame<FromRobot>) -> Result<(), LinkError> {
        let mut line = protocol::encode(frame).into_bytes();
        match self.cfg.faults.kind {
            Some(FaultKind::Drop) if self.rng.random::<f64>() < self.cfg.faults.rate => return Ok(()),
            Some(FaultKind::Corrupt) if self.rng.random::<f64>() < self.cfg.faults.rate => {
                let i = self.rng.random_range(1..line.len() - 2);
                line[i] ^= 0x01;
            }
            _ => {}
        }
        if self.cfg.verbose {
            eprintln!("sim-robot: -> {}", String::from_utf8_lossy(&line).trim_end());
        }
        link.send_raw(&line)
    }
}

/// Starts a simulated robot on its own thread over `transport`; returns its handle and the
/// thread (which yields why the robot's loop ended).
pub fn spawn(cfg: SimConfig, transport: Box<dyn Transport>) -> (SimHandle, std::thread::JoinHandle<String>) {
    let robot = SimRobot::new(cfg);
    let handle = robot.handle();
    let join = std::thread::Builder::new()
        .name("sim-boebot".into())
        .spawn(move || robot.run(transport))
        .expect("spawning a thread only fails when the system is out of resources");
    (handle, join)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Pose, b: Pose) -> bool {
        (a.x - b.x).abs() < 1e-9 && (a.y - b.y).abs() < 1e-9 && wrap(a.theta - b.theta).abs() < 1e-9
    }

    #[test]
    fn a_pose_set_in_reply_to_a_side_report_keeps_the_motion_since() {
        let reported = Pose { x: 10.0, y: 0.0, theta: 0.0 };
        let set = Pose { x: 20.0, y: 20.0, theta: PI / 2.0 };
        // Not moved since the report: the pose set is the pose.
        assert!(close(carry_over(reported, reported, set), set));
        // 5 cm ahead and turned 0.1 rad since: 5 cm ahead of the pose set, along its heading.
        let now = Pose { x: 15.0, y: 0.0, theta: 0.1 };
        let got = carry_over(now, reported, set);
        assert!(close(got, Pose { x: 20.0, y: 25.0, theta: PI / 2.0 + 0.1 }), "{got:?}");
        // Sideways motion turns with the frame too: 2 cm to the left of a robot facing −y.
        let reported = Pose { x: 0.0, y: 0.0, theta: -PI / 2.0 };
        let now = Pose { x: 2.0, y: 0.0, theta: -PI / 2.0 };
        let set = Pose { x: 0.0, y: 0.0, theta: 0.0 };
        assert!(close(carry_over(now, reported, set), Pose { x: 0.0, y: 2.0, theta: 0.0 }));
    }
}
