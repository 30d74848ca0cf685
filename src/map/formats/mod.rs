//! Map file formats, chosen by file extension:
//!
//! | extension | format | load | save |
//! |---|---|---|---|
//! | `.json` | native JSON ([`native`]) | ✓ | ✓ (everything) |
//! | `.map` | Moving AI ([`movingai`]) | ✓ | ✓ (obstacles only) |
//! | `.yaml`, `.yml` | ROS `map_server` YAML + image ([`ros`]) | ✓ | ✓ (writes the `.pgm` beside it) |
//! | `.pgm` | a PGM alone, read with the ROS rules and defaults ([`pgm`]) | ✓ | ✓ |
//! | `.png`, `.jpg`, `.jpeg` | pictures, dark = obstacle ([`image`]) | ✓ | `.png` only |
//!
//! Every loader returns a whole map or an error naming the file, the line (or byte offset) and the
//! problem; saving is atomic (a temporary file in the same folder, then a rename). See
//! `docs/FORMATS.md`.

pub mod image;
pub mod movingai;
pub mod native;
pub mod pgm;
pub mod ros;
pub mod scen;

use std::io::Write;
use std::path::Path;

pub use self::image::ImageOptions;
pub use ros::RosOptions;

use super::{GridMap, MapError};

/// A supported map file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// The native, versioned JSON format (`.json`).
    Native,
    /// Moving AI benchmark maps (`.map`).
    MovingAi,
    /// ROS `map_server` YAML with its image (`.yaml`, `.yml`).
    Ros,
    /// A PGM image on its own (`.pgm`), read with the ROS rules.
    Pgm,
    /// A PNG or JPEG picture (`.png`, `.jpg`, `.jpeg`).
    Image,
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
            Some("yaml" | "yml") => Ok(Format::Ros),
            Some("pgm") => Ok(Format::Pgm),
            Some("png" | "jpg" | "jpeg") => Ok(Format::Image),
            _ => Err(MapError::UnknownFormat { path: path.to_path_buf() }),
        }
    }

    /// A short name for messages.
    pub fn name(self) -> &'static str {
        match self {
            Format::Native => "native JSON",
            Format::MovingAi => "Moving AI",
            Format::Ros => "ROS map_server YAML",
            Format::Pgm => "PGM",
            Format::Image => "image",
        }
    }
}

/// Options for the loaders that interpret pixels, and an optional downscale.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LoadOptions {
    /// ROS maps and bare PGMs: which occupancy values are obstacles.
    pub ros: RosOptions,
    /// Pictures (and a bare PGM's pixel size): threshold and pixel size.
    pub image: ImageOptions,
    /// Downscale to cells of about this size in cm (see [`coarsen`]); `None` keeps the file's cells.
    pub cell_cm: Option<f64>,
}

/// Loads a map with the default options, choosing the format by extension.
///
/// # Errors
/// I/O errors and parse errors, each naming the file (and the line or byte offset where there is one).
pub fn load(path: &Path) -> Result<GridMap, MapError> {
    load_with(path, &LoadOptions::default())
}

fn read_text(path: &Path) -> Result<String, MapError> {
    let bytes = std::fs::read(path).map_err(|source| MapError::Io { path: path.to_path_buf(), error: source })?;
    String::from_utf8(bytes).map_err(|e| {
        let off = e.utf8_error().valid_up_to();
        let line = 1 + e.as_bytes()[..off].iter().filter(|&&b| b == b'\n').count();
        MapError::parse(path, line, format!("the file is not UTF-8 text (byte {off})"))
    })
}

fn stem(path: &Path) -> &str {
    path.file_stem().and_then(|s| s.to_str()).unwrap_or("map")
}

/// Loads a bare PGM with the ROS trinary rule and default thresholds; a pixel is `pixel_cm` wide.
///
/// # Errors
/// See [`pgm::decode`].
pub fn load_pgm(path: &Path, options: &LoadOptions) -> Result<GridMap, MapError> {
    let g = pgm::read(path)?;
    let meta = ros::RosMeta::default();
    let m = u32::from(g.maxval);
    let mask = g
        .data
        .iter()
        .map(|&v| {
            let o = ros::occupancy_value(&meta, u64::from(v), 1, m, true);
            if o < 0 { options.ros.unknown_is_obstacle } else { o >= options.ros.occupied_from }
        })
        .collect();
    let mut map =
        GridMap::from_obstacles(g.width, g.height, mask).map_err(|e| MapError::parse(path, 0, e.to_string()))?;
    map.set_cell_size_cm(options.image.pixel_cm)?;
    Ok(map)
}

/// Loads a map, choosing the format by extension, with `options` for the pixel formats and an
/// optional downscale.
///
/// # Errors
/// I/O errors and parse errors, each naming the file (and the line or byte offset where there is
/// one); [`MapError::Invalid`] for bad options.
pub fn load_with(path: &Path, options: &LoadOptions) -> Result<GridMap, MapError> {
    let format = Format::from_path(path)?;
    let mut map = match format {
        Format::Native => native::parse(&read_text(path)?, path)?,
        Format::MovingAi => movingai::parse(&read_text(path)?, path)?,
        Format::Ros => ros::load_with(path, &options.ros)?.map,
        Format::Pgm => load_pgm(path, options)?,
        Format::Image => image::load_with(path, &options.image)?,
    };
    if format != Format::Native {
        map.set_name(stem(path));
    }
    match options.cell_cm {
        Some(cm) => coarsen(&map, cm),
        None => Ok(map),
    }
}

/// Downscales a map to cells of about `cell_cm`: blocks of `k × k` cells, `k = round(cell_cm /
/// cell size)` (at least 1, so a map is never upscaled), each block an obstacle when any of its cells
/// is one. The new cell size is exactly `k ×` the old one; start, target and robot radius are scaled
/// by `1 / k` (cells rounded down).
///
/// # Errors
/// [`MapError::Invalid`] for a size that is not positive, or when the result would be smaller than
/// the smallest supported map.
pub fn coarsen(map: &GridMap, cell_cm: f64) -> Result<GridMap, MapError> {
    if !(cell_cm.is_finite() && cell_cm > 0.0) {
        return Err(MapError::Invalid(format!("cell size {cell_cm} cm must be a positive number")));
    }
    let k = (cell_cm / map.cell_size_cm()).round().max(1.0);
    if k <= 1.0 {
        return Ok(map.clone());
    }
    let k = if k > 1e6 { 1_000_000 } else { k as usize };
    let (w, h) = (map.width().div_ceil(k), map.height().div_ceil(k));
    let mut mask = vec![false; w * h];
    for (i, &b) in map.obstacles().iter().enumerate() {
        if b {
            let (x, y) = (i % map.width(), i / map.width());
            mask[(y / k) * w + x / k] = true;
        }
    }
    let mut out = GridMap::from_obstacles(w, h, mask).map_err(|e| {
        MapError::Invalid(format!("downscaling {} × {} by {k} to {cell_cm} cm cells: {e}", map.width(), map.height()))
    })?;
    out.set_name(map.name());
    out.set_cell_size_cm(map.cell_size_cm() * k as f64)?;
    let kk = k as i32;
    let scale = |c: (i32, i32)| (c.0.div_euclid(kk), c.1.div_euclid(kk));
    out.set_start(scale(map.start()));
    out.set_target(scale(map.target()));
    out.set_robot_radius(map.robot_radius() / k as f64)?;
    out.set_moves(map.moves());
    Ok(out)
}

/// Saves a map atomically, choosing the format by extension (`.yaml` also writes the `.pgm` beside it).
///
/// # Errors
/// [`MapError::UnknownFormat`], [`MapError::Invalid`] for `.jpg`/`.jpeg` (lossy, not written), or
/// the I/O error, naming the file.
pub fn save(map: &GridMap, path: &Path) -> Result<(), MapError> {
    match Format::from_path(path)? {
        Format::Native => write_atomic(path, native::to_string(map).as_bytes()),
        Format::MovingAi => write_atomic(path, movingai::to_string(map).as_bytes()),
        Format::Ros => ros::save(map, path),
        Format::Pgm => write_atomic(path, &pgm::from_map(map)),
        Format::Image => {
            let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
            if ext != "png" {
                return Err(MapError::Invalid(format!(
                    "{}: JPEG is lossy and is not written; save as .png, .pgm, .yaml, .map or .json",
                    path.display()
                )));
            }
            write_atomic(path, &image::png_bytes(map)?)
        }
    }
}

/// Writes `bytes` to `path` atomically: a temporary file beside it, flushed, then renamed over it.
///
/// # Errors
/// The I/O error, naming the file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), MapError> {
    let io = |source| MapError::Io { path: path.to_path_buf(), error: source };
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
