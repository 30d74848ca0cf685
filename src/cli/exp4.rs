//! `acotc exp4`: the paper's Experiment 4 on the simulated Boe-Bot.

use std::io::Write;
use std::path::PathBuf;

use anyhow::anyhow;
use clap::Args;
use serde_json::json;

use super::navigate::Localize;
use super::{Failure, bad, io, limits};
use crate::robot::exp4::{self, Exp4Config};
use crate::robot::navigator::{NavEvent, Outcome};

/// `acotc exp4 [--json] [--plot OUT.png] [--seed N]`.
#[derive(Debug, Args)]
pub struct Exp4Args {
    /// Seed of the colony and the robot's noise.
    #[arg(long, default_value_t = 1, value_parser = limits::seed, help = format!("Seed of the colony and the robot's noise. Accepted: {}.", limits::SEED_RANGE))]
    seed: u64,
    /// Print one JSON object at the end (the fields of `navigate --json` and the routes).
    #[arg(long)]
    json: bool,
    /// Write the figure (like the paper's Fig. 12a) to this PNG.
    #[arg(long, value_name = "OUT.png")]
    plot: Option<PathBuf>,
    /// Odometry noise of the simulated robot (relative wheel speed standard deviation).
    #[arg(long, default_value_t = 0.0, value_parser = limits::noise, help = limits::NOISE.help("Odometry noise of the simulated robot (relative wheel speed standard deviation)."))]
    noise: f64,
    /// Simulated seconds per real second.
    #[arg(long, default_value_t = 50.0, value_parser = limits::time_scale, help = limits::TIME_SCALE.help("Simulated seconds per real second."))]
    time_scale: f64,
    /// The robot's outer radius, cm (the Boe-Bot's: 10).
    #[arg(long, default_value_t = exp4::BOEBOT_RADIUS_CM, value_parser = limits::body_radius_cm,
          help = limits::BODY_RADIUS_CM.help("The robot's outer radius, cm (the Boe-Bot's: 10)."))]
    robot_radius_cm: f64,
    /// How the host localises the robot: `mcl` (the particle filter, as `navigate`) or `scan`
    /// (the scan match at stops alone).
    #[arg(long, value_enum, default_value_t = Localize::Mcl)]
    localize: Localize,
    /// Looks around at the target at most, as `navigate --looks` (0: none).
    #[arg(long, default_value_t = crate::robot::navigator::DEFAULT_LOOKS, value_parser = limits::looks, help = limits::LOOKS.help("Looks around at the target at most, as navigate --looks (0: none)."))]
    looks: usize,
    /// No progress on stderr.
    #[arg(long)]
    quiet: bool,
}

/// Runs `acotc exp4`.
///
/// # Errors
/// A [`Failure`]: 1 when the robot did not reach the target, 2 on bad input or an unwritable
/// figure, 130 on Ctrl-C.
pub fn exp4(a: Exp4Args, out: &mut dyn Write) -> Result<(), Failure> {
    let mut cfg = Exp4Config {
        noise: a.noise,
        time_scale: a.time_scale,
        robot_radius_cm: a.robot_radius_cm,
        particle_filter: a.localize == Localize::Mcl,
        ..Exp4Config::new(a.seed)
    };
    cfg.nav.looks = a.looks;
    let cancel = super::interrupt::on_ctrl_c("exp4: Ctrl-C: telling the robot to stop");
    let quiet = a.quiet;
    let r = exp4::run(&cfg, cancel.as_ref(), &mut |e| {
        if !quiet
            && !matches!(e, NavEvent::Pose { .. })
            && let Some(line) = e.describe()
        {
            eprintln!("exp4: {line}");
        }
    })
    .map_err(|e| bad(anyhow!("exp4: {e}")))?;
    if let Some(p) = &a.plot {
        crate::figures::robot::exp4_figure(&r, p).map_err(|e| bad(anyhow!("--plot {}: {e}", p.display())))?;
    }
    if a.json {
        let mut v = serde_json::to_value(&r).map_err(|e| bad(anyhow!(e)))?;
        if let Some(o) = v.as_object_mut() {
            o.insert("map".into(), json!(r.known.name()));
            o.insert("seed".into(), json!(a.seed));
            o.insert("localize".into(), json!(if a.localize == Localize::Mcl { "mcl" } else { "scan" }));
            o.insert("start".into(), json!(r.known.start()));
            o.insert("target".into(), json!(r.known.target()));
        }
        writeln!(out, "{v}").map_err(io)?;
    } else {
        writeln!(
            out,
            "{}: {} replans, obstacle of {} cells appeared, {:.1} cm driven ({:.1} cm truly), {} collisions",
            if r.nav.reached { "reached the target" } else { "did not reach the target" },
            r.nav.replans,
            r.obstacle.len(),
            r.nav.distance_cm,
            r.true_distance_cm,
            r.collisions
        )
        .map_err(io)?;
        writeln!(out, "footprint: {}", crate::robot::navigator::footprint(r.robot_radius_cm, &r.known)).map_err(io)?;
        if let Some(p) = &a.plot {
            writeln!(out, "figure: {}", p.display()).map_err(io)?;
        }
    }
    let Some(kind) = r.nav.outcome.failure_kind() else { return Ok(()) };
    let error = match &r.nav.outcome {
        Outcome::NoRoute(why) => anyhow!("no route left: {why}; the robot was told to stop"),
        Outcome::LinkFailure(why) => anyhow!("link failure: {why}"),
        _ => anyhow!("cancelled; the robot was told to stop"),
    };
    Err(Failure::new(kind, error))
}
