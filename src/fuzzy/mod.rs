//! Fuzzy logic for the route cost of Porta Garcia et al. 2009 (§4.2–4.3).
//!
//! - [`mf`]: triangular and trapezoidal membership functions;
//! - [`fis`]: a general Mamdani inference system (min/min/max, centroid) that allocates nothing
//!   per evaluation;
//! - [`sta`]: the Simple Tuning Algorithm, one factor `k` reshaping the input MFs;
//! - [`cost`]: route length, turning effort and the paper's 25-rule path-cost FIS ([`PathCost`]);
//! - [`sample`]: MF curves and output surfaces for plots.
//!
//! Pure computation: no I/O. Design notes are in `docs/FUZZY.md`.
//!
//! ```
//! use acotc::fuzzy::{PathCost, route_length};
//! let route: Vec<(i32, i32)> = (2..=48).map(|i| (i, i)).collect();
//! let d0 = route_length(&route); // a straight route: its length is the straight-line distance
//! let parts = PathCost::default().evaluate(&route, d0);
//! assert_eq!(parts.effort, 0.0);
//! assert!(parts.cost > parts.length);
//! ```

pub mod cost;
mod error;
pub mod fis;
pub mod mf;
pub mod sample;
pub mod sta;

pub use cost::{CostParts, DEFAULT_K, PathCost, effort, paper_fis, route_length, straight_line, turn_effort};
pub use error::FuzzyError;
pub use fis::{DEFAULT_RESOLUTION, Fis, MAX_INPUTS, MAX_TERMS, Rule, Term, Variable};
pub use mf::Mf;
pub use sample::{Surface, sample_variable, surface};
pub use sta::{clamp_k, r, reshape};
