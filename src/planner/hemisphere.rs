//! Orientation pre-pass (seed 2.5.4): normalise each quaternion and keep consecutive ones on
//! one hemisphere.
//!
//! q and -q are the same rotation; interpolating channel by channel between q_i and -q_{i+1}
//! would swing the tool through a full turn. The seed forgets this. We flip the sign of
//! q_{i+1} whenever q_i · q_{i+1} < 0, so every consecutive dot product is non-negative.

/// Normalises `q` (`[w, x, y, z]`). The caller guarantees a non-zero norm.
pub fn normalised(q: [f64; 4]) -> [f64; 4] {
    nalgebra::Vector4::from(q).normalize().into()
}

/// 4-D dot product of two quaternions stored as `[w, x, y, z]` arrays.
pub fn dot(a: [f64; 4], b: [f64; 4]) -> f64 {
    nalgebra::Vector4::from(a).dot(&nalgebra::Vector4::from(b))
}

/// Normalises every quaternion and flips signs so that consecutive ones have a non-negative
/// dot product. The first keeps its sign.
pub fn same_hemisphere(quats: &[[f64; 4]]) -> Vec<[f64; 4]> {
    let mut out: Vec<[f64; 4]> = Vec::with_capacity(quats.len());
    for q in quats {
        let mut q = normalised(*q);
        if let Some(prev) = out.last()
            && dot(*prev, q) < 0.0
        {
            q = q.map(|v| -v);
        }
        out.push(q);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flips_to_one_hemisphere_and_normalises() {
        let qs = [
            [2.0, 0.0, 0.0, 0.0],
            [-1.0, -0.1, 0.0, 0.0],
            [0.9, 0.2, 0.0, 0.0],
        ];
        let out = same_hemisphere(&qs);
        for w in out.windows(2) {
            assert!(dot(w[0], w[1]) >= 0.0);
        }
        for q in &out {
            approx::assert_abs_diff_eq!(dot(*q, *q), 1.0, epsilon = 1e-12);
        }
        assert!(out[1][0] > 0.0);
    }
}
