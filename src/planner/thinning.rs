//! Thinning of the base away from slow zones.
//!
//! The base is the cascade at the slowest frequency of the plan (N_base samples a knot), so
//! that a slow zone's output samples, closer together than at cruise, each find a base
//! sample near them. One cascade frequency for the whole part is needed: the cascade of a
//! held sequence is a discrete B-spline whose shape depends (slightly) on N, and two N would
//! meet with a step. But away from the zones the time law runs at cruise, where the output
//! samples lie N_base / N_tech base samples apart, and every base sample between two output
//! samples costs the stages after the cascade (arc, zones, time law, the walk along the
//! base) without being read. So there only every (N_base / N_tech)-th base sample is kept:
//! the same curve, at the density of a plan without slow zones; near a zone every sample is
//! kept. The same holds near a tight bend that made the base denser ([`super::bends`]).

use super::{TURN_HOLD_KNOTS, TURN_TAIL_KNOTS};

/// Knots on either side of a zone over which every base sample is kept: the zone's widening
/// to the turn ([`TURN_TAIL_KNOTS`]), the hold of its turn ([`TURN_HOLD_KNOTS`]) and two
/// knots of margin, so every sample the zone's speed ramps, turn and widening read is kept.
pub const DENSE_REACH_KNOTS: usize = TURN_TAIL_KNOTS + TURN_HOLD_KNOTS + 2;

/// The cascade samples kept of a base of `len` samples at `n_base` a knot, whose knot m
/// is kept dense where `dense[m]` (a zone's knot, or a bend's that wants the base's full
/// density; m counted as in [`super::zone_of_base`]): every sample of a knot within
/// [`DENSE_REACH_KNOTS`] of a dense knot or of either end, every `n_base / n_tech`-th
/// elsewhere. `None` when every sample is kept (the base no denser than cruise's). Found
/// knot by knot, without visiting the samples left out.
pub fn kept(len: usize, dense: &[bool], n_base: usize, n_tech: usize) -> Option<Vec<usize>> {
    let stride = n_base / n_tech.max(1);
    let knots = dense.len();
    if stride < 2 || len < 3 || knots == 0 || !dense.iter().any(|d| *d) {
        return None;
    }
    // Knots within the reach of a dense knot, by a pass either way.
    let mut near = vec![false; knots];
    mark_near(dense, &mut near, 0..knots);
    mark_near(dense, &mut near, (0..knots).rev());
    // And the ends: the start and stop ramps read the base closely, and the last kept gap
    // of a thinned tail would be uneven.
    for m in (0..knots.min(DENSE_REACH_KNOTS)).chain(knots.saturating_sub(DENSE_REACH_KNOTS)..knots)
    {
        near[m] = true;
    }
    let mut keep = Vec::with_capacity(len / stride + 2 * knots);
    for m in 0..knots {
        let (from, to) = knot_samples(m, knots, n_base, len);
        if near[m] {
            keep.extend(from..to);
        } else {
            keep.extend((from.next_multiple_of(stride)..to).step_by(stride));
        }
    }
    Some(keep)
}

/// Marks the knots `order` reaches within [`DENSE_REACH_KNOTS`] after a dense knot.
fn mark_near(dense: &[bool], near: &mut [bool], order: impl Iterator<Item = usize>) {
    let mut since: Option<usize> = None;
    for m in order {
        since = if dense[m] {
            Some(0)
        } else {
            since.map(|d| d + 1)
        };
        near[m] |= since.is_some_and(|d| d <= DENSE_REACH_KNOTS);
    }
}

/// The base samples `from..to` whose knot is m (of `knots`, at `n` samples a knot, `len`
/// samples in all): knot 0 up to sample 2N - 1 - floor(N / 2), each later knot N samples,
/// the last to the end ([`super::zone_of_base`]).
fn knot_samples(m: usize, knots: usize, n: usize, len: usize) -> (usize, usize) {
    let first_end = (n - 1) + n - n / 2;
    let from = if m == 0 { 0 } else { first_end + (m - 1) * n };
    let to = if m + 1 == knots {
        len
    } else {
        first_end + m * n
    };
    (from.min(len), to.min(len))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_sample_near_a_zone_is_kept_and_every_stride_th_elsewhere() {
        let (n_base, n_tech, knots) = (25, 5, 400);
        let len = (knots + 3) * n_base;
        let mut knot_zone = vec![None; knots];
        knot_zone[80..84].fill(Some(0));
        knot_zone[250] = Some(1);
        let dense: Vec<bool> = knot_zone.iter().map(Option::is_some).collect();
        let keep = kept(len, &dense, n_base, n_tech).expect("thinned");
        assert!(keep.windows(2).all(|w| w[0] < w[1]));
        assert_eq!((keep[0], keep[keep.len() - 1]), (0, len - 1));
        // The reference: each sample's knot counted as the base's zones are.
        let zone_of_sample = super::super::zone_of_base(len, n_base, &knot_zone);
        let knot_of = |j: usize| {
            let x = (j as f64 - (n_base - 1) as f64).max(0.0) / n_base as f64;
            ((x + 0.5).floor() as usize).min(knots - 1)
        };
        for j in 0..len {
            let m = knot_of(j);
            let near = (80 - DENSE_REACH_KNOTS..84 + DENSE_REACH_KNOTS).contains(&m)
                || (250 - DENSE_REACH_KNOTS..=250 + DENSE_REACH_KNOTS).contains(&m)
                || m < DENSE_REACH_KNOTS
                || m + DENSE_REACH_KNOTS >= knots;
            let expected = near || j % 5 == 0;
            assert_eq!(keep.binary_search(&j).is_ok(), expected, "sample {j}");
            if zone_of_sample[j].is_some() {
                assert!(expected, "zone sample {j} left out");
            }
        }
        assert!(
            keep.windows(2).all(|w| w[1] - w[0] <= 5),
            "gaps of the stride at most"
        );
        assert!(keep.len() < len / 2);
    }

    #[test]
    fn nothing_is_thinned_without_a_slow_zone() {
        let mut dense = vec![false; 100];
        assert_eq!(kept(1000, &dense, 10, 5), None, "no zone");
        dense[50] = true;
        assert_eq!(kept(1000, &dense, 5, 5), None, "zone at cruise N");
        assert_eq!(kept(1000, &dense, 9, 5), None, "a stride of one keeps all");
        assert!(kept(1000, &dense, 10, 5).is_some());
    }
}
