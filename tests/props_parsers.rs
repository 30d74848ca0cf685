//! Every parser fed arbitrary bytes and structured mutations of valid files: it returns a map or
//! an error, never panics, and what it returns can be planned on (C-space, blocked ends) without a
//! panic either.
//!
//! `cargo test --test props_parsers` runs 1 000 cases per parser; the long run,
//! `cargo test --test props_parsers -- --ignored`, runs 100 000 per parser.

use std::path::Path;

use acotc::map::formats::{image, movingai, native, pgm, ros, scen};
use acotc::map::{CSpace, GridMap};
use acotc::robot::protocol::{Decoder, FromRobot, ToRobot, decode_line};
use proptest::prelude::*;

const NATIVE: &[u8] = include_bytes!("../maps/cluttered50.json");
const MOVINGAI: &[u8] = include_bytes!("data/empty-8-8.map");
const SCEN: &[u8] = include_bytes!("data/empty-8-8-random-1.scen");
const ROS_YAML: &[u8] = include_bytes!("data/ros/testmap.yaml");
const PGM: &[u8] = include_bytes!("data/ros/testmap.pgm");
const PNG: &[u8] = include_bytes!("data/ros/testmap.png");
/// A small JPEG, made once (no JPEG fixture ships).
static JPEG: std::sync::LazyLock<&'static [u8]> = std::sync::LazyLock::new(|| {
    let img = ::image::GrayImage::from_fn(16, 12, |x, y| ::image::Luma([if (x + y) % 5 == 0 { 0 } else { 255 }]));
    let mut out = Vec::new();
    ::image::DynamicImage::ImageLuma8(img)
        .write_to(&mut std::io::Cursor::new(&mut out), ::image::ImageFormat::Jpeg)
        .expect("JPEG encoding of a small image");
    Box::leak(out.into_boxed_slice())
});
const PROTOCOL: &[u8] = b"$HELLO,1,SIMBOT*5B\n$POSE,1,20,20,0,F*00\n$OBST,2,40,44*00\n$NEXT,3*00\n";

/// Numbers that have broken parsers elsewhere: huge, tiny, negative, not a number at all.
const ODD_NUMBERS: [&str; 14] = [
    "0",
    "-1",
    "1e300",
    "-1e300",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "1e-320",
    "18446744073709551616",
    "8193",
    "99999999",
    "0.0000001",
    "",
];

/// One edit of a file.
#[derive(Clone, Debug)]
enum Edit {
    /// Flip some bits of the byte at this position (mod the length).
    Flip(usize, u8),
    /// Insert a byte.
    Insert(usize, u8),
    /// Delete a byte.
    Delete(usize),
    /// Replace the n-th number in the text by an odd one.
    Number(usize, usize),
    /// Cut the file here.
    Truncate(usize),
    /// Repeat a slice (duplicated rows, keys).
    Repeat(usize, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), 1u8..=255).prop_map(|(p, m)| Edit::Flip(p, m)),
        (any::<usize>(), any::<u8>()).prop_map(|(p, b)| Edit::Insert(p, b)),
        any::<usize>().prop_map(Edit::Delete),
        (any::<usize>(), 0..ODD_NUMBERS.len()).prop_map(|(n, k)| Edit::Number(n, k)),
        any::<usize>().prop_map(Edit::Truncate),
        (any::<usize>(), 1usize..64).prop_map(|(p, n)| Edit::Repeat(p, n)),
    ]
}

/// The byte ranges of the numbers (runs of digits, '.', '-', 'e') in `b`.
fn numbers(b: &[u8]) -> Vec<(usize, usize)> {
    let is_num = |c: u8| c.is_ascii_digit() || c == b'.' || c == b'-';
    let mut v = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() {
            let mut s = i;
            while s > 0 && is_num(b[s - 1]) {
                s -= 1;
            }
            let mut e = i;
            while e < b.len() && (is_num(b[e]) || b[e] == b'e') {
                e += 1;
            }
            v.push((s, e));
            i = e;
        } else {
            i += 1;
        }
    }
    v
}

fn apply(original: &[u8], edits: &[Edit]) -> Vec<u8> {
    let mut b = original.to_vec();
    for e in edits {
        let n = b.len().max(1);
        match *e {
            Edit::Flip(p, m) => {
                if !b.is_empty() {
                    b[p % n] ^= m;
                }
            }
            Edit::Insert(p, x) => b.insert(p % (b.len() + 1), x),
            Edit::Delete(p) => {
                if !b.is_empty() {
                    b.remove(p % n);
                }
            }
            Edit::Number(k, odd) => {
                let spans = numbers(&b);
                if let Some(&(s, e)) = spans.get(k % spans.len().max(1)) {
                    b.splice(s..e, ODD_NUMBERS[odd].bytes());
                }
            }
            Edit::Truncate(p) => b.truncate(p % n),
            Edit::Repeat(p, len) => {
                let s = p % n;
                let e = (s + len).min(b.len());
                let piece = b[s.min(e)..e].to_vec();
                b.splice(e..e, piece);
            }
        }
    }
    b
}

/// A valid file mutated, or arbitrary bytes.
fn input(valid: &'static [u8]) -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        3 => prop::collection::vec(edit(), 1..6).prop_map(move |e| apply(valid, &e)),
        1 => prop::collection::vec(any::<u8>(), 0..300),
    ]
}

/// What the planner does first with a loaded map: none of it may panic.
fn use_map(m: &GridMap) {
    let cs = CSpace::new(m);
    for c in [m.start(), m.target()] {
        let _ = cs.why_blocked(m, c);
    }
    assert!(m.robot_radius() <= m.max_robot_radius());
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn native_case(b: &[u8]) {
    if let Ok(m) = native::parse(&text(b), Path::new("fuzz.json")) {
        use_map(&m);
    }
}

fn movingai_case(b: &[u8]) {
    if let Ok(m) = movingai::parse(&text(b), Path::new("fuzz.map")) {
        use_map(&m);
    }
}

fn scen_case(b: &[u8]) {
    if let Ok(v) = scen::parse(&text(b), Path::new("fuzz.scen")) {
        for s in v {
            assert!(s.line >= 1);
        }
    }
}

fn ros_case(yaml: &[u8], img: &[u8]) {
    let path = Path::new("fuzz.yaml");
    let t = text(yaml);
    if let Ok(meta) = ros::parse_yaml(&t, path)
        && let Ok(r) = ros::from_parts(path, &t, meta, Path::new("fuzz.pgm"), img, &ros::RosOptions::default())
    {
        assert_eq!(r.occupancy.len(), r.map.len());
        use_map(&r.map);
    }
}

fn pgm_case(b: &[u8]) {
    if let Ok(g) = pgm::decode(b, Path::new("fuzz.pgm")) {
        assert_eq!(g.data.len(), g.width * g.height);
    }
}

fn image_case(b: &[u8]) {
    if let Ok(img) = image::decode(b, Path::new("fuzz.png"))
        && let Ok(m) = image::to_map(&img, &image::ImageOptions::default(), Path::new("fuzz.png"))
    {
        use_map(&m);
    }
}

fn protocol_case(b: &[u8]) {
    for line in b.split(|&c| c == b'\n') {
        let _ = decode_line::<FromRobot>(line);
        let _ = decode_line::<ToRobot>(line);
    }
    let mut d = Decoder::<FromRobot>::new();
    let frames = d.feed(b);
    assert!(frames.len() as u64 <= d.accepted());
    let mut d = Decoder::<ToRobot>::new();
    let _ = d.feed(b);
}

macro_rules! fuzz {
    ($normal:ident, $long:ident, $strategy:expr, $case:expr) => {
        proptest! {
            #![proptest_config(ProptestConfig { cases: 1000, failure_persistence: None, ..ProptestConfig::default() })]
            #[test]
            fn $normal(b in $strategy) {
                $case(&b);
            }
        }
        proptest! {
            #![proptest_config(ProptestConfig { cases: 100_000, failure_persistence: None, ..ProptestConfig::default() })]
            #[test]
            #[ignore = "long run: cargo test --test props_parsers -- --ignored"]
            fn $long(b in $strategy) {
                $case(&b);
            }
        }
    };
}

fuzz!(native_json_never_panics, native_json_long, input(NATIVE), native_case);
fuzz!(movingai_map_never_panics, movingai_map_long, input(MOVINGAI), movingai_case);
fuzz!(movingai_scen_never_panics, movingai_scen_long, input(SCEN), scen_case);
fuzz!(pgm_never_panics, pgm_long, input(PGM), pgm_case);
fuzz!(png_never_panics, png_long, input(PNG), image_case);
fuzz!(jpeg_never_panics, jpeg_long, input(*JPEG), image_case);
fuzz!(protocol_lines_never_panic, protocol_lines_long, input(PROTOCOL), protocol_case);
fuzz!(ros_yaml_never_panics, ros_yaml_long, input(ROS_YAML), |y: &[u8]| ros_case(y, PGM));
fuzz!(ros_image_never_panics, ros_image_long, input(PGM), |i: &[u8]| ros_case(ROS_YAML, i));
fuzz!(ros_png_never_panics, ros_png_long, input(PNG), |i: &[u8]| ros_case(ROS_YAML, i));
