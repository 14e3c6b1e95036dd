//! Input stage (thesis 3.1.1): via-points with positions in mm, a tool quaternion and a region.

use serde::{Deserialize, Serialize};

use super::PlanError;
use super::program::{Geometry, Move};

/// Valid range of a via-point's blend, mm (`0`: `fine`, through the point).
pub const BLEND_RANGE_MM: (f64, f64) = (0.0, 1000.0);

/// The fewest via-points the planner needs: three, so that every stage has a curvature
/// (3.26) and an angle between two segments (3.29) to work on.
pub const MIN_VIA_POINTS: usize = 3;

/// Two consecutive via-points closer than this (mm) are refused: the arc-length
/// redistribution (3.28) cannot place samples between them.
pub const MIN_SPACING_MM: f64 = 1e-3;

/// Whether a via-point belongs to the technological path (the process runs) or to a
/// re-orientation area (the tool turns, the process may pause).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Region {
    #[default]
    Tech,
    Reorient,
}

impl Region {
    /// The name used in CSV files.
    pub fn as_str(self) -> &'static str {
        match self {
            Region::Tech => "tech",
            Region::Reorient => "reorient",
        }
    }
}

/// One via-point. The quaternion is `[w, x, y, z]` and need not be unit on input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViaPoint {
    pub pos_mm: [f64; 3],
    pub quat: [f64; 4],
    pub region: Region,
}

/// The largest |coordinate| of a via-point, mm (100 m: any robot cell). Beyond it a part is
/// a unit mistake, and its arc length alone would ask for billions of samples.
pub const MAX_COORDINATE_MM: f64 = 100_000.0;

/// A checked list of via-points: finite values within [`MAX_COORDINATE_MM`], non-zero
/// quaternions, at least [`MIN_VIA_POINTS`], no two consecutive points coincident.
#[derive(Clone, Debug, PartialEq)]
pub struct ViaPoints {
    points: Vec<ViaPoint>,
    /// A process speed from a via-point on, mm/s, where the part gives one
    /// ([`ViaPoints::with_speeds`]); empty where it gives none.
    speeds: Vec<Option<f64>>,
    /// How the path reaches each via-point ([`ViaPoints::with_moves`]); empty: smooth.
    moves: Vec<Move>,
    /// How far the path may pass from each via-point's corner, mm
    /// ([`ViaPoints::with_blends`]); empty, or `None` at a via-point: the planner's own
    /// rounding within half the tolerance.
    blends: Vec<Option<f64>>,
}

/// A maximal run of re-orientation via-points, by index (inclusive).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Zone {
    pub first: usize,
    pub last: usize,
}

impl ViaPoints {
    /// Checks the points; errors name the via-point by its 0-based index.
    pub fn new(points: Vec<ViaPoint>) -> Result<Self, PlanError> {
        if points.len() < MIN_VIA_POINTS {
            return Err(PlanError::TooFewPoints {
                got: points.len(),
                need: MIN_VIA_POINTS,
            });
        }
        for (index, p) in points.iter().enumerate() {
            if p.pos_mm.iter().chain(&p.quat).any(|v| !v.is_finite()) {
                return Err(PlanError::ViaPoint {
                    index,
                    message: "position and quaternion must be finite numbers".into(),
                });
            }
            if let Some(c) = p.pos_mm.iter().position(|v| v.abs() > MAX_COORDINATE_MM) {
                return Err(PlanError::ViaPoint {
                    index,
                    message: format!(
                        "{} = {:e} mm is beyond any robot cell (|x|, |y|, |z| at most {MAX_COORDINATE_MM} mm)",
                        ["x", "y", "z"][c],
                        p.pos_mm[c]
                    ),
                });
            }
            // Scaled, so that a tiny quaternion (1e-320) does not underflow to 0.
            let big = p.quat.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let norm = if big > 0.0 {
                big * p.quat.iter().map(|v| (v / big).powi(2)).sum::<f64>().sqrt()
            } else {
                0.0
            };
            if norm < 1e-9 {
                let message = if p.quat.iter().all(|v| *v == 0.0) {
                    "the quaternion is zero (qw, qx, qy, qz all 0)".into()
                } else {
                    format!(
                        "the quaternion's norm {norm:e} is too small to give an orientation (at least 1e-9)"
                    )
                };
                return Err(PlanError::ViaPoint { index, message });
            }
        }
        for (index, w) in points.windows(2).enumerate() {
            let d = dist(w[0].pos_mm, w[1].pos_mm);
            if d < MIN_SPACING_MM {
                return Err(PlanError::ViaPoint {
                    index: index + 1,
                    message: format!(
                        "coincides with the previous via-point ({d:.2e} mm apart; \
                         at least {MIN_SPACING_MM} mm needed)"
                    ),
                });
            }
        }
        Ok(Self {
            points,
            speeds: Vec::new(),
            moves: Vec::new(),
            blends: Vec::new(),
        })
    }

    /// `points` (checked as [`ViaPoints::new`] does) with this part's speeds, moves and
    /// blends: the same part with its positions, orientations or regions changed.
    pub fn with_points(&self, points: Vec<ViaPoint>) -> Result<Self, PlanError> {
        ViaPoints::new(points)?
            .with_speeds(self.speeds.clone())?
            .with_moves(self.moves.clone())?
            .with_blends(self.blends.clone())
    }

    /// The same part with the tool quaternions `quats`, one a via-point.
    pub fn with_quats(&self, quats: impl IntoIterator<Item = [f64; 4]>) -> Result<Self, PlanError> {
        let points = self
            .points
            .iter()
            .zip(quats)
            .map(|(p, quat)| ViaPoint { quat, ..*p })
            .collect();
        self.with_points(points)
    }

    /// The same points reached by `moves`, one a via-point (an empty list: all smooth);
    /// the lines and arcs are checked ([`Geometry::of`]: a `C` pairs with the next, an
    /// arc's points are not on one line).
    pub fn with_moves(self, moves: Vec<Move>) -> Result<Self, PlanError> {
        if !moves.is_empty() && moves.len() != self.points.len() {
            return Err(PlanError::Param {
                field: "move",
                message: format!("{} moves for {} via-points", moves.len(), self.points.len()),
            });
        }
        let moves = if moves.iter().all(|m| *m == Move::Smooth) {
            Vec::new()
        } else {
            moves
        };
        let pos: Vec<[f64; 3]> = self.points.iter().map(|p| p.pos_mm).collect();
        Geometry::of(&pos, &moves)?;
        Ok(Self { moves, ..self })
    }

    /// The same points with a blend at some of them, mm (`None`: the planner's rounding),
    /// one entry a via-point; each within [`BLEND_RANGE_MM`].
    pub fn with_blends(self, blends: Vec<Option<f64>>) -> Result<Self, PlanError> {
        let blends = self.per_point(blends, ("blend_mm", "blends", "mm"), BLEND_RANGE_MM)?;
        Ok(Self { blends, ..self })
    }

    /// How the path reaches each via-point; empty when every move is smooth.
    pub fn moves(&self) -> &[Move] {
        &self.moves
    }

    /// The blend at each via-point, mm; empty when the part gives none.
    pub fn blends(&self) -> &[Option<f64>] {
        &self.blends
    }

    /// The program's geometry between the via-points ([`Geometry`]).
    pub fn geometry(&self) -> Geometry {
        let pos: Vec<[f64; 3]> = self.points.iter().map(|p| p.pos_mm).collect();
        Geometry::of(&pos, &self.moves).unwrap_or_else(|_| Geometry::smooth(pos.len() - 1))
    }

    /// The same points with a process speed (mm/s) set from some of them on, one entry a
    /// via-point (`None`: the speed before it goes on), as a `speed_mm_s` column gives it;
    /// each within [`super::params::SPEED_RANGE_MM_S`].
    /// An empty list sets none.
    pub fn with_speeds(self, speeds: Vec<Option<f64>>) -> Result<Self, PlanError> {
        let range = super::params::SPEED_RANGE_MM_S;
        let speeds = self.per_point(speeds, ("speed_mm_s", "speeds", "mm/s"), range)?;
        Ok(Self { speeds, ..self })
    }

    /// `values`, one a via-point or none, each within `(lo, hi)`; an empty list where every
    /// one is `None`. `(field, plural, unit)` name them in errors.
    fn per_point(
        &self,
        values: Vec<Option<f64>>,
        (field, plural, unit): (&'static str, &str, &str),
        (lo, hi): (f64, f64),
    ) -> Result<Vec<Option<f64>>, PlanError> {
        if !values.is_empty() && values.len() != self.points.len() {
            return Err(PlanError::Param {
                field,
                message: format!(
                    "{} {plural} for {} via-points",
                    values.len(),
                    self.points.len()
                ),
            });
        }
        let bad = |v: &Option<f64>| v.is_some_and(|v| !(v.is_finite() && (lo..=hi).contains(&v)));
        if let Some(index) = values.iter().position(bad) {
            return Err(PlanError::ViaPoint {
                index,
                message: format!(
                    "{field} {} is outside its valid range {lo}..{hi} {unit}",
                    values[index].unwrap_or_default()
                ),
            });
        }
        Ok(if values.iter().all(Option::is_none) {
            Vec::new()
        } else {
            values
        })
    }

    pub fn points(&self) -> &[ViaPoint] {
        &self.points
    }

    /// The process speed set at each via-point, mm/s (`None`: the one before goes on);
    /// empty when the part sets none.
    pub fn speeds(&self) -> &[Option<f64>] {
        &self.speeds
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The re-orientation zones: maximal runs of `Region::Reorient` points, in path order.
    pub fn zones(&self) -> Vec<Zone> {
        let mut zones = Vec::new();
        let mut start = None;
        for (i, p) in self.points.iter().enumerate() {
            match (p.region, start) {
                (Region::Reorient, None) => start = Some(i),
                (Region::Tech, Some(s)) => {
                    zones.push(Zone {
                        first: s,
                        last: i - 1,
                    });
                    start = None;
                }
                _ => {}
            }
        }
        if let Some(s) = start {
            zones.push(Zone {
                first: s,
                last: self.points.len() - 1,
            });
        }
        zones
    }
}

/// Euclidean distance, mm, of two positions as the planner stores them (plain arrays:
/// `Copy`, serde, one layout with the CSV); nalgebra does the geometry.
pub fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    nalgebra::distance(&nalgebra::Point3::from(a), &nalgebra::Point3::from(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vp(x: f64, region: Region) -> ViaPoint {
        ViaPoint {
            pos_mm: [x, 0.0, 0.0],
            quat: [1.0, 0.0, 0.0, 0.0],
            region,
        }
    }

    #[test]
    fn zones_are_maximal_runs() {
        use Region::*;
        let pts = [Tech, Reorient, Reorient, Tech, Reorient]
            .iter()
            .enumerate()
            .map(|(i, r)| vp(i as f64, *r))
            .collect();
        let v = ViaPoints::new(pts).unwrap();
        assert_eq!(
            v.zones(),
            vec![Zone { first: 1, last: 2 }, Zone { first: 4, last: 4 }]
        );
    }

    #[test]
    fn refuses_bad_points() {
        assert!(matches!(
            ViaPoints::new(vec![vp(0.0, Region::Tech), vp(1.0, Region::Tech)]),
            Err(PlanError::TooFewPoints { got: 2, .. })
        ));
        let mut pts: Vec<_> = (0..4).map(|i| vp(i as f64, Region::Tech)).collect();
        pts[2].quat = [0.0; 4];
        assert!(matches!(
            ViaPoints::new(pts.clone()),
            Err(PlanError::ViaPoint { index: 2, .. })
        ));
        pts[2].quat = [1.0, 0.0, 0.0, 0.0];
        pts[3].pos_mm = pts[2].pos_mm;
        assert!(matches!(
            ViaPoints::new(pts.clone()),
            Err(PlanError::ViaPoint { index: 3, .. })
        ));
        pts[3].pos_mm[1] = f64::INFINITY;
        assert!(matches!(
            ViaPoints::new(pts),
            Err(PlanError::ViaPoint { index: 3, .. })
        ));
    }
}
