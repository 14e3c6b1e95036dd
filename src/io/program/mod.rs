//! Robot programs in (docs/programs.md): Comau PDL2, ABB RAPID, KUKA
//! KRL, Fanuc TP and G-code, each read statically by its own module into one [`Program`],
//! which [`Program::into_part`] turns into via-points exactly as a via-point CSV says them:
//! a move type, a speed and a blend a point.
//!
//! The meaning kept:
//! - the point a move reaches is a via-point; its move type is the move's (`L` a line, `C`
//!   an arc as two rows: the arc's auxiliary point, then its end; `S` a spline move);
//! - the speed of the move that arrives at a point is the CSV's speed from the point
//!   before it on (`speed_mm_s` holds from its via-point on);
//! - a move's blend (zone, approximation distance, fly) is the blend of the point it
//!   reaches; `fine` is 0;
//! - joint moves before the first and after the last Cartesian move (the approach and the
//!   retract) are left out and listed; one between Cartesian moves becomes a straight move
//!   in a re-orientation zone, and is said;
//! - what cannot be read statically (loops, conditions, offsets computed at run time) is
//!   named with its file and line, and the moves that can be read are planned.

use std::path::Path;

use crate::frames::Pos;
pub use crate::io::part_frames::{Frame, Frames};
use crate::io::points_csv::{self, LoadedPoints, PointsError, ToolTip};
use crate::planner::{Move, Region};

pub mod gcode;
pub mod krl;
pub mod lex;
pub mod pdl2;
pub mod rapid;
pub mod tp;

/// The language of a part file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Format {
    /// The via-point CSV.
    Csv,
    /// Comau PDL2 (`.pdl`).
    Pdl2,
    /// ABB RAPID (`.mod`, `.prg`, `.modx`, `.sys`).
    Rapid,
    /// KUKA KRL (`.src`, with the `.dat` beside it).
    Krl,
    /// Fanuc TP, its text form (`.ls`).
    Tp,
    /// G-code (`.nc`, `.gcode`, `.ngc`, `.tap`).
    Gcode,
}

impl Format {
    /// Every format, in the order the help lists them.
    pub const ALL: [Format; 6] = [
        Format::Csv,
        Format::Pdl2,
        Format::Rapid,
        Format::Krl,
        Format::Tp,
        Format::Gcode,
    ];

    /// The name `--format` takes.
    pub fn name(self) -> &'static str {
        match self {
            Format::Csv => "csv",
            Format::Pdl2 => "pdl2",
            Format::Rapid => "rapid",
            Format::Krl => "krl",
            Format::Tp => "tp",
            Format::Gcode => "gcode",
        }
    }

    /// What the file dialog calls it.
    pub fn label(self) -> &'static str {
        match self {
            Format::Csv => "via-point CSV",
            Format::Pdl2 => "Comau PDL2",
            Format::Rapid => "ABB RAPID",
            Format::Krl => "KUKA KRL",
            Format::Tp => "Fanuc TP (text)",
            Format::Gcode => "G-code",
        }
    }

    /// The extensions (lower case) read as this format.
    pub fn extensions(self) -> &'static [&'static str] {
        match self {
            Format::Csv => &["csv", "txt"],
            Format::Pdl2 => &["pdl"],
            Format::Rapid => &["mod", "prg", "modx", "sys"],
            Format::Krl => &["src"],
            Format::Tp => &["ls"],
            Format::Gcode => &["nc", "gcode", "ngc", "tap", "gc"],
        }
    }

    /// The format a file's extension says; none for an extension no reader takes (read as
    /// CSV, whose header check then says what it expected).
    pub fn of_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Format::ALL
            .into_iter()
            .find(|f| f.extensions().contains(&ext.as_str()))
    }
}

/// How a program is read: its language (none: from the extension), the routine, and the
/// tool's axis for a program that gives none (G-code).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReadOptions {
    pub format: Option<Format>,
    pub routine: Option<String>,
    /// The outward surface normal of a G-code program (the tool along minus it); none: +z.
    pub normal: Option<[f64; 3]>,
}

/// How the tool is set at a programmed point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Orient {
    /// The tool's quaternion `[w, x, y, z]` in the work object.
    Quat([f64; 4]),
    /// An outward surface normal; the tool's spin about it is free.
    Normal([f64; 3]),
}

/// What kind of move reaches a point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Line,
    /// The auxiliary (via) point of an arc; the next move is its [`Kind::ArcEnd`].
    ArcVia,
    ArcEnd,
    Spline,
    Joint,
}

/// One programmed point, as the program reaches it.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    pub kind: Kind,
    pub pos_mm: [f64; 3],
    pub orient: Orient,
    /// The speed of the move that reaches it, mm/s (none: the program does not say).
    pub speed_mm_s: Option<f64>,
    /// How far the path may pass from it, mm (`Some(0)`: fine; none: not said).
    pub blend_mm: Option<f64>,
    /// Its line in the file (1-based) and a label (the target's name) for messages.
    pub line: usize,
    pub label: String,
}

/// A program as read: its steps in order, the frames it gives, the routine read and the
/// others, and what was skipped.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Program {
    pub file: String,
    pub steps: Vec<Step>,
    pub frames: Frames,
    pub routine: String,
    pub other_routines: Vec<String>,
    pub warnings: Vec<String>,
}

/// The mark of a [`control`] warning, which [`Program::into_part`] gathers into one.
const CONTROL: &str = "\u{1}control";

/// A condition, a loop, a jump or a call not followed at `line`: its moves are read once,
/// in the order written.
pub fn control(file: &str, line: usize, keyword: &str) -> String {
    format!("{CONTROL}{file}\u{1}{keyword} at line {line}")
}

/// The [`control`] warnings of `warnings` gathered into one, in place of the first.
fn gather_controls(warnings: &mut Vec<String>) {
    let mut found: Vec<(String, String)> = Vec::new();
    let mut at = None;
    let mut i = 0;
    while i < warnings.len() {
        if let Some(rest) = warnings[i].strip_prefix(CONTROL) {
            let (file, what) = rest.split_once('\u{1}').unwrap_or((rest, ""));
            found.push((file.to_string(), what.to_string()));
            at.get_or_insert(i);
            warnings.remove(i);
        } else {
            i += 1;
        }
    }
    if let Some(at) = at {
        let shown: Vec<&str> = found.iter().take(6).map(|(_, w)| w.as_str()).collect();
        let more = found.len().saturating_sub(6);
        warnings.insert(
            at,
            format!(
                "{}: {} not followed ({}{}): the moves within are read once, in the order \
                 written",
                found[0].0,
                crate::words::counted(found.len(), "condition, loop or jump statement"),
                shown.join(", "),
                if more > 0 {
                    format!(" and {more} more")
                } else {
                    String::new()
                }
            ),
        );
    }
}

/// A syntax error: file, line, column and what was expected.
pub fn syntax(file: &str, line: usize, col: usize, message: impl std::fmt::Display) -> PointsError {
    PointsError::At {
        file: file.to_string(),
        line,
        message: format!("column {col}: {message}"),
    }
}

/// A file-wide error.
pub fn whole(file: &str, message: impl Into<String>) -> PointsError {
    PointsError::File {
        file: file.to_string(),
        message: message.into(),
    }
}

/// Reads the part file at `path` in its format (`--format`, else its extension, else CSV).
pub fn load(path: &Path, tip: ToolTip, opts: &ReadOptions) -> Result<LoadedPoints, PointsError> {
    let file = path.display().to_string();
    let bytes = crate::io::input_file::read_capped(path, crate::io::input_file::POINTS_CAP)
        .map_err(|message| whole(&file, message))?;
    let format = opts
        .format
        .or_else(|| Format::of_path(path))
        .unwrap_or(Format::Csv);
    if format == Format::Csv {
        return points_csv::parse(&file, &bytes, tip);
    }
    let text = text_of(&file, &bytes)?;
    let program = match format {
        Format::Csv => unreachable!("read above"),
        Format::Pdl2 => pdl2::read(&file, &text, &sibling(path, "var"), opts)?,
        Format::Rapid => rapid::read(&file, &text, opts)?,
        Format::Krl => krl::read(&file, &text, &sibling(path, "dat"), opts)?,
        Format::Tp => tp::read(&file, &text, opts)?,
        Format::Gcode => gcode::read(&file, &text, opts)?,
    };
    program.into_part(tip)
}

/// Parses program text already in memory (the tests' round trips, the window's drop).
pub fn parse(
    file: &str,
    text: &str,
    companion: Option<(&str, &str)>,
    tip: ToolTip,
    opts: &ReadOptions,
) -> Result<LoadedPoints, PointsError> {
    let format = opts
        .format
        .or_else(|| Format::of_path(Path::new(file)))
        .unwrap_or(Format::Csv);
    let companion = companion.map(|(f, t)| (f.to_string(), t.to_string()));
    let program = match format {
        Format::Csv => return points_csv::parse(file, text.as_bytes(), tip),
        Format::Pdl2 => pdl2::read(file, text, &companion, opts)?,
        Format::Rapid => rapid::read(file, text, opts)?,
        Format::Krl => krl::read(file, text, &companion, opts)?,
        Format::Tp => tp::read(file, text, opts)?,
        Format::Gcode => gcode::read(file, text, opts)?,
    };
    program.into_part(tip)
}

/// The file beside `path` with extension `ext` (a KRL `.dat`, a PDL2 `.var`), if it is
/// there and readable as text: `(name, text)`.
fn sibling(path: &Path, ext: &str) -> Option<(String, String)> {
    let candidates = [ext.to_string(), ext.to_ascii_uppercase()];
    candidates.iter().find_map(|e| {
        let p = path.with_extension(e);
        let bytes =
            crate::io::input_file::read_capped(&p, crate::io::input_file::POINTS_CAP).ok()?;
        let text = String::from_utf8(bytes).ok()?;
        Some((p.display().to_string(), text))
    })
}

/// The file as text: UTF-8, or Latin-1 as older controllers write (every byte a char);
/// a NUL byte is refused (a binary file: a compiled `.cod`, a `.tp`).
fn text_of(file: &str, bytes: &[u8]) -> Result<String, PointsError> {
    if let Some(at) = bytes.iter().position(|b| *b == 0) {
        let line = 1 + bytes[..at].iter().filter(|b| **b == b'\n').count();
        return Err(PointsError::At {
            file: file.into(),
            line,
            message: "not a text file (contains a NUL byte): a compiled program? give its \
                      text form"
                .into(),
        });
    }
    let text = match std::str::from_utf8(bytes) {
        Ok(t) => t.to_string(),
        Err(_) => bytes.iter().map(|b| char::from(*b)).collect(),
    };
    Ok(text.strip_prefix('\u{feff}').unwrap_or(&text).to_string())
}

/// The standard rule for a blend given as a share (Fanuc `CNTn`, PDL2 `$FLY_PER`): the
/// share of half the shorter of the two segments that meet at the point. An estimate: the
/// controllers' own rounding depends on the speed and the acceleration.
pub fn share_blend(share: f64, prev: [f64; 3], at: [f64; 3], next: Option<[f64; 3]>) -> f64 {
    let d = |a: [f64; 3], b: [f64; 3]| crate::planner::via_points::dist(a, b);
    let half = match next {
        Some(n) => d(prev, at).min(d(at, n)) / 2.0,
        None => 0.0,
    };
    share.clamp(0.0, 1.0) * half
}

impl Program {
    /// The via-points: approach and retract left out, joint moves between Cartesian moves
    /// made straight moves in a zone, each step a row as the via-point CSV says it.
    pub fn into_part(self, tip: ToolTip) -> Result<LoadedPoints, PointsError> {
        let mut warnings = self.warnings.clone();
        gather_controls(&mut warnings);
        if !self.other_routines.is_empty() {
            let n = self.other_routines.len();
            let shown = self.other_routines[..n.min(8)].join(", ");
            warnings.push(format!(
                "{}: planned routine {}; the others ({shown}{}) are not (--routine NAME)",
                self.file,
                self.routine,
                if n > 8 {
                    format!(" and {} more", n - 8)
                } else {
                    String::new()
                }
            ));
        }
        let (steps, zoned) = self.cartesian(&mut warnings)?;
        let rows = rows_of(&steps, &zoned, &self.file, &mut warnings);
        let normals = matches!(steps[0].orient, Orient::Normal(_));
        let lines: Vec<usize> = steps.iter().map(|s| s.line).collect();
        let mut part = points_csv::assemble(&self.file, rows, lines, normals, tip)?;
        part.warnings.splice(0..0, warnings);
        part.frames = self.frames;
        Ok(part)
    }

    /// The steps without the approach and the retract; the joint moves between made
    /// lines in a zone (each step's flag: in a re-orientation zone). Refuses a program
    /// with no Cartesian move, saying what it holds.
    fn cartesian(&self, warnings: &mut Vec<String>) -> Result<(Vec<Step>, Vec<bool>), PointsError> {
        let is_cart = |s: &Step| s.kind != Kind::Joint;
        let Some(first) = self.steps.iter().position(is_cart) else {
            return Err(whole(
                &self.file,
                format!(
                    "routine {} has no Cartesian move to plan ({}){}",
                    self.routine,
                    crate::words::counted(self.steps.len(), "joint move"),
                    match warnings.len() {
                        0 => String::new(),
                        n @ 1..=3 => format!("; {}", warnings[..n].join("; ")),
                        n => format!("; {}; and {} more notes", warnings[..3].join("; "), n - 3),
                    }
                ),
            ));
        };
        let last = self.steps.iter().rposition(is_cart).unwrap_or(first);
        // The point the first Cartesian move starts from is where the approach ends.
        let start = first.saturating_sub(1);
        let listed = |range: &[Step]| {
            range
                .iter()
                .map(|s| format!("{} (line {})", s.label, s.line))
                .collect::<Vec<_>>()
                .join(", ")
        };
        if start > 0 {
            warnings.push(format!(
                "{}: the approach is left out: {}",
                self.file,
                listed(&self.steps[..start])
            ));
        }
        if last + 1 < self.steps.len() {
            warnings.push(format!(
                "{}: the retract is left out: {}",
                self.file,
                listed(&self.steps[last + 1..])
            ));
        }
        let mut steps = self.steps[start..=last].to_vec();
        let mut zoned = vec![false; steps.len()];
        for i in 1..steps.len() {
            let s = &mut steps[i];
            if s.kind == Kind::Joint {
                warnings.push(format!(
                    "{}:{}: the joint move to {} is planned as a straight move in a \
                     re-orientation zone",
                    self.file, s.line, s.label
                ));
                s.kind = Kind::Line;
                // The zone spans the move: from the point it leaves to the one it reaches.
                zoned[i - 1] = true;
                zoned[i] = true;
            }
        }
        if steps.len() == 1 {
            return Err(whole(
                &self.file,
                format!(
                    "routine {} reaches one point: nothing to plan",
                    self.routine
                ),
            ));
        }
        Ok((steps, zoned))
    }
}

/// The CSV rows of `steps`: the speed of the move arriving at a point on the row before;
/// a blend larger than half a neighbouring segment reduced to it (as the controllers do),
/// a speed beyond pathtune's range held at its end, each said once.
fn rows_of(
    steps: &[Step],
    zoned: &[bool],
    file: &str,
    warnings: &mut Vec<String>,
) -> Vec<points_csv::Row> {
    let (lo, hi) = crate::planner::params::SPEED_RANGE_MM_S;
    let mut clamped_speeds = Vec::new();
    let mut reduced = 0;
    let d = |a: &Step, b: &Step| crate::planner::via_points::dist(a.pos_mm, b.pos_mm);
    let mut rows = Vec::with_capacity(steps.len());
    for (i, s) in steps.iter().enumerate() {
        let arriving = steps.get(i + 1).and_then(|n| n.speed_mm_s).map(|v| {
            if !(lo..=hi).contains(&v) {
                clamped_speeds.push(format!("line {}: {v} mm/s", steps[i + 1].line));
            }
            v.clamp(lo, hi)
        });
        let half = [i.checked_sub(1).map(|p| &steps[p]), steps.get(i + 1)]
            .into_iter()
            .flatten()
            .map(|n| d(n, s) / 2.0)
            .fold(f64::INFINITY, f64::min);
        let blend_mm = s.blend_mm.map(|b| {
            let cap = half.min(crate::planner::via_points::BLEND_RANGE_MM.1);
            if b > cap {
                reduced += 1;
            }
            b.min(cap)
        });
        let values = match s.orient {
            Orient::Quat(q) => vec![
                s.pos_mm[0],
                s.pos_mm[1],
                s.pos_mm[2],
                q[0],
                q[1],
                q[2],
                q[3],
            ],
            Orient::Normal(n) => vec![s.pos_mm[0], s.pos_mm[1], s.pos_mm[2], n[0], n[1], n[2]],
        };
        let moves = match s.kind {
            Kind::Line | Kind::Joint => Move::Line,
            Kind::ArcVia | Kind::ArcEnd => Move::Circular,
            Kind::Spline => Move::Smooth,
        };
        rows.push(points_csv::Row {
            values,
            region: if zoned[i] {
                Region::Reorient
            } else {
                Region::Tech
            },
            speed_mm_s: arriving,
            moves: if i == 0 { Move::Smooth } else { moves },
            blend_mm,
        });
    }
    if !clamped_speeds.is_empty() {
        warnings.push(format!(
            "{file}: speeds outside pathtune's {lo}..{hi} mm/s are held at its ends: {}",
            clamped_speeds.join(", ")
        ));
    }
    if reduced > 0 {
        warnings.push(format!(
            "{file}: {} larger than half a neighbouring segment reduced to it, as the \
             controller does",
            crate::words::counted(reduced, "blend")
        ));
    }
    rows
}

/// The unit quaternion `[w, x, y, z]` of R = Rz(z) Ry(y) Rx(x), degrees (KUKA's A, B, C;
/// Fanuc's R, P, W).
pub fn quat_zyx_deg(z: f64, y: f64, x: f64) -> [f64; 4] {
    let r = nalgebra::Rotation3::from_euler_angles(x.to_radians(), y.to_radians(), z.to_radians());
    quat_of(&r)
}

/// The unit quaternion of Comau's R = Rz(a) Ry(e) Rz(r), degrees.
pub fn quat_zyz_deg(zyz: [f64; 3]) -> [f64; 4] {
    let m = crate::frames::euler::matrix_from_zyz(zyz.map(f64::to_radians));
    let r = nalgebra::Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_fn(|i, j| m[i][j]));
    quat_of(&r)
}

fn quat_of(r: &nalgebra::Rotation3<f64>) -> [f64; 4] {
    let q = nalgebra::UnitQuaternion::from_rotation_matrix(r);
    [q.w, q.i, q.j, q.k]
}

/// A frame given by a position and a quaternion, as a Comau POS.
pub fn pos_of(p: [f64; 3], q: [f64; 4]) -> Pos {
    crate::frames::pose::to_pos(&crate::frames::pose::from_quat(p, unit(q)))
}

/// `q` normalised (programs round their quaternions to a few digits); a zero one is the
/// identity.
pub fn unit(q: [f64; 4]) -> [f64; 4] {
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    if n > 0.0 && n.is_finite() {
        q.map(|v| v / n)
    } else {
        [1.0, 0.0, 0.0, 0.0]
    }
}

/// The most statements a routine's calls may unfold into.
pub const MAX_STATEMENTS: usize = 200_000;

/// The calls a reader follows: none into a routine already being read (recursion is not
/// static), and at most [`MAX_STATEMENTS`] statements in all however the calls unfold (a
/// routine that calls another twice, sixteen deep, is 65 536 calls).
#[derive(Clone, Debug, Default)]
pub struct Calls {
    stack: Vec<usize>,
    statements: usize,
}

impl Calls {
    /// Enters routine `i`: false where it is already being read.
    pub fn enter(&mut self, i: usize) -> bool {
        if self.stack.contains(&i) {
            return false;
        }
        self.stack.push(i);
        true
    }

    pub fn leave(&mut self) {
        self.stack.pop();
    }

    /// Counts a statement read; an error once the calls unfold into too many.
    pub fn count(&mut self, file: &str) -> Result<(), PointsError> {
        self.statements += 1;
        if self.statements > MAX_STATEMENTS {
            return Err(whole(
                file,
                format!(
                    "the routine's calls unfold into more than {MAX_STATEMENTS} statements: \
                     too many to read statically"
                ),
            ));
        }
        Ok(())
    }
}

/// The warning for a call of a routine already being read.
pub fn recursion(file: &str, name: &str) -> String {
    format!("{file}: {name} calls itself (through its calls): the inner call is not followed")
}

/// Whether `steps` hold something to plan: a Cartesian move from a known point.
pub fn plannable(steps: &[Step]) -> bool {
    steps.len() >= 2 && steps.iter().skip(1).any(|s| s.kind != Kind::Joint)
}

/// The routine to plan: the one asked (`--routine`, any case), else `MAIN`, else the
/// first that `has_moves`; an asked one the file lacks is an error listing those it has.
pub fn pick_routine(
    file: &str,
    names: &[String],
    asked: Option<&str>,
    has_moves: impl Fn(usize) -> bool,
) -> Result<usize, PointsError> {
    if names.is_empty() {
        return Err(whole(file, "no routine in the file"));
    }
    if let Some(a) = asked {
        return names
            .iter()
            .position(|n| n.eq_ignore_ascii_case(a))
            .ok_or_else(|| {
                whole(
                    file,
                    format!(
                        "--routine {a}: no such routine; the file has {}",
                        names.join(", ")
                    ),
                )
            });
    }
    Ok(names
        .iter()
        .position(|n| n == "MAIN")
        .or_else(|| (0..names.len()).find(|&i| has_moves(i)))
        .unwrap_or(0))
}
