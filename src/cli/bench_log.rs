//! `--ompl-log FILE` and `--db FILE.sqlite` on `experiment`, `compare` and `scen`: the runs in
//! OMPL's benchmark log format and in its results database ([`crate::ompl`]).

use std::path::PathBuf;
use std::time::{Instant, SystemTime};

use clap::Args;

use super::{Failure, bad};
use crate::ompl::{self, Context, Log};

/// Where to write the runs for OMPL's tools.
#[derive(Debug, Args)]
pub struct OmplArgs {
    /// Also write the runs as an OMPL benchmark log to this file (ompl_benchmark_statistics.py,
    /// Planner Arena); progress time = the epoch, counted from 1.
    #[arg(long, value_name = "FILE")]
    pub ompl_log: Option<PathBuf>,
    /// Also add the runs to this SQLite database in the schema of OMPL's
    /// ompl_benchmark_statistics.py (created if missing; earlier experiments stay).
    #[arg(long, value_name = "FILE.sqlite")]
    pub db: Option<PathBuf>,
}

/// When a command started: for the log's date and total time.
#[derive(Clone, Copy, Debug)]
pub struct Started(SystemTime, Instant);

impl Started {
    /// Now.
    #[must_use]
    pub fn now() -> Started {
        Started(SystemTime::now(), Instant::now())
    }

    /// This machine and command, from the start until now.
    #[must_use]
    pub fn context(self) -> Context {
        Context::this_machine(self.0, self.1.elapsed().as_secs_f64())
    }
}

impl OmplArgs {
    /// Whether a log or a database was asked for.
    #[must_use]
    pub fn wanted(&self) -> bool {
        self.ompl_log.is_some() || self.db.is_some()
    }

    /// Writes the log made by `make` to the files asked for (nothing when none was).
    ///
    /// # Errors
    /// A bad-input [`Failure`] naming the file that could not be written and why.
    pub fn write(&self, make: impl FnOnce() -> Log) -> Result<(), Failure> {
        if !self.wanted() {
            return Ok(());
        }
        let log = make();
        if let Some(p) = &self.ompl_log {
            ompl::save_log(&log, p).map_err(bad)?;
        }
        if let Some(p) = &self.db {
            ompl::save_db(&log, p).map_err(bad)?;
        }
        Ok(())
    }
}

/// The log of `acotc scen`: one planner (the colony, or the optimal planner), one run per query
/// (its line, bucket, the file's optimal length, the route's length and cost beside it), no
/// progress (a query keeps no epochs).
#[must_use]
pub fn scen_log(
    meta: &super::scen_report::ScenMeta,
    rows: &[super::scen_report::QueryRow],
    params: Option<&crate::aco::Params>,
    query_ms: Option<f64>,
    ctx: &Context,
) -> Log {
    use ompl::{Kind, Property, boolean, real};
    let name =
        std::path::Path::new(&meta.file).file_name().map_or(meta.file.clone(), |n| n.to_string_lossy().into_owned());
    let mut properties = vec![
        Property::new("scenario", Kind::String, meta.file.as_str()),
        Property::new("map", Kind::String, meta.maps.join(" ")),
        Property::new("moves", Kind::String, meta.moves.name()),
    ];
    if let Some(p) = params {
        properties.push(Property::new("k", Kind::Real, real(Some(p.k))));
    }
    let setup = format!(
        "acotc {}: {}\nscenario {}, maps {}\n",
        env!("CARGO_PKG_VERSION"),
        ctx.command,
        meta.file,
        meta.maps.join(", ")
    );
    let mut log = ompl::new_log(&name, properties, setup, ctx, meta.seed, rows.len());
    log.time_limit_s = query_ms.map_or(0.0, |ms| ms / 1e3);
    log.total_time_s = meta.elapsed_ms / 1e3;
    let names: [(&str, Kind); 10] = [
        ("time", Kind::Real),
        ("solved", Kind::Boolean),
        ("query", Kind::Integer),
        ("line", Kind::Integer),
        ("bucket", Kind::Integer),
        ("optimal length", Kind::Real),
        ("length", Kind::Real),
        ("length ratio", Kind::Real),
        ("cost", Kind::Real),
        ("cost ratio", Kind::Real),
    ];
    let mut planner = ompl::Planner {
        name: params.map_or_else(|| "optimal (A*)".to_string(), crate::aco::Params::label),
        settings: params.map(ompl::settings).unwrap_or_default(),
        run_properties: names.iter().map(|&(n, k)| (n.to_string(), k)).collect(),
        ..ompl::Planner::default()
    };
    for r in rows {
        planner.runs.push(vec![
            real(Some(r.ms / 1e3)),
            boolean(r.length.is_some()),
            r.index.to_string(),
            r.line.to_string(),
            r.bucket.to_string(),
            real(Some(r.optimal)),
            real(r.length),
            real(r.length.filter(|_| r.optimal > 0.0).map(|l| l / r.optimal)),
            real(r.cost),
            real(r.cost_ratio),
        ]);
    }
    log.planners.push(planner);
    log
}
