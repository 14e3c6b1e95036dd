//! `--raw`: via-points straight into the solver (3.23), the sequencer (3.17) and the cascade
//! (3.16)-(3.18); the positions equal a contiguous window of the discrete cascade computed
//! here directly, by convolution, at rest on the first point before and on the last after.

mod common;

use pathtune::planner::{Params, plan, samples_per_knot, solver};

/// y = x * box_N * box_N * box_N, with x extended by its first value before and its last
/// value after (`tail` samples).
fn direct_cascade(x: &[f64], n: usize, tail: usize) -> Vec<f64> {
    let mut ext: Vec<f64> = x.to_vec();
    ext.extend(std::iter::repeat_n(x[x.len() - 1], tail));
    let mut kernel = vec![1.0];
    for _ in 0..3 {
        let mut k = vec![0.0; kernel.len() + n - 1];
        for (i, a) in kernel.iter().enumerate() {
            for j in 0..n {
                k[i + j] += a / n as f64;
            }
        }
        kernel = k;
    }
    (0..ext.len())
        .map(|m| {
            kernel
                .iter()
                .enumerate()
                .map(|(j, h)| h * if m >= j { ext[m - j] } else { ext[0] })
                .sum()
        })
        .collect()
}

#[test]
fn raw_positions_are_a_window_of_the_direct_cascade() {
    let hood = pathtune::io::hood::hood().unwrap();
    for freq_hz in [100.0, 40.0] {
        let params = Params {
            raw: true,
            freq_hz,
            ..Params::default()
        };
        let p = plan(&hood.via, &params).unwrap();
        let n = samples_per_knot(freq_hz, params.ts_s);
        let q: Vec<[f64; 3]> = hood.via.points().iter().map(|v| v.pos_mm).collect();
        let ctrl = solver::control_points(&q);
        for c in 0..3 {
            let held: Vec<f64> = ctrl
                .iter()
                .flat_map(|v| std::iter::repeat_n(v[c], n))
                .collect();
            let y = direct_cascade(&held, n, 3 * n);
            // Find where the plan starts in the direct output: the last sample still on q_0.
            let start = y
                .iter()
                .position(|v| (v - q[0][c]).abs() > 1e-9)
                .unwrap_or(1)
                - 1;
            let start = start.min(n - 1);
            for (k, s) in p.samples().iter().enumerate() {
                let d = (s.pos_mm[c] - y[start + k]).abs();
                assert!(d < 1e-6, "{freq_hz} Hz, channel {c}, sample {k}: {d} mm");
            }
            approx::assert_abs_diff_eq!(
                y[start + p.samples().len() - 1],
                q[q.len() - 1][c],
                epsilon = 1e-6
            );
        }
    }
}
