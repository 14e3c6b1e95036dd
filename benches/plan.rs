//! Replan cost: the hood at the defaults and with a 20 Hz zone (goals 0.3 and 0.6 ms; the
//! figures of docs/performance.md say where they stand), and synthetic parts of 1 000, 10 000 and
//! 100 000 via-points, whose throughput criterion prints (goal 30 M samples/s).

/// The binary's allocator (see src/main.rs).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use pathtune::planner::{Params, Region, ViaPoint, ViaPoints, plan};
use std::hint::black_box;

/// A wavy bead of `n` via-points 5 mm apart on a spiral (radius 200 mm growing 20 mm a
/// turn: 100 000 points, 500 m of bead, stay within 1.8 m), a re-orientation zone every 200
/// points.
fn synthetic(n: usize) -> ViaPoints {
    let mut theta = 0.0f64;
    let points = (0..n)
        .map(|i| {
            let r = 200.0 + 20.0 * theta / std::f64::consts::TAU;
            let s = i as f64 * 5.0;
            theta += 5.0 / r;
            let region = if i % 200 >= 190 {
                Region::Reorient
            } else {
                Region::Tech
            };
            let a = 0.3 * (s / 400.0).sin();
            ViaPoint {
                pos_mm: [r * theta.cos(), r * theta.sin(), 20.0 * (s / 700.0).cos()],
                quat: [(a / 2.0).cos(), 0.0, 0.0, (a / 2.0).sin()],
                region,
            }
        })
        .collect();
    ViaPoints::new(points).expect("synthetic part is valid")
}

fn bench(c: &mut Criterion) {
    // As the binary runs (src/process.rs).
    pathtune::process::no_transparent_huge_pages();
    let hood = pathtune::io::hood::hood().expect("hood");
    let params = Params::default();
    c.bench_function("hood replan (defaults)", |b| {
        b.iter(|| plan(black_box(&hood.via), black_box(&params)))
    });
    let test2 = Params {
        acc_pos: 0.4,
        acc_or: 0.6,
        reorient_freq_hz: vec![20.0],
        ..Params::default()
    };
    c.bench_function("hood replan (Test 2, re-orientation at 20 Hz)", |b| {
        b.iter(|| plan(black_box(&hood.via), black_box(&test2)))
    });
    let mut group = c.benchmark_group("scaling");
    group.sample_size(10);
    for n in [1_000, 10_000, 100_000] {
        let part = synthetic(n);
        let samples = plan(&part, &params).expect("plans").samples().len();
        group.throughput(Throughput::Elements(samples as u64));
        group.bench_with_input(BenchmarkId::new("via-points", n), &part, |b, part| {
            b.iter(|| plan(black_box(part), black_box(&params)))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
