//! The convergence plot: best and mean cost per epoch.

use egui_plot::{Legend, Line, Plot, PlotPoints, VLine};

use crate::aco::EpochRecord;

/// The convergence panel.
#[derive(Default)]
pub struct ConvergencePanel;

impl ConvergencePanel {
    /// Draws best, mean and best-so-far cost per epoch; marks the shown epoch.
    pub fn ui(&mut self, ui: &mut egui::Ui, epochs: &[EpochRecord], shown: usize) {
        ui.label("Route cost per epoch (lower is better).");
        if epochs.is_empty() {
            ui.weak("No run yet.");
        }
        let series = |f: fn(&EpochRecord) -> Option<f64>| -> PlotPoints<'static> {
            epochs.iter().filter_map(|e| f(e).map(|v| [e.epoch as f64 + 1.0, v])).collect()
        };
        Plot::new("convergence")
            .legend(Legend::default())
            .x_axis_label("epoch")
            .y_axis_label("cost")
            .height(ui.available_height().clamp(160.0, 320.0))
            .show(ui, |p| {
                p.line(Line::new("best of epoch", series(|e| e.best_cost)).width(2.0));
                p.line(Line::new("mean of epoch", series(|e| e.mean_cost)));
                p.line(Line::new("best so far", series(|e| e.best_so_far)).style(egui_plot::LineStyle::dashed_loose()));
                if !epochs.is_empty() {
                    p.vline(VLine::new("shown epoch", shown as f64 + 1.0).color(egui::Color32::GRAY));
                }
            });
    }
}
