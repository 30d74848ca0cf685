//! The figures of Mode II: a navigation (`navigate --plot`) and Experiment 4 (`exp4 --plot`, the
//! paper's Fig. 12a), drawn through the shared map drawer [`crate::plot`].

use std::path::Path;

use crate::map::{Cell, GridMap};
use crate::plot::{self, MapView, Marker, MarkerShape, PlotError, Polyline};
use crate::robot::exp4::Exp4Report;
use crate::robot::navigator::NavReport;

/// The size of both figures, pixels.
pub const SIZE: (u32, u32) = (800, 800);

/// Points in cm of the map frame as plot points (cells, cell centres at whole numbers).
fn in_cells(points: &[[f64; 2]], cell_cm: f64) -> Vec<(f64, f64)> {
    points.iter().map(|&[x, y]| (x / cell_cm - 0.5, y / cell_cm - 0.5)).collect()
}

/// The driven path's waypoints of a report's last plan, as plot points.
fn last_driven(report: &NavReport) -> Option<Vec<(f64, f64)>> {
    let p = report.paths.last()?;
    let cells: Vec<Cell> = p.cells();
    Some(cells.iter().map(|&(x, y)| (f64::from(x), f64::from(y))).collect())
}

/// Fig. 12a: the known map, the first route, the obstacle that appeared, the replanned route, the
/// drivable path the robot was sent and the trajectory it drove (its odometry and the truth).
///
/// # Errors
/// A [`PlotError`] from drawing or writing `out`.
pub fn exp4_figure(r: &Exp4Report, out: &Path) -> Result<(), PlotError> {
    plot::write_png(out, SIZE, |area| draw_exp4(area, r))
}

/// Draws the figure of [`exp4_figure`] into `area` (also panel (a) of `acotc figures`' Fig. 12).
///
/// # Errors
/// A [`PlotError`] from drawing.
pub fn draw_exp4(area: &plot::Area<'_>, r: &Exp4Report) -> Result<(), PlotError> {
    let cell = r.cell_size_cm;
    let cs = crate::map::CSpace::new(&r.known);
    let title = format!(
        "Experiment 4: an obstacle appears, {} replan{} ({})",
        r.nav.replans,
        if r.nav.replans == 1 { "" } else { "s" },
        if r.nav.reached { "target reached" } else { "target not reached" }
    );
    let mut view = MapView::new(title, &r.known)
        .cspace(&cs)
        .line(Polyline::route("first route", &r.first_route, plot::BLUE).dashed());
    if !r.replanned_route.is_empty() {
        view = view.line(Polyline::route("replanned route", &r.replanned_route, plot::GREEN));
    }
    if let Some(d) = last_driven(&r.nav) {
        view = view.line(Polyline::trajectory("drivable path (waypoints)", d, plot::ORANGE).dashed());
    }
    view = view
        .line(Polyline::trajectory("driven (true)", in_cells(&r.true_trajectory, cell), plot::PURPLE))
        .marker(Marker::new_obstacles(&r.obstacle).label("obstacle that appeared"))
        .marker(Marker::start(r.known.start()))
        .marker(Marker::target(r.known.target()));
    plot::draw_map(area, &view)
}

/// A navigation: the planner's map at the start, the first and the last route, the obstacles
/// the robot reported, the last drivable path, the trajectory from the robot's pose reports (the
/// estimate), the true one where a simulator knows it (`truth`, cm), and the particle filter's
/// clouds where it ran.
///
/// # Errors
/// A [`PlotError`] from drawing or writing `out`.
pub fn navigation_figure(
    start_map: &GridMap,
    r: &NavReport,
    first: &[Cell],
    truth: Option<&[[f64; 2]]>,
    out: &Path,
) -> Result<(), PlotError> {
    let cell = start_map.cell_size_cm();
    let cs = crate::map::CSpace::new(start_map);
    let reported: Vec<Cell> = (0..r.map.len())
        .map(|i| r.map.cell(i))
        .filter(|&c| r.map.is_obstacle(c) && !start_map.is_obstacle(c))
        .collect();
    let title = format!(
        "{}: {}, {}",
        start_map.name(),
        crate::robot::events::count(r.replans, "replan"),
        if r.reached { "target reached" } else { "target not reached" }
    );
    let mut view =
        MapView::new(title, start_map).cspace(&cs).line(Polyline::route("first route", first, plot::BLUE).dashed());
    if let Some(d) = last_driven(r) {
        view = view.line(Polyline::trajectory("last drivable path", d, plot::GREEN));
    }
    if let Some(t) = truth {
        view = view.line(Polyline::trajectory("true path (simulator)", in_cells(t, cell), plot::ORANGE));
    }
    view = view.line(Polyline::trajectory("estimated (pose reports)", in_cells(&r.trajectory, cell), plot::PURPLE));
    let clouds = &r.localization.clouds;
    if !clouds.is_empty() {
        let points: Vec<[f64; 2]> =
            clouds.iter().flat_map(|c| c.points.iter().map(|p| [f64::from(p[0]), f64::from(p[1])])).collect();
        let label = format!("particles ({} clouds)", clouds.len());
        view = view.marker(Marker::new(label, in_cells(&points, cell), MarkerShape::Circle, plot::BLUE).size(2));
    }
    view = view
        .marker(Marker::new_obstacles(&reported).label("reported obstacles"))
        .marker(Marker::start(start_map.start()))
        .marker(Marker::target(start_map.target()));
    plot::write_png(out, SIZE, |area| plot::draw_map(area, &view))
}
