//! The via-point CSV (README, "Via-point CSV"): header `x,y,z,qw,qx,qy,qz,region` (region optional,
//! default `tech`), positions in mm, `#` starts a comment line. Errors are `FILE:LINE: message`
//! naming the column.
//!
//! Split by hand rather than with the `csv` crate: the format has no quoting, and the crate
//! miscounts line numbers after `#` comment lines, which every error here must name exactly.

use std::path::Path;

use crate::planner::{PlanError, Region, ViaPoint, ViaPoints};

/// The columns, in order; the last is optional.
pub const COLUMNS: [&str; 8] = ["x", "y", "z", "qw", "qx", "qy", "qz", "region"];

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

/// Via-points with where they came from.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedPoints {
    /// File name as the user gave it (or a label for the embedded hood).
    pub name: String,
    pub via: ViaPoints,
    /// Line of each via-point in the file, 1-based.
    pub lines: Vec<usize>,
}

impl LoadedPoints {
    /// A plan error about this part, with `FILE:LINE` where it names a via-point.
    pub fn describe(&self, err: &PlanError) -> String {
        match err {
            PlanError::ViaPoint { index, message } => {
                let line = self.lines.get(*index).copied().unwrap_or(0);
                format!("{}:{line}: {message}", self.name)
            }
            other => format!("{}: {other}", self.name),
        }
    }
}

/// `field` cut to about 80 characters for a message (a 10 MB field must not reach stderr).
fn clip(field: &str) -> String {
    const KEEP: usize = 80;
    match field.char_indices().nth(KEEP) {
        Some((at, _)) => format!("{}... ({} bytes)", &field[..at], field.len()),
        None => field.to_string(),
    }
}

/// Reads and parses a via-point file.
pub fn load(path: &Path) -> Result<LoadedPoints, PointsError> {
    let file = path.display().to_string();
    let bytes =
        crate::input_file::read_capped(path, crate::input_file::POINTS_CAP).map_err(|message| {
            PointsError::File {
                file: file.clone(),
                message,
            }
        })?;
    parse(&file, &bytes)
}

/// Parses via-point CSV text; `file` names it in errors.
pub fn parse(file: &str, bytes: &[u8]) -> Result<LoadedPoints, PointsError> {
    let at = |line: usize, message: String| PointsError::At {
        file: file.to_string(),
        line,
        message,
    };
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
    let mut header: Option<usize> = None;
    let mut points = Vec::new();
    let mut lines = Vec::new();
    for (index, raw_line) in text.lines().enumerate() {
        let line = index + 1;
        let trimmed = raw_line.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let record: Vec<&str> = trimmed.split(',').map(str::trim).collect();
        let Some(ncols) = header else {
            let names: Vec<String> = record.iter().map(|f| f.to_ascii_lowercase()).collect();
            let ok7 = names.len() == 7 && names[..] == COLUMNS[..7];
            let ok8 = names.len() == 8 && names[..] == COLUMNS[..];
            if !(ok7 || ok8) {
                return Err(at(
                    line,
                    format!(
                        "expected the header `{}` (region optional), found `{}`",
                        COLUMNS.join(","),
                        clip(&names.join(","))
                    ),
                ));
            }
            header = Some(names.len());
            continue;
        };
        if record.len() != ncols {
            let what = if record.len() < ncols {
                "missing"
            } else {
                "extra"
            };
            return Err(at(
                line,
                format!(
                    "{what} columns: {} fields, the header has {ncols}",
                    record.len()
                ),
            ));
        }
        let mut v = [0.0; 7];
        for (c, slot) in v.iter_mut().enumerate() {
            let field = &record[c];
            let value: f64 = field.parse().map_err(|_| {
                at(
                    line,
                    format!("column {}: `{}` is not a number", COLUMNS[c], clip(field)),
                )
            })?;
            if !value.is_finite() {
                return Err(at(
                    line,
                    format!(
                        "column {}: `{}` is not a finite number",
                        COLUMNS[c],
                        clip(field)
                    ),
                ));
            }
            *slot = value;
        }
        let region = if ncols == 8 {
            match record[7].to_ascii_lowercase().as_str() {
                "" | "tech" => Region::Tech,
                "reorient" => Region::Reorient,
                other => {
                    return Err(at(
                        line,
                        format!(
                            "column region: `{}` is not `tech` or `reorient`",
                            clip(other)
                        ),
                    ));
                }
            }
        } else {
            Region::Tech
        };
        if v[3..].iter().all(|q| *q == 0.0) {
            return Err(at(
                line,
                "columns qw,qx,qy,qz: the quaternion is zero".into(),
            ));
        }
        points.push(ViaPoint {
            pos_mm: [v[0], v[1], v[2]],
            quat: [v[3], v[4], v[5], v[6]],
            region,
        });
        lines.push(line);
    }
    if header.is_none() {
        return Err(PointsError::File {
            file: file.into(),
            message: "empty: no header and no via-points".into(),
        });
    }
    let via = ViaPoints::new(points).map_err(|e| match e {
        PlanError::ViaPoint { index, message } => at(lines[index], message),
        other => PointsError::File {
            file: file.into(),
            message: other.to_string(),
        },
    })?;
    Ok(LoadedPoints {
        name: file.into(),
        via,
        lines,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = "x,y,z,qw,qx,qy,qz,region\n";

    fn err(text: &str) -> String {
        parse("f.csv", text.as_bytes()).unwrap_err().to_string()
    }

    #[test]
    fn parses_comments_regions_and_optional_column() {
        let t = format!(
            "# part\n{HEAD}0,0,0,1,0,0,0,tech\n# mid\n10,0,0,1,0,0,0,reorient\n20,0,0,2,0,0,0,\n"
        );
        let p = parse("f.csv", t.as_bytes()).unwrap();
        assert_eq!(p.via.len(), 3);
        assert_eq!(p.lines, vec![3, 5, 6]);
        assert_eq!(p.via.points()[1].region, Region::Reorient);
        let t = "x,y,z,qw,qx,qy,qz\n0,0,0,1,0,0,0\n1,0,0,1,0,0,0\n2,0,0,1,0,0,0\n";
        assert_eq!(
            parse("f.csv", t.as_bytes()).unwrap().via.points()[2].region,
            Region::Tech
        );
        // A byte-order mark (as spreadsheets write UTF-8 CSV) is not part of the header.
        let bom = format!("\u{feff}{t}");
        assert_eq!(parse("f.csv", bom.as_bytes()).unwrap().via.len(), 3);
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
            parse("f.csv", &[0x78, 0x2c, 0xff, 0xfe, 0x0a])
                .unwrap_err()
                .to_string()
                .contains("not a text file")
        );
        assert!(
            err(&format!(
                "{HEAD}0,0,0,1,0,0,0,tech\n0,0,0,1,0,0,0,tech\n5,0,0,1,0,0,0,tech\n"
            ))
            .starts_with("f.csv:3: coincides")
        );
    }
}
