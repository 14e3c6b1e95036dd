//! `pathtune sweep`'s cost: 200 plans of the hood with their joint paths on the NJ130
//! (target: within 1 s on this 2-core machine), the same with each plan's time-optimal
//! bound (as the window's Trade-offs tab measures them), and 200 plans of the hood at
//! 55 mm/s, some 36 000 samples a plan (target: within 3 s). All on rayon's pool, as the
//! command. Then a 4-minute program (the cncjs calibration at 50 mm/s: 240.6 s, 120 307
//! samples): one plan measured as the window's sweep measures it, and how long a 50-plan
//! sweep of it takes to return once stopped (the command's Ctrl-C; the window's Cancel
//! answers at once and leaves these plans to finish unseen).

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
    let bound = sweep::Measures {
        bound: true,
        ..sweep::Measures::default()
    };
    for (name, base, measures) in [
        (
            "hood_200_plans_with_joints",
            Params::default(),
            sweep::Measures::default(),
        ),
        (
            "hood_200_plans_with_joints_and_bound",
            Params::default(),
            bound.clone(),
        ),
        (
            "hood_55_mm_s_200_plans_with_joints",
            Params {
                speed_mm_s: Some(55.0),
                ..Params::default()
            },
            sweep::Measures::default(),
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
                    &measures,
                    &AtomicBool::new(false),
                    &|_| {},
                )
            })
        });
    }
    g.finish();
    long_part(c, &robot, &bound);
}

/// The 4-minute program: one plan, and a 50-plan sweep's return once stopped after its
/// first row (timed from the stop).
fn long_part(c: &mut Criterion, robot: &pathtune::robot::Robot, measures: &sweep::Measures) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/programs/gcode_cncjs_calibration.csv"
    );
    let part = pathtune::io::points_csv::load(std::path::Path::new(path), Default::default())
        .expect("the calibration part");
    let via = part.via.with_speeds(Vec::new()).expect("no speeds");
    let base = Params {
        speed_mm_s: Some(50.0),
        ..Params::default()
    };
    let grid = sweep::grid(
        &base,
        &[Axis {
            knob: Knob::Tolerance,
            values: sweep::evenly(0.5, 5.0, 50),
        }],
    )
    .unwrap();
    let mut g = c.benchmark_group("sweep_4_min_program");
    g.sample_size(10);
    g.bench_function("one_plan_with_joints_and_bound", |b| {
        b.iter(|| sweep::measure(&via, &base, Some(robot), true, 0))
    });
    g.bench_function("50_plans_stopped_after_the_first_row", |b| {
        b.iter_custom(|iters| {
            let mut waited = std::time::Duration::ZERO;
            for _ in 0..iters {
                let stop = AtomicBool::new(false);
                let at = std::sync::Mutex::new(None);
                sweep::run(&via, &grid, Some(robot), measures, &stop, &|_| {
                    stop.store(true, std::sync::atomic::Ordering::Relaxed);
                    at.lock()
                        .unwrap()
                        .get_or_insert_with(std::time::Instant::now);
                });
                waited += at
                    .into_inner()
                    .unwrap()
                    .map_or_else(Default::default, |t| t.elapsed());
            }
            waited
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
