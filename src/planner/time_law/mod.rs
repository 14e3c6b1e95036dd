//! Time law: how fast the tool runs along the planned geometry (thesis 3.4 and 4.3, extended).
//!
//! The FIR cascade (3.16)-(3.18) gives the geometry, a uniform cubic B-spline of the control
//! points (Biagiotti and Melchiorri), and, with it, a timing: N samples a knot, which starts
//! and stops with the cascade's velocity step (13.7 m/s^2 on the hood) and, where the thesis
//! splices two frequencies (A.12), changes speed on the technological path itself. Here the
//! geometry is kept and the timing is replaced by a speed profile v(s) along its arc length s,
//! the lowest of a few envelopes ([`profile`]):
//!
//! - the process speed on the technological path, section by section ([`Section`]): the
//!   speed asked in mm/s, or the thesis's cruise, the B-spline's speed at N_tech samples a knot
//!   over equally spaced points (3.28): the resampled spacing over N_tech Ts;
//! - where a section is slower than its neighbour, a dip: the slower speed over its whole
//!   section, ramps up into the faster neighbour outside it ([`ramp::Dip`]);
//! - in re-orientation zone r, the zone's speed v_r = v_c N_tech / N_r (the thesis's slower
//!   filter frequency, 4.3, v_c the process speed where the zone starts), reached by a ramp
//!   that starts where the zone starts and left by a ramp that ends where the zone ends, so
//!   that every change of speed happens inside the zone (a zone too short for both turns
//!   where the two ramps cross); a zone faster than the process speed (a faster filter
//!   there) ramps only where the end ramps have reached theirs;
//! - at corners, where the path bends so hard that the centripetal acceleration would take
//!   more than its share of the tool's limit, a dip at the speed the bend allows
//!   ([`corners`]);
//! - at the two ends, a ramp from rest and back to rest, at their own a_max where it is
//!   lower (`Params::end_ramp_accel`).
//!
//! Every ramp is a smoothstep in time ([`ramp::Ramp`]): speed and acceleration continuous,
//! peak acceleration 1.5 |v2 - v1| / T, bounded jerk 6 |v2 - v1| / T^2, with
//! T = max(1.5 |v2 - v1| / a_t, T_min), T_min one period of the slower filter (a speed change
//! at least as gentle as the cascade's own), and a_t the tangential acceleration the bends
//! along the ramp leave: sqrt(a_max^2 - (v^2 kappa)^2). A lower envelope of such ramps never
//! accelerates faster than its ramps do, since at each s one of them is followed, and
//! the centripetal acceleration v^2 kappa is held within its share of a_max everywhere by
//! the corners' dips: together, the tool's acceleration stays within a_max.
//!
//! What is exact, and why: the samples are placed at the arc length s(k Ts) of this profile,
//! from t(s) = integral ds / v(s) (Simpson on the base samples; in closed form on the end
//! ramps, where v = 0) inverted by cubic Hermite interpolation with s' = v. The tool speed
//! on the technological path is then the process speed at every sample away from the ramps
//! and the corners, whatever the B-spline's own speed does, and the speed change between two
//! samples is a triangle-weighted mean of the acceleration over 2 Ts, so it never exceeds
//! a_t Ts. Exactness in arc length rather than in the cascade's sample times is what a
//! sealing bead needs: its cross-section follows the speed. Positions between base samples
//! are interpolated along the base by a cubic (its samples lie 0.01-0.3 mm apart), so the
//! chord of a step equals the arc the law asked for to parts per million.

mod corners;
mod max_tree;
mod profile;
mod ramp;
mod turn;

pub use corners::{MIN_CORNER_SPEED_MM_S, bound as bend_bound};
pub use profile::CENTRIPETAL_SHARE;
pub use ramp::ACCEL_MARGIN;

use super::path_limits::SegmentLimits;
use profile::{Cursor, DipCause, Profile};
use ramp::Dip;

/// A re-orientation zone along the base: its arc span (mm) and its plateau speed (mm/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZoneSpan {
    pub from_mm: f64,
    pub to_mm: f64,
    pub speed_mm_s: f64,
    /// Shortest ramp into and out of the zone, s.
    pub min_ramp_s: f64,
    /// Arc a few technological knots before and after the zone, mm (outside
    /// `from_mm..=to_mm`): the orientation there is held up to the zone ([`turn`]).
    pub turn_from_mm: f64,
    pub turn_to_mm: f64,
}

/// The process speed from arc `from_mm` on, up to the next section (mm, mm/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    pub from_mm: f64,
    pub speed_mm_s: f64,
}

/// The inputs of [`solve`].
#[derive(Clone, Copy, Debug)]
pub struct Law<'a> {
    /// Arc length at each base sample, non-decreasing from 0, mm.
    pub arc_mm: &'a [f64],
    /// The process speed along the arc, in order, the first from 0 (at least one).
    pub sections: &'a [Section],
    pub zones: &'a [ZoneSpan],
    /// Curvature bound of the geometry over each base segment (sample j to j + 1), 1/mm;
    /// empty: no corner is slowed for.
    pub curvature_per_mm: &'a [f64],
    /// Limits a model outside the planner sets per base segment (the robot's joints,
    /// [`crate::planner::path_limits`]): a top speed held like a corner's bound, and
    /// b |a| + c v^2 <= 1 on every ramp. None: no such limits.
    pub limits: Option<&'a SegmentLimits<'a>>,
    /// Tool acceleration limit, mm/s^2: the zones' and corners' ramps, and every sample's
    /// tangential and centripetal acceleration together.
    pub max_accel_mm_s2: f64,
    /// Tool acceleration of the start and stop ramps, mm/s^2.
    pub end_accel_mm_s2: f64,
    /// Shortest start and stop ramp, s.
    pub min_end_ramp_s: f64,
    /// Shortest ramp of a corner or a speed change, s (a filter period).
    pub min_ramp_s: f64,
    pub ts_s: f64,
    /// The most samples [`solve`] may return.
    pub max_samples: usize,
}

/// Why the speed leaves the process speed over a stretch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DepartureKind {
    /// The ramp from rest.
    Start,
    /// The ramp to rest.
    Stop,
    /// A bend too tight for the process speed within the tool's acceleration.
    Corner,
    /// A change of the process speed (a via-point's `speed_mm_s`), on the faster side.
    SpeedChange,
    /// A stretch the path's outside limits (the robot's joints) hold below the speed the
    /// path asks ([`Law::limits`]).
    Joints,
}

/// A stretch where the speed leaves the process speed, with what it costs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Departure {
    pub kind: DepartureKind,
    /// Its reach in time, s, and along the base's arc, mm.
    pub from_s: f64,
    pub to_s: f64,
    pub from_mm: f64,
    pub to_mm: f64,
    /// The lowest speed over it, mm/s.
    pub lowest_mm_s: f64,
    /// The time it takes beyond the process speed's, s.
    pub lost_s: f64,
}

/// The time law sampled every Ts: arc length of each sample and what the ramps took.
#[derive(Clone, Debug, PartialEq)]
pub struct Timing {
    /// Arc length along the base at each output sample, mm: 0 first, the base's length last.
    pub s_mm: Vec<f64>,
    /// Arc along the base at which each output sample takes its orientation, mm: its own
    /// arc, except in a zone slower than the speed around it, where the zone's turn is moved
    /// off its speed ramps ([`turn`]).
    pub turn_mm: Vec<f64>,
    /// Duration of the longer of the start and stop ramps, s.
    pub end_ramp_s: f64,
    /// Where the speed leaves the process speed: the end ramps, then the corners and speed
    /// changes in path order (overlapping ones as one).
    pub departures: Vec<Departure>,
    /// When each section's process speed starts, s, and the speed, mm/s.
    pub sections: Vec<(f64, f64)>,
}

/// The speed the path asks at each base sample before its corners (the process speed,
/// the zones' ramps, the start and stop ramps), and the bound its bends' curvature sets
/// there: sqrt(share a_max / kappa) (infinite on a straight segment), each a base segment.
/// (A spline's ends bend hard where the tool has all but stopped.)
pub fn asked_and_allowed(law: &Law<'_>) -> (Vec<f64>, Vec<f64>) {
    let profile = Profile::asking(law);
    let mut cur = Cursor::default();
    let asked = law
        .arc_mm
        .iter()
        .map(|&s| profile.ends(s, profile.level(s, &mut cur)))
        .collect();
    let allowed = law
        .curvature_per_mm
        .iter()
        .map(|&k| bend_bound(k, law.max_accel_mm_s2))
        .collect();
    (asked, allowed)
}

/// Samples the time law every Ts. `law.arc_mm` must start at 0 and not decrease. Fails
/// with the sample count, before sampling, when it would exceed `law.max_samples`.
pub fn solve(law: &Law<'_>) -> Result<Timing, usize> {
    let arc = law.arc_mm;
    let length_mm = arc.last().copied().unwrap_or(0.0);
    let positive = |x: f64| x.is_finite() && x > 0.0;
    if !positive(length_mm) || !law.sections.iter().all(|s| positive(s.speed_mm_s)) {
        return Ok(Timing {
            s_mm: vec![0.0],
            turn_mm: vec![0.0],
            end_ramp_s: 0.0,
            departures: Vec::new(),
            sections: Vec::new(),
        });
    }
    let profile = profile(law);
    let (s, v, t) = time_table(&profile, arc);
    let total = t[t.len() - 1];
    let count = (total / law.ts_s).ceil();
    // NaN or too many: refuse before allocating.
    if count.is_nan() || count >= law.max_samples as f64 {
        return Err(if count.is_finite() {
            count as usize
        } else {
            usize::MAX
        });
    }
    let count = count as usize;
    let mut s_mm = Vec::with_capacity(count + 1);
    let mut j = 0;
    for k in 0..=count {
        let tk = k as f64 * law.ts_s;
        if tk >= total {
            s_mm.push(length_mm);
            continue;
        }
        while j + 2 < t.len() && t[j + 1] <= tk {
            j += 1;
        }
        s_mm.push(hermite(&s, &v, &t, j, tk).clamp(s[j], s[j + 1]));
    }
    let turn_mm = turn::turn_arc(&profile, &s, &v, &s_mm);
    let nodes = Nodes {
        s: &s,
        v: &v,
        t: &t,
    };
    let mut departures = departures(&profile, &nodes);
    // The samples end on the grid, at or just after the law's end.
    let last_s = count as f64 * law.ts_s;
    for d in &mut departures {
        if d.to_s >= total {
            d.to_s = last_s;
        }
    }
    Ok(Timing {
        s_mm,
        turn_mm,
        end_ramp_s: profile.start.t.max(profile.stop.t),
        departures,
        sections: law
            .sections
            .iter()
            .map(|x| (nodes.time_at(x.from_mm), x.speed_mm_s))
            .collect(),
    })
}

/// The law's nodes: arc, speed and time.
struct Nodes<'a> {
    s: &'a [f64],
    v: &'a [f64],
    t: &'a [f64],
}

impl Nodes<'_> {
    /// Time at arc `x`, by linear interpolation between nodes, s.
    fn time_at(&self, x: f64) -> f64 {
        let (s, t) = (self.s, self.t);
        let i = s.partition_point(|a| *a <= x).clamp(1, s.len() - 1);
        let h = s[i] - s[i - 1];
        let f = if h > 0.0 {
            ((x - s[i - 1]) / h).clamp(0.0, 1.0)
        } else {
            1.0
        };
        t[i - 1] + f * (t[i] - t[i - 1])
    }

    /// The lowest node speed over arcs `lo..=hi`, mm/s.
    fn lowest(&self, lo: f64, hi: f64) -> f64 {
        let first = self.s.partition_point(|a| *a < lo);
        let last = self.s.partition_point(|a| *a <= hi);
        self.v[first..last.max(first)]
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    }
}

/// The end ramps, then the stretches where the speed runs below what the path asks there
/// ([`Profile::level`], by more than a thousandth) and a corner or a speed change lies, in
/// path order: each from two nodes before its first such node to two after its last (the
/// speed between two nodes is their Hermite's, below the level up to the next node at it,
/// and over the interval before that where a ramp starts inside it), with its lowest speed
/// and the time it costs beyond the level's.
fn departures(profile: &Profile<'_>, nodes: &Nodes<'_>) -> Vec<Departure> {
    let length = profile.length_mm;
    let at_level = |lo: f64, hi: f64| level_time(profile, lo, hi);
    let departure = |kind, lo: f64, hi: f64| Departure {
        kind,
        from_s: nodes.time_at(lo),
        to_s: nodes.time_at(hi),
        from_mm: lo,
        to_mm: hi,
        lowest_mm_s: nodes.lowest(lo, hi),
        lost_s: (nodes.time_at(hi) - nodes.time_at(lo) - at_level(lo, hi)).max(0.0),
    };
    // In time where the law reaches those arcs: a corner inside an end ramp makes it
    // longer than its own duration.
    let mut out = vec![
        departure(
            DepartureKind::Start,
            0.0,
            profile.start.length().min(length),
        ),
        departure(
            DepartureKind::Stop,
            (length - profile.stop.length()).max(0.0),
            length,
        ),
    ];
    if profile.dips.is_empty() {
        return out;
    }
    let (s, v) = (nodes.s, nodes.v);
    let mut cur = Cursor::default();
    // Below what the path asks and the end ramps allow: the stop ramp is the Stop's, not a
    // corner's (a corner near the end ran on into it, reported as 1.2 s lost to the end).
    let below: Vec<bool> = s
        .iter()
        .zip(v)
        .map(|(x, v)| *v < (1.0 - 1e-3) * profile.ends(*x, profile.level(*x, &mut cur)))
        .collect();
    let last = s.len() - 1;
    let mut runs: Vec<(f64, f64)> = Vec::new();
    let mut i = 0;
    while i <= last {
        if !below[i] {
            i += 1;
            continue;
        }
        let first = i;
        while i <= last && below[i] {
            i += 1;
        }
        let (lo, hi) = (s[first.saturating_sub(2)], s[(i + 1).min(last)]);
        match runs.last_mut() {
            Some((_, end)) if lo <= *end => *end = hi,
            _ => runs.push((lo, hi)),
        }
    }
    for (lo, hi) in runs {
        let inside = |cause: DipCause| {
            profile
                .dips
                .iter()
                .filter(move |(d, c)| *c == cause && d.to_mm >= lo && d.from_mm <= hi)
                .map(|(d, _)| d.speed_mm_s)
                .fold(f64::INFINITY, f64::min)
        };
        // A corner first, then the joints, then a speed change: what bounds it hardest
        // among what the path itself asks.
        let causes = [
            (DepartureKind::Corner, inside(DipCause::Corner)),
            (DepartureKind::Joints, inside(DipCause::Joints)),
            (DepartureKind::SpeedChange, inside(DipCause::SpeedChange)),
        ];
        let Some((kind, low)) = causes.into_iter().find(|(_, v)| v.is_finite()) else {
            continue;
        };
        out.push(Departure {
            lowest_mm_s: low.max(nodes.lowest(lo, hi)),
            ..departure(kind, lo, hi)
        });
    }
    out
}

/// Time over arcs `lo..hi` at the speed the path asks there ([`Profile::level`]), s:
/// the midpoint rule on steps of at most a thousandth of the stretch.
fn level_time(profile: &Profile<'_>, lo: f64, hi: f64) -> f64 {
    if hi <= lo {
        return 0.0;
    }
    let steps = 1000;
    let h = (hi - lo) / steps as f64;
    let mut cur = Cursor::default();
    (0..steps)
        .map(|i| {
            let v = profile.level(lo + (i as f64 + 0.5) * h, &mut cur);
            if v > 0.0 { h / v } else { 0.0 }
        })
        .sum()
}

/// Nodes (s, v, t) of the law on the distinct arc positions of the base and inside its
/// ramps ([`Profile::ramp_nodes`]): t by Simpson's rule on 1 / v between nodes, and in
/// closed form where an end ramp alone sets the speed.
fn time_table(profile: &Profile<'_>, arc: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut extra = profile.ramp_nodes();
    extra.sort_by(f64::total_cmp);
    let mut s: Vec<f64> = Vec::with_capacity(arc.len() + extra.len());
    let mut more = extra.iter().copied().peekable();
    for &x in arc {
        while let Some(e) = more.next_if(|e| *e < x) {
            if s.last().is_none_or(|l| e > *l) {
                s.push(e);
            }
        }
        if s.last().is_none_or(|l| x > *l) {
            s.push(x);
        }
    }
    let (s, v, v_mid) = speeds_and_middles(profile, s);
    let n = s.len();
    let (start, stop) = (&profile.start, &profile.stop);
    // Leading nodes on the start ramp alone, trailing nodes on the stop ramp alone.
    let head = s
        .iter()
        .zip(&v)
        .take_while(|(x, vx)| **x < start.length() && **vx >= start.speed_after(**x))
        .count()
        .max(1);
    let length = s[n - 1];
    let tail_from = (0..n)
        .rev()
        .take_while(|&i| {
            let d = length - s[i];
            d < stop.length() && v[i] >= stop.speed_after(d)
        })
        .last()
        .unwrap_or(n - 1)
        .max(head - 1);
    // tail_from >= head - 1: the two closed-form runs may meet but not overlap.
    let mut t = vec![0.0; n];
    for i in 1..head {
        t[i] = profile.start_time(s[i]);
    }
    for i in head.max(1)..=tail_from {
        let vm = v_mid[i - 1];
        let inv = |x: f64| if x > 0.0 { 1.0 / x } else { 0.0 };
        let h = s[i] - s[i - 1];
        // Next to rest (an end node where an end ramp has all but stopped the tool while
        // a slower corner held the node before) 1 / v is singular: the midpoint rule there.
        // Either way the end ramps alone over the step are a lower bound on its time (the
        // speed is at most theirs).
        let step = if v[i - 1].min(v[i]) < SINGULAR * vm {
            h * inv(vm)
        } else {
            h / 6.0 * (inv(v[i - 1]) + 4.0 * inv(vm) + inv(v[i]))
        };
        // (Only where an end ramp reaches: elsewhere it bounds nothing.)
        let mut ends = 0.0_f64;
        if s[i - 1] < start.length() {
            ends = profile.start_time(s[i]) - profile.start_time(s[i - 1]);
        }
        if length - s[i] < stop.length() {
            ends =
                ends.max(profile.stop_time(length - s[i - 1]) - profile.stop_time(length - s[i]));
        }
        t[i] = t[i - 1] + step.max(ends);
    }
    let total = t[tail_from] + profile.stop_time(length - s[tail_from]);
    for i in tail_from + 1..n {
        t[i] = total - profile.stop_time(length - s[i]);
    }
    thin_steady(s, v, t)
}

/// The speeds at the nodes `s` and at the middles between them. With dips, in one walk of
/// them over both: Simpson's rule then reads one profile ([`Profile::speeds`] hands a ramp
/// over where it meets a slower one, wherever the arcs it is given fall). Without, the
/// profile is a function of the arc alone: the steady nodes are thinned first
/// ([`thin_steady`]), and the middles are those of the nodes kept.
fn speeds_and_middles(profile: &Profile<'_>, s: Vec<f64>) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let middles = |s: &[f64]| -> Vec<f64> { s.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect() };
    if profile.dips.is_empty() {
        let v = profile.speeds(&s);
        let (s, v, _) = thin_steady(s, v, Vec::new());
        let v_mid = profile.speeds(&middles(&s));
        return (s, v, v_mid);
    }
    let n = s.len();
    let mut both = Vec::with_capacity(2 * n);
    for (i, m) in std::iter::once(f64::NAN).chain(middles(&s)).enumerate() {
        if i > 0 {
            both.push(m);
        }
        both.push(s[i]);
    }
    let speeds = profile.speeds(&both);
    let v: Vec<f64> = speeds.iter().step_by(2).copied().collect();
    let v_mid: Vec<f64> = speeds.iter().skip(1).step_by(2).copied().collect();
    (s, v, v_mid)
}

/// A node speed below this fraction of its step's middle speed is taken as rest
/// ([`time_table`]).
const SINGULAR: f64 = 1e-3;

/// Nodes (and their times, if given) kept every [`STEADY_NODE_STRIDE`]th along a steady
/// speed, all of them elsewhere.
/// Where v is the same at a node and at both its neighbours, t(s) is linear between them
/// (every ramp and dip starts and ends at a node, [`Profile::ramp_nodes`]), and so is the
/// Hermite inversion on the kept nodes: the same law at a fraction of the nodes for the
/// output's walk, which matters where the base is sampled densely for a slow zone.
fn thin_steady(s: Vec<f64>, v: Vec<f64>, t: Vec<f64>) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = s.len();
    let steady = |i: usize| {
        let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
        v[a] == v[i] && v[b] == v[i]
    };
    let keep: Vec<usize> = (0..n)
        .filter(|&i| i == 0 || i + 1 == n || i % STEADY_NODE_STRIDE == 0 || !steady(i))
        .collect();
    if keep.len() == n {
        return (s, v, t);
    }
    (
        keep.iter().map(|&i| s[i]).collect(),
        keep.iter().map(|&i| v[i]).collect(),
        // `t` may be empty: thinning before the times are known.
        keep.iter().filter_map(|&i| t.get(i).copied()).collect(),
    )
}

/// See [`thin_steady`].
pub const STEADY_NODE_STRIDE: usize = 8;

/// Cubic Hermite interpolation of s(t) on node interval `j`, with slopes v.
fn hermite(s: &[f64], v: &[f64], t: &[f64], j: usize, tk: f64) -> f64 {
    let h = t[j + 1] - t[j];
    if h <= 0.0 {
        return s[j];
    }
    let x = (tk - t[j]) / h;
    let (x2, x3) = (x * x, x * x * x);
    (2.0 * x3 - 3.0 * x2 + 1.0) * s[j]
        + (x3 - 2.0 * x2 + x) * h * v[j]
        + (-2.0 * x3 + 3.0 * x2) * s[j + 1]
        + (x3 - x2) * h * v[j + 1]
}

/// The profile of `law`: its sections, zones, speed changes and corners, composed from
/// [`Profile::asking`] and the corners' pieces and dips (`corners`).
fn profile<'a>(law: &'a Law<'a>) -> Profile<'a> {
    let mut p = Profile::asking(law);
    let first = law.sections.first().map_or(0.0, |s| s.speed_mm_s);
    let last = law.sections.last().map_or(0.0, |s| s.speed_mm_s);
    p.pieces = corners::pieces(&p);
    let (a_end, t_end) = (law.end_accel_mm_s2, law.min_end_ramp_s);
    p.start = p.ramp(0.0, first, a_end, t_end, (0.0, 1.0));
    p.stop = p.ramp(0.0, last, a_end, t_end, (p.length_mm, -1.0));
    let mut dips: Vec<(Dip, DipCause)> = p
        .speed_changes()
        .into_iter()
        .map(|d| (d, DipCause::SpeedChange))
        .collect();
    dips.extend(corners::dips(&p));
    dips.sort_by(|a, b| a.0.reach().0.total_cmp(&b.0.reach().0));
    p.dips = dips;
    p
}

#[cfg(test)]
mod tests {
    use super::corners::JOINT_PIECE_RATIO;
    use super::*;

    #[test]
    fn thinning_keeps_every_node_off_a_steady_speed() {
        let vc = 100.0;
        let s: Vec<f64> = (0..200).map(|i| i as f64 * 0.1).collect();
        // Cruise, a zone slower from node 50 to 80 (steady too), cruise again, a ramp from
        // 190.
        let v: Vec<f64> = (0..200)
            .map(|i| match i {
                50..=80 => 40.0,
                190.. => 60.0 - i as f64 * 0.1,
                _ => vc,
            })
            .collect();
        let t: Vec<f64> = (0..200).map(|i| i as f64).collect();
        let (ts, tv, tt) = thin_steady(s.clone(), v.clone(), t);
        assert!(ts.iter().zip(&tt).all(|(x, t)| (x * 10.0 - t).abs() < 1e-9));
        assert!(ts.len() < 100, "{} nodes kept", ts.len());
        for i in 0..200usize {
            let near_change = (i.saturating_sub(1)..=(i + 1).min(199)).any(|j| v[j] != v[i]);
            if near_change || i % STEADY_NODE_STRIDE == 0 || i == 199 {
                let k = ts.iter().position(|x| *x == s[i]).expect("kept");
                assert_eq!(tv[k], v[i]);
            }
        }
        // Kept nodes stay in order, each with its own speed.
        assert!(ts.windows(2).all(|w| w[0] < w[1]));
    }

    fn uniform_arc(len: f64, n: usize) -> Vec<f64> {
        (0..n).map(|i| len * i as f64 / (n - 1) as f64).collect()
    }

    const CRUISE: [Section; 1] = [Section {
        from_mm: 0.0,
        speed_mm_s: 136.6,
    }];

    /// A law at 136.6 mm/s, 2 m/s^2 and 2 ms along `arc`.
    fn law<'a>(arc: &'a [f64], zones: &'a [ZoneSpan], min_end_ramp_s: f64) -> Law<'a> {
        Law {
            arc_mm: arc,
            sections: &CRUISE,
            zones,
            curvature_per_mm: &[],
            limits: None,
            max_accel_mm_s2: 2000.0,
            end_accel_mm_s2: 2000.0,
            min_end_ramp_s,
            min_ramp_s: 0.01,
            ts_s: 0.002,
            max_samples: 1_000_000,
        }
    }

    fn speeds(t: &Timing, ts: f64) -> Vec<f64> {
        t.s_mm.windows(2).map(|w| (w[1] - w[0]) / ts).collect()
    }

    #[test]
    fn outside_limits_hold_the_speed_and_keep_every_ramp_within_their_terms() {
        use crate::planner::path_limits::PathLimits;
        // 600 mm at 136.6 mm/s; from 250 to 350 mm a top speed falling to 40 mm/s and back
        // (a wrist turn), and everywhere a term b a + c v^2 with b = 2e-3 s^2/mm (500
        // mm/s^2 alone takes all of it) and c = 4e-5 s^2/mm^2 (the cruise alone 75 %).
        let arc = uniform_arc(600.0, 12001);
        let points = 601;
        let at: Vec<f64> = (0..points).map(|i| i as f64).collect();
        let top = |s: f64| {
            if (250.0..=350.0).contains(&s) {
                40.0 + (s - 300.0).abs()
            } else {
                f64::INFINITY
            }
        };
        let limits = PathLimits {
            speed_mm_s: at.iter().map(|s| top(*s)).collect(),
            arc_mm: at,
            terms_per_point: 1,
            terms: vec![[2e-3, 4e-5]; points],
        };
        let on = limits.on_segments(&arc);
        let t = solve(&Law {
            limits: Some(&on),
            ..law(&arc, &[], 0.03)
        })
        .unwrap();
        let v = speeds(&t, 0.002);
        let (mut held, mut inside) = (0, 0);
        for (k, w) in v.windows(2).enumerate() {
            let s = t.s_mm[k + 1];
            inside += usize::from(top(s) < 136.6);
            let a = (w[1] - w[0]) / 0.002;
            // Within the top speed, with the pieces a few per cent under it.
            assert!(w[0] <= top(s).min(136.6) * 1.001, "{} mm/s at {s} mm", w[0]);
            if top(s) < 136.6 && w[0] >= 0.95 * top(s) / JOINT_PIECE_RATIO {
                held += 1;
            }
            // Braking takes from c v^2: the term's sign counts.
            let f = 2e-3 * a + 4e-5 * w[0] * w[0];
            assert!(
                f.abs() <= 1.0,
                "b a + c v^2 = {f} at {s} mm ({} mm/s, {a} mm/s^2)",
                w[0]
            );
        }
        // Most of the stretch runs at its top speed (the rest is the ramps into it).
        assert!(
            held * 10 > inside * 9,
            "{held} of {inside} samples at the top speed"
        );
        // The dips are the joints'.
        assert!(t.departures.iter().any(|d| d.kind == DepartureKind::Joints));
    }

    #[test]
    fn cruise_between_end_ramps_within_the_acceleration_limit() {
        let arc = uniform_arc(1000.0, 4001);
        let law = law(&arc, &[], 0.03);
        let t = solve(&law).unwrap();
        let v = speeds(&t, 0.002);
        assert_eq!(t.s_mm[0], 0.0);
        assert_eq!(*t.s_mm.last().unwrap(), 1000.0);
        let ramp = (t.end_ramp_s / 0.002).ceil() as usize + 1;
        for x in &v[ramp..v.len() - ramp] {
            assert!((x - 136.6).abs() < 1e-6, "{x}");
        }
        let step = v
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max);
        assert!(step <= 2000.0 * 0.002 * (1.0 + 1e-6), "{step}");
        assert!(
            v[0] < 1.0 && v[v.len() - 1] < 1.0,
            "{} {}",
            v[0],
            v[v.len() - 1]
        );
        // Duration: the length at cruise plus half of each ramp.
        let expected = 1000.0 / 136.6 + t.end_ramp_s;
        let got = (t.s_mm.len() - 1) as f64 * 0.002;
        assert!((got - expected).abs() < 0.003, "{got} {expected}");
    }

    #[test]
    fn a_zone_faster_than_cruise_is_reached_within_the_limit_even_inside_an_end_ramp() {
        // Zones at a faster filter than the technological path run faster than cruise.
        // The first and last start and end inside the start and stop ramps (20 mm here,
        // longer than a zone's ramp), the middle one is on its own.
        let arc = uniform_arc(400.0, 16001);
        let zone = |from_mm: f64, to_mm: f64| ZoneSpan {
            from_mm,
            to_mm,
            speed_mm_s: 150.0,
            min_ramp_s: 0.1,
            turn_from_mm: from_mm - 5.0,
            turn_to_mm: to_mm + 5.0,
        };
        let zones = [zone(2.0, 60.0), zone(150.0, 250.0), zone(340.0, 398.0)];
        let law = law(&arc, &zones, 0.3);
        let t = solve(&law).unwrap();
        let v = speeds(&t, 0.002);
        let step = v
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max);
        assert!(
            step <= 2000.0 * 0.002 * (1.0 + 1e-6),
            "speed step {step} mm/s"
        );
        // Each zone reaches its speed, the middle one at its own start.
        for z in &zones {
            let top = (0..v.len())
                .filter(|&k| t.s_mm[k] >= z.from_mm && t.s_mm[k + 1] <= z.to_mm)
                .map(|k| v[k])
                .fold(0.0, f64::max);
            assert!((top / 150.0 - 1.0).abs() < 1e-3, "{z:?}: {top}");
        }
        // The faster zones do not turn the orientation off its own arc.
        assert_eq!(t.turn_mm, t.s_mm);
    }

    #[test]
    fn the_end_ramps_keep_their_own_gentler_acceleration() {
        let arc = uniform_arc(600.0, 20001);
        let zones = [ZoneSpan {
            from_mm: 200.0,
            to_mm: 300.0,
            speed_mm_s: 13.66,
            min_ramp_s: 0.01,
            turn_from_mm: 190.0,
            turn_to_mm: 310.0,
        }];
        let fast = solve(&law(&arc, &zones, 0.01)).unwrap();
        let gentle = solve(&Law {
            end_accel_mm_s2: 250.0,
            ..law(&arc, &zones, 0.01)
        })
        .unwrap();
        // Rest to cruise: 1.5 v / (a margin) at 2 and at 0.25 m/s^2.
        let ramp = |a: f64| 1.5 * 136.6 / (a * ACCEL_MARGIN);
        approx::assert_abs_diff_eq!(fast.end_ramp_s, ramp(2000.0), epsilon = 1e-12);
        approx::assert_abs_diff_eq!(gentle.end_ramp_s, ramp(250.0), epsilon = 1e-12);
        let largest_step = |t: &Timing, from_mm: f64, to_mm: f64| {
            let v = speeds(t, 0.002);
            (1..v.len())
                .filter(|k| (from_mm..to_mm).contains(&t.s_mm[*k]))
                .map(|k| (v[k] - v[k - 1]).abs())
                .fold(0.0, f64::max)
        };
        // The end ramps within 0.25 m/s^2; the zone's ramps at 2 m/s^2 as before.
        let ends = largest_step(&gentle, 0.0, 100.0).max(largest_step(&gentle, 500.0, 600.0));
        assert!(ends <= 250.0 * 0.002 * (1.0 + 1e-6), "{ends}");
        let (zone, was) = (
            largest_step(&gentle, 100.0, 500.0),
            largest_step(&fast, 100.0, 500.0),
        );
        assert!(
            zone > 0.9 * was && zone <= 2000.0 * 0.002 * (1.0 + 1e-6),
            "{zone} {was}"
        );
        assert!(zone > 250.0 * 0.002 * 2.0, "{zone}");
    }

    #[test]
    fn zones_slow_down_inside_their_span_only() {
        let arc = uniform_arc(600.0, 20001);
        let zones = [
            ZoneSpan {
                from_mm: 200.0,
                to_mm: 300.0,
                speed_mm_s: 13.66,
                min_ramp_s: 0.1,
                turn_from_mm: 190.0,
                turn_to_mm: 310.0,
            },
            // Too short to reach its speed: turns at the lowest the ramps reach.
            ZoneSpan {
                from_mm: 400.0,
                to_mm: 404.0,
                speed_mm_s: 13.66,
                min_ramp_s: 0.1,
                turn_from_mm: 398.0,
                turn_to_mm: 406.0,
            },
        ];
        let law = law(&arc, &zones, 0.03);
        let t = solve(&law).unwrap();
        let v = speeds(&t, 0.002);
        let mut lowest = [f64::INFINITY; 2];
        for (k, x) in v.iter().enumerate() {
            let (a, b) = (t.s_mm[k], t.s_mm[k + 1]);
            let in_zone = |z: &ZoneSpan| b > z.from_mm && a < z.to_mm;
            if a > 20.0 && b < 580.0 && !zones.iter().any(in_zone) {
                assert!(
                    (x - 136.6).abs() < 1e-6,
                    "tech speed {x} at {a} mm: {:?}",
                    &v[k.saturating_sub(3)..k + 3]
                );
            }
            for (i, z) in zones.iter().enumerate() {
                if in_zone(z) {
                    lowest[i] = lowest[i].min(*x);
                }
            }
        }
        assert!((lowest[0] / 13.66 - 1.0).abs() < 1e-3, "{lowest:?}");
        assert!(lowest[1] > 13.66 && lowest[1] < 136.6 * 0.99, "{lowest:?}");
        let step = v
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max);
        assert!(step <= 2000.0 * 0.002 * (1.0 + 1e-6), "{step}");
        // The orientation: its own arc outside [A, B], never backwards, stopped while the
        // tool brakes and speeds up, and all of the turn done on the slow part.
        let mut prev = 0.0;
        for (k, (x, sigma)) in t.s_mm.iter().zip(&t.turn_mm).enumerate() {
            assert!(*sigma >= prev - 1e-12, "sigma goes back at {x} mm");
            prev = *sigma;
            match zones
                .iter()
                .find(|z| *x >= z.turn_from_mm && *x <= z.turn_to_mm)
            {
                None => assert_eq!(sigma, x),
                Some(z)
                    if *x >= z.from_mm && *x <= z.to_mm && v[k.min(v.len() - 1)] > 0.99 * 136.6 =>
                {
                    let (held_in, held_out) = (
                        z.turn_from_mm + 0.5 * (z.from_mm - z.turn_from_mm),
                        z.turn_to_mm - 0.5 * (z.turn_to_mm - z.to_mm),
                    );
                    let near = |h: f64| (sigma - h).abs() < 0.02 * (z.turn_to_mm - z.turn_from_mm);
                    assert!(
                        near(held_in) || near(held_out),
                        "turning at cruise at {x} mm: {sigma}"
                    );
                }
                Some(_) => {}
            }
        }
    }
}
