//! The convergence plot: best and mean cost per epoch.

use egui_plot::{GridInput, GridMark, Legend, Line, Plot, PlotPoints, VLine};

use crate::aco::EpochRecord;

/// The convergence panel.
#[derive(Default)]
pub struct ConvergencePanel;

/// Whole-epoch ticks on the x axis: a 1-2-5 step of at least one epoch, about `max_ticks` marks
/// over the visible range (so a 3-epoch run shows 1, 2, 3 and not 1.5, 2.5).
pub fn epoch_marks(bounds: (f64, f64), max_ticks: usize) -> Vec<GridMark> {
    nice_marks(bounds, max_ticks, 1.0)
}

/// Axis marks on a 1-2-5 step of at least `min_step` (a power of ten), at most about `max_ticks`
/// over the visible range. egui_plot fades out the labels of marks closer than about 60 px, so
/// callers derive `max_ticks` from the plot's size to keep every mark labelled.
pub fn nice_marks(bounds: (f64, f64), max_ticks: usize, min_step: f64) -> Vec<GridMark> {
    let (lo, hi) = (bounds.0.min(bounds.1), bounds.0.max(bounds.1));
    let span = (hi - lo).max(min_step);
    let mut step = min_step;
    'outer: for decade in (0..12).map(|k| min_step * 10f64.powi(k)) {
        for m in [1.0, 2.0, 5.0] {
            step = m * decade;
            if span / step <= max_ticks.max(1) as f64 {
                break 'outer;
            }
        }
    }
    // Whole multiples of the step, with a little slack so 0.6 / 0.2 still counts 0.6.
    let (first, last) = ((lo / step - 1e-9).ceil() as i64, (hi / step + 1e-9).floor() as i64);
    (first..=last.min(first + 1000)).map(|k| GridMark { value: k as f64 * step, step_size: step }).collect()
}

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
        let last = epochs.last().map_or(1.0, |e| e.epoch as f64 + 1.0);
        // A flat series (all ants on one route) gets a visible y range, not a 1e-12 wide one.
        let costs = epochs.iter().flat_map(|e| [e.best_cost, e.mean_cost, e.best_so_far]).flatten();
        let (lo, hi) = costs.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
        let pad = if lo.is_finite() { (hi.abs() * 0.02).max((hi - lo) * 0.05).max(1e-3) } else { 0.0 };
        // egui_plot fades out tick labels closer than about 60 px, so ask for fewer marks than fit.
        let max_ticks = (ui.available_width() / 75.0).floor().max(2.0) as usize;
        let mut plot = Plot::new("convergence");
        if lo.is_finite() {
            plot = plot.include_y(lo - pad).include_y(hi + pad);
        }
        plot.legend(Legend::default())
            .x_axis_label("epoch")
            .y_axis_label("cost")
            .include_x(1.0)
            .include_x(last.max(2.0))
            .x_grid_spacer(move |input: GridInput| epoch_marks(input.bounds, max_ticks))
            .x_axis_formatter(|mark, _range| {
                if mark.value >= 0.5 && (mark.value - mark.value.round()).abs() < 1e-6 {
                    format!("{}", mark.value.round() as i64)
                } else {
                    String::new()
                }
            })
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

/// The colour at `v` in [0, 1] on a piecewise-linear ramp of `(position, [r, g, b])` stops
/// (positions increasing from 0 to 1).
pub fn ramp(stops: &[(f32, [f32; 3])], v: f32) -> egui::Color32 {
    let v = v.clamp(0.0, 1.0);
    for w in stops.windows(2) {
        let ((a, ca), (b, cb)) = (w[0], w[1]);
        if v <= b {
            let t = if b > a { (v - a) / (b - a) } else { 1.0 };
            let c = |k: usize| (ca[k] + (cb[k] - ca[k]) * t) as u8;
            return egui::Color32::from_rgb(c(0), c(1), c(2));
        }
    }
    let last = stops.last().map_or([0.0; 3], |s| s.1);
    egui::Color32::from_rgb(last[0] as u8, last[1] as u8, last[2] as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_runs_get_whole_epoch_ticks() {
        let v: Vec<f64> = epoch_marks((0.8, 3.2), 8).iter().map(|m| m.value).collect();
        assert_eq!(v, vec![1.0, 2.0, 3.0]);
        let long = epoch_marks((0.0, 300.0), 8);
        assert!(long.len() <= 8 && long.iter().all(|m| m.value.fract() == 0.0));
        assert_eq!(long[1].value - long[0].value, 50.0);
    }

    #[test]
    fn fractional_ranges_get_a_fractional_step() {
        let v: Vec<f64> = nice_marks((0.0, 0.6), 4, 1e-3).iter().map(|m| m.value).collect();
        assert_eq!(v.len(), 4, "{v:?}");
        assert!((v[1] - v[0] - 0.2).abs() < 1e-9, "{v:?}");
    }
}
