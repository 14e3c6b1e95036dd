//! Joint space on the hood: inverse kinematics of the whole plan (about 14 000 samples,
//! target under 3 ms median) and the automatic re-orientation search (target under 100 ms).

/// The binary's allocator (see src/main.rs).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use criterion::{Criterion, criterion_group, criterion_main};
use pathtune::planner::{Params, plan};
use pathtune::robot::{Robot, auto_reorient, joint_path};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let hood = pathtune::hood::hood().expect("hood");
    let robot = Robot::nj130().expect("robot");
    let params = Params {
        acc_pos: 0.4,
        acc_or: 0.6,
        ..Params::default()
    };
    let p = plan(&hood.via, &params).expect("plan");
    c.bench_function(
        &format!(
            "inverse kinematics of the hood plan ({} samples)",
            p.samples.len()
        ),
        |b| b.iter(|| joint_path::solve(black_box(&p), black_box(&robot))),
    );
    let slow = Robot::parse(
        "slow wrist",
        &pathtune::robot::NJ130_TOML.replace("max_speed_deg_s = 230.0", "max_speed_deg_s = 60.0"),
    )
    .expect("robot");
    let mut group = c.benchmark_group("auto re-orientation");
    group.sample_size(10);
    group.bench_function("default NJ130 (no violation in the zone)", |b| {
        b.iter(|| auto_reorient::search(black_box(&hood.via), &params, &robot))
    });
    group.bench_function("slow wrist (bisection)", |b| {
        b.iter(|| auto_reorient::search(black_box(&hood.via), &params, &slow))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
