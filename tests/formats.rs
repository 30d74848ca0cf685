//! Map formats: ROS map_server YAML + PGM/PNG, bare PGM, pictures, exporters, round trips, and
//! loaders that never panic on malformed input.

use std::path::{Path, PathBuf};

use acotc::map::GridMap;
use acotc::map::formats::{self, Format, LoadOptions, pgm, ros};
use proptest::prelude::*;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

/// The rows of `expected_occupancy.txt`, lower-left cell first.
fn expected_occupancy() -> Vec<Vec<i8>> {
    let text = std::fs::read_to_string(data("ros/expected_occupancy.txt")).expect("fixture");
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| l.split_whitespace().map(|v| v.parse().expect("number")).collect())
        .collect()
}

#[test]
fn nav2_test_map_loads_to_expected_occupancy() {
    let want = expected_occupancy();
    for yaml in ["ros/testmap.yaml", "ros/testmap_pgm.yaml"] {
        let r = ros::load_with(&data(yaml), &ros::RosOptions::default()).expect("loads");
        let (w, h) = (r.map.width(), r.map.height());
        assert_eq!((w, h), (10, 10));
        let flat: Vec<i8> = want.iter().flatten().copied().collect();
        assert_eq!(r.occupancy, flat, "{yaml}");
        // The grid keeps the picture upright: its row y is ROS row h − 1 − y.
        for y in 0..h {
            for (x, &v) in want[h - 1 - y].iter().enumerate() {
                assert_eq!(r.map.is_obstacle((x as i32, y as i32)), v != 0, "{yaml} ({x},{y})");
            }
        }
        assert_eq!(r.meta.origin, [2.0, 3.0, 1.0]);
        assert_eq!(r.meta.mode, ros::Mode::Trinary);
        assert!((r.map.cell_size_cm() - 10.0).abs() < 1e-12);
        assert_eq!(r.map.name(), Path::new(yaml).file_stem().and_then(|s| s.to_str()).expect("stem"));
    }
}

#[test]
fn unknown_cells_are_switchable() {
    let path = data("ros/willow-2010-02-18-0.10.yaml");
    let blocked = ros::load_with(&path, &ros::RosOptions::default()).expect("loads");
    let opts = ros::RosOptions { unknown_is_obstacle: false, ..ros::RosOptions::default() };
    let open = ros::load_with(&path, &opts).expect("loads");
    // Counts from an independent reading of the ROS rule: 544 occupied, 109207 free, 234377 unknown.
    assert_eq!((blocked.map.width(), blocked.map.height()), (566, 608));
    assert_eq!(blocked.map.obstacle_count(), 544 + 234_377);
    assert_eq!(open.map.obstacle_count(), 544);
    assert_eq!(blocked.occupancy.iter().filter(|&&v| v == -1).count(), 234_377);
    assert!((blocked.map.cell_size_cm() - 10.0).abs() < 1e-12);

    let mut lo = LoadOptions::default();
    lo.ros.unknown_is_obstacle = false;
    assert_eq!(formats::load_with(&path, &lo).expect("loads").obstacle_count(), 544);
}

#[test]
fn depot_trinary() {
    let m = formats::load(&data("ros/depot.yaml")).expect("loads");
    assert_eq!((m.width(), m.height(), m.obstacle_count()), (604, 307, 5947));
    assert!((m.cell_size_cm() - 5.0).abs() < 1e-12);
}

#[test]
fn scale_raw_and_negate_modes() {
    let dir = tempfile::tempdir().expect("tmp");
    // Pixels 0, 100, 128, 205, 254, 255 in each of two rows.
    std::fs::write(dir.path().join("g.pgm"), b"P2\n6 2\n255\n0 100 128 205 254 255\n0 100 128 205 254 255\n")
        .expect("write");
    let load = |extra: &str| {
        let y = dir.path().join("g.yaml");
        std::fs::write(&y, format!("image: g.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n{extra}")).expect("write");
        ros::load_with(&y, &ros::RosOptions::default()).expect("loads").occupancy[..6].to_vec()
    };
    assert_eq!(load("negate: 0\n"), [100, -1, -1, -1, 0, 0]);
    assert_eq!(load("negate: 1\n"), [0, -1, -1, 100, 100, 100]);
    // p = 1 − v/255; scale: rint(100 · (p − 0.196) / (0.65 − 0.196)) between the thresholds.
    assert_eq!(load("mode: scale\n"), [100, 91, 67, 0, 0, 0]);
    assert_eq!(load("mode: raw\n"), [0, 100, -1, -1, -1, -1]);
}

#[test]
fn sixteen_bit_and_comments() {
    let dir = tempfile::tempdir().expect("tmp");
    let mut bytes = b"P5\n# made by hand\n3 2\n# another\n65535\n".to_vec();
    for v in [0u16, 40000, 65535, 0, 40000, 65535] {
        bytes.extend_from_slice(&v.to_be_bytes());
    }
    std::fs::write(dir.path().join("w.pgm"), &bytes).expect("write");
    std::fs::write(dir.path().join("w.yaml"), "image: w.pgm\nresolution: 0.02\n").expect("write");
    let r = ros::load_with(&dir.path().join("w.yaml"), &ros::RosOptions::default()).expect("loads");
    assert_eq!(r.occupancy, [100, -1, 0, 100, -1, 0]);
    assert!((r.map.cell_size_cm() - 2.0).abs() < 1e-12);
}

#[test]
fn pictures_threshold_and_downscale() {
    let dir = tempfile::tempdir().expect("tmp");
    let mut img = image::GrayImage::from_pixel(8, 6, image::Luma([255]));
    img.put_pixel(1, 1, image::Luma([10]));
    img.put_pixel(6, 4, image::Luma([120]));
    img.put_pixel(3, 0, image::Luma([140]));
    let png = dir.path().join("pic.png");
    img.save(&png).expect("png");
    let m = formats::load(&png).expect("loads");
    assert_eq!((m.width(), m.height()), (8, 6));
    let blocked: Vec<(i32, i32)> = (0..m.len()).filter(|&i| m.obstacles()[i]).map(|i| m.cell(i)).collect();
    assert_eq!(blocked, [(1, 1), (6, 4)]);
    let mut lo = LoadOptions::default();
    lo.image.threshold = 0.6;
    assert_eq!(formats::load_with(&png, &lo).expect("loads").obstacle_count(), 3);
    lo.image.pixel_cm = 2.0;
    lo.cell_cm = Some(4.0);
    let c = formats::load_with(&png, &lo).expect("loads");
    assert_eq!((c.width(), c.height(), c.cell_size_cm()), (4, 3, 4.0));
    assert_eq!(c.obstacle_count(), 3);
    assert!(c.is_obstacle((0, 0)) && c.is_obstacle((1, 0)) && c.is_obstacle((3, 2)));

    // RGB JPEG: a black square on white survives compression.
    let mut rgb = image::RgbImage::from_pixel(16, 16, image::Rgb([255, 255, 255]));
    for y in 4..12 {
        for x in 4..12 {
            rgb.put_pixel(x, y, image::Rgb([0, 0, 0]));
        }
    }
    let jpg = dir.path().join("pic.jpg");
    rgb.save(&jpg).expect("jpeg");
    let j = formats::load(&jpg).expect("loads");
    assert!(j.is_obstacle((7, 7)) && !j.is_obstacle((0, 0)));
    assert!((60..=68).contains(&j.obstacle_count()), "{}", j.obstacle_count());
}

#[test]
fn formats_by_extension() {
    for (name, f) in [
        ("a.json", Format::Native),
        ("a.MAP", Format::MovingAi),
        ("a.yaml", Format::Ros),
        ("a.yml", Format::Ros),
        ("a.pgm", Format::Pgm),
        ("a.png", Format::Image),
        ("a.jpeg", Format::Image),
    ] {
        assert_eq!(Format::from_path(Path::new(name)).expect("known"), f);
    }
    assert!(Format::from_path(Path::new("a.bmp")).is_err());
    let dir = tempfile::tempdir().expect("tmp");
    let m = GridMap::new(4, 4).expect("size");
    let e = formats::save(&m, &dir.path().join("x.jpg")).expect_err("lossy");
    assert!(e.to_string().contains("JPEG is lossy"), "{e}");
}

fn sample_map() -> GridMap {
    let mut m = GridMap::new(7, 5).expect("size");
    for c in [(0, 0), (3, 1), (6, 4), (2, 3)] {
        m.set_obstacle(c, true);
    }
    m.set_start((1, 1));
    m.set_target((5, 3));
    m.set_cell_size_cm(7.5).expect("cell");
    m.set_robot_radius(0.5).expect("radius");
    m
}

#[test]
fn exports_load_back() {
    let dir = tempfile::tempdir().expect("tmp");
    let m = sample_map();
    for ext in ["json", "yaml", "map", "pgm", "png"] {
        let p = dir.path().join(format!("m.{ext}"));
        formats::save(&m, &p).expect("saves");
        let mut back = formats::load(&p).expect("loads");
        assert_eq!(back.obstacles(), m.obstacles(), "{ext}");
        if matches!(ext, "json" | "yaml") {
            back.set_name(m.name());
            assert_eq!(back, m, "{ext}: everything round-trips");
        }
    }
    assert!(dir.path().join("m.pgm").is_file());
    // ROS metadata survives a ROS → ROS save.
    let r = ros::load_with(&data("ros/testmap.yaml"), &ros::RosOptions::default()).expect("loads");
    let out = dir.path().join("copy.yaml");
    ros::save_with(&r.map, &out, &r.meta).expect("saves");
    let back = ros::load_with(&out, &ros::RosOptions::default()).expect("loads");
    assert_eq!(back.meta.origin, [2.0, 3.0, 1.0]);
    assert_eq!(back.map.obstacles(), r.map.obstacles());
    assert_eq!(back.meta.image, PathBuf::from("copy.pgm"));
}

fn err_of(name: &str, bytes: &[u8]) -> String {
    let dir = tempfile::tempdir().expect("tmp");
    let p = dir.path().join(name);
    std::fs::write(&p, bytes).expect("write");
    let e = formats::load(&p).expect_err("malformed").to_string();
    assert!(e.contains(name), "the error names the file: {e}");
    e
}

#[test]
fn malformed_inputs_give_clear_errors() {
    // Truncated PGM raster, header lies about the size, bad numbers, pixel above maxval.
    assert!(err_of("a.pgm", b"P5\n4 4\n255\n\x00\x00").contains("truncated raster: 2 of 16 bytes"));
    assert!(err_of("b.pgm", b"P5\n1 1\n255\n\x00\x00\x00").contains("bytes after the 1 × 1 raster"));
    assert!(err_of("c.pgm", b"P2\n2 1\n255\n1 x\n").contains("line 4: pixel 'x' is not a whole number"));
    assert!(err_of("d.pgm", b"P5\n-2 1\n255\n").contains("line 2: width '-2'"));
    assert!(err_of("e.pgm", b"P5\n1 1\n70000\n").contains("maxval 70000"));
    assert!(err_of("f.pgm", b"P5\n1 1\n").contains("truncated header"));
    assert!(err_of("g.pgm", b"P5\n1 1\n255\n\x00").contains("map size 1 × 1"));
    // YAML: missing image, bad number, missing key.
    let e = err_of("h.yaml", b"image: nowhere.pgm\nresolution: 0.05\n");
    assert!(e.contains("h.yaml, line 1: image '") && e.contains("nowhere.pgm' cannot be read"), "{e}");
    assert!(err_of("i.yaml", b"image: a.pgm\nresolution: fast\n").contains("line 2: resolution is 'fast'"));
    assert!(err_of("j.yaml", b"resolution: 0.1\n").contains("missing key 'image'"));
    assert!(err_of("k.yaml", b"image: a.pgm\nresolution: 0.1\nnegate: 2\n").contains("line 3: negate is 2"));
    assert!(err_of("l.yaml", b"image: a.pgm\nresolution: 0.1\nfree_thresh: 0.9\n").contains("above occupied_thresh"));
    // Corrupt picture.
    assert!(err_of("m.png", b"\x89PNG\r\n\x1a\nnot really").contains("m.png"));
    assert!(err_of("n.png", b"hello").contains("not a PNG or JPEG"));
    // A YAML naming a broken image names the image.
    let dir = tempfile::tempdir().expect("tmp");
    std::fs::write(dir.path().join("bad.pgm"), b"P5\n3 3\n255\n\x00").expect("write");
    std::fs::write(dir.path().join("o.yaml"), b"image: bad.pgm\nresolution: 0.1\n").expect("write");
    let e = formats::load(&dir.path().join("o.yaml")).expect_err("bad").to_string();
    assert!(e.contains("bad.pgm") && e.contains("truncated raster"), "{e}");
}

#[test]
fn coarsen_keeps_every_obstacle() {
    let m = sample_map();
    let c = formats::coarsen(&m, 15.0).expect("coarsens");
    assert_eq!((c.width(), c.height(), c.cell_size_cm()), (4, 3, 15.0));
    for i in 0..m.len() {
        let (x, y) = m.cell(i);
        if m.obstacles()[i] {
            assert!(c.is_obstacle((x / 2, y / 2)));
        }
    }
    assert_eq!((c.start(), c.target(), c.robot_radius()), ((0, 0), (2, 1), 0.25));
    assert_eq!(formats::coarsen(&m, 7.0).expect("no-op"), m);
    assert!(formats::coarsen(&m, 500.0).is_err());
}

fn arb_map() -> impl Strategy<Value = GridMap> {
    (2usize..40, 2usize..40).prop_flat_map(|(w, h)| {
        (proptest::collection::vec(any::<bool>(), w * h), 0.01f64..100.0, 0.0f64..5.0, 0..w as i32, 0..h as i32)
            .prop_map(move |(mask, cm, r, sx, sy)| {
                let mut m = GridMap::from_obstacles(w, h, mask).expect("size");
                m.set_cell_size_cm(cm).expect("cell");
                m.set_robot_radius(r.min(m.max_robot_radius())).expect("radius");
                m.set_start((sx, sy));
                m.set_target((w as i32 - 1 - sx, h as i32 - 1 - sy));
                m.set_name("m");
                m
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]

    #[test]
    fn round_trips_on_random_grids(m in arb_map()) {
        let dir = tempfile::tempdir().expect("tmp");
        for ext in ["json", "yaml", "map", "pgm", "png"] {
            let p = dir.path().join(format!("m.{ext}"));
            formats::save(&m, &p).expect("saves");
            let back = formats::load(&p).expect("loads");
            prop_assert_eq!(back.obstacles(), m.obstacles(), "{}", ext);
            if matches!(ext, "json" | "yaml") {
                prop_assert_eq!(&back, &m, "{}", ext);
            }
        }
    }

    #[test]
    fn pgm_decoder_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..200)) {
        let _ = pgm::decode(&bytes, Path::new("x.pgm"));
        let mut b = b"P5\n".to_vec();
        b.extend_from_slice(&bytes);
        let _ = pgm::decode(&b, Path::new("x.pgm"));
        let mut b = b"P2 3 2 ".to_vec();
        b.extend_from_slice(&bytes);
        let _ = pgm::decode(&b, Path::new("x.pgm"));
    }

    #[test]
    fn loaders_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..300), text in "[ -~\n\t]{0,200}") {
        let dir = tempfile::tempdir().expect("tmp");
        std::fs::write(dir.path().join("img.pgm"), b"P5\n2 2\n255\n\x00\x00\x00\x00").expect("write");
        for name in ["a.json", "a.map", "a.yaml", "a.pgm", "a.png", "a.jpg"] {
            let p = dir.path().join(name);
            std::fs::write(&p, &bytes).expect("write");
            let _ = formats::load(&p);
            std::fs::write(&p, text.as_bytes()).expect("write");
            let _ = formats::load(&p);
        }
        let p = dir.path().join("b.yaml");
        std::fs::write(&p, format!("image: img.pgm\nresolution: 0.1\n{text}")).expect("write");
        let _ = formats::load(&p);
        let _ = formats::scen::parse(&text, Path::new("a.scen"));
    }
}
