//! `pathtune sweep`'s cost: 200 plans of the hood with their joint paths on the NJ130
//! (target: within 1 s on this 2-core machine), and 200 plans of the hood at 55 mm/s,
//! some 36 000 samples a plan (target: within 3 s). Both on rayon's pool, as the command.

/// The binary's allocator (see src/main.rs).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::sync::atomic::AtomicBool;

use criterion::{Criterion, criterion_group, criterion_main};
use pathtune::planner::Params;
use pathtune::sweep::{self, Axis, Knob};

/// 5 x 5 x 8 = 200 plans: Acc_pos, Acc_or and the zone's frequency.
fn axes() -> Vec<Axis> {
    vec![
        Axis {
            knob: Knob::AccPos,
            values: sweep::parse_range("0.4..1:5").unwrap(),
        },
        Axis {
            knob: Knob::AccOr,
            values: sweep::parse_range("0.4..1:5").unwrap(),
        },
        Axis {
            knob: Knob::FreqZone,
            values: sweep::parse_range("20..100:8").unwrap(),
        },
    ]
}

fn bench(c: &mut Criterion) {
    pathtune::process::no_transparent_huge_pages();
    let hood = pathtune::io::hood::hood().expect("hood");
    let robot = pathtune::io::robot_file::nj130().expect("robot");
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    for (name, base) in [
        ("hood_200_plans_with_joints", Params::default()),
        (
            "hood_55_mm_s_200_plans_with_joints",
            Params {
                speed_mm_s: Some(55.0),
                ..Params::default()
            },
        ),
    ] {
        let grid = sweep::grid(&base, &axes()).unwrap();
        assert_eq!(grid.len(), 200);
        g.bench_function(name, |b| {
            b.iter(|| {
                sweep::run(
                    &hood.via,
                    &grid,
                    Some(&robot),
                    &AtomicBool::new(false),
                    &|| {},
                )
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
