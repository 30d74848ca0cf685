//! The paper's experiments timed beside the optimal planner on the same map, in the same run.
//!
//! `acotc bench` prints the table that `docs/BENCHMARKS.md` records. Times are wall-clock on one
//! thread; every ratio compares two numbers measured by this same call.

use std::path::Path;
use std::time::Instant;

use serde::Serialize;

use crate::aco::{Algorithm, Params, Preset};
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
    /// Ant steps per second of run time (all runs' steps over all runs' time), in millions.
    pub steps_per_s_m: f64,
    /// The movement rule of the runs and of A*.
    pub moves: Moves,
}

/// One row of the walk-speed table: a pure colony's ant steps per second beside the same colony
/// walking without heading persistence (the walk of the paper's presets and of the colonies
/// before the pure settings), both measured in the same call on the same map and seeds.
#[derive(Clone, Debug, Serialize)]
pub struct WalkSpeedRow {
    /// The colony's label (`MMAS (pure)` …).
    pub colony: String,
    /// The map file's stem.
    pub map: String,
    /// Seeded runs of each.
    pub runs: usize,
    /// The pure colony's ant steps per second, in millions.
    pub pure_steps_per_s_m: f64,
    /// The same settings without heading persistence, in millions of steps per second.
    pub plain_steps_per_s_m: f64,
    /// `pure_steps_per_s_m / plain_steps_per_s_m`: ≥ 1 when the pure walk is at least as fast
    /// per ant step.
    pub ratio: f64,
}

/// The whole `bench` result: the paper's experiments and the walk's speed.
#[derive(Clone, Debug, Serialize)]
pub struct Bench {
    /// The paper's experiments beside A*.
    pub experiments: Vec<BenchRow>,
    /// Ant steps per second of the pure colonies against the walk without heading persistence.
    pub walk_speed: Vec<WalkSpeedRow>,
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

/// Ant steps per second (millions) over a batch: all runs' steps over all runs' time.
fn steps_per_s_m(e: &experiment::Experiment) -> f64 {
    let steps: f64 = e.runs.iter().map(|r| r.total_steps as f64).sum();
    let ms: f64 = e.runs.iter().map(|r| r.elapsed_ms).sum();
    if ms > 0.0 { steps / ms / 1e3 } else { 0.0 }
}

/// A shipped map, under `moves` instead of its own rule when given.
fn load_map(maps: &Path, file: &str, moves: Option<Moves>) -> Result<GridMap, anyhow::Error> {
    let mut map = formats::load(&maps.join(file)).map_err(|e: MapError| anyhow::anyhow!(e))?;
    if let Some(rule) = moves {
        map.set_moves(rule);
    }
    Ok(map)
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
        let map = load_map(maps, file, moves)?;
        for smooth in [false, true] {
            let params = Params { smooth, ..preset.params() };
            let name = format!("{}{}", preset.name(), if smooth { "+smooth" } else { "" });
            log(&format!("{name} on {file}: {runs} runs"));
            let astar = astar_ms(&map);
            let e = experiment::run_experiment(&map, &params, 1, runs, &mut ())?;
            let steps = e.runs.iter().map(|r| r.total_steps as f64).sum::<f64>() / e.runs.len().max(1) as f64;
            rows.push(BenchRow {
                steps_per_s_m: steps_per_s_m(&e),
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

/// The walk's speed: each algorithm's pure colony (`Params::pure`) against the same settings
/// without heading persistence, `runs` seeds each, on the two maps of the paper's experiments.
///
/// # Errors
/// A map that does not load, or one the planner cannot run on.
pub fn walk_speed(
    maps: &Path,
    runs: usize,
    moves: Option<Moves>,
    log: &mut dyn FnMut(&str),
) -> Result<Vec<WalkSpeedRow>, anyhow::Error> {
    let mut rows = Vec::new();
    for file in ["free50.json", "cluttered50.json"] {
        let map = load_map(maps, file, moves)?;
        for algorithm in Algorithm::ALL {
            let pure = Params::pure(algorithm);
            let plain = Params { persistence: 0.0, ..pure.clone() };
            log(&format!("walk speed: {} on {file}: {runs} runs each", pure.label()));
            // Interleaved seed by seed, so a change in the machine's speed hits both alike.
            let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
            for seed in 1..=runs as u64 {
                for (params, acc) in [(&pure, &mut a), (&plain, &mut b)] {
                    let e = experiment::run_experiment_beside(&map, params, seed, 1, 1, None, &mut ())?;
                    acc[0] += e.runs.iter().map(|r| r.total_steps as f64).sum::<f64>();
                    acc[1] += e.runs.iter().map(|r| r.elapsed_ms).sum::<f64>();
                }
            }
            let rate = |acc: [f64; 2]| if acc[1] > 0.0 { acc[0] / acc[1] / 1e3 } else { 0.0 };
            let (a, b) = (rate(a), rate(b));
            rows.push(WalkSpeedRow {
                colony: pure.label(),
                map: file.trim_end_matches(".json").to_string(),
                runs,
                pure_steps_per_s_m: a,
                plain_steps_per_s_m: b,
                ratio: if b > 0.0 { a / b } else { 0.0 },
            });
        }
    }
    Ok(rows)
}

/// The walk-speed rows as a Markdown table.
pub fn walk_speed_table(rows: &[WalkSpeedRow]) -> String {
    let mut s = String::from(
        "| colony | map | runs | ant steps/s, pure (M) | without heading persistence (M) | pure / without |\n|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s += &format!(
            "| {} | {} | {} | {:.2} | {:.2} | {:.2} |\n",
            r.colony, r.map, r.runs, r.pure_steps_per_s_m, r.plain_steps_per_s_m, r.ratio
        );
    }
    s
}

/// The rows as a Markdown table, with the speed-up of SACOdm (Exp. 2) over SACO (Exp. 1).
pub fn markdown_table(rows: &[BenchRow]) -> String {
    let mut s = String::from(
        "| experiment | map | paper time s | our time ms (mean ± std) | A* ms | ACO / A* time | mean ant steps | ant steps/s (M) | paper cost | our cost mean (min) | length mean / median (optimum) | best found | optimum found |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let m = &r.summary;
        s += &format!(
            "| {} | {} | {:.2} | {:.3} ± {:.3} | {:.4} | {:.1} | {:.0} | {:.2} | {:.2} | {:.2} ({:.2}) | {:.2} / {:.2} ({:.2}) | {}/{}{} | {}/{} |\n",
            r.experiment,
            r.map,
            r.paper.time_s,
            m.time_ms.mean,
            m.time_ms.std,
            r.astar_ms,
            r.time_ratio_to_astar,
            r.mean_steps,
            r.steps_per_s_m,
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
