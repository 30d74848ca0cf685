//! The batch session: seeded experiment runs of one or more algorithms on a worker thread, with
//! progress, cancel and one result per algorithm (the Experiments tab's compare view reads them).

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};

use super::experiments::{self, BatchSettings, BatchState};
use super::worker::{self, BatchJob, Msg};
use crate::aco::{Algorithm, Params};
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
        self.state = BatchState {
            running: true,
            progress: (0, runs * algorithms.len()),
            algorithms: algorithms.clone(),
            ..BatchState::default()
        };
        self.cancel = Arc::new(AtomicBool::new(false));
        self.generation += 1;
        let job = BatchJob { map: map.clone(), params: params.clone(), algorithms, seed: settings.seed, runs };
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
        experiments::export(&self.state.results, path)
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
        let settings = BatchSettings { runs: 2, seed: 5 };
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
    fn no_algorithm_starts_nothing() {
        let ctx = egui::Context::default();
        let mut s = BatchSession::default();
        let map = GridMap::new(12, 12).expect("valid size");
        s.start(&ctx, &map, &Preset::Exp3c.params(), &BatchSettings::default(), Vec::new());
        assert!(!s.is_running());
        assert!(s.result(Algorithm::Saco).is_none());
    }
}
