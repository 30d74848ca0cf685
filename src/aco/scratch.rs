//! The corridor search's and the relinking's buffers ([`Scratch`]), reused between routes and
//! owned by the colony.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Buffers of the corridor search, reused between routes.
#[derive(Clone, Debug, Default)]
pub(crate) struct Scratch {
    /// `tube[i] == stamp` when cell `i` lies in the current corridor.
    pub(super) tube: Vec<u32>,
    /// `seen[i] == stamp` when `dist[i]`, `prev[i]` belong to the current search.
    pub(super) seen: Vec<u32>,
    pub(super) stamp: u32,
    pub(super) dist: Vec<f64>,
    pub(super) prev: Vec<u32>,
    pub(super) closed: Vec<u32>,
    pub(super) heap: BinaryHeap<Reverse<(u64, u32)>>,
    /// `memory[i] == memory_stamp` when cell `i` lies near a route walked in this run
    /// (the colony's memory for relinking; see `Colony::remember_routes`).
    pub(super) memory: Vec<u32>,
    pub(super) memory_stamp: u32,
    /// How many cells the memory holds.
    pub(super) memory_cells: usize,
    /// The memory's size when its best-cost search last ran past the label budget in this run
    /// (the memory only grows, so a larger one is not searched again: see
    /// `Colony::best_cost_in_memory`).
    pub(super) memory_over_budget: Option<usize>,
    /// The best-cost route found in the corridor around each route this run (the ants of a
    /// converging colony walk the same routes again).
    pub(super) best_in_corridor: std::collections::HashMap<Vec<u32>, Option<Vec<u32>>>,
    /// The best-cost route found in the memory for its ends, while no cell was added to it.
    pub(super) best_in_memory: Option<MemoryBest>,
}

/// The ends of a relinking search in the memory and the best-cost route it found.
pub(super) type MemoryBest = ((u32, u32), Option<Vec<u32>>);

impl Scratch {
    pub(super) fn next_stamp(&mut self, n: usize) -> u32 {
        if self.tube.len() != n {
            *self = Scratch {
                tube: vec![0; n],
                seen: vec![0; n],
                stamp: 0,
                dist: vec![0.0; n],
                prev: vec![0; n],
                closed: vec![0; n],
                heap: BinaryHeap::new(),
                memory: vec![0; n],
                memory_stamp: 1,
                memory_cells: 0,
                memory_over_budget: None,
                best_in_corridor: std::collections::HashMap::new(),
                best_in_memory: None,
            };
        }
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.tube.fill(0);
            self.seen.fill(0);
            self.closed.fill(0);
            self.stamp = 1;
        }
        self.stamp
    }
}
