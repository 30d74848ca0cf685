//! What the window remembers between sessions (eframe storage), kept apart from the runtime state.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::{BatchSettings, EditorSettings, Layers, NavSettings};
use crate::aco::Params;

/// The right-hand tabs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Tab {
    /// Best and mean cost per epoch.
    #[default]
    Convergence,
    /// MFs and output surface.
    Fuzzy,
    /// Seeded batches.
    Experiments,
    /// Mode II: the robot link and navigation.
    Robot,
}

/// What the window remembers between sessions.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default)]
pub struct Persisted {
    /// The last map as native JSON.
    pub map_text: String,
    /// The file it came from or was saved to.
    pub map_path: Option<PathBuf>,
    /// It has changes not saved to `map_path`.
    pub dirty: bool,
    /// The run parameters.
    pub params: Params,
    /// The run seed.
    pub seed: u64,
    /// Canvas layers.
    pub layers: Layers,
    /// Editor settings.
    pub editor: EditorSettings,
    /// Batch settings.
    pub batch: BatchSettings,
    /// Recent files, newest first.
    pub recent: Vec<PathBuf>,
    /// The right-hand tab.
    pub tab: Tab,
    /// Animation speed, cells per second.
    pub anim_speed: f32,
    /// Show the run panel.
    pub show_run_panel: bool,
    /// Show the analysis panel.
    pub show_analysis: bool,
    /// The robot connection chooser's settings.
    pub nav: NavSettings,
}

impl Default for Persisted {
    fn default() -> Self {
        Self {
            map_text: String::new(),
            map_path: None,
            dirty: false,
            params: Params::default(),
            seed: 1,
            layers: Layers::default(),
            editor: EditorSettings::default(),
            batch: BatchSettings::default(),
            recent: Vec::new(),
            tab: Tab::Convergence,
            anim_speed: 30.0,
            show_run_panel: true,
            show_analysis: true,
            nav: NavSettings::default(),
        }
    }
}
