//! `acotc navigate` and `acotc sim-robot`: Mode II (issue 4).

use std::io::Write;

use anyhow::anyhow;
use clap::Args;

use super::Failure;

/// `acotc navigate MAP --robot …`.
#[derive(Debug, Args)]
pub struct NavigateArgs {
    /// Map file.
    pub map: std::path::PathBuf,
}

/// `acotc sim-robot`.
#[derive(Debug, Args)]
pub struct SimRobotArgs {}

/// Runs `acotc navigate`.
///
/// # Errors
/// Not available yet.
pub fn navigate(_a: NavigateArgs, _out: &mut dyn Write) -> Result<(), Failure> {
    Err(super::bad(anyhow!("navigate is not available in this build yet")))
}

/// Runs `acotc sim-robot`.
///
/// # Errors
/// Not available yet.
pub fn sim_robot(_a: SimRobotArgs, _out: &mut dyn Write) -> Result<(), Failure> {
    Err(super::bad(anyhow!("sim-robot is not available in this build yet")))
}
