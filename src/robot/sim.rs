//! The simulated Boe-Bot: the executable specification of the firmware in `firmware/`.
//!
//! Differential drive with the Boe-Bot's figures ([`WHEEL_DIAMETER_CM`], [`TRACK_CM`],
//! [`TOP_SPEED_CM_S`]; sources in `docs/PROTOCOL.md`), a heading-then-drive waypoint controller,
//! optional seeded odometry noise, IR/whisker sensing of a world map that may hold obstacles the
//! planner's map lacks, and fault injection on its side of the link. It speaks
//! [`super::protocol`] as the robot (the master: it polls, the host replies) over any
//! [`super::link::Transport`].

use std::collections::VecDeque;
use std::f64::consts::PI;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use rand::RngExt;
use serde::Serialize;

pub use super::faults::{FaultKind, FaultPlan};
use super::link::{Framed, LinkError, Transport};
use super::protocol::{self, Frame, FromRobot, RobotState, ToRobot, VERSION};
use crate::experiment::SeededRng;
use crate::map::{Cell, GridMap, cell_centre_cm, cell_of_cm};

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
    /// Log every line received and sent on stderr (`sim-robot --verbose`).
    pub verbose: bool,
}

impl SimConfig {
    /// Checks every number and the start cell.
    ///
    /// # Errors
    /// A message naming the field, its value and the accepted range.
    pub fn validate(&self) -> Result<(), String> {
        let check = |name: &str, v: f64, ok: bool, range: &str| {
            if ok { Ok(()) } else { Err(format!("{name} {v}: accepted {range}")) }
        };
        let t = self.time_scale;
        check("time scale", t, t > 0.0 && t <= MAX_TIME_SCALE, &format!("(0, {MAX_TIME_SCALE}]"))?;
        let r = self.sensor_range_cm;
        check("sensor range", r, r > 0.0 && r <= MAX_SENSOR_RANGE_CM, &format!("(0, {MAX_SENSOR_RANGE_CM}] cm"))?;
        let b = self.body_radius_cm;
        check("body radius", b, (0.0..=MAX_BODY_RADIUS_CM).contains(&b), &format!("[0, {MAX_BODY_RADIUS_CM}] cm"))?;
        check("noise", self.noise, (0.0..=1.0).contains(&self.noise), "[0, 1]")?;
        let f = &self.faults;
        check("fault rate", f.rate, (0.0..=1.0).contains(&f.rate), "[0, 1]")?;
        let d = f.duration_s;
        check(
            "fault duration",
            d,
            (0.0..=MAX_FAULT_DURATION_S).contains(&d),
            &format!("[0, {MAX_FAULT_DURATION_S}] s"),
        )?;
        if !self.world.contains(self.start) || self.world.is_obstacle(self.start) {
            return Err(format!(
                "the robot's start ({},{}) is off the world map or on an obstacle",
                self.start.0, self.start.1
            ));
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
            verbose: false,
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
    /// Times its body touched an obstacle of the world (the whiskers closed).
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
    outstanding: Option<Outstanding>,
    last_reply: Instant,
    last_request_sim: f64,
    sim_t: f64,
    reached_count: u16,
    one_shot_done: bool,
    silent_until: Option<Instant>,
    handle: SimHandle,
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
            outstanding: None,
            last_reply: Instant::now(),
            last_request_sim: f64::NEG_INFINITY,
            sim_t: 0.0,
            reached_count: 0,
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
        Duration::from_secs_f64((protocol::REPLY_TIMEOUT_MS as f64 / 1000.0 / self.scale()).max(0.04))
    }
    fn heartbeat_timeout(&self) -> Duration {
        Duration::from_secs_f64((protocol::HEARTBEAT_TIMEOUT_MS as f64 / 1000.0 / self.scale()).max(0.3))
    }

    /// The grace of a contact: grazing a cell by this much (rounding) is not a collision, cm.
    fn grace(&self) -> f64 {
        (self.cfg.world.cell_size_cm() / 10.0).min(0.4)
    }

    /// True when (x, y) lies in an obstacle cell of the world, more than a few mm inside it (so
    /// that grazing a cell's corner or edge by rounding is not a collision).
    fn world_blocked(&self, x: f64, y: f64) -> bool {
        self.nearest_obstacle(x, y, 0.0).is_some_and(|(_, d, _)| d < -self.grace())
    }

    /// True when the body centred on (x, y) overlaps an obstacle cell by more than the grace.
    fn body_blocked(&self, x: f64, y: f64) -> bool {
        self.nearest_obstacle(x, y, self.cfg.body_radius_cm)
            .is_some_and(|(_, d, _)| d < self.cfg.body_radius_cm - self.grace())
    }

    /// How deep (x, y), inside the obstacle cell `g`, lies in the obstacle: the distance to the
    /// nearest free cell around (not to the cell's own faces, which may be shared with more
    /// obstacle: a point beside the seam of two obstacle cells is deep inside), at most a cell.
    fn depth(&self, x: f64, y: f64, g: Cell) -> f64 {
        let c = self.cfg.world.cell_size_cm();
        let mut best = c;
        for dy in -1..=1 {
            for dx in -1..=1 {
                let n = (g.0 + dx, g.1 + dy);
                if (dx, dy) == (0, 0) || self.cfg.world.is_obstacle(n) {
                    continue;
                }
                let (x0, y0) = (f64::from(n.0) * c, f64::from(n.1) * c);
                let (px, py) = (x.clamp(x0, x0 + c), y.clamp(y0, y0 + c));
                best = best.min((x - px).hypot(y - py));
            }
        }
        best
    }

    /// The obstacle cell (off-map cells count) nearest to (x, y) within `reach` cm: the cell, the
    /// signed distance to it (negative inside) and its point nearest to (x, y).
    fn nearest_obstacle(&self, x: f64, y: f64, reach: f64) -> Option<(Cell, f64, (f64, f64))> {
        let c = self.cfg.world.cell_size_cm();
        let (cx, cy) = ((x / c).floor() as i32, (y / c).floor() as i32);
        let k = (reach / c).ceil() as i32;
        let mut best: Option<(Cell, f64, (f64, f64))> = None;
        for gy in cy - k..=cy + k {
            for gx in cx - k..=cx + k {
                if !self.cfg.world.is_obstacle((gx, gy)) {
                    continue;
                }
                let (x0, y0) = (f64::from(gx) * c, f64::from(gy) * c);
                let (px, py) = (x.clamp(x0, x0 + c), y.clamp(y0, y0 + c));
                let out = (x - px).hypot(y - py);
                let d = if out > 0.0 { out } else { -self.depth(x, y, (gx, gy)) };
                if best.is_none_or(|(_, b, _)| d < b) {
                    best = Some(((gx, gy), d, (px, py)));
                }
            }
        }
        best
    }

    /// Runs the robot on `transport` until the stop flag, a permanent disconnect, or a closed link.
    /// Returns why it ended.
    pub fn run(mut self, transport: Box<dyn Transport>) -> String {
        let mut link = Framed::<ToRobot>::new(transport);
        let t0 = Instant::now();
        let why = loop {
            if self.handle.stop.load(Ordering::Relaxed) {
                break "stopped".to_string();
            }
            if let Ok(mut v) = self.handle.new_obstacles.lock() {
                for c in v.drain(..) {
                    self.cfg.world.set_obstacle(c, true);
                }
            }
            let target_t = t0.elapsed().as_secs_f64() * self.scale();
            let mut steps = 0;
            while self.sim_t + TICK_S <= target_t && steps < 500 {
                self.physics_tick();
                self.sim_t += TICK_S;
                steps += 1;
                // A failed write shows up again in `comms` below.
                let _ = self.garbage(&mut link);
            }
            if steps == 500 {
                self.sim_t = target_t;
            }
            match self.comms(&mut link) {
                Ok(true) => {}
                Ok(false) => break "the radio went off for good (fault injection)".to_string(),
                Err(LinkError::Closed(w)) => break format!("link closed: {w}"),
                // A write that timed out (nobody reads the port): the line is lost, go on.
                Err(_) => {}
            }
            self.publish(&link);
            let next_tick_real = (self.sim_t + TICK_S) / self.scale();
            let wait = (next_tick_real - t0.elapsed().as_secs_f64()).clamp(0.0, 0.02);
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
            self.outstanding = None;
            self.last_reply = Instant::now();
            self.seq = self.seq.wrapping_add(1);
            if let Ok(mut s) = self.handle.status.lock()
                && s.received.len() < 100_000
            {
                s.received.push(f.msg.clone());
            }
            self.apply(f.msg);
        }
    }

    fn apply(&mut self, msg: ToRobot) {
        match msg {
            ToRobot::Welcome { version } => self.welcomed = version == VERSION,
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

    /// Sends the next request or repeats the outstanding one. `Ok(false)` when the link is gone
    /// for good.
    fn comms(&mut self, link: &mut Framed<ToRobot>) -> Result<bool, LinkError> {
        let now = Instant::now();
        if let Some(until) = self.silent_until {
            if until > now {
                if now.duration_since(self.last_reply) > self.heartbeat_timeout() && self.state == RobotState::Following
                {
                    self.heartbeat_lost();
                }
                return Ok(true);
            }
            self.silent_until = None;
        }
        if now.duration_since(self.last_reply) > self.heartbeat_timeout() && self.state == RobotState::Following {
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
            FromRobot::Hello { version: VERSION, name: self.cfg.name.clone() }
        } else if let Some(e) = self.events.pop_front() {
            e
        } else if let Some((route, count)) = self.route
            && self.queue.len() < 2
            && self.next_req < count
        {
            FromRobot::Next { route, index: self.next_req }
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
        self.last_request_sim = self.sim_t;
        let frame = Frame { seq: self.seq, msg };
        let was_pose = matches!(frame.msg, FromRobot::Pose { .. });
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

    /// One 20 ms control step: sense, steer, move.
    fn physics_tick(&mut self) {
        if self.state != RobotState::Following || !self.go {
            return;
        }
        let Some(&(index, wx, wy)) = self.queue.front() else {
            return; // waiting for the next waypoint
        };
        let (dx, dy) = (wx - self.odo.x, wy - self.odo.y);
        let dist = dx.hypot(dy);
        let Some((route, count)) = self.route else { return };
        if dist <= REACH_TOL_CM {
            self.queue.pop_front();
            self.reached_count += 1;
            self.events.push_back(FromRobot::Reached {
                route,
                index,
                x_cm: self.odo.x.round() as i32,
                y_cm: self.odo.y.round() as i32,
            });
            if index + 1 >= count {
                self.events.push_back(FromRobot::Done { route });
                self.route = None;
                self.go = false;
                self.state = RobotState::Idle;
            }
            return;
        }
        let bearing = dy.atan2(dx);
        let err = wrap(bearing - self.odo.theta);
        // Sense: is an obstacle on the way to the waypoint, within range? The IR LEDs sit on the
        // body, so they look at the waypoint's bearing relative to the body's true heading.
        if self.sense_ahead(wrap(self.truth.theta + err), dist) {
            return;
        }
        // Turn on the spot first, then drive with a proportional heading correction.
        let (v, w) = if err.abs() > 8f64.to_radians() {
            (0.0, err.signum() * (TOP_SPEED_CM_S / TRACK_CM).min(6.0 * err.abs()))
        } else {
            ((2.0 * dist + 2.0).min(TOP_SPEED_CM_S), 6.0 * err)
        };
        let mut vl = v - w * TRACK_CM / 2.0;
        let mut vr = v + w * TRACK_CM / 2.0;
        let m = vl.abs().max(vr.abs());
        if m > TOP_SPEED_CM_S {
            vl *= TOP_SPEED_CM_S / m;
            vr *= TOP_SPEED_CM_S / m;
        }
        let (tl, tr) = if self.cfg.noise > 0.0 {
            (vl * (1.0 + self.gauss() * self.cfg.noise), vr * (1.0 + self.gauss() * self.cfg.noise))
        } else {
            (vl, vr)
        };
        let before = self.truth;
        let odo_before = self.odo;
        integrate(&mut self.odo, vl, vr);
        integrate(&mut self.truth, tl, tr);
        if self.body_blocked(self.truth.x, self.truth.y) {
            // Whiskers: contact. Back to where it was and report the contact point.
            if let Ok(mut s) = self.handle.status.lock() {
                s.collisions += 1;
            }
            if self.cfg.verbose {
                eprintln!(
                    "sim-robot: collision: the body touched an obstacle at ({:.0}, {:.0}) cm",
                    self.truth.x, self.truth.y
                );
            }
            let (tx, ty) = (self.truth.x, self.truth.y);
            let (cell, _, contact) = self.nearest_obstacle(tx, ty, self.cfg.body_radius_cm).unwrap_or((
                cell_of_cm(tx, ty, self.cfg.world.cell_size_cm()),
                0.0,
                (tx, ty),
            ));
            self.truth = before;
            self.odo = odo_before;
            let c = self.cfg.world.cell_size_cm();
            let (x, y) = self.to_odo(inside(cell, contact, c));
            self.events.push_back(FromRobot::Obstacle { x_cm: x.round() as i32, y_cm: y.round() as i32 });
            self.go = false;
            self.state = RobotState::Waiting;
        } else if let Ok(mut s) = self.handle.status.lock() {
            s.distance_cm += (self.truth.x - before.x).hypot(self.truth.y - before.y);
        }
    }

    /// Looks along `bearing` up to the waypoint (`dist`) or the sensor range: would the body meet
    /// an obstacle? On a hit, stops and queues an `OBST` for every obstacle cell its IR fan (±45°,
    /// the range counted from the body's edge) sees.
    fn sense_ahead(&mut self, bearing: f64, dist: f64) -> bool {
        let body = self.cfg.body_radius_cm;
        let range = self.cfg.sensor_range_cm;
        let step = (self.cfg.world.cell_size_cm() / 4.0).min(1.0);
        // At least one step ahead: the last cm before a waypoint is driven too.
        let look = dist.min(range).max(step);
        let mut s = step;
        let mut hit = false;
        while s <= look {
            if self.body_blocked(self.truth.x + s * bearing.cos(), self.truth.y + s * bearing.sin()) {
                hit = true;
                break;
            }
            s += step;
        }
        if !hit {
            return false;
        }
        let c = self.cfg.world.cell_size_cm();
        let mut cells: Vec<(i32, i32)> = Vec::new();
        let mut points = Vec::new();
        for k in -6..=6 {
            let a = bearing + f64::from(k) * 7.5f64.to_radians();
            let mut s = step;
            while s <= range + body {
                let (x, y) = (self.truth.x + s * a.cos(), self.truth.y + s * a.sin());
                if self.world_blocked(x, y) {
                    let cell = cell_of_cm(x, y, c);
                    if !cells.contains(&cell) {
                        cells.push(cell);
                        points.push(self.to_odo(inside(cell, (x, y), c)));
                    }
                    break;
                }
                s += step;
            }
        }
        if points.is_empty() {
            // The body would graze something beside the IR fan: report the point it would touch
            // (the whisker on that side), so the host learns why the robot waits.
            let (hx, hy) = (self.truth.x + s * bearing.cos(), self.truth.y + s * bearing.sin());
            if let Some((cell, _, touch)) = self.nearest_obstacle(hx, hy, body) {
                points.push(self.to_odo(inside(cell, touch, c)));
            }
        }
        for (x, y) in points.into_iter().take(12) {
            self.events.push_back(FromRobot::Obstacle { x_cm: x.round() as i32, y_cm: y.round() as i32 });
        }
        self.go = false;
        self.state = RobotState::Waiting;
        true
    }

    /// Where a point of the world appears to the robot: the same offset from its body, seen from
    /// its odometry pose (what it reports; it cannot know where it truly is).
    fn to_odo(&self, (x, y): (f64, f64)) -> (f64, f64) {
        let (rx, ry) = (x - self.truth.x, y - self.truth.y);
        let (s, c) = wrap(self.odo.theta - self.truth.theta).sin_cos();
        (self.odo.x + c * rx - s * ry, self.odo.y + s * rx + c * ry)
    }

    fn gauss(&mut self) -> f64 {
        let u1: f64 = self.rng.random::<f64>().max(1e-12);
        let u2: f64 = self.rng.random();
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    }
}

/// The point where a beam or whisker met `cell`, kept 0.6 cm inside the cell's faces (the
/// sensor's resolution), so that rounding the report to whole cm never moves it to a neighbour.
fn inside(cell: Cell, (x, y): (f64, f64), c: f64) -> (f64, f64) {
    let m = (0.6f64).min(c / 4.0);
    let (x0, y0) = (f64::from(cell.0) * c, f64::from(cell.1) * c);
    (x.clamp(x0 + m, x0 + c - m), y.clamp(y0 + m, y0 + c - m))
}

fn integrate(p: &mut Pose, vl: f64, vr: f64) {
    let v = (vl + vr) / 2.0;
    let w = (vr - vl) / TRACK_CM;
    p.x += v * p.theta.cos() * TICK_S;
    p.y += v * p.theta.sin() * TICK_S;
    p.theta = wrap(p.theta + w * TICK_S);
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

    #[test]
    fn a_point_beside_the_seam_of_two_obstacle_cells_is_deep_inside() {
        // Cells (5, 5) and (5, 6) are obstacles (4 cm cells): a point 0.2 cm above their shared
        // face lies 1 cm inside the block, not 0.2 cm.
        let mut world = GridMap::new(10, 10).expect("valid size");
        world.set_obstacle((5, 5), true);
        world.set_obstacle((5, 6), true);
        let robot = SimRobot::new(SimConfig::new(world));
        assert!(robot.world_blocked(21.0, 23.8), "1 cm inside, beside the seam");
        assert!(!robot.world_blocked(20.2, 23.8), "0.2 cm inside the block's face: within the grace");
        assert!(!robot.world_blocked(19.0, 23.8), "outside");
        // The map's edge is a wall of the same kind: just past it along another edge cell.
        assert!(robot.world_blocked(41.0, 10.1));
    }

    #[test]
    fn drives_straight_at_top_speed() {
        let mut p = Pose::default();
        for _ in 0..50 {
            integrate(&mut p, TOP_SPEED_CM_S, TOP_SPEED_CM_S);
        }
        assert!((p.x - TOP_SPEED_CM_S).abs() < 1e-9 && p.y.abs() < 1e-9);
        let mut q = Pose::default();
        // Spinning in place at full speed: a quarter turn takes π/2 · track/2 / v seconds.
        let ticks = ((PI / 2.0) * TRACK_CM / 2.0 / TOP_SPEED_CM_S / TICK_S).round() as usize;
        for _ in 0..ticks {
            integrate(&mut q, -TOP_SPEED_CM_S, TOP_SPEED_CM_S);
        }
        assert!((q.theta - PI / 2.0).abs() < 0.1, "{}", q.theta);
    }
}
