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
    let hood = pathtune::io::hood::hood().expect("the embedded hood parses");
    plan(&hood.via, params).expect("the hood plans")
}

/// Largest distance from a sample of `b` to the trajectory of `a`.
pub fn max_distance(a: &Plan, b: &Plan) -> f64 {
    b.samples()
        .iter()
        .map(|s| pathtune::planner::metrics::distance_to_path(a.samples(), s.pos_mm, s.arc_mm))
        .fold(0.0, f64::max)
}

/// Largest change of speed between two consecutive samples, m/s.
pub fn max_speed_step(p: &Plan) -> f64 {
    p.samples()
        .windows(2)
        .map(|w| (w[1].speed_m_s - w[0].speed_m_s).abs())
        .fold(0.0, f64::max)
}

/// `params` with the technological frequency at `f`, Hz, and no zone faster than it: what
/// the zone search says would pass.
pub fn at_tech_freq(params: &Params, f: f64) -> Params {
    Params {
        freq_hz: f,
        reorient_freq_hz: params.reorient_freq_hz.iter().map(|z| z.min(f)).collect(),
        ..params.clone()
    }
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
pub mod mesh;
pub mod programs;
pub mod robot_programs;
pub mod seal;

/// The plan's moni log as if recorded on the controller: `delay` records late (waiting at
/// the first pose meanwhile), `offset_mm` off, with a following error of `lag_s2` times the
/// acceleration (a servo that lags in curves), and a checksum that is not pathtune's.
pub fn recorded_log(plan: &Plan, delay: usize, offset_mm: [f32; 3], lag_s2: f64) -> Vec<u8> {
    use pathtune::export::ExportOptions;
    use pathtune::io::moni;
    let stamp = moni::Stamp::from_unix(1_797_221_975.0);
    let mut log = pathtune::export::moni_log(plan, &ExportOptions::default(), stamp);
    let ts = plan.params().ts_s;
    let p = |k: usize| plan.samples()[k.min(plan.samples().len() - 1)].pos_mm;
    let first = log.records[0];
    let mut records = vec![first; delay];
    for k in 0..plan.samples().len() {
        let (a, b, c) = (p(k.saturating_sub(1)), p(k), p(k + 1));
        let mut r = log.records[k];
        for i in 0..3 {
            let accel = (a[i] - 2.0 * b[i] + c[i]) / (ts * ts);
            r.xyz_mm[i] = (b[i] - lag_s2 * accel) as f32 + offset_mm[i];
        }
        records.push(r);
    }
    records[..delay]
        .iter_mut()
        .for_each(|r| r.xyz_mm = std::array::from_fn(|i| r.xyz_mm[i] + offset_mm[i]));
    log.records = records;
    let mut bytes = moni::encode(&log);
    // The checksum field: after the preamble, size, versions, three stamps, five positions
    // and three speeds, and the record count.
    let at = moni::PREAMBLE_LEN + 2 + 6 + 12 + 5 * 28 + 12 + 4;
    bytes[at] ^= 0x5a;
    bytes
}

/// The NJ130-2.6 with no `[uframe]`: for parts made in its base frame.
pub fn base_frame_nj130() -> pathtune::robot::Robot {
    let mut robot = pathtune::io::robot_file::nj130().expect("the embedded robot");
    robot.uframe = pathtune::frames::Pos::default();
    robot
}

/// `robot` with its `[uframe]` where the placement search puts the part planned with the
/// defaults, if anywhere.
pub fn placed(
    via: &pathtune::planner::ViaPoints,
    robot: &pathtune::robot::Robot,
) -> Option<pathtune::robot::Robot> {
    let first = plan(via, &Params::default()).expect("the part plans");
    let p = pathtune::robot::placement::search(&first, robot)?;
    Some(pathtune::robot::Robot {
        uframe: p.uframe,
        ..robot.clone()
    })
}
