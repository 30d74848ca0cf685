//! Lengths on the grid and the cm ↔ cell conversion: the one definition of each, used by the
//! planner, the baseline, the fuzzy cost, the navigator, the simulated robot and the window.

use super::Cell;
use super::cspace::SQRT2;

/// The length of one step `a → b`: 1 straight, √2 diagonal (exactly), the Euclidean distance for
/// any longer step, 0 for no step.
#[must_use]
pub fn step_length(a: Cell, b: Cell) -> f64 {
    let dx = (i64::from(b.0) - i64::from(a.0)).unsigned_abs();
    let dy = (i64::from(b.1) - i64::from(a.1)).unsigned_abs();
    match (dx, dy) {
        (0, 0) => 0.0,
        (1, 0) | (0, 1) => 1.0,
        (1, 1) => SQRT2,
        _ => (dx as f64).hypot(dy as f64),
    }
}

/// The length of a route in cells: the sum of its [`step_length`]s (0 for fewer than two cells).
#[must_use]
pub fn route_length(route: &[Cell]) -> f64 {
    route.windows(2).map(|w| step_length(w[0], w[1])).sum()
}

/// The straight-line (Euclidean) distance between two cells, in cells: the start–target distance
/// `ξ0` / `D0` of the paper.
#[must_use]
pub fn distance(a: Cell, b: Cell) -> f64 {
    let dx = (i64::from(b.0) - i64::from(a.0)) as f64;
    let dy = (i64::from(b.1) - i64::from(a.1)) as f64;
    dx.hypot(dy)
}

/// The cell that holds the point `(x_cm, y_cm)` of the map frame (origin at the top-left corner
/// of cell (0, 0)) on a grid of `cell_cm` cells. Points far off the map saturate at the `i32`
/// range; a non-finite coordinate gives 0 on that axis (`as` casts never panic).
#[must_use]
pub fn cell_of_cm(x_cm: f64, y_cm: f64, cell_cm: f64) -> Cell {
    ((x_cm / cell_cm).floor() as i32, (y_cm / cell_cm).floor() as i32)
}

/// The centre of cell `c` in cm, in the map frame, on a grid of `cell_cm` cells.
#[must_use]
pub fn cell_centre_cm(c: Cell, cell_cm: f64) -> (f64, f64) {
    ((f64::from(c.0) + 0.5) * cell_cm, (f64::from(c.1) + 0.5) * cell_cm)
}

/// The point of cell `c`'s square (cells of `cell_cm`, map frame) nearest to `(x_cm, y_cm)`:
/// the point itself when it lies in the cell.
#[must_use]
pub fn nearest_point_of_cell_cm(x_cm: f64, y_cm: f64, c: Cell, cell_cm: f64) -> (f64, f64) {
    let (x0, y0) = (f64::from(c.0) * cell_cm, f64::from(c.1) * cell_cm);
    (x_cm.clamp(x0, x0 + cell_cm), y_cm.clamp(y0, y0 + cell_cm))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_routes_and_distances() {
        assert_eq!(step_length((3, 3), (3, 3)), 0.0);
        assert_eq!(step_length((3, 3), (4, 2)), SQRT2);
        assert_eq!(step_length((0, 0), (3, 4)), 5.0);
        assert_eq!(route_length(&[(0, 0), (1, 1), (1, 2), (4, 6)]), SQRT2 + 1.0 + 5.0);
        assert_eq!(route_length(&[(7, 7)]), 0.0);
        assert_eq!(distance((2, 2), (5, 6)), 5.0);
        assert_eq!(distance((i32::MIN, 0), (i32::MAX, 0)), 2f64.powi(32) - 1.0);
    }

    #[test]
    fn cm_and_cells_round_trip() {
        for c in [(0, 0), (7, 3), (49, 49)] {
            let (x, y) = cell_centre_cm(c, 4.0);
            assert_eq!(cell_of_cm(x, y, 4.0), c);
        }
        assert_eq!(cell_of_cm(-0.1, 3.99, 4.0), (-1, 0));
        assert_eq!(cell_of_cm(f64::NAN, 1e300, 4.0), (0, i32::MAX));
    }
}
