//! `--spin robot`: where the part fixes only the tool's z axis (normals, or a freed spin),
//! the spin about it chosen for the robot.
//!
//! The steady frame ([`crate::frames::normal::steady`]) already turns the tool about its z
//! as little as the z axes allow; what is left free is one angle psi about z for the whole
//! path, q_i Rz(psi), which moves no tool centre point (it lies on z) and adds no motion.
//! Each psi of [`SPIN_STEP_DEG`] around the turn is solved in joint space (on one plan, its
//! samples spun: see [`judge`]), and the first by (samples out of reach, samples over a limit, the joints' largest use of
//! their speed and acceleration, the least margin to a range end) is kept. A search over
//! one angle, not a dynamic programme over one a via-point: a spin that changes along the
//! path would turn the tool that the steady frame keeps still.

use rayon::prelude::*;

use super::{Robot, joint_path};
use crate::planner::{Params, Plan, PlanError, Sample, ViaPoints, plan};

/// The step in which the joints' use and margin are compared (2 %).
pub const FIGURE_STEP: f64 = 0.02;

/// The best spins by their spun samples that are planned again as they will run.
pub const VERIFIED: usize = 4;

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
    via.with_quats(via.points().iter().map(|p| turned(p.quat, spin_deg)))
}

/// The tool quaternion `q` turned by `spin_deg` about its own z axis: q Rz(psi).
fn turned(q: [f64; 4], spin_deg: f64) -> [f64; 4] {
    let (s, c) = (0.5 * spin_deg.to_radians()).sin_cos();
    let [w, x, y, z] = q;
    // (w, x, y, z) (c, 0, 0, s)
    [w * c - z * s, x * c + y * s, y * c - x * s, z * c + w * s]
}

/// The figures of the plan `p` with every sample's tool spun by `spin_deg`, on `robot`.
///
/// The spin is a right product by one unit quaternion: an orthogonal map of the four
/// quaternion channels, which commutes with every stage the channels go through when
/// Acc_or is 1 (the hemisphere test's dot products, the knots' normalised blends, the
/// solver and the cascade, linear with one set of coefficients for all channels, the
/// sampling's interpolation, the normalisation, and the turn angles the zones are widened
/// by). So the plan of the spun via-points is `p`'s samples spun, and one plan serves every
/// spin tried (a smoothed orientation, Acc_or < 1, is planned again for each).
fn judge(p: &Plan, robot: &Robot, spin_deg: f64) -> Chosen {
    let samples: Vec<Sample> = p
        .samples()
        .iter()
        .map(|s| Sample {
            quat: turned(s.quat, spin_deg),
            ..*s
        })
        .collect();
    let jp = joint_path::solve_samples(&samples, p.params().ts_s, robot);
    let m = &jp.metrics;
    let mut least_margin = f64::INFINITY;
    for q in &jp.q {
        for (a, l) in robot.joints.iter().enumerate() {
            let v = q[a].to_degrees();
            let width = l.max_deg - l.min_deg;
            least_margin = least_margin.min((v - l.min_deg).min(l.max_deg - v) / width);
        }
    }
    Chosen {
        spin_deg,
        unreachable: m.unreachable_samples,
        over_limit: m.joint_limit_violations,
        largest_use: m.max_joint_speed_ratio.max(m.max_joint_accel_ratio),
        least_margin,
    }
}

/// The best spin of `via` (quaternions in their steady frame) for `robot`, and the steady
/// frame's own figures; an error where not even the steady frame plans.
pub fn choose(
    via: &ViaPoints,
    params: &Params,
    robot: &Robot,
) -> Result<(Chosen, Chosen), PlanError> {
    let steady_plan = plan(via, params)?;
    let steps = (360.0 / SPIN_STEP_DEG).round() as usize;
    let tried: Vec<Chosen> = (0..steps)
        .into_par_iter()
        .filter_map(|k| {
            let deg = k as f64 * SPIN_STEP_DEG;
            let deg = if deg > 180.0 { deg - 360.0 } else { deg };
            if params.acc_or == 1.0 {
                Some(judge(&steady_plan, robot, deg))
            } else {
                let p = plan(&spun(via, deg).ok()?, params).ok()?;
                Some(judge(&p, robot, deg))
            }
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
    // The spun samples are the spun part's plan to the last bit or two, but where two arm
    // configurations lie equally near home the first sample's pick can flip on such a bit:
    // the best few are planned as they will be, and the best of those kept.
    let mut ranked = tried;
    let order = |a: &Chosen, b: &Chosen| {
        a.key()
            .cmp(&b.key())
            .then(a.spin_deg.abs().total_cmp(&b.spin_deg.abs()))
    };
    ranked.sort_by(order);
    // The first whose plan agrees with its spun samples ends the search (the steady frame's
    // own plan is the one its figures came from).
    let mut verified: Vec<Chosen> = Vec::new();
    for c in ranked.iter().take(VERIFIED) {
        let real = if c.spin_deg == 0.0 {
            steady.clone()
        } else {
            let Ok(p) = spun(via, c.spin_deg).and_then(|v| plan(&v, params)) else {
                continue;
            };
            Chosen {
                spin_deg: c.spin_deg,
                ..judge(&p, robot, 0.0)
            }
        };
        let agrees = real.key() == c.key();
        verified.push(real);
        if agrees {
            break;
        }
    }
    let best = verified
        .into_iter()
        .chain(std::iter::once(steady.clone()))
        .min_by(order)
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

    #[test]
    fn the_plan_of_a_spun_part_is_the_plan_s_samples_spun() {
        let hood = crate::io::hood::hood().unwrap();
        let params = Params::default();
        let p = plan(&hood.via, &params).unwrap();
        let q = plan(&spun(&hood.via, 75.0).unwrap(), &params).unwrap();
        assert_eq!(p.samples().len(), q.samples().len());
        for (a, b) in p.samples().iter().zip(q.samples()) {
            let t = turned(a.quat, 75.0);
            let dot: f64 = (0..4).map(|c| t[c] * b.quat[c]).sum();
            assert!(dot.abs() > 1.0 - 1e-12, "{t:?} against {:?}", b.quat);
            assert_eq!(a.pos_mm, b.pos_mm);
        }
    }
}
