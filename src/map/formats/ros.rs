//! ROS `map_server` maps: a YAML file naming an image (PGM, PNG or JPEG) and how to read it.
//!
//! ```yaml
//! image: testmap.pgm          # relative to the YAML file's folder
//! resolution: 0.1             # metres per cell: cell_size_cm = 100 · resolution
//! origin: [2.0, 3.0, 1.0]     # pose of the lower-left pixel: x, y (m), yaw (rad)
//! negate: 0                   # 0/1 or false/true
//! occupied_thresh: 0.65
//! free_thresh: 0.196
//! mode: trinary               # trinary (default) | scale | raw
//! ```
//!
//! The rule is the one of ROS 2 `nav2_map_server` (`map_io.cpp`). For each pixel, `shade` is the mean
//! of its colour channels over `maxval` (grey images have one channel; in trinary mode an image with
//! alpha averages the alpha channel in as a fourth channel). Then `p = 1 − shade` (`p = shade` when
//! `negate` is set), and
//!
//! - trinary: `p > occupied_thresh` → 100 (occupied), `p < free_thresh` → 0 (free), else −1 (unknown);
//! - scale: a pixel that is not fully opaque → −1; `p > occupied_thresh` → 100, `p < free_thresh` → 0,
//!   else `rint(100 · (p − free_thresh) / (occupied_thresh − free_thresh))`;
//! - raw: `v = round(255 · shade)` (negate ignored, as in nav2); `0 ≤ v ≤ 100` → v, else −1.
//!
//! A cell becomes an obstacle when its value is −1 and [`RosOptions::unknown_is_obstacle`] is set (the
//! default), or when its value is at least [`RosOptions::occupied_from`] (default 100, the nav2
//! costmap's lethal threshold: scale-mode cells in between count as free).
//!
//! Orientation: ROS puts grid cell (0, 0) at the image's lower-left pixel. This crate's grid keeps the
//! picture upright instead: its row 0 is the image's top row, so ROS cell `(x, y)` is this grid's
//! cell `(x, H − 1 − y)`. [`RosMap::occupancy`] holds the values in ROS order.
//!
//! The grid keeps no origin: [`load_with`] returns it in [`RosMeta`], and [`save_with`] writes the one
//! given (`acotc convert` between two ROS maps keeps it; [`save`] writes `[0, 0, 0]`). Exported YAML also
//! carries the keys `acotc_start`, `acotc_target` (cells `[x, y]` of this crate's grid) and
//! `acotc_robot_radius` (cells) and `acotc_cell_size_cm` (exact, agreeing with `resolution`), which ROS
//! ignores, so that an exported map loads back identical.

use std::path::{Path, PathBuf};

use yaml_rust2::{Yaml, YamlLoader};

use super::{pgm, write_atomic};
use crate::map::{Cell, GridMap, MapError};

/// How pixel values become occupancy values (the YAML `mode`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Mode {
    /// Occupied, free or unknown by the two thresholds.
    #[default]
    Trinary,
    /// Thresholds, with the values in between scaled to 1..=99.
    Scale,
    /// The pixel value itself, 0..=100, else unknown.
    Raw,
}

impl Mode {
    /// The YAML spelling.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Trinary => "trinary",
            Mode::Scale => "scale",
            Mode::Raw => "raw",
        }
    }
}

/// Which occupancy values are obstacles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RosOptions {
    /// Unknown cells (−1) are obstacles (default `true`); `false` makes them free.
    pub unknown_is_obstacle: bool,
    /// Cells with a value ≥ this (0..=100) are obstacles; default 100.
    pub occupied_from: i8,
}

impl Default for RosOptions {
    fn default() -> Self {
        Self { unknown_is_obstacle: true, occupied_from: 100 }
    }
}

/// The metadata of a ROS map (what the YAML says).
#[derive(Clone, Debug, PartialEq)]
pub struct RosMeta {
    /// The image file as written in the YAML (relative to the YAML's folder).
    pub image: PathBuf,
    /// Metres per cell.
    pub resolution: f64,
    /// Pose of the lower-left pixel: x (m), y (m), yaw (rad).
    pub origin: [f64; 3],
    /// Dark pixels are free when set.
    pub negate: bool,
    /// Occupancy probability above which a cell is occupied.
    pub occupied_thresh: f64,
    /// Occupancy probability below which a cell is free.
    pub free_thresh: f64,
    /// How pixels become values.
    pub mode: Mode,
    /// `acotc_start`, when present.
    pub start: Option<Cell>,
    /// `acotc_target`, when present.
    pub target: Option<Cell>,
    /// `acotc_robot_radius` (cells), when present.
    pub robot_radius: Option<f64>,
    /// `acotc_cell_size_cm`, when present: the exact cell size (it must agree with `resolution`).
    pub cell_size_cm: Option<f64>,
}

impl Default for RosMeta {
    fn default() -> Self {
        Self {
            image: PathBuf::from("map.pgm"),
            resolution: 0.05,
            origin: [0.0; 3],
            negate: false,
            occupied_thresh: 0.65,
            free_thresh: 0.196,
            mode: Mode::Trinary,
            start: None,
            target: None,
            robot_radius: None,
            cell_size_cm: None,
        }
    }
}

/// A loaded ROS map: the grid, the metadata, and the occupancy values in ROS order.
#[derive(Clone, Debug, PartialEq)]
pub struct RosMap {
    /// The grid (row 0 = the image's top row).
    pub map: GridMap,
    /// What the YAML said.
    pub meta: RosMeta,
    /// Occupancy values as `map_server` publishes them: row-major from the lower-left cell; 100
    /// occupied, 0 free, −1 unknown, 1..=99 in scale and raw modes.
    pub occupancy: Vec<i8>,
}

fn key_line(text: &str, key: &str) -> usize {
    text.lines()
        .position(|l| {
            let l = l.trim_start().trim_start_matches(['"', '\'']);
            l.strip_prefix(key).is_some_and(|r| r.trim_start_matches(['"', '\'']).trim_start().starts_with(':'))
        })
        .map_or(0, |i| i + 1)
}

fn number(v: &Yaml) -> Option<f64> {
    match v {
        Yaml::Real(s) | Yaml::String(s) => s.trim().parse().ok(),
        Yaml::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

fn describe(v: &Yaml) -> String {
    match v {
        Yaml::Real(s) | Yaml::String(s) => format!("'{s}'"),
        Yaml::Integer(i) => i.to_string(),
        Yaml::Boolean(b) => b.to_string(),
        Yaml::Array(_) => "a list".into(),
        Yaml::Hash(_) => "a mapping".into(),
        _ => "nothing".into(),
    }
}

/// Parses the YAML text of a ROS map; `path` names the file in errors.
///
/// Required: `image`, `resolution`. Optional, with these defaults: `origin` `[0, 0, 0]`, `negate` 0,
/// `occupied_thresh` 0.65, `free_thresh` 0.196, `mode` trinary. Other keys are ignored.
///
/// # Errors
/// [`MapError::Parse`] naming the line: bad YAML, a missing key, a value of the wrong kind, a
/// threshold outside 0..=1 or `free_thresh > occupied_thresh`, a resolution that is not positive.
pub fn parse_yaml(text: &str, path: &Path) -> Result<RosMeta, MapError> {
    let docs = load_yaml(text, path)?;
    let doc = match docs.first() {
        Some(d @ Yaml::Hash(_)) => d,
        Some(_) => return Err(MapError::parse(path, 1, "expected a mapping of keys (image, resolution, …)")),
        None => return Err(MapError::parse(path, 0, "empty file: expected the keys image, resolution, …")),
    };
    let keys = Keys { doc, text, path };
    let image = match keys.get("image") {
        Some(Yaml::String(s)) if !s.trim().is_empty() => PathBuf::from(s.trim()),
        Some(v) => return Err(keys.err("image", format!("image is {}, expected a file name", describe(v)))),
        None => return Err(keys.err("image", "missing key 'image' (the map's picture)".into())),
    };
    let resolution = keys.num("resolution", None)?;
    if resolution <= 0.0 {
        return Err(keys.err("resolution", format!("resolution {resolution} must be positive (metres per cell)")));
    }
    let (occupied_thresh, free_thresh) = keys.thresholds()?;
    let robot_radius = match keys.get("acotc_robot_radius") {
        None => None,
        Some(_) => Some(keys.num("acotc_robot_radius", None)?),
    };
    Ok(RosMeta {
        image,
        resolution,
        origin: keys.origin()?,
        negate: keys.negate()?,
        occupied_thresh,
        free_thresh,
        mode: keys.mode()?,
        start: keys.cell("acotc_start")?,
        target: keys.cell("acotc_target")?,
        robot_radius,
        cell_size_cm: keys.cell_size_cm(resolution)?,
    })
}

/// The YAML documents of `text`, after the limits a map file never needs to pass (64 KiB,
/// 32 levels of nesting), so hostile input cannot make the parser work hard.
fn load_yaml(text: &str, path: &Path) -> Result<Vec<Yaml>, MapError> {
    if text.len() > 1 << 16 {
        return Err(MapError::parse(path, 0, format!("{} bytes is too long for a map YAML", text.len())));
    }
    let mut depth = 0usize;
    for c in text.chars() {
        match c {
            '[' | '{' => depth += 1,
            ']' | '}' => depth = depth.saturating_sub(1),
            _ => {}
        }
        if depth > 32 {
            return Err(MapError::parse(path, 0, "YAML nested too deeply for a map file"));
        }
    }
    YamlLoader::load_from_str(text).map_err(|e| {
        MapError::parse(
            path,
            e.marker().line().max(1),
            format!("bad YAML: {} (column {})", e.info(), e.marker().col() + 1),
        )
    })
}

/// The keys of a map YAML, read with errors that name the key's line.
struct Keys<'a> {
    doc: &'a Yaml,
    text: &'a str,
    path: &'a Path,
}

impl Keys<'_> {
    fn err(&self, key: &str, msg: String) -> MapError {
        MapError::parse(self.path, key_line(self.text, key), msg)
    }

    /// The key's value; `None` when it is missing or null.
    fn get(&self, key: &str) -> Option<&Yaml> {
        let v = &self.doc[key];
        if v.is_badvalue() || v.is_null() { None } else { Some(v) }
    }

    /// A finite number, or `default` when the key is missing (an error without one).
    fn num(&self, key: &str, default: Option<f64>) -> Result<f64, MapError> {
        match self.get(key) {
            None => default.ok_or_else(|| self.err(key, format!("missing key '{key}'"))),
            Some(v) => number(v)
                .filter(|x| x.is_finite())
                .ok_or_else(|| self.err(key, format!("{key} is {}, expected a number", describe(v)))),
        }
    }

    fn origin(&self) -> Result<[f64; 3], MapError> {
        match self.get("origin") {
            None => Ok([0.0; 3]),
            Some(Yaml::Array(a)) if a.len() == 3 => {
                let mut o = [0.0; 3];
                for (slot, v) in o.iter_mut().zip(a) {
                    *slot = number(v)
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| self.err("origin", format!("origin holds {}, expected numbers", describe(v))))?;
                }
                Ok(o)
            }
            Some(Yaml::Array(a)) => {
                Err(self.err("origin", format!("origin has {} values, expected 3: [x, y, yaw]", a.len())))
            }
            Some(v) => Err(self.err("origin", format!("origin is {}, expected [x, y, yaw]", describe(v)))),
        }
    }

    fn negate(&self) -> Result<bool, MapError> {
        match self.get("negate") {
            None | Some(Yaml::Integer(0) | Yaml::Boolean(false)) => Ok(false),
            Some(Yaml::Integer(1) | Yaml::Boolean(true)) => Ok(true),
            Some(v) => Err(self.err("negate", format!("negate is {}, expected 0 or 1", describe(v)))),
        }
    }

    /// `(occupied_thresh, free_thresh)`, each in 0..=1, free at most occupied.
    fn thresholds(&self) -> Result<(f64, f64), MapError> {
        let occupied_thresh = self.num("occupied_thresh", Some(0.65))?;
        let free_thresh = self.num("free_thresh", Some(0.196))?;
        for (key, v) in [("occupied_thresh", occupied_thresh), ("free_thresh", free_thresh)] {
            if !(0.0..=1.0).contains(&v) {
                return Err(self.err(key, format!("{key} {v} is outside 0..=1")));
            }
        }
        if free_thresh > occupied_thresh {
            return Err(self
                .err("free_thresh", format!("free_thresh {free_thresh} is above occupied_thresh {occupied_thresh}")));
        }
        Ok((occupied_thresh, free_thresh))
    }

    fn mode(&self) -> Result<Mode, MapError> {
        match self.get("mode") {
            None => Ok(Mode::Trinary),
            Some(Yaml::String(s)) => match s.trim().to_ascii_lowercase().as_str() {
                "trinary" => Ok(Mode::Trinary),
                "scale" => Ok(Mode::Scale),
                "raw" => Ok(Mode::Raw),
                _ => Err(self.err("mode", format!("mode '{s}' is not trinary, scale or raw"))),
            },
            Some(v) => Err(self.err("mode", format!("mode is {}, expected trinary, scale or raw", describe(v)))),
        }
    }

    /// Our `[x, y]` cell keys (`acotc_start`, `acotc_target`).
    fn cell(&self, key: &str) -> Result<Option<Cell>, MapError> {
        match self.get(key) {
            None => Ok(None),
            Some(Yaml::Array(a)) if a.len() == 2 => match (&a[0], &a[1]) {
                (Yaml::Integer(x), Yaml::Integer(y)) if i32::try_from(*x).is_ok() && i32::try_from(*y).is_ok() => {
                    Ok(Some((*x as i32, *y as i32)))
                }
                _ => Err(self.err(key, format!("{key} must be [x, y] with whole numbers"))),
            },
            Some(v) => Err(self.err(key, format!("{key} is {}, expected [x, y]", describe(v)))),
        }
    }

    /// Our exact cell size, which must agree with `resolution` (metres).
    fn cell_size_cm(&self, resolution: f64) -> Result<Option<f64>, MapError> {
        if self.get("acotc_cell_size_cm").is_none() {
            return Ok(None);
        }
        let cm = self.num("acotc_cell_size_cm", None)?;
        if (cm - 100.0 * resolution).abs() > 1e-9 * cm.abs().max(1e-9) {
            return Err(self.err(
                "acotc_cell_size_cm",
                format!("acotc_cell_size_cm {cm} disagrees with resolution {resolution} m"),
            ));
        }
        Ok(Some(cm))
    }
}

/// The occupancy value of one pixel under the map_server rule.
///
/// `sum` is the sum of `channels` channel values (alpha included where the rule averages it in),
/// each at most `maxval`; `opaque` says whether the pixel is fully opaque.
pub fn occupancy_value(meta: &RosMeta, sum: u64, channels: u32, maxval: u32, opaque: bool) -> i8 {
    let full = f64::from(channels) * f64::from(maxval);
    let shade = sum as f64 / full;
    let p = if meta.negate { shade } else { (full - sum as f64) / full };
    match meta.mode {
        Mode::Trinary | Mode::Scale => {
            if meta.mode == Mode::Scale && !opaque {
                -1
            } else if p > meta.occupied_thresh {
                100
            } else if p < meta.free_thresh {
                0
            } else if meta.mode == Mode::Trinary {
                -1
            } else {
                let span = meta.occupied_thresh - meta.free_thresh;
                if span > 0.0 {
                    (100.0 * (p - meta.free_thresh) / span).round_ties_even().clamp(0.0, 100.0) as i8
                } else {
                    100
                }
            }
        }
        Mode::Raw => {
            let v = (shade * 255.0).round();
            if (0.0..=100.0).contains(&v) { v as i8 } else { -1 }
        }
    }
}

/// Occupancy values of an image in reading order (row 0 = top row).
fn occupancy_of_image(meta: &RosMeta, file: &Path, bytes: &[u8]) -> Result<(usize, usize, Vec<i8>), MapError> {
    if bytes.starts_with(b"P5") || bytes.starts_with(b"P2") {
        let g = pgm::decode(bytes, file)?;
        let m = u32::from(g.maxval);
        let occ = g.data.iter().map(|&v| occupancy_value(meta, u64::from(v), 1, m, true)).collect();
        return Ok((g.width, g.height, occ));
    }
    let img = super::image::decode(bytes, file)?;
    let (w, h) = (img.width() as usize, img.height() as usize);
    let alpha = img.color().has_alpha();
    let grey = !img.color().has_color();
    let with_alpha = alpha && meta.mode == Mode::Trinary;
    let channels = match (grey, with_alpha) {
        (true, false) => 1,
        (true, true) => 2,
        (false, false) => 3,
        (false, true) => 4,
    };
    let value = |px: [u32; 4], maxval: u32| {
        let sum = if grey { u64::from(px[0]) } else { u64::from(px[0]) + u64::from(px[1]) + u64::from(px[2]) };
        let sum = if with_alpha { sum + u64::from(px[3]) } else { sum };
        occupancy_value(meta, sum, channels, maxval, px[3] == maxval)
    };
    let occ = if img.color().bytes_per_pixel() / img.color().channel_count() > 1 {
        let buf = img.to_rgba16();
        buf.pixels().map(|p| value(p.0.map(u32::from), 65535)).collect()
    } else {
        let buf = img.to_rgba8();
        buf.pixels().map(|p| value(p.0.map(u32::from), 255)).collect()
    };
    Ok((w, h, occ))
}

/// Loads a ROS map with the given options.
///
/// # Errors
/// [`MapError::Parse`] naming the YAML (and its line) or the image (and its line or byte offset):
/// see [`parse_yaml`], [`pgm::decode`]; a missing image is named with the YAML's `image` line.
pub fn load_with(path: &Path, options: &RosOptions) -> Result<RosMap, MapError> {
    let bytes = std::fs::read(path).map_err(|source| MapError::Io { path: path.to_path_buf(), error: source })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let off = e.utf8_error().valid_up_to();
        let line = 1 + e.as_bytes()[..off].iter().filter(|&&b| b == b'\n').count();
        MapError::parse(path, line, format!("not UTF-8 text (byte {off})"))
    })?;
    let meta = parse_yaml(&text, path)?;
    let dir = path.parent().unwrap_or(Path::new(""));
    let file = dir.join(&meta.image);
    let image_bytes = std::fs::read(&file).map_err(|e| {
        MapError::parse(path, key_line(&text, "image"), format!("image '{}' cannot be read: {e}", file.display()))
    })?;
    from_parts(path, &text, meta, &file, &image_bytes, options)
}

/// Builds a ROS map from the YAML text (already parsed into `meta`) and the image's bytes, with
/// no file access: `path` and `file` name the YAML and the image in errors.
///
/// # Errors
/// See [`load_with`].
pub fn from_parts(
    path: &Path,
    text: &str,
    meta: RosMeta,
    file: &Path,
    image_bytes: &[u8],
    options: &RosOptions,
) -> Result<RosMap, MapError> {
    let (w, h, occ) = occupancy_of_image(&meta, file, image_bytes)?;
    let mut map = GridMap::new(w, h).map_err(|e| MapError::parse(file, 0, e.to_string()))?;
    let mut occupancy = vec![0i8; w * h];
    for (i, &v) in occ.iter().enumerate() {
        let (x, y) = (i % w, i / w);
        occupancy[w * (h - 1 - y) + x] = v;
        let blocked = if v < 0 { options.unknown_is_obstacle } else { v >= options.occupied_from };
        if blocked {
            map.set_obstacle((x as i32, y as i32), true);
        }
    }
    let at = |key: &str, e: MapError| MapError::parse(path, key_line(text, key), e.to_string());
    let cm = meta.cell_size_cm.unwrap_or(meta.resolution * 100.0);
    map.set_cell_size_cm(cm).map_err(|e| at("resolution", e))?;
    if let Some(s) = meta.start {
        map.check_on_map("acotc_start", s).map_err(|e| at("acotc_start", e))?;
        map.set_start(s);
    }
    if let Some(t) = meta.target {
        map.check_on_map("acotc_target", t).map_err(|e| at("acotc_target", e))?;
        map.set_target(t);
    }
    if let Some(r) = meta.robot_radius {
        map.set_robot_radius(r).map_err(|e| at("acotc_robot_radius", e))?;
    }
    map.set_name(path.file_stem().and_then(|s| s.to_str()).unwrap_or("map"));
    Ok(RosMap { map, meta, occupancy })
}

/// Loads a ROS map with the default options (unknown cells are obstacles).
///
/// # Errors
/// See [`load_with`].
pub fn load(path: &Path) -> Result<GridMap, MapError> {
    load_with(path, &RosOptions::default()).map(|r| r.map)
}

/// The resolution (m) whose `100 ·` is exactly `cell_cm`, when one is near `cell_cm / 100`.
fn resolution_of(cell_cm: f64) -> f64 {
    let r = cell_cm / 100.0;
    let (mut lo, mut hi) = (r, r);
    for _ in 0..8 {
        for c in [lo, hi] {
            if c * 100.0 == cell_cm {
                return c;
            }
        }
        lo = lo.next_down();
        hi = hi.next_up();
    }
    r
}

/// The YAML text for `map` with `meta`'s origin, thresholds and image name (trinary, negate 0: the
/// image is written by [`pgm::from_map`] with 254 free and 0 obstacle).
pub fn yaml_text(map: &GridMap, meta: &RosMeta) -> String {
    let [ox, oy, oyaw] = meta.origin;
    let image = meta.image.to_string_lossy().replace('"', "");
    format!(
        "image: \"{image}\"\nmode: trinary\nresolution: {:?}\norigin: [{ox:?}, {oy:?}, {oyaw:?}]\nnegate: 0\n\
         occupied_thresh: {:?}\nfree_thresh: {:?}\n\
         # acotc extras (ROS ignores them): cells [x, y] with row 0 = the image's top row; radius in cells\n\
         acotc_start: [{}, {}]\nacotc_target: [{}, {}]\nacotc_robot_radius: {:?}\nacotc_cell_size_cm: {:?}\n",
        resolution_of(map.cell_size_cm()),
        meta.occupied_thresh,
        meta.free_thresh,
        map.start().0,
        map.start().1,
        map.target().0,
        map.target().1,
        map.robot_radius(),
        map.cell_size_cm(),
    )
}

/// Saves `map` as YAML at `path` plus a PGM beside it (same stem, `.pgm`), keeping `meta`'s origin
/// and thresholds; `meta.image` is replaced by the PGM's name. Each file is written atomically, the
/// PGM first.
///
/// # Errors
/// The I/O error, naming the file.
pub fn save_with(map: &GridMap, path: &Path, meta: &RosMeta) -> Result<(), MapError> {
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("map");
    let image = PathBuf::from(format!("{stem}.pgm"));
    let pgm_path = path.with_file_name(&image);
    let mut meta = meta.clone();
    meta.image = image;
    // The PGM holds 254 (p = 1/255) and 0 (p = 1): keep thresholds that read them back unchanged.
    if !(meta.free_thresh > 1.5 / 255.0 && meta.occupied_thresh < 1.0) {
        meta.free_thresh = 0.196;
        meta.occupied_thresh = 0.65;
    }
    write_atomic(&pgm_path, &pgm::from_map(map))?;
    write_atomic(path, yaml_text(map, &meta).as_bytes())
}

/// Saves `map` as YAML + PGM with origin `[0, 0, 0]` and the default thresholds.
///
/// # Errors
/// The I/O error, naming the file.
pub fn save(map: &GridMap, path: &Path) -> Result<(), MapError> {
    save_with(map, path, &RosMeta::default())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yaml_defaults_and_errors() {
        let p = Path::new("m.yaml");
        let m = parse_yaml("image: a.pgm\nresolution: 0.05\n", p).expect("minimal");
        assert_eq!((m.mode, m.negate, m.origin), (Mode::Trinary, false, [0.0; 3]));
        let e = |t: &str| parse_yaml(t, p).expect_err("bad").to_string();
        assert_eq!(e("image: a.pgm\n"), "m.yaml: missing key 'resolution'");
        assert_eq!(e("image: a.pgm\nresolution: x\n"), "m.yaml, line 2: resolution is 'x', expected a number");
        assert!(e("image: a.pgm\nresolution: 1\nmode: odd\n").starts_with("m.yaml, line 3: mode 'odd'"));
        assert!(e("image: a.pgm\nresolution: 1\norigin: [1, 2]\n").contains("line 3: origin has 2 values"));
        assert!(e("image: [a\n").starts_with("m.yaml, line"));
    }

    #[test]
    fn trinary_rule() {
        let meta = RosMeta::default();
        assert_eq!(occupancy_value(&meta, 254, 1, 255, true), 0);
        assert_eq!(occupancy_value(&meta, 0, 1, 255, true), 100);
        assert_eq!(occupancy_value(&meta, 205, 1, 255, true), -1);
        let neg = RosMeta { negate: true, ..RosMeta::default() };
        assert_eq!(occupancy_value(&neg, 254, 1, 255, true), 100);
        let scale = RosMeta { mode: Mode::Scale, ..RosMeta::default() };
        assert_eq!(occupancy_value(&scale, 128, 1, 255, true), 67);
        assert_eq!(occupancy_value(&scale, 254, 1, 255, false), -1);
        let raw = RosMeta { mode: Mode::Raw, ..RosMeta::default() };
        assert_eq!((occupancy_value(&raw, 100, 1, 255, true), occupancy_value(&raw, 101, 1, 255, true)), (100, -1));
    }

    #[test]
    fn resolution_round_trips() {
        for cm in [4.0, 5.0, 10.0, 0.3, 7.1, 2.5, 1e-3] {
            assert_eq!(resolution_of(cm) * 100.0, cm, "{cm}");
        }
    }
}
