//! The statistics behind `compare`'s pairs: Mann–Whitney U against SciPy, A₁₂ and Holm by hand,
//! the bootstrap interval's properties, and `compare --json`'s fields.

mod common;

use std::process::Command;

use acotc::stats::{self, Magnitude, UMethod};

const NO_TIES_SMALL: ([f64; 5], [f64; 6]) = ([1.0, 1.3, 2.2, 4.0, 5.5], [0.4, 0.8, 1.1, 1.2, 2.1, 3.0]);
const TIES: ([f64; 7], [f64; 8]) =
    ([1.0, 1.0, 1.0414, 1.0828, 1.0828, 1.2, 1.0], [1.0, 1.0414, 1.0414, 1.1657, 1.2, 1.3, 1.3, 1.5]);
const NO_TIES_LARGE: ([f64; 10], [f64; 11]) =
    ([3.1, 4.7, 2.2, 5.9, 6.3, 1.8, 7.4, 4.4, 5.0, 3.9], [6.1, 7.7, 5.2, 8.9, 6.8, 4.8, 9.4, 7.3, 5.5, 8.0, 6.6]);

/// Within 1e-9 relative: statrs's normal tail and SciPy's differ in the 12th digit.
/// x, y, the method asked, SciPy's U and p, the method used.
type Case<'a> = (&'a [f64], &'a [f64], UMethod, f64, f64, UMethod);

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1e-300)
}

/// Reference values from SciPy 1.17.1 (`python3 -m venv /tmp/scipyenv && /tmp/scipyenv/bin/pip
/// install scipy`), computed once with
///
/// ```text
/// from scipy.stats import mannwhitneyu
/// for x, y in [NO_TIES_SMALL, TIES, NO_TIES_LARGE, ([1.0, 1.0, 1.0], [1.0, 1.0])]:
///     for m in ("auto", "asymptotic", "exact"):
///         r = mannwhitneyu(x, y, alternative="two-sided", method=m)
///         print(m, repr(float(r.statistic)), repr(float(r.pvalue)))
/// ```
///
/// which printed (statistic, pvalue):
///
/// ```text
/// no_ties_small auto       23.0 0.17748917748917747   (exact: one sample ≤ 8, no ties)
/// no_ties_small asymptotic 23.0 0.17090352023079747
/// no_ties_small exact      23.0 0.17748917748917747
/// ties          auto       14.0 0.11260572193098072   (asymptotic: ties)
/// ties          asymptotic 14.0 0.11260572193098072
/// no_ties_large auto       15.0 0.005410729359599601  (asymptotic: both samples > 8)
/// no_ties_large asymptotic 15.0 0.005410729359599601
/// no_ties_large exact      15.0 0.0036516630943875528
/// all_equal     auto        3.0 1.0
/// ```
#[test]
fn mann_whitney_matches_scipy() {
    let cases: [Case; 9] = [
        (&NO_TIES_SMALL.0, &NO_TIES_SMALL.1, UMethod::Auto, 23.0, 0.17748917748917747, UMethod::Exact),
        (&NO_TIES_SMALL.0, &NO_TIES_SMALL.1, UMethod::Asymptotic, 23.0, 0.17090352023079747, UMethod::Asymptotic),
        (&NO_TIES_SMALL.0, &NO_TIES_SMALL.1, UMethod::Exact, 23.0, 0.17748917748917747, UMethod::Exact),
        (&TIES.0, &TIES.1, UMethod::Auto, 14.0, 0.11260572193098072, UMethod::Asymptotic),
        (&TIES.0, &TIES.1, UMethod::Asymptotic, 14.0, 0.11260572193098072, UMethod::Asymptotic),
        (&NO_TIES_LARGE.0, &NO_TIES_LARGE.1, UMethod::Auto, 15.0, 0.005410729359599601, UMethod::Asymptotic),
        (&NO_TIES_LARGE.0, &NO_TIES_LARGE.1, UMethod::Asymptotic, 15.0, 0.005410729359599601, UMethod::Asymptotic),
        (&NO_TIES_LARGE.0, &NO_TIES_LARGE.1, UMethod::Exact, 15.0, 0.0036516630943875528, UMethod::Exact),
        (&[1.0, 1.0, 1.0], &[1.0, 1.0], UMethod::Auto, 3.0, 1.0, UMethod::Asymptotic),
    ];
    for (i, (x, y, method, u, p, used)) in cases.into_iter().enumerate() {
        let r = stats::mann_whitney_u(x, y, method).expect("two samples");
        assert_eq!(r.u, u, "case {i}: U");
        assert!(close(r.p_value, p), "case {i}: p {} against SciPy's {p}", r.p_value);
        assert_eq!(r.method, used, "case {i}");
    }
}

#[test]
fn mann_whitney_is_symmetric_and_refuses_empty_samples() {
    let a = stats::mann_whitney_u(&TIES.0, &TIES.1, UMethod::Auto).expect("samples");
    let b = stats::mann_whitney_u(&TIES.1, &TIES.0, UMethod::Auto).expect("samples");
    assert_eq!(a.u + b.u, 56.0, "U1 + U2 = n1 n2");
    assert!(close(a.p_value, b.p_value));
    assert!(stats::mann_whitney_u(&[], &[1.0], UMethod::Auto).is_none());
    assert!(stats::mann_whitney_u(&[f64::NAN], &[1.0], UMethod::Auto).is_none());
    // Completely separated samples of 8 and 8: the exact p is 2 / C(16, 8).
    let lo: Vec<f64> = (0..8).map(f64::from).collect();
    let hi: Vec<f64> = (10..18).map(f64::from).collect();
    let r = stats::mann_whitney_u(&lo, &hi, UMethod::Auto).expect("samples");
    assert_eq!((r.u, r.method), (0.0, UMethod::Exact));
    assert!(close(r.p_value, 2.0 / 12_870.0));
}

#[test]
fn a12_by_hand() {
    // Every x above every y: 1; below: 0; the same values: 0.5.
    assert_eq!(stats::vargha_delaney_a12(&[5.0, 6.0], &[1.0, 2.0, 3.0]), Some(1.0));
    assert_eq!(stats::vargha_delaney_a12(&[1.0, 2.0, 3.0], &[5.0, 6.0]), Some(0.0));
    assert_eq!(stats::vargha_delaney_a12(&[1.0, 2.0], &[1.0, 2.0]), Some(0.5));
    // x = [1, 2, 3], y = [2, 4]: pairs x > y: (3, 2) = 1; ties: (2, 2) = 0.5; of 6 pairs.
    assert_eq!(stats::vargha_delaney_a12(&[1.0, 2.0, 3.0], &[2.0, 4.0]), Some(1.5 / 6.0));
    // The SciPy case above: U = 23 of 5 × 6 pairs.
    assert_eq!(stats::vargha_delaney_a12(&NO_TIES_SMALL.0, &NO_TIES_SMALL.1), Some(23.0 / 30.0));
    assert_eq!(stats::vargha_delaney_a12(&[], &[1.0]), None);
    let m = |a| Magnitude::of(a);
    assert_eq!(
        [m(0.5), m(0.555), m(0.56), m(0.639), m(0.64), m(0.709), m(0.71), m(1.0)].map(Magnitude::name),
        ["negligible", "negligible", "small", "small", "medium", "medium", "large", "large"]
    );
    assert_eq!(m(0.2), Magnitude::Large, "either way");
    assert_eq!(m(1.0 - 0.6), Magnitude::Small);
}

#[test]
fn holm_by_hand() {
    // p = [0.01, 0.04, 0.03, 0.005], m = 4. Sorted: 0.005 × 4 = 0.02; 0.01 × 3 = 0.03;
    // 0.03 × 2 = 0.06; 0.04 × 1 = 0.04, raised to the running maximum 0.06.
    let adj = stats::holm(&[0.01, 0.04, 0.03, 0.005]);
    let want = [0.03, 0.06, 0.06, 0.02];
    assert!(adj.iter().zip(want).all(|(a, w)| (a - w).abs() < 1e-15), "{adj:?}");
    // Capped at 1; one test is left alone; none is none.
    assert_eq!(stats::holm(&[0.6, 0.9]), vec![1.0, 1.0]);
    assert_eq!(stats::holm(&[0.2]), vec![0.2]);
    assert!(stats::holm(&[]).is_empty());
}

#[test]
fn the_bootstrap_interval_holds_the_mean_and_repeats_per_seed() {
    let v = [1.0, 1.0414, 1.0828, 1.2, 1.0, 1.3, 1.0414, 1.5, 1.1657, 1.0];
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let [lo, hi] = stats::bootstrap_mean_ci(&v, 10_000, 0.95, 7).expect("an interval");
    assert!(lo < mean && mean < hi, "{lo} < {mean} < {hi}");
    assert!(lo >= 1.0 && hi <= 1.5, "inside the data's range");
    assert_eq!(stats::bootstrap_mean_ci(&v, 10_000, 0.95, 7), Some([lo, hi]), "the same seed, the same interval");
    assert_ne!(stats::bootstrap_mean_ci(&v, 10_000, 0.95, 8), Some([lo, hi]), "another seed, another draw");
    let [l50, h50] = stats::bootstrap_mean_ci(&v, 10_000, 0.5, 7).expect("an interval");
    assert!(lo <= l50 && h50 <= hi, "a lower level, a narrower interval");
    assert_eq!(stats::bootstrap_mean_ci(&[2.0; 4], 100, 0.95, 1), Some([2.0, 2.0]));
    assert_eq!(stats::bootstrap_mean_ci(&[], 100, 0.95, 1), None);
    assert_eq!(stats::bootstrap_mean_ci(&v, 100, 1.0, 1), None);
}

#[test]
fn compare_json_has_pairs_and_intervals() {
    let out = Command::new(common::EXE)
        .args(["compare", "maps/free50.json", "--algos", "saco,mmas", "--runs", "4", "--json", "--quiet"])
        .args(["--ants", "3", "--epochs", "4", "--significance", "0.1"])
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["alpha"], 0.1);
    let pairs = v["pairs"].as_array().expect("pairs");
    let metrics: Vec<&str> = pairs.iter().map(|p| p["metric"].as_str().expect("metric")).collect();
    assert_eq!(metrics, ["ratio", "cost_ratio"], "one pair, two metrics");
    for p in pairs {
        assert_eq!((p["a"].as_str(), p["b"].as_str()), (Some("saco"), Some("mmas")));
        for f in ["p_value", "p_holm", "a12"] {
            let x = p[f].as_f64().unwrap_or_else(|| panic!("{f} in {p}"));
            assert!((0.0..=1.0).contains(&x), "{f} {x}");
        }
        assert!(p["magnitude"].is_string() && p["significant"].is_boolean(), "{p}");
    }
    for a in v["algorithms"].as_array().expect("algorithms") {
        let ci = a["mean_ratio_ci"].as_array().expect("mean_ratio_ci");
        let (lo, hi, mean) = (ci[0].as_f64().expect("lo"), ci[1].as_f64().expect("hi"), a["mean_ratio"].as_f64());
        assert!(lo <= mean.expect("a mean") && mean.expect("a mean") <= hi, "{a}");
        assert!(a["mean_cost_ratio_ci"].is_array(), "{}", a["mean_cost_ratio_ci"]);
    }
    let table = Command::new(common::EXE)
        .args(["compare", "maps/free50.json", "--algos", "saco,mmas", "--runs", "4", "--quiet"])
        .args(["--ants", "3", "--epochs", "4"])
        .output()
        .expect("runs");
    let text = String::from_utf8_lossy(&table.stdout);
    assert!(text.contains("pairs") && text.contains("A12"), "{text}");
    let bad = Command::new(common::EXE)
        .args(["compare", "maps/free50.json", "--runs", "2", "--significance", "1.5"])
        .output()
        .expect("runs");
    assert_eq!(bad.status.code(), Some(2), "out of range");
}
