//! The process speed on parts shaped like real programs (tests/common/programs.rs): sparse
//! rasters, hatches with 90 and 180 degree turns, weld circles of 5-50 mm, dense scans and
//! beads whose spacing jumps from 1 mm to 100 mm, at 5 to 1000 mm/s. On every one: each
//! technological sample away from the plan's departures (the start and stop ramps and the
//! corners it reports) within 1 % of the speed asked, no sample's acceleration (tangential
//! and centripetal) over the tool's limit, every via-point within the tolerance.
//! `PATHTUNE_SEED` / `PATHTUNE_CASES` (default 400 parts a family) choose the parts.

mod common;

use common::programs::{FAMILIES, program};
use pathtune::planner::{DepartureKind, Params, Plan, Region, plan};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// What a family's plans came to, for the summary.
#[derive(Default)]
struct Tally {
    parts: usize,
    with_corners: usize,
    corners: usize,
    worst_speed_error: f64,
    worst_accel_share: f64,
    worst_error_share: f64,
}

/// The promises on one plan; panics naming `ctx`.
fn check(p: &Plan, params: &Params, ctx: &str, tally: &mut Tally) {
    let m = p.metrics();
    let asked = params.speed_mm_s.unwrap() / 1000.0;
    assert!(
        (m.process_speed_m_s - asked).abs() <= 1e-12 * asked,
        "{ctx}: process speed {}",
        m.process_speed_m_s
    );
    let mut worst = (0.0_f64, 0.0);
    for s in p.samples() {
        if s.region == Region::Tech && !p.departs_at(s.t_s) {
            let e = (s.speed_m_s / p.process_speed_m_s(s.t_s) - 1.0).abs();
            if e > worst.0 {
                worst = (e, s.t_s);
            }
        }
    }
    assert!(
        worst.0 <= 0.01,
        "{ctx}: speed {:.3} % off the {asked} m/s asked at t = {:.3} s",
        100.0 * worst.0,
        worst.1
    );
    let limit = params.max_tool_accel_m_s2;
    assert!(
        m.max_acceleration_m_s2 <= limit * (1.0 + 1e-6),
        "{ctx}: the tool accelerates at {} m/s^2 (limit {limit})",
        m.max_acceleration_m_s2
    );
    assert!(
        m.max_path_error_mm <= params.tolerance_mm,
        "{ctx}: a via-point {} mm from the path",
        m.max_path_error_mm
    );
    let corners: Vec<_> = p.corner_slowdowns().collect();
    for c in &corners {
        assert!(
            c.lowest_mm_s < asked * 1000.0 && c.lost_s >= 0.0 && c.to_s > c.from_s,
            "{ctx}: corner {c:?}"
        );
    }
    assert_eq!(m.corner_slowdown_count, corners.len(), "{ctx}");
    // Departures lie within the plan and in order of kind: the end ramps first.
    let d = p.departures();
    assert!(d.len() >= 2 && d[0].kind == DepartureKind::Start && d[1].kind == DepartureKind::Stop);
    tally.parts += 1;
    tally.with_corners += usize::from(!corners.is_empty());
    tally.corners += corners.len();
    tally.worst_speed_error = tally.worst_speed_error.max(worst.0);
    tally.worst_accel_share = tally.worst_accel_share.max(m.max_acceleration_m_s2 / limit);
    tally.worst_error_share = tally
        .worst_error_share
        .max(m.max_path_error_mm / params.tolerance_mm);
}

#[test]
fn program_like_parts_hold_the_process_speed_within_the_tool_acceleration() {
    let (seed, cases) = common::seed_and_cases(400);
    for (family, name) in FAMILIES.iter().enumerate() {
        let mut tally = Tally::default();
        for case in 0..cases as u64 {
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
            check(&p, &params, &ctx, &mut tally);
        }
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
