//! What every batch command (`experiment`, `compare`, `scen`, `tune`, `pareto --colony-runs`)
//! shares: `--jobs N`, `--quiet`, the parsing of `--shard K/N`, the progress bar, and the exit
//! after Ctrl-C with what finished.

use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::anyhow;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use super::Failure;
use crate::error::ErrorKind;
use crate::experiment;

/// `--jobs`, `--quiet`: how a batch runs.
#[derive(Debug, Args)]
pub struct BatchArgs {
    /// Threads for the runs (default: every core); the results are the same for any number.
    #[arg(long, value_parser = super::limits::jobs, help = super::limits::JOBS.help("Threads for the runs (default: every core); the results are the same for any number."))]
    pub jobs: Option<u16>,
    /// No progress bar (there is none when stderr is not a terminal either).
    #[arg(long)]
    pub quiet: bool,
}

impl BatchArgs {
    /// The number of threads.
    pub fn jobs(&self) -> usize {
        jobs(self.jobs)
    }
}

/// `--jobs N`, or every core.
pub fn jobs(n: Option<u16>) -> usize {
    n.map_or_else(experiment::all_cores, usize::from)
}

/// Parses `K/N` with `K < N`.
///
/// # Errors
/// A message naming the bad text.
pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let (k, n) = s.split_once('/').ok_or_else(|| format!("'{s}' is not K/N"))?;
    let num = |t: &str| t.trim().parse::<usize>().map_err(|_| format!("'{t}' in '{s}' is not a whole number ≥ 0"));
    let (k, n) = (num(k)?, num(n)?);
    if n == 0 || k >= n {
        return Err(format!("'{s}': need N ≥ 1 and 0 ≤ K < N"));
    }
    Ok((k, n))
}

/// A progress bar of `total` steps on stderr: hidden with `quiet`, and by indicatif when stderr
/// is not a terminal.
pub fn progress_bar(total: usize, quiet: bool, what: &str) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total as u64);
    if let Ok(style) = ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} {msg} ({elapsed}, ~{eta} left)") {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_prefix(what.to_string());
    bar
}

/// After a batch: exit 130 with how far it got when Ctrl-C stopped it (what finished is printed
/// first), else nothing.
pub fn cancelled_after(cancel: &AtomicBool, finished: usize, total: usize, what: &str) -> Option<Failure> {
    cancel.load(Ordering::Relaxed).then(|| {
        Failure::new(
            ErrorKind::Cancelled,
            anyhow!("cancelled after {finished} of {total} {what} (the finished ones are above)"),
        )
    })
}
