//! Joint space on the hood: inverse kinematics of the whole plan (about 14 000 samples,
//! target under 3 ms median) and the automatic re-orientation search (target under 100 ms);
//! and the search on seeded seal chains of 10 and 100 crowded zones (target: 100 zones
//! under 0.5 s, the cost linear in the part, not in the number of zones).

#[path = "../tests/common/seal.rs"]
mod seal;

/// The binary's allocator (see src/main.rs).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use pathtune::planner::{Params, plan};
use pathtune::robot::{auto_reorient, joint_path, placement};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    // As the binary runs (src/process.rs).
    pathtune::process::no_transparent_huge_pages();
    let hood = pathtune::io::hood::hood().expect("hood");
    let robot = pathtune::io::robot_file::nj130().expect("robot");
    let params = Params {
        acc_pos: 0.4,
        acc_or: 0.6,
        ..Params::default()
    };
    let p = plan(&hood.via, &params).expect("plan");
    c.bench_function(
        &format!(
            "inverse kinematics of the hood plan ({} samples)",
            p.samples().len()
        ),
        |b| b.iter(|| joint_path::solve(black_box(&p), black_box(&robot))),
    );
    let slow = pathtune::io::robot_file::parse(
        "slow wrist",
        &pathtune::io::robot_file::NJ130_TOML
            .replace("max_speed_deg_s = 230.0", "max_speed_deg_s = 60.0"),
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
    let mut group = c.benchmark_group("auto re-orientation, seal chain");
    group.sample_size(10);
    let defaults = Params::default();
    for zones in [10, 100] {
        let part = seal::seal_chain(7, zones);
        // Given in the base frame and placed as `--place auto` would.
        let mut robot = robot.clone();
        robot.uframe = Default::default();
        let first = plan(&part.via, &defaults).expect("plan");
        if let Some(placed) = placement::search(&first, &robot) {
            robot.uframe = placed.uframe;
        }
        let robot = &robot;
        let auto = auto_reorient::search(&part.via, &defaults, robot).expect("search");
        eprintln!(
            "{zones} zones: {} samples, {} plans, {} -> {} samples over a limit",
            plan(&part.via, &auto.params).expect("plan").samples().len(),
            auto.plans_evaluated,
            auto.violations_before,
            auto.violations
        );
        group.bench_with_input(BenchmarkId::new("zones", zones), &part, |b, part| {
            b.iter(|| auto_reorient::search(black_box(&part.via), &defaults, robot))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
