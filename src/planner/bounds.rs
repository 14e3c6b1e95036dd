//! Bounds before any work: what a part will cost follows from its polygonal length, its
//! spacing, Velocity and the graded knots' count, all O(n) in the via-points, so an absurd
//! part (a unit mistake, a stray point kilometres away, two points a micrometre apart at
//! the end of a long seam) is refused at once, naming the segment that makes it absurd,
//! before a stage allocates for it.
//!
//! Memory of the stages, per unit (measured from their buffers): a graded knot about 200
//! bytes through reshaping, curvature and the solver; a dense step of the redistribution 40
//! bytes; a resampled point about 250 bytes through smoothing, the solver and the base; an
//! output sample about 150 bytes. The caps keep each stage under about 500 MB.

use super::redistribution::MAX_RESAMPLED_POINTS;
use super::{PlanError, knots};

/// The longest path planned, mm (10 km: hours of sealing, far beyond any cell's seam).
pub const MAX_PATH_MM: f64 = 1e7;

/// The most graded knots (reshaping, curvature and the solver run on them).
pub const MAX_KNOTS: usize = 2_000_000;

/// The polygonal length, the resampled count and the knot count of a part, checked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cost {
    pub length_mm: f64,
    pub resampled: usize,
    pub knots: usize,
}

/// The part's cost at `velocity` (None: `raw`, the via-points themselves, whose cost is a
/// via-point's, whatever its length), or why it is refused: an error that names a segment
/// by its first via-point.
pub fn check(pos: &[[f64; 3]], velocity: Option<f64>) -> Result<Cost, PlanError> {
    let spans: Vec<f64> = pos
        .windows(2)
        .map(|w| super::via_points::dist(w[0], w[1]))
        .collect();
    let length_mm: f64 = spans.iter().sum();
    let arg = |better: fn(f64, f64) -> bool| {
        (0..spans.len()).fold(0, |b, i| if better(spans[i], spans[b]) { i } else { b })
    };
    let (longest, shortest) = (arg(|a, b| a > b), arg(|a, b| a < b));
    let Some(velocity) = velocity else {
        return Ok(Cost {
            length_mm,
            resampled: pos.len(),
            knots: pos.len(),
        });
    };
    if length_mm > MAX_PATH_MM {
        return Err(PlanError::Segment {
            index: longest,
            message: format!(
                "a segment of {}: the path is {} long, more than the {} a plan may have",
                length(spans[longest]),
                length(length_mm),
                length(MAX_PATH_MM)
            ),
        });
    }
    let n_samp = (length_mm / spans[shortest]).round();
    let resampled = (n_samp / velocity).round();
    if resampled > MAX_RESAMPLED_POINTS as f64 {
        return Err(PlanError::Segment {
            index: shortest,
            message: format!(
                "a segment of {} in a path of {}: Velocity {velocity} would resample it to \
                 {resampled:.0} points (at most {MAX_RESAMPLED_POINTS}); thin the crowded \
                 via-points or raise Velocity",
                length(spans[shortest]),
                length(length_mm)
            ),
        });
    }
    let pieces = knots::pieces(&spans);
    let knots = pieces.iter().sum::<usize>() + 1;
    if knots > MAX_KNOTS {
        let worst = (0..pieces.len()).fold(0, |b, i| if pieces[i] > pieces[b] { i } else { b });
        return Err(PlanError::Segment {
            index: worst,
            message: format!(
                "a segment of {} among much shorter ones would be graded into {} knots \
                 ({knots} in all, at most {MAX_KNOTS}): add via-points along it",
                length(spans[worst]),
                pieces[worst]
            ),
        });
    }
    Ok(Cost {
        length_mm,
        resampled: resampled as usize,
        knots,
    })
}

/// A length in the unit that reads best: mm, m or km.
fn length(mm: f64) -> String {
    match mm {
        m if m >= 1e6 => format!("{:.1} km", m / 1e6),
        m if m >= 1e3 => format!("{:.1} m", m / 1e3),
        m => format!("{m:.3} mm"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absurd_parts_are_refused_naming_their_segment() {
        // Two points a micrometre apart at the end of a 200 m seam.
        let crowded = [
            [0.0, 0.0, 0.0],
            [0.001, 0.0, 0.0],
            [99_999.0, 0.0, 0.0],
            [-99_999.0, 5.0, 0.0],
        ];
        match check(&crowded, Some(1.2)) {
            Err(PlanError::Segment { index: 0, message }) => {
                assert!(
                    message.starts_with("a segment of 0.001 mm in a path of 300.0 m"),
                    "{message}"
                )
            }
            other => panic!("{other:?}"),
        }
        // Three hundred 200 m zig-zags: 60 km of path.
        let long: Vec<[f64; 3]> = (0..300)
            .map(|i| [if i % 2 == 0 { -1e5 } else { 1e5 }, i as f64, 0.0])
            .collect();
        assert!(matches!(
            check(&long, Some(1.2)),
            Err(PlanError::Segment { .. })
        ));
        assert!(
            check(&long, None).is_ok(),
            "raw costs a via-point, not a millimetre"
        );
        // The hood is far inside every bound.
        let hood = crate::io::hood::hood().unwrap();
        let pos: Vec<[f64; 3]> = hood.via.points().iter().map(|p| p.pos_mm).collect();
        let cost = check(&pos, Some(1.2)).unwrap();
        assert!(cost.resampled < 3000 && cost.knots < 200, "{cost:?}");
    }
}
