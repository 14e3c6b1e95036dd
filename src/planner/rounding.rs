//! Corner rounding within the tolerance: where the path bends so hard that the process
//! speed would break the tool's acceleration limit ([`super::time_law`]'s corners), the
//! bend is first widened, moving no point of the path by more than a share of the
//! tolerance; only what is left is slowed for. Robot programs and scans give such bends
//! all the time: a polyline's corner taught point by point, a laser-scanned seam's noise.
//!
//! The rounding is a moving average along the arc, run twice (a triangle kernel: the
//! rounded path keeps a continuous tangent and curvature where the original has them),
//! blended in with a weight lambda that is 1 over the bends and falls smoothly to 0 within
//! one window of them, so that the path away from the bends is untouched:
//!
//!   p'(s) = p(s) + lambda(s) (A_w A_w p (s) - p(s)),
//!   A_w p (s) = (1 / w) integral_{s - w/2}^{s + w/2} p(u) du   (the window shrinks to stay
//!   on the path at its ends, which stay where they are).
//!
//! The window w starts wide and is halved until every point moves at most the allowed
//! shift and the bends take less time at the speed their curvature allows (averaging a
//! circle tightens it, and is then not done); orientations are untouched, each still
//! taken with its own base sample.

use super::arc::polygonal_arc_of;

/// The share of the path tolerance a rounding may move the path by.
pub const ROUNDING_SHARE_OF_TOLERANCE: f64 = 0.5;

/// The widest window tried, in allowed shifts.
const WIDEST_WINDOW_IN_SHIFTS: f64 = 16.0;

/// How many halvings of the window are tried.
const TRIES: usize = 6;

/// Each segment's curvature of a base and its arc, 1/mm ([`super::sampling`]).
pub(super) type Curvature = dyn Fn(&[[f64; 7]], &[f64]) -> Vec<f64>;

/// How a try is judged: the time the path takes at the speed its curvature allows, at
/// most the speed asked there, braking and speeding up at `accel` between (a forward and a
/// backward pass of v^2 <= v0^2 + 2 a s: what a slowed corner costs is mostly its ramps).
pub(super) struct Judge<'a> {
    /// The tangential acceleration of the passes, mm/s^2.
    pub accel: f64,
    /// Each segment's curvature (1/mm), of a base and its arc.
    pub curvature: &'a Curvature,
    /// The speed a curvature allows, mm/s.
    pub allowed: &'a dyn Fn(f64) -> f64,
    /// The speed asked at each sample, mm/s.
    pub asked: &'a [f64],
}

impl Judge<'_> {
    /// Time over the stretch `base` (its arc `arc`), which starts at sample `from` of the
    /// whole, s: every segment of it, so that a try which sharpens the path beside the
    /// bends it widens is not taken, each at its length in `lengths` (the original's: a
    /// rounding that only shortens the path, a circle shrunk, saves no time).
    fn time(&self, base: &[[f64; 7]], arc: &[f64], lengths: &[f64], from: usize) -> f64 {
        let kappa = (self.curvature)(base, arc);
        // The stretch's first and last segments see a neighbour repeated: left out.
        let segments = 1..arc.len().saturating_sub(2);
        let mut v: Vec<f64> = segments
            .clone()
            .map(|j| {
                let asked = self.asked[from + j].max(self.asked[from + j + 1]);
                (self.allowed)(kappa[j]).min(asked)
            })
            .collect();
        let h: Vec<f64> = segments.map(|j| lengths[j + 1] - lengths[j]).collect();
        for i in 1..v.len() {
            v[i] = v[i].min((v[i - 1] * v[i - 1] + 2.0 * self.accel * h[i - 1]).sqrt());
        }
        for i in (0..v.len().saturating_sub(1)).rev() {
            v[i] = v[i].min((v[i + 1] * v[i + 1] + 2.0 * self.accel * h[i + 1]).sqrt());
        }
        v.iter()
            .zip(&h)
            .map(|(v, h)| if *v > 0.0 { h / v } else { 0.0 })
            .sum()
    }
}

/// Rounds the positions of `base` (arc `arc`, mm) over the segments `bends` marks (one a
/// segment, sample j to j + 1), moving none by more than `max_shift_mm` of its segment (a
/// via-point's blend: 0 keeps the corner): bend after bend (bends closer than the widest
/// window as one, each run within the least shift of its segments), each with the widest
/// window that keeps its shift and saves time, or left as it is. Returns whether it
/// changed the base.
pub(super) fn round(
    base: &mut [[f64; 7]],
    arc: &[f64],
    bends: &[bool],
    max_shift_mm: &[f64],
    judge: &Judge<'_>,
) -> bool {
    let n = base.len();
    let bends: Vec<bool> = bends
        .iter()
        .zip(max_shift_mm)
        .map(|(b, s)| *b && *s > 0.0)
        .collect();
    if n < 3 || !bends.iter().any(|b| *b) {
        return false;
    }
    let most = bends
        .iter()
        .zip(max_shift_mm)
        .filter(|(b, _)| **b)
        .fold(0.0_f64, |m, (_, s)| m.max(*s));
    let widest = WIDEST_WINDOW_IN_SHIFTS * most;
    let original: Vec<[f64; 3]> = base.iter().map(|v| [v[0], v[1], v[2]]).collect();
    let mut changed = false;
    let mut todo: Vec<((usize, usize), usize)> = runs(arc, &bends, widest)
        .into_iter()
        .map(|r| (r, 0))
        .collect();
    todo.reverse();
    while let Some(((first, last), depth)) = todo.pop() {
        let shift = max_shift_mm[first..=last]
            .iter()
            .zip(&bends[first..=last])
            .filter(|(_, b)| **b)
            .fold(f64::INFINITY, |m, (s, _)| m.min(*s));
        if !shift.is_finite() {
            continue;
        }
        let outcome = round_run(base, arc, (first, last), shift, judge, &original);
        let long = arc[last + 1] - arc[first] > shift;
        if outcome == Outcome::Rounded {
            changed = true;
        } else if outcome == Outcome::TooFar && depth < MAX_SPLITS && last > first && long {
            // Something in it cannot move within the shift (an outlier of a scan): each
            // half alone, so that the rest of the run is rounded.
            let mid = first + (last - first) / 2;
            todo.push(((mid + 1, last), depth + 1));
            todo.push(((first, mid), depth + 1));
        }
    }
    changed
}

/// A window shorter than this (mm; the base's samples at rest at the path's ends lie
/// nanometres apart) averages nothing: the point stays.
const MIN_WINDOW_MM: f64 = 1e-4;

/// How often a run no window rounds is halved and tried again.
const MAX_SPLITS: usize = 10;

/// What a run's rounding came to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Outcome {
    Rounded,
    /// Every window would move a point too far.
    TooFar,
    /// Some windows kept the shift, and none saved time.
    NoGain,
}

/// Rounds the stretch around segments `first..=last` with the widest window that keeps its
/// shift and saves time.
fn round_run(
    base: &mut [[f64; 7]],
    arc: &[f64],
    run: (usize, usize),
    max_shift_mm: f64,
    judge: &Judge<'_>,
    original: &[[f64; 3]],
) -> Outcome {
    let mut w = WIDEST_WINDOW_IN_SHIFTS * max_shift_mm;
    let mut outcome = Outcome::TooFar;
    for _ in 0..TRIES {
        if let Some((from, moved)) = try_window(base, arc, run, w, max_shift_mm, original) {
            let to = from + moved.len();
            let lengths = &arc[from..to];
            let before = judge.time(&base[from..to], lengths, lengths, from);
            let mut tried = base[from..to].to_vec();
            for (v, p) in tried.iter_mut().zip(&moved) {
                v[..3].copy_from_slice(p);
            }
            let tried_arc = polygonal_arc_of(moved.iter().copied());
            if judge.time(&tried, &tried_arc, lengths, from) < 0.99 * before {
                base[from..to].copy_from_slice(&tried);
                return Outcome::Rounded;
            }
            outcome = Outcome::NoGain;
        }
        w *= 0.5;
    }
    outcome
}

/// The marked segments' runs, first and last segment, runs less than `gap` mm apart as one.
fn runs(arc: &[f64], bends: &[bool], gap: f64) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = Vec::new();
    for j in (0..bends.len().min(arc.len().saturating_sub(1))).filter(|&j| bends[j]) {
        match out.last_mut() {
            Some((_, last)) if arc[j] - arc[*last + 1] < gap => *last = j,
            _ => out.push((j, j)),
        }
    }
    out
}

/// The positions of the stretch around segments `first..=last` rounded with window `w`:
/// where the stretch starts, and its positions; None if a point would move more than
/// `max_shift_mm` from `original`. The stretch reaches two windows past the bends, so that
/// every average the rounding reads is one of full width but at the path's own ends.
fn try_window(
    base: &[[f64; 7]],
    arc: &[f64],
    (first, last): (usize, usize),
    w: f64,
    max_shift_mm: f64,
    original: &[[f64; 3]],
) -> Option<(usize, Vec<[f64; 3]>)> {
    let from = arc.partition_point(|a| *a < arc[first] - 2.0 * w);
    let to = arc
        .partition_point(|a| *a <= arc[last + 1] + 2.0 * w)
        .min(arc.len());
    let pos: Vec<[f64; 3]> = base[from..to].iter().map(|v| [v[0], v[1], v[2]]).collect();
    let sub_arc: Vec<f64> = arc[from..to].iter().map(|a| a - arc[from]).collect();
    let ends = (from == 0, to == arc.len());
    let lambda = weights(&sub_arc, (first - from, last - from), w);
    let smooth = average(&average(&pos, &sub_arc, w, ends), &sub_arc, w, ends);
    let moved: Vec<[f64; 3]> = (0..pos.len())
        .map(|j| std::array::from_fn(|c| pos[j][c] + lambda[j] * (smooth[j][c] - pos[j][c])))
        .collect();
    let shift = moved
        .iter()
        .zip(&original[from..to])
        .map(|(m, o)| super::via_points::dist(*m, *o))
        .fold(0.0, f64::max);
    (shift <= max_shift_mm).then_some((from, moved))
}

/// lambda at each sample: 1 over segments `first..=last`, falling as a smoothstep to 0
/// one window `w` (of arc) away from them.
fn weights(arc: &[f64], (first, last): (usize, usize), w: f64) -> Vec<f64> {
    let (a, b) = (arc[first], arc[last + 1]);
    arc.iter()
        .map(|&x| {
            let d = (a - x).max(x - b).max(0.0);
            let u = (d / w).clamp(0.0, 1.0);
            1.0 - u * u * (3.0 - 2.0 * u)
        })
        .collect()
}

/// The moving average A_w of `pos` along `arc` at each sample: the integral of the
/// polyline over the window, from its running integral, over the window's length; the
/// window is shortened symmetrically within a half-window of an end of `pos` that `ends`
/// says is the path's own (start, end), and clipped at one that is not.
fn average(pos: &[[f64; 3]], arc: &[f64], w: f64, ends: (bool, bool)) -> Vec<[f64; 3]> {
    let n = pos.len();
    // Positions from the first one: the running integral stays of the stretch's size, and
    // its differences over a short window keep their digits.
    let origin = pos[0];
    let pos: Vec<[f64; 3]> = pos
        .iter()
        .map(|p| std::array::from_fn(|c| p[c] - origin[c]))
        .collect();
    // Running integral of the polyline, exact for its linear pieces.
    let mut big = vec![[0.0; 3]; n];
    for j in 1..n {
        let h = arc[j] - arc[j - 1];
        big[j] = std::array::from_fn(|c| big[j - 1][c] + 0.5 * h * (pos[j - 1][c] + pos[j][c]));
    }
    let length = arc[n - 1];
    let integral_to = |x: f64, k: &mut usize| -> [f64; 3] {
        while *k + 2 < n && arc[*k + 1] <= x {
            *k += 1;
        }
        let h = arc[*k + 1] - arc[*k];
        let u = if h > 0.0 {
            ((x - arc[*k]) / h).clamp(0.0, 1.0)
        } else {
            0.0
        };
        // The integral over the first u of segment k of the linear piece.
        std::array::from_fn(|c| {
            let (a, b) = (pos[*k][c], pos[*k + 1][c]);
            big[*k][c] + h * u * (a + 0.5 * u * (b - a))
        })
    };
    let (mut lo_k, mut hi_k) = (0, 0);
    (0..n)
        .map(|j| {
            let mut half = 0.5 * w;
            if ends.0 {
                half = half.min(arc[j]);
            }
            if ends.1 {
                half = half.min(length - arc[j]);
            }
            let (x0, x1) = ((arc[j] - half).max(0.0), (arc[j] + half).min(length));
            let at = |p: [f64; 3]| std::array::from_fn(|c| p[c] + origin[c]);
            if x1 - x0 < MIN_WINDOW_MM {
                return at(pos[j]);
            }
            let lo = integral_to(x0, &mut lo_k);
            let hi = integral_to(x1, &mut hi_k);
            at(std::array::from_fn(|c| (hi[c] - lo[c]) / (x1 - x0)))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn judge<'a>(asked: &'a [f64]) -> Judge<'a> {
        Judge {
            accel: 1000.0,
            curvature: &segment_turn,
            allowed: &|k: f64| {
                if k > 0.0 {
                    (1800.0 / k).sqrt()
                } else {
                    f64::INFINITY
                }
            },
            asked,
        }
    }

    fn worst(kappa: &[f64], bends: &[bool]) -> f64 {
        kappa
            .iter()
            .zip(bends)
            .filter(|(_, b)| **b)
            .map(|(k, _)| *k)
            .fold(0.0, f64::max)
    }

    fn segment_turn(base: &[[f64; 7]], _arc: &[f64]) -> Vec<f64> {
        // A stand-in for the curvature: the turn at each sample over the mean chord.
        let n = base.len();
        (0..n)
            .map(|j| {
                if j == 0 || j + 1 >= n {
                    return 0.0;
                }
                let d = |a: usize, b: usize| -> [f64; 3] {
                    std::array::from_fn(|c| base[b][c] - base[a][c])
                };
                let (u, v) = (d(j - 1, j), d(j, j + 1));
                let norm = |x: [f64; 3]| (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
                let cos = (u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) / (norm(u) * norm(v));
                cos.clamp(-1.0, 1.0).acos() / (0.5 * (norm(u) + norm(v)))
            })
            .collect()
    }

    /// A right-angle corner of two 50 mm legs sampled every 0.25 mm.
    fn corner() -> (Vec<[f64; 7]>, Vec<f64>) {
        let mut base = Vec::new();
        for i in 0..=200 {
            base.push([i as f64 * 0.25, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
        }
        for i in 1..=200 {
            base.push([50.0, i as f64 * 0.25, 0.0, 1.0, 0.0, 0.0, 0.0]);
        }
        let arc = polygonal_arc_of(base.iter().map(|v| [v[0], v[1], v[2]]));
        (base, arc)
    }

    #[test]
    fn a_corner_is_rounded_within_the_shift_and_the_legs_stay() {
        let (mut base, arc) = corner();
        let original = base.clone();
        let bends: Vec<bool> = (0..base.len() - 1)
            .map(|j| (198..202).contains(&j))
            .collect();
        let asked = vec![150.0; base.len()];
        assert!(round(
            &mut base,
            &arc,
            &bends,
            &vec![1.0; bends.len()],
            &judge(&asked)
        ));
        let shift = |j: usize| {
            super::super::via_points::dist(
                [base[j][0], base[j][1], base[j][2]],
                [original[j][0], original[j][1], original[j][2]],
            )
        };
        let largest = (0..base.len()).map(shift).fold(0.0, f64::max);
        assert!(largest <= 1.0 + 1e-12 && largest > 0.5, "{largest}");
        // The corner point moved inwards; far along the legs nothing moved.
        assert!(base[200][0] < 50.0 && base[200][1] > 0.0);
        assert_eq!(shift(0), 0.0);
        assert_eq!(shift(base.len() - 1), 0.0);
        assert!(shift(60) < 1e-12 && shift(340) < 1e-12);
        // The bend is wider: its sharpest turn rate fell by more than five (a circular
        // fillet moving the corner 1 mm would have a radius of 2.4 mm: 1 / 0.41 of this one).
        let arc2 = polygonal_arc_of(base.iter().map(|v| [v[0], v[1], v[2]]));
        let (a, b) = (
            worst(&segment_turn(&original, &arc), &bends),
            segment_turn(&base, &arc2)
                .iter()
                .copied()
                .fold(0.0, f64::max),
        );
        assert!(b < a / 5.0 && b < 1.0, "{a} -> {b}");
    }

    #[test]
    fn a_circle_is_left_as_it_is() {
        // Averaging a circle moves it inwards and tightens it: no rounding helps.
        let base: Vec<[f64; 7]> = (0..=400)
            .map(|i| {
                let a = i as f64 * 0.01;
                [20.0 * a.cos(), 20.0 * a.sin(), 0.0, 1.0, 0.0, 0.0, 0.0]
            })
            .collect();
        let arc = polygonal_arc_of(base.iter().map(|v| [v[0], v[1], v[2]]));
        let bends = vec![true; base.len() - 1];
        let mut rounded = base.clone();
        let asked = vec![500.0; base.len()];
        assert!(!round(
            &mut rounded,
            &arc,
            &bends,
            &vec![1.0; bends.len()],
            &judge(&asked)
        ));
        assert_eq!(rounded, base);
    }

    #[test]
    fn the_moving_average_of_a_line_is_the_line() {
        let pos: Vec<[f64; 3]> = (0..50)
            .map(|i| {
                let x = (i as f64).powf(1.3);
                [x, 2.0 * x, -x]
            })
            .collect();
        let arc = polygonal_arc_of(pos.iter().copied());
        for (a, b) in average(&pos, &arc, 7.0, (true, true)).iter().zip(&pos) {
            for c in 0..3 {
                assert!((a[c] - b[c]).abs() < 1e-9, "{a:?} {b:?}");
            }
        }
    }
}
