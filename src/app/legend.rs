//! The canvas legend (which line is which route, and the best-cost search's progress or
//! failure) and the best-cost layer's part of a frame.

use egui::{Color32, Rect, Shape, Stroke, Vec2, pos2, vec2};

use super::palette::*;
use crate::map::Cell;

impl<'a> From<super::reference::Status<'a>> for BestCostView<'a> {
    fn from(s: super::reference::Status<'a>) -> Self {
        use super::reference::Status;
        match s {
            Status::Ready(r) => BestCostView::Route(&r.cost.path),
            Status::Computing { labels } => BestCostView::Computing(labels),
            Status::Failed(m) => BestCostView::Failed(m),
            Status::Idle | Status::Stale => BestCostView::None,
        }
    }
}

/// The best-cost layer's part of a frame: its route, when the search for the current task is
/// done, or how far the search is.
#[derive(Clone, Copy, Default)]
pub enum BestCostView<'a> {
    /// No search asked.
    #[default]
    None,
    /// The search runs: labels generated so far.
    Computing(usize),
    /// The best-cost route.
    Route(&'a [Cell]),
    /// Why there is none.
    Failed(&'a str),
}

/// What the legend lists: the route layers that are on and have a route, and the best-cost
/// layer's state when that layer is on.
#[derive(Clone, Copy, Default)]
pub struct LegendRows<'a> {
    /// The colony's best route is shown.
    pub best: bool,
    /// The shortest route is shown.
    pub optimal: bool,
    /// The best-cost layer is on: its route, progress or failure.
    pub best_cost: Option<BestCostView<'a>>,
}

/// The legend of the route layers shown, in the canvas' bottom-left corner: a swatch and a name
/// for each, and the best-cost search's progress or failure. Painted only (no widgets), so it
/// never takes a click or a stroke from the canvas.
pub(super) fn paint_legend(ui: &egui::Ui, painter: &egui::Painter, rect: Rect, shown: LegendRows<'_>) {
    enum Swatch {
        Solid(Color32, f32),
        Dashed(Color32),
        Spinner,
        Error,
    }
    let mut rows: Vec<(Swatch, String)> = Vec::new();
    if shown.best {
        rows.push((Swatch::Solid(BEST, 4.0), "best route (colony)".into()));
    }
    if shown.optimal {
        rows.push((Swatch::Dashed(OPTIMAL), "shortest route".into()));
    }
    if let Some(view) = shown.best_cost {
        match view {
            BestCostView::None => {}
            BestCostView::Route(_) => rows.push((Swatch::Solid(BEST_COST, 2.5), "best cost route".into())),
            BestCostView::Computing(n) => {
                rows.push((Swatch::Spinner, super::reference::progress_text(n)));
            }
            BestCostView::Failed(m) => rows.push((Swatch::Error, format!("no best cost route: {m}"))),
        }
    }
    if rows.is_empty() {
        return;
    }
    let font = egui::FontId::proportional(12.0);
    let text_color = Color32::from_gray(25);
    let (swatch_w, pad, row_h) = (26.0, 6.0, 17.0);
    // Long messages wrap to the canvas' width.
    let wrap = (rect.width() - 16.0 - pad * 3.0 - swatch_w).max(80.0);
    let galleys: Vec<_> = rows
        .iter()
        .map(|(sw, t)| {
            let color = if matches!(sw, Swatch::Error) { REPORTED } else { text_color };
            painter.layout(t.clone(), font.clone(), color, wrap)
        })
        .collect();
    let heights: Vec<f32> = galleys.iter().map(|g| g.size().y.max(row_h)).collect();
    let text_w = galleys.iter().map(|g| g.size().x).fold(0.0, f32::max);
    let size = vec2(pad * 3.0 + swatch_w + text_w, pad * 2.0 + heights.iter().sum::<f32>());
    let frame = Rect::from_min_size(pos2(rect.min.x + 8.0, rect.max.y - 8.0 - size.y), size);
    painter.rect_filled(frame, 4.0, Color32::from_white_alpha(225));
    painter.rect_stroke(frame, 4.0, Stroke::new(1.0, Color32::from_gray(150)), egui::StrokeKind::Inside);
    let mut top = frame.min.y + pad;
    for (((swatch, _), galley), h) in rows.iter().zip(galleys).zip(heights) {
        // The swatch beside the first line of the row.
        let y = top + row_h / 2.0;
        let text_top = top + (row_h - galley.rows.first().map_or(row_h, |r| r.height())).max(0.0) / 2.0;
        top += h;
        let (x0, x1) = (frame.min.x + pad, frame.min.x + pad + swatch_w);
        match swatch {
            Swatch::Solid(c, w) => {
                painter.line_segment([pos2(x0, y), pos2(x1, y)], Stroke::new(*w, *c));
            }
            Swatch::Dashed(c) => {
                painter.extend(Shape::dashed_line(&[pos2(x0, y), pos2(x1, y)], Stroke::new(2.5, *c), 6.0, 4.0));
            }
            Swatch::Spinner => {
                let r = Rect::from_center_size(pos2((x0 + x1) / 2.0, y), Vec2::splat(13.0));
                egui::Spinner::new().size(13.0).color(BEST_COST).paint_at(ui, r);
            }
            Swatch::Error => {
                let c = pos2((x0 + x1) / 2.0, y);
                painter.circle_filled(c, 6.0, REPORTED);
                painter.text(c, egui::Align2::CENTER_CENTER, "!", egui::FontId::proportional(11.0), Color32::WHITE);
            }
        }
        painter.galley(pos2(x1 + pad, text_top), galley, text_color);
    }
}
