//! Keyboard and dropped files, turned into the same commands the panels produce.

use std::path::PathBuf;

use egui::{Key, KeyboardShortcut, Modifiers};

use super::commands::Layer;
use super::commands::Tool;
use super::commands::{Command, EditCommand, FileCommand, PlanCommand, ViewCommand};
use super::files;

/// Shortcuts with a modifier, in the order they are tried (Ctrl+Shift+Z before Ctrl+Z).
pub fn shortcuts() -> [(KeyboardShortcut, Command); 7] {
    let cs = Modifiers::COMMAND | Modifiers::SHIFT;
    let c = Modifiers::COMMAND;
    [
        (KeyboardShortcut::new(cs, Key::Z), EditCommand::Redo.into()),
        (KeyboardShortcut::new(c, Key::Y), EditCommand::Redo.into()),
        (KeyboardShortcut::new(c, Key::Z), EditCommand::Undo.into()),
        (KeyboardShortcut::new(cs, Key::S), FileCommand::SaveAsDialog.into()),
        (KeyboardShortcut::new(c, Key::S), FileCommand::Save.into()),
        (KeyboardShortcut::new(c, Key::O), FileCommand::OpenDialog.into()),
        (KeyboardShortcut::new(c, Key::N), FileCommand::NewDefault.into()),
    ]
}

/// The command of a key pressed without modifiers (when no text field has the keyboard).
pub fn plain_key(key: Key) -> Option<Command> {
    if let Some(t) = Tool::ALL.into_iter().find(|t| t.key() == key) {
        return Some(ViewCommand::Tool(t).into());
    }
    let layer = |l| Some(ViewCommand::ToggleLayer(l).into());
    match key {
        Key::F5 => Some(PlanCommand::Run.into()),
        Key::F6 => Some(PlanCommand::Step.into()),
        Key::Escape => Some(PlanCommand::Stop.into()),
        Key::ArrowLeft => Some(PlanCommand::ReplayPrev.into()),
        Key::ArrowRight => Some(PlanCommand::ReplayNext.into()),
        Key::F => Some(ViewCommand::Fit.into()),
        Key::OpenBracket => Some(ViewCommand::Brush(-1).into()),
        Key::CloseBracket => Some(ViewCommand::Brush(1).into()),
        Key::C => layer(Layer::CSpace),
        Key::M => layer(Layer::Pheromone),
        Key::A => layer(Layer::Ants),
        Key::B => layer(Layer::Best),
        Key::O => layer(Layer::Optimal),
        Key::Y => layer(Layer::BestCost),
        Key::G => layer(Layer::Grid),
        Key::L => layer(Layer::Clearance),
        _ => None,
    }
}

/// This frame's keyboard commands and dropped map files (shortcuts are consumed).
pub fn read(ctx: &egui::Context) -> Vec<Command> {
    let mut cmds = Vec::new();
    for (shortcut, cmd) in shortcuts() {
        if ctx.input_mut(|i| i.consume_shortcut(&shortcut)) {
            cmds.push(cmd);
        }
    }
    if ctx.input_mut(|i| i.consume_shortcut(&KeyboardShortcut::new(Modifiers::COMMAND, Key::Q))) {
        cmds.push(FileCommand::Quit.into());
    }
    if !ctx.egui_wants_keyboard_input() {
        let pressed: Vec<Key> = ctx.input(|i| {
            i.events
                .iter()
                .filter_map(|e| match e {
                    egui::Event::Key { key, pressed: true, modifiers, .. } if modifiers.is_none() => Some(*key),
                    _ => None,
                })
                .collect()
        });
        cmds.extend(pressed.into_iter().filter_map(plain_key));
    }
    let dropped: Vec<PathBuf> = ctx.input(|i| {
        i.raw.dropped_files.iter().map(|f| f.path().to_path_buf()).filter(|p| !p.as_os_str().is_empty()).collect()
    });
    // Prefer a file with a map extension; any other still goes to the loader, which names the
    // problem in the status bar.
    if let Some(p) = dropped.iter().find(|p| files::is_map_file(p)).or(dropped.first()).cloned() {
        cmds.push(FileCommand::Open(p).into());
    }
    cmds
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_keys_name_runs_layers_tools_and_replay() {
        assert_eq!(plain_key(Key::F5), Some(Command::Plan(PlanCommand::Run)));
        assert_eq!(plain_key(Key::Escape), Some(Command::Plan(PlanCommand::Stop)));
        assert_eq!(plain_key(Key::ArrowLeft), Some(Command::Plan(PlanCommand::ReplayPrev)));
        assert_eq!(plain_key(Key::M), Some(Command::View(ViewCommand::ToggleLayer(Layer::Pheromone))));
        assert_eq!(plain_key(Key::CloseBracket), Some(Command::View(ViewCommand::Brush(1))));
        for t in Tool::ALL {
            assert_eq!(plain_key(t.key()), Some(Command::View(ViewCommand::Tool(t))), "{t:?}");
        }
        assert_eq!(plain_key(Key::Q), None);
    }

    #[test]
    fn no_shortcut_is_listed_twice() {
        let mut seen = std::collections::HashSet::new();
        for (s, _) in shortcuts() {
            assert!(seen.insert((s.modifiers, s.logical_key)), "{s:?} twice");
        }
    }

    #[test]
    fn redo_is_tried_before_undo() {
        let list = shortcuts();
        let redo = list.iter().position(|(_, c)| *c == Command::Edit(EditCommand::Redo));
        let undo = list.iter().position(|(_, c)| *c == Command::Edit(EditCommand::Undo));
        assert!(redo < undo);
    }
}
