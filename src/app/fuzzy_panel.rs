//! The fuzzy panel: Effort, Distance and Weight membership functions before and after STA
//! (the paper's Figs. 5–7) and the FIS output surface (Figs. 9–10) with the current route marked.

use egui::Color32;
use egui_plot::{Line, LineStyle, MarkerShape, Plot, PlotImage, PlotPoint, Points};

use crate::fuzzy::{self, PathCost, Variable};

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

    /// Draws the panel. `k` is the run's STA factor (the slider edits it); `route` is the current
    /// route's (Effort/D0, Length/D0), if there is one.
    pub fn ui(&mut self, ui: &mut egui::Ui, k: &mut f64, route: Option<(f64, f64)>) {
        ui.horizontal(|ui| {
            ui.add(egui::Slider::new(k, 0.0..=1.0).text("STA k"))
                .on_hover_text("Tuning factor k of the Simple Tuning Algorithm (also used by Run)");
        });
        let c = self.cache(ui.ctx(), *k);
        let (base, tuned) = (c.cost.base_fis(), c.cost.fis());
        let tex = c.surface.id();
        let z = c.z_range;
        egui::ScrollArea::vertical().show(ui, |ui| {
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
    }
}
