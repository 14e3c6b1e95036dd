//! How the embedded hood (`assets/hood.csv`) was made, and a check that it keeps the thesis's
//! properties. `UPDATE_HOOD=1 cargo test --test hood_asset` rewrites the asset.
//!
//! The thesis's case of study is the sealing bead of a car hood: 70 via-points, a polygonal
//! length of 3.93 m, one re-orientation zone of about 100 mm where the tool turns while the
//! taught points crowd together (smallest spacing 1.14 mm, so n_samp = 3460, table 3.3). The
//! hood's drawings are not public, so this is a plausible stand-in with those figures:
//! - the bead runs round a rounded rectangle (corner radius 150 mm) in the plan view, from
//!   just after the front-left corner, counter-clockwise, stopping 60 mm short of its start;
//! - the surface is a crowned, tilted hood: z = 40 (1 - (x/a)^2)(1 - (y/b)^2) - 0.12 y;
//! - the tool points along the surface normal into the part; its heading is constant on the
//!   technological path and turns by 100 deg about the normal at a constant rate over the
//!   middle 60 mm of the zone (as taught: abrupt, with kinks at both ends), a zone of about
//!   110 mm in the middle of the right-hand side;
//! - spacing: 1.14 mm either side of the zone's centre, growing by a factor of 1.5 a point up
//!   to the technological spacing, which is chosen so the whole path has exactly 70 points.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use pathtune::planner::arc::polygonal_arc;
use pathtune::planner::redistribution::n_samp;
use pathtune::planner::{Region, hemisphere};

mod common;

const TARGET_LENGTH_MM: f64 = 3955.0;
const COUNT: usize = 70;
const H_MM: f64 = 700.0;
const R_MM: f64 = 150.0;
const GAP_MM: f64 = 60.0;
const ZONE_MM: f64 = 120.0;
const TURN_DEG: f64 = 100.0;
/// Path over which the taught heading turns, at a constant rate, in the zone's middle.
const RAMP_MM: f64 = 60.0;
/// Growth of the spacing from one via-point to the next away from the zone's centre.
const DIP_RATIO: f64 = 1.5;
/// Smallest spacing, mm: the thesis's n_samp = 3460 over its 3.93 m.
const H_MIN_MM: f64 = 3930.0 / 3460.0;

/// Plan-view point and unit tangent at arc s along the rounded rectangle of width `w`,
/// starting on the front side 40 mm after the front-left corner.
fn plan_view(w: f64, s: f64) -> ([f64; 2], [f64; 2]) {
    let (hx, hy) = (w / 2.0 - R_MM, H_MM / 2.0 - R_MM);
    let quarter = std::f64::consts::FRAC_PI_2 * R_MM;
    // Pieces: front (from -hx + 40 to hx), corner, right, corner, back, corner, left, corner, front.
    let pieces: [(f64, u8); 9] = [
        (2.0 * hx - 40.0, 0),
        (quarter, 1),
        (2.0 * hy, 2),
        (quarter, 3),
        (2.0 * hx, 4),
        (quarter, 5),
        (2.0 * hy, 6),
        (quarter, 7),
        (1e9, 8),
    ];
    let mut rest = s;
    for (len, kind) in pieces {
        if rest <= len || kind == 8 {
            let corner = |cx: f64, cy: f64, a0: f64| {
                let a = a0 + rest / R_MM;
                (
                    [cx + R_MM * a.cos(), cy + R_MM * a.sin()],
                    [-a.sin(), a.cos()],
                )
            };
            let h = std::f64::consts::FRAC_PI_2;
            return match kind {
                0 => ([-hx + 40.0 + rest, -H_MM / 2.0], [1.0, 0.0]),
                1 => corner(hx, -hy, -h),
                2 => ([w / 2.0, -hy + rest], [0.0, 1.0]),
                3 => corner(hx, hy, 0.0),
                4 => ([hx - rest, H_MM / 2.0], [-1.0, 0.0]),
                5 => corner(-hx, hy, h),
                6 => ([-w / 2.0, hy - rest], [0.0, -1.0]),
                7 => corner(-hx, -hy, 2.0 * h),
                _ => ([-hx + rest, -H_MM / 2.0], [1.0, 0.0]),
            };
        }
        rest -= len;
    }
    unreachable!()
}

fn plan_length(w: f64) -> f64 {
    let (hx, hy) = (w / 2.0 - R_MM, H_MM / 2.0 - R_MM);
    2.0 * std::f64::consts::PI * R_MM + 4.0 * hx + 4.0 * hy - 40.0 - GAP_MM + 40.0
}

fn surface(w: f64, x: f64, y: f64) -> (f64, Vector3<f64>) {
    let (a, b) = (w / 2.0 + 100.0, H_MM / 2.0 + 100.0);
    let z = 40.0 * (1.0 - (x / a).powi(2)) * (1.0 - (y / b).powi(2)) - 0.12 * y;
    let dzdx = 40.0 * (-2.0 * x / (a * a)) * (1.0 - (y / b).powi(2));
    let dzdy = 40.0 * (1.0 - (x / a).powi(2)) * (-2.0 * y / (b * b)) - 0.12;
    (z, Vector3::new(-dzdx, -dzdy, 1.0).normalize())
}

/// The hood's CSV text.
/// The hood's width, mm: the 3-D length of the bead is the target (the crown adds a little
/// to the plan length).
fn width() -> f64 {
    {
        let mut w = 1300.0;
        for _ in 0..4 {
            let plan = plan_length(w);
            let dense = dense_curve(w, plan);
            let len3 = dense
                .windows(2)
                .map(|p| (p[1].0 - p[0].0).norm())
                .sum::<f64>();
            w += (TARGET_LENGTH_MM - len3) / 4.0 * (plan / len3);
        }
        w
    }
}

/// The hood's CSV text.
pub fn generate() -> String {
    let w = width();
    let plan = plan_length(w);
    let dense = dense_curve(w, plan);
    let mut arc = vec![0.0];
    for p in dense.windows(2) {
        arc.push(arc[arc.len() - 1] + (p[1].0 - p[0].0).norm());
    }
    let total = arc[arc.len() - 1];
    // Zone centre: the middle of the right-hand side, as an arc position in 3-D.
    let (hx, hy) = (w / 2.0 - R_MM, H_MM / 2.0 - R_MM);
    let centre_plan = 2.0 * hx - 40.0 + std::f64::consts::FRAC_PI_2 * R_MM + hy;
    let k_centre = (centre_plan / plan * (dense.len() - 1) as f64).round() as usize;
    let s_c = arc[k_centre];
    let positions = arc_positions(s_c, total);
    let mut out = String::from(
        "# pathtune's embedded hood: sealing bead on a car hood, 70 via-points, one re-orientation zone.\n\
         # Made by tests/hood_asset.rs (UPDATE_HOOD=1 cargo test --test hood_asset); positions in mm.\n\
         x,y,z,qw,qx,qy,qz,region\n",
    );
    let mut j = 0;
    let mut prev_q: Option<[f64; 4]> = None;
    for target in positions {
        while j + 2 < arc.len() && arc[j + 1] < target {
            j += 1;
        }
        let t = ((target - arc[j]) / (arc[j + 1] - arc[j])).clamp(0.0, 1.0);
        let p = dense[j].0 + (dense[j + 1].0 - dense[j].0) * t;
        let s = target;
        let normal = dense[j].1;
        let in_zone = (s - s_c).abs() <= ZONE_MM / 2.0;
        let heading =
            (TURN_DEG * ((s - s_c + RAMP_MM / 2.0) / RAMP_MM).clamp(0.0, 1.0)).to_radians();
        // Tool z into the part; tool x the heading, projected onto the tangent plane.
        let z_t = -normal;
        let h = Vector3::new(heading.cos(), heading.sin(), 0.0);
        let x_t = (h - z_t * z_t.dot(&h)).normalize();
        let y_t = z_t.cross(&x_t);
        let rot = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x_t, y_t, z_t]));
        let q = UnitQuaternion::from_rotation_matrix(&rot);
        let mut q = [q.w, q.i, q.j, q.k];
        if prev_q.is_some_and(|pq| hemisphere::dot(pq, q) < 0.0) {
            q = q.map(|v| -v);
        }
        prev_q = Some(q);
        out.push_str(&format!(
            "{:.4},{:.4},{:.4},{:.8},{:.8},{:.8},{:.8},{}\n",
            p.x,
            p.y,
            p.z,
            q[0],
            q[1],
            q[2],
            q[3],
            if in_zone { "reorient" } else { "tech" }
        ));
    }
    out
}

/// Spacings on one side of the zone's centre for a side of `length` mm: geometric from
/// H_MIN_MM up to `h_t`, then equal steps of about `h_t`.
fn side(length: f64, h_t: f64) -> Vec<f64> {
    let mut steps = Vec::new();
    let mut h = H_MIN_MM;
    let mut used = 0.0;
    while h < h_t && used + h < length {
        steps.push(h);
        used += h;
        h *= DIP_RATIO;
    }
    let rest = length - used;
    let m = ((rest / h_t).round() as usize).max(1);
    steps.extend(std::iter::repeat_n(rest / m as f64, m));
    steps
}

/// The 70 arc positions: the zone's centre at `s_c`, the path from 0 to `total`.
fn arc_positions(s_c: f64, total: f64) -> Vec<f64> {
    let count = |h_t: f64| side(s_c, h_t).len() + side(total - s_c, h_t).len();
    let (mut lo, mut hi) = (10.0, 500.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if count(mid) > COUNT - 1 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let h_t = hi;
    assert_eq!(
        count(h_t),
        COUNT - 1,
        "no technological spacing gives {COUNT} points"
    );
    let mut pos = vec![s_c];
    let mut s = s_c;
    for h in side(s_c, h_t) {
        s -= h;
        pos.push(s.max(0.0));
    }
    pos.reverse();
    let mut s = s_c;
    for h in side(total - s_c, h_t) {
        s += h;
        pos.push(s.min(total));
    }
    pos
}

/// Dense 3-D curve with surface normals, 0.05 mm plan-view steps.
fn dense_curve(w: f64, plan: f64) -> Vec<(Vector3<f64>, Vector3<f64>)> {
    let steps = (plan / 0.05) as usize;
    (0..=steps)
        .map(|k| {
            let (xy, _) = plan_view(w, plan * k as f64 / steps as f64);
            let (z, n) = surface(w, xy[0], xy[1]);
            (Vector3::new(xy[0], xy[1], z), n)
        })
        .collect()
}

/// How far the panel reaches beyond the bead's rounded rectangle, mm.
const PANEL_MARGIN_MM: f64 = 90.0;
/// Points round the panel's edge, and rings from its edge to its centre.
const PANEL_EDGE_POINTS: usize = 240;
const PANEL_RINGS: usize = 12;

/// The hood's panel as a binary STL (`assets/hood_panel.stl`), for `--part`: the surface the
/// bead is laid on, out to 90 mm beyond it, as rings of the rounded outline scaled towards
/// its centre, each point lifted to the surface.
pub fn panel_stl() -> Vec<u8> {
    let w = width();
    let (ax, ay) = (w / 2.0 + PANEL_MARGIN_MM, H_MM / 2.0 + PANEL_MARGIN_MM);
    let r = R_MM + PANEL_MARGIN_MM;
    // The outline by equal steps of arc.
    let (sx, sy) = (2.0 * (ax - r), 2.0 * (ay - r));
    let quarter = std::f64::consts::FRAC_PI_2 * r;
    let perimeter = 2.0 * (sx + sy) + 4.0 * quarter;
    let outline: Vec<[f64; 2]> = (0..PANEL_EDGE_POINTS)
        .map(|i| {
            let mut s = perimeter * i as f64 / PANEL_EDGE_POINTS as f64;
            // Sides and corners counter-clockwise from the front-right corner's start.
            let corners = [
                (ax - r, -(ay - r)),
                (ax - r, ay - r),
                (-(ax - r), ay - r),
                (-(ax - r), -(ay - r)),
            ];
            let sides = [sy, sx, sy, sx];
            for k in 0..4 {
                let a0 = std::f64::consts::FRAC_PI_2 * (k as f64 - 1.0);
                let (cx, cy) = corners[k];
                if s <= quarter {
                    let a = a0 + s / r;
                    return [cx + r * a.cos(), cy + r * a.sin()];
                }
                s -= quarter;
                let a = a0 + std::f64::consts::FRAC_PI_2;
                let (ex, ey) = (cx + r * a.cos(), cy + r * a.sin());
                if s <= sides[k] {
                    let d = [-a.sin(), a.cos()];
                    return [ex + d[0] * s, ey + d[1] * s];
                }
                s -= sides[k];
            }
            unreachable!()
        })
        .collect();
    let at = |ring: usize, i: usize| {
        let f = ring as f64 / PANEL_RINGS as f64;
        let [x, y] = outline[i % PANEL_EDGE_POINTS].map(|v| v * f);
        [x, y, surface(w, x, y).0]
    };
    let mut triangles = Vec::new();
    for ring in 0..PANEL_RINGS {
        for i in 0..PANEL_EDGE_POINTS {
            let (a, b) = (at(ring + 1, i), at(ring + 1, i + 1));
            if ring == 0 {
                triangles.push([at(0, 0), a, b]);
            } else {
                let (c, d) = (at(ring, i), at(ring, i + 1));
                triangles.push([c, a, b]);
                triangles.push([c, b, d]);
            }
        }
    }
    common::mesh::binary_stl(
        "pathtune's hood panel, made by tests/hood_asset.rs",
        &triangles,
    )
}

fn panel_path() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/hood_panel.stl")
}

#[test]
fn the_panel_asset_is_what_the_generator_makes_and_lies_under_the_bead() {
    let generated = panel_stl();
    if std::env::var_os("UPDATE_HOOD").is_some() {
        std::fs::write(panel_path(), &generated).unwrap();
    }
    let asset = pathtune::io::mesh::load(&panel_path()).unwrap();
    let made = pathtune::io::mesh::parse_stl(&generated).unwrap();
    assert_eq!(asset.triangles.len(), made.len());
    for (a, b) in asset.triangles.iter().zip(&made) {
        for c in 0..3 {
            for k in 0..3 {
                approx::assert_abs_diff_eq!(a[c][k], b[c][k], epsilon = 1e-3);
            }
        }
    }
    // Every via-point lies on the panel: above a triangle, within 0.5 mm of its plane.
    let hood = pathtune::io::hood::hood().unwrap();
    for p in hood.via.points() {
        let [x, y, z] = p.pos_mm;
        let under = asset.triangles.iter().find_map(|t| {
            common::mesh::height_over(t, x as f32, y as f32).map(|h| (z - h as f64).abs())
        });
        let gap = under.expect("a triangle under every via-point");
        assert!(
            gap < 0.5,
            "via-point at ({x}, {y}) is {gap} mm off the panel"
        );
    }
}

fn asset_path() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/hood.csv")
}

#[test]
fn the_asset_is_what_the_generator_makes() {
    let generated = generate();
    if std::env::var_os("UPDATE_HOOD").is_some() {
        std::fs::write(asset_path(), &generated).unwrap();
    }
    let asset = std::fs::read_to_string(asset_path()).unwrap();
    let a = pathtune::io::points_csv::parse("asset", asset.as_bytes(), Default::default()).unwrap();
    let g = pathtune::io::points_csv::parse("generated", generated.as_bytes(), Default::default())
        .unwrap();
    assert_eq!(a.via.len(), g.via.len());
    for (p, q) in a.via.points().iter().zip(g.via.points()) {
        for c in 0..3 {
            approx::assert_abs_diff_eq!(p.pos_mm[c], q.pos_mm[c], epsilon = 1e-3);
        }
        for c in 0..4 {
            approx::assert_abs_diff_eq!(p.quat[c], q.quat[c], epsilon = 1e-6);
        }
        assert_eq!(p.region, q.region);
    }
}

#[test]
fn the_hood_has_the_seeds_properties() {
    let hood = pathtune::io::hood::hood().unwrap();
    let pts = hood.via.points();
    assert_eq!(pts.len(), 70);
    let pos: Vec<[f64; 3]> = pts.iter().map(|p| p.pos_mm).collect();
    let arc = polygonal_arc(&pos);
    let length = arc[arc.len() - 1];
    assert!(
        (length / 3930.0 - 1.0).abs() < 0.02,
        "polygonal length {length} mm"
    );
    let ns = n_samp(&arc);
    assert!((ns as f64 / 3460.0 - 1.0).abs() < 0.02, "n_samp {ns}");
    let min = arc
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    assert!((min - 1.14).abs() < 0.03, "smallest spacing {min}");
    let zones = hood.via.zones();
    assert_eq!(zones.len(), 1);
    let z = zones[0];
    let zone_len = arc[z.last] - arc[z.first];
    assert!(
        (80.0..=120.0).contains(&zone_len),
        "zone length {zone_len} mm"
    );
    let (qa, qb) = (pts[z.first.saturating_sub(1)].quat, pts[z.last + 1].quat);
    let turn = (2.0 * hemisphere::dot(qa, qb).abs().min(1.0).acos()).to_degrees();
    assert!(turn >= 90.0, "the tool turns by {turn} deg");
    assert!(pts.iter().filter(|p| p.region == Region::Tech).count() > 40);
    // The zone's points crowd together: the zone holds a quarter of the points on 2.5 % of the path.
    assert!(z.last - z.first + 1 >= 10);
}
