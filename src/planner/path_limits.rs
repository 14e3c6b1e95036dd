//! Limits along the path that a model outside the planner sets: the robot's joints
//! (`robot::shaping` makes them from a plan's joint path). At arc s the tool's speed v and
//! its acceleration a = dv/dt along the path must keep
//!
//!   v <= v_max(s)   and, for each term k,   |b_k(s) a + c_k(s) v^2| <= 1,
//!
//! the form every joint's acceleration takes along a fixed geometry: q_a(t) = q_a(s(t)) has
//! the acceleration q_a'(s) a + q_a''(s) v^2 (derivatives in arc), within alpha_a where
//! |q_a' / alpha_a a + q_a'' / alpha_a v^2| <= 1. The signs matter: braking into a turn can
//! take some of an axis's acceleration off it. The time law ([`super::time_law`]) holds
//! v_max like a corner's bound (pieces held at their lowest, ramps outside them) and keeps
//! every ramp within the terms.

use super::PlanError;

/// The limits at points along the arc, in order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PathLimits {
    /// Arc of each point along the plan's geometry, mm, non-decreasing.
    pub arc_mm: Vec<f64>,
    /// Top speed at each point, mm/s (infinite: none).
    pub speed_mm_s: Vec<f64>,
    /// How many terms each point has.
    pub terms_per_point: usize,
    /// The terms (b_k, c_k), s^2/mm and s^2/mm^2, point after point.
    pub terms: Vec<[f64; 2]>,
}

/// [`PathLimits`] on each segment of a base (sample j to j + 1): the lowest speed, and the
/// largest |b| and |c| of any term, of the points inside the segment and the nearest on
/// either side of it; and the points themselves, for a ramp's exact check.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentLimits<'a> {
    pub speed_mm_s: Vec<f64>,
    pub accel_weight: Vec<f64>,
    pub speed_sq_weight: Vec<f64>,
    pub points: &'a PathLimits,
}

impl PathLimits {
    /// The lengths agree, the arc does not decrease, the speeds are positive and the
    /// terms finite.
    pub fn validate(&self) -> Result<(), PlanError> {
        let n = self.arc_mm.len();
        let bad = |message: String| PlanError::Param {
            field: "path limits",
            message,
        };
        if self.speed_mm_s.len() != n || self.terms.len() != n * self.terms_per_point {
            return Err(bad(format!(
                "{n} arcs, {} speeds and {} terms ({} a point)",
                self.speed_mm_s.len(),
                self.terms.len(),
                self.terms_per_point
            )));
        }
        // A NaN counts as a decrease.
        let rises = |i: usize| {
            self.arc_mm[i]
                .partial_cmp(&self.arc_mm[i - 1])
                .is_some_and(|o| o.is_ge())
        };
        if let Some(i) = (1..n).find(|&i| !rises(i)) {
            return Err(bad(format!("the arc decreases at point {}", i + 1)));
        }
        let finite = self.terms.iter().flatten().all(|x| x.is_finite());
        let ok = (0..n).all(|i| self.arc_mm[i].is_finite() && self.speed_mm_s[i] > 0.0);
        if !(ok && finite) {
            return Err(bad("a speed not above 0, or a term not finite".into()));
        }
        Ok(())
    }

    /// The terms of point `i`.
    pub fn terms_at(&self, i: usize) -> &[[f64; 2]] {
        let k = self.terms_per_point;
        &self.terms[i * k..(i + 1) * k]
    }

    /// The points `first..=last` that bound arcs `lo..=hi`: those inside and the nearest on
    /// either side (None without points).
    pub fn points_over(&self, lo: f64, hi: f64) -> Option<(usize, usize)> {
        let n = self.arc_mm.len();
        let first = self.arc_mm.partition_point(|a| *a < lo).checked_sub(1);
        let last = self
            .arc_mm
            .partition_point(|a| *a <= hi)
            .min(n.checked_sub(1)?);
        let first = first.unwrap_or(0);
        Some((first.min(last), last))
    }

    /// The limits on each segment of the base whose arc at each sample is `arc`.
    pub fn on_segments(&self, arc: &[f64]) -> SegmentLimits<'_> {
        let segments = arc.len().saturating_sub(1);
        let mut out = SegmentLimits {
            speed_mm_s: vec![f64::INFINITY; segments],
            accel_weight: vec![0.0; segments],
            speed_sq_weight: vec![0.0; segments],
            points: self,
        };
        for j in 0..segments {
            let Some((first, last)) = self.points_over(arc[j], arc[j + 1]) else {
                break;
            };
            for i in first..=last {
                out.speed_mm_s[j] = out.speed_mm_s[j].min(self.speed_mm_s[i]);
                for [b, c] in self.terms_at(i) {
                    out.accel_weight[j] = out.accel_weight[j].max(b.abs());
                    out.speed_sq_weight[j] = out.speed_sq_weight[j].max(c.abs());
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> PathLimits {
        PathLimits {
            arc_mm: vec![0.0, 1.0, 2.0, 3.0],
            speed_mm_s: vec![100.0, 50.0, f64::INFINITY, 80.0],
            terms_per_point: 1,
            terms: vec![[0.0, 0.0], [-1e-3, 0.0], [0.0, 1e-4], [2e-3, -3e-4]],
        }
    }

    #[test]
    fn a_segment_takes_the_strictest_point_in_or_next_to_it() {
        let l = limits();
        l.validate().unwrap();
        // Segments 0-0.5, 0.5-1.5, 1.5-2.5, 2.5-3.
        let s = l.on_segments(&[0.0, 0.5, 1.5, 2.5, 3.0]);
        assert_eq!(s.speed_mm_s, vec![50.0, 50.0, 50.0, 80.0]);
        assert_eq!(s.accel_weight, vec![1e-3, 1e-3, 2e-3, 2e-3]);
        assert_eq!(s.speed_sq_weight, vec![0.0, 1e-4, 3e-4, 3e-4]);
        assert_eq!(l.points_over(1.5, 2.5), Some((1, 3)));
        assert_eq!(l.points_over(-1.0, 0.0), Some((0, 1)));
        assert_eq!(l.points_over(3.5, 4.0), Some((3, 3)));
    }

    #[test]
    fn bad_limits_are_refused() {
        let mut l = limits();
        l.arc_mm[2] = 0.5;
        assert!(l.validate().unwrap_err().to_string().contains("point 3"));
        let mut l = limits();
        l.speed_mm_s[0] = 0.0;
        assert!(l.validate().is_err());
        let mut l = limits();
        l.terms.pop();
        assert!(l.validate().is_err());
        let mut l = limits();
        l.terms[1][1] = f64::NAN;
        assert!(l.validate().is_err());
    }
}
