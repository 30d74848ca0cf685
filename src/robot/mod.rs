//! Mode II: the robot link and navigation with dynamic replanning (paper §2, §4.4).
//!
//! - [`protocol`]: the line protocol, pure encoding and a streaming decoder (no I/O).
//! - [`connect`]: opening a real robot link from `serial:PATH[@BAUD]` or `ble:NAME`.
//! - [`link`]: the [`link::Transport`] and [`link::RobotLink`] traits, framing, the in-process pipe.
//! - [`serial`]: serial ports (Bluetooth SPP `/dev/rfcomm*`, USB serial, pseudo-terminals).
//! - [`ble`]: Bluetooth LE serial services (Nordic UART, HM-10), started with a deadline.
//! - [`sim`]: the simulated Boe-Bot, the executable specification of `firmware/`.
//! - [`events`]: navigation events and outcomes, described in words.
//! - [`faults`]: the link faults the simulated robot injects.
//! - [`localize`]: correcting the pose estimate from IR readings against the known map.
//! - [`mcl`]: Monte Carlo localisation, a particle filter over the pose (standalone, not wired in yet).
//! - [`navigator`]: the navigation state machine with replanning.
//! - [`mission`]: one Mode II mission (a robot, the map, the colony, a cancel flag) from start to report.
//! - [`exp4`]: the paper's Experiment 4 (an obstacle appears on the route) on the simulated Boe-Bot.
//! - [`replan`]: replanning measured: the colony, D* Lite and A* driving through a world they discover.

pub mod ble;
pub mod connect;
pub mod events;
pub mod exp4;
pub mod faults;
pub mod link;
pub mod localize;
pub mod mcl;
pub mod mission;
pub mod navigator;
pub mod protocol;
pub mod replan;
pub mod serial;
pub mod sim;
