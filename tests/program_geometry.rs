//! What the program means (docs/speed-and-corners.md): seeded
//! program families of lines and arcs, measured against the program's own geometry at every
//! sample, with that geometry computed here, independently of the planner's: rasters with
//! `fine` and `zN` corners, arcs of 2-500 mm radius, mixed lines and arcs, lifts of 5-15 mm
//! between seams, out-and-back seams, stars of short strokes, at 5-1000 mm/s.

mod common;

use common::programs::{Tally, check};
use nalgebra::Vector3;
use pathtune::planner::{Move, Params, Plan, Region, ViaPoint, ViaPoints, plan};
use rand::{RngExt, SeedableRng, rngs::StdRng};

/// One segment of a program as the test sees it: a line, or an arc through three points.
#[derive(Clone, Copy, Debug)]
enum Seg {
    Line([f64; 3], [f64; 3]),
    /// Start, through point, end of the whole arc.
    Arc([f64; 3], [f64; 3], [f64; 3]),
}

/// A program: its points, moves, blends, and its segments.
struct Program {
    pos: Vec<[f64; 3]>,
    moves: Vec<Move>,
    blends: Vec<Option<f64>>,
    segs: Vec<Seg>,
}

impl Program {
    fn start(p: [f64; 3]) -> Self {
        Program {
            pos: vec![p],
            moves: vec![Move::Smooth],
            blends: vec![None],
            segs: Vec::new(),
        }
    }

    fn last(&self) -> [f64; 3] {
        *self.pos.last().unwrap()
    }

    fn line(&mut self, to: [f64; 3], blend: Option<f64>) {
        self.segs.push(Seg::Line(self.last(), to));
        self.pos.push(to);
        self.moves.push(Move::Line);
        self.blends.push(blend);
    }

    fn arc(&mut self, via: [f64; 3], to: [f64; 3], blend: Option<f64>) {
        self.segs.push(Seg::Arc(self.last(), via, to));
        self.pos.extend([via, to]);
        self.moves.extend([Move::Circular, Move::Circular]);
        self.blends.extend([None, blend]);
    }

    fn via(&self) -> ViaPoints {
        let points = self
            .pos
            .iter()
            .map(|p| ViaPoint {
                pos_mm: *p,
                quat: [0.0, 1.0, 0.0, 0.0],
                region: Region::Tech,
            })
            .collect();
        ViaPoints::new(points)
            .and_then(|v| v.with_moves(self.moves.clone()))
            .and_then(|v| v.with_blends(self.blends.clone()))
            .expect("the program is valid")
    }
}

fn v(p: [f64; 3]) -> Vector3<f64> {
    Vector3::from(p)
}

fn to_line(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let (p, a, b) = (v(p), v(a), v(b));
    let t = ((p - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
    (a + (b - a) * t - p).norm()
}

/// Distance from `p` to the arc from `a` through `m` to `c`: the circle's centre from the
/// perpendicular bisectors, the angle of p's projection against the arc's sweep.
fn to_arc(p: [f64; 3], a: [f64; 3], m: [f64; 3], c: [f64; 3]) -> f64 {
    let (pa, pm, pc, pp) = (v(a), v(m), v(c), v(p));
    let n = (pm - pa).cross(&(pc - pa)).normalize();
    // Solve for the centre o in the plane: |o - a| = |o - m| = |o - c|.
    let (u, w) = (pm - pa, pc - pa);
    let (uu, ww, uw) = (u.dot(&u), w.dot(&w), u.dot(&w));
    let det = uu * ww - uw * uw;
    let s = 0.5 * ww * (uu - uw) / det;
    let t = 0.5 * uu * (ww - uw) / det;
    let o = pa + u * s + w * t;
    let r = (pa - o).norm();
    let e1 = (pa - o) / r;
    let e2 = n.cross(&e1);
    let ang = |q: Vector3<f64>| {
        let d = q - o;
        let phi = d.dot(&e2).atan2(d.dot(&e1));
        if phi < 0.0 {
            phi + std::f64::consts::TAU
        } else {
            phi
        }
    };
    let sweep = ang(pc);
    let q = pp - n * (pp - o).dot(&n);
    let in_plane = (pp - q).norm();
    if ang(q) <= sweep {
        ((q - o).norm() - r).hypot(in_plane)
    } else {
        (pp - pa).norm().min((pp - pc).norm())
    }
}

/// The largest excess of any sample over what the program allows there, mm (<= 0: all
/// within): the tolerance, or within 20 blends of a via-point with a larger blend, that
/// blend (the rounding reaches 16 shifts along the path).
fn worst_excess(p: &Plan, prog: &Program, tol: f64) -> (f64, usize) {
    let mut worst = (f64::NEG_INFINITY, 0);
    for (k, s) in p.samples().iter().enumerate() {
        let d = prog
            .segs
            .iter()
            .map(|g| match *g {
                Seg::Line(a, b) => to_line(s.pos_mm, a, b),
                Seg::Arc(a, m, c) => to_arc(s.pos_mm, a, m, c),
            })
            .fold(f64::INFINITY, f64::min);
        let mut allow = tol;
        for (q, b) in prog.pos.iter().zip(&prog.blends) {
            if let Some(b) = b
                && (v(*q) - v(s.pos_mm)).norm() < 20.0 * b
            {
                allow = allow.max(*b);
            }
        }
        if d - allow > worst.0 {
            worst = (d - allow, k);
        }
    }
    worst
}

/// A blend at most `most`: fine, a RAPID zone (z0 = 0.3 mm and up), or none (the
/// planner's rounding).
fn blend(rng: &mut StdRng, most: f64) -> Option<f64> {
    match rng.random_range(0..4) {
        0 => Some(0.0),
        1 => Some(0.3_f64.min(most)),
        2 => Some(rng.random_range(0.0..most)),
        _ => None,
    }
}

/// A raster of `lines` lines, step-overs between them, some lifted.
fn raster(rng: &mut StdRng, tol: f64) -> Program {
    let length = rng.random_range(20.0..500.0);
    let step = rng.random_range(0.5..50.0);
    let lift = rng.random_bool(0.3).then(|| rng.random_range(5.0..15.0));
    let mut prog = Program::start([0.0, 0.0, 0.0]);
    for i in 0..rng.random_range(2..8) {
        let y = i as f64 * step;
        let x = if i % 2 == 0 { length } else { 0.0 };
        prog.line([x, y, 0.0], blend(rng, tol));
        if let Some(h) = lift {
            prog.line([x, y, h], blend(rng, tol));
            prog.line([x, y + step, h], blend(rng, tol));
            prog.line([x, y + step, 0.0], blend(rng, tol));
        } else {
            prog.line([x, y + step, 0.0], blend(rng, tol));
        }
    }
    prog
}

/// Lines and arcs of 2-500 mm radius in turn, each arc a quarter to three quarters of a
/// turn, tangent to the line before it or not.
fn mixed(rng: &mut StdRng, tol: f64, arcs_only: bool) -> Program {
    let mut prog = Program::start([0.0, 0.0, 0.0]);
    let mut heading = 0.0_f64;
    for _ in 0..rng.random_range(2..6) {
        if !arcs_only || prog.pos.len() == 1 {
            let l = rng.random_range(5.0..300.0);
            let p = prog.last();
            prog.line(
                [p[0] + l * heading.cos(), p[1] + l * heading.sin(), p[2]],
                blend(rng, tol),
            );
        }
        let r = rng.random_range(2.0..500.0);
        let sweep = rng.random_range(0.5..1.5) * std::f64::consts::PI;
        let side = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        let p = prog.last();
        let o = [
            p[0] - side * r * heading.sin(),
            p[1] + side * r * heading.cos(),
        ];
        let at = |phi: f64| {
            let a = heading - side * std::f64::consts::FRAC_PI_2 + side * phi;
            [o[0] + r * a.cos(), o[1] + r * a.sin(), p[2]]
        };
        prog.arc(at(0.5 * sweep), at(sweep), blend(rng, tol));
        heading += side * sweep + rng.random_range(-0.5..0.5);
    }
    prog
}

/// An out-and-back seam: along a line and back over it, a few times.
fn out_and_back(rng: &mut StdRng) -> Program {
    let l = rng.random_range(10.0..300.0);
    let mut prog = Program::start([0.0, 0.0, 0.0]);
    for i in 0..rng.random_range(1..4) {
        prog.line([l, 0.0, 0.0], Some(0.0));
        prog.line([0.0, 0.001 * i as f64, 0.0], Some(0.0));
    }
    prog
}

/// Short strokes out from one point and back, each to its own tip 5-25 mm away (a KUKA
/// job that only turns the tool, a dab pattern): the path revisits the centre between
/// every pair of tips.
fn star(rng: &mut StdRng) -> Program {
    let mut prog = Program::start([0.0, 0.0, 100.0]);
    prog.line([0.0, 0.0, 0.0], Some(0.0));
    for _ in 0..rng.random_range(3..7) {
        let (l, a, e): (f64, f64, f64) = (
            rng.random_range(5.0..25.0),
            rng.random_range(0.0..std::f64::consts::TAU),
            rng.random_range(0.3..1.4),
        );
        prog.line(
            [l * e.cos() * a.cos(), l * e.cos() * a.sin(), l * e.sin()],
            Some(0.0),
        );
        prog.line([0.0, 0.0, 0.0], Some(0.0));
    }
    prog.line([0.0, 0.0, 100.0], Some(0.0));
    prog
}

#[test]
fn seeded_programs_of_lines_and_arcs_stay_on_them_within_the_tolerance() {
    let (seed, cases) = common::seed_and_cases(120);
    let mut rng = StdRng::seed_from_u64(seed);
    let mut tally = Tally::default();
    let mut worst_share = 0.0_f64;
    for case in 0..cases {
        let tol = [0.2, 0.5, 1.0, 2.0][case % 4];
        let prog = match case % 5 {
            0 | 1 => raster(&mut rng, tol),
            2 => mixed(&mut rng, tol, false),
            3 => mixed(&mut rng, tol, true),
            _ => out_and_back(&mut rng),
        };
        let speed = [5.0, 30.0, 100.0, 300.0, 1000.0][rng.random_range(0..5)];
        let params = Params {
            speed_mm_s: Some(speed),
            tolerance_mm: tol,
            ..Params::default()
        };
        let ctx = format!("case {case} (seed {seed}) at {speed} mm/s, tolerance {tol} mm");
        let p = plan(&prog.via(), &params).unwrap_or_else(|e| panic!("{ctx}: {e}"));
        let (excess, at) = worst_excess(&p, &prog, tol);
        assert!(
            excess <= 1e-6,
            "{ctx}: sample {at} at {:?} is {excess:.4} mm beyond what the program allows \
             (the planner measured {:.4} mm there); the program: {:?}, blends {:?}",
            p.samples()[at].pos_mm,
            p.program_deviation_mm()[at],
            prog.pos,
            prog.blends
        );
        assert_eq!(p.metrics().samples_off_program, 0, "{ctx}");
        worst_share = worst_share.max(p.metrics().max_program_deviation_mm / tol);
        // The blends at most the tolerance here: every via-point within it too, the speed
        // held away from what is reported, no sample over the tool's acceleration.
        check(&p, &params, &ctx, &mut tally);
    }
    eprintln!(
        "{cases} programs: worst deviation {:.2} of the tolerance, {} corners, worst speed \
         error {:.3} %, acceleration {:.4} of the limit",
        worst_share,
        tally.corners,
        100.0 * tally.worst_speed_error,
        tally.worst_accel_share
    );
}

/// Stars of short strokes from one point: the path revisits the centre between every pair
/// of tips, and each sample is measured against its own stroke, each via-point found on
/// its own pass (both searches once followed the nearest pass, which carried them a
/// stroke ahead: 7 mm of via-point error and 15 mm off the program reported on a path
/// that reached every tip within 0.02 mm).
#[test]
fn stars_of_short_strokes_are_measured_on_their_own_strokes() {
    let (seed, cases) = common::seed_and_cases(40);
    let mut rng = StdRng::seed_from_u64(seed ^ 0x57a2);
    let mut tally = Tally::default();
    for case in 0..cases {
        let tol = [0.5, 1.0, 2.0][case % 3];
        let prog = star(&mut rng);
        let speed = [5.0, 30.0, 100.0, 300.0, 1000.0][case % 5];
        let params = Params {
            speed_mm_s: Some(speed),
            tolerance_mm: tol,
            ..Params::default()
        };
        let ctx = format!("star {case} (seed {seed}) at {speed} mm/s, tolerance {tol} mm");
        let p = plan(&prog.via(), &params).unwrap_or_else(|e| panic!("{ctx}: {e}"));
        let (excess, at) = worst_excess(&p, &prog, tol);
        assert!(excess <= 1e-6, "{ctx}: sample {at} {excess:.4} mm beyond");
        assert_eq!(
            p.metrics().samples_off_program,
            0,
            "{ctx}: {:?}",
            p.off_program()
        );
        check(&p, &params, &ctx, &mut tally);
    }
}

#[test]
fn a_reversal_is_a_stop_and_a_corner() {
    for (name, moves) in [("spline", Move::Smooth), ("lines", Move::Line)] {
        let pos = [[0.0, 0.0, 0.0], [100.0, 0.0, 0.0], [0.0, 0.0, 0.0]];
        let points = pos
            .iter()
            .map(|p| ViaPoint {
                pos_mm: *p,
                quat: [1.0, 0.0, 0.0, 0.0],
                region: Region::Tech,
            })
            .collect();
        let via = ViaPoints::new(points)
            .and_then(|v| v.with_moves(vec![moves; 3]))
            .unwrap();
        let params = Params {
            speed_mm_s: Some(100.0),
            ..Params::default()
        };
        let p = plan(&via, &params).unwrap();
        let m = p.metrics();
        assert!(
            m.max_acceleration_m_s2 <= params.max_tool_accel_m_s2 * (1.0 + 1e-6),
            "{name}: {} m/s^2",
            m.max_acceleration_m_s2
        );
        let turn = p
            .samples()
            .iter()
            .min_by(|a, b| {
                let d = |s: &pathtune::planner::Sample| (s.pos_mm[0] - 100.0).abs();
                d(a).total_cmp(&d(b))
            })
            .unwrap();
        assert!(
            turn.speed_m_s < 0.005,
            "{name}: {} m/s at the turn",
            turn.speed_m_s
        );
        assert!(m.corner_slowdown_count >= 1, "{name}: no corner reported");
        assert!(
            p.via()[1].error_mm < 0.01,
            "{name}: {} mm short",
            p.via()[1].error_mm
        );
    }
}

#[test]
fn a_fine_corner_is_passed_through_and_a_zone_rounds_it_within_the_zone() {
    let corner = |b: Option<f64>, fine: f64| {
        let mut prog = Program::start([0.0, 0.0, 0.0]);
        prog.line([200.0, 0.0, 0.0], b);
        prog.line([200.0, 200.0, 0.0], None);
        let params = Params {
            speed_mm_s: Some(300.0),
            tolerance_mm: 1.0,
            blend_fine_mm: fine,
            ..Params::default()
        };
        let p = plan(&prog.via(), &params).unwrap();
        // A zone the program gives is what the corner may be missed by: not counted out
        // of tolerance within it.
        assert_eq!(
            p.metrics().via_points_out_of_tolerance,
            0,
            "{b:?}, --blend-fine {fine}"
        );
        assert_eq!(
            p.metrics().samples_off_program,
            0,
            "{b:?}, --blend-fine {fine}"
        );
        (p.via()[1].error_mm, p.metrics().total_time_s)
    };
    let (fine_error, fine_time) = corner(Some(0.0), 0.0);
    let (default_error, default_time) = corner(None, 0.0);
    let (zone_error, zone_time) = corner(Some(10.0), 0.0);
    let (tuned_error, tuned_time) = corner(Some(0.0), 3.0);
    assert!(fine_error < 0.01, "fine: {fine_error} mm");
    assert!(default_error <= 0.5 + 1e-9 && default_time < fine_time);
    assert!(zone_error > 1.0 && zone_error <= 10.0 && zone_time < default_time);
    assert!(tuned_error <= 3.0 + 1e-9 && tuned_time < fine_time);
}

#[test]
fn the_deviation_shows_what_the_via_point_error_hides() {
    // A sparse raster as a spline overshoots its lines between the points; the same
    // raster as lines does not. The planner's own figure finds the spline's
    // overshoot only against the lines it was meant to follow, so it is measured here
    // against them too.
    let mut rng = StdRng::seed_from_u64(7);
    let mut prog = raster(&mut rng, 1.0);
    prog.blends.iter_mut().for_each(|b| *b = Some(0.0));
    let params = Params {
        speed_mm_s: Some(200.0),
        tolerance_mm: 1.0,
        ..Params::default()
    };
    let lines = plan(&prog.via(), &params).unwrap();
    let smooth_via = prog.via().with_moves(Vec::new()).unwrap();
    let smooth = plan(&smooth_via, &params).unwrap();
    assert!(worst_excess(&lines, &prog, 1.0).0 <= 0.0);
    assert!(smooth.metrics().max_path_error_mm <= 1.0);
    assert!(
        worst_excess(&smooth, &prog, 1.0).0 > 0.0,
        "the spline through a sparse raster was expected to leave its lines"
    );
}
