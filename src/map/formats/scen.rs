//! Moving AI scenario files (`.scen`): `version 1`, then one query per line,
//! `bucket map width height start_x start_y goal_x goal_y optimal_length` (tab-separated).

use std::path::Path;

use crate::map::{Cell, MapError};

/// One query of a scenario file.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// 1-based line in the file.
    pub line: usize,
    /// Difficulty bucket.
    pub bucket: u32,
    /// The map file named by the scenario (relative to the benchmark's root).
    pub map: String,
    /// Map width the scenario was made for.
    pub width: usize,
    /// Map height the scenario was made for.
    pub height: usize,
    /// Start cell.
    pub start: Cell,
    /// Goal cell.
    pub goal: Cell,
    /// The optimal length under octile moves without corner cutting.
    pub optimal: f64,
}

/// Parses scenario text; `path` names the file in errors.
///
/// # Errors
/// [`MapError::Parse`] naming the line: a missing version line, a wrong field count, a bad number.
pub fn parse(text: &str, path: &Path) -> Result<Vec<Scenario>, MapError> {
    let mut out = Vec::new();
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim_end_matches('\r')));
    match lines.next() {
        Some((_, l)) if l.split_whitespace().next() == Some("version") => {}
        _ => return Err(MapError::parse(path, 1, "expected a 'version' line first")),
    }
    for (n, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> =
            if line.contains('\t') { line.split('\t').collect() } else { line.split_whitespace().collect() };
        if f.len() != 9 {
            return Err(MapError::parse(path, n, format!("expected 9 fields, found {}", f.len())));
        }
        fn num<T: std::str::FromStr>(path: &Path, n: usize, what: &str, s: &str) -> Result<T, MapError> {
            s.trim().parse().map_err(|_| MapError::parse(path, n, format!("{what} '{s}' is not a valid number")))
        }
        out.push(Scenario {
            line: n,
            bucket: num(path, n, "bucket", f[0])?,
            map: f[1].to_string(),
            width: num(path, n, "width", f[2])?,
            height: num(path, n, "height", f[3])?,
            start: (num(path, n, "start x", f[4])?, num(path, n, "start y", f[5])?),
            goal: (num(path, n, "goal x", f[6])?, num(path, n, "goal y", f[7])?),
            optimal: num(path, n, "optimal length", f[8])?,
        });
    }
    Ok(out)
}

/// Reads and parses a scenario file.
///
/// # Errors
/// The I/O error or the parse error, naming the file.
pub fn load(path: &Path) -> Result<Vec<Scenario>, MapError> {
    let text =
        std::fs::read_to_string(path).map_err(|source| MapError::Io { path: path.to_path_buf(), error: source })?;
    parse(&text, path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_names_bad_lines() {
        let s = parse("version 1\n0\tm.map\t8\t8\t1\t2\t3\t4\t2.82842712\n", Path::new("a.scen")).expect("parses");
        assert_eq!(s[0].start, (1, 2));
        assert_eq!(s[0].goal, (3, 4));
        assert!((s[0].optimal - 2.82842712).abs() < 1e-12);
        let e = parse("version 1\n0\tm.map\t8\t8\t1\tx\t3\t4\t2.8\n", Path::new("a.scen")).expect_err("bad");
        assert_eq!(e.to_string(), "a.scen, line 2: start y 'x' is not a valid number");
        let e = parse("0 m.map 8 8 1 1 3 4 2.8\n", Path::new("a.scen")).expect_err("no version");
        assert_eq!(e.to_string(), "a.scen, line 1: expected a 'version' line first");
    }
}
