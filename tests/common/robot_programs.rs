//! Seeded parts written as robot programs, by the tests' own writers (one a language), so
//! that each reader can be checked against what was meant: positions, orientations, move
//! types, speeds and blends.

use std::fmt::Write;

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// One via-point as the via-point CSV says it.
#[derive(Clone, Debug)]
pub struct Row {
    pub pos: [f64; 3],
    pub quat: [f64; 4],
    /// `S`, `L` or `C`.
    pub moves: char,
    /// The speed from this via-point on, mm/s.
    pub speed: Option<f64>,
    pub blend: Option<f64>,
}

/// What a language can say, for the generator.
#[derive(Clone, Copy, Debug)]
pub struct Can {
    /// Spline moves (KRL's SPL).
    pub splines: bool,
    /// Arcs in any plane (G-code's are in XY here).
    pub any_plane: bool,
    /// A blend left to the planner (none): KRL's C_VEL.
    pub no_blend: bool,
    /// Orientation given (G-code's tool is along the normal).
    pub orientation: bool,
    /// Blends said (G-code says none).
    pub blends: bool,
}

fn unit(q: [f64; 4]) -> [f64; 4] {
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    q.map(|v| v / n)
}

fn rotate(q: [f64; 4], axis: [f64; 3], angle: f64) -> [f64; 4] {
    let (s, c) = (angle / 2.0).sin_cos();
    let r = [c, axis[0] * s, axis[1] * s, axis[2] * s];
    let [a1, b1, c1, d1] = r;
    let [a2, b2, c2, d2] = q;
    unit([
        a1 * a2 - b1 * b2 - c1 * c2 - d1 * d2,
        a1 * b2 + b1 * a2 + c1 * d2 - d1 * c2,
        a1 * c2 - b1 * d2 + c1 * a2 + d1 * b2,
        a1 * d2 + b1 * c2 - c1 * b2 + d1 * a2,
    ])
}

fn round(v: f64, digits: i32) -> f64 {
    let k = 10f64.powi(digits);
    (v * k).round() / k
}

/// A seeded part of `n` or so via-points: lines, arcs (two rows, the via at the arc's
/// middle) and, where the language has them, splines; speeds from 5 to 500 mm/s (the
/// arc's via carries its move's), blends within 0.45 of the shorter segment at the point.
pub fn part(seed: u64, n: usize, can: Can) -> Vec<Row> {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut pos = [
        rng.random_range(-300.0..300.0),
        rng.random_range(-300.0..300.0),
        rng.random_range(0.0..200.0),
    ];
    let mut quat = unit([0.0, 1.0, 0.0, 0.0]);
    let mut heading: f64 = rng.random_range(0.0..std::f64::consts::TAU);
    let mut rows = vec![Row {
        pos,
        quat,
        moves: 'S',
        speed: None,
        blend: Some(0.0),
    }];
    while rows.len() < n {
        let r: f64 = rng.random_range(0.0..1.0);
        let arc = r < 0.3 && rows.len() + 2 <= n + 1;
        let spline = !arc && can.splines && r < 0.45;
        let speed = round(rng.random_range(5.0..500.0), 1);
        rows.last_mut().unwrap().speed = Some(speed);
        if arc {
            // An arc of 40-150 degrees, radius 20-80 mm, its plane XY or tipped.
            let radius = rng.random_range(20.0..80.0);
            let sweep = rng.random_range(40f64..150.0).to_radians()
                * if rng.random_bool(0.5) { 1.0 } else { -1.0 };
            let tip: f64 = if can.any_plane {
                rng.random_range(-0.6..0.6)
            } else {
                0.0
            };
            let dir = [heading.cos(), heading.sin(), 0.0];
            let left = [
                -heading.sin() * sweep.signum(),
                heading.cos() * sweep.signum(),
                0.0,
            ];
            // The plane holds the heading and `left` tipped about the heading by `tip`.
            let up = [0.0, 0.0, 1.0];
            let side: [f64; 3] =
                std::array::from_fn(|k| left[k] * tip.cos() + up[k] * tip.sin() * sweep.signum());
            let centre: [f64; 3] = std::array::from_fn(|k| pos[k] + radius * side[k]);
            let at = |t: f64| -> [f64; 3] {
                let a = t * sweep.abs();
                std::array::from_fn(|k| {
                    centre[k] - radius * side[k] * a.cos() + radius * dir[k] * a.sin()
                })
            };
            let via = at(0.5).map(|v| round(v, 4));
            let end = at(1.0).map(|v| round(v, 4));
            quat = rotate(quat, [0.0, 0.0, 1.0], rng.random_range(-0.3..0.3));
            rows.push(Row {
                pos: via,
                quat,
                moves: 'C',
                speed: Some(speed),
                blend: None,
            });
            quat = rotate(quat, [1.0, 0.0, 0.0], rng.random_range(-0.2..0.2));
            rows.push(Row {
                pos: end,
                quat,
                moves: 'C',
                speed: None,
                blend: None,
            });
            heading += sweep;
            pos = end;
        } else {
            heading += rng.random_range(-1.2..1.2);
            let len = rng.random_range(15.0..70.0);
            let dz = if can.any_plane {
                rng.random_range(-10.0..10.0)
            } else {
                0.0
            };
            pos = [
                round(pos[0] + len * heading.cos(), 4),
                round(pos[1] + len * heading.sin(), 4),
                round(pos[2] + dz, 4),
            ];
            quat = rotate(quat, [0.0, 1.0, 0.0], rng.random_range(-0.25..0.25));
            rows.push(Row {
                pos,
                quat,
                moves: if spline { 'S' } else { 'L' },
                speed: None,
                blend: None,
            });
        }
    }
    let dist = |a: [f64; 3], b: [f64; 3]| {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    let is_via = vias(&rows);
    for i in 1..rows.len() {
        if is_via[i] {
            // An arc's via: its blend is not said.
            continue;
        }
        let next = rows.get(i + 1).map(|r| r.pos);
        let half = next.map_or(0.0, |n| {
            dist(rows[i - 1].pos, rows[i].pos).min(dist(rows[i].pos, n))
        });
        rows[i].blend = if !can.blends || (can.no_blend && rng.random_bool(0.15)) {
            None
        } else if rng.random_bool(0.3) || next.is_none() {
            Some(0.0)
        } else {
            Some(round(rng.random_range(0.0..0.45) * half, 3))
        };
    }
    if !can.blends {
        rows[0].blend = None;
    }
    if !can.orientation {
        for r in &mut rows {
            r.quat = [1.0, 0.0, 0.0, 0.0];
        }
    }
    rows
}

/// Which rows are an arc's via (the first of a C pair).
pub fn vias(rows: &[Row]) -> Vec<bool> {
    let mut out = vec![false; rows.len()];
    let mut i = 1;
    while i < rows.len() {
        if rows[i].moves == 'C' {
            out[i] = true;
            i += 2;
        } else {
            i += 1;
        }
    }
    out
}

/// The speed of the move that reaches row `i`: the speed from the row before on.
fn arriving(rows: &[Row], i: usize) -> f64 {
    rows[i - 1]
        .speed
        .expect("every move but the last row's has a speed")
}

fn zyx_deg(q: [f64; 4]) -> [f64; 3] {
    let r = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        q[0], q[1], q[2], q[3],
    ));
    let (x, y, z) = r.euler_angles();
    [z.to_degrees(), y.to_degrees(), x.to_degrees()]
}

/// ABB RAPID: declared robtargets, the tool declared, speeds as the file's own speeddata
/// (one shadowing the standard `v100`) and `\V:=`, zones as the file's zonedata and `fine`.
pub fn rapid(rows: &[Row]) -> String {
    let vias = vias(rows);
    let mut data = String::new();
    let mut body = String::new();
    let target = |i: usize| {
        let [x, y, z] = rows[i].pos;
        let [w, a, b, c] = rows[i].quat;
        format!("[[{x},{y},{z}],[{w},{a},{b},{c}],[0,0,0,0],[9E9,9E9,9E9,9E9,9E9,9E9]]")
    };
    writeln!(
        data,
        "  PERS tooldata tSeed := [TRUE,[[0,0,200],[1,0,0,0]],[1,[0,0,1],[1,0,0,0],0,0,0]];"
    )
    .unwrap();
    writeln!(
        data,
        "  CONST robtarget pHome := [[0,0,900],[0,0,1,0],[0,0,0,0],[9E9,9E9,9E9,9E9,9E9,9E9]];"
    )
    .unwrap();
    for i in 0..rows.len() {
        writeln!(data, "  CONST robtarget p{i} := {};", target(i)).unwrap();
    }
    let shadow = rows[0].speed.unwrap();
    writeln!(data, "  VAR speeddata v100 := [{shadow},500,5000,1000];").unwrap();
    writeln!(body, "    MoveJ pHome, v1000, z50, tSeed;").unwrap();
    writeln!(body, "    MoveJ p0, v1000, fine, tSeed;").unwrap();
    let mut i = 1;
    while i < rows.len() {
        let speed = arriving(rows, i);
        let sp = if speed == shadow {
            "v100".to_string()
        } else if i % 2 == 0 {
            writeln!(data, "  CONST speeddata vS{i} := [{speed},500,5000,1000];").unwrap();
            format!("vS{i}")
        } else {
            format!("v200\\V:={speed}")
        };
        let end = if vias[i] { i + 1 } else { i };
        let zone = match rows[end].blend {
            Some(0.0) => "fine".to_string(),
            Some(b) if i % 3 == 0 => format!("z1\\Z:={b}"),
            Some(b) => {
                writeln!(
                    data,
                    "  CONST zonedata zS{i} := [FALSE,{b},{b},{b},{},{b},{}];",
                    b / 10.0,
                    b / 10.0
                )
                .unwrap();
                format!("zS{i}")
            }
            None => unreachable!("RAPID says every zone"),
        };
        if vias[i] {
            writeln!(body, "    MoveC p{i}, p{end}, {sp}, {zone}, tSeed;").unwrap();
        } else {
            writeln!(body, "    MoveL p{i}, {sp}, {zone}, tSeed;").unwrap();
        }
        i = end + 1;
    }
    writeln!(body, "    MoveJ pHome, v1000, fine, tSeed;").unwrap();
    format!("MODULE Seeded\n{data}  PROC main()\n{body}  ENDPROC\nENDMODULE\n")
}

/// KUKA KRL: `.src` and `.dat`, E6POS in the `.dat`, `$VEL.CP` and `$APO.CDIS` set before
/// each move, splines in `SPLINE` blocks, `C_VEL` for a blend left to the planner.
pub fn krl(rows: &[Row]) -> (String, String) {
    let vias = vias(rows);
    let mut dat = String::from("DEFDAT seeded\n");
    let mut src = String::from(
        "&ACCESS RVP\nDEF seeded( )\n  $TOOL = {X 0, Y 0, Z 200, A 0, B 0, C 0}\n  PTP {A1 0, A2 -90, A3 90, A4 0, A5 0, A6 0}\n  PTP XP0\n",
    );
    for (i, r) in rows.iter().enumerate() {
        let [x, y, z] = r.pos;
        let [a, b, c] = zyx_deg(r.quat);
        writeln!(
            dat,
            "DECL E6POS XP{i}={{X {x},Y {y},Z {z},A {a},B {b},C {c},S 6,T 27,E1 0.0}}"
        )
        .unwrap();
    }
    dat += "ENDDAT\n";
    let mut in_spline = false;
    let mut i = 1;
    while i < rows.len() {
        let end = if vias[i] { i + 1 } else { i };
        let spline = rows[i].moves == 'S';
        if spline != in_spline {
            src += if spline {
                "  SPLINE\n"
            } else {
                "  ENDSPLINE\n"
            };
            in_spline = spline;
        }
        writeln!(src, "  $VEL.CP = {}", arriving(rows, i) / 1000.0).unwrap();
        let approx = match rows[end].blend {
            Some(0.0) => "",
            Some(b) => {
                writeln!(src, "  $APO.CDIS = {b}").unwrap();
                " C_DIS"
            }
            None => " C_VEL",
        };
        let what = match (vias[i], spline) {
            (true, _) => format!("CIRC XP{i}, XP{end}"),
            (false, true) => format!("SPL XP{i}"),
            (false, false) => format!("LIN XP{i}"),
        };
        writeln!(src, "  {what}{approx}").unwrap();
        i = end + 1;
    }
    if in_spline {
        src += "  ENDSPLINE\n";
    }
    src += "  PTP {A1 0, A2 -90, A3 90, A4 0, A5 0, A6 0}\nEND\n";
    (src, dat)
}

/// Comau PDL2: positions in the `.var`, `$LIN_SPD` and `$FLY_DIST` set before each move,
/// `MOVEFLY ... ADVANCE` with `FLY_CART` for a blend, `MOVE` for a stop.
pub fn pdl2(rows: &[Row]) -> (String, String) {
    let vias = vias(rows);
    let mut var = String::new();
    for (i, r) in rows.iter().enumerate() {
        let p = pathtune::frames::pose::to_pos(&pathtune::frames::pose::from_quat(r.pos, r.quat));
        let [x, y, z] = p.xyz_mm;
        let [a, e, rr] = p.zyz_deg;
        writeln!(
            var,
            "p{i} POS Priv X:{x} Y:{y} Z:{z} A:{a} E:{e} R:{rr} C:''"
        )
        .unwrap();
    }
    let names: Vec<String> = (0..rows.len()).map(|i| format!("p{i}")).collect();
    let mut src = format!(
        "PROGRAM seeded\nVAR {} : POSITION\nBEGIN\n  $TOOL := POS(0, 0, 200, 0, 0, 0, '')\n  $FLY_TYPE := FLY_CART\n  MOVE TO {{0, 0, -90, 0, 90, 0}}\n  MOVE TO p0\n",
        names.join(", ")
    );
    let mut i = 1;
    while i < rows.len() {
        let end = if vias[i] { i + 1 } else { i };
        writeln!(src, "  $LIN_SPD := {}", arriving(rows, i) / 1000.0).unwrap();
        let blend = rows[end].blend.expect("PDL2 says every blend here");
        let verb = if blend > 0.0 {
            writeln!(src, "  $FLY_DIST := {blend}").unwrap();
            "MOVEFLY"
        } else {
            "MOVE"
        };
        let adv = if blend > 0.0 { " ADVANCE" } else { "" };
        if vias[i] {
            writeln!(src, "  {verb} CIRCULAR TO p{end} VIA p{i}{adv}").unwrap();
        } else {
            writeln!(src, "  {verb} LINEAR TO p{i}{adv}").unwrap();
        }
        i = end + 1;
    }
    src += "END seeded\n";
    (src, var)
}

/// Fanuc TP text: `P[n]` numbered in a shuffled order (read in program order), speeds in
/// mm/sec, cm/min and inch/min, `CRn` blends and `FINE`.
pub fn tp(rows: &[Row], seed: u64) -> String {
    let vias = vias(rows);
    let mut rng = StdRng::seed_from_u64(seed ^ 0x5eed);
    let mut numbers: Vec<usize> = (1..=rows.len()).collect();
    for k in (1..numbers.len()).rev() {
        numbers.swap(k, rng.random_range(0..=k));
    }
    let mut mn = String::from(
        "/PROG  SEEDED\n/ATTR\nOWNER\t\t= MNEDITOR;\n/MN\n   1:  UFRAME_NUM=1 ;\n   2:  UTOOL_NUM=1 ;\n",
    );
    let mut line = 3;
    let term = |b: Option<f64>| match b {
        Some(b) if b > 0.0 => format!("CR{b}"),
        _ => "FINE".into(),
    };
    let speed = |v: f64, k: usize| match k % 3 {
        0 => format!("{v}mm/sec"),
        1 => format!("{}cm/min", v * 6.0),
        _ => format!("{}inch/min", v * 60.0 / 25.4),
    };
    writeln!(mn, "{line:4}:J P[{}] 100% FINE    ;", numbers[0]).unwrap();
    line += 1;
    let mut i = 1;
    while i < rows.len() {
        let end = if vias[i] { i + 1 } else { i };
        let v = speed(arriving(rows, i), i);
        let t = term(rows[end].blend);
        if vias[i] {
            writeln!(
                mn,
                "{line:4}:C P[{}]    \n    :  P[{}] {v} {t}    ;",
                numbers[i], numbers[end]
            )
            .unwrap();
        } else {
            writeln!(mn, "{line:4}:L P[{}] {v} {t}    ;", numbers[i]).unwrap();
        }
        line += 1;
        i = end + 1;
    }
    let mut pos = String::from("/POS\n");
    let mut order: Vec<usize> = (0..rows.len()).collect();
    order.sort_by_key(|&k| numbers[k]);
    for k in order {
        let [x, y, z] = rows[k].pos;
        let [r, p, w] = zyx_deg(rows[k].quat);
        writeln!(
            pos,
            "P[{}]{{\n   GP1:\n\tUF : 1, UT : 1,\t\tCONFIG : 'N U T, 0, 0, 0',\n\tX = {x} mm,\tY = {y} mm,\tZ = {z} mm,\n\tW = {w} deg,\tP = {p} deg,\tR = {r} deg\n}};",
            numbers[k]
        )
        .unwrap();
    }
    format!("{mn}{pos}/END\n")
}

/// G-code: `G0` to the start, `G1` lines, `G2`/`G3` arcs by `I J` in XY, `F` in mm/min.
pub fn gcode(rows: &[Row]) -> String {
    let vias = vias(rows);
    let [x, y, z] = rows[0].pos;
    let mut out = format!(
        "G21 G90 G17\nG0 X{x} Y{y} Z{} (above the start)\nG0 Z{z}\n",
        z + 50.0
    );
    let mut i = 1;
    while i < rows.len() {
        let f = arriving(rows, i) * 60.0;
        if vias[i] {
            // The centre of the circle through the three points, in XY.
            let (a, b, c) = (rows[i - 1].pos, rows[i].pos, rows[i + 1].pos);
            let d = 2.0 * (a[0] * (b[1] - c[1]) + b[0] * (c[1] - a[1]) + c[0] * (a[1] - b[1]));
            let sq = |p: [f64; 3]| p[0] * p[0] + p[1] * p[1];
            let ux = (sq(a) * (b[1] - c[1]) + sq(b) * (c[1] - a[1]) + sq(c) * (a[1] - b[1])) / d;
            let uy = (sq(a) * (c[0] - b[0]) + sq(b) * (a[0] - c[0]) + sq(c) * (b[0] - a[0])) / d;
            let cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
            let g = if cross < 0.0 { 2 } else { 3 };
            writeln!(
                out,
                "G{g} X{} Y{} I{} J{} F{f}",
                c[0],
                c[1],
                ux - a[0],
                uy - a[1]
            )
            .unwrap();
            i += 2;
        } else {
            let [x, y, z] = rows[i].pos;
            writeln!(out, "G1 X{x} Y{y} Z{z} F{f}").unwrap();
            i += 1;
        }
    }
    let [x, y, z] = rows[rows.len() - 1].pos;
    writeln!(out, "G0 X{x} Y{y} Z{}\nM2", z + 50.0).unwrap();
    out
}
