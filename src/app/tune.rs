//! The Tune window: `acotc tune` on a worker thread, on a scenario file's queries or
//! on random queries of the current map, with a budget and a number of trials; per-trial
//! progress, cancel, and the best parameters so far applied to the Run panel with one click.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, channel};

use crate::aco::Params;
use crate::map::GridMap;
use crate::map::formats;
use crate::tune::{self, Event, Query, QuerySet, Trial, TuneConfig};

/// Where the queries come from.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    /// A Moving AI scenario file on the current map.
    Scenario(String),
    /// This many random queries on the current map.
    Random(usize),
}

/// What the worker reports.
enum TuneMsg {
    Query {
        trial: usize,
        done: usize,
        total: usize,
    },
    Trial {
        line: String,
        best: Box<Trial>,
    },
    Done {
        held_out: Option<tune::Figures>,
        defaults_held_out: Option<tune::Figures>,
        cancelled: bool,
        /// The choice after the confirmation over other colony seeds, and why.
        chosen: Box<Trial>,
        why: String,
    },
    Failed(String),
}

/// The Tune window's settings and its job.
pub struct TunePanel {
    /// The window is shown.
    pub open: bool,
    /// Where the queries come from.
    pub source: Source,
    /// Mean planning time per query allowed, ms (0 = no budget).
    pub budget_ms: f64,
    /// Trials after the defaults.
    pub trials: usize,
    /// Seed of the search and of the colonies.
    pub seed: u64,
    running: bool,
    cancel: Arc<AtomicBool>,
    rx: Option<Receiver<TuneMsg>>,
    /// One line per finished trial.
    pub log: Vec<String>,
    /// The best trial so far (never worse than the defaults on the training queries).
    pub best: Option<Trial>,
    /// The defaults' trial.
    pub defaults: Option<Trial>,
    /// `(trial, queries done, queries)` of the trial on the worker.
    pub progress: (usize, usize, usize),
    /// The last message (finished, cancelled, an error).
    pub note: String,
}

impl Default for TunePanel {
    fn default() -> Self {
        Self {
            open: false,
            source: Source::Random(20),
            budget_ms: 20.0,
            trials: 20,
            seed: 1,
            running: false,
            cancel: Arc::new(AtomicBool::new(false)),
            rx: None,
            log: Vec::new(),
            best: None,
            defaults: None,
            progress: (0, 0, 0),
            note: String::new(),
        }
    }
}

/// What the window asks the app to do.
#[derive(Clone, Debug, PartialEq)]
pub enum TuneAction {
    /// Use these parameters in the Run panel.
    Apply(Params),
}

fn queries(source: &Source, map: &GridMap, seed: u64) -> Result<QuerySet, String> {
    match source {
        Source::Random(n) => Ok(tune::eval::random_queries(map, (*n).max(2), seed)),
        Source::Scenario(path) => {
            let path = PathBuf::from(path.trim());
            let scens = formats::scen::load(&path).map_err(|e| e.to_string())?;
            let mut set = QuerySet { maps: vec![(path.clone(), map.clone())], queries: Vec::new() };
            for (i, s) in scens.iter().enumerate() {
                tune::eval::check_scenario_size(s, &path, map, "the current map").map_err(|e| e.to_string())?;
                set.queries.push(Query::from_scenario(0, i, s));
            }
            Ok(set)
        }
    }
}

impl TunePanel {
    /// A search is on the worker.
    pub fn is_running(&self) -> bool {
        self.running
    }

    /// Starts a search on `map` (ignored while one runs).
    pub fn start(&mut self, ctx: &egui::Context, map: &GridMap) {
        if self.running {
            return;
        }
        let set = match queries(&self.source, map, self.seed) {
            Ok(s) => s,
            Err(e) => {
                self.note = e;
                return;
            }
        };
        let (train, held) = set.split();
        if train.queries.is_empty() || held.queries.is_empty() {
            self.note = format!("need at least two queries; have {}", set.queries.len());
            return;
        }
        let cfg = TuneConfig {
            algorithms: Vec::new(),
            trials: self.trials,
            budget_ms: (self.budget_ms > 0.0).then_some(self.budget_ms),
            budget_defaults: None,
            seed: self.seed,
            jobs: crate::experiment::all_cores(),
            confirm: tune::DEFAULT_CONFIRM,
            pure: false,
        };
        let (tx, rx) = channel();
        self.cancel = Arc::new(AtomicBool::new(false));
        let cancel = self.cancel.clone();
        let ctx = ctx.clone();
        self.note = format!("tuning on {} training queries, {} held out", train.queries.len(), held.queries.len());
        self.log.clear();
        self.best = None;
        self.defaults = None;
        self.running = true;
        self.rx = Some(rx);
        std::thread::spawn(move || {
            let mut progress = |e: Event<'_>| {
                let msg = match e {
                    Event::Query { trial, done, total } => TuneMsg::Query { trial, done, total },
                    Event::Trial { trial, best } => TuneMsg::Trial { line: line(trial), best: Box::new(best.clone()) },
                };
                let _ = tx.send(msg);
                ctx.request_repaint();
            };
            let msg = match tune::tune(&train, &cfg, &cancel, &mut progress) {
                None => TuneMsg::Failed("cancelled before the defaults were measured".into()),
                Some(report) => {
                    let cancelled = report.cancelled;
                    let fresh = AtomicBool::new(false);
                    let eval =
                        |p: &Params| tune::search::evaluate_figures(&held, p, cfg.seed, cfg.jobs, &fresh, &mut |_| {});
                    let held_out = if cancelled { None } else { eval(&report.chosen.params) };
                    let defaults_held_out = if cancelled { None } else { eval(&report.defaults.params) };
                    TuneMsg::Done {
                        held_out,
                        defaults_held_out,
                        cancelled,
                        chosen: Box::new(report.chosen.clone()),
                        why: report.why(),
                    }
                }
            };
            let _ = tx.send(msg);
            ctx.request_repaint();
        });
    }

    /// Asks the search to stop: the running trial is dropped, the best so far kept.
    pub fn cancel(&mut self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Reads the worker's messages.
    pub fn poll(&mut self) {
        let Some(rx) = &self.rx else { return };
        while let Ok(m) = rx.try_recv() {
            match m {
                TuneMsg::Query { trial, done, total } => self.progress = (trial, done, total),
                TuneMsg::Trial { line, best } => {
                    if self.defaults.is_none() {
                        self.defaults = Some((*best).clone());
                    }
                    self.log.push(line);
                    self.best = Some(*best);
                }
                TuneMsg::Done { held_out, defaults_held_out, cancelled, chosen, why } => {
                    self.running = false;
                    self.log.push(why);
                    self.best = Some(*chosen);
                    let r = |f: Option<tune::Figures>| {
                        f.and_then(|f| f.mean_ratio).map_or("-".to_string(), |r| format!("{r:.4}"))
                    };
                    self.note = if cancelled {
                        "cancelled: the best so far is kept".to_string()
                    } else {
                        format!("done; held-out mean ratio: tuned {}, defaults {}", r(held_out), r(defaults_held_out))
                    };
                }
                TuneMsg::Failed(e) => {
                    self.running = false;
                    self.note = e;
                }
            }
        }
    }

    /// The window; the action the user chose.
    pub fn window(&mut self, ctx: &egui::Context, map: &GridMap) -> Option<TuneAction> {
        let mut action = None;
        let mut open = self.open;
        egui::Window::new("Tune parameters").open(&mut open).default_width(520.0).show(ctx, |ui| {
            action = self.ui(ui, map);
        });
        self.open = open;
        action
    }

    fn ui(&mut self, ui: &mut egui::Ui, map: &GridMap) -> Option<TuneAction> {
        let mut action = None;
        ui.add_enabled_ui(!self.running, |ui| {
            ui.horizontal(|ui| {
                let random = matches!(self.source, Source::Random(_));
                if ui.radio(random, "Random queries on this map").clicked() && !random {
                    self.source = Source::Random(20);
                }
                if ui.radio(!random, "Scenario file").clicked() && random {
                    self.source = Source::Scenario(String::new());
                }
            });
            match &mut self.source {
                Source::Random(n) => {
                    ui.add(egui::Slider::new(n, 2..=200).text("queries"));
                }
                Source::Scenario(p) => {
                    ui.horizontal(|ui| {
                        ui.add(egui::TextEdit::singleline(p).hint_text("path to a .scen file for this map"));
                        if ui.button("Browse…").clicked()
                            && let Some(f) =
                                rfd::FileDialog::new().add_filter("Moving AI scenarios", &["scen"]).pick_file()
                        {
                            *p = f.display().to_string();
                        }
                    });
                }
            }
            ui.add(
                egui::Slider::new(&mut self.budget_ms, 0.0..=1000.0)
                    .logarithmic(true)
                    .text("ms per query (0 = no budget)"),
            );
            ui.add(egui::Slider::new(&mut self.trials, 0..=200).text("trials"));
            ui.horizontal(|ui| {
                ui.label("Seed");
                ui.add(egui::DragValue::new(&mut self.seed));
            });
        });
        ui.horizontal(|ui| {
            if !self.running && ui.button("Start tuning").clicked() {
                self.start(ui.ctx(), map);
            }
            if self.running && ui.button("Cancel").clicked() {
                self.cancel();
            }
            let can_apply = self.best.is_some();
            if ui
                .add_enabled(can_apply, egui::Button::new("Apply best"))
                .on_hover_text("Use the best parameters so far in the Run panel")
                .clicked()
                && let Some(b) = &self.best
            {
                action = Some(TuneAction::Apply(b.params.clone()));
            }
        });
        if self.running {
            let (t, d, n) = self.progress;
            ui.horizontal(|ui| {
                ui.spinner();
                ui.label(format!("trial {t} of {}: {d}/{n} queries", self.trials));
            });
        }
        if !self.note.is_empty() {
            ui.label(&self.note);
        }
        if let (Some(b), Some(d)) = (&self.best, &self.defaults) {
            ui.label(format!(
                "best: trial {} ({}), training score {:.4} against the defaults' {:.4}",
                b.number,
                b.params.algorithm.name(),
                b.figures.score,
                d.figures.score
            ));
        }
        egui::ScrollArea::vertical().max_height(220.0).stick_to_bottom(true).show(ui, |ui| {
            for l in &self.log {
                ui.monospace(l);
            }
        });
        action
    }
}

fn line(t: &Trial) -> String {
    let f = &t.figures;
    format!(
        "trial {:>3} {:<6} ants {:>2} epochs {:>2}: ratio {} ({}/{}), {:.2} ms/query{}",
        t.number,
        t.params.algorithm.name(),
        t.params.ants,
        t.params.epochs,
        f.mean_ratio.map_or("-".to_string(), |r| format!("{r:.4}")),
        f.answered,
        f.queries,
        f.mean_ms,
        if t.within_budget { "" } else { " over budget" }
    )
}
