//! A grid map with routes, a trajectory and markers: [`MapView`], drawn by [`draw_map`].

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::marks::{MarkerShape, draw_mark, font_sizes, legend_size};
use super::{Area, INFLATED, INK, Key, OBSTACLE, PlotError, RGBColor, draw_err, draw_legend, heat};
use crate::map::{CSpace, Cell, GridMap};

/// Where the legend of a [`MapView`] goes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LegendAt {
    /// In a column right of the map (the default).
    #[default]
    Right,
    /// In a strip below the map.
    Below,
    /// No legend.
    None,
}

/// A point of the map frame in cm (origin at the top-left corner of cell (0, 0), as
/// [`crate::map::cell_centre_cm`]) in the cell coordinates the drawings use (cell centres at whole
/// numbers), for a driven trajectory or the robot's pose.
pub fn cm_to_cells((x_cm, y_cm): (f64, f64), cell_cm: f64) -> (f64, f64) {
    (x_cm / cell_cm - 0.5, y_cm / cell_cm - 0.5)
}

/// A labelled line through points in cell coordinates (`x` the column, `y` the row from the top;
/// cell centres are whole numbers): a route, a driven trajectory. The same type as a chart's
/// [`Series`](super::chart::Series), with constructors for maps.
pub type Polyline = super::chart::Series;

impl Polyline {
    /// A route through cell centres, 3 px wide.
    pub fn route(label: impl Into<String>, cells: &[Cell], color: RGBColor) -> Self {
        let points = cells.iter().map(|&(x, y)| (f64::from(x), f64::from(y))).collect();
        Self::new(label, points, color).width(3)
    }

    /// A line through points in cells (a driven trajectory, see [`cm_to_cells`]), 2 px wide.
    pub fn trajectory(label: impl Into<String>, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Self::new(label, points, color).width(2)
    }
}

/// Labelled points of one kind: the start, the target, the robot, new obstacle cells.
#[derive(Clone, Debug, PartialEq)]
pub struct Marker {
    /// The legend text (empty: not in the legend).
    pub label: String,
    /// Where, in cells.
    pub points: Vec<(f64, f64)>,
    /// The shape.
    pub shape: MarkerShape,
    /// The colour.
    pub color: RGBColor,
    /// The radius in pixels (not used by [`MarkerShape::Cell`]).
    pub size: u32,
}

fn cell_point(c: Cell) -> (f64, f64) {
    (f64::from(c.0), f64::from(c.1))
}

impl Marker {
    /// Markers of `shape` and `color` at `points` (in cells), 7 px.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, shape: MarkerShape, color: RGBColor) -> Self {
        Self { label: label.into(), points, shape, color, size: 7 }
    }

    /// The start cell: a green circle.
    pub fn start(c: Cell) -> Self {
        Self::new("start", vec![cell_point(c)], MarkerShape::Circle, super::GREEN)
    }

    /// The target cell: a red diamond.
    pub fn target(c: Cell) -> Self {
        Self::new("target", vec![cell_point(c)], MarkerShape::Diamond, super::RED)
    }

    /// The robot at a position in cells: a purple triangle.
    pub fn robot(at: (f64, f64)) -> Self {
        Self::new("robot", vec![at], MarkerShape::Triangle, super::PURPLE)
    }

    /// Obstacle cells that appeared during the run: the cells filled red.
    pub fn new_obstacles(cells: &[Cell]) -> Self {
        Self::new("new obstacle", cells.iter().map(|&c| cell_point(c)).collect(), MarkerShape::Cell, super::RED)
    }

    /// The same markers with another legend text.
    #[must_use]
    pub fn label(mut self, label: impl Into<String>) -> Self {
        self.label = label.into();
        self
    }

    /// The same markers, `size` pixels in radius.
    #[must_use]
    pub fn size(mut self, size: u32) -> Self {
        self.size = size.max(2);
        self
    }
}

/// A grid map to draw: free and obstacle cells, optionally the C-space inflation and a pheromone
/// heat layer, labelled lines and markers, a legend and a title.
///
/// Cells are square; `x` runs right and `y` down from the top-left cell `(0, 0)`, as in the map
/// files and the window. Layers are drawn in this order: cells, inflation, pheromone, lines (in
/// the order given), markers (in the order given).
#[derive(Clone, Debug)]
pub struct MapView<'a> {
    /// The title above the map.
    pub title: String,
    /// The map.
    pub map: &'a GridMap,
    /// Shade the cells where the robot centre cannot stand (obstacles inflated by its radius).
    pub cspace: Option<&'a CSpace>,
    /// A pheromone value per cell, row-major (drawn on a log scale over the free cells).
    pub pheromone: Option<&'a [f64]>,
    /// The lines.
    pub lines: Vec<Polyline>,
    /// The markers.
    pub markers: Vec<Marker>,
    /// Where the legend goes.
    pub legend: LegendAt,
}

impl<'a> MapView<'a> {
    /// The map with a title and nothing on it.
    pub fn new(title: impl Into<String>, map: &'a GridMap) -> Self {
        Self {
            title: title.into(),
            map,
            cspace: None,
            pheromone: None,
            lines: Vec::new(),
            markers: Vec::new(),
            legend: LegendAt::Right,
        }
    }

    /// With the C-space inflation shaded.
    #[must_use]
    pub fn cspace(mut self, cspace: &'a CSpace) -> Self {
        self.cspace = Some(cspace);
        self
    }

    /// With a pheromone heat layer (one value per cell; ignored if the length does not match).
    #[must_use]
    pub fn pheromone(mut self, tau: &'a [f64]) -> Self {
        self.pheromone = Some(tau);
        self
    }

    /// With one more line.
    #[must_use]
    pub fn line(mut self, line: Polyline) -> Self {
        self.lines.push(line);
        self
    }

    /// With one more set of markers.
    #[must_use]
    pub fn marker(mut self, marker: Marker) -> Self {
        self.markers.push(marker);
        self
    }

    /// With the legend at `at`.
    #[must_use]
    pub fn legend(mut self, at: LegendAt) -> Self {
        self.legend = at;
        self
    }

    /// The legend entries: the layers shown, then every labelled line and marker.
    fn keys(&self, inflated: bool, pheromone: bool) -> Vec<(Key, String)> {
        let mut keys = Vec::new();
        if self.map.obstacle_count() > 0 {
            keys.push((Key::Swatch(OBSTACLE), "obstacle".to_string()));
        }
        if inflated {
            keys.push((Key::Swatch(INFLATED), "no room for the robot".to_string()));
        }
        if pheromone {
            keys.push((Key::Swatch(heat(0.85)), "pheromone (log scale)".to_string()));
        }
        for l in self.lines.iter().filter(|l| !l.label.is_empty()) {
            keys.push((Key::Line { color: l.color, width: l.width, dashed: l.dashed }, l.label.clone()));
        }
        for m in self.markers.iter().filter(|m| !m.label.is_empty()) {
            let key = if m.shape == MarkerShape::Cell {
                Key::Swatch(m.color)
            } else {
                Key::Mark { shape: m.shape, color: m.color }
            };
            keys.push((key, m.label.clone()));
        }
        keys
    }
}

/// Draws a map on `area`: the title on top, the map with square cells, the legend beside or
/// below it.
///
/// # Errors
/// [`PlotError::Empty`] for a map without cells, [`PlotError::Draw`] if the area is too small.
pub fn draw_map(area: &Area<'_>, view: &MapView<'_>) -> Result<(), PlotError> {
    super::ensure_font()?;
    let map = view.map;
    let (mw, mh) = (map.width(), map.height());
    if mw == 0 || mh == 0 {
        return Err(PlotError::Empty(format!("the map '{}' has no cells", map.name())));
    }
    let (aw, ah) = area.dim_in_pixel();
    let (title_px, label_px) = font_sizes(aw, ah);
    let area = area.titled(&view.title, (super::FONT, title_px).into_font().color(&INK)).map_err(draw_err)?;
    let (aw, ah) = area.dim_in_pixel();

    let obstacles = map.obstacles();
    let free = view.cspace.filter(|c| c.width() == mw && c.height() == mh).map(CSpace::free_mask);
    let inflated = free.is_some_and(|f| f.iter().zip(obstacles).any(|(f, o)| !f && !o));
    let tau = view.pheromone.filter(|p| p.len() == mw * mh);
    let keys = if view.legend == LegendAt::None { Vec::new() } else { view.keys(inflated, tau.is_some()) };
    let legend_px = label_px.saturating_sub(1).max(11);
    let (lw, lh) = legend_size(&area, &keys, legend_px);

    let (map_area, legend_area) = match view.legend {
        LegendAt::Right if !keys.is_empty() => {
            let (a, b) = area.split_horizontally(aw.saturating_sub(lw as u32 + 12));
            (a, Some(b))
        }
        LegendAt::Below if !keys.is_empty() => {
            let (a, b) = area.split_vertically(ah.saturating_sub(lh as u32 + 8));
            (a, Some(b))
        }
        _ => (area.clone(), None),
    };

    // Square cells, centred in the map area.
    let (pw, ph) = map_area.dim_in_pixel();
    let (xlab, ylab) = (label_px * 3 + 4, label_px * 3 + 4);
    let usable_w = pw.saturating_sub(ylab + 16) as f64;
    let usable_h = ph.saturating_sub(xlab + 12) as f64;
    let cell = (usable_w / mw as f64).min(usable_h / mh as f64);
    if cell < 1.0 {
        return Err(PlotError::Draw(format!("{}×{} pixels are too few for a {mw}×{mh} map", pw, ph)));
    }
    let (gw, gh) = ((cell * mw as f64) as u32, (cell * mh as f64) as u32);
    let pad_l = (pw - ylab - gw) / 2;
    let pad_t = (ph - xlab - gh) / 2;
    let mut chart = ChartBuilder::on(&map_area)
        .margin_left(pad_l)
        .margin_right(pw - ylab - gw - pad_l)
        .margin_top(pad_t)
        .margin_bottom(ph - xlab - gh - pad_t)
        .x_label_area_size(xlab)
        .y_label_area_size(ylab)
        .build_cartesian_2d(-0.5..mw as f64 - 0.5, -(mh as f64 - 0.5)..0.5)
        .map_err(draw_err)?;
    // Rows run down: row y is drawn at −y, so the axis marks are whole rows (0, 10, 20, …).
    let flip = |y: f64| -y;
    let label_style = (super::FONT, label_px).into_font().color(&INK);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (cells)")
        .y_desc("y (cells, down)")
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&|v| if v.fract().abs() < 1e-9 { format!("{v:.0}") } else { String::new() })
        .y_label_formatter(&|v| if v.fract().abs() < 1e-9 { format!("{:.0}", flip(*v) + 0.0) } else { String::new() })
        .label_style(label_style.clone())
        .axis_desc_style(label_style)
        .draw()
        .map_err(draw_err)?;

    draw_cells(&mut chart, view, (free, tau), cell)?;
    draw_overlays(&mut chart, view)?;

    if let Some(la) = legend_area {
        let at = match view.legend {
            LegendAt::Below => (((la.dim_in_pixel().0 as i32 - lw) / 2).max(0), 2),
            _ => (4, (pad_t as i32).max(4)),
        };
        draw_legend(&la, at, &keys, legend_px)?;
    }
    Ok(())
}

/// The chart a map is drawn in: x the column, y minus the row.
type MapChart<'a, 'b> = ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The cells: free, obstacle, inflated, the pheromone's heat; a grid when cells are `cell` ≥ 7
/// pixels.
fn draw_cells(
    chart: &mut MapChart<'_, '_>,
    view: &MapView<'_>,
    (free, tau): (Option<&[bool]>, Option<&[f64]>),
    cell: f64,
) -> Result<(), PlotError> {
    let map = view.map;
    let (mw, mh) = (map.width(), map.height());
    let obstacles = map.obstacles();
    let flip = |y: f64| -y;
    chart.plotting_area().fill(&super::FREE).map_err(draw_err)?;
    let norm = tau.map(|p| log_range(p, free.unwrap_or(&[]), obstacles));
    let cell_rect = |x: usize, y: usize, color: RGBColor| {
        let (cx, cy) = (x as f64, flip(y as f64));
        Rectangle::new([(cx - 0.5, cy - 0.5), (cx + 0.5, cy + 0.5)], color.filled())
    };
    let mut rects = Vec::new();
    for y in 0..mh {
        for x in 0..mw {
            let i = y * mw + x;
            let color = if obstacles[i] {
                Some(OBSTACLE)
            } else if free.is_some_and(|f| !f[i]) {
                Some(INFLATED)
            } else if let (Some(p), Some((lo, hi))) = (tau, norm) {
                Some(heat((p[i].max(1e-12).ln() - lo) / (hi - lo).max(1e-9)))
            } else {
                None
            };
            if let Some(c) = color {
                rects.push(cell_rect(x, y, c));
            }
        }
    }
    chart.draw_series(rects).map_err(draw_err)?;
    if cell >= 7.0 {
        let grid = RGBColor(215, 212, 205).stroke_width(1);
        let (x1, y1) = (mw as f64 - 0.5, mh as f64 - 0.5);
        let v = (0..=mw).map(|x| PathElement::new(vec![(x as f64 - 0.5, 0.5), (x as f64 - 0.5, -y1)], grid));
        let h = (0..=mh).map(|y| PathElement::new(vec![(-0.5, 0.5 - y as f64), (x1, 0.5 - y as f64)], grid));
        chart.draw_series(v.chain(h)).map_err(draw_err)?;
    }

    Ok(())
}

/// The routes (solid or dashed) and the markers.
fn draw_overlays(chart: &mut MapChart<'_, '_>, view: &MapView<'_>) -> Result<(), PlotError> {
    let flip = |y: f64| -y;
    for l in &view.lines {
        let pts: Vec<(f64, f64)> = l.points.iter().map(|&(x, y)| (x, flip(y))).collect();
        let style = l.color.stroke_width(l.width);
        if l.dashed {
            let dash = (l.width * 4).max(6);
            chart.draw_series(DashedLineSeries::new(pts, dash, dash * 2 / 3, style)).map_err(draw_err)?;
        } else {
            chart.draw_series(LineSeries::new(pts, style)).map_err(draw_err)?;
        }
    }
    let plot = chart.plotting_area();
    for m in &view.markers {
        for &(x, y) in &m.points {
            if m.shape == MarkerShape::Cell {
                let c = (x, flip(y));
                plot.draw(&Rectangle::new([(c.0 - 0.5, c.1 - 0.5), (c.0 + 0.5, c.1 + 0.5)], m.color.filled()))
                    .map_err(draw_err)?;
                plot.draw(&Rectangle::new([(c.0 - 0.5, c.1 - 0.5), (c.0 + 0.5, c.1 + 0.5)], INK.stroke_width(1)))
                    .map_err(draw_err)?;
            } else {
                draw_mark(plot, (x, flip(y)), m.shape, m.color, m.size as i32)?;
            }
        }
    }

    Ok(())
}

/// `(ln min, ln max)` of a pheromone field over the free cells (all non-obstacle cells when
/// `free` is empty).
pub(crate) fn log_range(tau: &[f64], free: &[bool], obstacles: &[bool]) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (i, &t) in tau.iter().enumerate() {
        let ok = if free.is_empty() { !obstacles[i] } else { free[i] };
        if ok && t.is_finite() {
            lo = lo.min(t);
            hi = hi.max(t);
        }
    }
    if lo > hi { (0.0, 1.0) } else { (lo.max(1e-12).ln(), hi.max(1e-12).ln()) }
}
