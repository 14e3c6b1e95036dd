//! Geometric reshaping (thesis 3.3.2-3.3.3, listings 3.5, A.8-A.10): a cubic NURBS over the
//! via-points whose weights fall where the curvature is high, scaled by `Acc_pos`.
//!
//! 0. Knots: the via-points, with long spans beside short ones cut on a centripetal
//!    Catmull-Rom curve ([`super::knots`]), so that the uniform spline cannot loop.
//! 1. Control points from the interpolation solver (3.23), so the unit-weight curve passes
//!    through every knot, hence every via-point (see [`super::nurbs`]).
//! 2. Curvature at each via-point (3.26) from the unit-weight curve sampled `multi` times a
//!    span, the largest in each point's buffer (A.9).
//! 3. Weights by [`smoothing_weight`] with saliency c_i = kappa_i * R_ref: the thesis's
//!    "c = curvature / accuracy; w = 1/c where c >= 1" (listing 3.5) reshapes even at
//!    accuracy 1, so we blend instead: w_i = Acc + (1 - Acc) / c_i where c_i > 1, else 1.
//!    Acc = 1 gives w = 1 everywhere (no reshaping); lower Acc lowers the weights only where
//!    the radius of curvature is below R_ref, down to Acc itself at the sharpest corners.
//!    End weights stay 1 (A.9). The thesis's rounding of weights to 0.1 is dropped so that the
//!    sliders act continuously.

use super::curvature;
use super::knots::{Graded, grade_on};
use super::nurbs::Nurbs;
use super::program::Geometry;
use super::solver::control_points;

/// Radii of curvature above this (mm) are left alone: the thesis's "threshold of 1" on the
/// curvature radius in metres, tightened to the scale of a car part's corners.
pub const CURVATURE_RADIUS_REF_MM: f64 = 250.0;

/// Weight for a saliency `c` (>= 0, 1 = threshold) at accuracy `acc` in (0, 1]:
/// 1 for c <= 1, else acc + (1 - acc) / c.
pub fn smoothing_weight(c: f64, acc: f64) -> f64 {
    if c <= 1.0 { 1.0 } else { acc + (1.0 - acc) / c }
}

/// The reshaped geometric curve and what led to it.
#[derive(Clone, Debug)]
pub struct Reshaped {
    /// The knots the curve interpolates: the via-points and the graded points between.
    pub knots: Graded,
    /// NURBS control points, one per knot.
    pub ctrl: Vec<[f64; 3]>,
    /// NURBS weights, one per knot.
    pub weights: Vec<f64>,
    /// Curvature of the unit-weight curve at each via-point, 1/mm.
    pub curvature_per_mm: Vec<f64>,
    /// Unit vector from each via-point towards its centre of curvature (zero if straight).
    pub curvature_dir: Vec<[f64; 3]>,
}

impl Reshaped {
    pub fn curve(&self) -> Nurbs<'_, 3> {
        Nurbs::new(&self.ctrl, &self.weights)
    }

    /// The unit weights of the spline through every knot (Acc_pos = 1): the program's own
    /// smooth path, against which the reshaped one's deviation is measured.
    pub fn unit_weights(&self) -> Vec<f64> {
        vec![1.0; self.ctrl.len()]
    }
}

/// Reshapes the curve through `points` at accuracy `acc_pos`, curvature oversampling `multi`.
pub fn reshape(points: &[[f64; 3]], acc_pos: f64, multi: usize) -> Reshaped {
    reshape_on(points, &Geometry::smooth(points.len() - 1), acc_pos, multi)
}

/// [`reshape`] with the knots of lines and arcs on them ([`super::knots::grade_on`]).
pub fn reshape_on(
    points: &[[f64; 3]],
    geometry: &Geometry,
    acc_pos: f64,
    multi: usize,
) -> Reshaped {
    let knots = grade_on(points, geometry);
    let ctrl = control_points(&knots.points);
    let ones = vec![1.0; ctrl.len()];
    let dense = Nurbs::new(&ctrl, &ones).sample(multi);
    let n = knots.points.len();
    let curv = curvature::at_via_points(&dense, multi, n);
    let weights = curv
        .iter()
        .enumerate()
        .map(|(i, (k, _))| {
            if i == 0 || i + 1 == n {
                1.0
            } else {
                smoothing_weight(k * CURVATURE_RADIUS_REF_MM, acc_pos)
            }
        })
        .collect();
    Reshaped {
        curvature_per_mm: knots.via_knot.iter().map(|k| curv[*k].0).collect(),
        curvature_dir: knots.via_knot.iter().map(|k| curv[*k].1).collect(),
        knots,
        ctrl,
        weights,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::via_points::dist;

    fn corner() -> Vec<[f64; 3]> {
        let mut p = Vec::new();
        for i in 0..6 {
            p.push([i as f64 * 20.0, 0.0, 0.0]);
        }
        for i in 1..6 {
            p.push([100.0, i as f64 * 20.0, 0.0]);
        }
        p
    }

    fn max_dev(points: &[[f64; 3]], r: &Reshaped) -> f64 {
        let c = r.curve();
        (0..points.len())
            .map(|i| dist(c.eval(i as f64), points[i]))
            .fold(0.0, f64::max)
    }

    #[test]
    fn accuracy_one_leaves_the_points() {
        let p = corner();
        let r = reshape(&p, 1.0, 10);
        assert!(r.weights.iter().all(|w| *w == 1.0));
        assert!(max_dev(&p, &r) < 1e-9);
    }

    #[test]
    fn lower_accuracy_smooths_more_and_only_at_the_corner() {
        let p = corner();
        let devs: Vec<f64> = [0.8, 0.5, 0.2]
            .iter()
            .map(|a| max_dev(&p, &reshape(&p, *a, 10)))
            .collect();
        assert!(
            devs[0] > 0.0 && devs[0] < devs[1] && devs[1] < devs[2],
            "{devs:?}"
        );
        let r = reshape(&p, 0.2, 10);
        assert!(r.weights[5] < r.weights[1], "corner weight {:?}", r.weights);
        assert_eq!(r.weights[0], 1.0);
    }
}
