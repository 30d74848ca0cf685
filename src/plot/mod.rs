//! PNG figures drawn with `plotters`: grid maps with routes ([`MapView`]), line charts
//! ([`LineChart`]) and heat maps of a function of two variables ([`HeatMap`]).
//!
//! One drawing path for every front end that writes a picture: `acotc figures` (the paper's
//! Figs. 5–12), `acotc compare --plot`, `acotc exp4 --plot` and `acotc navigate --plot`.
//!
//! A figure is drawn on an [`Area`] (a whole image, or one panel of it after
//! [`Area::split_evenly`](plotters::drawing::DrawingArea::split_evenly)) and turned into PNG bytes
//! by [`render_png`], or written by [`write_png`] (a temporary file renamed into place, so a
//! reader never sees half a file). The text uses the font egui ships, so no system font library
//! is needed, and the same inputs give the same bytes.
//!
//! ```
//! use acotc::map::GridMap;
//! use acotc::plot::{self, Marker, MapView, Polyline};
//! let map = GridMap::new(20, 15).unwrap();
//! let route = [(2, 2), (3, 3), (4, 4), (5, 4), (6, 4)];
//! let view = MapView::new("A route", &map)
//!     .line(Polyline::route("route", &route, plot::BLUE))
//!     .marker(Marker::start(map.start()))
//!     .marker(Marker::target(map.target()));
//! let png = plot::render_png((640, 480), |area| plot::draw_map(area, &view)).unwrap();
//! assert_eq!(&png[1..4], b"PNG");
//! ```

pub mod anim;
mod chart;
mod map;
mod marks;
pub mod pareto;

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

pub use chart::{ChartLegend, HeatMap, LineChart, Series, SeriesMarker, draw_heat_map, draw_line_chart};
pub use map::{LegendAt, MapView, Marker, Polyline, cm_to_cells, draw_map};
pub use marks::MarkerShape;
pub(crate) use marks::draw_marker_px;
pub use plotters::style::RGBColor;

/// Where a figure is drawn: a bitmap, or a part of one.
pub type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// Errors from drawing or writing a figure.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// `plotters` could not draw (a bad range, a text that does not fit).
    #[error("cannot draw the figure: {0}")]
    Draw(String),
    /// There is nothing to draw (no points, an empty map).
    #[error("nothing to plot: {0}")]
    Empty(String),
    /// The embedded font does not load.
    #[error("the embedded font does not load")]
    Font,
    /// The PNG could not be encoded.
    #[error("cannot encode the PNG: {0}")]
    Encode(String),
    /// The file could not be written.
    #[error("{}: cannot write the figure: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

/// A `plotters` error as a [`PlotError`].
pub(crate) fn draw_err(e: impl std::fmt::Display) -> PlotError {
    PlotError::Draw(e.to_string())
}

/// The font family every figure uses.
pub const FONT: &str = "sans-serif";

/// Registers the embedded font (the one egui ships) as [`FONT`]; every draw function calls it.
///
/// # Errors
/// [`PlotError::Font`] when the font data does not parse.
pub fn ensure_font() -> Result<(), PlotError> {
    static DONE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT).is_ok()
    });
    if ok { Ok(()) } else { Err(PlotError::Font) }
}

/// Draws `draw` on a white image of `size` pixels and returns it as PNG bytes.
///
/// # Errors
/// What `draw` returns; [`PlotError::Encode`] if the image cannot be encoded.
pub fn render_png(
    size: (u32, u32),
    draw: impl FnOnce(&Area<'_>) -> Result<(), PlotError>,
) -> Result<Vec<u8>, PlotError> {
    ensure_font()?;
    let (w, h) = size;
    if w == 0 || h == 0 {
        return Err(PlotError::Empty(format!("an image of {w}×{h} pixels")));
    }
    let mut rgb = vec![255u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        draw(&root)?;
        root.present().map_err(draw_err)?;
    }
    let mut png = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new(&mut png);
    image::ImageEncoder::write_image(encoder, &rgb, w, h, image::ExtendedColorType::Rgb8)
        .map_err(|e| PlotError::Encode(e.to_string()))?;
    Ok(png)
}

/// [`render_png`], written to `path` through a temporary file in the same folder and a rename.
///
/// # Errors
/// What drawing returns, or [`PlotError::Write`] naming the file.
pub fn write_png(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&Area<'_>) -> Result<(), PlotError>,
) -> Result<(), PlotError> {
    let png = render_png(size, draw)?;
    write_atomic(path, &png)
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename.
///
/// # Errors
/// [`PlotError::Write`] naming the file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    crate::map::formats::write_atomic(path, bytes).map_err(|e| match e {
        crate::map::MapError::Io { error, .. } => PlotError::Write { path: path.to_path_buf(), source: error },
        other => PlotError::Write { path: path.to_path_buf(), source: std::io::Error::other(other.to_string()) },
    })
}

/// Dark blue: the best route.
pub const BLUE: RGBColor = RGBColor(20, 70, 200);
/// Green: the optimal route, the start.
pub const GREEN: RGBColor = RGBColor(0, 150, 60);
/// Red: the target, new obstacles.
pub const RED: RGBColor = RGBColor(220, 30, 30);
/// Orange: a driven trajectory.
pub const ORANGE: RGBColor = RGBColor(240, 120, 0);
/// Purple.
pub const PURPLE: RGBColor = RGBColor(120, 60, 200);
/// Free cells.
pub const FREE: RGBColor = RGBColor(246, 245, 240);
/// Obstacle cells.
pub const OBSTACLE: RGBColor = RGBColor(48, 52, 64);
/// Cells the robot centre cannot reach (the C-space inflation).
pub const INFLATED: RGBColor = RGBColor(200, 186, 168);
/// Text and frames.
pub const INK: RGBColor = RGBColor(30, 30, 30);

/// A distinct colour for series `i` (the window's ant colours: orange, magenta, cyan, …).
pub fn palette(i: usize) -> RGBColor {
    const P: [RGBColor; 10] = [
        RGBColor(230, 97, 0),
        RGBColor(200, 30, 140),
        RGBColor(0, 160, 190),
        RGBColor(150, 90, 20),
        RGBColor(120, 60, 200),
        RGBColor(210, 170, 0),
        RGBColor(220, 40, 40),
        RGBColor(90, 150, 30),
        RGBColor(240, 120, 170),
        RGBColor(60, 120, 150),
    ];
    P[i % P.len()]
}

/// The colour at `v` in [0, 1] on a piecewise-linear ramp of `(position, [r, g, b])` stops.
pub fn ramp(stops: &[(f64, [f64; 3])], v: f64) -> RGBColor {
    let v = if v.is_finite() { v.clamp(0.0, 1.0) } else { 0.0 };
    for w in stops.windows(2) {
        let ((a, ca), (b, cb)) = (w[0], w[1]);
        if v <= b {
            let t = if b > a { (v - a) / (b - a) } else { 1.0 };
            let c = |k: usize| (ca[k] + (cb[k] - ca[k]) * t).round() as u8;
            return RGBColor(c(0), c(1), c(2));
        }
    }
    let last = stops.last().map_or([0.0; 3], |s| s.1);
    RGBColor(last[0] as u8, last[1] as u8, last[2] as u8)
}

/// The pheromone heat colour for a normalised value in [0, 1] (pale yellow → dark red, as in the
/// window).
pub fn heat(v: f64) -> RGBColor {
    ramp(
        &[
            (0.0, [255.0, 250.0, 205.0]),
            (0.35, [255.0, 205.0, 60.0]),
            (0.7, [240.0, 100.0, 20.0]),
            (1.0, [170.0, 0.0, 30.0]),
        ],
        v,
    )
}

/// The viridis-like colour for a normalised value in [0, 1] (dark blue → yellow, as the window's
/// FIS surface).
pub fn viridis(v: f64) -> RGBColor {
    ramp(
        &[
            (0.0, [68.0, 1.0, 84.0]),
            (0.25, [59.0, 82.0, 139.0]),
            (0.5, [33.0, 145.0, 140.0]),
            (0.75, [94.0, 201.0, 98.0]),
            (1.0, [253.0, 231.0, 37.0]),
        ],
        v,
    )
}

/// One entry of a legend: how it is drawn and its text.
#[derive(Clone, Debug)]
pub(crate) enum Key {
    /// A line sample.
    Line { color: RGBColor, width: u32, dashed: bool },
    /// A line sample with a marker in its middle.
    LineMark { color: RGBColor, width: u32, dashed: bool, shape: MarkerShape },
    /// A marker.
    Mark { shape: MarkerShape, color: RGBColor },
    /// A filled square.
    Swatch(RGBColor),
}

/// Draws a legend box of `entries` with its top-left corner at `at` (pixels in `area`), entries
/// stacked downwards; returns the box's size.
pub(crate) fn draw_legend(
    area: &Area<'_>,
    at: (i32, i32),
    entries: &[(Key, String)],
    font_px: u32,
) -> Result<(i32, i32), PlotError> {
    if entries.is_empty() {
        return Ok((0, 0));
    }
    let font = (FONT, font_px as f64).into_font().color(&INK);
    let row = (font_px as f64 * 1.45).round() as i32;
    let sample = (font_px * 2) as i32;
    let text_w = entries
        .iter()
        .map(|(_, t)| area.estimate_text_size(t, &font).map(|(w, _)| w as i32).unwrap_or(0))
        .max()
        .unwrap_or(0);
    let (w, h) = (sample + text_w + 24, row * entries.len() as i32 + 10);
    let (x0, y0) = at;
    area.draw(&Rectangle::new([(x0, y0), (x0 + w, y0 + h)], WHITE.mix(0.9).filled())).map_err(draw_err)?;
    area.draw(&Rectangle::new([(x0, y0), (x0 + w, y0 + h)], INK.stroke_width(1))).map_err(draw_err)?;
    for (i, (key, text)) in entries.iter().enumerate() {
        let cy = y0 + 5 + row * i as i32 + row / 2;
        let (sx0, sx1) = (x0 + 8, x0 + 8 + sample);
        match *key {
            Key::Line { color, width, dashed } | Key::LineMark { color, width, dashed, .. } => {
                let style = color.stroke_width(width);
                if dashed {
                    let seg = (sample / 5).max(3);
                    let mut x = sx0;
                    while x < sx1 {
                        area.draw(&PathElement::new(vec![(x, cy), ((x + seg).min(sx1), cy)], style))
                            .map_err(draw_err)?;
                        x += 2 * seg;
                    }
                } else {
                    area.draw(&PathElement::new(vec![(sx0, cy), (sx1, cy)], style)).map_err(draw_err)?;
                }
                if let Key::LineMark { shape, .. } = *key {
                    marks::draw_marker_px(area, shape, color, ((sx0 + sx1) / 2, cy), (font_px as i32 / 3).max(4))?;
                }
            }
            Key::Mark { shape, color } => {
                marks::draw_marker_px(area, shape, color, ((sx0 + sx1) / 2, cy), (font_px as i32 / 2).max(4))?;
            }
            Key::Swatch(color) => {
                let s = (font_px as i32 / 2).max(4);
                let c = (sx0 + sx1) / 2;
                area.draw(&Rectangle::new([(c - s, cy - s), (c + s, cy + s)], color.filled())).map_err(draw_err)?;
                area.draw(&Rectangle::new([(c - s, cy - s), (c + s, cy + s)], INK.stroke_width(1)))
                    .map_err(draw_err)?;
            }
        }
        area.draw(&Text::new(text.clone(), (sx1 + 8, cy - font_px as i32 / 2 - 1), font.clone())).map_err(draw_err)?;
    }
    Ok((w, h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_ends_and_middle() {
        let stops = [(0.0, [0.0, 0.0, 0.0]), (1.0, [200.0, 100.0, 50.0])];
        assert_eq!(ramp(&stops, -1.0), RGBColor(0, 0, 0));
        assert_eq!(ramp(&stops, 0.5), RGBColor(100, 50, 25));
        assert_eq!(ramp(&stops, 2.0), RGBColor(200, 100, 50));
        assert_eq!(ramp(&stops, f64::NAN), RGBColor(0, 0, 0));
    }

    #[test]
    fn empty_image_is_an_error() {
        assert!(matches!(render_png((0, 10), |_| Ok(())), Err(PlotError::Empty(_))));
    }

    #[test]
    fn same_drawing_same_bytes() {
        let draw = |a: &Area<'_>| {
            a.draw(&Circle::new((20, 20), 10, RED.filled())).map_err(draw_err)?;
            draw_legend(a, (40, 5), &[(Key::Swatch(BLUE), "blue".into())], 14).map(|_| ())
        };
        let one = render_png((120, 60), draw).unwrap();
        assert_eq!(one, render_png((120, 60), draw).unwrap());
    }
}
