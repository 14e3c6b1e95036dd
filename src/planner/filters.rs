//! Small signal filters shared by the stages that smooth a profile: the orientation
//! salience (3.29), and the optional abscissa low-pass (A.12).

/// Centred moving average of odd length `window` (even lengths are made odd), samples past
/// the ends taken equal to the end values. Running sum over the input padded with its end
/// values (no clamped index a sample), scaled by 1 / window: O(1) a sample, no division.
pub fn centred_average(x: &[f64], window: usize) -> Vec<f64> {
    let n = x.len();
    if n == 0 || window <= 1 {
        return x.to_vec();
    }
    let half = window / 2;
    let scale = 1.0 / (2 * half + 1) as f64;
    // padded[j] = x[clamp(j - (half + 1))]: the window of sample k is
    // padded[k + 1..=k + 2 half + 1].
    let pad = half + 1;
    let padded: Vec<f64> = std::iter::repeat_n(x[0], pad)
        .chain(x.iter().copied())
        .chain(std::iter::repeat_n(x[n - 1], pad))
        .collect();
    let mut sum: f64 = padded[1..=2 * half + 1].iter().sum();
    padded[2 * half + 2..]
        .iter()
        .zip(&padded[1..])
        .map(|(enters, leaves)| {
            let mean = sum * scale;
            sum += enters - leaves;
            mean
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centred_average_matches_direct_sum_and_keeps_constants() {
        let x: Vec<f64> = (0..30).map(|i| ((i * 7) % 11) as f64).collect();
        // Odd, even (made odd) and longer than the input, where every window reaches both ends.
        for window in [3, 5, 8, 61, 200] {
            let y = centred_average(&x, window);
            assert_eq!(y.len(), x.len());
            let half = (window / 2) as isize;
            for k in 0..30_isize {
                let direct: f64 = (-half..=half)
                    .map(|d| x[(k + d).clamp(0, 29) as usize])
                    .sum::<f64>()
                    / (2 * half + 1) as f64;
                approx::assert_abs_diff_eq!(y[k as usize], direct, epsilon = 1e-12);
            }
        }
        assert!(
            centred_average(&[2.0; 9], 4)
                .iter()
                .all(|v| (v - 2.0).abs() < 1e-12)
        );
    }
}
