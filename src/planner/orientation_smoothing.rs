//! Orientation smoothing (thesis 3.3.5, (3.29), listing A.11).
//!
//! Each quaternion channel q_j is seen as a curve (s_i, q_ij) over the polygonal arc length
//! s in metres. At each via-point the angle between the segments to its neighbours is
//! theta = atan2(|p1 x p2|, p1 . p2) (3.29), the largest over the four channels; it is large
//! where a channel bends sharply, at the edges of a re-orientation.
//!
//! The orientation curve itself is the unit-weight cubic NURBS through the via quaternions
//! (the solver's control points, [`super::nurbs`]), evaluated at the parameter u of every
//! resampled point: the thesis's `interp1` onto the new abscissa.
//!
//! Where the thesis then lowers single NURBS weights (A.11, whose thresholds and variables are
//! defective), we smooth in arc length. A rational weight moves the curve only within one or
//! two knots, and the taught points crowd exactly where the tool turns (about 1 mm apart on
//! the hood): on the hood it changed the orientation by a few degrees and *raised* the peak
//! angular acceleration (1773 to 3841 deg/s^2 at Acc_or 0.1). Instead:
//! - a window of W = (1 - Acc_or) * [`WINDOW_MAX_MM`] of path; `Acc_or = 1` gives W = 0 and
//!   leaves the orientation as taught;
//! - the salience of each resampled point, min(1, theta / [`ANGLE_REF_DEG`]) of the sharpest
//!   via-point within W/2 of it, so only the regions where the channels bend are touched;
//! - the quaternions averaged channel by channel over W (three centred moving averages, a
//!   cubic B-spline kernel in arc length), blended with the taught ones by the salience (itself
//!   smoothed the same way, so the blend has no edge), kept at rest at both ends of the path,
//!   then normalised.

use super::filters::centred_average;
use super::hemisphere::{normalised, same_hemisphere};
use super::nurbs::Nurbs;
use super::solver::control_points;

/// Angles between quaternion-channel segments at which smoothing is at full strength, deg.
pub const ANGLE_REF_DEG: f64 = 10.0;
/// Smoothing window at `Acc_or = 0`, mm of path.
pub const WINDOW_MAX_MM: f64 = 160.0;

/// The orientation before and after smoothing.
#[derive(Clone, Debug)]
pub struct SmoothedOrientation {
    /// Largest segment angle over the channels at each via-point, degrees (3.29).
    pub angle_deg: Vec<f64>,
    /// Taught orientation at each resampled point (unit, one hemisphere).
    pub taught: Vec<[f64; 4]>,
    /// Smoothed orientation at each resampled point (unit, one hemisphere).
    pub smoothed: Vec<[f64; 4]>,
}

/// Segment angles of (3.29) at each via-point, degrees.
pub fn segment_angles(quats: &[[f64; 4]], arc_mm: &[f64]) -> Vec<f64> {
    let n = quats.len();
    let mut angle_deg = vec![0.0; n];
    for i in 1..n.saturating_sub(1) {
        let mut worst: f64 = 0.0;
        for c in 0..4 {
            let p1 = [
                (arc_mm[i] - arc_mm[i - 1]) / 1000.0,
                quats[i][c] - quats[i - 1][c],
            ];
            let p2 = [
                (arc_mm[i + 1] - arc_mm[i]) / 1000.0,
                quats[i + 1][c] - quats[i][c],
            ];
            let cross = p1[0] * p2[1] - p1[1] * p2[0];
            let dot = p1[0] * p2[0] + p1[1] * p2[1];
            worst = worst.max(cross.abs().atan2(dot).to_degrees());
        }
        angle_deg[i] = worst;
    }
    angle_deg
}

/// Smooths the (normalised, one-hemisphere) via quaternions `quats`, taught at polygonal
/// arc `via_arc_mm`, onto the resampled points at arc positions `res_arc_mm` along the
/// planned curve (whose via-points lie at `via_curve_arc_mm`). The taught orientation is the
/// uniform spline through `knot_quats`, the quaternions at the geometric curve's knots,
/// evaluated at the points' knot parameters `u`: orientation and position share one
/// parameter, so the orientation is as smooth in arc length as the path.
pub fn smooth(
    quats: &[[f64; 4]],
    knot_quats: &[[f64; 4]],
    via_arc_mm: &[f64],
    via_curve_arc_mm: &[f64],
    u: &[f64],
    res_arc_mm: &[f64],
    acc_or: f64,
) -> SmoothedOrientation {
    let angle_deg = segment_angles(quats, via_arc_mm);
    let ones = vec![1.0; knot_quats.len()];
    let ctrl = control_points(knot_quats);
    let curve = Nurbs::new(&ctrl, &ones);
    let taught = same_hemisphere(
        &u.iter()
            .map(|u| normalised(curve.eval(*u)))
            .collect::<Vec<_>>(),
    );
    let window_mm = (1.0 - acc_or) * WINDOW_MAX_MM;
    let m = res_arc_mm.len();
    let step_mm = if m > 1 {
        res_arc_mm[m - 1] / (m - 1) as f64
    } else {
        0.0
    };
    let window = if step_mm > 0.0 {
        (window_mm / step_mm).round() as usize
    } else {
        0
    };
    if window < 3 {
        return SmoothedOrientation {
            angle_deg,
            smoothed: taught.clone(),
            taught,
        };
    }
    // Salience: the sharpest via-point within W/2, as a fraction of ANGLE_REF_DEG.
    let mut salience = vec![0.0; m];
    let mut lo = 0;
    let mut hi = 0;
    for (k, s) in res_arc_mm.iter().enumerate() {
        while lo < via_curve_arc_mm.len() && via_curve_arc_mm[lo] < s - window_mm / 2.0 {
            lo += 1;
        }
        while hi < via_curve_arc_mm.len() && via_curve_arc_mm[hi] <= s + window_mm / 2.0 {
            hi += 1;
        }
        let sharpest = angle_deg[lo.min(hi)..hi]
            .iter()
            .copied()
            .fold(0.0, f64::max);
        salience[k] = (sharpest / ANGLE_REF_DEG).min(1.0);
    }
    let mut channels: Vec<Vec<f64>> = (0..4)
        .map(|c| taught.iter().map(|q| q[c]).collect())
        .collect();
    for _ in 0..3 {
        salience = centred_average(&salience, window);
        for ch in &mut channels {
            *ch = centred_average(ch, window);
        }
    }
    let total = res_arc_mm[m - 1];
    let smoothed = (0..m)
        .map(|k| {
            let taper = (res_arc_mm[k] / window_mm)
                .min((total - res_arc_mm[k]) / window_mm)
                .clamp(0.0, 1.0);
            let b = salience[k] * taper;
            let t = taught[k];
            normalised(std::array::from_fn(|c| {
                (1.0 - b) * t[c] + b * channels[c][k]
            }))
        })
        .collect::<Vec<_>>();
    SmoothedOrientation {
        angle_deg,
        taught,
        smoothed: same_hemisphere(&smoothed),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::hemisphere::dot;

    /// A turn of 2 rad about z between 200 and 260 mm, 2 mm samples.
    fn ramp() -> (Vec<[f64; 4]>, Vec<f64>) {
        let arc: Vec<f64> = (0..251).map(|i| i as f64 * 2.0).collect();
        let q = arc
            .iter()
            .map(|s| {
                let a = ((s - 200.0) / 60.0).clamp(0.0, 1.0) * 2.0;
                [(a / 2.0).cos(), 0.0, 0.0, (a / 2.0).sin()]
            })
            .collect();
        (q, arc)
    }

    fn run(acc: f64) -> SmoothedOrientation {
        let (q, arc) = ramp();
        let u: Vec<f64> = (0..q.len()).map(|i| i as f64).collect();
        smooth(&q, &q, &arc, &arc, &u, &arc, acc)
    }

    fn peak_rate(q: &[[f64; 4]]) -> f64 {
        q.windows(2)
            .map(|w| 2.0 * dot(w[0], w[1]).abs().min(1.0).acos())
            .fold(0.0, f64::max)
    }

    #[test]
    fn angles_are_large_only_at_the_kinks() {
        let s = run(1.0);
        assert!(
            s.angle_deg[100] > 10.0 && s.angle_deg[130] > 10.0,
            "{:?}",
            &s.angle_deg[95..135]
        );
        assert!(s.angle_deg[50] < 1e-9 && s.angle_deg[115] < 1.0);
    }

    #[test]
    fn accuracy_one_keeps_the_taught_orientation() {
        let s = run(1.0);
        let (q, _) = ramp();
        for (a, b) in s.smoothed.iter().zip(&q) {
            assert!(dot(*a, *b) > 1.0 - 1e-12);
        }
    }

    #[test]
    fn lower_accuracy_spreads_the_turn_locally_and_keeps_the_ends() {
        let (q, _) = ramp();
        let rates: Vec<f64> = [1.0, 0.6, 0.2]
            .iter()
            .map(|a| peak_rate(&run(*a).smoothed))
            .collect();
        assert!(rates[1] < rates[0] && rates[2] < rates[1], "{rates:?}");
        let s = run(0.2);
        assert!(dot(s.smoothed[0], q[0]) > 1.0 - 1e-12);
        assert!(dot(s.smoothed[250], q[250]) > 1.0 - 1e-12);
        for v in &s.smoothed {
            approx::assert_abs_diff_eq!(dot(*v, *v), 1.0, epsilon = 1e-12);
        }
    }
}
