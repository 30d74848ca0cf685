//! The report of a scenario run (`acotc scen`): one row per query, the run's facts, and the
//! summary (JSON and text) that a run and `acotc merge` of its shards both print.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use crate::experiment::BesideOptimum;

/// One query of a scenario run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QueryRow {
    /// Its index among the queries chosen (after `--limit` / `--sample`).
    pub index: usize,
    /// Its line in the scenario file.
    pub line: usize,
    /// Its bucket.
    pub bucket: u32,
    /// The file's optimal length.
    pub optimal: f64,
    /// The length found (`None`: no route).
    pub length: Option<f64>,
    /// Time of the query in ms, measured inside it.
    pub ms: f64,
    /// Why no route was found.
    pub why: Option<String>,
    /// The route's paper cost (length + fuzzy weight; `None`: no route, or `--algo optimal`).
    #[serde(default)]
    pub cost: Option<f64>,
    /// The query's best cost `Y` over the exact Pareto front (`None`: not computed, see
    /// `reference_error`).
    #[serde(default)]
    pub best_cost: Option<f64>,
    /// `cost / best_cost`.
    #[serde(default)]
    pub cost_ratio: Option<f64>,
    /// Time of the best cost's search in ms (apart from `ms`).
    #[serde(default)]
    pub reference_ms: Option<f64>,
    /// Why the best cost is missing when it was asked for (the label budget).
    #[serde(default)]
    pub reference_error: Option<String>,
}

/// What a scenario run's summary says besides its rows.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ScenMeta {
    /// The scenario file.
    pub file: String,
    /// The maps used.
    pub maps: Vec<String>,
    /// `optimal` or the colony's algorithm.
    pub algorithm: String,
    /// First seed.
    pub seed: u64,
    /// The colony's parameters (null for `optimal`).
    pub params: Value,
    /// Wall time of the whole run in ms (summed over shards).
    pub elapsed_ms: f64,
    /// `(K, N)` of `--shard` (`(0, 1)` for the whole).
    pub shard: (usize, usize),
    /// The movement rule of the queries (with a rule other than `8` each query's `optimal` is the
    /// exact optimum under it, not the file's).
    #[serde(default)]
    pub moves: crate::map::Moves,
}

#[derive(Default)]
struct Bucket {
    n: usize,
    ok: usize,
    ratios: Vec<f64>,
    cost_ratios: Vec<f64>,
    mismatches: usize,
}

/// The summary of `acotc scen` over `rows` (any order), as its `--json` object.
pub fn scen_summary(meta: &ScenMeta, rows: &[QueryRow]) -> Value {
    let mut rows = rows.to_vec();
    rows.sort_by_key(|r| r.index);
    let check = meta.algorithm == "optimal";
    let (mut mismatches, mut succeeded, mut query_ms, mut slowest_ms, mut within_1s) = (0, 0, 0.0, 0.0f64, 0);
    let mut ratios = Vec::new();
    let (mut cost_ratios, mut without_reference, mut with_reference, mut reference_ms) = (Vec::new(), 0, 0, 0.0);
    let mut buckets: BTreeMap<u32, Bucket> = BTreeMap::new();
    let mut failures = Vec::new();
    for r in &rows {
        let b = buckets.entry(r.bucket).or_default();
        b.n += 1;
        query_ms += r.ms;
        slowest_ms = slowest_ms.max(r.ms);
        within_1s += usize::from(r.length.is_some() && r.ms <= 1000.0);
        without_reference += usize::from(r.reference_error.is_some());
        with_reference += usize::from(r.best_cost.is_some());
        reference_ms += r.reference_ms.unwrap_or(0.0);
        if let Some(c) = r.cost_ratio {
            cost_ratios.push(c);
            b.cost_ratios.push(c);
        }
        let tol = 1e-4 * r.optimal.max(1.0);
        match r.length {
            Some(d) => {
                succeeded += 1;
                b.ok += 1;
                let ratio = BesideOptimum::new(d, r.optimal).ratio;
                ratios.push(ratio);
                b.ratios.push(ratio);
                if check && (d - r.optimal).abs() > tol {
                    mismatches += 1;
                    b.mismatches += 1;
                    failures.push(json!({"line": r.line, "length": d, "optimal": r.optimal}));
                }
            }
            None => {
                if check {
                    mismatches += 1;
                    b.mismatches += 1;
                }
                failures.push(json!({"line": r.line, "length": null, "optimal": r.optimal, "why": r.why}));
            }
        }
    }
    let n = rows.len();
    let query_times: Vec<f64> = rows.iter().map(|r| r.ms).collect();
    let median_ms = (!query_times.is_empty()).then(|| crate::experiment::Stats::median(&query_times));
    let mean = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    let max = |v: &[f64]| v.iter().copied().reduce(f64::max);
    let per_bucket: Vec<Value> = buckets
        .iter()
        .map(|(k, b)| {
            json!({"bucket": k, "scenarios": b.n, "answered": b.ok, "mismatches": b.mismatches,
                   "mean_ratio": mean(&b.ratios), "max_ratio": max(&b.ratios),
                   "mean_cost_ratio": mean(&b.cost_ratios), "worst_cost_ratio": max(&b.cost_ratios)})
        })
        .collect();
    failures.truncate(50);
    let rate = |k: usize| if n > 0 { k as f64 / n as f64 } else { 0.0 };
    json!({
        "kind": "scen",
        "file": meta.file,
        "maps": meta.maps,
        "algorithm": meta.algorithm,
        "moves": meta.moves,
        "label": colony_label(&meta.params),
        "pure": serde_json::from_value::<crate::aco::Params>(meta.params.clone()).ok().map(|p| p.is_pure()),
        "scenarios": n,
        "answered": succeeded,
        "mismatches": mismatches,
        "success_rate": rate(succeeded),
        "mean_ratio": mean(&ratios),
        "max_ratio": max(&ratios),
        "mean_cost_ratio": mean(&cost_ratios),
        "worst_cost_ratio": max(&cost_ratios),
        "cost_references": with_reference,
        "without_cost_reference": without_reference,
        "reference_ms_total": reference_ms,
        "elapsed_ms": meta.elapsed_ms,
        "query_ms_total": query_ms,
        "ms_per_query": if n > 0 { query_ms / n as f64 } else { 0.0 },
        // Queries over the wall time of the whole command (with the references and any parallel jobs),
        // not 1000 / ms_per_query.
        "queries_per_second": if meta.elapsed_ms > 0.0 { n as f64 / (meta.elapsed_ms / 1e3) } else { 0.0 },
        "max_query_ms": slowest_ms,
        "median_query_ms": median_ms,
        "within_1s_rate": rate(within_1s),
        "seed": meta.seed,
        "params": meta.params,
        "buckets": per_bucket,
        "failures": failures,
        "shard": [meta.shard.0, meta.shard.1],
        "queries": rows,
    })
}

/// The colony's name with its helpers ([`crate::aco::Params::label`]) of a `params` object;
/// `None` for the optimal baseline (null parameters).
fn colony_label(params: &Value) -> Option<String> {
    serde_json::from_value::<crate::aco::Params>(params.clone()).ok().map(|p| p.label())
}

/// The summary of [`scen_summary`] as text.
pub fn scen_text(v: &Value) -> String {
    let f = |k: &str| v[k].as_f64().unwrap_or(f64::NAN);
    let n = v["scenarios"].as_u64().unwrap_or(0);
    let maps: Vec<&str> =
        v["maps"].as_array().map(|m| m.iter().filter_map(Value::as_str).collect()).unwrap_or_default();
    let moves = v["moves"].as_str().and_then(|m| m.parse::<crate::map::Moves>().ok()).unwrap_or_default();
    let mut s = format!(
        "{} on {} ({}), {}: {n} scenarios\n",
        v["label"].as_str().or(v["algorithm"].as_str()).unwrap_or("?"),
        v["file"].as_str().unwrap_or("?"),
        maps.join(", "),
        moves.label()
    );
    s += &format!(
        "  answered {}/{n} ({:.1}%), mismatches {}, length ratio mean {:.4} max {:.4}\n",
        v["answered"],
        100.0 * f("success_rate"),
        v["mismatches"],
        f("mean_ratio"),
        f("max_ratio")
    );
    s += &format!(
        "  {:.1} ms in all, {:.3} ms per query (median {:.3}, slowest {:.1} ms), {:.0} queries/s of wall time; {:.0}/{n} answered within 1 s\n",
        f("elapsed_ms"),
        f("ms_per_query"),
        f("median_query_ms"),
        f("max_query_ms"),
        f("queries_per_second"),
        f("within_1s_rate") * n as f64
    );
    if v["cost_references"].as_u64().unwrap_or(0) > 0 || v["without_cost_reference"].as_u64().unwrap_or(0) > 0 {
        s += &format!(
            "  cost ratio (length + fuzzy weight over the best cost) mean {:.4} worst {:.4}; {} queries without a best cost (label budget), {:.1} ms on best costs\n",
            f("mean_cost_ratio"),
            f("worst_cost_ratio"),
            v["without_cost_reference"],
            f("reference_ms_total")
        );
    }
    for x in v["failures"].as_array().into_iter().flatten().take(10) {
        s += &format!("  line {}: length {} vs optimal {}\n", x["line"], x["length"], x["optimal"]);
    }
    s
}
