//! The figures that need a run or a simulation first: assembled above both [`crate::robot`] and
//! [`crate::plot`], so that `plot` only draws and `robot` never draws.
//!
//! - [`paper`]: the paper's Figs. 5–12 (`acotc figures DIR`), the colony and the simulated robot run
//!   with fixed seeds.
//! - [`robot`]: the figures of a navigation (`navigate --plot`) and of Experiment 4 (`exp4 --plot`).
//! - [`nav_anim`]: a navigation as an animated GIF (`navigate --gif`).

pub mod nav_anim;
pub mod paper;
pub mod robot;
