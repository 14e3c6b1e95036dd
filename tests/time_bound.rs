//! The time-optimal bound (`robot::bound`, TOPP-RA) against an independent calculation:
//! a dynamic programme over quantised speeds on the same grid, with the limits written out
//! again here; the bound below every plan that keeps the limits; and no faster time
//! scaling of the bound's own profile keeping them.

mod common;

use pathtune::io::{hood, robot_file};
use pathtune::planner::{Params, Plan, plan};
use pathtune::robot::bound::{self, Grid};
use pathtune::robot::{Robot, auto_reorient, joint_path};

/// Whether speed `x` and acceleration `u` (of the path parameter) keep every limit at grid
/// point `i`, within `slack` (a fraction of each limit), read straight from the limits.
fn keeps(g: &Grid, i: usize, x: f64, u: f64, slack: f64) -> bool {
    let s = 1.0 + slack;
    let sqrt_x = x.max(0.0).sqrt();
    let p1 = g.p1[i];
    let tool_speed = (p1[0] * p1[0] + p1[1] * p1[1] + p1[2] * p1[2]).sqrt() * sqrt_x;
    if tool_speed > g.speed_mm_s[i] * s {
        return false;
    }
    let a: Vec<f64> = (0..3).map(|k| p1[k] * u + g.p2[i][k] * x).collect();
    if (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt() > g.accel_mm_s2 * s {
        return false;
    }
    (0..6).all(|ax| {
        (g.q1[i][ax] * sqrt_x).abs() <= g.omega[ax] * s
            && (g.q1[i][ax] * u + g.q2[i][ax] * x).abs() <= g.alpha[ax] * s
    })
}

/// The least time over `levels` quantised speeds at each grid point, from rest to rest:
/// every pair of levels of neighbouring points tried, the limits checked at the first.
fn dynamic_programme(g: &Grid, levels: usize) -> f64 {
    let n = g.lambda.len();
    // Each point's levels up to its speed limits (the tool's and the joints'), so that
    // every point has `levels` of its own.
    let top: Vec<f64> = (0..n)
        .map(|i| {
            let d = (g.p1[i][0].powi(2) + g.p1[i][1].powi(2) + g.p1[i][2].powi(2)).sqrt();
            (0..6)
                .map(|a| (g.omega[a] / g.q1[i][a].abs()).powi(2))
                .fold((g.speed_mm_s[i] / d).powi(2), f64::min)
        })
        .collect();
    let x_of = |i: usize, j: usize| top[i] * j as f64 / (levels - 1) as f64;
    let mut best = vec![f64::INFINITY; levels];
    best[0] = 0.0;
    for i in 0..n - 1 {
        let delta = g.lambda[i + 1] - g.lambda[i];
        let mut next = vec![f64::INFINITY; levels];
        for (a, t) in best.iter().enumerate() {
            if !t.is_finite() {
                continue;
            }
            let xa = x_of(i, a);
            for (b, slot) in next.iter_mut().enumerate() {
                let xb = x_of(i + 1, b);
                let u = (xb - xa) / (2.0 * delta);
                if (i + 1 == n - 1 && b != 0) || !keeps(g, i, xa, u, 1e-9) {
                    continue;
                }
                let speed = xa.sqrt() + xb.sqrt();
                if speed > 0.0 {
                    *slot = slot.min(t + 2.0 * delta / speed);
                }
            }
        }
        best = next;
    }
    best[0]
}

fn bounded(
    part: &pathtune::io::points_csv::LoadedPoints,
    params: &Params,
    robot: &Robot,
) -> (Plan, joint_path::JointPath) {
    let p = plan(&part.via, params).unwrap();
    let j = joint_path::solve_bounded(&p, robot);
    (p, j)
}

#[test]
fn the_bound_agrees_with_a_dynamic_programme_within_one_per_cent() {
    let robot = robot_file::nj130().unwrap();
    let hood = hood::hood().unwrap();
    for params in [
        Params::default(),
        Params {
            velocity: 3.0,
            ..Params::default()
        },
    ] {
        let p = plan(&hood.via, &params).unwrap();
        let j = joint_path::solve(&p, &robot);
        let g = bound::grid_with(&p, &j, &robot, 400).unwrap();
        let topp = bound::duration(&g.lambda, &bound::fastest(&g).unwrap());
        let dp = dynamic_programme(&g, 160);
        // The programme's speeds are a subset of the continuous ones: it cannot beat the
        // optimum of the same grid, and with 160 levels it comes within a per cent.
        assert!(
            dp >= topp * (1.0 - 1e-6),
            "Velocity {}: DP {dp} s under TOPP-RA {topp} s",
            params.velocity
        );
        assert!(
            dp <= topp * 1.01,
            "Velocity {}: DP {dp} s, TOPP-RA {topp} s",
            params.velocity
        );
        // The grid the bound is reported on (up to 2000 points) agrees with the coarse one.
        let fine = j_bound(&p, &robot);
        assert!(
            (fine - topp).abs() / fine < 0.01,
            "fine {fine} s, coarse {topp} s"
        );
    }
}

fn j_bound(p: &Plan, robot: &Robot) -> f64 {
    joint_path::solve_bounded(p, robot)
        .metrics
        .time_optimal_bound_s
        .expect("a bound")
}

#[test]
fn no_plan_that_keeps_the_limits_is_faster_than_the_bound() {
    let robot = robot_file::nj130().unwrap();
    let hood = hood::hood().unwrap();
    let (p, j) = bounded(&hood, &Params::default(), &robot);
    let auto = auto_reorient::search(&hood.via, &Params::default(), &robot).unwrap();
    let (fast, jf) = bounded(&hood, &auto.params, &robot);
    for (p, j) in [(&p, &j), (&fast, &jf)] {
        let b = j.metrics.time_optimal_bound_s.unwrap();
        let r = j.metrics.time_optimal_ratio.unwrap();
        assert!(b > 0.0 && r >= 1.0, "bound {b} s, ratio {r}");
        assert!((r * b - p.metrics().total_time_s).abs() < 1e-9);
        assert_eq!(
            j.bound_speed.len(),
            bound::grid(p, j, &robot).unwrap().lambda.len()
        );
    }
    // The plan after the zone search keeps every limit: it is no faster than the bound.
    assert_eq!(jf.metrics.joint_limit_violations, 0);
}

#[test]
fn no_faster_scaling_of_the_bound_keeps_the_limits() {
    let robot = robot_file::nj130().unwrap();
    let hood = hood::hood().unwrap();
    let p = plan(&hood.via, &Params::default()).unwrap();
    let j = joint_path::solve(&p, &robot);
    let g = bound::grid(&p, &j, &robot).unwrap();
    let x = bound::fastest(&g).unwrap();
    let kept = |c: f64| {
        (0..x.len() - 1).all(|i| {
            let delta = g.lambda[i + 1] - g.lambda[i];
            let (xa, xb) = (c * c * x[i], c * c * x[i + 1]);
            keeps(&g, i, xa, (xb - xa) / (2.0 * delta), 1e-6)
        })
    };
    assert!(kept(1.0), "the bound's own profile keeps the limits");
    assert!(
        !kept(1.01),
        "one per cent faster everywhere keeps every limit"
    );
}

#[test]
fn a_bound_is_given_only_with_every_sample_in_reach() {
    let far = robot_file::NJ130_TOML.replace(
        "xyz_mm = [715.5, 438.6, 558.0]",
        "xyz_mm = [3400.0, 0.0, 300.0]",
    );
    let robot = robot_file::parse("far.toml", &far).unwrap();
    let p = common::hood_plan(&Params::default());
    let j = joint_path::solve_bounded(&p, &robot);
    assert!(j.metrics.unreachable_samples > 0);
    assert_eq!(j.metrics.time_optimal_bound_s, None);
    assert!(j.bound_speed.is_empty());
}

#[test]
fn a_zone_slowed_whole_shows_the_seconds_it_loses_against_the_bound() {
    let robot = robot_file::nj130().unwrap();
    let hood = hood::hood().unwrap();
    let at = |hz: f64| {
        let params = Params {
            reorient_freq_hz: vec![hz],
            ..Params::default()
        };
        bounded(&hood, &params, &robot).1.metrics
    };
    let (slow, fast) = (at(20.0), at(55.6));
    assert_eq!(slow.zone_time_over_bound_s.len(), 1);
    // At 20 Hz the zone runs at a fifth of cruise over its whole length; at 55.6 Hz (what
    // the zone search chooses) it loses less, and no zone is faster than the bound.
    let (s, f) = (
        slow.zone_time_over_bound_s[0],
        fast.zone_time_over_bound_s[0],
    );
    assert!(
        s > 2.0 && f > 0.0 && f < s / 3.0,
        "20 Hz: {s} s, 55.6 Hz: {f} s"
    );
    // The zone's loss is part of the plan's whole loss against the bound.
    let whole = |m: &pathtune::robot::JointMetrics| {
        let b = m.time_optimal_bound_s.unwrap();
        b * m.time_optimal_ratio.unwrap() - b
    };
    assert!(s <= whole(&slow) + 1e-6 && f <= whole(&fast) + 1e-6);
}

#[test]
fn the_bound_agrees_with_a_dynamic_programme_on_seeded_parts() {
    use common::seal::{seal_part, wrist_turn_part};
    let robot = common::base_frame_nj130();
    let (seed, cases) = common::seed_and_cases(3);
    let mut checked = 0;
    for case in 0..cases as u64 {
        let s = seed.wrapping_add(case);
        for (family, part) in [("seal", seal_part(s)), ("wrist turn", wrist_turn_part(s))] {
            let Some(robot) = common::placed(&part.via, &robot) else {
                continue;
            };
            // The zones' frequencies as the search chose them: a plan with a slowed zone.
            let auto = auto_reorient::search(&part.via, &Params::default(), &robot).unwrap();
            let p = plan(&part.via, &auto.params).unwrap();
            let j = joint_path::solve(&p, &robot);
            let g = bound::grid_with(&p, &j, &robot, 400).unwrap();
            let topp = bound::duration(&g.lambda, &bound::fastest(&g).unwrap());
            let dp = dynamic_programme(&g, 160);
            let ctx = format!("{family} PATHTUNE_SEED={s}");
            // The two agree within a per cent either way. The programme may come under the
            // greedy pass (0.12 % on one wrist-turn part, seed 20261219): where the tool's
            // acceleration bounds it, the largest u at point i falls as x rises, so a
            // slower x_i can reach a faster x_i+1 than the fastest x_i does.
            assert!(dp >= topp * 0.99, "{ctx}: DP {dp} s under TOPP-RA {topp} s");
            assert!(dp <= topp * 1.01, "{ctx}: DP {dp} s, TOPP-RA {topp} s");
            if std::env::var_os("PATHTUNE_BOUND_FIGURES").is_some() {
                eprintln!("DP {ctx} {:.5}", dp / topp);
            }
            checked += 1;
        }
    }
    assert!(checked >= 3, "{checked} parts placed");
}

/// A straight seam of `zones` re-orientation zones 2 mm apart, each turning the tool half
/// a radian about its axis within 0.6 mm and back, in the NJ130's base frame.
fn spinning_seam(zones: usize) -> pathtune::planner::ViaPoints {
    use pathtune::planner::{Region, ViaPoint, ViaPoints};
    // The tool pointing down, turned by `yaw` about the base z: Rz(yaw) Rx(pi).
    let q = |yaw: f64| [0.0, (yaw / 2.0).cos(), (yaw / 2.0).sin(), 0.0];
    let at = |y: f64, yaw: f64, region| ViaPoint {
        pos_mm: [1500.0, y, 400.0],
        quat: q(yaw),
        region,
    };
    let y0 = -(zones as f64);
    let mut points = Vec::new();
    for i in 0..zones {
        let y = y0 + 2.0 * i as f64;
        points.push(at(y, 0.0, Region::Tech));
        points.push(at(y + 0.7, 0.5, Region::Reorient));
        points.push(at(y + 1.3, 0.5, Region::Reorient));
    }
    points.push(at(-y0, 0.0, Region::Tech));
    ViaPoints::new(points).unwrap()
}

#[test]
fn the_bound_of_a_thousand_spinning_zones_is_the_bound_on_every_sample() {
    // 2 000 grid points by arc laid each zone's spin between two of them: the bound came
    // out 24 % under the bound on every sample.
    let robot = common::base_frame_nj130();
    let via = spinning_seam(1000);
    let mut bounds = Vec::new();
    for speed in [30.0, 60.0] {
        let params = Params {
            speed_mm_s: Some(speed),
            ..Params::default()
        };
        let p = plan(&via, &params).unwrap();
        assert_eq!(p.zones().len(), 1000);
        let j = joint_path::solve(&p, &robot);
        let reported = bound::time_optimal(&p, &j, &robot).unwrap();
        let every = bound::grid_with(&p, &j, &robot, usize::MAX).unwrap();
        let all = bound::duration(&every.lambda, &bound::fastest(&every).unwrap());
        let b = reported.time_optimal_bound_s;
        // Within 3 %: the differences over every sample see a little more of each spin.
        assert!(
            (b - all).abs() / all < 0.03,
            "{speed} mm/s: bound {b:.2} s, on every sample {all:.2} s"
        );
        bounds.push(b);
    }
    // The same geometry with a higher speed allowed: no slower bound.
    assert!(bounds[1] <= bounds[0] * 1.01, "{bounds:?}");
}
