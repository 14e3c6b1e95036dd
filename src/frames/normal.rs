//! The tool's orientation from a surface normal, as CAD/CAM and RoboDK curve exports give a
//! seam: points with the normal of the surface they lie on, no orientation.
//!
//! With `n` the outward normal and `t` the path's tangent at a point, the tool frame
//! `R0 = [x y z]` is
//!
//! - `z = -n / |n|` (the tool points into the surface),
//! - `x = (t - (t·z) z) / |t - (t·z) z|` (along the path, made orthogonal to z),
//! - `y = z × x`,
//!
//! and the tool then tips by the lead angle about its own y and by the tilt angle about its
//! own x: `R = R0 · Ry(lead) · Rx(tilt)`. A positive lead turns z towards x: the tool
//! leans back against the travel and points ahead along the path (a push angle). A
//! positive tilt turns z towards -y.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

/// A normal within this angle of the tangent is refused: the tool's x axis would follow
/// noise in the data.
pub const MIN_NORMAL_TANGENT_DEG: f64 = 5.0;

/// Why a normal gives no tool frame.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum NormalError {
    #[error("the normal is zero")]
    Zero,
    #[error(
        "the normal is {angle_deg:.1} deg from the path's tangent (at least \
         {MIN_NORMAL_TANGENT_DEG} deg needed: it must point out of the surface, across the path)"
    )]
    AlongTangent { angle_deg: f64 },
}

/// The path's unit tangent at each point: the bisector of the unit directions to the
/// previous and to the next point (the one direction at the ends, and the next one where
/// the path turns back on itself). Consecutive points must not coincide.
pub fn tangents(pos: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let p: Vec<Vector3<f64>> = pos.iter().map(|p| Vector3::from(*p)).collect();
    let dir = |a: usize, b: usize| (p[b] - p[a]).normalize();
    (0..p.len())
        .map(|i| {
            let t = match (i.checked_sub(1), (i + 1 < p.len()).then_some(i + 1)) {
                (Some(a), Some(b)) => {
                    let sum = dir(a, i) + dir(i, b);
                    if sum.norm() > 1e-9 { sum } else { dir(i, b) }
                }
                (None, Some(b)) => dir(i, b),
                (Some(a), None) => dir(a, i),
                (None, None) => Vector3::x(),
            };
            t.normalize().into()
        })
        .collect()
}

/// The tool quaternion `[w, x, y, z]` at a point of unit tangent `tangent` on a surface of
/// outward normal `normal` (any length), tipped by `lead_rad` and `tilt_rad` (module doc).
pub fn tool_quaternion(
    tangent: [f64; 3],
    normal: [f64; 3],
    lead_rad: f64,
    tilt_rad: f64,
) -> Result<[f64; 4], NormalError> {
    // Scaled by its largest component first: (0, 0, 1e155) squared overflows to infinity,
    // (0, 0, 1e-170) to zero.
    let big = normal.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if big == 0.0 || !big.is_finite() {
        return Err(NormalError::Zero);
    }
    let n = Vector3::from(normal) / big;
    let z = -n / n.norm();
    let t = Vector3::from(tangent).normalize();
    let across = t - z * t.dot(&z);
    let angle_deg = across.norm().clamp(0.0, 1.0).asin().to_degrees();
    if angle_deg < MIN_NORMAL_TANGENT_DEG {
        return Err(NormalError::AlongTangent { angle_deg });
    }
    let x = across.normalize();
    let y = z.cross(&x);
    let r0 = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
    let tip = Rotation3::from_axis_angle(&Vector3::y_axis(), lead_rad)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), tilt_rad);
    let q = UnitQuaternion::from_rotation_matrix(&(r0 * tip));
    Ok([q.w, q.i, q.j, q.k])
}

/// The z axis of the tool quaternion `q` (`[w, x, y, z]`, any length).
pub fn z_axis(q: [f64; 4]) -> [f64; 3] {
    let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
    (q * Vector3::z()).into()
}

/// How the tool's spin about its own z axis is chosen where the part fixes only that axis
/// (a surface normal, or `--free-spin`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Spin {
    /// The x axis along the path's tangent: a fan nozzle, a knife, a laser line.
    Tangent,
    /// The x axis kept as still as the z axes allow (a minimal-rotation frame): a round
    /// torch or nozzle, which neither turns at corners nor follows a scan's noise.
    #[default]
    Steady,
    /// Steady, then turned about z by the one angle that keeps the robot's joints furthest
    /// within their limits (`crate::robot::spin`, where a robot is given).
    Robot,
}

impl Spin {
    pub fn as_str(self) -> &'static str {
        match self {
            Spin::Tangent => "tangent",
            Spin::Steady => "steady",
            Spin::Robot => "robot",
        }
    }
}

/// The same tools spun about their own z axes so that x turns as little as the z axes
/// allow: x_0 is kept, and each x_i is x_(i-1) made orthogonal to z_i (the rotation that
/// takes z_(i-1) to z_i by the shortest way, applied to the frame: a discrete
/// rotation-minimising frame, Wang, Juettler, Zheng and Liu, "Computation of rotation
/// minimizing frames", ACM TOG 2008). Where x_(i-1) lies along z_i (a 90 degree turn of z
/// in one step) the given x_i is kept.
pub fn steady(quats: &[[f64; 4]]) -> Vec<[f64; 4]> {
    let frame = |q: &[f64; 4]| {
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]))
            .to_rotation_matrix()
    };
    let mut out = Vec::with_capacity(quats.len());
    let mut x_before: Option<Vector3<f64>> = None;
    for q in quats {
        let r = frame(q);
        let z: Vector3<f64> = r.matrix().column(2).into();
        let x = match x_before {
            Some(xb) => {
                let across = xb - z * xb.dot(&z);
                if across.norm() > 1e-6 {
                    across.normalize()
                } else {
                    r.matrix().column(0).into()
                }
            }
            None => r.matrix().column(0).into(),
        };
        let y = z.cross(&x);
        let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
            Matrix3::from_columns(&[x, y, z]),
        ));
        out.push([q.w, q.i, q.j, q.k]);
        x_before = Some(x);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_steady_tool_keeps_its_z_axes_and_does_not_turn_about_a_fixed_one() {
        // A vertical torch along a zig-zag: the tangent turns, the tool must not.
        let pos: Vec<[f64; 3]> = [
            [0.0, 0.0],
            [100.0, 0.0],
            [100.0, 5.0],
            [0.0, 5.0],
            [0.0, 10.0],
        ]
        .iter()
        .map(|p| [p[0], p[1], 0.0])
        .collect();
        let t = tangents(&pos);
        let q: Vec<[f64; 4]> = t
            .iter()
            .map(|t| tool_quaternion(*t, [0.0, 0.0, 1.0], 0.0, 0.0).unwrap())
            .collect();
        let s = steady(&q);
        for (a, b) in q.iter().zip(&s) {
            assert!(close(
                rotate(*a, [0.0, 0.0, 1.0]),
                rotate(*b, [0.0, 0.0, 1.0])
            ));
            assert!(close(
                rotate(s[0], [1.0, 0.0, 0.0]),
                rotate(*b, [1.0, 0.0, 0.0])
            ));
        }
        // A z axis that tips: x stays orthogonal to it and turns by no more than z does.
        let tipped: Vec<[f64; 4]> = (0..20)
            .map(|i| {
                let a = i as f64 * 0.05;
                tool_quaternion([1.0, 0.0, 0.0], [a.sin(), 0.3 * a.sin(), a.cos()], 0.0, 0.0)
                    .unwrap()
            })
            .collect();
        let s = steady(&tipped);
        for w in s.windows(2) {
            let z = |q| Vector3::from(rotate(q, [0.0, 0.0, 1.0]));
            let x = |q| Vector3::from(rotate(q, [1.0, 0.0, 0.0]));
            assert!(x(w[1]).dot(&z(w[1])).abs() < 1e-12);
            assert!(x(w[0]).angle(&x(w[1])) <= z(w[0]).angle(&z(w[1])) + 1e-9);
        }
    }

    fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
        (q * Vector3::from(v)).into()
    }

    fn close(a: [f64; 3], b: [f64; 3]) -> bool {
        (Vector3::from(a) - Vector3::from(b)).norm() < 1e-12
    }

    #[test]
    fn huge_and_tiny_normals_are_normals() {
        let unit = tool_quaternion([1.0, 0.0, 0.0], [0.0, 0.0, 1.0], 0.0, 0.0).unwrap();
        for scale in [1e155, 1e300, 1e-170, 1e-300] {
            let q = tool_quaternion([1.0, 0.0, 0.0], [0.0, 0.0, scale], 0.0, 0.0).unwrap();
            assert_eq!(q, unit, "{scale}");
        }
        assert!(tool_quaternion([1.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0.0, 0.0).is_err());
    }

    #[test]
    fn z_goes_into_the_surface_and_x_along_the_path() {
        // Path along +x on a floor whose normal is +z (not unit, a little off the tangent).
        let q = tool_quaternion([1.0, 0.0, 0.0], [0.3, 0.0, 2.0], 0.0, 0.0).unwrap();
        let n = Vector3::new(0.3, 0.0, 2.0).normalize();
        assert!(close(rotate(q, [0.0, 0.0, 1.0]), (-n).into()));
        let x = Vector3::from(rotate(q, [1.0, 0.0, 0.0]));
        assert!(x.dot(&n).abs() < 1e-12 && x.x > 0.9);
    }

    #[test]
    fn lead_turns_z_towards_x_and_tilt_towards_minus_y() {
        let lead = 10f64.to_radians();
        let q = tool_quaternion([1.0, 0.0, 0.0], [0.0, 0.0, 1.0], lead, 0.0).unwrap();
        assert!(close(
            rotate(q, [0.0, 0.0, 1.0]),
            [lead.sin(), 0.0, -lead.cos()]
        ));
        let tilt = 7f64.to_radians();
        let q = tool_quaternion([1.0, 0.0, 0.0], [0.0, 0.0, 1.0], 0.0, tilt).unwrap();
        // The untipped frame is x = +x, y = -y, z = -z; Rx(tilt) takes z to (0, -sin, cos)
        // in it, which is (0, sin, -cos) in the world.
        assert!(close(
            rotate(q, [0.0, 0.0, 1.0]),
            [0.0, tilt.sin(), -tilt.cos()]
        ));
    }

    #[test]
    fn zero_and_tangent_normals_are_refused() {
        assert_eq!(
            tool_quaternion([1.0, 0.0, 0.0], [0.0; 3], 0.0, 0.0),
            Err(NormalError::Zero)
        );
        let e = tool_quaternion([1.0, 0.0, 0.0], [1.0, 0.0, 0.01], 0.0, 0.0).unwrap_err();
        assert!(matches!(e, NormalError::AlongTangent { angle_deg } if angle_deg < 1.0));
    }

    #[test]
    fn tangents_bisect_the_segments() {
        let t = tangents(&[[0.0; 3], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]]);
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!(close(t[0], [1.0, 0.0, 0.0]));
        assert!(close(t[1], [h, h, 0.0]));
        assert!(close(t[3], [-1.0, 0.0, 0.0]));
        // Turning back on itself: the next direction.
        let t = tangents(&[[0.0; 3], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]);
        assert!(close(t[1], [-1.0, 0.0, 0.0]));
    }
}
