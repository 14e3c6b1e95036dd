//! Small signal filters shared by the stages that smooth a profile: the orientation
//! salience (3.29), and the optional abscissa low-pass (A.12).

/// Centred moving average of odd length `window` (even lengths are made odd), samples past
/// the ends taken equal to the end values. Running sum: O(1) a sample.
pub fn centred_average(x: &[f64], window: usize) -> Vec<f64> {
    let n = x.len();
    if n == 0 || window <= 1 {
        return x.to_vec();
    }
    let half = window / 2;
    let w = 2 * half + 1;
    let at = |k: isize| x[k.clamp(0, n as isize - 1) as usize];
    let mut sum: f64 = (-(half as isize)..=half as isize).map(at).sum();
    let mut out = Vec::with_capacity(n);
    for k in 0..n as isize {
        out.push(sum / w as f64);
        sum += at(k + half as isize + 1) - at(k - half as isize);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centred_average_matches_direct_sum_and_keeps_constants() {
        let x: Vec<f64> = (0..30).map(|i| ((i * 7) % 11) as f64).collect();
        let y = centred_average(&x, 5);
        for k in 0..30_isize {
            let direct: f64 = (-2..=2)
                .map(|d| x[(k + d).clamp(0, 29) as usize])
                .sum::<f64>()
                / 5.0;
            approx::assert_abs_diff_eq!(y[k as usize], direct, epsilon = 1e-12);
        }
        assert!(
            centred_average(&[2.0; 9], 4)
                .iter()
                .all(|v| (v - 2.0).abs() < 1e-12)
        );
    }
}
