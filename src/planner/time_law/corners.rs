//! Corners: where the path bends so hard that the speed the profile asks would take the
//! centripetal acceleration v^2 kappa over its share of the tool's limit
//! ([`super::profile::CENTRIPETAL_SHARE`]), the speed is held at
//! sqrt(share a_max / kappa_max) over the bend and ramps down to it before and back after,
//! outside the bend, so that the tool leaves the process speed only around the corner.
//! kappa is the curvature of the geometry the samples are read from (the base's cubic in
//! arc length, [`crate::planner`]'s sampling), per base segment.

use super::profile::{CENTRIPETAL_SHARE, Cursor, DipCause, Piece, Profile};
use super::ramp::{ACCEL_MARGIN, Dip};

/// The lowest speed a corner is held at, mm/s: a cusp of the geometry (a bend of almost
/// no radius) would otherwise stop the tool, and the time law's 1 / v with it.
pub const MIN_CORNER_SPEED_MM_S: f64 = 0.1;

/// The speed a bend of curvature `kappa` (1/mm) allows within `a_max` (mm/s^2):
/// sqrt(share a_max / kappa), at least [`MIN_CORNER_SPEED_MM_S`]; infinite where straight.
pub fn bound(kappa: f64, a_max: f64) -> f64 {
    if kappa > 0.0 {
        (CENTRIPETAL_SHARE * a_max * ACCEL_MARGIN / kappa)
            .sqrt()
            .max(MIN_CORNER_SPEED_MM_S)
    } else {
        f64::INFINITY
    }
}

/// The corners' pieces. Each maximal run of base segments whose curvature bound
/// sqrt(share a_max / kappa) is below the speed the profile asks at either end
/// ([`Profile::level`]) is cut into pieces over which the bound varies by at most
/// [`PIECE_RATIO`], each held at its piece's lowest bound with ramps outside it up to the
/// highest speed the path asks anywhere ([`Profile::top_speed`]; a ramp that stopped at
/// the speed asked at its piece would leave the speed to step where the asked speed goes
/// on rising, out of a zone). The speed follows the bend's own bound within a few per
/// cent (a circle of constant radius at its one speed, not at the lowest its spline's
/// ends reach), and the pieces' ramps keep the changes between them within the tool's
/// acceleration.
pub(super) fn pieces(profile: &Profile<'_>) -> Vec<Piece> {
    let law = profile.law;
    let (arc, kappa) = (law.arc_mm, law.curvature_per_mm);
    let outside = law.limits.map_or(&[][..], |l| &l.speed_mm_s[..]);
    let segments = arc.len().saturating_sub(1);
    // Each segment's bound and whether the outside limits set it.
    let bound_at = |j: usize| -> (f64, DipCause) {
        let bend = kappa
            .get(j)
            .map_or(f64::INFINITY, |k| bound(*k, law.max_accel_mm_s2));
        match outside.get(j) {
            Some(v) if *v < bend => (v.max(MIN_CORNER_SPEED_MM_S), DipCause::Joints),
            _ => (bend, DipCause::Corner),
        }
    };
    let top = profile.top_speed();
    // No bend that the fastest speed asked cannot take: no corner (the common case).
    let tightest = bound(profile.curvature.max(0, kappa.len()), law.max_accel_mm_s2);
    let lowest_outside = outside.iter().copied().fold(f64::INFINITY, f64::min);
    if tightest.min(lowest_outside) >= top {
        return Vec::new();
    }
    let mut cur = Cursor::default();
    let level_at: Vec<f64> = arc.iter().map(|&s| profile.level(s, &mut cur)).collect();
    let mut out = Vec::new();
    // The piece being gathered: its first segment, its lowest bound and what set it, and
    // its highest bound.
    let mut piece: Option<(usize, (f64, DipCause), f64)> = None;
    for j in 0..=segments {
        let (bound, cause) = if j < segments && arc[j + 1] > arc[j] {
            bound_at(j)
        } else {
            (f64::INFINITY, DipCause::Corner)
        };
        let cornered = j < segments && bound < level_at[j].max(level_at[j + 1]);
        let fits = |(_, (low, why), high): (usize, (f64, DipCause), f64)| {
            let ratio = if why == DipCause::Joints || cause == DipCause::Joints {
                JOINT_PIECE_RATIO
            } else {
                PIECE_RATIO
            };
            cornered && bound.max(high) <= ratio * bound.min(low)
        };
        let lower = |(low, was): (f64, DipCause)| {
            if bound < low {
                (bound, cause)
            } else {
                (low, was)
            }
        };
        piece = match piece {
            Some(p) if fits(p) => Some((p.0, lower(p.1), p.2.max(bound))),
            Some((first, (low, why), _)) => {
                out.push(Piece {
                    from_mm: arc[first],
                    to_mm: arc[j],
                    speed_mm_s: low,
                    up: top.max(low),
                    cause: why,
                });
                cornered.then_some((j, (bound, cause), bound))
            }
            None => cornered.then_some((j, (bound, cause), bound)),
        };
    }
    out
}

/// The most a corner piece's curvature bound varies over it (highest over lowest).
pub const PIECE_RATIO: f64 = 1.05;

/// The same for a piece the outside limits set ([`super::Law::limits`]): a zone's joint
/// limit varies along all of it, and each piece is held at its lowest.
pub const JOINT_PIECE_RATIO: f64 = 1.02;

/// The dip of each corner piece: held at its speed, with ramps outside it up to its
/// piece's `up`.
pub(super) fn dips(profile: &Profile<'_>) -> Vec<(Dip, DipCause)> {
    let law = profile.law;
    let (a, t_min) = (law.max_accel_mm_s2, law.min_ramp_s);
    let mut out = Vec::with_capacity(profile.pieces.len());
    for p in &profile.pieces {
        if p.cause == DipCause::Joints {
            ladder(profile, p, &mut out);
            continue;
        }
        let dip = Dip {
            from_mm: p.from_mm,
            to_mm: p.to_mm,
            speed_mm_s: p.speed_mm_s,
            before: Some(profile.ramp(p.speed_mm_s, p.up, a, t_min, (p.from_mm, -1.0))),
            after: Some(profile.ramp(p.speed_mm_s, p.up, a, t_min, (p.to_mm, 1.0))),
        };
        out.push((dip, p.cause));
    }
    out
}

/// The most a rung of a joint piece's ladder raises the speed ([`ladder`]).
pub const RUNG_RATIO: f64 = 1.25;

/// A joint piece's ramps as a ladder of rungs: rung k holds v_k = v_0 RUNG_RATIO^k (the
/// last `up`) over the piece and the rungs below it, and ramps from v_k to v_k+1 outside
/// them. The lowest of them is each rung's ramp in turn, continuous where one ends at the
/// next one's speed. A single ramp from the piece's speed to `up` would take, all along,
/// the acceleration its hardest stretch leaves, and near a joint's limit the speed alone
/// takes most of it (b a + c v^2 <= 1 with c v^2 close to 1): rungs let the slow part of
/// the climb, where the joints have room, climb fast.
fn ladder(profile: &Profile<'_>, p: &Piece, out: &mut Vec<(Dip, DipCause)>) {
    let law = profile.law;
    let (a, t_min) = (law.max_accel_mm_s2, law.min_ramp_s);
    let (mut from, mut to, mut v) = (p.from_mm, p.to_mm, p.speed_mm_s);
    while v < p.up {
        let next = (v * RUNG_RATIO).min(p.up);
        // The last rungs in one: a ramp of a few per cent is not worth its own.
        let next = if next * 1.1 >= p.up { p.up } else { next };
        let before = profile.ramp(v, next, a, t_min, (from, -1.0));
        let after = profile.ramp(v, next, a, t_min, (to, 1.0));
        out.push((
            Dip {
                from_mm: from,
                to_mm: to,
                speed_mm_s: v,
                before: Some(before),
                after: Some(after),
            },
            DipCause::Joints,
        ));
        from -= before.length();
        to += after.length();
        v = next;
        if from <= 0.0 && to >= profile.length_mm {
            break;
        }
    }
}
