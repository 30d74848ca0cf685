//! The paper's fuzzy path cost (§4.2, Tables 1–2) and the route measures it takes as inputs.
//!
//! A route is a sequence of grid cells `(x, y)` (x = column, y = row); consecutive cells are
//! normally 8-neighbours (straight step 1, diagonal step √2), though any step is measured by its
//! Euclidean length and heading.
//!
//! The FIS is scale-free: both inputs and the output are expressed in units of
//! `D0 = max(‖target − start‖, 1)`, the straight-line distance of the task, so the same system
//! serves a 50×50 map and a 1000×1000 one:
//! - input 0, Effort `e = effort / D0` over `[0, 0.6]`: NE, NEE, BE, BEE, VBE;
//! - input 1, Distance `d = length / D0` over `[1, 3]`: VSD, SD, D, BD, VBD;
//! - output Weight `w` over `[0, 0.5]`: MW, SW, W, BW, VBW, multiplied back by `D0`.
//!
//! The route cost is `length + w · D0` ([`CostParts::cost`]). The design choices are explained in
//! `docs/FUZZY.md`.

use std::f64::consts::SQRT_2;

use serde::{Deserialize, Serialize};

use super::{Fis, FuzzyError, Mf, Rule, Term, Variable, reshape};

/// Tuning factor used by the paper's Fig. 10 and by [`PathCost::default`].
pub const DEFAULT_K: f64 = 0.75;
/// Straight run (in cells) after which a turn costs twice as much as after a run of length 0.
pub const RUN_SATURATION: f64 = 10.0;
/// Universe of the normalised Effort input (`effort / D0`).
pub const EFFORT_RANGE: (f64, f64) = (0.0, 0.6);
/// Universe of the normalised Distance input (`length / D0`).
pub const DISTANCE_RANGE: (f64, f64) = (1.0, 3.0);
/// Universe of the normalised Weight output (multiplied by `D0` to get a cost).
pub const WEIGHT_RANGE: (f64, f64) = (0.0, 0.5);
/// Effort term names, low to high (Table 1).
pub const EFFORT_TERMS: [&str; 5] = ["NE", "NEE", "BE", "BEE", "VBE"];
/// Distance term names, low to high (Table 1).
pub const DISTANCE_TERMS: [&str; 5] = ["VSD", "SD", "D", "BD", "VBD"];
/// Weight term names, low to high (Table 1).
pub const WEIGHT_TERMS: [&str; 5] = ["MW", "SW", "W", "BW", "VBW"];

/// Table 2 as output-term indices: `PAPER_RULES[effort][distance]` (0 = MW … 4 = VBW).
pub const PAPER_RULES: [[usize; 5]; 5] = [
    // VSD SD D BD VBD
    [0, 0, 1, 1, 0], // NE : MW MW SW SW MW
    [0, 1, 2, 1, 0], // NEE: MW SW W SW MW
    [1, 2, 2, 2, 1], // BE : SW W W W SW
    [3, 3, 2, 3, 4], // BEE: BW BW W BW VBW
    [4, 4, 3, 4, 4], // VBE: VBW VBW BW VBW VBW
];

/// Peaks of the Effort terms NE … VBE (evenly spaced over [`EFFORT_RANGE`]).
pub const EFFORT_PEAKS: [f64; 5] = [0.0, 0.15, 0.3, 0.45, 0.6];
/// Peaks of the Distance terms VSD … VBD (evenly spaced over [`DISTANCE_RANGE`]).
pub const DISTANCE_PEAKS: [f64; 5] = [1.0, 1.5, 2.0, 2.5, 3.0];
/// Peaks of the Weight terms MW … VBW (evenly spaced over [`WEIGHT_RANGE`]).
pub const WEIGHT_PEAKS: [f64; 5] = [0.0, 0.125, 0.25, 0.375, 0.5];

/// Triangles peaking at `peaks`, each with its feet at the neighbouring peaks; the two end ones
/// are half-triangles (shoulders with a vertical edge at the range end), so the degrees of every
/// point of the range sum to 1.
fn five_terms(peaks: [f64; 5], names: [&str; 5]) -> Vec<Term> {
    (0..5)
        .map(|i: usize| {
            let a = peaks[i.saturating_sub(1)];
            let c = peaks[(i + 1).min(4)];
            Term::new(names[i], Mf::Triangle { a, b: peaks[i], c })
        })
        .collect()
}

/// The paper's untuned path-cost FIS: inputs `[Effort, Distance]`, output Weight, Table 2 rules.
///
/// # Panics
/// Never: the constants are checked by the unit tests.
#[must_use]
pub fn paper_fis() -> Fis {
    let effort = Variable::new("Effort", EFFORT_RANGE, five_terms(EFFORT_PEAKS, EFFORT_TERMS));
    let distance = Variable::new("Distance", DISTANCE_RANGE, five_terms(DISTANCE_PEAKS, DISTANCE_TERMS));
    let weight = Variable::new("Weight", WEIGHT_RANGE, five_terms(WEIGHT_PEAKS, WEIGHT_TERMS));
    let rules = PAPER_RULES
        .iter()
        .enumerate()
        .flat_map(|(e, row)| row.iter().enumerate().map(move |(d, &w)| Rule::new(vec![e, d], w)))
        .collect();
    Fis::new(vec![effort, distance], weight, rules).expect("the paper FIS constants are valid")
}

/// Length and heading (degrees, `[0, 360)`) of one step; exact for 8-neighbour steps.
#[inline]
fn step(from: (i32, i32), to: (i32, i32)) -> Option<(f64, f64)> {
    let dx = i64::from(to.0) - i64::from(from.0);
    let dy = i64::from(to.1) - i64::from(from.1);
    let unit = match (dx, dy) {
        (0, 0) => return None,
        (1, 0) => (1.0, 0.0),
        (1, 1) => (SQRT_2, 45.0),
        (0, 1) => (1.0, 90.0),
        (-1, 1) => (SQRT_2, 135.0),
        (-1, 0) => (1.0, 180.0),
        (-1, -1) => (SQRT_2, 225.0),
        (0, -1) => (1.0, 270.0),
        (1, -1) => (SQRT_2, 315.0),
        _ => {
            let (x, y) = (dx as f64, dy as f64);
            (x.hypot(y), y.atan2(x).to_degrees().rem_euclid(360.0))
        }
    };
    Some(unit)
}

/// Euclidean length of a route (1 straight, √2 diagonal; 0 for fewer than two cells): the one
/// definition, [`crate::map::route_length`].
pub use crate::map::route_length;

/// Effort of one turn of `turn_deg` degrees made after a straight run of `run` cells:
/// `(|turn| / 45°) · (1 + min(run, S) / S)` with `S =` [`RUN_SATURATION`].
#[inline]
#[must_use]
pub fn turn_effort(turn_deg: f64, run: f64) -> f64 {
    let run = if run.is_nan() { 0.0 } else { run.clamp(0.0, RUN_SATURATION) };
    (turn_deg.abs() / 45.0) * (1.0 + run / RUN_SATURATION)
}

/// Turning effort of a route: the sum of [`turn_effort`] over its turns.
///
/// A turn is a change of heading between consecutive steps; `run` is the Euclidean length of the
/// straight stretch that ends at the turn. A straight or purely diagonal route has effort 0; a
/// 45° turn after a long run costs 2, a 90° turn between single steps costs 2.2. Repeated cells
/// (zero steps) are ignored.
#[must_use]
pub fn effort(route: &[(i32, i32)]) -> f64 {
    let mut total = 0.0;
    let mut heading: Option<f64> = None;
    let mut run = 0.0;
    for w in route.windows(2) {
        let Some((len, h)) = step(w[0], w[1]) else {
            continue;
        };
        if let Some(prev) = heading {
            let d = (h - prev).abs().rem_euclid(360.0);
            let turn = d.min(360.0 - d);
            if turn > 1e-9 {
                total += turn_effort(turn, run);
                run = 0.0;
            }
        }
        run += len;
        heading = Some(h);
    }
    total
}

/// Euclidean distance between two cells: the one definition, [`crate::map::distance`].
pub use crate::map::distance as straight_line;

/// The parts of one route's cost.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CostParts {
    /// Euclidean route length in cells.
    pub length: f64,
    /// Turning effort ([`effort`]), not normalised.
    pub effort: f64,
    /// FIS weight in cells (the FIS output multiplied by `D0`).
    pub fuzzy_weight: f64,
    /// The clearance term in cells (not in the paper): `Params::clearance` × the route's
    /// [`crate::map::ClearanceLayer::route_penalty`]; 0 without it (and in older files).
    #[serde(default)]
    pub clearance: f64,
    /// `length + fuzzy_weight + clearance`.
    pub cost: f64,
}

impl CostParts {
    /// The cost with the clearance term (not in the paper): `cost + weight · penalty`, where
    /// `penalty` is the route's [`crate::map::ClearanceLayer::route_penalty`] in cells and `weight`
    /// is `Params::clearance`. Weight 0 returns the parts unchanged, bit for bit.
    #[must_use]
    pub fn with_clearance(self, weight: f64, penalty: f64) -> CostParts {
        if weight == 0.0 {
            return self;
        }
        let added = weight * penalty;
        CostParts { clearance: self.clearance + added, cost: self.cost + added, ..self }
    }
}

/// The paper's route cost: `length + D0 · FIS(effort / D0, length / D0)`, with an STA-tuned FIS.
#[derive(Clone, Debug, PartialEq)]
pub struct PathCost {
    base: Fis,
    tuned: Fis,
    k: f64,
}

impl Default for PathCost {
    /// [`PathCost::paper`] with `k =` [`DEFAULT_K`].
    fn default() -> PathCost {
        PathCost::paper(DEFAULT_K)
    }
}

impl PathCost {
    /// The paper's FIS ([`paper_fis`]) tuned with factor `k` (clamped to `[0, 1]`, NaN → 0.5).
    #[must_use]
    pub fn paper(k: f64) -> PathCost {
        PathCost::from_valid(paper_fis(), k)
    }

    /// A cost from any two-input FIS whose inputs are `[effort / D0, length / D0]` and whose output
    /// is a weight in units of `D0`; it is tuned with `k` like [`PathCost::paper`].
    ///
    /// # Errors
    /// [`FuzzyError::NotPathCost`] if `base` does not have exactly two inputs.
    pub fn new(base: Fis, k: f64) -> Result<PathCost, FuzzyError> {
        if base.inputs().len() != 2 {
            return Err(FuzzyError::NotPathCost { found: base.inputs().len() });
        }
        Ok(PathCost::from_valid(base, k))
    }

    fn from_valid(base: Fis, k: f64) -> PathCost {
        let k = super::sta::clamp_k(k);
        let tuned = reshape(&base, k);
        PathCost { base, tuned, k }
    }

    /// The tuning factor in use (after clamping).
    #[must_use]
    pub fn k(&self) -> f64 {
        self.k
    }

    /// The tuned FIS used for evaluation.
    #[must_use]
    pub fn fis(&self) -> &Fis {
        &self.tuned
    }

    /// The FIS before tuning.
    #[must_use]
    pub fn base_fis(&self) -> &Fis {
        &self.base
    }

    /// Cost of `route` for a task whose start–target straight-line distance is `d0`.
    ///
    /// `d0` below 1 (or NaN) is taken as 1.
    #[must_use]
    pub fn evaluate(&self, route: &[(i32, i32)], d0: f64) -> CostParts {
        self.evaluate_parts(route_length(route), effort(route), d0)
    }

    /// Cost from a route's already computed `length` and `effort`; `d0` as in
    /// [`PathCost::evaluate`].
    #[must_use]
    pub fn evaluate_parts(&self, length: f64, effort: f64, d0: f64) -> CostParts {
        let scale = if d0.is_nan() { 1.0 } else { d0.max(1.0) };
        let w = self.tuned.evaluate(&[effort / scale, length / scale]);
        let fuzzy_weight = w * scale;
        CostParts { length, effort, fuzzy_weight, clearance: 0.0, cost: length + fuzzy_weight }
    }
}

impl PathCost {
    /// A lower bound on [`PathCost::evaluate_parts`]`(length, effort, d0).cost` over every
    /// `length` in `lengths = (lo, hi)` and `effort` in `efforts = (lo, hi)`: the least length
    /// plus `D0 ·` the least weight the FIS can give over the box ([`Fis::output_bounds`]), less
    /// a margin for rounding. Exact for a point box up to that margin.
    #[must_use]
    pub fn cost_lower_bound(&self, lengths: (f64, f64), efforts: (f64, f64), d0: f64) -> f64 {
        let scale = if d0.is_nan() { 1.0 } else { d0.max(1.0) };
        let ranges = [(efforts.0 / scale, efforts.1 / scale), (lengths.0 / scale, lengths.1 / scale)];
        let (w, _) = self.tuned.output_bounds(&ranges).expect("a path-cost FIS has two inputs");
        lengths.0 + w * scale - ROUNDING_MARGIN * scale
    }

    /// The lengths and efforts beyond which the FIS's inputs are clamped (`D0 ×` the upper ends
    /// of the Distance and Effort universes): past them the weight no longer changes.
    #[must_use]
    pub fn saturation(&self, d0: f64) -> (f64, f64) {
        let scale = if d0.is_nan() { 1.0 } else { d0.max(1.0) };
        let inputs = self.tuned.inputs();
        (inputs[1].range.1 * scale, inputs[0].range.1 * scale)
    }
}

/// What [`PathCost::cost_lower_bound`] subtracts (in units of `D0`) for the rounding of the
/// centroid's sums, which it computes in another order than the evaluation.
pub const ROUNDING_MARGIN: f64 = 1e-10;

#[cfg(test)]
mod tests {
    use super::*;

    fn diagonal(from: i32, to: i32) -> Vec<(i32, i32)> {
        (from..=to).map(|i| (i, i)).collect()
    }

    /// Right, up, right, up, … from (a, a) to (b, b).
    fn staircase(a: i32, b: i32) -> Vec<(i32, i32)> {
        let mut r = vec![(a, a)];
        let (mut x, mut y) = (a, a);
        while x < b || y < b {
            if x - a <= y - a {
                x += 1;
            } else {
                y += 1;
            }
            r.push((x, y));
        }
        r
    }

    #[test]
    fn table2_term_by_term() {
        let f = paper_fis();
        let table = [
            ["MW", "MW", "SW", "SW", "MW"],
            ["MW", "SW", "W", "SW", "MW"],
            ["SW", "W", "W", "W", "SW"],
            ["BW", "BW", "W", "BW", "VBW"],
            ["VBW", "VBW", "BW", "VBW", "VBW"],
        ];
        assert_eq!(f.rules().len(), 25);
        let names = |v: &Variable| v.terms.iter().map(|t| t.name.clone()).collect::<Vec<_>>();
        assert_eq!(names(&f.inputs()[0]), EFFORT_TERMS);
        assert_eq!(names(&f.inputs()[1]), DISTANCE_TERMS);
        assert_eq!(names(f.output()), WEIGHT_TERMS);
        for (e, row) in table.iter().enumerate() {
            for (d, want) in row.iter().enumerate() {
                let matching: Vec<_> = f.rules().iter().filter(|r| r.antecedents == [e, d]).collect();
                assert_eq!(matching.len(), 1);
                let got = &f.output().terms[matching[0].consequent].name;
                assert_eq!(got, want, "{} & {}", EFFORT_TERMS[e], DISTANCE_TERMS[d]);
            }
        }
    }

    #[test]
    fn mf_parameters() {
        let f = paper_fis();
        assert_eq!(f.inputs()[0].terms[0].mf, Mf::Triangle { a: 0.0, b: 0.0, c: 0.15 });
        assert_eq!(f.inputs()[0].terms[4].mf, Mf::Triangle { a: 0.45, b: 0.6, c: 0.6 });
        assert_eq!(f.inputs()[1].terms[2].mf, Mf::Triangle { a: 1.5, b: 2.0, c: 2.5 });
        assert_eq!(f.output().terms[1].mf, Mf::Triangle { a: 0.0, b: 0.125, c: 0.25 });
    }

    #[test]
    fn lengths() {
        assert_eq!(route_length(&[]), 0.0);
        assert_eq!(route_length(&[(3, 3)]), 0.0);
        assert!((route_length(&diagonal(2, 48)) - 46.0 * SQRT_2).abs() < 1e-9);
        assert_eq!(route_length(&staircase(2, 48)), 92.0);
        assert_eq!(route_length(&[(0, 0), (3, 4)]), 5.0);
    }

    #[test]
    fn effort_of_straight_and_diagonal_is_zero() {
        assert_eq!(effort(&diagonal(2, 48)), 0.0);
        let straight: Vec<_> = (0..30).map(|x| (x, 7)).collect();
        assert_eq!(effort(&straight), 0.0);
        let back_diag: Vec<_> = (0..30).map(|i| (30 - i, i)).collect();
        assert_eq!(effort(&back_diag), 0.0);
        assert_eq!(effort(&[(0, 0), (0, 0), (1, 0), (1, 0), (2, 0)]), 0.0);
    }

    #[test]
    fn effort_values() {
        // One 90° turn after a run of 3: 2 · (1 + 0.3).
        let l = [(0, 0), (1, 0), (2, 0), (3, 0), (3, 1), (3, 2)];
        assert!((effort(&l) - 2.6).abs() < 1e-12);
        // 45° turn after a run of 20 saturates: 1 · 2.
        let mut r: Vec<_> = (0..=20).map(|x| (x, 0)).collect();
        r.push((21, 1));
        assert!((effort(&r) - 2.0).abs() < 1e-12);
        // U-turn between single steps: 4 · 1.1.
        assert!((effort(&[(0, 0), (1, 0), (0, 0)]) - 4.4).abs() < 1e-12);
        // Staircase: 91 right-angle turns after runs of 1.
        assert!((effort(&staircase(2, 48)) - 91.0 * 2.2).abs() < 1e-9);
    }

    #[test]
    fn fig8_equal_length_more_turning_costs_more() {
        // Path A: one L-turn; path B: a staircase; same endpoints, both length 20.
        let mut a: Vec<_> = (0..=10).map(|x| (x, 0)).collect();
        a.extend((1..=10).map(|y| (10, y)));
        let b = staircase(0, 10);
        assert_eq!(route_length(&a), route_length(&b));
        assert!(effort(&b) > effort(&a));
        let pc = PathCost::default();
        let d0 = straight_line((0, 0), (10, 10));
        let (ca, cb) = (pc.evaluate(&a, d0), pc.evaluate(&b, d0));
        assert!(cb.cost > ca.cost, "{ca:?} vs {cb:?}");
        assert!(cb.fuzzy_weight > ca.fuzzy_weight);
        // Also with the untuned system.
        let base = PathCost::paper(0.5);
        assert!(base.evaluate(&b, d0).cost > base.evaluate(&a, d0).cost);
    }

    #[test]
    fn free_space_diagonal_vs_staircase() {
        let pc = PathCost::default();
        let d0 = straight_line((2, 2), (48, 48));
        let diag = pc.evaluate(&diagonal(2, 48), d0);
        let stairs = pc.evaluate(&staircase(2, 48), d0);
        // Only NE ∧ VSD → MW fires: the centroid of the MW half-triangle, 0.125 / 3, times D0.
        assert!((diag.fuzzy_weight - d0 * 0.125 / 3.0).abs() < 1e-3 * d0);
        assert!(stairs.cost > diag.cost + 40.0);
        assert_eq!(diag.cost, diag.length + diag.fuzzy_weight);
    }

    #[test]
    fn parts_and_defaults() {
        let pc = PathCost::default();
        assert_eq!(pc.k(), DEFAULT_K);
        assert_ne!(pc.fis(), pc.base_fis());
        assert_eq!(PathCost::paper(3.0).k(), 1.0);
        let route = staircase(0, 5);
        assert_eq!(pc.evaluate(&route, 7.0), pc.evaluate_parts(route_length(&route), effort(&route), 7.0));
        // Tiny or NaN d0 is taken as 1.
        assert_eq!(pc.evaluate_parts(1.0, 0.0, 0.0), pc.evaluate_parts(1.0, 0.0, 1.0));
        assert_eq!(pc.evaluate_parts(1.0, 0.0, f64::NAN), pc.evaluate_parts(1.0, 0.0, 1.0));
        let one = PathCost::new(paper_fis(), 0.5).unwrap();
        assert_eq!(one.fis(), one.base_fis());
    }

    /// Largest decrease of `f` along a monotone sweep (0 if `f` never decreases).
    fn worst_dip(values: impl Iterator<Item = f64>) -> f64 {
        let mut best = f64::NEG_INFINITY;
        let mut dip: f64 = 0.0;
        for v in values {
            dip = dip.max(best - v);
            best = best.max(v);
        }
        dip
    }

    #[test]
    fn near_monotone_in_length_and_effort() {
        // Documented in docs/FUZZY.md: Table 2 is not monotone, so small dips exist.
        let n = 120;
        let es = |i: usize| 0.6 * i as f64 / n as f64;
        let ds = |j: usize| 1.0 + 2.0 * j as f64 / n as f64;
        for (k, max_len_dip) in [(0.5, 1e-3), (0.75, 0.01)] {
            let f = reshape(&paper_fis(), k);
            for i in 0..=n {
                let dip = worst_dip((0..=n).map(|j| ds(j) + f.evaluate(&[es(i), ds(j)])));
                assert!(dip <= max_len_dip, "k {k}: cost dip {dip} along length");
            }
            for j in 0..=n {
                let dip = worst_dip((0..=n).map(|i| f.evaluate(&[es(i), ds(j)])));
                assert!(dip <= 0.015, "k {k}: weight dip {dip} along effort");
            }
        }
    }
}
