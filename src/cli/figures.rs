//! `acotc figures DIR`: the paper's Figs. 5–12 as PNG files, drawn by
//! [`crate::figures::paper`].

use std::io::Write;
use std::path::PathBuf;

use anyhow::anyhow;
use clap::Args;

use super::{Failure, bad, io};
use crate::plot::{self, PlotError};

/// `acotc figures DIR`.
#[derive(Debug, Args)]
pub struct FiguresArgs {
    /// The folder for fig5.png … fig12.png (created if missing; existing files are replaced).
    pub dir: PathBuf,
}

/// Runs `acotc figures`: creates the folder, writes each figure through a temporary file and a
/// rename, prints one line per file.
///
/// # Errors
/// A bad-input [`Failure`] (exit 2) naming the folder or the file that cannot be written.
pub fn figures(a: FiguresArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let dir = &a.dir;
    if dir.exists() && !dir.is_dir() {
        return Err(bad(anyhow!("{}: not a folder", dir.display())));
    }
    std::fs::create_dir_all(dir).map_err(|e| bad(anyhow!("{}: cannot create the folder: {e}", dir.display())))?;
    let named = |e: PlotError, file: &str| match e {
        PlotError::Write { .. } => bad(anyhow!(e)),
        e => bad(anyhow!("{}: {e}", dir.join(file).display())),
    };
    let figures = crate::figures::paper::figures().map_err(|e| named(e, "fig*.png"))?;
    for f in &figures {
        let path = dir.join(f.file);
        let png = f.render().map_err(|e| named(e, f.file))?;
        plot::write_atomic(&path, &png).map_err(|e| named(e, f.file))?;
        writeln!(out, "{} ({}×{}): {}", path.display(), f.size.0, f.size.1, f.caption).map_err(io)?;
    }
    Ok(())
}
