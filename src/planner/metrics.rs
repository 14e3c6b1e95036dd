//! Metrics of the thesis's tables 3.5 and 3.7, computed once from the samples.
//!
//! Derivatives are finite differences at Ts: speed |y_k - y_{k-1}| / Ts (the thesis's `diff`,
//! A.12), acceleration |y_{k+1} - 2 y_k + y_{k-1}| / Ts^2, jerk from the third difference.
//! The path error of a via-point is its distance to the trajectory polyline, searched within
//! a window of arc length after the previous via-point's match, so a path that passes near
//! itself is not matched against the wrong pass.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::Sample;
use super::hemisphere::dot;
use super::via_points::{Region, dist};

/// Slack of the arc-length window of the path-error search, mm.
pub const ERROR_WINDOW_MM: f64 = 30.0;
/// [`distance_to_path`]'s window also grows by this fraction of the arc position, for
/// comparing two plans whose arc lengths drift apart.
pub const ERROR_WINDOW_FRACTION: f64 = 0.02;

/// The figures of a plan. Keys are the stable metrics-JSON interface (docs/files.md, "Outputs").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct Metrics {
    pub samples: usize,
    pub ts_s: f64,
    pub total_time_s: f64,
    pub path_length_mm: f64,
    pub max_path_error_mm: f64,
    pub max_path_error_tech_mm: f64,
    /// The process speed asked on the technological path (at its start, where via-points
    /// set their own): `--speed`, or the thesis's cruise (3.28).
    pub process_speed_m_s: f64,
    /// Median speed over technological samples.
    pub cruise_velocity_m_s: f64,
    pub max_velocity_m_s: f64,
    /// Largest speed over technological samples.
    pub max_velocity_tech_m_s: f64,
    pub max_acceleration_m_s2: f64,
    pub max_jerk_m_s3: f64,
    /// Largest | |q| - 1 | of the cascade's quaternion output before it is normalised
    /// (the thesis's figure 3.19); the samples themselves are unit quaternions.
    pub max_quat_norm_error: f64,
    pub max_angular_velocity_deg_s: f64,
    pub n_samp: usize,
    pub resampled_points: usize,
    /// Via-points farther from the trajectory than the tolerance, or than their own blend
    /// where that is larger (a program's zone).
    pub via_points_out_of_tolerance: usize,
    /// The largest distance of any sample from the program's own geometry (its lines, arcs
    /// and spline through the points, [`super::program`]), mm.
    pub max_program_deviation_mm: f64,
    /// Samples farther from the program than its tolerance, or than the blend a via-point
    /// allows near it where that is larger.
    pub samples_off_program: usize,
    /// Corners slowed for within the tool's acceleration, and the time they cost, s.
    pub corner_slowdown_count: usize,
    pub corner_time_lost_s: f64,
    /// Wall time of the plan, ms; the planner has no clock, its caller fills this in.
    pub plan_ms: f64,
}

/// Arc length at each sample, mm, from the speeds (already |p_k - p_(k-1)| / Ts).
pub fn arc_of(samples: &[Sample], ts: f64) -> Vec<f64> {
    let mut arc = Vec::with_capacity(samples.len());
    let mut s = 0.0;
    for x in samples {
        s += x.speed_m_s * ts * 1000.0;
        arc.push(s);
    }
    arc
}

/// What [`derive`] found along the samples besides their own fields: each via-point's
/// distance from the trajectory and the largest differences, for [`compute`].
pub struct Derived {
    pub via_error_mm: Vec<f64>,
    max_speed_m_s: f64,
    max_accel_m_s2: f64,
    max_angular_deg_s: f64,
    /// Largest |third difference of the position|, mm.
    max_d3_mm: f64,
}

/// Fills each sample's acceleration, angular velocity and arc length, and takes the largest
/// speed, acceleration, angular velocity and jerk on the way; then each via-point's
/// distance from the trajectory.
///
/// A block of [`BLOCK`] samples at a time: the squared norms of its second differences and
/// quaternion chords first, then their square roots and angles a vector at a time
/// ([`roots`]), then the fields. In one long loop a sample's square roots and the angle's
/// series waited on each other, with too little of the next sample beside them: 22-25 ns
/// a sample on the hood whether its samples were in the L1 cache or not; 12-14 ns in blocks.
pub fn derive(samples: &mut [Sample], ts: f64, via: &[[f64; 3]], via_arc_mm: &[f64]) -> Derived {
    let n = samples.len();
    // Scales as products: a division a sample is the loop's cost otherwise.
    let (mm_per_speed, accel_scale, angular_scale) = (
        ts * 1000.0,
        1.0 / (ts * ts * 1000.0),
        1.0f64.to_degrees() / ts,
    );
    let (mut max_speed, mut max_accel, mut max_angular, mut max_d3) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut arc = 0.0;
    // The second difference at the sample before, once there is one (the third difference
    // at k - 1 is d2(k) - d2(k - 1)).
    let mut d2_prev: Option<[f64; 3]> = None;
    for start in (0..n).step_by(BLOCK) {
        let block = start..(start + BLOCK).min(n);
        // Squared |second difference| (0 at both ends) and squared chord from the sample
        // before (0 at the first), whose roots give the acceleration and the angle.
        let (mut d2_norm2, mut chord2) = ([0.0; BLOCK], [0.0; BLOCK]);
        for k in block.start.max(1)..block.end {
            chord2[k - start] = quat_chord2(samples[k - 1].quat, samples[k].quat);
        }
        for k in block.start.max(1)..block.end.min(n - 1) {
            let (a, b, c) = (
                samples[k - 1].pos_mm,
                samples[k].pos_mm,
                samples[k + 1].pos_mm,
            );
            let d2: [f64; 3] = std::array::from_fn(|i| a[i] - 2.0 * b[i] + c[i]);
            if let Some(p) = d2_prev {
                let d3: [f64; 3] = std::array::from_fn(|i| d2[i] - p[i]);
                max_d3 = max_d3.max(d3[0] * d3[0] + d3[1] * d3[1] + d3[2] * d3[2]);
            }
            d2_prev = Some(d2);
            d2_norm2[k - start] = d2[0] * d2[0] + d2[1] * d2[1] + d2[2] * d2[2];
        }
        let (accel, angle) = roots(&d2_norm2, &chord2, accel_scale);
        for k in block {
            let s = &mut samples[k];
            arc += s.speed_m_s * mm_per_speed;
            s.arc_mm = arc;
            max_speed = max_speed.max(s.speed_m_s);
            s.accel_m_s2 = accel[k - start];
            max_accel = max_accel.max(s.accel_m_s2);
            s.angular_velocity_deg_s = angle[k - start] * angular_scale;
            max_angular = max_angular.max(s.angular_velocity_deg_s);
        }
    }
    let via_error_mm = via_errors(samples, via, via_arc_mm);
    Derived {
        via_error_mm,
        max_speed_m_s: max_speed,
        max_accel_m_s2: max_accel,
        max_angular_deg_s: max_angular,
        max_d3_mm: max_d3.sqrt(),
    }
}

/// Distance of each via-point to the trajectory, matched in path order: via-point i is
/// looked for within [`ERROR_WINDOW_MM`] of arc around where it should be, the match of
/// via-point i - 1 plus their spacing, so the arc lost to cut corners never accumulates and
/// the cost stays linear. Within the window the nearest sample is found by squared distance,
/// then the two segments beside it give the exact distance.
fn via_errors(samples: &[Sample], via: &[[f64; 3]], via_arc_mm: &[f64]) -> Vec<f64> {
    let n = samples.len();
    let mut out = Vec::with_capacity(via.len());
    let (mut matched, mut lo_at, mut hi_at) = (0usize, 0usize, 0usize);
    for (i, p) in via.iter().enumerate() {
        if n < 2 {
            out.push(
                samples
                    .first()
                    .map_or(f64::INFINITY, |s| dist(*p, s.pos_mm)),
            );
            continue;
        }
        let advance = if i == 0 {
            0.0
        } else {
            (via_arc_mm[i] - via_arc_mm[i - 1]).max(0.0)
        };
        let centre = samples[matched].arc_mm + advance;
        // Each bound searched from where it was for the last via-point: the windows move
        // along the samples with the via-points, so each search costs how far its bound
        // moved, and reads samples next to those read last.
        let guess = partition_near(samples, matched, |s| s.arc_mm < centre);
        lo_at = partition_near(samples, lo_at, |s| s.arc_mm < centre - ERROR_WINDOW_MM);
        hi_at = partition_near(samples, hi_at, |s| s.arc_mm <= centre + ERROR_WINDOW_MM);
        let (lo, hi) = (lo_at.saturating_sub(1), (hi_at + 1).min(n));
        let (k, d2) = nearest_sample(samples, *p, lo, hi, guess);
        let before = if k > 0 {
            point_segment(*p, samples[k - 1].pos_mm, samples[k].pos_mm)
        } else {
            f64::INFINITY
        };
        let after = if k + 1 < n {
            point_segment(*p, samples[k].pos_mm, samples[k + 1].pos_mm)
        } else {
            f64::INFINITY
        };
        // The next window follows the pass nearest where this via-point was expected, not
        // a later one that happens to come closer: on a path that revisits a point (an
        // out-and-back stroke) that would carry every window one stroke ahead.
        let (near, near_d2) = local_minimum(samples, *p, guess.clamp(lo, hi - 1), lo, hi);
        matched = if near_d2.sqrt() <= d2.sqrt() + REVISIT_SLACK_MM {
            near
        } else {
            k
        };
        out.push(before.min(after).min(d2.sqrt()));
    }
    out
}

/// `samples.partition_point(pred)` for a predicate true on a prefix, searched outwards from
/// `hint`: first sample by sample for [`WALK_STEPS`] samples, where the boundary usually
/// is (in order through memory, with branches the processor predicts), then by galloping
/// and bisecting. The cost is the distance from the hint up to [`WALK_STEPS`], its log
/// beyond.
fn partition_near(samples: &[Sample], hint: usize, pred: impl Fn(&Sample) -> bool) -> usize {
    let n = samples.len();
    let mut k = hint.min(n);
    if k < n && pred(&samples[k]) {
        let stop = (k + WALK_STEPS).min(n);
        while k < stop && pred(&samples[k]) {
            k += 1;
        }
    } else {
        let stop = k.saturating_sub(WALK_STEPS);
        while k > stop && !pred(&samples[k - 1]) {
            k -= 1;
        }
    }
    let at_boundary = (k == n || !pred(&samples[k])) && (k == 0 || pred(&samples[k - 1]));
    if at_boundary {
        k
    } else {
        gallop(samples, k, pred)
    }
}

/// A block's accelerations (|d2| times `accel_scale`) and rotation angles
/// ([`angle_of_chord2`]) from its squared norms, each in a loop of its own over whole
/// arrays: the square roots run a vector of samples at a time, the angles' series overlap.
#[multiversion::multiversion(targets("x86_64+avx512f", "x86_64+avx2"))]
fn roots(
    d2_norm2: &[f64; BLOCK],
    chord2: &[f64; BLOCK],
    accel_scale: f64,
) -> ([f64; BLOCK], [f64; BLOCK]) {
    let (mut accel, mut angle) = ([0.0; BLOCK], [0.0; BLOCK]);
    for i in 0..BLOCK {
        accel[i] = d2_norm2[i].sqrt() * accel_scale;
    }
    for i in 0..BLOCK {
        angle[i] = angle_of_chord2(chord2[i]);
    }
    (accel, angle)
}

/// Samples [`derive`] takes at a time.
const BLOCK: usize = 64;

/// How far [`partition_near`] steps sample by sample before it gallops.
const WALK_STEPS: usize = 16;

/// `samples.partition_point(pred)` by galloping out from `hint` and bisecting.
fn gallop(samples: &[Sample], hint: usize, pred: impl Fn(&Sample) -> bool) -> usize {
    let n = samples.len();
    let hint = hint.min(n);
    if hint < n && pred(&samples[hint]) {
        // The boundary is after `hint`.
        let (mut lo, mut step) = (hint + 1, 1);
        while lo + step < n && pred(&samples[lo + step]) {
            lo += step + 1;
            step *= 2;
        }
        let hi = (lo + step + 1).min(n);
        lo + samples[lo..hi].partition_point(pred)
    } else {
        // At or before `hint`.
        let (mut hi, mut step) = (hint, 1);
        while hi > step && !pred(&samples[hi - step]) {
            hi -= step;
            step *= 2;
        }
        let lo = hi.saturating_sub(step);
        lo + samples[lo..hi].partition_point(pred)
    }
}

/// The squared distance between two points, mm^2.
fn squared_distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}

/// How much farther than the nearest pass in the window a pass nearer the expected arc
/// may be and still be taken for the via-point's own, mm.
const REVISIT_SLACK_MM: f64 = 0.5;

/// The sample where the distance to `p` stops falling, walking from `start` within
/// `lo..hi`: the pass of the path nearest `start` (index, squared distance).
fn local_minimum(
    samples: &[Sample],
    p: [f64; 3],
    start: usize,
    lo: usize,
    hi: usize,
) -> (usize, f64) {
    let d2 = |k: usize| squared_distance(samples[k].pos_mm, p);
    let mut k = start;
    let mut here = d2(k);
    loop {
        if k + 1 < hi && d2(k + 1) < here {
            k += 1;
        } else if k > lo && d2(k - 1) < here {
            k -= 1;
        } else {
            return (k, here);
        }
        here = d2(k);
    }
}

/// The sample of `lo..hi` nearest to `p` and its squared distance, exactly as a scan of
/// every sample would find it (the first of equally near ones), evaluating few of them.
/// The distance from `p` is 1-Lipschitz in arc length along the samples (a chord is no
/// longer than the arc), so after a sample at distance e, with b the best so far, no
/// sample less than e - b of arc further on can be nearer than b: the scan jumps there.
/// It starts from `guess`'s distance, so away from `p` it jumps at once and only the
/// samples within the best distance plus a spacing of `p` are read one by one.
fn nearest_sample(
    samples: &[Sample],
    p: [f64; 3],
    lo: usize,
    hi: usize,
    guess: usize,
) -> (usize, f64) {
    let d2 = |k: usize| squared_distance(samples[k].pos_mm, p);
    // Less than any rounding of the arcs and distances could make up, mm.
    const MARGIN_MM: f64 = 1e-9;
    let g = guess.clamp(lo, hi - 1);
    let mut best = (d2(g), g);
    let mut best_d = best.0.sqrt();
    let mut k = lo;
    while k < hi {
        let e2 = d2(k);
        if e2 < best.0 || (e2 == best.0 && k < best.1) {
            best = (e2, k);
            best_d = e2.sqrt();
        }
        let reach = samples[k].arc_mm + (e2.sqrt() - best_d) - MARGIN_MM;
        // On to the first sample at or beyond `reach`.
        k = partition_near(&samples[..hi], k + 1, |s| s.arc_mm < reach).max(k + 1);
    }
    (best.1, best.0)
}

/// Angle of the rotation between two unit quaternions on one hemisphere, radians:
/// theta = 4 asin(|q1 - q0| / 2). Between samples the chord is tiny, where the series of asin
/// to the 7th power is exact to double precision and much cheaper than `acos` of the dot
/// product, which also loses half its digits near 1.
pub fn rotation_angle(q0: [f64; 4], q1: [f64; 4]) -> f64 {
    angle_of_chord2(quat_chord2(q0, q1))
}

/// |q1 - q0|^2 with q0 first brought to q1's hemisphere: [`rotation_angle`]'s chord, squared.
#[inline(always)]
fn quat_chord2(q0: [f64; 4], q1: [f64; 4]) -> f64 {
    let sign = if dot(q0, q1) < 0.0 { -1.0 } else { 1.0 };
    (0..4).map(|i| (q1[i] - sign * q0[i]).powi(2)).sum()
}

/// [`rotation_angle`] from its squared chord: 4 asin(h), h = |chord| / 2, by its series
/// to h^7 below h = 0.02, where that is exact to double precision.
#[inline(always)]
fn angle_of_chord2(c2: f64) -> f64 {
    let h = (c2.sqrt() * 0.5).min(1.0);
    if h < 0.02 {
        let h2 = h * h;
        4.0 * h * (1.0 + h2 * (1.0 / 6.0 + h2 * (3.0 / 40.0 + h2 * (5.0 / 112.0))))
    } else {
        4.0 * h.asin()
    }
}

/// Distance from `p` to the polyline of `samples`, over segments within the arc window
/// around `arc_hint`.
pub fn distance_to_path(samples: &[Sample], p: [f64; 3], arc_hint: f64) -> f64 {
    let half = ERROR_WINDOW_MM + ERROR_WINDOW_FRACTION * arc_hint;
    let lo = samples
        .partition_point(|s| s.arc_mm < arc_hint - half)
        .saturating_sub(1);
    let hi = samples
        .partition_point(|s| s.arc_mm <= arc_hint + half)
        .min(samples.len() - 1);
    let mut best = f64::INFINITY;
    for k in lo..hi.max(lo + 1).min(samples.len() - 1) {
        best = best.min(point_segment(p, samples[k].pos_mm, samples[k + 1].pos_mm));
    }
    if samples.len() == 1 {
        best = dist(p, samples[0].pos_mm);
    }
    best
}

/// Distance from `p` to the segment from `a` to `b`.
fn point_segment(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let (p, a, b) = (Vector3::from(p), Vector3::from(a), Vector3::from(b));
    let (ab, ap) = (b - a, p - a);
    let l2 = ab.norm_squared();
    let t = if l2 > 0.0 {
        (ap.dot(&ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (ap - ab * t).norm()
}

/// Inputs of [`compute`] that are not samples.
pub struct Context<'a> {
    pub ts: f64,
    pub via_regions: &'a [Region],
    pub tolerance_mm: f64,
    /// How far each via-point may be missed by its blend, mm (empty: none given;
    /// [`super::program::blend_allowances`]), where that is larger than the tolerance.
    pub via_blends: &'a [f64],
    pub max_quat_norm_error: f64,
    pub n_samp: usize,
    pub resampled_points: usize,
}

/// The table's figures, from the samples and what [`derive`] found along them.
pub fn compute(samples: &[Sample], derived: &Derived, ctx: &Context<'_>) -> Metrics {
    let ts = ctx.ts;
    let n = samples.len();
    let mut tech_speeds: Vec<f64> = samples
        .iter()
        .filter(|s| s.region == Region::Tech)
        .map(|s| s.speed_m_s)
        .collect();
    if tech_speeds.is_empty() {
        tech_speeds = samples.iter().map(|s| s.speed_m_s).collect();
    }
    let max_velocity_tech_m_s = tech_speeds.iter().copied().fold(0.0, f64::max);
    let mid = tech_speeds.len() / 2;
    let cruise = if tech_speeds.is_empty() {
        0.0
    } else {
        *tech_speeds.select_nth_unstable_by(mid, f64::total_cmp).1
    };
    let via_error_mm = &derived.via_error_mm;
    let err = |tech_only: bool| {
        via_error_mm
            .iter()
            .zip(ctx.via_regions)
            .filter(|(_, r)| !tech_only || **r == Region::Tech)
            .map(|(e, _)| *e)
            .fold(0.0, f64::max)
    };
    Metrics {
        samples: n,
        ts_s: ts,
        total_time_s: n.saturating_sub(1) as f64 * ts,
        path_length_mm: samples.last().map_or(0.0, |s| s.arc_mm),
        max_path_error_mm: err(false),
        max_path_error_tech_mm: err(true),
        process_speed_m_s: 0.0,
        cruise_velocity_m_s: cruise,
        max_velocity_m_s: derived.max_speed_m_s,
        max_velocity_tech_m_s,
        max_acceleration_m_s2: derived.max_accel_m_s2,
        max_jerk_m_s3: derived.max_d3_mm / (ts * ts * ts) / 1000.0,
        max_quat_norm_error: ctx.max_quat_norm_error,
        max_angular_velocity_deg_s: derived.max_angular_deg_s,
        n_samp: ctx.n_samp,
        resampled_points: ctx.resampled_points,
        via_points_out_of_tolerance: via_error_mm
            .iter()
            .enumerate()
            .filter(|(i, e)| {
                let blend = ctx.via_blends.get(*i).copied().unwrap_or(0.0);
                **e > ctx.tolerance_mm.max(blend)
            })
            .count(),
        max_program_deviation_mm: 0.0,
        samples_off_program: 0,
        corner_slowdown_count: 0,
        corner_time_lost_s: 0.0,
        plan_ms: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::hemisphere;

    #[test]
    fn rotation_angle_matches_acos_of_the_dot_product() {
        for a in [1e-7, 1e-4, 0.01, 0.05, 0.3, 1.0, 3.0] {
            let q0 = [1.0, 0.0, 0.0, 0.0];
            let q1 = [(a / 2.0_f64).cos(), 0.0, (a / 2.0_f64).sin(), 0.0];
            assert!(
                (rotation_angle(q0, q1) - a).abs() < 1e-12 * a.max(1.0),
                "{a}"
            );
            approx::assert_abs_diff_eq!(
                rotation_angle(q0, q1.map(|v| -v)),
                a,
                epsilon = 1e-12 * a.max(1.0)
            );
        }
    }

    /// Samples along a wavy helix turning about a tilting axis, with speeds from their
    /// steps, as the output walk makes them. The path steps 0.5 mm sideways at sample
    /// [`BLOCK`], so the largest third difference is the one across the first block edge
    /// (d2(BLOCK) - d2(BLOCK - 1)), and the tool turns 0.2 rad at every seventh sample, a
    /// half chord of 0.05, beyond the angle's series.
    fn wavy(n: usize, ts: f64) -> Vec<Sample> {
        let mut prev: Option<[f64; 3]> = None;
        (0..n)
            .map(|k| {
                let x = k as f64;
                let step = if k >= BLOCK { 0.5 } else { 0.0 };
                let pos = [
                    30.0 * (0.011 * x).cos(),
                    30.0 * (0.011 * x).sin() + step,
                    0.02 * x * x + 0.3 * (0.07 * x).sin(),
                ];
                let turns = (k / 7) as f64 * 0.2;
                let (a, tilt) = (0.004 * x + 0.3 * (0.05 * x).sin() + turns, 0.001 * x);
                let quat = hemisphere::normalised([
                    (a / 2.0).cos(),
                    (a / 2.0).sin() * tilt.cos(),
                    (a / 2.0).sin() * tilt.sin(),
                    0.1,
                ]);
                let speed_m_s = prev.map_or(0.0, |p| dist(p, pos) / (ts * 1000.0));
                prev = Some(pos);
                Sample {
                    t_s: x * ts,
                    pos_mm: pos,
                    // Every fifth sample on the other hemisphere: the angle must not see it.
                    quat: if k % 5 == 3 { quat.map(|v| -v) } else { quat },
                    speed_m_s,
                    ..Sample::default()
                }
            })
            .collect()
    }

    /// Within a relative 1e-9 of `want`, or `epsilon` of it near 0.
    fn assert_near(got: f64, want: f64, epsilon: f64, what: &str) {
        assert!(
            approx::relative_eq!(got, want, max_relative = 1e-9, epsilon = epsilon),
            "{what}: {got} against {want}"
        );
    }

    #[test]
    fn derive_gives_each_sample_its_differences_at_every_block_edge() {
        let ts = 0.002;
        for n in [
            0,
            1,
            2,
            3,
            BLOCK - 1,
            BLOCK,
            BLOCK + 1,
            2 * BLOCK + 2,
            5 * BLOCK + 17,
        ] {
            let mut samples = wavy(n, ts);
            let d = derive(&mut samples, ts, &[], &[]);
            let (mut arc, mut max_accel, mut max_angular) = (0.0, 0.0f64, 0.0f64);
            // The largest third difference and where.
            let mut max_d3 = (0.0f64, 0);
            let d2 = |k: usize| -> Vector3<f64> {
                let p = |i: usize| Vector3::from(samples[i].pos_mm);
                p(k - 1) - 2.0 * p(k) + p(k + 1)
            };
            for k in 0..n {
                arc += samples[k].speed_m_s * ts * 1000.0;
                let accel = if k == 0 || k + 1 == n {
                    0.0
                } else {
                    d2(k).norm() / (ts * ts * 1000.0)
                };
                let angular = if k == 0 {
                    0.0
                } else {
                    let q = |i: usize| {
                        nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::from(
                            samples[i].quat,
                        ))
                    };
                    q(k - 1).angle_to(&q(k)).to_degrees() / ts
                };
                if k >= 2 && k + 1 < n && (d2(k) - d2(k - 1)).norm() > max_d3.0 {
                    max_d3 = ((d2(k) - d2(k - 1)).norm(), k);
                }
                let s = &samples[k];
                approx::assert_relative_eq!(s.arc_mm, arc, max_relative = 1e-12);
                assert_near(s.accel_m_s2, accel, 1e-9, "acceleration");
                assert_near(s.angular_velocity_deg_s, angular, 1e-6, "angular velocity");
                (max_accel, max_angular) = (max_accel.max(accel), max_angular.max(angular));
            }
            assert!(max_accel > 0.0 || n < 3, "{n}: the helix accelerates");
            if n > BLOCK + 1 {
                assert_eq!(
                    max_d3.1, BLOCK,
                    "the step's third difference is the largest"
                );
            }
            if n > 7 {
                let beyond_series = 4.0 * 0.02f64.asin().to_degrees() / ts;
                assert!(max_angular > beyond_series, "{n}: a turn beyond the series");
            }
            assert_near(d.max_accel_m_s2, max_accel, 0.0, "largest acceleration");
            assert_near(
                d.max_angular_deg_s,
                max_angular,
                1e-6,
                "largest angular velocity",
            );
            assert_near(d.max_d3_mm, max_d3.0, 1e-12, "largest third difference");
        }
    }

    #[test]
    fn the_nearest_sample_is_the_scan_s_on_hairpins_and_uneven_spacing() {
        // A path that doubles back on itself (a hairpin) with spacing from 0.01 to 2 mm.
        let mut samples = Vec::new();
        let (mut t, mut arc) = (0.0f64, 0.0);
        for k in 0..6000 {
            let spacing = 0.01 + 2.0 * ((k as f64 * 0.013).sin().abs()).powi(3);
            t += spacing;
            let x = if t < 300.0 { t } else { 600.0 - t };
            let y = if t < 300.0 { 0.0 } else { 0.8 };
            let pos = [x, y, 0.3 * (k as f64 * 0.05).sin()];
            let prev: [f64; 3] = samples.last().map_or(pos, |s: &Sample| s.pos_mm);
            let step = dist(pos, prev);
            arc += step;
            samples.push(Sample {
                t_s: k as f64,
                pos_mm: pos,
                quat: [1.0, 0.0, 0.0, 0.0],
                speed_m_s: step / 1000.0,
                arc_mm: arc,
                region: Region::Tech,
                zone: None,
                ..Sample::default()
            });
        }
        for i in 0..400 {
            let p = [(i as f64 * 7.3) % 320.0, (i as f64 * 0.37) % 1.5 - 0.3, 0.2];
            let (lo, hi) = ((i * 13) % 3000, 3000 + (i * 7) % 3000);
            let scan = (lo..hi)
                .map(|k| {
                    let q = samples[k].pos_mm;
                    (
                        (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) + (q[2] - p[2]).powi(2),
                        k,
                    )
                })
                .fold((f64::INFINITY, lo), |a, b| if b.0 < a.0 { b } else { a });
            for guess in [lo, (lo + hi) / 2, hi - 1, scan.1] {
                assert_eq!(
                    nearest_sample(&samples, p, lo, hi, guess),
                    (scan.1, scan.0),
                    "{p:?} from {guess}"
                );
            }
        }
    }

    #[test]
    fn the_search_near_a_hint_is_the_partition_point_from_any_hint() {
        let samples: Vec<Sample> = (0..300)
            .map(|k| Sample {
                // Repeated arcs (a pause) and uneven steps.
                arc_mm: ((k / 3) as f64).powf(1.3),
                ..Sample::default()
            })
            .collect();
        for x in [-1.0, 0.0, 0.5, 3.0, 17.2, 100.0, 500.0, 1e6] {
            let want = samples.partition_point(|s| s.arc_mm < x);
            // Every hint: boundaries within the walk, at its end and beyond it.
            for hint in 0..=310 {
                assert_eq!(
                    partition_near(&samples, hint, |s| s.arc_mm < x),
                    want,
                    "x {x}, hint {hint}"
                );
            }
        }
    }
}
