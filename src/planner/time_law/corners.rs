//! Corners: where the path bends so hard that the speed the profile asks would take the
//! centripetal acceleration v^2 kappa over its share of the tool's limit
//! ([`super::profile::CENTRIPETAL_SHARE`]), the speed is held at
//! sqrt(share a_max / kappa_max) over the bend and ramps down to it before and back after,
//! outside the bend, so that the tool leaves the process speed only around the corner.
//! kappa is the curvature of the geometry the samples are read from (the base's cubic in
//! arc length, [`crate::planner`]'s sampling), per base segment.

use super::profile::{CENTRIPETAL_SHARE, Cursor, Piece, Profile};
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
    if kappa.is_empty() {
        return Vec::new();
    }
    let cap = |k: f64| bound(k, law.max_accel_mm_s2);
    let top = profile.top_speed();
    // No bend that the fastest speed asked cannot take: no corner (the common case).
    if cap(profile.curvature.max(0, kappa.len())) >= top {
        return Vec::new();
    }
    let mut cur = Cursor::default();
    let level_at: Vec<f64> = arc.iter().map(|&s| profile.level(s, &mut cur)).collect();
    let mut out = Vec::new();
    // The piece being gathered: its first segment and its lowest and highest bounds.
    let mut piece: Option<(usize, f64, f64)> = None;
    let segments = kappa.len().min(arc.len().saturating_sub(1));
    for j in 0..=segments {
        let bound = if j < segments && arc[j + 1] > arc[j] {
            cap(kappa[j])
        } else {
            f64::INFINITY
        };
        let cornered = j < segments && bound < level_at[j].max(level_at[j + 1]);
        let fits = |(_, low, high): (usize, f64, f64)| {
            cornered && bound.max(high) <= PIECE_RATIO * bound.min(low)
        };
        piece = match piece {
            Some(p) if fits(p) => Some((p.0, p.1.min(bound), p.2.max(bound))),
            Some((first, low, _)) => {
                out.push(Piece {
                    from_mm: arc[first],
                    to_mm: arc[j],
                    speed_mm_s: low,
                    up: top.max(low),
                });
                cornered.then_some((j, bound, bound))
            }
            None => cornered.then_some((j, bound, bound)),
        };
    }
    out
}

/// The most a corner piece's curvature bound varies over it (highest over lowest).
pub const PIECE_RATIO: f64 = 1.05;

/// The dip of each corner piece: held at its speed, with ramps outside it up to its
/// piece's `up`.
pub(super) fn dips(profile: &Profile<'_>) -> Vec<Dip> {
    let law = profile.law;
    let (a, t_min) = (law.max_accel_mm_s2, law.min_ramp_s);
    profile
        .pieces
        .iter()
        .map(|p| Dip {
            from_mm: p.from_mm,
            to_mm: p.to_mm,
            speed_mm_s: p.speed_mm_s,
            before: Some(profile.ramp(p.speed_mm_s, p.up, a, t_min, (p.from_mm, -1.0))),
            after: Some(profile.ramp(p.speed_mm_s, p.up, a, t_min, (p.to_mm, 1.0))),
        })
        .collect()
}
