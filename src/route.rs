//! Any route, read and judged: parsing a route from text (a JSON list of `[x, y]` cells, an object
//! with a `path` field such as `acotc run --json` prints, or CSV rows `x,y`), checking it step by
//! step against the configuration space and its movement rule, and scoring it by the paper's
//! cost. Pure: the caller reads the file.

use std::collections::HashMap;

use crate::fuzzy::{CostParts, PathCost};
use crate::map::{self, Blocked, CSpace, Cell, GridMap, Moves};

/// Why a route cannot be read or is not a route of the map.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RouteError {
    /// The text is not a route: the source, the line and what is wrong.
    #[error("{source_name} line {line}: {message}")]
    Parse {
        /// Where the text came from (a file name, or "standard input").
        source_name: String,
        /// The 1-based line.
        line: usize,
        /// What is wrong there.
        message: String,
    },
    /// The route has no cell.
    #[error("the route is empty")]
    Empty,
    /// The route does not begin or end where it must.
    #[error("the route {which} at ({},{}), but the {what} is ({},{})", found.0, found.1, wanted.0, wanted.1)]
    WrongEnd {
        /// "starts" or "ends".
        which: &'static str,
        /// "start" or "target".
        what: &'static str,
        /// The route's end cell.
        found: Cell,
        /// The cell it must be.
        wanted: Cell,
    },
    /// A cell of the route the robot may not stand on.
    #[error("{} ({},{}) is blocked: {why}", place(*index), cell.0, cell.1)]
    Blocked {
        /// The cell's 0-based position in the route.
        index: usize,
        /// The cell.
        cell: Cell,
        /// Why.
        why: Blocked,
    },
    /// A step that is not one move of the movement rule.
    #[error("step {index} ({},{}) -> ({},{}) {why}", from.0, from.1, to.0, to.1)]
    BadStep {
        /// The 1-based step: from cell `index − 1` to cell `index` of the route.
        index: usize,
        /// Where the step starts.
        from: Cell,
        /// Where it goes.
        to: Cell,
        /// What is wrong with it.
        why: StepFault,
    },
    /// A cell the route has already visited: a loop.
    #[error("cell {index} ({},{}) repeats cell {first}: the route loops", cell.0, cell.1)]
    Repeated {
        /// The 0-based position of the repeat.
        index: usize,
        /// The 0-based position of its first visit.
        first: usize,
        /// The cell.
        cell: Cell,
    },
}

fn place(index: usize) -> String {
    if index == 0 { "the first cell".to_string() } else { format!("cell {index}") }
}

/// What is wrong with one step of a route.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepFault {
    /// The two cells are not neighbours (more than one cell apart in x or y).
    NotAdjacent(Moves),
    /// A diagonal step under the 4-connected rule.
    Diagonal,
    /// A diagonal step past a blocked side cell under the rule without corner cutting.
    CornerCut(Cell),
}

impl std::fmt::Display for StepFault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepFault::NotAdjacent(Moves::Four) => write!(f, "jumps: the cells are not 4-connected neighbours"),
            StepFault::NotAdjacent(_) => write!(f, "jumps: the cells are not 8-connected neighbours"),
            StepFault::Diagonal => write!(f, "is diagonal, and the movement rule is 4 (4-connected)"),
            StepFault::CornerCut((x, y)) => write!(
                f,
                "cuts a corner: side cell ({x},{y}) is blocked, and the movement rule 8 needs both side cells free"
            ),
        }
    }
}

/// Reads a route from `text`: a JSON list of `[x, y]` cells (or an object with such a `path`
/// list), or else CSV rows `x,y` (an optional header line, blank lines and `#` comments allowed).
/// `source_name` names the text in errors.
///
/// # Errors
/// [`RouteError::Parse`] naming the source, the line and the problem; [`RouteError::Empty`] for
/// no cell at all.
pub fn parse(text: &str, source_name: &str) -> Result<Vec<Cell>, RouteError> {
    let t = text.trim_start();
    let route = if t.starts_with('[') || t.starts_with('{') {
        parse_json(text, source_name)?
    } else {
        parse_csv(text, source_name)?
    };
    if route.is_empty() {
        return Err(RouteError::Empty);
    }
    Ok(route)
}

fn parse_json(text: &str, source_name: &str) -> Result<Vec<Cell>, RouteError> {
    #[derive(serde::Deserialize)]
    #[serde(untagged)]
    enum Doc {
        List(Vec<Cell>),
        Object { path: Vec<Cell> },
    }
    let fail = |line, message: String| RouteError::Parse { source_name: source_name.to_string(), line, message };
    match serde_json::from_str::<Doc>(text) {
        Ok(Doc::List(p) | Doc::Object { path: p }) => Ok(p),
        Err(e) if e.is_data() => {
            // Untagged enums lose the position: read again as a list for a precise message.
            let e = serde_json::from_str::<Vec<Cell>>(text).err().unwrap_or(e);
            Err(fail(e.line(), format!("not a list of [x, y] cells (or an object with one as \"path\"): {e}")))
        }
        Err(e) => Err(fail(e.line(), format!("not JSON: {e}"))),
    }
}

fn parse_csv(text: &str, source_name: &str) -> Result<Vec<Cell>, RouteError> {
    let mut route = Vec::new();
    let mut seen_row = false;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fail = |message: String| RouteError::Parse { source_name: source_name.to_string(), line: i + 1, message };
        let fields: Vec<&str> = line.split([',', ';', '\t']).map(str::trim).collect();
        let numbers: Vec<Option<i32>> = fields.iter().map(|f| f.parse::<i32>().ok()).collect();
        match numbers.as_slice() {
            [Some(x), Some(y)] => route.push((*x, *y)),
            _ if !seen_row && numbers.iter().all(Option::is_none) => {} // a header
            [_, _] => {
                let bad = fields.iter().zip(&numbers).find(|(_, n)| n.is_none()).map_or("", |(f, _)| *f);
                return Err(fail(format!("'{bad}' in '{line}' is not a whole number")));
            }
            _ => return Err(fail(format!("'{line}' is not a row x,y (two numbers)"))),
        }
        seen_row = true;
    }
    Ok(route)
}

/// The first fault of step `a → b` under `cs`'s movement rule, or `None` when it is one move. Both
/// cells are taken to be free (see [`check`]).
fn step_fault(cs: &CSpace, a: Cell, b: Cell) -> Option<StepFault> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    if dx.abs() > 1 || dy.abs() > 1 {
        return Some(StepFault::NotAdjacent(cs.rule()));
    }
    if dx != 0 && dy != 0 {
        match cs.rule() {
            Moves::Four => return Some(StepFault::Diagonal),
            Moves::Eight => {
                if let Some(&side) = [(a.0 + dx, a.1), (a.0, a.1 + dy)].iter().find(|&&c| !cs.is_free(c)) {
                    return Some(StepFault::CornerCut(side));
                }
            }
            Moves::EightCorner => {}
        }
    }
    None
}

/// Checks that `route` is a route of `map` for the robot of `cs`: every cell one the robot may
/// stand on, no cell visited twice, every step one move of the movement rule (the same test as
/// [`CSpace::step_ok`], with the reason of the first failure).
///
/// # Errors
/// The first fault, naming the cell or step: [`RouteError::Empty`], [`RouteError::Blocked`],
/// [`RouteError::Repeated`], [`RouteError::BadStep`].
pub fn check(map: &GridMap, cs: &CSpace, route: &[Cell]) -> Result<(), RouteError> {
    if route.is_empty() {
        return Err(RouteError::Empty);
    }
    let mut seen: HashMap<Cell, usize> = HashMap::with_capacity(route.len());
    for (index, &cell) in route.iter().enumerate() {
        if let Some(why) = cs.why_blocked(map, cell) {
            return Err(RouteError::Blocked { index, cell, why });
        }
        if let Some(&first) = seen.get(&cell) {
            return Err(RouteError::Repeated { index, first, cell });
        }
        seen.insert(cell, index);
        if index > 0 {
            let from = route[index - 1];
            if let Some(why) = step_fault(cs, from, cell) {
                return Err(RouteError::BadStep { index, from, to: cell, why });
            }
            debug_assert!(cs.step_ok(from, cell), "step_fault and step_ok agree");
        }
    }
    Ok(())
}

/// Checks `route` ([`check`]) and that it runs from `start` to `target`, then scores it by `cost`
/// as the colony does: `D0` is the straight-line distance from `start` to `target`.
///
/// # Errors
/// [`RouteError::WrongEnd`] when the route does not begin at `start` or end at `target`, and the
/// faults of [`check`].
pub fn score(
    map: &GridMap,
    cs: &CSpace,
    route: &[Cell],
    start: Cell,
    target: Cell,
    cost: &PathCost,
) -> Result<CostParts, RouteError> {
    let (&first, &last) = (route.first().ok_or(RouteError::Empty)?, route.last().ok_or(RouteError::Empty)?);
    check(map, cs, route)?;
    if first != start {
        return Err(RouteError::WrongEnd { which: "starts", what: "start", found: first, wanted: start });
    }
    if last != target {
        return Err(RouteError::WrongEnd { which: "ends", what: "target", found: last, wanted: target });
    }
    Ok(cost.evaluate(route, map::distance(start, target)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_json_object_and_csv() {
        assert_eq!(parse("[[1,2],[2,3]]", "r").expect("json"), vec![(1, 2), (2, 3)]);
        assert_eq!(parse("{\"path\": [[1,2]], \"cost\": 3}", "r").expect("object"), vec![(1, 2)]);
        assert_eq!(parse("x,y\n1, 2\n\n# note\n2,3\n", "r").expect("csv"), vec![(1, 2), (2, 3)]);
        let e = parse("x,y\n1,2\n2,b\n", "r.csv").expect_err("bad row");
        assert!(matches!(e, RouteError::Parse { line: 3, .. }), "{e}");
        assert!(e.to_string().starts_with("r.csv line 3: 'b'"), "{e}");
        let e = parse("[[1,2],\n[2]]", "r.json").expect_err("bad cell");
        assert!(matches!(e, RouteError::Parse { line: 2, .. }), "{e}");
        assert_eq!(parse("  \n", "r"), Err(RouteError::Empty));
    }

    #[test]
    fn names_each_fault() {
        let mut m = GridMap::new(5, 5).expect("size");
        m.set_obstacle((1, 0), true);
        let cs = CSpace::new(&m);
        let fault = |r: &[Cell]| check(&m, &cs, r).expect_err("refused");
        assert!(matches!(
            fault(&[(0, 0), (1, 1)]),
            RouteError::BadStep { index: 1, why: StepFault::CornerCut((1, 0)), .. }
        ));
        assert!(matches!(fault(&[(0, 0), (0, 2)]), RouteError::BadStep { why: StepFault::NotAdjacent(_), .. }));
        assert!(matches!(fault(&[(0, 0), (1, 0)]), RouteError::Blocked { index: 1, why: Blocked::Obstacle, .. }));
        assert!(matches!(fault(&[(0, 0), (-1, 0)]), RouteError::Blocked { why: Blocked::OffMap, .. }));
        assert!(matches!(fault(&[(0, 0), (0, 1), (0, 0)]), RouteError::Repeated { index: 2, first: 0, .. }));
        let four = m.clone().with_moves(Moves::Four);
        let cs4 = CSpace::new(&four);
        assert!(matches!(
            check(&four, &cs4, &[(2, 2), (3, 3)]),
            Err(RouteError::BadStep { why: StepFault::Diagonal, .. })
        ));
        let ok = [(0, 1), (1, 2), (2, 2)];
        let c = score(&m, &cs, &ok, (0, 1), (2, 2), &PathCost::default()).expect("valid");
        assert!((c.length - (1.0 + map::SQRT2)).abs() < 1e-12);
        assert!(matches!(score(&m, &cs, &ok, (0, 0), (2, 2), &PathCost::default()), Err(RouteError::WrongEnd { .. })));
    }
}
