//! What the map drawer and the chart drawer share: the marker shapes and their drawing, the font
//! sizes of an area, and the size a legend takes.

use plotters::prelude::*;

use super::{Area, INK, Key, PlotError, RGBColor, draw_err};

/// How a [`Marker`] is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MarkerShape {
    /// A filled circle.
    Circle,
    /// An open circle (a ring), e.g. around a spot the text refers to.
    Ring,
    /// A filled square.
    Square,
    /// A filled diamond.
    Diamond,
    /// A filled triangle pointing up.
    Triangle,
    /// A cross.
    Cross,
    /// The whole cell filled, with a dark outline (new obstacle cells).
    Cell,
}

/// Font sizes for an area of `h` pixels: (title, labels).
pub(crate) fn font_sizes(w: u32, h: u32) -> (u32, u32) {
    let s = w.min(h) as f64;
    ((s / 24.0).clamp(15.0, 24.0) as u32, (s / 34.0).clamp(12.0, 17.0) as u32)
}

/// The size a legend of `keys` takes (zero for none).
pub(crate) fn legend_size(area: &Area<'_>, keys: &[(Key, String)], font_px: u32) -> (i32, i32) {
    if keys.is_empty() {
        return (0, 0);
    }
    let font = TextStyle::from((super::FONT, font_px as f64).into_font());
    let text_w = keys.iter().map(|(_, t)| area.estimate_text_size(t, &font).map_or(0, |(w, _)| w as i32)).max();
    let row = (font_px as f64 * 1.45).round() as i32;
    ((font_px * 2) as i32 + text_w.unwrap_or(0) + 24, row * keys.len() as i32 + 10)
}

/// Draws one marker of `shape` centred at `at` (in the area's coordinates), radius `r` pixels.
pub(crate) fn draw_mark<C: plotters::coord::CoordTranslate>(
    area: &DrawingArea<BitMapBackend<'_>, C>,
    at: C::From,
    shape: MarkerShape,
    color: RGBColor,
    r: i32,
) -> Result<(), PlotError>
where
    C::From: Clone + 'static,
{
    let fill = color.filled();
    let edge = INK.stroke_width(1);
    let e = || EmptyElement::at(at.clone());
    let res = match shape {
        MarkerShape::Circle => area
            .draw(&(e() + Circle::new((0, 0), r, fill)))
            .and_then(|_| area.draw(&(e() + Circle::new((0, 0), r, edge)))),
        MarkerShape::Ring => area.draw(&(e() + Circle::new((0, 0), r, color.stroke_width(3)))),
        MarkerShape::Square | MarkerShape::Cell => area
            .draw(&(e() + Rectangle::new([(-r, -r), (r, r)], fill)))
            .and_then(|_| area.draw(&(e() + Rectangle::new([(-r, -r), (r, r)], edge)))),
        MarkerShape::Diamond => {
            let d = r + r / 3;
            let pts = vec![(0, -d), (d, 0), (0, d), (-d, 0)];
            area.draw(&(e() + Polygon::new(pts.clone(), fill)))
                .and_then(|_| area.draw(&(e() + PathElement::new([pts.clone(), vec![pts[0]]].concat(), edge))))
        }
        MarkerShape::Triangle => {
            let d = r + r / 3;
            let pts = vec![(0, -d), (d, d * 2 / 3), (-d, d * 2 / 3)];
            area.draw(&(e() + Polygon::new(pts.clone(), fill)))
                .and_then(|_| area.draw(&(e() + PathElement::new([pts.clone(), vec![pts[0]]].concat(), edge))))
        }
        MarkerShape::Cross => area
            .draw(&(e() + PathElement::new(vec![(-r, -r), (r, r)], color.stroke_width(3))))
            .and_then(|_| area.draw(&(e() + PathElement::new(vec![(-r, r), (r, -r)], color.stroke_width(3))))),
    };
    res.map_err(draw_err)
}

/// Draws a marker at a pixel position of `area` (the legend).
pub(crate) fn draw_marker_px(
    area: &Area<'_>,
    shape: MarkerShape,
    color: RGBColor,
    at: (i32, i32),
    r: i32,
) -> Result<(), PlotError> {
    draw_mark(area, at, shape, color, r)
}
