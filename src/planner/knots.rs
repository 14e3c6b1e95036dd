//! Graded knots for the geometric curve (before thesis 3.3.2's NURBS).
//!
//! The geometric curve is the uniform cubic B-spline whose control points interpolate the
//! via-points (3.23), one knot a via-point. Its parameter is uniform, so where a span is
//! much longer than its neighbour (a seam's 20 mm steps next to 0.3 mm crowded points at a
//! corner) the interpolant overshoots, cusps and loops back on itself; the redistribution then
//! walks the loop, and the tool slows to nothing and jumps back within a sample (the
//! "stutter" at re-orientation zones of parts with crowded via-points).
//!
//! The fix keeps the uniform spline and grades its knots: long spans are cut into equal
//! pieces so that neighbouring pieces differ in length by at most [`GRADING`] x (x 2 where a
//! span cannot be cut finer: `ceil` rounding), the targets t_i <= L_i limited by
//! t_i <= GRADING t_(i+-1) in a forward and a backward pass. The cut points lie on the
//! centripetal Catmull-Rom curve through the via-points (alpha = 1/2; Yuksel, Schaefer and
//! Keyser, "Parameterization and applications of Catmull-Rom curves", 2011), which has no cusp
//! or self-intersection within a span. Every via-point stays a knot, so Acc = 1 still
//! interpolates each of them, and evenly spaced parts are left as they were.

use super::program::Geometry;
use super::via_points::dist;

/// Largest ratio of neighbouring piece lengths the grading aims at.
pub const GRADING: f64 = 1.3;

/// The graded knot points and where the via-points are among them.
#[derive(Clone, Debug, PartialEq)]
pub struct Graded {
    pub points: Vec<[f64; 3]>,
    /// Index in `points` of each via-point.
    pub via_knot: Vec<usize>,
}

impl Graded {
    /// Quaternions at the knots from those at the via-points (one hemisphere): at a cut
    /// point, the normalised blend of its span's ends by its place in the span.
    pub fn quaternions(&self, via: &[[f64; 4]]) -> Vec<[f64; 4]> {
        let mut out = Vec::with_capacity(self.points.len());
        for (i, w) in self.via_knot.windows(2).enumerate() {
            let (a, b) = (w[0], w[1]);
            for k in a..b {
                let f = (k - a) as f64 / (b - a) as f64;
                let q: [f64; 4] =
                    std::array::from_fn(|c| via[i][c] + f * (via[i + 1][c] - via[i][c]));
                out.push(super::hemisphere::normalised(q));
            }
        }
        out.push(via[via.len() - 1]);
        out
    }

    /// Via-point parameter (u = i at via-point i, linear in between) of knot parameter `u`.
    pub fn via_u(&self, u: f64, from: &mut usize) -> f64 {
        let v = &self.via_knot;
        while *from + 2 < v.len() && (v[*from + 1] as f64) < u {
            *from += 1;
        }
        let (a, b) = (v[*from] as f64, v[(*from + 1).min(v.len() - 1)] as f64);
        if b > a {
            *from as f64 + ((u - a) / (b - a)).clamp(0.0, 1.0)
        } else {
            *from as f64
        }
    }
}

/// How many pieces each span of lengths `spans` is cut into: the targets t_i <= L_i
/// limited by t_i <= GRADING t_(i+-1) (module doc), ceil(L_i / t_i) pieces.
pub fn pieces(spans: &[f64]) -> Vec<usize> {
    let mut target = spans.to_vec();
    for i in 1..target.len() {
        target[i] = target[i].min(GRADING * target[i - 1]);
    }
    for i in (0..target.len().saturating_sub(1)).rev() {
        target[i] = target[i].min(GRADING * target[i + 1]);
    }
    spans
        .iter()
        .zip(&target)
        .map(|(l, t)| (l / t).ceil().max(1.0) as usize)
        .collect()
}

/// Graded knots through `via` (at least two points, none coincident).
pub fn grade(via: &[[f64; 3]]) -> Graded {
    grade_on(via, &Geometry::smooth(via.len().saturating_sub(1)))
}

/// Graded knots through `via` on the program's `geometry`: a line's or an arc's span is
/// its own length, cut at equal arc on the line or the arc itself.
pub fn grade_on(via: &[[f64; 3]], geometry: &Geometry) -> Graded {
    let n = via.len();
    let spans: Vec<f64> = via
        .windows(2)
        .enumerate()
        .map(|(i, w)| geometry.piece(i).length_mm().unwrap_or(dist(w[0], w[1])))
        .collect();
    let pieces = pieces(&spans);
    let mut points = Vec::with_capacity(n);
    let mut via_knot = Vec::with_capacity(n);
    for i in 0..n {
        via_knot.push(points.len());
        points.push(via[i]);
        if i + 1 == n {
            break;
        }
        let pieces = pieces[i];
        let piece = geometry.piece(i);
        if pieces > 1 && piece.at(0.0).is_some() {
            points.extend((1..pieces).filter_map(|k| piece.at(k as f64 / pieces as f64)));
        } else if pieces > 1 {
            let p0 = if i > 0 {
                via[i - 1]
            } else {
                mirror(via[0], via[1])
            };
            let p3 = if i + 2 < n {
                via[i + 2]
            } else {
                mirror(via[n - 1], via[n - 2])
            };
            let seg = [p0, via[i], via[i + 1], p3];
            points.extend(equal_arc_points(&seg, pieces));
        }
    }
    Graded { points, via_knot }
}

/// The `pieces - 1` points that cut the segment into pieces of equal arc length, found on a
/// polyline of [`ARC_STEPS`] chords a piece.
fn equal_arc_points(seg: &[[f64; 3]; 4], pieces: usize) -> Vec<[f64; 3]> {
    let steps = pieces * ARC_STEPS;
    let dense: Vec<[f64; 3]> = (0..=steps)
        .map(|k| centripetal(seg, k as f64 / steps as f64))
        .collect();
    let arc = super::arc::polygonal_arc(&dense);
    let total = arc[steps];
    let mut out = Vec::with_capacity(pieces - 1);
    let mut j = 0;
    for k in 1..pieces {
        let t;
        (j, t) = super::arc::seek(&arc, j, total * k as f64 / pieces as f64);
        let (a, b) = (dense[j], dense[j + 1]);
        out.push(std::array::from_fn(|c| a[c] + t * (b[c] - a[c])));
    }
    out
}

/// Chords a piece of the polyline on which [`equal_arc_points`] measures arc length.
const ARC_STEPS: usize = 8;

fn mirror(end: [f64; 3], next: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|c| 2.0 * end[c] - next[c])
}

/// The centripetal Catmull-Rom segment from p[1] to p[2] at fraction `x` of its parameter
/// (Barry and Goldman's pyramid).
fn centripetal(p: &[[f64; 3]; 4], x: f64) -> [f64; 3] {
    let knot = |a: [f64; 3], b: [f64; 3]| dist(a, b).sqrt().max(1e-12);
    let t0 = 0.0;
    let t1 = t0 + knot(p[0], p[1]);
    let t2 = t1 + knot(p[1], p[2]);
    let t3 = t2 + knot(p[2], p[3]);
    let t = t1 + x * (t2 - t1);
    let lerp = |a: [f64; 3], b: [f64; 3], ta: f64, tb: f64| -> [f64; 3] {
        let w = (t - ta) / (tb - ta);
        std::array::from_fn(|c| a[c] + w * (b[c] - a[c]))
    };
    let a1 = lerp(p[0], p[1], t0, t1);
    let a2 = lerp(p[1], p[2], t1, t2);
    let a3 = lerp(p[2], p[3], t2, t3);
    let b1 = lerp(a1, a2, t0, t2);
    let b2 = lerp(a2, a3, t1, t3);
    lerp(b1, b2, t1, t2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn even_points_are_left_alone() {
        let via: Vec<[f64; 3]> = (0..10).map(|i| [i as f64 * 5.0, 0.0, 0.0]).collect();
        let g = grade(&via);
        assert_eq!(g.points, via);
        assert_eq!(g.via_knot, (0..10).collect::<Vec<_>>());
    }

    #[test]
    fn long_spans_beside_short_ones_are_graded_on_the_curve() {
        let mut via = vec![[0.0, 0.0, 0.0], [40.0, 0.0, 0.0]];
        for k in 1..=5 {
            via.push([40.0 + 0.3 * k as f64, 0.0, 0.0]);
        }
        via.push([80.0, 0.0, 0.0]);
        let g = grade(&via);
        for (i, k) in g.via_knot.iter().enumerate() {
            assert_eq!(g.points[*k], via[i]);
        }
        let len: Vec<f64> = g.points.windows(2).map(|w| dist(w[0], w[1])).collect();
        for w in len.windows(2) {
            let r = (w[1] / w[0]).max(w[0] / w[1]);
            assert!(r <= 2.0 * GRADING + 1e-9, "{len:?}");
        }
        // Collinear points stay collinear, in order.
        assert!(g.points.iter().all(|p| p[1].abs() < 1e-12));
        assert!(g.points.windows(2).all(|w| w[1][0] > w[0][0]));
        let mut from = 0;
        assert_eq!(g.via_u(g.via_knot[3] as f64, &mut from), 3.0);
    }
}
