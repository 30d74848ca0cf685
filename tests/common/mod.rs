//! Helpers shared by the integration tests that drive the real binaries.

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};

/// The `acotc` binary under test.
pub const EXE: &str = env!("CARGO_BIN_EXE_acotc");

/// Starts `acotc sim-robot ARGS…` and reads the pseudo-terminal path it prints on its first line;
/// its stderr goes to `stderr`. Returns the child and the pty path.
pub fn sim_robot(args: &[&str], stderr: Stdio) -> (Child, String) {
    let mut sim = Command::new(EXE)
        .arg("sim-robot")
        .args(args)
        .stdout(Stdio::piped())
        .stderr(stderr)
        .spawn()
        .expect("sim-robot starts");
    let mut first = String::new();
    BufReader::new(sim.stdout.take().expect("piped")).read_line(&mut first).expect("a first line");
    let dev = first.trim().to_string();
    assert!(dev.starts_with("/dev/pts/"), "first line {first:?}");
    (sim, dev)
}
