//! Sampling of membership functions and output surfaces, for plots (the paper's Figs. 5–7, 9, 10).

use serde::{Deserialize, Serialize};

use super::{Fis, Variable};

/// `n` evenly spaced values from `lo` to `hi` inclusive (`n` below 2 is taken as 2).
fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let n = n.max(2);
    let step = (hi - lo) / (n - 1) as f64;
    (0..n).map(|i| if i + 1 == n { hi } else { lo + step * i as f64 }).collect()
}

/// Every term's curve over the variable's range: `(term name, [[x, degree], …])`.
///
/// Each curve has `n` evenly spaced samples (at least 2) plus the term's own points that fall
/// inside the range, in increasing x, so corners and shoulders are drawn exactly.
#[must_use]
pub fn sample_variable(var: &Variable, n: usize) -> Vec<(String, Vec<[f64; 2]>)> {
    let (lo, hi) = var.range;
    let grid = linspace(lo, hi, n);
    var.terms
        .iter()
        .map(|term| {
            let mut xs = grid.clone();
            xs.extend(term.mf.points().into_iter().filter(|p| *p >= lo && *p <= hi));
            xs.sort_by(f64::total_cmp);
            xs.dedup();
            let curve = xs.into_iter().map(|x| [x, term.mf.degree(x)]).collect();
            (term.name.clone(), curve)
        })
        .collect()
}

/// A sampled output surface `z = f(x, y)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Surface {
    /// Sample positions along input 0.
    pub xs: Vec<f64>,
    /// Sample positions along input 1.
    pub ys: Vec<f64>,
    /// Outputs, row-major: `z[iy * xs.len() + ix] = f(xs[ix], ys[iy])`.
    pub z: Vec<f64>,
}

impl Surface {
    /// The output at grid position `(ix, iy)`, if inside the grid.
    #[must_use]
    pub fn at(&self, ix: usize, iy: usize) -> Option<f64> {
        if ix < self.xs.len() && iy < self.ys.len() { self.z.get(iy * self.xs.len() + ix).copied() } else { None }
    }

    /// Smallest and largest output value (`None` for an empty surface).
    #[must_use]
    pub fn z_range(&self) -> Option<(f64, f64)> {
        self.z.iter().fold(None, |acc, &v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
    }
}

/// The FIS output over a grid of input 0 (`nx` samples, x axis) × input 1 (`ny` samples, y axis),
/// each spanning its whole range; `nx`, `ny` below 2 are taken as 2.
///
/// Meant for two-input systems. With one input the surface has a single row (`ys == [0.0]`);
/// inputs beyond the second are held at their range midpoints.
#[must_use]
pub fn surface(fis: &Fis, nx: usize, ny: usize) -> Surface {
    let inputs = fis.inputs();
    let mut point: Vec<f64> = inputs.iter().map(Variable::midpoint).collect();
    let xs = linspace(inputs[0].range.0, inputs[0].range.1, nx);
    let ys = match inputs.get(1) {
        Some(v) => linspace(v.range.0, v.range.1, ny),
        None => vec![0.0],
    };
    let mut z = Vec::with_capacity(xs.len() * ys.len());
    for &y in &ys {
        if let Some(p) = point.get_mut(1) {
            *p = y;
        }
        for &x in &xs {
            point[0] = x;
            z.push(fis.evaluate(&point));
        }
    }
    Surface { xs, ys, z }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fuzzy::cost::paper_fis;

    #[test]
    fn variable_curves() {
        let f = paper_fis();
        let curves = sample_variable(&f.inputs()[0], 5);
        assert_eq!(curves.len(), 5);
        assert_eq!(curves[0].0, "NE");
        assert_eq!(curves[0].1.first(), Some(&[0.0, 1.0]));
        assert!(curves[4].1.iter().any(|p| p == &[0.6, 1.0]));
        for (_, c) in &curves {
            assert!(c.windows(2).all(|w| w[0][0] < w[1][0]));
        }
    }

    #[test]
    fn paper_surface() {
        let f = paper_fis();
        let s = surface(&f, 13, 9);
        assert_eq!((s.xs.len(), s.ys.len(), s.z.len()), (13, 9, 117));
        assert_eq!(s.at(3, 2), Some(f.evaluate(&[s.xs[3], s.ys[2]])));
        assert_eq!(s.at(13, 0), None);
        let (lo, hi) = s.z_range().unwrap();
        assert!(lo >= 0.0 && hi <= 0.5 && lo < hi);
    }
}
