//! One Mode II mission: the one place that turns "a robot (a link spec, an open link, or a
//! simulated world) + the planner's map + the colony's parameters + the navigation config + a
//! cancel flag" into a running navigation with events and a final report: the navigator's report
//! and, for the simulated robot, what only the simulator knows (its true trajectory, contacts,
//! distance truly driven, and the shortest route in cm on the true world).
//!
//! `acotc navigate`, `acotc exp4` (through [`super::exp4::run`]) and the window's Navigate call
//! [`run`]; each keeps only its own presentation (text and JSON, the figure, the live canvas).

use std::sync::atomic::{AtomicBool, Ordering};

use super::connect::{self, LinkSpec};
use super::link::{Framed, LinkError, RobotLink, mem_pair};
use super::navigator::{NavConfig, NavError, NavEvent, NavReport, Navigator};
use super::sim::{self, SimConfig, SimHandle, SimStatus};
use crate::aco::Params;
use crate::error::{ErrorKind, Kind};
use crate::map::GridMap;

/// The robot a mission drives.
pub enum RobotSpec {
    /// The simulated Boe-Bot on an in-process link, in its own world (which may hold obstacles
    /// the planner's map does not); it starts at its config's `start`.
    Simulated(Box<SimConfig>),
    /// A robot behind a serial port or a BLE serial service, opened by the mission.
    Link(LinkSpec),
    /// A link the caller opened (a pseudo-terminal, a test's in-process pipe).
    Open(Box<dyn RobotLink>),
}

/// Everything a mission needs.
pub struct Mission {
    /// The planner's map: start, target, cell size, movement rule and the robot's C-space radius.
    pub map: GridMap,
    /// The colony that plans and replans.
    pub params: Params,
    /// The colony's seed.
    pub seed: u64,
    /// The navigator's timing and path margin.
    pub nav: NavConfig,
    /// The robot.
    pub robot: RobotSpec,
}

/// What a mission reports while it runs, in order.
pub enum MissionEvent<'a> {
    /// The link is being opened (a line for a log).
    Connecting(&'a str),
    /// The simulated robot runs: its handle, to read its truth or drop obstacles into its world.
    Simulator(&'a SimHandle),
    /// A navigation event; at a pose, the simulated body's true position `[x_cm, y_cm]`.
    Nav(&'a NavEvent, Option<[f64; 2]>),
}

/// What only the simulated world knows.
#[derive(Clone, Debug)]
pub struct Truth {
    /// The simulator's state at the end (contacts, distance truly driven, true pose, …).
    pub status: SimStatus,
    /// The body's true positions `[x_cm, y_cm]`, one per pose the robot reported.
    pub trajectory: Vec<[f64; 2]>,
    /// How far the robot's estimate (its odometry, as the host corrected it) was from its true
    /// position at each pose it reported once it was driving, cm.
    pub pose_errors_cm: Vec<f64>,
    /// The shortest route on the true world for this robot, cm (`None`: none exists).
    pub optimum_cm: Option<f64>,
}

/// The pose error over a mission: the estimate against the simulator's truth.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PoseError {
    /// Mean over the poses reported while driving, cm.
    pub mean: f64,
    /// The largest, cm.
    pub max: f64,
    /// At the last pose reported (at arrival, when the robot arrived), cm.
    #[serde(rename = "final")]
    pub last: f64,
}

impl Truth {
    /// The pose error's mean, largest and last value (`None` before any pose while driving).
    pub fn pose_error(&self) -> Option<PoseError> {
        let last = *self.pose_errors_cm.last()?;
        let n = self.pose_errors_cm.len() as f64;
        Some(PoseError {
            mean: self.pose_errors_cm.iter().sum::<f64>() / n,
            max: self.pose_errors_cm.iter().copied().fold(0.0, f64::max),
            last,
        })
    }
}

/// The end of a mission.
#[derive(Clone, Debug)]
pub struct MissionReport {
    /// The navigator's report: outcome, replans, obstacles, trajectory as estimated, events.
    pub nav: NavReport,
    /// The simulator's truth, for a simulated robot.
    pub truth: Option<Truth>,
}

/// Why a mission could not start.
#[derive(Debug, thiserror::Error)]
pub enum MissionError {
    /// A setting is out of range (the simulated robot's, or a world of another size).
    #[error("{0}")]
    Bad(String),
    /// The link could not be opened.
    #[error(transparent)]
    Link(#[from] LinkError),
    /// The planner could not be built (bad parameters, a blocked end).
    #[error(transparent)]
    Nav(#[from] NavError),
}

impl Kind for MissionError {
    fn kind(&self) -> ErrorKind {
        match self {
            MissionError::Bad(_) => ErrorKind::BadInput,
            MissionError::Link(e) => e.kind(),
            MissionError::Nav(e) => e.kind(),
        }
    }
}

/// The shortest route in cm on `world` for the robot of `map` (its radius and movement rule).
pub fn optimum_cm(world: &GridMap, map: &GridMap) -> Option<f64> {
    let mut truth = world.clone();
    truth.set_moves(map.moves());
    truth.set_robot_radius(map.robot_radius()).ok()?;
    let best = crate::baseline::optimal(&crate::map::CSpace::new(&truth), map.start(), map.target())?;
    Some(best.length * map.cell_size_cm())
}

/// Runs the mission to its end: builds the navigator, starts the simulated robot or opens the
/// link, drives, and stops the simulator. Every event goes to `on_event`; `cancel` tells the robot
/// to stop. The navigation's own failures (no route left, a link lost for good, cancelled) are in
/// the report's outcome, not errors.
///
/// # Errors
/// [`MissionError`] when the mission cannot start: bad parameters or a blocked end, a simulated
/// robot's bad settings or a world of another size, a link that does not open.
pub fn run(
    m: Mission,
    cancel: &AtomicBool,
    on_event: &mut dyn FnMut(MissionEvent<'_>),
) -> Result<MissionReport, MissionError> {
    let navigator = Navigator::new(&m.map, &m.params, m.seed, m.nav.clone())?;
    let (mut link, sim): (Box<dyn RobotLink>, Option<RunningSim>) = match m.robot {
        RobotSpec::Simulated(cfg) => {
            let w = &cfg.world;
            if (w.width(), w.height()) != (m.map.width(), m.map.height()) {
                return Err(MissionError::Bad(format!(
                    "the world is {}×{}, the map is {}×{}",
                    w.width(),
                    w.height(),
                    m.map.width(),
                    m.map.height()
                )));
            }
            cfg.validate().map_err(|e| MissionError::Bad(format!("simulated robot: {e}")))?;
            let optimum = optimum_cm(&cfg.world, &m.map);
            let (host, robot) = mem_pair();
            let (handle, join) = sim::spawn(*cfg, Box::new(robot));
            on_event(MissionEvent::Simulator(&handle));
            (Box::new(Framed::new(Box::new(host))), Some(RunningSim { handle, join, optimum_cm: optimum }))
        }
        RobotSpec::Link(spec) => {
            on_event(MissionEvent::Connecting(&format!("opening {}…", spec_text(&spec))));
            (connect::open(&spec)?, None)
        }
        RobotSpec::Open(link) => (link, None),
    };
    let mut trajectory = Vec::new();
    let mut pose_errors_cm = Vec::new();
    // The robot's pose means something once it drives (before, an idle robot not told its pose
    // yet reports the origin).
    let mut driving = false;
    let handle = sim.as_ref().map(|s| s.handle.clone());
    let report = navigator.run(link.as_mut(), cancel, &mut |e| {
        let truth = match (e, &handle) {
            (NavEvent::Pose { state, .. }, Some(h)) => h.status.lock().ok().map(|s| {
                driving |= *state == crate::robot::protocol::RobotState::Following;
                if driving {
                    pose_errors_cm.push((s.pose.x - s.odometry.x).hypot(s.pose.y - s.odometry.y));
                }
                [s.pose.x, s.pose.y]
            }),
            _ => None,
        };
        if let Some(t) = truth {
            trajectory.push(t);
        }
        on_event(MissionEvent::Nav(e, truth));
    });
    drop(link);
    let truth = sim.map(|s| {
        s.handle.stop.store(true, Ordering::Relaxed);
        let _ = s.join.join();
        Truth { status: s.handle.snapshot(), trajectory, pose_errors_cm, optimum_cm: s.optimum_cm }
    });
    Ok(MissionReport { nav: report, truth })
}

/// The simulated robot while it runs: its handle, its thread, and the shortest route on its world.
struct RunningSim {
    handle: SimHandle,
    join: std::thread::JoinHandle<String>,
    optimum_cm: Option<f64>,
}

/// A link spec in words ("serial /dev/rfcomm0 at 115200 baud", "Bluetooth LE BOEBOT").
fn spec_text(spec: &LinkSpec) -> String {
    match spec {
        LinkSpec::Serial { path, baud } => format!("serial {path} at {baud} baud"),
        LinkSpec::Ble { name } => format!("{name} over Bluetooth LE"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::events::Outcome;

    fn small() -> GridMap {
        let mut m = GridMap::new(20, 20).expect("valid size");
        m.set_start((2, 2));
        m.set_target((17, 17));
        m
    }

    fn mission(world: GridMap) -> Mission {
        let map = small();
        let mut cfg = SimConfig::new(world);
        cfg.start = map.start();
        cfg.time_scale = 50.0;
        Mission {
            params: Params::recommended_for_robot(crate::aco::Algorithm::default()),
            map,
            seed: 1,
            nav: NavConfig::default(),
            robot: RobotSpec::Simulated(Box::new(cfg)),
        }
    }

    #[test]
    fn a_simulated_mission_arrives_and_reports_its_truth() {
        let mut world = small();
        for y in 5..15 {
            world.set_obstacle((10, y), true);
        }
        let (mut sims, mut poses) = (0, 0);
        let r = run(mission(world), &AtomicBool::new(false), &mut |e| match e {
            MissionEvent::Simulator(_) => sims += 1,
            MissionEvent::Nav(NavEvent::Pose { .. }, truth) => {
                poses += 1;
                assert!(truth.is_some(), "a simulated pose has its truth");
            }
            _ => {}
        })
        .expect("starts");
        assert_eq!(r.nav.outcome, Outcome::Reached, "{:?}", r.nav.outcome);
        assert_eq!(sims, 1);
        let t = r.truth.expect("the simulator's truth");
        assert_eq!(t.trajectory.len(), poses);
        assert!(t.optimum_cm.is_some_and(|o| o > 0.0));
        assert!(t.status.distance_cm > 0.0);
    }

    #[test]
    fn the_robot_looks_around_only_where_its_sensors_can_see_a_wall() {
        // An open 40 × 40 map of 4 cm cells: a target 10 cm from two edges gets a look around, one
        // in the middle (80 cm from every edge, far beyond the side sensors' 12 cm) none.
        let run_to = |target: (i32, i32)| {
            let mut map = GridMap::new(40, 40).expect("valid size");
            map.set_start((2, 2));
            map.set_target(target);
            let mut cfg = SimConfig::new(map.clone());
            cfg.start = map.start();
            cfg.time_scale = 50.0;
            cfg.lock_step = true;
            let mcl = crate::robot::mcl::MclConfig {
                seed: 1,
                ..crate::robot::mcl::MclConfig::for_robot(0.01, cfg.sensor_range_cm, 0.0)
            };
            let m = Mission {
                params: Params::recommended_for_robot(crate::aco::Algorithm::default()),
                map,
                seed: 1,
                nav: NavConfig { mcl: Some(mcl), ..NavConfig::default() },
                robot: RobotSpec::Simulated(Box::new(cfg)),
            };
            let mut looks = Vec::new();
            let r = run(m, &AtomicBool::new(false), &mut |e| {
                if let MissionEvent::Nav(NavEvent::LookingAround { waypoints, .. }, _) = e {
                    looks.push(waypoints.clone());
                }
            })
            .expect("starts");
            assert_eq!(r.nav.outcome, Outcome::Reached, "{target:?}: {:?}", r.nav.outcome);
            assert_eq!(r.nav.localization.looks, looks.len());
            looks
        };
        let corner = run_to((37, 37));
        assert!(!corner.is_empty(), "a look near the edges");
        // Around the target's centre (150, 150) cm, ending there.
        for w in &corner {
            assert_eq!(w, &vec![[153, 150], [150, 153], [147, 150], [150, 147], [150, 150]]);
        }
        assert!(run_to((20, 20)).is_empty(), "nothing within reach in the middle");
    }

    #[test]
    fn a_world_of_another_size_or_a_missing_port_does_not_start() {
        let e = run(mission(GridMap::new(30, 20).expect("valid")), &AtomicBool::new(false), &mut |_| {})
            .expect_err("refused");
        assert!(matches!(e, MissionError::Bad(_)) && e.to_string().contains("30×20"), "{e}");
        assert_eq!(e.kind(), ErrorKind::BadInput);
        let m = Mission {
            robot: RobotSpec::Link(LinkSpec::Serial { path: "/dev/acotc-no-such-port".into(), baud: 9600 }),
            ..mission(small())
        };
        let e = run(m, &AtomicBool::new(false), &mut |_| {}).expect_err("no port");
        assert_eq!(e.kind(), ErrorKind::LinkFailure, "{e}");
    }
}
