//! Rigid poses for the kinematics: nalgebra's `IsometryMatrix3` (a rotation matrix and a
//! translation in mm; the matrix form, not the quaternion one, because the inverse
//! kinematics reads its entries), built from a Comau POS or a position and a quaternion.

use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, Translation3};

/// A rigid pose: rotation and translation, mm.
pub type Pose = IsometryMatrix3<f64>;

/// The pose of a rotation matrix (row-major) and a translation.
pub fn pose(r: [[f64; 3]; 3], p: [f64; 3]) -> Pose {
    let m = Matrix3::from_fn(|i, j| r[i][j]);
    Pose::from_parts(Translation3::from(p), Rotation3::from_matrix_unchecked(m))
}

/// From a Comau POS (mm, ZYZ degrees).
pub fn from_pos(pos: &super::Pos) -> Pose {
    pose(
        super::euler::matrix_from_zyz(pos.zyz_deg.map(f64::to_radians)),
        pos.xyz_mm,
    )
}

/// As a Comau POS (mm, ZYZ degrees, the first angle taken near 0 where the second is 0).
pub fn to_pos(pose: &Pose) -> super::Pos {
    super::Pos {
        xyz_mm: pose.translation.vector.into(),
        zyz_deg: super::euler::zyz_from_matrix(rows(pose), 0.0).map(f64::to_degrees),
    }
}

/// From a position (mm) and a unit quaternion `[w, x, y, z]`.
pub fn from_quat(p: [f64; 3], q: [f64; 4]) -> Pose {
    pose(super::euler::matrix_from_quat(q), p)
}

/// The rotation of `pose` as a row-major matrix.
pub fn rows(pose: &Pose) -> [[f64; 3]; 3] {
    let m = pose.rotation.matrix();
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}
