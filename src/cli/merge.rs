//! `acotc merge FILE.json…`: joins the JSON outputs of `scen --shard K/N` or `compare --shard K/N`
//! into the summary one unsharded run prints (issue 9). Each shard's JSON carries its rows (one
//! per query, or per run), so the merged summary is computed from every row, exactly.
//!
//! The summary of `acotc scen` is built here too ([`scen_summary`]), so a run and a merge share it.

use std::collections::{BTreeMap, BTreeSet};
use std::io::Write;
use std::path::PathBuf;

use anyhow::anyhow;
use clap::Args;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::{Failure, bad, io};
use crate::compare::{self, Comparison};
use crate::experiment::BesideOptimum;

/// `acotc merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shard outputs (`--json` of `scen --shard K/N` or `compare --shard K/N`), one per shard.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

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

/// Runs `acotc merge`.
///
/// # Errors
/// Bad input (exit 2): an unreadable file, outputs of different runs, a shard missing or twice.
pub fn merge(a: MergeArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let mut docs = Vec::new();
    for p in &a.files {
        let text = std::fs::read_to_string(p).map_err(|e| bad(anyhow!("{}: {e}", p.display())))?;
        let line = text.lines().rev().find(|l| l.trim_start().starts_with('{')).unwrap_or("");
        let v: Value = serde_json::from_str(line)
            .map_err(|e| bad(anyhow!("{}: not the JSON output of scen or compare: {e}", p.display())))?;
        docs.push((p.display().to_string(), v));
    }
    check_shards(&docs)?;
    let kind = |v: &Value| {
        if v.get("algorithms").is_some() {
            "compare"
        } else if v.get("queries").is_some() {
            "scen"
        } else {
            "?"
        }
    };
    let first = kind(&docs[0].1);
    if let Some((p, _)) = docs.iter().find(|(_, v)| kind(v) != first || first == "?") {
        return Err(bad(anyhow!("{p}: not a shard of the same kind of run (scen or compare --json) as the others")));
    }
    if first == "scen" {
        let (meta, rows) = merge_scen(&docs)?;
        let v = scen_summary(&meta, &rows);
        if a.json { writeln!(out, "{v}") } else { write!(out, "{}", scen_text(&v)) }.map_err(io)?;
        return if meta.algorithm == "optimal" && v["mismatches"].as_u64().unwrap_or(0) > 0 {
            Err(super::no_route(anyhow!("{} optimal lengths do not match the file", v["mismatches"])))
        } else {
            Ok(())
        };
    }
    let c = merge_compare(&docs)?;
    // The shards' significance level (they were run alike), the pairs tested on every run.
    let alpha = docs[0].1["alpha"].as_f64().unwrap_or(crate::compare::DEFAULT_ALPHA);
    if a.json {
        let mut v = serde_json::to_value(&c).map_err(|e| bad(anyhow!(e)))?;
        v["kind"] = json!("compare");
        v["shard"] = json!([0, 1]);
        super::compare::add_pairs(&mut v, &c, alpha)?;
        writeln!(out, "{v}").map_err(io)?;
    } else {
        write!(out, "{}", super::compare::table_at(&c, alpha)).map_err(io)?;
    }
    Ok(())
}

/// Every shard `K/N` of one `N` once.
fn check_shards(docs: &[(String, Value)]) -> Result<(), Failure> {
    let mut seen = BTreeSet::new();
    let mut of = None;
    for (p, v) in docs {
        let s = &v["shard"];
        let (k, n) = match (s[0].as_u64(), s[1].as_u64()) {
            (Some(k), Some(n)) => (k, n),
            _ => return Err(bad(anyhow!("{p}: no \"shard\" field: not the --json output of scen or compare"))),
        };
        if *of.get_or_insert(n) != n {
            return Err(bad(anyhow!("{p}: shard {k}/{n}, but another file is a shard of {}", of.unwrap_or(n))));
        }
        if !seen.insert(k) {
            return Err(bad(anyhow!("{p}: shard {k}/{n} is given twice")));
        }
    }
    let n = of.unwrap_or(1);
    if let Some(k) = (0..n).find(|k| !seen.contains(k)) {
        return Err(bad(anyhow!("shard {k}/{n} is missing")));
    }
    Ok(())
}

fn same(docs: &[(String, Value)], keys: &[&str]) -> Result<(), Failure> {
    let v0 = &docs[0].1;
    for (p, v) in &docs[1..] {
        if let Some(k) = keys.iter().find(|k| v[**k] != v0[**k]) {
            return Err(bad(anyhow!("{p}: its \"{k}\" differs from {}'s: not a shard of the same run", docs[0].0)));
        }
    }
    Ok(())
}

fn merge_scen(docs: &[(String, Value)]) -> Result<(ScenMeta, Vec<QueryRow>), Failure> {
    same(docs, &["file", "algorithm", "seed", "params", "moves"])?;
    let mut rows = Vec::new();
    let mut maps = BTreeSet::new();
    let mut elapsed_ms = 0.0;
    for (p, v) in docs {
        let r: Vec<QueryRow> = serde_json::from_value(v["queries"].clone())
            .map_err(|e| bad(anyhow!("{p}: its \"queries\" do not read: {e}")))?;
        rows.extend(r);
        maps.extend(v["maps"].as_array().into_iter().flatten().filter_map(Value::as_str).map(String::from));
        elapsed_ms += v["elapsed_ms"].as_f64().unwrap_or(0.0);
    }
    let v0 = &docs[0].1;
    let meta = ScenMeta {
        file: v0["file"].as_str().unwrap_or_default().to_string(),
        maps: maps.into_iter().collect(),
        algorithm: v0["algorithm"].as_str().unwrap_or_default().to_string(),
        seed: v0["seed"].as_u64().unwrap_or_default(),
        params: v0["params"].clone(),
        elapsed_ms,
        shard: (0, 1),
        moves: v0["moves"].as_str().and_then(|m| m.parse().ok()).unwrap_or_default(),
    };
    Ok((meta, rows))
}

fn merge_compare(docs: &[(String, Value)]) -> Result<Comparison, Failure> {
    same(docs, &["map", "start", "target", "seed", "runs_per_algorithm", "params", "moves"])?;
    let mut parts = Vec::new();
    for (p, v) in docs {
        let c: Comparison = serde_json::from_value(v.clone()).map_err(|e| bad(anyhow!("{p}: does not read: {e}")))?;
        parts.push(c);
    }
    let mut whole = parts[0].clone();
    whole.algorithms = parts[0]
        .algorithms
        .iter()
        .map(|a| {
            let rows = parts
                .iter()
                .flat_map(|c| c.algorithms.iter().filter(|b| b.algorithm == a.algorithm))
                .flat_map(|b| b.run_rows.iter().cloned())
                .collect();
            compare::AlgorithmResult { label: a.label.clone(), pure: a.pure, ..compare::summarise(&a.algorithm, rows) }
        })
        .collect();
    Ok(whole)
}
