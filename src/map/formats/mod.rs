//! Map file formats, chosen by file extension: native JSON (`.json`) and Moving AI (`.map`).
//!
//! Every loader returns a whole map or an error naming the file, the line and the problem; saving
//! is atomic (a temporary file in the same folder, then a rename).

pub mod movingai;
pub mod native;
pub mod scen;

use std::io::Write;
use std::path::Path;

use super::{GridMap, MapError};

/// A supported map file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// The native, versioned JSON format (`.json`).
    Native,
    /// Moving AI benchmark maps (`.map`).
    MovingAi,
}

impl Format {
    /// The format named by a path's extension.
    ///
    /// # Errors
    /// [`MapError::UnknownFormat`] for any other extension.
    pub fn from_path(path: &Path) -> Result<Self, MapError> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("json") => Ok(Format::Native),
            Some("map") => Ok(Format::MovingAi),
            _ => Err(MapError::UnknownFormat { path: path.to_path_buf() }),
        }
    }
}

/// Loads a map, choosing the format by extension.
///
/// # Errors
/// I/O errors and parse errors, each naming the file (and the line where there is one).
pub fn load(path: &Path) -> Result<GridMap, MapError> {
    let format = Format::from_path(path)?;
    let bytes = std::fs::read(path).map_err(|source| MapError::Io { path: path.to_path_buf(), source })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let line = 1 + e.as_bytes()[..e.utf8_error().valid_up_to()].iter().filter(|&&b| b == b'\n').count();
        MapError::parse(path, line, "the file is not UTF-8 text")
    })?;
    let mut map = match format {
        Format::Native => native::parse(&text, path)?,
        Format::MovingAi => movingai::parse(&text, path)?,
    };
    if format != Format::Native {
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("map");
        map.set_name(stem);
    }
    Ok(map)
}

/// Saves a map atomically, choosing the format by extension.
///
/// # Errors
/// [`MapError::UnknownFormat`] or the I/O error, naming the file.
pub fn save(map: &GridMap, path: &Path) -> Result<(), MapError> {
    let text = match Format::from_path(path)? {
        Format::Native => native::to_string(map),
        Format::MovingAi => movingai::to_string(map),
    };
    write_atomic(path, text.as_bytes())
}

/// Writes `bytes` to `path` atomically: a temporary file beside it, flushed, then renamed over it.
///
/// # Errors
/// The I/O error, naming the file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), MapError> {
    let io = |source| MapError::Io { path: path.to_path_buf(), source };
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("map");
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}
