//! `acotc navigate --gif`: a navigation with the simulated robot as an animated GIF, decoded
//! again with the `gif` crate; its frames and size are the ones the command reports.

mod common;

use std::path::Path;

/// The size and the frame count of a GIF; every frame covers the canvas.
fn decode(path: &Path) -> (u16, u16, usize) {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::Indexed);
    let mut d = opts.read_info(std::fs::File::open(path).expect("the GIF exists")).expect("a GIF header");
    let (w, h) = (d.width(), d.height());
    let mut n = 0;
    while let Some(f) = d.read_next_frame().expect("a frame decodes") {
        assert_eq!((f.width, f.height), (w, h), "every frame covers the canvas");
        n += 1;
    }
    (w, h, n)
}

#[test]
fn the_gif_has_the_frames_and_size_the_json_reports() {
    let dir = tempfile::tempdir().expect("temp dir");
    let gif = dir.path().join("nav.gif");
    let g = gif.to_str().expect("utf-8");
    let args = ["navigate", "maps/free50.json", "--robot", "sim", "--world", "maps/cluttered50.json"];
    let out = common::acotc(&[&args[..], &["--json", "--quiet", "--gif", g]].concat());
    assert!(out.status.success(), "exit {:?}: {}", out.status.code(), common::stderr(&out));
    let v = common::json(&out);
    let (w, h, n) = decode(&gif);
    assert_eq!(v["gif_frames"].as_u64(), Some(n as u64), "{v}");
    assert_eq!(v["gif_size_px"], serde_json::json!([w, h]));
    assert_eq!(v["gif_bytes"].as_u64(), Some(std::fs::metadata(&gif).expect("the file").len()));
    // 50 cells at 10 px beside the 200-pixel legend, below the 26-pixel title strip.
    assert_eq!((w, h), (700, 526));
    // At least the first plan, a waypoint and the end; at most 150.
    assert!((3..=150).contains(&n), "{n} frames");
    // A frame per plan, waypoint reached and new obstacle (and the end), unless thinned.
    let events = v["events"].as_array().expect("events");
    let of_interest = events
        .iter()
        .filter(|e| {
            let k = e["kind"].as_str().unwrap_or("");
            matches!(k, "planned" | "reached" | "forgotten") || (k == "obstacle" && e["new"] == true)
        })
        .count();
    assert!(n <= of_interest + 1 && (of_interest <= 149 || n >= 75), "{n} frames, {of_interest} events");
    if of_interest < 150 {
        assert_eq!(n, of_interest + 1);
    }
}

#[test]
fn the_text_names_the_frames_and_gif_every_thins_them() {
    let dir = tempfile::tempdir().expect("temp dir");
    let mut counts = Vec::new();
    for every in ["1", "3"] {
        let gif = dir.path().join(format!("nav{every}.gif"));
        let g = gif.to_str().expect("utf-8");
        let out = common::acotc(&["navigate", "maps/free50.json", "--quiet", "--gif", g, "--gif-every", every]);
        assert!(out.status.success(), "exit {:?}: {}", out.status.code(), common::stderr(&out));
        let text = common::stdout(&out);
        let (_, _, n) = decode(&gif);
        let line = format!("gif: {n} frame{}, 700×526 px", if n == 1 { "" } else { "s" });
        assert!(text.contains(&line), "{line:?} in {text}");
        assert!(text.contains(&gif.display().to_string()), "{text}");
        counts.push(n);
    }
    // Every third event of interest (the first among them) and the end.
    assert!(counts[1] < counts[0] && counts[1] >= (counts[0] - 1).div_ceil(3), "{counts:?}");
}

#[test]
fn a_gif_in_a_missing_directory_is_exit_2_naming_the_file() {
    let dir = tempfile::tempdir().expect("temp dir");
    let gif = dir.path().join("no-such-dir").join("nav.gif");
    let g = gif.to_str().expect("utf-8");
    let out = common::acotc(&["navigate", "maps/free50.json", "--quiet", "--gif", g]);
    assert_eq!(out.status.code(), Some(2), "{}", common::stderr(&out));
    assert!(common::stderr(&out).contains(g), "{}", common::stderr(&out));
    assert!(!gif.exists());
    // --gif-every needs --gif.
    let out = common::acotc(&["navigate", "maps/free50.json", "--gif-every", "2"]);
    assert_eq!(out.status.code(), Some(2), "{}", common::stderr(&out));
}
