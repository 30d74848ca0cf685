//! `acotc run --gif`: the run as an animated GIF, decoded again with the `gif` crate.

mod common;
use common::acotc;

use std::path::Path;

use serde_json::Value;

fn run_json(args: &[&str]) -> Value {
    let out = acotc(args);
    assert!(out.status.success(), "exit {:?}: {}", out.status.code(), String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

/// The frames of a GIF: (width, height, frame count), each frame the full canvas.
fn decode(path: &Path) -> (u16, u16, Vec<gif::Frame<'static>>) {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut d = opts.read_info(std::fs::File::open(path).expect("the GIF exists")).expect("a GIF header");
    let (w, h) = (d.width(), d.height());
    let mut frames = Vec::new();
    while let Some(f) = d.read_next_frame().expect("a frame decodes") {
        assert_eq!((f.width, f.height), (w, h), "every frame covers the canvas");
        frames.push(f.clone());
    }
    (w, h, frames)
}

/// Frames at epochs 0, N, 2N, … and at the last epoch.
fn expected_frames(epochs: usize, every: usize) -> usize {
    epochs.div_ceil(every) + usize::from(!(epochs - 1).is_multiple_of(every))
}

#[test]
fn a_frame_per_epoch_and_per_n_epochs() {
    let dir = tempfile::tempdir().expect("temp dir");
    for every in [1usize, 3] {
        let gif = dir.path().join(format!("run{every}.gif"));
        let g = gif.to_str().expect("utf-8");
        let e = every.to_string();
        let args = ["run", "maps/rooms50.json", "--json", "--no-converge-stop", "--epochs", "8", "--gif", g];
        let mut args = args.to_vec();
        args.extend(["--gif-every", &e]);
        let run = run_json(&args);
        let epochs = run["epochs_run"].as_u64().expect("epochs") as usize;
        let (w, h, frames) = decode(&gif);
        assert_eq!(frames.len(), expected_frames(epochs, every), "every {every}, {epochs} epochs");
        // rooms50 is 50 × 50 cells at 10 px, beside the legend.
        assert!((500..=800).contains(&w) && (500..=600).contains(&h), "{w}×{h}");
        // Frames differ: the pheromone and the routes move.
        assert_ne!(frames[0].buffer, frames[frames.len() - 1].buffer);
    }
}

#[test]
fn a_large_map_stays_small() {
    let dir = tempfile::tempdir().expect("temp dir");
    // A 520 × 520 map with a wall: larger than 512, so it is pooled; 150 epochs, more than the frames.
    let mut text = String::from("type octile\nheight 520\nwidth 520\nmap\n");
    for y in 0..520 {
        let row: String = (0..520).map(|x| if x == 260 && y < 400 { '@' } else { '.' }).collect();
        text.push_str(&row);
        text.push('\n');
    }
    let map = dir.path().join("big.map");
    std::fs::write(&map, text).expect("writes");
    let gif = dir.path().join("big.gif");
    let run = run_json(&[
        "run",
        map.to_str().expect("utf-8"),
        "--start",
        "5,5",
        "--target",
        "40,30",
        "--ants",
        "4",
        "--epochs",
        "150",
        "--no-converge-stop",
        "--max-labels",
        "0",
        "--json",
        "--gif",
        gif.to_str().expect("utf-8"),
    ]);
    let epochs = run["epochs_run"].as_u64().expect("epochs") as usize;
    let (w, h, frames) = decode(&gif);
    assert!(w <= 512 + 200 && h <= 512 + 40, "{w}×{h}");
    assert!((2..=120).contains(&frames.len()), "{} frames for {epochs} epochs", frames.len());
    let bytes = std::fs::metadata(&gif).expect("written").len();
    assert!(bytes < 12_000_000, "{bytes} bytes");
}

#[test]
fn a_gif_that_cannot_be_written_is_bad_input() {
    let out = acotc(&["run", "maps/free50.json", "--epochs", "2", "--gif", "/no/such/folder/run.gif"]);
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stderr).contains("run.gif"));
}
