//! The ACO Test Center window (the paper's Mode I): map editor, run panel, live ants, plots and
//! experiments, on eframe/egui.
//!
//! [`App`] keeps what persists between sessions ([`Persisted`]) apart from what lives only while
//! the window is open (worker links, textures, undo history). Every panel is a struct whose
//! `ui` returns a [`Command`]; the app applies the commands after layout. Planning and experiment
//! batches run on worker threads ([`worker`]) and report over a channel.

mod canvas;
mod editor;
mod experiments;
mod files;
mod fuzzy_panel;
mod navigate;
mod plots;
mod run_panel;
mod worker;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::time::Instant;

use egui::{Key, KeyboardShortcut, Modifiers};
use serde::{Deserialize, Serialize};

pub use canvas::Layers;
pub use editor::Tool;

use crate::aco::{Algorithm, Params, Preset};
use crate::map::formats::{self, native};
use crate::map::{CSpace, Cell, GridMap};
use canvas::{Canvas, Scene};
use editor::{EditorPanel, EditorSettings, History};
use experiments::{BatchSettings, BatchState, ExperimentsPanel};
use files::{FilesPanel, Picture};
use fuzzy_panel::FuzzyPanel;
pub use navigate::{LinkKind, NavCommand, NavSettings};
use navigate::{NavOverlay, NavPanel};
use plots::ConvergencePanel;
use run_panel::{Outcome, Replay, RunPanel, RunState};
use worker::{BatchJob, Msg, RunJob, StepSession};

/// The default map, embedded: the cluttered 50 × 50 map of the paper's Fig. 1.
pub const DEFAULT_MAP: &str = include_str!("../../assets/default_map.json");

/// The window title.
pub const TITLE: &str = "ACO Test Center";

/// The default map, parsed.
pub fn default_map() -> GridMap {
    native::parse(DEFAULT_MAP, Path::new("assets/default_map.json"))
        .unwrap_or_else(|_| GridMap::new(50, 50).expect("50 × 50 is a supported map size"))
}

/// The free C-space cell nearest to `from` (breadth-first over the grid), if any.
fn nearest_free(cs: &CSpace, map: &GridMap, from: Cell, avoid: Option<Cell>) -> Option<Cell> {
    let (w, h) = (map.width() as i32, map.height() as i32);
    let mut seen = vec![false; map.len()];
    let mut queue = std::collections::VecDeque::new();
    let from = (from.0.clamp(0, w - 1), from.1.clamp(0, h - 1));
    seen[map.index(from)] = true;
    queue.push_back(from);
    while let Some(c) = queue.pop_front() {
        if cs.is_free(c) && Some(c) != avoid {
            return Some(c);
        }
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            let n = (c.0 + dx, c.1 + dy);
            if map.contains(n) && !seen[map.index(n)] {
                seen[map.index(n)] = true;
                queue.push_back(n);
            }
        }
    }
    None
}

/// Moves a start or target the robot cannot stand on (a format's default corner on a maze, say)
/// to the nearest cell it can; returns a note for the status bar ("" when nothing moved).
fn usable_endpoints(map: &mut GridMap) -> String {
    let cs = CSpace::new(map);
    let mut notes = Vec::new();
    if !cs.is_free(map.start())
        && let Some(c) = nearest_free(&cs, map, map.start(), Some(map.target()))
    {
        notes.push(format!("start moved to ({}, {})", c.0, c.1));
        map.set_start(c);
    }
    if !cs.is_free(map.target())
        && let Some(c) = nearest_free(&cs, map, map.target(), Some(map.start()))
    {
        notes.push(format!("target moved to ({}, {})", c.0, c.1));
        map.set_target(c);
    }
    if notes.is_empty() { String::new() } else { format!(" ({}: the file's cells are blocked)", notes.join(", ")) }
}

/// Something the user asked for; applied by the app after layout.
#[must_use]
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Paint (`obstacle`) or erase cells; `begin` starts a stroke (one undo step).
    Paint {
        /// The cells.
        cells: Vec<Cell>,
        /// Obstacle or free.
        obstacle: bool,
        /// First frame of the stroke.
        begin: bool,
    },
    /// Fill a rectangle with obstacles or free cells.
    Rect {
        /// One corner.
        a: Cell,
        /// The other corner.
        b: Cell,
        /// Obstacle or free.
        obstacle: bool,
    },
    /// Move the start.
    SetStart {
        /// The cell.
        cell: Cell,
        /// First frame of the drag.
        begin: bool,
    },
    /// Move the target.
    SetTarget {
        /// The cell.
        cell: Cell,
        /// First frame of the drag.
        begin: bool,
    },
    /// Remove every obstacle.
    ClearMap,
    /// Random obstacles.
    RandomMap {
        /// Obstacle probability per cell.
        density: f64,
        /// Seed.
        seed: u64,
    },
    /// Set the robot radius (cells).
    SetRadius(f64),
    /// Undo the last edit.
    Undo,
    /// Redo.
    Redo,
    /// A new empty map of W × H (asks before discarding changes).
    NewMap(usize, usize),
    /// A new map of the editor's size.
    NewDefault,
    /// Open a map file (asks before discarding changes).
    Open(PathBuf),
    /// Open with the file dialog.
    OpenDialog,
    /// Open the embedded default map.
    OpenDefault,
    /// Save to the current file (Save As when there is none).
    Save,
    /// Save to this file.
    SaveAs(PathBuf),
    /// Save As with the file dialog.
    SaveAsDialog,
    /// Export the canvas as PNG with the file dialog.
    ExportPngDialog,
    /// Export the canvas to this PNG file.
    ExportPng(PathBuf),
    /// Close the window (asks before discarding changes).
    Quit,
    /// Fit the map to the canvas.
    Fit,
    /// Load one of the paper's parameter presets.
    Preset(Preset),
    /// Start a run.
    Run,
    /// Stop the run.
    Stop,
    /// Run one epoch on the kept colony.
    Step,
    /// Forget the stepped colony.
    ResetSteps,
    /// Run an experiment batch for these algorithms.
    RunBatch(Vec<Algorithm>),
    /// Cancel the batch.
    CancelBatch,
    /// Export the batch results with the file dialog.
    ExportBatch {
        /// JSON (else CSV).
        json: bool,
    },
    /// Export the batch results to this file (CSV or JSON by extension).
    ExportBatchTo(PathBuf),
    /// Mode II: open the chooser, start, stop.
    Nav(NavCommand),
    /// A click on the map during a navigation (or with the chooser open): these cells.
    NavClick(Vec<Cell>),
}

impl Command {
    /// Commands that replace the map and so need confirmation when it has unsaved changes.
    fn discards_map(&self) -> bool {
        matches!(
            self,
            Command::NewMap(..)
                | Command::NewDefault
                | Command::Open(_)
                | Command::OpenDialog
                | Command::OpenDefault
                | Command::Quit
        )
    }
}

/// The right-hand tabs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Tab {
    /// Best and mean cost per epoch.
    #[default]
    Convergence,
    /// MFs and output surface.
    Fuzzy,
    /// Seeded batches.
    Experiments,
    /// Mode II: the robot link and navigation.
    Robot,
}

/// What the window remembers between sessions.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default)]
pub struct Persisted {
    /// The last map as native JSON.
    pub map_text: String,
    /// The file it came from or was saved to.
    pub map_path: Option<PathBuf>,
    /// It has changes not saved to `map_path`.
    pub dirty: bool,
    /// The run parameters.
    pub params: Params,
    /// The run seed.
    pub seed: u64,
    /// Canvas layers.
    pub layers: Layers,
    /// Editor settings.
    pub editor: EditorSettings,
    /// Batch settings.
    pub batch: BatchSettings,
    /// Recent files, newest first.
    pub recent: Vec<PathBuf>,
    /// The right-hand tab.
    pub tab: Tab,
    /// Animation speed, cells per second.
    pub anim_speed: f32,
    /// Show the run panel.
    pub show_run_panel: bool,
    /// Show the analysis panel.
    pub show_analysis: bool,
    /// The robot connection chooser's settings.
    pub nav: NavSettings,
}

impl Default for Persisted {
    fn default() -> Self {
        Self {
            map_text: String::new(),
            map_path: None,
            dirty: false,
            params: Preset::Exp3b.params(),
            seed: 1,
            layers: Layers::default(),
            editor: EditorSettings::default(),
            batch: BatchSettings::default(),
            recent: Vec::new(),
            tab: Tab::Convergence,
            anim_speed: 30.0,
            show_run_panel: true,
            show_analysis: true,
            nav: NavSettings::default(),
        }
    }
}

/// What lives only while the window is open.
pub struct Runtime {
    ctx: egui::Context,
    map: GridMap,
    map_version: u64,
    cspace: CSpace,
    cspace_version: u64,
    /// Bumped when the whole map texture must be redrawn.
    texture_version: u64,
    /// Cells a paint stroke changed since the last frame (inclusive bounding box).
    damage: Option<(Cell, Cell)>,
    /// A paint stroke is under way: the C-space is brought up to date when it ends.
    stroking: bool,
    /// The obstacle count and the map version it was counted at.
    obstacle_count: (u64, usize),
    history: History,
    canvas: Canvas,
    editor: EditorPanel,
    run_panel: RunPanel,
    files: FilesPanel,
    convergence: ConvergencePanel,
    fuzzy: FuzzyPanel,
    experiments: ExperimentsPanel,
    nav: NavPanel,
    tx: Sender<Msg>,
    rx: Receiver<Msg>,
    run: RunState,
    replay: Replay,
    run_cancel: Arc<AtomicBool>,
    run_generation: u64,
    step_offset: usize,
    session: Option<StepSession>,
    pheromone: Option<Vec<f64>>,
    pheromone_version: u64,
    batch: BatchState,
    batch_cancel: Arc<AtomicBool>,
    batch_generation: u64,
    path_text: String,
    message: Option<(String, bool)>,
    confirm: Option<Command>,
    allow_close: bool,
    autorun: Option<Preset>,
    /// Start a simulated navigation at the first frame (`ACOTC_AUTONAV=sim`).
    autonav: bool,
    frame_ms: f32,
    /// Smoothed interval between frames (ms).
    interval_ms: f32,
    last_frame: Option<Instant>,
    /// `ACOTC_FRAME_LOG=1`: redraw continuously and print frame statistics to stderr.
    frame_log: Option<FrameLog>,
}

/// Frame statistics printed every two seconds (`ACOTC_FRAME_LOG=1`, for benchmarks).
#[derive(Default)]
struct FrameLog {
    since: Option<Instant>,
    ui_ms: Vec<f32>,
    interval_ms: Vec<f32>,
}

impl FrameLog {
    fn record(&mut self, ui_ms: f32, interval_ms: Option<f32>, what: &str) {
        let since = *self.since.get_or_insert_with(Instant::now);
        self.ui_ms.push(ui_ms);
        self.interval_ms.extend(interval_ms);
        if since.elapsed().as_secs_f32() >= 2.0 {
            let stats = |v: &mut Vec<f32>| {
                v.sort_by(f32::total_cmp);
                let mean = v.iter().sum::<f32>() / v.len().max(1) as f32;
                let p95 = v.get(v.len() * 95 / 100).copied().unwrap_or(0.0);
                let max = v.last().copied().unwrap_or(0.0);
                format!("mean {mean:.2} p95 {p95:.2} max {max:.2}")
            };
            eprintln!(
                "frames {} [{what}] ui ms: {} | interval ms: {}",
                self.ui_ms.len(),
                stats(&mut self.ui_ms),
                stats(&mut self.interval_ms)
            );
            *self = Self { since: Some(Instant::now()), ..Self::default() };
        }
    }
}

/// The ACO Test Center application.
pub struct App {
    state: Persisted,
    runtime: Runtime,
}

/// Opens the window and runs until it closes.
///
/// # Errors
/// A message when no window can be opened (no display, no OpenGL).
pub fn run_native() -> Result<(), String> {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title(TITLE)
            .with_app_id("acotc")
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([800.0, 500.0])
            .with_drag_and_drop(true),
        renderer: eframe::Renderer::Glow,
        ..Default::default()
    };
    eframe::run_native(TITLE, options, Box::new(|cc| Ok(Box::new(App::new(cc))))).map_err(|e| e.to_string())
}

impl App {
    /// The app, restoring the last session when eframe has stored one.
    ///
    /// The environment variable `ACOTC_AUTORUN=exp1|exp2|exp3a|exp3b|exp3c` loads that preset and
    /// starts a run at the first frame (used by `scripts/screenshot.sh`); `ACOTC_MAP=FILE` opens
    /// that map at start; `ACOTC_HEATMAP=1` turns the pheromone layer on; `ACOTC_TAB=fuzzy|experiments|robot` picks
    /// the tab; `ACOTC_AUTONAV=sim` starts a simulated navigation (with a hidden obstacle half-way along the shortest
    /// route, at `ACOTC_NAV_SPEED`× real time, default 4); `ACOTC_FRAME_LOG=1` redraws continuously and prints frame
    /// statistics to stderr.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let state: Persisted = cc.storage.and_then(|s| eframe::get_value(s, eframe::APP_KEY)).unwrap_or_default();
        let autorun = std::env::var("ACOTC_AUTORUN")
            .ok()
            .and_then(|name| Preset::ALL.into_iter().find(|p| p.name() == name.trim()));
        let mut app = Self::with_state(cc.egui_ctx.clone(), state, autorun);
        if let Some(path) = std::env::var_os("ACOTC_MAP") {
            app.apply_confirmed(Command::Open(PathBuf::from(path)));
        }
        match std::env::var("ACOTC_TAB").as_deref() {
            Ok("fuzzy") => app.state.tab = Tab::Fuzzy,
            Ok("experiments") => app.state.tab = Tab::Experiments,
            Ok("robot") => app.state.tab = Tab::Robot,
            _ => {}
        }
        if std::env::var_os("ACOTC_HEATMAP").is_some() {
            app.state.layers.pheromone = true;
        }
        if let Ok(v) = std::env::var("ACOTC_AUTONAV")
            && v.trim() == "sim"
        {
            app.state.nav.kind = LinkKind::Simulated;
            app.state.nav.time_scale =
                std::env::var("ACOTC_NAV_SPEED").ok().and_then(|v| v.trim().parse().ok()).unwrap_or(4.0);
            app.runtime.autonav = true;
            // A hidden obstacle half-way along the shortest route, so the robot has to replan.
            let map = &app.runtime.map;
            if let Some(opt) = crate::baseline::optimal(&CSpace::new(map), map.start(), map.target()) {
                let mid = opt.path[opt.path.len() / 2];
                app.runtime.nav.hidden = vec![mid, (mid.0 + 1, mid.1), (mid.0, mid.1 + 1), (mid.0 + 1, mid.1 + 1)];
            }
        }
        if std::env::var_os("ACOTC_FRAME_LOG").is_some() {
            app.runtime.frame_log = Some(FrameLog::default());
        }
        app
    }

    /// The app with a given state (for tests: no storage, no environment).
    pub fn with_state(ctx: egui::Context, mut state: Persisted, autorun: Option<Preset>) -> Self {
        let mut message = None;
        let map = if state.map_text.trim().is_empty() {
            default_map()
        } else {
            match native::parse(&state.map_text, Path::new("the saved session")) {
                Ok(m) => m,
                Err(e) => {
                    message = Some((format!("could not restore the last map: {e}"), true));
                    state.map_path = None;
                    default_map()
                }
            }
        };
        let cspace = CSpace::new(&map);
        let (tx, rx) = channel();
        let path_text = state.map_path.as_ref().map(|p| p.display().to_string()).unwrap_or_default();
        let runtime = Runtime {
            ctx,
            map,
            map_version: 1,
            cspace,
            cspace_version: 1,
            texture_version: 1,
            damage: None,
            stroking: false,
            obstacle_count: (0, 0),
            history: History::default(),
            canvas: Canvas::default(),
            editor: EditorPanel,
            run_panel: RunPanel,
            files: FilesPanel,
            convergence: ConvergencePanel,
            fuzzy: FuzzyPanel::default(),
            experiments: ExperimentsPanel,
            nav: NavPanel::default(),
            tx,
            rx,
            run: RunState::default(),
            replay: Replay::default(),
            run_cancel: Arc::new(AtomicBool::new(false)),
            run_generation: 0,
            step_offset: 0,
            session: None,
            pheromone: None,
            pheromone_version: 0,
            batch: BatchState::default(),
            batch_cancel: Arc::new(AtomicBool::new(false)),
            batch_generation: 0,
            path_text,
            message,
            confirm: None,
            allow_close: false,
            autorun,
            autonav: false,
            frame_ms: 0.0,
            interval_ms: 0.0,
            last_frame: None,
            frame_log: None,
        };
        Self { state, runtime }
    }

    /// The map being edited.
    pub fn map(&self) -> &GridMap {
        &self.runtime.map
    }

    /// The persisted state.
    pub fn state(&self) -> &Persisted {
        &self.state
    }

    /// The persisted state, to change settings (tests, scripting).
    pub fn state_mut(&mut self) -> &mut Persisted {
        &mut self.state
    }

    /// True while a run is on the worker.
    pub fn is_running(&self) -> bool {
        self.runtime.run.running
    }

    /// True while a batch is on the worker.
    pub fn is_batch_running(&self) -> bool {
        self.runtime.batch.running
    }

    /// True while a robot navigation is under way.
    pub fn is_navigating(&self) -> bool {
        self.runtime.nav.active()
    }

    /// The current or last navigation's outcome, once it ended.
    pub fn nav_outcome(&self) -> Option<&crate::robot::navigator::Outcome> {
        self.runtime.nav.run.as_ref().and_then(|r| r.outcome.as_ref())
    }

    /// Replans of the current or last navigation.
    pub fn nav_replans(&self) -> usize {
        self.runtime.nav.run.as_ref().map_or(0, |r| r.replans)
    }

    /// The routes of the current or last navigation, oldest first.
    pub fn nav_routes(&self) -> &[Vec<Cell>] {
        self.runtime.nav.run.as_ref().map_or(&[], |r| r.routes.as_slice())
    }

    /// The robot's cell from its last reported pose.
    pub fn robot_cell(&self) -> Option<Cell> {
        self.runtime.nav.robot_cell(self.runtime.map.cell_size_cm())
    }

    /// The navigation's message log.
    pub fn nav_log(&self) -> &[String] {
        &self.runtime.nav.log
    }

    /// Bumped whenever a new pheromone field arrived (per epoch during a run, and at its end).
    pub fn pheromone_version(&self) -> u64 {
        self.runtime.pheromone_version
    }

    /// The screen position of a cell's centre on the canvas (as of the last frame).
    pub fn cell_pos(&self, c: Cell) -> egui::Pos2 {
        self.runtime.canvas.cell_center(c)
    }

    /// The status or error message shown in the status bar.
    pub fn message(&self) -> Option<&str> {
        self.runtime.message.as_ref().map(|m| m.0.as_str())
    }

    fn info(&mut self, text: impl Into<String>) {
        self.runtime.message = Some((text.into(), false));
    }

    fn error(&mut self, text: impl Into<String>) {
        self.runtime.message = Some((text.into(), true));
    }

    /// The map changed: new version, stale C-space, stale stepped colony.
    fn map_edited(&mut self) {
        self.map_painted();
        self.runtime.texture_version += 1;
    }

    /// The map changed by a paint stroke: the texture is patched, not rebuilt.
    fn map_painted(&mut self) {
        self.runtime.map_version += 1;
        self.state.dirty = true;
        self.runtime.session = None;
        self.runtime.run.stepping = false;
    }

    fn refresh_cspace(&mut self) {
        let r = &mut self.runtime;
        if r.cspace_version != r.map_version {
            r.cspace = CSpace::new(&r.map);
            r.cspace_version = r.map_version;
            r.texture_version += 1;
        }
    }

    /// The C-space as of now (a paint stroke defers the full rebuild to its end).
    pub fn cspace_is_current(&self) -> bool {
        self.runtime.cspace_version == self.runtime.map_version
    }

    /// How many times the map texture was patched instead of rebuilt.
    pub fn partial_texture_uploads(&self) -> u64 {
        self.runtime.canvas.partial_uploads
    }

    /// Whether the robot may stand on `c` in the C-space the window shows.
    pub fn cspace_free(&self, c: Cell) -> bool {
        self.runtime.cspace.is_free(c)
    }

    /// Replaces the map (open, new): no undo, results cleared, view refitted.
    fn replace_map(&mut self, map: GridMap, path: Option<PathBuf>) {
        self.runtime.map = map;
        self.runtime.history.clear();
        self.map_edited();
        self.state.dirty = false;
        self.runtime.path_text = path.as_ref().map(|p| p.display().to_string()).unwrap_or_default();
        if let Some(p) = &path {
            files::remember(&mut self.state.recent, p);
        }
        self.state.map_path = path;
        self.runtime.run.outcome = None;
        self.runtime.run.epochs.clear();
        self.runtime.run.error = None;
        self.runtime.pheromone = None;
        self.runtime.replay = Replay::default();
        self.runtime.canvas.request_fit();
    }

    fn picture(&self) -> Picture<'_> {
        let r = &self.runtime;
        Picture {
            map: &r.map,
            cspace: &r.cspace,
            layers: &self.state.layers,
            pheromone: r.pheromone.as_deref(),
            epoch: r.run.epochs.get(r.replay.epoch),
            best: r.run.outcome.as_ref().map(|o| o.result.path.as_slice()),
            optimal: r.run.outcome.as_ref().and_then(|o| o.optimal.as_ref()).map(|o| o.path.as_slice()),
        }
    }

    /// Applies a command (the panels' output, also usable by tests).
    pub fn apply(&mut self, cmd: Command) {
        if cmd.discards_map() && self.state.dirty && self.runtime.confirm.is_none() {
            self.runtime.confirm = Some(cmd);
            return;
        }
        self.apply_confirmed(cmd);
    }

    fn apply_confirmed(&mut self, cmd: Command) {
        match cmd {
            Command::Paint { cells, obstacle, begin } => {
                let r = &mut self.runtime;
                let in_sync = r.cspace_version == r.map_version;
                if begin {
                    r.history.push(&r.map);
                    r.stroking = true;
                }
                let mut changed = Vec::new();
                for c in cells {
                    if r.map.contains(c) && r.map.is_obstacle(c) != obstacle {
                        r.map.set_obstacle(c, obstacle);
                        changed.push(c);
                    }
                }
                if changed.is_empty() {
                    if begin {
                        self.map_painted();
                        if in_sync {
                            self.runtime.cspace_version = self.runtime.map_version;
                        }
                    }
                    return;
                }
                // New obstacles inflate incrementally; erasing frees cells only after a full
                // rebuild, done once when the stroke ends.
                let grow = if obstacle {
                    r.cspace.block(&changed);
                    r.map.robot_radius().ceil() as i32 + 1
                } else {
                    0
                };
                let lo = changed.iter().fold((i32::MAX, i32::MAX), |m, c| (m.0.min(c.0), m.1.min(c.1)));
                let hi = changed.iter().fold((i32::MIN, i32::MIN), |m, c| (m.0.max(c.0), m.1.max(c.1)));
                let (lo, hi) = ((lo.0 - grow, lo.1 - grow), (hi.0 + grow, hi.1 + grow));
                r.damage = Some(match r.damage {
                    Some((a, b)) => ((a.0.min(lo.0), a.1.min(lo.1)), (b.0.max(hi.0), b.1.max(hi.1))),
                    None => (lo, hi),
                });
                self.map_painted();
                if obstacle && in_sync {
                    self.runtime.cspace_version = self.runtime.map_version;
                }
            }
            Command::Rect { a, b, obstacle } => {
                self.runtime.history.push(&self.runtime.map);
                for y in a.1.min(b.1)..=a.1.max(b.1) {
                    for x in a.0.min(b.0)..=a.0.max(b.0) {
                        self.runtime.map.set_obstacle((x, y), obstacle);
                    }
                }
                self.map_edited();
            }
            Command::SetStart { cell, begin } => {
                if begin {
                    self.runtime.history.push(&self.runtime.map);
                }
                self.runtime.map.set_start(cell);
                self.map_edited();
            }
            Command::SetTarget { cell, begin } => {
                if begin {
                    self.runtime.history.push(&self.runtime.map);
                }
                self.runtime.map.set_target(cell);
                self.map_edited();
            }
            Command::ClearMap => {
                self.runtime.history.push(&self.runtime.map);
                self.runtime.map.clear();
                self.map_edited();
            }
            Command::RandomMap { density, seed } => {
                self.runtime.history.push(&self.runtime.map);
                editor::randomise(&mut self.runtime.map, density, seed);
                self.map_edited();
            }
            Command::SetRadius(r) => {
                let before = self.runtime.map.clone();
                match self.runtime.map.set_robot_radius(r) {
                    Ok(()) => {
                        self.runtime.history.push(&before);
                        self.map_edited();
                    }
                    Err(e) => self.error(e.to_string()),
                }
            }
            Command::Undo => match self.runtime.history.undo(&self.runtime.map) {
                Some(m) => {
                    let resized = (m.width(), m.height()) != (self.runtime.map.width(), self.runtime.map.height());
                    self.runtime.map = m;
                    self.map_edited();
                    if resized {
                        self.runtime.canvas.request_fit();
                    }
                }
                None => self.info("nothing to undo"),
            },
            Command::Redo => match self.runtime.history.redo(&self.runtime.map) {
                Some(m) => {
                    self.runtime.map = m;
                    self.map_edited();
                }
                None => self.info("nothing to redo"),
            },
            Command::NewMap(w, h) => match GridMap::new(w, h) {
                Ok(m) => {
                    self.replace_map(m, None);
                    self.info(format!("new {w} × {h} map"));
                }
                Err(e) => self.error(e.to_string()),
            },
            Command::NewDefault => {
                let (w, h) = (self.state.editor.new_w, self.state.editor.new_h);
                self.apply_confirmed(Command::NewMap(w, h));
            }
            Command::Open(path) => match formats::load(&path) {
                Ok(mut m) => {
                    let moved = usable_endpoints(&mut m);
                    self.info(format!("opened {}{moved}", path.display()));
                    self.replace_map(m, Some(path));
                }
                Err(e) => self.error(format!("cannot open: {e}")),
            },
            Command::OpenDialog => {
                if let Some(p) = files::pick_open() {
                    self.apply_confirmed(Command::Open(p));
                }
            }
            Command::OpenDefault => {
                self.replace_map(default_map(), None);
                self.info("opened the default map");
            }
            Command::Save => match self.state.map_path.clone() {
                Some(p) => self.apply_confirmed(Command::SaveAs(p)),
                None => self.apply_confirmed(Command::SaveAsDialog),
            },
            Command::SaveAs(path) => match formats::save(&self.runtime.map, &path) {
                Ok(()) => {
                    self.state.dirty = false;
                    self.runtime.path_text = path.display().to_string();
                    files::remember(&mut self.state.recent, &path);
                    self.info(format!("saved {}", path.display()));
                    self.state.map_path = Some(path);
                }
                Err(e) => self.error(format!("cannot save: {e}")),
            },
            Command::SaveAsDialog => {
                let name = format!("{}.json", self.runtime.map.name());
                if let Some(p) = files::pick_save("Save map", &name, "Maps (.json, .map)", &["json", "map"]) {
                    self.apply_confirmed(Command::SaveAs(p));
                }
            }
            Command::ExportPngDialog => {
                let name = format!("{}.png", self.runtime.map.name());
                if let Some(p) = files::pick_save("Export PNG", &name, "PNG image", &["png"]) {
                    self.apply_confirmed(Command::ExportPng(p));
                }
            }
            Command::ExportPng(path) => {
                self.refresh_cspace();
                match files::export_png(&self.picture(), &path) {
                    Ok(()) => self.info(format!("exported {}", path.display())),
                    Err(e) => self.error(format!("cannot export: {e}")),
                }
            }
            Command::Quit => {
                self.runtime.allow_close = true;
                self.runtime.ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
            Command::Fit => self.runtime.canvas.request_fit(),
            Command::Preset(p) => {
                self.state.params = p.params();
                self.runtime.session = None;
                self.runtime.run.stepping = false;
                self.info(format!("preset {} loaded", run_panel::preset_label(p)));
            }
            Command::Run => self.start_run(false),
            Command::Step => self.start_run(true),
            Command::Stop => {
                if self.runtime.run.running {
                    self.runtime.run_cancel.store(true, Ordering::Relaxed);
                    self.info("stopping…");
                }
            }
            Command::ResetSteps => {
                self.runtime.session = None;
                self.runtime.run.stepping = false;
                self.info("stepped colony reset");
            }
            Command::RunBatch(algorithms) => self.start_batch(algorithms),
            Command::CancelBatch => self.runtime.batch_cancel.store(true, Ordering::Relaxed),
            Command::ExportBatch { json } => {
                let (name, filter, ext) =
                    if json { ("experiment.json", "JSON", "json") } else { ("experiment.csv", "CSV", "csv") };
                if let Some(p) = files::pick_save("Export results", name, filter, &[ext]) {
                    self.apply_confirmed(Command::ExportBatchTo(p));
                }
            }
            Command::ExportBatchTo(path) => match experiments::export(&self.runtime.batch.results, &path) {
                Ok(()) => self.info(format!("exported {}", path.display())),
                Err(e) => self.error(format!("cannot export: {e}")),
            },
            Command::Nav(NavCommand::Open) => {
                let r = &mut self.runtime;
                if r.nav.ports.is_none() {
                    r.nav.refresh_ports(&r.ctx);
                }
                r.nav.chooser_open = true;
                self.state.tab = Tab::Robot;
                self.state.show_analysis = true;
            }
            Command::Nav(NavCommand::Start) => {
                let r = &mut self.runtime;
                r.nav.chooser_open = false;
                r.nav.start(&r.ctx, &r.map, &self.state.params, self.state.seed, &self.state.nav);
                self.state.tab = Tab::Robot;
                self.state.show_analysis = true;
                self.info("navigation started");
            }
            Command::Nav(NavCommand::Stop) => self.runtime.nav.stop(),
            Command::Nav(NavCommand::KeepObstacles) => {
                let cells: Vec<Cell> = self.runtime.nav.run.as_ref().map(|r| r.reported.clone()).unwrap_or_default();
                if !cells.is_empty() {
                    self.runtime.history.push(&self.runtime.map);
                    for c in &cells {
                        self.runtime.map.set_obstacle(*c, true);
                    }
                    self.map_edited();
                    self.info(format!("{} reported obstacle cells put on the map", cells.len()));
                }
            }
            Command::NavClick(cells) => {
                let r = &mut self.runtime;
                r.nav.click(&cells, &r.map);
            }
        }
    }

    fn start_run(&mut self, step: bool) {
        let r = &mut self.runtime;
        if r.run.running {
            return;
        }
        let mut params = self.state.params.clone();
        params.keep_routes = true;
        let session = if step { r.session.take().filter(|s| s.colony.params() == &params) } else { None };
        if session.is_none() {
            r.run.epochs.clear();
            r.run.outcome = None;
            r.replay = Replay::default();
        }
        r.step_offset = session.as_ref().map_or(0, |s| s.epochs_done);
        r.run.epochs_asked = if step { r.step_offset + 1 } else { params.epochs };
        r.run.error = None;
        r.run.running = true;
        r.replay.follow = true;
        r.replay.playing = false;
        r.run_cancel = Arc::new(AtomicBool::new(false));
        r.run_generation += 1;
        let job = RunJob { map: r.map.clone(), params, seed: self.state.seed, session, step };
        worker::spawn_run(r.ctx.clone(), job, r.tx.clone(), r.run_cancel.clone(), r.run_generation);
        self.runtime.message = None;
    }

    fn start_batch(&mut self, algorithms: Vec<Algorithm>) {
        let r = &mut self.runtime;
        if r.batch.running {
            return;
        }
        let runs = self.state.batch.runs.max(1);
        r.batch = BatchState { running: true, progress: (0, runs * algorithms.len()), ..BatchState::default() };
        r.batch_cancel = Arc::new(AtomicBool::new(false));
        r.batch_generation += 1;
        let job = BatchJob {
            map: r.map.clone(),
            params: self.state.params.clone(),
            algorithms,
            seed: self.state.batch.seed,
            runs,
        };
        worker::spawn_batch(r.ctx.clone(), job, r.tx.clone(), r.batch_cancel.clone(), r.batch_generation);
    }

    /// Takes every message the workers sent.
    fn poll(&mut self) {
        while let Ok(msg) = self.runtime.rx.try_recv() {
            let r = &mut self.runtime;
            match msg {
                Msg::Epoch(g, mut rec, snapshot) if g == r.run_generation => {
                    if let Some(p) = snapshot {
                        r.pheromone = Some(p);
                        r.pheromone_version += 1;
                    }
                    if let Some(prev) = r.run.epochs.last().and_then(|e| e.best_so_far) {
                        rec.best_so_far = Some(rec.best_so_far.map_or(prev, |b| b.min(prev)));
                    }
                    r.run.epochs.push(*rec);
                    if r.replay.follow {
                        r.replay.epoch = r.run.epochs.len() - 1;
                    }
                }
                Msg::RunDone(g, done) if g == r.run_generation => {
                    let done = *done;
                    r.run.running = false;
                    let stepped = done.session.is_some();
                    match done.result {
                        Ok(mut res) => {
                            res.best_epoch += r.step_offset;
                            res.epochs_run += r.step_offset;
                            let keep_prev =
                                stepped && r.run.outcome.as_ref().is_some_and(|o| o.result.cost.cost <= res.cost.cost);
                            match (&mut r.run.outcome, keep_prev) {
                                (Some(prev), true) => {
                                    prev.result.epochs_run = res.epochs_run;
                                    prev.elapsed_ms += done.elapsed_ms;
                                }
                                (prev, _) => {
                                    let elapsed =
                                        if stepped { prev.as_ref().map_or(0.0, |p| p.elapsed_ms) } else { 0.0 };
                                    *prev = Some(Outcome {
                                        result: res,
                                        elapsed_ms: elapsed + done.elapsed_ms,
                                        optimal: done.optimal,
                                    });
                                }
                            }
                        }
                        Err(e) => r.run.error = Some(e.to_string()),
                    }
                    if !done.pheromone.is_empty() {
                        r.pheromone = Some(done.pheromone);
                        r.pheromone_version += 1;
                    }
                    r.run.stepping = stepped;
                    r.session = done.session;
                    r.replay.follow = true;
                    if let Some(n) = r.run.epochs.len().checked_sub(1) {
                        r.replay.epoch = n;
                    }
                }
                Msg::ExpProgress(g, d, t) if g == r.batch_generation => {
                    r.batch.progress = (d, t);
                }
                Msg::ExpDone(g, result) if g == r.batch_generation => {
                    r.batch.running = false;
                    r.batch.cancelled = r.batch_cancel.load(Ordering::Relaxed);
                    match *result {
                        Ok(v) => r.batch.results = v,
                        Err(e) => r.batch.error = Some(e),
                    }
                }
                _ => {}
            }
        }
    }

    /// Keyboard shortcuts and dropped files.
    fn shortcuts(&mut self, ctx: &egui::Context) -> Vec<Command> {
        let mut cmds = Vec::new();
        let shortcut = |m: Modifiers, k: Key| ctx.input_mut(|i| i.consume_shortcut(&KeyboardShortcut::new(m, k)));
        let cs = Modifiers::COMMAND | Modifiers::SHIFT;
        if shortcut(cs, Key::Z) || shortcut(Modifiers::COMMAND, Key::Y) {
            cmds.push(Command::Redo);
        } else if shortcut(Modifiers::COMMAND, Key::Z) {
            cmds.push(Command::Undo);
        }
        if shortcut(cs, Key::S) {
            cmds.push(Command::SaveAsDialog);
        } else if shortcut(Modifiers::COMMAND, Key::S) {
            cmds.push(Command::Save);
        }
        if shortcut(Modifiers::COMMAND, Key::O) {
            cmds.push(Command::OpenDialog);
        }
        if shortcut(Modifiers::COMMAND, Key::N) {
            cmds.push(Command::NewDefault);
        }
        if shortcut(Modifiers::COMMAND, Key::Q) {
            cmds.push(Command::Quit);
        }
        if !ctx.egui_wants_keyboard_input() {
            let pressed = |k: Key| ctx.input(|i| i.key_pressed(k) && i.modifiers.is_none());
            if pressed(Key::F5) {
                cmds.push(Command::Run);
            }
            if pressed(Key::F6) {
                cmds.push(Command::Step);
            }
            if pressed(Key::Escape) {
                cmds.push(Command::Stop);
            }
            if pressed(Key::F) {
                cmds.push(Command::Fit);
            }
            for t in Tool::ALL {
                if pressed(t.key()) {
                    self.state.editor.tool = t;
                }
            }
            let e = &mut self.state.editor;
            if pressed(Key::OpenBracket) {
                e.brush = e.brush.saturating_sub(1).max(1);
            }
            if pressed(Key::CloseBracket) {
                e.brush = (e.brush + 1).min(64);
            }
            let l = &mut self.state.layers;
            for (k, v) in [
                (Key::C, &mut l.cspace),
                (Key::M, &mut l.pheromone),
                (Key::A, &mut l.ants),
                (Key::B, &mut l.best),
                (Key::O, &mut l.optimal),
                (Key::G, &mut l.grid),
            ] {
                if pressed(k) {
                    *v = !*v;
                }
            }
            let n = self.runtime.run.epochs.len();
            let rp = &mut self.runtime.replay;
            if n > 0 && pressed(Key::ArrowLeft) {
                rp.epoch = rp.epoch.saturating_sub(1);
                rp.follow = false;
            }
            if n > 0 && pressed(Key::ArrowRight) {
                rp.epoch = (rp.epoch + 1).min(n - 1);
                rp.follow = rp.epoch + 1 == n;
            }
        }
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw.dropped_files.iter().map(|f| f.path().to_path_buf()).filter(|p| !p.as_os_str().is_empty()).collect()
        });
        // Prefer a file with a map extension; any other still goes to the loader, which names
        // the problem in the status bar.
        let pick = dropped.iter().find(|p| files::is_map_file(p)).or(dropped.first()).cloned();
        if let Some(p) = pick {
            cmds.push(Command::Open(p));
        }
        cmds
    }

    /// Advances the ants' animation.
    fn animate(&mut self, ctx: &egui::Context) {
        let speed = self.state.anim_speed;
        let r = &mut self.runtime;
        if !r.replay.playing {
            return;
        }
        let n = r.run.epochs.len();
        let Some(ep) = r.run.epochs.get(r.replay.epoch) else {
            r.replay.playing = false;
            return;
        };
        let longest = ep.ants.iter().filter_map(|a| a.path.as_ref().map(Vec::len)).max().unwrap_or(0) as f32;
        let dt = ctx.input(|i| i.stable_dt).min(0.1);
        r.replay.t += dt * speed;
        if r.replay.t > longest + speed * 0.4 {
            if r.replay.epoch + 1 < n {
                r.replay.epoch += 1;
                r.replay.t = 0.0;
            } else {
                r.replay.playing = false;
            }
        }
        ctx.request_repaint();
    }

    fn status_bar(&mut self, ui: &mut egui::Ui) {
        if self.runtime.obstacle_count.0 != self.runtime.map_version {
            self.runtime.obstacle_count = (self.runtime.map_version, self.runtime.map.obstacle_count());
        }
        let r = &self.runtime;
        ui.horizontal(|ui| {
            match r.canvas.hover {
                Some(c) => {
                    let what = if r.map.is_obstacle(c) {
                        "obstacle"
                    } else if !r.cspace.is_free(c) {
                        "too close to an obstacle"
                    } else {
                        "free"
                    };
                    let tau = r
                        .pheromone
                        .as_ref()
                        .filter(|p| p.len() == r.map.len())
                        .map(|p| format!(", τ = {:.4}", p[r.map.index(c)]))
                        .unwrap_or_default();
                    ui.monospace(format!("cell ({}, {}): {what}{tau}", c.0, c.1));
                }
                None => {
                    ui.monospace("cell —");
                }
            }
            ui.separator();
            ui.label(format!(
                "{} · {} × {} · {} obstacles · radius {}",
                r.map.name(),
                r.map.width(),
                r.map.height(),
                r.obstacle_count.1,
                r.map.robot_radius()
            ));
            if self.state.dirty {
                ui.label("· modified");
            }
            ui.separator();
            if let Some((m, is_err)) = &r.message {
                if *is_err {
                    ui.colored_label(ui.visuals().error_fg_color, m);
                } else {
                    ui.label(m);
                }
            }
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                ui.weak(format!("frame {:.1} ms · every {:.0} ms", r.frame_ms, r.interval_ms))
                    .on_hover_text("Time the app spent building this frame, and the smoothed interval between frames");
            });
        });
    }

    fn confirm_dialog(&mut self, ctx: &egui::Context) -> Option<Command> {
        let pending = self.runtime.confirm.clone()?;
        let mut out = None;
        let mut close = false;
        egui::Modal::new(egui::Id::unique("confirm_discard")).show(ctx, |ui| {
            ui.heading("Unsaved changes");
            ui.label("The map has changes that are not saved to a file.");
            ui.add_space(8.0);
            ui.horizontal(|ui| {
                if ui.button("Save first").clicked() {
                    self.apply_confirmed(Command::Save);
                    if !self.state.dirty {
                        out = Some(pending.clone());
                    }
                    close = true;
                }
                if ui.button("Discard changes").clicked() {
                    self.state.dirty = false;
                    out = Some(pending.clone());
                    close = true;
                }
                if ui.button("Cancel").clicked() {
                    close = true;
                }
            });
        });
        if close {
            self.runtime.confirm = None;
        }
        out
    }
}

impl eframe::App for App {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let t0 = Instant::now();
        let ctx = ui.ctx().clone();
        self.poll();
        let mut cmds: Vec<Command> = Vec::new();
        if let Some(p) = self.runtime.autorun.take() {
            cmds.push(Command::Preset(p));
            cmds.push(Command::Run);
        }
        if ctx.input(|i| i.viewport().close_requested()) && self.state.dirty && !self.runtime.allow_close {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.runtime.confirm = Some(Command::Quit);
        }
        if self.runtime.confirm.is_none() {
            cmds.extend(self.shortcuts(&ctx));
        }
        self.runtime.nav.poll();
        if std::mem::take(&mut self.runtime.autonav) {
            cmds.push(Command::Nav(NavCommand::Start));
        }
        self.animate(&ctx);
        if self.runtime.stroking && !self.runtime.canvas.stroking() {
            self.runtime.stroking = false;
        }
        if !self.runtime.stroking {
            self.refresh_cspace();
        }

        egui::Panel::top("menu").show(ui, |ui| {
            let s = &mut self.state;
            let r = &mut self.runtime;
            cmds.extend(r.files.menu(
                ui,
                &s.recent,
                &mut s.layers,
                (&mut s.show_run_panel, &mut s.show_analysis),
                r.history.can_undo(),
                r.history.can_redo(),
            ));
        });
        egui::Panel::top("toolbar").show(ui, |ui| {
            let s = &mut self.state;
            let r = &mut self.runtime;
            ui.add_space(2.0);
            cmds.extend(r.files.location(ui, &mut r.path_text, s.dirty));
            cmds.extend(r.editor.ui(ui, &mut s.editor, &r.history, r.map.robot_radius()));
            ui.horizontal_wrapped(|ui| {
                ui.label("Show:");
                FilesPanel::layer_toggles(ui, &mut s.layers);
                if ui.button("Fit").on_hover_text("Fit the map to the window (F)").clicked() {
                    cmds.push(Command::Fit);
                }
                ui.separator();
                let busy = r.nav.active();
                if ui
                    .add_enabled(!busy, egui::Button::new("Navigate…"))
                    .on_hover_text("Mode II: connect to a robot (simulated, serial, Bluetooth LE) and drive the route")
                    .clicked()
                {
                    cmds.push(Command::Nav(NavCommand::Open));
                }
                if busy && ui.button("Stop robot").on_hover_text("Tell the robot to halt").clicked() {
                    cmds.push(Command::Nav(NavCommand::Stop));
                }
            });
            ui.add_space(2.0);
        });
        egui::Panel::bottom("status").show(ui, |ui| self.status_bar(ui));
        if self.state.show_run_panel {
            egui::Panel::left("run_panel").resizable(true).default_size(330.0).show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    let s = &mut self.state;
                    let r = &mut self.runtime;
                    cmds.extend(r.run_panel.ui(
                        ui,
                        &mut s.params,
                        &mut s.seed,
                        &r.run,
                        &mut r.replay,
                        &mut s.anim_speed,
                    ));
                });
            });
        }
        if self.state.show_analysis {
            egui::Panel::right("analysis").resizable(true).default_size(430.0).show(ui, |ui| {
                let s = &mut self.state;
                let r = &mut self.runtime;
                ui.horizontal(|ui| {
                    ui.selectable_value(&mut s.tab, Tab::Convergence, "Convergence");
                    ui.selectable_value(&mut s.tab, Tab::Fuzzy, "Fuzzy cost");
                    ui.selectable_value(&mut s.tab, Tab::Experiments, "Experiments");
                    ui.selectable_value(&mut s.tab, Tab::Robot, "Robot");
                });
                ui.separator();
                match s.tab {
                    Tab::Convergence => r.convergence.ui(ui, &r.run.epochs, r.replay.epoch),
                    Tab::Fuzzy => {
                        let route = r.run.outcome.as_ref().map(|o| {
                            let (a, b) = (o.result.start, o.result.target);
                            let d0 = crate::fuzzy::straight_line(a, b).max(1.0);
                            (o.result.cost.effort / d0, o.result.cost.length / d0)
                        });
                        r.fuzzy.ui(ui, &mut s.params.k, route);
                    }
                    Tab::Experiments => {
                        egui::ScrollArea::vertical().show(ui, |ui| {
                            cmds.extend(r.experiments.ui(ui, &mut s.batch, &r.batch, s.params.algorithm));
                        });
                    }
                    Tab::Robot => cmds.extend(r.nav.ui(ui).map(Command::Nav)),
                }
            });
        }
        egui::CentralPanel::default().frame(egui::Frame::NONE).show(ui, |ui| {
            let r = &mut self.runtime;
            let s = &self.state;
            let scene = Scene {
                map: &r.map,
                cspace: &r.cspace,
                texture_version: r.texture_version,
                damage: r.damage.take(),
                pheromone: r.pheromone.as_deref().map(|p| (p, r.pheromone_version)),
                layers: &s.layers,
                epoch: r.run.epochs.get(r.replay.epoch),
                anim_steps: r.replay.playing.then_some(r.replay.t),
                best: r.run.outcome.as_ref().map(|o| o.result.path.as_slice()),
                optimal: r.run.outcome.as_ref().and_then(|o| o.optimal.as_ref()).map(|o| o.path.as_slice()),
                tool: s.editor.tool,
                brush: s.editor.brush,
                nav: Some(NavOverlay {
                    cell_cm: r.map.cell_size_cm(),
                    robot_radius: r.map.robot_radius(),
                    run: r.nav.run.as_ref(),
                    hidden: &r.nav.hidden,
                }),
                nav_clicks: r.nav.wants_clicks(),
            };
            cmds.extend(r.canvas.ui(ui, &scene));
        });
        cmds.extend(self.runtime.nav.chooser(&ctx, &mut self.state.nav).map(Command::Nav));
        cmds.extend(self.confirm_dialog(&ctx));

        for c in cmds {
            self.apply(c);
        }
        if self.runtime.run.running || self.runtime.batch.running || self.runtime.nav.active() {
            // Workers repaint on every message; this keeps the spinner turning in between.
            ctx.request_repaint_after(std::time::Duration::from_millis(50));
        }
        let r = &mut self.runtime;
        let now = Instant::now();
        r.frame_ms = (now - t0).as_secs_f32() * 1e3;
        let interval = r.last_frame.map(|l| (t0 - l).as_secs_f32() * 1e3);
        if let Some(i) = interval {
            r.interval_ms = if r.interval_ms == 0.0 { i } else { r.interval_ms * 0.9 + i * 0.1 };
        }
        r.last_frame = Some(t0);
        if let Some(log) = &mut r.frame_log {
            let what = if r.stroking { "painting" } else { "idle" };
            log.record(r.frame_ms, interval, what);
            ctx.request_repaint();
        }
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        self.state.map_text = native::to_string(&self.runtime.map);
        eframe::set_value(storage, eframe::APP_KEY, &self.state);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_map_parses() {
        let m = native::parse(DEFAULT_MAP, Path::new("assets/default_map.json")).unwrap();
        assert_eq!((m.width(), m.height()), (50, 50));
        assert!(m.obstacle_count() > 0);
    }

    #[test]
    fn persisted_state_round_trips_and_tolerates_missing_fields() {
        let s = Persisted::default();
        let text = serde_json::to_string(&s).unwrap();
        let back: Persisted = serde_json::from_str(&text).unwrap();
        assert_eq!(back.seed, s.seed);
        let partial: Persisted = serde_json::from_str(r#"{"seed": 9}"#).unwrap();
        assert_eq!(partial.seed, 9);
        assert!(partial.show_run_panel);
    }
}
