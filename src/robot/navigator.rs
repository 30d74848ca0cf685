//! Mode II: the navigation state machine (paper §2, §4.4, Experiment 4).
//!
//! Plan → connect → handshake (`HELLO`/`WELCOME`) → set the robot's pose → send the route
//! (`ROUTE`, then a `WP` for every `NEXT` the robot pulls) → `GO` → follow the pose reports → on
//! `OBST`: put the obstacle on the planner's map (pheromone around it set to the map minimum by
//! [`Colony::add_obstacles`]), replan from the robot's cell warm-started from the existing
//! pheromone, send the new route → `DONE` at the target. No route left: `STOP` and say why. A link
//! that goes silent is reopened; a robot that reset is given its pose and route again; a link that
//! stays dead ends the navigation with an explanation (the robot halts by itself when its heartbeat
//! stops). The map with every reported obstacle is kept in the [`NavReport`].
//!
//! [`Navigator::run`] blocks, reporting every [`NavEvent`] to a callback and polling a cancel flag;
//! the CLI calls it on its main thread, the window on a worker thread that forwards the events over a
//! channel.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use serde::Serialize;

pub use super::events::{NavEvent, Outcome, TimedEvent};
use super::link::{LinkError, RobotLink};
use super::protocol::{Frame, FromRobot, MIN_VERSION, RobotState, SideReadings, ToRobot, VERSION};
use crate::aco::{Colony, Observer, Params, PlanError};
use crate::experiment::SeededRng;
use crate::map::{Cell, GridMap};

mod drift;
mod tracking;

pub use tracking::{
    CLOUD_EVERY, CLOUD_POINTS, Cloud, DEFAULT_LOOKS, FIX_CM, FIX_DEG, GATE_CM, GATE_MAX_CM, Localization,
    SURE_SPREAD_CM,
};

/// Errors of the navigator set-up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NavError {
    /// The planner could not be built (bad parameters).
    #[error("planner: {0}")]
    Plan(#[from] PlanError),
    /// The particle filter could not be built (bad settings, a map it cannot work on).
    #[error("localisation: {0}")]
    Mcl(#[from] crate::robot::mcl::MclError),
}

/// Seconds without a valid line before the link counts as lost: the one default of the CLI
/// (`navigate --link-timeout`) and the window.
pub const DEFAULT_LINK_TIMEOUT_S: f64 = 2.0;
/// Seconds before a navigation gives up: the one default of the CLI (`navigate --timeout`) and
/// the window.
pub const DEFAULT_DEADLINE_S: f64 = 600.0;

/// Timing of the navigator (real time).
#[derive(Clone, Debug)]
pub struct NavConfig {
    /// No valid line from the robot for this long counts as a link fault.
    pub link_timeout: Duration,
    /// After a link fault, how long to keep trying to reconnect before giving up.
    pub reconnect_window: Duration,
    /// How long to wait for the robot to confirm a final `STOP`.
    pub stop_timeout: Duration,
    /// Give up after this many replans.
    pub max_replans: usize,
    /// Give up after this long in all.
    pub deadline: Duration,
    /// How much the robot's odometry may drift, relative to the distance driven (0.05: 5 %): it
    /// bounds the pose corrections from its readings ([`super::localize::plausible_error`]).
    pub drift: f64,
    /// How far the drivable path's segments keep from the C-space border where they can, cells
    /// (at least [`crate::map::drive::GRID_MARGIN`], what every grid step keeps).
    pub margin_cells: f64,
    /// Localise with this particle filter (Monte Carlo localisation: predicted from every pose
    /// report, weighed by the side readings and each stop's readings, the robot given its
    /// estimate with `SETPOSE`); `None`: correct the pose only at stops, by a scan match of the
    /// stop's readings against the map.
    pub mcl: Option<crate::robot::mcl::MclConfig>,
    /// At the target by its estimate, the robot driven with the particle filter and sending
    /// `SIDE` looks around this many times at most before it counts as arrived (a small loop
    /// that sweeps its side sensors over every direction; see [`NavEvent::LookingAround`]);
    /// 0: it counts as arrived at once.
    pub looks: usize,
}

impl Default for NavConfig {
    fn default() -> Self {
        Self {
            link_timeout: Duration::from_secs_f64(DEFAULT_LINK_TIMEOUT_S),
            reconnect_window: Duration::from_secs(6),
            stop_timeout: Duration::from_secs(2),
            max_replans: 200,
            deadline: Duration::from_secs_f64(DEFAULT_DEADLINE_S),
            drift: 0.05,
            margin_cells: 1.0,
            mcl: None,
            looks: DEFAULT_LOOKS,
        }
    }
}

/// The result of a navigation.
#[derive(Clone, Debug, Serialize)]
pub struct NavReport {
    /// How it ended.
    pub outcome: Outcome,
    /// True when the robot reached the target.
    pub reached: bool,
    /// Replans after obstacle reports.
    pub replans: usize,
    /// Reported obstacle cells the planner did not know.
    pub obstacles_reported: usize,
    /// Distance driven, from the pose reports (cm).
    pub distance_cm: f64,
    /// Waypoints sent.
    pub waypoints_sent: usize,
    /// The drivable path of every route planned (the last one is the route driven at the end):
    /// waypoints in cm with the turn at each.
    pub paths: Vec<crate::map::drive::DrivenPath>,
    /// Reported poses `[x_cm, y_cm]` in the map frame.
    pub trajectory: Vec<[f64; 2]>,
    /// Everything that happened except pose reports.
    pub events: Vec<TimedEvent>,
    /// Lines from the robot rejected (checksum, shape).
    pub rejected_lines: u64,
    /// Requests the robot repeated (answered from the reply cache).
    pub repeated_requests: u64,
    /// Side readings received (`SIDE`, protocol version 2; 0 from a version 1 robot).
    pub side_readings: u64,
    /// Route re-sends after a robot reset.
    pub recoveries: usize,
    /// Pose corrections at stops from the robot's readings against the map.
    pub pose_corrections: usize,
    /// How sure the particle filter was (all zero without one).
    pub localization: Localization,
    /// Reported obstacles forgotten again because no route existed with them.
    pub forgotten: usize,
    /// Free cells given up as too tight for the robot: route cells next to known obstacles it
    /// stopped for twice in a row (they are on the planner's map from then on).
    pub tight_cells: Vec<Cell>,
    /// Seconds the navigation took.
    pub elapsed_s: f64,
    /// The planner's map with every reported obstacle.
    #[serde(skip)]
    pub map: GridMap,
}

/// The C-space radius in cells of a robot of `radius_cm` on cells of `cell_cm`: the radius over
/// the cell size plus half a cell, since the C-space measures to obstacle cell centres and the
/// body must clear the cell's faces (0 stays 0: the point robot of the paper).
pub fn cspace_radius(radius_cm: f64, cell_cm: f64) -> f64 {
    if radius_cm > 0.0 { radius_cm / cell_cm + 0.5 } else { 0.0 }
}

/// The robot radius in cm whose [`cspace_radius`] is `radius_cells` on cells of `cell_cm`.
pub fn radius_cm_of(radius_cells: f64, cell_cm: f64) -> f64 {
    ((radius_cells - 0.5) * cell_cm).max(0.0)
}

/// The robot's footprint in words, as the CLI and the window show it: its radius in cm, the cell
/// size and the C-space radius in cells.
pub fn footprint(radius_cm: f64, map: &GridMap) -> String {
    format!(
        "robot radius {radius_cm:.1} cm, cells of {} cm: C-space radius {:.2} cells",
        map.cell_size_cm(),
        map.robot_radius()
    )
}

/// Obstacle stops in a row without a new cell before the navigator gives up.
pub(super) const STALE_LIMIT: usize = 8;

/// Resumes in a row of a robot that waits in front of an obstacle it did not report, before the
/// stop counts as one for known obstacles (see `Navigator::waiting_resumes`).
const WAIT_RESUME_LIMIT: usize = 3;

struct CancelObserver<'a>(&'a AtomicBool);
impl Observer for CancelObserver<'_> {
    fn cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// The Mode II navigator: owns the colony (map, C-space, pheromone) for the whole navigation.
pub struct Navigator {
    colony: Colony,
    rng: SeededRng,
    cfg: NavConfig,
    route_id: u8,
    waypoints: Vec<[i32; 2]>,
    route_active: bool,
    pending: VecDeque<ToRobot>,
    replan_needed: bool,
    new_obstacles: Vec<Cell>,
    readings: Vec<[f64; 2]>,
    driven_at_fix: f64,
    last: Option<(Frame<FromRobot>, Frame<ToRobot>)>,
    pose: Option<[f64; 2]>,
    heading: f64,
    welcomed: bool,
    /// The protocol version the robot was welcomed with (its own, [`MIN_VERSION`]..=[`VERSION`]).
    protocol: u16,
    /// The latest side readings (`SIDE`), for a localiser; the navigation does not act on them.
    side: Option<SideReadings>,
    /// The particle filter, when the navigator localises with one.
    tracker: Option<tracking::Tracker>,
    /// The look around at the target while it is the current route: its route id and the
    /// filter's estimate `[x_cm, y_cm]` when it started.
    look_route: Option<(u8, [f64; 2])>,
    stale_reports: usize,
    /// Times in a row the robot was found waiting in front of an obstacle without reporting one
    /// (a lost `OBST` line, or a firmware that stops short): after [`WAIT_RESUME_LIMIT`] resumes
    /// the stop counts as one for known obstacles, so the navigation backs off and replans
    /// instead of resuming for ever.
    waiting_resumes: usize,
    route_cells: Vec<Cell>,
    seen_known: Vec<Cell>,
    /// The map before any report: what the robot's reports may be forgotten down to.
    base: GridMap,
    /// Every reported obstacle on the planner's map (and the cells given up as too tight): the
    /// cell, the stop it was last seen at, and how many stops saw it.
    filed: Vec<(Cell, usize, u32)>,
    /// Obstacle stops so far.
    stops: usize,
    /// Cells forgotten once (reported again, they stay) and how often reports were forgotten.
    forgotten_cells: Vec<Cell>,
    /// Cells ever given up as too tight (free on the map: a preference, never a permanent
    /// obstacle).
    tight_ever: Vec<Cell>,
    forget_rounds: usize,
    link_name: String,
    t0: Instant,
    report: NavReport,
}

impl Navigator {
    /// A navigator for `map` (start, target, robot radius, cell size) with the colony `params` and
    /// a seeded generator.
    ///
    /// # Errors
    /// [`NavError::Plan`] for bad parameters.
    pub fn new(map: &GridMap, params: &Params, seed: u64, cfg: NavConfig) -> Result<Self, NavError> {
        let colony = Colony::new(map, params)?;
        let tracker = cfg.mcl.map(|c| tracking::Tracker::new(map, c)).transpose()?;
        let localization = Localization { particles: cfg.mcl.map_or(0, |c| c.particles), ..Localization::default() };
        Ok(Self {
            colony,
            rng: crate::experiment::rng(seed),
            cfg,
            route_id: 0,
            waypoints: Vec::new(),
            route_active: false,
            pending: VecDeque::new(),
            replan_needed: false,
            new_obstacles: Vec::new(),
            readings: Vec::new(),
            driven_at_fix: 0.0,
            last: None,
            pose: None,
            heading: 0.0,
            welcomed: false,
            protocol: MIN_VERSION,
            side: None,
            tracker,
            look_route: None,
            stale_reports: 0,
            waiting_resumes: 0,
            route_cells: Vec::new(),
            seen_known: Vec::new(),
            base: map.clone(),
            filed: Vec::new(),
            stops: 0,
            forgotten_cells: Vec::new(),
            tight_ever: Vec::new(),
            forget_rounds: 0,
            link_name: String::new(),
            t0: Instant::now(),
            report: NavReport {
                outcome: Outcome::Cancelled,
                reached: false,
                replans: 0,
                obstacles_reported: 0,
                distance_cm: 0.0,
                waypoints_sent: 0,
                paths: Vec::new(),
                trajectory: Vec::new(),
                events: Vec::new(),
                rejected_lines: 0,
                repeated_requests: 0,
                side_readings: 0,
                recoveries: 0,
                pose_corrections: 0,
                localization,
                forgotten: 0,
                tight_cells: Vec::new(),
                elapsed_s: 0.0,
                map: map.clone(),
            },
        })
    }

    /// The planner's map as it is now (with reported obstacles).
    pub fn map(&self) -> &GridMap {
        self.colony.map()
    }

    /// The latest side readings the robot sent (`SIDE`, protocol version 2), if any.
    pub fn side_readings(&self) -> Option<&SideReadings> {
        self.side.as_ref()
    }

    /// The protocol version the robot was welcomed with ([`MIN_VERSION`] before the handshake):
    /// from [`super::protocol::SIDE_VERSION`] on, it sends side readings while it drives.
    pub fn protocol(&self) -> u16 {
        self.protocol
    }

    fn cell_cm(&self) -> f64 {
        self.colony.map().cell_size_cm()
    }

    fn centre_cm(&self, c: Cell) -> [i32; 2] {
        let (x, y) = crate::map::cell_centre_cm(c, self.cell_cm());
        [x.round() as i32, y.round() as i32]
    }

    fn cell_of(&self, x: f64, y: f64) -> Cell {
        crate::map::cell_of_cm(x, y, self.cell_cm())
    }

    fn emit(&mut self, on_event: &mut dyn FnMut(&NavEvent), e: NavEvent) {
        on_event(&e);
        if !matches!(e, NavEvent::Pose { .. } | NavEvent::Side(_) | NavEvent::Particles(_)) {
            self.report.events.push(TimedEvent { t_s: self.t0.elapsed().as_secs_f64(), event: e });
        }
    }

    fn record_pose(&mut self, x: f64, y: f64) {
        if let Some([px, py]) = self.pose {
            self.report.distance_cm += (x - px).hypot(y - py);
        }
        if self.pose != Some([x, y]) {
            self.report.trajectory.push([x, y]);
        }
        self.pose = Some([x, y]);
    }

    /// Plans from `from`; on success the route becomes the current one and `ROUTE`, `GO` are queued.
    fn plan(
        &mut self,
        from: Cell,
        replan: bool,
        cancel: &AtomicBool,
        on_event: &mut dyn FnMut(&NavEvent),
    ) -> Result<(), String> {
        let r = self.colony.run(from, &mut self.rng, &mut CancelObserver(cancel)).map_err(|e| e.to_string())?;
        self.route_id = self.route_id.wrapping_add(1);
        self.look_route = None;
        let path = crate::map::drive::drivable(self.colony.cspace(), &r.path, self.cfg.margin_cells, self.cell_cm());
        self.waypoints = path.waypoints.iter().map(|w| self.centre_cm(w.cell)).collect();
        // Planned from the cell the robot stands on: it drives on from where it is, not back
        // to the cell's centre first (a detour that can graze what it just stopped for).
        if replan && self.waypoints.len() > 1 && self.pose.is_some_and(|[x, y]| self.cell_of(x, y) == from) {
            self.waypoints.remove(0);
        }
        self.report.paths.push(path);
        self.route_cells = r.path.clone();
        self.pending.retain(|m| !matches!(m, ToRobot::Route { .. } | ToRobot::Go { .. }));
        self.pending.push_back(ToRobot::Route { route: self.route_id, count: self.waypoints.len() as u16 });
        self.pending.push_back(ToRobot::Go { route: self.route_id });
        self.route_active = true;
        let e = NavEvent::Planned {
            route: self.route_id,
            cells: r.path.clone(),
            waypoints: self.waypoints.clone(),
            length: r.cost.length,
            replan,
        };
        self.emit(on_event, e);
        Ok(())
    }

    /// Runs the navigation over `link` until the robot arrives, no route is left, the link fails
    /// for good, or `cancel` is set. Every event goes to `on_event` as it happens.
    pub fn run(
        mut self,
        link: &mut dyn RobotLink,
        cancel: &AtomicBool,
        on_event: &mut dyn FnMut(&NavEvent),
    ) -> NavReport {
        self.t0 = Instant::now();
        self.link_name = link.describe();
        let outcome = self.drive(link, cancel, on_event);
        self.report.rejected_lines = link.rejected();
        self.report.reached = outcome == Outcome::Reached;
        self.report.outcome = outcome.clone();
        self.report.elapsed_s = self.t0.elapsed().as_secs_f64();
        self.report.map = self.colony.map().clone();
        self.emit(on_event, NavEvent::Finished { outcome });
        self.report
    }

    fn drive(&mut self, link: &mut dyn RobotLink, cancel: &AtomicBool, on_event: &mut dyn FnMut(&NavEvent)) -> Outcome {
        let start = self.colony.map().start();
        if let Err(why) = self.plan(start, false, cancel, on_event) {
            return if cancel.load(Ordering::Relaxed) { Outcome::Cancelled } else { Outcome::NoRoute(why) };
        }
        let mut last_rx = Instant::now();
        let mut last_reopen = Instant::now();
        let mut trouble: Option<String> = None;
        // Set when the navigation is over but the robot must first confirm a STOP.
        let mut finishing: Option<(Outcome, Instant)> = None;
        loop {
            if let Some((o, until)) = &finishing
                && Instant::now() > *until
            {
                // The robot did not confirm: best effort, an unsolicited STOP in case it listens.
                if !self.last.as_ref().is_some_and(|(_, r)| r.msg == ToRobot::Stop) {
                    let seq = self.last.as_ref().map_or(0, |(r, _)| r.seq.wrapping_add(1));
                    let _ = link.send(&Frame { seq, msg: ToRobot::Stop });
                }
                return o.clone();
            }
            if finishing.is_none() {
                if cancel.load(Ordering::Relaxed) {
                    finishing = Some(self.stop_robot(Outcome::Cancelled));
                } else if self.t0.elapsed() > self.cfg.deadline {
                    let why = format!("gave up after {} s", self.cfg.deadline.as_secs());
                    finishing = Some(self.stop_robot(Outcome::NoRoute(why)));
                }
            }
            let polled = link.poll(Duration::from_millis(50));
            match polled {
                Ok(Some(frame)) => {
                    last_rx = Instant::now();
                    if trouble.take().is_some() {
                        self.emit(on_event, NavEvent::LinkRecovered);
                    }
                    if let Some((req, reply)) = &self.last
                        && *req == frame
                    {
                        // The robot did not get our reply: send the same one again.
                        let reply = reply.clone();
                        self.report.repeated_requests += 1;
                        let _ = link.send(&reply);
                        continue;
                    }
                    if let Some((o, _)) = &finishing {
                        // A new request: the STOP reply was received.
                        if self.last.as_ref().is_some_and(|(_, r)| r.msg == ToRobot::Stop) {
                            return o.clone();
                        }
                    }
                    let (reply, done) = self.respond(&frame.msg, cancel, on_event);
                    if let ToRobot::Waypoint { .. } = reply {
                        self.report.waypoints_sent += 1;
                    }
                    if let ToRobot::SetPose { x_cm, y_cm, heading_deg } = reply {
                        self.track_set_pose(x_cm, y_cm, heading_deg);
                    }
                    let reply = Frame { seq: frame.seq, msg: reply };
                    let _ = link.send(&reply);
                    self.last = Some((frame, reply));
                    match done {
                        Some((o, true)) => return o,
                        Some((o, false)) if finishing.is_none() => {
                            finishing = Some((o, Instant::now() + self.cfg.stop_timeout));
                        }
                        _ => {}
                    }
                }
                Ok(None) => {
                    let silent = last_rx.elapsed();
                    if silent > self.cfg.link_timeout {
                        if trouble.is_none() {
                            let why = format!("no answer from the robot for {:.1} s", silent.as_secs_f64());
                            trouble = Some(why.clone());
                            self.emit(on_event, NavEvent::LinkTrouble { why });
                        }
                        // A silent serial link (an rfcomm port whose radio link dropped) is reopened
                        // now and then; reopening a healthy one only drops a partial line.
                        if last_reopen.elapsed() > Duration::from_secs(1) {
                            last_reopen = Instant::now();
                            let _ = link.reconnect();
                        }
                        if let Some(o) = self.check_give_up(silent, &trouble, &finishing, link) {
                            return o;
                        }
                    }
                }
                Err(e) => {
                    if trouble.is_none() {
                        let why = e.to_string();
                        trouble = Some(why.clone());
                        self.emit(on_event, NavEvent::LinkTrouble { why });
                    }
                    if last_reopen.elapsed() > Duration::from_millis(300) {
                        last_reopen = Instant::now();
                        match link.reconnect() {
                            Ok(()) => {}
                            Err(LinkError::NoReconnect(_)) => {}
                            Err(e) => {
                                trouble = Some(format!("{} (reconnecting: {e})", trouble.take().unwrap_or_default()))
                            }
                        }
                    } else {
                        std::thread::sleep(Duration::from_millis(50));
                    }
                    if let Some(o) = self.check_give_up(last_rx.elapsed(), &trouble, &finishing, link) {
                        return o;
                    }
                }
            }
        }
    }

    fn check_give_up(
        &mut self,
        silent: Duration,
        trouble: &Option<String>,
        finishing: &Option<(Outcome, Instant)>,
        link: &mut dyn RobotLink,
    ) -> Option<Outcome> {
        if let Some((o, _)) = finishing {
            if silent > self.cfg.stop_timeout {
                let seq = self.last.as_ref().map_or(0, |(r, _)| r.seq.wrapping_add(1));
                let _ = link.send(&Frame { seq, msg: ToRobot::Stop });
                return Some(o.clone());
            }
            return None;
        }
        if silent <= self.cfg.link_timeout + self.cfg.reconnect_window {
            return None;
        }
        // Best effort: an unsolicited STOP, in case the robot still listens.
        let seq = self.last.as_ref().map_or(0, |(r, _)| r.seq.wrapping_add(1));
        let _ = link.send(&Frame { seq, msg: ToRobot::Stop });
        let why = trouble.clone().unwrap_or_else(|| "the link went silent".into());
        Some(Outcome::LinkFailure(format!(
            "{why}; gave up after {:.1} s without a valid line (the robot halts by itself when its heartbeat stops)",
            silent.as_secs_f64()
        )))
    }

    fn stop_robot(&mut self, outcome: Outcome) -> (Outcome, Instant) {
        self.pending.clear();
        self.pending.push_back(ToRobot::Stop);
        self.route_active = false;
        (outcome, Instant::now() + self.cfg.stop_timeout)
    }

    fn next_pending(&mut self) -> ToRobot {
        self.pending.pop_front().unwrap_or(ToRobot::Ok)
    }

    /// The reply to one new request, and whether the navigation ends with it (`true`: at once;
    /// `false`: once the robot confirms the reply).
    fn respond(&mut self, msg: &FromRobot, cancel: &AtomicBool, on_event: &mut dyn FnMut(&NavEvent)) -> Reply {
        // The readings of one stop are complete at the robot's next pose report (it is standing
        // still, so that pose is where it took them).
        if self.replan_needed
            && let FromRobot::Pose { x_cm, y_cm, heading_deg, .. } = msg
            && let Some(end) = self.replan_at_stop([f64::from(*x_cm), f64::from(*y_cm)], *heading_deg, cancel, on_event)
        {
            return end;
        }
        match msg {
            FromRobot::Hello { version, name } => self.on_hello(*version, name, cancel, on_event),
            FromRobot::Pose { x_cm, y_cm, heading_deg, state } => {
                self.on_pose(f64::from(*x_cm), f64::from(*y_cm), *heading_deg, *state, on_event)
            }
            FromRobot::Next { route, index } => {
                if *route == self.route_id
                    && let Some(&[x, y]) = self.waypoints.get(usize::from(*index))
                {
                    return (ToRobot::Waypoint { route: *route, index: *index, x_cm: x, y_cm: y }, None);
                }
                (self.next_pending(), None)
            }
            FromRobot::Reached { route, index, x_cm, y_cm } => {
                self.waiting_resumes = 0;
                self.record_pose(f64::from(*x_cm), f64::from(*y_cm));
                if *route == self.route_id {
                    self.emit(on_event, NavEvent::Reached { index: *index });
                }
                (self.next_pending(), None)
            }
            FromRobot::Obstacle { x_cm, y_cm } => {
                self.readings.push([f64::from(*x_cm), f64::from(*y_cm)]);
                self.replan_needed = true;
                self.pending.retain(|m| !matches!(m, ToRobot::Go { .. }));
                (ToRobot::Ok, None)
            }
            FromRobot::Done { route } => self.on_done(*route, cancel, on_event),
            FromRobot::Side(side) => self.on_side(*side, on_event),
            FromRobot::Error { code } => {
                self.emit(on_event, NavEvent::RobotError { code: *code });
                (self.next_pending(), None)
            }
        }
    }

    /// Stops the robot and ends the navigation without a route, once the robot confirms.
    fn end_without_route(&mut self, why: String) -> Reply {
        let (o, _) = self.stop_robot(Outcome::NoRoute(why));
        (self.next_pending(), Some((o, false)))
    }

    /// `HELLO`: the first one is welcomed and the robot's pose set to the start; a later one
    /// means the robot reset, so its pose is restored and the route planned again from there.
    fn on_hello(
        &mut self,
        version: u16,
        name: &str,
        cancel: &AtomicBool,
        on_event: &mut dyn FnMut(&NavEvent),
    ) -> Reply {
        if !(MIN_VERSION..=VERSION).contains(&version) {
            let why = format!(
                "the robot speaks protocol version {version}, this host speaks versions {MIN_VERSION} to {VERSION}"
            );
            return (ToRobot::Error { code: 3 }, Some((Outcome::LinkFailure(why), true)));
        }
        // Welcomed with its own version: a version 1 robot hears exactly what it did before.
        self.protocol = version;
        if self.welcomed {
            self.emit(on_event, NavEvent::RobotReset);
            self.track_reset();
            self.report.recoveries += 1;
            self.pending.clear();
            self.readings.clear();
            let [x, y] = self.pose.map_or_else(
                || self.centre_cm(self.colony.map().start()),
                |[x, y]| [x.round() as i32, y.round() as i32],
            );
            self.pending.push_back(ToRobot::SetPose { x_cm: x, y_cm: y, heading_deg: self.heading.round() as i32 });
            let from = self.plan_from();
            if let Err(why) = self.plan_or_forget(from, cancel, on_event) {
                let (o, _) = self.stop_robot(Outcome::NoRoute(why));
                self.pending.push_front(ToRobot::Welcome { version });
                return (self.next_pending(), Some((o, false)));
            }
        } else {
            self.welcomed = true;
            let link = self.link_name.clone();
            self.emit(on_event, NavEvent::Connected { link, robot: name.to_string(), version });
            let [x, y] = self.centre_cm(self.colony.map().start());
            self.pending.push_front(ToRobot::SetPose { x_cm: x, y_cm: y, heading_deg: 0 });
        }
        (ToRobot::Welcome { version }, None)
    }

    /// `SIDE`: the latest side readings are kept (and counted) for a localiser; the reply is the
    /// one any request gets. The navigation never fails or replans because of them.
    fn on_side(&mut self, side: SideReadings, on_event: &mut dyn FnMut(&NavEvent)) -> Reply {
        self.side = Some(side);
        self.report.side_readings += 1;
        self.emit(on_event, NavEvent::Side(side));
        match self.track_side(&side, on_event) {
            Some(set) => (set, None),
            None => (self.next_pending(), None),
        }
    }

    /// `POSE`: recorded (unless a pose of ours is still on its way); a robot that should follow
    /// the route but does not is told to go on, and one that keeps waiting for something it does
    /// not report gets a replan at its next pose report.
    fn on_pose(
        &mut self,
        x: f64,
        y: f64,
        heading_deg: i32,
        state: RobotState,
        on_event: &mut dyn FnMut(&NavEvent),
    ) -> Reply {
        let setting = self.pending.iter().any(|m| matches!(m, ToRobot::SetPose { .. }));
        if self.welcomed && !setting {
            // The increment counts in whichever frame the robot reports in (not in the frame
            // a pending SETPOSE replaces: a robot that reset reports from its power-up pose).
            self.track_odometry(x, y, f64::from(heading_deg));
        }
        if self.welcomed && !setting {
            self.heading = f64::from(heading_deg);
            self.record_pose(x, y);
        }
        self.emit(on_event, NavEvent::Pose { x_cm: x, y_cm: y, heading_deg: self.heading, state });
        let queued =
            self.pending.iter().any(|m| matches!(m, ToRobot::Go { .. } | ToRobot::Route { .. } | ToRobot::Stop));
        if self.route_active && state != RobotState::Following && !queued {
            if state == RobotState::Waiting {
                self.waiting_resumes += 1;
                if self.waiting_resumes > WAIT_RESUME_LIMIT {
                    // It keeps stopping for something it does not report: replan from
                    // here at its next pose report, as after a stop for known obstacles.
                    self.replan_needed = true;
                    return (self.next_pending(), None);
                }
            }
            let why = match state {
                RobotState::Halted => "it lost the heartbeat",
                RobotState::Waiting => "it waits in front of an obstacle",
                _ => "it was idle",
            };
            self.emit(on_event, NavEvent::Resumed { why: why.into() });
            return (ToRobot::Go { route: self.route_id }, None);
        }
        (self.next_pending(), None)
    }

    /// `DONE`: the robot finished route `route`; arrived when it is within a cell of the
    /// target, else planned again from where it is.
    fn on_done(&mut self, route: u8, cancel: &AtomicBool, on_event: &mut dyn FnMut(&NavEvent)) -> Reply {
        if route != self.route_id {
            return (self.next_pending(), None);
        }
        self.route_active = false;
        let target = self.centre_cm(self.colony.map().target());
        let near = self
            .pose
            .is_some_and(|[x, y]| (x - f64::from(target[0])).hypot(y - f64::from(target[1])) <= self.cell_cm() + 1.0);
        if near {
            // After a look that left the estimate where it was, and sure, it has arrived; one that
            // moved it looks again (one that moved it off the target was followed by a route
            // back, and the robot looks again there).
            let settled = self.look_route.is_some_and(|(r, from)| r == route && self.look_settled(from));
            if !settled && self.look_around(on_event) {
                return (self.next_pending(), None);
            }
            return (ToRobot::Ok, Some((Outcome::Reached, true)));
        }
        let from = self.plan_from();
        match self.plan_or_forget(from, cancel, on_event) {
            Ok(()) => (self.next_pending(), None),
            Err(why) => self.end_without_route(why),
        }
    }
}

/// A reply to the robot, and whether the navigation ends with it (`true`: at once; `false`: once
/// the robot confirms the reply).
type Reply = (ToRobot, Option<(Outcome, bool)>);

impl crate::error::Kind for NavError {
    fn kind(&self) -> crate::error::ErrorKind {
        match self {
            NavError::Plan(e) => e.kind(),
            NavError::Mcl(e) => e.kind(),
        }
    }
}
