//! Interpolation solver (seed 3.2.2, (3.22)-(3.23), listing A.4).
//!
//! A uniform cubic B-spline with control points p_j passes, at its knots, through
//! (1/6) p_{i-1} + (4/6) p_i + (1/6) p_{i+1}. Asking it to pass through the points
//! q_1 .. q_{l-1}, with the first and last control points fixed to q_0 and q_l (A.4), gives the
//! tridiagonal system (3.23):
//!
//! ```text
//! 4/6 p_1 + 1/6 p_2                 = q_1 - q_0/6
//! 1/6 p_{i-1} + 4/6 p_i + 1/6 p_{i+1} = q_i            i = 2 .. l-2
//! 1/6 p_{l-2} + 4/6 p_{l-1}         = q_{l-1} - q_l/6
//! ```
//!
//! solved by the Thomas algorithm in O(l). The matrix is strictly diagonally dominant, so no
//! pivoting is needed. Written by hand: a banded solver crate would add a dependency for
//! twenty lines, and the forward-sweep coefficients are shared by every channel here.

/// Control points `p_0 ..= p_l` for the points `q_0 ..= q_l`, every channel at once;
/// `p_0 = q_0` and `p_l = q_l`.
pub fn control_points<const D: usize>(q: &[[f64; D]]) -> Vec<[f64; D]> {
    let n = q.len();
    let mut p = q.to_vec();
    if n < 3 {
        return p;
    }
    let m = n - 2; // unknowns p_1 .. p_{l-1}
    // Right-hand side with the known ends moved over.
    let mut d: Vec<[f64; D]> = q[1..n - 1].to_vec();
    for c in 0..D {
        d[0][c] -= q[0][c] / 6.0;
        d[m - 1][c] -= q[n - 1][c] / 6.0;
    }
    // Forward sweep: diagonal b = 4/6, off-diagonals a = c = 1/6.
    let (a, b, cc) = (1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0);
    let mut cp = vec![0.0; m];
    cp[0] = cc / b;
    for c in 0..D {
        d[0][c] /= b;
    }
    for i in 1..m {
        let denom = b - a * cp[i - 1];
        cp[i] = cc / denom;
        let prev = d[i - 1];
        for c in 0..D {
            d[i][c] = (d[i][c] - a * prev[c]) / denom;
        }
    }
    // Back substitution.
    for i in (0..m - 1).rev() {
        let next = d[i + 1];
        for c in 0..D {
            d[i][c] -= cp[i] * next[c];
        }
    }
    p[1..n - 1].copy_from_slice(&d);
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn matches_a_dense_solve() {
        let q: Vec<[f64; 2]> = (0..12)
            .map(|i| {
                let t = i as f64;
                [t.sin() * 10.0 + t, (0.3 * t).cos() * 5.0]
            })
            .collect();
        let p = control_points(&q);
        let n = q.len();
        let m = n - 2;
        for c in 0..2 {
            let mut a = DMatrix::<f64>::zeros(m, m);
            let mut rhs = DVector::<f64>::zeros(m);
            for i in 0..m {
                a[(i, i)] = 4.0 / 6.0;
                if i > 0 {
                    a[(i, i - 1)] = 1.0 / 6.0;
                }
                if i + 1 < m {
                    a[(i, i + 1)] = 1.0 / 6.0;
                }
                rhs[i] = q[i + 1][c];
            }
            rhs[0] -= q[0][c] / 6.0;
            rhs[m - 1] -= q[n - 1][c] / 6.0;
            let x = a.lu().solve(&rhs).unwrap();
            for i in 0..m {
                approx::assert_abs_diff_eq!(x[i], p[i + 1][c], epsilon = 1e-10);
            }
        }
        assert_eq!(p[0], q[0]);
        assert_eq!(p[n - 1], q[n - 1]);
    }

    #[test]
    fn spline_passes_through_the_interior_points() {
        let q: Vec<[f64; 1]> = [0.0, 3.0, -1.0, 4.0, 4.0, 2.0].map(|v| [v]).to_vec();
        let p = control_points(&q);
        for i in 1..q.len() - 1 {
            let s = (p[i - 1][0] + 4.0 * p[i][0] + p[i + 1][0]) / 6.0;
            approx::assert_abs_diff_eq!(s, q[i][0], epsilon = 1e-12);
        }
    }
}
