//! Piecewise-linear membership functions.
//!
//! A membership function (MF) maps a crisp value to a degree in `[0, 1]`. Two shapes are enough for
//! the paper's system: triangles and trapezoids. Coincident points are allowed and mean a vertical
//! edge, so a trapezoid with `a == b` is a left shoulder (degree 1 already at `x = a`) and a
//! triangle with `b == c` is a right half-triangle (degree 1 at `x = c`).

use serde::{Deserialize, Serialize};

use super::FuzzyError;

/// A triangular or trapezoidal membership function.
///
/// The points must be finite and ordered (`a <= b <= c` or `a <= b <= c <= d`);
/// [`Mf::validate`] checks this and [`crate::fuzzy::Fis::new`] calls it for every term.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Mf {
    /// Zero outside `[a, c]`, rising linearly on `[a, b]` to 1 at `b`, falling linearly on `[b, c]`.
    Triangle {
        /// Left foot.
        a: f64,
        /// Peak.
        b: f64,
        /// Right foot.
        c: f64,
    },
    /// Zero outside `[a, d]`, rising on `[a, b]`, 1 on `[b, c]`, falling on `[c, d]`.
    Trapezoid {
        /// Left foot.
        a: f64,
        /// Left end of the plateau.
        b: f64,
        /// Right end of the plateau.
        c: f64,
        /// Right foot.
        d: f64,
    },
}

/// Degree of the rising edge `[a, b]` at `x` (caller guarantees `a <= x < b`).
#[inline]
fn rise(x: f64, a: f64, b: f64) -> f64 {
    (x - a) / (b - a)
}

/// Degree of the falling edge `[c, d]` at `x` (caller guarantees `c < x <= d`).
#[inline]
fn fall(x: f64, c: f64, d: f64) -> f64 {
    (d - x) / (d - c)
}

impl Mf {
    /// A validated triangle.
    ///
    /// # Errors
    /// [`FuzzyError::InvalidMf`] if a point is not finite or `a <= b <= c` does not hold.
    pub fn triangle(a: f64, b: f64, c: f64) -> Result<Mf, FuzzyError> {
        let mf = Mf::Triangle { a, b, c };
        mf.validate()?;
        Ok(mf)
    }

    /// A validated trapezoid.
    ///
    /// # Errors
    /// [`FuzzyError::InvalidMf`] if a point is not finite or `a <= b <= c <= d` does not hold.
    pub fn trapezoid(a: f64, b: f64, c: f64, d: f64) -> Result<Mf, FuzzyError> {
        let mf = Mf::Trapezoid { a, b, c, d };
        mf.validate()?;
        Ok(mf)
    }

    /// Checks that every point is finite and that the points are in non-decreasing order.
    ///
    /// # Errors
    /// [`FuzzyError::InvalidMf`] naming the function and the problem.
    pub fn validate(&self) -> Result<(), FuzzyError> {
        let pts = self.points();
        let bad = |reason| FuzzyError::InvalidMf { mf: format!("{self:?}"), reason };
        if pts.iter().any(|p| !p.is_finite()) {
            return Err(bad("every point must be finite"));
        }
        if pts.windows(2).any(|w| w[0] > w[1]) {
            return Err(bad("points must be in non-decreasing order"));
        }
        Ok(())
    }

    /// Membership degree of `x`, always in `[0, 1]`.
    ///
    /// A NaN `x` has degree 0. At a vertical edge (coincident points) the degree is 1 on the
    /// plateau side, e.g. `Trapezoid { a: 0, b: 0, c: 1, d: 2 }.degree(0.0) == 1.0`.
    #[inline]
    #[must_use]
    pub fn degree(&self, x: f64) -> f64 {
        let v = match *self {
            Mf::Triangle { a, b, c } => {
                if !(x >= a && x <= c) {
                    0.0
                } else if x == b {
                    1.0
                } else if x < b {
                    rise(x, a, b)
                } else {
                    fall(x, b, c)
                }
            }
            Mf::Trapezoid { a, b, c, d } => {
                if !(x >= a && x <= d) {
                    0.0
                } else if x >= b && x <= c {
                    1.0
                } else if x < b {
                    rise(x, a, b)
                } else {
                    fall(x, c, d)
                }
            }
        };
        // Guards against overflow (inf / inf) with absurdly large parameters.
        if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) }
    }

    /// The least and the greatest degree over the interval `[x0, x1]` (`x0 <= x1`).
    ///
    /// Both shapes are unimodal, so the least degree is at an end of the interval and the greatest
    /// is 1 when the interval meets the peak (or the plateau), else at an end. This is the exact
    /// range of [`Mf::degree`] over the interval, used to bound a system's output over a box of
    /// inputs ([`crate::fuzzy::Fis::output_bounds`]).
    #[must_use]
    pub fn degree_range(&self, x0: f64, x1: f64) -> (f64, f64) {
        let (d0, d1) = (self.degree(x0), self.degree(x1));
        let meets_peak = match *self {
            Mf::Triangle { b, .. } => x0 <= b && b <= x1,
            Mf::Trapezoid { b, c, .. } => x0 <= c && b <= x1,
        };
        (d0.min(d1), if meets_peak { 1.0 } else { d0.max(d1) })
    }

    /// The defining x-points, left to right: `[a, b, c]` or `[a, b, c, d]`.
    #[must_use]
    pub fn points(&self) -> Vec<f64> {
        match *self {
            Mf::Triangle { a, b, c } => vec![a, b, c],
            Mf::Trapezoid { a, b, c, d } => vec![a, b, c, d],
        }
    }

    /// A function of the same shape with its points replaced (used by STA).
    ///
    /// # Errors
    /// [`FuzzyError::PointCount`] if `points` has the wrong length,
    /// [`FuzzyError::InvalidMf`] if the new points are not finite and ordered.
    pub fn with_points(&self, points: &[f64]) -> Result<Mf, FuzzyError> {
        let mf = match (self, points) {
            (Mf::Triangle { .. }, &[a, b, c]) => Mf::Triangle { a, b, c },
            (Mf::Trapezoid { .. }, &[a, b, c, d]) => Mf::Trapezoid { a, b, c, d },
            _ => {
                return Err(FuzzyError::PointCount { expected: self.point_count(), found: points.len() });
            }
        };
        mf.validate()?;
        Ok(mf)
    }

    /// Number of defining points (3 for a triangle, 4 for a trapezoid).
    #[must_use]
    pub fn point_count(&self) -> usize {
        match self {
            Mf::Triangle { .. } => 3,
            Mf::Trapezoid { .. } => 4,
        }
    }

    /// The closed interval outside which the degree is 0: `(a, c)` or `(a, d)`.
    #[must_use]
    pub fn support(&self) -> (f64, f64) {
        match *self {
            Mf::Triangle { a, c, .. } => (a, c),
            Mf::Trapezoid { a, d, .. } => (a, d),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangle_values() {
        let t = Mf::triangle(0.0, 1.0, 3.0).unwrap();
        assert_eq!(t.degree(-1.0), 0.0);
        assert_eq!(t.degree(0.0), 0.0);
        assert_eq!(t.degree(0.5), 0.5);
        assert_eq!(t.degree(1.0), 1.0);
        assert_eq!(t.degree(2.0), 0.5);
        assert_eq!(t.degree(3.0), 0.0);
        assert_eq!(t.degree(4.0), 0.0);
        assert_eq!(t.degree(f64::NAN), 0.0);
    }

    #[test]
    fn shoulders() {
        let left = Mf::trapezoid(0.0, 0.0, 1.0, 2.0).unwrap();
        assert_eq!(left.degree(0.0), 1.0);
        assert_eq!(left.degree(-1e-9), 0.0);
        assert_eq!(left.degree(1.5), 0.5);
        let right = Mf::trapezoid(1.0, 2.0, 3.0, 3.0).unwrap();
        assert_eq!(right.degree(3.0), 1.0);
        assert_eq!(right.degree(3.0 + 1e-9), 0.0);
        assert_eq!(right.degree(1.5), 0.5);
        let half_left = Mf::triangle(0.0, 0.0, 0.15).unwrap();
        assert_eq!(half_left.degree(0.0), 1.0);
        assert!((half_left.degree(0.075) - 0.5).abs() < 1e-12);
        let half_right = Mf::triangle(0.45, 0.6, 0.6).unwrap();
        assert_eq!(half_right.degree(0.6), 1.0);
        let spike = Mf::triangle(1.0, 1.0, 1.0).unwrap();
        assert_eq!(spike.degree(1.0), 1.0);
        assert_eq!(spike.degree(1.0 + 1e-12), 0.0);
    }

    #[test]
    fn validation() {
        assert!(Mf::triangle(1.0, 0.0, 2.0).is_err());
        assert!(Mf::trapezoid(0.0, 1.0, 0.5, 2.0).is_err());
        assert!(Mf::triangle(0.0, f64::NAN, 2.0).is_err());
        assert!(Mf::triangle(0.0, 1.0, f64::INFINITY).is_err());
    }

    #[test]
    fn points_roundtrip() {
        let t = Mf::trapezoid(0.0, 1.0, 2.0, 3.0).unwrap();
        assert_eq!(t.points(), vec![0.0, 1.0, 2.0, 3.0]);
        assert_eq!(t.with_points(&t.points()).unwrap(), t);
        let moved = t.with_points(&[1.0, 2.0, 3.0, 4.0]).unwrap();
        assert_eq!(moved.support(), (1.0, 4.0));
        assert_eq!(t.with_points(&[1.0, 2.0]), Err(FuzzyError::PointCount { expected: 4, found: 2 }));
        assert!(t.with_points(&[3.0, 2.0, 1.0, 0.0]).is_err());
        assert_eq!(Mf::triangle(0.0, 1.0, 2.0).unwrap().support(), (0.0, 2.0));
    }
}
