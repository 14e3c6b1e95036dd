//! Inverse kinematics at every sample of a plan, on one solution branch, with joint speeds
//! and accelerations against the robot's limits.
//!
//! The first sample takes, of the solutions inside every joint range, the one closest to the
//! robot's `home_deg` (`Walker::rank`); every later one stays on the same branch: one
//! closed-form solve a sample, in turns (unit vectors of the
//! angles, [`super::opw::Turn`]) with square roots only, each angle then the previous
//! sample's plus the small angle between their turns (a short series, no arc tangent, no
//! wrapping; cheaper than the five arc tangents, two arc cosines and two sines and cosines a
//! sample it replaces: `benches/joints.rs`). Samples are solved [`LANES`] at a time, lane by lane
//! ([`super::lanes`]), while they stay on the branch: the same operations as one at a time,
//! so the same bits, and faster (`benches/HISTORY.md`). Should that branch jump (more
//! than [`BRANCH_JUMP_RAD`] on an axis, at a singularity) or fail, all eight solutions are
//! tried and the closest kept. Every axis is unwrapped by 2 pi towards the previous sample, so
//! axes 4 and 6 turn on rather than jump. Unreachable samples keep the previous joints and are
//! counted; samples with |sin t5| below sin([`WRIST_SINGULAR_DEG`]) are reported as wrist
//! singular. Speeds and accelerations are finite differences at Ts.

use crate::planner::halves::{Filling, Slots, on_threads};
use std::f64::consts::TAU;

use super::Robot;
use super::lanes::LANES;
use super::opw::Tracked;
use crate::frames::{Pose, pose};
use crate::planner::Plan;

/// A step larger than this on one axis between two samples counts as a branch jump, rad.
pub const BRANCH_JUMP_RAD: f64 = 0.5;
/// A limit broken with axis 5 closer than this to 0 degrees is blamed on the wrist
/// singularity: the placement, not the timing, must change.
pub const NEAR_SINGULAR_DEG: f64 = 10.0;
/// Axis 5 closer than this to 0 (or 180) degrees is a wrist singularity.
pub const WRIST_SINGULAR_DEG: f64 = 2.0;

/// Figures of the joint path, for the table, the JSON and the window.
#[derive(Clone, Debug, PartialEq, serde::Serialize, Default)]
pub struct JointMetrics {
    /// Largest |q dot| / limit over all axes and samples.
    pub max_joint_speed_ratio: f64,
    pub max_joint_speed_ratio_per_axis: [f64; 6],
    /// Largest |q ddot| / limit over all axes and samples.
    pub max_joint_accel_ratio: f64,
    /// Largest |q dddot| / limit over all axes and samples, the jerk taken as the third
    /// difference (q[i+1] - 3 q[i] + 3 q[i-1] - q[i-2]) / Ts^3 (the change of the
    /// acceleration's central second difference over one period), where the four samples
    /// are reachable: the same differencing as the tool's `max_jerk_m_s3`.
    pub max_joint_jerk_ratio: f64,
    pub max_joint_jerk_ratio_per_axis: [f64; 6],
    /// Samples where some axis exceeds its speed, acceleration or position limit.
    pub joint_limit_violations: usize,
    pub unreachable_samples: usize,
    pub first_unreachable_sample: Option<usize>,
    pub wrist_singular_samples: usize,
    /// Axis (1-based) and sample of the largest speed ratio.
    pub worst_axis: usize,
    pub worst_sample: usize,
    /// Branch changes forced by a jump or a failure of the current branch.
    pub branch_changes: usize,
    /// First sample over a limit, and the axis (1-based; 0 if unreachable there).
    pub first_violation: Option<(usize, usize)>,
    /// Each axis that leaves its range: how far, and over which samples. A range is a
    /// placement's matter, not the timing's: reported apart from speeds and accelerations.
    pub range_breaches: Vec<RangeBreach>,
    /// The least cycle time along the plan's geometry within the robot's and the tool's
    /// limits, s ([`super::bound`]), and the plan's time over it; None where not computed
    /// (the zone search's plans) or where a sample is out of reach.
    pub time_optimal_bound_s: Option<f64>,
    pub time_optimal_ratio: Option<f64>,
    /// Each zone's time over the bound's across it, s (empty where not computed).
    pub zone_time_over_bound_s: Vec<f64>,
}

/// An axis outside its range over some samples.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, Default)]
pub struct RangeBreach {
    /// 1-based.
    pub axis: usize,
    /// The value farthest outside the range, degrees, and the range.
    pub worst_deg: f64,
    pub min_deg: f64,
    pub max_deg: f64,
    /// The first and last sample outside it, and how many are.
    pub first_sample: usize,
    pub last_sample: usize,
    pub samples: usize,
}

/// The axes outside their ranges among the samples `violation` marks (reachable ones).
fn range_breaches(
    q: &[[f64; 6]],
    violation: &[bool],
    reachable: &[bool],
    limits: &[super::JointLimits],
) -> Vec<RangeBreach> {
    let mut out: [Option<RangeBreach>; 6] = [None; 6];
    for (i, x) in q.iter().enumerate() {
        if !violation[i] || !reachable[i] {
            continue;
        }
        for (a, l) in limits.iter().enumerate() {
            let d = x[a].to_degrees();
            let excess = (l.min_deg - d).max(d - l.max_deg);
            if excess <= 0.0 {
                continue;
            }
            let b = out[a].get_or_insert(RangeBreach {
                axis: a + 1,
                worst_deg: d,
                min_deg: l.min_deg,
                max_deg: l.max_deg,
                first_sample: i,
                last_sample: i,
                samples: 0,
            });
            let worst = (l.min_deg - b.worst_deg).max(b.worst_deg - l.max_deg);
            if excess > worst {
                b.worst_deg = d;
            }
            b.last_sample = i;
            b.samples += 1;
        }
    }
    out.into_iter().flatten().collect()
}

/// Joint values (rad), speeds (rad/s) and accelerations (rad/s^2) at every sample.
#[derive(Clone, Debug)]
pub struct JointPath {
    pub q: Vec<[f64; 6]>,
    pub speed: Vec<[f64; 6]>,
    pub accel: Vec<[f64; 6]>,
    /// Largest speed ratio over the axes at each sample.
    pub speed_ratio: Vec<f64>,
    /// Whether a sample breaks a limit, or has no solution.
    pub violation: Vec<bool>,
    pub reachable: Vec<bool>,
    /// Speed limits, rad/s.
    pub limits_rad_s: [f64; 6],
    pub metrics: JointMetrics,
    /// The fastest admissible tool speed along the path ([`super::bound`]): at the plan's
    /// time of each point, s, the speed, mm/s. Empty where not computed.
    pub bound_speed: Vec<(f64, f64)>,
}

/// `q` shifted by whole turns to within half a turn of `prev`, axis by axis. Steps between
/// samples are small, so a loop beats `round` (a libm call on baseline x86-64) here.
fn unwrap_towards(q: [f64; 6], prev: [f64; 6]) -> [f64; 6] {
    std::array::from_fn(|i| {
        let mut v = q[i];
        if (prev[i] - v).abs() > 64.0 * TAU {
            return v + TAU * ((prev[i] - v) / TAU).round();
        }
        while v - prev[i] > std::f64::consts::PI {
            v -= TAU;
        }
        while prev[i] - v > std::f64::consts::PI {
            v += TAU;
        }
        v
    })
}

/// The largest step of an axis from `b` to `a`, rad.
fn distance(a: [f64; 6], b: [f64; 6]) -> f64 {
    (0..6).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max)
}

/// The squared length of the step from `b` to `a` over all axes, rad^2.
fn distance_sq(a: [f64; 6], b: [f64; 6]) -> f64 {
    (0..6).map(|i| (a[i] - b[i]).powi(2)).sum()
}

/// Plans with more samples than this solve their two halves on two threads (`rayon::join`,
/// whose pool keeps its threads: starting a thread costs about as much as a short part's
/// joint path; `docs/performance.md`).
pub const PARALLEL_MIN_SAMPLES: usize = 4000;

/// What a walk along samples found besides the joints.
#[derive(Debug, Default)]
struct Tally {
    reachable: Vec<bool>,
    wrist_singular: usize,
    unreachable: usize,
    first_unreachable: Option<usize>,
    branch_changes: usize,
}

impl Tally {
    /// Every sample reachable on one branch, away from the wrist singularity.
    fn clean(&self) -> bool {
        self.branch_changes == 0 && self.wrist_singular == 0 && self.unreachable == 0
    }
}

/// The joints of each sample, and what the walk found.
struct Walk {
    q: Vec<[f64; 6]>,
    tally: Tally,
}

/// The per-sample solve, in order, from `prev` on `branch` (None: closest to `home`).
fn walk(
    samples: &[crate::planner::Sample],
    robot: &Robot,
    home: [f64; 6],
    prev: Option<[f64; 6]>,
    branch: usize,
) -> Walk {
    let mut q = Filling::new(samples.len());
    let tally = on_threads(q.runs(&[]), |mut slots| {
        walk_into(&mut slots, samples, robot, home, prev, branch)
    })
    .pop()
    .unwrap_or_default();
    let q = q.finish("the joint path");
    Walk { q, tally }
}

/// [`walk`], each sample's joints written into its slot of `q` (as long as `samples`):
/// the halves of a parallel walk write into one vector.
fn walk_into(
    q: &mut Slots<'_, [f64; 6]>,
    samples: &[crate::planner::Sample],
    robot: &Robot,
    home: [f64; 6],
    prev: Option<[f64; 6]>,
    branch: usize,
) -> Tally {
    assert_eq!(q.len(), samples.len());
    let mut walker = Walker::new(robot, home, prev, branch, q);
    let mut i = 0;
    while i < samples.len() {
        // LANES samples at once while they stay on the branch; the sample where that ends
        // is then solved on its own, as every sample would be one at a time.
        if let Some(block) = samples.get(i..i + LANES) {
            let taken = walker.lanes(block.try_into().expect("LANES samples"));
            i += taken;
            if taken == LANES {
                continue;
            }
        }
        walker.one(&samples[i], i);
        i += 1;
    }
    walker.w
}

/// The state of a [`walk`] between samples.
struct Walker<'a, 'b> {
    k: &'a super::Opw,
    frames: Frames,
    home: [f64; 6],
    sin_singular: f64,
    /// Each axis's range, rad.
    range: [(f64, f64); 6],
    /// The last solution, if any sample was reachable.
    prev: Option<[f64; 6]>,
    tracked: Option<Tracked>,
    branch: usize,
    /// Each sample's joints.
    q: &'a mut Slots<'b, [f64; 6]>,
    w: Tally,
}

impl<'a, 'b> Walker<'a, 'b> {
    /// Before the first of `q.len()` samples, from `prev` on `branch`; solutions go into
    /// `q`, in order.
    fn new(
        robot: &'a Robot,
        home: [f64; 6],
        prev: Option<[f64; 6]>,
        branch: usize,
        q: &'a mut Slots<'b, [f64; 6]>,
    ) -> Self {
        let n = q.len();
        Self {
            k: &robot.kinematics,
            frames: Frames::of(robot),
            home,
            sin_singular: WRIST_SINGULAR_DEG.to_radians().sin(),
            range: std::array::from_fn(|a| {
                let l = &robot.joints[a];
                (l.min_deg.to_radians(), l.max_deg.to_radians())
            }),
            prev,
            // The previous sample's solution on `branch`, continued sample to sample.
            tracked: prev.map(|p| robot.kinematics.track(p)),
            branch,
            q,
            w: Tally {
                reachable: Vec::with_capacity(n),
                ..Tally::default()
            },
        }
    }

    /// The next sample's joints `x`.
    fn push(&mut self, x: [f64; 6], reachable: bool) {
        self.q.push(x);
        self.w.reachable.push(reachable);
    }

    /// How many of `block`'s samples in a row continue the tracked solution on the branch
    /// without a jump, solved together and taken.
    fn lanes(&mut self, block: &[crate::planner::Sample; LANES]) -> usize {
        let Some(tracked) = self.tracked else {
            return 0;
        };
        let flanges = block.each_ref().map(|s| self.frames.flange(s));
        let (k, branch) = (self.k, self.branch);
        let mut taken = 0;
        k.inverse_near_lanes(&flanges, branch, &tracked, |tr| {
            let x = k.joints(tr);
            let on = distance(x, self.prev.unwrap_or(self.home)) < BRANCH_JUMP_RAD;
            if on {
                self.take(x, tr.wrist_sin(), *tr);
                taken += 1;
            }
            on
        });
        taken
    }

    /// Sample `i`: on the branch if it continues without a jump, else the nearest of all
    /// eight solutions, else unreachable.
    fn one(&mut self, s: &crate::planner::Sample, i: usize) {
        let k = self.k;
        let flange = self.frames.flange(s);
        let reference = self.prev.unwrap_or(self.home);
        let on_branch = self
            .tracked
            .and_then(|tr| k.inverse_near(&flange, self.branch, &tr))
            .filter(|tr| distance(k.joints(tr), reference) < BRANCH_JUMP_RAD);
        if let Some(tr) = on_branch {
            return self.take(k.joints(&tr), tr.wrist_sin(), tr);
        }
        let hint = k.model_t4(reference);
        let best = (0..8)
            .filter_map(|b| {
                k.inverse_branch(&flange, b, hint)
                    .map(|x| (b, unwrap_towards(x, reference)))
            })
            .min_by(|a, b| {
                let (ra, rb) = (self.rank(a.1, reference), self.rank(b.1, reference));
                ra.0.cmp(&rb.0)
                    .then(ra.1.total_cmp(&rb.1))
                    .then(ra.2.total_cmp(&rb.2))
            });
        match best {
            Some((b, x)) => {
                if self.prev.is_some() && b != self.branch {
                    self.w.branch_changes += 1;
                }
                self.branch = b;
                self.take(x, k.model_t5(x).sin().abs(), k.track(x));
            }
            None => {
                self.w.unreachable += 1;
                self.w.first_unreachable.get_or_insert(i);
                self.push(reference, false);
            }
        }
    }

    /// How a solution `x` of a sample ranks against the others (lower first), from the
    /// previous sample's joints or, at the first sample, from home (`reference`):
    /// - at the first sample, a solution inside every joint range before any outside one;
    /// - then the smallest largest step of an axis;
    /// - then the smallest step over all axes. The largest step alone ties where solutions
    ///   share the axis that moves most: on a seeded seal part the elbow above and below
    ///   both had axis 6 at -109.8 deg, and the first sample took the elbow below, axis 2
    ///   at 122 deg against its 60, whenever a plan changed by a sample.
    fn rank(&self, x: [f64; 6], reference: [f64; 6]) -> (bool, f64, f64) {
        let outside = self.prev.is_none()
            && x.iter()
                .zip(&self.range)
                .any(|(v, (lo, hi))| v < lo || v > hi);
        (outside, distance(x, reference), distance_sq(x, reference))
    }

    /// Joints `x` as the next sample's, with |sin t5| `wrist_sin`, continued as `tracked`.
    fn take(&mut self, x: [f64; 6], wrist_sin: f64, tracked: Tracked) {
        if wrist_sin < self.sin_singular {
            self.w.wrist_singular += 1;
        }
        self.push(x, true);
        self.prev = Some(x);
        self.tracked = Some(tracked);
    }
}

/// The part's frame in the base ([uframe]) and the tool's inverse: what turns a sample's
/// tool pose into the flange pose the inverse kinematics solves.
struct Frames {
    base_from_part: Pose,
    tool_inv: Pose,
}

impl Frames {
    fn of(robot: &Robot) -> Self {
        Self {
            base_from_part: robot.base_from_part(),
            tool_inv: pose::from_pos(&robot.tool).inverse(),
        }
    }

    /// The flange pose in the base frame of `s`'s tool pose in the part's frame.
    fn flange(&self, s: &crate::planner::Sample) -> Pose {
        self.base_from_part * pose::from_quat(s.pos_mm, s.quat) * self.tool_inv
    }
}

/// The branch of a solution: the one of the eight that reproduces it.
fn branch_of(robot: &Robot, samples: &[crate::planner::Sample], q0: [f64; 6]) -> Option<usize> {
    let k = &robot.kinematics;
    let flange = Frames::of(robot).flange(&samples[0]);
    (0..8).find(|b| {
        k.inverse_branch(&flange, *b, k.model_t4(q0))
            .is_some_and(|x| distance(unwrap_towards(x, q0), q0) < 1e-9)
    })
}

/// Both halves at once: exact whenever the path stays on one branch, away from the wrist
/// singularity and reachable (each half then solves the same closed-form branch as the
/// sequential walk; the second half is shifted by whole turns onto the first). Otherwise
/// `None`, and the caller walks sequentially.
fn walk_parallel(
    samples: &[crate::planner::Sample],
    robot: &Robot,
    home: [f64; 6],
) -> Option<Walk> {
    let first = walk(&samples[..1], robot, home, None, 0);
    let q0 = *first.q.first().filter(|_| first.tally.reachable[0])?;
    let b0 = branch_of(robot, samples, q0)?;
    let (n, mid) = (samples.len(), samples.len() / 2);
    let k = &robot.kinematics;
    let flange_mid = Frames::of(robot).flange(&samples[mid]);
    let q_mid = k.inverse_branch(&flange_mid, b0, k.model_t4(q0))?;
    // Both halves write into the whole path's vector: nothing is copied after.
    let mut filling = Filling::new(n);
    let mut runs = filling.runs(&[1, mid]);
    let (Some(mut tail), Some(mut head), Some(mut start)) = (runs.pop(), runs.pop(), runs.pop())
    else {
        return None;
    };
    start.push(q0);
    let (a, b) = rayon::join(
        || walk_into(&mut head, &samples[1..mid], robot, home, Some(q0), b0),
        || walk_into(&mut tail, &samples[mid..], robot, home, Some(q_mid), b0),
    );
    drop((start, head, tail, runs));
    let mut q = filling.finish("the joint path's halves");
    if !(a.clean() && b.clean()) || first.tally.wrist_singular > 0 {
        return None;
    }
    let last_a = q[mid - 1];
    let shift: [f64; 6] = std::array::from_fn(|i| unwrap_towards(q[mid], last_a)[i] - q[mid][i]);
    let shifted = |q: &[f64; 6]| -> [f64; 6] { std::array::from_fn(|i| q[i] + shift[i]) };
    if distance(shifted(&q[mid]), last_a) >= BRANCH_JUMP_RAD {
        return None;
    }
    if shift != [0.0; 6] {
        for x in &mut q[mid..] {
            *x = shifted(x);
        }
    }
    Some(Walk {
        q,
        tally: Tally {
            reachable: vec![true; n],
            ..Tally::default()
        },
    })
}

/// Maximal runs `(first, last)` of consecutive indices below `n` where `flag` holds.
pub fn runs(n: usize, flag: impl Fn(usize) -> bool) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut k = 0;
    while k < n {
        if !flag(k) {
            k += 1;
            continue;
        }
        let first = k;
        while k + 1 < n && flag(k + 1) {
            k += 1;
        }
        out.push((first, k));
        k += 1;
    }
    out
}

impl JointPath {
    /// The first limit sample `i` breaks, in words ("axis 5 speed 130 % of 190 deg/s"), or
    /// None when it breaks none (or is unreachable).
    pub fn broken_limit(&self, robot: &Robot, i: usize) -> Option<String> {
        if !self.reachable[i] {
            return None;
        }
        for (a, l) in robot.joints.iter().enumerate() {
            let deg = self.q[i][a].to_degrees();
            if deg < l.min_deg || deg > l.max_deg {
                return Some(format!(
                    "axis {} at {deg:.1} deg, outside its range {}..{} deg",
                    a + 1,
                    l.min_deg,
                    l.max_deg
                ));
            }
            for (value, limit, what, unit) in [
                (self.speed[i][a], l.max_speed_deg_s, "speed", "deg/s"),
                (
                    self.accel[i][a],
                    l.max_accel_deg_s2,
                    "acceleration",
                    "deg/s^2",
                ),
            ] {
                let v = value.abs().to_degrees();
                if v > limit {
                    let pct = 100.0 * v / limit;
                    let t5 = robot.kinematics.model_t5(self.q[i]).to_degrees();
                    let hint = if t5.abs() < NEAR_SINGULAR_DEG {
                        format!(
                            " near the wrist singularity (axis 5 {t5:.1} deg from it): \
                             no speed fixes that, the part must move (--place auto)"
                        )
                    } else {
                        String::new()
                    };
                    return Some(format!(
                        "axis {} {what} {pct:.0} % of {limit} {unit}{hint}",
                        a + 1
                    ));
                }
            }
        }
        None
    }
}

/// The joint path of `plan` on `robot`.
pub fn solve(plan: &Plan, robot: &Robot) -> JointPath {
    solve_samples(plan.samples(), plan.params().ts_s, robot)
}

/// [`solve`], with the plan's time-optimal bound ([`super::bound`]) in its metrics and the
/// fastest admissible speed along the path: what the table, the JSON and the window show.
pub fn solve_bounded(plan: &Plan, robot: &Robot) -> JointPath {
    with_bound(plan, solve(plan, robot), robot)
}

/// `jp`, the joint path of `plan`, with the plan's time-optimal bound as
/// [`solve_bounded`] gives it.
pub fn with_bound(plan: &Plan, mut jp: JointPath, robot: &Robot) -> JointPath {
    if let Some(b) = super::bound::time_optimal(plan, &jp, robot) {
        jp.metrics.time_optimal_bound_s = Some(b.time_optimal_bound_s);
        jp.metrics.time_optimal_ratio = Some(b.time_optimal_ratio);
        jp.metrics.zone_time_over_bound_s = b.zone_time_over_bound_s;
        jp.bound_speed = b.speed_at;
    }
    jp
}

/// The joint path of `samples`, `ts` s apart, on `robot`.
pub fn solve_samples(samples: &[crate::planner::Sample], ts: f64, robot: &Robot) -> JointPath {
    let n = samples.len();
    let home = robot.home_deg.map(f64::to_radians);
    let w = (n >= PARALLEL_MIN_SAMPLES)
        .then(|| walk_parallel(samples, robot, home))
        .flatten()
        .unwrap_or_else(|| walk(samples, robot, home, None, 0));
    let t = w.tally;
    let metrics = JointMetrics {
        wrist_singular_samples: t.wrist_singular,
        unreachable_samples: t.unreachable,
        first_unreachable_sample: t.first_unreachable,
        branch_changes: t.branch_changes,
        ..JointMetrics::default()
    };
    against_limits(w.q, t.reachable, &robot.joints, ts, metrics)
}

/// The joint path of joint values `q` (`reachable` where solved), `ts` s apart, against
/// `limits`: speeds and accelerations by finite differences, their ratios to the limits,
/// the samples over one, and the figures added to `metrics`.
fn against_limits(
    q: Vec<[f64; 6]>,
    reachable: Vec<bool>,
    limits: &[super::JointLimits],
    ts: f64,
    mut metrics: JointMetrics,
) -> JointPath {
    let scale = Scale::of(limits, ts);
    let c = columns(&q, &reachable, &scale);
    metrics.max_joint_speed_ratio_per_axis = c.top_speed;
    metrics.max_joint_accel_ratio = c.top_accel.into_iter().fold(0.0, f64::max);
    metrics.max_joint_jerk_ratio_per_axis = c.top_jerk;
    metrics.max_joint_jerk_ratio = c.top_jerk.into_iter().fold(0.0, f64::max);
    // The first sample over a limit, with its first axis over (0 where unreachable).
    metrics.first_violation = c.violation.iter().position(|v| *v).map(|i| {
        let over = scale.over(&scale.speed(&c.speed[i]), &scale.accel(&c.accel[i]), &q[i]);
        let axis = over.iter().position(|o| *o).map_or(0, |a| a + 1);
        (i, if reachable[i] { axis } else { 0 })
    });
    // The largest speed ratio, at its first sample and that sample's first axis.
    let top = c.top_speed.into_iter().fold(0.0, f64::max);
    if top > 0.0
        && let Some(i) = c.speed_ratio.iter().position(|r| *r == top)
    {
        metrics.max_joint_speed_ratio = top;
        metrics.worst_sample = i;
        metrics.worst_axis = 1 + scale
            .speed(&c.speed[i])
            .iter()
            .position(|r| *r == top)
            .unwrap_or(0);
    }
    metrics.joint_limit_violations = c.violation.iter().filter(|v| **v).count();
    metrics.range_breaches = range_breaches(&q, &c.violation, &reachable, limits);
    JointPath {
        q,
        speed: c.speed,
        accel: c.accel,
        speed_ratio: c.speed_ratio,
        violation: c.violation,
        reachable,
        limits_rad_s: std::array::from_fn(|a| limits[a].max_speed_deg_s.to_radians()),
        metrics,
        bound_speed: Vec::new(),
    }
}

/// The axes' limits as the per-sample pass reads them: reciprocals of the speed and
/// acceleration limits (rad/s, rad/s^2), the ranges (rad), and 1 / ts, 1 / ts^2.
struct Scale {
    inv_speed: [f64; 6],
    inv_accel: [f64; 6],
    inv_jerk: [f64; 6],
    range: [(f64, f64); 6],
    inv_ts: f64,
    inv_ts2: f64,
    inv_ts3: f64,
}

impl Scale {
    fn of(limits: &[super::JointLimits], ts: f64) -> Self {
        Self {
            inv_speed: std::array::from_fn(|a| 1.0 / limits[a].max_speed_deg_s.to_radians()),
            inv_accel: std::array::from_fn(|a| 1.0 / limits[a].max_accel_deg_s2.to_radians()),
            inv_jerk: std::array::from_fn(|a| 1.0 / limits[a].max_jerk_deg_s3.to_radians()),
            range: std::array::from_fn(|a| {
                (
                    limits[a].min_deg.to_radians(),
                    limits[a].max_deg.to_radians(),
                )
            }),
            inv_ts: 1.0 / ts,
            inv_ts2: 1.0 / (ts * ts),
            inv_ts3: 1.0 / (ts * ts * ts),
        }
    }

    /// |q dot| / limit, axis by axis.
    fn speed(&self, v: &[f64; 6]) -> [f64; 6] {
        std::array::from_fn(|a| v[a].abs() * self.inv_speed[a])
    }

    /// |q ddot| / limit, axis by axis.
    fn accel(&self, v: &[f64; 6]) -> [f64; 6] {
        std::array::from_fn(|a| v[a].abs() * self.inv_accel[a])
    }

    /// Each axis over its speed or acceleration limit or outside its range (`|` rather
    /// than `||`: no branch, which the per-sample pass would mispredict).
    fn over(&self, r: &[f64; 6], ra: &[f64; 6], x: &[f64; 6]) -> [bool; 6] {
        std::array::from_fn(|a| {
            (r[a] > 1.0) | (ra[a] > 1.0) | (x[a] < self.range[a].0) | (x[a] > self.range[a].1)
        })
    }
}

/// The per-sample figures of a joint path and the largest ratios axis by axis.
struct Columns {
    speed: Vec<[f64; 6]>,
    accel: Vec<[f64; 6]>,
    speed_ratio: Vec<f64>,
    violation: Vec<bool>,
    top_speed: [f64; 6],
    top_accel: [f64; 6],
    top_jerk: [f64; 6],
}

/// One pass writing every output at its index, so the samples are read once while in
/// cache; the maxima are kept axis by axis and their samples found afterwards. The
/// columns are filled in place, not zeroed first (zeroing was measurable: the bench log). No sample's figures depend on another's, so long paths
/// fill their two halves at once.
fn columns(q: &[[f64; 6]], reachable: &[bool], scale: &Scale) -> Columns {
    let n = q.len();
    let cut = [crate::planner::halves::middle(n, PARALLEL_MIN_SAMPLES)];
    let mut speed = Filling::new(n);
    let mut accel = Filling::new(n);
    let mut speed_ratio = Filling::new(n);
    let mut violation = Filling::new(n);
    let runs: Vec<_> = speed
        .runs(&cut)
        .into_iter()
        .zip(accel.runs(&cut))
        .zip(speed_ratio.runs(&cut))
        .zip(violation.runs(&cut))
        .map(|(((s, a), r), v)| (s, a, r, v))
        .collect();
    let tops = on_threads(runs, |(mut s, mut a, mut r, mut v)| {
        let (mut top_speed, mut top_accel, mut top_jerk) = ([0.0f64; 6], [0.0f64; 6], [0.0f64; 6]);
        for i in s.first()..s.first() + s.len() {
            let qd: [f64; 6] = match i {
                0 => [0.0; 6],
                _ => std::array::from_fn(|x| (q[i][x] - q[i - 1][x]) * scale.inv_ts),
            };
            let qdd: [f64; 6] = match i {
                _ if i == 0 || i + 1 == n => [0.0; 6],
                _ => std::array::from_fn(|x| {
                    (q[i + 1][x] - 2.0 * q[i][x] + q[i - 1][x]) * scale.inv_ts2
                }),
            };
            let (rs, ra) = (scale.speed(&qd), scale.accel(&qdd));
            s.push(qd);
            a.push(qdd);
            r.push(rs.into_iter().fold(0.0, f64::max));
            let over = scale
                .over(&rs, &ra, &q[i])
                .into_iter()
                .fold(false, |a, b| a | b);
            v.push(!reachable[i] | over);
            top_speed = std::array::from_fn(|x| top_speed[x].max(rs[x]));
            top_accel = std::array::from_fn(|x| top_accel[x].max(ra[x]));
            if i >= 2
                && i + 1 < n
                && reachable[i + 1] & reachable[i] & reachable[i - 1] & reachable[i - 2]
            {
                top_jerk = std::array::from_fn(|x| {
                    let d3 = q[i + 1][x] - 3.0 * q[i][x] + 3.0 * q[i - 1][x] - q[i - 2][x];
                    top_jerk[x].max(d3.abs() * scale.inv_ts3 * scale.inv_jerk[x])
                });
            }
        }
        (top_speed, top_accel, top_jerk)
    });
    // The larger of the halves' maxima: the maxima of the whole, whatever the order.
    let larger = |m: [f64; 6], t: [f64; 6]| -> [f64; 6] { std::array::from_fn(|x| m[x].max(t[x])) };
    let (top_speed, top_accel, top_jerk) = tops
        .into_iter()
        .fold(([0.0; 6], [0.0; 6], [0.0; 6]), |(s, a, j), (ts, ta, tj)| {
            (larger(s, ts), larger(a, ta), larger(j, tj))
        });
    Columns {
        top_speed,
        top_accel,
        top_jerk,
        speed: speed.finish("joint speeds"),
        accel: accel.finish("joint accelerations"),
        speed_ratio: speed_ratio.finish("joint speed ratios"),
        violation: violation.finish("joint violations"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The single loop [`against_limits`] replaced: differences, ratios and maxima sample by
    /// sample and axis by axis.
    fn against_limits_by_sample(
        q: &[[f64; 6]],
        reachable: &[bool],
        limits: &[super::super::JointLimits],
        ts: f64,
    ) -> (Vec<f64>, Vec<bool>, JointMetrics) {
        let n = q.len();
        let mut m = JointMetrics::default();
        let (mut speed_ratio, mut violation) = (Vec::new(), Vec::new());
        for i in 0..n {
            let mut over = !reachable[i];
            let mut ratio: f64 = 0.0;
            for (a, l) in limits.iter().enumerate() {
                let v = if i == 0 {
                    0.0
                } else {
                    (q[i][a] - q[i - 1][a]) * (1.0 / ts)
                };
                let acc = if i == 0 || i + 1 == n {
                    0.0
                } else {
                    (q[i + 1][a] - 2.0 * q[i][a] + q[i - 1][a]) * (1.0 / (ts * ts))
                };
                let r = v.abs() * (1.0 / l.max_speed_deg_s.to_radians());
                let ra = acc.abs() * (1.0 / l.max_accel_deg_s2.to_radians());
                let x = q[i][a];
                let axis_over =
                    r > 1.0 || ra > 1.0 || x < l.min_deg.to_radians() || x > l.max_deg.to_radians();
                if (axis_over || !reachable[i]) && m.first_violation.is_none() {
                    m.first_violation = Some((i, if reachable[i] { a + 1 } else { 0 }));
                }
                over |= axis_over;
                m.max_joint_speed_ratio_per_axis[a] = m.max_joint_speed_ratio_per_axis[a].max(r);
                if r > m.max_joint_speed_ratio {
                    (m.max_joint_speed_ratio, m.worst_axis, m.worst_sample) = (r, a + 1, i);
                }
                m.max_joint_accel_ratio = m.max_joint_accel_ratio.max(ra);
                if i >= 2 && i + 1 < n && (i - 2..=i + 1).all(|k| reachable[k]) {
                    let jerk = q[i + 1][a] - 3.0 * q[i][a] + 3.0 * q[i - 1][a] - q[i - 2][a];
                    let rj = jerk.abs()
                        * (1.0 / (ts * ts * ts))
                        * (1.0 / l.max_jerk_deg_s3.to_radians());
                    m.max_joint_jerk_ratio_per_axis[a] = m.max_joint_jerk_ratio_per_axis[a].max(rj);
                    m.max_joint_jerk_ratio = m.max_joint_jerk_ratio.max(rj);
                }
                ratio = ratio.max(r);
            }
            speed_ratio.push(ratio);
            violation.push(over);
        }
        m.joint_limit_violations = violation.iter().filter(|v| **v).count();
        // Each axis outside its range among the reachable samples, axis by axis.
        for (a, l) in limits.iter().enumerate() {
            let out: Vec<usize> = (0..n)
                .filter(|&i| {
                    let d = q[i][a].to_degrees();
                    reachable[i] && (d < l.min_deg || d > l.max_deg)
                })
                .collect();
            let Some((&first, &last)) = out.first().zip(out.last()) else {
                continue;
            };
            let excess = |i: &&usize| {
                let d = q[**i][a].to_degrees();
                (l.min_deg - d).max(d - l.max_deg)
            };
            let worst = *out
                .iter()
                .max_by(|x, y| excess(x).total_cmp(&excess(y)))
                .unwrap();
            m.range_breaches.push(RangeBreach {
                axis: a + 1,
                worst_deg: q[worst][a].to_degrees(),
                min_deg: l.min_deg,
                max_deg: l.max_deg,
                first_sample: first,
                last_sample: last,
                samples: out.len(),
            });
        }
        (speed_ratio, violation, m)
    }

    #[test]
    fn the_limit_passes_find_what_the_sample_by_sample_loop_found() {
        let robot = crate::io::robot_file::nj130().unwrap();
        let ts = 0.002;
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::StdRng::seed_from_u64(7);
        let mut r = || rng.random_range(0.0..1.0);
        for trial in 0..43 {
            // Short paths, and long ones that fill their halves on two threads.
            let n = match trial {
                40 => PARALLEL_MIN_SAMPLES,
                41 => PARALLEL_MIN_SAMPLES + 1,
                42 => 3 * PARALLEL_MIN_SAMPLES + 7,
                _ => 2 + trial * 7,
            };
            // Smooth motion, with jumps (speed), kinks (acceleration), stretches out of
            // range and unreachable samples, more of them in later trials.
            let jumpy = trial as f64 / 40.0;
            let mut q = vec![robot.home_deg.map(f64::to_radians)];
            for _ in 1..n {
                let p = q[q.len() - 1];
                q.push(std::array::from_fn(|a| {
                    let step = if r() < 0.05 * jumpy {
                        0.2 * (r() - 0.5)
                    } else {
                        1e-8 * (r() - 0.5)
                    };
                    if r() < 0.01 * jumpy {
                        4.0 * (r() - 0.5)
                    } else {
                        p[a] + step + 0.0002 * a as f64
                    }
                }));
            }
            let reachable: Vec<bool> = (0..n).map(|_| r() > 0.02 * jumpy).collect();
            let path = against_limits(
                q.clone(),
                reachable.clone(),
                &robot.joints,
                ts,
                JointMetrics::default(),
            );
            let (ratio, violation, m) = against_limits_by_sample(&q, &reachable, &robot.joints, ts);
            assert_eq!(path.violation, violation, "trial {trial}");
            assert_eq!(path.speed_ratio, ratio, "trial {trial}");
            assert_eq!(path.metrics, m, "trial {trial}");
        }
    }

    #[test]
    fn the_walk_in_lanes_is_the_walk_sample_by_sample_bit_for_bit() {
        use rand::{RngExt, SeedableRng};
        let robot = crate::io::robot_file::nj130().unwrap();
        let (k, home) = (&robot.kinematics, robot.home_deg.map(f64::to_radians));
        let part_from_base = robot.base_from_part().inverse();
        let tool = pose::from_pos(&robot.tool);
        let sample = |q: [f64; 6], far: f64| {
            let mut p = part_from_base * k.forward(q) * tool;
            p.translation.vector *= far;
            let quat = nalgebra::UnitQuaternion::from_rotation_matrix(&p.rotation);
            crate::planner::Sample {
                pos_mm: p.translation.vector.into(),
                quat: [quat.w, quat.i, quat.j, quat.k],
                ..Default::default()
            }
        };
        let mut rng = rand::rngs::StdRng::seed_from_u64(11);
        let mut seen = (0, 0, 0);
        for trial in 0..12 {
            // A joint path from home that sweeps axis 5 through 0 (the wrist singularity),
            // with jumps (a new branch) and stretches out of reach.
            let rate: [f64; 6] = std::array::from_fn(|_| rng.random_range(-0.01..0.01));
            let mut q = home;
            q[4] = rng.random_range(0.05..0.3);
            let samples: Vec<_> = (0..400)
                .map(|i| {
                    for a in 0..6 {
                        q[a] += rate[a];
                    }
                    q[4] -= 0.002;
                    if rng.random_range(0.0..1.0) < 0.01 {
                        q[0] += rng.random_range(-2.0..2.0);
                    }
                    let far = if (150..170).contains(&(i + 7 * trial)) {
                        3.0
                    } else {
                        1.0
                    };
                    sample(q, far)
                })
                .collect();
            let lanes = walk(&samples, &robot, home, None, 0);
            let mut q = Filling::new(samples.len());
            let mut runs = q.runs(&[]);
            let mut walker = Walker::new(&robot, home, None, 0, &mut runs[0]);
            for (i, s) in samples.iter().enumerate() {
                walker.one(s, i);
            }
            let tally = walker.w;
            drop(runs);
            let one = Walk {
                q: q.finish("one sample at a time"),
                tally,
            };
            let bits =
                |w: &Walk| -> Vec<[u64; 6]> { w.q.iter().map(|q| q.map(f64::to_bits)).collect() };
            assert_eq!(bits(&lanes), bits(&one), "trial {trial}");
            assert_eq!(lanes.tally.reachable, one.tally.reachable);
            let counts = |w: &Walk| {
                let t = &w.tally;
                let c = (t.wrist_singular, t.unreachable, t.first_unreachable);
                (c, t.branch_changes)
            };
            assert_eq!(counts(&lanes), counts(&one), "trial {trial}");
            seen.0 += one.tally.wrist_singular;
            seen.1 += one.tally.unreachable;
            seen.2 += one.tally.branch_changes;
        }
        // Every way out of the lanes was taken.
        assert!(seen.0 > 0 && seen.1 > 0 && seen.2 > 0, "{seen:?}");
    }

    #[test]
    fn the_first_sample_takes_a_solution_inside_the_joint_ranges() {
        // The first pose of a seeded seal part: axis 6 at -109.8 deg is the largest step
        // from home (0 deg) for the elbow above and the elbow below alike; below, axis 2 is
        // at 122 deg, outside its -75..60, and the tie once took it.
        let robot = crate::io::robot_file::nj130().unwrap();
        let (k, home) = (&robot.kinematics, robot.home_deg.map(f64::to_radians));
        let inside = [-0.8, 14.9, -137.0, 0.0, 43.0, -109.8].map(f64::to_radians);
        let part_from_base = robot.base_from_part().inverse();
        let p = part_from_base * k.forward(inside) * pose::from_pos(&robot.tool);
        let quat = nalgebra::UnitQuaternion::from_rotation_matrix(&p.rotation);
        let sample = crate::planner::Sample {
            pos_mm: p.translation.vector.into(),
            quat: [quat.w, quat.i, quat.j, quat.k],
            ..Default::default()
        };
        let in_range = |q: &[f64; 6]| {
            q.iter()
                .zip(&robot.joints)
                .all(|(v, l)| (l.min_deg..=l.max_deg).contains(&v.to_degrees()))
        };
        let outside: Vec<[f64; 6]> = k
            .inverse(&Frames::of(&robot).flange(&sample))
            .into_iter()
            .map(|(_, q)| unwrap_towards(q, home))
            .filter(|q| !in_range(q))
            .collect();
        let tied = |q: &[f64; 6]| (distance(*q, home) - distance(inside, home)).abs() < 1e-9;
        assert!(outside.iter().any(tied), "the case has no tie to break");
        let w = walk(std::slice::from_ref(&sample), &robot, home, None, 0);
        assert!(
            distance(w.q[0], inside) < 1e-9,
            "{:?}",
            w.q[0].map(f64::to_degrees)
        );
        // Not even a home on a solution outside the ranges takes it.
        for out in outside {
            let w = walk(std::slice::from_ref(&sample), &robot, out, None, 0);
            assert!(in_range(&w.q[0]), "{:?}", w.q[0].map(f64::to_degrees));
        }
    }

    #[test]
    fn the_parallel_walk_equals_the_sequential_one() {
        let hood = crate::io::hood::hood().unwrap();
        let params = crate::planner::Params {
            acc_pos: 0.4,
            acc_or: 0.6,
            ..Default::default()
        };
        let plan = crate::planner::plan(&hood.via, &params).unwrap();
        let robot = crate::io::robot_file::nj130().unwrap();
        let home = robot.home_deg.map(f64::to_radians);
        assert!(plan.samples().len() >= PARALLEL_MIN_SAMPLES);
        let par =
            walk_parallel(plan.samples(), &robot, home).expect("the hood takes the parallel path");
        let seq = walk(plan.samples(), &robot, home, None, 0);
        assert_eq!(par.q.len(), seq.q.len());
        let d = par
            .q
            .iter()
            .zip(&seq.q)
            .map(|(a, b)| distance(*a, *b))
            .fold(0.0, f64::max);
        assert!(d < 1e-9, "parallel and sequential differ by {d} rad");
    }
}
