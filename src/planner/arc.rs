//! Arc length along a polyline (thesis A.2) and the walk that finds a given arc on it: what
//! the knots' grading, the redistribution, the rounding and the sampling share.

use super::via_points::dist;

/// Polygonal arc length at each point (A.2), mm, starting at 0.
pub fn polygonal_arc(points: &[[f64; 3]]) -> Vec<f64> {
    polygonal_arc_of(points.iter().copied())
}

/// [`polygonal_arc`] of points as they come.
pub fn polygonal_arc_of(points: impl ExactSizeIterator<Item = [f64; 3]>) -> Vec<f64> {
    // Collected rather than pushed: with a push's capacity check (and its call to grow) in
    // the loop, the running sum and the previous point lived on the stack, a store and a
    // reload a point.
    let mut s = 0.0;
    let mut prev = None;
    points
        .map(|p| {
            if let Some(q) = prev {
                s += dist(q, p);
            }
            prev = Some(p);
            s
        })
        .collect()
}

/// The segment `j` of a non-decreasing arc table holding arc position `s`, searched forward
/// from `from`, and the fraction `t` of the way along it (both clamped to the table). Walks
/// that visit increasing positions cost O(1) a step.
pub fn seek(arc: &[f64], from: usize, s: f64) -> (usize, f64) {
    let mut j = from;
    while j + 2 < arc.len() && arc[j + 1] < s {
        j += 1;
    }
    let span = arc[j + 1] - arc[j];
    let t = if span > 0.0 {
        ((s - arc[j]) / span).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (j, t)
}
