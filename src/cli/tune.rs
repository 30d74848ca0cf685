//! `acotc tune SCEN… --out FILE`: searches the colony's parameters for the lowest mean
//! length ratio to the optimum on the scenario files' queries, within a mean planning time per
//! query, and writes them as a parameter file ([`crate::params_file`]) that `--params FILE` reads.
//!
//! The queries of each file (after `--limit` / `--sample`) are split: even indices train
//! (`scen --shard 0/2`), odd ones are held out (`scen --shard 1/2`); the held-out figures are
//! printed beside the training ones and are what `acotc scen FILE --params OUT --shard 1/2`
//! prints (the same evaluator, the same seeds).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

use anyhow::anyhow;
use clap::Args;
use serde_json::json;

use super::{Failure, bad, choice, io, limits};
use crate::aco::{Algorithm, Params};
use crate::error::ErrorKind;
use crate::map::formats;
use crate::params_file::{ParamsFile, Provenance};
use crate::tune::{self, Event, Figures, Query, QuerySet, TuneConfig};

/// `acotc tune`.
#[derive(Debug, Args)]
pub struct TuneArgs {
    /// Scenario files (Moving AI `.scen`), or folders of them (each `.scen` beside its map).
    #[arg(required = true)]
    pub scen: Vec<PathBuf>,
    /// The map of each scenario file, in order (one for all of them; by default the map each names).
    #[arg(long)]
    pub map: Vec<PathBuf>,
    /// Algorithms to search among (comma-separated; default all four).
    #[arg(long, value_delimiter = ',', value_parser = choice::<Algorithm>(Algorithm::ALL.map(Algorithm::name)))]
    pub algo: Vec<Algorithm>,
    /// Trials after the defaults. Accepted: [0, 10000].
    #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u32).range(0..=10_000))]
    pub trials: u32,
    /// Mean planning time per query must be at most this (ms; measured on this machine).
    #[arg(long, value_parser = limits::query_ms, help = limits::QUERY_MS.help("Mean planning time per query must be at most this many ms (measured)."))]
    pub budget_ms: Option<f64>,
    /// Instead of --budget-ms: at most F × the defaults' mean time per query, measured in this run.
    #[arg(long, value_name = "F", conflicts_with = "budget_ms", value_parser = limits::budget_factor, help = limits::BUDGET_FACTOR.help("Instead of --budget-ms: at most F × the defaults' mean time per query, measured in this run."))]
    pub budget_defaults: Option<f64>,
    /// Seed of the search and of the colonies (query i runs with seed + i, as in `acotc scen`).
    #[arg(long, default_value_t = 1, value_parser = limits::seed, help = format!("Seed of the search and of the colonies (query i runs with seed + i, as in `acotc scen`). Accepted: {}.", limits::SEED_RANGE))]
    pub seed: u64,
    /// Threads for the queries of a trial (default: every core); the figures are the same for any number. Accepted: [1, 65535].
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    pub jobs: Option<u16>,
    /// Before choosing, score the 5 best trials and the defaults again with N other colony seeds
    /// and choose by the mean over all seeds (0: the lowest first score wins). Accepted: [0, 20].
    #[arg(long, value_name = "N", default_value_t = tune::DEFAULT_CONFIRM as u32, value_parser = clap::value_parser!(u32).range(0..=20))]
    pub confirm: u32,
    /// Use only the first N queries of each file.
    #[arg(long, value_parser = limits::queries, help = limits::QUERIES.help("Use only the first N queries of each file."))]
    pub limit: Option<usize>,
    /// Use N queries spread evenly over each file.
    #[arg(long, conflicts_with = "limit", value_parser = limits::queries, help = limits::QUERIES.help("Use N queries spread evenly over each file."))]
    pub sample: Option<usize>,
    /// Where to write the parameter file.
    #[arg(long)]
    pub out: PathBuf,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// No per-trial lines on stderr.
    #[arg(long)]
    pub quiet: bool,
    /// Search pure colonies only (the ants alone): trial 0 is the default algorithm's pure
    /// settings, and every candidate keeps every helper off (no corridor search radius to search).
    #[arg(long)]
    pub pure: bool,
    /// Movement rule of the maps: 8 (Moving AI's, the default), 8-corner or 4; with a rule other
    /// than 8 each query's optimum is the exact one under it.
    #[arg(long, value_parser = super::described::<crate::map::Moves>(crate::map::Moves::ALL.map(|m| (m.name(), m.describe()))))]
    pub moves: Option<crate::map::Moves>,
}

/// The scenario files named, folders expanded (their `.scen` files, sorted).
fn scen_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, Failure> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let rd = std::fs::read_dir(p).map_err(|e| bad(anyhow!("{}: {e}", p.display())))?;
            let mut v: Vec<PathBuf> = rd
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|x| x == "scen"))
                .collect();
            if v.is_empty() {
                return Err(bad(anyhow!("{}: no .scen file in this folder", p.display())));
            }
            v.sort();
            out.extend(v);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

/// Loads the queries of every file with its map (`--limit` / `--sample` as in `acotc scen`).
fn load_queries(a: &TuneArgs, files: &[PathBuf]) -> Result<QuerySet, Failure> {
    if a.map.len() > 1 && a.map.len() != files.len() {
        return Err(bad(anyhow!(
            "{} --map for {} scenario files: give one map for each, or one for all",
            a.map.len(),
            files.len()
        )));
    }
    let mut set = QuerySet::default();
    for (k, file) in files.iter().enumerate() {
        let scens = super::interop::choose(formats::scen::load(file).map_err(bad)?, a.limit, a.sample);
        let Some(first) = scens.first() else {
            return Err(bad(anyhow!("{}: no queries", file.display())));
        };
        let path = match a.map.get(k).or(a.map.first()) {
            Some(p) => p.clone(),
            None => super::interop::find_map(file, &first.map)?,
        };
        let mut map = formats::load(&path).map_err(bad)?;
        if let Some(rule) = a.moves {
            map.set_moves(rule);
        }
        let cs = crate::map::CSpace::new(&map);
        for (i, s) in scens.iter().enumerate() {
            crate::tune::eval::check_scenario_size(s, file, &map, &path.display().to_string()).map_err(bad)?;
            let optimal = super::interop::rule_optimum(&cs, s);
            set.queries.push(Query { optimal, ..Query::from_scenario(k, i, s) });
        }
        set.maps.push((path, map));
    }
    Ok(set)
}

/// One line about a trial.
fn trial_line(t: &tune::Trial, best: usize, budget: Option<f64>) -> String {
    let p = &t.params;
    let f = &t.figures;
    format!(
        "trial {:>3}{} {:<6} ants {:>2} epochs {:>2} α {:.2} β {:.2} decay {:.2} ρ {:.2} γ {:>2} ls {} esc {:>2}: ratio {} ({}/{}), score {:.4}, {:.3} ms/query{} (best: trial {best})",
        t.number,
        if t.number == 0 { " (defaults)" } else { "" },
        p.algorithm.name(),
        p.ants,
        p.epochs,
        p.alpha,
        p.effective_beta(),
        p.beta_decay,
        p.rho,
        p.effective_gamma(),
        p.local_search,
        p.escape_scale,
        f.mean_ratio.map_or("-".to_string(), |r| format!("{r:.4}")),
        f.answered,
        f.queries,
        f.score,
        f.mean_ms,
        if budget.is_some() && !t.within_budget { " OVER BUDGET" } else { "" },
    )
}

fn figures_json(f: &Figures) -> serde_json::Value {
    json!({"queries": f.queries, "answered": f.answered, "mean_ratio": f.mean_ratio, "mean_ms": f.mean_ms,
           "mean_steps": f.mean_steps, "score": f.score})
}

/// `100 × (1 − (tuned − 1) / (defaults − 1))`: how much closer to the optimum, in %.
fn closer(tuned: &Figures, defaults: &Figures) -> Option<f64> {
    let (t, d) = (tuned.mean_ratio?, defaults.mean_ratio?);
    (d > 1.0 + 1e-12).then(|| 100.0 * (1.0 - (t - 1.0) / (d - 1.0)))
}

fn reproduce(a: &TuneArgs, set: &QuerySet, files: &[PathBuf]) -> Vec<String> {
    let pick = match (a.limit, a.sample) {
        (Some(n), _) => format!(" --limit {n}"),
        (_, Some(n)) => format!(" --sample {n}"),
        _ => String::new(),
    };
    files
        .iter()
        .zip(&set.maps)
        .map(|(f, (m, _))| {
            format!(
                "acotc scen {} --map {} --params {} --seed {}{pick}{} --shard 1/2",
                f.display(),
                m.display(),
                a.out.display(),
                a.seed,
                a.moves.map_or(String::new(), |r| format!(" --moves {r}"))
            )
        })
        .collect()
}

/// Runs `acotc tune`.
///
/// # Errors
/// Bad input (exit 2) for unreadable files or options; cancelled (exit 130) after Ctrl-C, with
/// the best parameters so far written.
pub fn tune(a: TuneArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let files = scen_files(&a.scen)?;
    let set = load_queries(&a, &files)?;
    let (train, held) = set.split();
    if train.queries.is_empty() || held.queries.is_empty() {
        return Err(bad(anyhow!(
            "need at least two queries (one to train on, one held out); have {}",
            set.queries.len()
        )));
    }
    let cfg = TuneConfig {
        algorithms: a.algo.clone(),
        trials: a.trials as usize,
        budget_ms: a.budget_ms,
        budget_defaults: a.budget_defaults,
        seed: a.seed,
        jobs: super::batch::jobs(a.jobs),
        confirm: a.confirm as usize,
        pure: a.pure,
    };
    let cancel = super::interrupt::on_ctrl_c("tune: Ctrl-C: dropping the running trial, keeping the best so far");
    if !a.quiet {
        eprintln!(
            "tune{}: {} training and {} held-out queries from {} scenario file(s), {} trials, budget {}, seed {}",
            if a.pure { " (pure colonies)" } else { "" },
            train.queries.len(),
            held.queries.len(),
            files.len(),
            cfg.trials,
            match (a.budget_ms, a.budget_defaults) {
                (Some(b), _) => format!("{b} ms per query"),
                (None, Some(f)) => format!("{f} × the defaults' time per query"),
                (None, None) => "none".into(),
            },
            a.seed
        );
    }
    let quiet = a.quiet;
    let mut progress = |e: Event<'_>| {
        if let Event::Trial { trial, best } = e
            && !quiet
        {
            eprintln!("{}", trial_line(trial, best.number, cfg.budget_ms.or(cfg.budget_defaults)));
        }
    };
    let report = tune::tune(&train, &cfg, &cancel, &mut progress)
        .ok_or_else(|| Failure::new(ErrorKind::Cancelled, anyhow!("cancelled before the defaults were measured")))?;
    let cancelled = report.cancelled || cancel.load(Ordering::Relaxed);
    // The held-out split: the chosen parameters and the defaults, with the same evaluator.
    let held_out = |p: &Params| {
        (!cancelled)
            .then(|| tune::search::evaluate_figures(&held, p, cfg.seed, cfg.jobs, &cancel, &mut |_| {}))
            .flatten()
    };
    let chosen_held = held_out(&report.chosen.params);
    let defaults_held = if report.chosen.number == 0 { chosen_held } else { held_out(&report.defaults.params) };
    let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let provenance = Provenance {
        tool: "acotc tune".into(),
        acotc_version: env!("CARGO_PKG_VERSION").into(),
        created_unix: now,
        scenarios: files.iter().map(|f| f.display().to_string()).collect(),
        maps: set.maps.iter().map(|(p, _)| p.display().to_string()).collect(),
        seed: a.seed,
        trials: report.trials.len(),
        budget_ms: report.budget_ms,
        training: Some(report.chosen.figures.to_split()),
        held_out: chosen_held.map(Figures::to_split),
        defaults_training: Some(report.defaults.figures.to_split()),
        defaults_held_out: defaults_held.map(Figures::to_split),
        reproduce: reproduce(&a, &set, &files),
    };
    let mut file_params = report.chosen.params.clone();
    file_params.keep_routes = false;
    ParamsFile::new(file_params, Some(provenance.clone())).save(&a.out).map_err(bad)?;
    let why = report.why();
    if a.json {
        let v = json!({
            "kind": "tune",
            "moves": a.moves.unwrap_or_default(),
            "out": a.out.display().to_string(),
            "trials": report.trials.iter().map(|t| json!({"trial": t.number, "params": t.params,
                "training": figures_json(&t.figures), "within_budget": t.within_budget,
                "confirmed_scores": t.confirmed})).collect::<Vec<_>>(),
            "confirm_seeds": cfg.confirm,
            "confirmed_trials": report.confirmed,
            "defaults_confirmed_scores": report.defaults.confirmed,
            "chosen_trial": report.chosen.number,
            "why": why,
            "params": report.chosen.params,
            "training": figures_json(&report.chosen.figures),
            "held_out": chosen_held.as_ref().map(figures_json),
            "defaults_training": figures_json(&report.defaults.figures),
            "defaults_held_out": defaults_held.as_ref().map(figures_json),
            "closer_training_percent": closer(&report.chosen.figures, &report.defaults.figures),
            "closer_held_out_percent": chosen_held.zip(defaults_held).and_then(|(c, d)| closer(&c, &d)),
            "budget_ms": report.budget_ms,
            "cancelled": cancelled,
            "reproduce": provenance.reproduce,
        });
        writeln!(out, "{v}").map_err(io)?;
    } else {
        write_text(out, &report, chosen_held, defaults_held, &why, &a.out, &provenance.reproduce).map_err(io)?;
    }
    if cancelled || cancel.load(Ordering::Relaxed) {
        return Err(Failure::new(
            ErrorKind::Cancelled,
            anyhow!("cancelled after {} trials; the best so far is in {}", report.trials.len(), a.out.display()),
        ));
    }
    Ok(())
}

fn write_text(
    out: &mut dyn Write,
    report: &tune::TuneReport,
    chosen_held: Option<Figures>,
    defaults_held: Option<Figures>,
    why: &str,
    path: &Path,
    reproduce: &[String],
) -> std::io::Result<()> {
    let c = &report.chosen;
    writeln!(out, "chosen: trial {} ({}); {why}", c.number, c.params.algorithm.name())?;
    let cell = |f: Option<&Figures>| match f {
        Some(f) => format!(
            "ratio {} ({}/{}) {:.3} ms",
            f.mean_ratio.map_or("-".into(), |r| format!("{r:.4}")),
            f.answered,
            f.queries,
            f.mean_ms
        ),
        None => "not measured (cancelled)".into(),
    };
    writeln!(out, "  {:<9} {:<34} held-out", "", "training")?;
    writeln!(out, "  {:<9} {:<34} {}", "defaults", cell(Some(&report.defaults.figures)), cell(defaults_held.as_ref()))?;
    writeln!(out, "  {:<9} {:<34} {}", "tuned", cell(Some(&c.figures)), cell(chosen_held.as_ref()))?;
    let pct = |x: Option<f64>| x.map_or("-".into(), |v| format!("{v:.1} %"));
    writeln!(
        out,
        "  closer to the optimum (mean ratio − 1): training {}, held-out {}",
        pct(closer(&c.figures, &report.defaults.figures)),
        pct(chosen_held.zip(defaults_held).and_then(|(t, d)| closer(&t, &d)))
    )?;
    writeln!(out, "wrote {}", path.display())?;
    for r in reproduce {
        writeln!(out, "  held-out figures again: {r}")?;
    }
    Ok(())
}
