//! Forward and inverse kinematics of an ortho-parallel arm with a spherical wrist, after
//! Brandstoetter, Angerer and Hofbaur, "An analytical solution of the inverse kinematics
//! problem of industrial serial manipulators with an ortho-parallel basis and a spherical
//! wrist" (2014).
//!
//! Written here rather than taken from the `rs-opw-kinematics` crate: that crate pins an
//! older nalgebra (0.33, beside our 0.35) and brings a path planner with its own random and
//! collision stacks, and along a trajectory we want one closed-form branch per sample, not
//! eight solutions sorted each time.
//!
//! Model (all joints zero: every link straight up): wrist centre
//! c = Rz(t1) [c2 sin t2 + k sin(t2 + t3 + psi3) + a1, b, c2 cos t2 + k cos(t2 + t3 + psi3)] + [0, 0, c1],
//! k = sqrt(a2^2 + c3^2), psi3 = atan2(a2, c3); orientation R = Rz(t1) Ry(t2 + t3) Rz(t4) Ry(t5) Rz(t6);
//! flange p = c + c4 R e_z. Joint values of the robot: q = sign * t - offset, except that a
//! parallelogram-driven axis 3 ([`Opw::forearm_absolute`]) reads q3 = sign3 (t2 + t3) - offset3.

use serde::{Deserialize, Serialize};

use crate::frames::Pose;
use crate::frames::pose;

/// OPW parameters (mm) and the map to the robot's joint conventions.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Opw {
    pub a1: f64,
    pub a2: f64,
    pub b: f64,
    pub c1: f64,
    pub c2: f64,
    pub c3: f64,
    pub c4: f64,
    pub offsets_deg: [f64; 6],
    pub signs: [i8; 6],
    /// Axis 3 is driven through a parallelogram, so the controller reads the forearm's own
    /// angle: q3 = sign3 (t2 + t3) - offset3 instead of sign3 t3 - offset3.
    #[serde(default)]
    pub forearm_absolute: bool,
}

fn rz(t: f64) -> [[f64; 3]; 3] {
    let (s, c) = t.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

fn ry(t: f64) -> [[f64; 3]; 3] {
    let (s, c) = t.sin_cos();
    [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
}

fn rot(r: [[f64; 3]; 3]) -> Pose {
    pose::pose(r, [0.0; 3])
}

impl Opw {
    /// psi3 = atan2(a2, c3), the forearm offset angle.
    pub fn psi3(&self) -> f64 {
        self.a2.atan2(self.c3)
    }

    /// Robot joint values (rad) from model angles.
    fn joints_of(&self, t: [f64; 6]) -> [f64; 6] {
        let mut m = t;
        if self.forearm_absolute {
            m[2] += t[1];
        }
        std::array::from_fn(|i| f64::from(self.signs[i]) * m[i] - self.offsets_deg[i].to_radians())
    }

    /// Model angles from robot joint values (rad).
    fn model_of(&self, q: [f64; 6]) -> [f64; 6] {
        let mut t: [f64; 6] = std::array::from_fn(|i| {
            f64::from(self.signs[i]) * (q[i] + self.offsets_deg[i].to_radians())
        });
        if self.forearm_absolute {
            t[2] -= t[1];
        }
        t
    }

    /// Flange pose for robot joint values `q` (rad).
    pub fn forward(&self, q: [f64; 6]) -> Pose {
        let t = self.model_of(q);
        let psi3 = self.a2.atan2(self.c3);
        let k = (self.a2 * self.a2 + self.c3 * self.c3).sqrt();
        let cx1 = self.c2 * t[1].sin() + k * (t[1] + t[2] + psi3).sin() + self.a1;
        let cy1 = self.b;
        let cz1 = self.c2 * t[1].cos() + k * (t[1] + t[2] + psi3).cos();
        let (s1, c1) = t[0].sin_cos();
        let c = [cx1 * c1 - cy1 * s1, cx1 * s1 + cy1 * c1, cz1 + self.c1];
        let r = pose::rows(
            &(rot(rz(t[0])) * rot(ry(t[1] + t[2])) * rot(rz(t[3])) * rot(ry(t[4])) * rot(rz(t[5]))),
        );
        let p = [
            c[0] + self.c4 * r[0][2],
            c[1] + self.c4 * r[1][2],
            c[2] + self.c4 * r[2][2],
        ];
        pose::pose(r, p)
    }

    /// Arm angles (t1, t2, t3) of branch `arm` (0..4) for wrist centre `c`, if reachable.
    fn arm(&self, c: [f64; 3], arm: usize, psi: f64) -> Option<[f64; 3]> {
        let (a1, a2, b, c1, c2, c3) = (self.a1, self.a2, self.b, self.c1, self.c2, self.c3);
        let nx1 = (c[0] * c[0] + c[1] * c[1] - b * b).max(0.0).sqrt() - a1;
        let tmp1 = c[1].atan2(c[0]);
        // No lateral offset (b = 0, the usual case): no second angle to compute.
        let tmp2 = if b == 0.0 { 0.0 } else { b.atan2(nx1 + a1) };
        let dz = c[2] - c1;
        let k2 = a2 * a2 + c3 * c3;
        let acos = |x: f64| {
            if (-1.0 - 1e-12..=1.0 + 1e-12).contains(&x) {
                Some(x.clamp(-1.0, 1.0).acos())
            } else {
                None
            }
        };
        if arm < 2 {
            let s1_2 = nx1 * nx1 + dz * dz;
            let s1 = s1_2.sqrt();
            let t1 = tmp1 - tmp2;
            let u = acos((s1_2 + c2 * c2 - k2) / (2.0 * s1 * c2))?;
            let v = acos((s1_2 - c2 * c2 - k2) / (2.0 * c2 * k2.sqrt()))?;
            let base = nx1.atan2(dz);
            Some(if arm == 0 {
                [t1, -u + base, v - psi]
            } else {
                [t1, u + base, -v - psi]
            })
        } else {
            let s2_2 = (nx1 + 2.0 * a1).powi(2) + dz * dz;
            let s2 = s2_2.sqrt();
            let t1 = tmp1 + tmp2 - std::f64::consts::PI;
            let u = acos((s2_2 + c2 * c2 - k2) / (2.0 * s2 * c2))?;
            let v = acos((s2_2 - c2 * c2 - k2) / (2.0 * c2 * k2.sqrt()))?;
            let base = (nx1 + 2.0 * a1).atan2(dz);
            Some(if arm == 2 {
                [t1, -u - base, v - psi]
            } else {
                [t1, u - base, -v - psi]
            })
        }
    }

    /// Robot joints (rad) of solution `branch` (0..8: arm branch * 2 + wrist flip) for the
    /// flange pose, if reachable. At the wrist singularity (t5 = 0) t4 is kept at `t4_hint`
    /// (model angle) and t6 takes the rest of the rotation.
    pub fn inverse_branch(&self, pose: &Pose, branch: usize, t4_hint: f64) -> Option<[f64; 6]> {
        self.inverse_branch_psi(pose, branch, t4_hint, self.psi3())
    }

    /// [`Opw::inverse_branch`] with psi3 = atan2(a2, c3) computed once by the caller.
    pub fn inverse_branch_psi(
        &self,
        pose: &Pose,
        branch: usize,
        t4_hint: f64,
        psi3: f64,
    ) -> Option<[f64; 6]> {
        let r = pose::rows(pose);
        let p = pose.translation.vector;
        let c = [
            p[0] - self.c4 * r[0][2],
            p[1] - self.c4 * r[1][2],
            p[2] - self.c4 * r[2][2],
        ];
        let [t1, t2, t3] = self.arm(c, branch / 2, psi3)?;
        let (s1, c1) = t1.sin_cos();
        let (s23, c23) = (t2 + t3).sin_cos();
        let m = r[0][2] * s23 * c1 + r[1][2] * s23 * s1 + r[2][2] * c23;
        let flip = branch % 2 == 1;
        let s5 = (1.0 - m * m).max(0.0).sqrt();
        let mut t5 = s5.atan2(m);
        let (t4, t6);
        if s5 < 1e-9 {
            // Wrist singular: only t4 + t6 is defined; keep t4.
            t4 = t4_hint;
            let w = pose::rows(&(rot(ry(t2 + t3)).inverse() * rot(rz(t1)).inverse() * rot(r)));
            let sum = w[1][0].atan2(w[0][0]);
            t6 = sum - t4;
        } else {
            let a4 = (r[1][2] * c1 - r[0][2] * s1)
                .atan2(r[0][2] * c23 * c1 + r[1][2] * c23 * s1 - r[2][2] * s23);
            let a6 = (r[0][1] * s23 * c1 + r[1][1] * s23 * s1 + r[2][1] * c23)
                .atan2(-r[0][0] * s23 * c1 - r[1][0] * s23 * s1 - r[2][0] * c23);
            if flip {
                t5 = -t5;
                t4 = a4 + std::f64::consts::PI;
                t6 = a6 - std::f64::consts::PI;
            } else {
                t4 = a4;
                t6 = a6;
            }
        }
        Some(self.joints_of([t1, t2, t3, t4, t5, t6]))
    }

    /// Model angle t4 of robot joint values (for the singularity hint).
    pub fn model_t4(&self, q: [f64; 6]) -> f64 {
        self.model_of(q)[3]
    }

    /// Model angle t5 of robot joint values (0 at the wrist singularity).
    pub fn model_t5(&self, q: [f64; 6]) -> f64 {
        self.model_of(q)[4]
    }

    /// Every reachable solution, with its branch.
    pub fn inverse(&self, pose: &Pose) -> Vec<(usize, [f64; 6])> {
        (0..8)
            .filter_map(|b| self.inverse_branch(pose, b, 0.0).map(|q| (b, q)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn robot() -> Opw {
        crate::robot::Robot::nj130().unwrap().kinematics
    }

    #[test]
    fn zero_pose_is_straight_up() {
        let r = robot();
        let p = r.forward([0.0; 6]);
        let t = p.translation.vector;
        approx::assert_abs_diff_eq!(t[0], r.a1 + r.a2, epsilon = 1e-9);
        approx::assert_abs_diff_eq!(t[2], r.c1 + r.c2 + r.c3 + r.c4, epsilon = 1e-9);
    }
}
