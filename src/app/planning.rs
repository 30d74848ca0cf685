//! The planning session: one colony run (or stepped epoch by epoch) on a worker thread, the epochs it
//! reported, the pheromone field, and the replay and animation of those epochs.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};

use super::reference::TaskKey;
use super::run_panel::{Replay, RunOutcome, RunState};
use super::worker::{self, Msg, RunJob, StepSession};
use crate::aco::{Observer, Params};
use crate::map::{CSpace, GridMap};
use crate::plot::anim::{AnimOptions, Recorder};

/// A colony run or stepping session and what it reported.
pub struct PlanningSession {
    run: RunState,
    replay: Replay,
    cancel: Arc<AtomicBool>,
    generation: u64,
    /// Epochs stepped before the current step (the worker counts from 0).
    step_offset: usize,
    session: Option<StepSession>,
    /// Start the animation when the run on the worker ends.
    play_when_done: bool,
    /// The task (map version, k) of the recorded epochs and the outcome.
    task: Option<TaskKey>,
    pheromone: Option<Vec<f64>>,
    pheromone_version: u64,
    /// The recorded epochs as animation frames (File → Export animation).
    recorder: Option<Recorder>,
    tx: Sender<Msg>,
    rx: Receiver<Msg>,
}

impl Default for PlanningSession {
    fn default() -> Self {
        let (tx, rx) = channel();
        Self {
            run: RunState::default(),
            replay: Replay::default(),
            cancel: Arc::new(AtomicBool::new(false)),
            generation: 0,
            step_offset: 0,
            session: None,
            play_when_done: false,
            task: None,
            pheromone: None,
            pheromone_version: 0,
            recorder: None,
            tx,
            rx,
        }
    }
}

impl PlanningSession {
    /// The run state the panels read.
    pub fn run(&self) -> &RunState {
        &self.run
    }

    /// A run or step is on the worker.
    pub fn is_running(&self) -> bool {
        self.run.running
    }

    /// The replay position.
    pub fn replay(&self) -> &Replay {
        &self.replay
    }

    /// The run state and the replay, for the run panel (which moves the replay).
    pub fn panel_parts(&mut self) -> (&RunState, &mut Replay) {
        (&self.run, &mut self.replay)
    }

    /// The last finished run.
    pub fn outcome(&self) -> Option<&RunOutcome> {
        self.run.outcome.as_ref()
    }

    /// The epoch the replay shows.
    pub fn shown_epoch(&self) -> Option<&crate::aco::EpochRecord> {
        self.run.epochs.get(self.replay.epoch)
    }

    /// The recorded epochs as an animation, once a run or step has finished (none while one runs).
    pub fn animation(&self) -> Option<&Recorder> {
        self.recorder.as_ref().filter(|r| !self.run.running && r.frame_count() > 0)
    }

    /// The latest pheromone per cell.
    pub fn pheromone(&self) -> Option<&[f64]> {
        self.pheromone.as_deref()
    }

    /// Bumped whenever a new pheromone field arrived (per epoch during a run, and at its end).
    pub fn pheromone_version(&self) -> u64 {
        self.pheromone_version
    }

    /// Bumped by every run or step started.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The task (map version and k) the recorded epochs and the outcome belong to.
    pub fn task(&self) -> Option<TaskKey> {
        self.task
    }

    /// Starts a run of `params` on `map` (whose document version is `map_version`), or one more
    /// epoch on the kept colony when `step` (a fresh colony when none is kept or the parameters
    /// changed). Ignored while a run is on the worker.
    pub fn start(
        &mut self,
        ctx: &egui::Context,
        (map, map_version): (&GridMap, u64),
        params: &Params,
        seed: u64,
        step: bool,
    ) {
        if self.run.running {
            return;
        }
        self.task = Some(TaskKey { map_version, k: params.k });
        let mut params = params.clone();
        params.keep_routes = true;
        let session = if step { self.session.take().filter(|s| s.colony.params() == &params) } else { None };
        if session.is_none() {
            self.run.epochs.clear();
            self.run.outcome = None;
            self.replay = Replay::default();
            self.recorder = Some(Recorder::new(map, &CSpace::new(map), params.epochs, &AnimOptions::default()));
        }
        self.step_offset = session.as_ref().map_or(0, |s| s.epochs_done);
        self.run.epochs_asked = if step { self.step_offset + 1 } else { params.epochs };
        self.run.error = None;
        self.run.colony = params.label();
        self.run.running = true;
        self.replay.follow = true;
        self.replay.playing = false;
        self.cancel = Arc::new(AtomicBool::new(false));
        self.generation += 1;
        let job = RunJob { map: map.clone(), params, seed, session, step };
        worker::spawn_run(ctx.clone(), job, self.tx.clone(), self.cancel.clone(), self.generation);
    }

    /// Asks the run on the worker to stop; true when one was running.
    pub fn stop(&self) -> bool {
        if self.run.running {
            self.cancel.store(true, Ordering::Relaxed);
        }
        self.run.running
    }

    /// Forgets the stepped colony (the map or the parameters changed, or the user asked).
    pub fn forget_steps(&mut self) {
        self.session = None;
        self.run.stepping = false;
    }

    /// Forgets every result (a new map): the next run starts from nothing.
    pub fn clear(&mut self) {
        self.forget_steps();
        self.run.outcome = None;
        self.run.epochs.clear();
        self.run.error = None;
        self.pheromone = None;
        self.replay = Replay::default();
        self.task = None;
        self.recorder = None;
    }

    /// Animates the ants from the first recorded epoch, now or, while a run is on the worker, when
    /// it ends.
    pub fn play(&mut self) {
        if self.run.running {
            self.play_when_done = true;
        } else if !self.run.epochs.is_empty() {
            self.replay = Replay { epoch: 0, follow: false, playing: true, t: 0.0 };
        }
    }

    /// Shows the previous recorded epoch and stops following the live run.
    pub fn replay_prev(&mut self) {
        if !self.run.epochs.is_empty() {
            self.replay.epoch = self.replay.epoch.saturating_sub(1);
            self.replay.follow = false;
        }
    }

    /// Shows the next recorded epoch; follows the live run again from the newest.
    pub fn replay_next(&mut self) {
        if let Some(last) = self.run.epochs.len().checked_sub(1) {
            self.replay.epoch = (self.replay.epoch + 1).min(last);
            self.replay.follow = self.replay.epoch == last;
        }
    }

    /// Advances the ants' animation by `dt` seconds at `speed` cells per second; true while it
    /// plays (the window must draw again).
    pub fn animate(&mut self, dt: f32, speed: f32) -> bool {
        if !self.replay.playing {
            return false;
        }
        let n = self.run.epochs.len();
        let Some(ep) = self.run.epochs.get(self.replay.epoch) else {
            self.replay.playing = false;
            return false;
        };
        let longest = ep.ants.iter().filter_map(|a| a.path.as_ref().map(Vec::len)).max().unwrap_or(0) as f32;
        self.replay.t += dt.min(0.1) * speed;
        if self.replay.t > longest + speed * 0.4 {
            if self.replay.epoch + 1 < n {
                self.replay.epoch += 1;
                self.replay.t = 0.0;
            } else {
                self.replay.playing = false;
            }
        }
        true
    }

    /// Takes every message the worker sent; true when something arrived.
    pub fn poll(&mut self) -> bool {
        let mut any = false;
        while let Ok(msg) = self.rx.try_recv() {
            any = true;
            match msg {
                Msg::Epoch(g, mut rec, snapshot) if g == self.generation => {
                    if let Some(r) = &mut self.recorder {
                        if let Some(p) = &snapshot {
                            r.pheromone(rec.epoch, p);
                        }
                        r.epoch(&rec);
                    }
                    if let Some(p) = snapshot {
                        self.pheromone = Some(p);
                        self.pheromone_version += 1;
                    }
                    if let Some(prev) = self.run.epochs.last().and_then(|e| e.best_so_far) {
                        rec.best_so_far = Some(rec.best_so_far.map_or(prev, |b| b.min(prev)));
                    }
                    self.run.epochs.push(*rec);
                    if self.replay.follow {
                        self.replay.epoch = self.run.epochs.len() - 1;
                    }
                }
                Msg::RunDone(g, done) if g == self.generation => self.finish(*done),
                _ => {}
            }
        }
        any
    }

    /// A run or step ended: keep its result, or for a step the better of the old and the new one.
    fn finish(&mut self, done: worker::RunDone) {
        self.run.running = false;
        let stepped = done.session.is_some();
        match done.result {
            Ok(mut res) => {
                res.best_epoch += self.step_offset;
                res.epochs_run += self.step_offset;
                let keep_prev =
                    stepped && self.run.outcome.as_ref().is_some_and(|o| o.result.cost.cost <= res.cost.cost);
                match (&mut self.run.outcome, keep_prev) {
                    (Some(prev), true) => {
                        prev.result.epochs_run = res.epochs_run;
                        prev.elapsed_ms += done.elapsed_ms;
                    }
                    (prev, _) => {
                        let elapsed = if stepped { prev.as_ref().map_or(0.0, |p| p.elapsed_ms) } else { 0.0 };
                        *prev = Some(RunOutcome {
                            result: res,
                            elapsed_ms: elapsed + done.elapsed_ms,
                            optimal: done.optimal,
                            optimal_cost: done.optimal_cost,
                        });
                    }
                }
            }
            Err(e) => self.run.error = Some(e.to_string()),
        }
        if !done.pheromone.is_empty() {
            self.pheromone = Some(done.pheromone);
            self.pheromone_version += 1;
        }
        self.run.stepping = stepped;
        self.session = done.session;
        self.replay.follow = true;
        if let Some(n) = self.run.epochs.len().checked_sub(1) {
            self.replay.epoch = n;
        }
        if std::mem::take(&mut self.play_when_done) {
            self.play();
        }
    }
}

#[cfg(test)]
mod tests {
    use std::time::{Duration, Instant};

    use super::*;
    use crate::aco::Preset;

    /// Polls until the worker is done (hang guard only).
    fn wait(s: &mut PlanningSession) {
        let t0 = Instant::now();
        while s.is_running() {
            assert!(t0.elapsed() < Duration::from_secs(60), "the worker hung");
            s.poll();
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    fn small_map() -> GridMap {
        GridMap::new(12, 12).expect("valid size")
    }

    #[test]
    fn steps_add_one_epoch_each_on_the_kept_colony() {
        let ctx = egui::Context::default();
        let (map, params) = (small_map(), Preset::Exp3c.params());
        let mut s = PlanningSession::default();
        for n in 1..=3 {
            s.start(&ctx, (&map, 1), &params, 7, true);
            assert!(s.is_running());
            wait(&mut s);
            assert_eq!(s.run().epochs.len(), n);
            assert!(s.run().stepping);
            assert_eq!(s.outcome().expect("a route on an open map").result.epochs_run, n);
        }
        assert!(s.pheromone().is_some_and(|p| p.len() == map.len()));
        s.forget_steps();
        s.start(&ctx, (&map, 1), &params, 7, true);
        wait(&mut s);
        assert_eq!(s.run().epochs.len(), 1, "a forgotten colony starts again");
    }

    #[test]
    fn a_run_and_its_steps_are_recorded_as_animation_frames() {
        let ctx = egui::Context::default();
        let map = small_map();
        let mut params = Preset::Exp3c.params();
        params.epochs = 6;
        params.stop_when_converged = false;
        let mut s = PlanningSession::default();
        assert!(s.animation().is_none(), "nothing recorded yet");
        s.start(&ctx, (&map, 1), &params, 3, false);
        assert!(s.animation().is_none(), "not while the run is on the worker");
        wait(&mut s);
        let epochs = s.outcome().expect("a route on an open map").result.epochs_run;
        let anim = s.animation().expect("the run's frames");
        assert_eq!(anim.frame_count(), epochs, "a frame per epoch");
        let gif = anim.gif().expect("encodes");
        let mut decoder = gif::DecodeOptions::new().read_info(gif.as_slice()).expect("a GIF");
        let mut frames = 0;
        while decoder.read_next_frame().expect("decodes").is_some() {
            frames += 1;
        }
        assert_eq!(frames, epochs);
        // Steps go on the same recording; a new map forgets it.
        s.start(&ctx, (&map, 1), &params, 3, true);
        wait(&mut s);
        s.start(&ctx, (&map, 1), &params, 3, true);
        wait(&mut s);
        let stepped = s.animation().expect("frames").frame_count();
        assert!(stepped >= 2, "{stepped}");
        s.clear();
        assert!(s.animation().is_none());
    }

    #[test]
    fn replay_moves_between_recorded_epochs_and_follows_at_the_end() {
        let ctx = egui::Context::default();
        let mut params = Preset::Exp3c.params();
        params.epochs = 4;
        params.stop_when_converged = false;
        params.acceptable_cost = None;
        let mut s = PlanningSession::default();
        s.replay_prev();
        s.replay_next();
        assert_eq!(s.replay().epoch, 0, "no epochs: nothing moves");
        s.start(&ctx, (&small_map(), 1), &params, 3, false);
        wait(&mut s);
        let n = s.run().epochs.len();
        assert_eq!(n, 4);
        assert_eq!(s.replay().epoch, n - 1);
        s.replay_prev();
        s.replay_prev();
        assert_eq!(s.replay().epoch, n - 3);
        assert!(!s.replay().follow);
        s.replay_next();
        s.replay_next();
        s.replay_next();
        assert_eq!(s.replay().epoch, n - 1);
        assert!(s.replay().follow);
        assert!(s.shown_epoch().is_some());
    }

    #[test]
    fn the_animation_walks_through_the_epochs_then_stops() {
        let ctx = egui::Context::default();
        let mut s = PlanningSession::default();
        assert!(!s.animate(0.05, 30.0), "nothing plays before a run");
        s.start(&ctx, (&small_map(), 1), &Preset::Exp3c.params(), 1, false);
        wait(&mut s);
        s.play();
        assert!(s.replay().playing && s.replay().epoch == 0);
        let mut frames = 0;
        while s.animate(0.1, 100.0) {
            frames += 1;
            assert!(frames < 10_000, "the animation never ended");
        }
        assert_eq!(s.replay().epoch + 1, s.run().epochs.len());
        assert!(!s.replay().playing);
    }

    #[test]
    fn play_during_a_run_starts_the_animation_when_it_ends() {
        let ctx = egui::Context::default();
        let mut s = PlanningSession::default();
        s.play();
        assert!(!s.replay().playing, "nothing to play");
        s.start(&ctx, (&small_map(), 1), &Preset::Exp3c.params(), 1, false);
        s.play();
        wait(&mut s);
        assert!(s.replay().playing);
        assert_eq!(s.replay().epoch, 0);
    }

    #[test]
    fn clear_forgets_every_result() {
        let ctx = egui::Context::default();
        let mut s = PlanningSession::default();
        s.start(&ctx, (&small_map(), 1), &Preset::Exp3c.params(), 1, false);
        wait(&mut s);
        assert!(s.outcome().is_some());
        s.clear();
        assert!(s.outcome().is_none() && s.run().epochs.is_empty() && s.pheromone().is_none());
        assert!(!s.stop(), "nothing to stop");
    }
}
