//! Metrics of the seed's tables 3.5 and 3.7, computed once from the samples.
//!
//! Derivatives are finite differences at Ts: speed |y_k - y_{k-1}| / Ts (the seed's `diff`,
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

/// The figures of a plan. Keys are the stable metrics-JSON interface (README, "Outputs").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct Metrics {
    pub samples: usize,
    pub ts_s: f64,
    pub total_time_s: f64,
    pub path_length_mm: f64,
    pub max_path_error_mm: f64,
    pub max_path_error_tech_mm: f64,
    /// Median speed over technological samples.
    pub cruise_velocity_m_s: f64,
    pub max_velocity_m_s: f64,
    /// Largest speed over technological samples.
    pub max_velocity_tech_m_s: f64,
    pub max_acceleration_m_s2: f64,
    pub max_jerk_m_s3: f64,
    /// Largest | |q| - 1 | of the cascade's quaternion output before it is normalised
    /// (the seed's figure 3.19); the samples themselves are unit quaternions.
    pub max_quat_norm_error: f64,
    pub max_angular_velocity_deg_s: f64,
    pub n_samp: usize,
    pub resampled_points: usize,
    /// Via-points farther than the tolerance from the trajectory.
    pub via_points_out_of_tolerance: usize,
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

/// Fills each sample's acceleration, angular velocity and arc length; returns each
/// via-point's distance from the trajectory.
pub fn derive(samples: &mut [Sample], ts: f64, via: &[[f64; 3]], via_arc_mm: &[f64]) -> Vec<f64> {
    let n = samples.len();
    let mut arc = 0.0;
    for k in 0..n {
        arc += samples[k].speed_m_s * ts * 1000.0;
        samples[k].arc_mm = arc;
        samples[k].accel_m_s2 = if k == 0 || k + 1 == n {
            0.0
        } else {
            let (a, b, c) = (
                samples[k - 1].pos_mm,
                samples[k].pos_mm,
                samples[k + 1].pos_mm,
            );
            let d2 = [
                a[0] - 2.0 * b[0] + c[0],
                a[1] - 2.0 * b[1] + c[1],
                a[2] - 2.0 * b[2] + c[2],
            ];
            (d2[0] * d2[0] + d2[1] * d2[1] + d2[2] * d2[2]).sqrt() / (ts * ts) / 1000.0
        };
        samples[k].angular_velocity_deg_s = if k == 0 {
            0.0
        } else {
            rotation_angle(samples[k - 1].quat, samples[k].quat).to_degrees() / ts
        };
    }
    via_errors(samples, via, via_arc_mm)
}

/// Distance of each via-point to the trajectory, matched in path order: via-point i is
/// looked for within [`ERROR_WINDOW_MM`] of arc around where it should be, the match of
/// via-point i - 1 plus their spacing, so the arc lost to cut corners never accumulates and
/// the cost stays linear. Within the window the nearest sample is found by squared distance,
/// then the two segments beside it give the exact distance.
fn via_errors(samples: &[Sample], via: &[[f64; 3]], via_arc_mm: &[f64]) -> Vec<f64> {
    let n = samples.len();
    let mut out = Vec::with_capacity(via.len());
    let mut matched = 0usize;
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
        let lo = samples
            .partition_point(|s| s.arc_mm < centre - ERROR_WINDOW_MM)
            .saturating_sub(1);
        let hi = (samples.partition_point(|s| s.arc_mm <= centre + ERROR_WINDOW_MM) + 1).min(n);
        let (k, d2) = nearest_sample(samples, *p, lo, hi);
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
        matched = k;
        out.push(before.min(after).min(d2.sqrt()));
    }
    out
}

/// Arc step of the coarse pass of [`nearest_sample`], mm.
const COARSE_ARC_MM: f64 = 0.5;

/// The sample of `lo..hi` nearest to `p` and its squared distance, exactly as a scan of every sample would find it,
/// at the cost of a coarse pass. The distance from `p` changes by at most the arc between
/// two samples (it is 1-Lipschitz in arc length), so with coarse samples at most h of arc
/// apart, no sample within h of arc of a coarse one can be nearer than that coarse
/// sample's distance minus h. Only the cells beside coarse samples within h of the coarse
/// best are scanned sample by sample. In a slow zone samples lie a few hundredths of a
/// millimetre apart, and this skips most of them.
fn nearest_sample(samples: &[Sample], p: [f64; 3], lo: usize, hi: usize) -> (usize, f64) {
    let arc = |k: usize| samples[k].arc_mm;
    let d2 = |k: usize| {
        let q = samples[k].pos_mm;
        (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) + (q[2] - p[2]).powi(2)
    };
    let h = COARSE_ARC_MM;
    // Coarse samples: each at most h of arc after the one before.
    let mut coarse = Vec::with_capacity(128);
    let mut k = lo;
    let mut stride = 1usize;
    while k < hi {
        coarse.push((k, d2(k).sqrt()));
        while stride > 1 && k + stride < hi && arc(k + stride) - arc(k) > h {
            stride /= 2;
        }
        while k + 2 * stride < hi && arc(k + 2 * stride) - arc(k) <= h {
            stride *= 2;
        }
        k += stride;
    }
    let best_coarse = coarse.iter().map(|c| c.1).fold(f64::INFINITY, f64::min);
    let mut best = (f64::INFINITY, lo);
    let mut scanned = lo;
    for (i, &(_, d)) in coarse.iter().enumerate() {
        if d > best_coarse + h {
            continue;
        }
        let from = if i == 0 { lo } else { coarse[i - 1].0 };
        let to = coarse.get(i + 1).map_or(hi, |c| c.0 + 1).min(hi);
        // In path order, each sample once: the first of equally near ones wins.
        for j in from.max(scanned)..to {
            let e = d2(j);
            if e < best.0 {
                best = (e, j);
            }
        }
        scanned = scanned.max(to);
    }
    (best.1, best.0)
}

/// Angle of the rotation between two unit quaternions on one hemisphere, radians:
/// theta = 4 asin(|q1 - q0| / 2). Between samples the chord is tiny, where the series of asin
/// to the 7th power is exact to double precision and much cheaper than `acos` of the dot
/// product, which also loses half its digits near 1.
pub fn rotation_angle(q0: [f64; 4], q1: [f64; 4]) -> f64 {
    let sign = if dot(q0, q1) < 0.0 { -1.0 } else { 1.0 };
    let c2: f64 = (0..4).map(|i| (q1[i] - sign * q0[i]).powi(2)).sum();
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
    pub max_quat_norm_error: f64,
    pub n_samp: usize,
    pub resampled_points: usize,
}

/// The table's figures.
pub fn compute(samples: &[Sample], via_error_mm: &[f64], ctx: &Context<'_>) -> Metrics {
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
    let mut jerk: f64 = 0.0;
    for k in 1..n.saturating_sub(2) {
        let (a, b, c, e) = (
            samples[k - 1].pos_mm,
            samples[k].pos_mm,
            samples[k + 1].pos_mm,
            samples[k + 2].pos_mm,
        );
        let d3: [f64; 3] = std::array::from_fn(|i| e[i] - 3.0 * c[i] + 3.0 * b[i] - a[i]);
        jerk = jerk.max((d3[0] * d3[0] + d3[1] * d3[1] + d3[2] * d3[2]).sqrt());
    }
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
        cruise_velocity_m_s: cruise,
        max_velocity_m_s: samples.iter().map(|s| s.speed_m_s).fold(0.0, f64::max),
        max_velocity_tech_m_s,
        max_acceleration_m_s2: samples.iter().map(|s| s.accel_m_s2).fold(0.0, f64::max),
        max_jerk_m_s3: jerk / (ts * ts * ts) / 1000.0,
        max_quat_norm_error: ctx.max_quat_norm_error,
        max_angular_velocity_deg_s: samples
            .iter()
            .map(|s| s.angular_velocity_deg_s)
            .fold(0.0, f64::max),
        n_samp: ctx.n_samp,
        resampled_points: ctx.resampled_points,
        via_points_out_of_tolerance: via_error_mm
            .iter()
            .filter(|e| **e > ctx.tolerance_mm)
            .count(),
        plan_ms: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn the_coarse_nearest_sample_is_the_scan_s_on_hairpins_and_uneven_spacing() {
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
            assert_eq!(
                nearest_sample(&samples, p, lo, hi),
                (scan.1, scan.0),
                "{p:?}"
            );
        }
    }
}
