//! Curvature (thesis 3.3.3, (3.26), listing A.9): the circle through three consecutive points
//! of the densely sampled curve, c_i = 1 / R_i, then for each via-point the largest
//! curvature over its buffer of dense samples (the thesis keeps the maximum per buffer of
//! `multi` elements).

use nalgebra::Vector3;

use super::halves;

/// Curvature (1/mm) of the circle through `a`, `b`, `c`, and the unit vector from `b` towards
/// its centre (zero for collinear points): kappa = 2 |(a - b) x (c - b)| / (|a-b| |c-b| |a-c|).
pub fn circumcircle(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> (f64, [f64; 3]) {
    let Some((kappa, [u, v, w])) = triangle(a, b, c) else {
        return (0.0, [0.0; 3]);
    };
    // Centre direction: the in-plane normal towards the concave side, (u + v) projected
    // orthogonally to the chord a - c.
    let mid = u + v;
    let wu = w / w.norm();
    let perp = mid - wu * mid.dot(&wu);
    let pn = perp.norm();
    let dir = if pn > 0.0 {
        perp / pn
    } else {
        Vector3::zeros()
    };
    (kappa, dir.into())
}

/// The curvature of [`circumcircle`] with the triangle's sides u = a - b, v = c - b,
/// w = a - c; None for collinear points.
fn triangle(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> Option<(f64, [Vector3<f64>; 3])> {
    let (a, b, c) = (Vector3::from(a), Vector3::from(b), Vector3::from(c));
    let (u, v, w) = (a - b, c - b, a - c);
    let area2 = u.cross(&v).norm();
    let denom = u.norm() * v.norm() * w.norm();
    // Collinear to rounding: area2 <= 1e-12 denom^(2/3), cubed to spare a cube root.
    if denom <= f64::EPSILON || area2.powi(3) <= 1e-36 * denom * denom {
        return None;
    }
    Some((2.0 * area2 / denom, [u, v, w]))
}

/// Per via-point curvature from a curve sampled `per_span` times per span
/// (`dense.len() == (n - 1) * per_span + 1`): the largest curvature among the dense samples
/// within half a span of the via-point (the first of equal ones), with its centre
/// direction. The end samples have no circle and count as straight.
///
/// The samples are compared by kappa^2 / 4 = |u x v|^2 / (|u|^2 |v|^2 |w|^2) as a fraction,
/// cross-multiplied: no square root or division a sample. The circle itself
/// ([`circumcircle`]) is computed at each window's largest alone. A long curve is made in
/// two halves ([`halves`]).
pub fn at_via_points(dense: &[[f64; 3]], per_span: usize, n: usize) -> Vec<(f64, [f64; 3])> {
    let half = per_span / 2;
    let inner = 1..dense.len().saturating_sub(1);
    let circle = |k: usize| circumcircle(dense[k - 1], dense[k], dense[k + 1]);
    halves::collect(n, |range| {
        range.map(|i| {
            let centre = i * per_span;
            let lo = centre.saturating_sub(half).max(inner.start);
            let hi = (centre + half + 1).min(inner.end);
            let mut best: Option<(usize, f64, f64)> = None;
            for k in lo..hi {
                let Some((num, den)) = squared_curvature(dense[k - 1], dense[k], dense[k + 1])
                else {
                    continue;
                };
                if best.is_none_or(|(_, b_num, b_den)| num * b_den > b_num * den) {
                    best = Some((k, num, den));
                }
            }
            best.map_or((0.0, [0.0; 3]), |(k, _, _)| circle(k))
        })
    })
}

/// kappa^2 / 4 of [`circumcircle`] as (|u x v|^2, |u|^2 |v|^2 |w|^2), None where
/// [`triangle`] finds the points collinear (its test squared: denom^2 <= eps^2 or
/// (area2^2)^3 <= 1e-72 (denom^2)^2).
fn squared_curvature(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> Option<(f64, f64)> {
    let (a, b, c) = (Vector3::from(a), Vector3::from(b), Vector3::from(c));
    let (u, v, w) = (a - b, c - b, a - c);
    let area2_sq = u.cross(&v).norm_squared();
    let denom_sq = u.norm_squared() * v.norm_squared() * w.norm_squared();
    if denom_sq <= f64::EPSILON * f64::EPSILON
        || area2_sq * area2_sq * area2_sq <= 1e-72 * denom_sq * denom_sq
    {
        return None;
    }
    Some((area2_sq, denom_sq))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_of_radius_r_has_curvature_one_over_r() {
        let r = 37.0;
        let pt = |t: f64| [r * t.cos() + 5.0, r * t.sin() - 2.0, 3.0];
        let (k, dir) = circumcircle(pt(0.1), pt(0.3), pt(0.45));
        approx::assert_abs_diff_eq!(k, 1.0 / r, epsilon = 1e-12);
        // Direction points from pt(0.3) to the centre (5, -2, 3).
        let to_c = Vector3::new(5.0, -2.0, 3.0) - Vector3::from(pt(0.3));
        let cos = Vector3::from(dir).dot(&to_c) / to_c.norm();
        assert!(cos > 0.99, "{cos}");
    }

    #[test]
    fn straight_line_has_zero_curvature() {
        assert_eq!(
            circumcircle([0.0; 3], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0]).0,
            0.0
        );
    }

    #[test]
    fn buffer_maximum_is_assigned_to_the_point() {
        let r = 10.0;
        let dense: Vec<[f64; 3]> = (0..=40)
            .map(|k| {
                let t = k as f64 * 0.05;
                [r * t.cos(), r * t.sin(), 0.0]
            })
            .collect();
        let c = at_via_points(&dense, 10, 5);
        approx::assert_abs_diff_eq!(c[2].0, 0.1, epsilon = 1e-9);
    }

    /// The straightforward form: every dense sample's circle, then each via-point's window.
    fn at_via_points_by_circles(
        dense: &[[f64; 3]],
        per_span: usize,
        n: usize,
    ) -> Vec<(f64, [f64; 3])> {
        let mut local = vec![(0.0, [0.0; 3]); dense.len()];
        for k in 1..dense.len().saturating_sub(1) {
            local[k] = circumcircle(dense[k - 1], dense[k], dense[k + 1]);
        }
        let half = per_span / 2;
        (0..n)
            .map(|i| {
                let (lo, hi) = (
                    (i * per_span).saturating_sub(half),
                    (i * per_span + half).min(dense.len() - 1),
                );
                local[lo..=hi]
                    .iter()
                    .copied()
                    .fold((0.0, [0.0; 3]), |b, c| if c.0 > b.0 { c } else { b })
            })
            .collect()
    }

    #[test]
    fn the_windows_maximum_is_that_of_every_samples_circle() {
        for per_span in [1, 2, 3, 10] {
            let n = 23;
            // Wavy, with straight stretches (zero curvature, ties) and a repeated point.
            let mut dense: Vec<[f64; 3]> = (0..=(n - 1) * per_span)
                .map(|k| {
                    let t = k as f64 / per_span as f64;
                    let bend = if (8.0..14.0).contains(&t) {
                        0.0
                    } else {
                        (1.3 * t).sin()
                    };
                    [10.0 * t, 4.0 * bend, bend * (0.2 * t).cos()]
                })
                .collect();
            let k = dense.len() / 3;
            dense[k] = dense[k - 1];
            assert_eq!(
                at_via_points(&dense, per_span, n),
                at_via_points_by_circles(&dense, per_span, n),
                "{per_span} samples a span"
            );
        }
    }
}
