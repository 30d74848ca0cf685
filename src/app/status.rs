//! The status bar (hovered cell, map summary, the last message, frame time), frame statistics for
//! benchmarks, and the unsaved-changes dialog.

use std::time::Instant;

use super::document::Document;
use crate::map::Cell;

/// The message line and the frame timing the status bar shows.
#[derive(Default)]
pub struct StatusBar {
    message: Option<(String, bool)>,
    frame_ms: f32,
    /// Smoothed interval between frames (ms).
    interval_ms: f32,
    last_frame: Option<Instant>,
    /// `ACOTC_FRAME_LOG=1`: redraw continuously and print frame statistics to stderr.
    frame_log: Option<FrameLog>,
}

/// What the status bar describes besides its own state.
pub struct StatusView<'a> {
    /// The hovered cell.
    pub hover: Option<Cell>,
    /// The latest pheromone per cell.
    pub pheromone: Option<&'a [f64]>,
}

impl StatusBar {
    /// The message shown, if any.
    pub fn message(&self) -> Option<&str> {
        self.message.as_ref().map(|m| m.0.as_str())
    }

    /// The message is an error.
    pub fn is_error(&self) -> bool {
        self.message.as_ref().is_some_and(|m| m.1)
    }

    /// Shows a note.
    pub fn info(&mut self, text: impl Into<String>) {
        self.message = Some((text.into(), false));
    }

    /// Shows an error.
    pub fn error(&mut self, text: impl Into<String>) {
        self.message = Some((text.into(), true));
    }

    /// Clears the message.
    pub fn clear(&mut self) {
        self.message = None;
    }

    /// Shows the outcome of a part's action: a note, nothing, or an error.
    pub fn show<E: std::fmt::Display>(&mut self, outcome: Result<Option<String>, E>) {
        match outcome {
            Ok(Some(note)) => self.info(note),
            Ok(None) => {}
            Err(e) => self.error(e.to_string()),
        }
    }

    /// Logs frame statistics to stderr from now on; `continuous`: redraw every frame as well.
    pub fn log_frames(&mut self, continuous: bool) {
        self.frame_log = Some(FrameLog { continuous, ..FrameLog::default() });
    }

    /// Frame statistics are logged with continuous redrawing.
    pub fn redraws_continuously(&self) -> bool {
        self.frame_log.as_ref().is_some_and(|l| l.continuous)
    }

    /// Records a frame that started at `t0` and ends now; `what` names the activity in the log.
    pub fn frame_done(&mut self, t0: Instant, what: &str) {
        let now = Instant::now();
        self.frame_ms = (now - t0).as_secs_f32() * 1e3;
        let interval = self.last_frame.map(|l| (t0 - l).as_secs_f32() * 1e3);
        if let Some(i) = interval {
            self.interval_ms = if self.interval_ms == 0.0 { i } else { self.interval_ms * 0.9 + i * 0.1 };
        }
        self.last_frame = Some(t0);
        if let Some(log) = &mut self.frame_log {
            log.record(self.frame_ms, interval, what);
        }
    }

    /// Draws the bar.
    pub fn ui(&self, ui: &mut egui::Ui, doc: &mut Document, view: &StatusView<'_>) {
        let obstacles = doc.obstacle_count();
        let map = doc.map();
        ui.horizontal(|ui| {
            match view.hover {
                Some(c) => {
                    let what = if map.is_obstacle(c) {
                        "obstacle"
                    } else if !doc.cspace().is_free(c) {
                        "too close to an obstacle"
                    } else {
                        "free"
                    };
                    let tau = view
                        .pheromone
                        .filter(|p| p.len() == map.len())
                        .map(|p| format!(", τ = {:.4}", p[map.index(c)]))
                        .unwrap_or_default();
                    ui.monospace(format!("cell ({}, {}): {what}{tau}", c.0, c.1));
                }
                None => {
                    ui.monospace("cell —");
                }
            }
            ui.separator();
            ui.label(format!(
                "{} · {} × {} · {obstacles} obstacles · radius {} · {}",
                map.name(),
                map.width(),
                map.height(),
                map.robot_radius(),
                map.moves().label()
            ));
            if doc.is_dirty() {
                ui.label("· modified");
            }
            ui.separator();
            if let Some((m, is_err)) = &self.message {
                if *is_err {
                    ui.colored_label(ui.visuals().error_fg_color, m);
                } else {
                    ui.label(m);
                }
            }
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                ui.weak(format!("frame {:.1} ms · every {:.0} ms", self.frame_ms, self.interval_ms))
                    .on_hover_text("Time the app spent building this frame, and the smoothed interval between frames");
            });
        });
    }
}

/// Frame statistics printed every two seconds (`ACOTC_FRAME_LOG=1`, for benchmarks).
#[derive(Default)]
struct FrameLog {
    continuous: bool,
    since: Option<Instant>,
    ui_ms: Vec<f32>,
    interval_ms: Vec<f32>,
}

impl FrameLog {
    fn record(&mut self, ui_ms: f32, interval_ms: Option<f32>, what: &str) {
        let since = *self.since.get_or_insert_with(Instant::now);
        self.ui_ms.push(ui_ms);
        self.interval_ms.extend(interval_ms);
        let secs = since.elapsed().as_secs_f32();
        if secs >= 2.0 {
            eprintln!(
                "frames {} in {secs:.1} s [{what}] ui ms: {} | interval ms: {}",
                self.ui_ms.len(),
                summary(&mut self.ui_ms),
                summary(&mut self.interval_ms)
            );
            *self = Self { continuous: self.continuous, since: Some(Instant::now()), ..Self::default() };
        }
    }
}

/// Mean, median, 95th percentile and maximum of `v` (sorted in place).
fn summary(v: &mut [f32]) -> String {
    v.sort_by(f32::total_cmp);
    let mean = v.iter().sum::<f32>() / v.len().max(1) as f32;
    let at = |q: usize| v.get(v.len() * q / 100).copied().unwrap_or(0.0);
    let max = v.last().copied().unwrap_or(0.0);
    format!("mean {mean:.2} median {:.2} p95 {:.2} max {max:.2}", at(50), at(95))
}

/// The answer to the unsaved-changes dialog.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Confirm {
    /// Save, then go on if the save worked.
    SaveFirst,
    /// Drop the changes and go on.
    Discard,
    /// Do nothing.
    Cancel,
}

/// The unsaved-changes dialog; the answer once the user clicked.
pub fn confirm_dialog(ctx: &egui::Context) -> Option<Confirm> {
    let mut out = None;
    egui::Modal::new(egui::Id::unique("confirm_discard")).show(ctx, |ui| {
        ui.heading("Unsaved changes");
        ui.label("The map has changes that are not saved to a file.");
        ui.add_space(8.0);
        ui.horizontal(|ui| {
            if ui.button("Save first").clicked() {
                out = Some(Confirm::SaveFirst);
            }
            if ui.button("Discard changes").clicked() {
                out = Some(Confirm::Discard);
            }
            if ui.button("Cancel").clicked() {
                out = Some(Confirm::Cancel);
            }
        });
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outcomes_become_notes_or_errors() {
        let mut s = StatusBar::default();
        s.show::<String>(Ok(None));
        assert_eq!(s.message(), None);
        s.show::<String>(Ok(Some("saved".into())));
        assert_eq!((s.message(), s.is_error()), (Some("saved"), false));
        s.show(Err("cannot save: disk full"));
        assert_eq!((s.message(), s.is_error()), (Some("cannot save: disk full"), true));
    }

    #[test]
    fn the_summary_names_the_median() {
        let mut v = vec![5.0, 1.0, 3.0, 2.0, 4.0];
        assert_eq!(summary(&mut v), "mean 3.00 median 3.00 p95 5.00 max 5.00");
    }
}
