//! acotc: the ACO Test Center core library.
//!
//! - [`map`]: grid maps, the robot's configuration space, map file formats.
//! - [`aco`]: the ant colony planner: SACO, SACOdm, MMAS and ACS, their helpers and pure settings.
//! - [`fuzzy`]: Mamdani fuzzy inference, the Simple Tuning Algorithm, the paper's route-cost FIS.
//! - [`baseline`]: the exact optimal route under the same rules, for comparison.
//! - [`dstar_lite`]: D* Lite (Koenig & Likhachev 2002), incremental replanning on the same C-space.
//! - [`pareto`]: the exact Pareto front of (length, effort), the best fuzzy cost and a bound below every route.
//! - [`route`]: any route read from text, checked step by step against the C-space, and scored.
//! - [`error`]: the kind of a failure (bad input, no route, link failure, cancelled).
//! - [`compare`]: algorithms side by side, seeded runs on every core.
//! - [`ompl`]: results in OMPL's benchmark log format and its SQLite results database (Planner Arena).
//! - [`params_file`]: the parameter file that `acotc tune` writes and `--params` reads.
//! - [`tune`]: automatic parameter choice (`acotc tune`).
//! - [`plot`]: drawing only: PNG maps with routes, line charts, heat maps, a run as a GIF.
//! - [`figures`]: figures that run something first (the paper's, Mode II's), above `robot` and `plot`.
//! - [`stats`]: Mann–Whitney U, Vargha–Delaney A₁₂, Holm's correction, bootstrap intervals (no I/O).
//! - [`robot`]: Mode II: robot link protocol, transports, simulated Boe-Bot, navigator with replanning.
//! - [`experiment`]: seeded batches of runs, their statistics and the references beside them.
//! - [`paper_timing`]: the paper's experiments timed beside the optimal planner (`acotc bench`).
//!
//! The front ends are modules too, public for the binary and the tests but not an API for crate
//! users (they change with the window and the command line): [`app`] (the egui window, Mode I and
//! Mode II) and [`cli`] (the `acotc` subcommands). Both are thin shells over the modules above.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod aco;
pub mod app;
pub mod baseline;
pub mod cli;
pub mod compare;
pub mod dstar_lite;
pub mod error;
pub mod experiment;
pub mod figures;
pub mod fuzzy;
pub mod map;
pub mod ompl;
pub mod paper_timing;
pub mod params_file;
pub mod pareto;
pub mod plot;
pub mod robot;
pub mod route;
pub mod stats;
pub mod tune;
