//! Criterion benchmarks: replanning after obstacle reports (Mode II). A robot drives along its
//! route and reports a new obstacle cell a few cells ahead, again and again; per report, D* Lite
//! (`acotc::dstar_lite`: update + compute, reusing its search) against the exact A* from scratch
//! (`baseline::optimal` from the robot's cell). Both replay the same recorded reports and pay the
//! same `CSpace::block`. Before the criterion groups each scenario prints its per-replan times of
//! one run and the expansions: D* Lite's per replan against a fresh search's (`cargo bench --bench
//! replan`).

use std::path::Path;
use std::time::Instant;

use acotc::baseline;
use acotc::dstar_lite::DStarLite;
use acotc::map::{CSpace, Cell, GridMap, formats};
use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};

/// Reports `n` obstacles along the route: the robot drives `drive` cells, then sees the route
/// cell `ahead` cells further on blocked. Returns the robot's cell and the obstacle per report.
fn record(cs0: &CSpace, start: Cell, goal: Cell, n: usize, drive: usize, ahead: usize) -> Vec<(Cell, Cell)> {
    let mut cs = cs0.clone();
    let mut d = DStarLite::new(&cs, start, goal);
    d.compute().expect("a route at the start");
    let mut reports = Vec::new();
    while reports.len() < n {
        let Some(p) = d.path() else { break };
        if p.len() <= drive + ahead + 2 {
            break;
        }
        let (robot, obstacle) = (p[drive], p[drive + ahead]);
        d.move_to(robot);
        let changed = cs.block(&[obstacle]);
        d.update(&cs, &changed);
        if d.compute().is_none() {
            break;
        }
        reports.push((robot, obstacle));
    }
    reports
}

/// One run of each planner over the reports, timed per replan, with the expansions.
fn summary(name: &str, cs0: &CSpace, start: Cell, goal: Cell, reports: &[(Cell, Cell)]) {
    let mut cs = cs0.clone();
    let mut d = DStarLite::new(&cs, start, goal);
    let t = Instant::now();
    d.compute();
    let initial = (t.elapsed().as_secs_f64() * 1e3, d.expansions().last);
    let (mut t_dstar, mut t_astar, mut fresh) = (0.0, 0.0, 0);
    for &(robot, obstacle) in reports {
        let t = Instant::now();
        d.move_to(robot);
        let changed = cs.block(&[obstacle]);
        d.update(&cs, &changed);
        let len = d.compute();
        t_dstar += t.elapsed().as_secs_f64();
        let t = Instant::now();
        let opt = baseline::optimal(&cs, robot, goal);
        t_astar += t.elapsed().as_secs_f64();
        assert_eq!(len.is_some(), opt.is_some());
        let mut scratch = DStarLite::new(&cs, robot, goal);
        scratch.compute();
        fresh += scratch.expansions().last;
    }
    let n = reports.len().max(1) as f64;
    let replans = d.expansions().total - initial.1;
    eprintln!(
        "{name}: {} reports; initial D* Lite {:.3} ms ({} expansions); per replan D* Lite {:.4} ms \
         ({:.1} expansions), A* from scratch {:.4} ms (a fresh search expands {:.1})",
        reports.len(),
        initial.0,
        initial.1,
        t_dstar * 1e3 / n,
        replans as f64 / n,
        t_astar * 1e3 / n,
        fresh as f64 / n
    );
}

fn scenario(c: &mut Criterion, name: &str, map: &GridMap, start: Cell, goal: Cell, n: usize) {
    let cs0 = CSpace::new(map);
    let reports = record(&cs0, start, goal, n, 2, 6);
    summary(name, &cs0, start, goal, &reports);
    let mut group = c.benchmark_group(format!("replan_{name}"));
    group.sample_size(20);
    group.throughput(Throughput::Elements(reports.len() as u64));
    group.bench_function("dstar_lite", |b| {
        b.iter_batched(
            || {
                let cs = cs0.clone();
                let mut d = DStarLite::new(&cs, start, goal);
                d.compute();
                (cs, d)
            },
            |(mut cs, mut d)| {
                for &(robot, obstacle) in &reports {
                    d.move_to(robot);
                    let changed = cs.block(&[obstacle]);
                    d.update(&cs, &changed);
                    d.compute();
                }
                d
            },
            BatchSize::LargeInput,
        )
    });
    group.bench_function("astar", |b| {
        b.iter_batched(
            || cs0.clone(),
            |mut cs| {
                let mut last = None;
                for &(robot, obstacle) in &reports {
                    cs.block(&[obstacle]);
                    last = baseline::optimal(&cs, robot, goal);
                }
                last
            },
            BatchSize::LargeInput,
        )
    });
    group.finish();
}

fn replanning(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let map = formats::load(&dir.join("maps/cluttered50.json")).expect("shipped map loads");
    scenario(c, "cluttered50", &map, map.start(), map.target(), 20);
    let map = formats::load(&dir.join("tests/data/Berlin_1_256.map")).expect("test map loads");
    scenario(c, "berlin256", &map, (169, 201), (42, 114), 40);
}

criterion_group!(benches, replanning);
criterion_main!(benches);
