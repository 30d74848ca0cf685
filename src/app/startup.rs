//! Start-up hooks: `ACOTC_*` environment variables (used by `scripts/screenshot.sh` and for
//! benchmarks) read into commands that the app replays at its first frame, through the same path
//! as the user's input.
//!
//! | variable | commands |
//! |---|---|
//! | `ACOTC_MAP=FILE` | open that map |
//! | `ACOTC_TAB=convergence\|fuzzy\|experiments\|robot` | show that tab |
//! | `ACOTC_HEATMAP=1` | turn the pheromone layer on |
//! | `ACOTC_CLEARANCE_LAYER=1` | turn the clearance layer on |
//! | `ACOTC_AUTORUN=exp1\|exp2\|exp3a\|exp3b\|exp3c` | load that preset and run it |
//! | `ACOTC_PLAY=1` | animate the ants once the run ends |
//! | `ACOTC_BATCH=N` | run an N-run SACO vs SACOdm batch (shows the Experiments tab) |
//! | `ACOTC_COMPARE=N` | compare all four algorithms, N runs each at their recommended settings (shows the Experiments tab) |
//! | `ACOTC_AUTONAV=sim` | a simulated navigation at `ACOTC_NAV_SPEED`× real time (default 4), with an obstacle hidden half-way along the shortest route, localised by the particle filter (its cloud on the map; `mcl` says the same) |
//! | `ACOTC_AUTONAV=scan` | the same, localised by the scan match at stops only |
//! | `ACOTC_FRAME_LOG=1` | redraw continuously, frame statistics on stderr (`=count`: without redrawing, to count the frames drawn) |

use super::Tab;
use super::commands::Layer;
use super::commands::{BatchCommand, Command, FileCommand, PlanCommand, ViewCommand};
use super::navigate::NavCommand;
use crate::aco::{Algorithm, Preset};

/// The start-up commands named by the environment.
pub fn from_env() -> Vec<Command> {
    commands(|name| std::env::var(name).ok())
}

/// The start-up commands named by `var` (an environment lookup), in the order they are replayed:
/// open the map first, so the run, batch and navigation use it.
pub fn commands(var: impl Fn(&str) -> Option<String>) -> Vec<Command> {
    let mut cmds = Vec::new();
    let var = |name: &str| var(name).map(|v| v.trim().to_string()).filter(|v| !v.is_empty());
    if let Some(path) = var("ACOTC_MAP") {
        cmds.push(FileCommand::Open(path.into()).into());
    }
    let tab = match var("ACOTC_TAB").as_deref() {
        Some("convergence") => Some(Tab::Convergence),
        Some("fuzzy") => Some(Tab::Fuzzy),
        Some("experiments") => Some(Tab::Experiments),
        Some("robot") => Some(Tab::Robot),
        _ => None,
    };
    cmds.extend(tab.map(|t| ViewCommand::Tab(t).into()));
    if var("ACOTC_HEATMAP").is_some() {
        cmds.push(ViewCommand::SetLayer(Layer::Pheromone, true).into());
    }
    if var("ACOTC_CLEARANCE_LAYER").is_some() {
        cmds.push(ViewCommand::SetLayer(Layer::Clearance, true).into());
    }
    if let Some(p) = var("ACOTC_AUTORUN").and_then(|name| Preset::ALL.into_iter().find(|p| p.name() == name)) {
        cmds.push(PlanCommand::Preset(p).into());
        cmds.push(PlanCommand::Run.into());
    }
    if var("ACOTC_PLAY").is_some() {
        cmds.push(PlanCommand::Play.into());
    }
    if let Some(runs) = var("ACOTC_BATCH").and_then(|n| n.parse::<usize>().ok()).filter(|&n| n > 0) {
        cmds.push(BatchCommand::Runs(runs).into());
        cmds.push(BatchCommand::Run(vec![Algorithm::Saco, Algorithm::Sacodm]).into());
        cmds.push(ViewCommand::Tab(Tab::Experiments).into());
    }
    if let Some(runs) = var("ACOTC_COMPARE").and_then(|n| n.parse::<usize>().ok()).filter(|&n| n > 0) {
        cmds.push(BatchCommand::Runs(runs).into());
        cmds.push(BatchCommand::Algorithms(Algorithm::ALL.to_vec()).into());
        cmds.push(BatchCommand::Compare.into());
        cmds.push(ViewCommand::Tab(Tab::Experiments).into());
    }
    let autonav = var("ACOTC_AUTONAV");
    if matches!(autonav.as_deref(), Some("sim" | "mcl" | "scan")) {
        let time_scale = var("ACOTC_NAV_SPEED").and_then(|v| v.parse().ok()).unwrap_or(4.0);
        cmds.push(NavCommand::Simulate { time_scale }.into());
        cmds.push(NavCommand::ParticleFilter(autonav.as_deref() != Some("scan")).into());
        cmds.push(NavCommand::HideOnShortestRoute.into());
        cmds.push(NavCommand::Start.into());
    }
    if let Some(v) = var("ACOTC_FRAME_LOG") {
        cmds.push(ViewCommand::FrameLog { continuous: v != "count" }.into());
    }
    cmds
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with(vars: &[(&str, &str)]) -> Vec<Command> {
        commands(|name| vars.iter().find(|(k, _)| *k == name).map(|(_, v)| v.to_string()))
    }

    #[test]
    fn no_variables_no_commands() {
        assert!(with(&[]).is_empty());
        assert!(with(&[("ACOTC_AUTORUN", "exp9"), ("ACOTC_TAB", "nope"), ("ACOTC_MAP", " ")]).is_empty());
    }

    #[test]
    fn the_map_opens_before_the_run_it_is_for() {
        let cmds = with(&[
            ("ACOTC_AUTORUN", "exp3b"),
            ("ACOTC_MAP", "maps/a.map"),
            ("ACOTC_HEATMAP", "1"),
            ("ACOTC_CLEARANCE_LAYER", "1"),
        ]);
        assert_eq!(
            cmds,
            vec![
                Command::File(FileCommand::Open("maps/a.map".into())),
                Command::View(ViewCommand::SetLayer(Layer::Pheromone, true)),
                Command::View(ViewCommand::SetLayer(Layer::Clearance, true)),
                Command::Plan(PlanCommand::Preset(Preset::Exp3b)),
                Command::Plan(PlanCommand::Run),
            ]
        );
    }

    #[test]
    fn a_simulated_navigation_hides_an_obstacle_then_starts() {
        let cmds = with(&[("ACOTC_AUTONAV", "sim"), ("ACOTC_NAV_SPEED", "2.5"), ("ACOTC_TAB", "robot")]);
        assert_eq!(
            cmds,
            vec![
                Command::View(ViewCommand::Tab(Tab::Robot)),
                Command::Nav(NavCommand::Simulate { time_scale: 2.5 }),
                Command::Nav(NavCommand::ParticleFilter(true)),
                Command::Nav(NavCommand::HideOnShortestRoute),
                Command::Nav(NavCommand::Start),
            ]
        );
        // `scan`: the same navigation, localised by the scan match alone.
        let scan = with(&[("ACOTC_AUTONAV", "scan")]);
        assert!(scan.contains(&Command::Nav(NavCommand::ParticleFilter(false))), "{scan:?}");
        assert!(scan.contains(&Command::Nav(NavCommand::Start)), "{scan:?}");
    }

    #[test]
    fn a_batch_compares_saco_and_sacodm() {
        let cmds = with(&[("ACOTC_BATCH", "5")]);
        assert_eq!(cmds[0], Command::Batch(BatchCommand::Runs(5)));
        assert_eq!(cmds[1], Command::Batch(BatchCommand::Run(vec![Algorithm::Saco, Algorithm::Sacodm])));
        assert!(with(&[("ACOTC_BATCH", "0")]).is_empty());
    }

    #[test]
    fn a_comparison_ticks_every_algorithm_then_runs() {
        let cmds = with(&[("ACOTC_COMPARE", "4")]);
        assert_eq!(
            cmds,
            vec![
                Command::Batch(BatchCommand::Runs(4)),
                Command::Batch(BatchCommand::Algorithms(Algorithm::ALL.to_vec())),
                Command::Batch(BatchCommand::Compare),
                Command::View(ViewCommand::Tab(Tab::Experiments)),
            ]
        );
        assert!(with(&[("ACOTC_COMPARE", "x")]).is_empty());
    }
}
