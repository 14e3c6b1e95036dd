//! Interpolation solver (thesis 3.2.2, (3.22)-(3.23), listing A.4).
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
///
/// Scaled by 6, the system has diagonal 4 and off-diagonals 1, so the forward sweep's
/// coefficient is c'_0 = 1/4, c'_i = 1 / (4 - c'_(i-1)): the same for every channel and every
/// call, converging to 2 - sqrt(3) by a factor (2 - sqrt(3))^2 ~ 0.07 a row. It is computed
/// until it stops changing (about 15 rows) and then held, so a row costs multiply-adds
/// only. The forward sweep writes the output, the back substitution corrects it in place.
///
/// Compiled also for AVX-512 and AVX2, chosen at run time: a row's channels then take one
/// or two vector instructions. The operations and their order are the same, so are the bits.
#[multiversion::multiversion(targets("x86_64+avx512f", "x86_64+avx2"))]
pub fn control_points<const D: usize>(q: &[[f64; D]]) -> Vec<[f64; D]> {
    let n = q.len();
    if n < 3 {
        return q.to_vec();
    }
    let m = n - 2; // unknowns p_1 .. p_{l-1}
    // c'_i = 1 / (4 - c'_(i-1)), c'_0 = 1/4, kept until it stops changing; rows beyond use
    // the last. Computed first, so the sweep's only dependence from row to row is d.
    let mut coef: Vec<f64> = Vec::new();
    let mut cp = 0.0f64;
    while coef.len() < m {
        let next = 1.0 / (4.0 - cp);
        if next == cp {
            break;
        }
        cp = next;
        coef.push(cp);
    }
    // Forward sweep on the right-hand side times 6, the known ends moved over, in place on a
    // copy of q: d_i = (6 q_i - d_(i-1)) c'_i. A plain loop with no call in it, so d_(i-1)
    // stays in registers.
    let mut p = q.to_vec();
    let mut prev = q[0];
    for (r, row) in p[1..=m].iter_mut().enumerate() {
        let c_i = coef.get(r).copied().unwrap_or(cp);
        let mut d: [f64; D] = std::array::from_fn(|c| 6.0 * row[c] - prev[c]);
        if r + 1 == m {
            for c in 0..D {
                d[c] -= q[n - 1][c];
            }
        }
        prev = d.map(|v| v * c_i);
        *row = prev;
    }
    // Back substitution: p_i -= c'_i p_(i+1), p_(i+1) carried in registers.
    let mut next = p[m];
    for (r, row) in p[1..m].iter_mut().enumerate().rev() {
        let c_i = coef.get(r).copied().unwrap_or(cp);
        next = std::array::from_fn(|c| row[c] - c_i * next[c]);
        *row = next;
    }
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

    /// The Thomas algorithm as a plain loop, the coefficient computed on every row.
    fn thomas<const D: usize>(q: &[[f64; D]]) -> Vec<[f64; D]> {
        let (n, m) = (q.len(), q.len() - 2);
        let (mut p, mut coef) = (vec![q[0]], vec![0.0; m + 1]);
        let mut cp = 0.0;
        for i in 1..=m {
            cp = 1.0 / (4.0 - cp);
            coef[i] = cp;
            let mut row: [f64; D] = std::array::from_fn(|c| 6.0 * q[i][c] - p[i - 1][c]);
            if i == m {
                for c in 0..D {
                    row[c] -= q[n - 1][c];
                }
            }
            p.push(row.map(|v| v * cp));
        }
        p.push(q[n - 1]);
        for i in (1..m).rev() {
            for c in 0..D {
                p[i][c] -= coef[i] * p[i + 1][c];
            }
        }
        p
    }

    #[test]
    fn the_vector_clones_give_the_plain_loops_bits() {
        // The solver runs its AVX-512 or AVX2 clone where the machine has one.
        for len in [3, 4, 17, 40, 1000] {
            let q: Vec<[f64; 7]> = (0..len)
                .map(|i| std::array::from_fn(|c| ((i * (c + 2)) as f64 * 0.3).sin() * 700.0))
                .collect();
            let bits = |v: &[[f64; 7]]| v.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&control_points(&q)), bits(&thomas(&q)), "{len} points");
        }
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
