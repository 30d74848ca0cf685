//! Helpers shared by the integration tests that drive the real binaries. Each test crate uses
//! some of them, so the module allows dead code.
#![allow(dead_code)]

use std::ffi::OsStr;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::Duration;

/// The `acotc` binary under test.
pub const EXE: &str = env!("CARGO_BIN_EXE_acotc");

/// How long a command may run before the test calls it hung (a guard, not a timing assertion).
pub const HANG_GUARD: Duration = Duration::from_secs(600);

/// Runs `acotc ARGS…` in the package's root (relative paths as in the README) and returns its
/// output; panics if it runs longer than [`HANG_GUARD`].
pub fn acotc<S: AsRef<OsStr>>(args: &[S]) -> Output {
    acotc_in(args, Path::new(env!("CARGO_MANIFEST_DIR")))
}

/// As [`acotc`], in the directory `dir`.
pub fn acotc_in<S: AsRef<OsStr>>(args: &[S], dir: &Path) -> Output {
    let shown: Vec<String> = args.iter().map(|a| a.as_ref().to_string_lossy().into_owned()).collect();
    let child = Command::new(EXE)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    let pid = child.id();
    // Wait on another thread, which also drains the pipes (a full pipe would stall the child).
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(child.wait_with_output());
    });
    match rx.recv_timeout(HANG_GUARD) {
        Ok(out) => out.expect("the binary's output"),
        Err(_) => {
            let _ = Command::new("kill").args(["-9", &pid.to_string()]).status();
            panic!("acotc {shown:?} ran longer than {HANG_GUARD:?}");
        }
    }
}

/// The path of `rel` under the package's root.
pub fn root(rel: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel).to_string_lossy().into_owned()
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard output parsed as one JSON value; panics with the output when it is not.
pub fn json(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("not JSON ({e}): {}\nstderr: {}", stdout(o), stderr(o)))
}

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
