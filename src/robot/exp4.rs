//! The paper's Experiment 4 (§4.4, Fig. 12a) on the simulated Boe-Bot: plan on the known map,
//! let an obstacle appear on the route while the robot follows it, the robot reports it, and the
//! colony replans from the robot's position with the pheromone around the obstacle reset
//! ([`crate::aco::Colony::add_obstacles`]).
//!
//! [`run`] is the one code path of `acotc exp4` and of the figure `fig12a` of `acotc figures`
//! ([`crate::figures::robot`] draws it).

use std::sync::atomic::AtomicBool;

use serde::Serialize;

use super::mcl::{MIN_WHEEL_NOISE, MclConfig};
use super::mission::{self, Mission, MissionError, MissionEvent, RobotSpec, Truth};
use super::navigator::{NavConfig, NavError, NavEvent, NavReport};
use super::sim::{self, SimConfig, SimHandle, SimStatus};
use crate::aco::Params;
use crate::map::{Cell, GridMap};

/// The Boe-Bot's conservative outer radius, cm (`RESEARCH.md`: chassis about 10 cm wide, wheels
/// outside it).
pub const BOEBOT_RADIUS_CM: f64 = 10.0;

/// The cell size of the Experiment 4 world, cm: a 2 m × 2 m floor in 40 × 40 cells.
pub const EXP4_CELL_CM: f64 = 5.0;

/// The settings of one Experiment 4 run.
#[derive(Clone, Debug)]
pub struct Exp4Config {
    /// The known map (start, target, cell size); the robot radius is set from `robot_radius_cm`.
    pub map: GridMap,
    /// The robot's outer radius, cm (the simulated body and the C-space radius).
    pub robot_radius_cm: f64,
    /// The colony.
    pub params: Params,
    /// Seed of the colony and the robot's noise.
    pub seed: u64,
    /// Odometry noise of the simulated robot.
    pub noise: f64,
    /// Simulated seconds per real second.
    pub time_scale: f64,
    /// The obstacle appears when the robot has driven this share of the first route's length.
    pub appear_at: f64,
    /// It is centred on the first route's cell at this share of the route's length.
    pub place_at: f64,
    /// Its half side, cells (a square of `2 · half + 1` cells).
    pub half_side: i32,
    /// The navigator's timing (and its particle filter, when set: it wins over
    /// `particle_filter`).
    pub nav: NavConfig,
    /// Localise with the particle filter (`navigate`'s default), its motion noise the robot's
    /// `noise` (at least [`MIN_WHEEL_NOISE`]) and its seed the run's; false: the scan match at stops alone.
    pub particle_filter: bool,
}

impl Exp4Config {
    /// The defaults on [`world`]: the Boe-Bot's 10 cm radius, the robot's colony settings, no
    /// noise, 50× time, the particle filter; the obstacle (5 × 5 cells, 25 cm) appears a quarter of the way along the
    /// route, centred at its middle.
    pub fn new(seed: u64) -> Self {
        Self {
            map: world(),
            robot_radius_cm: BOEBOT_RADIUS_CM,
            params: Params::recommended_for_robot(crate::aco::Algorithm::default()),
            seed,
            noise: 0.0,
            time_scale: 50.0,
            appear_at: 0.25,
            place_at: 0.5,
            half_side: 2,
            nav: NavConfig { deadline: std::time::Duration::from_secs(300), ..NavConfig::default() },
            particle_filter: true,
        }
    }
}

/// Errors of an Experiment 4 run.
#[derive(Debug, thiserror::Error)]
pub enum Exp4Error {
    /// A setting is out of range.
    #[error("{0}")]
    Bad(String),
    /// The planner could not be built.
    #[error(transparent)]
    Nav(#[from] NavError),
}

/// The result of an Experiment 4 run: the navigation's report and what Fig. 12a draws.
#[derive(Clone, Debug, Serialize)]
pub struct Exp4Report {
    /// The navigation (`reached`, `replans`, `trajectory`, … as `navigate --json`).
    #[serde(flatten)]
    pub nav: NavReport,
    /// The route planned on the known map.
    pub first_route: Vec<Cell>,
    /// The route after the obstacle was reported (the last replan; empty without one).
    pub replanned_route: Vec<Cell>,
    /// The cells of the obstacle that appeared.
    pub obstacle: Vec<Cell>,
    /// The robot's true positions `[x_cm, y_cm]` (the simulated world's ground truth).
    pub true_trajectory: Vec<[f64; 2]>,
    /// Times the simulated body touched an obstacle.
    pub collisions: u32,
    /// The distance the body truly drove, cm.
    pub true_distance_cm: f64,
    /// The robot radius, cm, and the C-space radius, cells.
    pub robot_radius_cm: f64,
    /// The C-space radius in cells (`robot_radius_cm` over the cell size).
    pub cspace_radius_cells: f64,
    /// The cell size, cm.
    pub cell_size_cm: f64,
    /// The known map at the start (without the obstacle).
    #[serde(skip)]
    pub known: GridMap,
}

/// The Experiment 4 world: a 2 m × 2 m floor (40 × 40 cells of 5 cm) with two walls and two
/// boxes, start (3, 3) and target (36, 36): the walls leave a band across the middle that the
/// route follows, wide enough to pass an obstacle on either side.
pub fn world() -> GridMap {
    let mut m = GridMap::new(40, 40).expect("40 × 40 lies within the supported sizes");
    m.set_cell_size_cm(EXP4_CELL_CM).expect("5 cm lies within the supported cell sizes");
    m.set_name("exp4");
    let mut block = |x0: i32, x1: i32, y0: i32, y1: i32| {
        for y in y0..y1 {
            for x in x0..x1 {
                m.set_obstacle((x, y), true);
            }
        }
    };
    block(11, 15, 0, 12); // a wall from the top
    block(25, 29, 28, 40); // a wall from the bottom
    block(3, 7, 22, 26); // a box bottom left
    block(31, 35, 7, 11); // a box top right
    m.set_start((3, 3));
    m.set_target((36, 36));
    m
}

/// The route's cell at `share` of its length (the first and last cell for 0 and 1).
fn cell_at(route: &[Cell], share: f64) -> Option<Cell> {
    let total = crate::map::route_length(route);
    let mut run = 0.0;
    for w in route.windows(2) {
        run += crate::map::step_length(w[0], w[1]);
        if run >= share * total {
            return Some(w[1]);
        }
    }
    route.last().copied()
}

/// The obstacle: a square of `half` cells around `centre`, without the cells within the robot's
/// reach of its own cell or of the target (so the task stays solvable and it stands clear).
fn obstacle_cells(map: &GridMap, centre: Cell, half: i32, robot: Cell, keep: f64) -> Vec<Cell> {
    let mut out = Vec::new();
    for y in centre.1 - half..=centre.1 + half {
        for x in centre.0 - half..=centre.0 + half {
            let c = (x, y);
            let clear = crate::map::distance(c, robot) > keep && crate::map::distance(c, map.target()) > keep;
            if map.contains(c) && !map.is_obstacle(c) && clear {
                out.push(c);
            }
        }
    }
    out
}

/// Runs Experiment 4: the navigator over an in-process link to the simulated Boe-Bot, whose
/// world gains the obstacle once the robot has driven `appear_at` of the first route. Every
/// navigation event goes to `on_event`; `cancel` stops the robot.
///
/// # Errors
/// [`Exp4Error::Bad`] for settings out of range (or a start or target the robot does not fit
/// on), [`Exp4Error::Nav`] for bad colony parameters.
pub fn run(
    cfg: &Exp4Config,
    cancel: &AtomicBool,
    on_event: &mut dyn FnMut(&NavEvent),
) -> Result<Exp4Report, Exp4Error> {
    let bad = |s: String| Exp4Error::Bad(s);
    for (name, v) in [("appear_at", cfg.appear_at), ("place_at", cfg.place_at)] {
        if !(0.0..=1.0).contains(&v) {
            return Err(bad(format!("{name} {v}: accepted [0, 1]")));
        }
    }
    if !(0..=10).contains(&cfg.half_side) {
        return Err(bad(format!("obstacle half side {}: accepted 0..=10 cells", cfg.half_side)));
    }
    let mut map = cfg.map.clone();
    let cell_cm = map.cell_size_cm();
    let radius = super::navigator::cspace_radius(cfg.robot_radius_cm, cell_cm);
    map.set_robot_radius(radius).map_err(|e| bad(format!("robot radius: {e}")))?;
    let cs = crate::map::CSpace::new(&map);
    for (what, c) in [("start", map.start()), ("target", map.target())] {
        if let Some(why) = cs.why_blocked(&map, c) {
            return Err(bad(format!(
                "the {what} ({},{}) does not fit a robot of {} cm: {why}",
                c.0, c.1, cfg.robot_radius_cm
            )));
        }
    }
    let mut scfg = SimConfig::new(cfg.map.clone());
    scfg.time_scale = cfg.time_scale;
    scfg.noise = cfg.noise;
    scfg.seed = cfg.seed;
    scfg.body_radius_cm = cfg.robot_radius_cm;
    // A seed repeats the run exactly (the robot stands while it waits for a reply, as the BS2 does).
    scfg.lock_step = true;
    let mut nav = cfg.nav.clone();
    if cfg.particle_filter && nav.mcl.is_none() {
        let mut m =
            MclConfig::for_robot(cfg.noise.max(MIN_WHEEL_NOISE), sim::DEFAULT_SENSOR_RANGE_CM, cfg.robot_radius_cm);
        m.seed = cfg.seed;
        nav.mcl = Some(m);
    }
    let mission = Mission {
        map: map.clone(),
        params: cfg.params.clone(),
        seed: cfg.seed,
        nav,
        robot: RobotSpec::Simulated(Box::new(scfg)),
    };
    let mut handle: Option<SimHandle> = None;
    let mut first_route: Vec<Cell> = Vec::new();
    let mut first_len_cm = 0.0;
    let mut driven = 0.0;
    let mut last: Option<[f64; 2]> = None;
    let mut obstacle: Vec<Cell> = Vec::new();
    let mut replanned: Vec<Cell> = Vec::new();
    let keep = map.robot_radius() + 2.0 + sim::DEFAULT_SENSOR_RANGE_CM / cell_cm;
    let done = mission::run(mission, cancel, &mut |e| {
        let e = match e {
            MissionEvent::Simulator(h) => {
                handle = Some(h.clone());
                return;
            }
            MissionEvent::Connecting(_) => return,
            MissionEvent::Nav(e, _) => e,
        };
        match e {
            NavEvent::Planned { cells, replan, .. } => {
                if first_route.is_empty() && !*replan {
                    first_route = cells.clone();
                    first_len_cm = crate::map::route_length(cells) * cell_cm;
                } else if *replan && !obstacle.is_empty() {
                    replanned = cells.clone();
                }
            }
            NavEvent::Pose { x_cm, y_cm, .. } => {
                if let Some([px, py]) = last {
                    driven += (x_cm - px).hypot(y_cm - py);
                }
                last = Some([*x_cm, *y_cm]);
                if obstacle.is_empty() && first_len_cm > 0.0 && driven >= cfg.appear_at * first_len_cm {
                    let here = crate::map::cell_of_cm(*x_cm, *y_cm, cell_cm);
                    // Centred on the route ahead: at `place_at`, or further if the robot is past it.
                    let at = cell_at(&first_route, cfg.place_at.max(cfg.appear_at + 0.2).min(0.9));
                    if let (Some(c), Some(h)) = (at, &handle) {
                        obstacle = obstacle_cells(&map, c, cfg.half_side, here, keep);
                        for &o in &obstacle {
                            h.add_obstacle(o);
                        }
                    }
                }
            }
            _ => {}
        }
        on_event(e);
    })
    .map_err(|e| match e {
        MissionError::Nav(n) => Exp4Error::Nav(n),
        other => Exp4Error::Bad(other.to_string()),
    })?;
    let truth = done.truth.unwrap_or_else(|| Truth {
        status: SimStatus::default(),
        trajectory: Vec::new(),
        pose_errors_cm: Vec::new(),
        optimum_cm: None,
    });
    let (report, st) = (done.nav, truth.status);
    Ok(Exp4Report {
        nav: report,
        first_route,
        replanned_route: replanned,
        obstacle,
        true_trajectory: truth.trajectory,
        collisions: st.collisions,
        true_distance_cm: st.distance_cm,
        robot_radius_cm: cfg.robot_radius_cm,
        cspace_radius_cells: map.robot_radius(),
        cell_size_cm: cell_cm,
        known: map,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_world_fits_the_boebot() {
        let mut m = world();
        m.set_robot_radius(crate::robot::navigator::cspace_radius(BOEBOT_RADIUS_CM, EXP4_CELL_CM)).expect("radius");
        let cs = crate::map::CSpace::new(&m);
        assert!(cs.why_blocked(&m, m.start()).is_none() && cs.why_blocked(&m, m.target()).is_none());
        assert!(crate::baseline::optimal(&cs, m.start(), m.target()).is_some());
    }

    #[test]
    fn the_obstacle_keeps_clear_of_robot_and_target() {
        let m = world();
        let cells = obstacle_cells(&m, (20, 20), 2, (17, 20), 3.0);
        assert!(!cells.is_empty() && cells.len() < 25);
        assert!(cells.iter().all(|&c| crate::map::distance(c, (17, 20)) > 3.0));
        assert_eq!(cell_at(&[(0, 0), (1, 0), (2, 0), (3, 0), (4, 0)], 0.5), Some((2, 0)));
    }

    #[test]
    fn bad_settings_are_named() {
        let cfg = Exp4Config { appear_at: 1.5, ..Exp4Config::new(1) };
        let e = run(&cfg, &AtomicBool::new(false), &mut |_| {}).expect_err("bad");
        assert!(e.to_string().contains("appear_at 1.5"), "{e}");
        let cfg = Exp4Config { robot_radius_cm: 40.0, ..Exp4Config::new(1) };
        let e = run(&cfg, &AtomicBool::new(false), &mut |_| {}).expect_err("bad");
        assert!(e.to_string().contains("does not fit"), "{e}");
    }
}
