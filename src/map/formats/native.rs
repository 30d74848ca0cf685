//! The native map format: versioned, human-readable JSON, one string per grid row.
//!
//! ```json
//! {
//!   "format": "acotc-map",
//!   "version": 1,
//!   "name": "free50",
//!   "width": 4, "height": 2,
//!   "cell_size_cm": 4.0,
//!   "robot_radius": 0.0,
//!   "moves": "8",
//!   "start": [0, 0],
//!   "target": [3, 1],
//!   "rows": [
//!     "..@.",
//!     "...."
//!   ]
//! }
//! ```
//! `.` is a free cell and `@` an obstacle. Cells are `[x, y]`, x the column, y the row, 0-based
//! from the top-left corner. `moves` is the movement rule ([`crate::map::Moves`]: `"8"`,
//! `"8-corner"` or `"4"`); a file without it has the default `"8"`, so files written before the
//! field existed load unchanged.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::map::{GridMap, MapError, Moves};

/// The `format` tag of a native map file.
pub const FORMAT_TAG: &str = "acotc-map";
/// The newest native format version this build reads and the one it writes.
pub const VERSION: u32 = 1;

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    format: String,
    version: u32,
    name: String,
    width: usize,
    height: usize,
    cell_size_cm: f64,
    robot_radius: f64,
    #[serde(default)]
    moves: Moves,
    start: [i32; 2],
    target: [i32; 2],
    rows: Vec<String>,
}

/// Serialises a map to the native JSON text (pretty-printed, one row per line).
pub fn to_string(map: &GridMap) -> String {
    let rows = (0..map.height())
        .map(|y| (0..map.width()).map(|x| if map.is_obstacle((x as i32, y as i32)) { '@' } else { '.' }).collect())
        .collect();
    let file = File {
        format: FORMAT_TAG.into(),
        version: VERSION,
        name: map.name().into(),
        width: map.width(),
        height: map.height(),
        cell_size_cm: map.cell_size_cm(),
        robot_radius: map.robot_radius(),
        moves: map.moves(),
        start: [map.start().0, map.start().1],
        target: [map.target().0, map.target().1],
        rows,
    };
    let mut s = serde_json::to_string_pretty(&file).expect("a map always serialises");
    s.push('\n');
    s
}

/// Parses native JSON text; `path` names the file in errors.
///
/// # Errors
/// [`MapError::Parse`] naming the line and the problem: bad JSON, a wrong tag or version, a row of
/// the wrong length, an unknown cell character, a bad size, cell size or radius.
pub fn parse(text: &str, path: &Path) -> Result<GridMap, MapError> {
    let file: File = serde_json::from_str(text).map_err(|e| MapError::parse(path, e.line(), e.to_string()))?;
    let line_of = |key: &str| text.find(&format!("\"{key}\"")).map_or(0, |i| 1 + text[..i].matches('\n').count());
    if file.format != FORMAT_TAG {
        return Err(MapError::parse(
            path,
            line_of("format"),
            format!("format is '{}', expected '{FORMAT_TAG}'", file.format),
        ));
    }
    if file.version == 0 || file.version > VERSION {
        return Err(MapError::parse(
            path,
            line_of("version"),
            format!("version {} is not supported (this acotc reads versions 1..={VERSION})", file.version),
        ));
    }
    let at = |key: &str, e: MapError| MapError::parse(path, line_of(key), e.to_string());
    let mut map = GridMap::new(file.width, file.height).map_err(|e| at("width", e))?;
    if file.rows.len() != file.height {
        return Err(MapError::parse(
            path,
            line_of("rows"),
            format!("{} rows, but height is {}", file.rows.len(), file.height),
        ));
    }
    // Locate each row string in the text, in order, for exact line numbers.
    let mut search_from = text.find("\"rows\"").unwrap_or(0);
    for (y, row) in file.rows.iter().enumerate() {
        let line = match text[search_from..].find(&format!("\"{row}\"")) {
            Some(i) => {
                search_from += i + row.len() + 2;
                1 + text[..search_from].matches('\n').count()
            }
            None => line_of("rows"),
        };
        let n = row.chars().count();
        if n != file.width {
            return Err(MapError::parse(path, line, format!("row {y} has {n} cells, but width is {}", file.width)));
        }
        for (x, ch) in row.chars().enumerate() {
            match ch {
                '.' => {}
                '@' => map.set_obstacle((x as i32, y as i32), true),
                other => {
                    return Err(MapError::parse(
                        path,
                        line,
                        format!("unknown cell '{other}' at row {y}, column {x} (expected '.' or '@')"),
                    ));
                }
            }
        }
    }
    map.set_name(file.name);
    // serde_json's float parser may be one ulp off; the literal, read by `str::parse`, is exact.
    let cell_size_cm = exact_number(text, "cell_size_cm", file.cell_size_cm);
    let robot_radius = exact_number(text, "robot_radius", file.robot_radius);
    map.set_cell_size_cm(cell_size_cm).map_err(|e| at("cell_size_cm", e))?;
    map.set_robot_radius(robot_radius).map_err(|e| at("robot_radius", e))?;
    map.set_moves(file.moves);
    for (key, c) in [("start", file.start), ("target", file.target)] {
        map.check_on_map(key, (c[0], c[1])).map_err(|e| at(key, e))?;
    }
    map.set_start((file.start[0], file.start[1]));
    map.set_target((file.target[0], file.target[1]));
    Ok(map)
}

/// The number literal after `"key":` in `text`, parsed exactly, when it is within a few ulps of
/// `parsed` (the value serde read); otherwise `parsed`.
fn exact_number(text: &str, key: &str, parsed: f64) -> f64 {
    let pat = format!("\"{key}\"");
    let Some(i) = text.find(&pat) else { return parsed };
    let rest = text[i + pat.len()..].trim_start();
    let Some(rest) = rest.strip_prefix(':') else { return parsed };
    let rest = rest.trim_start();
    let end =
        rest.find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-'))).unwrap_or(rest.len());
    match rest[..end].parse::<f64>() {
        Ok(v) if (v - parsed).abs() <= 4.0 * f64::EPSILON * parsed.abs().max(f64::MIN_POSITIVE) => v,
        _ => parsed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_is_exact() {
        let mut m = GridMap::new(6, 4).expect("size");
        m.set_obstacle((2, 1), true);
        m.set_obstacle((5, 3), true);
        m.set_name("lab \"one\"");
        m.set_cell_size_cm(2.5).expect("valid");
        m.set_robot_radius(1.25).expect("valid");
        m.set_start((0, 0));
        m.set_target((4, 3));
        for rule in Moves::ALL {
            m.set_moves(rule);
            let text = to_string(&m);
            assert!(text.contains(&format!("\"moves\": \"{rule}\"")), "{text}");
            let back = parse(&text, Path::new("x.json")).expect("parses");
            assert_eq!(back, m);
            assert_eq!(to_string(&back), text);
        }
    }

    #[test]
    fn a_file_without_moves_is_8_connected_and_a_bad_rule_is_named() {
        let m = GridMap::new(3, 2).expect("size").with_moves(Moves::Four);
        let text = to_string(&m);
        let old = text.replacen("  \"moves\": \"4\",\n", "", 1);
        assert!(!old.contains("moves"), "{old}");
        assert_eq!(parse(&old, Path::new("old.json")).expect("parses").moves(), Moves::Eight);
        let bad = text.replacen("\"moves\": \"4\"", "\"moves\": \"6\"", 1);
        let e = parse(&bad, Path::new("bad.json")).expect_err("bad rule").to_string();
        assert!(e.contains("bad.json, line") && e.contains("unknown variant `6`") && e.contains("8-corner"), "{e}");
    }

    #[test]
    fn errors_name_the_line() {
        let m = GridMap::new(3, 2).expect("size");
        let text = to_string(&m).replacen("\"...\"", "\"..x\"", 1);
        let e = parse(&text, Path::new("lab.json")).expect_err("bad cell").to_string();
        let want_line = 1 + text.lines().position(|l| l.contains("..x")).expect("row present");
        assert!(e.contains(&format!("lab.json, line {want_line}")), "{e}");
        assert!(e.contains("unknown cell 'x' at row 0, column 2"), "{e}");

        let text = to_string(&m).replacen("\"version\": 1", "\"version\": 9", 1);
        let e = parse(&text, Path::new("lab.json")).expect_err("bad version").to_string();
        assert!(e.contains("line 3") && e.contains("version 9"), "{e}");

        let e = parse("{\"format\": ", Path::new("t.json")).expect_err("truncated").to_string();
        assert!(e.starts_with("t.json, line 1"), "{e}");
    }
}
