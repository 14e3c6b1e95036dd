//! Helpers shared by the integration tests.
#![allow(dead_code)]

use pathtune::planner::{Params, Plan, plan};

/// Runs the `pathtune` binary with `args`, no standard input.
pub fn pathtune(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_pathtune"))
        .args(args)
        .stdin(std::process::Stdio::null())
        .output()
        .expect("the pathtune binary runs")
}

/// The embedded hood planned with `params`.
pub fn hood_plan(params: &Params) -> Plan {
    let hood = pathtune::hood::hood().expect("the embedded hood parses");
    plan(&hood.via, params).expect("the hood plans")
}

/// Largest distance from a sample of `b` to the trajectory of `a`.
pub fn max_distance(a: &Plan, b: &Plan) -> f64 {
    b.samples
        .iter()
        .zip(&b.arc_mm)
        .map(|(s, arc)| {
            pathtune::planner::metrics::distance_to_path(&a.samples, &a.arc_mm, s.pos_mm, *arc)
        })
        .fold(0.0, f64::max)
}

/// Largest change of speed between two consecutive samples, m/s.
pub fn max_speed_step(p: &Plan) -> f64 {
    p.samples
        .windows(2)
        .map(|w| (w[1].speed_m_s - w[0].speed_m_s).abs())
        .fold(0.0, f64::max)
}

/// Seed and case count of the seeded random tests, from `PATHTUNE_SEED` and `PATHTUNE_CASES`.
pub fn seed_and_cases(default_cases: usize) -> (u64, usize) {
    let seed = std::env::var("PATHTUNE_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20261214);
    let cases = std::env::var("PATHTUNE_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default_cases);
    (seed, cases)
}
pub mod seal;
