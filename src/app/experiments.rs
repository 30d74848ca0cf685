//! The experiments tab: N seeded runs, the paper's statistics table, SACO vs SACOdm, a cost
//! histogram, export to CSV and JSON.

use std::fmt::Write as _;
use std::path::Path;

use egui_plot::{Bar, BarChart, Legend, Plot};
use serde::{Deserialize, Serialize};

use super::commands::{BatchCommand, Command};
use crate::aco::Algorithm;
use crate::experiment::Experiment;

/// Batch settings that persist.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default)]
pub struct BatchSettings {
    /// Runs per algorithm.
    pub runs: usize,
    /// First seed.
    pub seed: u64,
}

impl Default for BatchSettings {
    fn default() -> Self {
        Self { runs: 20, seed: 1 }
    }
}

/// The state of the batch on the worker and its results.
#[derive(Default)]
pub struct BatchState {
    /// A batch is on the worker.
    pub running: bool,
    /// Runs done and asked for.
    pub progress: (usize, usize),
    /// The algorithms asked for, in order (each run with the same seeds).
    pub algorithms: Vec<Algorithm>,
    /// One experiment per algorithm.
    pub results: Vec<(Algorithm, Experiment)>,
    /// The batch was cancelled.
    pub cancelled: bool,
    /// The error that ended the batch.
    pub error: Option<String>,
}

/// The algorithm as the paper writes it (SACO, SACOdm), for headings and legends.
/// The results as CSV: one line per run.
pub fn to_csv(results: &[(Algorithm, Experiment)]) -> String {
    let mut s = String::from("algorithm,seed,cost,length,effort,fuzzy_weight,epochs_run,elapsed_ms,optimal\n");
    for (alg, e) in results {
        for r in &e.runs {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{}",
                alg.name(),
                r.seed,
                r.cost,
                r.length,
                r.effort,
                r.fuzzy_weight,
                r.epochs_run,
                r.elapsed_ms,
                r.optimal
            );
        }
        for (seed, why) in &e.failures {
            let _ = writeln!(s, "{},{seed},,,,,,,\"failed: {}\"", alg.name(), why.replace('"', "'"));
        }
    }
    s
}

/// The results as JSON: `[{"algorithm": …, "experiment": …}, …]`.
pub fn to_json(results: &[(Algorithm, Experiment)]) -> String {
    #[derive(Serialize)]
    struct Entry<'a> {
        algorithm: Algorithm,
        experiment: &'a Experiment,
    }
    let v: Vec<Entry<'_>> = results.iter().map(|(a, e)| Entry { algorithm: *a, experiment: e }).collect();
    serde_json::to_string_pretty(&v).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}

/// Writes the CSV or JSON export, by extension.
///
/// # Errors
/// The I/O error, naming the file.
pub fn export(results: &[(Algorithm, Experiment)], path: &Path) -> Result<(), String> {
    let json = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
    let text = if json { to_json(results) } else { to_csv(results) };
    crate::map::formats::write_atomic(path, text.as_bytes()).map_err(|e| e.to_string())
}

/// The experiments tab.
#[derive(Default)]
pub struct ExperimentsPanel;

impl ExperimentsPanel {
    /// Draws the tab; returns the command the user asked for.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        settings: &mut BatchSettings,
        state: &BatchState,
        algorithm: Algorithm,
    ) -> Option<Command> {
        let mut cmd = None;
        ui.label("Seeded runs of the current map and parameters, summarised as in the paper.");
        ui.horizontal(|ui| {
            ui.label("Runs");
            ui.add_enabled(!state.running, egui::DragValue::new(&mut settings.runs).range(1..=10_000));
            ui.label("First seed");
            ui.add_enabled(!state.running, egui::DragValue::new(&mut settings.seed));
        });
        ui.horizontal_wrapped(|ui| {
            if ui
                .add_enabled(!state.running, egui::Button::new("Run batch"))
                .on_hover_text(format!(
                    "Run {} times with the panel's algorithm ({})",
                    settings.runs,
                    algorithm.label()
                ))
                .clicked()
            {
                cmd = Some(Command::Batch(BatchCommand::Run(vec![algorithm])));
            }
            if ui
                .add_enabled(!state.running, egui::Button::new("SACO vs SACOdm"))
                .on_hover_text("Run both algorithms with the same seeds, side by side")
                .clicked()
            {
                cmd = Some(Command::Batch(BatchCommand::Run(vec![Algorithm::Saco, Algorithm::Sacodm])));
            }
            if ui
                .add_enabled(state.running, egui::Button::new("Cancel"))
                .on_hover_text("Stop the batch; finished runs are kept")
                .clicked()
            {
                cmd = Some(Command::Batch(BatchCommand::Cancel));
            }
        });
        if state.running || state.progress.1 > 0 {
            let (d, t) = state.progress;
            let f = if t == 0 { 0.0 } else { d as f32 / t as f32 };
            ui.add(egui::ProgressBar::new(f).text(format!("{d} / {t} runs")));
        }
        if state.cancelled {
            ui.label("Cancelled: the table shows the finished runs.");
        }
        if let Some(e) = &state.error {
            ui.colored_label(ui.visuals().error_fg_color, format!("Error: {e}"));
        }
        if state.results.is_empty() {
            return cmd;
        }
        ui.horizontal(|ui| {
            if ui.button("Export CSV…").on_hover_text("One line per run").clicked() {
                cmd = Some(Command::Batch(BatchCommand::ExportDialog { json: false }));
            }
            if ui.button("Export JSON…").on_hover_text("Runs and statistics").clicked() {
                cmd = Some(Command::Batch(BatchCommand::ExportDialog { json: true }));
            }
        });
        ui.separator();
        Self::table(ui, &state.results);
        ui.separator();
        Self::histogram(ui, &state.results);
        cmd
    }

    fn table(ui: &mut egui::Ui, results: &[(Algorithm, Experiment)]) {
        egui::Grid::new("stats").striped(true).num_columns(results.len() + 1).show(ui, |ui| {
            ui.strong("Statistic");
            for (a, _) in results {
                ui.strong(a.label());
            }
            ui.end_row();
            type Row = (&'static str, fn(&Experiment) -> String);
            let rows: [Row; 12] = [
                ("Runs succeeded", |e| format!("{} / {}", e.summary.succeeded, e.summary.runs)),
                ("Time mean ± std (ms)", |e| format!("{:.2} ± {:.2}", e.summary.time_ms.mean, e.summary.time_ms.std)),
                ("Time min … max (ms)", |e| format!("{:.2} … {:.2}", e.summary.time_ms.min, e.summary.time_ms.max)),
                ("Cost mean ± std", |e| format!("{:.3} ± {:.3}", e.summary.cost.mean, e.summary.cost.std)),
                ("Cost min … max", |e| format!("{:.3} … {:.3}", e.summary.cost.min, e.summary.cost.max)),
                ("Length mean ± std", |e| format!("{:.2} ± {:.2}", e.summary.length.mean, e.summary.length.std)),
                ("Median length", |e| format!("{:.2}", e.summary.median_length)),
                ("Runs finding the best route", |e| format!("{} of {}", e.summary.best_found, e.summary.runs)),
                ("Runs finding the optimum", |e| format!("{} of {}", e.summary.optimum_found, e.summary.runs)),
                ("Optimal length", |e| format!("{:.2} ({:.2} ms)", e.summary.optimal_length, e.summary.optimal_ms)),
                ("Mean gap to optimum", |e| format!("{:.2} %", e.summary.mean_gap_percent)),
                ("Median gap to optimum", |e| format!("{:.2} %", e.summary.median_gap_percent)),
            ];
            for (name, f) in rows {
                ui.label(name);
                for (_, e) in results {
                    ui.label(f(e));
                }
                ui.end_row();
            }
        });
    }

    fn histogram(ui: &mut egui::Ui, results: &[(Algorithm, Experiment)]) {
        let costs: Vec<f64> = results.iter().flat_map(|(_, e)| e.runs.iter().map(|r| r.cost)).collect();
        let lo = costs.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = costs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if !lo.is_finite() {
            return;
        }
        let bins = 12usize;
        let width = ((hi - lo) / bins as f64).max(1e-3);
        ui.label("Histogram of route costs");
        let colors = [egui::Color32::from_rgb(230, 97, 0), egui::Color32::from_rgb(20, 110, 220)];
        let mut charts = Vec::new();
        for (i, (alg, e)) in results.iter().enumerate() {
            let mut counts = vec![0usize; bins];
            for r in &e.runs {
                let b = (((r.cost - lo) / width) as usize).min(bins - 1);
                counts[b] += 1;
            }
            let k = results.len() as f64;
            let bars = counts
                .iter()
                .enumerate()
                .map(|(b, &n)| {
                    let x = lo + (b as f64 + 0.5) * width + (i as f64 - (k - 1.0) / 2.0) * width / k;
                    Bar::new(x, n as f64).width(width / k * 0.9)
                })
                .collect();
            charts.push(BarChart::new(alg.label(), bars).color(colors[i % 2]));
        }
        Plot::new("cost_histogram")
            .height(180.0)
            .legend(Legend::default())
            .x_axis_label("cost")
            .y_axis_label("runs")
            .allow_scroll(false)
            .show(ui, |p| {
                for c in charts {
                    p.bar_chart(c);
                }
            });
    }
}
