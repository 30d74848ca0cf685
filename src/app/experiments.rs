//! The experiments tab: colonies compared side by side (success, length ratio to the optimum,
//! time, epochs to best, and the mean convergence curve of each in one plot), the paper's
//! statistics table for seeded batches, a cost histogram, export to CSV and JSON.

use std::path::Path;

use egui_plot::{Bar, BarChart, GridInput, Legend, Line, Plot, PlotPoints};
use serde::{Deserialize, Serialize};

use super::commands::{BatchCommand, Command};
use super::plots;
use crate::aco::{Algorithm, Params};
use crate::compare::{Ablation, Comparison};
use crate::experiment::{self, Experiment};

/// One colour per algorithm, in the order of [`Algorithm::ALL`] (distinct also for colour-blind
/// eyes: orange, blue, bluish green, reddish purple).
pub fn colour(algorithm: Algorithm) -> egui::Color32 {
    match algorithm {
        Algorithm::Saco => egui::Color32::from_rgb(230, 97, 0),
        Algorithm::Sacodm => egui::Color32::from_rgb(20, 110, 220),
        Algorithm::Mmas => egui::Color32::from_rgb(0, 158, 115),
        Algorithm::Acs => egui::Color32::from_rgb(204, 121, 167),
    }
}

/// Batch settings that persist.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default)]
pub struct BatchSettings {
    /// Runs per algorithm.
    pub runs: usize,
    /// First seed.
    pub seed: u64,
    /// Threads of a comparison or batch; 0 = every core.
    pub jobs: usize,
    /// The algorithms ticked for a comparison or batch, in the order of [`Algorithm::ALL`].
    pub algorithms: Vec<Algorithm>,
    /// Compare each algorithm at its recommended settings (else at the Run panel's parameters).
    pub recommended: bool,
    /// Compare hybrid colonies (with their helpers); else pure ones (the ants alone, the default):
    /// each algorithm's [`Params::pure`] settings, or the Run panel's without helpers.
    pub hybrid: bool,
    /// The significance level of the pairs table (Holm-corrected p at most this).
    pub alpha: f64,
}

/// The significance levels the pairs table offers.
pub const ALPHAS: [f64; 3] = [0.01, 0.05, 0.10];

impl Default for BatchSettings {
    fn default() -> Self {
        Self {
            runs: 20,
            seed: 1,
            jobs: 0,
            algorithms: Algorithm::ALL.to_vec(),
            recommended: true,
            hybrid: false,
            alpha: crate::compare::DEFAULT_ALPHA,
        }
    }
}

impl BatchSettings {
    /// The threads to use: `jobs`, or every core when it is 0.
    pub fn threads(&self) -> usize {
        if self.jobs == 0 { experiment::all_cores() } else { self.jobs }
    }

    /// The parameters a comparison runs `algorithm` with: its recommended settings (hybrid) or
    /// its pure ones, or `run_panel`'s with the algorithm replaced (without helpers unless hybrid).
    pub fn compare_params(&self, algorithm: Algorithm, run_panel: &Params) -> Params {
        match (self.recommended, self.hybrid) {
            (true, true) => Params::recommended(algorithm),
            (true, false) => Params::pure(algorithm),
            (false, true) => Params { algorithm, ..run_panel.clone() },
            (false, false) => Params { algorithm, ..run_panel.clone() }.without_helpers(),
        }
    }

    /// The base of an ablation ladder of `algorithm` ([`Params::ablation`]): its recommended
    /// settings, or the Run panel's parameters with the algorithm replaced.
    pub fn ablation_base(&self, algorithm: Algorithm, run_panel: &Params) -> Params {
        if self.recommended { Params::recommended(algorithm) } else { Params { algorithm, ..run_panel.clone() } }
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
    /// One experiment per algorithm (a batch with the paper's statistics).
    pub results: Vec<(Algorithm, Experiment)>,
    /// The comparison of colonies (the last job was a comparison).
    pub comparison: Option<Comparison>,
    /// The ablation ladders (the last job was an ablation).
    pub ablation: Option<Ablation>,
    /// The colony of each experiment of `results`, with its helpers ([`Params::label`]).
    pub labels: Vec<String>,
    /// The batch was cancelled.
    pub cancelled: bool,
    /// The error that ended the batch.
    pub error: Option<String>,
}

/// Writes the CSV or JSON export of the comparison, else of the ablation, else of the batch, by
/// extension.
///
/// # Errors
/// The I/O error, naming the file.
pub fn export(state: &BatchState, path: &Path) -> Result<(), String> {
    let json = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
    let text = match (&state.comparison, &state.ablation, json) {
        (Some(c), _, true) => serde_json::to_string_pretty(c).map_err(|e| e.to_string())?,
        (Some(c), _, false) => c.to_csv(),
        (None, Some(a), true) => serde_json::to_string_pretty(a).map_err(|e| e.to_string())?,
        (None, Some(a), false) => a.to_csv(),
        (None, None, true) => experiment::to_json(&state.results),
        (None, None, false) => experiment::to_csv(&state.results),
    };
    crate::map::formats::write_atomic(path, text.as_bytes()).map_err(|e| e.to_string())
}

/// The convergence curves of a comparison as the plot draws them: per algorithm, the points
/// (epoch, mean best-so-far cost) of the epochs in which at least one run had a route.
pub fn curves(c: &Comparison) -> Vec<(Algorithm, Vec<[f64; 2]>)> {
    c.algorithms
        .iter()
        .filter_map(|a| {
            let alg: Algorithm = a.algorithm.parse().ok()?;
            let points =
                a.mean_best_so_far.iter().enumerate().filter_map(|(e, v)| v.map(|v| [(e + 1) as f64, v])).collect();
            Some((alg, points))
        })
        .collect()
}

/// The experiments tab.
#[derive(Default)]
pub struct ExperimentsPanel;

impl ExperimentsPanel {
    /// Draws the tab; returns the command the user asked for.
    pub fn ui(&mut self, ui: &mut egui::Ui, settings: &mut BatchSettings, state: &BatchState) -> Option<Command> {
        let mut cmd = None;
        ui.label("Seeded runs of the current map: the ticked colonies side by side, beside the shortest route and the best cost.");
        ui.strong(if settings.hybrid {
            "Compare: hybrid colonies (with helpers)"
        } else {
            "Compare: pure colonies (ants alone)"
        });
        let idle = !state.running;
        ui.add_enabled_ui(idle, |ui| Self::settings(ui, settings));
        let any = !settings.algorithms.is_empty();
        ui.horizontal_wrapped(|ui| {
            let compare = egui::Button::new(egui::RichText::new("Compare").strong());
            if ui
                .add_enabled(idle && any, compare)
                .on_hover_text("Run each ticked algorithm with the same seeds: success, length ratio to the optimum, time, and the mean convergence curves")
                .clicked()
            {
                cmd = Some(Command::Batch(BatchCommand::Compare));
            }
            if ui
                .add_enabled(idle && any, egui::Button::new("Ablation"))
                .on_hover_text("For each ticked algorithm: the ants alone, then + straightening, + corridor search, + relinking, + backward ants (its recommended hybrid), each with the same seeds")
                .clicked()
            {
                cmd = Some(Command::Batch(BatchCommand::Ablation));
            }
            if ui
                .add_enabled(idle && any, egui::Button::new("Paper statistics"))
                .on_hover_text("Run each ticked algorithm with the Run panel's parameters: the paper's statistics table and a cost histogram")
                .clicked()
            {
                cmd = Some(Command::Batch(BatchCommand::Run(settings.algorithms.clone())));
            }
            if ui
                .add_enabled(state.running, egui::Button::new("Cancel"))
                .on_hover_text("Stop; the finished runs are kept")
                .clicked()
            {
                cmd = Some(Command::Batch(BatchCommand::Cancel));
            }
        });
        if !any {
            ui.weak("Tick at least one algorithm.");
        }
        if state.running || state.progress.1 > 0 {
            let (d, t) = state.progress;
            let f = if t == 0 { 0.0 } else { d as f32 / t as f32 };
            ui.add(egui::ProgressBar::new(f).text(format!("{d} / {t} runs")));
        }
        if state.cancelled {
            ui.label("Cancelled: the results are those of the finished runs.");
        }
        if let Some(e) = &state.error {
            ui.colored_label(ui.visuals().error_fg_color, format!("Error: {e}"));
        }
        if state.results.is_empty() && state.comparison.is_none() && state.ablation.is_none() {
            return cmd;
        }
        ui.horizontal(|ui| {
            if ui.button("Export CSV…").on_hover_text("One line per run").clicked() {
                cmd = Some(Command::Batch(BatchCommand::ExportDialog { json: false }));
            }
            if ui.button("Export JSON…").on_hover_text("Runs, parameters and statistics").clicked() {
                cmd = Some(Command::Batch(BatchCommand::ExportDialog { json: true }));
            }
        });
        ui.separator();
        if let Some(c) = &state.comparison {
            Self::comparison_table(ui, c);
            ui.separator();
            Self::pairs_table(ui, c, &mut settings.alpha);
            ui.separator();
            Self::convergence(ui, c);
        }
        if let Some(a) = &state.ablation {
            Self::ablation_table(ui, a);
        }
        if !state.results.is_empty() {
            Self::table(ui, &state.results, &state.labels);
            ui.separator();
            Self::histogram(ui, &state.results);
        }
        cmd
    }

    fn settings(ui: &mut egui::Ui, settings: &mut BatchSettings) {
        ui.horizontal_wrapped(|ui| {
            ui.label("Algorithms");
            for a in Algorithm::ALL {
                let mut on = settings.algorithms.contains(&a);
                let text = egui::RichText::new(a.label()).color(colour(a));
                if ui.checkbox(&mut on, text).on_hover_text(a.describe()).changed() {
                    settings.algorithms.retain(|&b| b != a);
                    if on {
                        settings.algorithms.push(a);
                        settings.algorithms.sort_by_key(|b| Algorithm::ALL.iter().position(|c| c == b));
                    }
                }
            }
        });
        ui.horizontal_wrapped(|ui| {
            ui.label("Runs").on_hover_text("Seeded runs per algorithm");
            ui.add(egui::DragValue::new(&mut settings.runs).range(1..=10_000));
            ui.label("First seed").on_hover_text("Run i of every algorithm uses seed first + i");
            ui.add(egui::DragValue::new(&mut settings.seed));
            ui.label("Jobs").on_hover_text("Threads; the results (not the times) are the same for any number");
            let cores = experiment::all_cores();
            ui.add(
                egui::DragValue::new(&mut settings.jobs)
                    .range(0..=256)
                    .custom_formatter(move |n, _| if n == 0.0 { format!("all {cores} cores") } else { format!("{n}") })
                    .custom_parser(|t| if t.trim().starts_with("all") { Some(0.0) } else { t.trim().parse().ok() }),
            );
        });
        ui.horizontal(|ui| {
            ui.label("Compare with");
            ui.vertical(|ui| {
                ui.radio_value(&mut settings.recommended, true, "each one's own settings").on_hover_text(
                    "Every algorithm with its own pure or recommended parameters (as `acotc compare [--pure]`)",
                );
                ui.radio_value(&mut settings.recommended, false, "the Run panel's parameters")
                    .on_hover_text("One parameter set for all, the algorithm replaced by each");
            });
        });
        ui.checkbox(&mut settings.hybrid, "hybrid (with helpers)").on_hover_text(
            "Off (the default): pure colonies, the ants alone. On: each colony with its helpers (straightening, corridor search, relinking, backward ants) as its settings have them",
        );
    }

    fn comparison_table(ui: &mut egui::Ui, c: &Comparison) {
        let pure = c.algorithms.iter().all(|a| a.pure);
        ui.strong(if pure { "Pure colonies (ants alone)" } else { "Hybrid colonies (with helpers)" });
        query_header(ui, &c.query, c.runs_per_algorithm, "algorithm");
        egui::Grid::new("comparison").striped(true).num_columns(10).show(ui, |ui| {
            ui.strong("Colony");
            ui.strong("Success").on_hover_text("Runs that found a route");
            ui.strong("Mean ratio").on_hover_text("Mean route length over the shortest route's length (1 = shortest)");
            ui.strong("Worst ratio").on_hover_text("The longest route over the shortest route's length");
            ui.strong("Mean cost ratio")
                .on_hover_text("Mean paper cost (length + fuzzy weight) over the best cost Y (1 = the best cost)");
            ui.strong("Worst cost ratio").on_hover_text("The costliest route over the best cost Y");
            ui.strong("Mean ms").on_hover_text("Planning time per run");
            ui.strong("Epochs to best").on_hover_text("Mean epoch in which the best route was found");
            learning_headers(ui);
            ui.end_row();
            for a in &c.algorithms {
                let alg: Option<Algorithm> = a.algorithm.parse().ok();
                let name = if a.label.is_empty() { alg.map_or(a.algorithm.as_str(), |a| a.label()) } else { &a.label };
                let text = egui::RichText::new(name).strong();
                ui.label(alg.map_or(text.clone(), |a| text.color(colour(a))));
                figures_cells(ui, a);
                ui.end_row();
            }
        });
    }

    /// Which colony is better, pair by pair: the Mann–Whitney p, Holm's p and A₁₂ of each metric,
    /// at the chosen significance level `alpha` (one of [`ALPHAS`]), with each colony's bootstrap
    /// intervals above.
    fn pairs_table(ui: &mut egui::Ui, c: &Comparison, alpha: &mut f64) {
        let short = |alg: &str| alg.parse::<Algorithm>().map_or(alg.to_string(), |a| a.label().to_string());
        ui.horizontal(|ui| {
            ui.strong("Pairs: which colony is better").on_hover_text(
                "Two-sided Mann–Whitney U test on the runs' ratios, Holm's correction over the pairs of each metric, and the Vargha–Delaney A₁₂ (below 0.5: the first colony's ratios tend to be lower, i.e. better)",
            );
            ui.label("significant at α =");
            for a in ALPHAS {
                ui.selectable_value(alpha, a, format!("{a}"))
                    .on_hover_text(format!("A difference counts when Holm's p ≤ {a} (compare --significance {a})"));
            }
        });
        let alpha = *alpha;
        let ci = |v: Option<[f64; 2]>| v.map_or_else(|| "—".to_string(), |[lo, hi]| format!("[{lo:.4}, {hi:.4}]"));
        for a in &c.algorithms {
            ui.label(format!(
                "{}: 95 % interval of the mean length ratio {}, of the mean cost ratio {} (bootstrap)",
                short(&a.algorithm),
                ci(a.mean_ratio_ci),
                ci(a.mean_cost_ratio_ci)
            ));
        }
        let pairs = c.pairs(alpha);
        if pairs.is_empty() {
            ui.weak("No pair to test: compare at least two colonies that found routes.");
            return;
        }
        egui::Grid::new("pairs").striped(true).num_columns(8).show(ui, |ui| {
            for h in ["Metric", "A", "B", "Better", "p", "Holm p", "A₁₂", "Magnitude"] {
                ui.strong(h);
            }
            ui.end_row();
            for t in &pairs {
                ui.label(if t.metric == "ratio" { "length ratio" } else { "cost ratio" });
                ui.label(short(&t.a));
                ui.label(short(&t.b));
                ui.label(t.better.as_deref().map_or_else(|| "neither".to_string(), short));
                ui.label(format!("{:.4}", t.p_value));
                let holm = egui::RichText::new(format!("{:.4}", t.p_holm));
                ui.label(if t.significant { holm.strong() } else { holm }).on_hover_text(if t.significant {
                    format!("significant at α = {alpha}")
                } else {
                    format!("not significant at α = {alpha}")
                });
                ui.label(format!("{:.3}", t.a12));
                ui.label(t.magnitude.name());
                ui.end_row();
            }
        });
    }

    fn ablation_table(ui: &mut egui::Ui, c: &Ablation) {
        ui.strong("Ablation: the ants alone, then one helper added per row");
        query_header(ui, &c.query, c.runs_per_row, "row");
        egui::Grid::new("ablation").striped(true).num_columns(11).show(ui, |ui| {
            ui.strong("Row");
            ui.strong("Colony");
            ui.strong("Success");
            ui.strong("Mean ratio");
            ui.strong("Worst ratio");
            ui.strong("Mean cost ratio");
            ui.strong("Worst cost ratio");
            ui.strong("Mean ms");
            ui.strong("Epochs to best");
            learning_headers(ui);
            ui.end_row();
            for r in &c.ablation {
                let alg: Option<Algorithm> = r.result.algorithm.parse().ok();
                let text = egui::RichText::new(&r.row);
                ui.label(alg.map_or(text.clone(), |a| text.color(colour(a))));
                ui.label(&r.result.label);
                figures_cells(ui, &r.result);
                ui.end_row();
            }
        });
    }

    fn convergence(ui: &mut egui::Ui, c: &Comparison) {
        ui.label("Mean best-so-far cost per epoch (lower is better)");
        let curves = curves(c);
        let last = curves.iter().flat_map(|(_, p)| p.last()).map(|p| p[0]).fold(2.0, f64::max);
        let height = 240.0;
        // egui_plot fades out tick labels closer than about 60 px, so ask for fewer marks than fit.
        let x_ticks = (ui.available_width() / 75.0).floor().max(2.0) as usize;
        let y_ticks = (height / 45.0) as usize;
        Plot::new("compare_convergence")
            .height(height)
            .legend(Legend::default().follow_insertion_order(true))
            .x_axis_label("epoch")
            .y_axis_label("mean best-so-far cost")
            .include_x(1.0)
            .include_x(last)
            .x_grid_spacer(move |input: GridInput| plots::epoch_marks(input.bounds, x_ticks))
            .y_grid_spacer(move |input: GridInput| plots::nice_marks(input.bounds, y_ticks, 1e-3))
            .allow_scroll(false)
            .show(ui, |p| {
                for (alg, points) in curves {
                    p.line(Line::new(alg.label(), PlotPoints::from(points)).color(colour(alg)).width(2.0));
                }
            });
    }

    fn table(ui: &mut egui::Ui, results: &[(Algorithm, Experiment)], labels: &[String]) {
        egui::Grid::new("stats").striped(true).num_columns(results.len() + 1).show(ui, |ui| {
            ui.strong("Statistic");
            for (i, (a, _)) in results.iter().enumerate() {
                ui.strong(labels.get(i).map_or(a.label(), String::as_str));
            }
            ui.end_row();
            type Row = (&'static str, fn(&Experiment) -> String);
            let rows: [Row; 17] = [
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
                ("Best cost", |e| {
                    let s = &e.summary;
                    match (&s.cost_reference, &s.cost_reference_error) {
                        (Some(b), _) => format!("{:.3} ({})", b.best_cost, bound_text(b)),
                        (None, Some(_)) => "none".into(),
                        (None, None) => "—".into(),
                    }
                }),
                ("Mean cost ratio", |e| ratio_text(e.summary.mean_cost_ratio)),
                ("Worst cost ratio", |e| ratio_text(e.summary.worst_cost_ratio)),
                ("Improvement", |e| improvement_text(e.summary.learning.improvement)),
                ("Within 1 % after", |e| within_text(&e.summary.learning)),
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
            charts.push(BarChart::new(alg.label(), bars).color(colour(*alg)));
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

/// The learning columns' headers, with what they mean.
fn learning_headers(ui: &mut egui::Ui) {
    ui.strong("Improvement").on_hover_text(
        "Mean of 1 − final length / the shortest route of the first epoch's ants: how much the colony learned beyond its first walks",
    );
    ui.strong("Within 1 % after").on_hover_text(
        "Mean first epoch (counted from 1) whose shortest route so far is within 1 % of the shortest route, over the runs that got there (how many in brackets)",
    );
}

/// A comparison row's figures after its name: success, ratios, time, epochs and learning.
fn figures_cells(ui: &mut egui::Ui, a: &crate::compare::AlgorithmResult) {
    ui.label(format!("{} / {}", a.success, a.runs));
    ui.label(ratio_text(a.mean_ratio));
    ui.label(ratio_text(a.worst_ratio));
    ui.label(ratio_text(a.mean_cost_ratio));
    ui.label(ratio_text(a.worst_cost_ratio));
    ui.label(format!("{:.2}", a.mean_ms));
    ui.label(a.epochs_to_best.map_or_else(|| "—".to_string(), |e| format!("{e:.1}")));
    ui.label(improvement_text(a.learning.improvement));
    ui.label(within_text(&a.learning));
}

/// An improvement in percent, or "—".
fn improvement_text(v: Option<f64>) -> String {
    v.map_or_else(|| "—".to_string(), |v| format!("{:.1} %", 100.0 * v))
}

/// The mean epoch of getting within 1 % of the shortest route, and how many runs did.
fn within_text(l: &experiment::LearningSummary) -> String {
    match l.epochs_to_within_1pct {
        Some(e) => format!("{e:.1} epochs ({} runs)", l.reached_within_1pct),
        None => "never".to_string(),
    }
}

/// A ratio with four decimals, or "—".
fn ratio_text(v: Option<f64>) -> String {
    v.map_or_else(|| "—".to_string(), |v| format!("{v:.4}"))
}

/// "exact", or the bound below every route.
fn bound_text(b: &crate::experiment::BestCost) -> String {
    if b.exact { "exact".into() } else { format!("every route ≥ {:.3}", b.lower_bound) }
}

/// The query's line above a table (`runs` per `per`: "algorithm" or "row") and its best cost.
fn query_header(ui: &mut egui::Ui, q: &crate::compare::Query, runs: usize, per: &str) {
    ui.label(format!(
        "{}: {runs} runs per {per} from seed {}; shortest route {:.2} cells",
        q.map, q.seed, q.optimal_length
    ));
    best_cost_line(ui, q.cost_reference.as_ref(), q.cost_reference_error.as_deref());
}

/// The query's best cost beside the table, or why there is none.
fn best_cost_line(ui: &mut egui::Ui, best: Option<&crate::experiment::BestCost>, error: Option<&str>) {
    match (best, error) {
        (Some(b), _) => {
            ui.label(format!(
                "Best cost {:.3} ({}) over {} Pareto routes, in {:.0} ms",
                b.best_cost,
                bound_text(b),
                b.front_size,
                b.elapsed_ms
            ))
            .on_hover_text("The least cost (length + fuzzy weight) over the exact Pareto front of length and effort: the cost ratios are measured beside it");
        }
        (None, Some(e)) => {
            ui.colored_label(ui.visuals().warn_fg_color, format!("No best cost, so no cost ratios: {e}"));
        }
        (None, None) => {}
    }
}
