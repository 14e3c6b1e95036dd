//! From a plan to the 3-D view's segments, and the speed colour scale.

use egui::Color32;
use nalgebra::Vector3;

use super::settings::PathColour;
use crate::planner::{Plan, Region};
use crate::recorded::Comparison;
use crate::render::Segment;
use crate::robot::JointPath;

/// Most path segments drawn for one trajectory (samples are decimated to this).
pub const MAX_PATH_SEGMENTS: usize = 4000;
/// Largest distance of a skipped sample from its path segment, as a fraction of the part's
/// size (the diagonal of its via-points' box): 0.17 mm on the hood, a tenth of a pixel at
/// the default view and under a line's width at ten times that zoom.
pub const PATH_TOLERANCE: f64 = 1e-4;
/// Most samples one path segment spans.
pub const MAX_PATH_STRIDE: usize = 200;
/// Longest curvature arrow, mm (at the largest curvature of the part), on a part as large
/// as the hood; a smaller part's are shorter, [`ARROW_SHARE`] of its size.
pub const ARROW_MAX_MM: f64 = 120.0;
/// Length of a tool frame's axes, mm, on a part as large as the hood; a smaller part's
/// are [`FRAME_SHARE`] of its size.
pub const FRAME_AXIS_MM: f64 = 50.0;
/// The longest curvature arrow as a share of the part's size (its via-points' box's
/// diagonal): a 40 mm weld circle's arrows, at 120 mm, buried it.
pub const ARROW_SHARE: f64 = 0.06;
/// A tool frame's axes as a share of the part's size.
pub const FRAME_SHARE: f64 = 0.025;
/// The band under the path where it slows for a corner (a magenta, darkened: the path's
/// colours are viridis, the zones' band orange, violations red).
pub const CORNER_BAND_COLOUR: Color32 = Color32::from_rgb(150, 40, 130);
/// The band under the path where it passes farther from the program than it allows: the
/// violations' red, darkened.
pub const OFF_PROGRAM_BAND_COLOUR: Color32 = Color32::from_rgb(170, 20, 20);
/// Colours of a tool frame's x, y and z axes.
pub const AXIS_COLOURS: [Color32; 3] = [
    Color32::from_rgb(235, 60, 60),
    Color32::from_rgb(70, 210, 70),
    Color32::from_rgb(70, 120, 255),
];
/// Via-points out of tolerance, and samples over a joint limit.
pub const VIOLATION_COLOUR: Color32 = Color32::from_rgb(255, 40, 40);
/// The pinned baseline path: the legend's grey, darkened (it lies under the current path).
pub const BASELINE_COLOUR: Color32 = Color32::from_gray(120);
/// The band under the path in re-orientation zones: the legend's orange, darkened.
pub const ZONE_BAND_COLOUR: Color32 = Color32::from_rgb(175, 96, 0);
/// Grid spacing, mm.
pub const GRID_MM: f64 = 100.0;

/// What to draw besides the path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneOptions {
    pub arrows: bool,
    pub frames: bool,
    pub frame_every_s: f64,
    pub baseline: bool,
    pub tolerance_mm: f64,
    /// What colours the path; joint use needs a joint path, deviation a recorded log, and
    /// the path falls back to speed without them.
    pub colour: PathColour,
}

/// Colour of `t` in 0..1 on the viridis scale (purple, blue, green, yellow), so that red stays
/// free for tolerance violations and the scale reads in grey too.
pub fn speed_colour(t: f64) -> Color32 {
    const STOPS: [[f32; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0) as f32
    } else {
        0.0
    };
    let x = t * (STOPS.len() - 1) as f32;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f32;
    let c: [f32; 3] = std::array::from_fn(|k| STOPS[i][k] + f * (STOPS[i + 1][k] - STOPS[i][k]));
    Color32::from_rgb(c[0] as u8, c[1] as u8, c[2] as u8)
}

/// The speed range the colours span, m/s: 0 to the plan's largest speed.
pub fn speed_range(plan: &Plan) -> (f64, f64) {
    (0.0, plan.metrics().max_velocity_m_s.max(1e-9))
}

fn f3(p: [f64; 3]) -> [f32; 3] {
    [p[0] as f32, p[1] as f32, p[2] as f32]
}

/// `a + s b`.
fn add(a: [f64; 3], b: [f64; 3], s: f64) -> [f64; 3] {
    (Vector3::from(a) + Vector3::from(b) * s).into()
}

/// Top of the deviation colour scale, mm: the largest deviation (at least 0.01 mm).
pub fn deviation_range(c: &Comparison) -> f64 {
    c.recorded_max_deviation_mm.max(0.01)
}

/// Top of the joint-use colour scale: 100 % of the limit, or the largest use if higher.
pub fn joint_range(j: &JointPath) -> f64 {
    j.metrics.max_joint_speed_ratio.max(1.0)
}

/// Bounding box of the via-points, mm.
pub fn bounds(plan: &Plan) -> ([f32; 3], [f32; 3]) {
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for p in plan.via().iter().map(|v| v.pos_mm) {
        for c in 0..3 {
            lo[c] = lo[c].min(p[c] as f32);
            hi[c] = hi[c].max(p[c] as f32);
        }
    }
    (lo, hi)
}

/// The path as segments between kept samples: a segment grows while its colour stays the
/// same and its chord stays within [`PATH_TOLERANCE`] of the part's size of the samples it
/// skips (tested at its middle and last skipped sample, the farthest on a smooth arc), and
/// spans at most [`MAX_PATH_STRIDE`] samples; should that give more than
/// [`MAX_PATH_SEGMENTS`] (a part of hundreds of thousands of samples), each segment spans at
/// least `n / MAX_PATH_SEGMENTS`, whatever its colour. A straight or
/// gently curved cruise is drawn with a few segments, a corner or a speed ramp with many:
/// lavapipe pays for every segment, and thousands were a large share of a frame's drawing.
fn path_segments(
    out: &mut Vec<Segment>,
    plan: &Plan,
    width: f32,
    colour: impl Fn(usize) -> Color32,
) {
    let s = plan.samples();
    let kept = path_samples(plan, &colour);
    for w in kept.windows(2) {
        let (a, b) = (w[0], w[1]);
        out.push(Segment::new(
            f3(s[a].pos_mm),
            f3(s[b].pos_mm),
            width,
            colour(a),
        ));
    }
}

/// The samples [`path_segments`] joins, first and last included.
fn path_samples(plan: &Plan, colour: &impl Fn(usize) -> Color32) -> Vec<usize> {
    let s = plan.samples();
    let n = s.len();
    let (lo, hi) = bounds(plan);
    let size: f64 = (0..3)
        .map(|c| f64::from(hi[c] - lo[c]).powi(2))
        .sum::<f64>()
        .sqrt();
    let tol2 = (PATH_TOLERANCE * size).powi(2);
    let within = |a: usize, b: usize| {
        let (pa, pb) = (Vector3::from(s[a].pos_mm), Vector3::from(s[b].pos_mm));
        let chord = pb - pa;
        let len2 = chord.norm_squared();
        [(a + b) / 2, b - 1].iter().all(|&k| {
            let d = Vector3::from(s[k].pos_mm) - pa;
            let off2 = if len2 > 0.0 {
                (d - chord * (d.dot(&chord) / len2).clamp(0.0, 1.0)).norm_squared()
            } else {
                d.norm_squared()
            };
            off2 <= tol2
        })
    };
    let mut kept = Vec::new();
    for min_stride in [1, n.div_ceil(MAX_PATH_SEGMENTS).max(1)] {
        kept.clear();
        kept.push(0);
        let mut a = 0;
        while a + 1 < n {
            let c = colour(a);
            // An invisible stretch (the zones' band outside its zones) needs no shape.
            let shaped = |b: usize| c.a() == 0 || within(a, b);
            let mut b = (a + min_stride).min(n - 1);
            while b + 1 < n && b + 1 - a <= MAX_PATH_STRIDE && colour(b) == c && shaped(b + 1) {
                b += 1;
            }
            kept.push(b);
            a = b;
        }
        if kept.len() <= MAX_PATH_SEGMENTS + 1 {
            break;
        }
    }
    kept
}

/// The path, coloured as `colour` asks where it can be ([`SceneOptions::colour`]).
fn path_colours(
    out: &mut Vec<Segment>,
    plan: &Plan,
    joints: Option<&JointPath>,
    recorded: Option<&Comparison>,
    colour: PathColour,
) {
    match (colour, joints, recorded) {
        (PathColour::JointUse, Some(j), _) => {
            let top = joint_range(j);
            path_segments(out, plan, 3.0, |k| {
                if j.violation[k] {
                    VIOLATION_COLOUR
                } else {
                    speed_colour(j.speed_ratio[k] / top)
                }
            });
        }
        (PathColour::Deviation, _, Some(c)) => {
            let top = deviation_range(c);
            path_segments(out, plan, 3.0, |k| match c.sample_deviation_mm.get(k) {
                Some(Some(d)) => speed_colour(d / top),
                // Not recorded there.
                _ => Color32::from_gray(110),
            });
        }
        _ => {
            let (v0, v1) = speed_range(plan);
            path_segments(out, plan, 3.0, |k| {
                speed_colour((plan.samples()[k].speed_m_s - v0) / (v1 - v0))
            });
        }
    }
}

/// Tool frame axes at sample `k`: x red, y green, z blue.
fn frame(out: &mut Vec<Segment>, plan: &Plan, k: usize, axis_mm: f64) {
    let s = &plan.samples()[k];
    let r = crate::frames::euler::matrix_from_quat(s.quat);
    for (axis, colour) in AXIS_COLOURS.iter().enumerate() {
        let dir = [r[0][axis], r[1][axis], r[2][axis]];
        out.push(Segment::new(
            f3(s.pos_mm),
            f3(add(s.pos_mm, dir, axis_mm)),
            2.0,
            *colour,
        ));
    }
}

/// Every segment of the view, back to front.
pub fn build(
    plan: &Plan,
    baseline: Option<&Plan>,
    joints: Option<&JointPath>,
    recorded: Option<&Comparison>,
    opts: &SceneOptions,
) -> Vec<Segment> {
    let mut out = Vec::with_capacity(MAX_PATH_SEGMENTS * 2 + 1000);
    grid(&mut out, plan);
    if opts.baseline
        && let Some(b) = baseline
    {
        // Opaque, as the zones' band: see there.
        path_segments(&mut out, b, 2.0, |_| BASELINE_COLOUR);
    }
    // Re-orientation zones: a wide band under the path, opaque: translucent segments
    // add up where they overlap at their joints, so a translucent band's shade would
    // follow how the path is cut into segments (with one segment every few samples it
    // added up to yellow).
    let corners: Vec<(f64, f64)> = plan
        .corner_slowdowns()
        .map(|d| (d.from_s, d.to_s))
        .collect();
    let off = plan.off_program();
    path_segments(&mut out, plan, 12.0, |k| {
        let s = &plan.samples()[k];
        let i = off.partition_point(|o| o.first <= k);
        if i > 0 && off[i - 1].last >= k {
            OFF_PROGRAM_BAND_COLOUR
        } else if s.region == Region::Reorient {
            ZONE_BAND_COLOUR
        } else if corners.iter().any(|(a, b)| s.t_s >= *a && s.t_s <= *b) {
            CORNER_BAND_COLOUR
        } else {
            Color32::TRANSPARENT
        }
    });
    out.retain(|s| s.color[3] > 0.0);
    path_colours(&mut out, plan, joints, recorded, opts.colour);
    let size = part_size(plan);
    if opts.arrows {
        curvature_arrows(&mut out, plan, ARROW_MAX_MM.min(ARROW_SHARE * size));
    }
    if opts.frames && plan.samples().len() > 1 {
        let every = ((opts.frame_every_s / plan.params().ts_s).round() as usize).max(1);
        let axis = FRAME_AXIS_MM.min(FRAME_SHARE * size);
        for k in (0..plan.samples().len()).step_by(every) {
            frame(&mut out, plan, k, axis);
        }
    }
    via_points(&mut out, plan, opts.tolerance_mm);
    out
}

/// The ground grid, [`GRID_MM`] apart, 40 mm below the part.
fn grid(out: &mut Vec<Segment>, plan: &Plan) {
    let (lo, hi) = bounds(plan);
    let z = lo[2] as f64 - 40.0;
    let gx0 = ((lo[0] as f64 - GRID_MM) / GRID_MM).floor() * GRID_MM;
    let gx1 = ((hi[0] as f64 + GRID_MM) / GRID_MM).ceil() * GRID_MM;
    let gy0 = ((lo[1] as f64 - GRID_MM) / GRID_MM).floor() * GRID_MM;
    let gy1 = ((hi[1] as f64 + GRID_MM) / GRID_MM).ceil() * GRID_MM;
    let colour = Color32::from_rgba_unmultiplied(150, 150, 160, 70);
    let mut x = gx0;
    while x <= gx1 + 1e-6 {
        out.push(Segment::new(f3([x, gy0, z]), f3([x, gy1, z]), 1.0, colour));
        x += GRID_MM;
    }
    let mut y = gy0;
    while y <= gy1 + 1e-6 {
        out.push(Segment::new(f3([gx0, y, z]), f3([gx1, y, z]), 1.0, colour));
        y += GRID_MM;
    }
}

/// The part's size: its via-points' box's diagonal, mm.
fn part_size(plan: &Plan) -> f64 {
    let (lo, hi) = bounds(plan);
    (0..3)
        .map(|c| f64::from(hi[c] - lo[c]).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Figure 3.9: an arrow at each via-point along its curvature direction, as long as its
/// curvature (the longest `longest_mm`).
fn curvature_arrows(out: &mut Vec<Segment>, plan: &Plan, longest_mm: f64) {
    let kmax = plan
        .via()
        .iter()
        .map(|v| v.curvature_per_mm)
        .fold(0.0, f64::max);
    if kmax > 0.0 {
        let colour = Color32::from_rgb(190, 120, 255);
        for v in plan.via() {
            let len = longest_mm * v.curvature_per_mm / kmax;
            // Shorter than a sixtieth of the longest: a dot, not an arrow.
            if len < longest_mm / 60.0 {
                continue;
            }
            let tip = add(v.pos_mm, v.curvature_dir, len);
            out.push(Segment::new(f3(v.pos_mm), f3(tip), 2.0, colour));
            out.push(Segment::new(f3(tip), f3(tip), 6.0, colour));
        }
    }
}

/// The via-points as dots: white, orange in re-orientation zones, red and large when
/// farther than `tolerance_mm` from the path.
fn via_points(out: &mut Vec<Segment>, plan: &Plan, tolerance_mm: f64) {
    for v in plan.via() {
        let (colour, width) = if v.error_mm > tolerance_mm {
            (VIOLATION_COLOUR, 11.0)
        } else if v.region == Region::Reorient {
            (Color32::from_rgb(255, 150, 20), 6.0)
        } else {
            (Color32::from_rgb(235, 235, 235), 6.0)
        };
        out.push(Segment::new(f3(v.pos_mm), f3(v.pos_mm), width, colour));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colour_scale_runs_blue_to_red() {
        let lo = speed_colour(0.0);
        let hi = speed_colour(1.0);
        assert!(lo.b() > lo.g() && hi.g() > hi.b() && hi.r() > 200);
        assert_eq!(speed_colour(f64::NAN), lo);
    }

    #[test]
    fn scene_has_path_points_and_marks_violations() {
        let hood = crate::io::hood::hood().unwrap();
        let plan = crate::planner::plan(&hood.via, &crate::planner::Params::default()).unwrap();
        let opts = SceneOptions {
            arrows: true,
            frames: true,
            frame_every_s: 1.0,
            baseline: false,
            tolerance_mm: 5.0,
            colour: PathColour::Speed,
        };
        let s = build(&plan, None, None, None, &opts);
        assert!(s.len() > plan.via().len() + 100);
        // A via-point is a dot (a segment from a point to itself) at its position.
        let red = Segment::new([0.0; 3], [0.0; 3], 0.0, VIOLATION_COLOUR).color;
        let red_dots = |segments: &[Segment]| -> Vec<[f32; 3]> {
            let dots = segments.iter().filter(|s| s.a == s.b && s.color == red);
            dots.map(|s| s.a).collect()
        };
        assert!(red_dots(&s).is_empty());
        let tight = SceneOptions {
            tolerance_mm: 1e-9,
            ..opts
        };
        // Every via-point off the path by more than 1e-9 mm is marked, and only those.
        let off: Vec<[f32; 3]> = plan
            .via()
            .iter()
            .filter(|v| v.error_mm > 1e-9)
            .map(|v| f3(v.pos_mm))
            .collect();
        assert!(!off.is_empty());
        assert_eq!(red_dots(&build(&plan, None, None, None, &tight)), off);
    }

    /// The drawn path against the samples: every sample within the tolerance of its
    /// segment (twice it, as only two skipped samples a segment are tested), each segment
    /// of one colour and at most [`MAX_PATH_STRIDE`] long, from the first sample to the last.
    fn check_decimation(plan: &Plan, colour: impl Fn(usize) -> Color32) -> usize {
        let samples = plan.samples();
        let kept = path_samples(plan, &colour);
        let (lo, hi) = bounds(plan);
        let size = (0..3)
            .map(|c| f64::from(hi[c] - lo[c]).powi(2))
            .sum::<f64>()
            .sqrt();
        let tol = PATH_TOLERANCE * size;
        assert_eq!((kept[0], kept[kept.len() - 1]), (0, samples.len() - 1));
        for w in kept.windows(2) {
            let (a, b) = (w[0], w[1]);
            assert!(a < b && b - a <= MAX_PATH_STRIDE, "{a}..{b}");
            let pa = Vector3::from(samples[a].pos_mm);
            let chord = Vector3::from(samples[b].pos_mm) - pa;
            for (k, sample) in samples.iter().enumerate().take(b).skip(a) {
                let d = Vector3::from(sample.pos_mm) - pa;
                let t = (d.dot(&chord) / chord.norm_squared().max(1e-300)).clamp(0.0, 1.0);
                let off = (d - chord * t).norm();
                assert!(
                    off <= 2.0 * tol,
                    "sample {k}: {off} mm off segment {a}..{b}"
                );
                assert_eq!(
                    colour(k),
                    colour(a),
                    "sample {k} in a segment of another colour"
                );
            }
        }
        let mut out = Vec::new();
        path_segments(&mut out, plan, 3.0, &colour);
        assert_eq!(out.len(), kept.len() - 1);
        out.len()
    }

    #[test]
    fn the_path_keeps_its_shape_and_colours_with_far_fewer_segments() {
        let hood = crate::io::hood::hood().unwrap();
        for params in [
            crate::planner::Params::default(),
            crate::planner::Params {
                acc_pos: 0.4,
                acc_or: 0.6,
                reorient_freq_hz: vec![20.0],
                ..Default::default()
            },
        ] {
            let plan = crate::planner::plan(&hood.via, &params).unwrap();
            let (v0, v1) = speed_range(&plan);
            let speed = |k: usize| speed_colour((plan.samples()[k].speed_m_s - v0) / (v1 - v0));
            let segments = check_decimation(&plan, speed);
            let samples = plan.samples().len();
            assert!(
                segments * 5 < samples,
                "{segments} segments for {samples} samples"
            );
            // One colour throughout: only the shape splits the path.
            let flat = check_decimation(&plan, |_| Color32::WHITE);
            assert!(flat <= segments, "{flat} > {segments}");
        }
    }
}
