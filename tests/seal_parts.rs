//! The constant-speed promise on seeded seal parts of our own making (tests/common/seal.rs):
//! crowded via-points down to 0.3 mm in and around 1-3 re-orientation zones, unevenly
//! spaced technological stretches, q/-q flips, in the robot's base frame; at several
//! Acc_pos, Acc_or and zone frequencies; and the automatic re-orientation on the NJ130-2.6
//! with the parts in its base frame. `PATHTUNE_SEED` / `PATHTUNE_CASES` (default 40 and 8
//! parts) choose the parts.

mod common;

use common::seal::seal_part;
use pathtune::frames::Pos;
use pathtune::planner::{Params, Plan, Region, plan};
use pathtune::robot::{JointPath, Robot, auto_reorient, joint_path, placement};

/// Largest |v / process speed - 1| over the technological samples away from the plan's
/// departures (the start and stop ramps, the corners it reports), with the time it happens.
fn tech_speed_deviation(p: &Plan) -> (f64, f64) {
    p.samples()
        .iter()
        .filter(|s| s.region == Region::Tech && !p.departs_at(s.t_s))
        .map(|s| {
            (
                (s.speed_m_s / p.process_speed_m_s(s.t_s) - 1.0).abs(),
                s.t_s,
            )
        })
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
            let accel = p.metrics().max_acceleration_m_s2;
            assert!(
                accel <= params.max_tool_accel_m_s2 * (1.0 + 1e-6),
                "{ctx}: the tool accelerates at {accel} m/s^2"
            );
            let limit = params.max_tool_accel_m_s2 * params.ts_s;
            let step = common::max_speed_step(&p);
            assert!(
                step <= limit * (1.0 + 1e-6),
                "{ctx}: speed changes by {step} m/s in one sample (limit {limit})"
            );
            let s = p.samples();
            assert!(
                s[1].speed_m_s <= limit && s[s.len() - 1].speed_m_s <= limit,
                "{ctx}: not at rest"
            );
            assert_eq!(p.zones().len(), part.zones, "{ctx}");
            // The time law alone gives the same cycle time as the whole plan.
            let duration = pathtune::planner::duration_s(&part.via, params).unwrap();
            assert_eq!(duration, p.metrics().total_time_s, "{ctx}");
            assert!(
                params.acc_pos < 1.0 || p.metrics().max_path_error_tech_mm < 0.5,
                "{ctx}: technological via-points {} mm off the path",
                p.metrics().max_path_error_tech_mm
            );
        }
    }
}

/// The first sample of `jp` that is unreachable, outside a joint range or within
/// `wrist_deg` of the wrist singularity, in words: None for a part the arm can follow at
/// some speed.
fn out_of_reach(jp: &JointPath, robot: &Robot, wrist_deg: f64) -> Option<String> {
    jp.q.iter()
        .zip(&jp.reachable)
        .enumerate()
        .find_map(|(k, (q, ok))| {
            let t5 = robot.kinematics.model_t5(*q).to_degrees();
            let out = q.iter().zip(&robot.joints).position(|(a, l)| {
                let d = a.to_degrees();
                d < l.min_deg || d > l.max_deg
            });
            match (ok, out) {
                (false, _) => Some(format!("sample {k} unreachable")),
                (_, Some(a)) => Some(format!("sample {k}: axis {} out of range", a + 1)),
                _ if t5.abs() < wrist_deg => Some(format!("sample {k}: axis 5 at {t5:.1} deg")),
                _ => None,
            }
        })
}

/// Each zone the search slowed breaks a limit at some frequency up to 10 % faster (N down
/// to 10 % lower, the others as chosen): the choice is within 10 % of where the limits
/// bite. A limit broken anywhere counts, in the zone, a neighbour or the stretch between:
/// the zones meet through the base and those stretches, and a zone sped up must not
/// break its neighbour (on part 20261273 the second zone at N - 1 held and broke the
/// first). (Each zone's bracket closes within 2 %; zones close together share the
/// technological stretch between them, so a neighbour's trial can make a zone's lower end
/// look unsafe. The limits need not bite at every faster N: on one seeded part N = 27 and
/// 28 broke them, 26 did not, and 29 was chosen.)
fn assert_near_the_fastest(
    via: &pathtune::planner::ViaPoints,
    auto: &auto_reorient::AutoReorient,
    chosen: &[usize],
    robot: &Robot,
    ctx: &str,
) {
    let ts = auto.params.ts_s;
    for z in auto
        .zones
        .iter()
        .filter(|z| z.safe && z.freq_hz < auto.params.freq_hz)
    {
        let n = (1.0 / (z.freq_hz * ts)).round();
        let breaks = |m: usize| {
            let mut p = auto.params.clone();
            p.reorient_freq_hz[z.zone] = (1.0 / (m as f64 * ts)).min(auto.params.freq_hz);
            let q = plan(via, &p).unwrap();
            let by = auto_reorient::violations_by_zone(&q, &joint_path::solve(&q, robot));
            by.iter().zip(chosen).any(|(a, b)| a > b)
        };
        let fastest = (n * 0.9).floor();
        assert!(
            (fastest as usize..n as usize).rev().any(breaks),
            "{ctx}: zone {} breaks no limit at any N from {fastest} to {} ({:.2} Hz), faster than \
             the {:.2} Hz chosen",
            z.zone + 1,
            n - 1.0,
            1.0 / (fastest * ts),
            z.freq_hz
        );
    }
}

#[test]
fn placed_and_auto_reoriented_seal_parts_leave_no_sample_over_a_joint_limit() {
    // The parts come in the robot's base frame; many lie where the arm cannot follow them
    // (axis 2's range, the wrist singularity), so each is placed first, as `--place auto`.
    let mut robot = pathtune::io::robot_file::nj130().unwrap();
    robot.uframe = Pos::default();
    let (seed, cases) = common::seed_and_cases(8);
    let (mut unplaced, mut fixed) = (0, 0);
    // Parts that once broke a promise, beyond the seeded run: 789, the first sample on the
    // elbow below (out of axis 2's range) whenever a zone changed by a sample; 5022 and
    // 20261273, a zone a sample slower than its neighbours' final choice needed; 9020, a
    // zone's exit ramp at 2 m/s^2 over axis 2's acceleration at every zone frequency; 9011,
    // placed with axis 2 0.03 deg inside its range, which any slowed zone left; 1002 and
    // 2047, the start ramp at 2 m/s^2 over axis 2's acceleration (278 % and 140 %); 15049,
    // its start ramp over a limit down to 0.5 m/s^2, cleared at 0.25 where its short zone
    // then broke (before the start and stop ramps had an acceleration of their own).
    let regressions = [789, 5022, 20261273, 9020, 9011, 1002, 2047, 15049];
    for part_seed in (0..cases as u64)
        .map(|case| seed.wrapping_add(case))
        .chain(regressions)
    {
        let part = seal_part(part_seed);
        let ctx = format!("PATHTUNE_SEED={part_seed}");
        let first = plan(&part.via, &Params::default()).unwrap();
        let Some(placed) = placement::search(&first, &robot) else {
            let fixture = regressions.contains(&part_seed);
            assert!(!fixture, "{ctx}: a regression part found no placement");
            unplaced += 1;
            continue;
        };
        let robot = Robot {
            uframe: placed.uframe,
            ..robot.clone()
        };
        let auto = auto_reorient::search(&part.via, &Params::default(), &robot).unwrap();
        let p = plan(&part.via, &auto.params).unwrap();
        let jp = joint_path::solve_bounded(&p, &robot);
        // A plan that keeps the limits is no faster than the time-optimal bound (within
        // the grids' difference: the bound reads the limits at its own points).
        if auto.violations == 0 {
            let r = jp.metrics.time_optimal_ratio.expect("a bound in reach");
            assert!(r >= 0.995, "{ctx}: the plan takes {r} times the bound");
            if std::env::var_os("PATHTUNE_BOUND_FIGURES").is_some() {
                eprintln!("BOUND {part_seed} {} {r:.4}", part.zones);
            }
        }
        // Placement keeps the wrist 10 deg off on the first plan; the slowed zones' turns
        // may take it a little nearer.
        if let Some(why) = out_of_reach(&jp, &robot, 0.5 * placement::WRIST_MARGIN_DEG) {
            panic!("{ctx}: placed out of reach: {why}");
        }
        let left = jp.violation.iter().filter(|v| **v).count();
        assert_eq!(left, auto.violations, "{ctx}: the search miscounted");
        fixed += usize::from(auto.violations_before > 0);
        let text = pathtune::report::zones::zone_search(&auto, &|i| i + 2);
        // A zone in reach is cleared, by its frequency or a gentler tool acceleration (none
        // of 594 placed seal parts was left otherwise).
        assert!(
            auto.zones.iter().all(|z| z.safe || z.out_of_reach),
            "{ctx}: {text}"
        );
        // Lowered only for a zone no frequency cleared or for the start and stop ramps, and
        // said why.
        if let Some(lowered) = &auto.tool_accel_lowered {
            assert!(!lowered.zones.is_empty(), "{ctx}: {text}");
            assert!(text.contains("no frequency cleared"), "{ctx}: {text}");
        }
        if let Some(lowered) = &auto.end_ramp_accel_lowered {
            assert!(lowered.violations > 0, "{ctx}: {text}");
            assert!(
                text.contains("ramps' acceleration lowered"),
                "{ctx}: {text}"
            );
        }
        let chosen = auto_reorient::violations_by_zone(&p, &jp);
        assert_near_the_fastest(&part.via, &auto, &chosen, &robot, &ctx);
        // Nothing may be left where nothing is left outside the zones, nor on the parts
        // that once broke a promise (1002, 2047 and 15049 on their start ramps, outside any
        // zone).
        if auto.violations_outside_zones == 0 || regressions.contains(&part_seed) {
            let first = jp.violation.iter().position(|v| *v);
            assert_eq!(
                left,
                0,
                "{ctx}: {text}first: {:?}",
                first.map(|k| jp.broken_limit(&robot, k))
            );
            continue;
        }
        // What remains is on the technological path (none of 1 080 seeded seal parts tried
        // since the start and stop ramps have an acceleration of their own): said where,
        // and what would pass.
        assert!(text.contains("via-point lines"), "{ctx}: {text}");
        if let Some(v) = auto.passing_velocity {
            let slower = Params {
                velocity: v,
                ..auto.params.clone()
            };
            let q = plan(&part.via, &slower).unwrap();
            let jq = joint_path::solve(&q, &robot);
            let outside = *auto_reorient::violations_by_zone(&q, &jq).last().unwrap();
            assert_eq!(outside, 0, "{ctx}: Velocity {v} was said to pass");
        }
        if let Some(f) = auto.passing_freq_hz {
            let slower = common::at_tech_freq(&auto.params, f);
            let q = plan(&part.via, &slower).unwrap();
            let jq = joint_path::solve(&q, &robot);
            let outside = *auto_reorient::violations_by_zone(&q, &jq).last().unwrap();
            assert_eq!(outside, 0, "{ctx}: {f} Hz was said to pass");
        }
    }
    // Some parts may be too big to place whole; most are not, and most need the search.
    let parts = cases + regressions.len();
    assert!(
        unplaced * 4 <= parts,
        "{unplaced} of {parts} parts found no placement"
    );
    assert!(
        fixed * 2 >= parts,
        "only {fixed} of {parts} parts broke a limit before"
    );
}
