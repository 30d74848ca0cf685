//! The navigation panel (Mode II in the window): the connection chooser (link kind, serial
//! ports, BLE scan, the simulated robot's speed, faults and hidden obstacles), the Robot tab
//! (state, counters, Halt and the message log) and what the canvas draws. It keeps only whether
//! the chooser is open; it reads the [`NavSession`] and returns [`NavCommand`]s that the app
//! carries out.

use super::nav_session::{BleScan, LinkKind, NavRun, NavSession, NavSettings};
use crate::map::Cell;
use crate::robot::navigator::Outcome;
use crate::robot::serial::PortInfo;
use crate::robot::sim::{FaultKind, FaultPlan};

/// Baud rates offered for serial links (the eb500 default first).
pub const BAUDS: [u32; 5] = [9600, 19200, 38400, 57600, 115_200];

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
    /// Localise with the particle filter (true) or the scan match at stops (false).
    ParticleFilter(bool),
    /// Hide an obstacle half-way along the shortest route, so the simulated robot has to replan.
    HideOnShortestRoute,
    /// List the serial ports again.
    RefreshPorts,
    /// Scan for Bluetooth LE devices.
    ScanBle,
    /// Forget the simulated robot's hidden obstacles.
    ClearHidden,
}

/// The navigation panel: the chooser window and the Robot tab.
#[derive(Default)]
pub struct NavPanel {
    chooser_open: bool,
}

/// What the chooser shows and edits.
pub struct ChooserState<'a> {
    /// The chooser's settings (edited).
    pub settings: &'a mut NavSettings,
    /// The session: the ports found, the BLE scan, the hidden obstacles.
    pub nav: &'a NavSession,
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
    /// Opens the chooser.
    pub fn open(&mut self) {
        self.chooser_open = true;
    }

    /// Closes the chooser.
    pub fn close(&mut self) {
        self.chooser_open = false;
    }

    /// True while the chooser is open (clicks on the map then place hidden obstacles).
    pub fn is_open(&self) -> bool {
        self.chooser_open
    }

    /// The chooser window.
    pub fn chooser(&mut self, ctx: &egui::Context, st: ChooserState<'_>) -> Option<NavCommand> {
        if !self.chooser_open {
            return None;
        }
        let ChooserState { settings: s, nav } = st;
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
                cmd = match s.kind {
                    LinkKind::Simulated => Self::simulated_section(ui, s, nav.hidden()),
                    LinkKind::Serial => Self::serial_section(ui, s, nav.ports()),
                    LinkKind::Ble => Self::ble_section(ui, s, nav.ble()),
                };
                ui.separator();
                ui.checkbox(&mut s.particle_filter, "Localise with a particle filter (Monte Carlo localisation)")
                    .on_hover_text(
                        "Predicted from every pose report, weighed by the side and front readings; the cloud is drawn \
                         on the map. Off: the pose is corrected at stops by a scan match.",
                    );
                ui.add_enabled(
                    s.particle_filter,
                    egui::Checkbox::new(&mut s.look_around, "Look around at the target before arriving"),
                )
                .on_hover_text(
                    "At the target by its estimate the robot drives a small loop that sweeps its side sensors over \
                     every direction, again while that moves the estimate: the arrival is corrected against the \
                     map's walls. Off: it counts as arrived at once.",
                );
                ui.horizontal(|ui| {
                    if ui.add_enabled(s.ready(), egui::Button::new("Connect and navigate")).clicked() {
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
    fn simulated_section(ui: &mut egui::Ui, s: &mut NavSettings, hidden: &[Cell]) -> Option<NavCommand> {
        ui.label("An in-process Boe-Bot (differential drive, IR sensors) in the current map.");
        ui.horizontal(|ui| {
            ui.label("Speed");
            ui.add(egui::Slider::new(&mut s.time_scale, 0.5..=20.0).logarithmic(true).suffix("× real time"));
        });
        fault_menu(ui, &mut s.faults);
        ui.label(format!(
            "Hidden obstacles: {} (in the robot's world, not on the planner's map). Click the map to place or remove one.",
            hidden.len()
        ));
        let clear = ui.add_enabled(!hidden.is_empty(), egui::Button::new("Clear hidden obstacles")).clicked();
        clear.then_some(NavCommand::ClearHidden)
    }

    /// The chooser's serial ports: the ports found, a path and the baud rate.
    fn serial_section(
        ui: &mut egui::Ui,
        s: &mut NavSettings,
        ports: Option<&Result<Vec<PortInfo>, String>>,
    ) -> Option<NavCommand> {
        let mut cmd = None;
        ui.horizontal(|ui| {
            ui.label("Ports found:");
            if ui.button("Refresh").clicked() {
                cmd = Some(NavCommand::RefreshPorts);
            }
        });
        match ports {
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
        cmd
    }

    /// The chooser's Bluetooth LE devices: a scan and a name.
    fn ble_section(ui: &mut egui::Ui, s: &mut NavSettings, ble: &BleScan) -> Option<NavCommand> {
        let mut cmd = None;
        ui.horizontal(|ui| {
            let scanning = *ble == BleScan::Scanning;
            if ui.add_enabled(!scanning, egui::Button::new("Scan")).clicked() {
                cmd = Some(NavCommand::ScanBle);
            }
            if scanning {
                ui.spinner();
                ui.label("scanning…");
            }
        });
        match ble {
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
        cmd
    }

    /// The Robot tab: state, counters, Halt and the log of the session `nav`.
    pub fn ui(&mut self, ui: &mut egui::Ui, nav: &NavSession) -> Option<NavCommand> {
        let mut cmd = None;
        if ui
            .add_enabled(nav.active(), egui::Button::new("Halt robot"))
            .on_hover_text("Tell the robot to halt and end the navigation")
            .clicked()
        {
            cmd = Some(NavCommand::Stop);
        }
        match nav.run() {
            None => {
                ui.weak("No navigation yet. Press Navigate… in the toolbar to connect to the simulated Boe-Bot, a serial port or a Bluetooth LE robot.");
            }
            Some(r) => {
                Self::status(ui, r);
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
            for l in nav.log() {
                ui.monospace(l);
            }
        });
        cmd
    }

    /// The navigation's link, connection state, robot pose, progress and, at the end, distance.
    fn status(ui: &mut egui::Ui, r: &NavRun) {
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
