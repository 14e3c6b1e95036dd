//! Fanuc TP in its text form (`.ls`), read statically: `L` (linear), `C` (circular: the
//! via point, then on the next line the end), `J` (joint), and the `/POS` section's
//! `P[n]` in program order (not by number).
//!
//! - A position is `X, Y, Z` (mm) and `W, P, R` (degrees) with R = Rz(R) Ry(P) Rx(W), in the
//!   user frame.
//! - Speeds in `mm/sec`, `cm/min` and `inch/min`; a joint move's `%` says no TCP speed.
//! - `FINE` stops (0); `CNTn` is a level, not a distance: its blend is estimated as
//!   n % of half the shorter segment at the point ([`super::share_blend`]); `CRn` (the
//!   corner region) is n mm.
//! - `UFRAME_NUM`/`UTOOL_NUM` and a position's `UF`/`UT` are named: their frames' values
//!   live in the controller, not in the file.
//! - Position registers (`PR[n]`), speeds in registers and the like are known only at run
//!   time: named and skipped.

use std::collections::HashMap;

use super::lex::{self, Cursor, Syntax, Tok};
use super::{Kind, Orient, Program, ReadOptions, Step};
use crate::io::points_csv::PointsError;

const SYNTAX: Syntax = Syntax {
    comments: &["!", "//"],
    semicolon_ends: true,
    newline_ends: false,
    name_chars: "",
    quotes: "'\"",
};

/// A `/MN` statement: its text after the line number, and its file line.
struct Statement {
    text: String,
    line: usize,
}

/// Reads a TP program.
pub fn read(file: &str, text: &str, _opts: &ReadOptions) -> Result<Program, PointsError> {
    let mut section = String::new();
    let mut name = "the program".to_string();
    let mut main: Vec<Statement> = Vec::new();
    let mut pos_text = String::new();
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let t = raw.trim();
        if let Some(head) = t.strip_prefix('/') {
            let word = head
                .split_whitespace()
                .next()
                .unwrap_or("")
                .to_ascii_uppercase();
            if word == "PROG" {
                name = head[4..]
                    .split_whitespace()
                    .next()
                    .unwrap_or("")
                    .to_string();
            }
            section = word;
            continue;
        }
        match section.as_str() {
            "MN" => statement_line(t, line, &mut main),
            // Kept line for line, so the lexer's lines are the file's.
            "POS" => {}
            _ => {}
        }
        if section == "POS" {
            pos_text.push_str(raw);
        }
        pos_text.push('\n');
    }
    if section.is_empty() && main.is_empty() {
        return Err(super::whole(
            file,
            "no /PROG or /MN section: not a TP text (.ls) program",
        ));
    }
    let positions = positions(file, &pos_text)?;
    let mut reader = Reader {
        file,
        positions: &positions,
        steps: Vec::new(),
        shares: Vec::new(),
        warnings: Vec::new(),
        frames: super::Frames::default(),
    };
    for s in &main {
        reader.statement(s)?;
    }
    let Reader {
        mut steps,
        shares,
        warnings,
        frames,
        ..
    } = reader;
    for i in 0..steps.len() {
        if let Some(share) = shares[i] {
            let prev = steps[i.saturating_sub(1)].pos_mm;
            let next = steps.get(i + 1).map(|s| s.pos_mm);
            steps[i].blend_mm = Some(super::share_blend(share, prev, steps[i].pos_mm, next));
        }
    }
    Ok(Program {
        file: file.into(),
        steps,
        frames,
        routine: name,
        other_routines: Vec::new(),
        warnings,
    })
}

/// A `/MN` line: `N: text` starts a statement, `: text` continues the one before.
fn statement_line(t: &str, line: usize, main: &mut Vec<Statement>) {
    let (head, rest) = match t.split_once(':') {
        Some(x) => x,
        None => return,
    };
    if head.trim().is_empty() {
        if let Some(last) = main.last_mut() {
            last.text.push(' ');
            last.text.push_str(rest);
        }
    } else if head.trim().chars().all(|c| c.is_ascii_digit()) {
        main.push(Statement {
            text: rest.to_string(),
            line,
        });
    }
}

/// A position of `/POS`: its group 1's Cartesian values, or none (joint values).
type Positions = HashMap<u32, Option<[f64; 6]>>;

/// The `/POS` section: `P[n(:"comment")]{ GP1: ..., X = v mm, ... };`.
fn positions(file: &str, text: &str) -> Result<Positions, PointsError> {
    let toks = lex::lex(file, text, SYNTAX)?;
    let mut c = Cursor::new(file, &toks);
    let mut out = Positions::new();
    while !c.done() {
        if !(c.eat_name("P") && c.eat("[")) {
            c.advance();
            continue;
        }
        let n = c.number()?;
        if c.eat(":") {
            c.advance();
        }
        c.expect("]")?;
        c.expect("{")?;
        let mut group = 0;
        let mut vals: HashMap<String, f64> = HashMap::new();
        while !c.eat("}") {
            let Some(t) = c.advance() else {
                return Err(c.expected("`}`"));
            };
            if let Tok::Name(k) = &t.tok {
                if let Some(g) = k.strip_prefix("GP").and_then(|g| g.parse::<u32>().ok()) {
                    group = g;
                } else if group == 1 && c.eat("=") {
                    vals.insert(k.clone(), c.number()?);
                }
            }
        }
        let six: Option<Vec<f64>> = ["X", "Y", "Z", "W", "P", "R"]
            .iter()
            .map(|k| vals.get(*k).copied())
            .collect();
        out.insert(n as u32, six.map(|s| [s[0], s[1], s[2], s[3], s[4], s[5]]));
    }
    Ok(out)
}

struct Reader<'a> {
    file: &'a str,
    positions: &'a Positions,
    steps: Vec<Step>,
    /// A `CNTn`'s share a step, turned into a blend once its neighbours are known.
    shares: Vec<Option<f64>>,
    warnings: Vec<String>,
    frames: super::Frames,
}

impl Reader<'_> {
    fn statement(&mut self, s: &Statement) -> Result<(), PointsError> {
        let file = self.file;
        let mut toks = lex::lex(file, &s.text, SYNTAX)?;
        for t in &mut toks {
            t.line = s.line;
        }
        let mut c = Cursor::new(file, &toks);
        let Some(Tok::Name(first)) = c.peek() else {
            return Ok(());
        };
        let first = first.clone();
        c.advance();
        match first.as_str() {
            "L" | "J" | "C" => self.motion(&mut c, &first, s.line),
            "UFRAME_NUM" | "UTOOL_NUM" => {
                c.expect("=")?;
                let what = if first == "UFRAME_NUM" {
                    "user frame"
                } else {
                    "tool"
                };
                let n = match c.peek() {
                    Some(Tok::Num(n)) => n.to_string(),
                    _ => "set at run time".into(),
                };
                self.frames.unknown.push(format!(
                    "{what} {n} ({file}:{}): its values are in the controller, not in the file",
                    s.line
                ));
                Ok(())
            }
            "IF" | "JMP" | "LBL" | "FOR" | "ENDFOR" | "SELECT" | "CALL" | "WAIT" => {
                if first != "LBL" && first != "WAIT" {
                    self.warnings.push(super::control(file, s.line, &first));
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }

    /// `L P[n] speed unit FINE|CNTn [options]`, `J ...`, `C P[via] P[end] ...` (the end's
    /// continuation line joined).
    fn motion(&mut self, c: &mut Cursor, kind: &str, line: usize) -> Result<(), PointsError> {
        let first = self.point(c, line)?;
        let (kind, via, target) = match kind {
            "J" => (Kind::Joint, None, first),
            "L" => (Kind::Line, None, first),
            _ => (Kind::ArcEnd, Some(first), self.point(c, line)?),
        };
        let speed = self.speed(c, line)?;
        let (blend, share) = self.termination(c, line);
        let (Some((p, label)), Some(via)) =
            (target, via.unwrap_or(Some(([0.0; 6], String::new()))))
        else {
            self.warnings.push(format!(
                "{}:{line}: a move to a position known only at run time (a position register, \
                 joint values): skipped",
                self.file
            ));
            return Ok(());
        };
        if kind == Kind::ArcEnd {
            self.push(Kind::ArcVia, via.0, speed, None, None, line, via.1);
        }
        self.push(kind, p, speed, blend, share, line, label);
        Ok(())
    }

    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        kind: Kind,
        six: [f64; 6],
        speed_mm_s: Option<f64>,
        blend_mm: Option<f64>,
        share: Option<f64>,
        line: usize,
        label: String,
    ) {
        self.steps.push(Step {
            kind,
            pos_mm: [six[0], six[1], six[2]],
            orient: Orient::Quat(super::quat_zyx_deg(six[5], six[4], six[3])),
            speed_mm_s,
            blend_mm,
            line,
            label,
        });
        self.shares.push(share);
    }

    /// `P[n]` (or `P[n:comment]`): its Cartesian values and label; none for a register or
    /// joint values.
    #[allow(clippy::type_complexity)]
    fn point(
        &mut self,
        c: &mut Cursor,
        line: usize,
    ) -> Result<Option<([f64; 6], String)>, PointsError> {
        let register = match c.peek() {
            Some(Tok::Name(n)) if n == "P" => false,
            Some(Tok::Name(n)) if n == "PR" => true,
            _ => return Err(c.expected("a position P[n] or PR[n]")),
        };
        c.advance();
        c.expect("[")?;
        let n = c.number()?;
        while !c.eat("]") {
            if c.advance().is_none() {
                return Err(c.expected("`]`"));
            }
        }
        if register {
            return Ok(None);
        }
        let label = format!("P[{n}]");
        match self.positions.get(&(n as u32)) {
            Some(Some(six)) => Ok(Some((*six, label))),
            Some(None) => Ok(None),
            None => Err(super::syntax(
                self.file,
                line,
                1,
                format!("{label} is not in the /POS section"),
            )),
        }
    }

    /// `v mm/sec`, `v cm/min`, `v inch/min` as mm/s; `%`, `sec` and registers: none.
    fn speed(&mut self, c: &mut Cursor, line: usize) -> Result<Option<f64>, PointsError> {
        let v = match c.peek() {
            Some(Tok::Num(_)) => c.number()?,
            Some(Tok::Name(n)) if n == "R" || n == "MAX_SPEED" => {
                c.advance();
                if c.eat("[") {
                    c.skip_group("[", "]")?;
                }
                self.warnings.push(format!(
                    "{}:{line}: a speed known only at run time: the speed before goes on",
                    self.file
                ));
                return Ok(None);
            }
            _ => return Err(c.expected("a speed")),
        };
        if c.eat("%") {
            return Ok(None);
        }
        let unit = c.name()?;
        let per = if c.eat("/") { c.name()? } else { String::new() };
        let scale = match (unit.as_str(), per.as_str()) {
            ("MM", "SEC") => 1.0,
            ("CM", "MIN") => 10.0 / 60.0,
            ("INCH", "MIN") => 25.4 / 60.0,
            ("MM", "MIN") => 1.0 / 60.0,
            ("SEC" | "MSEC", "") => {
                self.warnings.push(format!(
                    "{}:{line}: a move timed in {unit}: its speed is not known statically",
                    self.file
                ));
                return Ok(None);
            }
            _ => return Err(c.expected("mm/sec, cm/min, inch/min, % or sec")),
        };
        Ok(Some(v * scale))
    }

    /// `FINE` (0), `CNTn` (a share, blended later), `CRn` (mm); other options skipped.
    fn termination(&mut self, c: &mut Cursor, line: usize) -> (Option<f64>, Option<f64>) {
        let mut out = (None, None);
        while let Some(t) = c.advance() {
            let Tok::Name(n) = &t.tok else { continue };
            let num = |p: &str| n.strip_prefix(p).and_then(|v| v.parse::<f64>().ok());
            if n == "FINE" {
                out = (Some(0.0), None);
            } else if let Some(v) = num("CNT") {
                out = (None, Some(v / 100.0));
            } else if let Some(v) = num("CR").or(num("CD")) {
                out = (Some(v), None);
            } else if n == "CNT" {
                self.warnings.push(format!(
                    "{}:{line}: a CNT in a register: the planner's rounding",
                    self.file
                ));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PROGRAM: &str = "/PROG  SEAM\n/ATTR\nOWNER = MNEDITOR;\n/MN\n   1:  UFRAME_NUM=1 ;\n\
        \x20  2:J P[1] 100% FINE    ;\n   3:L P[3] 600mm/sec CNT50    ;\n\
        \x20  4:C P[2]    \n    :  P[4] 30cm/min FINE    ;\n/POS\n\
        P[1]{\n   GP1:\n\tUF : 1, UT : 1,\t\tCONFIG : 'N U T, 0, 0, 0',\n\
        \tX = 0.000 mm,\tY = 0.000 mm,\tZ = 0.000 mm,\n\tW = 180.000 deg,\tP = 0.000 deg,\tR = 0.000 deg\n};\n\
        P[3:\"end\"]{\n   GP1:\n\tX = 100.000 mm,\tY = 0 mm,\tZ = 0 mm,\n\tW = 180 deg,\tP = 0 deg,\tR = 0 deg\n};\n\
        P[2]{\n   GP1:\n\tX = 150.000 mm,\tY = 50 mm,\tZ = 0 mm,\n\tW = 180 deg,\tP = 0 deg,\tR = 90 deg\n};\n\
        P[4]{\n   GP1:\n\tX = 100.000 mm,\tY = 100 mm,\tZ = 0 mm,\n\tW = 180 deg,\tP = 0 deg,\tR = 90 deg\n};\n/END\n";

    #[test]
    fn moves_in_program_order_speeds_and_cnt() {
        let p = read("s.ls", PROGRAM, &ReadOptions::default()).unwrap();
        let labels: Vec<&str> = p.steps.iter().map(|s| s.label.as_str()).collect();
        assert_eq!(labels, ["P[1]", "P[3]", "P[2]", "P[4]"]);
        assert_eq!(p.steps[1].speed_mm_s, Some(600.0));
        assert!((p.steps[3].speed_mm_s.unwrap() - 5.0).abs() < 1e-12);
        assert_eq!(p.steps[2].kind, Kind::ArcVia);
        // CNT50 at P[3]: half of half the shorter neighbouring segment (70.7 mm).
        let b = p.steps[1].blend_mm.unwrap();
        assert!((b - 0.5 * 50f64.hypot(50.0) / 2.0).abs() < 1e-9, "{b}");
        assert_eq!(p.frames.unknown.len(), 1);
    }
}
