//! The map editor: tools, the toolbar, undo/redo and random maps.

use serde::{Deserialize, Serialize};

use super::commands::{Command, EditCommand, FileCommand, Tool};
use crate::map::{Cell, GridMap, Moves};

/// The editor settings that persist.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default)]
pub struct EditorSettings {
    /// Current tool.
    pub tool: Tool,
    /// Brush side in cells.
    pub brush: usize,
    /// Obstacle density of a random map, in [0, 1].
    pub density: f64,
    /// Seed of a random map.
    pub random_seed: u64,
    /// Width of a new map.
    pub new_w: usize,
    /// Height of a new map.
    pub new_h: usize,
}

impl Default for EditorSettings {
    fn default() -> Self {
        Self { tool: Tool::Paint, brush: 1, density: 0.2, random_seed: 1, new_w: 50, new_h: 50 }
    }
}

/// Undo/redo by snapshots of the whole map.
#[derive(Default)]
pub struct History {
    undo: Vec<GridMap>,
    redo: Vec<GridMap>,
}

impl History {
    /// How many snapshots are kept at most.
    const LIMIT: usize = 100;

    /// Remembers `map` before an edit.
    pub fn push(&mut self, map: &GridMap) {
        self.undo.push(map.clone());
        if self.undo.len() > Self::LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// The map before the last edit, remembering `current` for redo.
    pub fn undo(&mut self, current: &GridMap) -> Option<GridMap> {
        let m = self.undo.pop()?;
        self.redo.push(current.clone());
        Some(m)
    }

    /// The map before the last undo, remembering `current` for undo.
    pub fn redo(&mut self, current: &GridMap) -> Option<GridMap> {
        let m = self.redo.pop()?;
        self.undo.push(current.clone());
        Some(m)
    }

    /// Forgets everything (another map was opened).
    pub fn clear(&mut self) {
        self.undo.clear();
        self.redo.clear();
    }

    /// True when there is something to undo.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// True when there is something to redo.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }
}

/// Puts obstacles on `map` with probability `density` per cell (start and target stay free).
pub fn randomise(map: &mut GridMap, density: f64, seed: u64) {
    map.randomize(density, seed);
}

/// The cells of a square brush of side `brush` around `c`.
pub fn brush_cells(c: Cell, brush: usize, out: &mut Vec<Cell>) {
    let b = brush.max(1) as i32;
    let lo = -(b - 1) / 2;
    for dy in lo..lo + b {
        for dx in lo..lo + b {
            out.push((c.0 + dx, c.1 + dy));
        }
    }
}

/// The cells on the segment `a`–`b` (Bresenham), both ends included.
pub fn line_cells(a: Cell, b: Cell) -> Vec<Cell> {
    let (mut x, mut y) = a;
    let (dx, dy) = ((b.0 - a.0).abs(), -(b.1 - a.1).abs());
    let (sx, sy) = (if a.0 < b.0 { 1 } else { -1 }, if a.1 < b.1 { 1 } else { -1 });
    let mut err = dx + dy;
    let mut out = Vec::with_capacity((dx - dy + 1) as usize);
    loop {
        out.push((x, y));
        if (x, y) == b {
            break;
        }
        let e2 = 2 * err;
        if e2 >= dy {
            err += dy;
            x += sx;
        }
        if e2 <= dx {
            err += dx;
            y += sy;
        }
    }
    out
}

/// The editor toolbar.
#[derive(Default)]
pub struct EditorPanel;

impl EditorPanel {
    /// Draws the toolbar; returns the command the user asked for. `radius` and `moves` are the
    /// map's robot radius and movement rule.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        s: &mut EditorSettings,
        history: &History,
        radius: f64,
        moves: Moves,
    ) -> Option<Command> {
        let mut cmd = None;
        ui.horizontal_wrapped(|ui| {
            for tool in Tool::ALL {
                ui.selectable_value(&mut s.tool, tool, tool.label()).on_hover_text(tool.tooltip());
            }
            ui.separator();
            ui.label("Brush");
            ui.add(egui::DragValue::new(&mut s.brush).range(1..=64))
                .on_hover_text("Brush side for Paint and Erase ([ and ] change it)");
            ui.separator();
            if ui
                .add_enabled(history.can_undo(), egui::Button::new("Undo"))
                .on_hover_text("Undo the last edit (Ctrl+Z)")
                .clicked()
            {
                cmd = Some(Command::Edit(EditCommand::Undo));
            }
            if ui
                .add_enabled(history.can_redo(), egui::Button::new("Redo"))
                .on_hover_text("Redo (Ctrl+Shift+Z)")
                .clicked()
            {
                cmd = Some(Command::Edit(EditCommand::Redo));
            }
            if ui.button("Clear").on_hover_text("Remove every obstacle").clicked() {
                cmd = Some(Command::Edit(EditCommand::Clear));
            }
            ui.separator();
            let mut r = radius;
            ui.label("Robot radius");
            if ui
                .add(egui::DragValue::new(&mut r).range(0.0..=20.0).speed(0.1).suffix(" cells"))
                .on_hover_text("Robot radius in cells: the C-space shrinks by it")
                .changed()
            {
                cmd = Some(Command::Edit(EditCommand::SetRadius(r)));
            }
            if let Some(rule) = moves_selector(ui, moves) {
                cmd = Some(Command::Edit(EditCommand::SetMoves(rule)));
            }
        });
        ui.horizontal_wrapped(|ui| {
            ui.label("Density");
            ui.add(egui::DragValue::new(&mut s.density).range(0.0..=0.9).speed(0.01));
            ui.label("Seed");
            ui.add(egui::DragValue::new(&mut s.random_seed));
            if ui
                .button("Random map")
                .on_hover_text("Replace the obstacles by random ones of this density and seed")
                .clicked()
            {
                cmd = Some(Command::Edit(EditCommand::Random { density: s.density, seed: s.random_seed }));
            }
            ui.separator();
            ui.add(egui::DragValue::new(&mut s.new_w).range(2..=4096).suffix(" W"));
            ui.label("×");
            ui.add(egui::DragValue::new(&mut s.new_h).range(2..=4096).suffix(" H"));
            if ui.button("New map").on_hover_text("A new empty map of W × H cells (Ctrl+N)").clicked() {
                cmd = Some(Command::File(FileCommand::New(s.new_w, s.new_h)));
            }
        });
        cmd
    }
}

/// The movement-rule selector: a combo box of [`Moves::ALL`]; the rule picked when it changes.
fn moves_selector(ui: &mut egui::Ui, moves: Moves) -> Option<Moves> {
    let mut picked = moves;
    egui::ComboBox::from_label("Moves")
        .selected_text(moves.name())
        .show_ui(ui, |ui| {
            for rule in Moves::ALL {
                ui.selectable_value(&mut picked, rule, rule.name()).on_hover_text(rule.describe());
            }
        })
        .response
        .on_hover_text(format!(
            "Movement rule of the map (saved with it): {}. The colony, the optimum and the Pareto front follow it",
            moves.describe()
        ));
    (picked != moves).then_some(picked)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_contiguous() {
        let l = line_cells((0, 0), (5, 2));
        assert_eq!(l.first(), Some(&(0, 0)));
        assert_eq!(l.last(), Some(&(5, 2)));
        assert!(l.windows(2).all(|w| (w[0].0 - w[1].0).abs() <= 1 && (w[0].1 - w[1].1).abs() <= 1));
    }

    #[test]
    fn random_maps_are_reproducible() {
        let mut a = GridMap::new(20, 20).expect("valid size");
        let mut b = a.clone();
        randomise(&mut a, 0.3, 7);
        randomise(&mut b, 0.3, 7);
        assert_eq!(a, b);
        assert!(!a.is_obstacle(a.start()) && !a.is_obstacle(a.target()));
        assert!(a.obstacle_count() > 50 && a.obstacle_count() < 200);
    }
}
