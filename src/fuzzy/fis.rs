//! A general Mamdani fuzzy inference system (FIS).
//!
//! Inference, as in MATLAB's default Mamdani system:
//! - every crisp input is clamped to its variable's range (a NaN input is taken as the range
//!   minimum);
//! - AND of the antecedents = `min`;
//! - implication = `min` (the consequent MF is clipped at the rule's firing strength);
//! - aggregation over rules = `max`;
//! - defuzzification = centroid, integrated numerically with the trapezoid rule on a fixed grid of
//!   [`Fis::resolution`] samples spanning the output range (ends included).
//!
//! If no rule fires (every firing strength is 0), [`Fis::evaluate`] returns the midpoint of the
//! output range.
//!
//! The output grid and the degree of every output term at every grid point are computed once in
//! [`Fis::new`]; an evaluation allocates nothing (it works on small fixed-size stack arrays, which
//! is why a system is limited to [`MAX_INPUTS`] inputs and [`MAX_TERMS`] terms per variable).

use serde::{Deserialize, Serialize};

use super::{FuzzyError, Mf};

/// Default number of output samples used for centroid defuzzification.
pub const DEFAULT_RESOLUTION: usize = 201;
/// Smallest accepted defuzzification resolution.
pub const MIN_RESOLUTION: usize = 2;
/// Largest accepted defuzzification resolution.
pub const MAX_RESOLUTION: usize = 100_001;
/// Most input variables a [`Fis`] may have.
pub const MAX_INPUTS: usize = 8;
/// Most terms any one variable of a [`Fis`] may have.
pub const MAX_TERMS: usize = 16;

/// A linguistic term: a name and its membership function.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Term {
    /// Short label, e.g. `"NE"`.
    pub name: String,
    /// Membership function over the variable's universe.
    pub mf: Mf,
}

impl Term {
    /// A term named `name` with membership function `mf`.
    #[must_use]
    pub fn new(name: impl Into<String>, mf: Mf) -> Term {
        Term { name: name.into(), mf }
    }
}

/// A linguistic variable: a name, a universe of discourse and its terms.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Variable {
    /// Name, e.g. `"Effort"`.
    pub name: String,
    /// Universe of discourse `(min, max)`, `min < max`, both finite.
    pub range: (f64, f64),
    /// The terms; rules refer to them by index.
    pub terms: Vec<Term>,
}

impl Variable {
    /// A variable named `name` over `range` with `terms` (not validated here; [`Fis::new`] does).
    #[must_use]
    pub fn new(name: impl Into<String>, range: (f64, f64), terms: Vec<Term>) -> Variable {
        Variable { name: name.into(), range, terms }
    }

    /// Checks the range, that there is at least one and at most [`MAX_TERMS`] terms, and every MF.
    ///
    /// # Errors
    /// [`FuzzyError::EmptyRange`], [`FuzzyError::NoTerms`], [`FuzzyError::TooManyTerms`] or
    /// [`FuzzyError::InvalidTerm`].
    pub fn validate(&self) -> Result<(), FuzzyError> {
        let (lo, hi) = self.range;
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(FuzzyError::EmptyRange { variable: self.name.clone(), lo, hi });
        }
        if self.terms.is_empty() {
            return Err(FuzzyError::NoTerms { variable: self.name.clone() });
        }
        if self.terms.len() > MAX_TERMS {
            return Err(FuzzyError::TooManyTerms {
                variable: self.name.clone(),
                count: self.terms.len(),
                max: MAX_TERMS,
            });
        }
        for term in &self.terms {
            term.mf.validate().map_err(|e| FuzzyError::InvalidTerm {
                variable: self.name.clone(),
                term: term.name.clone(),
                source: Box::new(e),
            })?;
        }
        Ok(())
    }

    /// `x` clamped to the range; NaN maps to the range minimum.
    #[inline]
    #[must_use]
    pub fn clamp(&self, x: f64) -> f64 {
        let (lo, hi) = self.range;
        if x.is_nan() { lo } else { x.clamp(lo, hi) }
    }

    /// Index of the term called `name`, if any.
    #[must_use]
    pub fn term_index(&self, name: &str) -> Option<usize> {
        self.terms.iter().position(|t| t.name == name)
    }

    /// Midpoint of the range.
    #[must_use]
    pub fn midpoint(&self) -> f64 {
        0.5 * (self.range.0 + self.range.1)
    }
}

/// `IF input0 is T[a0] AND input1 is T[a1] ... THEN output is T[consequent]`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Rule {
    /// One term index per input variable, in input order.
    pub antecedents: Vec<usize>,
    /// Term index of the output variable.
    pub consequent: usize,
}

impl Rule {
    /// A rule from its antecedent term indices and consequent term index.
    #[must_use]
    pub fn new(antecedents: Vec<usize>, consequent: usize) -> Rule {
        Rule { antecedents, consequent }
    }
}

/// The serialised form of a [`Fis`] (no caches).
#[derive(Clone, Serialize, Deserialize)]
struct FisSpec {
    inputs: Vec<Variable>,
    output: Variable,
    rules: Vec<Rule>,
    #[serde(default = "default_resolution")]
    resolution: usize,
}

fn default_resolution() -> usize {
    DEFAULT_RESOLUTION
}

/// A validated Mamdani fuzzy inference system with precomputed defuzzification tables.
///
/// Build it with [`Fis::new`]; the fields are private so the caches always match the definition.
/// Serialises as `{ inputs, output, rules, resolution }`, and deserialising validates again.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "FisSpec", into = "FisSpec")]
pub struct Fis {
    inputs: Vec<Variable>,
    output: Variable,
    rules: Vec<Rule>,
    resolution: usize,
    /// Antecedent term indices of all rules, rule-major (`rules.len() * inputs.len()`).
    flat_antecedents: Vec<usize>,
    /// Consequent term index of every rule.
    consequents: Vec<usize>,
    /// Trapezoid-rule weight of every output sample.
    weights: Vec<f64>,
    /// Weight times abscissa of every output sample.
    weighted_x: Vec<f64>,
    /// Degree of every output term at every sample, sample-major (`resolution * terms`).
    samples: Vec<f64>,
    /// Per output term, the half-open sample index range where its degree is non-zero.
    spans: Vec<(usize, usize)>,
}

impl TryFrom<FisSpec> for Fis {
    type Error = FuzzyError;
    fn try_from(s: FisSpec) -> Result<Fis, FuzzyError> {
        Fis::with_resolution(s.inputs, s.output, s.rules, s.resolution)
    }
}

impl From<Fis> for FisSpec {
    fn from(f: Fis) -> FisSpec {
        FisSpec { inputs: f.inputs, output: f.output, rules: f.rules, resolution: f.resolution }
    }
}

impl Fis {
    /// A validated system with the [`DEFAULT_RESOLUTION`].
    ///
    /// # Errors
    /// See [`Fis::with_resolution`].
    pub fn new(inputs: Vec<Variable>, output: Variable, rules: Vec<Rule>) -> Result<Fis, FuzzyError> {
        Fis::with_resolution(inputs, output, rules, DEFAULT_RESOLUTION)
    }

    /// A validated system whose centroid uses `resolution` output samples.
    ///
    /// # Errors
    /// - [`FuzzyError::NoInputs`] / [`FuzzyError::TooManyInputs`] for 0 or more than [`MAX_INPUTS`]
    ///   inputs;
    /// - any error of [`Variable::validate`] for an input or the output;
    /// - [`FuzzyError::NoRules`] for an empty rule base;
    /// - [`FuzzyError::AntecedentCount`] if a rule does not have one antecedent per input;
    /// - [`FuzzyError::UnknownTerm`] / [`FuzzyError::UnknownConsequent`] if a rule refers to a term
    ///   that does not exist;
    /// - [`FuzzyError::BadResolution`] if `resolution` is outside
    ///   [`MIN_RESOLUTION`]`..=`[`MAX_RESOLUTION`].
    pub fn with_resolution(
        inputs: Vec<Variable>,
        output: Variable,
        rules: Vec<Rule>,
        resolution: usize,
    ) -> Result<Fis, FuzzyError> {
        if inputs.is_empty() {
            return Err(FuzzyError::NoInputs);
        }
        if inputs.len() > MAX_INPUTS {
            return Err(FuzzyError::TooManyInputs { count: inputs.len(), max: MAX_INPUTS });
        }
        for v in &inputs {
            v.validate()?;
        }
        output.validate()?;
        if rules.is_empty() {
            return Err(FuzzyError::NoRules);
        }
        for (r, rule) in rules.iter().enumerate() {
            if rule.antecedents.len() != inputs.len() {
                return Err(FuzzyError::AntecedentCount {
                    rule: r,
                    expected: inputs.len(),
                    found: rule.antecedents.len(),
                });
            }
            for (&t, var) in rule.antecedents.iter().zip(&inputs) {
                if t >= var.terms.len() {
                    return Err(FuzzyError::UnknownTerm {
                        rule: r,
                        variable: var.name.clone(),
                        term: t,
                        count: var.terms.len(),
                    });
                }
            }
            if rule.consequent >= output.terms.len() {
                return Err(FuzzyError::UnknownConsequent {
                    rule: r,
                    variable: output.name.clone(),
                    term: rule.consequent,
                    count: output.terms.len(),
                });
            }
        }
        if !(MIN_RESOLUTION..=MAX_RESOLUTION).contains(&resolution) {
            return Err(FuzzyError::BadResolution { resolution, min: MIN_RESOLUTION, max: MAX_RESOLUTION });
        }
        Ok(Fis::build(inputs, output, rules, resolution))
    }

    /// Builds the caches of an already validated definition.
    fn build(inputs: Vec<Variable>, output: Variable, rules: Vec<Rule>, resolution: usize) -> Fis {
        let (lo, hi) = output.range;
        let n = resolution;
        let step = (hi - lo) / (n - 1) as f64;
        let grid: Vec<f64> = (0..n).map(|i| if i + 1 == n { hi } else { lo + step * i as f64 }).collect();
        let weights: Vec<f64> = (0..n).map(|i| if i == 0 || i + 1 == n { 0.5 } else { 1.0 }).collect();
        let weighted_x = grid.iter().zip(&weights).map(|(x, w)| x * w).collect();
        let nt = output.terms.len();
        let mut samples = vec![0.0; n * nt];
        let mut spans = vec![(0, 0); nt];
        for (t, term) in output.terms.iter().enumerate() {
            let mut first = None;
            let mut last = 0;
            for (s, &x) in grid.iter().enumerate() {
                let d = term.mf.degree(x);
                samples[s * nt + t] = d;
                if d > 0.0 {
                    first.get_or_insert(s);
                    last = s + 1;
                }
            }
            spans[t] = first.map_or((0, 0), |f| (f, last));
        }
        let flat_antecedents = rules.iter().flat_map(|r| r.antecedents.iter().copied()).collect();
        let consequents = rules.iter().map(|r| r.consequent).collect();
        Fis { inputs, output, rules, resolution, flat_antecedents, consequents, weights, weighted_x, samples, spans }
    }

    /// The same system with its input variables replaced (used by STA).
    ///
    /// # Errors
    /// As [`Fis::with_resolution`].
    pub fn with_inputs(&self, inputs: Vec<Variable>) -> Result<Fis, FuzzyError> {
        Fis::with_resolution(inputs, self.output.clone(), self.rules.clone(), self.resolution)
    }

    /// The same system with another defuzzification resolution.
    ///
    /// # Errors
    /// [`FuzzyError::BadResolution`] if `resolution` is outside
    /// [`MIN_RESOLUTION`]`..=`[`MAX_RESOLUTION`].
    pub fn resampled(&self, resolution: usize) -> Result<Fis, FuzzyError> {
        Fis::with_resolution(self.inputs.clone(), self.output.clone(), self.rules.clone(), resolution)
    }

    /// The input variables, in antecedent order.
    #[must_use]
    pub fn inputs(&self) -> &[Variable] {
        &self.inputs
    }

    /// The output variable.
    #[must_use]
    pub fn output(&self) -> &Variable {
        &self.output
    }

    /// The rule base.
    #[must_use]
    pub fn rules(&self) -> &[Rule] {
        &self.rules
    }

    /// Number of output samples used by the centroid.
    #[must_use]
    pub fn resolution(&self) -> usize {
        self.resolution
    }

    /// Crisp output for `inputs` (one value per input variable, in order).
    ///
    /// Inputs are clamped to their ranges, NaN is taken as the range minimum. The result is always
    /// inside the output range; it is the range midpoint if no rule fires.
    ///
    /// # Panics
    /// If `inputs.len()` differs from the number of input variables; use [`Fis::try_evaluate`]
    /// to get an error instead.
    #[must_use]
    pub fn evaluate(&self, inputs: &[f64]) -> f64 {
        assert_eq!(inputs.len(), self.inputs.len(), "Fis::evaluate: wrong number of inputs");
        self.infer(inputs)
    }

    /// As [`Fis::evaluate`], but returns an error for a wrong number of inputs.
    ///
    /// # Errors
    /// [`FuzzyError::InputCount`] if `inputs.len()` differs from the number of input variables.
    pub fn try_evaluate(&self, inputs: &[f64]) -> Result<f64, FuzzyError> {
        if inputs.len() == self.inputs.len() {
            Ok(self.infer(inputs))
        } else {
            Err(FuzzyError::InputCount { expected: self.inputs.len(), found: inputs.len() })
        }
    }

    /// A certified range of [`Fis::evaluate`] over a box of inputs: for every point `x` with
    /// `lo_i <= x_i <= hi_i` (`ranges[i] = (lo_i, hi_i)`), `evaluate(x)` lies in the returned
    /// `(min, max)`, up to the rounding of the centroid's sums (a few ulps).
    ///
    /// How: each input term's degree over its interval is an interval ([`Mf::degree_range`]);
    /// min (AND) and max (aggregation) are monotone, so every rule's firing strength and the
    /// aggregated output set at every sample lie between a lower and an upper set. The least
    /// centroid of any set between the two is that of the upper set below some sample and the
    /// lower set above it (the Karnik–Mendel switch point), found here by trying every sample; the
    /// greatest, the other way round. Where no rule need fire, the midpoint (what `evaluate` returns
    /// then) is included. The bound tightens as the box shrinks and is exact for a point.
    ///
    /// # Errors
    /// [`FuzzyError::InputCount`] if `ranges.len()` differs from the number of input variables.
    pub fn output_bounds(&self, ranges: &[(f64, f64)]) -> Result<(f64, f64), FuzzyError> {
        if ranges.len() != self.inputs.len() {
            return Err(FuzzyError::InputCount { expected: self.inputs.len(), found: ranges.len() });
        }
        let mut deg_lo = [[0.0; MAX_TERMS]; MAX_INPUTS];
        let mut deg_hi = [[0.0; MAX_TERMS]; MAX_INPUTS];
        for (i, (var, &(a, b))) in self.inputs.iter().zip(ranges).enumerate() {
            let (a, b) = (var.clamp(a.min(b)), var.clamp(a.max(b)));
            for (t, term) in var.terms.iter().enumerate() {
                (deg_lo[i][t], deg_hi[i][t]) = term.mf.degree_range(a, b);
            }
        }
        let (mut s_lo, mut s_hi) = ([0.0_f64; MAX_TERMS], [0.0_f64; MAX_TERMS]);
        for (ants, &c) in self.flat_antecedents.chunks_exact(self.inputs.len()).zip(&self.consequents) {
            s_lo[c] = s_lo[c].max(rule_strength(&deg_lo, ants));
            s_hi[c] = s_hi[c].max(rule_strength(&deg_hi, ants));
        }
        let nt = self.output.terms.len();
        let n = self.resolution;
        let aggregate = |strength: &[f64; MAX_TERMS], s: usize| {
            let row = &self.samples[s * nt..(s + 1) * nt];
            (0..nt).fold(0.0_f64, |agg, t| agg.max(strength[t].min(row[t])))
        };
        let lower: Vec<f64> = (0..n).map(|s| aggregate(&s_lo, s)).collect();
        let upper: Vec<f64> = (0..n).map(|s| aggregate(&s_hi, s)).collect();
        // Sums of the lower set over samples k.. and of the upper set over ..k.
        let (mut lo_num, mut lo_den) = (vec![0.0; n + 1], vec![0.0; n + 1]);
        for s in (0..n).rev() {
            lo_num[s] = lo_num[s + 1] + lower[s] * self.weighted_x[s];
            lo_den[s] = lo_den[s + 1] + lower[s] * self.weights[s];
        }
        let (mut least, mut greatest) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut up_num, mut up_den) = (0.0, 0.0);
        let (mut up_num_after, mut up_den_after) = (0.0, 0.0);
        for ((u, wx), w) in upper.iter().zip(&self.weighted_x).zip(&self.weights) {
            up_num_after += u * wx;
            up_den_after += u * w;
        }
        // Upper set below the switch k, lower above (least); lower below, upper above (greatest).
        let (mut lo_num_before, mut lo_den_before) = (0.0, 0.0);
        for k in 0..=n {
            let den = up_den + lo_den[k];
            if den > 0.0 {
                least = least.min((up_num + lo_num[k]) / den);
            }
            let den = lo_den_before + up_den_after;
            if den > 0.0 {
                greatest = greatest.max((lo_num_before + up_num_after) / den);
            }
            if k < n {
                up_num += upper[k] * self.weighted_x[k];
                up_den += upper[k] * self.weights[k];
                lo_num_before += lower[k] * self.weighted_x[k];
                lo_den_before += lower[k] * self.weights[k];
                up_num_after -= upper[k] * self.weighted_x[k];
                up_den_after -= upper[k] * self.weights[k];
            }
        }
        if lo_den[0] <= 0.0 {
            let mid = self.output.midpoint();
            least = least.min(mid);
            greatest = greatest.max(mid);
        }
        let (olo, ohi) = self.output.range;
        Ok((least.clamp(olo, ohi), greatest.clamp(olo, ohi)))
    }

    /// Firing strength of every rule for `inputs` (for explanation and plots; allocates).
    ///
    /// # Errors
    /// [`FuzzyError::InputCount`] if `inputs.len()` differs from the number of input variables.
    pub fn firing_strengths(&self, inputs: &[f64]) -> Result<Vec<f64>, FuzzyError> {
        if inputs.len() != self.inputs.len() {
            return Err(FuzzyError::InputCount { expected: self.inputs.len(), found: inputs.len() });
        }
        let deg = self.input_degrees(inputs);
        Ok(self.flat_antecedents.chunks_exact(self.inputs.len()).map(|ants| rule_strength(&deg, ants)).collect())
    }

    /// Degree of every input term at the clamped inputs.
    #[inline]
    fn input_degrees(&self, inputs: &[f64]) -> [[f64; MAX_TERMS]; MAX_INPUTS] {
        let mut deg = [[0.0; MAX_TERMS]; MAX_INPUTS];
        for ((row, var), &x) in deg.iter_mut().zip(&self.inputs).zip(inputs) {
            let x = var.clamp(x);
            for (d, term) in row.iter_mut().zip(&var.terms) {
                *d = term.mf.degree(x);
            }
        }
        deg
    }

    /// The inference proper; `inputs.len()` has been checked.
    fn infer(&self, inputs: &[f64]) -> f64 {
        let deg = self.input_degrees(inputs);
        // Strongest firing per output term (max aggregation of min-implied consequents).
        let mut strength = [0.0_f64; MAX_TERMS];
        for (ants, &c) in self.flat_antecedents.chunks_exact(self.inputs.len()).zip(&self.consequents) {
            let s = rule_strength(&deg, ants);
            if s > strength[c] {
                strength[c] = s;
            }
        }
        let nt = self.output.terms.len();
        let mut active = [0_usize; MAX_TERMS];
        let mut n_active = 0;
        let (mut lo, mut hi) = (usize::MAX, 0);
        for (t, (&s, &(a, b))) in strength.iter().zip(&self.spans).enumerate() {
            if s > 0.0 && a < b {
                active[n_active] = t;
                n_active += 1;
                lo = lo.min(a);
                hi = hi.max(b);
            }
        }
        if n_active == 0 {
            return self.output.midpoint();
        }
        let active = &active[..n_active];
        let (mut num, mut den) = (0.0, 0.0);
        for s in lo..hi {
            let row = &self.samples[s * nt..(s + 1) * nt];
            let mut agg = 0.0_f64;
            for &t in active {
                agg = agg.max(strength[t].min(row[t]));
            }
            num += agg * self.weighted_x[s];
            den += agg * self.weights[s];
        }
        if den > 0.0 {
            let (olo, ohi) = self.output.range;
            (num / den).clamp(olo, ohi)
        } else {
            self.output.midpoint()
        }
    }
}

/// `min` over the antecedent degrees of one rule.
#[inline]
fn rule_strength(deg: &[[f64; MAX_TERMS]; MAX_INPUTS], ants: &[usize]) -> f64 {
    ants.iter().zip(deg).fold(1.0_f64, |s, (&t, row)| s.min(row[t]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(a: f64, b: f64, c: f64) -> Mf {
        Mf::triangle(a, b, c).unwrap()
    }

    /// One input with two terms (low/high), output with three terms.
    fn small() -> Fis {
        let input = Variable::new(
            "x",
            (0.0, 1.0),
            vec![Term::new("low", tri(0.0, 0.0, 1.0)), Term::new("high", tri(0.0, 1.0, 1.0))],
        );
        let output = Variable::new(
            "y",
            (0.0, 10.0),
            vec![
                Term::new("left", tri(0.0, 0.0, 5.0)),
                Term::new("mid", tri(2.0, 5.0, 8.0)),
                Term::new("right", tri(5.0, 10.0, 10.0)),
            ],
        );
        Fis::new(vec![input], output, vec![Rule::new(vec![0], 1), Rule::new(vec![1], 2)]).unwrap()
    }

    #[test]
    fn centroid_of_single_symmetric_term() {
        let f = small();
        // x = 0: only "low" fires, fully, concluding "mid" (symmetric around 5).
        assert!((f.evaluate(&[0.0]) - 5.0).abs() < 1e-9);
        // Below range and NaN behave as the minimum.
        assert!((f.evaluate(&[-3.0]) - 5.0).abs() < 1e-9);
        assert!((f.evaluate(&[f64::NAN]) - 5.0).abs() < 1e-9);
    }

    #[test]
    fn centroid_of_shoulder_term() {
        let f = small();
        // x = 1: only "right" (5..10, vertical edge at 10): centroid (5 + 10 + 10) / 3.
        let y = f.evaluate(&[1.0]);
        assert!((y - 25.0 / 3.0).abs() < 1e-3, "{y}");
        assert_eq!(f.evaluate(&[7.0]), y);
    }

    #[test]
    fn clipped_centroid_matches_fine_integration() {
        let f = small();
        let fine = f.resampled(20_001).unwrap();
        for &x in &[0.1, 0.3, 0.5, 0.77] {
            let a = f.evaluate(&[x]);
            let b = fine.evaluate(&[x]);
            assert!((a - b).abs() < 2e-3, "x = {x}: {a} vs {b}");
        }
    }

    #[test]
    fn no_rule_fires_gives_midpoint() {
        let input = Variable::new("x", (0.0, 1.0), vec![Term::new("spot", tri(0.4, 0.5, 0.6))]);
        let output = Variable::new("y", (2.0, 4.0), vec![Term::new("a", tri(2.0, 2.0, 3.0))]);
        let f = Fis::new(vec![input], output, vec![Rule::new(vec![0], 0)]).unwrap();
        assert_eq!(f.evaluate(&[0.0]), 3.0);
        assert!(f.evaluate(&[0.5]) < 3.0);
    }

    #[test]
    fn validation_errors() {
        let f = small();
        let inp = f.inputs().to_vec();
        let out = f.output().clone();
        assert_eq!(
            Fis::new(inp.clone(), out.clone(), vec![Rule::new(vec![2], 0)]),
            Err(FuzzyError::UnknownTerm { rule: 0, variable: "x".into(), term: 2, count: 2 })
        );
        assert!(matches!(
            Fis::new(inp.clone(), out.clone(), vec![Rule::new(vec![0, 0], 0)]),
            Err(FuzzyError::AntecedentCount { .. })
        ));
        assert!(matches!(
            Fis::new(inp.clone(), out.clone(), vec![Rule::new(vec![0], 3)]),
            Err(FuzzyError::UnknownConsequent { .. })
        ));
        assert_eq!(Fis::new(inp.clone(), out.clone(), vec![]), Err(FuzzyError::NoRules));
        assert_eq!(Fis::new(vec![], out.clone(), vec![]), Err(FuzzyError::NoInputs));
        let mut empty = inp.clone();
        empty[0].range = (1.0, 1.0);
        assert!(matches!(Fis::new(empty, out.clone(), f.rules().to_vec()), Err(FuzzyError::EmptyRange { .. })));
        let mut bad_mf = inp.clone();
        bad_mf[0].terms[0].mf = Mf::Triangle { a: 1.0, b: 0.0, c: 2.0 };
        assert!(matches!(Fis::new(bad_mf, out.clone(), f.rules().to_vec()), Err(FuzzyError::InvalidTerm { .. })));
        assert!(matches!(f.resampled(1), Err(FuzzyError::BadResolution { .. })));
        assert_eq!(f.try_evaluate(&[0.0, 1.0]), Err(FuzzyError::InputCount { expected: 1, found: 2 }));
    }

    #[test]
    fn serde_roundtrip_rebuilds_caches() {
        let f = small();
        let json = serde_json::to_string(&f).unwrap();
        assert!(!json.contains("samples"));
        let g: Fis = serde_json::from_str(&json).unwrap();
        assert_eq!(f, g);
        let broken = json.replace("\"consequent\":2", "\"consequent\":9");
        assert!(serde_json::from_str::<Fis>(&broken).is_err());
    }

    #[test]
    fn firing_strengths_per_rule() {
        let f = small();
        let s = f.firing_strengths(&[0.25]).unwrap();
        assert!((s[0] - 0.75).abs() < 1e-12 && (s[1] - 0.25).abs() < 1e-12);
    }
}
