//! Zones shaped by the robot (`robot::shaping`): the fastest safe plan keeps every joint
//! within its limits, comes within 5 % of the time-optimal bound, and keeps the planner's
//! promises (the geometry, the process speed on the technological path, the tool's
//! acceleration), on the seeded seal parts, on parts whose zones turn the wrist 90-180
//! degrees, and on the hood.

mod common;

use common::seal::{Seal, seal_part, wrist_turn_part};
use pathtune::planner::{DepartureKind, Params, Plan, ViaPoints, plan};
use pathtune::robot::{Robot, auto_reorient, joint_path, shaping};

/// The goal: the fastest safe plan within 5 % of the bound.
const GOAL_RATIO: f64 = 1.05;

/// What a shaped plan must keep, against the search's plan of the same part: nothing over a
/// limit, within [`GOAL_RATIO`] of the bound and no slower than the search, the same
/// geometry as the zones at the technological frequency, the tool within its acceleration,
/// and the process speed wherever the joints and the ends do not hold it. Returns its ratio.
fn check(via: &ViaPoints, robot: &Robot, ctx: &str) -> f64 {
    let auto = auto_reorient::search(via, &Params::default(), robot).unwrap();
    let s = shaping::shaped(via, &auto.params, robot).unwrap();
    let over = s.joints.violation.iter().filter(|v| **v).count();
    assert_eq!(over, 0, "{ctx}: {over} samples over a limit");
    assert_eq!(s.over_limits, 0, "{ctx}");
    let jp = joint_path::with_bound(&s.plan, s.joints.clone(), robot);
    let ratio = jp.metrics.time_optimal_ratio.expect("a bound");
    assert!(
        (0.995..=GOAL_RATIO).contains(&ratio),
        "{ctx}: {ratio} times the bound"
    );
    let t = s.plan.metrics().total_time_s;
    assert!(
        t <= auto.total_time_s + 1e-9,
        "{ctx}: {t} s, the search {} s",
        auto.total_time_s
    );
    // One geometry: the shaped plan runs along the plan with every zone at the
    // technological frequency.
    let tech = plan(via, &shaping::at_tech(&auto.params)).unwrap();
    let off = common::max_distance(&tech, &s.plan);
    assert!(off < 0.01, "{ctx}: {off} mm off the geometry");
    // The tool within its acceleration (the samples' second differences read a little
    // over it, as the corners' do).
    let a = s.plan.metrics().max_acceleration_m_s2;
    assert!(
        a <= auto.params.max_tool_accel_m_s2 * 1.02,
        "{ctx}: {a} m/s^2"
    );
    process_speed_holds(&s.plan, ctx);
    ratio
}

/// Every sample outside the departures (the end ramps, corners, the joints' stretches)
/// runs at the process speed within 0.5 %.
fn process_speed_holds(p: &Plan, ctx: &str) {
    let v = p.metrics().process_speed_m_s;
    let joints = p
        .departures()
        .iter()
        .filter(|d| d.kind == DepartureKind::Joints);
    assert!(joints.count() > 0, "{ctx}: no stretch held by the joints");
    for s in p.samples().iter().skip(1) {
        let inside = p
            .departures()
            .iter()
            .any(|d| s.t_s >= d.from_s - 0.004 && s.t_s <= d.to_s + 0.004);
        if !inside {
            let e = (s.speed_m_s / v - 1.0).abs();
            assert!(e < 5e-3, "{ctx}: {} m/s at {} s", s.speed_m_s, s.t_s);
        }
    }
}

/// Each seeded part of `family` (and the `extra` seeds) that the placement search places,
/// checked; the ratios to the bound.
fn family(name: &str, make: fn(u64) -> Seal, extra: [u64; 2]) -> Vec<f64> {
    let robot = common::base_frame_nj130();
    let (seed, cases) = common::seed_and_cases(6);
    let mut ratios = Vec::new();
    for part_seed in (0..cases as u64).map(|c| seed.wrapping_add(c)).chain(extra) {
        let part = make(part_seed);
        let Some(robot) = common::placed(&part.via, &robot) else {
            continue;
        };
        let ctx = format!("{name} PATHTUNE_SEED={part_seed}");
        ratios.push(check(&part.via, &robot, &ctx));
    }
    assert!(ratios.len() >= 4, "{name}: {} parts placed", ratios.len());
    if std::env::var_os("PATHTUNE_BOUND_FIGURES").is_some() {
        eprintln!("SHAPED {name} {ratios:?}");
    }
    ratios
}

#[test]
fn shaped_zones_are_safe_and_within_five_per_cent_of_the_bound_on_seal_parts() {
    family("seal", seal_part, [1005, 1024]);
}

#[test]
fn shaped_zones_hold_wrist_turns_of_90_to_180_degrees() {
    family("wrist", wrist_turn_part, [5, 25]);
}

#[test]
fn the_hood_shaped_by_the_nj130_comes_within_one_per_cent_of_its_bound() {
    let hood = pathtune::io::hood::hood().unwrap();
    let robot = pathtune::io::robot_file::nj130().unwrap();
    let ratio = check(&hood.via, &robot, "hood");
    assert!(ratio < 1.01, "{ratio}");
}
