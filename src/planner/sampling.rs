//! The output samples, one every Ts: the base geometry read at the arcs the time law chose
//! (positions by a C1 cubic in arc length, orientations by Catmull-Rom, or on a thinned base
//! by a C1 cubic in the cascade's sample index), then each made a
//! unit, hemisphere-continuous [`Sample`] with its speed and zone.

// Channel loops `for c in 0..D` mirror the equations' indices; iterator forms obscure them.
#![allow(clippy::needless_range_loop)]

use super::halves::{Filling, Slots, on_threads};

use super::{PlanError, Region, Sample, halves, hemisphere, time_law, via_points};

/// The output samples: with `raw` (no `timing`) the base itself, else taken along the base
/// at the arcs the time law chose ([`warp`]); each made a [`Sample`] as it comes
/// ([`make_samples`]), so the filtered values are never stored on their own.
///
/// No sample depends on the ones before it but for its speed (the previous position) and
/// its hemisphere (the previous quaternion): a long output is made in two halves, the
/// second starting from its own previous position and, if its first quaternion turns out
/// to face away from the first half's last, negated whole. The bits are those of one walk.
pub(super) fn samples(
    base: &Base<'_>,
    timing: Option<&time_law::Timing>,
    ts: f64,
) -> Result<(Vec<Sample>, f64), PlanError> {
    let n = timing.map_or(base.values.len(), |t| t.s_mm.len());
    let split = if n >= halves::PARALLEL_MIN_ITEMS {
        n / 2
    } else {
        n
    };
    samples_split_at(base, timing, ts, split)
}

/// The base the samples are read from.
#[derive(Clone, Copy)]
pub(super) struct Base<'a> {
    /// The cascade's output, thinned or not.
    pub values: &'a [[f64; 7]],
    /// Arc along it, mm.
    pub arc: &'a [f64],
    /// The cascade's sample index of each value where the base was thinned
    /// ([`super::thinning`]), else `None` (value k is cascade sample k).
    pub index: Option<&'a [f64]>,
    /// Zone of each value.
    pub zone: &'a [Option<usize>],
}

/// [`samples`] with the second half starting at sample `split` (`n`: one walk).
fn samples_split_at(
    base: &Base<'_>,
    timing: Option<&time_law::Timing>,
    ts: f64,
    split: usize,
) -> Result<(Vec<Sample>, f64), PlanError> {
    let n = timing.map_or(base.values.len(), |t| t.s_mm.len());
    let split = split.min(n);
    let run = |from: usize, out: &mut Slots<'_, Sample>| {
        let before = from.saturating_sub(1);
        match timing {
            None => {
                let values = Raw {
                    values: base.values,
                    next: before,
                };
                make_samples(values, from, base.zone, ts, out)
            }
            Some(timing) => make_samples(warp(base, timing, before), from, base.zone, ts, out),
        }
    };
    let mut filling = Filling::new(n);
    let runs = filling.runs(&[split]);
    let mut max_quat_norm_error: f64 = 0.0;
    for r in on_threads(runs, |mut slots| run(slots.first(), &mut slots)) {
        max_quat_norm_error = max_quat_norm_error.max(r?);
    }
    let mut out = filling.finish("the output samples");
    if split > 0 && split < n && hemisphere::dot(out[split - 1].quat, out[split].quat) < 0.0 {
        for s in &mut out[split..] {
            s.quat = s.quat.map(|x| -x);
        }
    }
    Ok((out, max_quat_norm_error))
}

/// The output samples from `from` on along the base at the arcs the time law chose, each
/// with its place in the base (in base samples): the position at its own arc, the
/// orientation at its turn arc ([`time_law::Timing::turn_mm`]). The position is
/// [`hermite_weights`] in arc length; the orientation is uniform Catmull-Rom in the base's
/// sample index ([`catmull_rom_weights`]), or, on a thinned base, whose samples are not
/// evenly spaced in the cascade's index, [`hermite_weights`] in that index. Each is a
/// weighing of the four base samples around its segment ([`weighed`]).
fn warp<'a>(base: &'a Base<'a>, timing: &'a time_law::Timing, from: usize) -> Warp<'a> {
    let (j, jq) = walked_to(base.arc, timing, from);
    Warp {
        values: base.values,
        arc: base.arc,
        tangents: Tangents::new(base.arc),
        turn_tangents: base.index.map(Tangents::new),
        j,
        jq,
        arcs: timing.s_mm[from..].iter().zip(&timing.turn_mm[from..]),
    }
}

/// [`warp`]'s walk along the base, a block of samples at a time ([`Values::fill`]): every
/// sample's segments first (the walks and the divisions of their fractions), then every
/// sample's weighing. Sample by sample, each waited on its own seek, division and weights
/// before its weighing could start, with too little of the next sample beside it.
struct Warp<'a> {
    values: &'a [[f64; 7]],
    arc: &'a [f64],
    tangents: Tangents<'a>,
    turn_tangents: Option<Tangents<'a>>,
    /// Where the position's and the orientation's walks stand.
    j: usize,
    jq: usize,
    arcs: std::iter::Zip<std::slice::Iter<'a, f64>, std::slice::Iter<'a, f64>>,
}

/// The filtered values of successive output samples, each with its (fractional) place in
/// the base, in base samples.
trait Values {
    /// Writes the next values into `out` (at most [`BLOCK`] long), as many as there are up
    /// to its length; returns how many: fewer than `out.len()` only at the end.
    fn fill(&mut self, out: &mut [([f64; 7], f64)]) -> usize;
}

impl Values for Warp<'_> {
    #[inline(always)]
    fn fill(&mut self, out: &mut [([f64; 7], f64)]) -> usize {
        // Each sample's segment and fraction along it, for its position and its orientation.
        let mut at = [(0usize, 0.0f64, 0usize, 0.0f64); BLOCK];
        let mut got = 0;
        for (slot, (s, turn)) in at[..out.len()].iter_mut().zip(&mut self.arcs) {
            let t;
            (self.j, t) = super::arc::seek(self.arc, self.j, *s);
            *slot = if turn == s {
                (self.j, t, self.j, t)
            } else {
                let tq;
                (self.jq, tq) = super::arc::seek(self.arc, self.jq, *turn);
                (self.j, t, self.jq, tq)
            };
            got += 1;
        }
        let values = self.values;
        for (o, &(j, t, jq, tq)) in out.iter_mut().zip(&at[..got]) {
            let p: [f64; 3] = weighed(values, 0, j, hermite_weights(&mut self.tangents, j, t));
            let wq = match &mut self.turn_tangents {
                Some(tangents) => hermite_weights(tangents, jq, tq),
                None => catmull_rom_weights(tq),
            };
            let q: [f64; 4] = weighed(values, 3, jq, wq);
            *o = ([p[0], p[1], p[2], q[0], q[1], q[2], q[3]], j as f64 + t);
        }
        got
    }
}

/// The raw path's values: the base itself, value k at base sample k, from `next` on.
struct Raw<'a> {
    values: &'a [[f64; 7]],
    next: usize,
}

impl Values for Raw<'_> {
    fn fill(&mut self, out: &mut [([f64; 7], f64)]) -> usize {
        let rest = self.values.get(self.next..).unwrap_or_default();
        let got = out.len().min(rest.len());
        for (i, (o, v)) in out.iter_mut().zip(rest).enumerate() {
            *o = (*v, (self.next + i) as f64);
        }
        self.next += got;
        got
    }
}

/// Where [`warp`]'s two forward walks stand after its samples before `from`, found without
/// walking: a [`super::arc::seek`] walk from 0 over arcs s_0..s_k ends at the first
/// segment that holds max s_i (it moves only forward, to the first segment holding each
/// arc), so that segment, found by bisection, is where it stands. The orientation's walk
/// moves only for samples whose turn arc differs from their own.
fn walked_to(arc: &[f64], timing: &time_law::Timing, from: usize) -> (usize, usize) {
    let first_holding = |s: f64| arc[1..].partition_point(|a| *a < s).min(arc.len() - 2);
    let (s, turn) = (&timing.s_mm[..from], &timing.turn_mm[..from]);
    let top = |x: Option<f64>| x.map_or(0, first_holding);
    let s_top = s.iter().copied().reduce(f64::max);
    let turn_top = s
        .iter()
        .zip(turn)
        .filter(|(s, turn)| s != turn)
        .map(|(_, turn)| *turn)
        .reduce(f64::max);
    (top(s_top), top(turn_top))
}

/// Channels `first..first + C` of the base at segment j from the four samples around it,
/// j - 1 to j + 2 (end samples repeated), as P_j plus weighed chords:
/// P_j + w_0 (P_j - P_(j-1)) + w_1 (P_(j+1) - P_j) + w_2 (P_(j+2) - P_(j+1)). Chords rather
/// than samples: next to a chord of almost no span (the base at rest, at either end) the
/// tangents' weights are huge, and weights of samples some 1000 mm from the origin would
/// then cancel to a tenth of a millimetre.
#[inline(always)]
fn weighed<const C: usize>(base: &[[f64; 7]], first: usize, j: usize, w: [f64; 3]) -> [f64; C] {
    let last = base.len() - 1;
    let (p0, p1, p2, p3) = (
        &base[j.saturating_sub(1)],
        &base[j],
        &base[(j + 1).min(last)],
        &base[(j + 2).min(last)],
    );
    std::array::from_fn(|i| {
        let c = first + i;
        p1[c] + w[0] * (p1[c] - p0[c]) + w[1] * (p2[c] - p1[c]) + w[2] * (p3[c] - p2[c])
    })
}

/// The chords' weights ([`weighed`]) of the cubic Hermite at fraction `t` of the way from
/// sample j to j + 1 along the parameter x of `tangents` (the end samples repeated),
///
///   P(t) = h00 P1 + h10 m1 + h01 P2 + h11 m2,
///   m1 = d (a1 (P1 - P0) + b1 (P2 - P1)),   m2 = d (a2 (P2 - P1) + b2 (P3 - P2)),
///
/// whose tangents are the x-weighted mean of the neighbouring chords' directions
/// (non-uniform Catmull-Rom, [`Tangents`]) times the segment's span d = x_(j+1) - x_j. It is
/// C1, so the velocity has no kink at a base sample where a slow zone puts several output
/// samples between two base samples, and exact for a curve quadratic in x, so along arc
/// length the chord of a step is the arc the time law asked for to about (kappa h)^2 / 24
/// of it (h the base spacing). With h00 + h01 = 1 it is
/// P1 + h10 d a1 (P1 - P0) + (h01 + h10 d b1 + h11 d a2) (P2 - P1) + h11 d b2 (P3 - P2).
#[inline(always)]
fn hermite_weights(tangents: &mut Tangents<'_>, j: usize, t: f64) -> [f64; 3] {
    let ((a1, b1), (a2, b2)) = tangents.around(j);
    let (t2, t3) = (t * t, t * t * t);
    let (h10, h01, h11) = (t3 - 2.0 * t2 + t, 3.0 * t2 - 2.0 * t3, t3 - t2);
    [h10 * a1, h01 + h10 * b1 + h11 * a2, h11 * b2]
}

/// The chords' weights ([`weighed`]) of uniform Catmull-Rom at fraction `t` of segment j
/// (C1: the angular velocity has no kink at a base sample). Its weights of the samples,
/// w = (-t + 2t^2 - t^3, 2 - 5t^2 + 3t^3, t + 4t^2 - 3t^3, t^3 - t^2) / 2, sum to 1, so it is
/// P1 - w_0 (P1 - P0) + (w_2 + w_3) (P2 - P1) + w_3 (P3 - P2).
#[inline(always)]
fn catmull_rom_weights(t: f64) -> [f64; 3] {
    let (t2, t3) = (t * t, t * t * t);
    let (w0, w2, w3) = (
        0.5 * (-t + 2.0 * t2 - t3),
        0.5 * (t + 4.0 * t2 - 3.0 * t3),
        0.5 * (t3 - t2),
    );
    [-w0, w2 + w3, w3]
}

/// The curvature of the positions' cubic ([`hermite_weights`] in arc length) over each
/// base segment j (sample j to j + 1), 1/mm: the largest of kappa = |P' x P''| / |P'|^3 at
/// its start, middle and end (0 for a segment of no span). With m1, m2 the tangents times
/// the span and D = P2 - P1,
///
///   P'(0) = m1,   P''(0) = 6 D - 4 m1 - 2 m2,
///   P'(1/2) = 1.5 D - (m1 + m2) / 4,   P''(1/2) = m2 - m1,
///   P'(1) = m2,   P''(1) = -6 D + 2 m1 + 4 m2.
///
/// P'' is linear along the segment and P' nearly constant on a base this dense, so the
/// three bound it closely; it is what the samples' second differences see at corners.
/// Where the base turns little over a segment (kappa h below [`PRECISE_TURN_RAD`], kappa
/// of the circles through each end and its neighbours) the cubic's curvature is that of
/// those circles to (kappa h)^2, and they stand for it: the cubic is worked out where it
/// bends, a few segments of a part.
pub(super) fn segment_curvature(values: &[[f64; 7]], arc: &[f64]) -> Vec<f64> {
    let n = values.len();
    if n < 2 {
        return vec![0.0; n];
    }
    let circle = circle_curvature(values);
    let p = |m: usize| -> [f64; 3] {
        let v = &values[m.min(n - 1)];
        [v[0], v[1], v[2]]
    };
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    // kappa^2 = |d1 x d2|^2 / |d1|^6 = (|d1|^2 |d2|^2 - (d1.d2)^2) / |d1|^6: squares only,
    // one root a segment.
    let kappa2 = |d1: [f64; 3], d2: [f64; 3]| {
        let s1 = dot(d1, d1);
        if s1 > 0.0 {
            ((s1 * dot(d2, d2) - dot(d1, d2).powi(2)) / (s1 * s1 * s1)).max(0.0)
        } else {
            0.0
        }
    };
    let mut tangents = Tangents::new(arc);
    (0..n)
        .map(|j| {
            if j + 1 >= n || arc[j + 1] <= arc[j] {
                return 0.0;
            }
            let rough = circle[j].max(circle[j + 1]);
            if rough * (arc[j + 1] - arc[j]) < PRECISE_TURN_RAD {
                return rough;
            }
            let ((a1, b1), (a2, b2)) = tangents.around(j);
            let (p0, p1, p2, p3) = (p(j.saturating_sub(1)), p(j), p(j + 1), p(j + 2));
            let (before, d, after) = (sub(p1, p0), sub(p2, p1), sub(p3, p2));
            let comb = |x: f64, u: [f64; 3], y: f64, v: [f64; 3]| -> [f64; 3] {
                std::array::from_fn(|c| x * u[c] + y * v[c])
            };
            let m1 = comb(a1, before, b1, d);
            let m2 = comb(a2, d, b2, after);
            let lin = |x: f64, y: f64, z: f64| -> [f64; 3] {
                std::array::from_fn(|c| x * d[c] + y * m1[c] + z * m2[c])
            };
            let at_start = kappa2(m1, lin(6.0, -4.0, -2.0));
            let at_middle = kappa2(lin(1.5, -0.25, -0.25), lin(0.0, -1.0, 1.0));
            let at_end = kappa2(m2, lin(-6.0, 2.0, 4.0));
            at_start.max(at_middle).max(at_end).sqrt()
        })
        .collect()
}

/// The turn over a base segment below which [`segment_curvature`] takes the circles
/// through its ends, rad.
pub const PRECISE_TURN_RAD: f64 = 0.02;

/// The curvature of the circle through each base sample and its neighbours, 1/mm (0 at the
/// ends and where two coincide): 2 |a x b| / (|a| |b| |a + b|) of the chords a and b.
fn circle_curvature(values: &[[f64; 7]]) -> Vec<f64> {
    let n = values.len();
    let p = |m: usize| -> [f64; 3] { [values[m][0], values[m][1], values[m][2]] };
    (0..n)
        .map(|m| {
            if m == 0 || m + 1 >= n {
                return 0.0;
            }
            let (p0, p1, p2) = (p(m - 1), p(m), p(m + 1));
            let a: [f64; 3] = std::array::from_fn(|c| p1[c] - p0[c]);
            let b: [f64; 3] = std::array::from_fn(|c| p2[c] - p1[c]);
            let ab: [f64; 3] = std::array::from_fn(|c| a[c] + b[c]);
            let cross = [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ];
            let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            let den = norm(a) * norm(b) * norm(ab);
            if den > 0.0 {
                2.0 * norm(cross) / den
            } else {
                0.0
            }
        })
        .collect()
}

/// The tangent dP/dx at base sample m as weights of the chords before and after it,
/// dP/dx = alpha (P_m - P_(m-1)) + beta (P_(m+1) - P_m), with the chords' spans a and b in
/// the parameter x (arc length, or the cascade's sample index): alpha = b / (a (a + b)),
/// beta = a / (b (a + b)) (one-sided where a chord has no span). Each is computed once as
/// the output walks the base forward: the segment last asked for keeps its ends' weights,
/// and the next segment takes its start's from that one's end.
struct Tangents<'a> {
    /// The parameter x at each base sample.
    x: &'a [f64],
    /// The segment last asked for, its ends' weights, and those times its span.
    kept: (usize, [(f64, f64); 2], Around),
}

/// The weights at both ends of a segment, each times the segment's span.
type Around = ((f64, f64), (f64, f64));

impl<'a> Tangents<'a> {
    fn new(x: &'a [f64]) -> Self {
        Self {
            x,
            kept: (usize::MAX, [(0.0, 0.0); 2], ((0.0, 0.0), (0.0, 0.0))),
        }
    }

    /// The weights at both ends of segment j (its end clamped to the last sample), each
    /// times the segment's span.
    #[inline(always)]
    fn around(&mut self, j: usize) -> Around {
        let (kept_j, kept_ends, kept_around) = self.kept;
        if kept_j == j {
            return kept_around;
        }
        let end = (j + 1).min(self.x.len() - 1);
        let start = if kept_j != usize::MAX && kept_j + 1 == j {
            kept_ends[1]
        } else {
            self.at(j)
        };
        let stop = self.at(end);
        let d = self.x[end] - self.x[j];
        let around = ((start.0 * d, start.1 * d), (stop.0 * d, stop.1 * d));
        self.kept = (j, [start, stop], around);
        around
    }

    fn at(&self, m: usize) -> (f64, f64) {
        let last = self.x.len() - 1;
        let (a, b) = (
            self.x[m] - self.x[m.saturating_sub(1)],
            self.x[(m + 1).min(last)] - self.x[m],
        );
        match (a > 0.0, b > 0.0) {
            (true, true) => {
                let r = 1.0 / (a * b * (a + b));
                (b * b * r, a * a * r)
            }
            (false, true) => (0.0, 1.0 / b),
            (true, false) => (1.0 / a, 0.0),
            (false, false) => (0.0, 0.0),
        }
    }
}

/// Output samples finished a block at a time by [`make_samples`]: the walk's values of a
/// block are stored first, then finished in a short loop, where the square roots and
/// divisions of consecutive samples overlap. In one long loop each sample waited on its
/// own (in `perf`, an eighth of the walk's time fell on the instruction after the
/// quaternion's square root).
const BLOCK: usize = 32;

/// Unit, hemisphere-continuous samples with their speed and region, from the filtered
/// values and their (fractional) positions in the base, in base samples, written into
/// `out`: samples `from..from + out.len()`, `values` starting one before `from` (that one
/// only gives the first speed) unless `from` is 0. Returns the largest | |q| - 1 |.
#[multiversion::multiversion(targets("x86_64+avx512f", "x86_64+avx2"))]
fn make_samples<V: Values>(
    mut values: V,
    from: usize,
    base_zone: &[Option<usize>],
    ts: f64,
    out: &mut Slots<'_, Sample>,
) -> Result<f64, PlanError> {
    let mut max_quat_norm_error: f64 = 0.0;
    // The sample before's unit quaternion as normalised, and whether it was negated.
    let mut prev_q: Option<([f64; 4], bool)> = None;
    let per_mm = 1.0 / (ts * 1000.0);
    let mut block = [([0.0; 7], 0.0); BLOCK];
    let mut prev_pos = if from > 0 && values.fill(&mut block[..1]) == 1 {
        let v = block[0].0;
        Some([v[0], v[1], v[2]])
    } else {
        None
    };
    let mut written = 0;
    while out.left() > 0 {
        let want = out.left().min(BLOCK);
        let got = values.fill(&mut block[..want]);
        for (v, j) in &block[..got] {
            let k = from + written;
            written += 1;
            if v.iter().any(|x| !x.is_finite()) {
                return Err(PlanError::NotFinite { sample: k });
            }
            let raw_q = [v[3], v[4], v[5], v[6]];
            let norm = hemisphere::dot(raw_q, raw_q).sqrt();
            max_quat_norm_error = max_quat_norm_error.max((norm - 1.0).abs());
            let unit = raw_q.map(|x| x * (1.0 / norm));
            let flip = prev_q.is_some_and(|(p, flipped)| hemisphere::flips(p, flipped, unit));
            prev_q = Some((unit, flip));
            let q = if flip { unit.map(|x| -x) } else { unit };
            let pos_mm = [v[0], v[1], v[2]];
            let speed_m_s = prev_pos.map_or(0.0, |p| via_points::dist(p, pos_mm) * per_mm);
            prev_pos = Some(pos_mm);
            let zone = base_zone[((j + 0.5) as usize).min(base_zone.len() - 1)];
            out.push(Sample {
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
        if got < want {
            break;
        }
    }
    // Fewer filtered values than samples: the output's [`Filling::finish`] refuses it.
    Ok(max_quat_norm_error)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A base, its arc, a timing along it and the base samples' zones.
    struct Case {
        base: Vec<[f64; 7]>,
        arc: Vec<f64>,
        timing: time_law::Timing,
        zone: Vec<Option<usize>>,
    }

    impl Case {
        fn base(&self) -> Base<'_> {
            Base {
                values: &self.base,
                arc: &self.arc,
                index: None,
                zone: &self.zone,
            }
        }
    }

    /// A base turning about z while it climbs a helix, its arc, and a timing whose samples
    /// fall between base samples, with a stretch whose turn arc lags its own arc (as a slow
    /// zone's does) and one where the quaternion's sign flips between base samples.
    fn base_and_timing() -> Case {
        let base: Vec<[f64; 7]> = (0..3000)
            .map(|i| {
                let a = i as f64 * 0.01;
                let h = 0.5 * a.sin();
                let sign = if (1800..2100).contains(&i) { -1.0 } else { 1.0 };
                [
                    100.0 * a.cos(),
                    100.0 * a.sin(),
                    3.0 * a,
                    sign * h.cos(),
                    0.0,
                    0.0,
                    sign * h.sin(),
                ]
            })
            .collect();
        let arc = crate::planner::arc::polygonal_arc_of(base.iter().map(|v| [v[0], v[1], v[2]]));
        let length = arc[arc.len() - 1];
        let n = 4321;
        let s_mm: Vec<f64> = (0..n)
            .map(|k| length * (k as f64 / (n - 1) as f64).powf(1.1))
            .collect();
        let turn_mm = s_mm
            .iter()
            .map(|s| {
                if (900.0..1400.0).contains(s) {
                    s - 0.3 * (s - 900.0)
                } else {
                    *s
                }
            })
            .collect();
        let zone = (0..base.len())
            .map(|i| (i / 500 % 2 == 1).then_some(i / 1000))
            .collect();
        let timing = time_law::Timing {
            s_mm,
            turn_mm,
            end_ramp_s: 0.0,
            departures: Vec::new(),
            sections: Vec::new(),
        };
        Case {
            base,
            arc,
            timing,
            zone,
        }
    }

    /// Every value a source gives, a block at a time.
    fn every_value(mut values: impl Values) -> Vec<([f64; 7], f64)> {
        let (mut out, mut block) = (Vec::new(), [([0.0; 7], 0.0); BLOCK]);
        loop {
            let got = values.fill(&mut block);
            out.extend_from_slice(&block[..got]);
            if got < BLOCK {
                return out;
            }
        }
    }

    fn bits(samples: &[Sample]) -> Vec<u64> {
        samples
            .iter()
            .flat_map(|s| {
                let mut v: Vec<f64> = vec![s.t_s, s.speed_m_s];
                v.extend(s.pos_mm);
                v.extend(s.quat);
                v.push(s.zone.map_or(-1.0, |z| z as f64));
                v
            })
            .map(f64::to_bits)
            .collect()
    }

    #[test]
    fn two_halves_give_the_bits_of_one_walk() {
        let case = base_and_timing();
        let (base, timing) = (case.base(), &case.timing);
        let n = timing.s_mm.len();
        let (one, e1) = samples_split_at(&base, Some(timing), 0.002, n).unwrap();
        assert_eq!(one.len(), n);
        let on_one_hemisphere = |s: &[Sample]| {
            s.windows(2)
                .all(|w| hemisphere::dot(w[0].quat, w[1].quat) > 0.0)
        };
        assert!(on_one_hemisphere(&one));
        // Splits at the start, in the lagging stretch, among flipped quaternions, at the end.
        for split in [1, 2, n / 4, n / 3, n / 2, 2 * n / 3, n - 1] {
            let (two, e2) = samples_split_at(&base, Some(timing), 0.002, split).unwrap();
            assert_eq!(bits(&two), bits(&one), "split at {split}");
            assert_eq!(e2.to_bits(), e1.to_bits());
        }
        // The raw path: the base itself, in halves.
        let (one, _) = samples_split_at(&base, None, 0.002, base.values.len()).unwrap();
        let (two, _) = samples_split_at(&base, None, 0.002, 1999).unwrap();
        assert_eq!(bits(&two), bits(&one));
        // The hemisphere is continuous across the flipped stretch and the split.
        assert!(on_one_hemisphere(&one));
    }

    #[test]
    fn a_thinned_base_gives_the_dense_base_s_samples_and_a_smooth_turn() {
        let Case {
            base,
            arc,
            timing,
            zone,
        } = base_and_timing();
        let dense = Base {
            values: &base[..1800],
            arc: &arc[..1800],
            index: None,
            zone: &zone[..1800],
        };
        // Every fifth sample but for a dense stretch and the ends, as the planner keeps a
        // slow zone's.
        let keep: Vec<usize> = (0..1800)
            .filter(|j| j % 5 == 0 || (700..900).contains(j) || !(50..1750).contains(j))
            .collect();
        let pick = |i: usize| base[i];
        let values: Vec<[f64; 7]> = keep.iter().map(|&j| pick(j)).collect();
        // The dense arcs of the kept samples: the same s then names the same point, up to
        // the interpolation (the planner's own polygonal arc of a thinned base is shorter
        // by (kappa h)^2 / 24, 1e-4 on this tight helix).
        let thin_arc: Vec<f64> = keep.iter().map(|&j| arc[j]).collect();
        let thin_zone: Vec<Option<usize>> = keep.iter().map(|&j| zone[j]).collect();
        let index: Vec<f64> = keep.iter().map(|&j| j as f64).collect();
        let length = thin_arc[thin_arc.len() - 1].min(arc[1799]);
        let n = 3000;
        let s_mm: Vec<f64> = (0..n).map(|k| length * k as f64 / (n - 1) as f64).collect();
        let timing = time_law::Timing {
            turn_mm: s_mm.clone(),
            s_mm,
            ..timing
        };
        let (a, _) = samples(&dense, Some(&timing), 0.002).unwrap();
        let thinned = |index| Base {
            values: &values,
            arc: &thin_arc,
            index,
            zone: &thin_zone,
        };
        let (b, _) = samples(&thinned(Some(&index)), Some(&timing), 0.002).unwrap();
        // Past the first and last base intervals, where uniform Catmull-Rom repeats the end
        // sample and the Hermite takes the one-sided chord.
        for (x, y) in a.iter().zip(&b).skip(5).take(n - 10) {
            let d = (0..4)
                .map(|c| (x.quat[c] - y.quat[c]).abs())
                .fold(0.0, f64::max);
            assert!(d < 1e-5, "quaternions {d} apart at {}", x.t_s);
            assert!(via_points::dist(x.pos_mm, y.pos_mm) < 1e-3, "at {}", x.t_s);
        }
        // The turn's rate changes smoothly across the density changes (700 and 900) as in
        // the dense base; in uniform Catmull-Rom the uneven nodes would step it.
        let worst_step = |s: &[Sample]| {
            let rate: Vec<f64> = s
                .windows(2)
                .map(|w| super::super::metrics::rotation_angle(w[0].quat, w[1].quat))
                .collect();
            let top = rate.iter().copied().fold(0.0, f64::max);
            rate[20..rate.len() - 20]
                .windows(2)
                .map(|r| (r[1] - r[0]).abs() / top)
                .fold(0.0, f64::max)
        };
        let smooth = worst_step(&a);
        assert!(
            worst_step(&b) < 2.0 * smooth,
            "turn rate steps by {}",
            worst_step(&b)
        );
        let (c, _) = samples(&thinned(None), Some(&timing), 0.002).unwrap();
        assert!(
            worst_step(&c) > 10.0 * smooth,
            "the test sees the uneven nodes"
        );
    }

    /// The textbook cubic Hermite of [`hermite_weights`], its tangents straight from their
    /// definition: dP/dx at m = alpha (P_m - P_(m-1)) + beta (P_(m+1) - P_m).
    fn hermite_by_definition(base: &[[f64; 7]], x: &[f64], j: usize, t: f64, c: usize) -> f64 {
        let last = base.len() - 1;
        let at = |m: usize| base[m.min(last)][c];
        let slope = |m: usize| {
            let (lo, hi) = (m.saturating_sub(1), (m + 1).min(last));
            let (a, b) = (x[m] - x[lo], x[hi] - x[m]);
            let (d0, d1) = (at(m) - at(lo), at(hi) - at(m));
            match (a > 0.0, b > 0.0) {
                (true, true) => (b / (a * (a + b))) * d0 + (a / (b * (a + b))) * d1,
                (false, true) => d1 / b,
                (true, false) => d0 / a,
                (false, false) => 0.0,
            }
        };
        let end = (j + 1).min(last);
        let d = x[end] - x[j];
        let (t2, t3) = (t * t, t * t * t);
        (2.0 * t3 - 3.0 * t2 + 1.0) * at(j)
            + (t3 - 2.0 * t2 + t) * d * slope(j)
            + (3.0 * t2 - 2.0 * t3) * at(end)
            + (t3 - t2) * d * slope(end)
    }

    #[test]
    fn the_walk_s_positions_are_the_hermite_by_its_definition_in_every_segment() {
        // Uneven spacing, a repeated sample (a chord of no span, as at rest), and a walk
        // that starts in the first segment, stays in segments, steps one and jumps several.
        let mut x = vec![0.0, 0.5, 0.5];
        for i in 3..400 {
            x.push(x[i - 1] + 0.5 + (i as f64 * 0.7).sin().abs());
        }
        let base: Vec<[f64; 7]> = x
            .iter()
            .map(|&s| {
                let a = s * 0.01;
                [
                    900.0 + 100.0 * a.cos(),
                    100.0 * a.sin(),
                    0.1 * s,
                    1.0,
                    0.0,
                    0.0,
                    0.0,
                ]
            })
            .collect();
        let length = x[x.len() - 1];
        let s_mm: Vec<f64> = (0..1500)
            .map(|k| length * (k as f64 / 1499.0).powf(1.3))
            .chain([length * 0.6, length * 0.9, length])
            .collect();
        let mut sorted = s_mm.clone();
        sorted.sort_by(f64::total_cmp);
        let timing = time_law::Timing {
            turn_mm: sorted.clone(),
            s_mm: sorted,
            end_ramp_s: 0.0,
            departures: Vec::new(),
            sections: Vec::new(),
        };
        let zone = vec![None; base.len()];
        let b = Base {
            values: &base,
            arc: &x,
            index: None,
            zone: &zone,
        };
        let mut worst: f64 = 0.0;
        for (v, place) in every_value(warp(&b, &timing, 0)) {
            let (j, t) = (place.floor() as usize, place.fract());
            let (j, t) = if j + 1 >= base.len() {
                (j - 1, 1.0)
            } else {
                (j, t)
            };
            for c in 0..3 {
                let expected = hermite_by_definition(&base, &x, j, t, c);
                worst = worst.max((v[c] - expected).abs());
            }
        }
        assert!(worst < 1e-9, "positions {worst} mm from the definition");
    }

    #[test]
    fn a_non_finite_value_is_reported_at_its_sample_in_either_half() {
        let mut case = base_and_timing();
        case.base[2500][4] = f64::NAN;
        for split in [case.base.len(), 1000, 2400, 2600] {
            let e = samples_split_at(&case.base(), None, 0.002, split).unwrap_err();
            assert_eq!(e, PlanError::NotFinite { sample: 2500 }, "split at {split}");
        }
    }
}
