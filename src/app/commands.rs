//! What the user (or a start-up hook) asks the window for, grouped by the part that carries it out:
//! the map document, files, the planning session, the batch session, the robot and the view.

use std::path::PathBuf;

use super::navigate::NavCommand;
use super::persisted::Tab;
use crate::aco::{Algorithm, Preset};
use crate::map::Cell;
use serde::{Deserialize, Serialize};

/// Something the user asked for; applied by the app after layout.
#[must_use]
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Change the map (one undo step each, a paint stroke being one).
    Edit(EditCommand),
    /// New, open, save, export, quit.
    File(FileCommand),
    /// Runs, steps and replay of one colony.
    Plan(PlanCommand),
    /// Seeded experiment batches.
    Batch(BatchCommand),
    /// Mode II: the robot link and navigation.
    Nav(NavCommand),
    /// What the window shows and the editing tool.
    View(ViewCommand),
}

/// An edit of the map document.
#[must_use]
#[derive(Clone, Debug, PartialEq)]
pub enum EditCommand {
    /// Paint (`obstacle`) or erase cells; `begin` starts a stroke (one undo step).
    Paint {
        /// The cells.
        cells: Vec<Cell>,
        /// Obstacle or free.
        obstacle: bool,
        /// First frame of the stroke.
        begin: bool,
    },
    /// Fill a rectangle with obstacles or free cells.
    Rect {
        /// One corner.
        a: Cell,
        /// The other corner.
        b: Cell,
        /// Obstacle or free.
        obstacle: bool,
    },
    /// Move the start.
    SetStart {
        /// The cell.
        cell: Cell,
        /// First frame of the drag.
        begin: bool,
    },
    /// Move the target.
    SetTarget {
        /// The cell.
        cell: Cell,
        /// First frame of the drag.
        begin: bool,
    },
    /// Put obstacles on these cells (one undo step).
    AddObstacles(Vec<Cell>),
    /// Remove every obstacle.
    Clear,
    /// Random obstacles.
    Random {
        /// Obstacle probability per cell.
        density: f64,
        /// Seed.
        seed: u64,
    },
    /// Set the robot radius (cells).
    SetRadius(f64),
    /// Set the map's movement rule.
    SetMoves(crate::map::Moves),
    /// Undo the last edit.
    Undo,
    /// Redo.
    Redo,
}

/// Files and the window itself.
#[must_use]
#[derive(Clone, Debug, PartialEq)]
pub enum FileCommand {
    /// A new empty map of W × H (asks before discarding changes).
    New(usize, usize),
    /// A new map of the editor's size.
    NewDefault,
    /// Open a map file (asks before discarding changes).
    Open(PathBuf),
    /// Open with the file dialog.
    OpenDialog,
    /// Open the embedded default map.
    OpenDefault,
    /// Save to the current file (Save As when there is none).
    Save,
    /// Save to this file.
    SaveAs(PathBuf),
    /// Save As with the file dialog.
    SaveAsDialog,
    /// Export the canvas as PNG with the file dialog.
    ExportPngDialog,
    /// Export the canvas to this PNG file.
    ExportPng(PathBuf),
    /// Export the last run as an animated GIF with the file dialog.
    ExportAnimationDialog,
    /// Export the last run as an animated GIF to this file (encoded and written on a worker thread).
    ExportAnimation(PathBuf),
    /// Close the window (asks before discarding changes).
    Quit,
    /// Load the Run panel's parameters from a parameter file (`acotc tune --out`).
    LoadParams(PathBuf),
    /// Load parameters with the file dialog.
    LoadParamsDialog,
    /// Save the Run panel's parameters as a parameter file.
    SaveParams(PathBuf),
    /// Save parameters with the file dialog.
    SaveParamsDialog,
    /// Show the Tune window.
    Tune,
}

/// The planning session: one colony, run or stepped, and the replay of its epochs.
#[must_use]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlanCommand {
    /// Load one of the paper's parameter presets.
    Preset(Preset),
    /// Load the recommended settings of the chosen algorithm (`Params::recommended`).
    Recommended,
    /// Switch to the chosen algorithm's pure settings (`Params::pure`, the ants alone: `true`) or
    /// back to its recommended ones (`false`), keeping the task's k and clearance weight.
    Pure(bool),
    /// Start a run.
    Run,
    /// Stop the run.
    Stop,
    /// Run one epoch on the kept colony.
    Step,
    /// Forget the stepped colony.
    ResetSteps,
    /// Animate the ants from the first recorded epoch (once the run on the worker ends).
    Play,
    /// Show the previous recorded epoch.
    ReplayPrev,
    /// Show the next recorded epoch.
    ReplayNext,
}

/// The batch session: seeded runs of one or more algorithms.
#[must_use]
#[derive(Clone, Debug, PartialEq)]
pub enum BatchCommand {
    /// Set the runs per algorithm.
    Runs(usize),
    /// Run an experiment batch with the paper's statistics for these algorithms, at the Run
    /// panel's parameters (same seeds for each).
    Run(Vec<Algorithm>),
    /// Tick these algorithms for a comparison (in the order of [`Algorithm::ALL`]).
    Algorithms(Vec<Algorithm>),
    /// Compare the ticked algorithms with the Experiments tab's settings.
    Compare,
    /// Run the ablation ladder (`Params::ablation`) of each ticked algorithm: the ants alone,
    /// then one helper added per row, up to its recommended hybrid.
    Ablation,
    /// Cancel the batch.
    Cancel,
    /// Export the batch results with the file dialog.
    ExportDialog {
        /// JSON (else CSV).
        json: bool,
    },
    /// Export the batch results to this file (CSV or JSON by extension).
    Export(PathBuf),
}

/// The view: canvas, tabs, layers, tool.
#[must_use]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ViewCommand {
    /// Fit the map to the canvas.
    Fit,
    /// Show this right-hand tab.
    Tab(Tab),
    /// Turn a canvas layer on or off.
    SetLayer(Layer, bool),
    /// Flip a canvas layer.
    ToggleLayer(Layer),
    /// Pick the editing tool.
    Tool(Tool),
    /// Make the brush this many cells bigger (negative: smaller).
    Brush(i32),
    /// Print frame statistics to stderr (benchmarks); `continuous` also redraws every frame.
    FrameLog {
        /// Redraw continuously instead of only on input or a running job.
        continuous: bool,
    },
}

impl Command {
    /// Commands that replace the map and so need confirmation when it has unsaved changes.
    pub fn discards_map(&self) -> bool {
        matches!(
            self,
            Command::File(
                FileCommand::New(..)
                    | FileCommand::NewDefault
                    | FileCommand::Open(_)
                    | FileCommand::OpenDialog
                    | FileCommand::OpenDefault
                    | FileCommand::Quit
            )
        )
    }
}

impl From<EditCommand> for Command {
    fn from(c: EditCommand) -> Self {
        Command::Edit(c)
    }
}
impl From<FileCommand> for Command {
    fn from(c: FileCommand) -> Self {
        Command::File(c)
    }
}
impl From<PlanCommand> for Command {
    fn from(c: PlanCommand) -> Self {
        Command::Plan(c)
    }
}
impl From<BatchCommand> for Command {
    fn from(c: BatchCommand) -> Self {
        Command::Batch(c)
    }
}
impl From<NavCommand> for Command {
    fn from(c: NavCommand) -> Self {
        Command::Nav(c)
    }
}
impl From<ViewCommand> for Command {
    fn from(c: ViewCommand) -> Self {
        Command::View(c)
    }
}

/// What a primary-button press on the canvas does.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Tool {
    /// Paint obstacles with the brush.
    #[default]
    Paint,
    /// Erase obstacles with the brush.
    Erase,
    /// Drag a rectangle of obstacles (Shift: erase it).
    Rect,
    /// Place the start.
    Start,
    /// Place the target.
    Target,
    /// Pan the view.
    Pan,
}

impl Tool {
    /// Every tool, toolbar order.
    pub const ALL: [Tool; 6] = [Tool::Paint, Tool::Erase, Tool::Rect, Tool::Start, Tool::Target, Tool::Pan];

    /// Button text.
    pub fn label(self) -> &'static str {
        match self {
            Tool::Paint => "Paint",
            Tool::Erase => "Erase",
            Tool::Rect => "Rectangle",
            Tool::Start => "Set start",
            Tool::Target => "Set target",
            Tool::Pan => "Pan",
        }
    }

    /// Tooltip with the shortcut.
    pub fn tooltip(self) -> &'static str {
        match self {
            Tool::Paint => "Paint obstacles by click and drag (P)",
            Tool::Erase => "Erase obstacles by click and drag (E)",
            Tool::Rect => "Drag a rectangle of obstacles; hold Shift to erase one (R)",
            Tool::Start => "Click a cell to put the start there (S)",
            Tool::Target => "Click a cell to put the target there (T)",
            Tool::Pan => "Drag to pan (H); middle/right drag or Space+drag pans with any tool",
        }
    }

    /// The single-key shortcut.
    pub fn key(self) -> egui::Key {
        match self {
            Tool::Paint => egui::Key::P,
            Tool::Erase => egui::Key::E,
            Tool::Rect => egui::Key::R,
            Tool::Start => egui::Key::S,
            Tool::Target => egui::Key::T,
            Tool::Pan => egui::Key::H,
        }
    }
}

/// One canvas layer, to name in a command.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layer {
    /// [`Layers::cspace`].
    CSpace,
    /// [`Layers::pheromone`].
    Pheromone,
    /// [`Layers::optimal`].
    Optimal,
    /// [`Layers::best_cost`].
    BestCost,
    /// [`Layers::ants`].
    Ants,
    /// [`Layers::best`].
    Best,
    /// [`Layers::grid`].
    Grid,
    /// [`Layers::clearance`].
    Clearance,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_map_replacing_commands_ask_first() {
        assert!(Command::from(FileCommand::Open(PathBuf::from("a.map"))).discards_map());
        assert!(Command::from(FileCommand::Quit).discards_map());
        assert!(!Command::from(FileCommand::Save).discards_map());
        assert!(!Command::from(EditCommand::Clear).discards_map());
        assert!(!Command::from(PlanCommand::Run).discards_map());
    }
}
