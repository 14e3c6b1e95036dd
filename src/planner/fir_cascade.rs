//! FIR cascade (seed (3.16)-(3.18), listing A.6): p = 3 moving-average filters
//! M(z) = (1/N) (1 - z^-N) / (1 - z^-1) in series after the sequencer. The zero-order-hold
//! input through p such filters is a uniform B-spline of degree p (Biagiotti and Melchiorri).
//!
//! Each filter is a running sum, y_k = y_{k-1} + (x_k - x_{k-N}) / N: O(1) a sample whatever
//! N. Unlike A.6, the filter states start at the *steady state* of the first input (every
//! past input equal to it), so the output starts at rest on the first point without
//! overshoot; after the input ends, its last value is fed until every filter has settled, so
//! the output ends at rest on the last point.

/// Degree of the B-spline, i.e. the number of moving-average filters (seed: p = 3).
pub const DEGREE: usize = 3;

/// The cascade of [`DEGREE`] moving averages of length `n` over the held sequence `held`,
/// extended at the end by its last value until the output has settled (DEGREE * (n - 1)
/// samples). The output has `held.len() + DEGREE * (n - 1)` samples.
///
/// All filters run in one pass over the samples, each with a ring buffer of its last `n`
/// inputs and a running sum, in place. Each update of a running sum rounds by at most
/// eps * |sum| = eps * n * |x|, so after k samples the average drifts by at most
/// k * eps * |x|: about 2e-7 mm after a million samples of a metre-sized path
/// (1e6 * 2.2e-16 * 1000 mm), far below the 1e-6 mm of the exactness tests.
pub fn cascade<const D: usize>(held: Vec<[f64; D]>, n: usize) -> Vec<[f64; D]> {
    let Some(last) = held.last().copied() else {
        return Vec::new();
    };
    let first = held[0];
    let n = n.max(1);
    let mut x = held;
    x.extend(std::iter::repeat_n(last, DEGREE * (n - 1)));
    let inv = 1.0 / n as f64;
    let mut rings: [Vec<[f64; D]>; DEGREE] = std::array::from_fn(|_| vec![first; n]);
    let mut y = [first; DEGREE];
    let mut slot = 0;
    for v in x.iter_mut() {
        let mut input = *v;
        for (stage, ring) in rings.iter_mut().enumerate() {
            let old = ring[slot];
            ring[slot] = input;
            let acc = &mut y[stage];
            for c in 0..D {
                acc[c] += (input[c] - old[c]) * inv;
            }
            input = *acc;
        }
        *v = input;
        slot += 1;
        if slot == n {
            slot = 0;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Direct convolution with the box kernel, past inputs equal to the first.
    fn direct(x: &[f64], n: usize) -> Vec<f64> {
        (0..x.len())
            .map(|k| {
                (0..n)
                    .map(|j| if k >= j { x[k - j] } else { x[0] })
                    .sum::<f64>()
                    / n as f64
            })
            .collect()
    }

    #[test]
    fn matches_direct_convolution() {
        let held: Vec<[f64; 1]> = (0..40).map(|k| [((k / 4) as f64).sin() * 7.0]).collect();
        let n = 4;
        let out = cascade(held.clone(), n);
        let mut x: Vec<f64> = held.iter().map(|v| v[0]).collect();
        x.extend(std::iter::repeat_n(x[x.len() - 1], DEGREE * (n - 1)));
        for _ in 0..DEGREE {
            x = direct(&x, n);
        }
        assert_eq!(out.len(), x.len());
        for (a, b) in out.iter().zip(&x) {
            approx::assert_abs_diff_eq!(a[0], b, epsilon = 1e-12);
        }
    }

    #[test]
    fn unit_dc_gain_and_rest_at_both_ends() {
        let held = vec![[3.5]; 50];
        assert!(cascade(held, 7).iter().all(|v| (v[0] - 3.5).abs() < 1e-12));
        let mut held = vec![[0.0]; 10];
        held.extend(vec![[1.0]; 10]);
        let out = cascade(held, 5);
        assert_eq!(out[0][0], 0.0);
        approx::assert_abs_diff_eq!(out[out.len() - 1][0], 1.0, epsilon = 1e-12);
        approx::assert_abs_diff_eq!(out[out.len() - 2][0], 1.0, epsilon = 1e-12);
    }
}
