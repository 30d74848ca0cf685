//! `acotc merge FILE.json…`: joins the JSON outputs of `scen --shard K/N` or `compare --shard K/N`
//! into the summary one unsharded run prints. Each shard's JSON carries its rows (one
//! per query, or per run), so the merged summary is computed from every row, exactly.
//!
//! A scenario run and its merge share one summary ([`super::scen_report`]).

use std::collections::BTreeSet;
use std::io::Write;
use std::path::PathBuf;

use anyhow::anyhow;
use clap::Args;
use serde_json::{Value, json};

use super::scen_report::{QueryRow, ScenMeta, scen_summary, scen_text};
use super::{Failure, bad, io};
use crate::compare::{self, Comparison};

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
