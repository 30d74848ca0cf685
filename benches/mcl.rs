//! Criterion benchmarks: Monte Carlo localisation (`acotc::robot::mcl`) at its default 1000
//! particles on rooms50 (50 × 50 cells of 4 cm): one prediction (an odometry increment of one
//! pose report, 5 cm and 2°), one correction with a typical batch (the IR fan facing a wall from
//! 8 cm: nine readings; the same with the free stretch before each, as the navigator weighs a
//! stop; a `SIDE` message that met nothing: two free stretches), one low-variance resampling, and, for scale, building the filter (the
//! likelihood field's distance transform) and filing one reported obstacle (its local repair).
//! `cargo bench --bench mcl`.

use std::f64::consts::PI;
use std::hint::black_box;
use std::path::Path;

use acotc::map::{GridMap, formats};
use acotc::robot::mcl::{Mcl, MclConfig, Reading};
use acotc::robot::sim::Pose;
use criterion::{BatchSize, Criterion, criterion_group, criterion_main};

fn map() -> GridMap {
    formats::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/rooms50.json")).expect("a shipped map")
}

/// A filter that has tracked a while: started at (56, 30) cm facing +x, moved and corrected
/// once so that its weights are uneven.
fn tracked(map: &GridMap) -> (Mcl, Vec<Reading>) {
    let start = Pose { x: 56.0, y: 30.0, theta: 0.0 };
    let mut f = Mcl::new(map, MclConfig::default(), start).expect("a filter");
    // The wall at x = 64 cm, 8 cm ahead: the fan's beams within ±37.5° meet it.
    let batch: Vec<Reading> = (-5..=3)
        .map(|k| {
            let b = f64::from(k) * 7.5f64.to_radians();
            Reading { range_cm: 8.5 / b.cos(), bearing_rad: b }
        })
        .collect();
    f.predict(Pose::default(), Pose { x: 1.0, y: 0.0, theta: 0.0 }).expect("finite");
    f.correct(&batch).expect("finite");
    (f, batch)
}

fn filter(c: &mut Criterion) {
    let map = map();
    let (f, batch) = tracked(&map);
    let mut group = c.benchmark_group("mcl_1000");
    let from = Pose { x: 10.0, y: 20.0, theta: 0.3 };
    let to = Pose { x: 10.0 + 5.0 * 0.3f64.cos(), y: 20.0 + 5.0 * 0.3f64.sin(), theta: 0.3 + 2f64.to_radians() };
    group.bench_function("predict", |b| {
        b.iter_batched_ref(
            || f.clone(),
            |g| g.predict(black_box(from), black_box(to)).expect("finite"),
            BatchSize::SmallInput,
        )
    });
    group.bench_function("correct_9_readings", |b| {
        b.iter_batched_ref(|| f.clone(), |g| g.correct(black_box(&batch)).expect("finite"), BatchSize::SmallInput)
    });
    // The navigator's stop: the nine hits and the free stretches before them (1.5 cm short).
    let free: Vec<Reading> = batch.iter().map(|r| Reading { range_cm: r.range_cm - 1.5, ..*r }).collect();
    group.bench_function("correct_9_readings_9_free", |b| {
        b.iter_batched_ref(
            || f.clone(),
            |g| g.correct_beams(black_box(&batch), black_box(&free)).expect("finite"),
            BatchSize::SmallInput,
        )
    });
    // A `SIDE` that met nothing on either side: two free stretches over the whole reach.
    let side: Vec<Reading> = [-PI / 2.0, PI / 2.0].map(|b| Reading { range_cm: 11.5, bearing_rad: b }).to_vec();
    group.bench_function("correct_side_2_free", |b| {
        b.iter_batched_ref(
            || f.clone(),
            |g| g.correct_beams(&[], black_box(&side)).expect("finite"),
            BatchSize::SmallInput,
        )
    });
    group.bench_function("resample", |b| b.iter_batched_ref(|| f.clone(), |g| g.resample(), BatchSize::SmallInput));
    group.bench_function("estimate", |b| b.iter(|| black_box(f.estimate())));
    group.bench_function("add_obstacle", |b| {
        b.iter_batched_ref(|| f.clone(), |g| g.add_obstacle(black_box((20, 20))), BatchSize::SmallInput)
    });
    group.sample_size(20);
    group.bench_function("new", |b| {
        b.iter(|| Mcl::new(&map, MclConfig::default(), Pose { x: 56.0, y: 30.0, theta: PI / 2.0 }).expect("a filter"))
    });
    group.finish();
}

criterion_group!(benches, filter);
criterion_main!(benches);
