//! The best-cost reference of the current task: the exact Pareto front of (length, effort) and
//! the best fuzzy cost `Y` over it, with the proven lower bound `Z` ([`crate::pareto`]), computed
//! on a worker thread whenever the map (obstacles, start, target, robot radius) or the STA factor
//! k changes.
//!
//! One search runs at a time: a change cancels the running one (the search checks every few
//! thousand expansions) and the next starts once that thread has ended and the change has
//! settled for [`SETTLE`] (a dragged start changes the map every frame). When only k changed,
//! the front is kept and only the best cost is recomputed. The UI thread never waits: it polls
//! the channel once a frame, and the labels generated so far are shared through an atomic for
//! the progress line.

use std::panic::AssertUnwindSafe;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crate::fuzzy::PathCost;
use crate::map::{CSpace, GridMap};
use crate::pareto::{self, CostReference, Front, FrontError, FrontOptions};

/// The window's label budget, the same as beside every batch result
/// ([`crate::experiment::REFERENCE_MAX_LABELS`]: about 100 MB of labels, a few seconds at most; a
/// 256 × 256 city map needs about half a million).
pub const MAX_LABELS: usize = crate::experiment::REFERENCE_MAX_LABELS;
/// The largest map the window searches: the search keeps 80 states a cell (about 170 MB of
/// state at 512 × 512).
pub const MAX_CELLS: usize = 512 * 512;
/// How long the task must stay unchanged before a new search starts (after the first one).
pub const SETTLE: Duration = Duration::from_millis(120);

/// What a reference is for: the map document's version (obstacles, start, target and radius
/// are all part of the map) and the STA factor k.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskKey {
    /// [`super::Document::version`].
    pub map_version: u64,
    /// The STA factor of the fuzzy cost.
    pub k: f64,
}

/// A finished search: the front, the best cost over it and what the search did.
pub struct Reference {
    /// The task it was computed for.
    pub key: TaskKey,
    /// The Pareto-optimal routes, by increasing length.
    pub front: Arc<Front>,
    /// `Y`, `Z`, the best-cost route and its parts.
    pub cost: CostReference,
    /// `[length, effort]` of every Pareto route, for the plot.
    pub points: Vec<[f64; 2]>,
    /// Wall time of the search (of the best cost alone when the front was kept).
    pub elapsed_ms: f64,
}

impl Reference {
    /// The Pareto front as a staircase over `[length, effort]`: from every point right to the
    /// next one's length, then down to its effort (no route lies below or left of it).
    pub fn staircase(&self) -> Vec<[f64; 2]> {
        let mut out = Vec::with_capacity(2 * self.points.len());
        for (i, &p) in self.points.iter().enumerate() {
            if i > 0 {
                out.push([p[0], self.points[i - 1][1]]);
            }
            out.push(p);
        }
        out
    }
}

/// What the window shows about the reference of a task.
#[derive(Clone, Copy)]
pub enum Status<'a> {
    /// Nothing was asked yet.
    Idle,
    /// A search is running or about to start: the labels generated so far.
    Computing {
        /// Labels generated.
        labels: usize,
    },
    /// The reference of the task.
    Ready(&'a Reference),
    /// The search failed (blocked end, no route, label budget, map too large).
    Failed(&'a str),
    /// The task asked about is not the current one (the map or k changed since).
    Stale,
}

impl Status<'_> {
    /// The reference, when ready.
    pub fn ready(&self) -> Option<&Reference> {
        match self {
            Status::Ready(r) => Some(r),
            _ => None,
        }
    }
}

/// The progress line while a search runs.
pub fn progress_text(labels: usize) -> String {
    if labels == 0 { "Pareto front: starting…".into() } else { format!("Pareto front: {labels} labels…") }
}

/// Why a search ended without a reference.
enum Failure {
    /// A newer task replaced it.
    Cancelled,
    /// A message for the window.
    Message(String),
}

struct Job {
    key: TaskKey,
    generation: u64,
    cancel: Arc<AtomicBool>,
    labels: Arc<AtomicUsize>,
    handle: JoinHandle<()>,
}

struct Done {
    generation: u64,
    key: TaskKey,
    result: Result<Reference, Failure>,
}

/// The reference of the current task, kept up to date on a worker thread.
pub struct ReferenceSession {
    /// The task the window is on.
    wanted: Option<TaskKey>,
    /// When `wanted` last changed.
    changed_at: Instant,
    job: Option<Job>,
    ready: Option<Reference>,
    failed: Option<(TaskKey, String)>,
    generation: u64,
    tx: Sender<Done>,
    rx: Receiver<Done>,
}

impl Default for ReferenceSession {
    fn default() -> Self {
        let (tx, rx) = channel();
        Self { wanted: None, changed_at: Instant::now(), job: None, ready: None, failed: None, generation: 0, tx, rx }
    }
}

impl Drop for ReferenceSession {
    fn drop(&mut self) {
        if let Some(j) = &self.job {
            j.cancel.store(true, Ordering::Relaxed);
        }
    }
}

impl ReferenceSession {
    /// The reference of the current task, as the window shows it.
    pub fn status(&self) -> Status<'_> {
        let Some(key) = self.wanted else { return Status::Idle };
        if let Some(r) = self.ready.as_ref().filter(|r| r.key == key) {
            return Status::Ready(r);
        }
        if let Some((_, m)) = self.failed.as_ref().filter(|f| f.0 == key) {
            return Status::Failed(m);
        }
        let labels = self.job.as_ref().filter(|j| j.key == key).map_or(0, |j| j.labels.load(Ordering::Relaxed));
        Status::Computing { labels }
    }

    /// The reference of `key`: [`Status::Stale`] unless it is the current task.
    pub fn status_for(&self, key: TaskKey) -> Status<'_> {
        if self.wanted == Some(key) { self.status() } else { Status::Stale }
    }

    /// The reference of the current task, when it is ready.
    pub fn current(&self) -> Option<&Reference> {
        let key = self.wanted?;
        self.ready.as_ref().filter(|r| r.key == key)
    }

    /// A search is running or waiting to start (the window keeps drawing frames).
    pub fn is_busy(&self) -> bool {
        matches!(self.status(), Status::Computing { .. })
    }

    /// Takes the finished searches; true when one arrived.
    pub fn poll(&mut self) -> bool {
        let mut any = false;
        while let Ok(done) = self.rx.try_recv() {
            if self.job.as_ref().is_some_and(|j| j.generation == done.generation) {
                self.job = None;
            }
            any = true;
            match done.result {
                Ok(r) => {
                    self.failed = None;
                    self.ready = Some(r);
                }
                Err(Failure::Message(m)) => self.failed = Some((done.key, m)),
                Err(Failure::Cancelled) => {}
            }
        }
        any
    }

    /// Once a frame, after the frame's commands: the current task is `key` on `map`; starts its
    /// search when none is running, unless `hold` (a paint stroke is under way or the C-space is
    /// behind the map). Returns true while a search runs or waits.
    pub fn sync(&mut self, ctx: &egui::Context, map: &GridMap, key: TaskKey, hold: bool) -> bool {
        if self.wanted != Some(key) {
            self.wanted = Some(key);
            self.changed_at = Instant::now();
            if let Some(j) = self.job.as_ref().filter(|j| j.key != key) {
                j.cancel.store(true, Ordering::Relaxed);
            }
        }
        let known = self.ready.as_ref().is_some_and(|r| r.key == key)
            || self.failed.as_ref().is_some_and(|f| f.0 == key)
            || self.job.as_ref().is_some_and(|j| j.key == key);
        if known {
            return self.job.is_some();
        }
        if hold {
            return true;
        }
        let settled = self.changed_at.elapsed();
        if self.generation > 0 && settled < SETTLE {
            ctx.request_repaint_after(SETTLE - settled);
            return true;
        }
        if self.job.as_ref().is_some_and(|j| !j.handle.is_finished()) {
            // The cancelled search is still winding down.
            return true;
        }
        self.job = None;
        self.spawn(ctx, map, key);
        true
    }

    fn spawn(&mut self, ctx: &egui::Context, map: &GridMap, key: TaskKey) {
        self.generation += 1;
        let generation = self.generation;
        let cancel = Arc::new(AtomicBool::new(false));
        let labels = Arc::new(AtomicUsize::new(0));
        // Only k changed: the front is the same, only the best cost moves.
        let reuse = self.ready.as_ref().filter(|r| r.key.map_version == key.map_version).map(|r| r.front.clone());
        let (map, tx, ctx2) = (map.clone(), self.tx.clone(), ctx.clone());
        let (cancel2, labels2) = (cancel.clone(), labels.clone());
        let spawned = std::thread::Builder::new().name("acotc-pareto".into()).spawn(move || {
            let t0 = Instant::now();
            let result = std::panic::catch_unwind(AssertUnwindSafe(|| compute(&map, key.k, reuse, &cancel2, &labels2)))
                .unwrap_or_else(|_| Err(Failure::Message("the Pareto search failed unexpectedly".into())))
                .map(|(front, cost)| Reference {
                    key,
                    points: front.points.iter().map(|p| [p.length, p.effort]).collect(),
                    front,
                    cost,
                    elapsed_ms: t0.elapsed().as_secs_f64() * 1e3,
                });
            let _ = tx.send(Done { generation, key, result });
            ctx2.request_repaint();
        });
        match spawned {
            Ok(handle) => self.job = Some(Job { key, generation, cancel, labels, handle }),
            Err(e) => self.failed = Some((key, format!("cannot start the Pareto search: {e}"))),
        }
    }
}

/// The front of `map`'s task (or `reuse`, the same task's front) and the best cost over it by the
/// paper's fuzzy cost with factor `k`.
fn compute(
    map: &GridMap,
    k: f64,
    reuse: Option<Arc<Front>>,
    cancel: &AtomicBool,
    labels: &AtomicUsize,
) -> Result<(Arc<Front>, CostReference), Failure> {
    let (s, t) = (map.start(), map.target());
    let front = match reuse {
        Some(f) => f,
        None => {
            if map.len() > MAX_CELLS {
                return Err(Failure::Message(format!(
                    "the map has {} cells; the window computes the exact Pareto front up to {MAX_CELLS} (512 × 512)",
                    map.len()
                )));
            }
            let cs = CSpace::new(map);
            let opts = FrontOptions { max_labels: MAX_LABELS };
            let mut keep_going = |n: usize| {
                labels.store(n, Ordering::Relaxed);
                !cancel.load(Ordering::Relaxed)
            };
            match pareto::front(&cs, s, t, &opts, &mut keep_going) {
                Ok(f) => Arc::new(f),
                Err(FrontError::Cancelled) => return Err(Failure::Cancelled),
                Err(e) => return Err(Failure::Message(e.to_string())),
            }
        }
    };
    if cancel.load(Ordering::Relaxed) {
        return Err(Failure::Cancelled);
    }
    let cost = CostReference::new(&front, &PathCost::paper(k), crate::map::distance(s, t))
        .ok_or_else(|| Failure::Message(FrontError::Unreachable.to_string()))?;
    Ok((front, cost))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Syncs and polls until the current task is settled (hang guard only).
    fn settle(s: &mut ReferenceSession, ctx: &egui::Context, map: &GridMap, key: TaskKey) {
        let t0 = Instant::now();
        while s.sync(ctx, map, key, false) {
            assert!(t0.elapsed() < Duration::from_secs(60), "the search hung");
            s.poll();
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    fn walled() -> GridMap {
        let mut m = GridMap::new(20, 20).expect("size");
        for y in 0..15 {
            m.set_obstacle((10, y), true);
        }
        m.set_start((2, 2));
        m.set_target((17, 2));
        m
    }

    #[test]
    fn a_task_gets_its_front_and_a_new_k_keeps_the_front() {
        let ctx = egui::Context::default();
        let mut s = ReferenceSession::default();
        assert!(matches!(s.status(), Status::Idle));
        let map = walled();
        let key = TaskKey { map_version: 1, k: 0.5 };
        settle(&mut s, &ctx, &map, key);
        let r = s.current().expect("a reference");
        assert!(r.cost.lower_bound <= r.cost.best_cost + 1e-9);
        assert_eq!(r.points.len(), r.front.points.len());
        let stairs = r.staircase();
        assert_eq!(stairs.len(), 2 * r.points.len() - 1);
        let front = r.front.clone();
        let other = TaskKey { k: 0.9, ..key };
        assert!(matches!(s.status_for(other), Status::Stale));
        settle(&mut s, &ctx, &map, other);
        let r = s.current().expect("a reference");
        assert!(Arc::ptr_eq(&r.front, &front), "only k changed: the front is kept");
        assert!(matches!(s.status_for(key), Status::Stale));
    }

    #[test]
    fn a_blocked_start_and_a_huge_map_are_messages() {
        let ctx = egui::Context::default();
        let mut s = ReferenceSession::default();
        let mut map = walled();
        map.set_obstacle((2, 2), true);
        let key = TaskKey { map_version: 1, k: 0.5 };
        settle(&mut s, &ctx, &map, key);
        assert!(matches!(s.status(), Status::Failed(m) if m.contains("start")));
        let big = GridMap::new(600, 600).expect("size");
        let key = TaskKey { map_version: 2, k: 0.5 };
        settle(&mut s, &ctx, &big, key);
        assert!(matches!(s.status(), Status::Failed(m) if m.contains("cells")));
    }

    #[test]
    fn a_change_cancels_the_running_search_and_the_newest_task_wins() {
        let ctx = egui::Context::default();
        let mut s = ReferenceSession::default();
        let map = walled();
        for v in 1..=5 {
            s.sync(&ctx, &map, TaskKey { map_version: v, k: 0.5 }, false);
            s.poll();
        }
        let last = TaskKey { map_version: 5, k: 0.5 };
        settle(&mut s, &ctx, &map, last);
        assert_eq!(s.current().map(|r| r.key), Some(last));
    }

    #[test]
    fn a_hold_waits() {
        let ctx = egui::Context::default();
        let mut s = ReferenceSession::default();
        let key = TaskKey { map_version: 1, k: 0.5 };
        assert!(s.sync(&ctx, &walled(), key, true));
        assert!(s.job.is_none(), "no search while the stroke goes on");
        assert!(matches!(s.status(), Status::Computing { labels: 0 }));
    }
}
