//! The time-optimal bound: the least cycle time along a plan's own geometry (its tool
//! positions and its joint path) under the robot's joint speed and acceleration limits,
//! the tool speed at most the process speed, and the tool's acceleration (tangential and
//! centripetal together) at most its limit. No plan along that geometry can be faster, so
//! a plan's time over the bound says what its time law leaves on the table.
//!
//! The algorithm is TOPP-RA (time-optimal path parameterisation by reachability analysis:
//! H. Pham and Q.-C. Pham, "A New Approach to Time-Optimal Path Parameterization Based on
//! Reachability Analysis", IEEE Transactions on Robotics 34(3), 2018). The path is given by
//! a parameter lambda (mm of arc, and 100 mm a radian of tool turn, so that a turn on the
//! spot has a length too) on a grid lambda_0..lambda_N. With x = lambda-dot^2 and
//! u = lambda-ddot, constant over each stretch (x_{i+1} = x_i + 2 Delta_i u_i), every limit
//! at a grid point is convex in (x, u):
//!
//! - joint speed |q'_a| sqrt(x) <= omega_a, and tool speed |p'| sqrt(x) <= v: bounds on x;
//! - joint acceleration |q'_a u + q''_a x| <= alpha_a: linear;
//! - tool acceleration |p' u + p'' x| <= a: the norm of an affine map.
//!
//! A backward pass gives each point's controllable set [0, K_i], the speeds from which the
//! path can still end at rest within the limits; a greedy forward pass from rest takes at
//! each stretch the largest admissible u, clipped to K_{i+1}. The time is
//! sum 2 Delta_i / (sqrt(x_i) + sqrt(x_{i+1})). Jerk is not limited (TOPP-RA's own
//! setting), so a jerk-limited plan stays a few per cent above the bound.
//!
//! Written here: no Rust crate computes a time-optimal parameterisation.

use super::{JointPath, Robot};
use crate::planner::Plan;
use crate::planner::metrics::rotation_angle;
use crate::planner::via_points::dist;

/// Length given to a radian of the tool's turn in the path parameter, mm.
pub const TURN_LENGTH_MM: f64 = 100.0;
/// Most grid points by arc: the plan's samples are taken no closer than the path over
/// this. On the hood, 2 000 points give the bound within 0.02 % of 12 000 (28.892 s
/// against 28.896 s).
pub const MAX_GRID: usize = 2000;
/// The most a joint turns between two grid points, rad (a tenth of a degree): where the
/// path turns the wrist within a few millimetres, points by arc alone lay a spin between
/// two of them, and the differences no longer see it. A part of 1 000 small zones, each
/// spinning the tool half a radian within 0.6 mm, had its bound 22 % under the bound on
/// every sample (287 s against 368 s) at 2 000 points by arc; 9 % under at half a degree
/// a point, 0.06 % at a tenth.
pub const MAX_JOINT_STEP_RAD: f64 = 0.001_745_329_251_994_329_6;
/// Most grid points in all: past it the joint step is doubled until the grid fits.
pub const MAX_GRID_POINTS: usize = 60_000;
/// Bisection steps for the largest speed at a grid point (2^-36 of its range).
const BISECTIONS: usize = 36;

/// The path's derivatives with respect to the parameter at each grid point, and the
/// limits there: what the passes read (and what an independent check can read).
#[derive(Clone, Debug, Default)]
pub struct Grid {
    /// Parameter at each point, mm.
    pub lambda: Vec<f64>,
    /// The plan's sample at each point.
    pub sample: Vec<usize>,
    /// Tool position's first and second derivatives, mm / mm and mm / mm^2.
    pub p1: Vec<[f64; 3]>,
    pub p2: Vec<[f64; 3]>,
    /// Joints' first and second derivatives, rad / mm and rad / mm^2.
    pub q1: Vec<[f64; 6]>,
    pub q2: Vec<[f64; 6]>,
    /// Process speed at each point, mm/s.
    pub speed_mm_s: Vec<f64>,
    /// Joint speed and acceleration limits, rad/s and rad/s^2.
    pub omega: [f64; 6],
    pub alpha: [f64; 6],
    /// Tool acceleration limit, mm/s^2.
    pub accel_mm_s2: f64,
}

/// The bound of a plan.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Bound {
    /// The least cycle time along the plan's geometry, s.
    pub time_optimal_bound_s: f64,
    /// The plan's cycle time over the bound.
    pub time_optimal_ratio: f64,
    /// For each re-orientation zone, the plan's time across it over the bound's across the
    /// same stretch, s: where the time goes.
    pub zone_time_over_bound_s: Vec<f64>,
    /// The fastest admissible tool speed, mm/s, at the time the plan passes each grid
    /// point, s: `(plan time, speed)`.
    pub speed_at: Vec<(f64, f64)>,
}

/// The bound of `plan` on `robot`, from its joint path `joints`; None for a plan with
/// unreachable samples or fewer than three.
pub fn time_optimal(plan: &Plan, joints: &JointPath, robot: &Robot) -> Option<Bound> {
    if joints.q.len() != plan.samples().len() || joints.reachable.iter().any(|r| !r) {
        return None;
    }
    let grid = grid(plan, joints, robot)?;
    let x = fastest(&grid)?;
    let time = duration(&grid.lambda, &x);
    if !time.is_finite() || time <= 0.0 {
        return None;
    }
    let samples = plan.samples();
    let zone_time_over_bound_s = zone_time_over(plan, &grid, &x);
    let speed_at = grid
        .sample
        .iter()
        .zip(&x)
        .zip(&grid.p1)
        .map(|((k, x), p1)| (samples[*k].t_s, x.max(0.0).sqrt() * norm3(p1)))
        .collect();
    Some(Bound {
        time_optimal_bound_s: time,
        time_optimal_ratio: plan.metrics().total_time_s / time,
        zone_time_over_bound_s,
        speed_at,
    })
}

/// Each zone's time in the plan over the bound's time across the same grid points: from
/// the grid point at or before the zone's first sample to the one at or after its last.
fn zone_time_over(plan: &Plan, g: &Grid, x: &[f64]) -> Vec<f64> {
    let samples = plan.samples();
    let mut at = vec![0.0; x.len()];
    for i in 1..x.len() {
        at[i] = at[i - 1] + duration(&g.lambda[i - 1..=i], &x[i - 1..=i]);
    }
    (0..plan.zones().len())
        .map(|z| {
            let first = samples.iter().position(|s| s.zone == Some(z));
            let last = samples.iter().rposition(|s| s.zone == Some(z));
            let (Some(first), Some(last)) = (first, last) else {
                return 0.0;
            };
            let j0 = g.sample.partition_point(|k| *k <= first).saturating_sub(1);
            let j1 = g
                .sample
                .partition_point(|k| *k < last)
                .min(g.sample.len() - 1);
            let plan_s = samples[g.sample[j1]].t_s - samples[g.sample[j0]].t_s;
            plan_s - (at[j1] - at[j0])
        })
        .collect()
}

/// The grid of a plan: its samples no closer than the path over [`MAX_GRID`] (nor than
/// 0.05 mm), and closer where a joint turns [`MAX_JOINT_STEP_RAD`] ([`kept_points`]),
/// their derivatives by the differences of the non-uniform grid.
pub fn grid(plan: &Plan, joints: &JointPath, robot: &Robot) -> Option<Grid> {
    grid_with(plan, joints, robot, MAX_GRID)
}

/// [`grid`] with at most about `max_points` points.
pub fn grid_with(
    plan: &Plan,
    joints: &JointPath,
    robot: &Robot,
    max_points: usize,
) -> Option<Grid> {
    let samples = plan.samples();
    let mut lambda_all = Vec::with_capacity(samples.len());
    let mut total = 0.0;
    for (k, s) in samples.iter().enumerate() {
        if k > 0 {
            let prev = &samples[k - 1];
            let ds = dist(prev.pos_mm, s.pos_mm);
            let turn = TURN_LENGTH_MM * rotation_angle(prev.quat, s.quat);
            total += ds.hypot(turn);
        }
        lambda_all.push(total);
    }
    let step = (total / max_points.max(3) as f64).max(0.05);
    let mut dq = MAX_JOINT_STEP_RAD;
    let mut keep = kept_points(&lambda_all, &joints.q, (step, dq));
    while keep.len() > MAX_GRID_POINTS.max(max_points) {
        dq *= 2.0;
        keep = kept_points(&lambda_all, &joints.q, (step, dq));
    }
    let last = samples.len().checked_sub(1)?;
    if *keep.last()? != last {
        if keep.len() > 1 && lambda_all[last] - lambda_all[*keep.last()?] < step / 2.0 {
            keep.pop();
        }
        keep.push(last);
    }
    if keep.len() < 3 {
        return None;
    }
    let lambda: Vec<f64> = keep.iter().map(|k| lambda_all[*k]).collect();
    let pos: Vec<[f64; 3]> = keep.iter().map(|k| samples[*k].pos_mm).collect();
    let q: Vec<[f64; 6]> = keep.iter().map(|k| joints.q[*k]).collect();
    let (p1, p2) = derivatives(&lambda, &pos);
    let (q1, q2) = derivatives(&lambda, &q);
    let params = plan.params();
    let speed_mm_s = keep
        .iter()
        .map(|k| 1000.0 * plan.process_speed_m_s(samples[*k].t_s))
        .collect();
    Some(Grid {
        sample: keep,
        lambda,
        p1,
        p2,
        q1,
        q2,
        speed_mm_s,
        omega: std::array::from_fn(|a| robot.joints[a].max_speed_deg_s.to_radians()),
        alpha: std::array::from_fn(|a| robot.joints[a].max_accel_deg_s2.to_radians()),
        accel_mm_s2: 1000.0 * params.max_tool_accel_m_s2,
    })
}

/// The samples a grid keeps: the first, then each one `step` of the parameter past the
/// last kept, or where a joint has turned `dq` rad since it (at least
/// [`MIN_JOINT_STEP_MM`] of the parameter on).
fn kept_points(lambda: &[f64], q: &[[f64; 6]], (step, dq): (f64, f64)) -> Vec<usize> {
    let mut keep = vec![0];
    let mut last = 0;
    for k in 1..lambda.len() {
        let dl = lambda[k] - lambda[last];
        let turned = || (0..6).any(|a| (q[k][a] - q[last][a]).abs() >= dq);
        if dl >= step || (dl >= MIN_JOINT_STEP_MM && turned()) {
            keep.push(k);
            last = k;
        }
    }
    keep
}

/// The closest two grid points the joint rule may lay, mm of the parameter.
const MIN_JOINT_STEP_MM: f64 = 0.01;

/// First and second derivatives of `f` over the non-uniform grid `lambda` (central
/// differences inside, the neighbour's at the ends).
pub(super) fn derivatives<const D: usize>(
    lambda: &[f64],
    f: &[[f64; D]],
) -> (Vec<[f64; D]>, Vec<[f64; D]>) {
    let n = f.len();
    let mut d1 = vec![[0.0; D]; n];
    let mut d2 = vec![[0.0; D]; n];
    for i in 1..n - 1 {
        let (h1, h2) = (lambda[i] - lambda[i - 1], lambda[i + 1] - lambda[i]);
        for a in 0..D {
            let (b, c) = ((f[i][a] - f[i - 1][a]) / h1, (f[i + 1][a] - f[i][a]) / h2);
            d1[i][a] = (b * h2 + c * h1) / (h1 + h2);
            d2[i][a] = 2.0 * (c - b) / (h1 + h2);
        }
    }
    d1[0] = d1[1];
    d2[0] = d2[1];
    d1[n - 1] = d1[n - 2];
    d2[n - 1] = d2[n - 2];
    (d1, d2)
}

/// The admissible u at grid point `i` with speed `x`: `(lo, hi)`, or None where no u is.
pub fn admissible(g: &Grid, i: usize, x: f64) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for a in 0..6 {
        let (b, c, lim) = (g.q1[i][a], g.q2[i][a] * x, g.alpha[a]);
        if b.abs() > 1e-12 {
            let (u1, u2) = ((-lim - c) / b, (lim - c) / b);
            lo = lo.max(u1.min(u2));
            hi = hi.min(u1.max(u2));
        } else if c.abs() > lim {
            return None;
        }
    }
    // |p1 u + p2 x|^2 <= a^2: A u^2 + 2 B u + C <= 0.
    let (p1, p2) = (g.p1[i], g.p2[i]);
    let aa = dot3(p1, p1);
    let bb = dot3(p1, p2) * x;
    let cc = dot3(p2, p2) * x * x - g.accel_mm_s2 * g.accel_mm_s2;
    if aa > 1e-18 {
        let disc = bb * bb - aa * cc;
        if disc < 0.0 {
            return None;
        }
        let r = disc.sqrt();
        lo = lo.max((-bb - r) / aa);
        hi = hi.min((-bb + r) / aa);
    } else if cc > 0.0 {
        return None;
    }
    (lo <= hi).then_some((lo, hi))
}

/// The speed limits at grid point `i`: the largest x the joint and tool speeds allow.
fn speed_cap(g: &Grid, i: usize) -> f64 {
    let mut cap = f64::INFINITY;
    for a in 0..6 {
        let d = g.q1[i][a].abs();
        if d > 0.0 {
            cap = cap.min((g.omega[a] / d).powi(2));
        }
    }
    let d = norm3(&g.p1[i]);
    if d > 0.0 {
        cap = cap.min((g.speed_mm_s[i] / d).powi(2));
    }
    cap
}

/// The largest x in `[0, top]` where `ok` holds, `ok` holding on an interval from 0 (the
/// projection of a convex set that holds (0, 0)).
fn largest(top: f64, ok: impl Fn(f64) -> bool) -> f64 {
    if ok(top) {
        return top;
    }
    let (mut good, mut bad) = (0.0, top);
    for _ in 0..BISECTIONS {
        let mid = 0.5 * (good + bad);
        if ok(mid) {
            good = mid;
        } else {
            bad = mid;
        }
    }
    good
}

/// TOPP-RA's passes: each point's controllable set's top K_i backwards from rest at the
/// end, then the greedy forward pass from rest; the x of each grid point.
pub fn fastest(g: &Grid) -> Option<Vec<f64>> {
    let n = g.lambda.len();
    let mvc: Vec<f64> = (0..n)
        .map(|i| {
            let cap = speed_cap(g, i);
            let top = if cap.is_finite() { cap } else { 1e12 };
            largest(top, |x| admissible(g, i, x).is_some())
        })
        .collect();
    let mut k = vec![0.0; n];
    for i in (0..n - 1).rev() {
        let delta = g.lambda[i + 1] - g.lambda[i];
        let next = k[i + 1];
        k[i] = largest(mvc[i], |x| {
            admissible(g, i, x)
                .is_some_and(|(lo, hi)| x + 2.0 * delta * lo <= next && x + 2.0 * delta * hi >= 0.0)
        });
    }
    let mut x = vec![0.0; n];
    for i in 0..n - 1 {
        let delta = g.lambda[i + 1] - g.lambda[i];
        let (_, hi) = admissible(g, i, x[i])?;
        x[i + 1] = (x[i] + 2.0 * delta * hi).min(k[i + 1]).max(0.0);
    }
    Some(x)
}

/// The time of a parameterisation: sum 2 Delta / (sqrt(x_i) + sqrt(x_{i+1})).
pub fn duration(lambda: &[f64], x: &[f64]) -> f64 {
    lambda
        .windows(2)
        .zip(x.windows(2))
        .map(|(l, x)| 2.0 * (l[1] - l[0]) / (x[0].max(0.0).sqrt() + x[1].max(0.0).sqrt()))
        .sum()
}

fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm3(a: &[f64; 3]) -> f64 {
    dot3(*a, *a).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A straight line of `len` mm with only the tool's limits: the trapezoid, whose time
    /// is len / v + v / a where it reaches v.
    fn line(len: f64, n: usize, v: f64, a: f64) -> Grid {
        let lambda: Vec<f64> = (0..n).map(|i| len * i as f64 / (n - 1) as f64).collect();
        Grid {
            sample: (0..n).collect(),
            p1: vec![[1.0, 0.0, 0.0]; n],
            p2: vec![[0.0; 3]; n],
            q1: vec![[0.0; 6]; n],
            q2: vec![[0.0; 6]; n],
            speed_mm_s: vec![v; n],
            omega: [1.0; 6],
            alpha: [1.0; 6],
            accel_mm_s2: a,
            lambda,
        }
    }

    #[test]
    fn a_straight_line_takes_the_trapezoid() {
        for (len, v, a) in [
            (1000.0, 150.0, 2000.0),
            (10.0, 500.0, 1000.0),
            (3000.0, 1000.0, 500.0),
        ] {
            let g = line(len, 4001, v, a);
            let x = fastest(&g).unwrap();
            let t = duration(&g.lambda, &x);
            // Reaching v takes v^2 / a of the line; a shorter line is a triangle.
            let want = if v * v / a <= len {
                len / v + v / a
            } else {
                2.0 * (len / a).sqrt()
            };
            assert!(
                (t - want).abs() / want < 2e-3,
                "{len} mm at {v}: {t} s against {want} s"
            );
        }
    }

    #[test]
    fn a_joint_speed_limit_caps_the_speed() {
        // Axis 1 turns 0.01 rad a mm at 0.5 rad/s: at most 50 mm/s.
        let mut g = line(500.0, 2001, 150.0, 2000.0);
        for q in &mut g.q1 {
            q[0] = 0.01;
        }
        g.omega[0] = 0.5;
        g.alpha = [1e9; 6];
        let t = duration(&g.lambda, &fastest(&g).unwrap());
        let want = 500.0 / 50.0 + 50.0 / 2000.0;
        assert!((t - want).abs() / want < 2e-3, "{t} against {want}");
    }
}
