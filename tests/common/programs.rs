//! Seeded parts shaped like the robot programs and CAM toolpaths of public repositories,
//! not like the hood: sparse sanding rasters (strokes 30-150 mm between points), weld
//! hatches with 90 and 180 degree turns, weld circles of 5-50 mm radius given by torch
//! normals, dense scans (0.3 mm apart, a few micrometres of scanner noise), and glue beads
//! whose spacing jumps from 1 mm on their arcs to 100 mm on their straights. Each is
//! written as via-point CSV and read back through the loader, as a user's file would be.

use pathtune::io::points_csv::{self, LoadedPoints, ToolTip};
use pathtune::planner::{DepartureKind, Params, Plan, Region};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// The families, for the messages.
pub const FAMILIES: [&str; 5] = ["raster", "hatch", "circle", "scan", "bead"];

/// A part of family `family` (0..5) from `seed`, its length fitted to `speed_mm_s` so that
/// it lasts about `seconds` (a slow weld gets a short seam, a fast stroke a long one).
pub fn program(family: usize, seed: u64, speed_mm_s: f64, seconds: f64) -> LoadedPoints {
    let mut rng = StdRng::seed_from_u64(seed);
    let length = (speed_mm_s * seconds).clamp(20.0, 4000.0);
    let (header, rows) = match family {
        0 => raster(&mut rng, length),
        1 => hatch(&mut rng, length),
        2 => circle(&mut rng),
        3 => scan(&mut rng, length),
        _ => bead(&mut rng, length),
    };
    let mut text = String::from(header);
    text.push('\n');
    for r in rows {
        let cells: Vec<String> = r.iter().map(|v| format!("{v:.6}")).collect();
        text += &cells.join(",");
        text.push('\n');
    }
    let name = format!("{}-{seed}.csv", FAMILIES[family.min(4)]);
    points_csv::parse(&name, text.as_bytes(), ToolTip::default())
        .unwrap_or_else(|e| panic!("{name}: {e}\n{text}"))
}

const QUATS: &str = "x,y,z,qw,qx,qy,qz";
const NORMALS: &str = "x,y,z,nx,ny,nz";

/// The tool pointing down (z = -base z), its x axis at `yaw`: Rz(yaw) Rx(pi).
fn down(yaw: f64) -> [f64; 4] {
    let (c, s) = ((yaw / 2.0).cos(), (yaw / 2.0).sin());
    [0.0, c, s, 0.0]
}

fn row(p: [f64; 3], q: [f64; 4]) -> Vec<f64> {
    vec![p[0], p[1], p[2], q[0], q[1], q[2], q[3]]
}

/// A boustrophedon raster on a gently tilted plane: strokes of points 30-150 mm apart,
/// 20-100 mm between strokes, the pad held down.
fn raster(rng: &mut StdRng, length: f64) -> (&'static str, Vec<Vec<f64>>) {
    let spacing = rng.random_range(30.0..150.0);
    let gap = rng.random_range(20.0..100.0);
    let per_stroke = rng.random_range(2..8);
    let stroke = spacing * (per_stroke - 1) as f64;
    let strokes = ((length / (stroke + gap)).round() as usize).clamp(2, 30);
    let tilt = rng.random_range(-0.2..0.2);
    let mut out = Vec::new();
    for k in 0..strokes {
        for i in 0..per_stroke {
            let i = if k % 2 == 0 { i } else { per_stroke - 1 - i };
            let (x, y) = (i as f64 * spacing, k as f64 * gap);
            out.push(row([x, y, tilt * y], down(0.0)));
        }
    }
    (QUATS, out)
}

/// A hatch: passes 10-110 mm long, each turn either a step-over of 0.5-6 mm between two
/// 90 degree corners (a 180 degree turn) or a zig-zag turning 90-170 degrees at a point.
fn hatch(rng: &mut StdRng, length: f64) -> (&'static str, Vec<Vec<f64>>) {
    let pass = rng.random_range(10.0..110.0);
    let zigzag = rng.random_range(0.0..1.0) < 0.4;
    let mut out = Vec::new();
    let (mut x, mut y) = (0.0, 0.0);
    out.push(row([x, y, 0.0], down(0.0)));
    let mut dir = 1.0;
    while out.len() < 3 || (out.len() as f64) * pass < length {
        if zigzag {
            let turn = rng.random_range(90.0_f64..170.0).to_radians();
            let step = pass * (0.5 * (std::f64::consts::PI - turn)).tan();
            x += dir * pass;
            y += step.abs().max(0.5);
            out.push(row([x, y, 0.0], down(0.0)));
        } else {
            x += dir * pass;
            out.push(row([x, y, 0.0], down(0.0)));
            y += rng.random_range(0.5..6.0);
            out.push(row([x, y, 0.0], down(0.0)));
        }
        dir = -dir;
        if out.len() > 400 {
            break;
        }
    }
    (QUATS, out)
}

/// A weld circle of radius 5-50 mm given by torch normals tilted 0-30 degrees, sampled
/// every 3-12 degrees, once round and a little more (the torch overlaps its start).
fn circle(rng: &mut StdRng) -> (&'static str, Vec<Vec<f64>>) {
    let r = rng.random_range(5.0..50.0);
    let step = rng.random_range(3.0_f64..12.0).to_radians();
    let tilt = rng.random_range(0.0_f64..30.0).to_radians();
    let turn = 2.0 * std::f64::consts::PI * rng.random_range(1.0..1.2);
    let n = (turn / step).ceil() as usize;
    let out = (0..=n)
        .map(|i| {
            let a = i as f64 * step;
            let (c, s) = (a.cos(), a.sin());
            // Outward normal tipped towards the circle's centre by the torch's tilt.
            let n = [-c * tilt.sin(), -s * tilt.sin(), tilt.cos()];
            vec![r * c, r * s, 0.0, n[0], n[1], n[2]]
        })
        .collect();
    (NORMALS, out)
}

/// A dense scan: points 0.3 mm apart along a smooth meander (bends of 15-80 mm radius),
/// with a few micrometres of noise across the seam.
fn scan(rng: &mut StdRng, length: f64) -> (&'static str, Vec<Vec<f64>>) {
    let h = 0.3;
    let n = ((length.min(600.0) / h) as usize).max(10);
    let radius = rng.random_range(15.0..80.0);
    let noise = rng.random_range(0.0..0.004);
    let (mut p, mut heading) = ([0.0_f64; 3], 0.0_f64);
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        // Curvature changing slowly along the seam, up to 1 / radius.
        let k = (i as f64 * h / 90.0).sin() / radius;
        heading += k * h;
        p[0] += h * heading.cos();
        p[1] += h * heading.sin();
        let j = rng.random_range(-noise..=noise);
        let q = [p[0] - j * heading.sin(), p[1] + j * heading.cos(), 0.0];
        out.push(vec![q[0], q[1], q[2], 0.0, 0.0, 1.0]);
    }
    (NORMALS, out)
}

/// A glue bead round a rounded rectangle: its corners of 5-20 mm radius cut into chords
/// of about 1 mm, its straights only at their ends (up to 100 mm and more).
fn bead(rng: &mut StdRng, length: f64) -> (&'static str, Vec<Vec<f64>>) {
    let r = rng.random_range(5.0..20.0);
    let a = rng.random_range(40.0..110.0);
    let b = rng.random_range(30.0..100.0);
    let laps = (length / (2.0 * (a + b) + 6.3 * r)).clamp(0.3, 3.0);
    let chords = ((0.5 * std::f64::consts::PI * r).ceil() as usize).max(2);
    let centres = [[a, 0.0], [a, b], [0.0, b], [0.0, 0.0]];
    let mut out = Vec::new();
    let corners = (4.0 * laps).ceil() as usize;
    for c in 0..corners {
        let [cx, cy] = centres[c % 4];
        let start = (c % 4) as f64 * 0.5 * std::f64::consts::PI - 0.5 * std::f64::consts::PI;
        for i in 0..=chords {
            let t = start + 0.5 * std::f64::consts::PI * i as f64 / chords as f64;
            out.push(vec![cx + r * t.cos(), cy + r * t.sin(), 0.0, 0.0, 0.0, 1.0]);
        }
    }
    (NORMALS, out)
}

/// What a family's plans came to, for the summary.
#[derive(Default)]
pub struct Tally {
    pub parts: usize,
    pub with_corners: usize,
    pub corners: usize,
    pub worst_speed_error: f64,
    pub worst_accel_share: f64,
    pub worst_error_share: f64,
}

impl Tally {
    /// Both tallies together: counts added, the worst of each figure kept.
    pub fn merged(self, o: Tally) -> Tally {
        Tally {
            parts: self.parts + o.parts,
            with_corners: self.with_corners + o.with_corners,
            corners: self.corners + o.corners,
            worst_speed_error: self.worst_speed_error.max(o.worst_speed_error),
            worst_accel_share: self.worst_accel_share.max(o.worst_accel_share),
            worst_error_share: self.worst_error_share.max(o.worst_error_share),
        }
    }
}

/// The promises on one plan at its asked speed: every technological sample away from the
/// plan's departures within 1 % of the process speed, no sample over the tool's
/// acceleration, every via-point within the tolerance, the corners reported as slower
/// than the process speed. Panics naming `ctx`; adds the plan's figures to `tally`.
pub fn check(p: &Plan, params: &Params, ctx: &str, tally: &mut Tally) {
    let m = p.metrics();
    // One speed asked, or the part's own speeds (a program's feeds), sample by sample.
    let asked = params.speed_mm_s.map(|v| v / 1000.0);
    if let Some(asked) = asked {
        assert!(
            (m.process_speed_m_s - asked).abs() <= 1e-12 * asked,
            "{ctx}: process speed {}",
            m.process_speed_m_s
        );
    }
    let mut worst = (0.0_f64, 0.0);
    for s in p.samples() {
        if s.region == Region::Tech && !p.departs_at(s.t_s) {
            let e = (s.speed_m_s / p.process_speed_m_s(s.t_s) - 1.0).abs();
            if e > worst.0 {
                worst = (e, s.t_s);
            }
        }
    }
    assert!(
        worst.0 <= 0.01,
        "{ctx}: speed {:.3} % off the speed asked at t = {:.3} s",
        100.0 * worst.0,
        worst.1
    );
    let limit = params.max_tool_accel_m_s2;
    assert!(
        m.max_acceleration_m_s2 <= limit * (1.0 + 1e-6),
        "{ctx}: the tool accelerates at {} m/s^2 (limit {limit})",
        m.max_acceleration_m_s2
    );
    assert!(
        m.max_path_error_mm <= params.tolerance_mm,
        "{ctx}: a via-point {} mm from the path",
        m.max_path_error_mm
    );
    let corners: Vec<_> = p.corner_slowdowns().collect();
    for c in &corners {
        assert!(
            c.lowest_mm_s
                < 1000.0 * asked.unwrap_or(p.process_speed_m_s(0.5 * (c.from_s + c.to_s)))
                && c.lost_s >= 0.0
                && c.to_s > c.from_s,
            "{ctx}: corner {c:?}"
        );
    }
    assert_eq!(m.corner_slowdown_count, corners.len(), "{ctx}");
    // Departures lie within the plan and in order of kind: the end ramps first.
    let d = p.departures();
    assert!(d.len() >= 2 && d[0].kind == DepartureKind::Start && d[1].kind == DepartureKind::Stop);
    tally.parts += 1;
    tally.with_corners += usize::from(!corners.is_empty());
    tally.corners += corners.len();
    tally.worst_speed_error = tally.worst_speed_error.max(worst.0);
    tally.worst_accel_share = tally.worst_accel_share.max(m.max_acceleration_m_s2 / limit);
    tally.worst_error_share = tally
        .worst_error_share
        .max(m.max_path_error_mm / params.tolerance_mm);
}
