//! The central canvas: the grid as one texture, overlays, zoom, pan and the editing tools.

use egui::{Color32, Pos2, Rect, Sense, Shape, Stroke, Vec2, pos2, vec2};
use serde::{Deserialize, Serialize};

use super::Command;
use super::editor::{Tool, brush_cells, line_cells};
use crate::aco::EpochRecord;
use crate::map::{CSpace, Cell, GridMap};

/// What the canvas shows.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default)]
pub struct Layers {
    /// Shade the cells the robot cannot stand on (C-space inflation).
    pub cspace: bool,
    /// Pheromone heat map.
    pub pheromone: bool,
    /// The optimal route, dashed.
    pub optimal: bool,
    /// Every ant's route of the shown epoch.
    pub ants: bool,
    /// The best route, bold.
    pub best: bool,
    /// Grid lines when zoomed in.
    pub grid: bool,
}

impl Default for Layers {
    fn default() -> Self {
        Self { cspace: true, pheromone: false, optimal: true, ants: true, best: true, grid: true }
    }
}

/// Everything the canvas draws, borrowed from the app for one frame.
pub struct Scene<'a> {
    /// The map.
    pub map: &'a GridMap,
    /// Its configuration space.
    pub cspace: &'a CSpace,
    /// Bumped whenever the map changes.
    pub map_version: u64,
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
    /// The optimal route.
    pub optimal: Option<&'a [Cell]>,
    /// The active tool and brush size.
    pub tool: Tool,
    /// Brush side in cells.
    pub brush: usize,
}

/// Colours of the map texture.
pub const FREE: Color32 = Color32::from_rgb(246, 245, 240);
/// Obstacle colour.
pub const OBSTACLE: Color32 = Color32::from_rgb(48, 52, 64);
/// Inflated (not in C-space) colour.
pub const INFLATED: Color32 = Color32::from_rgb(200, 186, 168);
/// Best route colour.
pub const BEST: Color32 = Color32::from_rgb(20, 70, 200);
/// Optimal route colour.
pub const OPTIMAL: Color32 = Color32::from_rgb(0, 150, 60);

/// A distinct colour for ant `i`.
pub fn ant_color(i: usize) -> Color32 {
    const P: [Color32; 10] = [
        Color32::from_rgb(230, 97, 0),
        Color32::from_rgb(200, 30, 140),
        Color32::from_rgb(0, 160, 190),
        Color32::from_rgb(150, 90, 20),
        Color32::from_rgb(120, 60, 200),
        Color32::from_rgb(210, 170, 0),
        Color32::from_rgb(220, 40, 40),
        Color32::from_rgb(90, 150, 30),
        Color32::from_rgb(240, 120, 170),
        Color32::from_rgb(60, 120, 150),
    ];
    P[i % P.len()]
}

/// The heat colour for a normalised pheromone `v` in [0, 1].
fn heat(v: f32) -> Color32 {
    let stops = [
        (0.0, [255.0, 250.0, 205.0]),
        (0.35, [255.0, 205.0, 60.0]),
        (0.7, [240.0, 100.0, 20.0]),
        (1.0, [170.0, 0.0, 30.0]),
    ];
    let v = v.clamp(0.0, 1.0);
    for w in stops.windows(2) {
        let ((a, ca), (b, cb)) = (w[0], w[1]);
        if v <= b {
            let t = (v - a) / (b - a);
            let c = |k: usize| (ca[k] + (cb[k] - ca[k]) * t) as u8;
            return Color32::from_rgb(c(0), c(1), c(2));
        }
    }
    Color32::from_rgb(170, 0, 30)
}

fn lerp(a: Color32, b: Color32, t: f32) -> Color32 {
    let f = |x: u8, y: u8| (f32::from(x) + (f32::from(y) - f32::from(x)) * t) as u8;
    Color32::from_rgb(f(a.r(), b.r()), f(a.g(), b.g()), f(a.b(), b.b()))
}

/// The map as an image: one pixel per cell, overlays blended in.
pub fn map_image(map: &GridMap, cspace: &CSpace, layers: &Layers, pheromone: Option<&[f64]>) -> egui::ColorImage {
    let n = map.len();
    let free = cspace.free_mask();
    let obstacles = map.obstacles();
    let pher = pheromone.filter(|p| layers.pheromone && p.len() == n);
    // Log-scale normalisation over the free cells.
    let (lo, hi) = pher.map_or((0.0, 1.0), |p| {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for (i, &t) in p.iter().enumerate() {
            if free[i] {
                lo = lo.min(t);
                hi = hi.max(t);
            }
        }
        (lo.max(1e-12).ln(), hi.max(1e-12).ln())
    });
    let span = (hi - lo).max(1e-9);
    let mut pixels = Vec::with_capacity(n);
    for i in 0..n {
        let c = if obstacles[i] {
            OBSTACLE
        } else if layers.cspace && !free[i] {
            INFLATED
        } else if let Some(p) = pher {
            let v = ((p[i].max(1e-12).ln() - lo) / span) as f32;
            lerp(FREE, heat(v), (v * 1.6).min(1.0))
        } else {
            FREE
        };
        pixels.push(c);
    }
    egui::ColorImage::new([map.width(), map.height()], pixels)
}

/// View and interaction state of the canvas.
pub struct Canvas {
    texture: Option<egui::TextureHandle>,
    texture_key: Option<(u64, u64, bool, bool)>,
    /// Screen points per cell.
    zoom: f32,
    /// Screen offset of the map's top-left corner from the canvas' top-left corner.
    offset: Vec2,
    /// Fit the map to the view on the next frame.
    fit: bool,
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
}

impl Default for Canvas {
    fn default() -> Self {
        Self {
            texture: None,
            texture_key: None,
            zoom: 10.0,
            offset: Vec2::ZERO,
            fit: true,
            last_size: (0, 0),
            stroke_last: None,
            rect: None,
            was_down: false,
            hover: None,
            rect_on_screen: Rect::NOTHING,
        }
    }
}

impl Canvas {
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
        if self.fit && rect.width() > 10.0 && rect.height() > 10.0 {
            self.zoom = (rect.width() / w as f32).min(rect.height() / h as f32) * 0.96;
            self.offset = (rect.size() - vec2(w as f32, h as f32) * self.zoom) / 2.0;
            self.fit = false;
        }

        // Texture: rebuilt only when the map or an overlay changed.
        let key = (scene.map_version, scene.pheromone.map_or(0, |p| p.1), scene.layers.cspace, scene.layers.pheromone);
        if self.texture.is_none() || self.texture_key != Some(key) {
            let img = map_image(map, scene.cspace, scene.layers, scene.pheromone.map(|p| p.0));
            match &mut self.texture {
                Some(t) => t.set(img, egui::TextureOptions::NEAREST),
                None => {
                    self.texture = Some(ui.ctx().load_texture("acotc-map", img, egui::TextureOptions::NEAREST));
                }
            }
            self.texture_key = Some(key);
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
            }
        }
        let space = ui.input(|i| i.key_down(egui::Key::Space));
        let panning = response.dragged_by(egui::PointerButton::Middle)
            || response.dragged_by(egui::PointerButton::Secondary)
            || ((space || scene.tool == Tool::Pan) && response.dragged_by(egui::PointerButton::Primary));
        if panning {
            self.offset += response.drag_delta();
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
                Some(Command::Paint { cells, obstacle: scene.tool == Tool::Paint, begin })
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
                    Some(Command::Rect { a, b, obstacle: !erase })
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
                    Command::SetStart { cell: c, begin }
                } else {
                    Command::SetTarget { cell: c, begin }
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
            let vis = map_rect.intersect(rect);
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
        painter.rect_stroke(map_rect, 0.0, Stroke::new(1.0, Color32::from_gray(30)), egui::StrokeKind::Outside);

        if scene.layers.optimal
            && let Some(opt) = scene.optimal
        {
            let pts: Vec<Pos2> = opt.iter().map(|&c| at(c)).collect();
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
            let pts: Vec<Pos2> = best.iter().map(|&c| at(c)).collect();
            let width = (z * 0.35).clamp(2.5, 7.0);
            painter.add(Shape::line(pts.clone(), Stroke::new(width + 2.0, Color32::WHITE)));
            painter.add(Shape::line(pts, Stroke::new(width, BEST)));
        }

        if scene.layers.ants
            && let Some(ep) = scene.epoch
        {
            let width = (z * 0.14).clamp(1.0, 3.0);
            for (i, ant) in ep.ants.iter().enumerate() {
                let Some(path) = &ant.path else { continue };
                let n = match scene.anim_steps {
                    Some(t) => ((t.max(0.0) as usize) + 1).min(path.len()),
                    None => path.len(),
                };
                if n == 0 {
                    continue;
                }
                // Offset each ant slightly so overlapping routes stay visible.
                let k = ep.ants.len().max(1) as f32;
                let shift = (i as f32 - (k - 1.0) / 2.0) * (z * 0.12).min(2.5);
                let pts: Vec<Pos2> = path[..n].iter().map(|&c| at(c) + vec2(shift, shift)).collect();
                let color = ant_color(i);
                painter.add(Shape::line(pts.clone(), Stroke::new(width, color.gamma_multiply(0.85))));
                if scene.anim_steps.is_some()
                    && let Some(&head) = pts.last()
                {
                    painter.circle(head, (z * 0.45).clamp(3.0, 9.0), color, Stroke::new(1.0, Color32::BLACK));
                }
            }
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
