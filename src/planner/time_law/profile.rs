//! The speed profile v(s): the lowest of the process speed (section by section), the zones'
//! ramps, the dips (corners, slower sections) and the start and stop ramps. Every ramp's
//! tangential acceleration leaves room for the centripetal one the path's curvature asks
//! along it, so that the two together stay within the tool's limit ([`Profile::ramp`]).

use super::max_tree::MaxTree;
use super::ramp::{Dip, Ramp};
use super::{Law, ZoneSpan};

/// The share of the tool's acceleration limit the centripetal acceleration v^2 kappa may
/// take anywhere (`corners` holds it); the tangential one then has at least
/// sqrt(1 - 0.9^2) = 0.44 of the limit where the path turns hardest.
pub const CENTRIPETAL_SHARE: f64 = 0.9;

/// What the centripetal acceleration of a ramp's bends is taken at, over its estimate
/// ([`Profile::fits`]): the samples' second differences read the curvature between the
/// checked stretches' bounds and the base's chords, a few parts in a thousand above it.
pub const FIT_MARGIN: f64 = 0.99;

/// Nodes of the time law inside each ramp ([`Profile::ramp_nodes`]).
pub const RAMP_NODES: usize = 12;

/// Stretches a ramp is checked on ([`Profile::fits`]).
pub const RAMP_CHECKS: usize = 24;

/// A walk's place among the sections, zones and dips (queries at increasing arcs).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Cursor {
    section: usize,
    zone: usize,
}

/// What bounds a dip, for the report.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum DipCause {
    Corner,
    SpeedChange,
    /// The law's outside limits ([`super::Law::limits`]).
    Joints,
}

pub(super) struct Profile<'a> {
    pub law: &'a Law<'a>,
    pub length_mm: f64,
    /// From rest to the first section's speed, and (mirrored) from the last one's to rest.
    pub start: Ramp,
    pub stop: Ramp,
    /// Each zone's ramp in (from the speed before it to its own) and out (from the speed
    /// after it to its own, mirrored).
    pub zone_ramps: Vec<(Ramp, Ramp)>,
    /// Sorted by where their reach starts.
    pub dips: Vec<(Dip, DipCause)>,
    /// The corners' pieces, in path order (`corners::pieces`).
    pub pieces: Vec<Piece>,
    /// The law's curvature per base segment, for range maxima.
    pub curvature: MaxTree,
    /// The outside limits' weights b and c per base segment, for range maxima (None: no
    /// limits).
    pub weights: Option<(MaxTree, MaxTree)>,
}

impl<'a> Profile<'a> {
    /// The profile's sections and zones alone: enough for [`Profile::level`], the speed
    /// the path asks before its corners.
    pub fn asking(law: &'a Law<'a>) -> Self {
        let length_mm = law.arc_mm.last().copied().unwrap_or(0.0);
        let first = law.sections.first().map_or(0.0, |s| s.speed_mm_s);
        let last = law.sections.last().map_or(0.0, |s| s.speed_mm_s);
        let mut p = Profile {
            law,
            length_mm,
            start: Ramp::new(0.0, first, law.end_accel_mm_s2, law.min_end_ramp_s),
            stop: Ramp::new(0.0, last, law.end_accel_mm_s2, law.min_end_ramp_s),
            zone_ramps: Vec::new(),
            dips: Vec::new(),
            pieces: Vec::new(),
            curvature: MaxTree::new(law.curvature_per_mm),
            weights: law.limits.map(|l| {
                (
                    MaxTree::new(&l.accel_weight),
                    MaxTree::new(&l.speed_sq_weight),
                )
            }),
        };
        // The zones' ramps first: the corners are found against the speed they ask.
        p.zone_ramps = law
            .zones
            .iter()
            .map(|z| {
                let (v_in, v_out) = (p.section_speed(z.from_mm), p.section_speed(z.to_mm));
                let a = law.max_accel_mm_s2;
                (
                    p.ramp(v_in, z.speed_mm_s, a, z.min_ramp_s, (z.from_mm, 1.0)),
                    p.ramp(v_out, z.speed_mm_s, a, z.min_ramp_s, (z.to_mm, -1.0)),
                )
            })
            .collect();
        p
    }

    /// A ramp from `v1` to `v2` whose tangential acceleration, with the centripetal one of
    /// the path along it, stays within `a_max`: sqrt(a_t^2 + (v^2 kappa)^2) <= a_max at
    /// every point of it ([`Profile::fits`]). Its `v1` end lies at arc `at`, and it runs
    /// forward from there (`dir` 1) or backward (-1). The ramp is tried at `a_max` and made
    /// gentler until it fits (a longer ramp may reach a sharper bend, so each try is
    /// checked where it lies), or set to the floor sqrt(1 - share^2) a_max that any bend
    /// leaves, v^2 kappa being at most [`CENTRIPETAL_SHARE`] a_max anywhere ([`corners`]).
    ///
    /// With outside limits, each try also keeps b |a_t| + c v^2 within 1 on every stretch
    /// ([`Profile::fits`]); a joint turning fast along the arc can ask a ramp far gentler
    /// than the tool's floor, so the tries go on down to a hundredth of `a_max`.
    pub fn ramp(&self, v1: f64, v2: f64, a_max: f64, t_min: f64, (at, dir): (f64, f64)) -> Ramp {
        let mut a = a_max;
        let tries = if self.weights.is_some() { 64 } else { 24 };
        for _ in 0..tries {
            let r = Ramp::new(v1, v2, a, t_min);
            if self.fits(&r, (at, dir), a_max) {
                return r;
            }
            a *= 0.93;
        }
        let floor = (1.0 - CENTRIPETAL_SHARE * CENTRIPETAL_SHARE).sqrt() * a_max;
        Ramp::new(v1, v2, floor.min(a), t_min)
    }

    /// Whether ramp `r`, its `v1` end at arc `at` and running in direction `dir`, keeps
    /// sqrt(a_t^2 + (v^2 kappa)^2) within `a_max`, checked on [`RAMP_CHECKS`] stretches of
    /// it, each with its own largest speed, tangential acceleration and curvature: a bound
    /// of every point, not a sample. Where the ramp runs faster than the corner pieces
    /// covering a stretch, a piece holds the speed there and the ramp is not followed:
    /// the stretch is not the ramp's to check. Elsewhere, where the ramp is followed, its
    /// speed is within the bends' bound, so v^2 kappa is at most its share of `a_max`.
    fn fits(&self, r: &Ramp, (at, dir): (f64, f64), a_max: f64) -> bool {
        let bent = !self.law.curvature_per_mm.is_empty();
        if !(bent || self.weights.is_some()) || r.t <= 0.0 {
            return true;
        }
        let dv = (r.v2 - r.v1).abs();
        let peak_tangential = 1.5 * dv / r.t;
        let tangential = |tau: f64| 6.0 * dv / r.t * tau * (1.0 - tau);
        let n = RAMP_CHECKS;
        (0..n).all(|i| {
            let (t0, t1) = (i as f64 / n as f64, (i + 1) as f64 / n as f64);
            let (d0, d1) = (r.distance(t0), r.distance(t1));
            let a_t = if t0 <= 0.5 && t1 >= 0.5 {
                peak_tangential
            } else {
                tangential(t0).max(tangential(t1))
            };
            let (v0, v1) = (r.speed_after(d0), r.speed_after(d1));
            let (x0, x1) = (at + dir * d0, at + dir * d1);
            let (lo, hi) = (x0.min(x1), x0.max(x1));
            if held_below(&self.pieces, lo, hi, v0.min(v1)) {
                return true;
            }
            let v = v0.max(v1);
            let a_n = (v * v * max_curvature(self, lo, hi)).min(CENTRIPETAL_SHARE * a_max);
            // The curvature read by the samples' second differences, a little above the
            // bound of the base's cubic; the ramp's own peak already has its margin.
            let a_n = a_n / FIT_MARGIN;
            // The acceleration dv/dt: its sign is the ramp's rise along its direction.
            let sign = dir * (r.v2 - r.v1).signum();
            let a_low = tangential(t0).min(tangential(t1));
            let accel = (sign * a_low, sign * a_t);
            let joints = self.joints_fit((lo, hi), accel, (v0.min(v1), v));
            joints && a_t * a_t + a_n * a_n <= a_max * a_max
        })
    }

    /// Whether the law's outside limits hold over arcs `lo..=hi` for every acceleration
    /// dv/dt between `accel.0` and `accel.1` and every speed between `speed.0` and
    /// `speed.1`: first by the largest weights over the base segments there,
    /// b_max |a| + c_max v^2 <= 1, and where that fails, term by term at the limits' points
    /// there, |b a + c v^2| <= 1 at the four corners of the range (it is linear in a and in
    /// v^2). A speed that alone takes more than [`CENTRIPETAL_SHARE`] of a term (where the
    /// limits set no top speed, on the technological path) counts at that share, so that the
    /// ramp keeps to the rest.
    fn joints_fit(&self, (lo, hi): (f64, f64), accel: (f64, f64), speed: (f64, f64)) -> bool {
        let (Some((b, c)), Some(limits)) = (&self.weights, self.law.limits) else {
            return true;
        };
        let (first, last) = segments_over(self.law.arc_mm, lo, hi);
        let a_top = accel.0.abs().max(accel.1.abs());
        let share = CENTRIPETAL_SHARE;
        let v2 = [speed.0 * speed.0, speed.1 * speed.1];
        if b.max(first, last) * a_top + (c.max(first, last) * v2[1]).min(share) <= FIT_MARGIN {
            return true;
        }
        let points = limits.points;
        let Some((first, last)) = points.points_over(lo, hi) else {
            return true;
        };
        (first..=last).all(|i| {
            points.terms_at(i).iter().all(|[b, c]| {
                [accel.0, accel.1].iter().all(|a| {
                    v2.iter().all(|w| {
                        let f = b * a + (c * w).clamp(-share, share);
                        f.abs() <= FIT_MARGIN
                    })
                })
            })
        })
    }

    /// Arcs inside every ramp (start, stop, zones', dips'), [`RAMP_NODES`] a ramp evenly in
    /// its time, for the time law's nodes: a ramp shorter than the base's spacing (a slow
    /// weld's start ramp is a tenth of a millimetre) would otherwise fall between two nodes,
    /// and the inversion's cubic would stretch it over the whole gap.
    pub fn ramp_nodes(&self) -> Vec<f64> {
        let mut out = Vec::new();
        let lay = |out: &mut Vec<f64>, r: &Ramp, at: f64, dir: f64| {
            for i in 1..RAMP_NODES {
                out.push(at + dir * r.distance(i as f64 / RAMP_NODES as f64));
            }
            out.push(at + dir * r.length());
        };
        lay(&mut out, &self.start, 0.0, 1.0);
        lay(&mut out, &self.stop, self.length_mm, -1.0);
        for (z, (r_in, r_out)) in self.law.zones.iter().zip(&self.zone_ramps) {
            let (from, to) = self.ramped_span(z, r_in);
            lay(&mut out, r_in, from, 1.0);
            lay(&mut out, r_out, to, -1.0);
        }
        for (d, _) in &self.dips {
            out.extend([d.from_mm, d.to_mm]);
            if let Some(r) = &d.before {
                lay(&mut out, r, d.from_mm, -1.0);
            }
            if let Some(r) = &d.after {
                lay(&mut out, r, d.to_mm, 1.0);
            }
        }
        out.retain(|x| *x > 0.0 && *x < self.length_mm);
        out
    }

    /// The highest speed the path asks anywhere: of its sections and zones.
    pub fn top_speed(&self) -> f64 {
        let sections = self.law.sections.iter().map(|s| s.speed_mm_s);
        let zones = self.law.zones.iter().map(|z| z.speed_mm_s);
        sections.chain(zones).fold(0.0, f64::max)
    }

    /// The process speed of the section holding arc `s`.
    pub fn section_speed(&self, s: f64) -> f64 {
        let sections = self.law.sections;
        let i = sections
            .partition_point(|x| x.from_mm <= s)
            .saturating_sub(1);
        sections.get(i).map_or(0.0, |x| x.speed_mm_s)
    }

    /// Each slower section's dip: its own speed over its stretch, ramps up into a faster
    /// neighbour outside it (to the top speed, [`Profile::top_speed`], as a corner's), so
    /// that a process change holds from its via-point on (or up to it) at the slower of
    /// the two speeds.
    pub(super) fn speed_changes(&self) -> Vec<Dip> {
        let sections = self.law.sections;
        let a = self.law.max_accel_mm_s2;
        let t_min = self.law.min_ramp_s;
        (0..sections.len())
            .filter_map(|k| {
                let v = sections[k].speed_mm_s;
                let from = sections[k].from_mm;
                let to = sections.get(k + 1).map_or(self.length_mm, |x| x.from_mm);
                let top = self.top_speed();
                let faster = |n: Option<f64>| n.filter(|n| *n > v).map(|_| top);
                let before = faster(k.checked_sub(1).map(|i| sections[i].speed_mm_s))
                    .map(|n| self.ramp(v, n, a, t_min, (from, -1.0)));
                let after = faster(sections.get(k + 1).map(|n| n.speed_mm_s))
                    .map(|n| self.ramp(v, n, a, t_min, (to, 1.0)));
                (before.is_some() || after.is_some()).then_some(Dip {
                    from_mm: from,
                    to_mm: to,
                    speed_mm_s: v,
                    before,
                    after,
                })
            })
            .collect()
    }

    /// The speed the path asks at arc `s` before corners, speed changes and the end ramps:
    /// the section's process speed, or inside a zone the zone's ramps.
    pub fn level(&self, s: f64, cur: &mut Cursor) -> f64 {
        let sections = self.law.sections;
        while cur.section + 1 < sections.len() && sections[cur.section + 1].from_mm <= s {
            cur.section += 1;
        }
        let zones = self.law.zones;
        while cur.zone < zones.len() && s > zones[cur.zone].to_mm {
            cur.zone += 1;
        }
        match zones.get(cur.zone) {
            Some(z) if s >= z.from_mm => {
                // The ramp in from the zone's start and the ramp out to its end (mirrored):
                // whichever is nearer the speed outside the zone holds.
                let (r_in, r_out) = &self.zone_ramps[cur.zone];
                let (from, to) = self.ramped_span(z, r_in);
                let (into, out) = (r_in.speed_after(s - from), r_out.speed_after(to - s));
                if z.speed_mm_s <= r_in.v1 {
                    into.max(out)
                } else {
                    into.min(out)
                }
            }
            _ => sections.get(cur.section).map_or(0.0, |x| x.speed_mm_s),
        }
    }

    /// The speed at each of the increasing arcs `xs`: the lowest of [`Profile::level`],
    /// the dips and the end ramps. Each dip is laid on the arcs from its stretch outwards,
    /// slowest dips first, and its ramp stops where it no longer lowers what is there: a
    /// ramp only rises away from its stretch, and what lies further out was lowered by a
    /// slower dip whose ramp (all of them within the tool's acceleration) takes over there,
    /// so the speed stays one of them everywhere, continuous at each hand-over. Without
    /// the stop, a part with thousands of corners, each ramp a metre long, laid every
    /// ramp over every node (seconds a plan).
    pub fn speeds(&self, xs: &[f64]) -> Vec<f64> {
        let mut cur = Cursor::default();
        let mut v: Vec<f64> = xs
            .iter()
            .map(|&s| self.ends(s, self.level(s, &mut cur)))
            .collect();
        let mut order: Vec<&Dip> = self.dips.iter().map(|(d, _)| d).collect();
        order.sort_by(|a, b| a.speed_mm_s.total_cmp(&b.speed_mm_s));
        for dip in order {
            let (lo, hi) = dip.reach();
            let first = xs.partition_point(|x| *x < dip.from_mm);
            let mut j = first;
            while j < xs.len() && xs[j] <= dip.to_mm {
                v[j] = v[j].min(dip.speed_mm_s);
                j += 1;
            }
            let mut taus = (1.0, 0.0);
            while j < xs.len() && xs[j] <= hi {
                let d = dip.speed_near(xs[j], &mut taus);
                if d >= v[j] {
                    break;
                }
                v[j] = d;
                j += 1;
            }
            let mut k = first;
            while k > 0 && xs[k - 1] >= lo {
                k -= 1;
                let d = dip.speed_near(xs[k], &mut taus);
                if d >= v[k] {
                    break;
                }
                v[k] = d;
            }
        }
        v
    }

    /// `v` bounded by the start and stop ramps at arc `s`.
    pub fn ends(&self, s: f64, mut v: f64) -> f64 {
        let (from_start, to_stop) = (s, self.length_mm - s);
        if from_start < self.start.length() {
            v = v.min(self.start.speed_after(from_start));
        }
        if to_stop < self.stop.length() {
            v = v.min(self.stop.speed_after(to_stop));
        }
        v
    }

    /// Where zone `z`'s ramp in starts and its ramp out ends. A zone slower than the speed
    /// before it ramps over its own span. A zone faster ramps only where the end ramps have
    /// reached their speed: the start ramp stops bounding the speed at its end, so a faster
    /// zone's ramp begun earlier would be met at its higher speed in one sample (a step of
    /// 15 m/s^2 on a random part, seed 777). Begun where the start ramp ends, it takes over
    /// with no acceleration, as the smoothsteps meet; the same before the stop ramp. A
    /// faster zone inside an end ramp then runs at the section's speed.
    fn ramped_span(&self, z: &ZoneSpan, r_in: &Ramp) -> (f64, f64) {
        if z.speed_mm_s <= r_in.v1 {
            return (z.from_mm, z.to_mm);
        }
        (
            z.from_mm.max(self.start.length()),
            z.to_mm.min(self.length_mm - self.stop.length()),
        )
    }

    /// Time the start ramp takes to cover `d` mm from rest, s.
    pub fn start_time(&self, d: f64) -> f64 {
        self.start.time_at(d)
    }

    /// Time the stop ramp takes to cover its last `d` mm to rest, s.
    pub fn stop_time(&self, d: f64) -> f64 {
        self.stop.time_at(d)
    }
}

/// A stretch of a corner held at one speed, and the speed its ramps rise to on either side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Piece {
    pub from_mm: f64,
    pub to_mm: f64,
    pub speed_mm_s: f64,
    pub up: f64,
    /// What sets its speed: the bend ([`DipCause::Corner`]) or the outside limits
    /// ([`DipCause::Joints`]).
    pub cause: DipCause,
}

/// The largest curvature of the segments of the base that meet arcs `lo..=hi`, 1/mm (0
/// where the law gives none), from the profile's tree of them.
pub(super) fn max_curvature(profile: &Profile<'_>, lo: f64, hi: f64) -> f64 {
    let arc = profile.law.arc_mm;
    if profile.law.curvature_per_mm.is_empty() || arc.len() < 2 || hi < lo {
        return 0.0;
    }
    let (first, last) = segments_over(arc, lo, hi);
    profile.curvature.max(first, last).max(0.0)
}

/// The base segments (`first..last`) that meet arcs `lo..=hi`.
fn segments_over(arc: &[f64], lo: f64, hi: f64) -> (usize, usize) {
    let first = arc.partition_point(|a| *a < lo).saturating_sub(1);
    let last = arc.partition_point(|a| *a <= hi);
    (first.min(last), last)
}

/// Whether pieces cover all of arcs `lo..=hi`, each slower than `v`: there a ramp at
/// least as fast as `v` is not followed.
pub(super) fn held_below(pieces: &[Piece], lo: f64, hi: f64, v: f64) -> bool {
    let mut i = pieces.partition_point(|p| p.to_mm < lo);
    let mut reached = lo;
    while let Some(p) = pieces.get(i) {
        if p.from_mm > reached || p.speed_mm_s >= v {
            return false;
        }
        reached = p.to_mm;
        if reached >= hi {
            return true;
        }
        i += 1;
    }
    false
}
