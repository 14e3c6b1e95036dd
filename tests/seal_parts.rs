//! The constant-speed promise on seeded seal parts of our own making (tests/common/seal.rs):
//! crowded via-points down to 0.3 mm in and around 1-3 re-orientation zones, unevenly
//! spaced technological stretches, q/-q flips, in the robot's base frame; at several
//! Acc_pos, Acc_or and zone frequencies. `PATHTUNE_SEED` / `PATHTUNE_CASES` (default 40
//! parts) choose the parts.

mod common;

use common::seal::seal_part;
use pathtune::planner::{Params, Plan, Region, plan};

/// Largest |v / cruise - 1| over the technological samples past the start and stop ramps,
/// with the time it happens.
fn tech_speed_deviation(p: &Plan) -> (f64, f64) {
    let cruise = p.metrics.cruise_velocity_m_s;
    let total = p.metrics.total_time_s;
    p.samples
        .iter()
        .filter(|s| {
            s.region == Region::Tech && s.t_s > p.end_ramp_s && s.t_s < total - p.end_ramp_s
        })
        .map(|s| ((s.speed_m_s / cruise - 1.0).abs(), s.t_s))
        .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
}

fn settings() -> Vec<Params> {
    let mut out = Vec::new();
    for (acc_pos, acc_or, zone_hz, velocity) in [
        (1.0, 1.0, None, 1.2),
        (1.0, 1.0, Some(100.0), 1.2),
        (0.5, 0.6, Some(40.0), 2.0),
        (0.2, 0.1, Some(10.0), 1.0),
        (0.8, 0.3, Some(20.0), 3.5),
    ] {
        out.push(Params {
            acc_pos,
            acc_or,
            velocity,
            reorient_freq_hz: zone_hz.into_iter().collect(),
            ..Params::default()
        });
    }
    out
}

#[test]
fn seal_parts_keep_cruise_on_the_technological_path_within_the_tool_acceleration() {
    let (seed, cases) = common::seed_and_cases(40);
    let settings = settings();
    for case in 0..cases as u64 {
        let part = seal_part(seed.wrapping_add(case));
        for params in &settings {
            let ctx = format!(
                "PATHTUNE_SEED={} (part {}, {} zones) {params:?}",
                seed.wrapping_add(case),
                part.via.len(),
                part.zones
            );
            let p = plan(&part.via, params).unwrap_or_else(|e| panic!("{ctx}: {e}"));
            let (dev, at) = tech_speed_deviation(&p);
            assert!(
                dev <= 0.01,
                "{ctx}: tech speed {:.2} % off cruise at {at:.3} s",
                dev * 100.0
            );
            let limit = params.max_tool_accel_m_s2 * params.ts_s;
            let step = common::max_speed_step(&p);
            assert!(
                step <= limit * (1.0 + 1e-6),
                "{ctx}: speed changes by {step} m/s in one sample (limit {limit})"
            );
            let s = &p.samples;
            assert!(
                s[1].speed_m_s <= limit && s[s.len() - 1].speed_m_s <= limit,
                "{ctx}: not at rest"
            );
            assert_eq!(p.zones.len(), part.zones, "{ctx}");
            assert!(
                params.acc_pos < 1.0 || p.metrics.max_path_error_tech_mm < 0.5,
                "{ctx}: technological via-points {} mm off the path",
                p.metrics.max_path_error_tech_mm
            );
        }
    }
}
