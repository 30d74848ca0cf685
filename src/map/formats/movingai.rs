//! Moving AI benchmark maps (`.map`): `type octile`, `height H`, `width W`, `map`, then H rows.
//!
//! Terrain letters: `.` and `G` (ground) and `S` (swamp) are passable; `@` and `O` (out of bounds),
//! `T` (trees) and `W` (water, which a ground robot cannot cross) are obstacles. CRLF line endings
//! are accepted. The format has no start or target: the map gets the paper's defaults, which the
//! caller (or a scenario) overrides.

use std::path::Path;

use crate::map::{GridMap, MapError};

/// Parses a Moving AI map; `path` names the file in errors.
///
/// # Errors
/// [`MapError::Parse`] naming the line: a missing or malformed header, a bad number, a row of the
/// wrong length, an unknown terrain letter, too few or too many rows.
pub fn parse(text: &str, path: &Path) -> Result<GridMap, MapError> {
    let err = |line: usize, msg: String| MapError::parse(path, line, msg);
    let text = text.strip_suffix('\n').unwrap_or(text);
    let mut lines = text.split('\n').map(|l| l.strip_suffix('\r').unwrap_or(l)).enumerate().map(|(i, l)| (i + 1, l));
    let (mut width, mut height, mut typed) = (None, None, false);
    let map_line = loop {
        let Some((n, line)) = lines.next() else {
            return Err(err(0, "truncated header: no 'map' line".into()));
        };
        let mut parts = line.split_whitespace();
        match (parts.next(), parts.next(), parts.next()) {
            (Some("type"), Some(_), None) => typed = true,
            (Some(key @ ("height" | "width")), Some(v), None) => {
                let v: usize = v.parse().map_err(|_| err(n, format!("{key} '{v}' is not a whole number")))?;
                if key == "height" { height = Some(v) } else { width = Some(v) }
            }
            (Some("map"), None, None) => break n,
            (None, _, _) => {}
            _ => return Err(err(n, format!("unexpected header line '{line}'"))),
        }
    };
    if !typed {
        return Err(err(map_line, "header has no 'type' line".into()));
    }
    let height = height.ok_or_else(|| err(map_line, "header has no 'height' line".into()))?;
    let width = width.ok_or_else(|| err(map_line, "header has no 'width' line".into()))?;
    let mut map = GridMap::new(width, height).map_err(|e| err(map_line, e.to_string()))?;
    let mut y = 0;
    for (n, line) in lines {
        if y == height {
            if line.trim().is_empty() {
                continue;
            }
            return Err(err(n, format!("more rows than the header's height {height}")));
        }
        let cells = line.as_bytes();
        if cells.len() != width {
            return Err(err(n, format!("row {y} has {} cells, but width is {width}", cells.len())));
        }
        for (x, &c) in cells.iter().enumerate() {
            let blocked = match c {
                b'.' | b'G' | b'S' => false,
                b'@' | b'O' | b'T' | b'W' => true,
                _ => {
                    let ch = line[x..].chars().next().unwrap_or('?');
                    return Err(err(n, format!("unknown terrain '{ch}' at column {}", x + 1)));
                }
            };
            if blocked {
                map.set_obstacle((x as i32, y as i32), true);
            }
        }
        y += 1;
    }
    if y < height {
        return Err(err(0, format!("truncated: {y} rows, but height is {height}")));
    }
    Ok(map)
}

/// Writes a map as Moving AI text (`.` free, `@` obstacle; start, target and scale are not kept).
pub fn to_string(map: &GridMap) -> String {
    let mut s = format!("type octile\nheight {}\nwidth {}\nmap\n", map.height(), map.width());
    for y in 0..map.height() {
        s.extend((0..map.width()).map(|x| if map.is_obstacle((x as i32, y as i32)) { '@' } else { '.' }));
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_letters_and_crlf() {
        let text = "type octile\r\nheight 2\r\nwidth 4\r\nmap\r\n.GS@\r\nOTW.\r\n";
        let m = parse(text, Path::new("a.map")).expect("parses");
        assert_eq!((m.width(), m.height()), (4, 2));
        let blocked: Vec<bool> = m.obstacles().to_vec();
        assert_eq!(blocked, [false, false, false, true, true, true, true, false]);
        assert_eq!(parse(&to_string(&m), Path::new("b.map")).expect("parses").obstacles(), m.obstacles());
    }

    #[test]
    fn errors_name_the_line() {
        let e = |t: &str| parse(t, Path::new("m.map")).expect_err("malformed").to_string();
        assert_eq!(
            e("type octile\nheight 4\nwidth 4\nmap\n....\n..\n"),
            "m.map, line 6: row 1 has 2 cells, but width is 4"
        );
        assert_eq!(e("type octile\nheight x\nwidth 4\nmap\n"), "m.map, line 2: height 'x' is not a whole number");
        assert_eq!(
            e("type octile\nheight 2\nwidth 2\nmap\n..\n.?\n"),
            "m.map, line 6: unknown terrain '?' at column 2"
        );
        assert_eq!(e("type octile\nheight 2\nwidth 2\nmap\n..\n"), "m.map: truncated: 1 rows, but height is 2");
        assert_eq!(
            e("type octile\nheight 2\nwidth 2\nmap\n..\n..\n..\n"),
            "m.map, line 7: more rows than the header's height 2"
        );
        assert_eq!(e("type octile\nheight 1\n"), "m.map: truncated header: no 'map' line");
    }
}
