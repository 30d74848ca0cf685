//! The central canvas: the grid as one texture, overlays, zoom, pan and the editing tools.

use egui::{Color32, Pos2, Rect, Sense, Shape, Stroke, Vec2, pos2, vec2};
use serde::{Deserialize, Serialize};

use super::commands::Tool;
use super::commands::{Command, EditCommand, Layer};
use super::editor::{brush_cells, line_cells};
use super::navigate::NavCommand;
use super::navigate::NavOverlay;
use super::palette::*;
use crate::aco::EpochRecord;
use crate::map::{CSpace, Cell, GridMap};

pub use super::legend::BestCostView;

/// What the canvas shows.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default)]
pub struct Layers {
    /// Shade the cells the robot cannot stand on (C-space inflation).
    pub cspace: bool,
    /// Pheromone heat map.
    pub pheromone: bool,
    /// The shortest route (A*), dashed.
    pub optimal: bool,
    /// The best-cost route: the cheapest by the fuzzy cost over the exact Pareto front.
    pub best_cost: bool,
    /// Every ant's route of the shown epoch.
    pub ants: bool,
    /// The best route, bold.
    pub best: bool,
    /// Grid lines when zoomed in.
    pub grid: bool,
    /// The clearance penalty of every free cell (what `Params::clearance` weighs), shaded blue.
    pub clearance: bool,
}

impl Default for Layers {
    fn default() -> Self {
        Self {
            cspace: true,
            pheromone: false,
            optimal: true,
            best_cost: true,
            ants: true,
            best: true,
            grid: true,
            clearance: false,
        }
    }
}

impl Layers {
    /// The switch of one layer.
    pub fn switch(&mut self, layer: Layer) -> &mut bool {
        match layer {
            Layer::CSpace => &mut self.cspace,
            Layer::Pheromone => &mut self.pheromone,
            Layer::Optimal => &mut self.optimal,
            Layer::BestCost => &mut self.best_cost,
            Layer::Ants => &mut self.ants,
            Layer::Best => &mut self.best,
            Layer::Grid => &mut self.grid,
            Layer::Clearance => &mut self.clearance,
        }
    }
}

/// Route points closer than this on screen are merged when drawing (see [`route_points`]).
const MIN_SEGMENT_PX: f32 = 1.5;

/// Everything the canvas draws, borrowed from the app for one frame.
pub struct Scene<'a> {
    /// The map.
    pub map: &'a GridMap,
    /// Its configuration space.
    pub cspace: &'a CSpace,
    /// Bumped whenever the whole map texture must be redrawn (a paint stroke only adds `damage`).
    pub texture_version: u64,
    /// Cells changed since the last frame by a paint stroke: an inclusive bounding box.
    pub damage: Option<(Cell, Cell)>,
    /// Pheromone per cell, if a run left one, and its version.
    pub pheromone: Option<(&'a [f64], u64)>,
    /// The layers.
    pub layers: &'a Layers,
    /// The epoch whose ants are drawn.
    pub epoch: Option<&'a EpochRecord>,
    /// Animation: how many steps of each ant's route to draw (`None`: all).
    pub anim_steps: Option<f32>,
    /// The best route.
    pub best: Option<&'a [Cell]>,
    /// The shortest route.
    pub optimal: Option<&'a [Cell]>,
    /// The best-cost route of the current task and the state of its search.
    pub best_cost: BestCostView<'a>,
    /// The active tool and brush size.
    pub tool: Tool,
    /// Brush side in cells.
    pub brush: usize,
    /// Mode II: the robot, its trail, reported obstacles and routes.
    pub nav: Option<NavOverlay<'a>>,
    /// A click belongs to the navigation (drops an obstacle), not to the editor's tool.
    pub nav_clicks: bool,
}

fn lerp(a: Color32, b: Color32, t: f32) -> Color32 {
    let f = |x: u8, y: u8| (f32::from(x) + (f32::from(y) - f32::from(x)) * t) as u8;
    Color32::from_rgb(f(a.r(), b.r()), f(a.g(), b.g()), f(a.b(), b.b()))
}

/// The log-scale normalisation of a pheromone field over the free cells: `(ln lo, ln hi)`.
pub fn pheromone_norm(cspace: &CSpace, pheromone: Option<&[f64]>) -> (f64, f64) {
    let free = cspace.free_mask();
    pheromone.filter(|p| p.len() == free.len()).map_or((0.0, 1.0), |p| {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for (t, _) in p.iter().zip(free).filter(|(_, f)| **f) {
            lo = lo.min(*t);
            hi = hi.max(*t);
        }
        (lo.max(1e-12).ln(), hi.max(1e-12).ln())
    })
}

/// The map as an image: one pixel per cell, overlays blended in.
pub fn map_image(map: &GridMap, cspace: &CSpace, layers: &Layers, pheromone: Option<&[f64]>) -> egui::ColorImage {
    let norm = pheromone_norm(cspace, pheromone.filter(|_| layers.pheromone));
    map_image_region(map, cspace, layers, pheromone, norm, (0, 0), (map.width(), map.height()))
}

/// The part of [`map_image`] at `(x0, y0)` of size `(w, h)` cells, with a given pheromone
/// normalisation (so a patch matches the rest of the texture).
pub fn map_image_region(
    map: &GridMap,
    cspace: &CSpace,
    layers: &Layers,
    pheromone: Option<&[f64]>,
    (lo, hi): (f64, f64),
    (x0, y0): (usize, usize),
    (w, h): (usize, usize),
) -> egui::ColorImage {
    let mw = map.width();
    let free = cspace.free_mask();
    let obstacles = map.obstacles();
    let pher = pheromone.filter(|p| layers.pheromone && p.len() == map.len());
    let span = (hi - lo).max(1e-9);
    let clear = layers.clearance.then(|| crate::map::ClearanceLayer::new(map, crate::map::DEFAULT_DECAY_CELLS));
    let mut pixels = Vec::with_capacity(w * h);
    for y in y0..y0 + h {
        for x in x0..x0 + w {
            let i = y * mw + x;
            let c = if obstacles[i] {
                OBSTACLE
            } else if layers.cspace && !free[i] {
                INFLATED
            } else if let Some(p) = pher {
                let v = ((p[i].max(1e-12).ln() - lo) / span) as f32;
                lerp(FREE, heat(v), (v * 1.6).min(1.0))
            } else if let Some(l) = &clear {
                lerp(FREE, CLEARANCE, l.penalty((x as i32, y as i32)) as f32)
            } else {
                FREE
            };
            pixels.push(c);
        }
    }
    egui::ColorImage::new([w, h], pixels)
}

/// View and interaction state of the canvas.
pub struct Canvas {
    texture: Option<egui::TextureHandle>,
    texture_key: Option<(u64, u64, [bool; 3], usize, usize)>,
    /// The pheromone normalisation of the last full texture build.
    norm: (f64, f64),
    /// Screen points per cell.
    zoom: f32,
    /// Screen offset of the map's top-left corner from the canvas' top-left corner.
    offset: Vec2,
    /// Fit the map to the view on the next frame.
    fit: bool,
    /// The view is the fitted one (no zoom or pan since): refit when the canvas changes size.
    fitted: bool,
    /// The canvas size at the last frame.
    last_rect: egui::Vec2,
    /// Size of the map last drawn (a new size refits).
    last_size: (usize, usize),
    /// Last cell of an active brush stroke.
    stroke_last: Option<Cell>,
    /// An active rectangle: its corners.
    rect: Option<(Cell, Cell)>,
    /// Whether the primary button was down on the canvas last frame.
    was_down: bool,
    /// The cell under the mouse.
    pub hover: Option<Cell>,
    /// The canvas' screen rectangle last frame.
    pub rect_on_screen: Rect,
    /// How many partial texture uploads were made (for tests and the frame-time readout).
    pub partial_uploads: u64,
}

impl Default for Canvas {
    fn default() -> Self {
        Self {
            texture: None,
            texture_key: None,
            norm: (0.0, 1.0),
            zoom: 10.0,
            offset: Vec2::ZERO,
            fit: true,
            fitted: true,
            last_rect: egui::Vec2::ZERO,
            last_size: (0, 0),
            stroke_last: None,
            rect: None,
            was_down: false,
            hover: None,
            rect_on_screen: Rect::NOTHING,
            partial_uploads: 0,
        }
    }
}

impl Canvas {
    /// True while a paint or erase stroke is under way.
    pub fn stroking(&self) -> bool {
        self.stroke_last.is_some()
    }

    /// Fits the map to the view on the next frame.
    pub fn request_fit(&mut self) {
        self.fit = true;
    }

    /// The screen position of the centre of cell `c` (for tests and overlays).
    pub fn cell_center(&self, c: Cell) -> Pos2 {
        self.rect_on_screen.min + self.offset + vec2(c.0 as f32 + 0.5, c.1 as f32 + 0.5) * self.zoom
    }

    fn to_cell(&self, p: Pos2) -> Cell {
        let v = (p - self.rect_on_screen.min - self.offset) / self.zoom;
        (v.x.floor() as i32, v.y.floor() as i32)
    }

    /// Draws the canvas; returns the edit the user made.
    pub fn ui(&mut self, ui: &mut egui::Ui, scene: &Scene<'_>) -> Option<Command> {
        let map = scene.map;
        let (w, h) = (map.width(), map.height());
        let (rect, response) = ui.allocate_exact_size(ui.available_size(), Sense::click_and_drag());
        self.rect_on_screen = rect;
        if self.last_size != (w, h) {
            self.last_size = (w, h);
            self.fit = true;
        }
        if self.fitted && rect.size() != self.last_rect {
            self.fit = true;
        }
        self.last_rect = rect.size();
        if self.fit && rect.width() > 10.0 && rect.height() > 10.0 {
            self.zoom = (rect.width() / w as f32).min(rect.height() / h as f32) * 0.96;
            self.offset = (rect.size() - vec2(w as f32, h as f32) * self.zoom) / 2.0;
            self.fit = false;
            self.fitted = true;
        }

        // Texture: rebuilt when the map is replaced or an overlay changed; a paint stroke only
        // uploads the changed rectangle.
        let key = (
            scene.texture_version,
            scene.pheromone.map_or(0, |p| p.1),
            [scene.layers.cspace, scene.layers.pheromone, scene.layers.clearance],
            w,
            h,
        );
        let pher = scene.pheromone.map(|p| p.0);
        if self.texture.is_none() || self.texture_key != Some(key) {
            self.norm = pheromone_norm(scene.cspace, pher.filter(|_| scene.layers.pheromone));
            let img = map_image_region(map, scene.cspace, scene.layers, pher, self.norm, (0, 0), (w, h));
            match &mut self.texture {
                Some(t) => t.set(img, egui::TextureOptions::NEAREST),
                None => {
                    self.texture = Some(ui.ctx().load_texture("acotc-map", img, egui::TextureOptions::NEAREST));
                }
            }
            self.texture_key = Some(key);
        } else if let (Some((a, b)), Some(t)) = (scene.damage, &mut self.texture) {
            let clamp = |v: i32, n: usize| v.clamp(0, n as i32 - 1) as usize;
            let (x0, x1) = (clamp(a.0.min(b.0), w), clamp(a.0.max(b.0), w));
            let (y0, y1) = (clamp(a.1.min(b.1), h), clamp(a.1.max(b.1), h));
            let size = (x1 - x0 + 1, y1 - y0 + 1);
            let img = map_image_region(map, scene.cspace, scene.layers, pher, self.norm, (x0, y0), size);
            t.set_partial([x0, y0], img, egui::TextureOptions::NEAREST);
            self.partial_uploads += 1;
        }

        // Zoom about the mouse, pan with middle/right drag, Space+drag or the Pan tool.
        let hover_pos = response.hover_pos();
        if let Some(p) = hover_pos {
            let (scroll, pinch) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            let factor = pinch * (scroll * 0.002).exp();
            if (factor - 1.0).abs() > 1e-4 {
                let nz = (self.zoom * factor).clamp(0.05, 200.0);
                let anchor = p - rect.min;
                self.offset = anchor - (anchor - self.offset) * (nz / self.zoom);
                self.zoom = nz;
                self.fitted = false;
            }
        }
        let space = ui.input(|i| i.key_down(egui::Key::Space));
        let panning = response.dragged_by(egui::PointerButton::Middle)
            || response.dragged_by(egui::PointerButton::Secondary)
            || ((space || scene.tool == Tool::Pan) && response.dragged_by(egui::PointerButton::Primary));
        if panning {
            self.offset += response.drag_delta();
            self.fitted = false;
        }

        self.hover = hover_pos.map(|p| self.to_cell(p)).filter(|&c| map.contains(c));

        let cmd = self.handle_tool(ui, &response, scene, space);
        self.paint(ui, rect, scene);
        cmd
    }

    fn handle_tool(
        &mut self,
        ui: &egui::Ui,
        response: &egui::Response,
        scene: &Scene<'_>,
        space: bool,
    ) -> Option<Command> {
        let down =
            response.is_pointer_button_down_on() && ui.input(|i| i.pointer.button_down(egui::PointerButton::Primary));
        let begin = down && !self.was_down;
        self.was_down = down;
        let pos = ui.input(|i| i.pointer.interact_pos()).map(|p| self.to_cell(p));
        let map = scene.map;
        if space || scene.tool == Tool::Pan {
            self.stroke_last = None;
            return None;
        }
        if scene.nav_clicks {
            self.stroke_last = None;
            self.rect = None;
            let c = pos.filter(|&c| map.contains(c))?;
            if !begin {
                return None;
            }
            let mut cells = Vec::new();
            brush_cells(c, scene.brush, &mut cells);
            cells.retain(|&c| map.contains(c));
            return Some(Command::Nav(NavCommand::Click(cells)));
        }
        match scene.tool {
            Tool::Paint | Tool::Erase => {
                if !down {
                    self.stroke_last = None;
                    return None;
                }
                let c = pos?;
                let from = if begin { c } else { self.stroke_last.unwrap_or(c) };
                self.stroke_last = Some(c);
                let mut cells = Vec::new();
                for p in line_cells(from, c) {
                    brush_cells(p, scene.brush, &mut cells);
                }
                cells.retain(|&c| map.contains(c));
                Some(Command::Edit(EditCommand::Paint { cells, obstacle: scene.tool == Tool::Paint, begin }))
            }
            Tool::Rect => {
                if down {
                    let c = pos?;
                    let c = (c.0.clamp(0, map.width() as i32 - 1), c.1.clamp(0, map.height() as i32 - 1));
                    self.rect = Some(match self.rect {
                        Some((a, _)) if !begin => (a, c),
                        _ => (c, c),
                    });
                    None
                } else if let Some((a, b)) = self.rect.take() {
                    let erase = ui.input(|i| i.modifiers.shift);
                    Some(Command::Edit(EditCommand::Rect { a, b, obstacle: !erase }))
                } else {
                    None
                }
            }
            Tool::Start | Tool::Target => {
                let c = pos.filter(|&c| map.contains(c))?;
                if !down {
                    return None;
                }
                let already = if scene.tool == Tool::Start { map.start() == c } else { map.target() == c };
                if already && !begin {
                    return None;
                }
                Some(if scene.tool == Tool::Start {
                    Command::Edit(EditCommand::SetStart { cell: c, begin })
                } else {
                    Command::Edit(EditCommand::SetTarget { cell: c, begin })
                })
            }
            Tool::Pan => None,
        }
    }

    fn paint(&self, ui: &egui::Ui, rect: Rect, scene: &Scene<'_>) {
        let painter = ui.painter_at(rect);
        painter.rect_filled(rect, 0.0, Color32::from_gray(90));
        let (w, h) = (scene.map.width() as f32, scene.map.height() as f32);
        let origin = rect.min + self.offset;
        let map_rect = Rect::from_min_size(origin, vec2(w, h) * self.zoom);
        if let Some(t) = &self.texture {
            painter.image(t.id(), map_rect, Rect::from_min_max(pos2(0.0, 0.0), pos2(1.0, 1.0)), Color32::WHITE);
        }
        let z = self.zoom;
        let at = |c: Cell| origin + vec2(c.0 as f32 + 0.5, c.1 as f32 + 0.5) * z;

        // Grid lines over the visible part only, when cells are big enough.
        if scene.layers.grid && z >= 7.0 {
            paint_grid(&painter, map_rect.intersect(rect), origin, z, (w, h));
        }
        painter.rect_stroke(map_rect, 0.0, Stroke::new(1.0, Color32::from_gray(30)), egui::StrokeKind::Outside);

        if scene.layers.optimal
            && let Some(opt) = scene.optimal
        {
            let pts = route_points(opt, at, MIN_SEGMENT_PX);
            let width = (z * 0.18).clamp(1.5, 4.0);
            painter.extend(Shape::dashed_line(
                &pts,
                Stroke::new(width, OPTIMAL),
                (z * 0.8).clamp(4.0, 14.0),
                (z * 0.5).clamp(3.0, 9.0),
            ));
        }

        if scene.layers.best
            && scene.anim_steps.is_none()
            && let Some(best) = scene.best
        {
            let pts = route_points(best, at, MIN_SEGMENT_PX);
            let width = (z * 0.35).clamp(2.5, 7.0);
            painter.add(Shape::line(pts.clone(), Stroke::new(width + 2.0, Color32::WHITE)));
            painter.add(Shape::line(pts, Stroke::new(width, BEST)));
        }

        // Thin, on top of the colony's bold route: where the two coincide it runs inside it.
        if scene.layers.best_cost
            && let BestCostView::Route(route) = scene.best_cost
        {
            let pts = route_points(route, at, MIN_SEGMENT_PX);
            let width = (z * 0.16).clamp(1.5, 3.5);
            painter.add(Shape::line(pts, Stroke::new(width, BEST_COST)));
        }

        if scene.layers.ants
            && let Some(ep) = scene.epoch
        {
            paint_ants(&painter, ep, scene.anim_steps, &at, z);
        }

        // Start and target markers.
        let r = (z * 0.7).clamp(5.0, 14.0);
        let font = egui::FontId::proportional(r * 1.2);
        for (c, color, text) in [
            (scene.map.start(), Color32::from_rgb(30, 170, 70), "S"),
            (scene.map.target(), Color32::from_rgb(215, 40, 40), "T"),
        ] {
            let p = at(c);
            painter.circle(p, r, color, Stroke::new(1.5, Color32::WHITE));
            painter.text(p, egui::Align2::CENTER_CENTER, text, font.clone(), Color32::WHITE);
        }

        if let Some(nav) = &scene.nav {
            paint_nav(&painter, nav, origin, z);
        }
        let shown = super::legend::LegendRows {
            best: scene.layers.best && scene.best.is_some(),
            optimal: scene.layers.optimal && scene.optimal.is_some(),
            best_cost: scene.layers.best_cost.then_some(scene.best_cost),
        };
        super::legend::paint_legend(ui, &painter, rect, shown);

        // Tool previews.
        if let Some((a, b)) = self.rect {
            let r = Rect::from_two_pos(
                origin + vec2(a.0.min(b.0) as f32, a.1.min(b.1) as f32) * z,
                origin + vec2(a.0.max(b.0) as f32 + 1.0, a.1.max(b.1) as f32 + 1.0) * z,
            );
            painter.rect_filled(r, 0.0, Color32::from_rgba_unmultiplied(40, 90, 200, 60));
            painter.rect_stroke(r, 0.0, Stroke::new(1.5, BEST), egui::StrokeKind::Inside);
        } else if let Some(c) = self.hover
            && matches!(scene.tool, Tool::Paint | Tool::Erase)
        {
            let b = scene.brush.max(1) as i32;
            let lo = -(b - 1) / 2;
            let min = origin + vec2((c.0 + lo) as f32, (c.1 + lo) as f32) * z;
            let r = Rect::from_min_size(min, Vec2::splat(b as f32 * z));
            painter.rect_stroke(r, 0.0, Stroke::new(1.5, Color32::from_rgb(230, 97, 0)), egui::StrokeKind::Outside);
        }
    }
}

/// Grid lines over `vis`, the visible part of the map (`w` × `h` cells from `origin`, `z` pixels
/// per cell).
fn paint_grid(painter: &egui::Painter, vis: Rect, origin: Pos2, z: f32, (w, h): (f32, f32)) {
    let stroke = Stroke::new(1.0, Color32::from_black_alpha(22));
    let x0 = ((vis.min.x - origin.x) / z).floor().max(0.0) as i32;
    let x1 = ((vis.max.x - origin.x) / z).ceil().min(w) as i32;
    let y0 = ((vis.min.y - origin.y) / z).floor().max(0.0) as i32;
    let y1 = ((vis.max.y - origin.y) / z).ceil().min(h) as i32;
    for x in x0..=x1 {
        let sx = origin.x + x as f32 * z;
        painter.line_segment([pos2(sx, vis.min.y), pos2(sx, vis.max.y)], stroke);
    }
    for y in y0..=y1 {
        let sy = origin.y + y as f32 * z;
        painter.line_segment([pos2(vis.min.x, sy), pos2(vis.max.x, sy)], stroke);
    }
}

/// The ants of epoch `ep`, each slightly offset so overlapping routes stay visible; during the
/// animation each up to `anim_steps` steps, with its head drawn.
fn paint_ants(painter: &egui::Painter, ep: &EpochRecord, anim_steps: Option<f32>, at: &dyn Fn(Cell) -> Pos2, z: f32) {
    let width = (z * 0.14).clamp(1.0, 3.0);
    for (i, ant) in ep.ants.iter().enumerate() {
        let Some(path) = &ant.path else { continue };
        let n = match anim_steps {
            Some(t) => ((t.max(0.0) as usize) + 1).min(path.len()),
            None => path.len(),
        };
        if n == 0 {
            continue;
        }
        let k = ep.ants.len().max(1) as f32;
        let shift = (i as f32 - (k - 1.0) / 2.0) * (z * 0.12).min(2.5);
        let pts = route_points(&path[..n], |c| at(c) + vec2(shift, shift), MIN_SEGMENT_PX);
        let color = ant_color(i);
        painter.add(Shape::line(pts.clone(), Stroke::new(width, color.gamma_multiply(0.85))));
        if anim_steps.is_some()
            && let Some(&head) = pts.last()
        {
            painter.circle(head, (z * 0.45).clamp(3.0, 9.0), color, Stroke::new(1.0, Color32::BLACK));
        }
    }
}

/// The screen points of a route of cells: its turns only (a straight run needs just its ends), and
/// of those only points at least `min_px` from the last one kept, so a long route over a zoomed-out
/// map tessellates into a few hundred segments instead of one per cell. The ends are always kept.
pub fn route_points(cells: &[Cell], at: impl Fn(Cell) -> Pos2, min_px: f32) -> Vec<Pos2> {
    let mut out: Vec<Pos2> = Vec::new();
    let last = cells.len().saturating_sub(1);
    for (i, &c) in cells.iter().enumerate() {
        let turn = i == 0 || i == last || {
            let (p, n) = (cells[i - 1], cells[i + 1]);
            (c.0 - p.0, c.1 - p.1) != (n.0 - c.0, n.1 - c.1)
        };
        if !turn {
            continue;
        }
        let q = at(c);
        match out.last() {
            Some(&k) if i != last && k.distance(q) < min_px => {}
            _ => out.push(q),
        }
    }
    out
}

/// Draws Mode II: hidden and reported obstacles, every route (older ones faded), the trail and
/// the robot with its heading.
fn paint_nav(painter: &egui::Painter, nav: &NavOverlay<'_>, origin: Pos2, z: f32) {
    let cell_rect = |c: Cell| Rect::from_min_size(origin + vec2(c.0 as f32, c.1 as f32) * z, Vec2::splat(z));
    let at = |c: Cell| origin + vec2(c.0 as f32 + 0.5, c.1 as f32 + 0.5) * z;
    let cm = |x: f64, y: f64| origin + vec2((x / nav.cell_cm) as f32, (y / nav.cell_cm) as f32) * z;
    for &c in nav.hidden {
        let r = cell_rect(c);
        painter.rect_filled(r, 0.0, Color32::from_rgba_unmultiplied(150, 60, 200, 90));
        painter.rect_stroke(r, 0.0, Stroke::new(1.0, HIDDEN), egui::StrokeKind::Inside);
    }
    let Some(run) = nav.run else { return };
    let n = run.routes.len();
    for (i, route) in run.routes.iter().enumerate() {
        let last = i + 1 == n;
        let fade = if last { 1.0 } else { 0.2 + 0.4 * (i as f32 + 1.0) / n as f32 };
        let width = if last { (z * 0.3).clamp(2.0, 6.0) } else { (z * 0.18).clamp(1.0, 3.5) };
        let pts = route_points(route, at, MIN_SEGMENT_PX);
        painter.add(Shape::line(pts, Stroke::new(width, ROUTE.gamma_multiply(fade))));
    }
    // The drivable path (the waypoints sent) beside the grid route: thin, dashed, with a dot at
    // every waypoint.
    if run.driven.len() >= 2 {
        let pts: Vec<Pos2> = run.driven.iter().map(|p| cm(f64::from(p[0]), f64::from(p[1]))).collect();
        let stroke = Stroke::new((z * 0.12).clamp(1.0, 2.5), DRIVEN);
        painter.extend(Shape::dashed_line(&pts, stroke, (z * 0.6).max(4.0), (z * 0.4).max(3.0)));
        for &p in &pts {
            painter.circle_filled(p, (z * 0.15).clamp(2.0, 4.0), DRIVEN);
        }
    }
    for &c in &run.reported {
        let r = cell_rect(c).expand((z * 0.08).max(1.0));
        painter.rect_filled(r, 0.0, REPORTED);
        painter.line_segment([r.left_top(), r.right_bottom()], Stroke::new(1.5, Color32::WHITE));
        painter.line_segment([r.right_top(), r.left_bottom()], Stroke::new(1.5, Color32::WHITE));
    }
    if let Some(cloud) = &run.cloud {
        for p in &cloud.points {
            painter.circle_filled(cm(f64::from(p[0]), f64::from(p[1])), 1.5, PARTICLE);
        }
    }
    if run.trail.len() >= 2 {
        let pts: Vec<Pos2> = run.trail.iter().map(|p| cm(p[0], p[1])).collect();
        painter.add(Shape::line(pts, Stroke::new((z * 0.15).clamp(1.5, 3.0), TRAIL)));
    }
    if let Some((x, y, h)) = run.pose {
        let p = cm(x, y);
        // The footprint: the robot radius in cells (a point robot still shows as a small disc).
        let r = (nav.robot_radius as f32 * z).max(7.0);
        let dir = vec2((h.to_radians().cos()) as f32, (h.to_radians().sin()) as f32);
        painter.circle(p, r, Color32::from_rgba_unmultiplied(30, 30, 30, 200), Stroke::new(2.0, Color32::WHITE));
        painter.line_segment([p, p + dir * r * 1.6], Stroke::new(3.0, Color32::from_rgb(255, 210, 0)));
        painter.circle_filled(p + dir * r * 1.6, 3.0, Color32::from_rgb(255, 210, 0));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(c: Cell) -> Pos2 {
        pos2(c.0 as f32 * 10.0, c.1 as f32 * 10.0)
    }

    #[test]
    fn the_clearance_layer_shades_the_cells_near_obstacles() {
        let mut map = GridMap::new(12, 12).expect("size");
        for y in 0..12 {
            map.set_obstacle((3, y), true);
        }
        let cs = CSpace::new(&map);
        let plain = map_image(&map, &cs, &Layers::default(), None);
        let layers = Layers { clearance: true, ..Layers::default() };
        let shaded = map_image(&map, &cs, &layers, None);
        let px = |img: &egui::ColorImage, x: usize| img.pixels[6 * 12 + x];
        assert_eq!(px(&plain, 4), FREE);
        assert_eq!(px(&shaded, 3), OBSTACLE);
        // Beside the wall: the full shade; further out it fades towards the free colour.
        assert_eq!(px(&shaded, 4), CLEARANCE);
        let blue = |c: Color32| i32::from(c.b()) - i32::from(c.r());
        assert!(blue(px(&shaded, 5)) > blue(px(&shaded, 7)) && blue(px(&shaded, 7)) >= blue(FREE));
    }

    #[test]
    fn straight_runs_keep_their_ends_and_turns_stay() {
        let route: Vec<Cell> = (0..5).map(|x| (x, 0)).chain((1..4).map(|y| (4, y))).collect();
        let pts = route_points(&route, at, 1.0);
        assert_eq!(pts, vec![at((0, 0)), at((4, 0)), at((4, 3))]);
    }

    #[test]
    fn sub_pixel_steps_merge_but_the_ends_are_kept() {
        // A staircase at 0.5 px per cell: every cell is a turn, most are closer than 1.5 px.
        let route: Vec<Cell> = (0..20).map(|i| (i / 2 + i % 2, i / 2)).collect();
        let half = |c: Cell| pos2(c.0 as f32 * 0.5, c.1 as f32 * 0.5);
        let pts = route_points(&route, half, 1.5);
        assert!(pts.len() < route.len() / 2, "{} of {}", pts.len(), route.len());
        assert_eq!(pts.first(), Some(&half(route[0])));
        assert_eq!(pts.last(), Some(&half(route[19])));
        assert!(route_points(&[], at, 1.5).is_empty());
        assert_eq!(route_points(&[(3, 3)], at, 1.5), vec![at((3, 3))]);
    }
}
