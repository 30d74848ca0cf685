//! The fuzzy panel: the exact Pareto front of (length, effort) with the best-cost route and the
//! colony's epochs moving towards it, the Effort, Distance and Weight membership functions before
//! and after STA (the paper's Figs. 5–7) and the FIS output surface (Figs. 9–10) with the current
//! route marked.

use egui::Color32;
use egui_plot::{Line, LineStyle, MarkerShape, Plot, PlotImage, PlotPoint, Points};

use super::palette::{BEST, BEST_COST};
use super::reference::Status;
use crate::aco::EpochRecord;
use crate::fuzzy::{self, PathCost, Variable};

/// What the front plot shows besides the front.
pub struct FrontView<'a> {
    /// The reference of the current task.
    pub status: Status<'a>,
    /// The run's epochs, when the run was on the current map (else empty).
    pub epochs: &'a [EpochRecord],
    /// The planning session's run number (a new one replaces the epochs).
    pub run: u64,
    /// There are epochs, but of a run on an earlier map.
    pub other_map: bool,
    /// The epoch the replay shows (the latest while a run is followed).
    pub shown: usize,
    /// The run's best route as `[length, effort]`, when it was on the current map.
    pub run_best: Option<[f64; 2]>,
}

/// The colour of the epochs' points on the front plot.
const EPOCH: Color32 = Color32::from_gray(140);
/// The colour of the shown epoch's ring.
const SHOWN: Color32 = Color32::from_rgb(230, 60, 40);

/// A plot marker in the key beside a plot.
enum Key {
    Line(Color32),
    Dot(Color32),
    Diamond(Color32),
    Square(Color32),
    Ring(Color32),
}

/// The key of a plot as rows above it (an in-plot legend would hide the points): each marker
/// and its name one piece, so a row never breaks between them.
fn plot_keys(ui: &mut egui::Ui, keys: &[(Key, String)]) {
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 12.0;
        for (key, name) in keys {
            let galley = egui::WidgetText::from(name.as_str()).into_galley(
                ui,
                Some(egui::TextWrapMode::Extend),
                f32::INFINITY,
                egui::TextStyle::Body,
            );
            let size = egui::vec2(20.0 + galley.size().x, galley.size().y.max(12.0));
            let (rect, _) = ui.allocate_exact_size(size, egui::Sense::hover());
            let p = ui.painter();
            let c = rect.left_center() + egui::vec2(8.0, 0.0);
            match *key {
                Key::Line(col) => {
                    let d = egui::vec2(7.0, 0.0);
                    p.line_segment([c - d, c + d], egui::Stroke::new(1.5, col));
                }
                Key::Dot(col) => {
                    p.circle_filled(c, 3.0, col);
                }
                Key::Diamond(col) => {
                    let d = 5.5;
                    let pts = vec![
                        c + egui::vec2(0.0, -d),
                        c + egui::vec2(d, 0.0),
                        c + egui::vec2(0.0, d),
                        c + egui::vec2(-d, 0.0),
                    ];
                    p.add(egui::Shape::convex_polygon(pts, col, egui::Stroke::NONE));
                }
                Key::Square(col) => {
                    p.rect_filled(egui::Rect::from_center_size(c, egui::Vec2::splat(8.0)), 0.0, col);
                }
                Key::Ring(col) => {
                    p.circle_stroke(c, 5.0, egui::Stroke::new(1.5, col));
                }
            }
            let text_pos = egui::pos2(rect.min.x + 20.0, rect.center().y - galley.size().y / 2.0);
            p.galley(text_pos, galley, ui.visuals().text_color());
        }
    });
}

/// The cheapest route of an epoch as `[length, effort]` (the ant the replay shows it for).
pub fn epoch_point(e: &EpochRecord) -> Option<[f64; 2]> {
    e.ants.iter().filter_map(|a| a.cost).min_by(|a, b| a.cost.total_cmp(&b.cost)).map(|c| [c.length, c.effort])
}

/// Cached samples for one k.
struct Cache {
    k: f64,
    cost: PathCost,
    surface: egui::TextureHandle,
    z_range: (f64, f64),
}

/// The fuzzy panel.
#[derive(Default)]
pub struct FuzzyPanel {
    cache: Option<Cache>,
    epochs: EpochPoints,
}

/// Each epoch's cheapest route as `(epoch index, [length, effort])`, extended as epochs arrive.
#[derive(Default)]
struct EpochPoints {
    run: u64,
    points: Vec<(usize, [f64; 2])>,
    seen: usize,
}

impl EpochPoints {
    /// The points of `epochs` of run `run` (a new run, or fewer epochs than seen, starts over).
    fn update(&mut self, run: u64, epochs: &[EpochRecord]) -> &[(usize, [f64; 2])] {
        if run != self.run || epochs.len() < self.seen {
            *self = EpochPoints { run, ..EpochPoints::default() };
        }
        for (i, e) in epochs.iter().enumerate().skip(self.seen) {
            self.points.extend(epoch_point(e).map(|p| (i, p)));
        }
        self.seen = epochs.len();
        &self.points
    }
}

/// Colour for a surface value `v` in [0, 1] (dark blue → yellow).
fn viridis(v: f64) -> Color32 {
    const STOPS: [(f32, [f32; 3]); 5] = [
        (0.0, [68.0, 1.0, 84.0]),
        (0.25, [59.0, 82.0, 139.0]),
        (0.5, [33.0, 145.0, 140.0]),
        (0.75, [94.0, 201.0, 98.0]),
        (1.0, [253.0, 231.0, 37.0]),
    ];
    super::plots::ramp(&STOPS, v as f32)
}

impl FuzzyPanel {
    fn cache(&mut self, ctx: &egui::Context, k: f64) -> &Cache {
        if self.cache.as_ref().is_none_or(|c| c.k != k) {
            let cost = PathCost::paper(k);
            let s = fuzzy::surface(cost.fis(), 64, 64);
            let (lo, hi) = s.z_range().unwrap_or((0.0, 1.0));
            let span = (hi - lo).max(1e-9);
            let (nx, ny) = (s.xs.len(), s.ys.len());
            let mut px = Vec::with_capacity(nx * ny);
            // Image rows run top-down; the plot's y axis runs bottom-up.
            for iy in (0..ny).rev() {
                for ix in 0..nx {
                    px.push(viridis((s.at(ix, iy).unwrap_or(lo) - lo) / span));
                }
            }
            let img = egui::ColorImage::new([nx, ny], px);
            let surface = ctx.load_texture("fis-surface", img, egui::TextureOptions::LINEAR);
            self.cache = Some(Cache { k, cost, surface, z_range: (lo, hi) });
        }
        self.cache.as_ref().expect("the cache was just filled")
    }

    fn mf_plot(ui: &mut egui::Ui, id: &str, base: &Variable, tuned: &Variable, mark: Option<f64>) {
        let colors = [
            Color32::from_rgb(31, 119, 180),
            Color32::from_rgb(255, 127, 14),
            Color32::from_rgb(44, 160, 44),
            Color32::from_rgb(214, 39, 40),
            Color32::from_rgb(148, 103, 189),
        ];
        let names: Vec<&str> = tuned.terms.iter().map(|t| t.name.as_str()).collect();
        ui.label(format!("{} [{}] (dashed: before STA, solid: after)", tuned.name, names.join(" ")));
        Plot::new(id).height(90.0).include_y(0.0).include_y(1.05).allow_scroll(false).show(ui, |p| {
            for (i, (name, pts)) in fuzzy::sample_variable(base, 64).into_iter().enumerate() {
                p.line(
                    Line::new(format!("{name} base"), pts)
                        .color(colors[i % 5].gamma_multiply(0.6))
                        .style(LineStyle::dashed_dense())
                        .width(1.0),
                );
            }
            for (i, (name, pts)) in fuzzy::sample_variable(tuned, 64).into_iter().enumerate() {
                p.line(Line::new(name, pts).color(colors[i % 5]).width(2.0));
            }
            if let Some(x) = mark {
                p.vline(egui_plot::VLine::new("route", x).color(Color32::WHITE));
            }
        });
    }

    /// The Pareto front of the current task: a staircase through the Pareto routes, the best-cost
    /// route, and each epoch's cheapest route of the run, the shown one highlighted.
    fn front_plot(ui: &mut egui::Ui, points: &mut EpochPoints, view: &FrontView<'_>) {
        ui.strong("Pareto front of length and effort")
            .on_hover_text("Every route lies on or above and right of the staircase: no route is both shorter and straighter than a Pareto route");
        let reference = match view.status {
            Status::Ready(r) => {
                let c = &r.cost;
                let bound = if c.exact { "exact".to_string() } else { format!("every route ≥ {:.3}", c.lower_bound) };
                ui.label(format!(
                    "{} Pareto routes; best cost {:.3} ({bound}) at length {:.2}, effort {:.2}",
                    c.front_size, c.best_cost, c.length, c.effort
                ));
                ui.weak(format!("{} labels in {:.0} ms", r.front.labels, r.elapsed_ms));
                Some(r)
            }
            Status::Computing { labels } => {
                ui.horizontal(|ui| {
                    ui.spinner();
                    ui.label(super::reference::progress_text(labels));
                });
                None
            }
            Status::Failed(m) => {
                ui.colored_label(ui.visuals().error_fg_color, format!("No Pareto front: {m}"));
                None
            }
            Status::Idle | Status::Stale => None,
        };
        if view.other_map {
            ui.weak("The run's epochs are of an earlier map: run again to see them here.");
        }
        let epochs = points.update(view.run, view.epochs);
        if reference.is_none() && epochs.is_empty() && view.run_best.is_none() {
            return;
        }
        let ticks = |px: f32| (px / 75.0).floor().max(2.0) as usize;
        let (xt, yt) = (ticks(ui.available_width()), ticks(230.0));
        let mut plot = Plot::new("pareto_front")
            .height(230.0)
            .x_grid_spacer(move |i| super::plots::nice_marks(i.bounds, xt, 0.1))
            .y_grid_spacer(move |i| super::plots::nice_marks(i.bounds, yt, 0.1))
            .x_axis_label("length (cells)")
            .y_axis_label("effort")
            .allow_scroll(false)
            .include_y(0.0);
        // The staircase runs on past the last point, and up from the first one, over what is shown.
        let mut stairs = reference.map(|r| r.staircase()).unwrap_or_default();
        let far = epochs.iter().map(|e| e.1).chain(view.run_best).chain(stairs.iter().copied());
        let (max_l, max_e) = far.fold((0.0f64, 0.0f64), |m, p| (m.0.max(p[0]), m.1.max(p[1])));
        if let (Some(&first), Some(&last)) = (stairs.first(), stairs.last()) {
            let (over_l, over_e) = ((max_l - first[0]).max(1.0) * 0.05, max_e.max(1.0) * 0.05);
            stairs.insert(0, [first[0], max_e + over_e]);
            stairs.push([max_l + over_l, last[1]]);
            plot = plot.include_x(first[0] - over_l);
        }
        let shown = epochs.iter().rev().find(|(i, _)| *i <= view.shown).copied();
        let mut keys = Vec::new();
        if reference.is_some() {
            keys.push((Key::Line(BEST_COST.gamma_multiply(0.7)), "Pareto front".to_string()));
            keys.push((Key::Dot(BEST_COST), "Pareto routes".into()));
            keys.push((Key::Diamond(BEST_COST), "best cost route".into()));
        }
        if !epochs.is_empty() {
            keys.push((Key::Dot(EPOCH), "each epoch's cheapest".into()));
        }
        if view.run_best.is_some() {
            keys.push((Key::Square(BEST), "run's best route".into()));
        }
        if let Some((i, _)) = shown {
            keys.push((Key::Ring(SHOWN), format!("epoch {}", i + 1)));
        }
        plot_keys(ui, &keys);
        plot.show(ui, |p| {
            if let Some(r) = reference {
                // No bands: the staircase's vertical steps are not noise to aggregate.
                let line = Line::new("Pareto front", stairs).allow_band(false);
                p.line(line.color(BEST_COST.gamma_multiply(0.7)).width(1.5));
                p.points(Points::new("Pareto routes", r.points.clone()).radius(3.0).color(BEST_COST).filled(true));
                p.points(
                    Points::new("best cost route", vec![[r.cost.length, r.cost.effort]])
                        .shape(MarkerShape::Diamond)
                        .radius(7.0)
                        .color(BEST_COST)
                        .filled(true),
                );
            }
            if !epochs.is_empty() {
                let pts: Vec<[f64; 2]> = epochs.iter().map(|e| e.1).collect();
                p.points(Points::new("each epoch's cheapest", pts).radius(2.5).color(EPOCH));
            }
            if let Some(b) = view.run_best {
                p.points(
                    Points::new("run's best route", vec![b])
                        .shape(MarkerShape::Square)
                        .radius(5.0)
                        .color(BEST)
                        .filled(true),
                );
            }
            if let Some((i, e)) = shown {
                p.points(
                    Points::new(format!("epoch {}", i + 1), vec![e])
                        .shape(MarkerShape::Circle)
                        .radius(6.0)
                        .color(SHOWN)
                        .filled(false),
                );
            }
        });
    }

    /// Draws the panel. `k` is the run's STA factor (the slider edits it); `route` is the current
    /// route's (Effort/D0, Length/D0), if there is one; `front` the Pareto front and the run's
    /// epochs.
    pub fn ui(&mut self, ui: &mut egui::Ui, k: &mut f64, route: Option<(f64, f64)>, front: &FrontView<'_>) {
        ui.horizontal(|ui| {
            ui.add(egui::Slider::new(k, 0.0..=1.0).text("STA k"))
                .on_hover_text("Tuning factor k of the Simple Tuning Algorithm (also used by Run)");
        });
        let mut points = std::mem::take(&mut self.epochs);
        let c = self.cache(ui.ctx(), *k);
        let (base, tuned) = (c.cost.base_fis(), c.cost.fis());
        let tex = c.surface.id();
        let z = c.z_range;
        egui::ScrollArea::vertical().show(ui, |ui| {
            Self::front_plot(ui, &mut points, front);
            ui.separator();
            let ins = (base.inputs(), tuned.inputs());
            if let (Some(be), Some(te)) = (ins.0.first(), ins.1.first()) {
                Self::mf_plot(ui, "mf_effort", be, te, route.map(|r| r.0));
            }
            if let (Some(bd), Some(td)) = (ins.0.get(1), ins.1.get(1)) {
                Self::mf_plot(ui, "mf_distance", bd, td, route.map(|r| r.1));
            }
            Self::mf_plot(ui, "mf_weight", base.output(), tuned.output(), None);

            ui.label(format!("FIS output Weight over Effort × Distance: {:.3} (dark) … {:.3} (bright)", z.0, z.1));
            let (Some(ex), Some(dy)) = (tuned.inputs().first(), tuned.inputs().get(1)) else {
                return;
            };
            let (x0, x1) = ex.range;
            let (y0, y1) = dy.range;
            let ticks = |px: f32| (px / 75.0).floor().max(2.0) as usize;
            let (xt, yt) = (ticks(ui.available_width()), ticks(200.0));
            Plot::new("fis_surface")
                .height(200.0)
                .x_grid_spacer(move |i| super::plots::nice_marks(i.bounds, xt, 1e-3))
                .y_grid_spacer(move |i| super::plots::nice_marks(i.bounds, yt, 1e-3))
                .x_axis_label("Effort / D0")
                .y_axis_label("Length / D0")
                .allow_scroll(false)
                .show(ui, |p| {
                    p.image(PlotImage::new(
                        "surface",
                        tex,
                        PlotPoint::new((x0 + x1) / 2.0, (y0 + y1) / 2.0),
                        [(x1 - x0) as f32, (y1 - y0) as f32],
                    ));
                    if let Some((e, d)) = route {
                        p.points(
                            Points::new("current route", vec![[e.clamp(x0, x1), d.clamp(y0, y1)]])
                                .shape(MarkerShape::Diamond)
                                .radius(7.0)
                                .color(Color32::from_rgb(255, 60, 60))
                                .filled(true),
                        );
                    }
                });
        });
        self.epochs = points;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aco::AntRecord;

    fn epoch(i: usize, routes: &[(f64, f64)]) -> EpochRecord {
        let ants = routes
            .iter()
            .map(|&(length, effort)| AntRecord {
                path: None,
                cost: Some(fuzzy::CostParts {
                    length,
                    effort,
                    fuzzy_weight: 0.0,
                    clearance: 0.0,
                    cost: length + effort,
                }),
                steps: 1,
                escaped: false,
            })
            .collect();
        EpochRecord { epoch: i, best_cost: None, mean_cost: None, best_so_far: None, reached: routes.len(), ants }
    }

    #[test]
    fn each_epoch_gives_its_cheapest_route_and_a_new_run_starts_over() {
        let mut p = EpochPoints::default();
        let mut epochs = vec![epoch(0, &[(10.0, 5.0), (9.0, 1.0)]), epoch(1, &[])];
        assert_eq!(p.update(1, &epochs), &[(0, [9.0, 1.0])]);
        epochs.push(epoch(2, &[(8.0, 3.0)]));
        assert_eq!(p.update(1, &epochs), &[(0, [9.0, 1.0]), (2, [8.0, 3.0])], "an epoch without routes has none");
        let other = vec![epoch(0, &[(7.0, 0.0)]), epoch(1, &[(7.0, 0.0)]), epoch(2, &[(7.0, 0.0)])];
        assert_eq!(p.update(2, &other).len(), 3, "a new run of as many epochs starts over");
        assert!(p.update(2, &[]).is_empty());
    }
}
