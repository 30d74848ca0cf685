//! `acotc navigate` and `acotc sim-robot`: Mode II (issue 4).

use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use anyhow::anyhow;
use clap::Args;
use serde_json::json;
use serialport::SerialPort as _;

use super::{AcoArgs, Failure, MapArgs, bad, io, parse_cell};
use crate::map::{Cell, GridMap};
use crate::robot::link::{Framed, RobotLink, mem_pair};
use crate::robot::navigator::{NavConfig, NavEvent, Navigator, Outcome};
use crate::robot::sim::{self, FaultKind, FaultPlan, SimConfig, SimRobot};
use crate::robot::{ble, serial};

/// Options of the simulated robot, shared by `navigate --robot sim` and `sim-robot`.
#[derive(Debug, Args)]
pub struct SimOptions {
    /// Simulated seconds per real second.
    #[arg(long)]
    pub time_scale: Option<f64>,
    /// IR sensor range of the simulated robot, cm.
    #[arg(long, default_value_t = sim::DEFAULT_SENSOR_RANGE_CM)]
    pub sensor_range: f64,
    /// Odometry noise of the simulated robot (relative wheel speed standard deviation).
    #[arg(long, default_value_t = 0.0)]
    pub noise: f64,
    /// A fault the simulated robot injects.
    #[arg(long, value_enum)]
    pub fault: Option<FaultKind>,
    /// Probability per line (corrupt, drop) or per 20 ms tick (garbage).
    #[arg(long, default_value_t = 0.1)]
    pub fault_rate: f64,
    /// Waypoints reached before a disconnect or reset.
    #[arg(long, default_value_t = 2)]
    pub fault_after: u16,
    /// Seconds the radio stays silent on a disconnect (0 = for good).
    #[arg(long, default_value_t = 1.0)]
    pub fault_duration: f64,
}

impl SimOptions {
    fn config(&self, world: GridMap, start: Cell, seed: u64, default_scale: f64) -> Result<SimConfig, Failure> {
        let scale = self.time_scale.unwrap_or(default_scale);
        if !(scale.is_finite() && scale > 0.0) {
            return Err(bad(anyhow!("--time-scale {scale}: must be a positive number")));
        }
        if !(0.0..=1.0).contains(&self.fault_rate) {
            return Err(bad(anyhow!("--fault-rate {}: must lie in [0, 1]", self.fault_rate)));
        }
        if !(self.sensor_range.is_finite() && self.sensor_range > 0.0) {
            return Err(bad(anyhow!("--sensor-range {}: must be a positive number of cm", self.sensor_range)));
        }
        if !world.contains(start) || world.is_obstacle(start) {
            return Err(bad(anyhow!(
                "the robot's start ({},{}) is off the world map or on an obstacle",
                start.0,
                start.1
            )));
        }
        let mut cfg = SimConfig::new(world);
        cfg.start = start;
        cfg.time_scale = scale;
        cfg.sensor_range_cm = self.sensor_range;
        cfg.noise = self.noise.max(0.0);
        cfg.seed = seed;
        cfg.faults = FaultPlan {
            kind: self.fault,
            rate: self.fault_rate,
            after: self.fault_after,
            duration_s: self.fault_duration,
        };
        Ok(cfg)
    }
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
    /// Seconds without a valid line before the link counts as lost.
    #[arg(long, default_value_t = 2.0)]
    link_timeout: f64,
    /// Give up after this many seconds.
    #[arg(long, default_value_t = 600.0)]
    timeout: f64,
    #[command(flatten)]
    sim: SimOptions,
}

/// `acotc sim-robot`: a simulated Boe-Bot on a pseudo-terminal.
#[derive(Debug, Args)]
pub struct SimRobotArgs {
    /// The world map (default: an empty 50 × 50 map of 4 cm cells).
    #[arg(long)]
    world: Option<PathBuf>,
    /// The cell the robot stands on at power-up (default: the world's start).
    #[arg(long, value_parser = parse_cell)]
    start: Option<Cell>,
    /// Seed for noise and faults.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    sim: SimOptions,
}

fn open_link(spec: &str) -> Result<Box<dyn RobotLink>, Failure> {
    let link_failure = |e: crate::robot::link::LinkError| Failure { code: 3, error: anyhow!("{e}") };
    if let Some(rest) = spec.strip_prefix("serial:") {
        let (path, baud) = serial::parse_spec(rest).map_err(|e| bad(anyhow!("--robot {spec}: {e}")))?;
        let t = serial::SerialTransport::open(&path, baud).map_err(link_failure)?;
        Ok(Box::new(Framed::new(Box::new(t))))
    } else if let Some(name) = spec.strip_prefix("ble:") {
        if name.is_empty() {
            return Err(bad(anyhow!("--robot {spec}: no device name after 'ble:'")));
        }
        let t = ble::BleTransport::connect(name).map_err(link_failure)?;
        Ok(Box::new(Framed::new(Box::new(t))))
    } else {
        Err(bad(anyhow!("--robot '{spec}': expected sim, serial:PATH[@BAUD] or ble:NAME")))
    }
}

/// Runs `acotc navigate`.
///
/// # Errors
/// A [`Failure`]: 1 when no route is left, 2 on bad input, 3 on a link failure.
pub fn navigate(a: NavigateArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let map = a.map.load()?;
    let params = a.aco.params();
    params.validate().map_err(bad)?;
    for (what, v) in [("--link-timeout", a.link_timeout), ("--timeout", a.timeout)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(bad(anyhow!("{what} {v}: must be a positive number of seconds")));
        }
    }
    let cfg = NavConfig {
        link_timeout: Duration::from_secs_f64(a.link_timeout),
        deadline: Duration::from_secs_f64(a.timeout),
        ..NavConfig::default()
    };
    let navigator = Navigator::new(&map, &params, a.aco.seed, cfg).map_err(bad)?;
    let mut sim_thread = None;
    let mut link: Box<dyn RobotLink> = if a.robot == "sim" {
        let world = match &a.world {
            Some(p) => {
                let w = crate::map::formats::load(p).map_err(bad)?;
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
                let mut w = w;
                w.set_cell_size_cm(map.cell_size_cm()).map_err(bad)?;
                w
            }
            None => map.clone(),
        };
        let scfg = a.sim.config(world, map.start(), a.aco.seed, 20.0)?;
        let (host, robot) = mem_pair();
        sim_thread = Some(sim::spawn(scfg, Box::new(robot)));
        Box::new(Framed::new(Box::new(host)))
    } else {
        if a.world.is_some() || a.sim.fault.is_some() {
            eprintln!("navigate: --world and --fault only apply to --robot sim (or to `acotc sim-robot`)");
        }
        open_link(&a.robot)?
    };
    let cancel = AtomicBool::new(false);
    let mut poses = 0usize;
    let report = navigator.run(link.as_mut(), &cancel, &mut |e| {
        if let NavEvent::Pose { x_cm, y_cm, heading_deg, state } = e {
            poses += 1;
            if poses % 20 == 1 {
                eprintln!("navigate: pose ({x_cm:.0}, {y_cm:.0}) cm, heading {heading_deg:.0}°, {state:?}");
            }
        } else if let Some(line) = e.describe() {
            eprintln!("navigate: {line}");
        }
    });
    drop(link);
    if let Some((h, j)) = sim_thread {
        h.stop.store(true, std::sync::atomic::Ordering::Relaxed);
        let _ = j.join();
    }
    if a.json {
        let mut v = serde_json::to_value(&report).map_err(|e| bad(anyhow!(e)))?;
        if let Some(o) = v.as_object_mut() {
            o.insert("map".into(), json!(map.name()));
            o.insert("robot".into(), json!(a.robot));
            o.insert("seed".into(), json!(a.aco.seed));
            o.insert("cell_size_cm".into(), json!(map.cell_size_cm()));
            o.insert("start".into(), json!(map.start()));
            o.insert("target".into(), json!(map.target()));
        }
        writeln!(out, "{v}").map_err(io)?;
    } else {
        writeln!(
            out,
            "{}: {} replans, {} obstacles reported, {:.1} cm driven, {} waypoints sent, {} lines rejected, {:.1} s",
            if report.reached { "reached the target" } else { "did not reach the target" },
            report.replans,
            report.obstacles_reported,
            report.distance_cm,
            report.waypoints_sent,
            report.rejected_lines,
            report.elapsed_s
        )
        .map_err(io)?;
    }
    match report.outcome {
        Outcome::Reached => Ok(()),
        Outcome::NoRoute(why) => {
            Err(Failure { code: 1, error: anyhow!("no route left: {why}; the robot was told to stop") })
        }
        Outcome::LinkFailure(why) => Err(Failure { code: 3, error: anyhow!("link failure: {why}") }),
        Outcome::Cancelled => Err(Failure { code: 3, error: anyhow!("cancelled; the robot was told to stop") }),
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
    let cfg = a.sim.config(world, start, a.seed, 1.0)?;
    let (master, slave) = pty_pair()?;
    let path = slave.name().ok_or_else(|| Failure { code: 3, error: anyhow!("the pseudo-terminal has no path") })?;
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
    serialport::TTYPort::pair().map_err(|e| Failure { code: 3, error: anyhow!("cannot open a pseudo-terminal: {e}") })
}
