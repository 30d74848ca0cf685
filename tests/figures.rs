//! `acotc figures DIR` and the `acotc::plot` drawing API.

use acotc::map::GridMap;
use acotc::plot::{self, LegendAt, LineChart, MapView, Marker, Polyline, Series};

mod common;
use common::acotc;

/// Width and height from a PNG's IHDR chunk, after checking the signature.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert!(bytes.len() > 24, "too short for a PNG");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "not a PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |i: usize| u32::from_be_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    (be(16), be(20))
}

const FILES: [&str; 8] =
    ["fig5.png", "fig6.png", "fig7.png", "fig8.png", "fig9.png", "fig10.png", "fig11.png", "fig12.png"];

#[test]
fn writes_every_figure_as_a_png_of_its_stated_size_the_same_twice() {
    let tmp = tempfile::tempdir().unwrap();
    let (one, two) = (tmp.path().join("one/nested"), tmp.path().join("two"));
    let mut outputs = Vec::new();
    for dir in [&one, &two] {
        let out = acotc(&["figures".as_ref(), dir.as_os_str()]);
        assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
        outputs.push(String::from_utf8(out.stdout).unwrap());
    }
    let lines: Vec<&str> = outputs[0].lines().collect();
    assert_eq!(lines.len(), FILES.len(), "one line per file: {}", outputs[0]);
    for (file, line) in FILES.iter().zip(&lines) {
        let path = one.join(file);
        assert!(line.starts_with(&path.display().to_string()), "{line}");
        let bytes = std::fs::read(&path).unwrap();
        let (w, h) = png_size(&bytes);
        assert!(line.contains(&format!("({w}×{h})")), "the line states the size: {line}");
        assert!(w >= 600 && h >= 450, "{file} is {w}×{h}");
        let decoded = image::load_from_memory(&bytes).unwrap();
        assert_eq!((decoded.width(), decoded.height()), (w, h));
        // Fig. 12 (a) is Experiment 4 on the simulated robot, which runs against the clock (its
        // trajectory depends on thread timing); every other figure is the same bytes twice.
        if *file != "fig12.png" {
            assert_eq!(bytes, std::fs::read(two.join(file)).unwrap(), "{file} differs between two runs");
        }
    }
    // Nothing but the figures is left in the folder (no temporary files).
    let mut names: Vec<String> =
        std::fs::read_dir(&one).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    let mut want: Vec<String> = FILES.iter().map(|s| s.to_string()).collect();
    want.sort();
    assert_eq!(names, want);
}

#[test]
fn a_file_in_place_of_the_folder_is_bad_input_naming_it() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("taken");
    std::fs::write(&file, "x").unwrap();
    for dir in [file.clone(), file.join("below")] {
        let out = acotc(&["figures".as_ref(), dir.as_os_str()]);
        assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(&dir.display().to_string()), "the error names the path: {err}");
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn fig12b_replans_around_the_obstacle_from_the_robots_cell() {
    let r = acotc::figures::paper::fig12b().unwrap();
    let robot = r.first[r.at];
    assert_eq!(r.second.first(), Some(&robot));
    assert_eq!(r.second.last(), Some(&r.map.target()));
    assert!(!r.obstacle.is_empty());
    assert!(r.obstacle.iter().any(|c| r.first.contains(c)), "the obstacle lies on the first route");
    assert!(r.second.iter().all(|c| !r.obstacle.contains(c) && !r.map.is_obstacle(*c)));
    assert!(r.second.windows(2).all(|w| (w[0].0 - w[1].0).abs() <= 1 && (w[0].1 - w[1].1).abs() <= 1));
    assert!(r.detour().is_some());
}

#[test]
fn fig11_panels_hold_the_first_epoch_routes() {
    let panels = acotc::figures::paper::fig11_panels().unwrap();
    assert_eq!(panels.iter().map(|p| p.routes.len()).collect::<Vec<_>>(), vec![1, 1, 3, 3]);
    for p in &panels {
        for (route, ant) in &p.routes {
            assert_eq!((route.first(), route.last()), (Some(&(2, 2)), Some(&(48, 48))));
            assert!(ant.cost.is_some_and(|c| c.length >= 46.0 * std::f64::consts::SQRT_2 - 1e-9));
        }
    }
}

#[test]
fn fig8_routes_are_equally_long_and_the_straighter_costs_less() {
    let (a, b) = acotc::figures::paper::fig8_routes();
    let cost = acotc::fuzzy::PathCost::paper(acotc::fuzzy::DEFAULT_K);
    let d0 = acotc::map::distance((1, 1), (10, 10));
    let (ca, cb) = (cost.evaluate(&a, d0), cost.evaluate(&b, d0));
    assert_eq!(ca.length, cb.length);
    assert!(ca.effort < cb.effort && ca.cost < cb.cost);
}

#[test]
fn a_map_view_renders_at_the_asked_size_and_writes_atomically() {
    let mut map = GridMap::new(30, 20).unwrap();
    map.set_obstacle((10, 10), true);
    let cs = acotc::map::CSpace::with_radius(&map, 1.0);
    let tau = vec![0.5; map.len()];
    let view = MapView::new("test", &map)
        .cspace(&cs)
        .pheromone(&tau)
        .line(Polyline::route("r", &[(2, 2), (3, 3), (4, 3)], plot::BLUE))
        .line(Polyline::trajectory("t", vec![(2.0, 2.0), (3.4, 2.9)], plot::ORANGE).dashed())
        .marker(Marker::start(map.start()))
        .marker(Marker::robot((3.4, 2.9)))
        .marker(Marker::new_obstacles(&[(12, 12)]))
        .legend(LegendAt::Below);
    let c = acotc::map::cell_centre_cm((3, 7), 4.0);
    assert_eq!(plot::cm_to_cells(c, 4.0), (3.0, 7.0));
    let png = plot::render_png((640, 480), |a| plot::draw_map(a, &view)).unwrap();
    assert_eq!(png_size(&png), (640, 480));
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("m.png");
    plot::write_png(&path, (640, 480), |a| plot::draw_map(a, &view)).unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), png);
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 1);
    // An unwritable path is an error naming it.
    let bad = tmp.path().join("m.png/x.png");
    let e = plot::write_png(&bad, (640, 480), |a| plot::draw_map(a, &view)).unwrap_err();
    assert!(e.to_string().contains(&bad.display().to_string()), "{e}");
}

#[test]
fn a_chart_without_points_is_an_error_not_a_panic() {
    let chart = LineChart::new("empty", "x", "y").series(Series::new("none", Vec::new(), plot::RED));
    assert!(matches!(
        plot::render_png((600, 450), |a| plot::draw_line_chart(a, &chart)),
        Err(plot::PlotError::Empty(_))
    ));
    let tiny = GridMap::new(50, 50).unwrap();
    let view = MapView::new("too small", &tiny);
    assert!(plot::render_png((60, 40), |a| plot::draw_map(a, &view)).is_err());
}
