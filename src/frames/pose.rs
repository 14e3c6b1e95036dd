//! Rigid poses for the kinematics: a rotation matrix (row-major) and a translation in mm,
//! composed and inverted, from a Comau POS or a position and a quaternion.

// Index loops read as the matrix products they are.
#![allow(clippy::needless_range_loop)]

/// A rigid pose: rotation (row-major) and translation, mm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub r: [[f64; 3]; 3],
    pub p: [f64; 3],
}

impl Pose {
    /// self * other.
    pub fn then(&self, o: &Pose) -> Pose {
        let mut r = [[0.0; 3]; 3];
        let mut p = self.p;
        for i in 0..3 {
            for j in 0..3 {
                r[i][j] = (0..3).map(|k| self.r[i][k] * o.r[k][j]).sum();
            }
            p[i] += (0..3).map(|k| self.r[i][k] * o.p[k]).sum::<f64>();
        }
        Pose { r, p }
    }

    pub fn inverse(&self) -> Pose {
        let rt: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| self.r[j][i]));
        let p = std::array::from_fn(|i| -(0..3).map(|k| rt[i][k] * self.p[k]).sum::<f64>());
        Pose { r: rt, p }
    }

    /// From a Comau POS (mm, ZYZ degrees).
    pub fn from_pos(pos: &super::Pos) -> Pose {
        Pose {
            r: super::euler::matrix_from_zyz(pos.zyz_deg.map(f64::to_radians)),
            p: pos.xyz_mm,
        }
    }

    /// From a position (mm) and a unit quaternion `[w, x, y, z]`.
    pub fn from_quat(p: [f64; 3], q: [f64; 4]) -> Pose {
        Pose {
            r: super::euler::matrix_from_quat(q),
            p,
        }
    }
}
