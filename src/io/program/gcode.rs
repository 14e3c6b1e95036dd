//! G-code (`.nc`, `.gcode`, `.ngc`, `.tap`), read as RS-274 says it: `G0` (rapid),
//! `G1` (line), `G2`/`G3` (clockwise and counter-clockwise arcs, by the centre's `I J K`
//! from the start or by a radius `R`, negative for more than half a turn), `G17`-`G19`
//! (the arcs' plane), `G90`/`G91` (absolute, incremental), `G20`/`G21` (inch, mm), `F` in
//! units a minute; comments `( )` and `;`.
//!
//! - The tool points along minus the normal (`--normal`, default +z: a tool pointing down,
//!   as a router's or a printer's), its spin about it free.
//! - A rapid (`G0`) is a joint move: the approach and the retract are left out, one
//!   between cuts an air move in a re-orientation zone.
//! - An arc becomes pieces of at most half a turn, each an arc through its middle (two
//!   `C` rows); a helix (the third axis moving) through its middle in that axis too.
//! - Cutter compensation, tool length offsets, canned cycles and subprograms are not
//!   read: named and skipped.

use super::{Kind, Orient, Program, ReadOptions, Step};
use crate::io::points_csv::PointsError;

/// Modal state.
struct State {
    pos: [f64; 3],
    known: [bool; 3],
    motion: u8,
    plane: [usize; 3],
    absolute: bool,
    scale: f64,
    feed_mm_s: Option<f64>,
}

/// What one line asks: the axes' targets (mm, as written), an arc's centre offsets or
/// radius, and whether it moves.
struct Block {
    target: [Option<f64>; 3],
    centre: [Option<f64>; 3],
    radius: Option<f64>,
    moved: bool,
}

impl State {
    /// A line's words: the modal state changed, its targets returned; words not read are
    /// added to `unread`.
    fn block(
        &mut self,
        file: &str,
        line: usize,
        words: &[(char, f64, usize)],
        unread: &mut Vec<String>,
    ) -> Result<Block, PointsError> {
        let mut b = Block {
            target: [None; 3],
            centre: [None; 3],
            radius: None,
            moved: false,
        };
        for &(letter, v, col) in words {
            match letter {
                'G' => match g_code(v) {
                    Some(0..=3) => {
                        self.motion = v as u8;
                        b.moved = true;
                    }
                    Some(17) => self.plane = [0, 1, 2],
                    Some(18) => self.plane = [2, 0, 1],
                    Some(19) => self.plane = [1, 2, 0],
                    Some(20) => self.scale = 25.4,
                    Some(21) => self.scale = 1.0,
                    Some(90) => self.absolute = true,
                    Some(91) => self.absolute = false,
                    Some(4 | 40 | 49 | 54..=59 | 61 | 64 | 80 | 94 | 97) => {}
                    _ => unread.push(format!("line {line}: G{v}")),
                },
                'X' | 'Y' | 'Z' => {
                    b.target[(letter as u8 - b'X') as usize] = Some(v * self.scale);
                    b.moved = true;
                }
                'I' | 'J' | 'K' => b.centre[(letter as u8 - b'I') as usize] = Some(v * self.scale),
                'R' => b.radius = Some(v * self.scale),
                'F' if v <= 0.0 => {
                    return Err(super::syntax(
                        file,
                        line,
                        col,
                        format!("F{v}: a feed must be positive"),
                    ));
                }
                'F' => self.feed_mm_s = Some(v * self.scale / 60.0),
                'N' | 'S' | 'T' | 'M' | 'D' | 'H' | 'P' | 'E' | 'A' | 'B' | 'C' | 'O' => {}
                other => unread.push(format!("line {line}: {other}{v}")),
            }
        }
        Ok(b)
    }
}

/// Reads a G-code program.
pub fn read(file: &str, text: &str, opts: &ReadOptions) -> Result<Program, PointsError> {
    let normal = opts.normal.unwrap_or([0.0, 0.0, 1.0]);
    let mut s = State {
        pos: [0.0; 3],
        known: [false; 3],
        motion: 0,
        plane: [0, 1, 2],
        absolute: true,
        scale: 1.0,
        feed_mm_s: None,
    };
    let mut steps = Vec::new();
    let mut warnings = Vec::new();
    let mut unread: Vec<String> = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let Block {
            target,
            centre,
            radius,
            moved,
        } = s.block(file, line, &words(file, line, raw)?, &mut unread)?;
        if !moved || target.iter().all(Option::is_none) {
            continue;
        }
        let from = s.pos;
        for (k, t) in target.iter().enumerate() {
            if let Some(v) = *t {
                s.pos[k] = if s.absolute { v } else { s.pos[k] + v };
                s.known[k] = true;
            }
        }
        if !s.known.iter().all(|k| *k) {
            let [u, v, w] = s.plane;
            // Not yet a position in the plane (a Z-only move before the first X Y).
            if !(s.known[u] && s.known[v]) {
                continue;
            }
            // A flat program that never says its third axis: at 0.
            s.known[w] = true;
            warnings.push(format!(
                "{file}:{line}: {} is not given before this move: taken as 0",
                ['X', 'Y', 'Z'][w]
            ));
        }
        let step = |kind: Kind, p: [f64; 3], label: String| Step {
            kind,
            pos_mm: p,
            orient: Orient::Normal(normal),
            speed_mm_s: if kind == Kind::Joint {
                None
            } else {
                s.feed_mm_s
            },
            blend_mm: None,
            line,
            label,
        };
        let label = format!("G{}", s.motion);
        match s.motion {
            0 => steps.push(step(Kind::Joint, s.pos, label)),
            1 => steps.push(step(Kind::Line, s.pos, label)),
            _ => {
                let pieces = arc(
                    file,
                    line,
                    from,
                    s.pos,
                    centre,
                    radius,
                    s.motion == 2,
                    s.plane,
                )?;
                for (via, end) in pieces {
                    steps.push(step(Kind::ArcVia, via, label.clone()));
                    steps.push(step(Kind::ArcEnd, end, label.clone()));
                }
            }
        }
    }
    warnings.extend(unread_warning(file, &unread));
    Ok(Program {
        file: file.into(),
        steps,
        routine: "the program".into(),
        warnings,
        ..Program::default()
    })
}

/// One warning naming the words no move takes (the first eight of them), if any.
fn unread_warning(file: &str, unread: &[String]) -> Option<String> {
    if unread.is_empty() {
        return None;
    }
    let shown: Vec<&str> = unread.iter().take(8).map(String::as_str).collect();
    Some(format!(
        "{file}: {} not read (cutter compensation, canned cycles and the like): {}{}",
        crate::words::counted(unread.len(), "word"),
        shown.join(", "),
        if unread.len() > 8 { ", ..." } else { "" }
    ))
}

/// The integer of a G word (`G1`, `G01`, `G1.0`); none for a fraction (`G64.1`).
fn g_code(v: f64) -> Option<i64> {
    (v.fract() == 0.0 && (0.0..1000.0).contains(&v)).then_some(v as i64)
}

/// A line's words, comments cut: `(letter, value, column)`.
fn words(file: &str, line: usize, raw: &str) -> Result<Vec<(char, f64, usize)>, PointsError> {
    let mut out = Vec::new();
    let mut chars = raw.char_indices().peekable();
    while let Some((at, c)) = chars.next() {
        match c {
            ';' => break,
            '(' => {
                if !chars.any(|(_, c)| c == ')') {
                    return Err(super::syntax(
                        file,
                        line,
                        at + 1,
                        "a comment `(` that does not end on its line",
                    ));
                }
            }
            '%' | ' ' | '\t' | '\r' => {}
            '/' if out.is_empty() => {}
            c if c.is_ascii_alphabetic() => {
                let start = at + c.len_utf8();
                let mut end = start;
                while let Some(&(i, d)) = chars.peek() {
                    if d.is_ascii_digit() || d == '.' || d == '-' || d == '+' || d == ' ' {
                        end = i + d.len_utf8();
                        chars.next();
                    } else {
                        break;
                    }
                }
                let text: String = raw[start..end].chars().filter(|c| *c != ' ').collect();
                let v: f64 = text.parse().map_err(|_| {
                    super::syntax(
                        file,
                        line,
                        at + 1,
                        format!("`{c}` needs a number, found `{text}`"),
                    )
                })?;
                if !v.is_finite() {
                    return Err(super::syntax(
                        file,
                        line,
                        at + 1,
                        format!("`{c}{text}` is not finite"),
                    ));
                }
                out.push((c.to_ascii_uppercase(), v, at + 1));
            }
            other => {
                return Err(super::syntax(
                    file,
                    line,
                    at + 1,
                    format!("`{other}` is not G-code"),
                ));
            }
        }
    }
    Ok(out)
}

/// A piece of an arc: its middle and its end.
type Piece = ([f64; 3], [f64; 3]);

/// An arc from `a` to `b` as pieces of at most half a turn, `(middle, end)` each.
#[allow(clippy::too_many_arguments)]
fn arc(
    file: &str,
    line: usize,
    a: [f64; 3],
    b: [f64; 3],
    ijk: [Option<f64>; 3],
    radius: Option<f64>,
    clockwise: bool,
    [u, v, w]: [usize; 3],
) -> Result<Vec<Piece>, PointsError> {
    let err = |m: &str| super::syntax(file, line, 1, m);
    let (du, dv) = (b[u] - a[u], b[v] - a[v]);
    let centre = if let Some(r) = radius {
        let d = du.hypot(dv);
        if d < 1e-9 {
            return Err(err(
                "an R arc whose start and end are one point: give I J K for a full circle",
            ));
        }
        if r.abs() < d / 2.0 - 1e-6 {
            return Err(err(&format!(
                "R{r}: smaller than half the chord ({:.4} mm)",
                d / 2.0
            )));
        }
        let h = (r * r - d * d / 4.0).max(0.0).sqrt();
        // The centre left of the chord for a counter-clockwise arc under half a turn.
        let side = if clockwise == (r > 0.0) { -1.0 } else { 1.0 };
        let (mu, mv) = (a[u] + du / 2.0, a[v] + dv / 2.0);
        [mu - side * h * dv / d, mv + side * h * du / d]
    } else {
        let off = |k: usize| ijk[k].unwrap_or(0.0);
        if ijk.iter().all(Option::is_none) {
            return Err(err("an arc with neither I J K nor R"));
        }
        [a[u] + off(u), a[v] + off(v)]
    };
    let ra = (a[u] - centre[0]).hypot(a[v] - centre[1]);
    let rb = (b[u] - centre[0]).hypot(b[v] - centre[1]);
    if ra < 1e-6 {
        return Err(err("an arc of radius 0"));
    }
    if (ra - rb).abs() > 1e-3_f64.max(ra * 1e-3) {
        return Err(err(&format!(
            "the arc's end is not on its circle: radius {ra:.4} at the start, {rb:.4} at the end"
        )));
    }
    let ang = |p: [f64; 3]| (p[v] - centre[1]).atan2(p[u] - centre[0]);
    let tau = std::f64::consts::TAU;
    let mut sweep = ang(b) - ang(a);
    if clockwise {
        sweep = -((-sweep).rem_euclid(tau));
    } else {
        sweep = sweep.rem_euclid(tau);
    }
    if sweep.abs() < 1e-9 {
        sweep = if clockwise { -tau } else { tau };
    }
    let pieces = (sweep.abs() / std::f64::consts::PI).ceil().max(1.0) as usize;
    let at = |t: f64| {
        let th = ang(a) + sweep * t;
        let r = ra + (rb - ra) * t;
        let mut p = [0.0; 3];
        p[u] = centre[0] + r * th.cos();
        p[v] = centre[1] + r * th.sin();
        p[w] = a[w] + (b[w] - a[w]) * t;
        p
    };
    Ok((0..pieces)
        .map(|i| {
            let t0 = i as f64 / pieces as f64;
            let t1 = (i + 1) as f64 / pieces as f64;
            let end = if i + 1 == pieces { b } else { at(t1) };
            (at((t0 + t1) / 2.0), end)
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_arcs_units_and_rapids() {
        let text = "G21 G90 (mm)\nG0 X0 Y0 Z5\nG1 Z0 F600\nG1 X10\nG2 X20 Y0 I5 J0 ; half\n\
                    G3 X20 Y0 I-5 J0\nG91 G1 Y10\nG0 Z5\n";
        let p = read("a.nc", text, &ReadOptions::default()).unwrap();
        let kinds: Vec<Kind> = p.steps.iter().map(|s| s.kind).collect();
        use Kind::*;
        assert_eq!(
            kinds,
            vec![
                Joint, Line, Line, ArcVia, ArcEnd, ArcVia, ArcEnd, ArcVia, ArcEnd, Line, Joint
            ]
        );
        // The clockwise half turn from (10,0) about (15,0) passes over the top.
        let via = p.steps[3].pos_mm;
        assert!(
            (via[0] - 15.0).abs() < 1e-9 && (via[1] - 5.0).abs() < 1e-9,
            "{via:?}"
        );
        assert_eq!(p.steps[9].pos_mm, [20.0, 10.0, 0.0]);
        assert_eq!(p.steps[1].speed_mm_s, Some(10.0));
    }

    #[test]
    fn bad_arcs_name_their_line() {
        let e = read(
            "a.nc",
            "G0 X0 Y0 Z0\nG2 X10 Y0 R2\n",
            &ReadOptions::default(),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("a.nc:2: column 1: R2: smaller than half the chord"),
            "{e}"
        );
        let e = read("a.nc", "G0 X0 Y0 Z0\nG1 X1 Y# \n", &ReadOptions::default())
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("a.nc:2:"), "{e}");
    }
}
