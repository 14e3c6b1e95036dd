//! FIR cascade (thesis (3.16)-(3.18), listing A.6): p = 3 moving-average filters
//! M(z) = (1/N) (1 - z^-N) / (1 - z^-1) in series after the sequencer. The zero-order-hold
//! input through p such filters is a uniform B-spline of degree p (Biagiotti and Melchiorri).
//!
//! Each filter is a running sum, y_k = y_{k-1} + (x_k - x_{k-N}) / N: O(1) a sample whatever
//! N. Unlike A.6, the filter states start at the *steady state* of the first input (every
//! past input equal to it), so the output starts at rest on the first point without
//! overshoot; after the input ends, its last value is fed until every filter has settled, so
//! the output ends at rest on the last point.

use super::halves::{Filling, Slots, on_threads};

/// Degree of the B-spline, i.e. the number of moving-average filters (thesis: p = 3).
pub const DEGREE: usize = 3;

/// The cascade of [`DEGREE`] moving averages of length `n` (3.16) over the sequencer's held
/// sequence of `ctrl` (3.17: each point held `n` samples), extended at the end by the last
/// point until the output has settled: `ctrl.len() * n + DEGREE * (n - 1)` samples, at rest
/// on the first point before the start (every past input equal to it) and on the last at
/// the end.
///
/// Computed in closed form rather than by running sums. The held sequence is
/// x_k = sum_b ctrl_b box(k - b n), box the indicator of 0..n, so the output is
/// y_k = sum_b ctrl_b w(k - b n) with w = box^(*4) / n^3, the box convolved with itself four
/// times (its support 4n - 3 samples, integers over n^3). At k = b0 n + j only ctrl_(b0-3)
/// ..= ctrl_b0 weigh, by w(j + m n), m = 0..4: four multiply-adds a channel, no dependence
/// from one sample to the next and no drift (the running sums of listing A.6 drift by
/// about k eps |x|), in one pass that writes each output once.
pub fn held_cascade<const D: usize>(ctrl: &[[f64; D]], n: usize) -> Vec<[f64; D]> {
    held_cascade_from(ctrl, n, 0)
}

/// [`held_cascade`] without its first `skip` samples (the planner drops the first N - 1,
/// which repeat the first point at rest), computed from there rather than moved.
///
/// No output sample depends on another, so a long output is cut into one run a core
/// ([`runs_for`]), the runs filled on the threads of rayon's pool; the result is the same
/// bit for bit.
pub fn held_cascade_from<const D: usize>(
    ctrl: &[[f64; D]],
    n: usize,
    skip: usize,
) -> Vec<[f64; D]> {
    let n = n.max(1);
    in_runs(ctrl, n, skip, runs_for(output_len(ctrl.len(), n, skip)))
}

/// The samples `offset + indices[i]` of [`held_cascade`] (increasing, below its length),
/// as it computes them: the same closed form, bit for bit, without the samples between.
pub fn held_cascade_at<const D: usize>(
    ctrl: &[[f64; D]],
    n: usize,
    offset: usize,
    indices: &[usize],
) -> Vec<[f64; D]> {
    let n = n.max(1);
    if ctrl.is_empty() {
        return Vec::new();
    }
    let weights = phase_weights(n);
    let mut out = Filling::new(indices.len());
    on_threads(out.runs(&[]), |mut slots| {
        fill_at(ctrl, &weights, offset, indices, &mut slots);
    });
    out.finish("the cascade's samples at indices")
}

/// [`fill`] at samples `offset + indices[i]` into `out[i]`. The knot and phase of each
/// index are advanced from the last one's, divided by N only where an index passes into a
/// later knot, and the four control points are read once a knot.
#[multiversion::multiversion(targets("x86_64+avx512f", "x86_64+avx2"))]
fn fill_at<const D: usize>(
    ctrl: &[[f64; D]],
    weights: &[[f64; 4]],
    offset: usize,
    indices: &[usize],
    out: &mut Slots<'_, [f64; D]>,
) {
    let n = weights.len();
    let (mut b0, mut phase, mut at_k) = (0isize, 0usize, 0usize);
    let mut p = knot_points(ctrl, 0);
    for j in &indices[..out.len()] {
        let k = offset + j;
        phase += k - at_k;
        at_k = k;
        if phase >= n {
            b0 += (phase / n) as isize;
            phase %= n;
            p = knot_points(ctrl, b0);
        }
        out.push(weigh(&weights[phase], &p));
    }
}

/// The length of [`held_cascade_from`]'s output.
pub fn output_len(points: usize, n: usize, skip: usize) -> usize {
    (points * n + DEGREE * (n - 1)).saturating_sub(skip)
}

/// [`held_cascade_from`] cut into `runs` runs, filled on the pool's threads.
fn in_runs<const D: usize>(ctrl: &[[f64; D]], n: usize, skip: usize, runs: usize) -> Vec<[f64; D]> {
    if ctrl.is_empty() {
        return Vec::new();
    }
    let weights = phase_weights(n);
    let total = output_len(ctrl.len(), n, skip);
    let per_run = total.div_ceil(runs.max(1)).max(1);
    let cuts: Vec<usize> = (1..runs.max(1)).map(|r| r * per_run).collect();
    let mut out = Filling::new(total);
    on_threads(out.runs(&cuts), |mut slots| {
        fill(ctrl, &weights, skip + slots.first(), &mut slots);
    });
    out.finish("the cascade")
}

/// The fewest samples a run gets: handing a run to another core costs tens of
/// microseconds (a sleeping thread woken, its caches cold), what a few ten thousand
/// samples take to compute.
const SAMPLES_PER_THREAD: usize = 1 << 16;

/// How many runs to cut `total` samples into: one a thread of the pool, each of at least
/// [`SAMPLES_PER_THREAD`].
fn runs_for(total: usize) -> usize {
    let wanted = total / SAMPLES_PER_THREAD;
    if wanted < 2 {
        // Short outputs never start the pool (its first use starts a thread a core).
        return 1;
    }
    wanted.min(rayon::current_num_threads())
}

/// Output samples `from..from + out.len()` of the cascade ([`held_cascade`]'s closed form),
/// written into `out`. Compiled also for AVX-512 and AVX2, chosen at run time: the seven
/// channels' multiply-adds then take one or two vector instructions instead of four. Only
/// the instruction width changes, not the operations or their order (Rust never fuses a
/// multiply and an add), so every build computes the same bits.
#[multiversion::multiversion(targets("x86_64+avx512f", "x86_64+avx2"))]
fn fill<const D: usize>(
    ctrl: &[[f64; D]],
    weights: &[[f64; 4]],
    from: usize,
    out: &mut Slots<'_, [f64; D]>,
) {
    let n = weights.len();
    let (mut b0, mut phase, mut k) = ((from / n) as isize, from % n, 0);
    while k < out.len() {
        let p = knot_points(ctrl, b0);
        let take = (n - phase).min(out.len() - k);
        for w in &weights[phase..phase + take] {
            out.push(weigh(w, &p));
        }
        (b0, phase, k) = (b0 + 1, 0, k + take);
    }
}

/// The control points b0, b0 - 1, b0 - 2, b0 - 3 of knot b0, the first before the start
/// and the last after the end (the held sequence at rest on both). Inlined into the
/// vector clones of its callers.
#[inline(always)]
fn knot_points<const D: usize>(ctrl: &[[f64; D]], b0: isize) -> [[f64; D]; 4] {
    let last = ctrl.len() as isize - 1;
    std::array::from_fn(|m| ctrl[(b0 - m as isize).clamp(0, last) as usize])
}

/// One output sample: the four control points weighed by their phase's weights, in this
/// order in every clone (the same bits).
#[inline(always)]
fn weigh<const D: usize>(w: &[f64; 4], p: &[[f64; D]; 4]) -> [f64; D] {
    std::array::from_fn(|c| w[0] * p[0][c] + w[1] * p[1][c] + w[2] * p[2][c] + w[3] * p[3][c])
}

/// w(j + m n) of [`held_cascade`] for each phase j in 0..n and m in 0..4.
fn phase_weights(n: usize) -> Vec<[f64; 4]> {
    let mut w = vec![1.0f64; n];
    for _ in 0..DEGREE {
        let mut next = vec![0.0; w.len() + n - 1];
        for (i, v) in w.iter().enumerate() {
            for slot in &mut next[i..i + n] {
                *slot += v;
            }
        }
        w = next;
    }
    let scale = (n as f64).powi(DEGREE as i32);
    (0..n)
        .map(|j| std::array::from_fn(|m| w.get(j + m * n).map_or(0.0, |v| v / scale)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sequencer (thesis (3.17), listing A.5), the input of the reference below: each
    /// control point held `n` samples. The planner fuses it into [`held_cascade`].
    fn hold<const D: usize>(control: &[[f64; D]], n: usize) -> Vec<[f64; D]> {
        control
            .iter()
            .flat_map(|p| std::iter::repeat_n(*p, n))
            .collect()
    }

    #[test]
    fn the_sequencer_holds_each_point_n_samples() {
        let s = hold(&[[1.0], [2.0]], 3);
        assert_eq!(s, vec![[1.0], [1.0], [1.0], [2.0], [2.0], [2.0]]);
    }

    /// The thesis's running-sum form (listing A.6), the reference of [`held_cascade`]: each
    /// filter a ring buffer of its last `n` inputs and a running sum.
    fn cascade<const D: usize>(held: Vec<[f64; D]>, n: usize) -> Vec<[f64; D]> {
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
        let n = 4;
        let ctrl: Vec<[f64; 1]> = (0..10).map(|k| [(k as f64).sin() * 7.0]).collect();
        let held = hold(&ctrl, n);
        let out = held_cascade(&ctrl, n);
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
        assert!(
            held_cascade(&[[3.5]; 8], 7)
                .iter()
                .all(|v| (v[0] - 3.5).abs() < 1e-12)
        );
        let out = held_cascade(&[[0.0], [0.0], [1.0], [1.0]], 5);
        assert_eq!(out[0][0], 0.0);
        approx::assert_abs_diff_eq!(out[out.len() - 1][0], 1.0, epsilon = 1e-12);
        approx::assert_abs_diff_eq!(out[out.len() - 2][0], 1.0, epsilon = 1e-12);
    }

    /// The closed form as a plain loop: one output sample at a time, the four control
    /// points fetched for each, no runs and no vector clone.
    fn closed_form_by_sample<const D: usize>(ctrl: &[[f64; D]], n: usize) -> Vec<[f64; D]> {
        let w = phase_weights(n);
        let at = |b: usize| ctrl[b.min(ctrl.len() - 1)];
        (0..output_len(ctrl.len(), n, 0))
            .map(|k| {
                let (b0, j) = (k / n + 3, k % n);
                // ctrl_(b0 - m), m = 0..4, shifted by three so that b < 0 reads ctrl_0.
                let p: [[f64; D]; 4] = std::array::from_fn(|m| at((b0 - m).saturating_sub(3)));
                std::array::from_fn(|c| {
                    w[j][0] * p[0][c] + w[j][1] * p[1][c] + w[j][2] * p[2][c] + w[j][3] * p[3][c]
                })
            })
            .collect()
    }

    #[test]
    fn the_vector_clones_give_the_plain_loops_bits() {
        // On a machine with AVX-512 or AVX2 the cascade runs that clone; the reference is
        // compiled for the baseline. Equal bits: no fused or reordered operation.
        let ctrl: Vec<[f64; 7]> = (0..401)
            .map(|k| std::array::from_fn(|c| ((k * (c + 3)) as f64 * 0.11).cos() * 1e3 + c as f64))
            .collect();
        for n in [1, 4, 5, 25] {
            let bits = |v: &[[f64; 7]]| v.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(
                bits(&held_cascade(&ctrl, n)),
                bits(&closed_form_by_sample(&ctrl, n)),
                "n {n}"
            );
        }
    }

    #[test]
    fn samples_at_chosen_indices_are_those_of_the_whole_cascade() {
        let ctrl: Vec<[f64; 3]> = (0..40)
            .map(|i| [i as f64, (i * i) as f64 * 0.1, (i as f64).sin()])
            .collect();
        for n in [1, 4, 25] {
            let whole = held_cascade(&ctrl, n);
            for offset in [0, 3] {
                let picked: Vec<usize> = (0..whole.len() - offset).filter(|k| k % 7 < 3).collect();
                let at = held_cascade_at(&ctrl, n, offset, &picked);
                assert_eq!(at.len(), picked.len());
                for (v, k) in at.iter().zip(&picked) {
                    let want = whole[offset + k].map(f64::to_bits);
                    assert_eq!(v.map(f64::to_bits), want, "N {n}, {offset} + {k}");
                }
            }
        }
    }

    #[test]
    fn runs_on_threads_give_the_same_bits_as_one() {
        let ctrl: Vec<[f64; 7]> = (0..997)
            .map(|k| std::array::from_fn(|c| ((k * (c + 1)) as f64 * 0.37).sin() * 500.0))
            .collect();
        for (n, skip) in [(1, 0), (5, 4), (13, 0), (13, 12)] {
            let one = in_runs(&ctrl, n, skip, 1);
            assert_eq!(one.len(), output_len(ctrl.len(), n, skip));
            for runs in [2, 3, 7, 64] {
                assert!(
                    in_runs(&ctrl, n, skip, runs) == one,
                    "n {n}, skip {skip}, {runs} runs"
                );
            }
        }
    }

    #[test]
    fn the_closed_form_is_the_running_sums_of_the_held_sequence() {
        let ctrl: Vec<[f64; 2]> = (0..50)
            .map(|k| [(k as f64 * 0.7).sin() * 300.0, (k as f64).sqrt()])
            .collect();
        for n in [1, 2, 5, 13] {
            let a = held_cascade(&ctrl, n);
            let b = cascade(hold(&ctrl, n), n);
            assert_eq!(a.len(), b.len());
            for (x, y) in a.iter().zip(&b) {
                for c in 0..2 {
                    approx::assert_abs_diff_eq!(x[c], y[c], epsilon = 1e-9);
                }
            }
        }
    }
}
