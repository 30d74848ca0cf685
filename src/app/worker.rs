//! Worker threads: colony runs and experiment batches, reporting over a channel.
//!
//! The UI thread never waits: it polls the channel once per frame. Every message carries the
//! generation number of the job that sent it, so messages of a job the user has replaced are
//! dropped.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Sender;
use std::time::{Duration, Instant};

/// Maps up to this many cells send a pheromone snapshot with every epoch; bigger maps at most
/// every [`SNAPSHOT_PERIOD`].
pub const SNAPSHOT_EVERY_EPOCH: usize = 128 * 128;
/// The shortest interval between two pheromone snapshots of a big map (about 10 Hz).
pub const SNAPSHOT_PERIOD: Duration = Duration::from_millis(100);

use crate::aco::{Algorithm, Colony, Control, EpochRecord, Observer, Params, PlanError, RunResult};
use crate::baseline::{self, Optimal};
use crate::compare::{self, CompareOptions, Comparison};
use crate::experiment::{self, Experiment, Progress, RunSummary, SeededRng};
use crate::fuzzy::{CostParts, PathCost};
use crate::map::{CSpace, GridMap};

/// A colony kept between "Step one epoch" presses, with its generator.
pub struct StepSession {
    /// The colony, pheromone included.
    pub colony: Colony,
    /// The generator, so stepping is reproducible from the seed.
    pub rng: SeededRng,
    /// Epochs stepped so far.
    pub epochs_done: usize,
}

/// A finished colony run.
pub struct RunDone {
    /// The run's outcome.
    pub result: Result<RunResult, PlanError>,
    /// The pheromone per cell after the run (empty when the colony could not be built).
    pub pheromone: Vec<f64>,
    /// The shortest route under the same rules, when one exists.
    pub optimal: Option<Optimal>,
    /// The shortest route's fuzzy cost (length + fuzzy weight, at the run's k).
    pub optimal_cost: Option<CostParts>,
    /// Wall time of the colony run.
    pub elapsed_ms: f64,
    /// The colony to step on, for a step.
    pub session: Option<StepSession>,
}

/// What a worker reports.
pub enum Msg {
    /// One epoch of the current run finished, with a pheromone snapshot when one is due.
    Epoch(u64, Box<EpochRecord>, Option<Vec<f64>>),
    /// The run finished.
    RunDone(u64, Box<RunDone>),
    /// `done` of `total` runs of an experiment batch finished.
    ExpProgress(u64, usize, usize),
    /// The batch finished (possibly cancelled: then it holds the finished runs).
    ExpDone(u64, Box<Result<Vec<(Algorithm, Experiment)>, String>>),
    /// The comparison finished (possibly cancelled: then it holds the finished runs).
    CompareDone(u64, Box<Result<Comparison, String>>),
    /// The ablation finished (possibly cancelled: then it holds the finished runs).
    AblationDone(u64, Box<Result<compare::Ablation, String>>),
}

/// Sends every epoch and stops when asked.
struct RunObserver {
    tx: Sender<Msg>,
    ctx: egui::Context,
    cancel: Arc<AtomicBool>,
    generation: u64,
    offset: usize,
    stop_after: Option<usize>,
    seen: usize,
    pheromone: PheromoneSnapshots,
}

/// Copies of the colony's pheromone field for the live heat map: every epoch on small maps,
/// at most [`SNAPSHOT_PERIOD`] apart on big ones (the colony hands the field over after each
/// epoch's update through [`Observer::pheromone`]).
#[derive(Default)]
pub struct PheromoneSnapshots {
    pending: Option<Vec<f64>>,
    last_sent: Option<Instant>,
}

impl PheromoneSnapshots {
    /// Keeps a copy of `tau` when one is due.
    pub fn offer(&mut self, tau: &[f64]) {
        let due = tau.len() <= SNAPSHOT_EVERY_EPOCH || self.last_sent.is_none_or(|t| t.elapsed() >= SNAPSHOT_PERIOD);
        if due {
            self.last_sent = Some(Instant::now());
            self.pending = Some(tau.to_vec());
        }
    }

    /// The copy kept since the last call, if any.
    pub fn take(&mut self) -> Option<Vec<f64>> {
        self.pending.take()
    }
}

impl Observer for RunObserver {
    fn pheromone(&mut self, _epoch: usize, tau: &[f64]) {
        self.pheromone.offer(tau);
    }

    fn epoch(&mut self, record: &EpochRecord) -> Control {
        let mut r = record.clone();
        r.epoch += self.offset;
        let snapshot = self.pheromone.take();
        let _ = self.tx.send(Msg::Epoch(self.generation, Box::new(r), snapshot));
        self.ctx.request_repaint();
        self.seen += 1;
        if self.cancel.load(Ordering::Relaxed) || self.stop_after.is_some_and(|n| self.seen >= n) {
            Control::Stop
        } else {
            Control::Continue
        }
    }

    fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

/// What a run job needs.
pub struct RunJob {
    /// The map (start, target, radius included).
    pub map: GridMap,
    /// The colony's parameters.
    pub params: Params,
    /// The seed of a fresh run.
    pub seed: u64,
    /// A colony to go on stepping; `None` starts afresh.
    pub session: Option<StepSession>,
    /// Stop after one epoch and hand the colony back.
    pub step: bool,
}

/// Starts a colony run on its own thread.
pub fn spawn_run(ctx: egui::Context, job: RunJob, tx: Sender<Msg>, cancel: Arc<AtomicBool>, generation: u64) {
    std::thread::spawn(move || {
        let RunJob { map, params, seed, session, step } = job;
        let (mut colony, mut rng, offset) = match session {
            Some(s) => (s.colony, s.rng, s.epochs_done),
            None => match Colony::new(&map, &params) {
                Ok(c) => (c, experiment::rng(seed), 0),
                Err(e) => {
                    let done = RunDone {
                        result: Err(e),
                        pheromone: Vec::new(),
                        optimal: None,
                        optimal_cost: None,
                        elapsed_ms: 0.0,
                        session: None,
                    };
                    let _ = tx.send(Msg::RunDone(generation, Box::new(done)));
                    ctx.request_repaint();
                    return;
                }
            },
        };
        let mut obs = RunObserver {
            tx: tx.clone(),
            ctx: ctx.clone(),
            cancel,
            generation,
            offset,
            stop_after: step.then_some(1),
            seen: 0,
            pheromone: PheromoneSnapshots::default(),
        };
        let t0 = Instant::now();
        let result = colony.run(map.start(), &mut rng, &mut obs);
        let elapsed_ms = t0.elapsed().as_secs_f64() * 1e3;
        let optimal = baseline::optimal(&CSpace::new(&map), map.start(), map.target());
        let d0 = crate::map::distance(map.start(), map.target());
        let optimal_cost = optimal.as_ref().map(|o| PathCost::paper(params.k).evaluate(&o.path, d0));
        let pheromone = colony.pheromone().to_vec();
        let session = step.then(|| StepSession { colony, rng, epochs_done: offset + obs.seen });
        let done = RunDone { result, pheromone, optimal, optimal_cost, elapsed_ms, session };
        let _ = tx.send(Msg::RunDone(generation, Box::new(done)));
        ctx.request_repaint();
    });
}

/// Reports batch progress and passes on Cancel.
struct BatchProgress {
    tx: Sender<Msg>,
    ctx: egui::Context,
    cancel: Arc<AtomicBool>,
    generation: u64,
    offset: usize,
    total: usize,
}

impl Progress for BatchProgress {
    fn run_done(&mut self, done: usize, _total: usize, _run: Option<&RunSummary>) {
        let _ = self.tx.send(Msg::ExpProgress(self.generation, self.offset + done, self.total));
        self.ctx.request_repaint();
    }

    fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

/// What a batch job needs.
pub struct BatchJob {
    /// The map.
    pub map: GridMap,
    /// The parameters (the algorithm is replaced by each of `algorithms`).
    pub params: Params,
    /// One experiment per algorithm, in this order.
    pub algorithms: Vec<Algorithm>,
    /// First seed.
    pub seed: u64,
    /// Runs per algorithm.
    pub runs: usize,
    /// Threads.
    pub jobs: usize,
}

/// Starts an experiment batch on its own thread.
pub fn spawn_batch(ctx: egui::Context, job: BatchJob, tx: Sender<Msg>, cancel: Arc<AtomicBool>, generation: u64) {
    std::thread::spawn(move || {
        let total = job.runs * job.algorithms.len();
        let mut out = Vec::new();
        let mut error = None;
        for (i, &alg) in job.algorithms.iter().enumerate() {
            if cancel.load(Ordering::Relaxed) {
                break;
            }
            let mut params = job.params.clone();
            params.algorithm = alg;
            params.keep_routes = false;
            let mut progress = BatchProgress {
                tx: tx.clone(),
                ctx: ctx.clone(),
                cancel: cancel.clone(),
                generation,
                offset: i * job.runs,
                total,
            };
            match experiment::run_experiment_jobs(&job.map, &params, job.seed, job.runs, job.jobs, &mut progress) {
                Ok(e) => out.push((alg, e)),
                Err(e) => {
                    error = Some(format!("{}: {e}", alg.name()));
                    break;
                }
            }
        }
        let result = match error {
            Some(e) => Err(e),
            None => Ok(out),
        };
        let _ = tx.send(Msg::ExpDone(generation, Box::new(result)));
        ctx.request_repaint();
    });
}

/// Which comparison a worker runs ([`spawn_comparison`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ComparisonJob {
    /// The colonies side by side ([`compare::compare`]), reported as [`Msg::CompareDone`].
    Colonies,
    /// The ablation ladders ([`compare::ablation`]), reported as [`Msg::AblationDone`].
    Ablation,
}

/// Starts `job` over `options`' algorithms on its own thread (which runs `options.jobs` threads
/// of its own), reporting every finished run as progress and the result when it ends (possibly
/// cancelled: then it holds the finished runs).
pub fn spawn_comparison(
    ctx: egui::Context,
    map: GridMap,
    options: CompareOptions,
    job: ComparisonJob,
    tx: Sender<Msg>,
    cancel: Arc<AtomicBool>,
    generation: u64,
) {
    std::thread::spawn(move || {
        let on_run = |done: usize, total: usize, _: Algorithm, _: &compare::CompareRun| {
            let _ = tx.send(Msg::ExpProgress(generation, done, total));
            ctx.request_repaint();
        };
        let cancelled = || cancel.load(Ordering::Relaxed);
        let msg = match job {
            ComparisonJob::Colonies => {
                let result = compare::compare(&map, &options, on_run, cancelled);
                Msg::CompareDone(generation, Box::new(result.map_err(|e| e.to_string())))
            }
            ComparisonJob::Ablation => {
                let reference = crate::pareto::FrontOptions { max_labels: experiment::REFERENCE_MAX_LABELS };
                let result = compare::ablation(&map, &options, Some(reference), on_run, cancelled);
                Msg::AblationDone(generation, Box::new(result.map_err(|e| e.to_string())))
            }
        };
        let _ = tx.send(msg);
        ctx.request_repaint();
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snapshots_are_throttled_on_big_maps_only() {
        let mut small = PheromoneSnapshots::default();
        small.offer(&[1.0; 16]);
        assert_eq!(small.take(), Some(vec![1.0; 16]));
        small.offer(&[2.0; 16]);
        assert_eq!(small.take(), Some(vec![2.0; 16]), "small maps: every epoch");
        let big = vec![0.5; SNAPSHOT_EVERY_EPOCH + 1];
        let mut s = PheromoneSnapshots::default();
        s.offer(&big);
        assert!(s.take().is_some());
        s.offer(&big);
        assert!(s.take().is_none(), "big maps: at most one per period");
    }
}
