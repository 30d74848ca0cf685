//! The paper's experiments timed beside the optimal planner on the same map, in the same run.
//!
//! `acotc bench` prints the table that `docs/BENCHMARKS.md` records. Times are wall-clock on one
//! thread; every ratio compares two numbers measured by this same call.

use std::path::Path;
use std::time::Instant;

use serde::Serialize;

use crate::aco::{Params, Preset};
use crate::baseline;
use crate::experiment::{self, Summary};
use crate::map::{CSpace, GridMap, MapError, Moves, formats};

/// What the paper reports for one experiment (§5, Table 3).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct PaperFigures {
    /// Mean time per run in seconds.
    pub time_s: f64,
    /// Mean (Exp. 1, 2) or reported (Exp. 3) route cost.
    pub cost: f64,
    /// Runs out of 20 that found the best route, where the paper says.
    pub best_found: Option<usize>,
}

/// One row of the benchmark table.
#[derive(Clone, Debug, Serialize)]
pub struct BenchRow {
    /// Experiment name (`exp1` …), with `+smooth` when route smoothing was on.
    pub experiment: String,
    /// The map file's stem.
    pub map: String,
    /// The paper's figures.
    pub paper: PaperFigures,
    /// Our statistics over the seeded runs.
    pub summary: Summary,
    /// Mean time of one optimal (A*) query on the same map, in ms (averaged over many queries).
    pub astar_ms: f64,
    /// Mean ACO run time / mean A* time.
    pub time_ratio_to_astar: f64,
    /// Mean ant steps per run.
    pub mean_steps: f64,
    /// The movement rule of the runs and of A*.
    pub moves: Moves,
}

/// The experiments, their maps and the paper's figures.
pub fn cases() -> Vec<(Preset, &'static str, PaperFigures)> {
    let f = |time_s, cost, best_found| PaperFigures { time_s, cost, best_found };
    vec![
        (Preset::Exp1, "free50.json", f(53.99, 98.53, Some(8))),
        (Preset::Exp2, "free50.json", f(4.95, 97.97, Some(20))),
        (Preset::Exp3a, "cluttered50.json", f(88.0, 127.3, None)),
        (Preset::Exp3b, "cluttered50.json", f(12.14, 127.3, None)),
        (Preset::Exp3c, "cluttered50.json", f(12.08, 127.3, None)),
    ]
}

fn astar_ms(map: &GridMap) -> f64 {
    let cs = CSpace::new(map);
    let reps = 200;
    let t = Instant::now();
    for _ in 0..reps {
        std::hint::black_box(baseline::optimal(&cs, map.start(), map.target()));
    }
    t.elapsed().as_secs_f64() * 1e3 / f64::from(reps)
}

/// Runs every experiment `runs` times (seeds 1..=runs), with and without route smoothing.
///
/// - `maps`: the folder with the shipped maps.
/// - `runs`: seeded runs per experiment (the paper used 20).
/// - `moves`: the movement rule instead of the maps' own (theirs: `8`, no corner cutting).
/// - `log`: told what is running.
///
/// # Errors
/// A map that does not load, or one the planner cannot run on.
pub fn paper_benchmarks(
    maps: &Path,
    runs: usize,
    moves: Option<Moves>,
    log: &mut dyn FnMut(&str),
) -> Result<Vec<BenchRow>, anyhow::Error> {
    let mut rows = Vec::new();
    for (preset, file, paper) in cases() {
        let mut map = formats::load(&maps.join(file)).map_err(|e: MapError| anyhow::anyhow!(e))?;
        if let Some(rule) = moves {
            map.set_moves(rule);
        }
        for smooth in [false, true] {
            let params = Params { smooth, ..preset.params() };
            let name = format!("{}{}", preset.name(), if smooth { "+smooth" } else { "" });
            log(&format!("{name} on {file}: {runs} runs"));
            let astar = astar_ms(&map);
            let e = experiment::run_experiment(&map, &params, 1, runs, &mut ())?;
            let steps = e.runs.iter().map(|r| r.total_steps as f64).sum::<f64>() / e.runs.len().max(1) as f64;
            rows.push(BenchRow {
                experiment: name,
                map: file.trim_end_matches(".json").to_string(),
                paper,
                time_ratio_to_astar: e.summary.time_ms.mean / astar,
                astar_ms: astar,
                mean_steps: steps,
                summary: e.summary,
                moves: map.moves(),
            });
        }
    }
    Ok(rows)
}

/// The rows as a Markdown table, with the speed-up of SACOdm (Exp. 2) over SACO (Exp. 1).
pub fn markdown_table(rows: &[BenchRow]) -> String {
    let mut s = String::from(
        "| experiment | map | paper time s | our time ms (mean ± std) | A* ms | ACO / A* time | mean ant steps | paper cost | our cost mean (min) | length mean / median (optimum) | best found | optimum found |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let m = &r.summary;
        s += &format!(
            "| {} | {} | {:.2} | {:.3} ± {:.3} | {:.4} | {:.1} | {:.0} | {:.2} | {:.2} ({:.2}) | {:.2} / {:.2} ({:.2}) | {}/{}{} | {}/{} |\n",
            r.experiment,
            r.map,
            r.paper.time_s,
            m.time_ms.mean,
            m.time_ms.std,
            r.astar_ms,
            r.time_ratio_to_astar,
            r.mean_steps,
            r.paper.cost,
            m.cost.mean,
            m.cost.min,
            m.length.mean,
            m.median_length,
            m.optimal_length,
            m.best_found,
            m.succeeded,
            r.paper.best_found.map_or(String::new(), |b| format!(" (paper {b}/20)")),
            m.optimum_found,
            m.succeeded,
        );
    }
    let find = |n: &str| rows.iter().find(|r| r.experiment == n);
    if let (Some(a), Some(b)) = (find("exp1"), find("exp2")) {
        s += &format!(
            "\nSpeed-up SACOdm (Exp. 2) over SACO (Exp. 1): {:.1}× in time, {:.1}× in ant steps (paper: {:.1}×).\n",
            a.summary.time_ms.mean / b.summary.time_ms.mean,
            a.mean_steps / b.mean_steps,
            a.paper.time_s / b.paper.time_s
        );
    }
    if let (Some(a), Some(b)) = (find("exp3a"), find("exp3b")) {
        s += &format!(
            "Speed-up SACOdm (Exp. 3b) over SACO (Exp. 3a): {:.1}× in time (paper: {:.1}×).\n",
            a.summary.time_ms.mean / b.summary.time_ms.mean,
            a.paper.time_s / b.paper.time_s
        );
    }
    if let Some(r) = rows.first() {
        s += &format!("Every run and A* with {}.\n", r.moves.label());
    }
    s
}
