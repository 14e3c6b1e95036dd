//! Zones shaped by the robot: the fastest safe plan keeps every re-orientation zone at the
//! technological filter frequency (one geometry, whatever the frequencies) and lets the
//! joints' own limits set the speed through it, where a zone slowed whole by one frequency
//! pays for its worst sample all along (a door seal's 150 degree wrist turn lost 17 % of its
//! cycle so).
//!
//! Along the plan's geometry every joint is a function of the tool's arc s, q_a(s), so at
//! tool speed v and acceleration a along the path its speed is q_a' v and its acceleration
//! q_a' a + q_a'' v^2 (derivatives in arc, by central differences of the plan's joint path
//! on a grid at least [`MIN_SPACING_MM`] apart). Within the limits omega_a and alpha_a:
//!
//!   v <= v_max = min over a of (omega_a / |q_a'|, sqrt(alpha_a / |q_a''|)),
//!   |q_a' / alpha_a a + q_a'' / alpha_a v^2| <= 1 for each axis a,
//!
//! the planner's path limits ([`crate::planner::path_limits`]), each axis a term
//! (q_a' / alpha_a, q_a'' / alpha_a) with its sign. The time law holds v_max (at
//! [`SPEED_SHARE`] of it) in the zones like a corner's bound: pieces over which it varies by
//! at most 2 %, each at its lowest, ramps outside them in rungs of at most 25 %, every ramp
//! a smoothstep whose |q_a' a + q_a'' v^2| stays within alpha_a. So the speed follows the
//! joints' limit through the zone with continuous speed and a bounded acceleration, and
//! the technological path keeps its process speed. The terms hold on every ramp, in a zone
//! or not, the start and stop ramps too. Where the process speed itself breaks a limit
//! within [`ZONE_TAIL_MM`] of a zone (the zone's turn begun before its first via-point),
//! v_max holds there too.
//!
//! The derivatives are read on samples, the bound of each segment from its neighbours: a
//! sample can still land a little over a limit. Each round lowers the limits by
//! [`LOWERING`] within [`LOWERED_SPAN_MM`] of every such sample and plans again, at most
//! [`ROUNDS`] times; the plan with the fewest samples over a limit is kept (the first of
//! them if several tie).

use super::{JointPath, Robot, auto_reorient::out_of_reach, bound::derivatives, joint_path};
use crate::planner::{self, Params, PathLimits, Plan, PlanError, ViaPoints};

/// The share of the joints' speed limit the zones' speed is held at: room for the
/// differences' error.
pub const SPEED_SHARE: f64 = 0.99;
/// The closest two grid points of the derivatives, mm of arc.
pub const MIN_SPACING_MM: f64 = 0.05;
/// The most rounds of lowering the limits around the samples still over one.
pub const ROUNDS: usize = 6;
/// What a round multiplies the speed limit by (and divides the weights by) around a sample
/// over a limit.
pub const LOWERING: f64 = 0.95;
/// How far along the arc on either side of such a sample a round lowers the limits, mm.
pub const LOWERED_SPAN_MM: f64 = 2.0;
/// How far outside a zone the joints may hold the speed down where they break a limit at
/// the process speed, mm: a zone's taught turn starts a few knots before its first
/// via-point (the spline and the cascade carry it out), and there the tool would run at
/// the process speed. Further along the technological path the process speed holds, and
/// what breaks a limit there is left for the report (a lower process speed passes).
pub const ZONE_TAIL_MM: f64 = 20.0;

/// The fastest safe plan and what it took.
#[derive(Clone, Debug)]
pub struct Shaped {
    pub plan: Plan,
    pub joints: JointPath,
    /// Plans made.
    pub plans: usize,
    /// Samples over a speed or acceleration limit in the plan kept (not counting the
    /// unreachable or out-of-range ones, which no speed changes).
    pub over_limits: usize,
}

/// The parameters of `params` with every zone at the technological frequency.
pub fn at_tech(params: &Params) -> Params {
    Params {
        reorient_freq_hz: Vec::new(),
        ..params.clone()
    }
}

/// The fastest safe plan of `via` on `robot`: its zones at the technological frequency of
/// `params`, the joints' limits holding its speed ([`self`]).
pub fn shaped(via: &ViaPoints, params: &Params, robot: &Robot) -> Result<Shaped, PlanError> {
    let p = at_tech(params);
    let first = planner::plan(via, &p)?;
    let jp = joint_path::solve(&first, robot);
    let over_first = over_limits(&first, &jp, robot);
    let Some(grid) = Derivatives::of(&first, &jp) else {
        return Ok(Shaped {
            over_limits: over_first.len(),
            plan: first,
            joints: jp,
            plans: 1,
        });
    };
    let mut scale = vec![1.0; grid.arc_mm.len()];
    let mut capped = grid.in_zone.clone();
    grid.mark(&mut capped, None, over_first.into_iter());
    let mut best: Option<Shaped> = None;
    let mut plans = 1;
    for _ in 0..=ROUNDS {
        let limits = grid.limits(robot, &scale, &capped);
        let plan = planner::plan_limited(via, &p, Some(&limits))?;
        plans += 1;
        let joints = joint_path::solve(&plan, robot);
        let over = over_limits(&plan, &joints, robot);
        if best.as_ref().is_none_or(|b| over.len() < b.over_limits) {
            best = Some(Shaped {
                plan,
                joints,
                plans,
                over_limits: over.len(),
            });
        }
        if over.is_empty() {
            break;
        }
        grid.mark(&mut capped, Some(&mut scale), over.into_iter());
    }
    let mut out = best.expect("at least one round");
    out.plans = plans;
    Ok(out)
}

/// The arcs of the samples of `plan` over a speed or acceleration limit (not unreachable
/// nor out of range), from its joint path `jp`.
fn over_limits(plan: &Plan, jp: &JointPath, robot: &Robot) -> Vec<f64> {
    (0..jp.q.len())
        .filter(|&k| jp.violation[k] && !out_of_reach(jp, robot, k))
        .map(|k| plan.samples()[k].arc_mm)
        .collect()
}

/// The joints' derivatives in arc on a grid of a plan's samples.
struct Derivatives {
    arc_mm: Vec<f64>,
    q1: Vec<[f64; 6]>,
    q2: Vec<[f64; 6]>,
    in_zone: Vec<bool>,
    /// Within [`ZONE_TAIL_MM`] of a point in a zone.
    near_zone: Vec<bool>,
}

impl Derivatives {
    /// The grid: the plan's samples at least [`MIN_SPACING_MM`] apart in arc (and its last);
    /// None where a sample is unreachable or there are fewer than three points.
    fn of(plan: &Plan, jp: &JointPath) -> Option<Self> {
        let samples = plan.samples();
        if jp.q.len() != samples.len() || jp.reachable.iter().any(|r| !r) {
            return None;
        }
        let mut keep = vec![0];
        for (k, s) in samples.iter().enumerate().skip(1) {
            if s.arc_mm - samples[*keep.last()?].arc_mm >= MIN_SPACING_MM {
                keep.push(k);
            }
        }
        let last = samples.len() - 1;
        if *keep.last()? != last {
            keep.pop();
            keep.push(last);
        }
        if keep.len() < 3 {
            return None;
        }
        let arc_mm: Vec<f64> = keep.iter().map(|&k| samples[k].arc_mm).collect();
        let q: Vec<[f64; 6]> = keep.iter().map(|&k| jp.q[k]).collect();
        let (q1, q2) = derivatives(&arc_mm, &q);
        let in_zone: Vec<bool> = keep.iter().map(|&k| samples[k].zone.is_some()).collect();
        let near_zone = near(&arc_mm, &in_zone, ZONE_TAIL_MM);
        Some(Self {
            arc_mm,
            q1,
            q2,
            in_zone,
            near_zone,
        })
    }

    /// The path limits of `robot` on the grid, each point's scaled by `scale`: its speed
    /// limit times it (where `capped`; none elsewhere), its terms over it (b over it, c over
    /// its square, as if the limits were that much lower).
    fn limits(&self, robot: &Robot, scale: &[f64], capped: &[bool]) -> PathLimits {
        let omega: [f64; 6] = std::array::from_fn(|a| robot.joints[a].max_speed_deg_s.to_radians());
        let alpha: [f64; 6] =
            std::array::from_fn(|a| robot.joints[a].max_accel_deg_s2.to_radians());
        let n = self.arc_mm.len();
        let mut out = PathLimits {
            arc_mm: self.arc_mm.clone(),
            speed_mm_s: vec![f64::INFINITY; n],
            terms_per_point: 6,
            terms: Vec::with_capacity(6 * n),
        };
        for i in 0..n {
            let s = scale[i];
            let mut v = f64::INFINITY;
            for a in 0..6 {
                let (d1, d2) = (self.q1[i][a], self.q2[i][a]);
                out.terms.push([d1 / alpha[a] / s, d2 / alpha[a] / (s * s)]);
                if d1 != 0.0 {
                    v = v.min(omega[a] / d1.abs());
                }
                if d2 != 0.0 {
                    v = v.min((alpha[a] / d2.abs()).sqrt());
                }
            }
            if capped[i] {
                let floor = planner::time_law::MIN_CORNER_SPEED_MM_S;
                out.speed_mm_s[i] = (SPEED_SHARE * s * v).max(floor);
            }
        }
        out
    }

    /// Around each arc in `at` (within [`LOWERED_SPAN_MM`]): the points near a zone are
    /// `capped`, and `scale`, if given, is lowered by [`LOWERING`] (once a round however many
    /// of the arcs are near a point).
    fn mark(&self, capped: &mut [bool], scale: Option<&mut [f64]>, at: impl Iterator<Item = f64>) {
        let mut hit = vec![false; capped.len()];
        for s in at {
            let first = self.arc_mm.partition_point(|a| *a < s - LOWERED_SPAN_MM);
            let last = self.arc_mm.partition_point(|a| *a <= s + LOWERED_SPAN_MM);
            for h in &mut hit[first..last] {
                *h = true;
            }
        }
        for (i, h) in hit.iter().enumerate() {
            if *h && self.near_zone[i] {
                capped[i] = true;
            }
        }
        if let Some(scale) = scale {
            for (s, h) in scale.iter_mut().zip(hit) {
                if h {
                    *s *= LOWERING;
                }
            }
        }
    }
}

/// Whether each point lies within `reach` of arc of a point that `flag` marks.
fn near(arc: &[f64], flag: &[bool], reach: f64) -> Vec<bool> {
    let n = arc.len();
    let mut out = vec![false; n];
    // The nearest flagged arc behind and ahead of each point.
    let mut last = f64::NEG_INFINITY;
    for i in 0..n {
        if flag[i] {
            last = arc[i];
        }
        out[i] = arc[i] - last <= reach;
    }
    let mut next = f64::INFINITY;
    for i in (0..n).rev() {
        if flag[i] {
            next = arc[i];
        }
        out[i] |= next - arc[i] <= reach;
    }
    out
}
