//! Placement: where to put the part (its `[uframe]`: a translation and a turn about the
//! base's z) so that the whole path is reachable, away from the wrist singularity, with the
//! most joint-speed margin.
//!
//! The part keeps its own tilt (the uframe's second and third ZYZ angles); the search moves
//! its centre over a grid of radii, azimuths and heights around the robot and turns it about
//! the base's z in 45 degree steps, scoring each candidate on a few hundred evenly spread
//! samples (joint speeds from their differences), then refines the best candidates by a
//! pattern search with halving steps and checks the winner on every sample. Scores:
//! unreachable or out-of-range samples rule a candidate out; then the wrist must stay
//! [`WRIST_MARGIN_DEG`] from its singularity and every axis [`RANGE_MARGIN_DEG`] inside its
//! range; among the rest the lowest largest speed ratio wins.

use super::{Robot, joint_path};
use crate::frames::Pos;
use crate::planner::{Plan, Sample};

/// Axis 5 must stay this far from 0 deg (the wrist singularity), degrees.
pub const WRIST_MARGIN_DEG: f64 = joint_path::NEAR_SINGULAR_DEG;
/// Every axis should stay this far inside its range, degrees. The search lowers the speed
/// ratio up to whatever edge it meets: on a seeded seal part (9011) it left axis 2 at
/// -74.97 deg against its -75, and slowing a zone, which moves its turn off the speed
/// ramps, took it 0.01 deg out, so no zone frequency but the fastest was in range.
pub const RANGE_MARGIN_DEG: f64 = 2.0;
/// Samples each coarse candidate is scored on.
const COARSE_SAMPLES: usize = 60;
/// Samples the refined candidates are scored on.
const FINE_SAMPLES: usize = 400;

/// The chosen placement and what it gives.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Placement {
    pub uframe: Pos,
    /// Largest joint speed ratio over the whole plan at this placement, and its axis
    /// (1-based).
    pub max_joint_speed_ratio: f64,
    pub worst_axis: usize,
    /// Largest joint acceleration ratio over the whole plan.
    pub max_joint_accel_ratio: f64,
    /// Samples over a speed or acceleration limit at this placement (0: every joint
    /// within its limits).
    pub violations: usize,
    /// Smallest |axis 5| over the plan, degrees.
    pub min_wrist_deg: f64,
    /// Smallest distance of an axis from either end of its range over the plan, degrees.
    pub min_range_deg: f64,
    pub candidates: usize,
}

impl Placement {
    /// What the search found, in words: a placement that keeps every limit, or plainly
    /// that none does and what the best one breaks.
    pub fn describe(&self) -> String {
        let figures = format!(
            "largest joint speed {:.0} % of its limit (axis {}), acceleration {:.0} %, axis 5 \
             at least {:.1} deg from its singularity, every axis at least {:.1} deg inside its \
             range",
            100.0 * self.max_joint_speed_ratio,
            self.worst_axis,
            100.0 * self.max_joint_accel_ratio,
            self.min_wrist_deg,
            self.min_range_deg
        );
        if self.violations == 0 {
            format!(
                "Placement found ({} candidates): the whole path reachable and every joint \
                 within its limits; {figures}",
                self.candidates
            )
        } else {
            format!(
                "No placement keeps every joint within its limits ({} candidates tried): the \
                 best found, given here, reaches the whole path but leaves {} over a speed or \
                 acceleration limit; {figures}. Slow the plan where they are (--auto-reorient, \
                 a lower --speed)",
                self.candidates,
                crate::words::counted(self.violations, "sample")
            )
        }
    }

    /// The `[uframe]` block to paste into a robot file, at the export's 0.001 mm and deg
    /// (pasted back, it is the frame the plan was checked and exported with).
    pub fn toml(&self) -> String {
        let [x, y, z] = self.uframe.xyz_mm;
        let [a, e, r] = self.uframe.zyz_deg;
        format!("[uframe]\nxyz_mm = [{x:.3}, {y:.3}, {z:.3}]\nzyz_deg = [{a:.3}, {e:.3}, {r:.3}]\n")
    }
}

/// A candidate's score: (wrist or a range end too close, largest speed ratio, smallest
/// |axis 5|, smallest distance from a range end; both in degrees). Lower first, by the
/// first two.
type Score = (bool, f64, f64, f64);

/// Score of a candidate: None if some sample is unreachable or out of range.
fn score(samples: &[Sample], dt: f64, robot: &Robot) -> Option<Score> {
    let jp = joint_path::solve_samples(samples, dt, robot);
    if jp.metrics.unreachable_samples > 0 {
        return None;
    }
    let limits = &robot.joints;
    let (mut min_wrist, mut min_inside) = (f64::INFINITY, f64::INFINITY);
    for q in &jp.q {
        for (a, l) in limits.iter().enumerate() {
            let d = q[a].to_degrees();
            if d < l.min_deg || d > l.max_deg {
                return None;
            }
            min_inside = min_inside.min(d - l.min_deg).min(l.max_deg - d);
        }
        min_wrist = min_wrist.min(robot.kinematics.model_t5(*q).to_degrees().abs());
    }
    Some((
        min_wrist < WRIST_MARGIN_DEG || min_inside < RANGE_MARGIN_DEG,
        jp.metrics.max_joint_speed_ratio,
        min_wrist,
        min_inside,
    ))
}

fn better(a: &Score, b: &Score) -> bool {
    (a.0, a.1) < (b.0, b.1)
}

/// Every `count`-th sample of the plan, and their spacing in seconds.
fn spread(plan: &Plan, count: usize) -> (Vec<Sample>, f64) {
    let n = plan.samples().len();
    let step = (n / count.max(1)).max(1);
    let picked = plan.samples().iter().step_by(step).copied().collect();
    (picked, step as f64 * plan.params().ts_s)
}

/// The part's frame placed with its centre at `centre` (base frame, mm) and turned by
/// `turn_deg` about the base's z, keeping its tilt in the base frame; as a $UFRAME, in the
/// world ($BASE times it).
fn candidate(robot: &Robot, centre_part: [f64; 3], centre: [f64; 3], turn_deg: f64) -> Pos {
    use crate::frames::pose;
    let [a, e, r] = pose::to_pos(&robot.base_from_part()).zyz_deg;
    let zyz_deg = [wrap_deg(a + turn_deg), e, r];
    let rot = crate::frames::euler::matrix_from_zyz(zyz_deg.map(f64::to_radians));
    let moved: [f64; 3] = std::array::from_fn(|i| {
        centre[i] - (0..3).map(|k| rot[i][k] * centre_part[k]).sum::<f64>()
    });
    let in_base = Pos {
        xyz_mm: moved,
        zyz_deg,
    };
    if robot.base.is_zero() {
        return in_base;
    }
    pose::to_pos(&(pose::from_pos(&robot.base) * pose::from_pos(&in_base)))
}

fn wrap_deg(a: f64) -> f64 {
    let w = a - 360.0 * (a / 360.0).round();
    if w <= -180.0 { w + 360.0 } else { w }
}

/// Searches a placement for `plan` on `robot`; None if no candidate reaches the whole path.
pub fn search(plan: &Plan, robot: &Robot) -> Option<Placement> {
    let n = plan.samples().len() as f64;
    let centre_part: [f64; 3] =
        std::array::from_fn(|i| plan.samples().iter().map(|s| s.pos_mm[i]).sum::<f64>() / n);
    let reach = robot.kinematics.c2 + robot.kinematics.c3 + robot.kinematics.a1;
    let (coarse, dt_coarse) = spread(plan, COARSE_SAMPLES);
    let (fine, dt_fine) = spread(plan, FINE_SAMPLES);
    let mut tried = 0;
    let at = |x: &[f64; 4]| {
        let [r, phi, z, turn] = *x;
        let c = [r * phi.to_radians().cos(), r * phi.to_radians().sin(), z];
        Robot {
            uframe: candidate(robot, centre_part, c, turn),
            ..robot.clone()
        }
    };
    let mut ranked: Vec<([f64; 4], Score)> = Vec::new();
    for i in 0..8 {
        let r = reach * (0.45 + 0.06 * i as f64);
        for phi in (-60..=60).step_by(20) {
            for k in 0..9 {
                let z = robot.kinematics.c1 + reach * (-0.7 + 0.15 * k as f64);
                for t in 0..8 {
                    let x = [r, phi as f64, z, 45.0 * t as f64];
                    tried += 1;
                    if let Some(s) = score(&coarse, dt_coarse, &at(&x)) {
                        ranked.push((x, s));
                    }
                }
            }
        }
    }
    ranked.sort_by(|a, b| {
        (a.1.0, a.1.1)
            .partial_cmp(&(b.1.0, b.1.1))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let mut best: Option<([f64; 4], Score)> = None;
    for (x0, _) in ranked.into_iter().take(6) {
        let Some(mut s) = score(&fine, dt_fine, &at(&x0)) else {
            continue;
        };
        let mut x = x0;
        let mut step = [reach * 0.03, 5.0, reach * 0.075, 22.5];
        for _ in 0..5 {
            let mut moved = true;
            while moved {
                moved = false;
                for d in 0..4 {
                    for sign in [-1.0, 1.0] {
                        let mut y = x;
                        y[d] += sign * step[d];
                        tried += 1;
                        if let Some(sy) = score(&fine, dt_fine, &at(&y))
                            && better(&sy, &s)
                        {
                            (x, s, moved) = (y, sy, true);
                        }
                    }
                }
            }
            step = step.map(|v| v * 0.5);
        }
        if best.as_ref().is_none_or(|b| better(&s, &b.1)) {
            best = Some((x, s));
        }
    }
    let (x, _) = best?;
    let placed = at(&x);
    let (_, ratio, wrist, inside) = score(plan.samples(), plan.params().ts_s, &placed)?;
    let whole = joint_path::solve(plan, &placed).metrics;
    Some(Placement {
        uframe: placed.uframe,
        max_joint_speed_ratio: ratio,
        worst_axis: whole.worst_axis,
        max_joint_accel_ratio: whole.max_joint_accel_ratio,
        violations: whole.joint_limit_violations,
        min_wrist_deg: wrist,
        min_range_deg: inside,
        candidates: tried,
    })
}
