//! The via-point CSV (docs/files.md, "The via-point CSV"), in two forms, positions in mm, `#` starts a
//! comment line, the region column optional (default `tech`):
//!
//! - `x,y,z,qw,qx,qy,qz[,region]`: the tool quaternion at each via-point;
//! - `x,y,z,nx,ny,nz[,region]`: the outward surface normal, as CAD/CAM and RoboDK curve
//!   exports give a seam; the tool frame follows from it and the path's tangent
//!   ([`crate::frames::normal`]), tipped by a [`ToolTip`].
//!
//! Errors are `FILE:LINE: message` naming the column.
//!
//! Split by hand rather than with the `csv` crate: the format has no quoting, and the crate
//! miscounts line numbers after `#` comment lines, which every error here must name exactly.

use std::path::Path;

use crate::frames::normal;
use crate::planner::via_points::BLEND_RANGE_MM;
use crate::planner::{Move, PlanError, Region, ViaPoint, ViaPoints};

/// The columns of the quaternion form, in order; the last is optional.
pub const COLUMNS: [&str; 8] = ["x", "y", "z", "qw", "qx", "qy", "qz", "region"];
/// The columns of the normal form, in order; the last is optional.
pub const NORMAL_COLUMNS: [&str; 7] = ["x", "y", "z", "nx", "ny", "nz", "region"];
/// The optional column of a process speed from a via-point on, mm/s (empty: the speed
/// before goes on); after the form's columns, before or after `region`.
pub const SPEED_COLUMN: &str = "speed_mm_s";
/// The optional column of how the path reaches a via-point: `S` (the spline, the default),
/// `L` (a line from the point before), `C` on two rows in a row (an arc from the point
/// before through the first to the second); empty: `S`.
pub const MOVE_COLUMN: &str = "move";
/// The optional column of how far the path may pass from a via-point's corner, mm (`0`:
/// through it, `fine`); empty: the planner's rounding within half the tolerance.
pub const BLEND_COLUMN: &str = "blend_mm";
/// The columns that may follow a form's, in any order, each optional.
pub const OPTIONAL_COLUMNS: [&str; 4] = ["region", SPEED_COLUMN, MOVE_COLUMN, BLEND_COLUMN];

/// A part whose positions span less than this, mm, is taken for one given in metres.
pub const SMALL_PART_MM: f64 = 10.0;

/// A bad via-point file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PointsError {
    #[error("{file}:{line}: {message}")]
    At {
        file: String,
        line: usize,
        message: String,
    },
    #[error("{file}: {message}")]
    File { file: String, message: String },
}

/// The largest |lead| and |tilt|, degrees: beyond it the tool lies along the surface.
pub const TIP_LIMIT_DEG: f64 = 80.0;

/// How far a tool set from normals tips from the normal, degrees: the lead about its y
/// axis, the tilt about its x axis ([`crate::frames::normal`]).
#[derive(Clone, Copy, Debug, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct ToolTip {
    pub lead_deg: f64,
    pub tilt_deg: f64,
    /// The tool's spin about its z axis ([`normal::Spin`]; steady by default).
    #[serde(default)]
    pub spin: normal::Spin,
}

impl ToolTip {
    /// Both angles within [`TIP_LIMIT_DEG`]; the error names the option and its range.
    pub fn check(&self) -> Result<(), String> {
        for (name, v) in [("--lead-deg", self.lead_deg), ("--tilt-deg", self.tilt_deg)] {
            if v.is_nan() || v.abs() > TIP_LIMIT_DEG {
                return Err(format!(
                    "{name} {v} is outside -{TIP_LIMIT_DEG}..{TIP_LIMIT_DEG} deg"
                ));
            }
        }
        Ok(())
    }
}

/// Via-points with where they came from.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedPoints {
    /// What the reader noticed and did not refuse, each naming the file (and line): a
    /// repeated point dropped, a part so small its unit looks like metres.
    pub warnings: Vec<String>,
    /// File name as the user gave it (or a label for the embedded hood).
    pub name: String,
    pub via: ViaPoints,
    /// Line of each via-point in the file, 1-based.
    pub lines: Vec<usize>,
    /// The surface normals, for a file in the normal form: the quaternions of `via` were
    /// made from them with `tip`.
    pub normals: Option<Vec<[f64; 3]>>,
    pub tip: ToolTip,
    /// The frames a robot program gives (its tool, work object, base), with their source;
    /// none for a via-point CSV.
    pub frames: crate::io::part_frames::Frames,
}

impl LoadedPoints {
    /// A plan error about this part, with `FILE:LINE` where it names a via-point.
    pub fn describe(&self, err: &PlanError) -> String {
        match err {
            PlanError::ViaPoint { index, message } => {
                let line = self.lines.get(*index).copied().unwrap_or(0);
                format!("{}:{line}: {message}", self.name)
            }
            PlanError::Segment { index, message } => {
                let line = |i: usize| self.lines.get(i).copied().unwrap_or(0);
                format!(
                    "{}: lines {}-{}: {message}",
                    self.name,
                    line(*index),
                    line(index + 1)
                )
            }
            other => format!("{}: {other}", self.name),
        }
    }

    /// The same part with new regions, one a via-point (the window's zone editing).
    pub fn with_regions(&self, regions: &[Region]) -> LoadedPoints {
        let points = self
            .via
            .points()
            .iter()
            .zip(regions)
            .map(|(p, r)| ViaPoint { region: *r, ..*p })
            .collect();
        let via = self
            .via
            .with_points(points)
            .expect("only the regions changed");
        LoadedPoints {
            via,
            ..self.clone()
        }
    }

    /// The same part reached by `moves`, one a via-point; an error names the via-point's
    /// line (a lone `C`, an arc through three points on a line).
    pub fn with_moves(&self, moves: Vec<Move>) -> Result<LoadedPoints, PointsError> {
        let via = self
            .via
            .clone()
            .with_moves(moves)
            .map_err(|e| error_at(&self.name, &self.lines, e))?;
        Ok(LoadedPoints {
            via,
            ..self.clone()
        })
    }

    /// The same part with each tool's spin about its own z axis chosen by `spin` (its z
    /// axes kept): `--free-spin` for a part given by quaternions.
    pub fn free_spin(&self, spin: normal::Spin) -> LoadedPoints {
        let quats: Vec<[f64; 4]> = self.via.points().iter().map(|p| p.quat).collect();
        let spun: Vec<[f64; 4]> = match spin {
            normal::Spin::Steady | normal::Spin::Robot => normal::steady(&quats),
            // x along the path: the tool of a surface whose outward normal is -z.
            normal::Spin::Tangent => {
                let pos: Vec<[f64; 3]> = self.via.points().iter().map(|p| p.pos_mm).collect();
                normal::tangents(&pos)
                    .iter()
                    .zip(&quats)
                    .map(|(t, q)| {
                        let z = normal::z_axis(*q);
                        normal::tool_quaternion(*t, [-z[0], -z[1], -z[2]], 0.0, 0.0).unwrap_or(*q)
                    })
                    .collect()
            }
        };
        let via = self.via.with_quats(spun).expect("only the spins changed");
        LoadedPoints {
            via,
            ..self.clone()
        }
    }

    /// The same part with its tool tipped by `tip`; a part in the quaternion form has no
    /// normals to tip, and is returned as it is.
    pub fn tipped(&self, tip: ToolTip) -> Result<LoadedPoints, PointsError> {
        let Some(normals) = &self.normals else {
            return Ok(self.clone());
        };
        let at = |i: usize, message: String| PointsError::At {
            file: self.name.clone(),
            line: self.lines[i],
            message,
        };
        let pos: Vec<[f64; 3]> = self.via.points().iter().map(|p| p.pos_mm).collect();
        let quats = tool_from_normals(&pos, normals, tip).map_err(|(i, m)| at(i, m))?;
        let via = self
            .via
            .with_quats(quats)
            .map_err(|e| error_at(&self.name, &self.lines, e))?;
        Ok(LoadedPoints {
            via,
            tip,
            ..self.clone()
        })
    }

    /// The part as CSV text, in the form it was read (normals stay normals), with the
    /// regions it has now and its via-points' speeds: what **Save part...** writes.
    pub fn to_csv(&self) -> String {
        let mut out = String::from("# saved by pathtune\n");
        let points = self.via.points();
        let speeds = self.via.speeds();
        out += &match &self.normals {
            Some(_) => NORMAL_COLUMNS.join(","),
            None => COLUMNS.join(","),
        };
        let (moves, blends) = (self.via.moves(), self.via.blends());
        for (given, name) in [
            (!speeds.is_empty(), SPEED_COLUMN),
            (!moves.is_empty(), MOVE_COLUMN),
            (!blends.is_empty(), BLEND_COLUMN),
        ] {
            if given {
                out += &format!(",{name}");
            }
        }
        out.push('\n');
        for (i, p) in points.iter().enumerate() {
            let [x, y, z] = p.pos_mm;
            let r = p.region.as_str();
            out += &match &self.normals {
                Some(normals) => {
                    let [nx, ny, nz] = normals[i];
                    format!("{x},{y},{z},{nx},{ny},{nz},{r}")
                }
                None => {
                    let [w, qx, qy, qz] = p.quat;
                    format!("{x},{y},{z},{w},{qx},{qy},{qz},{r}")
                }
            };
            if let Some(speed) = speeds.get(i) {
                out += &speed.map_or(",".to_string(), |v| format!(",{v}"));
            }
            if let Some(m) = moves.get(i) {
                out += &format!(",{}", m.letter());
            }
            if let Some(blend) = blends.get(i) {
                out += &blend.map_or(",".to_string(), |v| format!(",{v}"));
            }
            out.push('\n');
        }
        out
    }
}

/// The tool quaternion of every via-point from its normal; an error names the via-point.
fn tool_from_normals(
    pos: &[[f64; 3]],
    normals: &[[f64; 3]],
    tip: ToolTip,
) -> Result<Vec<[f64; 4]>, (usize, String)> {
    let (lead, tilt) = (tip.lead_deg.to_radians(), tip.tilt_deg.to_radians());
    let tangents = normal::tangents(pos);
    let along = |i: usize, t: [f64; 3]| {
        normal::tool_quaternion(t, normals[i], lead, tilt)
            .map_err(|e| (i, format!("columns nx,ny,nz: {e}")))
    };
    match tip.spin {
        normal::Spin::Tangent => (0..pos.len()).map(|i| along(i, tangents[i])).collect(),
        // Only the first x is read from a tangent: where the path runs along the normal (a
        // plunge, a lift), the last tangent across its normal serves (the first one, before
        // it; an axis across the normal, on a path that never leaves it).
        // The robot's spin turns the steady frame (`crate::robot::spin`, with a robot).
        normal::Spin::Steady | normal::Spin::Robot => {
            let across = |i: usize| along(i, tangents[i]).is_ok();
            let mut last = (0..pos.len()).find(|&i| across(i));
            let quats = (0..pos.len())
                .map(|i| {
                    if across(i) {
                        last = Some(i);
                    }
                    match last {
                        Some(j) => along(i, tangents[j]),
                        None => Err((i, String::new())),
                    }
                    .or_else(|_| along(i, least_aligned(normals[i])))
                })
                .collect::<Result<Vec<_>, _>>()?;
            Ok(normal::steady(&quats))
        }
    }
}

/// The coordinate axis least aligned with `n`: one across it, whatever it is.
fn least_aligned(n: [f64; 3]) -> [f64; 3] {
    let c = (0..3)
        .min_by(|&a, &b| n[a].abs().total_cmp(&n[b].abs()))
        .unwrap_or(0);
    std::array::from_fn(|k| f64::from(u8::from(k == c)))
}

/// `field` cut to about 80 characters for a message (a 10 MB field must not reach stderr).
fn clip(field: &str) -> String {
    const KEEP: usize = 80;
    match field.char_indices().nth(KEEP) {
        Some((at, _)) => format!("{}... ({} bytes)", &field[..at], field.len()),
        None => field.to_string(),
    }
}

/// Reads and parses a via-point file; a file in the normal form is tipped by `tip`.
pub fn load(path: &Path, tip: ToolTip) -> Result<LoadedPoints, PointsError> {
    let file = path.display().to_string();
    let bytes = crate::io::input_file::read_capped(path, crate::io::input_file::POINTS_CAP)
        .map_err(|message| PointsError::File {
            file: file.clone(),
            message,
        })?;
    parse(&file, &bytes, tip)
}

/// The file's columns: which form, and where its optional columns are.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Layout {
    /// The form's columns, `region` last.
    names: &'static [&'static str],
    ncols: usize,
    region: Option<usize>,
    speed: Option<usize>,
    moves: Option<usize>,
    blend: Option<usize>,
}

impl Layout {
    fn normal(&self) -> bool {
        self.names[3] == "nx"
    }

    /// The numbers every row has: the form's columns but `region`.
    fn numbers(&self) -> usize {
        self.names.len() - 1
    }

    /// The layout a header line names: one of the two forms' columns in order, then
    /// `region` and `speed_mm_s` in either order, each optional; or what is wrong with it.
    fn of(record: &[&str]) -> Result<Layout, String> {
        let names: Vec<String> = record.iter().map(|f| f.to_ascii_lowercase()).collect();
        let form = [&COLUMNS[..], &NORMAL_COLUMNS[..]]
            .into_iter()
            .find(|form| {
                let n = form.len() - 1;
                names.len() >= n && names[..n] == form[..n]
            })
            .ok_or_else(|| {
                format!(
                    "expected the header `{}` or `{}` ({} optional), found `{}`",
                    COLUMNS.join(","),
                    NORMAL_COLUMNS.join(","),
                    OPTIONAL_COLUMNS.join(", "),
                    clip(&names.join(","))
                )
            })?;
        let mut layout = Layout {
            names: form,
            ncols: names.len(),
            region: None,
            speed: None,
            moves: None,
            blend: None,
        };
        for (i, name) in names.iter().enumerate().skip(form.len() - 1) {
            let slot = match name.as_str() {
                "region" => &mut layout.region,
                SPEED_COLUMN => &mut layout.speed,
                MOVE_COLUMN => &mut layout.moves,
                BLEND_COLUMN => &mut layout.blend,
                other => {
                    return Err(format!(
                        "header: unknown column `{}` (after the positions and orientations \
                         only {} may follow)",
                        clip(other),
                        OPTIONAL_COLUMNS.map(|c| format!("`{c}`")).join(", ")
                    ));
                }
            };
            if slot.replace(i).is_some() {
                return Err(format!("header: column `{name}` given twice"));
            }
        }
        Ok(layout)
    }
}

/// One data line: the numbers before the optional columns (x, y, z and the quaternion or
/// the normal), the region, the speed, the move and the blend; the program readers
/// ([`crate::io::program`]) make these too.
pub struct Row {
    pub values: Vec<f64>,
    pub region: Region,
    pub speed_mm_s: Option<f64>,
    pub moves: Move,
    pub blend_mm: Option<f64>,
}

/// `bytes` as text, or the line of the first byte that is not.
fn text_of<'a>(
    bytes: &'a [u8],
    at: &dyn Fn(usize, String) -> PointsError,
) -> Result<&'a str, PointsError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = 1 + bytes[..e.valid_up_to()]
            .iter()
            .filter(|b| **b == b'\n')
            .count();
        at(line, "not a text file (invalid UTF-8)".into())
    })?;
    // Spreadsheets on Windows start UTF-8 CSV with a byte-order mark.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if let Some(pos) = text.find('\0') {
        let line = 1 + text[..pos].matches('\n').count();
        return Err(at(line, "not a text file (contains a NUL byte)".into()));
    }
    Ok(text)
}

/// A finite number from a field; the error names its column.
fn number(field: &str, name: &str) -> Result<f64, String> {
    let value: f64 = field
        .parse()
        .map_err(|_| format!("column {name}: `{}` is not a number", clip(field)))?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(format!(
            "column {name}: `{}` is not a finite number",
            clip(field)
        ))
    }
}

/// The numbers, region and speed of one data line; errors name the column.
fn row(layout: Layout, record: &[&str]) -> Result<Row, String> {
    let ncols = layout.ncols;
    if record.len() != ncols {
        let what = if record.len() < ncols {
            "missing"
        } else {
            "extra"
        };
        return Err(format!(
            "{what} columns: {} fields, the header has {ncols}",
            record.len()
        ));
    }
    let numbers = layout.numbers();
    let mut values = Vec::with_capacity(numbers);
    for (field, name) in record.iter().zip(&layout.names[..numbers]) {
        values.push(number(field, name)?);
    }
    let region = match layout.region.map(|i| record[i].to_ascii_lowercase()) {
        None => Region::Tech,
        Some(r) => match r.as_str() {
            "" | "tech" => Region::Tech,
            "reorient" => Region::Reorient,
            other => {
                return Err(format!(
                    "column region: `{}` is not `tech` or `reorient`",
                    clip(other)
                ));
            }
        },
    };
    let speed_mm_s = match layout.speed.map(|i| record[i]) {
        None | Some("") => None,
        Some(field) => {
            let v = number(field, SPEED_COLUMN)?;
            let (lo, hi) = crate::planner::params::SPEED_RANGE_MM_S;
            if !(lo..=hi).contains(&v) {
                return Err(format!(
                    "column {SPEED_COLUMN}: {v} mm/s is outside its valid range {lo}..{hi} mm/s"
                ));
            }
            Some(v)
        }
    };
    let moves = match layout.moves.map(|i| record[i]) {
        None | Some("") => Move::Smooth,
        Some(field) => Move::of_letter(field).ok_or_else(|| {
            format!(
                "column {MOVE_COLUMN}: `{}` is not S (spline), L (line) or C (arc)",
                clip(field)
            )
        })?,
    };
    let blend_mm = match layout.blend.map(|i| record[i]) {
        None | Some("") => None,
        Some(field) => {
            let v = number(field, BLEND_COLUMN)?;
            let (lo, hi) = BLEND_RANGE_MM;
            if !(lo..=hi).contains(&v) {
                return Err(format!(
                    "column {BLEND_COLUMN}: {v} mm is outside its valid range {lo}..{hi} mm"
                ));
            }
            Some(v)
        }
    };
    if !layout.normal() && values[3..].iter().all(|q| *q == 0.0) {
        return Err("columns qw,qx,qy,qz: the quaternion is zero".into());
    }
    Ok(Row {
        values,
        region,
        speed_mm_s,
        moves,
        blend_mm,
    })
}

/// Drops each row at the position of the row before it (within
/// [`crate::planner::via_points::MIN_SPACING_MM`]): robot programs repeat a point for a
/// dwell or a turn in place, which a path parameterised by its arc cannot hold. Returns a
/// warning for each, naming its line.
fn drop_repeats(file: &str, rows: &mut Vec<Row>, lines: &mut Vec<usize>) -> Vec<String> {
    let mut warnings = Vec::new();
    let mut kept_rows: Vec<Row> = Vec::with_capacity(rows.len());
    let mut kept_lines: Vec<usize> = Vec::with_capacity(lines.len());
    for (r, line) in rows.drain(..).zip(lines.drain(..)) {
        let position = |r: &Row| [r.values[0], r.values[1], r.values[2]];
        if let (Some(p), Some(kept)) = (kept_rows.last(), kept_lines.last()) {
            let d = crate::planner::via_points::dist(position(p), position(&r));
            if d < crate::planner::via_points::MIN_SPACING_MM {
                warnings.push(format!(
                    "{file}:{line}: the position of line {kept} again (a dwell or a turn in \
                     place): dropped, the path keeps line {kept}'s point"
                ));
                continue;
            }
        }
        kept_rows.push(r);
        kept_lines.push(line);
    }
    *rows = kept_rows;
    *lines = kept_lines;
    warnings
}

/// A warning when the part spans less than [`SMALL_PART_MM`]: positions in metres read as
/// millimetres make a seam of a few millimetres, planned at absurd turning rates.
fn size_warning(file: &str, rows: &[Row]) -> Option<String> {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for r in rows {
        for c in 0..3 {
            lo[c] = lo[c].min(r.values[c]);
            hi[c] = hi[c].max(r.values[c]);
        }
    }
    let span = crate::planner::via_points::dist(lo, hi);
    (span.is_finite() && span < SMALL_PART_MM).then(|| {
        format!(
            "{file}: the part spans only {span:.3} mm: pathtune reads positions in \
             millimetres; if these are metres, multiply them by 1000"
        )
    })
}

/// Parses via-point CSV text; `file` names it in errors, `tip` tips a tool set from normals.
pub fn parse(file: &str, bytes: &[u8], tip: ToolTip) -> Result<LoadedPoints, PointsError> {
    let at = |line: usize, message: String| PointsError::At {
        file: file.to_string(),
        line,
        message,
    };
    let text = text_of(bytes, &at)?;
    let mut layout: Option<Layout> = None;
    let mut rows = Vec::new();
    let mut lines = Vec::new();
    for (index, raw_line) in text.lines().enumerate() {
        let line = index + 1;
        let trimmed = raw_line.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let record: Vec<&str> = trimmed.split(',').map(str::trim).collect();
        let Some(layout) = layout else {
            layout = Some(Layout::of(&record).map_err(|m| at(line, m))?);
            continue;
        };
        rows.push(row(layout, &record).map_err(|m| at(line, m))?);
        lines.push(line);
    }
    let Some(layout) = layout else {
        return Err(PointsError::File {
            file: file.into(),
            message: "empty: no header and no via-points".into(),
        });
    };
    assemble(file, rows, lines, layout.normal(), tip)
}

/// The part of `rows` (each read at its line of `file`; in the normal form when `normals`):
/// repeats dropped, the via-points checked, the tool tipped by `tip` from normals.
pub fn assemble(
    file: &str,
    mut rows: Vec<Row>,
    mut lines: Vec<usize>,
    normals: bool,
    tip: ToolTip,
) -> Result<LoadedPoints, PointsError> {
    let mut warnings = drop_repeats(file, &mut rows, &mut lines);
    warnings.extend(size_warning(file, &rows));
    let speeds: Vec<Option<f64>> = rows.iter().map(|r| r.speed_mm_s).collect();
    let moves: Vec<Move> = rows.iter().map(|r| r.moves).collect();
    let blends: Vec<Option<f64>> = rows.iter().map(|r| r.blend_mm).collect();
    let point = |r: &Row, quat: [f64; 4]| ViaPoint {
        pos_mm: [r.values[0], r.values[1], r.values[2]],
        quat,
        region: r.region,
    };
    let (quats, normals) = if normals {
        // Identity for now: the positions are checked (count, spacing, range) first, as
        // the tangents need them; `tipped` then sets the tool from the normals.
        let normals = rows.iter().map(|r| [r.values[3], r.values[4], r.values[5]]);
        (
            vec![[1.0, 0.0, 0.0, 0.0]; rows.len()],
            Some(normals.collect()),
        )
    } else {
        let quats = rows
            .iter()
            .map(|r| [r.values[3], r.values[4], r.values[5], r.values[6]]);
        (quats.collect(), None)
    };
    let points = rows.iter().zip(quats).map(|(r, q)| point(r, q)).collect();
    let via = ViaPoints::new(points)
        .and_then(|v| v.with_speeds(speeds))
        .and_then(|v| v.with_moves(moves))
        .and_then(|v| v.with_blends(blends))
        .map_err(|e| error_at(file, &lines, e))?;
    let part = LoadedPoints {
        warnings,
        name: file.into(),
        via,
        lines,
        normals,
        tip: ToolTip::default(),
        frames: crate::io::part_frames::Frames::default(),
    };
    part.tipped(tip)
}

/// A via-point error as `FILE:LINE`, another plan error as `FILE`.
fn error_at(file: &str, lines: &[usize], e: PlanError) -> PointsError {
    match e {
        PlanError::ViaPoint { index, message } => PointsError::At {
            file: file.into(),
            line: lines[index],
            message,
        },
        other => PointsError::File {
            file: file.into(),
            message: other.to_string(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = "x,y,z,qw,qx,qy,qz,region\n";

    fn err(text: &str) -> String {
        parse("f.csv", text.as_bytes(), ToolTip::default())
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn parses_comments_regions_and_optional_column() {
        let t = format!(
            "# part\n{HEAD}0,0,0,1,0,0,0,tech\n# mid\n10,0,0,1,0,0,0,reorient\n20,0,0,2,0,0,0,\n"
        );
        let p = parse("f.csv", t.as_bytes(), ToolTip::default()).unwrap();
        assert_eq!(p.via.len(), 3);
        assert_eq!(p.lines, vec![3, 5, 6]);
        assert_eq!(p.via.points()[1].region, Region::Reorient);
        let t = "x,y,z,qw,qx,qy,qz\n0,0,0,1,0,0,0\n1,0,0,1,0,0,0\n2,0,0,1,0,0,0\n";
        assert_eq!(
            parse("f.csv", t.as_bytes(), ToolTip::default())
                .unwrap()
                .via
                .points()[2]
                .region,
            Region::Tech
        );
        // A byte-order mark (as spreadsheets write UTF-8 CSV) is not part of the header.
        let bom = format!("\u{feff}{t}");
        assert_eq!(
            parse("f.csv", bom.as_bytes(), ToolTip::default())
                .unwrap()
                .via
                .len(),
            3
        );
    }

    #[test]
    fn errors_name_file_line_and_column() {
        assert_eq!(
            err(&format!("{HEAD}0,0,0,1,0,0,0,tech\n1,x,0,1,0,0,0,tech\n")),
            "f.csv:3: column y: `x` is not a number"
        );
        assert!(err(&format!("{HEAD}0,0,0,1,0,0,0\n")).starts_with("f.csv:2: missing columns"));
        assert!(
            err(&format!("{HEAD}0,0,0,1,0,0,0,tech,9\n")).starts_with("f.csv:2: extra columns")
        );
        assert!(err(&format!("{HEAD}0,0,NaN,1,0,0,0,tech\n")).starts_with("f.csv:2: column z"));
        assert!(err(&format!("{HEAD}0,0,inf,1,0,0,0,tech\n")).contains("not a finite number"));
        assert!(
            err(&format!("{HEAD}0,0,0,0,0,0,0,tech\n")).contains("f.csv:2: columns qw,qx,qy,qz")
        );
        assert!(err(&format!("{HEAD}0,0,0,1,0,0,0,weld\n")).contains("column region: `weld`"));
        assert!(
            err(&format!("{HEAD}0,0,0,1,0,0,0,tech\n1,0,0,1,0,0,0,tech\n"))
                .contains("too few via-points")
        );
        assert!(err("a,b\n1,2\n").starts_with("f.csv:1: expected the header"));
        assert!(err("").contains("empty"));
        assert!(
            parse("f.csv", &[0x78, 0x2c, 0xff, 0xfe, 0x0a], ToolTip::default())
                .unwrap_err()
                .to_string()
                .contains("not a text file")
        );
        // A repeated point is dropped (with a warning), leaving two.
        assert!(
            err(&format!(
                "{HEAD}0,0,0,1,0,0,0,tech\n0,0,0,1,0,0,0,tech\n5,0,0,1,0,0,0,tech\n"
            ))
            .contains("too few via-points")
        );
    }

    const NORMALS: &str = "x,y,z,nx,ny,nz,region\n";

    /// The tool's z axis of a via-point (its quaternion's third column).
    fn z_axis(q: [f64; 4]) -> [f64; 3] {
        let [w, x, y, z] = q;
        [
            2.0 * (x * z + w * y),
            2.0 * (y * z - w * x),
            1.0 - 2.0 * (x * x + y * y),
        ]
    }

    #[test]
    fn normals_load_with_z_into_the_surface_tipped_by_lead_and_tilt() {
        let t = format!("{NORMALS}0,0,0,0,0,5,tech\n10,0,0,0,0,1,reorient\n20,0,0,0,0,2,\n");
        let p = parse("f.csv", t.as_bytes(), ToolTip::default()).unwrap();
        assert_eq!(p.normals.as_ref().map(Vec::len), Some(3));
        assert_eq!(p.via.points()[1].region, Region::Reorient);
        for v in p.via.points() {
            let z = z_axis(v.quat);
            assert!((z[2] + 1.0).abs() < 1e-12, "{z:?}");
        }
        let tip = ToolTip {
            lead_deg: 20.0,
            ..ToolTip::default()
        };
        let lead = parse("f.csv", t.as_bytes(), tip).unwrap();
        let z = z_axis(lead.via.points()[1].quat);
        assert!((z[0] - 20f64.to_radians().sin()).abs() < 1e-12, "{z:?}");
        // Tipping again from the normals gives the same as reading with the tip.
        assert_eq!(p.tipped(tip).unwrap().via, lead.via);
        // And the part is saved in the form it was read, with its regions.
        let again = parse("f.csv", p.to_csv().as_bytes(), ToolTip::default()).unwrap();
        assert_eq!(again.via, p.via);
        assert_eq!(again.normals, p.normals);
    }

    #[test]
    fn bad_normals_are_refused_with_their_line() {
        let e = |rows: &str| err(&format!("x,y,z,nx,ny,nz\n{rows}"));
        assert_eq!(
            e("0,0,0,0,0,1\n10,0,0,0,0,0\n20,0,0,0,0,1\n"),
            "f.csv:3: columns nx,ny,nz: the normal is zero"
        );
        // With the tool's x along the path, a normal along it leaves no x; steady, x comes
        // from the point before (a plunge along a vertical tool).
        let along = "x,y,z,nx,ny,nz\n0,0,0,0,0,1\n10,0,0,1,0,0.01\n20,0,0,0,0,1\n";
        let tangent = ToolTip {
            spin: normal::Spin::Tangent,
            ..ToolTip::default()
        };
        let e_tangent = parse("f.csv", along.as_bytes(), tangent)
            .unwrap_err()
            .to_string();
        assert!(
            e_tangent.starts_with(
                "f.csv:3: columns nx,ny,nz: the normal is 0.6 deg from the path's tangent"
            ),
            "{e_tangent}"
        );
        assert!(parse("f.csv", along.as_bytes(), ToolTip::default()).is_ok());
        assert_eq!(
            e("0,0,0,0,0,1\n10,0,0,0,nan,1\n20,0,0,0,0,1\n"),
            "f.csv:3: column ny: `nan` is not a finite number"
        );
        assert!(e("0,0,0,0,0,1\n0,0,0,0,0,1\n20,0,0,0,0,1\n").contains("too few via-points"));
        assert!(err("x,y,z,nx,ny\n").contains("expected the header"));
    }

    #[test]
    fn a_quaternion_part_saves_and_reads_back_the_same() {
        let p = crate::io::hood::hood().unwrap();
        let again = parse("f.csv", p.to_csv().as_bytes(), ToolTip::default()).unwrap();
        assert_eq!(again.via, p.via);
        assert!(again.normals.is_none());
    }

    #[test]
    fn a_speed_column_sets_the_process_speed_from_its_via_point_on() {
        let t = "x,y,z,qw,qx,qy,qz,speed_mm_s,region\n\
                 0,0,0,1,0,0,0,150,tech\n10,0,0,1,0,0,0,,tech\n20,0,0,1,0,0,0,40,reorient\n\
                 30,0,0,1,0,0,0,,\n";
        let p = parse("f.csv", t.as_bytes(), ToolTip::default()).unwrap();
        assert_eq!(p.via.speeds(), &[Some(150.0), None, Some(40.0), None]);
        assert_eq!(p.via.points()[2].region, Region::Reorient);
        assert_eq!(p.via.points()[3].region, Region::Tech);
        // Saved and read back, in its own column order.
        let again = parse("f.csv", p.to_csv().as_bytes(), ToolTip::default()).unwrap();
        assert_eq!(again.via, p.via);
        // A tipped or re-marked part keeps its speeds.
        assert_eq!(
            p.with_regions(&[Region::Tech; 4]).via.speeds(),
            p.via.speeds()
        );
        // Without a region column, and with normals.
        let t = "x,y,z,nx,ny,nz,speed_mm_s\n0,0,0,0,0,1,5\n10,0,0,0,0,1,\n20,0,0,0,0,1,8\n";
        let p = parse("f.csv", t.as_bytes(), ToolTip::default()).unwrap();
        assert_eq!(p.via.speeds(), &[Some(5.0), None, Some(8.0)]);
        let tipped = p
            .tipped(ToolTip {
                lead_deg: 10.0,
                ..ToolTip::default()
            })
            .unwrap();
        assert_eq!(tipped.via.speeds(), p.via.speeds());
        assert!(parse("f.csv", p.to_csv().as_bytes(), ToolTip::default()).is_ok());
    }

    #[test]
    fn bad_speeds_and_headers_name_their_line_and_column() {
        let e = |text: &str| err(text);
        assert_eq!(
            e("x,y,z,qw,qx,qy,qz,speed_mm_s\n0,0,0,1,0,0,0,fast\n"),
            "f.csv:2: column speed_mm_s: `fast` is not a number"
        );
        assert_eq!(
            e("x,y,z,qw,qx,qy,qz,speed_mm_s\n0,0,0,1,0,0,0,-3\n"),
            "f.csv:2: column speed_mm_s: -3 mm/s is outside its valid range 0.1..5000 mm/s"
        );
        assert!(
            e("x,y,z,qw,qx,qy,qz,speed\n0,0,0,1,0,0,0,3\n")
                .starts_with("f.csv:1: header: unknown column `speed`")
        );
        assert!(
            e("x,y,z,qw,qx,qy,qz,region,region\n")
                .starts_with("f.csv:1: header: column `region` given twice")
        );
    }

    #[test]
    fn a_repeated_point_is_dropped_with_a_warning_naming_its_line() {
        let t = format!(
            "{HEAD}0,0,0,1,0,0,0,tech\n10,0,0,1,0,0,0,tech\n10,0,0.0001,0,1,0,0,tech\n\
             20,0,0,1,0,0,0,tech\n"
        );
        let p = parse("f.csv", t.as_bytes(), ToolTip::default()).unwrap();
        assert_eq!(p.via.len(), 3);
        assert_eq!(p.lines, vec![2, 3, 5]);
        assert_eq!(p.warnings.len(), 1, "{:?}", p.warnings);
        assert!(
            p.warnings[0].starts_with("f.csv:4: the position of line 3 again"),
            "{}",
            p.warnings[0]
        );
    }

    #[test]
    fn a_part_a_few_millimetres_across_is_taken_for_metres() {
        let t = "x,y,z,qw,qx,qy,qz\n0,0,0,1,0,0,0\n0.9,0,0,1,0,0,0\n1.8,0.1,0,1,0,0,0\n";
        let p = parse("m.csv", t.as_bytes(), ToolTip::default()).unwrap();
        assert_eq!(p.warnings.len(), 1);
        assert!(
            p.warnings[0].starts_with("m.csv: the part spans only 1.80"),
            "{:?}",
            p.warnings
        );
        let hood = crate::io::hood::hood().unwrap();
        assert!(hood.warnings.is_empty(), "{:?}", hood.warnings);
    }

    #[test]
    fn move_and_blend_columns_read_check_and_save_back() {
        let t = "x,y,z,qw,qx,qy,qz,move,blend_mm\n\
                 0,0,0,1,0,0,0,,\n\
                 10,0,0,1,0,0,0,L,0\n\
                 20,10,0,1,0,0,0,c,\n\
                 30,0,0,1,0,0,0,C,5\n";
        let p = parse("f.csv", t.as_bytes(), ToolTip::default()).unwrap();
        use crate::planner::Move::*;
        assert_eq!(p.via.moves(), &[Smooth, Line, Circular, Circular]);
        assert_eq!(p.via.blends(), &[None, Some(0.0), None, Some(5.0)]);
        let again = parse("f.csv", p.to_csv().as_bytes(), ToolTip::default()).unwrap();
        assert_eq!(again.via, p.via);
        let e = |text: &str| {
            parse("f.csv", text.as_bytes(), ToolTip::default())
                .unwrap_err()
                .to_string()
        };
        assert_eq!(
            e("x,y,z,qw,qx,qy,qz,move\n0,0,0,1,0,0,0,\n1,0,0,1,0,0,0,X\n2,1,0,1,0,0,0,L\n"),
            "f.csv:3: column move: `X` is not S (spline), L (line) or C (arc)"
        );
        assert_eq!(
            e("x,y,z,qw,qx,qy,qz,blend_mm\n0,0,0,1,0,0,0,\n1,0,0,1,0,0,0,-1\n2,1,0,1,0,0,0,\n"),
            "f.csv:3: column blend_mm: -1 mm is outside its valid range 0..1000 mm"
        );
        // A lone C and an arc through three points on a line name their via-point's line.
        let lone = e("x,y,z,qw,qx,qy,qz,move\n0,0,0,1,0,0,0,\n1,1,0,1,0,0,0,C\n2,0,0,1,0,0,0,L\n");
        assert!(
            lone.starts_with("f.csv:3: a circular move (C) takes two rows"),
            "{lone}"
        );
        let flat = e("x,y,z,qw,qx,qy,qz,move\n0,0,0,1,0,0,0,\n1,0,0,1,0,0,0,C\n2,0,0,1,0,0,0,C\n");
        assert!(
            flat.starts_with("f.csv:3: the arc's three points"),
            "{flat}"
        );
    }
}
