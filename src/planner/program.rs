//! What the program means between its via-points: a move type for each, as a robot
//! language gives it (RAPID `MoveL`/`MoveC`, KRL `LIN`/`CIRC`, PDL2 `MOVE LINEAR`/
//! `MOVE CIRCULAR`), and the geometry the path must follow.
//!
//! - [`Move::Smooth`] (`S`, the default): the thesis's spline through the points (3.3.2);
//! - [`Move::Line`] (`L`): the straight segment from the point before;
//! - [`Move::Circular`] (`C`) on two rows in a row: the circular arc from the point before
//!   them, through the first, to the second (the circle through three points).
//!
//! The planner builds a line or an arc as such: the dense polyline the redistribution
//! walks (3.3.4) lies on it, so the resampled points the solver interpolates do too, and
//! the cascade's B-spline leaves it only where two pieces meet at an angle (the corner,
//! which the blend at that via-point governs). Each piece is evaluated at a fraction f of
//! its own arc length: a line at a + f (b - a), an arc at the angle phi0 + f (phi1 - phi0).

use nalgebra::Vector3;

use super::PlanError;

/// How the path reaches a via-point from the one before it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Move {
    /// The spline through the points (the thesis's own path).
    #[default]
    Smooth,
    /// A straight line from the point before.
    Line,
    /// Half of a circular arc: with the next via-point (also `Circular`), the arc from the
    /// point before through this one to the next.
    Circular,
}

impl Move {
    /// The letter of the via-point CSV's `move` column.
    pub fn letter(self) -> char {
        match self {
            Move::Smooth => 'S',
            Move::Line => 'L',
            Move::Circular => 'C',
        }
    }

    /// The move of a `move` cell (`S`, `L`, `C`, either case).
    pub fn of_letter(s: &str) -> Option<Move> {
        match s.to_ascii_uppercase().as_str() {
            "S" => Some(Move::Smooth),
            "L" => Some(Move::Line),
            "C" => Some(Move::Circular),
            _ => None,
        }
    }
}

/// Three points closer to one line than this fraction of their spread give no circle.
const COLLINEAR_SINE: f64 = 1e-6;

/// A circular arc: centre, radius, an orthonormal pair (e1 from the centre to the start,
/// e2 in the plane, towards the travel) and the angle swept to the end, rad (0..2 pi).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    pub centre: [f64; 3],
    pub radius_mm: f64,
    e1: [f64; 3],
    e2: [f64; 3],
    /// Angle of the arc's through point, rad.
    pub via_rad: f64,
    /// Angle of the arc's end, rad.
    pub end_rad: f64,
}

impl Circle {
    /// The circle from `a` through `b` to `c`, or None where they are (nearly) on a line.
    pub fn through(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> Option<Circle> {
        let (a, b, c) = (Vector3::from(a), Vector3::from(b), Vector3::from(c));
        let (u, v) = (b - a, c - a);
        let n = u.cross(&v);
        let spread = u.norm() * v.norm();
        if n.norm().partial_cmp(&(COLLINEAR_SINE * spread)) != Some(std::cmp::Ordering::Greater) {
            return None;
        }
        // Centre: a + (|u|^2 (v x n) + |v|^2 (n x u)) / (2 |n|^2).
        let centre = a
            + (v.cross(&n) * u.norm_squared() + n.cross(&u) * v.norm_squared())
                / (2.0 * n.norm_squared());
        let radius_mm = (a - centre).norm();
        let e1 = (a - centre) / radius_mm;
        let e2 = n.normalize().cross(&e1);
        let angle = |p: Vector3<f64>| {
            let d = p - centre;
            let phi = d.dot(&e2).atan2(d.dot(&e1));
            if phi < 0.0 {
                phi + std::f64::consts::TAU
            } else {
                phi
            }
        };
        Some(Circle {
            centre: centre.into(),
            radius_mm,
            e1: e1.into(),
            e2: e2.into(),
            via_rad: angle(b),
            end_rad: angle(c),
        })
    }

    /// The point at angle `phi`, rad.
    pub fn at(&self, phi: f64) -> [f64; 3] {
        let (s, c) = phi.sin_cos();
        std::array::from_fn(|k| self.centre[k] + self.radius_mm * (c * self.e1[k] + s * self.e2[k]))
    }
}

/// The geometry of one segment, from a via-point to the next.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Piece {
    /// The spline's own.
    Smooth,
    Line {
        from: [f64; 3],
        to: [f64; 3],
    },
    /// The part of `circle` between the angles `from_rad` and `to_rad`.
    Arc {
        circle: Circle,
        from_rad: f64,
        to_rad: f64,
    },
}

impl Piece {
    /// The point at fraction `f` (0..1) of the piece's arc length; None for `Smooth`.
    pub fn at(&self, f: f64) -> Option<[f64; 3]> {
        match self {
            Piece::Smooth => None,
            Piece::Line { from, to } => {
                Some(std::array::from_fn(|c| from[c] + f * (to[c] - from[c])))
            }
            Piece::Arc {
                circle,
                from_rad,
                to_rad,
            } => Some(circle.at(from_rad + f * (to_rad - from_rad))),
        }
    }

    /// Arc length, mm; None for `Smooth`.
    pub fn length_mm(&self) -> Option<f64> {
        match self {
            Piece::Smooth => None,
            Piece::Line { from, to } => Some(dist(*from, *to)),
            Piece::Arc {
                circle,
                from_rad,
                to_rad,
            } => Some(circle.radius_mm * (to_rad - from_rad).abs()),
        }
    }

    /// The longest chord, mm, that keeps a polyline on this piece within `sagitta_mm` of
    /// it: c = sqrt(8 r s) on an arc of radius r; unbounded on a line.
    pub fn chord_for_sagitta(&self, sagitta_mm: f64) -> f64 {
        match self {
            Piece::Arc { circle, .. } => (8.0 * circle.radius_mm * sagitta_mm).sqrt(),
            _ => f64::INFINITY,
        }
    }
}

/// The program's geometry: a [`Piece`] for each segment (via-point i to i + 1).
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    pieces: Vec<Piece>,
}

impl Geometry {
    /// The pieces of the via-points `pos` reached by `moves` (one a via-point, or empty: all
    /// smooth). A `C` must pair with the next via-point's `C`, and the three points of an
    /// arc must not lie on one line; errors name the via-point.
    pub fn of(pos: &[[f64; 3]], moves: &[Move]) -> Result<Geometry, PlanError> {
        let n = pos.len();
        let mut pieces = vec![Piece::Smooth; n.saturating_sub(1)];
        let mut i = 1;
        while i < moves.len().min(n) {
            match moves[i] {
                Move::Smooth => {}
                Move::Line => {
                    pieces[i - 1] = Piece::Line {
                        from: pos[i - 1],
                        to: pos[i],
                    }
                }
                Move::Circular => {
                    if moves.get(i + 1) != Some(&Move::Circular) || i + 1 >= n {
                        return Err(PlanError::ViaPoint {
                            index: i,
                            message: "a circular move (C) takes two rows in a row: the point \
                                      the arc passes through, then its end"
                                .into(),
                        });
                    }
                    let circle =
                        Circle::through(pos[i - 1], pos[i], pos[i + 1]).ok_or_else(|| {
                            PlanError::ViaPoint {
                                index: i,
                                message: "the arc's three points (the one before, this and the \
                                          next) lie on one line: no circle passes through them"
                                    .into(),
                            }
                        })?;
                    pieces[i - 1] = Piece::Arc {
                        circle,
                        from_rad: 0.0,
                        to_rad: circle.via_rad,
                    };
                    pieces[i] = Piece::Arc {
                        circle,
                        from_rad: circle.via_rad,
                        to_rad: circle.end_rad,
                    };
                    i += 1;
                }
            }
            i += 1;
        }
        if moves.first() == Some(&Move::Circular) {
            return Err(PlanError::ViaPoint {
                index: 0,
                message: "a circular move (C) needs a point before it to start from".into(),
            });
        }
        Ok(Geometry { pieces })
    }

    /// Every segment smooth: the thesis's path.
    pub fn smooth(segments: usize) -> Geometry {
        Geometry {
            pieces: vec![Piece::Smooth; segments],
        }
    }

    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// The piece of segment `i` (via-point i to i + 1).
    pub fn piece(&self, i: usize) -> Piece {
        self.pieces.get(i).copied().unwrap_or(Piece::Smooth)
    }

    pub fn all_smooth(&self) -> bool {
        self.pieces.iter().all(|p| *p == Piece::Smooth)
    }
}

/// Distance, mm, of each of `points` (in path order, each with the arc on `line_arc`'s
/// scale where it is expected) from the polyline `line` (arc `line_arc`, mm): the
/// program's geometry as the planner drew it densely.
///
/// Each point's nearest segment is searched among the segments within
/// [`DEVIATION_WINDOW_MM`] of arc around where it is expected (plus twice the distance
/// found there), by [`nearest_in`]'s bound. Anchored to the expected arc, not to the last
/// point's match, the search cannot be carried onto a later pass of the program through
/// the same place (a star of strokes from one point, an out-and-back seam) and measure the
/// strokes that follow against the wrong one. A point farther than half the window from
/// everything there is measured against the whole polyline.
pub fn deviations<'a>(
    points: impl Iterator<Item = ([f64; 3], f64)> + 'a,
    line: &'a [[f64; 3]],
    line_arc: &'a [f64],
) -> impl Iterator<Item = f64> + 'a {
    let mut cursor = 0usize;
    points.map(move |(p, expected)| {
        while cursor + 1 < line_arc.len() && line_arc[cursor + 1] <= expected {
            cursor += 1;
        }
        while cursor > 0 && line_arc[cursor] > expected {
            cursor -= 1;
        }
        let (mut d, j) = nearest(p, line, line_arc, cursor);
        if d > 0.5 * DEVIATION_WINDOW_MM && line.len() >= 2 {
            // Far from the expected stretch: the whole polyline.
            let last = line.len() - 2;
            let ends = (dist(p, line[0]), dist(p, line[last + 1]));
            (d, _) = nearest_in(p, line, line_arc, (0, last), ends, (d, j));
        }
        d
    })
}

/// How far along the program's arc, mm, a sample's nearest point is looked for on either
/// side of the previous sample's (a sample moves a few tenths of a mm a step).
pub const DEVIATION_WINDOW_MM: f64 = 30.0;

/// The distance from `p` to the polyline and the segment that gives it, among the segments
/// around segment `cursor` that start within the window's reach after it or end within it
/// before it.
fn nearest(p: [f64; 3], line: &[[f64; 3]], arc: &[f64], cursor: usize) -> (f64, usize) {
    let m = line.len();
    if m < 2 {
        return (line.first().map_or(0.0, |q| dist(p, *q)), 0);
    }
    let cursor = cursor.min(m - 2);
    let mut best = (to_segment(p, line[cursor], line[cursor + 1]), cursor);
    let reach = DEVIATION_WINDOW_MM + 2.0 * best.0;
    let (hi, lo) = (arc[cursor + 1] + reach, arc[cursor] - reach);
    // After: segments cursor + 1 ..= the last that starts at `hi` or before.
    let after = (gallop_up(arc, cursor + 1, |a| a <= hi) - 1).min(m - 2);
    // Before: segments from the first that ends at `lo` or after ..= cursor - 1.
    let before = gallop_down(arc, cursor, |a| a < lo).max(1) - 1;
    let at = |k: usize| dist(p, line[k]);
    if after > cursor {
        let ends = (at(cursor + 1), at(after + 1));
        best = nearest_in(p, line, arc, (cursor + 1, after), ends, best);
    }
    if before < cursor {
        let ends = (at(before), at(cursor));
        best = nearest_in(p, line, arc, (before, cursor - 1), ends, best);
    }
    best
}

/// The nearest of `best` and the segments `first..=last` (segment k joins vertices k and
/// k + 1), `ends` the distances from `p` to vertices `first` and `last + 1`.
///
/// A stretch of the polyline from vertex a to vertex b, of arc L between them, lies
/// within the ellipsoid of foci a and b and major axis L, so every point q of it has
/// |pa| + |pb| <= 2 |pq| + L (the triangle inequality twice): no point of it is nearer
/// than (|pa| + |pb| - L) / 2. Where that is no nearer than `best` the stretch is passed
/// whole; else it is halved, the half with the nearer end first. On a straight stretch
/// the bound is the distance to its nearer end, so a point on the path certifies its
/// window in a few halvings (a search jumping by the distance bound from vertex to vertex
/// was three quarters of a hood plan's time).
fn nearest_in(
    p: [f64; 3],
    line: &[[f64; 3]],
    arc: &[f64],
    (first, last): (usize, usize),
    (d_first, d_end): (f64, f64),
    mut best: (f64, usize),
) -> (f64, usize) {
    let bound = 0.5 * (d_first + d_end - (arc[last + 1] - arc[first]));
    if bound >= best.0 {
        return best;
    }
    if last - first < 4 {
        for k in first..=last {
            let d = to_segment(p, line[k], line[k + 1]);
            if d < best.0 {
                best = (d, k);
            }
        }
        return best;
    }
    let mid = (first + last).div_ceil(2);
    let d_mid = dist(p, line[mid]);
    let left = ((first, mid - 1), (d_first, d_mid));
    let right = ((mid, last), (d_mid, d_end));
    let (near, far) = if d_first <= d_end {
        (left, right)
    } else {
        (right, left)
    };
    best = nearest_in(p, line, arc, near.0, near.1, best);
    nearest_in(p, line, arc, far.0, far.1, best)
}

/// The first index from `from` on where `before` no longer holds (`arc` ascending and
/// `before` true up to some index, false after), or `arc.len()`. Found by galloping from
/// `from`, in the log of the distance moved rather than of the whole array.
fn gallop_up(arc: &[f64], from: usize, before: impl Fn(f64) -> bool) -> usize {
    let n = arc.len();
    let (mut lo, mut hi, mut step) = (from, from, 1);
    while hi < n && before(arc[hi]) {
        lo = hi + 1;
        hi = from + step;
        step *= 2;
    }
    let hi = hi.min(n);
    lo + arc[lo..hi].partition_point(|a| before(*a))
}

/// The count of `arc[..=from]` where `before` holds (as [`gallop_up`]'s), galloping down
/// from `from`.
fn gallop_down(arc: &[f64], from: usize, before: impl Fn(f64) -> bool) -> usize {
    let (mut hi, mut step) = (from + 1, 1);
    loop {
        let lo = hi.saturating_sub(step);
        if lo == 0 || before(arc[lo]) {
            return lo + arc[lo..hi].partition_point(|a| before(*a));
        }
        hi = lo;
        step *= 2;
    }
}

/// A stretch of samples farther from the program than it allows.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct OffProgram {
    /// First and last sample of the stretch.
    pub first: usize,
    pub last: usize,
    /// The largest deviation in it, mm, and the sample where it is.
    pub max_mm: f64,
    pub at: usize,
    /// The via-point segment it lies in: via-point `via` to `via + 1` (0-based).
    pub via: usize,
}

/// How far each sample (arc `sample_arc`, mm) may be from the program: `tolerance_mm`, or
/// the blend of the via-point nearest in arc where that is larger (`via_arc`: each
/// via-point's arc on the same scale; `blends` empty or one a via-point).
pub fn allowance(
    sample_arc: impl Iterator<Item = f64>,
    via_arc: &[f64],
    blends: &[f64],
    tolerance_mm: f64,
) -> impl Iterator<Item = (f64, usize)> {
    nearest_via(sample_arc, via_arc).map(move |(nearest, segment)| {
        let blend = blends.get(nearest).copied().unwrap_or(0.0);
        (tolerance_mm.max(blend), segment)
    })
}

/// How far the path may pass from each via-point by its blend, mm (empty: none given):
/// its blend, `blend_fine_mm` for a `fine` one (0), none (0) where the planner's own
/// rounding, within half the tolerance, applies.
pub fn blend_allowances(blends: &[Option<f64>], blend_fine_mm: f64) -> Vec<f64> {
    blends
        .iter()
        .map(|b| match b {
            Some(b) if *b > 0.0 => *b,
            Some(_) => blend_fine_mm,
            None => 0.0,
        })
        .collect()
}

/// For each of `arcs` (increasing, mm), the via-point nearest it by arc and the via-point
/// segment it lies in (`via_arc`: each via-point's arc on the same scale); one pointer
/// walks both.
pub fn nearest_via(
    arcs: impl Iterator<Item = f64>,
    via_arc: &[f64],
) -> impl Iterator<Item = (usize, usize)> {
    let mut i = 0;
    let n = via_arc.len();
    arcs.map(move |s| {
        while i + 1 < n && via_arc[i + 1] <= s {
            i += 1;
        }
        let nearest = if i + 1 < n && via_arc[i + 1] - s < s - via_arc[i] {
            i + 1
        } else {
            i
        };
        (nearest, i.min(n.saturating_sub(2)))
    })
}

/// The stretches of samples whose deviation `dev` passes its allowance (`allow`: the
/// allowance and via-point segment of each, [`allowance`]).
pub fn off_program(dev: &[f32], allow: impl Iterator<Item = (f64, usize)>) -> Vec<OffProgram> {
    let mut out: Vec<OffProgram> = Vec::new();
    let mut open = false;
    for (k, (d, (a, via))) in dev.iter().zip(allow).enumerate() {
        let d = f64::from(*d);
        if d <= a {
            open = false;
            continue;
        }
        match out.last_mut() {
            Some(o) if open => {
                o.last = k;
                if d > o.max_mm {
                    (o.max_mm, o.at) = (d, k);
                }
            }
            _ => {
                out.push(OffProgram {
                    first: k,
                    last: k,
                    max_mm: d,
                    at: k,
                    via,
                });
                open = true;
            }
        }
    }
    out
}

/// Euclidean distance, mm.
fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    (Vector3::from(a) - Vector3::from(b)).norm()
}

/// Distance from `p` to the segment a-b, mm.
pub fn to_segment(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let (p, a, b) = (Vector3::from(p), Vector3::from(a), Vector3::from(b));
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + ab * t - p).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::arc::polygonal_arc;

    #[test]
    fn the_circle_through_three_points_passes_through_them() {
        let (a, b, c) = ([10.0, 0.0, 5.0], [0.0, 10.0, 5.0], [-10.0, 0.0, 5.0]);
        let k = Circle::through(a, b, c).unwrap();
        assert!((k.radius_mm - 10.0).abs() < 1e-12);
        let close = |p: [f64; 3], q: [f64; 3]| dist(p, q) < 1e-9;
        assert!(close(k.at(0.0), a));
        assert!(close(k.at(k.via_rad), b));
        assert!(close(k.at(k.end_rad), c));
        assert!((k.end_rad - std::f64::consts::PI).abs() < 1e-12);
        assert!(Circle::through(a, [0.0, 0.0, 5.0], c).is_none());
    }

    #[test]
    fn circular_moves_pair_and_lines_are_lines() {
        let pos = [
            [0.0, 0.0, 0.0],
            [10.0, 0.0, 0.0],
            [20.0, 10.0, 0.0],
            [30.0, 0.0, 0.0],
            [40.0, 0.0, 0.0],
        ];
        use Move::*;
        let g = Geometry::of(&pos, &[Smooth, Line, Circular, Circular, Line]).unwrap();
        assert_eq!(
            g.piece(0),
            Piece::Line {
                from: pos[0],
                to: pos[1]
            }
        );
        assert!(matches!(g.piece(1), Piece::Arc { .. }));
        assert!(matches!(g.piece(2), Piece::Arc { .. }));
        let mid = g.piece(1).at(1.0).unwrap();
        assert!(dist(mid, pos[2]) < 1e-9);
        let end = g.piece(2).at(1.0).unwrap();
        assert!(dist(end, pos[3]) < 1e-9);
        let lone = Geometry::of(&pos, &[Smooth, Line, Circular, Line, Line]);
        assert!(matches!(lone, Err(PlanError::ViaPoint { index: 2, .. })));
        let flat = [[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
        assert!(matches!(
            Geometry::of(&flat, &[Smooth, Circular, Circular]),
            Err(PlanError::ViaPoint { index: 1, .. })
        ));
    }

    #[test]
    fn galloping_finds_what_the_binary_search_finds() {
        let arc: Vec<f64> = (0..200).map(|i| (i as f64 * 0.7).floor()).collect();
        for from in [0, 1, 5, 77, 198, 199] {
            for t in [-1.0, 0.0, 0.5, 3.0, 20.0, 54.0, 138.0, 139.0, 500.0] {
                let up = from + arc[from..].partition_point(|a| *a < t);
                assert_eq!(gallop_up(&arc, from, |a| a < t), up, "up {from} {t}");
                let down = arc[..=from].partition_point(|a| *a <= t);
                assert_eq!(gallop_down(&arc, from, |a| a <= t), down, "down {from} {t}");
            }
        }
    }

    #[test]
    fn deviations_are_the_distance_to_the_nearest_segment() {
        let line: Vec<[f64; 3]> = (0..=100).map(|i| [i as f64, 0.0, 0.0]).collect();
        let arc = polygonal_arc(&line);
        let pts: Vec<[f64; 3]> = (0..200)
            .map(|k| {
                let x = k as f64 * 0.5;
                [x, (x * 0.3).sin() * 2.0, 0.0]
            })
            .collect();
        let along = |pts: &[[f64; 3]]| -> Vec<([f64; 3], f64)> {
            // Expected where they are, spread evenly along the line's 100 mm.
            let n = pts.len().max(2) - 1;
            pts.iter()
                .enumerate()
                .map(|(k, p)| (*p, 100.0 * k as f64 / n as f64))
                .collect()
        };
        let d: Vec<f64> = deviations(along(&pts).into_iter(), &line, &arc).collect();
        for (p, d) in pts.iter().zip(&d) {
            assert!((d - p[1].abs()).abs() < 1e-9, "{p:?}: {d}");
        }
        // Out and back: the cursor follows.
        let back: Vec<[f64; 3]> = (0..=100)
            .chain((0..=100).rev())
            .map(|i| [i as f64, 1.0, 0.0])
            .collect();
        assert!(deviations(along(&back).into_iter(), &line, &arc).all(|d| (d - 1.0).abs() < 1e-9));
        // A point far from where the cursor stands is still measured.
        let two = [[0.0, 0.0, 0.0], [90.0, 40.0, 0.0]];
        let far: Vec<f64> =
            deviations([(two[0], 0.0), (two[1], 0.0)].into_iter(), &line, &arc).collect();
        assert!((far[1] - 40.0).abs() < 1e-9, "{far:?}");
    }

    /// The bounded search against every segment of the window, brute force: on a helix,
    /// a hairpin, a zig-zag of short strokes and a star through one point, with points on,
    /// near and far from the polyline, and the expected arc off by up to 20 mm.
    #[test]
    fn the_bounded_search_finds_the_windows_nearest_segment() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::StdRng::seed_from_u64(7);
        let helix: Vec<[f64; 3]> = (0..400)
            .map(|i| {
                let t = i as f64 * 0.05;
                [30.0 * t.cos(), 30.0 * t.sin(), 2.0 * t]
            })
            .collect();
        let hairpin: Vec<[f64; 3]> = (0..300)
            .map(|i| {
                let t = i as f64 * 0.5;
                if t < 50.0 {
                    [t, 0.0, 0.0]
                } else {
                    [100.0 - t, 0.3, 0.0]
                }
            })
            .collect();
        let zigzag: Vec<[f64; 3]> = (0..200)
            .map(|i| [(i % 2) as f64 * 3.0, i as f64 * 0.2, 0.0])
            .collect();
        let star: Vec<[f64; 3]> = (0..60)
            .map(|i| match i % 2 {
                0 => [0.0, 0.0, 0.0],
                _ => {
                    let a = i as f64 * 0.9;
                    [20.0 * a.cos(), 20.0 * a.sin(), 0.0]
                }
            })
            .collect();
        for line in [helix, hairpin, zigzag, star] {
            let arc = polygonal_arc(&line);
            let m = line.len();
            for _ in 0..400 {
                let k = rng.random_range(0..m - 1);
                let f: f64 = rng.random_range(0.0..1.0);
                let scale = [0.0, 0.01, 1.0, 10.0][rng.random_range(0..4)];
                let on: [f64; 3] =
                    std::array::from_fn(|c| line[k][c] + f * (line[k + 1][c] - line[k][c]));
                let p: [f64; 3] =
                    std::array::from_fn(|c| on[c] + scale * rng.random_range(-1.0..1.0));
                let expected = arc[k] + rng.random_range(-20.0..20.0);
                let got = deviations([(p, expected)].into_iter(), &line, &arc)
                    .next()
                    .unwrap();
                // The window as the search defines it, brute force.
                let cursor = arc.partition_point(|a| *a <= expected).clamp(1, m - 1) - 1;
                let d0 = to_segment(p, line[cursor], line[cursor + 1]);
                let reach = DEVIATION_WINDOW_MM + 2.0 * d0;
                let (lo, hi) = (arc[cursor] - reach, arc[cursor + 1] + reach);
                let mut want = (0..m - 1)
                    .filter(|&j| {
                        j == cursor
                            || (j > cursor && arc[j] <= hi)
                            || (j < cursor && arc[j + 1] >= lo)
                    })
                    .map(|j| to_segment(p, line[j], line[j + 1]))
                    .fold(f64::INFINITY, f64::min);
                if want > 0.5 * DEVIATION_WINDOW_MM {
                    want = (0..m - 1)
                        .map(|j| to_segment(p, line[j], line[j + 1]))
                        .fold(want, f64::min);
                }
                assert!(
                    (got - want).abs() <= 1e-12 * (1.0 + want),
                    "{p:?} at {expected}: {got} against {want}"
                );
            }
        }
    }
}
