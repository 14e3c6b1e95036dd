//! `--spin robot`: where the part fixes only the tool's z axis (normals, or a freed spin),
//! the spin about it chosen for the robot.
//!
//! The steady frame ([`crate::frames::normal::steady`]) already turns the tool about its z
//! as little as the z axes allow; what is left free is one angle psi about z for the whole
//! path, q_i Rz(psi), which moves no tool centre point (it lies on z) and adds no motion.
//! Each psi of [`SPIN_STEP_DEG`] around the turn is planned and solved in joint space, and
//! the first by (samples out of reach, samples over a limit, the joints' largest use of
//! their speed and acceleration, the least margin to a range end) is kept. A search over
//! one angle, not a dynamic programme over one a via-point: a spin that changes along the
//! path would turn the tool that the steady frame keeps still.

use rayon::prelude::*;

use super::{Robot, joint_path};
use crate::planner::{Params, PlanError, ViaPoints, plan};

/// The step in which the joints' use and margin are compared (2 %).
pub const FIGURE_STEP: f64 = 0.02;

/// The spins tried, degrees apart.
pub const SPIN_STEP_DEG: f64 = 15.0;

/// The spin chosen, and the figures it was chosen by.
#[derive(Clone, Debug, PartialEq)]
pub struct Chosen {
    /// Spin about the tool's z, degrees (-180..180).
    pub spin_deg: f64,
    pub unreachable: usize,
    pub over_limit: usize,
    /// The largest speed or acceleration share of a limit, over the axes.
    pub largest_use: f64,
    /// The least distance of an axis to either end of its range, as a share of the range.
    pub least_margin: f64,
}

impl Chosen {
    /// One line for the table.
    pub fn describe(&self, steady: &Chosen) -> String {
        format!(
            "Spin chosen for the robot: {:+.0} deg about the tool's z from the steady frame \
             (joints' largest use {:.0} %, least range margin {:.0} %; steady: {:.0} %, {:.0} %)\n",
            self.spin_deg,
            100.0 * self.largest_use,
            100.0 * self.least_margin,
            100.0 * steady.largest_use,
            100.0 * steady.least_margin
        )
    }

    /// Lower is better: reach, then limits, then use, then margin, the last two in steps of
    /// [`FIGURE_STEP`] (a spin that gains less is not worth turning the tool for: the
    /// smallest spin of the best step wins).
    fn key(&self) -> (usize, usize, i64, i64) {
        let step = |x: f64| (x / FIGURE_STEP).round() as i64;
        (
            self.unreachable,
            self.over_limit,
            step(self.largest_use),
            -step(self.least_margin),
        )
    }
}

/// Every quaternion of `via` turned by `spin_deg` about its own z axis: q Rz(psi).
pub fn spun(via: &ViaPoints, spin_deg: f64) -> Result<ViaPoints, PlanError> {
    let (s, c) = (0.5 * spin_deg.to_radians()).sin_cos();
    // (w, x, y, z) (c, 0, 0, s)
    via.with_quats(via.points().iter().map(|p| {
        let [w, x, y, z] = p.quat;
        [w * c - z * s, x * c + y * s, y * c - x * s, z * c + w * s]
    }))
}

/// The figures of `via` spun by `spin_deg`, planned with `params` on `robot`.
fn judge(via: &ViaPoints, params: &Params, robot: &Robot, spin_deg: f64) -> Option<Chosen> {
    let p = plan(&spun(via, spin_deg).ok()?, params).ok()?;
    let jp = joint_path::solve(&p, robot);
    let m = &jp.metrics;
    let mut least_margin = f64::INFINITY;
    for q in &jp.q {
        for (a, l) in robot.joints.iter().enumerate() {
            let v = q[a].to_degrees();
            let width = l.max_deg - l.min_deg;
            least_margin = least_margin.min((v - l.min_deg).min(l.max_deg - v) / width);
        }
    }
    Some(Chosen {
        spin_deg,
        unreachable: m.unreachable_samples,
        over_limit: m.joint_limit_violations,
        largest_use: m.max_joint_speed_ratio.max(m.max_joint_accel_ratio),
        least_margin,
    })
}

/// The best spin of `via` (quaternions in their steady frame) for `robot`, and the steady
/// frame's own figures; an error where not even the steady frame plans.
pub fn choose(
    via: &ViaPoints,
    params: &Params,
    robot: &Robot,
) -> Result<(Chosen, Chosen), PlanError> {
    plan(via, params)?;
    let steps = (360.0 / SPIN_STEP_DEG).round() as usize;
    let tried: Vec<Chosen> = (0..steps)
        .into_par_iter()
        .filter_map(|k| {
            let deg = k as f64 * SPIN_STEP_DEG;
            judge(
                via,
                params,
                robot,
                if deg > 180.0 { deg - 360.0 } else { deg },
            )
        })
        .collect();
    let steady = tried
        .iter()
        .find(|c| c.spin_deg == 0.0)
        .cloned()
        .ok_or_else(|| PlanError::Param {
            field: "spin",
            message: "the part's steady frame gives no joint path".into(),
        })?;
    let best = tried
        .into_iter()
        .min_by(|a, b| {
            a.key()
                .cmp(&b.key())
                .then(a.spin_deg.abs().total_cmp(&b.spin_deg.abs()))
        })
        .unwrap_or_else(|| steady.clone());
    Ok((best, steady))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::{Region, ViaPoint};

    #[test]
    fn a_spin_keeps_the_z_axis_and_turns_x_about_it() {
        let via = ViaPoints::new(
            (0..3)
                .map(|i| ViaPoint {
                    pos_mm: [i as f64 * 10.0, 0.0, 0.0],
                    quat: [0.0, 1.0, 0.0, 0.0],
                    region: Region::Tech,
                })
                .collect(),
        )
        .unwrap();
        let s = spun(&via, 90.0).unwrap();
        let q = s.points()[1].quat;
        let z = crate::frames::normal::z_axis(q);
        assert!((z[2] + 1.0).abs() < 1e-12, "{z:?}");
        let u = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            q[0], q[1], q[2], q[3],
        ));
        let x = u * nalgebra::Vector3::x();
        // Rx(pi) takes x to x; turned 90 deg about the tool's own z (world -z): x -> -y.
        assert!(
            (x - nalgebra::Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-12,
            "{x:?}"
        );
    }
}
