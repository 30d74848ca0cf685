//! The navigation session (Mode II in the window): the chooser's settings, one navigation at a
//! time on a worker thread through [`mission::run`], the events it reported (the robot's pose and
//! trail, every route planned, the obstacles reported, the outcome and the report), the message
//! log, and the port listing and BLE scan that the chooser shows.
//!
//! Every radio and simulator call runs on a worker thread (port listing, BLE scan, connecting,
//! the navigator itself); the UI thread only polls a channel once per frame ([`NavSession::poll`]).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::aco::Params;
use crate::map::{Cell, GridMap, cell_of_cm};
use crate::robot::connect::LinkSpec;
use crate::robot::mcl::MclConfig;
use crate::robot::mission::{self, Mission, MissionEvent, RobotSpec};
use crate::robot::navigator::{Cloud, NavConfig, NavEvent, NavReport, Outcome, footprint, radius_cm_of};
use crate::robot::serial::{self, PortInfo};
use crate::robot::sim::{self, FaultPlan, SimConfig, SimHandle};
use crate::robot::{ble, protocol::RobotState};

/// How long a BLE scan listens (the start-up has its own 3 s deadline).
pub const BLE_SCAN_TIME: Duration = Duration::from_secs(4);
/// Lines kept in the message log.
pub const LOG_LINES: usize = 400;

/// Which kind of robot link to open.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum LinkKind {
    /// The in-process simulated Boe-Bot.
    #[default]
    Simulated,
    /// A serial port (Bluetooth SPP, USB serial, a pseudo-terminal).
    Serial,
    /// A Bluetooth LE serial service.
    Ble,
}

/// The chooser's settings, remembered between sessions.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default)]
pub struct NavSettings {
    /// The link kind.
    pub kind: LinkKind,
    /// Serial port path (a listed port or typed: `/dev/rfcomm0`, `/dev/pts/N`).
    pub serial_path: String,
    /// Serial baud rate.
    pub baud: u32,
    /// BLE device name.
    pub ble_name: String,
    /// Simulated seconds per real second.
    pub time_scale: f64,
    /// The simulated robot's fault injection (for this session only: not remembered).
    #[serde(skip)]
    pub faults: FaultPlan,
    /// Localise the robot with the particle filter (Monte Carlo localisation, with the scan
    /// match at stops where it has no correction; the default), not the scan match alone; its
    /// cloud is drawn live.
    pub particle_filter: bool,
    /// With the particle filter, look around at the target before counting the robot as arrived
    /// (`navigate --looks`: a loop that sweeps the side sensors over every direction).
    pub look_around: bool,
}

impl Default for NavSettings {
    fn default() -> Self {
        Self {
            kind: LinkKind::Simulated,
            serial_path: String::new(),
            baud: serial::DEFAULT_BAUD,
            ble_name: String::new(),
            time_scale: 1.0,
            faults: FaultPlan::default(),
            particle_filter: true,
            look_around: true,
        }
    }
}

impl NavSettings {
    /// Chooses the simulated robot at `time_scale` times real time.
    pub fn simulate(&mut self, time_scale: f64) {
        self.kind = LinkKind::Simulated;
        self.time_scale = time_scale;
    }

    /// True when the chosen link names what to connect to (a port, a device).
    pub fn ready(&self) -> bool {
        match self.kind {
            LinkKind::Simulated => true,
            LinkKind::Serial => !self.serial_path.trim().is_empty(),
            LinkKind::Ble => !self.ble_name.trim().is_empty(),
        }
    }

    /// The chosen link, in words (the Robot tab's header).
    fn describe(&self) -> String {
        match self.kind {
            LinkKind::Simulated => format!("simulated Boe-Bot ({}× real time)", self.time_scale),
            LinkKind::Serial => format!("serial {} @ {} baud", self.serial_path.trim(), self.baud),
            LinkKind::Ble => format!("Bluetooth LE {}", self.ble_name.trim()),
        }
    }
}

/// What the navigation workers report.
enum NavMsg {
    Ports(Result<Vec<PortInfo>, String>),
    Ble(Result<Vec<String>, String>),
    Connecting(String),
    Simulator(SimHandle),
    Failed(String),
    Event(NavEvent),
    Done(Box<NavReport>),
}

/// A BLE scan's state.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum BleScan {
    /// Not scanned yet.
    #[default]
    Idle,
    /// Scanning on a worker.
    Scanning,
    /// Devices seen.
    Found(Vec<String>),
    /// Bluetooth LE could not start or the scan failed.
    Failed(String),
}

/// One navigation, from Connect to its end, as its events left it.
pub struct NavRun {
    /// What the link is (for the header).
    pub link: String,
    /// The connection state, in words.
    pub state: String,
    /// The robot's last reported pose: x, y (cm), heading (degrees).
    pub pose: Option<(f64, f64, f64)>,
    /// The robot's state as it reported it.
    pub robot_state: Option<RobotState>,
    /// Every reported position (cm).
    pub trail: Vec<[f64; 2]>,
    /// Every route planned, oldest first.
    pub routes: Vec<Vec<Cell>>,
    /// The drivable path of the last route: the waypoints sent, cm.
    pub driven: Vec<[i32; 2]>,
    /// Obstacle cells the robot reported.
    pub reported: Vec<Cell>,
    /// Replans after obstacle reports.
    pub replans: usize,
    /// Waypoints reached.
    pub reached_waypoints: usize,
    /// How it ended, once it has.
    pub outcome: Option<Outcome>,
    /// The particle filter's latest cloud (with the particle filter on).
    pub cloud: Option<Cloud>,
    /// The final report.
    pub report: Option<Box<NavReport>>,
    /// The simulated robot, when simulated.
    sim: Option<SimHandle>,
    cancel: Arc<AtomicBool>,
    generation: u64,
    started: Instant,
}

impl NavRun {
    /// True until the navigation ended.
    pub fn active(&self) -> bool {
        self.outcome.is_none()
    }

    /// True when the robot is the in-process simulation (clicks drop obstacles into its world).
    pub fn simulated(&self) -> bool {
        self.sim.is_some()
    }
}

/// The navigation session: the current or last navigation and the workers that serve it.
pub struct NavSession {
    /// Serial ports found (`None`: not listed yet).
    ports: Option<Result<Vec<PortInfo>, String>>,
    /// The BLE scan.
    ble: BleScan,
    /// Obstacles the simulated robot's world has and the planner's map lacks (placed by clicks
    /// while the chooser is open, or dropped during a simulated navigation).
    hidden: Vec<Cell>,
    /// The current or last navigation.
    run: Option<NavRun>,
    /// The message log, oldest first.
    log: Vec<String>,
    tx: Sender<(u64, NavMsg)>,
    rx: Receiver<(u64, NavMsg)>,
    generation: u64,
    /// The map's cell size of the current navigation (cm).
    cell_cm: f64,
}

impl Default for NavSession {
    fn default() -> Self {
        let (tx, rx) = channel();
        Self {
            ports: None,
            ble: BleScan::Idle,
            hidden: Vec::new(),
            run: None,
            log: Vec::new(),
            tx,
            rx,
            generation: 0,
            cell_cm: 1.0,
        }
    }
}

/// Runs `mission` on a worker thread named `gui-navigate`, sending what it reports tagged with
/// `generation`; an error when no thread could be started.
fn spawn_mission(
    ctx: &egui::Context,
    tx: Sender<(u64, NavMsg)>,
    generation: u64,
    cancel: Arc<AtomicBool>,
    mission: Result<Mission, String>,
) -> std::io::Result<()> {
    let ctx = ctx.clone();
    let worker = move || {
        let send = |m: NavMsg| {
            let _ = tx.send((generation, m));
            ctx.request_repaint();
        };
        let mission = match mission {
            Ok(m) => m,
            Err(e) => return send(NavMsg::Failed(e)),
        };
        let done = mission::run(mission, &cancel, &mut |e| match e {
            MissionEvent::Connecting(line) => send(NavMsg::Connecting(line.to_string())),
            MissionEvent::Simulator(h) => send(NavMsg::Simulator(h.clone())),
            MissionEvent::Nav(e, _) => send(NavMsg::Event(e.clone())),
        });
        match done {
            Ok(r) => send(NavMsg::Done(Box::new(r.nav))),
            Err(e) => send(NavMsg::Failed(e.to_string())),
        }
    };
    std::thread::Builder::new().name("gui-navigate".into()).spawn(worker).map(drop)
}

/// The robot of a navigation: the simulated Boe-Bot in `map` plus the `hidden` obstacles, or the
/// chosen serial port or BLE device (a message when none is chosen).
/// The particle filter of the chooser's settings: its motion noise that of the robot (the
/// window's simulated robot has exact wheels: the filter's floor, `MIN_WHEEL_NOISE`; a real one 0.05, the
/// drift the navigator assumes), the default IR range and the map's robot radius.
fn particle_filter(map: &GridMap, seed: u64, s: &NavSettings) -> Option<MclConfig> {
    if !s.particle_filter {
        return None;
    }
    let noise =
        if s.kind == LinkKind::Simulated { crate::robot::mcl::MIN_WHEEL_NOISE } else { NavConfig::default().drift };
    let radius = radius_cm_of(map.robot_radius(), map.cell_size_cm());
    Some(MclConfig { seed, ..MclConfig::for_robot(noise, sim::DEFAULT_SENSOR_RANGE_CM, radius) })
}

fn robot_spec(map: &GridMap, hidden: &[Cell], seed: u64, s: &NavSettings) -> Result<RobotSpec, String> {
    match s.kind {
        LinkKind::Simulated => {
            let mut world = map.clone();
            for &c in hidden {
                if world.contains(c) && c != map.start() && c != map.target() {
                    world.set_obstacle(c, true);
                }
            }
            let mut cfg = SimConfig::new(world);
            cfg.start = map.start();
            cfg.time_scale = s.time_scale.clamp(0.1, 100.0);
            cfg.seed = seed;
            cfg.faults = s.faults.clone();
            cfg.body_radius_cm = radius_cm_of(map.robot_radius(), map.cell_size_cm()).min(sim::MAX_BODY_RADIUS_CM);
            Ok(RobotSpec::Simulated(Box::new(cfg)))
        }
        LinkKind::Serial if s.serial_path.trim().is_empty() => Err("no serial port chosen".into()),
        LinkKind::Serial => {
            Ok(RobotSpec::Link(LinkSpec::Serial { path: s.serial_path.trim().to_string(), baud: s.baud }))
        }
        LinkKind::Ble if s.ble_name.trim().is_empty() => Err("no Bluetooth LE device chosen".into()),
        LinkKind::Ble => Ok(RobotSpec::Link(LinkSpec::Ble { name: s.ble_name.trim().to_string() })),
    }
}

impl NavSession {
    fn push_log(&mut self, line: String) {
        let t = self.run.as_ref().map(|r| r.started.elapsed().as_secs_f64());
        self.log.push(match t {
            Some(t) => format!("{t:6.1} s  {line}"),
            None => line,
        });
        if self.log.len() > LOG_LINES {
            self.log.drain(..self.log.len() - LOG_LINES);
        }
    }

    /// True while a navigation is under way.
    pub fn active(&self) -> bool {
        self.run.as_ref().is_some_and(NavRun::active)
    }

    /// The current or last navigation.
    pub fn run(&self) -> Option<&NavRun> {
        self.run.as_ref()
    }

    /// The message log, oldest first.
    pub fn log(&self) -> &[String] {
        &self.log
    }

    /// Serial ports found (`None`: not listed yet).
    pub fn ports(&self) -> Option<&Result<Vec<PortInfo>, String>> {
        self.ports.as_ref()
    }

    /// The BLE scan.
    pub fn ble(&self) -> &BleScan {
        &self.ble
    }

    /// Obstacles the simulated robot's world has and the planner's map lacks.
    pub fn hidden(&self) -> &[Cell] {
        &self.hidden
    }

    /// Forgets the hidden obstacles.
    pub fn clear_hidden(&mut self) {
        self.hidden.clear();
    }

    /// The obstacles the robot reported in the current or last navigation.
    pub fn reported(&self) -> &[Cell] {
        self.run.as_ref().map_or(&[], |r| r.reported.as_slice())
    }

    /// Lists the serial ports on a worker.
    pub fn refresh_ports(&mut self, ctx: &egui::Context) {
        let (tx, ctx) = (self.tx.clone(), ctx.clone());
        std::thread::spawn(move || {
            let r = serial::list_ports().map_err(|e| e.to_string());
            let _ = tx.send((0, NavMsg::Ports(r)));
            ctx.request_repaint();
        });
    }

    /// Lists the serial ports on a worker unless they were listed (or are being listed) already.
    pub fn list_ports_once(&mut self, ctx: &egui::Context) {
        if self.ports.is_none() {
            self.refresh_ports(ctx);
        }
    }

    /// Scans for BLE devices on a worker (the BLE module enforces its own start-up deadline).
    pub fn scan_ble(&mut self, ctx: &egui::Context) {
        if self.ble == BleScan::Scanning {
            return;
        }
        self.ble = BleScan::Scanning;
        let (tx, ctx) = (self.tx.clone(), ctx.clone());
        std::thread::spawn(move || {
            let r = ble::scan(BLE_SCAN_TIME).map_err(|e| e.to_string());
            let _ = tx.send((0, NavMsg::Ble(r)));
            ctx.request_repaint();
        });
    }

    /// Starts a navigation of `map` with the chooser's settings `s`: connects and runs the
    /// mission on a worker thread. Ignored while a navigation is under way.
    pub fn start(&mut self, ctx: &egui::Context, map: &GridMap, params: &Params, seed: u64, s: &NavSettings) {
        if self.active() {
            return;
        }
        self.generation += 1;
        self.cell_cm = map.cell_size_cm();
        let footprint = footprint(radius_cm_of(map.robot_radius(), map.cell_size_cm()), map);
        let generation = self.generation;
        let cancel = Arc::new(AtomicBool::new(false));
        let mut params = params.clone();
        params.keep_routes = false;
        let link_desc = s.describe();
        let looks = if s.look_around { crate::robot::navigator::DEFAULT_LOOKS } else { 0 };
        let nav = NavConfig { mcl: particle_filter(map, seed, s), looks, ..NavConfig::default() };
        let mission =
            robot_spec(map, &self.hidden, seed, s).map(|robot| Mission { map: map.clone(), params, seed, nav, robot });
        let spawned = spawn_mission(ctx, self.tx.clone(), generation, cancel.clone(), mission);
        let state = if spawned.is_ok() { "connecting…".to_string() } else { "could not start a thread".to_string() };
        self.run = Some(NavRun {
            link: link_desc.clone(),
            state,
            pose: None,
            robot_state: None,
            trail: Vec::new(),
            routes: Vec::new(),
            driven: Vec::new(),
            reported: Vec::new(),
            replans: 0,
            reached_waypoints: 0,
            outcome: spawned.is_err().then(|| Outcome::LinkFailure("could not start a thread".into())),
            cloud: None,
            report: None,
            sim: None,
            cancel,
            generation,
            started: Instant::now(),
        });
        self.log.clear();
        self.push_log(format!("navigating with the {link_desc}; {footprint}"));
    }

    /// Tells the robot to halt: the navigator sends `STOP` and ends.
    pub fn stop(&mut self) {
        if let Some(r) = self.run.as_mut().filter(|r| r.active()) {
            r.cancel.store(true, Ordering::Relaxed);
            r.state = "stopping…".into();
            self.push_log("Stop pressed: telling the robot to halt".into());
        }
    }

    /// A click on the map: during a simulated navigation it drops obstacles into the robot's
    /// world; when `placing_hidden` (the chooser is open) it places or removes hidden obstacles.
    /// Returns true when used.
    pub fn click(&mut self, cells: &[Cell], map: &GridMap, placing_hidden: bool) -> bool {
        let cells: Vec<Cell> =
            cells.iter().copied().filter(|&c| map.contains(c) && c != map.start() && c != map.target()).collect();
        if cells.is_empty() {
            return false;
        }
        if let Some(r) = self.run.as_ref().filter(|r| r.active())
            && let Some(h) = &r.sim
        {
            for &c in &cells {
                h.add_obstacle(c);
                if !self.hidden.contains(&c) {
                    self.hidden.push(c);
                }
            }
            let c = cells[0];
            self.push_log(format!("obstacle dropped at ({}, {}) in the robot's world", c.0, c.1));
            return true;
        }
        if placing_hidden && !self.active() {
            let remove = cells.iter().all(|c| self.hidden.contains(c));
            for c in cells {
                if remove {
                    self.hidden.retain(|&h| h != c);
                } else if !self.hidden.contains(&c) {
                    self.hidden.push(c);
                }
            }
            return true;
        }
        false
    }

    /// True when a click on the map belongs to the navigation (not to the editor's tool), given
    /// whether the user is `placing_hidden` obstacles (the chooser is open).
    pub fn wants_clicks(&self, placing_hidden: bool) -> bool {
        self.run.as_ref().is_some_and(|r| r.active() && r.simulated()) || (placing_hidden && !self.active())
    }

    /// Takes every message of the workers.
    pub fn poll(&mut self) {
        while let Ok((generation, msg)) = self.rx.try_recv() {
            let current = self.run.as_ref().map_or(0, |r| r.generation);
            if generation != 0 && generation != current {
                continue;
            }
            match msg {
                NavMsg::Ports(p) => self.ports = Some(p),
                NavMsg::Ble(r) => {
                    self.ble = match r {
                        Ok(v) => BleScan::Found(v),
                        Err(e) => BleScan::Failed(e),
                    }
                }
                NavMsg::Connecting(s) => {
                    if let Some(r) = self.run.as_mut().filter(|r| r.active()) {
                        r.state = s.clone();
                    }
                    self.push_log(s);
                }
                NavMsg::Failed(e) => {
                    if let Some(r) = self.run.as_mut().filter(|r| r.active()) {
                        r.state = format!("not connected: {e}");
                        r.outcome = Some(Outcome::LinkFailure(e.clone()));
                    }
                    self.push_log(format!("cannot connect: {e}"));
                }
                NavMsg::Simulator(h) => {
                    if let Some(r) = self.run.as_mut() {
                        r.sim = Some(h);
                    }
                }
                NavMsg::Event(e) => self.event(e),
                NavMsg::Done(report) => {
                    if let Some(r) = self.run.as_mut() {
                        if r.outcome.is_none() {
                            r.outcome = Some(report.outcome.clone());
                        }
                        r.replans = report.replans;
                        r.report = Some(report);
                    }
                }
            }
        }
    }

    fn event(&mut self, e: NavEvent) {
        let line = e.describe();
        let Some(r) = self.run.as_mut() else { return };
        match e {
            NavEvent::Planned { cells, replan, waypoints, .. } => {
                r.replans += usize::from(replan);
                r.routes.push(cells);
                r.driven = waypoints;
                r.state = "following the route".into();
            }
            NavEvent::Connected { link, robot, .. } => {
                r.trail.clear();
                r.state = format!("connected to {robot}");
                r.link = format!("{} · {link}", r.link);
            }
            NavEvent::Pose { x_cm, y_cm, heading_deg, state } => {
                r.pose = Some((x_cm, y_cm, heading_deg));
                r.robot_state = Some(state);
                let jump = r.trail.last().map_or(0.0, |p| (p[0] - x_cm).hypot(p[1] - y_cm));
                if jump > 2.0 * self.cell_cm && r.trail.len() < 3 {
                    // The pose was set (after the handshake or a reset): a new trail.
                    r.trail.clear();
                }
                if r.trail.is_empty() || jump > 0.2 {
                    r.trail.push([x_cm, y_cm]);
                }
            }
            NavEvent::Reached { .. } => r.reached_waypoints += 1,
            NavEvent::Obstacle { cell, .. } => {
                if !r.reported.contains(&cell) {
                    r.reported.push(cell);
                }
                r.state = "obstacle reported: replanning".into();
            }
            NavEvent::LinkTrouble { .. } => r.state = "link trouble: reconnecting…".into(),
            NavEvent::LinkRecovered => r.state = "connected".into(),
            NavEvent::RobotReset => r.trail.clear(),
            NavEvent::Particles(c) => r.cloud = Some(c),
            NavEvent::Finished { outcome } => {
                r.state = match &outcome {
                    Outcome::Reached => "arrived".into(),
                    Outcome::Cancelled => "stopped".into(),
                    _ => "ended".into(),
                };
                r.outcome = Some(outcome);
            }
            _ => {}
        }
        if let Some(l) = line {
            self.push_log(l);
        }
    }

    /// The robot's cell, from its last pose.
    pub fn robot_cell(&self, cell_cm: f64) -> Option<Cell> {
        self.run.as_ref()?.pose.map(|(x, y, _)| cell_of_cm(x, y, cell_cm))
    }

    /// The current or last navigation's outcome, once it ended.
    pub fn outcome(&self) -> Option<&Outcome> {
        self.run.as_ref().and_then(|r| r.outcome.as_ref())
    }

    /// Replans of the current or last navigation.
    pub fn replans(&self) -> usize {
        self.run.as_ref().map_or(0, |r| r.replans)
    }

    /// The routes of the current or last navigation, oldest first.
    pub fn routes(&self) -> &[Vec<Cell>] {
        self.run.as_ref().map_or(&[], |r| r.routes.as_slice())
    }

    /// Hides a 2 × 2 obstacle half-way along the shortest route of `map` from the simulated robot's
    /// planner (it finds it with its sensor and replans); nothing when no route exists.
    pub fn hide_on_shortest_route(&mut self, map: &GridMap) {
        if let Some(opt) = crate::baseline::optimal(&crate::map::CSpace::new(map), map.start(), map.target()) {
            let mid = opt.path[opt.path.len() / 2];
            self.hidden = vec![mid, (mid.0 + 1, mid.1), (mid.0, mid.1 + 1), (mid.0 + 1, mid.1 + 1)];
        }
    }
}

impl Drop for NavSession {
    /// A closing window halts the robot.
    fn drop(&mut self) {
        if let Some(r) = &self.run {
            r.cancel.store(true, Ordering::Relaxed);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small_map() -> GridMap {
        GridMap::new(12, 12).expect("valid size")
    }

    /// Polls the session until the navigation's report arrived (it comes after the outcome).
    fn poll_to_the_report(s: &mut NavSession) {
        let t0 = Instant::now();
        while s.run().is_some_and(|r| r.report.is_none()) {
            assert!(t0.elapsed() < Duration::from_secs(60), "the navigation hung; log:\n{}", s.log().join("\n"));
            s.poll();
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    #[test]
    fn clicks_place_and_remove_hidden_obstacles_only_while_placing() {
        let map = small_map();
        let mut s = NavSession::default();
        assert!(!s.wants_clicks(false) && s.wants_clicks(true));
        assert!(!s.click(&[(5, 5)], &map, false), "the chooser is closed: the editor's click");
        assert!(s.click(&[(5, 5), (5, 6), map.start()], &map, true));
        assert_eq!(s.hidden(), &[(5, 5), (5, 6)], "never on the start or the target");
        assert!(s.click(&[(5, 5), (5, 6)], &map, true));
        assert!(s.hidden().is_empty(), "a click on hidden obstacles only removes them");
        s.hide_on_shortest_route(&map);
        assert_eq!(s.hidden().len(), 4);
        s.clear_hidden();
        assert!(s.hidden().is_empty());
    }

    #[test]
    fn settings_name_what_to_connect_to() {
        let mut s = NavSettings { kind: LinkKind::Serial, ..NavSettings::default() };
        assert!(!s.ready());
        s.serial_path = " /dev/rfcomm0 ".into();
        assert!(s.ready());
        assert_eq!(s.describe(), format!("serial /dev/rfcomm0 @ {} baud", serial::DEFAULT_BAUD));
        s.simulate(4.0);
        assert_eq!((s.kind, s.time_scale), (LinkKind::Simulated, 4.0));
        assert!(s.ready());
    }

    #[test]
    fn a_link_without_a_port_fails_in_the_log_without_blocking() {
        let ctx = egui::Context::default();
        let mut s = NavSession::default();
        let settings = NavSettings { kind: LinkKind::Serial, ..NavSettings::default() };
        s.start(&ctx, &small_map(), &Params::recommended_for_robot(crate::aco::Algorithm::Sacodm), 1, &settings);
        let t0 = Instant::now();
        while s.outcome().is_none() {
            assert!(t0.elapsed() < Duration::from_secs(30), "the worker hung");
            s.poll();
            std::thread::sleep(Duration::from_millis(5));
        }
        assert_eq!(s.outcome(), Some(&Outcome::LinkFailure("no serial port chosen".into())));
        assert!(!s.active());
        assert!(s.log().iter().any(|l| l.contains("cannot connect: no serial port chosen")), "{:?}", s.log());
    }

    #[test]
    fn a_simulated_navigation_is_polled_to_its_end() {
        let ctx = egui::Context::default();
        let map = small_map();
        let mut s = NavSession::default();
        let mut settings = NavSettings::default();
        settings.simulate(20.0);
        s.start(&ctx, &map, &Params::recommended_for_robot(crate::aco::Algorithm::Sacodm), 3, &settings);
        assert!(s.active());
        s.start(&ctx, &map, &Params::recommended_for_robot(crate::aco::Algorithm::Sacodm), 4, &settings);
        poll_to_the_report(&mut s);
        assert_eq!(s.outcome(), Some(&Outcome::Reached), "log:\n{}", s.log().join("\n"));
        assert!(!s.active() && !s.routes().is_empty() && s.run().is_some_and(NavRun::simulated));
        let at = s.robot_cell(map.cell_size_cm()).expect("a pose");
        let target = map.target();
        assert!((at.0 - target.0).abs() <= 1 && (at.1 - target.1).abs() <= 1, "at {at:?}, target {target:?}");
    }

    #[test]
    fn the_particle_filter_sends_its_cloud_to_the_run() {
        let ctx = egui::Context::default();
        // A walled 20 × 20 map: the side sensors see the walls the filter weighs against.
        let mut map = GridMap::new(20, 20).expect("valid size");
        for i in 0..20 {
            for c in [(i, 0), (i, 19), (0, i), (19, i)] {
                map.set_obstacle(c, true);
            }
        }
        map.set_start((2, 2));
        map.set_target((17, 17));
        let mut s = NavSession::default();
        let mut settings = NavSettings { particle_filter: true, ..NavSettings::default() };
        settings.simulate(20.0);
        s.start(&ctx, &map, &Params::recommended_for_robot(crate::aco::Algorithm::Sacodm), 3, &settings);
        poll_to_the_report(&mut s);
        let run = s.run().expect("a run");
        let report = run.report.as_ref().expect("the report");
        assert_eq!(report.localization.particles, crate::robot::mcl::DEFAULT_PARTICLES);
        assert!(report.localization.corrections > 0, "{:?}", report.localization);
        let cloud = run.cloud.as_ref().expect("a cloud reached the window");
        assert!(!cloud.points.is_empty());
    }
}
