//! Statistics that decide between two colonies from their seeded runs (Arcuri & Briand 2011, "A
//! practical guide for using statistical tests to assess randomized algorithms"): the
//! Mann–Whitney U test for a difference ([`mann_whitney_u`]), the Vargha–Delaney A₁₂ for its size
//! ([`vargha_delaney_a12`], [`Magnitude`]), Holm's correction for many pairs ([`holm`]), and a
//! percentile bootstrap interval of a mean ([`bootstrap_mean_ci`]).
//!
//! Pure functions over borrowed samples; no I/O. The normal distribution is `statrs`'s.

use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, Normal};

/// How a Mann–Whitney p-value is computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum UMethod {
    /// As SciPy's `method='auto'`: [`UMethod::Exact`] when one sample has at most 8 values and
    /// no value occurs twice in the two samples together, else [`UMethod::Asymptotic`].
    Auto,
    /// The exact null distribution of U (every arrangement of the two samples equally likely);
    /// ties are not allowed for (they are ranked by their mean rank as usual).
    Exact,
    /// The normal approximation with the tie correction of the variance and the continuity
    /// correction, as SciPy's `method='asymptotic'`.
    Asymptotic,
}

/// Samples at most this large (either one) are tested exactly by [`UMethod::Auto`] when there
/// are no ties (SciPy's rule).
pub const EXACT_MAX: usize = 8;

/// The result of a two-sided Mann–Whitney U test.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MannWhitney {
    /// U of the first sample: the number of pairs (x, y) with x > y, ties counting one half.
    pub u: f64,
    /// The two-sided p-value, in [0, 1].
    pub p_value: f64,
    /// How it was computed ([`UMethod::Exact`] or [`UMethod::Asymptotic`], never `Auto`).
    pub method: UMethod,
}

/// Mean ranks (1-based) of `v` in increasing order, ties sharing the mean of their ranks, and the
/// tie term Σ (t³ − t) over the groups of t equal values.
fn ranks(v: &[f64]) -> (Vec<f64>, f64) {
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut tie_term = 0.0;
    let mut i = 0;
    while i < order.len() {
        let mut j = i + 1;
        while j < order.len() && v[order[j]] == v[order[i]] {
            j += 1;
        }
        let mean = (i + j + 1) as f64 / 2.0;
        for &k in &order[i..j] {
            r[k] = mean;
        }
        let t = (j - i) as f64;
        tie_term += t * t * t - t;
        i = j;
    }
    (r, tie_term)
}

/// U of `x` against `y` and the tie term of the pooled sample.
fn u_statistic(x: &[f64], y: &[f64]) -> (f64, f64) {
    let pooled: Vec<f64> = x.iter().chain(y).copied().collect();
    let (r, tie_term) = ranks(&pooled);
    let n1 = x.len() as f64;
    let r1: f64 = r[..x.len()].iter().sum();
    (r1 - n1 * (n1 + 1.0) / 2.0, tie_term)
}

/// The two-sided Mann–Whitney U test of `x` against `y` (is one stochastically larger?), as
/// SciPy's `mannwhitneyu(x, y, alternative='two-sided', method=…)` with `Auto`, `Exact` or
/// `Asymptotic`. `None` when a sample is empty or holds a NaN.
///
/// - `x`, `y`: the two samples (any order).
/// - `method`: how the p-value is computed.
pub fn mann_whitney_u(x: &[f64], y: &[f64], method: UMethod) -> Option<MannWhitney> {
    if x.is_empty() || y.is_empty() || x.iter().chain(y).any(|v| v.is_nan()) {
        return None;
    }
    let (u1, tie_term) = u_statistic(x, y);
    let (n1, n2) = (x.len() as f64, y.len() as f64);
    let u = u1.max(n1 * n2 - u1);
    let method = match method {
        UMethod::Auto if (x.len() <= EXACT_MAX || y.len() <= EXACT_MAX) && tie_term == 0.0 => UMethod::Exact,
        UMethod::Auto => UMethod::Asymptotic,
        m => m,
    };
    let p = match method {
        UMethod::Exact => 2.0 * exact_sf(u, x.len(), y.len()),
        _ => {
            let n = n1 + n2;
            let s = (n1 * n2 / 12.0 * ((n + 1.0) - tie_term / (n * (n - 1.0)))).sqrt();
            if s > 0.0 {
                let z = (u - n1 * n2 / 2.0 - 0.5) / s;
                2.0 * Normal::standard().sf(z)
            } else {
                1.0
            }
        }
    };
    Some(MannWhitney { u: u1, p_value: p.clamp(0.0, 1.0), method })
}

/// P(U ≥ u) under the null for samples of `m` and `n` values: the share of the C(m + n, m)
/// arrangements whose U is at least `u` (U rounded down, as SciPy does).
fn exact_sf(u: f64, m: usize, n: usize) -> f64 {
    let counts = u_counts(m.min(n), m.max(n));
    let total: f64 = counts.iter().map(|&c| c as f64).sum();
    let from = (u.floor().max(0.0) as usize).min(counts.len());
    counts[from..].iter().map(|&c| c as f64).sum::<f64>() / total
}

/// How many arrangements of `m` and `n` values (`m` ≤ `n`) have U = 0, 1, …, m·n: the
/// coefficients of the Gaussian binomial [m + n choose m] in q, built as Π (1 − q^(n+i)) /
/// (1 − q^i) over i = 1..m. Exact in `i128` for `m` ≤ 8 and `n` up to 10⁵ and beyond.
fn u_counts(m: usize, n: usize) -> Vec<i128> {
    let top = m * n;
    let mut c = vec![0i128; top + 1];
    c[0] = 1;
    for i in 1..=m {
        // × (1 − q^(n+i)), from the top so each coefficient uses the old ones.
        for k in (n + i..=top).rev() {
            c[k] -= c[k - n - i];
        }
        // ÷ (1 − q^i): a running sum with stride i.
        for k in i..=top {
            c[k] += c[k - i];
        }
    }
    c
}

/// The Vargha–Delaney A₁₂ of `x` against `y`: the probability that a value drawn from `x` is
/// larger than one drawn from `y`, ties counting one half (0.5: no difference; for ratios where
/// lower is better, A₁₂ < 0.5 means `x` is better). `None` when a sample is empty or holds a NaN.
///
/// - `x`, `y`: the two samples.
pub fn vargha_delaney_a12(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.is_empty() || y.is_empty() || x.iter().chain(y).any(|v| v.is_nan()) {
        return None;
    }
    let (u1, _) = u_statistic(x, y);
    Some(u1 / (x.len() as f64 * y.len() as f64))
}

/// The usual reading of an A₁₂ (Vargha & Delaney 2000), on max(A, 1 − A).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Magnitude {
    /// Below 0.56.
    Negligible,
    /// From 0.56 to below 0.64.
    Small,
    /// From 0.64 to below 0.71.
    Medium,
    /// 0.71 and above.
    Large,
}

impl Magnitude {
    /// The magnitude of `a12` (its distance from 0.5, either way).
    pub fn of(a12: f64) -> Self {
        let a = a12.max(1.0 - a12);
        if a < 0.56 {
            Self::Negligible
        } else if a < 0.64 {
            Self::Small
        } else if a < 0.71 {
            Self::Medium
        } else {
            Self::Large
        }
    }

    /// Its name: `negligible`, `small`, `medium`, `large`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Negligible => "negligible",
            Self::Small => "small",
            Self::Medium => "medium",
            Self::Large => "large",
        }
    }
}

/// Holm's step-down adjustment of the p-values of a family of tests, in their order: the i-th
/// smallest p becomes max over j ≤ i of min(1, (m − j + 1) · p₍ⱼ₎). A test is significant at α
/// when its adjusted p is at most α (as statsmodels' `multipletests(p, method='holm')`).
///
/// - `p`: the unadjusted p-values (NaN sorts last and stays NaN).
pub fn holm(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]));
    let mut out = vec![f64::NAN; m];
    let mut running: f64 = 0.0;
    for (rank, &i) in order.iter().enumerate() {
        let adj = ((m - rank) as f64 * p[i]).min(1.0);
        running = running.max(adj);
        out[i] = if p[i].is_nan() { f64::NAN } else { running };
    }
    out
}

/// Resamples of a bootstrap interval unless told otherwise.
pub const BOOTSTRAP_RESAMPLES: usize = 10_000;

/// The percentile bootstrap interval `[lo, hi]` of the mean of `values` at confidence `level`
/// (0.95 for 95 %): the (1 − level)/2 and (1 + level)/2 quantiles (linearly interpolated, as
/// NumPy's default) of the means of `resamples` samples drawn with replacement. The same values
/// and `seed` give the same interval. `None` for no values, a NaN, no resamples or a level
/// outside (0, 1).
///
/// - `values`: the sample.
/// - `resamples`: how many bootstrap samples ([`BOOTSTRAP_RESAMPLES`]).
/// - `level`: the confidence level.
/// - `seed`: seeds the resampling (PCG64).
pub fn bootstrap_mean_ci(values: &[f64], resamples: usize, level: f64, seed: u64) -> Option<[f64; 2]> {
    if values.is_empty() || resamples == 0 || !(level > 0.0 && level < 1.0) || values.iter().any(|v| v.is_nan()) {
        return None;
    }
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let n = values.len();
    let mut means: Vec<f64> =
        (0..resamples).map(|_| (0..n).map(|_| values[rng.random_range(0..n)]).sum::<f64>() / n as f64).collect();
    means.sort_by(f64::total_cmp);
    let q = |f: f64| {
        let at = f * (resamples - 1) as f64;
        let (i, t) = (at.floor() as usize, at - at.floor());
        let j = (i + 1).min(resamples - 1);
        means[i] + t * (means[j] - means[i])
    };
    let tail = (1.0 - level) / 2.0;
    Some([q(tail), q(1.0 - tail)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranks_share_ties() {
        let (r, t) = ranks(&[3.0, 1.0, 3.0, 2.0]);
        assert_eq!(r, vec![3.5, 1.0, 3.5, 2.0]);
        assert_eq!(t, 6.0);
    }

    #[test]
    fn u_counts_are_the_gaussian_binomial() {
        // [4 choose 2]_q = 1 + q + 2q² + q³ + q⁴.
        assert_eq!(u_counts(2, 2), vec![1, 1, 2, 1, 1]);
        let c = u_counts(8, 12);
        assert_eq!(c.iter().sum::<i128>(), 125_970, "C(20, 8)");
        assert!(c.iter().zip(c.iter().rev()).all(|(a, b)| a == b), "symmetric");
    }
}
