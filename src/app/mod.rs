//! The ACO Test Center window (the paper's Mode I): map editor, run panel, live ants, plots and
//! experiments, on eframe/egui.
//!
//! [`App`] keeps what persists between sessions ([`Persisted`]) apart from what lives only while
//! the window is open ([`Runtime`]). That is split by responsibility: the map [`Document`] (map,
//! C-space, undo/redo, unsaved changes, saving), the [`PlanningSession`] (run, stop, step, replay,
//! animation), the [`ReferenceSession`] (the exact Pareto front and best cost of the current task,
//! kept up to date on a worker thread), the [`BatchSession`] (comparisons of colonies and experiment batches), the
//! [`NavSession`] (Mode II: the navigation on a worker thread and what it reported) with its [`NavPanel`] (the
//! chooser and the Robot tab), the [`Canvas`] and the [`StatusBar`]. Panels draw themselves and return a
//! [`Command`]; keyboard input ([`input`]) and start-up hooks ([`startup`]) produce the same
//! commands, which the app routes to those parts after layout.

mod batch;
mod canvas;
mod commands;
mod document;
mod editor;
mod experiments;
mod files;
mod fuzzy_panel;
pub mod input;
mod layout;
mod legend;
mod nav_session;
mod navigate;
mod palette;
mod persisted;
mod planning;
mod plots;
mod reference;
mod run_panel;
pub mod startup;
mod status;
pub mod tune;
mod worker;

use std::path::Path;

pub use batch::BatchSession;
pub use canvas::{Canvas, Layers};
pub use commands::{BatchCommand, Command, EditCommand, FileCommand, Layer, PlanCommand, Tool, ViewCommand};
pub use document::Document;
pub use editor::{EditorSettings, History};
pub use experiments::{BatchSettings, BatchState};
pub use nav_session::{LinkKind, NavRun, NavSession, NavSettings};
pub use navigate::{NavCommand, NavPanel};
pub use persisted::{Persisted, Tab};
pub use planning::PlanningSession;
pub use reference::{Reference, ReferenceSession, Status as ReferenceStatus, TaskKey};
pub use run_panel::{Replay, RunOutcome, RunState};
pub use status::StatusBar;

use crate::map::GridMap;
use crate::map::formats::native;
use files::Picture;
use layout::Panels;

/// The default map, embedded: the cluttered 50 × 50 map of the paper's Fig. 1.
pub const DEFAULT_MAP: &str = include_str!("../../assets/default_map.json");

/// The window title.
pub const TITLE: &str = "ACO Test Center";

/// The default map, parsed.
pub fn default_map() -> GridMap {
    native::parse(DEFAULT_MAP, Path::new("assets/default_map.json"))
        .unwrap_or_else(|_| GridMap::new(50, 50).expect("50 × 50 is a supported map size"))
}

/// What lives only while the window is open.
pub struct Runtime {
    ctx: egui::Context,
    doc: Document,
    planning: PlanningSession,
    reference: ReferenceSession,
    batch: BatchSession,
    nav: NavSession,
    nav_panel: NavPanel,
    tune: tune::TunePanel,
    canvas: Canvas,
    panels: Panels,
    status: StatusBar,
    /// File → Export animation, while it encodes.
    export: files::AnimationExport,
    /// The location bar's text.
    path_text: String,
    /// A command waiting for the unsaved-changes dialog.
    confirm: Option<Command>,
    allow_close: bool,
    /// Commands replayed at the first frame (start-up hooks).
    startup: Vec<Command>,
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
    /// The app, restoring the last session when eframe has stored one, with the start-up hooks of
    /// the environment ([`startup`]) to replay at the first frame.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let state: Persisted = cc.storage.and_then(|s| eframe::get_value(s, eframe::APP_KEY)).unwrap_or_default();
        Self::with_state(cc.egui_ctx.clone(), state, startup::from_env())
    }

    /// The app with a given state and start-up commands (for tests: no storage, no environment).
    pub fn with_state(ctx: egui::Context, mut state: Persisted, startup: Vec<Command>) -> Self {
        let mut status = StatusBar::default();
        let map = if state.map_text.trim().is_empty() {
            default_map()
        } else {
            match native::parse(&state.map_text, Path::new("the saved session")) {
                Ok(m) => m,
                Err(e) => {
                    status.error(format!("could not restore the last map: {e}"));
                    state.map_path = None;
                    default_map()
                }
            }
        };
        let path_text = state.map_path.as_ref().map(|p| p.display().to_string()).unwrap_or_default();
        let doc = Document::new(map, state.map_path.clone(), state.dirty);
        let runtime = Runtime {
            ctx,
            doc,
            planning: PlanningSession::default(),
            reference: ReferenceSession::default(),
            batch: BatchSession::default(),
            nav: NavSession::default(),
            nav_panel: NavPanel::default(),
            tune: tune::TunePanel::default(),
            canvas: Canvas::default(),
            panels: Panels::default(),
            status,
            export: files::AnimationExport::default(),
            path_text,
            confirm: None,
            allow_close: false,
            startup,
        };
        Self { state, runtime }
    }

    /// The persisted state.
    pub fn state(&self) -> &Persisted {
        &self.state
    }

    /// The persisted state, to change settings (tests, scripting).
    pub fn state_mut(&mut self) -> &mut Persisted {
        &mut self.state
    }

    /// The map document.
    pub fn document(&self) -> &Document {
        &self.runtime.doc
    }

    /// The planning session.
    pub fn planning(&self) -> &PlanningSession {
        &self.runtime.planning
    }

    /// The best-cost reference of the current task (the exact Pareto front).
    pub fn best_cost(&self) -> &ReferenceSession {
        &self.runtime.reference
    }

    /// The task the window is on: the map's version and the Run panel's k.
    pub fn task(&self) -> TaskKey {
        TaskKey { map_version: self.runtime.doc.version(), k: self.state.params.k }
    }

    /// The batch session.
    pub fn batch(&self) -> &BatchSession {
        &self.runtime.batch
    }

    /// The robot link and navigation.
    pub fn robot(&self) -> &NavSession {
        &self.runtime.nav
    }

    /// The Tune window.
    pub fn tune(&self) -> &tune::TunePanel {
        &self.runtime.tune
    }

    /// The Tune window, to change its settings (tests, scripting).
    pub fn tune_mut(&mut self) -> &mut tune::TunePanel {
        &mut self.runtime.tune
    }

    /// The canvas (as of the last frame).
    pub fn canvas(&self) -> &Canvas {
        &self.runtime.canvas
    }

    /// The status bar.
    pub fn status(&self) -> &StatusBar {
        &self.runtime.status
    }

    /// A map replaced the old one (open, new): results cleared, view refitted.
    fn map_replaced(&mut self) {
        let r = &mut self.runtime;
        let path = r.doc.path().map(Path::to_path_buf);
        r.path_text = path.as_ref().map(|p| p.display().to_string()).unwrap_or_default();
        if let Some(p) = &path {
            files::remember(&mut self.state.recent, p);
        }
        self.state.map_path = path;
        r.planning.clear();
        r.canvas.request_fit();
    }

    fn picture(&self) -> Picture<'_> {
        let r = &self.runtime;
        let outcome = r.planning.outcome();
        Picture {
            map: r.doc.map(),
            cspace: r.doc.cspace(),
            layers: &self.state.layers,
            pheromone: r.planning.pheromone(),
            epoch: r.planning.shown_epoch(),
            best: outcome.map(|o| o.result.path.as_slice()),
            optimal: outcome.and_then(|o| o.optimal.as_ref()).map(|o| o.path.as_slice()),
            best_cost: r.reference.current().map(|b| b.cost.path.as_slice()),
        }
    }

    /// Applies a command (the panels', the keyboard's, a start-up hook's, or a test's); one that
    /// would discard unsaved changes waits for the user's answer first.
    pub fn apply(&mut self, cmd: Command) {
        if cmd.discards_map() && self.runtime.doc.is_dirty() && self.runtime.confirm.is_none() {
            self.runtime.confirm = Some(cmd);
            return;
        }
        self.apply_confirmed(cmd);
    }

    fn apply_confirmed(&mut self, cmd: Command) {
        match cmd {
            Command::Edit(c) => self.edit(c),
            Command::File(c) => self.file(c),
            Command::Plan(c) => self.plan(c),
            Command::Batch(c) => self.batch_command(c),
            Command::Nav(c) => self.nav(c),
            Command::View(c) => self.view(c),
        }
    }

    fn edit(&mut self, cmd: EditCommand) {
        let r = &mut self.runtime;
        let (version, size) = (r.doc.version(), (r.doc.map().width(), r.doc.map().height()));
        let outcome = r.doc.edit(cmd);
        r.status.show(outcome);
        if r.doc.version() != version {
            // The stepped colony belongs to the old map.
            r.planning.forget_steps();
        }
        if (r.doc.map().width(), r.doc.map().height()) != size {
            r.canvas.request_fit();
        }
    }

    fn file(&mut self, cmd: FileCommand) {
        let r = &mut self.runtime;
        match cmd {
            FileCommand::New(w, h) => match GridMap::new(w, h) {
                Ok(m) => {
                    r.doc.replace(m, None);
                    r.status.info(format!("new {w} × {h} map"));
                    self.map_replaced();
                }
                Err(e) => r.status.error(e.to_string()),
            },
            FileCommand::NewDefault => {
                let (w, h) = (self.state.editor.new_w, self.state.editor.new_h);
                self.file(FileCommand::New(w, h));
            }
            FileCommand::Open(path) => match r.doc.open(&path) {
                Ok(note) => {
                    r.status.info(note);
                    self.map_replaced();
                }
                Err(e) => r.status.error(e),
            },
            FileCommand::OpenDialog => {
                if let Some(p) = files::pick_open() {
                    self.file(FileCommand::Open(p));
                }
            }
            FileCommand::OpenDefault => {
                r.doc.replace(default_map(), None);
                r.status.info("opened the default map");
                self.map_replaced();
            }
            FileCommand::Save => match r.doc.path().map(Path::to_path_buf) {
                Some(p) => self.file(FileCommand::SaveAs(p)),
                None => self.file(FileCommand::SaveAsDialog),
            },
            FileCommand::SaveAs(path) => match r.doc.save_as(&path) {
                Ok(note) => {
                    r.status.info(note);
                    r.path_text = path.display().to_string();
                    files::remember(&mut self.state.recent, &path);
                    self.state.map_path = Some(path);
                }
                Err(e) => r.status.error(e),
            },
            FileCommand::SaveAsDialog => {
                let name = format!("{}.json", r.doc.map().name());
                if let Some(p) = files::pick_save("Save map", &name, "Maps (.json, .map)", &["json", "map"]) {
                    self.file(FileCommand::SaveAs(p));
                }
            }
            FileCommand::ExportPngDialog => {
                let name = format!("{}.png", r.doc.map().name());
                if let Some(p) = files::pick_save("Export PNG", &name, "PNG image", &["png"]) {
                    self.file(FileCommand::ExportPng(p));
                }
            }
            FileCommand::ExportPng(path) => {
                r.doc.refresh_cspace();
                let out = files::export_png(&self.picture(), &path);
                let status = &mut self.runtime.status;
                match out {
                    Ok(()) => status.info(format!("exported {}", path.display())),
                    Err(e) => status.error(format!("cannot export: {e}")),
                }
            }
            FileCommand::ExportAnimationDialog => {
                let name = format!("{}.gif", r.doc.map().name());
                if let Some(p) = files::pick_save("Export animation", &name, "Animated GIF", &["gif"]) {
                    self.file(FileCommand::ExportAnimation(p));
                }
            }
            FileCommand::ExportAnimation(path) => match r.planning.animation() {
                _ if r.export.busy() => r.status.error("an animation is being exported; wait for it"),
                Some(rec) => {
                    r.status.info(format!("exporting {} ({} frames)…", path.display(), rec.frame_count()));
                    r.export.start(&r.ctx, rec.clone(), path);
                }
                None => r.status.error("nothing to export: run the colony first"),
            },
            FileCommand::LoadParams(path) => match crate::params_file::ParamsFile::load(&path) {
                Ok(f) => {
                    self.state.params = f.params;
                    r.planning.forget_steps();
                    r.status.info(format!("parameters loaded from {}", path.display()));
                }
                Err(e) => r.status.error(e.to_string()),
            },
            FileCommand::LoadParamsDialog => {
                if let Some(p) = files::pick_params() {
                    self.file(FileCommand::LoadParams(p));
                }
            }
            FileCommand::SaveParams(path) => {
                let file = crate::params_file::ParamsFile::new(self.state.params.clone(), None);
                match file.save(&path) {
                    Ok(()) => r.status.info(format!("parameters saved to {}", path.display())),
                    Err(e) => r.status.error(e.to_string()),
                }
            }
            FileCommand::SaveParamsDialog => {
                if let Some(p) =
                    files::pick_save("Save parameters", "params.json", "Parameter files (.json)", &["json"])
                {
                    self.file(FileCommand::SaveParams(p));
                }
            }
            FileCommand::Tune => r.tune.open = true,
            FileCommand::Quit => {
                r.allow_close = true;
                r.ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
    }

    fn plan(&mut self, cmd: PlanCommand) {
        let (s, r) = (&mut self.state, &mut self.runtime);
        match cmd {
            PlanCommand::Preset(p) => {
                s.params = p.params();
                r.planning.forget_steps();
                r.status.info(format!("preset {} loaded", run_panel::preset_label(p)));
            }
            PlanCommand::Recommended => {
                let algorithm = s.params.algorithm;
                s.params = crate::aco::Params::recommended(algorithm);
                r.planning.forget_steps();
                r.status.info(format!("recommended settings of {} loaded", algorithm.label()));
            }
            PlanCommand::Pure(pure) => {
                let p = &s.params;
                let base = if pure {
                    crate::aco::Params::pure(p.algorithm)
                } else {
                    crate::aco::Params::recommended(p.algorithm)
                };
                // The task's figures stay: the fuzzy cost's k and the clearance weight.
                s.params = crate::aco::Params { k: p.k, clearance: p.clearance, ..base };
                r.planning.forget_steps();
                r.status.info(format!("{} loaded", s.params.label()));
            }
            PlanCommand::Run | PlanCommand::Step => {
                if !r.planning.is_running() {
                    r.status.clear();
                }
                let map = (r.doc.map(), r.doc.version());
                r.planning.start(&r.ctx, map, &s.params, s.seed, cmd == PlanCommand::Step);
            }
            PlanCommand::Stop => {
                if r.planning.stop() {
                    r.status.info("stopping…");
                }
            }
            PlanCommand::ResetSteps => {
                r.planning.forget_steps();
                r.status.info("stepped colony reset");
            }
            PlanCommand::Play => r.planning.play(),
            PlanCommand::ReplayPrev => r.planning.replay_prev(),
            PlanCommand::ReplayNext => r.planning.replay_next(),
        }
    }

    fn batch_command(&mut self, cmd: BatchCommand) {
        let (s, r) = (&mut self.state, &mut self.runtime);
        match cmd {
            BatchCommand::Runs(n) => s.batch.runs = n.max(1),
            BatchCommand::Run(algorithms) => r.batch.start(&r.ctx, r.doc.map(), &s.params, &s.batch, algorithms),
            BatchCommand::Algorithms(mut algorithms) => {
                algorithms.sort_by_key(|a| crate::aco::Algorithm::ALL.iter().position(|b| b == a));
                algorithms.dedup();
                s.batch.algorithms = algorithms;
            }
            BatchCommand::Compare => r.batch.start_compare(&r.ctx, r.doc.map(), &s.params, &s.batch),
            BatchCommand::Ablation => r.batch.start_ablation(&r.ctx, r.doc.map(), &s.params, &s.batch),
            BatchCommand::Cancel => r.batch.cancel(),
            BatchCommand::ExportDialog { json } => {
                let (name, filter, ext) =
                    if json { ("experiment.json", "JSON", "json") } else { ("experiment.csv", "CSV", "csv") };
                if let Some(p) = files::pick_save("Export results", name, filter, &[ext]) {
                    self.batch_command(BatchCommand::Export(p));
                }
            }
            BatchCommand::Export(path) => match r.batch.export(&path) {
                Ok(()) => r.status.info(format!("exported {}", path.display())),
                Err(e) => r.status.error(format!("cannot export: {e}")),
            },
        }
    }

    fn nav(&mut self, cmd: NavCommand) {
        let (s, r) = (&mut self.state, &mut self.runtime);
        match cmd {
            NavCommand::Open => {
                r.nav.list_ports_once(&r.ctx);
                r.nav_panel.open();
                s.tab = Tab::Robot;
                s.show_analysis = true;
            }
            NavCommand::Start => {
                r.nav_panel.close();
                r.nav.start(&r.ctx, r.doc.map(), &s.params, s.seed, &s.nav);
                s.tab = Tab::Robot;
                s.show_analysis = true;
                r.status.info("navigation started");
            }
            NavCommand::Stop => r.nav.stop(),
            NavCommand::KeepObstacles => {
                let cells = r.nav.reported().to_vec();
                self.edit(EditCommand::AddObstacles(cells));
            }
            NavCommand::Click(cells) => {
                r.nav.click(&cells, r.doc.map(), r.nav_panel.is_open());
            }
            NavCommand::Simulate { time_scale } => s.nav.simulate(time_scale),
            NavCommand::ParticleFilter(on) => s.nav.particle_filter = on,
            NavCommand::HideOnShortestRoute => r.nav.hide_on_shortest_route(r.doc.map()),
            NavCommand::RefreshPorts => r.nav.refresh_ports(&r.ctx),
            NavCommand::ScanBle => r.nav.scan_ble(&r.ctx),
            NavCommand::ClearHidden => r.nav.clear_hidden(),
        }
    }

    fn view(&mut self, cmd: ViewCommand) {
        let s = &mut self.state;
        match cmd {
            ViewCommand::Fit => self.runtime.canvas.request_fit(),
            ViewCommand::Tab(t) => {
                s.tab = t;
                s.show_analysis = true;
            }
            ViewCommand::SetLayer(l, on) => *s.layers.switch(l) = on,
            ViewCommand::ToggleLayer(l) => {
                let v = s.layers.switch(l);
                *v = !*v;
            }
            ViewCommand::Tool(t) => s.editor.tool = t,
            ViewCommand::Brush(d) => s.editor.brush = (s.editor.brush as i64 + i64::from(d)).clamp(1, 64) as usize,
            ViewCommand::FrameLog { continuous } => self.runtime.status.log_frames(continuous),
        }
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
