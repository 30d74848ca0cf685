//! Criterion benchmarks: the paper's experiments on the shipped maps, each beside the optimal
//! planner on the same map in the same run (`cargo bench`). `acotc bench` prints the table that
//! docs/BENCHMARKS.md records.

use std::path::Path;

use acotc::aco::{self, Preset};
use acotc::baseline;
use acotc::experiment::rng;
use acotc::map::{CSpace, formats};
use criterion::{Criterion, criterion_group, criterion_main};

fn paper_experiments(c: &mut Criterion) {
    let maps = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps");
    for (preset, file, _) in acotc::paper_timing::cases() {
        let map = formats::load(&maps.join(file)).expect("shipped map loads");
        let cs = CSpace::new(&map);
        let mut group = c.benchmark_group(format!("{}_{}", preset.name(), file.trim_end_matches(".json")));
        group.sample_size(if matches!(preset, Preset::Exp1 | Preset::Exp3a) { 20 } else { 60 });
        group.bench_function("astar", |b| b.iter(|| baseline::optimal(&cs, map.start(), map.target())));
        let params = preset.params();
        let mut seed = 0;
        group.bench_function("aco", |b| {
            b.iter(|| {
                seed += 1;
                aco::run(&map, &params, &mut rng(seed), &mut ()).expect("route")
            })
        });
        group.finish();
    }
}

criterion_group!(benches, paper_experiments);
criterion_main!(benches);
