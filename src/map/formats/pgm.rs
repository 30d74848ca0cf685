//! Netpbm greyscale images (`.pgm`): binary `P5` and plain `P2`, 8- or 16-bit (`maxval` up to 65535),
//! `#` comments anywhere in the header.
//!
//! This is the raster of a ROS map (see [`super::ros`]). A `.pgm` opened on its own is read with the
//! ROS rules and the ROS defaults (trinary, `negate: 0`, `occupied_thresh: 0.65`, `free_thresh: 0.196`).

use std::path::Path;

use crate::map::{GridMap, MAX_SIDE, MapError};

/// A decoded greyscale image, row-major from the top-left pixel.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Gray {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// The brightest value (white), 1..=65535.
    pub maxval: u16,
    /// The pixel values, each ≤ `maxval`.
    pub data: Vec<u16>,
}

fn line_at(bytes: &[u8], offset: usize) -> usize {
    1 + bytes[..offset.min(bytes.len())].iter().filter(|&&b| b == b'\n').count()
}

/// Reads header tokens: skips whitespace and `#` comments, returns the token and its offset.
struct Tokens<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Tokens<'a> {
    fn next(&mut self) -> Option<(usize, &'a [u8])> {
        let b = self.bytes;
        loop {
            while self.pos < b.len() && b[self.pos].is_ascii_whitespace() {
                self.pos += 1;
            }
            if self.pos < b.len() && b[self.pos] == b'#' {
                while self.pos < b.len() && b[self.pos] != b'\n' {
                    self.pos += 1;
                }
                continue;
            }
            break;
        }
        if self.pos >= b.len() {
            return None;
        }
        let start = self.pos;
        while self.pos < b.len() && !b[self.pos].is_ascii_whitespace() && b[self.pos] != b'#' {
            self.pos += 1;
        }
        Some((start, &b[start..self.pos]))
    }
}

/// Decodes a PGM file; `path` names the file in errors.
///
/// # Errors
/// [`MapError::Parse`] naming the header line or the byte offset: a wrong magic number, a missing or
/// bad width, height or maxval, a size beyond the supported one, a truncated raster, a pixel above
/// maxval, extra data after the raster.
pub fn decode(bytes: &[u8], path: &Path) -> Result<Gray, MapError> {
    let err = |off: usize, msg: String| MapError::parse(path, line_at(bytes, off), msg);
    let plain = match bytes.get(..2) {
        Some(b"P5") => false,
        Some(b"P2") => true,
        _ => {
            return Err(MapError::parse(
                path,
                1,
                "not a PGM image: it does not start with 'P5' (binary) or 'P2' (plain)".to_string(),
            ));
        }
    };
    let mut t = Tokens { bytes, pos: 2 };
    if bytes.get(2).is_some_and(|b| !b.is_ascii_whitespace() && *b != b'#') {
        return Err(err(2, "no whitespace after the magic number".into()));
    }
    let mut header = [0usize; 3];
    for (i, what) in ["width", "height", "maxval"].iter().enumerate() {
        let Some((off, tok)) = t.next() else {
            return Err(err(bytes.len(), format!("truncated header: no {what}")));
        };
        let s = String::from_utf8_lossy(tok);
        header[i] = s
            .parse::<usize>()
            .ok()
            .filter(|&v| v > 0)
            .ok_or_else(|| err(off, format!("{what} '{s}' is not a positive whole number (byte {off})")))?;
    }
    let [width, height, maxval] = header;
    if width > MAX_SIDE * 4 || height > MAX_SIDE * 4 {
        return Err(err(0, format!("image {width} × {height} is too large (at most {} pixels a side)", MAX_SIDE * 4)));
    }
    if maxval > 65535 {
        return Err(err(t.pos, format!("maxval {maxval} is above 65535")));
    }
    let maxval16 = maxval as u16;
    let n = width * height;
    let data = if plain {
        let mut data = Vec::with_capacity(n.min(bytes.len() / 2 + 1));
        while let Some((off, tok)) = t.next() {
            let s = String::from_utf8_lossy(tok);
            let v: u32 = s.parse().map_err(|_| err(off, format!("pixel '{s}' is not a whole number (byte {off})")))?;
            if v > maxval as u32 {
                return Err(err(off, format!("pixel {v} is above maxval {maxval} (byte {off})")));
            }
            if data.len() == n {
                return Err(err(off, format!("more than {width} × {height} = {n} pixels (byte {off})")));
            }
            data.push(v as u16);
        }
        if data.len() < n {
            return Err(err(bytes.len(), format!("truncated: {} of {width} × {height} = {n} pixels", data.len())));
        }
        data
    } else {
        // Exactly one whitespace byte ends the header of a binary PGM.
        let start = t.pos + 1;
        if t.pos >= bytes.len() {
            return Err(err(bytes.len(), "truncated: the header ends without pixel data".into()));
        }
        let depth = if maxval < 256 { 1 } else { 2 };
        let want = n * depth;
        let have = bytes.len().saturating_sub(start);
        if have < want {
            return Err(err(
                bytes.len(),
                format!(
                    "truncated raster: {have} of {want} bytes for {width} × {height} pixels at {} bit (raster starts at byte {start})",
                    depth * 8
                ),
            ));
        }
        let extra = &bytes[start + want..];
        if !extra.iter().all(u8::is_ascii_whitespace) {
            return Err(err(
                start + want,
                format!(
                    "{} bytes after the {width} × {height} raster (byte {}): the header's size is wrong",
                    extra.len(),
                    start + want
                ),
            ));
        }
        let raster = &bytes[start..start + want];
        let data: Vec<u16> = if depth == 1 {
            raster.iter().map(|&b| u16::from(b)).collect()
        } else {
            raster.chunks_exact(2).map(|c| u16::from_be_bytes([c[0], c[1]])).collect()
        };
        if let Some(i) = data.iter().position(|&v| v > maxval16) {
            let off = start + i * depth;
            return Err(err(off, format!("pixel {} is above maxval {maxval} (byte {off})", data[i])));
        }
        data
    };
    Ok(Gray { width, height, maxval: maxval16, data })
}

/// Reads and decodes a PGM file.
///
/// # Errors
/// The I/O error or the decoding error, naming the file.
pub fn read(path: &Path) -> Result<Gray, MapError> {
    let bytes = std::fs::read(path).map_err(|source| MapError::Io { path: path.to_path_buf(), error: source })?;
    decode(&bytes, path)
}

/// Encodes an 8-bit binary PGM (`P5`, maxval 255) with a comment line.
pub fn encode(width: usize, height: usize, pixels: &[u8], comment: &str) -> Vec<u8> {
    let comment = comment.replace(['\n', '\r'], " ");
    let mut out = format!("P5\n# {comment}\n{width} {height}\n255\n").into_bytes();
    out.extend_from_slice(pixels);
    out
}

/// The map as an 8-bit PGM: 254 free, 0 obstacle, the map's row 0 the image's top row.
pub fn from_map(map: &GridMap) -> Vec<u8> {
    let pixels: Vec<u8> = map.obstacles().iter().map(|&b| if b { 0 } else { 254 }).collect();
    encode(map.width(), map.height(), &pixels, "acotc map: 254 free, 0 obstacle")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binary_plain_and_16_bit() {
        let p = Path::new("t.pgm");
        let g = decode(b"P5\n# c\n2 1 # w h\n255\n\x00\xfe", p).expect("p5");
        assert_eq!(g.data, [0, 254]);
        let g = decode(b"P2 2 2\n# c\n65535\n0 65535\n# mid\n 7 8\n", p).expect("p2");
        assert_eq!((g.maxval, g.data), (65535, vec![0, 65535, 7, 8]));
        let g = decode(b"P5 1 2 1000 \x03\xe8\x00\x01", p).expect("p5 16");
        assert_eq!(g.data, [1000, 1]);
    }

    #[test]
    fn errors_say_where() {
        let p = Path::new("t.pgm");
        let e = |b: &[u8]| decode(b, p).expect_err("bad").to_string();
        assert!(e(b"P6\n1 1\n255\n\x00").contains("not a PGM"));
        assert_eq!(e(b"P5\n2 x\n255\n"), "t.pgm, line 2: height 'x' is not a positive whole number (byte 5)");
        assert!(e(b"P5\n2 2\n255\n\x00\x00").contains("truncated raster: 2 of 4 bytes"));
        assert!(e(b"P5\n1 1\n255\n\x00\x01\x02").contains("2 bytes after"));
        assert!(e(b"P2\n2 1\n9\n1 10\n").contains("line 4: pixel 10 is above maxval 9"));
        assert!(e(b"P2\n2 1\n9\n1\n").contains("truncated: 1 of"));
        assert!(e(b"P5\n2 1\n").contains("truncated header: no maxval"));
    }
}
