//! One frame of the window: poll the workers, lay the panels out, collect their commands, apply
//! them, and ask for the next frame only when something is moving.

use std::time::{Duration, Instant};

use super::canvas::{BestCostView, Scene};
use super::commands::{Command, FileCommand, ViewCommand};
use super::editor::EditorPanel;
use super::experiments::ExperimentsPanel;
use super::files::{self, FilesPanel};
use super::fuzzy_panel::{FrontView, FuzzyPanel};
use super::navigate::{ChooserState, NavCommand, NavOverlay};
use super::plots::ConvergencePanel;
use super::run_panel::{RunPanel, RunPanelState};
use super::status::{Confirm, StatusView, confirm_dialog};
use super::{App, Tab, input};
use crate::map::formats::native;

/// The panels that keep no state of their own beyond their caches.
#[derive(Default)]
pub struct Panels {
    editor: EditorPanel,
    run: RunPanel,
    files: FilesPanel,
    convergence: ConvergencePanel,
    fuzzy: FuzzyPanel,
    experiments: ExperimentsPanel,
}

impl App {
    /// The unsaved-changes dialog, when a command waits for it; the command to go on with.
    fn confirm(&mut self, ctx: &egui::Context) -> Option<Command> {
        self.runtime.confirm.as_ref()?;
        let answer = confirm_dialog(ctx)?;
        let pending = self.runtime.confirm.take()?;
        match answer {
            Confirm::SaveFirst => {
                self.apply_confirmed(FileCommand::Save.into());
                (!self.runtime.doc.is_dirty()).then_some(pending)
            }
            Confirm::Discard => {
                self.runtime.doc.discard_changes();
                Some(pending)
            }
            Confirm::Cancel => None,
        }
    }

    fn toolbar(&mut self, ui: &mut egui::Ui, cmds: &mut Vec<Command>) {
        let s = &mut self.state;
        let r = &mut self.runtime;
        ui.add_space(2.0);
        cmds.extend(r.panels.files.location(ui, &mut r.path_text, r.doc.is_dirty()));
        let (radius, moves) = (r.doc.map().robot_radius(), r.doc.map().moves());
        cmds.extend(r.panels.editor.ui(ui, &mut s.editor, r.doc.history(), radius, moves));
        ui.horizontal_wrapped(|ui| {
            ui.label("Show:");
            FilesPanel::layer_toggles(ui, &mut s.layers);
            if ui.button("Fit").on_hover_text("Fit the map to the window (F)").clicked() {
                cmds.push(ViewCommand::Fit.into());
            }
            ui.separator();
            let busy = r.nav.active();
            if ui
                .add_enabled(!busy, egui::Button::new("Navigate…"))
                .on_hover_text("Mode II: connect to a robot (simulated, serial, Bluetooth LE) and drive the route")
                .clicked()
            {
                cmds.push(NavCommand::Open.into());
            }
            if busy && ui.button("Halt robot").on_hover_text("Tell the robot to halt and end the navigation").clicked()
            {
                cmds.push(NavCommand::Stop.into());
            }
        });
        ui.add_space(2.0);
    }

    fn analysis(&mut self, ui: &mut egui::Ui, cmds: &mut Vec<Command>) {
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
            Tab::Convergence => {
                r.panels.convergence.ui(ui, &r.planning.run().epochs, r.planning.replay().epoch);
            }
            Tab::Fuzzy => {
                let outcome = r.planning.outcome();
                let route = outcome.map(|o| {
                    let (a, b) = (o.result.start, o.result.target);
                    let d0 = crate::fuzzy::straight_line(a, b).max(1.0);
                    (o.result.cost.effort / d0, o.result.cost.length / d0)
                });
                // The colony's points belong on this front only when the run was on this map.
                let version = r.doc.version();
                let same_map = r.planning.task().is_some_and(|t| t.map_version == version);
                let front = FrontView {
                    status: r.reference.status(),
                    epochs: if same_map { &r.planning.run().epochs } else { &[] },
                    run: r.planning.generation(),
                    other_map: !same_map && !r.planning.run().epochs.is_empty(),
                    shown: r.planning.replay().epoch,
                    run_best: outcome.filter(|_| same_map).map(|o| [o.result.cost.length, o.result.cost.effort]),
                };
                r.panels.fuzzy.ui(ui, &mut s.params.k, route, &front);
            }
            Tab::Experiments => {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    cmds.extend(r.panels.experiments.ui(ui, &mut s.batch, r.batch.state()));
                });
            }
            Tab::Robot => cmds.extend(r.nav_panel.ui(ui, &r.nav).map(Command::Nav)),
        }
    }

    fn central(&mut self, ui: &mut egui::Ui, cmds: &mut Vec<Command>) {
        let r = &mut self.runtime;
        let s = &self.state;
        let damage = r.doc.take_damage();
        let (doc, planning) = (&r.doc, &r.planning);
        let outcome = planning.outcome();
        let scene = Scene {
            map: doc.map(),
            cspace: doc.cspace(),
            texture_version: doc.texture_version(),
            damage,
            pheromone: planning.pheromone().map(|p| (p, planning.pheromone_version())),
            layers: &s.layers,
            epoch: planning.shown_epoch(),
            anim_steps: planning.replay().playing.then_some(planning.replay().t),
            best: outcome.map(|o| o.result.path.as_slice()),
            optimal: outcome.and_then(|o| o.optimal.as_ref()).map(|o| o.path.as_slice()),
            best_cost: BestCostView::from(r.reference.status()),
            tool: s.editor.tool,
            brush: s.editor.brush,
            nav: Some(NavOverlay {
                cell_cm: doc.map().cell_size_cm(),
                robot_radius: doc.map().robot_radius(),
                run: r.nav.run(),
                hidden: r.nav.hidden(),
            }),
            nav_clicks: r.nav.wants_clicks(r.nav_panel.is_open()),
        };
        cmds.extend(r.canvas.ui(ui, &scene));
    }
}

impl eframe::App for App {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let t0 = Instant::now();
        let ctx = ui.ctx().clone();
        let r = &mut self.runtime;
        r.planning.poll();
        r.reference.poll();
        r.batch.poll();
        r.tune.poll();
        match r.export.poll() {
            Some(Ok(note)) => r.status.info(note),
            Some(Err(e)) => r.status.error(e),
            None => {}
        }
        let mut cmds: Vec<Command> = std::mem::take(&mut r.startup);
        if ctx.input(|i| i.viewport().close_requested()) && r.doc.is_dirty() && !r.allow_close {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            r.confirm = Some(FileCommand::Quit.into());
        }
        if r.confirm.is_none() {
            cmds.extend(input::read(&ctx));
        }
        r.nav.poll();
        let dt = ctx.input(|i| i.stable_dt);
        let animating = r.planning.animate(dt, self.state.anim_speed);
        r.doc.settle(r.canvas.stroking());

        egui::Panel::top("menu").show(ui, |ui| {
            let (s, r) = (&mut self.state, &mut self.runtime);
            let h = r.doc.history();
            let panels = (&mut s.show_run_panel, &mut s.show_analysis);
            let can = files::MenuState {
                undo: h.can_undo(),
                redo: h.can_redo(),
                export_animation: r.planning.animation().is_some() && !r.export.busy(),
            };
            cmds.extend(r.panels.files.menu(ui, &s.recent, &mut s.layers, panels, can));
        });
        egui::Panel::top("toolbar").show(ui, |ui| self.toolbar(ui, &mut cmds));
        egui::Panel::bottom("status").show(ui, |ui| {
            let r = &mut self.runtime;
            let view = StatusView { hover: r.canvas.hover, pheromone: r.planning.pheromone() };
            r.status.ui(ui, &mut r.doc, &view);
        });
        if self.state.show_run_panel {
            egui::Panel::left("run_panel").resizable(true).default_size(330.0).show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    let (s, r) = (&mut self.state, &mut self.runtime);
                    // The run's reference when there is a run, else the current task's.
                    let best = match (r.planning.task(), r.planning.outcome()) {
                        (Some(t), Some(_)) => r.reference.status_for(t),
                        _ => r.reference.status(),
                    };
                    let (run, replay) = r.planning.panel_parts();
                    let speed = &mut s.anim_speed;
                    let st = RunPanelState { params: &mut s.params, seed: &mut s.seed, run, best, replay, speed };
                    cmds.extend(r.panels.run.ui(ui, st));
                });
            });
        }
        if self.state.show_analysis {
            egui::Panel::right("analysis")
                .resizable(true)
                .default_size(430.0)
                .show(ui, |ui| self.analysis(ui, &mut cmds));
        }
        egui::CentralPanel::default().frame(egui::Frame::NONE).show(ui, |ui| self.central(ui, &mut cmds));
        let (r, settings) = (&mut self.runtime, &mut self.state.nav);
        cmds.extend(r.nav_panel.chooser(&ctx, ChooserState { settings, nav: &r.nav }).map(Command::Nav));
        if self.runtime.tune.open
            && let Some(super::tune::TuneAction::Apply(p)) = self.runtime.tune.window(&ctx, self.runtime.doc.map())
        {
            self.state.params = p;
            self.runtime.planning.forget_steps();
            self.runtime.status.info("the tuned parameters are in the Run panel");
        }
        cmds.extend(self.confirm(&ctx));

        for c in cmds {
            self.apply(c);
        }
        let r = &mut self.runtime;
        // The best-cost reference follows the map and k the frame's commands left.
        let task = super::TaskKey { map_version: r.doc.version(), k: self.state.params.k };
        let hold = r.canvas.stroking() || !r.doc.cspace_is_current();
        let searching = r.reference.sync(&ctx, r.doc.map(), task, hold);
        if animating {
            ctx.request_repaint();
        } else if r.planning.is_running() || r.batch.is_running() || r.nav.active() || r.tune.is_running() || searching
        {
            // Workers repaint on every message; this keeps the spinner turning in between.
            ctx.request_repaint_after(Duration::from_millis(50));
        }
        let what = if r.canvas.stroking() {
            "painting"
        } else if animating {
            "animating"
        } else if r.planning.is_running() {
            "running"
        } else {
            "idle"
        };
        r.status.frame_done(t0, what);
        if r.status.redraws_continuously() {
            ctx.request_repaint();
        }
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        let doc = &self.runtime.doc;
        self.state.map_text = native::to_string(doc.map());
        self.state.map_path = doc.path().map(std::path::Path::to_path_buf);
        self.state.dirty = doc.is_dirty();
        eframe::set_value(storage, eframe::APP_KEY, &self.state);
    }
}
