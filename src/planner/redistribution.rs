//! Redistribution and oversampling (thesis 3.3.4, (3.28), listings 3.7, A.2-A.3).
//!
//! `n_samp = round(1 / min_i (Delta s_i / s_total))` from the polygonal arc length of the
//! via-points (A.3); the reshaped curve is then resampled to `round(n_samp / Velocity)` points
//! equally spaced in arc length. The thesis used `interparc` (D'Errico) with splines; here the
//! NURBS is sampled densely (chords of at most [`DENSE_STEP_MM`]) and walked by arc length,
//! which places the points equally along the curve within the chord's sagitta.

use super::PlanError;
use super::arc::{polygonal_arc_of, seek};
use super::halves;
use super::knots::Graded;
use super::nurbs::Nurbs;
use super::program::{Geometry, Piece};
use super::via_points::dist;

/// Longest chord of the dense polyline on which the resampling walks, mm.
pub const DENSE_STEP_MM: f64 = 1.0;
/// Most resampled points a plan may have (memory bound: about 5 samples each at 100 Hz).
pub const MAX_RESAMPLED_POINTS: usize = 2_000_000;

/// `n_samp` of A.3 from the polygonal arc of the points ([`super::arc::polygonal_arc`]): the total
/// length over the smallest spacing, rounded.
pub fn n_samp(arc: &[f64]) -> usize {
    let total = arc[arc.len() - 1];
    let min = arc
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    (total / min).round() as usize
}

/// Points equally spaced in arc length on a curve, with the curve parameter of each.
#[derive(Clone, Debug)]
pub struct Resampled {
    pub points: Vec<[f64; 3]>,
    /// Arc length of each point along the curve, mm.
    pub arc_mm: Vec<f64>,
    /// Via-point parameter u of each point (u = i at via-point i, linear between).
    pub u: Vec<f64>,
    /// Knot parameter of each point (u = k at knot k of the graded curve).
    pub u_knot: Vec<f64>,
    /// Arc length of the curve at each via-point parameter u = i, mm.
    pub via_arc_mm: Vec<f64>,
    /// Arc length of the whole curve, mm.
    pub length_mm: f64,
}

/// Resamples `curve`, the curve through `knots` (parameter u = k at knot k), to `count`
/// (>= 2) points equally spaced in arc length; `u` and `via_arc_mm` come back in the
/// via-points' own parameter (u = i at via-point i).
pub fn resample(
    curve: &Nurbs<'_, 3>,
    knots: &Graded,
    geometry: &Geometry,
    count: usize,
) -> Result<Resampled, PlanError> {
    if count > MAX_RESAMPLED_POINTS {
        return Err(PlanError::TooManySamples {
            resampled: count,
            max: MAX_RESAMPLED_POINTS,
        });
    }
    let count = count.max(2);
    let (dense, knot_at) = dense_polyline(curve, knots, geometry);
    let arc = polygonal_arc_of(dense.iter().map(|d| d.0));
    let length_mm = arc[arc.len() - 1];
    let knot_arc: Vec<f64> = knot_at.iter().map(|j| arc[*j]).collect();
    let via_arc_mm = knots.via_knot.iter().map(|k| knot_arc[*k]).collect();
    let targets = target_arcs(length_mm, count, &corner_arcs(knots, geometry, &knot_arc));
    let mut points = Vec::with_capacity(targets.len());
    let mut us = Vec::with_capacity(targets.len());
    let mut j = 0;
    for &s in &targets {
        let t;
        (j, t) = seek(&arc, j, s);
        let ((a, ua), (b, ub)) = (dense[j], dense[j + 1]);
        points.push(std::array::from_fn(|c| a[c] + t * (b[c] - a[c])));
        us.push(ua + t * (ub - ua));
    }
    let u_knot = us.clone();
    let mut from = 0;
    for u in &mut us {
        *u = knots.via_u(*u, &mut from);
    }
    Ok(Resampled {
        points,
        arc_mm: targets,
        u: us,
        u_knot,
        via_arc_mm,
        length_mm,
    })
}

/// The arcs of the via-points where a line or an arc meets another piece, mm (not the
/// ends): the program's corners, which the resampled points must hit.
fn corner_arcs(knots: &Graded, geometry: &Geometry, knot_arc: &[f64]) -> Vec<f64> {
    let n = knots.via_knot.len();
    (1..n.saturating_sub(1))
        .filter(|&i| geometry.piece(i - 1) != Piece::Smooth || geometry.piece(i) != Piece::Smooth)
        .map(|i| knot_arc[knots.via_knot[i]])
        .collect()
}

/// `count` (>= 2) arcs equally spaced over `0..=length_mm`, or, with `corners`, equally
/// spaced between each pair of corners at about the same spacing: a resampled point on
/// every corner, so that the path through them keeps it.
fn target_arcs(length_mm: f64, count: usize, corners: &[f64]) -> Vec<f64> {
    let h = length_mm / (count - 1) as f64;
    if corners.is_empty() || h <= 0.0 {
        return (0..count)
            .map(|k| length_mm * k as f64 / (count - 1) as f64)
            .collect();
    }
    let mut out = vec![0.0];
    let mut from = 0.0;
    for &to in corners.iter().chain(std::iter::once(&length_mm)) {
        if to <= from {
            continue;
        }
        let m = ((to - from) / h).round().max(1.0) as usize;
        out.extend((1..=m).map(|k| from + (to - from) * k as f64 / m as f64));
        from = to;
    }
    out
}

/// Longest distance, mm, of the dense polyline's chords from an arc they cut.
pub const ARC_SAGITTA_MM: f64 = 0.002;

/// The dense polyline of `curve` through `knots`, each point with its knot parameter, and
/// the dense index of each knot: each span cut into chords of at most [`DENSE_STEP_MM`]
/// (by its chord, and on an arc within [`ARC_SAGITTA_MM`] of it), evaluated span by span
/// (on a line or an arc of `geometry`, on it), in two halves where it is long
/// ([`halves`]).
pub fn dense_polyline(
    curve: &Nurbs<'_, 3>,
    knots: &Graded,
    geometry: &Geometry,
) -> (Vec<([f64; 3], f64)>, Vec<usize>) {
    let via = &knots.points;
    let on = on_pieces(knots, geometry);
    let pieces: Vec<usize> = via
        .windows(2)
        .zip(&on)
        .map(|(w, on)| {
            let chord = dist(w[0], w[1]);
            let step = on.map_or(DENSE_STEP_MM, |(p, ..)| {
                DENSE_STEP_MM.min(p.chord_for_sagitta(ARC_SAGITTA_MM))
            });
            (chord / step).ceil().max(4.0) as usize
        })
        .collect();
    let mut knot_at = Vec::with_capacity(via.len());
    knot_at.push(0);
    for p in &pieces {
        knot_at.push(knot_at[knot_at.len() - 1] + p);
    }
    let len = 1 + knot_at[knot_at.len() - 1];
    let dense = halves::collect(len, |range| {
        dense_points(curve, (&pieces, &on), &knot_at, range)
    });
    (dense, knot_at)
}

/// A knot span's line or arc: the piece of the via-point segment it lies in, and the
/// fractions of that piece at its two ends; None on a smooth segment.
type OnPiece = Option<(Piece, f64, f64)>;

/// [`OnPiece`] of every knot span.
fn on_pieces(knots: &Graded, geometry: &Geometry) -> Vec<OnPiece> {
    let mut out = vec![None; knots.points.len().saturating_sub(1)];
    for (i, w) in knots.via_knot.windows(2).enumerate() {
        let piece = geometry.piece(i);
        if piece == Piece::Smooth {
            continue;
        }
        let m = (w[1] - w[0]) as f64;
        for k in w[0]..w[1] {
            let f = (k - w[0]) as f64;
            out[k] = Some((piece, f / m, (f + 1.0) / m));
        }
    }
    out
}

/// Points `range` of the dense polyline, each with its curve parameter: point 0 is the
/// curve's start, point m >= 1 piece k (1..=pieces[i]) of span i, m = knot_at[i] + k, at
/// u = i + k / pieces[i]. Each span's control points are fetched once for its pieces.
fn dense_points<'a>(
    curve: &'a Nurbs<'_, 3>,
    (pieces, on): (&'a [usize], &'a [OnPiece]),
    knot_at: &[usize],
    range: std::ops::Range<usize>,
) -> impl Iterator<Item = ([f64; 3], f64)> + 'a {
    // Where the walk stands before point range.start: span i, k pieces of it done.
    let (mut i, mut k) = match range.start {
        0 => (0, 0),
        m => {
            let i = knot_at.partition_point(|a| *a < m) - 1;
            (i, m - knot_at[i] - 1)
        }
    };
    let mut span = None;
    range.map(move |m| {
        if m == 0 {
            let start = on.first().and_then(|o| o.and_then(|(p, f, _)| p.at(f)));
            return (start.unwrap_or_else(|| curve.eval(0.0)), 0.0);
        }
        if k == pieces[i] {
            (i, k, span) = (i + 1, 0, None);
        }
        k += 1;
        let t = k as f64 / pieces[i] as f64;
        let point = match on[i] {
            Some((piece, f0, f1)) => piece.at(f0 + t * (f1 - f0)).unwrap_or_default(),
            None => span.get_or_insert_with(|| curve.span(i)).at(t),
        };
        (point, i as f64 + t)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::arc::polygonal_arc;
    use crate::planner::solver::control_points;

    #[test]
    fn n_samp_is_length_over_smallest_spacing() {
        let p = [
            [0.0, 0.0, 0.0],
            [10.0, 0.0, 0.0],
            [12.0, 0.0, 0.0],
            [20.0, 0.0, 0.0],
        ];
        assert_eq!(n_samp(&polygonal_arc(&p)), 10);
    }

    #[test]
    fn resampled_points_are_equally_spaced_on_a_circle() {
        let r = 100.0;
        let via: Vec<[f64; 3]> = (0..12)
            .map(|i| {
                let t = (i as f64).powf(1.3) * 0.1;
                [r * t.cos(), r * t.sin(), 0.0]
            })
            .collect();
        let ctrl = control_points(&via);
        let w = vec![1.0; ctrl.len()];
        let knots = Graded {
            points: via.clone(),
            via_knot: (0..via.len()).collect(),
        };
        let res = resample(&Nurbs::new(&ctrl, &w), &knots, &Geometry::smooth(11), 200).unwrap();
        let d: Vec<f64> = res.points.windows(2).map(|p| dist(p[0], p[1])).collect();
        let mean = d.iter().sum::<f64>() / d.len() as f64;
        assert!(
            d.iter().all(|x| (x - mean).abs() / mean < 1e-3),
            "uneven spacing"
        );
        assert_eq!(res.via_arc_mm.len(), via.len());
        assert_eq!(res.points[0], via[0]);
        assert!(dist(res.points[199], via[11]) < 1e-9);
        assert!(res.u.windows(2).all(|w| w[1] >= w[0]));
    }

    #[test]
    fn the_dense_polyline_from_any_point_on_is_the_one_walk_s() {
        let via: Vec<[f64; 3]> = (0..6)
            .map(|i| [i as f64 * 3.0, (i * i) as f64, 0.0])
            .collect();
        let ctrl = control_points(&via);
        let w = vec![1.0; ctrl.len()];
        let curve = Nurbs::new(&ctrl, &w);
        let pieces = [4, 1, 3, 5, 2];
        let knot_at = [0, 4, 5, 8, 13, 15];
        let on = [None; 5];
        let all: Vec<_> = dense_points(&curve, (&pieces, &on), &knot_at, 0..16).collect();
        assert_eq!(all.len(), 16);
        for (m, (p, u)) in all.iter().enumerate().skip(1) {
            let i = knot_at.partition_point(|a| *a < m) - 1;
            let t = (m - knot_at[i]) as f64 / pieces[i] as f64;
            assert_eq!((*p, *u), (curve.span(i).at(t), i as f64 + t), "point {m}");
        }
        assert!(dist(all[15].0, curve.eval(5.0)) < 1e-12);
        for split in 0..=16 {
            let two: Vec<_> = dense_points(&curve, (&pieces, &on), &knot_at, 0..split)
                .chain(dense_points(&curve, (&pieces, &on), &knot_at, split..16))
                .collect();
            assert_eq!(two, all, "split at {split}");
        }
    }
}
