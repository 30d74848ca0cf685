//! What happens during a Mode II navigation ([`NavEvent`]) and how it ends ([`Outcome`]), with
//! one wording shared by the CLI and the window.

use serde::Serialize;

use super::protocol::{RobotState, SideReadings};
use crate::map::Cell;

/// Something that happened during a navigation.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum NavEvent {
    /// A route was planned.
    Planned {
        /// Its id on the wire.
        route: u8,
        /// Its cells, from the robot's cell to the target.
        cells: Vec<Cell>,
        /// The waypoints sent (corners), cm.
        waypoints: Vec<[i32; 2]>,
        /// Its length in cells.
        length: f64,
        /// Whether it replaces a route (after an obstacle or a reset).
        replan: bool,
    },
    /// The handshake succeeded.
    Connected {
        /// The link.
        link: String,
        /// The robot's name.
        robot: String,
        /// Its protocol version.
        version: u16,
    },
    /// A pose report.
    Pose {
        /// x in cm.
        x_cm: f64,
        /// y in cm.
        y_cm: f64,
        /// Heading in degrees.
        heading_deg: f64,
        /// The robot's state.
        state: RobotState,
    },
    /// The side sensors' ranges while driving (`SIDE`, protocol version 2), as frequent as the
    /// pose reports and, like them, kept out of [`super::navigator::NavReport::events`].
    Side(SideReadings),
    /// The particle filter's cloud after each weighing (a `SIDE` message, a stop's readings),
    /// for a live view; kept out of [`super::navigator::NavReport::events`] (the report's
    /// `localization.clouds` keeps some of them).
    Particles(Cloud),
    /// A waypoint reached.
    Reached {
        /// Its index.
        index: u16,
    },
    /// An obstacle reported.
    Obstacle {
        /// Its cell.
        cell: Cell,
        /// False when the planner already knew it.
        new: bool,
    },
    /// Replanning from the robot's cell.
    Replanning {
        /// The cell planned from.
        from: Cell,
        /// Cells that became blocked for the robot.
        blocked: usize,
    },
    /// The robot's pose estimate was corrected from its readings against the map (scan match).
    PoseCorrected {
        /// The estimate before, `[x_cm, y_cm, heading_deg]`.
        from: [f64; 3],
        /// The corrected pose sent with `SETPOSE`.
        to: [f64; 3],
        /// Readings that fit known obstacles after the correction.
        matched: usize,
        /// Of how many readings.
        readings: usize,
    },
    /// Reported obstacles taken off the planner's map again: no route existed with them, so some
    /// of them were misplaced by the robot's pose error (the fewest that open a route).
    Forgotten {
        /// The cells freed.
        cells: Vec<Cell>,
    },
    /// At the target, by its estimate, the robot drives a small loop around the target's centre
    /// so that its side sensors sweep every direction: the particle filter weighs what they see
    /// of the map's walls before the navigation counts the robot as arrived.
    LookingAround {
        /// The loop's route id on the wire.
        route: u8,
        /// The loop's waypoints, cm (it ends at the target's centre).
        waypoints: Vec<[i32; 2]>,
        /// Which look this is at the target (1, 2, …).
        look: usize,
    },
    /// The robot stopped by itself (heartbeat lost) and is told to resume.
    Resumed {
        /// Why it had stopped.
        why: String,
    },
    /// The robot said `HELLO` again mid-route: it reset; it gets its pose and route again.
    RobotReset,
    /// The robot reported an error.
    RobotError {
        /// Its code.
        code: u8,
    },
    /// The link stopped answering.
    LinkTrouble {
        /// Why.
        why: String,
    },
    /// The link works again.
    LinkRecovered,
    /// The navigation ended.
    Finished {
        /// How.
        outcome: Outcome,
    },
}

/// How a navigation ended.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "result", content = "why", rename_all = "snake_case")]
pub enum Outcome {
    /// The robot reached the target.
    Reached,
    /// No route is left (or the planner gave up); the robot was told to stop.
    NoRoute(String),
    /// The link failed and did not come back.
    LinkFailure(String),
    /// Cancelled by the user; the robot was told to stop.
    Cancelled,
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Outcome::Reached => write!(f, "the robot reached the target"),
            Outcome::NoRoute(why) => write!(f, "no route left ({why}); the robot was told to stop"),
            Outcome::LinkFailure(why) => write!(f, "link failure: {why}"),
            Outcome::Cancelled => write!(f, "stopped by the user; the robot was told to halt"),
        }
    }
}

impl NavEvent {
    /// One line for a log (the CLI's progress lines and the window's message log), or `None` for
    /// the frequent pose updates. Lengths are in cells; [`NavEvent::describe_in`] adds cm.
    pub fn describe(&self) -> Option<String> {
        self.describe_in(None)
    }

    /// [`NavEvent::describe`], with a route's length also in cm on cells of `cell_cm` when given.
    pub fn describe_in(&self, cell_cm: Option<f64>) -> Option<String> {
        Some(match self {
            NavEvent::Planned { route, cells, waypoints, length, replan } => format!(
                "{} route {route}: {}, {}, length {length:.1} cells{}",
                if *replan { "replanned" } else { "planned" },
                count(cells.len(), "cell"),
                count(waypoints.len(), "waypoint"),
                cell_cm.map_or_else(String::new, |c| format!(" ({:.1} cm)", length * c))
            ),
            NavEvent::Connected { link, robot, version } => {
                format!("connected to {robot} over {link} (protocol v{version})")
            }
            NavEvent::Pose { .. } | NavEvent::Side(_) | NavEvent::Particles(_) => return None,
            NavEvent::Reached { index } => format!("waypoint {index} reached"),
            NavEvent::Obstacle { cell, new } => {
                format!("obstacle reported at ({}, {}){}", cell.0, cell.1, if *new { "" } else { " (already known)" })
            }
            NavEvent::Replanning { from, blocked } => {
                format!("replanning from ({}, {}); {} blocked for the robot", from.0, from.1, count(*blocked, "cell"))
            }
            NavEvent::PoseCorrected { from, to, matched, readings } => format!(
                "pose corrected from ({:.0}, {:.0}) cm, {:.0}° to ({:.0}, {:.0}) cm, {:.0}°: {matched} of {readings} readings fit the map",
                from[0], from[1], from[2], to[0], to[1], to[2]
            ),
            NavEvent::Forgotten { cells } => format!(
                "no route with every reported obstacle: forgot {} of them (misplaced by the pose error?): {}",
                cells.len(),
                cells.iter().map(|c| format!("({}, {})", c.0, c.1)).collect::<Vec<_>>().join(", ")
            ),
            NavEvent::LookingAround { route, waypoints, look } => format!(
                "at the target by the estimate: looking around to localise (look {look}, route {route}: a loop of {})",
                count(waypoints.len(), "waypoint")
            ),
            NavEvent::Resumed { why } => format!("robot resumed (it had stopped: {why})"),
            NavEvent::RobotReset => "the robot reset; sending its pose and route again".into(),
            NavEvent::RobotError { code } => format!("the robot reported error {code}"),
            NavEvent::LinkTrouble { why } => format!("link trouble: {why}"),
            NavEvent::LinkRecovered => "link recovered".into(),
            NavEvent::Finished { outcome } => format!("finished: {outcome}"),
        })
    }
}

/// `n` and the noun, plural unless `n` is 1 ("1 cell", "2 cells"); the plural adds an "s".
pub fn count(n: usize, noun: &str) -> String {
    format!("{n} {noun}{}", if n == 1 { "" } else { "s" })
}

/// An event with the time it happened, seconds since the start.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TimedEvent {
    /// Seconds since the navigation started.
    pub t_s: f64,
    /// The event.
    #[serde(flatten)]
    pub event: NavEvent,
}

impl Outcome {
    /// The kind of failure this outcome is, or `None` when the robot arrived.
    pub fn failure_kind(&self) -> Option<crate::error::ErrorKind> {
        use crate::error::ErrorKind;
        match self {
            Outcome::Reached => None,
            Outcome::NoRoute(_) => Some(ErrorKind::NoRoute),
            Outcome::LinkFailure(_) => Some(ErrorKind::LinkFailure),
            Outcome::Cancelled => Some(ErrorKind::Cancelled),
        }
    }
}

/// The particle filter's cloud at one moment of a navigation (at a stop, or while driving).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Cloud {
    /// The estimate, `[x_cm, y_cm, heading_deg]`.
    pub estimate: [f64; 3],
    /// Its radial spread, cm.
    pub spread_cm: f64,
    /// Particles `[x_cm, y_cm]`.
    pub points: Vec<[f32; 2]>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_are_singular_or_plural() {
        assert_eq!(count(1, "cell"), "1 cell");
        assert_eq!(count(0, "cell"), "0 cells");
        assert_eq!(count(2, "waypoint"), "2 waypoints");
    }

    #[test]
    fn a_route_length_has_its_unit() {
        let e =
            NavEvent::Planned { route: 1, cells: vec![(0, 0)], waypoints: vec![[2, 2]], length: 65.1, replan: false };
        assert_eq!(e.describe().as_deref(), Some("planned route 1: 1 cell, 1 waypoint, length 65.1 cells"));
        assert_eq!(
            e.describe_in(Some(4.0)).as_deref(),
            Some("planned route 1: 1 cell, 1 waypoint, length 65.1 cells (260.4 cm)")
        );
        let r = NavEvent::Replanning { from: (3, 4), blocked: 1 };
        assert_eq!(r.describe().as_deref(), Some("replanning from (3, 4); 1 cell blocked for the robot"));
    }
}
