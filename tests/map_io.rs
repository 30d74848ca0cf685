//! Saving and loading maps through the public API: exact round trips, atomic writes.

use acotc::map::{GridMap, formats};

#[test]
fn native_save_is_atomic_and_round_trips() {
    let dir = tempfile::tempdir().expect("tmp");
    let path = dir.path().join("lab.json");
    let mut m = GridMap::new(12, 7).expect("size");
    m.set_name("lab");
    m.set_obstacle((3, 4), true);
    m.set_start((0, 0));
    m.set_target((11, 6));
    m.set_robot_radius(0.5).expect("radius");
    formats::save(&m, &path).expect("saves");
    assert_eq!(formats::load(&path).expect("loads"), m);
    // Overwriting keeps a complete file and leaves no temporary file behind.
    m.set_obstacle((4, 4), true);
    formats::save(&m, &path).expect("saves again");
    assert_eq!(formats::load(&path).expect("loads"), m);
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into())
        .collect();
    assert_eq!(names, vec!["lab.json".to_string()]);
}

#[test]
fn saving_into_a_missing_folder_fails_clearly_and_writes_nothing() {
    let dir = tempfile::tempdir().expect("tmp");
    let path = dir.path().join("no/such/folder/m.json");
    let e = formats::save(&GridMap::new(4, 4).expect("size"), &path).expect_err("no folder");
    assert!(e.to_string().contains("m.json"), "{e}");
    assert!(!path.exists());
}

#[test]
fn moving_ai_round_trip_keeps_the_grid() {
    let dir = tempfile::tempdir().expect("tmp");
    let path = dir.path().join("g.map");
    let mut m = GridMap::new(9, 5).expect("size");
    m.set_obstacle((8, 4), true);
    m.set_obstacle((0, 2), true);
    formats::save(&m, &path).expect("saves");
    let back = formats::load(&path).expect("loads");
    assert_eq!((back.width(), back.height(), back.obstacles()), (9, 5, m.obstacles()));
    assert_eq!(back.name(), "g");
}
