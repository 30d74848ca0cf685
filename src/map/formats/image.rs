//! Picture maps (`.png`, `.jpg`, `.jpeg`): dark pixels are obstacles.
//!
//! Each pixel's luminance (Rec. 709 weights, as the `image` crate computes it), composited over white
//! where the pixel is transparent, is compared with [`ImageOptions::threshold`] (a fraction of white,
//! default 0.5): darker is an obstacle. A pixel is [`ImageOptions::pixel_cm`] wide (default 4 cm, the
//! paper's cell). The row 0 of the grid is the picture's top row. Saving writes a black-and-white PNG
//! (black obstacles); JPEG is lossy and is not written.

use std::io::Cursor;
use std::path::Path;

use image::{DynamicImage, ImageReader, Limits};

use crate::map::{DEFAULT_CELL_CM, GridMap, MAX_SIDE, MapError};

/// How a picture becomes a grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageOptions {
    /// Pixels darker than this fraction of white (0..=1) are obstacles; default 0.5.
    pub threshold: f64,
    /// Size of one pixel in cm; default 4.
    pub pixel_cm: f64,
}

impl Default for ImageOptions {
    fn default() -> Self {
        Self { threshold: 0.5, pixel_cm: DEFAULT_CELL_CM }
    }
}

/// Decodes a PNG or JPEG (the format is recognised from the content); `path` names the file in errors.
///
/// # Errors
/// [`MapError::Parse`] with the decoder's message: an unknown or corrupt image, a truncated file, a
/// picture larger than [`MAX_SIDE`] pixels a side.
pub fn decode(bytes: &[u8], path: &Path) -> Result<DynamicImage, MapError> {
    let fail = |m: String| MapError::parse(path, 0, m);
    let mut reader = ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| fail(format!("cannot read the image: {e}")))?;
    if reader.format().is_none() {
        return Err(fail("not a PNG or JPEG image (unrecognised content)".into()));
    }
    let mut limits = Limits::default();
    limits.max_image_width = Some(MAX_SIDE as u32);
    limits.max_image_height = Some(MAX_SIDE as u32);
    reader.limits(limits);
    reader.decode().map_err(|e| fail(format!("bad image: {e}")))
}

/// Converts a decoded picture to a grid; `path` names the file in errors.
///
/// # Errors
/// [`MapError::Parse`] for a picture whose size is not supported, or bad options.
pub fn to_map(img: &DynamicImage, options: &ImageOptions, path: &Path) -> Result<GridMap, MapError> {
    if !(0.0..=1.0).contains(&options.threshold) {
        return Err(MapError::Invalid(format!("threshold {} must be within 0..=1", options.threshold)));
    }
    let la = img.to_luma_alpha16();
    let (w, h) = (la.width() as usize, la.height() as usize);
    let cut = options.threshold * 65535.0;
    let mask = la
        .pixels()
        .map(|p| {
            let (l, a) = (f64::from(p.0[0]), f64::from(p.0[1]) / 65535.0);
            l * a + 65535.0 * (1.0 - a) < cut
        })
        .collect();
    let mut map = GridMap::from_obstacles(w, h, mask).map_err(|e| MapError::parse(path, 0, e.to_string()))?;
    map.set_cell_size_cm(options.pixel_cm)?;
    map.set_name(path.file_stem().and_then(|s| s.to_str()).unwrap_or("map"));
    Ok(map)
}

/// Loads a picture map.
///
/// # Errors
/// The I/O error, or see [`decode`] and [`to_map`].
pub fn load_with(path: &Path, options: &ImageOptions) -> Result<GridMap, MapError> {
    let bytes = std::fs::read(path).map_err(|source| MapError::Io { path: path.to_path_buf(), error: source })?;
    to_map(&decode(&bytes, path)?, options, path)
}

/// The map as a black-and-white 8-bit grey PNG (0 obstacle, 255 free).
///
/// # Errors
/// [`MapError::Invalid`] if the encoder fails (it does not for valid maps).
pub fn png_bytes(map: &GridMap) -> Result<Vec<u8>, MapError> {
    let pixels: Vec<u8> = map.obstacles().iter().map(|&b| if b { 0 } else { 255 }).collect();
    let buf = image::GrayImage::from_raw(map.width() as u32, map.height() as u32, pixels)
        .ok_or_else(|| MapError::Invalid("image buffer size".into()))?;
    let mut out = Vec::new();
    DynamicImage::ImageLuma8(buf)
        .write_to(&mut Cursor::new(&mut out), image::ImageFormat::Png)
        .map_err(|e| MapError::Invalid(format!("PNG encoding failed: {e}")))?;
    Ok(out)
}
