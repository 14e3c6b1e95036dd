//! The output samples, one every Ts: the base geometry read at the arcs the time law chose
//! (positions by a C1 cubic in arc length, orientations by Catmull-Rom), then each made a
//! unit, hemisphere-continuous [`Sample`] with its speed and zone.

// Channel loops `for c in 0..D` mirror the equations' indices; iterator forms obscure them.
#![allow(clippy::needless_range_loop)]

use super::{PlanError, Region, Sample, hemisphere, redistribution, time_law, via_points};

/// The output samples: with `raw` (no `timing`) the base itself, else taken along the base
/// at the arcs the time law chose ([`warp`]); each made a [`Sample`] as it comes
/// ([`make_samples`]), so the filtered values are never stored on their own.
pub(super) fn samples(
    base: &[[f64; 7]],
    arc: &[f64],
    timing: Option<&time_law::Timing>,
    base_zone: &[Option<usize>],
    ts: f64,
) -> Result<(Vec<Sample>, f64), PlanError> {
    match timing {
        None => make_samples(
            base.iter().enumerate().map(|(k, v)| (*v, k as f64)),
            base_zone,
            ts,
        ),
        Some(timing) => make_samples(warp(base, arc, timing), base_zone, ts),
    }
}

/// The output samples along the base at the arcs the time law chose, each with its place
/// in the base (in base samples): the position at its own arc, the orientation at its turn
/// arc ([`time_law::Timing::turn_mm`]).
fn warp<'a>(
    base: &'a [[f64; 7]],
    arc: &'a [f64],
    timing: &'a time_law::Timing,
) -> impl ExactSizeIterator<Item = ([f64; 7], f64)> + 'a {
    let mut tangents = Tangents::new(arc);
    let (mut j, mut jq) = (0, 0);
    timing
        .s_mm
        .iter()
        .zip(&timing.turn_mm)
        .map(move |(s, turn)| {
            let t;
            (j, t) = redistribution::seek(arc, j, *s);
            let (tq, jq_at) = if turn == s {
                (t, j)
            } else {
                let tq;
                (jq, tq) = redistribution::seek(arc, jq, *turn);
                (tq, jq)
            };
            let p = position_between(base, arc, j, t, &mut tangents);
            let q = orientation_between(base, jq_at, tq);
            ([p[0], p[1], p[2], q[0], q[1], q[2], q[3]], j as f64 + t)
        })
}

/// The position along the base at fraction `t` of the arc from sample `j` to `j + 1` (end
/// samples repeated): a cubic Hermite in arc length whose tangents are the arc-weighted
/// mean of the neighbouring chords' directions (non-uniform Catmull-Rom). It is C1, so the
/// velocity has no kink at a base sample where a slow zone puts several output samples
/// between two base samples, and exact for a curve quadratic in arc, so the chord of a
/// step is the arc the time law asked for to about (kappa h)^2 / 24 of it (h the base
/// spacing).
fn position_between(
    base: &[[f64; 7]],
    arc: &[f64],
    j: usize,
    t: f64,
    tangents: &mut Tangents<'_>,
) -> [f64; 3] {
    let last = base.len() - 1;
    let (i0, i2, i3) = (j.saturating_sub(1), (j + 1).min(last), (j + 2).min(last));
    let (p0, p1, p2, p3) = (&base[i0], &base[j], &base[i2], &base[i3]);
    let d12 = arc[i2] - arc[j];
    let (t2, t3) = (t * t, t * t * t);
    let (h00, h10, h01, h11) = (
        2.0 * t3 - 3.0 * t2 + 1.0,
        t3 - 2.0 * t2 + t,
        3.0 * t2 - 2.0 * t3,
        t3 - t2,
    );
    // The tangents times the segment's arc d12, as weights of the chords beside each end.
    let ((a1, b1), (a2, b2)) = (tangents.at(j), tangents.at(i2));
    let (a1, b1, a2, b2) = (a1 * d12, b1 * d12, a2 * d12, b2 * d12);
    std::array::from_fn(|c| {
        let m1 = a1 * (p1[c] - p0[c]) + b1 * (p2[c] - p1[c]);
        let m2 = a2 * (p2[c] - p1[c]) + b2 * (p3[c] - p2[c]);
        h00 * p1[c] + h10 * m1 + h01 * p2[c] + h11 * m2
    })
}

/// The base's (unnormalised) quaternion at fraction `t` from sample `j` to `j + 1`, by
/// uniform Catmull-Rom (C1: the angular velocity has no kink at a base sample).
fn orientation_between(base: &[[f64; 7]], j: usize, t: f64) -> [f64; 4] {
    let last = base.len() - 1;
    let (p0, p1, p2, p3) = (
        &base[j.saturating_sub(1)],
        &base[j],
        &base[(j + 1).min(last)],
        &base[(j + 2).min(last)],
    );
    let (t2, t3) = (t * t, t * t * t);
    let w = [
        0.5 * (-t + 2.0 * t2 - t3),
        0.5 * (2.0 - 5.0 * t2 + 3.0 * t3),
        0.5 * (t + 4.0 * t2 - 3.0 * t3),
        0.5 * (t3 - t2),
    ];
    std::array::from_fn(|c| {
        w[0] * p0[c + 3] + w[1] * p1[c + 3] + w[2] * p2[c + 3] + w[3] * p3[c + 3]
    })
}

/// The tangent dP/ds at base sample m as weights of the chords before and after it,
/// dP/ds = alpha (P_m - P_(m-1)) + beta (P_(m+1) - P_m), with the chords' arcs a and b:
/// alpha = b / (a (a + b)), beta = a / (b (a + b)) (one-sided where a chord has no arc).
/// Each is computed once as the output walks the base: the two last are kept.
struct Tangents<'a> {
    arc: &'a [f64],
    kept: [(usize, (f64, f64)); 2],
}

impl<'a> Tangents<'a> {
    fn new(arc: &'a [f64]) -> Self {
        Self {
            arc,
            kept: [(usize::MAX, (0.0, 0.0)); 2],
        }
    }

    fn at(&mut self, m: usize) -> (f64, f64) {
        if let Some(k) = self.kept.iter().find(|k| k.0 == m) {
            return k.1;
        }
        let last = self.arc.len() - 1;
        let (a, b) = (
            self.arc[m] - self.arc[m.saturating_sub(1)],
            self.arc[(m + 1).min(last)] - self.arc[m],
        );
        let w = match (a > 0.0, b > 0.0) {
            (true, true) => {
                let r = 1.0 / (a * b * (a + b));
                (b * b * r, a * a * r)
            }
            (false, true) => (0.0, 1.0 / b),
            (true, false) => (1.0 / a, 0.0),
            (false, false) => (0.0, 0.0),
        };
        self.kept = [self.kept[1], (m, w)];
        w
    }
}

/// Unit, hemisphere-continuous samples with their speed and region, from the filtered
/// values and their (fractional) positions in the base, in base samples.
fn make_samples(
    values: impl ExactSizeIterator<Item = ([f64; 7], f64)>,
    base_zone: &[Option<usize>],
    ts: f64,
) -> Result<(Vec<Sample>, f64), PlanError> {
    let mut samples = Vec::with_capacity(values.len());
    let mut max_quat_norm_error: f64 = 0.0;
    let mut prev_q: Option<[f64; 4]> = None;
    let per_mm = 1.0 / (ts * 1000.0);
    for (k, (v, j)) in values.enumerate() {
        if v.iter().any(|x| !x.is_finite()) {
            return Err(PlanError::NotFinite { sample: k });
        }
        let raw_q = [v[3], v[4], v[5], v[6]];
        let norm = hemisphere::dot(raw_q, raw_q).sqrt();
        max_quat_norm_error = max_quat_norm_error.max((norm - 1.0).abs());
        let mut q = raw_q.map(|x| x * (1.0 / norm));
        if let Some(p) = prev_q
            && hemisphere::dot(p, q) < 0.0
        {
            q = q.map(|x| -x);
        }
        prev_q = Some(q);
        let pos_mm = [v[0], v[1], v[2]];
        let speed_m_s = samples.last().map_or(0.0, |s: &Sample| {
            via_points::dist(s.pos_mm, pos_mm) * per_mm
        });
        let zone = base_zone[((j + 0.5) as usize).min(base_zone.len() - 1)];
        samples.push(Sample {
            t_s: k as f64 * ts,
            pos_mm,
            quat: q,
            speed_m_s,
            region: if zone.is_some() {
                Region::Reorient
            } else {
                Region::Tech
            },
            zone,
            ..Sample::default()
        });
    }
    Ok((samples, max_quat_norm_error))
}
