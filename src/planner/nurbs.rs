//! Uniform cubic NURBS (thesis (3.25)): C(u) = sum_i N_i(u) w_i P_i / sum_i N_i(u) w_i.
//!
//! Choice: uniform knots, one per via-point, the same uniform cubic B-spline that the FIR
//! cascade builds (3.20), so that the control points of the interpolation solver (3.23) make
//! the unit-weight curve pass through every via-point: `Acc = 1` leaves the points where they
//! are, and a weight below 1 pulls the curve away from its control point, towards its
//! neighbours (the thesis's "smoothing action", 3.3.3). The thesis used the nurbs toolbox's
//! `nrbmak` on the points themselves, which does not interpolate them.
//!
//! Ends: phantom control points P_{-1} = 2 P_0 - P_1 and P_{l+1} = 2 P_l - P_{l-1} carrying the
//! weight of the point they mirror, so C(0) = P_0 = q_0 and C(l) = P_l = q_l whatever the
//! weights (for unit weights, a natural end: zero second derivative).

use super::halves;

/// A uniform cubic rational B-spline over control points `ctrl` with weights `w`, parameter
/// `u` in `[0, ctrl.len() - 1]`.
pub struct Nurbs<'a, const D: usize> {
    ctrl: &'a [[f64; D]],
    w: &'a [f64],
}

/// Uniform cubic B-spline basis on one span, t in [0, 1] (thesis table 3.1 with T = 1).
pub fn basis(t: f64) -> [f64; 4] {
    let t2 = t * t;
    let t3 = t2 * t;
    [
        (1.0 - t).powi(3) / 6.0,
        (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
        (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
        t3 / 6.0,
    ]
}

impl<'a, const D: usize> Nurbs<'a, D> {
    /// `w.len()` must equal `ctrl.len()`; `ctrl` must hold at least two points.
    pub fn new(ctrl: &'a [[f64; D]], w: &'a [f64]) -> Self {
        debug_assert_eq!(ctrl.len(), w.len());
        Self { ctrl, w }
    }

    /// Largest parameter value, l.
    pub fn u_max(&self) -> f64 {
        (self.ctrl.len() - 1) as f64
    }

    fn point(&self, j: isize) -> ([f64; D], f64) {
        let l = self.ctrl.len() as isize - 1;
        if j < 0 {
            let (a, b) = (self.ctrl[0], self.ctrl[1]);
            (std::array::from_fn(|c| 2.0 * a[c] - b[c]), self.w[1])
        } else if j > l {
            let (a, b) = (self.ctrl[l as usize], self.ctrl[l as usize - 1]);
            (
                std::array::from_fn(|c| 2.0 * a[c] - b[c]),
                self.w[l as usize - 1],
            )
        } else {
            (self.ctrl[j as usize], self.w[j as usize])
        }
    }

    /// C(u), u clamped to [0, l].
    pub fn eval(&self, u: f64) -> [f64; D] {
        let u = u.clamp(0.0, self.u_max());
        let span = (u.floor() as isize).min(self.ctrl.len() as isize - 2);
        let b = basis(u - span as f64);
        let mut num = [0.0; D];
        let mut den = 0.0;
        for (k, bk) in b.iter().enumerate() {
            let (p, w) = self.point(span - 1 + k as isize);
            let bw = bk * w;
            den += bw;
            for c in 0..D {
                num[c] += bw * p[c];
            }
        }
        num.map(|v| v / den)
    }

    /// `per_span` points on every span, then the last point: `l * per_span + 1` points at
    /// u = k / per_span.
    ///
    /// The same as `eval(k / per_span)` for every k, span by span: the basis of each phase
    /// j / per_span is computed once for all spans, and each span's four control points once
    /// for its points ([`Span`]). A long curve is made in two halves ([`halves`]).
    pub fn sample(&self, per_span: usize) -> Vec<[f64; D]> {
        let l = self.ctrl.len() - 1;
        if per_span == 0 {
            return vec![self.eval(self.u_max())];
        }
        let phases: Vec<[f64; 4]> = (0..per_span)
            .map(|j| basis(j as f64 / per_span as f64))
            .collect();
        let (body, phases) = (l * per_span, &phases);
        halves::collect(body + 1, |range| {
            let (mut i, mut j) = (range.start / per_span, range.start % per_span);
            let mut span = self.span(i.min(l - 1));
            range.map(move |k| {
                if k == body {
                    return self.eval(self.u_max());
                }
                if j == per_span {
                    (i, j) = (i + 1, 0);
                    span = self.span(i);
                }
                j += 1;
                span.with_basis(&phases[j - 1])
            })
        })
    }

    /// Span `span` (0..l) of the curve, u in [span, span + 1].
    pub fn span(&self, span: usize) -> Span<D> {
        Span {
            pts: std::array::from_fn(|k| self.point(span as isize - 1 + k as isize)),
        }
    }
}

/// One span of a [`Nurbs`]: its four control points with their weights, fetched once for
/// the points evaluated on it.
pub struct Span<const D: usize> {
    pts: [([f64; D], f64); 4],
}

impl<const D: usize> Span<D> {
    /// The point at fraction `t` (0..=1) of the span.
    pub fn at(&self, t: f64) -> [f64; D] {
        self.with_basis(&basis(t))
    }

    fn with_basis(&self, b: &[f64; 4]) -> [f64; D] {
        let mut num = [0.0; D];
        let mut den = 0.0;
        for ((p, w), bk) in self.pts.iter().zip(b) {
            let bw = bk * w;
            den += bw;
            for c in 0..D {
                num[c] += bw * p[c];
            }
        }
        let inv = 1.0 / den;
        num.map(|v| v * inv)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::solver::control_points;

    #[test]
    fn unit_weights_give_the_b_spline() {
        let ctrl: Vec<[f64; 2]> = (0..8).map(|i| [i as f64, ((i * i) % 5) as f64]).collect();
        let w = vec![1.0; ctrl.len()];
        let c = Nurbs::new(&ctrl, &w);
        for k in 0..70 {
            let u = k as f64 * 0.1;
            let span = (u.floor() as usize).min(6);
            let t = u - span as f64;
            let get = |j: isize| -> [f64; 2] {
                if j < 0 {
                    [2.0 * ctrl[0][0] - ctrl[1][0], 2.0 * ctrl[0][1] - ctrl[1][1]]
                } else if j > 7 {
                    [2.0 * ctrl[7][0] - ctrl[6][0], 2.0 * ctrl[7][1] - ctrl[6][1]]
                } else {
                    ctrl[j as usize]
                }
            };
            // Cox-de Boor free closed form of the uniform cubic B-spline segment.
            let m = [
                [-1.0, 3.0, -3.0, 1.0],
                [3.0, -6.0, 3.0, 0.0],
                [-3.0, 0.0, 3.0, 0.0],
                [1.0, 4.0, 1.0, 0.0],
            ];
            let tv = [t * t * t, t * t, t, 1.0];
            for ch in 0..2 {
                let mut s = 0.0;
                for (r, tr) in tv.iter().enumerate() {
                    for k2 in 0..4 {
                        s += tr * m[r][k2] * get(span as isize - 1 + k2 as isize)[ch] / 6.0;
                    }
                }
                approx::assert_abs_diff_eq!(s, c.eval(u)[ch], epsilon = 1e-12);
            }
        }
    }

    #[test]
    fn interpolates_with_solver_control_points_and_lower_weight_pulls_away() {
        let q: Vec<[f64; 2]> = vec![
            [0.0, 0.0],
            [10.0, 0.0],
            [10.0, 10.0],
            [20.0, 10.0],
            [30.0, 0.0],
        ];
        let p = control_points(&q);
        let w = vec![1.0; q.len()];
        let c = Nurbs::new(&p, &w);
        for (i, qi) in q.iter().enumerate() {
            let e = c.eval(i as f64);
            assert!(
                (e[0] - qi[0]).abs() < 1e-9 && (e[1] - qi[1]).abs() < 1e-9,
                "{i}"
            );
        }
        let mut w2 = w.clone();
        w2[2] = 0.3;
        let c2 = Nurbs::new(&p, &w2);
        assert!(
            (c2.eval(0.0)[0] - q[0][0]).abs() < 1e-12 && (c2.eval(4.0)[1] - q[4][1]).abs() < 1e-12
        );
        let mut w3 = w.clone();
        w3[1] = 0.2;
        w3[3] = 0.4;
        let c3 = Nurbs::new(&p, &w3);
        for (u, qi) in [(0.0, q[0]), (4.0, q[4])] {
            let e = c3.eval(u);
            assert!(
                (e[0] - qi[0]).abs() < 1e-12 && (e[1] - qi[1]).abs() < 1e-12,
                "ends stay put"
            );
        }
        let e = c2.eval(2.0);
        let dev = ((e[0] - 10.0).powi(2) + (e[1] - 10.0).powi(2)).sqrt();
        assert!(
            dev > 0.5,
            "weight 0.3 should move the curve off the corner, got {dev}"
        );
    }

    #[test]
    fn sampling_span_by_span_is_evaluating_each_point() {
        // 11 control points, and 7002: 70 011 points at 10 a span, made in two halves that
        // meet in the middle of span 3500.
        for (n, tolerance) in [(11, 1e-12), (7002, 1e-9)] {
            let ctrl: Vec<[f64; 3]> = (0..n)
                .map(|i| [i as f64 * 3.0, ((i * 7) % 5) as f64, (i as f64).sin()])
                .collect();
            let w: Vec<f64> = (0..n).map(|i| 0.3 + ((i * 3) % 7) as f64 * 0.1).collect();
            let c = Nurbs::new(&ctrl, &w);
            for per_span in [1, 2, 7, 10] {
                let dense = c.sample(per_span);
                assert_eq!(dense.len(), (n - 1) * per_span + 1);
                for (k, p) in dense.iter().enumerate() {
                    // Bit for bit each span's own point; within `tolerance` of C(u) at
                    // u = k / per_span (which rounds where u is large).
                    let (span, j) = (k / per_span, k % per_span);
                    if span < n - 1 {
                        assert_eq!(*p, c.span(span).at(j as f64 / per_span as f64), "{k}");
                    }
                    let e = c.eval(k as f64 / per_span as f64);
                    for ch in 0..3 {
                        approx::assert_abs_diff_eq!(p[ch], e[ch], epsilon = tolerance);
                    }
                }
            }
        }
    }
}
