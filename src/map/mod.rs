//! Grid maps: cells, obstacles, start and target, the movement rule, the robot's configuration
//! space, and file formats.

mod clearance;
mod cspace;
pub mod drive;
mod endpoints;
pub mod formats;
mod grid;
mod measure;
mod moves;

pub use clearance::{ClearanceLayer, DEFAULT_DECAY_CELLS};
pub use cspace::{Blocked, CSpace, DIRS, RouteStepError, SQRT2, step_len};
pub use endpoints::{Endpoint, EndpointMove, fix_endpoints, nearest_free};
pub use grid::{
    Cell, DEFAULT_CELL_CM, DEFAULT_SIDE, GridMap, MAX_CELL_CM, MAX_SIDE, MIN_CELL_CM, MIN_SIDE, default_endpoints,
    max_robot_radius,
};
pub use measure::{cell_centre_cm, cell_of_cm, distance, nearest_point_of_cell_cm, route_length, step_length};
pub use moves::Moves;

use std::path::PathBuf;

/// Errors from building, loading or saving a map.
#[derive(Debug, thiserror::Error)]
pub enum MapError {
    /// A side of the map is outside the supported range.
    #[error("map size {width} × {height} is outside the supported {MIN_SIDE}..={MAX_SIDE} cells per side")]
    Size {
        /// Width asked for.
        width: usize,
        /// Height asked for.
        height: usize,
    },
    /// A value that is not allowed (no file involved).
    #[error("{0}")]
    Invalid(String),
    /// A file could not be parsed: names the file, the line (1-based, 0 when unknown) and the problem.
    #[error("{}{}: {message}", path.display(), if *line > 0 { format!(", line {line}") } else { String::new() })]
    Parse {
        /// The file.
        path: PathBuf,
        /// 1-based line, or 0 when the problem is not tied to one line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The file could not be read or written.
    #[error("{}: {error}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error (in the message, not a `source()`, so a chain prints it once).
        error: std::io::Error,
    },
    /// The file's extension names no supported format.
    #[error("{}: unknown map format (expected .json, .map, .yaml/.yml, .pgm, .png, .jpg/.jpeg)", path.display())]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
}

impl MapError {
    pub(crate) fn parse(path: &std::path::Path, line: usize, message: impl Into<String>) -> Self {
        MapError::Parse { path: path.to_path_buf(), line, message: message.into() }
    }
}

impl crate::error::Kind for MapError {
    /// Every map error is bad input: a file, a size, a value.
    fn kind(&self) -> crate::error::ErrorKind {
        crate::error::ErrorKind::BadInput
    }
}
