//! ZYZ Euler angles (thesis (2.43)-(2.47)), Comau's POS convention R = Rz(phi) Ry(theta) Rz(psi):
//! phi = atan2(r23, r13), theta = atan2(sqrt(r13^2 + r23^2), r33), psi = atan2(r32, -r31).
//! At theta = 0 (or pi) only phi + psi (or phi - psi) is defined: atan2(r21, r11).
//!
//! Along a trajectory the angles are made continuous: each sample takes, of the two
//! equivalent triples (phi, theta, psi) and (phi + pi, -theta, psi + pi), the one closest to the
//! previous sample after unwrapping by 2 pi; near the singularity phi is held and psi takes the
//! defined sum, so neither angle jumps.

use std::f64::consts::PI;

/// Below this |sin(theta)| the wrist-like singularity rule applies.
pub const GIMBAL_EPS: f64 = 1e-6;

/// Rotation matrix (row-major) of the unit quaternion `[w, x, y, z]`.
pub fn matrix_from_quat(q: [f64; 4]) -> [[f64; 3]; 3] {
    let [w, x, y, z] = q;
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// R = Rz(phi) Ry(theta) Rz(psi), row-major.
pub fn matrix_from_zyz([phi, theta, psi]: [f64; 3]) -> [[f64; 3]; 3] {
    let (c1, s1) = (phi.cos(), phi.sin());
    let (c2, s2) = (theta.cos(), theta.sin());
    let (c3, s3) = (psi.cos(), psi.sin());
    [
        [c1 * c2 * c3 - s1 * s3, -c1 * c2 * s3 - s1 * c3, c1 * s2],
        [s1 * c2 * c3 + c1 * s3, -s1 * c2 * s3 + c1 * c3, s1 * s2],
        [-s2 * c3, s2 * s3, c2],
    ]
}

/// ZYZ angles of `r` (radians, theta in [0, pi]). `phi_hint` is the phi kept at the
/// singularity.
pub fn zyz_from_matrix(r: [[f64; 3]; 3], phi_hint: f64) -> [f64; 3] {
    let s = (r[0][2] * r[0][2] + r[1][2] * r[1][2]).sqrt();
    let theta = s.atan2(r[2][2]);
    if s > GIMBAL_EPS {
        [r[1][2].atan2(r[0][2]), theta, r[2][1].atan2(-r[2][0])]
    } else if r[2][2] > 0.0 {
        // theta = 0: R = Rz(phi + psi).
        [phi_hint, 0.0, r[1][0].atan2(r[0][0]) - phi_hint]
    } else {
        // theta = pi: R = Rz(phi - psi) Ry(pi).
        [phi_hint, PI, phi_hint - (-r[0][1]).atan2(-r[0][0])]
    }
}

fn unwrap_near(a: f64, reference: f64) -> f64 {
    a + 2.0 * PI * ((reference - a) / (2.0 * PI)).round()
}

/// Continuous ZYZ angles (radians) along a sequence of unit quaternions.
pub fn zyz_sequence(quats: &[[f64; 4]]) -> Vec<[f64; 3]> {
    zyz_continuous(quats.iter().copied()).collect()
}

/// [`zyz_sequence`] as the quaternions come, each set of angles the nearest to the last of
/// the two that give the same rotation, each angle unwrapped next to the last's (an
/// export streams a path of millions of samples through it).
pub fn zyz_continuous(quats: impl Iterator<Item = [f64; 4]>) -> impl Iterator<Item = [f64; 3]> {
    quats.scan(None::<[f64; 3]>, |prev, q| {
        let next = zyz_next(q, *prev);
        *prev = Some(next);
        Some(next)
    })
}

/// The ZYZ angles of `q` continuous with `prev`'s.
fn zyz_next(q: [f64; 4], prev: Option<[f64; 3]>) -> [f64; 3] {
    let r = matrix_from_quat(q);
    let a = zyz_from_matrix(r, prev.map_or(0.0, |p| p[0]));
    let Some(p) = prev else {
        return a;
    };
    let b = [a[0] + PI, -a[1], a[2] + PI];
    let fit = |c: [f64; 3]| -> ([f64; 3], f64) {
        let u = [
            unwrap_near(c[0], p[0]),
            unwrap_near(c[1], p[1]),
            unwrap_near(c[2], p[2]),
        ];
        let d = (0..3).map(|i| (u[i] - p[i]).powi(2)).sum::<f64>();
        (u, d)
    };
    let (ua, da) = fit(a);
    let (ub, db) = fit(b);
    if db < da { ub } else { ua }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [[f64; 3]; 3], b: [[f64; 3]; 3], tol: f64) -> bool {
        (0..3).all(|i| (0..3).all(|j| (a[i][j] - b[i][j]).abs() < tol))
    }

    #[test]
    fn round_trip_through_the_matrix() {
        for (k, angles) in [[0.3, 1.1, -2.0], [-2.9, 0.2, 0.4], [1.0, 3.0, 2.5]]
            .iter()
            .enumerate()
        {
            let r = matrix_from_zyz(*angles);
            let back = zyz_from_matrix(r, 0.0);
            assert!(close(matrix_from_zyz(back), r, 1e-12), "case {k}");
        }
        let r = matrix_from_zyz([0.4, 0.0, 0.9]);
        let back = zyz_from_matrix(r, 0.4);
        assert!((back[0] - 0.4).abs() < 1e-12 && (back[2] - 0.9).abs() < 1e-12);
    }

    #[test]
    fn quaternion_matrix_matches_zyz_matrix() {
        // Rz(a) as a quaternion, then Ry(b), composed by hand: q = qz(a) qy(b).
        let (a, b) = (0.7_f64, -0.4_f64);
        let (ca, sa, cb, sb) = (
            (a / 2.0).cos(),
            (a / 2.0).sin(),
            (b / 2.0).cos(),
            (b / 2.0).sin(),
        );
        let q = [ca * cb, -sa * sb, ca * sb, sa * cb];
        assert!(close(
            matrix_from_quat(q),
            matrix_from_zyz([a, b, 0.0]),
            1e-12
        ));
    }
}
