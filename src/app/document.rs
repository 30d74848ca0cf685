//! The map document: the map, its C-space, undo/redo, the unsaved-changes flag, its file and saving.
//!
//! Edits bump [`Document::version`]; the C-space follows it, at once for new obstacles and at the
//! end of a stroke for erased ones (a full rebuild per frame would stall a big map).

use std::path::{Path, PathBuf};

use super::commands::EditCommand;
use super::editor::{self, History};
use crate::map::formats;
use crate::map::{CSpace, Cell, GridMap, fix_endpoints};

/// What an edit or file action reports: a note for the status bar (`None`: nothing to say), or an
/// error message.
pub type EditOutcome = Result<Option<String>, String>;

/// The map being edited and everything that follows from it.
pub struct Document {
    map: GridMap,
    path: Option<PathBuf>,
    dirty: bool,
    version: u64,
    cspace: CSpace,
    cspace_version: u64,
    /// Bumped when the whole map texture must be redrawn.
    texture_version: u64,
    /// Cells a paint stroke changed since the canvas last looked (inclusive bounding box).
    damage: Option<(Cell, Cell)>,
    /// A paint stroke is under way: the C-space is brought up to date when it ends.
    stroking: bool,
    /// The obstacle count and the version it was counted at.
    obstacle_count: (u64, usize),
    history: History,
}

impl Document {
    /// A document of `map`, from `path` when it has one, with or without unsaved changes.
    pub fn new(map: GridMap, path: Option<PathBuf>, dirty: bool) -> Self {
        let cspace = CSpace::new(&map);
        Self {
            map,
            path,
            dirty,
            version: 1,
            cspace,
            cspace_version: 1,
            texture_version: 1,
            damage: None,
            stroking: false,
            obstacle_count: (0, 0),
            history: History::default(),
        }
    }

    /// The map.
    pub fn map(&self) -> &GridMap {
        &self.map
    }

    /// The file the map came from or was last saved to.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// The map has changes not saved to its file.
    pub fn is_dirty(&self) -> bool {
        self.dirty
    }

    /// Forgets the unsaved changes (the user chose to discard them).
    pub fn discard_changes(&mut self) {
        self.dirty = false;
    }

    /// Bumped by every change of the map.
    pub fn version(&self) -> u64 {
        self.version
    }

    /// The C-space the window shows (see [`Document::cspace_is_current`]).
    pub fn cspace(&self) -> &CSpace {
        &self.cspace
    }

    /// The C-space matches the map (an erasing stroke defers the rebuild to its end).
    pub fn cspace_is_current(&self) -> bool {
        self.cspace_version == self.version
    }

    /// Bumped when the canvas must redraw the whole map texture.
    pub fn texture_version(&self) -> u64 {
        self.texture_version
    }

    /// The cells a stroke changed since the last call, for a partial texture upload.
    pub fn take_damage(&mut self) -> Option<(Cell, Cell)> {
        self.damage.take()
    }

    /// The undo history.
    pub fn history(&self) -> &History {
        &self.history
    }

    /// The number of obstacle cells (counted again only after a change).
    pub fn obstacle_count(&mut self) -> usize {
        if self.obstacle_count.0 != self.version {
            self.obstacle_count = (self.version, self.map.obstacle_count());
        }
        self.obstacle_count.1
    }

    /// Once a frame: ends the stroke when the canvas no longer paints, then brings the C-space
    /// up to date unless a stroke is still under way.
    pub fn settle(&mut self, canvas_stroking: bool) {
        if self.stroking && !canvas_stroking {
            self.stroking = false;
        }
        if !self.stroking {
            self.refresh_cspace();
        }
    }

    /// Rebuilds the C-space when the map changed since it was built.
    pub fn refresh_cspace(&mut self) {
        if self.cspace_version != self.version {
            self.cspace = CSpace::new(&self.map);
            self.cspace_version = self.version;
            self.texture_version += 1;
        }
    }

    /// A change that redraws the whole texture.
    fn edited(&mut self) {
        self.painted();
        self.texture_version += 1;
    }

    /// A change the texture follows by patches.
    fn painted(&mut self) {
        self.version += 1;
        self.dirty = true;
    }

    /// Applies an edit; `Ok(Some(note))` has something for the status bar.
    ///
    /// # Errors
    /// A message when the edit is not allowed (a bad robot radius).
    pub fn edit(&mut self, cmd: EditCommand) -> EditOutcome {
        match cmd {
            EditCommand::Paint { cells, obstacle, begin } => self.paint(cells, obstacle, begin),
            EditCommand::Rect { a, b, obstacle } => {
                self.history.push(&self.map);
                for y in a.1.min(b.1)..=a.1.max(b.1) {
                    for x in a.0.min(b.0)..=a.0.max(b.0) {
                        self.map.set_obstacle((x, y), obstacle);
                    }
                }
                self.edited();
            }
            EditCommand::SetStart { cell, begin } => {
                if begin {
                    self.history.push(&self.map);
                }
                self.map.set_start(cell);
                self.edited();
            }
            EditCommand::SetTarget { cell, begin } => {
                if begin {
                    self.history.push(&self.map);
                }
                self.map.set_target(cell);
                self.edited();
            }
            EditCommand::AddObstacles(cells) => {
                if cells.is_empty() {
                    return Ok(None);
                }
                self.history.push(&self.map);
                for &c in &cells {
                    if self.map.contains(c) {
                        self.map.set_obstacle(c, true);
                    }
                }
                self.edited();
                return Ok(Some(format!("{} reported obstacle cells put on the map", cells.len())));
            }
            EditCommand::Clear => {
                self.history.push(&self.map);
                self.map.clear();
                self.edited();
            }
            EditCommand::Random { density, seed } => {
                self.history.push(&self.map);
                editor::randomise(&mut self.map, density, seed);
                self.edited();
            }
            EditCommand::SetRadius(r) => {
                let before = self.map.clone();
                self.map.set_robot_radius(r).map_err(|e| e.to_string())?;
                self.history.push(&before);
                self.edited();
            }
            EditCommand::SetMoves(rule) => {
                if rule == self.map.moves() {
                    return Ok(None);
                }
                self.history.push(&self.map);
                self.map.set_moves(rule);
                self.edited();
                return Ok(Some(format!("{}: {}", rule.label(), rule.describe())));
            }
            EditCommand::Undo => match self.history.undo(&self.map) {
                Some(m) => {
                    self.map = m;
                    self.edited();
                }
                None => return Ok(Some("nothing to undo".into())),
            },
            EditCommand::Redo => match self.history.redo(&self.map) {
                Some(m) => {
                    self.map = m;
                    self.edited();
                }
                None => return Ok(Some("nothing to redo".into())),
            },
        }
        Ok(None)
    }

    fn paint(&mut self, cells: Vec<Cell>, obstacle: bool, begin: bool) {
        let in_sync = self.cspace_is_current();
        if begin {
            self.history.push(&self.map);
            self.stroking = true;
        }
        let mut changed = Vec::new();
        for c in cells {
            if self.map.contains(c) && self.map.is_obstacle(c) != obstacle {
                self.map.set_obstacle(c, obstacle);
                changed.push(c);
            }
        }
        if changed.is_empty() {
            if begin {
                self.painted();
                if in_sync {
                    self.cspace_version = self.version;
                }
            }
            return;
        }
        // New obstacles inflate incrementally; erasing frees cells only after a full rebuild, done
        // once when the stroke ends.
        let grow = if obstacle {
            self.cspace.block(&changed);
            self.map.robot_radius().ceil() as i32 + 1
        } else {
            0
        };
        let lo = changed.iter().fold((i32::MAX, i32::MAX), |m, c| (m.0.min(c.0), m.1.min(c.1)));
        let hi = changed.iter().fold((i32::MIN, i32::MIN), |m, c| (m.0.max(c.0), m.1.max(c.1)));
        let (lo, hi) = ((lo.0 - grow, lo.1 - grow), (hi.0 + grow, hi.1 + grow));
        self.damage = Some(match self.damage {
            Some((a, b)) => ((a.0.min(lo.0), a.1.min(lo.1)), (b.0.max(hi.0), b.1.max(hi.1))),
            None => (lo, hi),
        });
        self.painted();
        if obstacle && in_sync {
            self.cspace_version = self.version;
        }
    }

    /// Replaces the map (open, new): no undo, no unsaved changes.
    pub fn replace(&mut self, map: GridMap, path: Option<PathBuf>) {
        self.map = map;
        self.history.clear();
        self.edited();
        self.dirty = false;
        self.path = path;
    }

    /// Opens a map file, moving a start or target the robot cannot stand on to the nearest cell
    /// it can; returns the note for the status bar.
    ///
    /// # Errors
    /// The loader's message (file, line, problem); the document is unchanged then.
    pub fn open(&mut self, path: &Path) -> Result<String, String> {
        let mut map = formats::load(path).map_err(|e| format!("cannot open: {e}"))?;
        let moves = fix_endpoints(&mut map);
        let moved = if moves.is_empty() {
            String::new()
        } else {
            let list: Vec<String> = moves.iter().map(ToString::to_string).collect();
            format!(" ({}: the file's cells are blocked)", list.join(", "))
        };
        self.replace(map, Some(path.to_path_buf()));
        Ok(format!("opened {}{moved}", path.display()))
    }

    /// Saves the map to `path` (format by extension), which becomes its file.
    ///
    /// # Errors
    /// The writer's message; the map stays unsaved then.
    pub fn save_as(&mut self, path: &Path) -> Result<String, String> {
        formats::save(&self.map, path).map_err(|e| format!("cannot save: {e}"))?;
        self.dirty = false;
        self.path = Some(path.to_path_buf());
        Ok(format!("saved {}", path.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc() -> Document {
        Document::new(GridMap::new(20, 10).expect("valid size"), None, false)
    }

    fn paint(d: &mut Document, cells: &[Cell], obstacle: bool, begin: bool) {
        let out = d.edit(EditCommand::Paint { cells: cells.to_vec(), obstacle, begin });
        assert_eq!(out, Ok(None));
    }

    #[test]
    fn a_stroke_is_one_undo_step_and_redo_brings_it_back() {
        let mut d = doc();
        paint(&mut d, &[(3, 3)], true, true);
        paint(&mut d, &[(4, 3), (5, 3)], true, false);
        d.settle(false);
        assert!(d.is_dirty());
        assert_eq!(d.obstacle_count(), 3);
        assert!(d.history().can_undo());
        d.edit(EditCommand::Undo).unwrap();
        assert_eq!(d.obstacle_count(), 0);
        assert!(d.history().can_redo());
        d.edit(EditCommand::Redo).unwrap();
        assert_eq!(d.obstacle_count(), 3);
        assert_eq!(d.edit(EditCommand::Redo), Ok(Some("nothing to redo".into())));
    }

    #[test]
    fn nothing_to_undo_is_a_note_not_an_error() {
        let mut d = doc();
        assert_eq!(d.edit(EditCommand::Undo), Ok(Some("nothing to undo".into())));
        assert!(!d.is_dirty());
    }

    #[test]
    fn painting_keeps_the_cspace_current_erasing_waits_for_the_stroke_end() {
        let mut d = doc();
        d.edit(EditCommand::SetRadius(1.0)).unwrap();
        d.settle(false);
        paint(&mut d, &[(8, 5)], true, true);
        assert!(d.cspace_is_current());
        assert!(!d.cspace().is_free((9, 5)), "the obstacle is inflated at once");
        assert!(d.take_damage().is_some());
        assert!(d.take_damage().is_none(), "damage is handed out once");
        d.settle(true);
        paint(&mut d, &[(8, 5)], false, true);
        assert!(!d.cspace_is_current());
        d.settle(true);
        assert!(!d.cspace_is_current(), "rebuilt while the stroke goes on");
        d.settle(false);
        assert!(d.cspace_is_current());
        assert!(d.cspace().is_free((9, 5)));
    }

    #[test]
    fn a_new_movement_rule_rebuilds_the_cspace_and_undoes() {
        use crate::map::Moves;
        let mut d = doc();
        let v = d.version();
        assert_eq!(d.edit(EditCommand::SetMoves(Moves::Eight)), Ok(None), "the same rule changes nothing");
        assert_eq!(d.version(), v);
        let note = d.edit(EditCommand::SetMoves(Moves::Four)).expect("allowed").expect("a note");
        assert!(note.starts_with("moves 4 (4-connected)"), "{note}");
        assert!(d.is_dirty() && d.version() > v);
        d.settle(false);
        assert!(d.cspace_is_current());
        assert_eq!(d.cspace().rule(), Moves::Four);
        assert!(!d.cspace().step_ok((1, 1), (2, 2)));
        d.edit(EditCommand::Undo).unwrap();
        d.settle(false);
        assert_eq!((d.map().moves(), d.cspace().rule()), (Moves::Eight, Moves::Eight));
        assert!(d.cspace().step_ok((1, 1), (2, 2)));
    }

    #[test]
    fn a_bad_radius_is_an_error_and_changes_nothing() {
        let mut d = doc();
        let v = d.version();
        assert!(d.edit(EditCommand::SetRadius(f64::NAN)).is_err());
        assert_eq!(d.version(), v);
        assert!(!d.is_dirty());
    }

    #[test]
    fn save_clears_dirty_and_open_fixes_blocked_endpoints() {
        let dir = tempfile::tempdir().expect("temp dir");
        let mut d = doc();
        d.edit(EditCommand::Clear).unwrap();
        assert!(d.is_dirty());
        let path = dir.path().join("m.json");
        d.save_as(&path).unwrap();
        assert!(!d.is_dirty());
        assert_eq!(d.path(), Some(path.as_path()));

        let mut blocked = GridMap::new(12, 12).expect("valid size");
        let s = blocked.start();
        blocked.set_obstacle(s, true);
        let other = dir.path().join("b.json");
        formats::save(&blocked, &other).unwrap();
        let note = d.open(&other).unwrap();
        assert!(note.contains("start moved from"), "{note}");
        assert!(d.cspace().is_free(d.map().start()));
        assert!(!d.history().can_undo() && !d.is_dirty());

        let err = d.open(&dir.path().join("missing.json")).unwrap_err();
        assert!(err.starts_with("cannot open"), "{err}");
        assert_eq!(d.path(), Some(other.as_path()), "a failed open keeps the document");
    }
}
