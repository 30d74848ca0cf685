//! The run panel: algorithm, every parameter, presets, Run / Stop / Step, results and replay.

use super::commands::{Command, PlanCommand};
use super::reference::Status;
use crate::aco::{
    Algorithm, DistanceForm, EpochRecord, MAX_LOCAL_SEARCH, MAX_PERSISTENCE, MAX_SMOOTH_WINDOW, Objective, Params,
    Preset, RunResult,
};
use crate::baseline::Optimal;
use crate::fuzzy::CostParts;

/// A finished run as the window shows it.
pub struct RunOutcome {
    /// The run's result (for stepping: the best route over all steps).
    pub result: RunResult,
    /// Wall time of the colony run(s).
    pub elapsed_ms: f64,
    /// The shortest route (A*), when one exists.
    pub optimal: Option<Optimal>,
    /// The shortest route's cost (length + fuzzy weight at the run's k).
    pub optimal_cost: Option<CostParts>,
}

/// The state of planning that the panels read.
#[derive(Default)]
pub struct RunState {
    /// A run or step is on the worker.
    pub running: bool,
    /// A colony is kept for stepping.
    pub stepping: bool,
    /// Epochs received so far (live during a run).
    pub epochs: Vec<EpochRecord>,
    /// The last finished run.
    pub outcome: Option<RunOutcome>,
    /// The error of the last run.
    pub error: Option<String>,
    /// Epochs asked for by the run on the worker.
    pub epochs_asked: usize,
    /// The colony of the run on the worker or the last one, with its helpers
    /// ([`Params::label`]).
    pub colony: String,
}

/// Replay and animation of the recorded epochs.
pub struct Replay {
    /// The epoch shown (index into the history).
    pub epoch: usize,
    /// Follow the newest epoch while a run is live.
    pub follow: bool,
    /// The ants are moving.
    pub playing: bool,
    /// Animation time: steps walked by each ant so far.
    pub t: f32,
}

impl Default for Replay {
    fn default() -> Self {
        Self { epoch: 0, follow: true, playing: false, t: 0.0 }
    }
}

/// The button text of a preset.
pub fn preset_label(p: Preset) -> &'static str {
    match p {
        Preset::Exp1 => "Exp 1",
        Preset::Exp2 => "Exp 2",
        Preset::Exp3a => "Exp 3a",
        Preset::Exp3b => "Exp 3b",
        Preset::Exp3c => "Exp 3c",
    }
}

/// The run panel.
#[derive(Default)]
pub struct RunPanel;

/// What the run panel shows and edits.
pub struct RunPanelState<'a> {
    /// The colony's parameters (edited).
    pub params: &'a mut Params,
    /// The seed (edited).
    pub seed: &'a mut u64,
    /// The run on the worker or the last one.
    pub run: &'a RunState,
    /// The best-cost reference of the current task.
    pub best: Status<'a>,
    /// The replay position (moved).
    pub replay: &'a mut Replay,
    /// The animation speed, cells per second (edited).
    pub speed: &'a mut f32,
}

impl RunPanel {
    /// Draws the panel; returns the command the user asked for.
    pub fn ui(&mut self, ui: &mut egui::Ui, st: RunPanelState<'_>) -> Option<Command> {
        let RunPanelState { params, seed, run, best, replay, speed } = st;
        let cmd = Self::controls(ui, params, run);
        ui.separator();
        ui.heading("Result");
        Self::results(ui, run, best);
        ui.separator();
        ui.heading("Replay");
        Self::replay(ui, run, replay, speed);
        ui.separator();
        egui::CollapsingHeader::new("Parameters").default_open(true).show(ui, |ui| {
            ui.add_space(4.0);
            ui.add_enabled_ui(!run.running, |ui| {
                ui.horizontal(|ui| {
                    ui.label("Algorithm");
                    for a in Algorithm::ALL {
                        ui.radio_value(&mut params.algorithm, a, a.label()).on_hover_text(a.describe());
                    }
                });
                egui::Grid::new("params").num_columns(2).spacing([8.0, 4.0]).show(ui, |ui| {
                    Self::colony_grid(ui, params);
                    Self::more_grid(ui, params, seed);
                });
                Self::switches(ui, params);
            });
        });
        cmd
    }

    /// The presets, the pure toggle, Run / Stop / Step / Reset, the progress and the error.
    fn controls(ui: &mut egui::Ui, params: &Params, run: &RunState) -> Option<Command> {
        let mut cmd = None;
        ui.heading("Planner");
        ui.horizontal_wrapped(|ui| {
            for p in Preset::ALL {
                if ui.button(preset_label(p)).on_hover_text(p.describe()).clicked() {
                    cmd = Some(Command::Plan(PlanCommand::Preset(p)));
                }
            }
            if ui
                .button("Recommended")
                .on_hover_text("The chosen algorithm's recommended settings (what Run uses on a fresh start)")
                .clicked()
            {
                cmd = Some(Command::Plan(PlanCommand::Recommended));
            }
        });
        cmd = Self::ui_pure(ui, params).or(cmd);
        ui.add_space(6.0);
        ui.horizontal(|ui| {
            let run_btn =
                egui::Button::new(egui::RichText::new("Run").strong()).fill(egui::Color32::from_rgb(30, 110, 60));
            if ui
                .add_enabled(!run.running, run_btn)
                .on_hover_text("Plan from start to target with these parameters (F5)")
                .clicked()
            {
                cmd = Some(Command::Plan(PlanCommand::Run));
            }
            if ui
                .add_enabled(run.running, egui::Button::new("Stop"))
                .on_hover_text("Stop the run, keeping the best route so far (Esc)")
                .clicked()
            {
                cmd = Some(Command::Plan(PlanCommand::Stop));
            }
            if ui
                .add_enabled(!run.running, egui::Button::new("Step"))
                .on_hover_text("Run one epoch on the kept colony (F6)")
                .clicked()
            {
                cmd = Some(Command::Plan(PlanCommand::Step));
            }
            if ui
                .add_enabled(!run.running && run.stepping, egui::Button::new("Reset"))
                .on_hover_text("Forget the stepped colony and its pheromone")
                .clicked()
            {
                cmd = Some(Command::Plan(PlanCommand::ResetSteps));
            }
        });
        if run.running {
            ui.horizontal(|ui| {
                ui.spinner();
                ui.label(format!("Running: epoch {} of {}", run.epochs.len(), run.epochs_asked));
            });
        }
        if let Some(e) = &run.error {
            ui.colored_label(ui.visuals().error_fg_color, format!("Error: {e}"));
        }
        cmd
    }

    /// The epoch slider, Play / Pause, the speed and the shown epoch's figures.
    fn replay(ui: &mut egui::Ui, run: &RunState, replay: &mut Replay, speed: &mut f32) {
        let n = run.epochs.len();
        if n == 0 {
            ui.weak("Run to record the ants of every epoch.");
        } else {
            let mut e = replay.epoch.min(n - 1) + 1;
            if ui
                .add(egui::Slider::new(&mut e, 1..=n).text("Epoch"))
                .on_hover_text("Show the ants of this epoch (← →)")
                .changed()
            {
                replay.epoch = e - 1;
                replay.follow = e == n;
                replay.t = 0.0;
            }
            ui.horizontal(|ui| {
                let label = if replay.playing { "Pause" } else { "Play" };
                if ui.button(label).on_hover_text("Animate the ants walking, epoch after epoch").clicked() {
                    replay.playing = !replay.playing;
                    if replay.playing && replay.epoch + 1 >= n && replay.t > 0.0 {
                        replay.epoch = 0;
                    }
                    replay.t = 0.0;
                    replay.follow = false;
                }
                ui.add(egui::Slider::new(speed, 2.0..=400.0).logarithmic(true).text("cells/s"))
                    .on_hover_text("Animation speed");
            });
            if let Some(ep) = run.epochs.get(replay.epoch) {
                ui.label(format!(
                    "Epoch {}: {} of {} ants reached the target; best {}, mean {}",
                    ep.epoch + 1,
                    ep.reached,
                    ep.ants.len(),
                    fmt_opt(ep.best_cost),
                    fmt_opt(ep.mean_cost)
                ));
            }
        }
    }

    /// The colony's own parameters (a grid's rows): ants, epochs, pheromone, distance and memory,
    /// and the variant's.
    fn colony_grid(ui: &mut egui::Ui, params: &mut Params) {
        let sacodm = params.algorithm != Algorithm::Saco;
        let (mmas, acs) = (params.algorithm == Algorithm::Mmas, params.algorithm == Algorithm::Acs);
        ui.label("Ants").on_hover_text("Ants per epoch");
        ui.add(egui::DragValue::new(&mut params.ants).range(1..=10_000));
        ui.end_row();
        ui.label("Epochs").on_hover_text("Maximum number of epochs (stop criterion a)");
        ui.add(egui::DragValue::new(&mut params.epochs).range(1..=1_000_000));
        ui.end_row();
        ui.label("τ0").on_hover_text("Initial pheromone on every node");
        ui.add(egui::DragValue::new(&mut params.tau0).range(1e-6..=100.0).speed(0.01));
        ui.end_row();
        ui.label("ρ").on_hover_text("Evaporation rate (eq. 8)");
        ui.add(egui::Slider::new(&mut params.rho, 0.0..=1.0));
        ui.end_row();
        ui.label("α").on_hover_text("Pheromone gain (eq. 7)");
        ui.add(egui::DragValue::new(&mut params.alpha).range(0.0..=20.0).speed(0.05));
        ui.end_row();
        ui.label("β").on_hover_text("Distance influence (eq. 10); not in SACO");
        ui.add_enabled(sacodm, egui::DragValue::new(&mut params.beta).range(0.0..=20.0).speed(0.05));
        ui.end_row();
        if sacodm {
            ui.label("β decay").on_hover_text(
                "The paper's proposal (§6): β shrinks by this share every epoch, β·(1 − decay)^epoch; 0 keeps β",
            );
            ui.add(egui::DragValue::new(&mut params.beta_decay).range(0.0..=0.99).speed(0.005));
            ui.end_row();
        }
        ui.label("γ").on_hover_text("Memory: visited nodes kept as obstacles; not in SACO");
        ui.add_enabled(sacodm, egui::DragValue::new(&mut params.gamma).range(0..=1000));
        ui.end_row();
        ui.label("Persistence").on_hover_text(
                        "Heading persistence (not in the paper; 0 = off): a move that turns t eighths of a circle from the ant's last move weighs exp(−persistence·t) less",
                    );
        ui.add(egui::DragValue::new(&mut params.persistence).range(0.0..=MAX_PERSISTENCE).speed(0.05));
        ui.end_row();
        if mmas {
            ui.label("p_best").on_hover_text(
                "MMAS: chance that an ant rebuilds the best route when its pheromone is at τmax; sets τmin",
            );
            ui.add(egui::DragValue::new(&mut params.p_best).range(0.001..=0.999).speed(0.005));
            ui.end_row();
            ui.label("Restart after").on_hover_text(
                            "MMAS: reset the pheromone to τmax after this many epochs without a better route (0 = only when converged)",
                        );
            ui.add(egui::DragValue::new(&mut params.restart_after).range(0..=1_000_000).suffix(" epochs"));
            ui.end_row();
        }
        if acs {
            ui.label("q0").on_hover_text("ACS: probability of the greedy choice (the best τ^α·η move) at each step");
            ui.add(egui::Slider::new(&mut params.q0, 0.0..=1.0));
            ui.end_row();
            ui.label("Local ξ").on_hover_text("ACS: local evaporation while walking, τ ← (1 − ξ)·τ + ξ·τ0");
            ui.add(egui::Slider::new(&mut params.local_rho, 0.0..=1.0));
            ui.end_row();
        }
    }

    /// The rest of the grid: the fuzzy cost, the deposit, the seed, the helpers' numbers and the
    /// stop rules' numbers.
    fn more_grid(ui: &mut egui::Ui, params: &mut Params, seed: &mut u64) {
        ui.label("STA k").on_hover_text("Tuning factor of the fuzzy cost's input MFs");
        ui.add(egui::Slider::new(&mut params.k, 0.0..=1.0));
        ui.end_row();
        ui.label("Q").on_hover_text("Deposit constant (eq. 9)");
        ui.add(egui::DragValue::new(&mut params.deposit).range(0.0..=1000.0).speed(0.05));
        ui.end_row();
        ui.label("Distance form")
            .on_hover_text("How ξ weighs a candidate: ξ^−β (Inverse) or exp(−β·detour/σ) (Detour)");
        egui::ComboBox::from_id_salt("distance_form")
            .selected_text(match params.distance {
                DistanceForm::Inverse => "Inverse",
                DistanceForm::Detour => "Detour",
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut params.distance, DistanceForm::Inverse, "Inverse");
                ui.selectable_value(&mut params.distance, DistanceForm::Detour, "Detour");
            });
        ui.end_row();
        ui.label("Seed").on_hover_text("The same seed gives the same run");
        ui.add(egui::DragValue::new(seed));
        ui.end_row();
        ui.label("Local search").on_hover_text(
                        "Straighten every route that arrived: the shortest route in a corridor of this radius around it (0 = off, as in the paper)",
                    );
        ui.add(
            egui::DragValue::new(&mut params.local_search)
                .range(0..=MAX_LOCAL_SEARCH)
                .custom_formatter(|n, _| if n == 0.0 { "off".into() } else { format!("{n} cells") })
                .custom_parser(|t| {
                    if t.trim() == "off" { Some(0.0) } else { t.trim().trim_end_matches("cells").trim().parse().ok() }
                }),
        );
        ui.end_row();
        ui.label("Patience").on_hover_text(
                        "Stop when the best route has not improved for this share of the epochs (at least 3; 0 = off, as in the paper)",
                    );
        ui.add(egui::Slider::new(&mut params.patience, 0.0..=1.0));
        ui.end_row();
        ui.label("Better route").on_hover_text(
                        "Fuzzy: the lower fuzzy cost (the paper). Length: the shorter route; the fuzzy cost decides between equal lengths",
                    );
        egui::ComboBox::from_id_salt("objective")
            .selected_text(match params.objective {
                Objective::Fuzzy => "Fuzzy cost",
                Objective::Length => "Length first",
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut params.objective, Objective::Fuzzy, "Fuzzy cost");
                ui.selectable_value(&mut params.objective, Objective::Length, "Length first");
            });
        ui.end_row();
        ui.label("Clearance").on_hover_text(
                        "Weight of the clearance term (not in the paper; 0 = off): a step near an obstacle costs this × the penalty of the Clearance layer more, so routes keep off the walls where that costs little",
                    );
        ui.add(egui::DragValue::new(&mut params.clearance).range(0.0..=100.0).speed(0.05));
        ui.end_row();
        ui.label("Max steps").on_hover_text("Step budget per ant; 0 = automatic");
        ui.add(egui::DragValue::new(&mut params.max_steps).range(0..=100_000_000));
        ui.end_row();
    }

    /// The helpers' and the stop rules' switches.
    fn switches(ui: &mut egui::Ui, params: &mut Params) {
        ui.horizontal(|ui| {
            ui.checkbox(&mut params.smooth, "Smooth routes")
                .on_hover_text("Shorten every ant's route before it is judged (not in the paper)");
            ui.add_enabled(
                params.smooth,
                egui::DragValue::new(&mut params.smooth_window).range(2..=MAX_SMOOTH_WINDOW).suffix(" steps ahead"),
            )
            .on_hover_text("How far ahead the shortcut looks (48 by default; the ablation's straightening uses 12)");
        });
        ui.checkbox(&mut params.relink, "Relink routes").on_hover_text(
            "After each epoch, the shortest route near the routes the colony walked in this run (not in the paper)",
        );
        ui.checkbox(&mut params.bidirectional, "Backward ants")
            .on_hover_text("Every second ant walks from the target to the start (not in the paper)");
        ui.checkbox(&mut params.stop_when_converged, "Stop when converged")
            .on_hover_text("Stop criterion c: all ants followed the same route");
        ui.horizontal(|ui| {
            let mut on = params.acceptable_cost.is_some();
            if ui
                .checkbox(&mut on, "Acceptable cost ε")
                .on_hover_text("Stop criterion b: stop when a route costs less than ε")
                .changed()
            {
                params.acceptable_cost = on.then_some(70.0);
            }
            if let Some(e) = &mut params.acceptable_cost {
                ui.add(egui::DragValue::new(e).range(0.0..=1e9).speed(0.1));
            }
        });
    }

    /// The "Pure colony" toggle (the ants alone, or the recommended hybrid) and the colony's
    /// label for the parameters as they stand.
    fn ui_pure(ui: &mut egui::Ui, params: &Params) -> Option<Command> {
        let mut cmd = None;
        ui.horizontal_wrapped(|ui| {
            let mut pure = params.is_pure();
            if ui
                .checkbox(&mut pure, "Pure colony (ants alone)")
                .on_hover_text("On: the algorithm's pure settings, no helper (no straightening, corridor search, relinking or backward ants). Off: its recommended settings, with the helpers")
                .changed()
            {
                cmd = Some(Command::Plan(PlanCommand::Pure(pure)));
            }
            ui.weak(params.label()).on_hover_text("The colony these parameters run, with every helper that is on");
        });
        cmd
    }

    fn results(ui: &mut egui::Ui, run: &RunState, best: Status<'_>) {
        let dash = "—".to_string();
        let o = run.outcome.as_ref();
        let r = o.map(|o| &o.result);
        let line = |ui: &mut egui::Ui, name: &str, value: String, tip: &str| {
            ui.label(format!("{name}: {value}")).on_hover_text(tip);
        };
        line(
            ui,
            "Colony",
            if o.is_some() || run.running { run.colony.clone() } else { dash.clone() },
            "The algorithm and the helpers that worked on its routes",
        );
        line(
            ui,
            "Helper calls",
            r.map_or(dash.clone(), |r| {
                let h = r.helper_calls;
                format!("{} region searches, {} route rewrites", h.region_searches, h.route_rewrites)
            }),
            "What the helpers did to the ants' routes in this run (none in a pure colony)",
        );
        line(ui, "Time", o.map_or(dash.clone(), |o| format!("{:.1} ms", o.elapsed_ms)), "Wall time of the colony run");
        line(
            ui,
            "Length",
            r.map_or(dash.clone(), |r| format!("{:.2} cells", r.cost.length)),
            "Route length: straight steps 1, diagonal steps √2",
        );
        line(ui, "Effort", r.map_or(dash.clone(), |r| format!("{:.3}", r.cost.effort)), "Turning effort of the route");
        line(
            ui,
            "Fuzzy weight",
            r.map_or(dash.clone(), |r| format!("{:.3}", r.cost.fuzzy_weight)),
            "D0 · FIS(Effort/D0, Length/D0)",
        );
        line(ui, "Cost", r.map_or(dash.clone(), |r| format!("{:.3}", r.cost.cost)), "Length + fuzzy weight");
        line(
            ui,
            "Epochs run",
            r.map_or(dash.clone(), |r| {
                format!("{} (best in {}, {})", r.epochs_run, r.best_epoch + 1, r.stop.describe())
            }),
            "Epochs run, the epoch of the best route, why the run ended",
        );
        let opt = o.and_then(|o| o.optimal.as_ref());
        line(
            ui,
            "Shortest route",
            match (o, opt) {
                (None, _) => dash.clone(),
                (Some(_), None) => "no route".into(),
                (Some(_), Some(op)) => format!("{:.2} cells", op.length),
            },
            "The shortest route under the same moves (A*, exact): dashed green on the map",
        );
        line(
            ui,
            "Shortest route's cost",
            o.and_then(|o| o.optimal_cost).map_or(dash.clone(), |c| format!("{:.3}", c.cost)),
            "Length + fuzzy weight of that shortest route: the shortest route need not be the cheapest",
        );
        line(
            ui,
            "Length gap",
            match (r, opt) {
                (Some(r), Some(op)) if op.length > 0.0 => {
                    format!("{:.1} % (to the shortest route)", (r.cost.length - op.length) / op.length * 100.0)
                }
                _ => dash.clone(),
            },
            "How much longer the route is than the shortest route",
        );
        Self::best_cost(ui, r, best);
    }

    /// The best cost `Y` of the task, its bound, and the route's cost gap to it.
    fn best_cost(ui: &mut egui::Ui, r: Option<&RunResult>, best: Status<'_>) {
        let tip = "Y: the least cost (length + fuzzy weight) over the exact Pareto front of length and effort (the best cost route, thin violet on the map). exact: no route at all costs less; ≥ Z: no route costs less than Z";
        match best {
            Status::Ready(b) => {
                let c = &b.cost;
                let bound = if c.exact { "exact".to_string() } else { format!("every route ≥ {:.3}", c.lower_bound) };
                ui.label(format!("Best cost: {:.3} ({bound})", c.best_cost)).on_hover_text(tip);
                let Some(r) = r else { return };
                // The paper's cost; the clearance term (not in the paper) is left out.
                let cost = crate::experiment::paper_cost(&r.cost);
                let extra = if r.cost.clearance > 0.0 { ", clearance term left out" } else { "" };
                ui.label(format!("Cost gap: {:.2} % (to the best cost{extra})", c.gap_percent(cost))).on_hover_text(
                    "How much more the route costs (length + fuzzy weight) than the best cost Y; below 0 only for a route no Pareto route beats, never below Z",
                );
            }
            Status::Computing { labels } => {
                ui.horizontal(|ui| {
                    ui.spinner();
                    ui.label(format!("Best cost: computing ({})", super::reference::progress_text(labels)));
                });
            }
            Status::Failed(m) => {
                ui.colored_label(ui.visuals().error_fg_color, format!("Best cost: none ({m})")).on_hover_text(tip);
            }
            Status::Stale => {
                ui.label("Best cost: — (the map or k changed since the run)").on_hover_text(tip);
            }
            Status::Idle => {
                ui.label("Best cost: —").on_hover_text(tip);
            }
        }
    }
}

/// A cost or "—".
pub fn fmt_opt(v: Option<f64>) -> String {
    v.map_or_else(|| "—".into(), |v| format!("{v:.2}"))
}
