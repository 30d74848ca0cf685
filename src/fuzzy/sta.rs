//! The Simple Tuning Algorithm (STA) of Porta Garcia et al. 2009, §4.3.
//!
//! One number `k ∈ [0, 1]` reshapes the input membership functions of a FIS while the output
//! membership functions stay as they are:
//! 1. normalise every input variable's range linearly onto `[−1, 1]`
//!    (`v = 2 (x − min) / (max − min) − 1`);
//! 2. move every MF point `v ↦ sign(v) · |v|^r(k)` with
//!    `r(k) = (30k³ + 37k² + 52k + 1) / 40`;
//! 3. map back onto `[min, max]`.
//!
//! `r(0.5) = 1` leaves the system unchanged; `r > 1` (k > 0.5) packs the MFs towards the centre of
//! each universe (finer resolution there, coarser at the ends), `r < 1` spreads them towards the ends.
//! The linear normalisation is the one the paper's text describes; see `docs/FUZZY.md` for why it
//! was preferred over the piecewise (zero-fixed) one of a public MATLAB implementation.

use super::{Fis, Variable};

/// The STA exponent `r(k) = (30k³ + 37k² + 52k + 1) / 40`.
///
/// `r(0) = 0.025`, `r(0.5) = 1`, `r(0.75) ≈ 1.837`, `r(1) = 3`. `k` is used as given (no clamping);
/// [`reshape`] clamps before calling it.
#[must_use]
pub fn r(k: f64) -> f64 {
    (((30.0 * k + 37.0) * k + 52.0) * k + 1.0) / 40.0
}

/// `k` clamped to `[0, 1]`; NaN becomes 0.5 (no tuning).
#[must_use]
pub fn clamp_k(k: f64) -> f64 {
    if k.is_nan() { 0.5 } else { k.clamp(0.0, 1.0) }
}

/// The Simple Tuning Algorithm: a new FIS whose input MFs are reshaped by factor `k` (named
/// `reshape`, not `tune`: [`crate::tune`] is the parameter search); `fis` itself is left untouched.
///
/// `k` is clamped to `[0, 1]` and NaN is treated as 0.5 (see [`clamp_k`]). Output MFs, rules and
/// the defuzzification resolution are copied unchanged. For `k = 0.5` (`r = 1`) the result equals
/// the input exactly.
///
/// # Panics
/// Never: tuned points stay finite and ordered, so the rebuilt system is valid.
#[must_use]
pub fn reshape(fis: &Fis, k: f64) -> Fis {
    let r = r(clamp_k(k));
    if r == 1.0 {
        return fis.clone();
    }
    let inputs: Vec<Variable> = fis.inputs().iter().map(|v| tune_variable(v, r)).collect();
    fis.with_inputs(inputs).expect("tuning keeps every MF finite and ordered and changes nothing else")
}

/// One variable's terms moved by the STA power `r`.
fn tune_variable(var: &Variable, r: f64) -> Variable {
    let (lo, hi) = var.range;
    let mid = 0.5 * lo + 0.5 * hi;
    let half = 0.5 * hi - 0.5 * lo;
    let mut out = var.clone();
    for term in &mut out.terms {
        let original = term.mf.points();
        let mut moved: Vec<f64> = original
            .iter()
            .map(|&x| {
                let v = (x - mid) / half;
                let v = v.signum() * v.abs().powf(r);
                mid + half * v
            })
            .collect();
        // Points exactly at the range ends or centre stay put, whatever the rounding.
        for (m, &x) in moved.iter_mut().zip(&original) {
            if x == lo || x == hi || x == mid {
                *m = x;
            }
        }
        // The map is monotone; enforce it against rounding so the MF stays valid.
        for i in 1..moved.len() {
            if moved[i] < moved[i - 1] {
                moved[i] = moved[i - 1];
            }
        }
        // Keep the original MF in the (overflow-only) case that a point is no longer finite.
        if moved.iter().all(|p| p.is_finite())
            && let Ok(mf) = term.mf.with_points(&moved)
        {
            term.mf = mf;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fuzzy::cost::paper_fis;

    #[test]
    fn r_values() {
        assert_eq!(r(0.5), 1.0);
        assert!((r(0.0) - 0.025).abs() < 1e-15);
        assert!((r(0.75) - 1.836_718_75).abs() < 1e-12);
        assert!((r(1.0) - 3.0).abs() < 1e-15);
    }

    #[test]
    fn half_is_identity() {
        let f = paper_fis();
        let t = reshape(&f, 0.5);
        for (a, b) in f.inputs().iter().zip(t.inputs()) {
            for (ta, tb) in a.terms.iter().zip(&b.terms) {
                for (pa, pb) in ta.mf.points().iter().zip(tb.mf.points()) {
                    assert!((pa - pb).abs() < 1e-12);
                }
            }
        }
        assert_eq!(f, t);
    }

    #[test]
    fn tune_touches_only_inputs_and_not_the_original() {
        let f = paper_fis();
        let before = f.clone();
        let t = reshape(&f, 0.75);
        assert_eq!(f, before, "original untouched");
        assert_eq!(t.output(), f.output(), "output MFs untouched");
        assert_eq!(t.rules(), f.rules());
        assert_ne!(t.inputs(), f.inputs());
        for (a, b) in f.inputs().iter().zip(t.inputs()) {
            assert_eq!(a.range, b.range);
        }
    }

    #[test]
    fn power_moves_points_towards_centre() {
        let f = paper_fis();
        let t = reshape(&f, 0.75);
        // Distance [1, 3]: the SD peak at 1.5 is v = −0.5 → −0.5^r.
        let sd = t.inputs()[1].terms[1].mf.points();
        let expect = 2.0 - 0.5_f64.powf(r(0.75));
        assert!((sd[1] - expect).abs() < 1e-12, "{sd:?}");
        // Ends and centre are fixed points.
        let d = t.inputs()[1].terms[2].mf.points();
        assert_eq!(d[1], 2.0);
        assert_eq!(t.inputs()[1].terms[0].mf.points()[0], 1.0);
        assert_eq!(t.inputs()[1].terms[4].mf.points()[2], 3.0);
        // k outside [0, 1] is clamped.
        assert_eq!(reshape(&f, 7.0), reshape(&f, 1.0));
        assert_eq!(reshape(&f, -1.0), reshape(&f, 0.0));
        assert_eq!(reshape(&f, f64::NAN), f);
    }
}
