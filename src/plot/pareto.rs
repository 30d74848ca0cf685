//! The Pareto front of (length, effort) as a chart ([`ParetoChart`], `acotc pareto --plot`):
//! effort against length, the front as points joined by a step line (the border of what it
//! dominates), iso-cost lines of the fuzzy cost, the best-cost route highlighted, the lower bound
//! in the legend and, when given, the colony's routes as crosses.
//!
//! It only draws: the front, the cost sampled on a grid ([`CostGrid`]) and the colony's routes
//! come from the caller.

use plotters::prelude::*;

use super::chart::contour_segments;
use super::marks::{draw_mark, font_sizes, legend_size};
use super::{Area, INK, Key, MarkerShape, PlotError, RGBColor, draw_err, draw_legend};

/// The cost sampled on a grid of (length, effort), with the levels to draw as iso-cost lines:
/// `cost[ie * lengths.len() + il]` is the cost at `(lengths[il], efforts[ie])`.
#[derive(Clone, Debug, PartialEq)]
pub struct CostGrid {
    /// Sample lengths, increasing.
    pub lengths: Vec<f64>,
    /// Sample efforts, increasing.
    pub efforts: Vec<f64>,
    /// The costs, row-major (`efforts` rows of `lengths` values).
    pub cost: Vec<f64>,
    /// The levels of the iso-cost lines, increasing.
    pub levels: Vec<f64>,
}

/// What [`draw_pareto`] draws.
#[derive(Clone, Debug, PartialEq)]
pub struct ParetoChart {
    /// The title above the chart.
    pub title: String,
    /// The front's `(length, effort)`, by increasing length.
    pub front: Vec<(f64, f64)>,
    /// The best-cost route's `(length, effort)`.
    pub best: (f64, f64),
    /// Its cost `Y`.
    pub best_cost: f64,
    /// The bound `Z` below every route's cost.
    pub lower_bound: f64,
    /// Whether `Y − Z` is within the tolerance (no route is cheaper).
    pub exact: bool,
    /// The colony's routes' `(length, effort)`, one per seed.
    pub colony: Vec<(f64, f64)>,
    /// Iso-cost lines; `None`: none.
    pub iso: Option<CostGrid>,
}

impl ParetoChart {
    /// The plotted ranges `((length lo, hi), (effort lo, hi))`: every point of the front and the
    /// colony, padded; efforts from 0. Sample a [`CostGrid`] over these.
    #[must_use]
    pub fn view(&self) -> ((f64, f64), (f64, f64)) {
        let pts =
            self.front.iter().chain(&self.colony).chain([&self.best]).filter(|p| p.0.is_finite() && p.1.is_finite());
        let (mut l0, mut l1, mut e1) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
        for &(l, e) in pts {
            l0 = l0.min(l);
            l1 = l1.max(l);
            e1 = e1.max(e);
        }
        if l0 > l1 {
            return ((0.0, 1.0), (0.0, 1.0));
        }
        let lpad = ((l1 - l0) * 0.08).max(0.02 * l1.abs()).max(0.5);
        let e1 = if e1 > 0.0 { e1 * 1.12 } else { 1.0 };
        (((l0 - lpad).max(0.0), l1 + lpad), (0.0, e1))
    }
}

/// The colour of iso-cost line `i` of `n` (pale to dark grey-blue as the cost grows).
fn iso_color(i: usize, n: usize) -> RGBColor {
    let t = if n > 1 { i as f64 / (n - 1) as f64 } else { 0.5 };
    super::ramp(&[(0.0, [150.0, 190.0, 220.0]), (1.0, [40.0, 70.0, 110.0])], t)
}

/// The best cost's colour.
const BEST: RGBColor = super::RED;
/// The front's colour.
const FRONT: RGBColor = super::BLUE;
/// The colony's colour.
const COLONY: RGBColor = super::ORANGE;

/// Draws the chart on `area`.
///
/// # Errors
/// [`PlotError::Empty`] for an empty front; [`PlotError::Draw`] if `plotters` fails.
pub fn draw_pareto(area: &Area<'_>, chart: &ParetoChart) -> Result<(), PlotError> {
    super::ensure_font()?;
    if chart.front.is_empty() {
        return Err(PlotError::Empty(format!("'{}' has no front", chart.title)));
    }
    let ((x0, x1), (y0, y1)) = chart.view();
    let (w, h) = area.dim_in_pixel();
    let (title_px, label_px) = font_sizes(w, h);
    let label_style = (super::FONT, label_px).into_font().color(&INK);
    let font_px = label_px.saturating_sub(1).max(11);
    let keys = legend_keys(chart);
    let area = area.titled(&chart.title, (super::FONT, title_px).into_font().color(&INK)).map_err(draw_err)?;
    let (lw, _) = legend_size(&area, &keys, font_px);
    let (main, side) = area.split_horizontally(area.dim_in_pixel().0.saturating_sub(lw as u32 + 12));
    let mut c = ChartBuilder::on(&main)
        .margin(10)
        .x_label_area_size(label_px * 3)
        .y_label_area_size(label_px * 4)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(draw_err)?;
    c.configure_mesh()
        .x_desc("length (cells)")
        .y_desc("effort")
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(215, 215, 215))
        .label_style(label_style.clone())
        .axis_desc_style(label_style)
        .draw()
        .map_err(draw_err)?;

    // Iso-cost lines, the best cost's level dashed in its colour.
    if let Some(g) = &chart.iso
        && g.lengths.len() >= 2
        && g.efforts.len() >= 2
        && g.cost.len() == g.lengths.len() * g.efforts.len()
    {
        for (i, &level) in g.levels.iter().enumerate() {
            let segs = contour_segments(&g.lengths, &g.efforts, &g.cost, level);
            let at_best = (level - chart.best_cost).abs() <= 1e-9 * chart.best_cost.abs().max(1.0);
            let style = if at_best { BEST.stroke_width(2) } else { iso_color(i, g.levels.len()).stroke_width(1) };
            c.draw_series(segs.into_iter().map(|(a, b)| PathElement::new(vec![a, b], style))).map_err(draw_err)?;
        }
    }

    // The front: a step line along the border of what it dominates, then its points.
    let mut steps = Vec::with_capacity(chart.front.len() * 2 + 2);
    let first = chart.front[0];
    steps.push((first.0, y1));
    for (i, &(l, e)) in chart.front.iter().enumerate() {
        if i > 0 {
            steps.push((l, chart.front[i - 1].1));
        }
        steps.push((l, e));
    }
    if let Some(&(_, e)) = chart.front.last() {
        steps.push((x1, e));
    }
    c.draw_series(LineSeries::new(steps, FRONT.stroke_width(2))).map_err(draw_err)?;
    let plot = c.plotting_area();
    for &p in &chart.front {
        draw_mark(plot, p, MarkerShape::Circle, FRONT, 4)?;
    }
    for &p in &chart.colony {
        draw_mark(plot, p, MarkerShape::Cross, COLONY, 5)?;
    }
    draw_mark(plot, chart.best, MarkerShape::Diamond, BEST, 7)?;
    draw_legend(&side, (4, 10), &keys, font_px)?;
    Ok(())
}

/// The legend: the front, the best cost, the bound, the iso-cost levels, the colony.
fn legend_keys(chart: &ParetoChart) -> Vec<(Key, String)> {
    let mut keys = vec![
        (Key::Line { color: FRONT, width: 2, dashed: false }, format!("Pareto front ({} routes)", chart.front.len())),
        (
            Key::Mark { shape: MarkerShape::Diamond, color: BEST },
            format!("best cost Y = {:.3} (length {:.2}, effort {:.2})", chart.best_cost, chart.best.0, chart.best.1),
        ),
    ];
    let bound = if chart.exact {
        format!("lower bound Z = {:.3}: exact", chart.lower_bound)
    } else {
        format!("lower bound Z = {:.3} (Y − Z = {:.3})", chart.lower_bound, chart.best_cost - chart.lower_bound)
    };
    // Text only: the bound is no line of the chart.
    keys.push((Key::Line { color: RGBColor(255, 255, 255), width: 1, dashed: false }, bound));
    if let Some(g) = &chart.iso {
        for (i, &level) in g.levels.iter().enumerate() {
            let at_best = (level - chart.best_cost).abs() <= 1e-9 * chart.best_cost.abs().max(1.0);
            let (color, width) = if at_best { (BEST, 2) } else { (iso_color(i, g.levels.len()), 1) };
            keys.push((Key::Line { color, width, dashed: false }, format!("cost = {level:.3}")));
        }
    }
    if !chart.colony.is_empty() {
        keys.push((
            Key::Mark { shape: MarkerShape::Cross, color: COLONY },
            format!("colony's routes ({} seeds)", chart.colony.len()),
        ));
    }
    keys
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chart() -> ParetoChart {
        let front = vec![(40.0, 6.0), (42.0, 3.0), (45.0, 1.0)];
        let (lengths, efforts): (Vec<f64>, Vec<f64>) =
            ((0..20).map(|i| 38.0 + i as f64).collect(), (0..10).map(|i| i as f64).collect());
        let cost = efforts.iter().flat_map(|e| lengths.iter().map(move |l| l + 2.0 * e)).collect();
        ParetoChart {
            title: "a front".into(),
            front,
            best: (45.0, 1.0),
            best_cost: 47.0,
            lower_bound: 46.5,
            exact: false,
            colony: vec![(44.0, 5.0)],
            iso: Some(CostGrid { lengths, efforts, cost, levels: vec![46.0, 47.0, 50.0] }),
        }
    }

    #[test]
    fn the_view_holds_every_point() {
        let ((l0, l1), (e0, e1)) = chart().view();
        assert!(l0 < 40.0 && l1 > 45.0 && e0 == 0.0 && e1 > 6.0);
    }

    #[test]
    fn a_front_draws_and_an_empty_one_is_an_error() {
        let png = super::super::render_png((800, 500), |a| draw_pareto(a, &chart())).expect("drawn");
        assert_eq!(&png[1..4], b"PNG");
        let empty = ParetoChart { front: Vec::new(), ..chart() };
        assert!(matches!(super::super::render_png((800, 500), |a| draw_pareto(a, &empty)), Err(PlotError::Empty(_))));
    }

    #[test]
    fn contours_of_a_plane() {
        let segs = contour_segments(&[0.0, 1.0, 2.0], &[0.0, 1.0], &[0.0, 1.0, 2.0, 0.0, 1.0, 2.0], 0.5);
        assert_eq!(segs.len(), 1);
        assert!((segs[0].0.0 - 0.5).abs() < 1e-12 && (segs[0].1.0 - 0.5).abs() < 1e-12);
    }
}
