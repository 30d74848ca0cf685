//! Mode II in the window: the connection chooser, the navigation on a worker thread, the robot,
//! its trail, reported obstacles and every replanned route on the canvas, a message log and Stop.
//!
//! Every radio and simulator call runs on a worker thread (port listing, BLE scan, connecting,
//! the navigator itself); the UI thread only polls a channel once per frame.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::aco::Params;
use crate::map::{Cell, GridMap, cell_of_cm};
use crate::robot::connect::LinkSpec;
use crate::robot::mission::{self, Mission, MissionEvent, RobotSpec};
use crate::robot::navigator::{NavConfig, NavEvent, NavReport, Outcome, footprint, radius_cm_of};
use crate::robot::serial::{self, PortInfo};
use crate::robot::sim::{self, FaultKind, FaultPlan, SimConfig, SimHandle};
use crate::robot::{ble, protocol::RobotState};

/// How long a BLE scan listens (the start-up has its own 3 s deadline).
pub const BLE_SCAN_TIME: Duration = Duration::from_secs(4);
/// Lines kept in the message log.
pub const LOG_LINES: usize = 400;
/// Baud rates offered for serial links (the eb500 default first).
pub const BAUDS: [u32; 5] = [9600, 19200, 38400, 57600, 115_200];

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

/// One navigation, from Connect to its end.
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

/// The navigation panel and its workers.
pub struct NavPanel {
    /// The chooser window is open.
    pub chooser_open: bool,
    /// Serial ports found (`None`: not listed yet).
    pub ports: Option<Result<Vec<PortInfo>, String>>,
    /// The BLE scan.
    pub ble: BleScan,
    /// Obstacles the simulated robot's world has and the planner's map lacks (placed by clicks
    /// while the chooser is open, or dropped during a simulated navigation).
    pub hidden: Vec<Cell>,
    /// The current or last navigation.
    pub run: Option<NavRun>,
    /// The message log, oldest first.
    pub log: Vec<String>,
    tx: Sender<(u64, NavMsg)>,
    rx: Receiver<(u64, NavMsg)>,
    generation: u64,
    /// The map's cell size of the current navigation (cm).
    cell_cm: f64,
}

impl Default for NavPanel {
    fn default() -> Self {
        let (tx, rx) = channel();
        Self {
            chooser_open: false,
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

/// What the panel asks the app for.
#[must_use]
#[derive(Clone, Debug, PartialEq)]
pub enum NavCommand {
    /// Open the chooser.
    Open,
    /// Connect with the chooser's settings and navigate.
    Start,
    /// Tell the robot to halt and end the navigation.
    Stop,
    /// Put the obstacles the robot reported on the editor's map.
    KeepObstacles,
    /// A click on the map during a navigation (or with the chooser open): these cells.
    Click(Vec<Cell>),
    /// Use the simulated robot at this many times real time.
    Simulate {
        /// Speed-up over real time.
        time_scale: f64,
    },
    /// Hide an obstacle half-way along the shortest route, so the simulated robot has to replan.
    HideOnShortestRoute,
}

/// The simulated robot's fault: which one (each described in its tool tip) and its numbers.
fn fault_menu(ui: &mut egui::Ui, f: &mut FaultPlan) {
    ui.horizontal_wrapped(|ui| {
        ui.label("Fault").on_hover_text("Inject a link or robot fault, to watch the host recover");
        egui::ComboBox::from_id_salt("sim_fault").selected_text(f.kind.map_or("none", FaultKind::name)).show_ui(
            ui,
            |ui| {
                ui.selectable_value(&mut f.kind, None, "none").on_hover_text("A faultless robot and radio");
                for k in FaultKind::ALL {
                    ui.selectable_value(&mut f.kind, Some(k), k.name()).on_hover_text(k.describe());
                }
            },
        );
        match f.kind {
            None => {}
            Some(FaultKind::Corrupt | FaultKind::Drop | FaultKind::Garbage) => {
                ui.add(egui::Slider::new(&mut f.rate, 0.0..=1.0).text("rate"));
            }
            Some(k) => {
                ui.add(egui::DragValue::new(&mut f.after).range(0..=1000).prefix("after ").suffix(" waypoints"));
                if k == FaultKind::Disconnect {
                    ui.add(
                        egui::DragValue::new(&mut f.duration_s)
                            .range(0.0..=60.0)
                            .speed(0.1)
                            .prefix("for ")
                            .suffix(" s"),
                    );
                }
            }
        }
    });
    if let Some(k) = f.kind {
        ui.weak(k.describe());
    }
}

impl NavPanel {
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

    /// Lists the serial ports on a worker.
    pub fn refresh_ports(&mut self, ctx: &egui::Context) {
        let (tx, ctx) = (self.tx.clone(), ctx.clone());
        std::thread::spawn(move || {
            let r = serial::list_ports().map_err(|e| e.to_string());
            let _ = tx.send((0, NavMsg::Ports(r)));
            ctx.request_repaint();
        });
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

    /// Starts a navigation of `map` with the chooser's settings: connects and runs the navigator
    /// on a worker thread.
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
        let link_desc = match s.kind {
            LinkKind::Simulated => format!("simulated Boe-Bot ({}× real time)", s.time_scale),
            LinkKind::Serial => format!("serial {} @ {} baud", s.serial_path.trim(), s.baud),
            LinkKind::Ble => format!("Bluetooth LE {}", s.ble_name.trim()),
        };
        let robot = self.robot_spec(map, seed, s);
        let (tx, wctx, flag) = (self.tx.clone(), ctx.clone(), cancel.clone());
        let map = map.clone();
        let spawned = std::thread::Builder::new().name("gui-navigate".into()).spawn(move || {
            let send = |m: NavMsg| {
                let _ = tx.send((generation, m));
                wctx.request_repaint();
            };
            let robot = match robot {
                Ok(r) => r,
                Err(e) => return send(NavMsg::Failed(e)),
            };
            let mission = Mission { map, params, seed, nav: NavConfig::default(), robot };
            let done = mission::run(mission, &flag, &mut |e| match e {
                MissionEvent::Connecting(line) => send(NavMsg::Connecting(line.to_string())),
                MissionEvent::Simulator(h) => send(NavMsg::Simulator(h.clone())),
                MissionEvent::Nav(e, _) => send(NavMsg::Event(e.clone())),
            });
            match done {
                Ok(r) => send(NavMsg::Done(Box::new(r.nav))),
                Err(e) => send(NavMsg::Failed(e.to_string())),
            }
        });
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
            report: None,
            sim: None,
            cancel,
            generation,
            started: Instant::now(),
        });
        self.log.clear();
        self.push_log(format!("navigating with the {link_desc}; {footprint}"));
    }

    /// The robot of a navigation: the simulated Boe-Bot in the map plus the hidden obstacles, or
    /// the chosen serial port or BLE device (a message when none is chosen).
    fn robot_spec(&self, map: &GridMap, seed: u64, s: &NavSettings) -> Result<RobotSpec, String> {
        match s.kind {
            LinkKind::Simulated => {
                let mut world = map.clone();
                for &c in &self.hidden {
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

    /// Tells the robot to halt: the navigator sends `STOP` and ends.
    pub fn stop(&mut self) {
        if let Some(r) = self.run.as_mut().filter(|r| r.active()) {
            r.cancel.store(true, Ordering::Relaxed);
            r.state = "stopping…".into();
            self.push_log("Stop pressed: telling the robot to halt".into());
        }
    }

    /// A click on the map: during a simulated navigation it drops obstacles into the robot's
    /// world; with the chooser open it places or removes hidden obstacles. Returns true when used.
    pub fn click(&mut self, cells: &[Cell], map: &GridMap) -> bool {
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
        if self.chooser_open && !self.active() {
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

    /// True when a click on the map belongs to the navigation (not to the editor's tool).
    pub fn wants_clicks(&self) -> bool {
        self.run.as_ref().is_some_and(|r| r.active() && r.simulated()) || (self.chooser_open && !self.active())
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

    /// The chooser window.
    pub fn chooser(&mut self, ctx: &egui::Context, s: &mut NavSettings) -> Option<NavCommand> {
        if !self.chooser_open {
            return None;
        }
        let mut cmd = None;
        let mut open = true;
        let mut close = false;
        egui::Window::new("Navigate: connect to a robot")
            .open(&mut open)
            .collapsible(false)
            .resizable(false)
            .default_width(380.0)
            .anchor(egui::Align2::CENTER_TOP, egui::vec2(0.0, 140.0))
            .show(ctx, |ui| {
                ui.label("The robot drives the planned route; when it reports an obstacle the planner replans from where it is.");
                ui.add_space(4.0);
                ui.horizontal(|ui| {
                    ui.selectable_value(&mut s.kind, LinkKind::Simulated, "Simulated");
                    ui.selectable_value(&mut s.kind, LinkKind::Serial, "Serial port");
                    ui.selectable_value(&mut s.kind, LinkKind::Ble, "Bluetooth LE");
                });
                ui.separator();
                match s.kind {
                    LinkKind::Simulated => self.simulated_section(ui, s),
                    LinkKind::Serial => self.serial_section(ctx, ui, s),
                    LinkKind::Ble => self.ble_section(ctx, ui, s),
                }
                ui.separator();
                ui.horizontal(|ui| {
                    let ready = match s.kind {
                        LinkKind::Simulated => true,
                        LinkKind::Serial => !s.serial_path.trim().is_empty(),
                        LinkKind::Ble => !s.ble_name.trim().is_empty(),
                    };
                    if ui.add_enabled(ready, egui::Button::new("Connect and navigate")).clicked() {
                        cmd = Some(NavCommand::Start);
                        close = true;
                    }
                    if ui.button("Cancel").clicked() {
                        close = true;
                    }
                });
            });
        if !open || close {
            self.chooser_open = false;
        }
        cmd
    }

    /// The chooser's simulated robot: its speed, faults and hidden obstacles.
    fn simulated_section(&mut self, ui: &mut egui::Ui, s: &mut NavSettings) {
        ui.label("An in-process Boe-Bot (differential drive, IR sensors) in the current map.");
        ui.horizontal(|ui| {
            ui.label("Speed");
            ui.add(egui::Slider::new(&mut s.time_scale, 0.5..=20.0).logarithmic(true).suffix("× real time"));
        });
        fault_menu(ui, &mut s.faults);
        ui.label(format!(
            "Hidden obstacles: {} (in the robot's world, not on the planner's map). Click the map to place or remove one.",
            self.hidden.len()
        ));
        if ui.add_enabled(!self.hidden.is_empty(), egui::Button::new("Clear hidden obstacles")).clicked() {
            self.hidden.clear();
        }
    }

    /// The chooser's serial ports: the ports found, a path and the baud rate.
    fn serial_section(&mut self, ctx: &egui::Context, ui: &mut egui::Ui, s: &mut NavSettings) {
        ui.horizontal(|ui| {
            ui.label("Ports found:");
            if ui.button("Refresh").clicked() {
                self.refresh_ports(ctx);
            }
        });
        match &self.ports {
            None => {
                ui.weak("listing…");
            }
            Some(Err(e)) => {
                ui.colored_label(ui.visuals().error_fg_color, format!("cannot list ports: {e}"));
            }
            Some(Ok(v)) if v.is_empty() => {
                ui.weak("none (type a path below: /dev/rfcomm0, /dev/pts/N, COM3)");
            }
            Some(Ok(v)) => {
                for p in v {
                    let on = s.serial_path == p.path;
                    if ui.selectable_label(on, format!("{}  ({})", p.path, p.kind)).clicked() {
                        s.serial_path = p.path.clone();
                    }
                }
            }
        }
        ui.horizontal(|ui| {
            let l = ui.label("Port");
            ui.add(egui::TextEdit::singleline(&mut s.serial_path).hint_text("/dev/rfcomm0").desired_width(180.0))
                .labelled_by(l.id);
            egui::ComboBox::from_id_salt("baud").selected_text(format!("{} baud", s.baud)).show_ui(ui, |ui| {
                for b in BAUDS {
                    ui.selectable_value(&mut s.baud, b, format!("{b} baud"));
                }
            });
        });
    }

    /// The chooser's Bluetooth LE devices: a scan and a name.
    fn ble_section(&mut self, ctx: &egui::Context, ui: &mut egui::Ui, s: &mut NavSettings) {
        ui.horizontal(|ui| {
            let scanning = self.ble == BleScan::Scanning;
            if ui.add_enabled(!scanning, egui::Button::new("Scan")).clicked() {
                self.scan_ble(ctx);
            }
            if scanning {
                ui.spinner();
                ui.label("scanning…");
            }
        });
        match &self.ble {
            BleScan::Idle => {
                ui.weak("Press Scan to look for devices (Nordic UART or HM-10 serial).");
            }
            BleScan::Scanning => {}
            BleScan::Failed(e) => {
                ui.colored_label(ui.visuals().error_fg_color, e);
            }
            BleScan::Found(v) if v.is_empty() => {
                ui.weak("no devices seen");
            }
            BleScan::Found(v) => {
                for n in v {
                    if ui.selectable_label(s.ble_name == *n, n).clicked() {
                        s.ble_name = n.clone();
                    }
                }
            }
        }
        ui.horizontal(|ui| {
            let l = ui.label("Device");
            ui.add(egui::TextEdit::singleline(&mut s.ble_name).hint_text("device name").desired_width(180.0))
                .labelled_by(l.id);
        });
    }

    /// The Robot tab: state, counters, Stop and the log.
    pub fn ui(&mut self, ui: &mut egui::Ui) -> Option<NavCommand> {
        let mut cmd = None;
        if ui
            .add_enabled(self.active(), egui::Button::new("Halt robot"))
            .on_hover_text("Tell the robot to halt and end the navigation")
            .clicked()
        {
            cmd = Some(NavCommand::Stop);
        }
        match &self.run {
            None => {
                ui.weak("No navigation yet. Press Navigate… in the toolbar to connect to the simulated Boe-Bot, a serial port or a Bluetooth LE robot.");
            }
            Some(r) => {
                egui::Grid::new("nav_status").num_columns(2).show(ui, |ui| {
                    ui.label("Link:");
                    ui.label(&r.link);
                    ui.end_row();
                    ui.label("Connection:");
                    if r.active() {
                        ui.horizontal(|ui| {
                            ui.spinner();
                            ui.label(&r.state);
                        });
                    } else {
                        let ok = matches!(r.outcome, Some(Outcome::Reached));
                        let color = if ok { egui::Color32::from_rgb(30, 150, 60) } else { ui.visuals().warn_fg_color };
                        ui.colored_label(color, &r.state);
                    }
                    ui.end_row();
                    ui.label("Robot:");
                    ui.label(match (r.pose, r.robot_state) {
                        (Some((x, y, h)), st) => format!(
                            "({x:.0}, {y:.0}) cm, heading {h:.0}°{}",
                            st.map(|s| format!(", {s:?}").to_lowercase()).unwrap_or_default()
                        ),
                        (None, _) => "—".into(),
                    });
                    ui.end_row();
                    ui.label("Progress:");
                    ui.label(format!(
                        "Replans: {} · obstacles reported: {} · waypoints reached: {}",
                        r.replans,
                        r.reported.len(),
                        r.reached_waypoints
                    ));
                    ui.end_row();
                    if let Some(rep) = &r.report {
                        ui.label("Distance:");
                        ui.label(format!(
                            "{:.0} cm in {:.1} s, {} waypoints sent",
                            rep.distance_cm, rep.elapsed_s, rep.waypoints_sent
                        ));
                        ui.end_row();
                    }
                });
                if let Some(o) = &r.outcome {
                    ui.label(format!("Outcome: {o}"));
                }
                if r.active() && r.simulated() {
                    ui.weak("Click the map to drop an obstacle in the robot's way (Experiment 4).");
                }
                if !r.active() && !r.reported.is_empty() && ui.button("Put reported obstacles on the map").clicked() {
                    cmd = Some(NavCommand::KeepObstacles);
                }
            }
        }
        ui.separator();
        ui.label("Messages");
        egui::ScrollArea::vertical().stick_to_bottom(true).max_height(ui.available_height() - 4.0).show(ui, |ui| {
            for l in &self.log {
                ui.monospace(l);
            }
        });
        cmd
    }
}

impl Drop for NavPanel {
    /// A closing window halts the robot.
    fn drop(&mut self) {
        if let Some(r) = &self.run {
            r.cancel.store(true, Ordering::Relaxed);
        }
    }
}

/// What the canvas draws for Mode II.
pub struct NavOverlay<'a> {
    /// The map's cell size (cm): poses are in cm.
    pub cell_cm: f64,
    /// The robot's radius in cells (for its disc).
    pub robot_radius: f64,
    /// The navigation, if any.
    pub run: Option<&'a NavRun>,
    /// Hidden obstacles in the simulated world.
    pub hidden: &'a [Cell],
}
