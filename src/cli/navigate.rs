//! `acotc navigate` and `acotc sim-robot`: Mode II.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::anyhow;
use clap::Args;
use serde_json::json;
use serialport::SerialPort as _;

use super::{AcoArgs, Failure, MapArgs, bad, io, limits, link_failure, parse_cell};
use crate::error::Kind;
use crate::figures::nav_anim::{NavAnimOptions, NavRecorder, default_options};
use crate::map::{Cell, GridMap};
use crate::robot::connect::LinkSpec;
use crate::robot::events::count;
use crate::robot::mission::{self, Mission, MissionEvent, RobotSpec};
use crate::robot::navigator::{NavConfig, NavEvent, NavReport, Outcome};
use crate::robot::serial;
use crate::robot::sim::{self, FaultKind, FaultPlan, SimConfig, SimRobot, SimStatus};

/// Options of the simulated robot, shared by `navigate --robot sim` and `sim-robot`.
#[derive(Debug, Args)]
pub struct SimOptions {
    /// Simulated seconds per real second (default: 20 for `navigate`, 1 for `sim-robot`).
    #[arg(long, value_parser = limits::time_scale, help = limits::TIME_SCALE.help("Simulated seconds per real second (default: 20 for `navigate`, 1 for `sim-robot`)."))]
    pub time_scale: Option<f64>,
    /// IR sensor range of the simulated robot, cm.
    #[arg(long, default_value_t = sim::DEFAULT_SENSOR_RANGE_CM, value_parser = limits::sensor_range, help = limits::SENSOR_RANGE.help("IR sensor range of the simulated robot, cm."))]
    pub sensor_range: f64,
    /// Odometry noise of the simulated robot (relative wheel speed standard deviation).
    #[arg(long, default_value_t = 0.0, value_parser = limits::noise, help = limits::NOISE.help("Odometry noise of the simulated robot (relative wheel speed standard deviation)."))]
    pub noise: f64,
    /// A fault the simulated robot injects (--fault-rate, --fault-after, --fault-duration tune it).
    #[arg(long, value_parser = super::described::<FaultKind>(FaultKind::ALL.map(|k| (k.name(), k.describe()))))]
    pub fault: Option<FaultKind>,
    /// Probability per line (corrupt, drop) or per 20 ms tick (garbage).
    #[arg(long, default_value_t = 0.1, value_parser = limits::fault_rate, help = limits::FAULT_RATE.help("Probability per line (corrupt, drop) or per 20 ms tick (garbage)."))]
    pub fault_rate: f64,
    /// Waypoints reached before a disconnect or reset.
    #[arg(long, default_value_t = 2, value_parser = limits::fault_after, help = limits::FAULT_AFTER.help("Waypoints reached before a disconnect or reset."))]
    pub fault_after: u16,
    /// Seconds the radio stays silent on a disconnect (0 = for good).
    #[arg(long, default_value_t = 1.0, value_parser = limits::fault_duration, help = limits::FAULT_DURATION.help("Seconds the radio stays silent on a disconnect (0 = for good)."))]
    pub fault_duration: f64,
    /// Protocol version the simulated robot announces (1: an old robot that never sends `SIDE`).
    #[arg(long, default_value_t = crate::robot::protocol::VERSION, value_parser = limits::sim_protocol, help = limits::SIM_PROTOCOL.help("Protocol version the simulated robot announces (1: an old robot that never sends SIDE)."))]
    pub sim_protocol: u16,
    /// The simulated robot's clock: `lock-step` (it stands still while it waits for a reply, as
    /// the BS2 Boe-Bot does, and talks only right after a tick, so a seed repeats a navigation
    /// exactly, however busy the machine) or `real-time` (it drives on while it waits, as the
    /// Shield-Bot does). Default: lock-step for `navigate`, real-time for `sim-robot`.
    #[arg(long, value_enum)]
    pub sim_clock: Option<SimClock>,
}

impl SimOptions {
    fn config(
        &self,
        world: GridMap,
        start: Cell,
        seed: u64,
        default_scale: f64,
        default_clock: SimClock,
    ) -> Result<SimConfig, Failure> {
        let mut cfg = SimConfig::new(world);
        cfg.start = start;
        cfg.time_scale = self.time_scale.unwrap_or(default_scale);
        cfg.sensor_range_cm = self.sensor_range;
        cfg.noise = self.noise;
        cfg.protocol = self.sim_protocol;
        cfg.lock_step = self.sim_clock.unwrap_or(default_clock) == SimClock::LockStep;
        cfg.seed = seed;
        cfg.faults = FaultPlan {
            kind: self.fault,
            rate: self.fault_rate,
            after: self.fault_after,
            duration_s: self.fault_duration,
        };
        // The options were checked by their parsers; this also checks the start on the world.
        cfg.validate().map_err(|e| bad(anyhow!("simulated robot: {e}")))?;
        Ok(cfg)
    }
}

/// The simulated robot's clock (`--sim-clock`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum SimClock {
    /// It stands while it waits for a reply and talks only after a tick: seeded runs repeat.
    LockStep,
    /// It drives on while it waits, in real time (scaled by `--time-scale`).
    RealTime,
}

/// `acotc navigate MAP --robot …`.
#[derive(Debug, Args)]
pub struct NavigateArgs {
    #[command(flatten)]
    map: MapArgs,
    #[command(flatten)]
    aco: AcoArgs,
    /// The robot: `sim`, `serial:PATH[@BAUD]` (Bluetooth SPP /dev/rfcomm0, COM3, a pty) or `ble:NAME`.
    #[arg(long, default_value = "sim")]
    robot: String,
    /// The simulated robot's world (with obstacles the planner's map lacks); default: the map.
    #[arg(long)]
    world: Option<PathBuf>,
    /// Print one JSON object at the end.
    #[arg(long)]
    json: bool,
    /// No progress on stderr (the navigation's events and poses); errors still print.
    #[arg(long)]
    quiet: bool,
    /// Seconds without a valid line before the link counts as lost.
    #[arg(long, default_value_t = crate::robot::navigator::DEFAULT_LINK_TIMEOUT_S, value_parser = limits::link_timeout, help = limits::LINK_TIMEOUT.help("Seconds without a valid line before the link counts as lost."))]
    link_timeout: f64,
    /// The robot's outer radius in cm; with the map's cell size it gives the C-space radius in
    /// cells. Default: the Boe-Bot's (10 cm) where such a body has a route on the map, else the
    /// map's own robot radius (0 = a point robot), with a message saying so and how to scale the
    /// cells (`--cell-cm`).
    #[arg(long, value_parser = limits::body_radius_cm, help = limits::BODY_RADIUS_CM.help(&format!("The robot's outer radius in cm; with the map's cell size it gives the C-space radius in cells. Default: the Boe-Bot's ({BOE_BOT_RADIUS_CM} cm) where such a body has a route on the map, else the map's own robot radius (0 = a point robot), with a message saying so and how to scale the cells (--cell-cm).")))]
    robot_radius_cm: Option<f64>,
    /// The map's cells in cm instead of the map file's own size (the world of `--robot sim`
    /// takes the same).
    #[arg(long, value_parser = limits::cell_cm, help = limits::CELL_CM.help("The map's cells in cm instead of the map file's own size (the world of --robot sim takes the same)."))]
    cell_cm: Option<f64>,
    /// How far the driven segments keep from the C-space border where they can, in cells (at
    /// least 0.5, what every grid step keeps).
    #[arg(long, default_value_t = 1.0, value_parser = limits::margin, help = limits::MARGIN.help("How far the driven segments keep from the C-space border where they can, in cells (at least 0.5, what every grid step keeps)."))]
    margin: f64,
    /// How the host localises the robot: `mcl` (a particle filter predicted from every pose
    /// report and weighed by the side readings and each stop's readings, the scan match where it
    /// has no correction; the robot is given its estimate with SETPOSE while it drives and at
    /// stops; the default: measured to reach more often, docs/BENCHMARKS.md) or `scan` (a scan
    /// match of each stop's readings only, nothing between stops).
    #[arg(long, value_enum, default_value_t = Localize::Mcl)]
    localize: Localize,
    /// Particles of `--localize mcl`.
    #[arg(long, default_value_t = crate::robot::mcl::DEFAULT_PARTICLES, value_parser = limits::particles, help = limits::PARTICLES.help("Particles of --localize mcl."))]
    particles: usize,
    /// At the target by its estimate, the robot localised with `--localize mcl` and sending side
    /// readings looks around this many times at most before it counts as arrived: a small loop
    /// around the target's centre that sweeps its side sensors over every direction, where the
    /// map has a wall or its edge within their reach; after a look that moved the estimate off the
    /// target it drives there again. 0: it counts as arrived at once (the ablation).
    #[arg(long, default_value_t = crate::robot::navigator::DEFAULT_LOOKS, value_parser = limits::looks, help = limits::LOOKS.help("At the target by its estimate, the robot localised with --localize mcl and sending side readings looks around this many times at most before it counts as arrived: a small loop around the target's centre that sweeps its side sensors over every direction, where the map has a wall or its edge within their reach; after a look that moved the estimate off the target it drives there again. 0: it counts as arrived at once (the ablation)."))]
    looks: usize,
    /// Write a PNG of the navigation: the map, the first route, the reported obstacles, the last
    /// route and the driven trajectory.
    #[arg(long, value_name = "OUT.png")]
    plot: Option<PathBuf>,
    /// Also write the navigation as an animated GIF: the map, the obstacles the planner knows
    /// (those the robot reports appearing as it reports them; with `--robot sim`, the world's
    /// obstacles not reported yet drawn faintly), the true path (`--robot sim`) and the estimated
    /// one, the current route, start, target, a legend, the frame number and the time. A frame per
    /// route planned, waypoint reached and obstacle reported or forgotten, and one at the end; at
    /// most 150 frames (spaced further apart on long navigations); maps above 512 cells a side are
    /// pooled to 512 pixels, beside a 200-pixel legend.
    #[arg(long, value_name = "FILE.gif")]
    gif: Option<PathBuf>,
    /// A frame every N of the GIF's events (the end always has one).
    #[arg(long = "gif-every", value_name = "N", default_value_t = 1, requires = "gif",
          value_parser = limits::gif_every, help = limits::GIF_EVERY.help("A frame every N of the GIF's events (the end always has one)."))]
    gif_every: usize,
    /// Give up after this many seconds.
    #[arg(long, default_value_t = crate::robot::navigator::DEFAULT_DEADLINE_S, value_parser = limits::timeout, help = limits::TIMEOUT.help("Give up after this many seconds."))]
    timeout: f64,
    #[command(flatten)]
    sim: SimOptions,
}

/// The Boe-Bot's outer radius in cm: a conservative figure for its 10.4 cm × 13 cm chassis with
/// wheels ("Robotics with the Boe-Bot"), navigate's default body.
pub const BOE_BOT_RADIUS_CM: f64 = 10.0;

/// Whether a robot of `radius_cm` on cells of `cell_cm` finds a route from `map`'s start to its
/// target (both ends free of its body).
fn body_fits(map: &GridMap, radius_cm: f64, cell_cm: f64) -> bool {
    let mut m = map.clone();
    m.set_cell_size_cm(cell_cm).is_ok()
        && m.set_robot_radius(crate::robot::navigator::cspace_radius(radius_cm, cell_cm)).is_ok()
        && crate::baseline::optimal(&crate::map::CSpace::new(&m), m.start(), m.target()).is_some()
}

/// Why the Boe-Bot is not the default body on `map`, and the smallest cell size (of 1.25, 1.5,
/// 2, 2.5, 3 and 4 times the map's) at which it would fit.
fn boe_bot_hint(map: &GridMap) -> String {
    let cell = map.cell_size_cm();
    let larger = [1.25, 1.5, 2.0, 2.5, 3.0, 4.0].map(|k| k * cell);
    let fits = larger.iter().copied().find(|&c| body_fits(map, BOE_BOT_RADIUS_CM, c));
    let how = fits.map_or_else(
        || format!("It does not fit at cells up to {:.0} cm either", 4.0 * cell),
        |c| format!("With --cell-cm {c} (a map {:.1} m wide) it fits", c * map.width() as f64 / 100.0),
    );
    format!(
        "the Boe-Bot (radius {BOE_BOT_RADIUS_CM} cm) does not fit this map at {cell} cm cells: a body that size has no \
         route from {:?} to {:?}; planning for the map's own robot instead. {how}; --robot-radius-cm R chooses the body",
        map.start(),
        map.target()
    )
}

/// Puts the robot's footprint on the map: `radius_cm`, by default the Boe-Bot's where it fits
/// the map ([`BOE_BOT_RADIUS_CM`]) and else the one the map's robot radius stands for, gives the
/// C-space radius ([`crate::robot::navigator::cspace_radius`]). Returns the radius in cm and, when
/// the Boe-Bot did not fit, why and how to scale the cells.
pub(crate) fn footprint(map: &mut GridMap, radius_cm: Option<f64>) -> Result<(f64, Option<String>), Failure> {
    let cell = map.cell_size_cm();
    let cm = match radius_cm {
        Some(cm) => cm,
        None if body_fits(map, BOE_BOT_RADIUS_CM, cell) => BOE_BOT_RADIUS_CM,
        None => {
            let own = crate::robot::navigator::radius_cm_of(map.robot_radius(), cell);
            return Ok((own, Some(boe_bot_hint(map))));
        }
    };
    map.set_robot_radius(crate::robot::navigator::cspace_radius(cm, cell))
        .map_err(|e| bad(anyhow!("--robot-radius-cm {cm}: {e} (cells of {cell} cm)")))?;
    Ok((cm, None))
}

/// The robot `navigate` drives: the simulated one in its world (returned too when a GIF draws it),
/// with a body of `radius_cm`, or a link.
fn robot_spec(a: &NavigateArgs, map: &GridMap, radius_cm: f64) -> Result<(RobotSpec, Option<GridMap>), Failure> {
    if a.robot != "sim" {
        if a.world.is_some() || a.sim.fault.is_some() {
            eprintln!("navigate: --world and --fault only apply to --robot sim (or to `acotc sim-robot`)");
        }
        return Ok((RobotSpec::Link(link_spec(&a.robot)?), None));
    }
    let world = sim_world(a.world.as_deref(), map)?;
    let gif_world = a.gif.is_some().then(|| world.clone());
    let mut scfg = a.sim.config(world, map.start(), a.aco.seed, 20.0, SimClock::LockStep)?;
    scfg.body_radius_cm = radius_cm;
    Ok((RobotSpec::Simulated(Box::new(scfg)), gif_world))
}

/// `acotc sim-robot`: a simulated Boe-Bot on a pseudo-terminal.
#[derive(Debug, Args)]
#[command(after_help = "The simulated robot runs in real time (--time-scale 1: a 3 m route takes some 40 s, as \
on the Boe-Bot; --time-scale 20 runs it 20 times faster) until killed. It prints a line on stderr when a \
host connects, a route arrives, a waypoint is reached or an obstacle detected (--verbose: every line sent and \
received).")]
pub struct SimRobotArgs {
    /// The world map (default: an empty 50 × 50 map of 4 cm cells).
    #[arg(long)]
    world: Option<PathBuf>,
    /// The cell the robot stands on at power-up (default: the world's start).
    #[arg(long, value_parser = parse_cell)]
    start: Option<Cell>,
    /// Seed for noise and faults.
    #[arg(long, default_value_t = 1, value_parser = limits::seed, help = format!("Seed for noise and faults. Accepted: {}.", limits::SEED_RANGE))]
    seed: u64,
    /// Log every line received and sent on stderr.
    #[arg(long)]
    verbose: bool,
    #[command(flatten)]
    sim: SimOptions,
}

/// How `navigate` localises the robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Localize {
    /// Monte Carlo localisation (a particle filter).
    Mcl,
    /// A scan match of each stop's readings against the map.
    Scan,
}

/// The particle filter of `--localize mcl` for a robot with IR range `sensor_range_cm` and a
/// body of `radius_cm`: its motion model's noise is the simulated robot's `--noise` (a real
/// robot's odometry is taken to drift like [`NavConfig::drift`]), at least
/// [`crate::robot::mcl::MIN_WHEEL_NOISE`] (whole-cm and whole-degree pose reports are never exact).
fn mcl_config(a: &NavigateArgs, radius_cm: f64) -> Option<crate::robot::mcl::MclConfig> {
    if a.localize != Localize::Mcl {
        return None;
    }
    let noise = if a.robot == "sim" { a.sim.noise } else { NavConfig::default().drift };
    let mut c = crate::robot::mcl::MclConfig::for_robot(
        noise.max(crate::robot::mcl::MIN_WHEEL_NOISE),
        a.sim.sensor_range,
        radius_cm,
    );
    c.particles = a.particles;
    c.seed = a.aco.seed;
    Some(c)
}

/// The robot of `--robot serial:…|ble:…`.
fn link_spec(spec: &str) -> Result<LinkSpec, Failure> {
    if !spec.starts_with("serial:") && !spec.starts_with("ble:") {
        return Err(bad(anyhow!("--robot '{spec}': expected sim, serial:PATH[@BAUD] or ble:NAME")));
    }
    spec.parse().map_err(|e| bad(anyhow!("--robot {spec}: {e}")))
}

/// Runs `acotc navigate`.
///
/// # Errors
/// A [`Failure`]: 1 when no route is left, 2 on bad input, 3 on a link failure.
pub fn navigate(a: NavigateArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let mut map = a.map.load()?;
    if let Some(c) = a.cell_cm {
        map.set_cell_size_cm(c).map_err(|e| bad(anyhow!("--cell-cm {c}: {e}")))?;
    }
    let (radius_cm, body_note) = footprint(&mut map, a.robot_radius_cm)?;
    if let Some(p) = &a.gif {
        check_out_dir("--gif", p)?;
    }
    if !a.quiet {
        if let Some(note) = &body_note {
            eprintln!("navigate: {note}");
        }
        eprintln!("navigate: {}", crate::robot::navigator::footprint(radius_cm, &map));
    }
    let params = a.aco.params_with(a.aco.algo, crate::aco::Params::recommended_for_robot);
    params.validate().map_err(Failure::from)?;
    // The parsers bound both (at most a day), so the conversions cannot fail; a bad value is still
    // an error, never a panic.
    let seconds = |what: &str, v: f64| {
        Duration::try_from_secs_f64(v).map_err(|e| bad(anyhow!("{what} {v}: {e}; accepted: (0, 86400] s")))
    };
    let cfg = NavConfig {
        link_timeout: seconds("--link-timeout", a.link_timeout)?,
        deadline: seconds("--timeout", a.timeout)?,
        margin_cells: a.margin,
        mcl: mcl_config(&a, radius_cm),
        looks: a.looks,
        ..NavConfig::default()
    };
    let (robot, gif_world) = robot_spec(&a, &map, radius_cm)?;
    // Ctrl-C: the navigator answers the robot's next request with STOP, waits for it to confirm,
    // and the command exits 130; a second Ctrl-C exits at once.
    let cancel = super::interrupt::on_ctrl_c("navigate: Ctrl-C: telling the robot to stop");
    let opts = NavAnimOptions { every: a.gif_every, ..default_options() };
    let mut gif = a.gif.as_ref().map(|_| NavRecorder::new(&map, gif_world.as_ref(), &opts));
    let cell_cm = map.cell_size_cm();
    let t0 = Instant::now();
    let mut poses = 0usize;
    let mission = Mission { map: map.clone(), params, seed: a.aco.seed, nav: cfg, robot };
    let done = mission::run(mission, &cancel, &mut |e| {
        let (e, truth) = match e {
            MissionEvent::Nav(e, truth) => (e, truth),
            MissionEvent::Connecting(line) => {
                if !a.quiet {
                    eprintln!("navigate: {line}");
                }
                return;
            }
            MissionEvent::Simulator(_) => return,
        };
        if let Some(g) = &mut gif {
            g.event(t0.elapsed().as_secs_f64(), e, truth);
        }
        if a.quiet {
            return;
        }
        if let NavEvent::Pose { x_cm, y_cm, heading_deg, state } = e {
            poses += 1;
            if poses % 20 == 1 {
                eprintln!("navigate: pose ({x_cm:.0}, {y_cm:.0}) cm, heading {heading_deg:.0}°, {state:?}");
            }
        } else if let Some(line) = e.describe_in(Some(cell_cm)) {
            eprintln!("navigate: {line}");
        }
    })
    .map_err(|e| Failure::new(e.kind(), e))?;
    let report = done.nav;
    let sim_status = done.truth.as_ref().map(|t| t.status.clone());
    let pose_error = done.truth.as_ref().and_then(crate::robot::mission::Truth::pose_error);
    let optimum_cm = done.truth.as_ref().and_then(|t| t.optimum_cm);
    if let Some(p) = &a.plot {
        let first = report.events.iter().find_map(|t| match &t.event {
            NavEvent::Planned { cells, .. } => Some(cells.clone()),
            _ => None,
        });
        let truth = done.truth.as_ref().map(|t| t.trajectory.as_slice());
        crate::figures::robot::navigation_figure(&map, &report, &first.unwrap_or_default(), truth, p)
            .map_err(|e| bad(anyhow!("--plot {}: {e}", p.display())))?;
    }
    let gif_out = match (&a.gif, &gif) {
        (Some(p), Some(rec)) => Some(write_gif(p, rec)?),
        _ => None,
    };
    let body = match (a.robot_radius_cm, &body_note) {
        (Some(_), _) => "given",
        (None, None) => "boe-bot",
        (None, Some(_)) => "map",
    };
    let summary = Summary {
        map: &map,
        radius_cm,
        body,
        body_note: body_note.as_deref(),
        sim: sim_status.as_ref(),
        pose_error,
        optimum_cm,
        gif: gif_out.as_ref(),
    };
    if a.json {
        let mut v = serde_json::to_value(&report).map_err(|e| bad(anyhow!(e)))?;
        if let Some(o) = v.as_object_mut() {
            o.insert("robot".into(), json!(a.robot));
            o.insert("seed".into(), json!(a.aco.seed));
            o.insert("localize".into(), json!(if a.localize == Localize::Mcl { "mcl" } else { "scan" }));
            summary.json(o);
        }
        writeln!(out, "{v}").map_err(io)?;
    } else {
        summary.text(&report, out)?;
    }
    let Some(kind) = report.outcome.failure_kind() else { return Ok(()) };
    let error = match &report.outcome {
        Outcome::NoRoute(why) => anyhow!("no route left: {why}; the robot was told to stop"),
        Outcome::LinkFailure(why) => anyhow!("link failure: {why}"),
        _ => anyhow!("cancelled; the robot was told to stop"),
    };
    Err(Failure::new(kind, error))
}

/// A bad output path before the navigation rather than after it: its directory must exist.
fn check_out_dir(option: &str, path: &Path) -> Result<(), Failure> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() && !dir.is_dir() => {
            Err(bad(anyhow!("{option} {}: the directory {} does not exist", path.display(), dir.display())))
        }
        _ => Ok(()),
    }
}

/// The simulated robot's world: `--world` (the map's size; it takes the map's cell size), or the
/// map itself.
fn sim_world(path: Option<&Path>, map: &GridMap) -> Result<GridMap, Failure> {
    let Some(p) = path else { return Ok(map.clone()) };
    let mut w = crate::map::formats::load(p).map_err(bad)?;
    if (w.width(), w.height()) != (map.width(), map.height()) {
        return Err(bad(anyhow!(
            "--world {} is {}×{}, the map is {}×{}",
            p.display(),
            w.width(),
            w.height(),
            map.width(),
            map.height()
        )));
    }
    w.set_cell_size_cm(map.cell_size_cm()).map_err(bad)?;
    Ok(w)
}

/// What `--gif` wrote.
struct GifOut {
    path: PathBuf,
    frames: usize,
    size: (usize, usize),
    bytes: usize,
}

/// Draws the navigation's GIF and writes it to `path` (atomically).
fn write_gif(path: &Path, rec: &NavRecorder) -> Result<GifOut, Failure> {
    let bytes = rec.gif().map_err(|e| bad(anyhow!("--gif {}: {e}", path.display())))?;
    crate::plot::write_atomic(path, &bytes).map_err(|e| bad(anyhow!("--gif {e}")))?;
    Ok(GifOut { path: path.to_path_buf(), frames: rec.frame_count(), size: rec.size(), bytes: bytes.len() })
}

/// What `navigate` reports beside the navigator's report.
struct Summary<'a> {
    map: &'a GridMap,
    radius_cm: f64,
    /// Where the body came from: "given" (--robot-radius-cm), "boe-bot", "map" (the Boe-Bot did
    /// not fit, `body_note` says why).
    body: &'static str,
    body_note: Option<&'a str>,
    sim: Option<&'a SimStatus>,
    pose_error: Option<crate::robot::mission::PoseError>,
    optimum_cm: Option<f64>,
    gif: Option<&'a GifOut>,
}

impl Summary<'_> {
    /// How far the simulated robot truly stands from the target cell's centre, cm.
    fn true_target_error_cm(&self) -> Option<f64> {
        let st = self.sim?;
        let (tx, ty) = crate::map::cell_centre_cm(self.map.target(), self.map.cell_size_cm());
        Some((st.pose.x - tx).hypot(st.pose.y - ty))
    }

    /// Adds the fields to `--json`'s object.
    fn json(&self, o: &mut serde_json::Map<String, serde_json::Value>) {
        let map = self.map;
        o.insert("map".into(), json!(map.name()));
        o.insert("cell_size_cm".into(), json!(map.cell_size_cm()));
        o.insert("robot_radius_cm".into(), json!(self.radius_cm));
        o.insert("robot_body".into(), json!(self.body));
        o.insert("robot_body_note".into(), json!(self.body_note));
        o.insert("cspace_radius_cells".into(), json!(map.robot_radius()));
        o.insert("moves".into(), json!(map.moves()));
        o.insert("start".into(), json!(map.start()));
        o.insert("target".into(), json!(map.target()));
        // What only the simulated world knows: real contacts and the distance truly driven.
        if let Some(st) = self.sim {
            o.insert("collisions".into(), json!(st.collisions));
            o.insert("true_distance_cm".into(), json!(st.distance_cm));
            // How far the robot's estimate was from where it truly stood while driving (mean,
            // largest, at the end), and how far it truly stands from the target's centre.
            let last = (st.pose.x - st.odometry.x).hypot(st.pose.y - st.odometry.y);
            let pe = self.pose_error.unwrap_or(crate::robot::mission::PoseError { mean: last, max: last, last });
            o.insert("pose_error_cm".into(), json!(pe));
            o.insert("true_target_error_cm".into(), json!(self.true_target_error_cm()));
        }
        o.insert("optimum_cm".into(), json!(self.optimum_cm));
        if let Some(g) = self.gif {
            o.insert("gif".into(), json!(g.path.display().to_string()));
            o.insert("gif_frames".into(), json!(g.frames));
            o.insert("gif_size_px".into(), json!([g.size.0, g.size.1]));
            o.insert("gif_bytes".into(), json!(g.bytes));
        }
    }

    /// The text summary.
    fn text(&self, report: &NavReport, out: &mut dyn Write) -> Result<(), Failure> {
        writeln!(
            out,
            "{}: {}, {} reported, {:.1} cm driven, {} sent, {} rejected, {:.1} s",
            if report.reached { "reached the target" } else { "did not reach the target" },
            count(report.replans, "replan"),
            count(report.obstacles_reported, "obstacle"),
            report.distance_cm,
            count(report.waypoints_sent, "waypoint"),
            count(usize::try_from(report.rejected_lines).unwrap_or(usize::MAX), "line"),
            report.elapsed_s
        )
        .map_err(io)?;
        let map = self.map;
        writeln!(
            out,
            "footprint: {}; {}",
            crate::robot::navigator::footprint(self.radius_cm, map),
            map.moves().label()
        )
        .map_err(io)?;
        if let Some(p) = report.paths.last() {
            let wps: Vec<String> = p
                .waypoints
                .iter()
                .map(|w| format!("({:.0}, {:.0}) cm turn {:+.0}°", w.x_cm, w.y_cm, w.turn_deg))
                .collect();
            writeln!(out, "last drivable path: {:.1} cm, {}", p.length_cm, wps.join(", ")).map_err(io)?;
        }
        if let Some(st) = self.sim {
            let best = self.optimum_cm.map_or_else(|| "no route on the world".into(), |c| format!("{c:.1} cm"));
            writeln!(
                out,
                "simulated robot: {}, {:.1} cm truly driven (shortest route on the world: {best}), {}",
                count(st.collisions as usize, "collision"),
                st.distance_cm,
                count(report.pose_corrections, "pose correction")
            )
            .map_err(io)?;
        }
        let l = &report.localization;
        if l.particles > 0 {
            writeln!(
                out,
                "localisation: particle filter of {} particles, weighed {} times, {} SETPOSE while driving; spread {:.1} cm at the end (mean {:.1} cm), unsure after {} of the weighings; {} readings of things off the map left out; {} around at the target",
                l.particles,
                l.corrections,
                l.fixes_driving,
                l.final_spread_cm,
                l.mean_spread_cm,
                l.unsure,
                l.unmapped_readings,
                crate::robot::events::count(l.looks, "look"),
            )
            .map_err(io)?;
        }
        if let Some(pe) = self.pose_error {
            writeln!(
                out,
                "pose error against the simulator's truth: {:.1} cm at the end, mean {:.1} cm, max {:.1} cm",
                pe.last, pe.mean, pe.max
            )
            .map_err(io)?;
        }
        if let Some(d) = self.true_target_error_cm() {
            // "Reached" is judged from the robot's estimate; the simulator knows where it stands.
            let far = report.reached && d > self.map.cell_size_cm();
            let note = if far { ": more than a cell, so it arrived by its estimate only" } else { "" };
            writeln!(out, "the simulated robot truly stands {d:.1} cm from the target's centre{note}").map_err(io)?;
        }
        if let Some(g) = self.gif {
            writeln!(
                out,
                "gif: {}, {}×{} px, {} bytes, written to {}",
                count(g.frames, "frame"),
                g.size.0,
                g.size.1,
                g.bytes,
                g.path.display()
            )
            .map_err(io)?;
        }
        Ok(())
    }
}

/// Runs `acotc sim-robot`: opens a pseudo-terminal, prints its path on the first stdout line,
/// then behaves as a Boe-Bot on it until killed (or a permanent disconnect fault).
///
/// # Errors
/// A [`Failure`]: 2 on bad input, 3 when the pseudo-terminal cannot be opened.
pub fn sim_robot(a: SimRobotArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let world = match &a.world {
        Some(p) => crate::map::formats::load(p).map_err(bad)?,
        None => GridMap::new(50, 50).map_err(bad)?,
    };
    let start = a.start.unwrap_or_else(|| world.start());
    let mut cfg = a.sim.config(world, start, a.seed, 1.0, SimClock::RealTime)?;
    cfg.verbose = a.verbose;
    cfg.progress = true;
    let (master, slave) = pty_pair()?;
    let path = slave.name().ok_or_else(|| link_failure(anyhow!("the pseudo-terminal has no path")))?;
    writeln!(out, "{path}").map_err(io)?;
    out.flush().map_err(io)?;
    eprintln!(
        "sim-robot: a simulated Boe-Bot on {path} (time scale {}); connect with `acotc navigate MAP --robot serial:{path}`",
        cfg.time_scale
    );
    let robot = SimRobot::new(cfg);
    let why = robot.run(Box::new(serial::SerialTransport::from_port(Box::new(master), &path)));
    // The slave end stays open until here, so the host's reads never see a vanished peer early.
    drop(slave);
    eprintln!("sim-robot: {why}");
    Ok(())
}

fn pty_pair() -> Result<(serialport::TTYPort, serialport::TTYPort), Failure> {
    serialport::TTYPort::pair().map_err(|e| link_failure(anyhow!("cannot open a pseudo-terminal: {e}")))
}
