//! Optional low-pass of the abscissa (thesis 4.3, listing A.12): the thesis spliced plans at two
//! frequencies and ran the arc-length abscissa through `filtfilt` to soften the joins. Here it
//! is an option on any plan: the abscissa s_k (arc length at sample k) is smoothed by three
//! centred moving averages spanning `span_s` in all (a zero-phase, cubic-B-spline kernel, as
//! `filtfilt` is zero-phase), and every sample is moved to its new abscissa along the same
//! polyline, so the geometry stays and only the timing changes. As the thesis padded the abscissa
//! with 100 samples at rest at both ends before filtering, the series is padded with the kernel's
//! reach at rest, so the smoothed motion starts and ends at rest exactly on the first and last
//! points: the plan grows by up to the kernel's span. A centred average of a non-decreasing
//! sequence is non-decreasing, so the path never runs backwards.

use super::Sample;
use super::arc::seek;
use super::filters::centred_average;
use super::hemisphere::{dot, normalised};

/// Moves `samples` (with arc lengths `arc_mm`) to their smoothed abscissa; `ts` is the
/// sampling time. Returns the samples unchanged when the span is under three samples.
pub fn smooth(samples: &[Sample], arc_mm: &[f64], span_s: f64, ts: f64) -> Vec<Sample> {
    let window = ((span_s / ts) / 3.0).round() as usize;
    if window < 3 || samples.len() < 3 {
        return samples.to_vec();
    }
    let n = samples.len();
    let (first, last) = (arc_mm[0], arc_mm[n - 1]);
    let pad = 3 * (window / 2 + 1);
    let mut s: Vec<f64> = std::iter::repeat_n(first, pad)
        .chain(arc_mm.iter().copied())
        .chain(std::iter::repeat_n(last, pad))
        .collect();
    for _ in 0..3 {
        s = centred_average(&s, window);
    }
    // Keep from the last sample still at the start to the first one at the end.
    // The running sums carry rounding of about 1e-10 mm; nothing nearer is motion.
    let eps = 1e-9;
    let begin = s
        .iter()
        .position(|v| *v > first + eps)
        .map_or(0, |k| k.saturating_sub(1));
    let end = s
        .iter()
        .rposition(|v| *v < last - eps)
        .map_or(s.len() - 1, |k| (k + 1).min(s.len() - 1));
    let s = &s[begin..=end];
    let mut out = Vec::with_capacity(s.len());
    let mut j = 0;
    for (k, target) in s.iter().enumerate() {
        let t;
        (j, t) = seek(arc_mm, j, *target);
        let (a, b) = (&samples[j], &samples[j + 1]);
        let pos_mm = std::array::from_fn(|c| a.pos_mm[c] + t * (b.pos_mm[c] - a.pos_mm[c]));
        let qb = if dot(a.quat, b.quat) < 0.0 {
            b.quat.map(|v| -v)
        } else {
            b.quat
        };
        let quat = normalised(std::array::from_fn(|c| a.quat[c] + t * (qb[c] - a.quat[c])));
        let near = if t < 0.5 { a } else { b };
        out.push(Sample {
            t_s: k as f64 * ts,
            pos_mm,
            quat,
            speed_m_s: 0.0,
            region: near.region,
            zone: near.zone,
            ..Sample::default()
        });
    }
    let m = out.len();
    out[0] = Sample {
        t_s: 0.0,
        ..samples[0]
    };
    out[m - 1] = Sample {
        t_s: (m - 1) as f64 * ts,
        ..samples[n - 1]
    };
    for k in 1..m {
        let d = super::via_points::dist(out[k - 1].pos_mm, out[k].pos_mm);
        out[k].speed_m_s = d / ts / 1000.0;
    }
    out[0].speed_m_s = 0.0;
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::Region;

    #[test]
    fn smooths_a_speed_step_without_moving_the_path_or_the_ends() {
        // Along x, at rest, then 1 mm a sample, then 0.2 mm a sample, then at rest (a plan's
        // ends are at rest).
        let mut x = 0.0;
        let samples: Vec<Sample> = (0..400)
            .map(|k| {
                x += match k {
                    0..50 => 0.0,
                    50..200 => 1.0,
                    200..350 => 0.2,
                    _ => 0.0,
                };
                Sample {
                    t_s: k as f64 * 0.002,
                    pos_mm: [x, 0.0, 0.0],
                    quat: [1.0, 0.0, 0.0, 0.0],
                    speed_m_s: 0.0,
                    region: Region::Tech,
                    zone: None,
                    ..Sample::default()
                }
            })
            .collect();
        let arc: Vec<f64> = samples.iter().map(|s| s.pos_mm[0]).collect();
        let out = smooth(&samples, &arc, 0.2, 0.002);
        assert_eq!(out[0].pos_mm, samples[0].pos_mm);
        assert_eq!(out.last().unwrap().pos_mm, samples[399].pos_mm);
        assert!(out.iter().all(|s| s.pos_mm[1] == 0.0 && s.pos_mm[2] == 0.0));
        let step = out
            .windows(3)
            .map(|w| (w[2].speed_m_s - w[1].speed_m_s).abs())
            .fold(0.0, f64::max);
        assert!(
            step < 0.8 / 0.002 / 1000.0 / 10.0,
            "largest speed step {step}"
        );
        assert!(out.windows(2).all(|w| w[1].pos_mm[0] >= w[0].pos_mm[0]));
    }
}
