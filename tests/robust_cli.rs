//! Nothing a user types crashes the binary: every numeric option fed NaN, infinities, negatives,
//! huge numbers and zero answers with exit 2 and a message naming the option and its accepted
//! range (or exit 1 where "no route" is the truth), quickly, without panic text.

use std::path::Path;
use std::process::{Command, Output};

mod common;
use common::acotc;

fn root(rel: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel).to_string_lossy().into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn no_panic(args: &[&str], o: &Output) {
    let e = stderr(o);
    assert!(!e.contains("panicked") && !e.contains("RUST_BACKTRACE"), "acotc {args:?} panicked: {e}");
    assert_ne!(o.status.code(), Some(101), "acotc {args:?}: {e}");
}

/// The odd values every numeric option is fed.
const ODD: [&str; 9] = ["nan", "NaN", "inf", "-inf", "-1", "1e300", "-1e300", "1e6", "0"];

/// `(subcommand with its positional arguments, option, accepted range as --help and errors show it,
/// values that are in range)`.
fn options() -> Vec<(Vec<String>, &'static str, &'static str, &'static [&'static str])> {
    let free = root("maps/free50.json");
    let run = vec!["run".to_string(), free.clone()];
    let nav = vec!["navigate".to_string(), free.clone()];
    let conv = vec!["convert".to_string(), free.clone(), "/nonexistent/out.json".into()];
    let scen = vec!["scen".to_string(), root("tests/data/empty-8-8-random-1.scen")];
    let exp = vec!["experiment".to_string(), free.clone()];
    vec![
        (run.clone(), "--radius", "[0, 5793] cells", &["0"]),
        (run.clone(), "--ants", "[1, 10000]", &[]),
        (run.clone(), "--epochs", "[1, 100000]", &[]),
        (run.clone(), "--tau0", "(0, 1000000]", &["1e6"]),
        (run.clone(), "--rho", "[0, 1]", &["0"]),
        (run.clone(), "--alpha", "[0, 20]", &["0"]),
        (run.clone(), "--beta", "[0, 20]", &["0"]),
        (run.clone(), "--gamma", "[0, 100000] nodes", &["0"]),
        (run.clone(), "--k", "[0, 1]", &["0"]),
        (run.clone(), "--deposit", "[0, 1000000]", &["0", "1e6"]),
        (run.clone(), "--epsilon", "[0, 1000000000000]", &["0", "1e6"]),
        (run.clone(), "--max-steps", "[0, 100000000] steps", &["0"]),
        (run.clone(), "--escape-after", "[0, 100000000] steps", &["0"]),
        (exp, "--runs", "[1, 100000]", &[]),
        (nav.clone(), "--timeout", "(0, 86400] s", &[]),
        (nav.clone(), "--link-timeout", "(0, 3600] s", &[]),
        (nav.clone(), "--time-scale", "(0, 10000]", &[]),
        (nav.clone(), "--sensor-range", "(0, 1000] cm", &[]),
        (nav.clone(), "--noise", "[0, 1]", &["0"]),
        (nav.clone(), "--fault-rate", "[0, 1]", &["0"]),
        (nav.clone(), "--fault-duration", "[0, 3600] s", &["0"]),
        (nav, "--fault-after", "[0, 65535] waypoints", &["0"]),
        (run.clone(), "--seed", "[0, 18446744073709551615]", &["0"]),
        (conv.clone(), "--radius-cm", "[0, 100000000] cm", &["0", "1e6"]),
        (conv.clone(), "--cell-cm", "[0.01, 10000] cm", &[]),
        (conv.clone(), "--threshold", "[0, 1]", &["0"]),
        (conv, "--pixel-cm", "[0.01, 10000] cm", &[]),
        (scen, "--query-ms", "(0, 1000000000] ms", &["1e6"]),
    ]
}

#[test]
fn every_numeric_option_refuses_odd_values_with_its_range() {
    for (cmd, opt, range, in_range) in options() {
        for v in ODD.iter().filter(|v| !in_range.contains(v)) {
            // `--opt=VALUE` so that "-1" is not read as a flag.
            let arg = format!("{opt}={v}");
            let mut args: Vec<&str> = cmd.iter().map(String::as_str).collect();
            args.push(&arg);
            if cmd[0] == "navigate" {
                args.extend(["--robot", "sim"]);
            }
            let o = acotc(&args);
            no_panic(&args, &o);
            let e = stderr(&o);
            assert_eq!(o.status.code(), Some(2), "acotc {args:?}: {e}");
            assert!(e.contains(opt) && e.contains(range), "acotc {args:?} names neither {opt} nor {range}: {e}");
        }
    }
}

#[test]
fn help_shows_every_range() {
    let mut helps = std::collections::HashMap::new();
    for (cmd, opt, range, _) in options() {
        let text = helps.entry(cmd[0].clone()).or_insert_with(|| {
            let o = acotc(&[cmd[0].as_str(), "--help"]);
            assert_eq!(o.status.code(), Some(0));
            String::from_utf8_lossy(&o.stdout).into_owned()
        });
        let at = text.find(&format!("{opt} <")).unwrap_or_else(|| panic!("{} --help lacks {opt}", cmd[0]));
        let next = text[at + 2..].find("\n  -").map_or(text.len(), |i| at + 2 + i);
        assert!(text[at..next].contains(range), "{} --help: {opt} does not show {range}: {}", cmd[0], &text[at..next]);
    }
}

#[test]
fn the_issues_crashes_are_clear_messages() {
    let free = root("maps/free50.json");
    let cases: Vec<(Vec<&str>, i32, &str)> = vec![
        (vec!["navigate", &free, "--robot", "sim", "--timeout", "1e300"], 2, "--timeout"),
        (vec!["navigate", &free, "--robot", "sim", "--link-timeout", "1e300"], 2, "--link-timeout"),
        (vec!["navigate", &free, "--fault", "disconnect", "--fault-duration", "nan"], 2, "--fault-duration"),
        (vec!["run", &free, "--radius", "1e6"], 2, "[0, 5793] cells"),
        (vec!["run", &free, "--radius", "36"], 2, "--radius 36: robot radius 36 cells is outside 0..=35.4"),
        (vec!["optimal", &free, "--radius", "5000"], 2, "0..=35.4"),
        // Within the map's bound but larger than half its side: no cell is left, and that is the truth.
        (vec!["optimal", &free, "--radius", "30"], 1, "no route"),
        (vec!["run", &free, "--radius", "35"], 1, "no route"),
        (vec!["run", &free, "--start", "60,3"], 2, "--start (60,3) is off the map: x must lie in 0..=49"),
        (vec!["optimal", &free, "--target", "-1,3"], 2, "--target (-1,3) is off the map"),
        (vec!["experiment", &free, "--seed=18446744073709551615", "--runs", "2"], 2, "the seeds would pass"),
        (vec!["run", &free, "--start", "1e9,2"], 2, "--start"),
        (vec!["run", &free, "--preset", "exp9"], 2, "exp3c"),
        (vec!["navigate", &free, "--fault", "fire"], 2, "disconnect"),
        (vec!["navigate", &free, "--robot", "serial:"], 2, "--robot"),
        (vec!["navigate", &free, "--robot", "usb"], 2, "--robot"),
        (vec!["navigate", &free, "--robot", "ble:"], 2, "no device name after 'ble:'"),
        (vec!["navigate", &free, "--robot", "serial:/dev/x@0"], 2, "baud rate '0'"),
        // A link that cannot open is a link failure, exit 3.
        (vec!["navigate", &free, "--robot", "serial:/nonexistent/tty"], 3, "cannot open /nonexistent/tty"),
    ];
    for (args, code, needle) in cases {
        let o = acotc(&args);
        no_panic(&args, &o);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(code), "acotc {args:?}: {e}");
        assert!(e.contains(needle), "acotc {args:?} does not say {needle:?}: {e}");
    }
}

#[test]
fn map_fields_out_of_range_name_the_file_and_line() {
    let dir = tempfile::tempdir().expect("temp dir");
    let text = std::fs::read_to_string(root("maps/free50.json")).expect("map");
    let cases = [
        ("\"robot_radius\": 0.0", "\"robot_radius\": 1e6", "robot_radius"),
        ("\"robot_radius\": 0.0", "\"robot_radius\": -1", "robot_radius"),
        ("\"cell_size_cm\": 4.0", "\"cell_size_cm\": 1e300", "cell_size_cm"),
        ("\"cell_size_cm\": 4.0", "\"cell_size_cm\": 0", "cell_size_cm"),
    ];
    for (i, (from, to, key)) in cases.iter().enumerate() {
        assert!(text.contains(from), "free50.json has {from}");
        let p = dir.path().join(format!("bad{i}.json"));
        std::fs::write(&p, text.replacen(from, to, 1)).expect("write");
        let o = acotc(&["optimal", &p.to_string_lossy()]);
        no_panic(&[key], &o);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{to}: {e}");
        assert!(e.contains(&format!("bad{i}.json, line")), "{to}: {e}");
    }
    let start = regex_free_replace(&text, "\"start\"", "[900, 2]");
    let p = dir.path().join("start.json");
    std::fs::write(&p, start).expect("write");
    let o = acotc(&["run", &p.to_string_lossy()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("start (900,2) is off the map"), "{e}");
}

/// Replaces the JSON value after `key` (up to the closing bracket) by `value`.
fn regex_free_replace(text: &str, key: &str, value: &str) -> String {
    let at = text.find(key).expect("key") + key.len();
    let open = at + text[at..].find('[').expect("[");
    let close = open + text[open..].find(']').expect("]");
    format!("{}{value}{}", &text[..open], &text[close + 1..])
}

#[test]
fn stop_reasons_print_as_words() {
    let o = acotc(&["run", &root("maps/free50.json"), "--preset", "exp1"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("stopped: "), "{out}");
    for debug in ["MaxEpochs", "Converged", "Acceptable"] {
        assert!(!out.contains(debug), "{out}");
    }
}

#[test]
fn no_display_is_its_own_exit_code() {
    let out = Command::new(env!("CARGO_BIN_EXE_acotc"))
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .output()
        .expect("the binary runs");
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(4), "{e}");
    assert!(e.contains("cannot open a window"), "{e}");
}

#[test]
fn a_missing_map_file_is_named_once_with_its_reason_once() {
    let args = ["run", "maps/free5O.json"];
    let o = acotc(&args);
    no_panic(&args, &o);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("maps/free5O.json"), "names the file: {e}");
    assert_eq!(e.matches("os error").count(), 1, "the OS reason once: {e}");
}

#[test]
fn compare_runs_are_bounded_like_experiment_runs() {
    let args = ["compare", &root("maps/free50.json"), "--runs", "100000000"];
    let o = acotc(&args);
    no_panic(&args, &o);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--runs") && stderr(&o).contains("[1, 100000]"), "{}", stderr(&o));
}
