//! The batch session: seeded runs of one or more algorithms on a worker thread, with progress and
//! cancel: a comparison of colonies ([`compare`](crate::compare)) or a batch with the paper's
//! statistics (one [`Experiment`] per algorithm). The Experiments tab reads its state.

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};

use super::experiments::{self, BatchSettings, BatchState};
use super::worker::{self, BatchJob, ComparisonJob, Msg};
use crate::aco::{Algorithm, Params};
use crate::compare::{Ablation, CompareOptions, Comparison};
use crate::experiment::Experiment;
use crate::map::GridMap;

/// A batch on the worker, or the results of the last one.
pub struct BatchSession {
    state: BatchState,
    cancel: Arc<AtomicBool>,
    generation: u64,
    tx: Sender<Msg>,
    rx: Receiver<Msg>,
}

impl Default for BatchSession {
    fn default() -> Self {
        let (tx, rx) = channel();
        Self { state: BatchState::default(), cancel: Arc::new(AtomicBool::new(false)), generation: 0, tx, rx }
    }
}

impl BatchSession {
    /// What the Experiments tab shows.
    pub fn state(&self) -> &BatchState {
        &self.state
    }

    /// A batch is on the worker.
    pub fn is_running(&self) -> bool {
        self.state.running
    }

    /// The algorithms of the current or last batch, in the order asked for.
    pub fn algorithms(&self) -> &[Algorithm] {
        &self.state.algorithms
    }

    /// The finished experiment of one algorithm, if the last batch ran it.
    pub fn result(&self, algorithm: Algorithm) -> Option<&Experiment> {
        self.state.results.iter().find(|(a, _)| *a == algorithm).map(|(_, e)| e)
    }

    /// The comparison of the last job, if it was one (with the finished runs when cancelled).
    pub fn comparison(&self) -> Option<&Comparison> {
        self.state.comparison.as_ref()
    }

    /// The convergence curves the Experiments tab plots for the comparison: per algorithm, the
    /// points (epoch, mean best-so-far cost). Empty without a comparison.
    pub fn curves(&self) -> Vec<(Algorithm, Vec<[f64; 2]>)> {
        self.state.comparison.as_ref().map(experiments::curves).unwrap_or_default()
    }

    /// Starts a comparison of `settings.algorithms` on `settings.threads()` threads: each pure
    /// (the ants alone) or, with `settings.hybrid`, with its helpers, at its own settings or at
    /// `params` (the Run panel's; [`BatchSettings::compare_params`]). Ignored while a job is on
    /// the worker or when no algorithm is ticked.
    pub fn start_compare(&mut self, ctx: &egui::Context, map: &GridMap, params: &Params, settings: &BatchSettings) {
        let algorithms = settings.algorithms.clone();
        if self.state.running || algorithms.is_empty() {
            return;
        }
        let runs = settings.runs.max(1);
        let params = algorithms.iter().map(|&a| settings.compare_params(a, params)).collect();
        let options = CompareOptions {
            algorithms: algorithms.clone(),
            params,
            runs,
            seed: settings.seed,
            jobs: settings.threads(),
            shard: (0, 1),
        };
        self.begin(runs * algorithms.len(), algorithms);
        self.spawn(ctx, map, options, ComparisonJob::Colonies);
    }

    /// Starts the ablation ladder ([`Params::ablation`]) of each of `settings.algorithms`, from
    /// [`BatchSettings::ablation_base`] (its recommended settings or the Run panel's `params`):
    /// every row with the same seeds. Ignored while a job is on the worker or when no algorithm
    /// is ticked.
    pub fn start_ablation(&mut self, ctx: &egui::Context, map: &GridMap, params: &Params, settings: &BatchSettings) {
        let algorithms = settings.algorithms.clone();
        if self.state.running || algorithms.is_empty() {
            return;
        }
        let runs = settings.runs.max(1);
        let options = CompareOptions {
            algorithms: algorithms.clone(),
            params: algorithms.iter().map(|&a| settings.ablation_base(a, params)).collect(),
            runs,
            seed: settings.seed,
            jobs: settings.threads(),
            shard: (0, 1),
        };
        let rows = Params::ablation(params).len();
        self.begin(runs * rows * algorithms.len(), algorithms);
        self.spawn(ctx, map, options, ComparisonJob::Ablation);
    }

    /// Hands `job` to a worker thread, which reports to this session under its generation.
    fn spawn(&self, ctx: &egui::Context, map: &GridMap, options: CompareOptions, job: ComparisonJob) {
        let (tx, cancel) = (self.tx.clone(), self.cancel.clone());
        worker::spawn_comparison(ctx.clone(), map.clone(), options, job, tx, cancel, self.generation);
    }

    /// The ablation of the last job, if it was one (with the finished runs when cancelled).
    pub fn ablation(&self) -> Option<&Ablation> {
        self.state.ablation.as_ref()
    }

    fn begin(&mut self, total: usize, algorithms: Vec<Algorithm>) {
        self.state = BatchState { running: true, progress: (0, total), algorithms, ..BatchState::default() };
        self.cancel = Arc::new(AtomicBool::new(false));
        self.generation += 1;
    }

    /// Starts `settings.runs` seeded runs of `params` for each of `algorithms` (the same seeds for
    /// each). Ignored while a batch is on the worker or when no algorithm is given.
    pub fn start(
        &mut self,
        ctx: &egui::Context,
        map: &GridMap,
        params: &Params,
        settings: &BatchSettings,
        algorithms: Vec<Algorithm>,
    ) {
        if self.state.running || algorithms.is_empty() {
            return;
        }
        let runs = settings.runs.max(1);
        self.begin(runs * algorithms.len(), algorithms.clone());
        self.state.labels =
            algorithms.iter().map(|&algorithm| Params { algorithm, ..params.clone() }.label()).collect();
        let job = BatchJob {
            map: map.clone(),
            params: params.clone(),
            algorithms,
            seed: settings.seed,
            runs,
            jobs: settings.threads(),
        };
        worker::spawn_batch(ctx.clone(), job, self.tx.clone(), self.cancel.clone(), self.generation);
    }

    /// Asks the batch to stop; the finished runs are kept.
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Writes the results as CSV or JSON (by extension).
    ///
    /// # Errors
    /// The file's name and the I/O problem.
    pub fn export(&self, path: &Path) -> Result<(), String> {
        experiments::export(&self.state, path)
    }

    /// Takes every message the worker sent; true when something arrived.
    pub fn poll(&mut self) -> bool {
        let mut any = false;
        while let Ok(msg) = self.rx.try_recv() {
            any = true;
            match msg {
                Msg::ExpProgress(g, d, t) if g == self.generation => self.state.progress = (d, t),
                Msg::ExpDone(g, result) if g == self.generation => {
                    self.state.running = false;
                    self.state.cancelled = self.cancel.load(Ordering::Relaxed);
                    match *result {
                        Ok(v) => self.state.results = v,
                        Err(e) => self.state.error = Some(e),
                    }
                }
                Msg::CompareDone(g, result) if g == self.generation => {
                    self.state.running = false;
                    self.state.cancelled = self.cancel.load(Ordering::Relaxed);
                    match *result {
                        Ok(c) => self.state.comparison = Some(c),
                        Err(e) => self.state.error = Some(e),
                    }
                }
                Msg::AblationDone(g, result) if g == self.generation => {
                    self.state.running = false;
                    self.state.cancelled = self.cancel.load(Ordering::Relaxed);
                    match *result {
                        Ok(a) => self.state.ablation = Some(a),
                        Err(e) => self.state.error = Some(e),
                    }
                }
                _ => {}
            }
        }
        any
    }
}

#[cfg(test)]
mod tests {
    use std::time::{Duration, Instant};

    use super::*;
    use crate::aco::Preset;

    fn wait(s: &mut BatchSession) {
        let t0 = Instant::now();
        while s.is_running() {
            assert!(t0.elapsed() < Duration::from_secs(60), "the batch hung");
            s.poll();
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    #[test]
    fn a_compare_batch_keeps_one_result_per_algorithm_in_order() {
        let ctx = egui::Context::default();
        let map = GridMap::new(12, 12).expect("valid size");
        let settings = BatchSettings { runs: 2, seed: 5, ..BatchSettings::default() };
        let mut s = BatchSession::default();
        s.start(&ctx, &map, &Preset::Exp3c.params(), &settings, vec![Algorithm::Saco, Algorithm::Sacodm]);
        assert_eq!(s.state().progress, (0, 4));
        wait(&mut s);
        assert_eq!(s.algorithms(), &[Algorithm::Saco, Algorithm::Sacodm]);
        assert_eq!(s.result(Algorithm::Saco).expect("SACO ran").runs.len(), 2);
        assert_eq!(s.result(Algorithm::Sacodm).expect("SACOdm ran").runs.len(), 2);
        assert_eq!(s.state().progress, (4, 4));
        assert!(!s.state().cancelled);
    }

    #[test]
    fn a_comparison_keeps_one_curve_per_algorithm() {
        let ctx = egui::Context::default();
        let map = GridMap::new(12, 12).expect("valid size");
        let settings = BatchSettings {
            runs: 2,
            seed: 3,
            jobs: 2,
            algorithms: vec![Algorithm::Mmas, Algorithm::Acs],
            recommended: true,
            hybrid: true,
            alpha: crate::compare::DEFAULT_ALPHA,
        };
        let mut s = BatchSession::default();
        s.start_compare(&ctx, &map, &Params::default(), &settings);
        assert_eq!(s.state().progress, (0, 4));
        wait(&mut s);
        let c = s.comparison().expect("the comparison finished");
        let names: Vec<&str> = c.algorithms.iter().map(|a| a.algorithm.as_str()).collect();
        assert_eq!(names, ["mmas", "acs"]);
        assert!(c.algorithms.iter().all(|a| a.runs == 2));
        assert_eq!(c.params[1], Params::recommended(Algorithm::Acs));
        let curves = s.curves();
        assert_eq!(curves.iter().map(|(a, _)| *a).collect::<Vec<_>>(), [Algorithm::Mmas, Algorithm::Acs]);
        assert!(curves.iter().all(|(_, p)| !p.is_empty() && p[0][0] == 1.0));
        let dir = std::env::temp_dir().join(format!("acotc-compare-export-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        s.export(&dir.join("c.csv")).expect("CSV export");
        let csv = std::fs::read_to_string(dir.join("c.csv")).expect("read back");
        assert_eq!(csv.lines().count(), 1 + 4, "a header and one line per run");
        assert!(csv.lines().nth(1).is_some_and(|l| l.starts_with("mmas,") && l.contains(",,0,3,")), "{csv}");
        s.export(&dir.join("c.json")).expect("JSON export");
        let back: Comparison =
            serde_json::from_str(&std::fs::read_to_string(dir.join("c.json")).expect("read back")).expect("valid JSON");
        assert_eq!(&back, c);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn no_algorithm_starts_nothing() {
        let ctx = egui::Context::default();
        let mut s = BatchSession::default();
        let map = GridMap::new(12, 12).expect("valid size");
        s.start(&ctx, &map, &Preset::Exp3c.params(), &BatchSettings::default(), Vec::new());
        assert!(!s.is_running());
        assert!(s.result(Algorithm::Saco).is_none());
    }
}
