//! Time law: how fast the tool runs along the planned geometry (seed 3.4 and 4.3, extended).
//!
//! The FIR cascade (3.16)-(3.18) gives the geometry, a uniform cubic B-spline of the control
//! points (Biagiotti and Melchiorri), and, with it, a timing: N samples a knot, which starts
//! and stops with the cascade's velocity step (13.7 m/s^2 on the hood) and, where the seed
//! splices two frequencies (A.12), changes speed on the technological path itself. Here the
//! geometry is kept and the timing is replaced by a speed profile v(s) along its arc length s,
//! the lowest of a few envelopes:
//!
//! - the cruise speed v_c on the technological path, the B-spline's speed at N_tech samples a
//!   knot over equally spaced points (3.28): the resampled spacing over N_tech Ts;
//! - in re-orientation zone r, the zone's speed v_r = v_c N_tech / N_r (the seed's slower
//!   filter frequency, 4.3), reached by a ramp that starts where the zone starts and left by
//!   the same ramp mirrored to end where the zone ends, so that every change of speed happens
//!   inside the zone (a zone too short for both turns where the two ramps cross); a zone
//!   faster than cruise (a faster filter there) ramps only where the end ramps have reached
//!   v_c (`Profile::ramped_span`);
//! - at the two ends, a ramp from rest to v_c and back to rest, at their own a_max where it
//!   is lower (`Params::end_ramp_accel`).
//!
//! Every ramp is a smoothstep in time, v(tau) = v1 + (v2 - v1)(3 tau^2 - 2 tau^3), tau = t / T:
//! speed and acceleration continuous, peak acceleration 1.5 |v2 - v1| / T, bounded jerk
//! 6 |v2 - v1| / T^2. T = max(1.5 |v2 - v1| / a_max, T_min), T_min one period of the slower
//! filter (a speed change at least as gentle as the cascade's own). A lower envelope of
//! such ramps never accelerates faster than a_max, since at each s one of them is followed.
//!
//! What is exact, and why: the samples are placed at the arc length s(k Ts) of this profile,
//! from t(s) = integral ds / v(s) (Simpson on the base samples; in closed form on the end
//! ramps, where v = 0) inverted by cubic Hermite interpolation with s' = v. The tool speed
//! on the technological path is then v_c at every sample, whatever the B-spline's own speed
//! does at corners, and the speed change between two samples is a triangle-weighted mean of
//! the acceleration over 2 Ts, so it never exceeds a_max Ts. Exactness in arc length rather
//! than in the cascade's sample times is what a sealing bead needs: its cross-section
//! follows the speed. Positions between base samples are interpolated along the
//! base by a cubic (its samples lie 0.01-0.3 mm apart), so the chord of a step equals the
//! arc the law asked for to parts per million.

/// A re-orientation zone along the base: its arc span (mm) and its plateau speed (mm/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZoneSpan {
    pub from_mm: f64,
    pub to_mm: f64,
    pub speed_mm_s: f64,
    /// Shortest ramp into and out of the zone, s.
    pub min_ramp_s: f64,
    /// Arc a few technological knots before and after the zone, mm (outside
    /// `from_mm..=to_mm`): the orientation there is held up to the zone ([`turn_arc`]).
    pub turn_from_mm: f64,
    pub turn_to_mm: f64,
}

/// The inputs of [`solve`].
#[derive(Clone, Copy, Debug)]
pub struct Law<'a> {
    /// Arc length at each base sample, non-decreasing from 0, mm.
    pub arc_mm: &'a [f64],
    pub cruise_mm_s: f64,
    pub zones: &'a [ZoneSpan],
    /// Tool acceleration of the zones' ramps, mm/s^2.
    pub max_accel_mm_s2: f64,
    /// Tool acceleration of the start and stop ramps, mm/s^2.
    pub end_accel_mm_s2: f64,
    /// Shortest start and stop ramp, s.
    pub min_end_ramp_s: f64,
    pub ts_s: f64,
    /// The most samples [`solve`] may return.
    pub max_samples: usize,
}

/// The time law sampled every Ts: arc length of each sample and what the ramps took.
#[derive(Clone, Debug, PartialEq)]
pub struct Timing {
    /// Arc length along the base at each output sample, mm: 0 first, the base's length last.
    pub s_mm: Vec<f64>,
    /// Arc along the base at which each output sample takes its orientation, mm: its own
    /// arc, except in a zone slower than cruise, where the zone's turn is moved off its
    /// speed ramps ([`turn_arc`]).
    pub turn_mm: Vec<f64>,
    /// Duration of the start ramp and of the stop ramp, s (each the same: rest to cruise).
    pub end_ramp_s: f64,
}

/// A smoothstep speed ramp from `v1` to `v2` (mm/s, both >= 0) lasting `t` s.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Ramp {
    v1: f64,
    v2: f64,
    t: f64,
}

/// Fraction of the acceleration limit the ramps are designed for: the sampled law's second
/// differences (Hermite inversion, base chords) may exceed the continuous peak by a few
/// parts in a million, and the limit is a promise.
pub const ACCEL_MARGIN: f64 = 0.999;

impl Ramp {
    fn new(v1: f64, v2: f64, a_max: f64, t_min: f64) -> Self {
        Self {
            v1,
            v2,
            t: (1.5 * (v2 - v1).abs() / (a_max * ACCEL_MARGIN)).max(t_min),
        }
    }

    /// Distance covered by the whole ramp, mm.
    fn length(&self) -> f64 {
        0.5 * self.t * (self.v1 + self.v2)
    }

    fn speed(&self, tau: f64) -> f64 {
        self.v1 + (self.v2 - self.v1) * tau * tau * (3.0 - 2.0 * tau)
    }

    /// Distance at fraction `tau` of the ramp: T (v1 tau + dv (tau^3 - tau^4 / 2)).
    fn distance(&self, tau: f64) -> f64 {
        let t3 = tau * tau * tau;
        self.t * (self.v1 * tau + (self.v2 - self.v1) * (t3 - 0.5 * t3 * tau))
    }

    /// The fraction tau at which the ramp has covered `d` mm (0 <= d <= length): Newton's
    /// method on the monotone distance, kept inside a bisection bracket where v is near 0.
    fn tau_at(&self, d: f64) -> f64 {
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        let mut tau = (d / self.length()).clamp(0.0, 1.0);
        for _ in 0..60 {
            let f = self.distance(tau) - d;
            if f.abs() <= 1e-13 * self.length().max(1.0) {
                break;
            }
            if f > 0.0 {
                hi = tau;
            } else {
                lo = tau;
            }
            let slope = self.t * self.speed(tau);
            let next = tau - f / slope;
            tau = if slope > 0.0 && next > lo && next < hi {
                next
            } else {
                0.5 * (lo + hi)
            };
        }
        tau
    }

    /// Speed after `d` mm of the ramp: v1 before it, v2 after it.
    fn speed_after(&self, d: f64) -> f64 {
        if d <= 0.0 {
            self.v1
        } else if d >= self.length() {
            self.v2
        } else {
            self.speed(self.tau_at(d))
        }
    }
}

/// The lower envelope v(s) of the cruise, zone and end ramps.
struct Profile<'a> {
    law: &'a Law<'a>,
    length_mm: f64,
    end: Ramp,
    zone_ramps: Vec<Ramp>,
}

impl Profile<'_> {
    /// Speed at arc `s`, with `zi` the zone pointer of a forward walk.
    fn speed(&self, s: f64, zi: &mut usize) -> f64 {
        let zones = self.law.zones;
        while *zi < zones.len() && s > zones[*zi].to_mm {
            *zi += 1;
        }
        let mut v = match zones.get(*zi) {
            Some(z) if s >= z.from_mm => {
                // The ramp in from the zone's start and the ramp out to its end (the first
                // mirrored): whichever is nearer the cruise speed holds.
                let r = &self.zone_ramps[*zi];
                let (from, to) = self.ramped_span(z, r);
                let (into, out) = (r.speed_after(s - from), r.speed_after(to - s));
                if r.v2 <= r.v1 {
                    into.max(out)
                } else {
                    into.min(out)
                }
            }
            _ => self.law.cruise_mm_s,
        };
        let (from_start, to_stop) = (s, self.length_mm - s);
        if from_start < self.end.length() {
            v = v.min(self.end.speed_after(from_start));
        }
        if to_stop < self.end.length() {
            v = v.min(self.end.speed_after(to_stop));
        }
        v
    }

    /// Where zone `z`'s ramp in starts and its ramp out ends. A zone slower than cruise
    /// ramps over its own span. A zone faster than cruise ramps only where the end ramps
    /// have reached cruise: the start ramp ends at v_c and stops bounding the speed there,
    /// so a faster zone's ramp begun earlier would be met at its higher speed in one sample
    /// (a step of 15 m/s^2 on a random part, seed 777). Begun where the start ramp ends, it
    /// takes over at v_c with no acceleration, as the smoothsteps meet; the same before the
    /// stop ramp. A faster zone inside an end ramp then runs at cruise.
    fn ramped_span(&self, z: &ZoneSpan, r: &Ramp) -> (f64, f64) {
        if r.v2 <= r.v1 {
            return (z.from_mm, z.to_mm);
        }
        let end = self.end.length();
        (z.from_mm.max(end), z.to_mm.min(self.length_mm - end))
    }

    /// Time the end ramp takes to cover `d` mm from rest (or to come to rest), s.
    fn end_time(&self, d: f64) -> f64 {
        self.end.t * self.end.tau_at(d.min(self.end.length()))
    }
}

/// Samples the time law every Ts. `law.arc_mm` must start at 0 and not decrease. Fails
/// with the sample count, before sampling, when it would exceed `law.max_samples`.
pub fn solve(law: &Law<'_>) -> Result<Timing, usize> {
    let arc = law.arc_mm;
    let length_mm = arc.last().copied().unwrap_or(0.0);
    let vc = law.cruise_mm_s;
    let profile = Profile {
        law,
        length_mm,
        end: Ramp::new(0.0, vc, law.end_accel_mm_s2, law.min_end_ramp_s),
        zone_ramps: law
            .zones
            .iter()
            .map(|z| Ramp::new(vc, z.speed_mm_s, law.max_accel_mm_s2, z.min_ramp_s))
            .collect(),
    };
    let positive = |x: f64| x.is_finite() && x > 0.0;
    if !positive(length_mm) || !positive(vc) {
        return Ok(Timing {
            s_mm: vec![0.0],
            turn_mm: vec![0.0],
            end_ramp_s: 0.0,
        });
    }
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
    let turn_mm = turn_arc(law, &s, &v, &s_mm);
    Ok(Timing {
        s_mm,
        turn_mm,
        end_ramp_s: profile.end.t,
    })
}

/// Where the samples take their orientation: sigma(s) = s outside the zones slower than
/// cruise. For zone [a, b] of plateau speed v_z, with A <= a and B >= b a few knots before
/// and after it, sigma' is
///
///   1 - smoothstep((s - A) / (a - A)) on [A, a),   mirrored on (b, B],
///   g w(s) on [a, b],   w = clamp((v_c - v) / (v_c - v_z), 0, 1)^2,
///
/// with g such that sigma(B) = B. The taught turn of a zone starts before its first
/// via-point (the interpolating spline and the cascade carry it a few knots out), where the
/// tool runs at cruise and then brakes: there the joints would turn the wrist at the cruise
/// speed squared times the turn's curvature (10x their acceleration limits on crowded seal
/// corners). With sigma the orientation's progress slows to a stop over the technological
/// knots before the zone, stays while the tool brakes, turns where it is slow, and has
/// finished the turn before the tool speeds up again. sigma' is continuous (1 at A and B,
/// 0 where the ramps start), so the angular velocity has no step. Positions keep their own
/// arc: the path is untouched. A zone too short for a plateau turns around its slowest
/// point.
fn turn_arc(law: &Law<'_>, s: &[f64], v: &[f64], s_mm: &[f64]) -> Vec<f64> {
    let mut turn = s_mm.to_vec();
    let vc = law.cruise_mm_s;
    // W on the nodes, trapezoidal, restarted at each zone's start.
    let mut big_w = vec![0.0; s.len()];
    let (mut i, mut k) = (0, 0);
    for z in law.zones {
        if !(z.speed_mm_s < vc && z.to_mm > z.from_mm) {
            continue;
        }
        let weight = |x: f64| ((vc - x) / (vc - z.speed_mm_s)).clamp(0.0, 1.0).powi(2);
        while i + 1 < s.len() && s[i + 1] <= z.from_mm {
            i += 1;
        }
        let first = i;
        big_w[first] = 0.0;
        while i + 1 < s.len() && s[i] < z.to_mm {
            big_w[i + 1] = big_w[i] + 0.5 * (weight(v[i]) + weight(v[i + 1])) * (s[i + 1] - s[i]);
            i += 1;
        }
        let nodes = first..i + 1;
        if nodes.len() < 2 {
            continue;
        }
        let (s_z, w_z) = (&s[nodes.clone()], &big_w[nodes]);
        let w_a = lerp_at(s_z, w_z, z.from_mm, &mut 0);
        let w_b = lerp_at(s_z, w_z, z.to_mm, &mut 0);
        if w_b <= w_a || w_b.is_nan() {
            continue;
        }
        while k < s_mm.len() && s_mm[k] < z.turn_from_mm {
            k += 1;
        }
        let (a, b) = (z.turn_from_mm, z.turn_to_mm);
        let (l_in, l_out) = (z.from_mm - a, b - z.to_mm);
        let gain = ((b - a) - 0.5 * (l_in + l_out)) / (w_b - w_a);
        let mut j = 0;
        while k < s_mm.len() && s_mm[k] <= b {
            let x = s_mm[k];
            turn[k] = if x < z.from_mm {
                a + l_in * slowing((x - a) / l_in)
            } else if x > z.to_mm {
                b - l_out * slowing((b - x) / l_out)
            } else {
                a + 0.5 * l_in + gain * (lerp_at(s_z, w_z, x, &mut j) - w_a)
            };
            k += 1;
        }
    }
    turn
}

/// G(u) = integral_0^u (1 - smoothstep): the arc the orientation covers over a fraction u
/// of a hold while its rate falls smoothly from 1 to 0; G(1) = 1/2.
fn slowing(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u - u * u * u + 0.5 * u * u * u * u
}

/// y(x) by linear interpolation on increasing nodes `xs` (at least two), clamped at both
/// ends; `j` is the node pointer of a forward walk.
fn lerp_at(xs: &[f64], ys: &[f64], x: f64, j: &mut usize) -> f64 {
    while *j + 2 < xs.len() && xs[*j + 1] <= x {
        *j += 1;
    }
    let h = xs[*j + 1] - xs[*j];
    let f = if h > 0.0 {
        ((x - xs[*j]) / h).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ys[*j] + f * (ys[*j + 1] - ys[*j])
}

/// Nodes (s, v, t) of the law on the distinct arc positions of the base: t by Simpson's rule
/// on 1 / v between nodes, and in closed form where an end ramp alone sets the speed.
fn time_table(profile: &Profile<'_>, arc: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut s: Vec<f64> = Vec::with_capacity(arc.len());
    for &x in arc {
        if s.last().is_none_or(|l| x > *l) {
            s.push(x);
        }
    }
    let mut zi = 0;
    let v: Vec<f64> = s.iter().map(|x| profile.speed(*x, &mut zi)).collect();
    let (s, v) = thin_cruise(s, v, profile.law.cruise_mm_s);
    let n = s.len();
    let end_speed = |x: f64| profile.end.speed_after(x);
    // Leading nodes on the start ramp alone, trailing nodes on the stop ramp alone.
    let head = s
        .iter()
        .zip(&v)
        .take_while(|(x, vx)| **x < profile.end.length() && **vx >= end_speed(**x))
        .count()
        .max(1);
    let length = s[n - 1];
    let tail_from = (0..n)
        .rev()
        .take_while(|&i| {
            let d = length - s[i];
            d < profile.end.length() && v[i] >= end_speed(d)
        })
        .last()
        .unwrap_or(n - 1)
        .max(head - 1);
    // tail_from >= head - 1: the two closed-form runs may meet but not overlap.
    let mut t = vec![0.0; n];
    for i in 1..head {
        t[i] = profile.end_time(s[i]);
    }
    let mut zi = 0;
    for i in head.max(1)..=tail_from {
        let mid = 0.5 * (s[i - 1] + s[i]);
        let vm = profile.speed(mid, &mut zi);
        let inv = |x: f64| if x > 0.0 { 1.0 / x } else { 0.0 };
        let simpson = (s[i] - s[i - 1]) / 6.0 * (inv(v[i - 1]) + 4.0 * inv(vm) + inv(v[i]));
        // From rest (v = 0 at s = 0) Simpson's rule misses the singular start: the end ramp
        // alone is then a lower bound on the time.
        t[i] = (t[i - 1] + simpson).max(if i == 1 { profile.end_time(s[1]) } else { 0.0 });
    }
    let total = t[tail_from] + profile.end_time(length - s[tail_from]);
    for i in tail_from + 1..n {
        t[i] = total - profile.end_time(length - s[i]);
    }
    (s, v, t)
}

/// Nodes kept every [`CRUISE_NODE_STRIDE`]th along a steady cruise, all of them elsewhere.
/// Where v = v_c at a node and at both its neighbours, t(s) is linear between them (every
/// ramp lasts at least a filter period, far longer than a base step, so none fits between
/// two nodes), and so are Simpson's rule and the Hermite inversion on the kept nodes: the
/// same law at a fraction of the nodes, which matters where the base is sampled densely
/// for a slow zone.
fn thin_cruise(s: Vec<f64>, v: Vec<f64>, vc: f64) -> (Vec<f64>, Vec<f64>) {
    let n = s.len();
    let steady =
        |i: usize| v[i] == vc && v[i.saturating_sub(1)] == vc && v[(i + 1).min(n - 1)] == vc;
    let keep: Vec<usize> = (0..n)
        .filter(|&i| i == 0 || i + 1 == n || i % CRUISE_NODE_STRIDE == 0 || !steady(i))
        .collect();
    if keep.len() == n {
        return (s, v);
    }
    (
        keep.iter().map(|&i| s[i]).collect(),
        keep.iter().map(|&i| v[i]).collect(),
    )
}

/// See [`thin_cruise`].
pub const CRUISE_NODE_STRIDE: usize = 8;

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_every_node_off_a_steady_cruise() {
        let vc = 100.0;
        let s: Vec<f64> = (0..200).map(|i| i as f64 * 0.1).collect();
        // Cruise, a zone slower from node 50 to 80, cruise again, a ramp from 190.
        let v: Vec<f64> = (0..200)
            .map(|i| match i {
                50..=80 => 40.0,
                190.. => 60.0 - i as f64 * 0.1,
                _ => vc,
            })
            .collect();
        let (ts, tv) = thin_cruise(s.clone(), v.clone(), vc);
        assert!(ts.len() < 100, "{} nodes kept", ts.len());
        for i in 0..200usize {
            let near_change = (i.saturating_sub(1)..=(i + 1).min(199)).any(|j| v[j] != vc);
            if near_change || i % CRUISE_NODE_STRIDE == 0 || i == 199 {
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

    /// A law at 136.6 mm/s, 2 m/s^2 and 2 ms along `arc`.
    fn law<'a>(arc: &'a [f64], zones: &'a [ZoneSpan], min_end_ramp_s: f64) -> Law<'a> {
        Law {
            arc_mm: arc,
            cruise_mm_s: 136.6,
            zones,
            max_accel_mm_s2: 2000.0,
            end_accel_mm_s2: 2000.0,
            min_end_ramp_s,
            ts_s: 0.002,
            max_samples: 1_000_000,
        }
    }

    fn speeds(t: &Timing, ts: f64) -> Vec<f64> {
        t.s_mm.windows(2).map(|w| (w[1] - w[0]) / ts).collect()
    }

    #[test]
    fn ramp_distance_inverts() {
        let r = Ramp::new(0.0, 136.6, 2000.0, 0.01);
        for d in [0.0, 1e-6, 0.3, 3.0, r.length() * 0.999] {
            let tau = r.tau_at(d);
            assert!((r.distance(tau) - d).abs() < 1e-9, "{d}");
        }
        approx::assert_abs_diff_eq!(r.t, 1.5 * 136.6 / (2000.0 * ACCEL_MARGIN), epsilon = 1e-12);
        approx::assert_abs_diff_eq!(r.length(), 0.5 * r.t * 136.6, epsilon = 1e-12);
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
