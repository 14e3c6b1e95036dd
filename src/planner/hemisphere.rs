//! Orientation pre-pass (thesis 2.5.4): normalise each quaternion and keep consecutive ones on
//! one hemisphere.
//!
//! q and -q are the same rotation; interpolating channel by channel between q_i and -q_{i+1}
//! would swing the tool through a full turn. The thesis forgets this. We flip the sign of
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
    let mut prev: Option<([f64; 4], bool)> = None;
    quats
        .iter()
        .map(|q| {
            let unit = normalised(*q);
            let flip = prev.is_some_and(|(p, flipped)| flips(p, flipped, unit));
            prev = Some((unit, flip));
            if flip { unit.map(|v| -v) } else { unit }
        })
        .collect()
}

/// Whether `q` must be negated to face the quaternion before it, given that one as it was
/// (`prev`) and whether it was negated: dot(+-prev, q) < 0. The dot of the two as they were
/// does not wait on the flip before, as the dot with the negated one would (in a long walk
/// every sample would wait on the one before); negation is exact, so the decision is the
/// same, zero dots included.
#[inline(always)]
pub fn flips(prev: [f64; 4], prev_flipped: bool, q: [f64; 4]) -> bool {
    let d = dot(prev, q);
    if prev_flipped { d > 0.0 } else { d < 0.0 }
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

    #[test]
    fn the_flip_is_the_dot_with_the_quaternion_before_as_it_came_out() {
        // Orthogonal pairs among them: a zero dot flips neither way.
        let qs = [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [-0.6, 0.8, 0.0, 0.0],
            [0.5, 0.5, -0.5, 0.5],
        ];
        for p in qs {
            for q in qs {
                for flipped in [false, true] {
                    let came_out = if flipped { p.map(|v| -v) } else { p };
                    assert_eq!(flips(p, flipped, q), dot(came_out, q) < 0.0, "{p:?} {q:?}");
                }
            }
        }
    }
}
