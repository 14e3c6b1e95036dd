//! The raw core alone on 100 000 seeded random via-points (about 500 000 samples): the
//! solver (3.23), the sequencer (3.17) fused into the FIR cascade (3.16), seven channels,
//! against the memory floor (allocating and writing 7 x 8 bytes a sample) measured in the
//! same run. Goal: within 2x of the floor. When python3 with numpy and scipy is present, the
//! same core in numpy (`benches/raw_core_numpy.py`) is timed too and the ratio printed.

/// The binary's allocator (see src/main.rs).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use criterion::{Criterion, criterion_group, criterion_main};
use pathtune::planner::{fir_cascade, solver};
use std::hint::black_box;
use std::time::Instant;

const VIA: usize = 100_000;
const N: usize = 5;

/// Seeded random via-points in a 1 m cube, quaternion channels near identity (an LCG: the
/// numbers need only be the same each run).
fn via_points() -> Vec<[f64; 7]> {
    let mut x: u64 = 12345;
    let mut r = || {
        x = x
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..VIA)
        .map(|_| {
            [
                1e3 * r(),
                1e3 * r(),
                1e3 * r(),
                1.0,
                0.1 * r(),
                0.1 * r(),
                0.1 * r(),
            ]
        })
        .collect()
}

fn core(q: &[[f64; 7]]) -> Vec<[f64; 7]> {
    fir_cascade::held_cascade(&solver::control_points(q), N)
}

fn floor(samples: usize) -> Vec<[f64; 7]> {
    let mut v = Vec::with_capacity(samples);
    v.extend((0..samples).map(|k| [k as f64; 7]));
    v
}

/// The median of five numpy runs, ms, if python3 with numpy and scipy runs the script.
fn numpy_ms() -> Option<f64> {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/raw_core_numpy.py");
    let out = std::process::Command::new("python3")
        .args([script, &VIA.to_string()])
        .output()
        .ok()?;
    out.status.success().then_some(())?;
    String::from_utf8_lossy(&out.stdout).trim().parse().ok()
}

fn median_ms(mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..9)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[4]
}

fn bench(c: &mut Criterion) {
    // As the binary runs (src/process.rs).
    pathtune::process::no_transparent_huge_pages();
    let q = via_points();
    let samples = core(&q).len();
    let mut group = c.benchmark_group("raw core, 100 000 via-points");
    group.sample_size(20);
    group.bench_function("solver + sequencer + cascade", |b| {
        b.iter(|| core(black_box(&q)))
    });
    group.bench_function(format!("memory floor ({samples} x 7 f64 written)"), |b| {
        b.iter(|| floor(black_box(samples)))
    });
    group.finish();
    let (ours, floor_ms) = (
        median_ms(|| drop(core(&q))),
        median_ms(|| drop(floor(samples))),
    );
    eprintln!(
        "raw core {ours:.2} ms, memory floor {floor_ms:.2} ms: {:.1}x the floor",
        ours / floor_ms
    );
    match numpy_ms() {
        Some(np) => eprintln!(
            "numpy/scipy reference {np:.2} ms: pathtune {:.1}x faster",
            np / ours
        ),
        None => {
            eprintln!("numpy/scipy reference: skipped (python3 with numpy and scipy not found)")
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
