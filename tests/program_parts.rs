//! The process speed on parts shaped like real programs (tests/common/programs.rs): sparse
//! rasters, hatches with 90 and 180 degree turns, weld circles of 5-50 mm, dense scans and
//! beads whose spacing jumps from 1 mm to 100 mm, at 5 to 1000 mm/s. On every one: each
//! technological sample away from the plan's departures (the start and stop ramps and the
//! corners it reports) within 1 % of the speed asked, no sample's acceleration (tangential
//! and centripetal) over the tool's limit, every via-point within the tolerance.
//! `PATHTUNE_SEED` / `PATHTUNE_CASES` (default 400 parts a family) choose the parts, which
//! are planned on every core (each part's plan and checks alone; one tally a family).

mod common;

use common::programs::{FAMILIES, Tally, check, program};
use pathtune::planner::{Params, plan};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;

#[test]
fn program_like_parts_hold_the_process_speed_within_the_tool_acceleration() {
    let (seed, cases) = common::seed_and_cases(400);
    for (family, name) in FAMILIES.iter().enumerate() {
        let tally = (0..cases as u64).into_par_iter().map(|case| {
            let s = seed
                .wrapping_add(case)
                .wrapping_add(1_000_003 * family as u64);
            let mut rng = StdRng::seed_from_u64(s ^ 0x005e_ed0f_5eed);
            // 5 to 1000 mm/s, evenly on a log scale; a tool limit of 0.5 to 5 m/s^2.
            let speed = 5.0 * 200.0_f64.powf(rng.random_range(0.0..1.0));
            let accel = 0.5 * 10.0_f64.powf(rng.random_range(0.0..1.0));
            let part = program(family, s, speed, 6.0);
            let params = Params {
                speed_mm_s: Some(speed),
                max_tool_accel_m_s2: accel,
                ..Params::default()
            };
            let ctx = format!(
                "PATHTUNE_SEED={seed} {name} {} ({} via-points) at {speed:.1} mm/s, {accel:.2} m/s^2",
                part.name,
                part.via.len()
            );
            let p = plan(&part.via, &params).unwrap_or_else(|e| panic!("{ctx}: {e}"));
            let mut tally = Tally::default();
            check(&p, &params, &ctx, &mut tally);
            tally
        });
        let tally = tally.reduce(Tally::default, Tally::merged);
        eprintln!(
            "{name}: {} parts, {} with corners slowed for ({} corners); worst speed error \
             {:.3} %, acceleration {:.4} of the limit, via-point error {:.3} of the tolerance",
            tally.parts,
            tally.with_corners,
            tally.corners,
            100.0 * tally.worst_speed_error,
            tally.worst_accel_share,
            tally.worst_error_share
        );
    }
}
