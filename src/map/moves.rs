//! The movement rule of a grid: which of the eight neighbours a step may reach.

use serde::{Deserialize, Serialize};

use super::Cell;
use super::cspace::SQRT2;

/// The movement rule: which steps between neighbouring cells are moves.
///
/// Every rule takes straight steps of length 1 between free cells; the rules differ in the
/// diagonal steps (length √2). The rule belongs to the map ([`crate::map::GridMap::moves`]), like
/// the robot radius, and the configuration space ([`crate::map::CSpace`]) applies it, so the
/// colony, the exact optimum, the Pareto front and route validation all follow it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Moves {
    /// 8-connected without corner cutting: a diagonal step needs both orthogonal side cells free
    /// (Moving AI's rule, the default).
    #[default]
    #[serde(rename = "8")]
    Eight,
    /// 8-connected with corner cutting: a diagonal step needs only its target cell free, so it
    /// may pass between two blocked side cells (the rule of most published ACO path planners,
    /// e.g. Antran1998/ACO-Shortest-Path).
    #[serde(rename = "8-corner")]
    EightCorner,
    /// 4-connected: straight steps only.
    #[serde(rename = "4")]
    Four,
}

impl Moves {
    /// Every rule, in the order the CLI and the window list them.
    pub const ALL: [Moves; 3] = [Moves::Eight, Moves::EightCorner, Moves::Four];

    /// The name used by the CLI, in JSON and in map files: `8`, `8-corner` or `4`.
    pub fn name(self) -> &'static str {
        match self {
            Moves::Eight => "8",
            Moves::EightCorner => "8-corner",
            Moves::Four => "4",
        }
    }

    /// What the rule allows, in a few words (printed beside results: "moves 8 (no corner cutting)").
    pub fn summary(self) -> &'static str {
        match self {
            Moves::Eight => "no corner cutting",
            Moves::EightCorner => "corner cutting",
            Moves::Four => "4-connected",
        }
    }

    /// One line on the rule (tool tips, `--help`).
    pub fn describe(self) -> &'static str {
        match self {
            Moves::Eight => "8-connected, a diagonal step needs both side cells free (no corner cutting; Moving AI)",
            Moves::EightCorner => {
                "8-connected, a diagonal step needs only its target cell free (corner cutting, as most ACO codes)"
            }
            Moves::Four => "4-connected: straight steps only",
        }
    }

    /// `moves NAME (SUMMARY)`, the words printed beside every result.
    pub fn label(self) -> String {
        format!("moves {} ({})", self.name(), self.summary())
    }

    /// True when the rule has diagonal steps.
    pub fn diagonal(self) -> bool {
        self != Moves::Four
    }

    /// Whether the step `(dx, dy)` (one of [`crate::map::DIRS`]) between two free cells is a move,
    /// given whether its two orthogonal side cells `(x + dx, y)` and `(x, y + dy)` are free (only
    /// asked for diagonal steps).
    pub fn admits(self, dx: i32, dy: i32, side_free: impl FnOnce() -> bool) -> bool {
        if dx == 0 || dy == 0 {
            return true;
        }
        match self {
            Moves::Eight => side_free(),
            Moves::EightCorner => true,
            Moves::Four => false,
        }
    }

    /// The length of the shortest route from `a` to `b` on a map without obstacles: the octile
    /// distance for the 8-connected rules, the Manhattan distance for 4-connected moves. A lower
    /// bound of every route's length under the rule (the A* heuristic).
    pub fn free_distance(self, a: Cell, b: Cell) -> f64 {
        let (dx, dy) = ((a.0 - b.0).unsigned_abs(), (a.1 - b.1).unsigned_abs());
        match self {
            Moves::Four => f64::from(dx) + f64::from(dy),
            Moves::Eight | Moves::EightCorner => {
                let (lo, hi) = (dx.min(dy), dx.max(dy));
                f64::from(hi - lo) + SQRT2 * f64::from(lo)
            }
        }
    }
}

/// Parses the names of [`Moves::name`] (any case).
impl std::str::FromStr for Moves {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim();
        Moves::ALL.iter().copied().find(|m| m.name().eq_ignore_ascii_case(t)).ok_or_else(|| {
            let names: Vec<_> = Moves::ALL.iter().map(|m| m.name()).collect();
            format!("unknown movement rule '{s}' (choose one of {})", names.join(", "))
        })
    }
}

impl std::fmt::Display for Moves {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_bad_names_list_the_choices() {
        for m in Moves::ALL {
            assert_eq!(m.name().parse::<Moves>(), Ok(m));
            assert_eq!(m.to_string(), m.name());
            assert_eq!(serde_json::to_string(&m).expect("serialises"), format!("\"{}\"", m.name()));
            assert_eq!(serde_json::from_str::<Moves>(&format!("\"{m}\"")).expect("reads"), m);
        }
        assert_eq!(Moves::default(), Moves::Eight);
        let e = "6".parse::<Moves>().expect_err("no such rule");
        assert_eq!(e, "unknown movement rule '6' (choose one of 8, 8-corner, 4)");
        assert_eq!(Moves::Eight.label(), "moves 8 (no corner cutting)");
    }

    #[test]
    fn free_distances() {
        assert_eq!(Moves::Four.free_distance((2, 2), (48, 48)), 92.0);
        assert!((Moves::EightCorner.free_distance((2, 2), (48, 48)) - 46.0 * SQRT2).abs() < 1e-12);
        assert_eq!(Moves::Eight.free_distance((0, 0), (3, 1)), 2.0 + SQRT2);
    }

    #[test]
    fn diagonals_by_rule() {
        assert!(Moves::Eight.admits(1, 0, || unreachable!("straight steps ask nothing")));
        assert!(!Moves::Eight.admits(1, 1, || false));
        assert!(Moves::Eight.admits(1, -1, || true));
        assert!(Moves::EightCorner.admits(-1, 1, || false));
        assert!(!Moves::Four.admits(1, 1, || true));
        assert!(Moves::Four.admits(0, -1, || false));
    }
}
