//! Files: the menu bar, the location bar, file dialogs, recent files, the PNG export and the
//! animation export.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, channel};

use super::canvas::{Layers, map_image};
use super::commands::{Command, EditCommand, FileCommand, ViewCommand};
use super::palette::{BEST, BEST_COST, OPTIMAL, ant_color};
use crate::aco::EpochRecord;
use crate::map::{CSpace, Cell, GridMap};

/// How many recent files are remembered.
pub const RECENT: usize = 8;

/// Puts `path` first in `recent`.
pub fn remember(recent: &mut Vec<PathBuf>, path: &Path) {
    recent.retain(|p| p != path);
    recent.insert(0, path.to_path_buf());
    recent.truncate(RECENT);
}

/// The extensions the Open dialog offers: native JSON, Moving AI `.map`, ROS map_server `.yaml`,
/// and occupancy images (`.pgm`, `.png`, `.jpg`).
pub const OPEN_EXTENSIONS: [&str; 7] = ["json", "map", "yaml", "pgm", "png", "jpg", "jpeg"];

/// True when `path` has one of [`OPEN_EXTENSIONS`] (any case).
pub fn is_map_file(path: &Path) -> bool {
    path.extension().and_then(|e| e.to_str()).is_some_and(|e| OPEN_EXTENSIONS.iter().any(|x| x.eq_ignore_ascii_case(e)))
}

/// Asks for a map to open (blocks while the native dialog is up).
pub fn pick_open() -> Option<PathBuf> {
    rfd::FileDialog::new()
        .set_title("Open map")
        .add_filter("Maps (.json, .map, .yaml, .pgm, .png, .jpg)", &OPEN_EXTENSIONS)
        .add_filter("All files", &["*"])
        .pick_file()
}

/// Asks for a parameter file to load.
pub fn pick_params() -> Option<PathBuf> {
    rfd::FileDialog::new().set_title("Load parameters").add_filter("Parameter files (.json)", &["json"]).pick_file()
}

/// Asks where to save a file with one of `exts`.
pub fn pick_save(title: &str, name: &str, filter: &str, exts: &[&str]) -> Option<PathBuf> {
    rfd::FileDialog::new().set_title(title).set_file_name(name).add_filter(filter, exts).save_file()
}

/// What the menu bar's entries can do now.
#[derive(Clone, Copy, Debug, Default)]
pub struct MenuState {
    /// Undo edit.
    pub undo: bool,
    /// Redo edit.
    pub redo: bool,
    /// Export animation (a run has finished and no export is under way).
    pub export_animation: bool,
}

/// An animated GIF of a run, encoded and written on a worker thread.
#[derive(Default)]
pub struct AnimationExport {
    job: Option<(PathBuf, Receiver<Result<usize, String>>)>,
}

impl AnimationExport {
    /// Encodes `rec` and writes it to `path` (atomically) on a worker thread.
    pub fn start(&mut self, ctx: &egui::Context, rec: crate::plot::anim::Recorder, path: PathBuf) {
        let (tx, rx) = channel();
        let (ctx, file) = (ctx.clone(), path.clone());
        std::thread::spawn(move || {
            let out = rec
                .gif()
                .and_then(|bytes| crate::plot::write_atomic(&file, &bytes).map(|()| bytes.len()))
                .map_err(|e| format!("{}: {e}", file.display()));
            let _ = tx.send(out);
            ctx.request_repaint();
        });
        self.job = Some((path, rx));
    }

    /// An export is under way.
    pub fn busy(&self) -> bool {
        self.job.is_some()
    }

    /// The status line of a finished export: `Ok` with what was written, `Err` with why not.
    pub fn poll(&mut self) -> Option<Result<String, String>> {
        let (path, rx) = self.job.as_ref()?;
        let out = match rx.try_recv() {
            Ok(Ok(bytes)) => Ok(format!("exported {} ({} kB)", path.display(), bytes.div_ceil(1024))),
            Ok(Err(e)) => Err(format!("cannot export the animation: {e}")),
            Err(std::sync::mpsc::TryRecvError::Empty) => return None,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => Err("the animation export stopped".to_owned()),
        };
        self.job = None;
        Some(out)
    }
}

/// The menu bar.
#[derive(Default)]
pub struct FilesPanel;

impl FilesPanel {
    /// Draws the menu bar; returns the command the user asked for.
    pub fn menu(
        &mut self,
        ui: &mut egui::Ui,
        recent: &[PathBuf],
        layers: &mut Layers,
        panels: (&mut bool, &mut bool),
        can: MenuState,
    ) -> Option<Command> {
        let mut cmd = None;
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if ui.button("New map").on_hover_text("Ctrl+N").clicked() {
                    cmd = Some(Command::File(FileCommand::NewDefault));
                }
                if ui.button("Open…").on_hover_text("Ctrl+O").clicked() {
                    cmd = Some(Command::File(FileCommand::OpenDialog));
                }
                ui.menu_button("Open recent", |ui| {
                    if recent.is_empty() {
                        ui.weak("No recent files");
                    }
                    for p in recent {
                        if ui.button(p.display().to_string()).clicked() {
                            cmd = Some(Command::File(FileCommand::Open(p.clone())));
                        }
                    }
                });
                if ui.button("Open default map").on_hover_text("The cluttered map of the paper's Fig. 1").clicked() {
                    cmd = Some(Command::File(FileCommand::OpenDefault));
                }
                ui.separator();
                if ui.button("Save").on_hover_text("Ctrl+S").clicked() {
                    cmd = Some(Command::File(FileCommand::Save));
                }
                if ui.button("Save As…").on_hover_text("Ctrl+Shift+S").clicked() {
                    cmd = Some(Command::File(FileCommand::SaveAsDialog));
                }
                if ui.button("Export PNG…").on_hover_text("The map with its routes as an image").clicked() {
                    cmd = Some(Command::File(FileCommand::ExportPngDialog));
                }
                let anim = ui
                    .add_enabled(can.export_animation, egui::Button::new("Export animation…"))
                    .on_hover_text(
                        "The last run as an animated GIF: the pheromone, each epoch's ants and the best route so far",
                    )
                    .on_disabled_hover_text("Run the colony first (or wait for the export under way)");
                if anim.clicked() {
                    cmd = Some(Command::File(FileCommand::ExportAnimationDialog));
                }
                ui.separator();
                if ui
                    .button("Load parameters…")
                    .on_hover_text("A parameter file (acotc tune --out) into the Run panel")
                    .clicked()
                {
                    cmd = Some(Command::File(FileCommand::LoadParamsDialog));
                }
                if ui
                    .button("Save parameters…")
                    .on_hover_text("The Run panel's parameters as a parameter file")
                    .clicked()
                {
                    cmd = Some(Command::File(FileCommand::SaveParamsDialog));
                }
                if ui
                    .button("Tune parameters…")
                    .on_hover_text("Search the parameters on scenario or random queries")
                    .clicked()
                {
                    cmd = Some(Command::File(FileCommand::Tune));
                }
                ui.separator();
                if ui.button("Quit").on_hover_text("Ctrl+Q").clicked() {
                    cmd = Some(Command::File(FileCommand::Quit));
                }
            });
            ui.menu_button("Edit", |ui| {
                if ui.add_enabled(can.undo, egui::Button::new("Undo edit")).on_hover_text("Ctrl+Z").clicked() {
                    cmd = Some(Command::Edit(EditCommand::Undo));
                }
                if ui.add_enabled(can.redo, egui::Button::new("Redo edit")).on_hover_text("Ctrl+Shift+Z").clicked() {
                    cmd = Some(Command::Edit(EditCommand::Redo));
                }
            });
            ui.menu_button("View", |ui| {
                Self::layer_toggles(ui, layers);
                ui.separator();
                ui.checkbox(panels.0, "Run panel");
                ui.checkbox(panels.1, "Analysis panel");
                if ui.button("Fit map to window").on_hover_text("F").clicked() {
                    cmd = Some(Command::View(ViewCommand::Fit));
                }
            });
        });
        cmd
    }

    /// Checkboxes for the canvas layers.
    pub fn layer_toggles(ui: &mut egui::Ui, layers: &mut Layers) {
        ui.checkbox(&mut layers.cspace, "C-space").on_hover_text("Shade the cells the robot cannot stand on (C)");
        ui.checkbox(&mut layers.pheromone, "Pheromone").on_hover_text("Pheromone heat map after the run (M)");
        ui.checkbox(&mut layers.ants, "Ants").on_hover_text("Every ant's route of the shown epoch (A)");
        ui.checkbox(&mut layers.best, "Best route").on_hover_text("The best route, bold (B)");
        ui.checkbox(&mut layers.optimal, "Shortest route").on_hover_text("The exact shortest route (A*), dashed (O)");
        ui.checkbox(&mut layers.best_cost, "Best cost route").on_hover_text(
            "The cheapest route by the fuzzy cost (length + fuzzy weight) over the exact Pareto front of length and effort, thin violet (Y)",
        );
        ui.checkbox(&mut layers.grid, "Grid").on_hover_text("Cell lines when zoomed in (G)");
        ui.checkbox(&mut layers.clearance, "Clearance").on_hover_text(
            "How close each free cell lies to an obstacle: the penalty the Clearance weight multiplies, darkest at the C-space border (L)",
        );
    }

    /// The location bar: the current file, editable, with Open / Save buttons.
    pub fn location(&mut self, ui: &mut egui::Ui, path: &mut String, dirty: bool) -> Option<Command> {
        let mut cmd = None;
        ui.horizontal(|ui| {
            let label = ui.label(if dirty { "Map file (modified)" } else { "Map file" });
            let edit = egui::TextEdit::singleline(path)
                .hint_text("path to a map: .json .map .yaml .pgm .png .jpg")
                .desired_width(ui.available_width() - 190.0);
            let r = ui.add(edit).labelled_by(label.id);
            let enter = r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            let p = PathBuf::from(path.trim());
            if (ui.button("Open path").on_hover_text("Open the file named on the left").clicked() || enter)
                && !path.trim().is_empty()
            {
                cmd = Some(Command::File(FileCommand::Open(p.clone())));
            }
            if ui
                .button("Save to path")
                .on_hover_text("Save the map to the file named on the left (format by extension)")
                .clicked()
                && !path.trim().is_empty()
            {
                cmd = Some(Command::File(FileCommand::SaveAs(p)));
            }
        });
        cmd
    }
}

/// What the PNG export draws.
pub struct Picture<'a> {
    /// The map.
    pub map: &'a GridMap,
    /// Its C-space.
    pub cspace: &'a CSpace,
    /// The layers.
    pub layers: &'a Layers,
    /// Pheromone per cell.
    pub pheromone: Option<&'a [f64]>,
    /// The shown epoch.
    pub epoch: Option<&'a EpochRecord>,
    /// The best route.
    pub best: Option<&'a [Cell]>,
    /// The shortest route.
    pub optimal: Option<&'a [Cell]>,
    /// The best-cost route of the current task.
    pub best_cost: Option<&'a [Cell]>,
}

/// Renders the canvas as an image, about 1000 pixels wide.
pub fn render_png(pic: &Picture<'_>) -> image::RgbaImage {
    let (w, h) = (pic.map.width(), pic.map.height());
    let s = (1000 / w.max(h)).clamp(1, 20) as u32;
    let base = map_image(pic.map, pic.cspace, pic.layers, pic.pheromone);
    let mut img = image::RgbaImage::new(w as u32 * s, h as u32 * s);
    for (i, c) in base.pixels.iter().enumerate() {
        let (x, y) = ((i % w) as u32, (i / w) as u32);
        for dy in 0..s {
            for dx in 0..s {
                img.put_pixel(x * s + dx, y * s + dy, image::Rgba([c.r(), c.g(), c.b(), 255]));
            }
        }
    }
    let mut mark = |cells: &[Cell], color: egui::Color32, frac: f32| {
        let m = ((s as f32 * (1.0 - frac)) / 2.0) as u32;
        for &(x, y) in cells {
            if x < 0 || y < 0 || x as usize >= w || y as usize >= h {
                continue;
            }
            for dy in m..s - m {
                for dx in m..s - m {
                    img.put_pixel(
                        x as u32 * s + dx,
                        y as u32 * s + dy,
                        image::Rgba([color.r(), color.g(), color.b(), 255]),
                    );
                }
            }
        }
    };
    if pic.layers.ants
        && let Some(ep) = pic.epoch
    {
        for (i, a) in ep.ants.iter().enumerate() {
            if let Some(p) = &a.path {
                mark(p, ant_color(i), 0.4);
            }
        }
    }
    if pic.layers.optimal
        && let Some(p) = pic.optimal
    {
        mark(p, OPTIMAL, 0.5);
    }
    if pic.layers.best
        && let Some(p) = pic.best
    {
        mark(p, BEST, 0.7);
    }
    if pic.layers.best_cost
        && let Some(p) = pic.best_cost
    {
        mark(p, BEST_COST, 0.3);
    }
    mark(&[pic.map.start()], egui::Color32::from_rgb(30, 170, 70), 1.0);
    mark(&[pic.map.target()], egui::Color32::from_rgb(215, 40, 40), 1.0);
    img
}

/// Writes the canvas as a PNG, atomically.
///
/// # Errors
/// Encoding or I/O errors, naming the file.
pub fn export_png(pic: &Picture<'_>, path: &Path) -> Result<(), String> {
    let img = render_png(pic);
    let mut bytes = std::io::Cursor::new(Vec::new());
    img.write_to(&mut bytes, image::ImageFormat::Png).map_err(|e| format!("{}: {e}", path.display()))?;
    crate::map::formats::write_atomic(path, bytes.get_ref()).map_err(|e| e.to_string())
}
