//! Line charts ([`LineChart`]) and heat maps of `z = f(x, y)` ([`HeatMap`]).

use plotters::prelude::*;

use super::marks::{MarkerShape, draw_marker_px, font_sizes, legend_size};
use super::{Area, INK, Key, PlotError, RGBColor, draw_err, draw_legend, viridis};

/// One labelled curve of a [`LineChart`].
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// The legend text (empty: not in the legend).
    pub label: String,
    /// The points, in increasing x for a curve.
    pub points: Vec<(f64, f64)>,
    /// The colour.
    pub color: RGBColor,
    /// The width in pixels.
    pub width: u32,
    /// Drawn dashed.
    pub dashed: bool,
    /// Markers along the curve, so that curves on top of each other stay apart ([`Series::marked`]).
    pub marker: Option<SeriesMarker>,
}

/// Markers along a [`Series`]: a shape on every `every`-th point, from point `offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeriesMarker {
    /// The shape.
    pub shape: MarkerShape,
    /// A marker on every this many points (at least 1).
    pub every: usize,
    /// The first point with a marker (curves sharing x values get different offsets, so their
    /// markers do not sit on each other).
    pub offset: usize,
}

impl Series {
    /// A solid curve, 2 px wide.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Self { label: label.into(), points, color, width: 2, dashed: false, marker: None }
    }

    /// The same curve with `shape` markers on every `every`-th point from point `offset`.
    #[must_use]
    pub fn marked(mut self, shape: MarkerShape, every: usize, offset: usize) -> Self {
        self.marker = Some(SeriesMarker { shape, every: every.max(1), offset });
        self
    }

    /// The same curve, dashed.
    #[must_use]
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }

    /// The same curve, `width` pixels wide.
    #[must_use]
    pub fn width(mut self, width: u32) -> Self {
        self.width = width.max(1);
        self
    }
}

/// A line chart: curves over shared axes, a title, axis labels and a legend.
#[derive(Clone, Debug, PartialEq)]
pub struct LineChart {
    /// The title above the chart.
    pub title: String,
    /// The x axis label.
    pub x_label: String,
    /// The y axis label.
    pub y_label: String,
    /// The curves, drawn in order.
    pub series: Vec<Series>,
    /// The x range; `None`: the data's.
    pub x_range: Option<(f64, f64)>,
    /// The y range; `None`: the data's, padded by 5 %.
    pub y_range: Option<(f64, f64)>,
    /// Where the legend goes.
    pub legend: ChartLegend,
}

/// Where the legend of a [`LineChart`] goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ChartLegend {
    /// In a corner of the plotting area: `right` or left, `top` or bottom.
    Inside {
        /// The right corners.
        right: bool,
        /// The top corners.
        top: bool,
    },
    /// In a column right of the chart.
    Outside,
    /// No legend.
    None,
}

impl LineChart {
    /// A chart with a title and axis labels, no curves yet, the legend at the upper right.
    pub fn new(title: impl Into<String>, x_label: impl Into<String>, y_label: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            x_range: None,
            y_range: None,
            legend: ChartLegend::Inside { right: true, top: true },
        }
    }

    /// With one more curve.
    #[must_use]
    pub fn series(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }

    /// With the legend at `at`.
    #[must_use]
    pub fn legend(mut self, at: ChartLegend) -> Self {
        self.legend = at;
        self
    }

    /// With fixed axis ranges.
    #[must_use]
    pub fn ranges(mut self, x: Option<(f64, f64)>, y: Option<(f64, f64)>) -> Self {
        self.x_range = x;
        self.y_range = y;
        self
    }

    /// The data's ranges: `(x0, x1, y0, y1)`, or `None` without a finite point.
    fn data_range(&self) -> Option<(f64, f64, f64, f64)> {
        let pts = self.series.iter().flat_map(|s| s.points.iter()).filter(|p| p.0.is_finite() && p.1.is_finite());
        pts.fold(None, |acc, &(x, y)| match acc {
            None => Some((x, x, y, y)),
            Some((a, b, c, d)) => Some((a.min(x), b.max(x), c.min(y), d.max(y))),
        })
    }
}

/// Widens an empty range `(a, a)` so an axis can be drawn.
fn nonempty((a, b): (f64, f64), pad: f64) -> (f64, f64) {
    if b > a { (a, b) } else { (a - pad, b + pad) }
}

/// Draws a line chart on `area`.
///
/// # Errors
/// [`PlotError::Empty`] when no curve has a finite point; [`PlotError::Draw`] if `plotters` fails.
pub fn draw_line_chart(area: &Area<'_>, chart: &LineChart) -> Result<(), PlotError> {
    super::ensure_font()?;
    let (x0, x1, y0, y1) =
        chart.data_range().ok_or_else(|| PlotError::Empty(format!("'{}' has no finite points", chart.title)))?;
    let xr = nonempty(chart.x_range.unwrap_or((x0, x1)), 0.5);
    let yr = chart.y_range.unwrap_or_else(|| {
        let pad = ((y1 - y0) * 0.05).max(1e-9);
        (y0 - pad, y1 + pad)
    });
    let yr = nonempty(yr, 0.5);
    let (w, h) = area.dim_in_pixel();
    let (title_px, label_px) = font_sizes(w, h);
    let label_style = (super::FONT, label_px).into_font().color(&INK);
    let font_px = label_px.saturating_sub(1).max(11);
    let keys: Vec<(Key, String)> = chart
        .series
        .iter()
        .filter(|s| !s.label.is_empty())
        .map(|s| {
            let key = match s.marker {
                Some(m) => Key::LineMark { color: s.color, width: s.width, dashed: s.dashed, shape: m.shape },
                None => Key::Line { color: s.color, width: s.width, dashed: s.dashed },
            };
            (key, s.label.clone())
        })
        .collect();
    let area = area.titled(&chart.title, (super::FONT, title_px).into_font().color(&INK)).map_err(draw_err)?;
    let (lw, lh) = legend_size(&area, &keys, font_px);
    let (main, side) = if chart.legend == ChartLegend::Outside && !keys.is_empty() {
        let (a, b) = area.split_horizontally(area.dim_in_pixel().0.saturating_sub(lw as u32 + 12));
        (a, Some(b))
    } else {
        (area.clone(), None)
    };
    let mut c = ChartBuilder::on(&main)
        .margin(10)
        .x_label_area_size(label_px * 3)
        .y_label_area_size(label_px * 4)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(draw_err)?;
    c.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(205, 205, 205))
        .label_style(label_style.clone())
        .axis_desc_style(label_style)
        .draw()
        .map_err(draw_err)?;
    for s in &chart.series {
        let style = s.color.stroke_width(s.width);
        let pts = s.points.iter().copied().filter(|p| p.0.is_finite() && p.1.is_finite());
        if s.dashed {
            let dash = (s.width * 4).max(6);
            c.draw_series(DashedLineSeries::new(pts, dash, dash * 2 / 3, style)).map_err(draw_err)?;
        } else {
            c.draw_series(LineSeries::new(pts, style)).map_err(draw_err)?;
        }
    }
    draw_series_markers(&c, &chart.series, (label_px as i32 / 3).max(4))?;
    match (chart.legend, side) {
        (ChartLegend::Inside { right, top }, _) if !keys.is_empty() => {
            let plot = c.plotting_area().strip_coord_spec();
            let (pw, ph) = plot.dim_in_pixel();
            let x = if right { pw as i32 - lw - 8 } else { 8 };
            let y = if top { 8 } else { ph as i32 - lh - 8 };
            draw_legend(&plot, (x.max(0), y.max(0)), &keys, font_px)?;
        }
        (ChartLegend::Outside, Some(side)) => {
            draw_legend(&side, (4, 10), &keys, font_px)?;
        }
        _ => {}
    }
    Ok(())
}

/// Draws the markers of the `series` that have them, `r` pixels in radius, on `c`'s plotting area.
fn draw_series_markers(
    c: &ChartContext<
        '_,
        BitMapBackend<'_>,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    series: &[Series],
    r: i32,
) -> Result<(), PlotError> {
    let plot = c.plotting_area().strip_coord_spec();
    let (bx, by) = c.plotting_area().get_base_pixel();
    for s in series {
        let Some(m) = s.marker else { continue };
        let pts = s.points.iter().filter(|p| p.0.is_finite() && p.1.is_finite());
        for &(x, y) in pts.skip(m.offset).step_by(m.every) {
            let (px, py) = c.backend_coord(&(x, y));
            draw_marker_px(&plot, m.shape, s.color, (px - bx, py - by), r)?;
        }
    }
    Ok(())
}

/// A function of two variables drawn as coloured cells with a colour bar: `z[iy * xs.len() + ix]
/// = f(xs[ix], ys[iy])`.
#[derive(Clone, Debug, PartialEq)]
pub struct HeatMap {
    /// The title above the chart.
    pub title: String,
    /// The x axis label.
    pub x_label: String,
    /// The y axis label.
    pub y_label: String,
    /// The colour bar's label.
    pub z_label: String,
    /// Sample positions along x, increasing.
    pub xs: Vec<f64>,
    /// Sample positions along y, increasing.
    pub ys: Vec<f64>,
    /// The values, row-major (`ys` rows of `xs` values).
    pub z: Vec<f64>,
    /// The colour scale's range; `None`: the values' own.
    pub z_range: Option<(f64, f64)>,
    /// Contour lines at these values (drawn in white).
    pub contours: Vec<f64>,
}

impl HeatMap {
    /// A heat map of a sampled FIS surface ([`crate::fuzzy::surface`]).
    pub fn from_surface(
        title: impl Into<String>,
        s: &crate::fuzzy::Surface,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        z_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            z_label: z_label.into(),
            xs: s.xs.clone(),
            ys: s.ys.clone(),
            z: s.z.clone(),
            z_range: None,
            contours: Vec::new(),
        }
    }
}

/// The cell edges around sample positions: midpoints between neighbours, the ends half a step out
/// (clamped to the first and last sample).
fn edges(v: &[f64]) -> Vec<f64> {
    let mut e = Vec::with_capacity(v.len() + 1);
    e.push(v[0]);
    for w in v.windows(2) {
        e.push((w[0] + w[1]) / 2.0);
    }
    e.push(v[v.len() - 1]);
    e
}

/// Draws a heat map on `area`: the cells, optional contour lines, a colour bar on the right.
///
/// # Errors
/// [`PlotError::Empty`] for fewer than 2×2 samples or a `z` of the wrong length.
pub fn draw_heat_map(area: &Area<'_>, hm: &HeatMap) -> Result<(), PlotError> {
    super::ensure_font()?;
    let (nx, ny) = (hm.xs.len(), hm.ys.len());
    if nx < 2 || ny < 2 || hm.z.len() != nx * ny {
        return Err(PlotError::Empty(format!("'{}': need at least 2×2 samples and one value for each", hm.title)));
    }
    let (lo, hi) = nonempty(
        hm.z_range.unwrap_or_else(|| {
            hm.z.iter()
                .filter(|v| v.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)))
        }),
        0.5,
    );
    if !lo.is_finite() || !hi.is_finite() {
        return Err(PlotError::Empty(format!("'{}' has no finite values", hm.title)));
    }
    let (w, h) = area.dim_in_pixel();
    let (title_px, label_px) = font_sizes(w, h);
    let label_style = (super::FONT, label_px).into_font().color(&INK);
    let area = area.titled(&hm.title, (super::FONT, title_px).into_font().color(&INK)).map_err(draw_err)?;
    let (aw, _) = area.dim_in_pixel();
    let bar_w = label_px * 7 + 30;
    let (main, bar) = area.split_horizontally(aw.saturating_sub(bar_w));
    let (x0, x1) = (hm.xs[0], hm.xs[nx - 1]);
    let (y0, y1) = (hm.ys[0], hm.ys[ny - 1]);
    let mut c = ChartBuilder::on(&main)
        .margin(10)
        .x_label_area_size(label_px * 3)
        .y_label_area_size(label_px * 4)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(draw_err)?;
    c.configure_mesh()
        .disable_mesh()
        .x_desc(&hm.x_label)
        .y_desc(&hm.y_label)
        .label_style(label_style.clone())
        .axis_desc_style(label_style.clone())
        .draw()
        .map_err(draw_err)?;
    let (ex, ey) = (edges(&hm.xs), edges(&hm.ys));
    let span = hi - lo;
    let mut rects = Vec::with_capacity(nx * ny);
    for iy in 0..ny {
        for ix in 0..nx {
            let v = hm.z[iy * nx + ix];
            let color = if v.is_finite() { viridis((v - lo) / span) } else { RGBColor(255, 255, 255) };
            rects.push(Rectangle::new([(ex[ix], ey[iy]), (ex[ix + 1], ey[iy + 1])], color.filled()));
        }
    }
    c.draw_series(rects).map_err(draw_err)?;
    for &level in &hm.contours {
        let segs = contour_segments(&hm.xs, &hm.ys, &hm.z, level);
        let style = RGBColor(255, 255, 255).stroke_width(1);
        c.draw_series(segs.into_iter().map(|(a, b)| PathElement::new(vec![a, b], style))).map_err(draw_err)?;
    }

    // The colour bar.
    let mut b = ChartBuilder::on(&bar)
        .margin_top(10)
        .margin_bottom(10 + label_px * 3)
        .margin_right(label_px * 2 + 6)
        .y_label_area_size(0)
        .right_y_label_area_size(label_px * 4)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(draw_err)?;
    b.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(&hm.z_label)
        .label_style(label_style.clone())
        .axis_desc_style(label_style)
        .draw()
        .map_err(draw_err)?;
    let steps = 100;
    b.draw_series((0..steps).map(|i| {
        let (a, z) = (lo + span * i as f64 / steps as f64, lo + span * (i + 1) as f64 / steps as f64);
        Rectangle::new([(0.0, a), (1.0, z)], viridis((i as f64 + 0.5) / steps as f64).filled())
    }))
    .map_err(draw_err)?;
    Ok(())
}

/// Marching squares: the segments where `z` crosses `level`, in data coordinates.
pub(super) fn contour_segments(xs: &[f64], ys: &[f64], z: &[f64], level: f64) -> Vec<((f64, f64), (f64, f64))> {
    let nx = xs.len();
    let mut out = Vec::new();
    let at = |ix: usize, iy: usize| z[iy * nx + ix];
    let cross = |(xa, ya, za): (f64, f64, f64), (xb, yb, zb): (f64, f64, f64)| {
        let t = if (zb - za).abs() < 1e-15 { 0.5 } else { (level - za) / (zb - za) };
        (xa + (xb - xa) * t, ya + (yb - ya) * t)
    };
    for iy in 0..ys.len().saturating_sub(1) {
        for ix in 0..nx.saturating_sub(1) {
            let c = [
                (xs[ix], ys[iy], at(ix, iy)),
                (xs[ix + 1], ys[iy], at(ix + 1, iy)),
                (xs[ix + 1], ys[iy + 1], at(ix + 1, iy + 1)),
                (xs[ix], ys[iy + 1], at(ix, iy + 1)),
            ];
            if c.iter().any(|p| !p.2.is_finite()) {
                continue;
            }
            let mut pts = Vec::with_capacity(4);
            for k in 0..4 {
                let (a, b) = (c[k], c[(k + 1) % 4]);
                if (a.2 < level) != (b.2 < level) {
                    pts.push(cross(a, b));
                }
            }
            if pts.len() == 2 {
                out.push((pts[0], pts[1]));
            } else if pts.len() == 4 {
                out.push((pts[0], pts[1]));
                out.push((pts[2], pts[3]));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contours_of_a_plane() {
        let xs = [0.0, 1.0, 2.0];
        let ys = [0.0, 1.0];
        let z = [0.0, 1.0, 2.0, 0.0, 1.0, 2.0];
        let segs = contour_segments(&xs, &ys, &z, 0.5);
        assert_eq!(segs.len(), 1);
        let ((ax, _), (bx, _)) = segs[0];
        assert!((ax - 0.5).abs() < 1e-12 && (bx - 0.5).abs() < 1e-12);
    }

    #[test]
    fn edges_are_midpoints() {
        assert_eq!(edges(&[0.0, 1.0, 3.0]), vec![0.0, 0.5, 2.0, 3.0]);
    }

    #[test]
    fn empty_chart_is_an_error() {
        let chart = LineChart::new("t", "x", "y").series(Series::new("a", vec![(f64::NAN, 1.0)], INK));
        let r = super::super::render_png((300, 200), |a| draw_line_chart(a, &chart));
        assert!(matches!(r, Err(PlotError::Empty(_))));
    }
}
