//! `acotc convert` and `acotc scen`: map formats and Moving AI scenario runs (issue 5).

use std::io::Write;

use anyhow::anyhow;
use clap::Args;

use super::Failure;

/// `acotc convert IN OUT`.
#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// Input map.
    pub input: std::path::PathBuf,
    /// Output map.
    pub output: std::path::PathBuf,
}

/// `acotc scen FILE.scen`.
#[derive(Debug, Args)]
pub struct ScenArgs {
    /// Scenario file.
    pub file: std::path::PathBuf,
}

/// Runs `acotc convert`.
///
/// # Errors
/// Not available yet.
pub fn convert(_a: ConvertArgs, _out: &mut dyn Write) -> Result<(), Failure> {
    Err(super::bad(anyhow!("convert is not available in this build yet")))
}

/// Runs `acotc scen`.
///
/// # Errors
/// Not available yet.
pub fn scen(_a: ScenArgs, _out: &mut dyn Write) -> Result<(), Failure> {
    Err(super::bad(anyhow!("scen is not available in this build yet")))
}
