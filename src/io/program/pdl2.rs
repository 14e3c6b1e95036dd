//! Comau PDL2 (`.pdl`, with the `.var` of the same name beside it), read statically:
//! `MOVE`/`MOVEFLY` `LINEAR`/`CIRCULAR`/`JOINT` `TO target [VIA via] [ADVANCE]`, with their
//! `WITH ... ENDMOVE` clauses; `POS(x, y, z, a, e, r, cnfg)` literals (ZYZ degrees), and
//! `POSITION`/`XTNDPOS` variables given by `name := POS(...)` or in the `.var` file
//! (`name POS ... X:x Y:y Z:z A:a E:e R:r`); the program's and its routines' bodies, calls
//! of its own routines followed.
//!
//! - `$LIN_SPD` is m/s; `$MOVE_TYPE` sets what a bare `MOVE TO` is (`JOINT` by default).
//! - `MOVE` stops at its target (0); `MOVEFLY` blends by `$FLY_DIST` (mm) where `$FLY_TYPE`
//!   is `FLY_CART`, else by `$FLY_PER` (%, default 100) of half the shorter segment at
//!   the point, an estimate ([`super::share_blend`]).
//! - `$TOOL`, `$UFRAME` and `$BASE` given as `POS(...)` become the plan's frames.
//! - `MOVE ... REPLAY` (a moni log, as pathtune's own export writes) and `MOVE NEAR`/`AWAY`
//!   are named and skipped.

use std::collections::HashMap;

use super::lex::{self, Cursor, Syntax, Tok};
use super::{Frame, Kind, Orient, Program, ReadOptions, Step};
use crate::frames::Pos;
use crate::io::points_csv::PointsError;

const SYNTAX: Syntax = Syntax {
    comments: &["--"],
    semicolon_ends: false,
    newline_ends: true,
    name_chars: "$",
    quotes: "'\"",
};

const MAX_DEPTH: usize = 16;

struct Routine {
    name: String,
    body: Vec<(usize, usize)>,
}

/// Reads a PDL2 program and the `.var` beside it (`var`: its name and text).
pub fn read(
    file: &str,
    text: &str,
    var: &Option<(String, String)>,
    opts: &ReadOptions,
) -> Result<Program, PointsError> {
    let toks = lex::lex(file, text, SYNTAX)?;
    let mut data: HashMap<String, Pos> = HashMap::new();
    if let Some((vf, vt)) = var {
        var_file(vf, vt, &mut data)?;
    }
    let routines = walk(file, &toks)?;
    let names: Vec<String> = routines.iter().map(|r| r.name.clone()).collect();
    let run = |i: usize| {
        let mut r = Reader::new(file, &toks, &routines, data.clone());
        r.routine(i, 0).map(|_| r)
    };
    let pick = super::pick_routine(file, &names, opts.routine.as_deref(), |i| {
        run(i).is_ok_and(|r| super::plannable(&r.steps))
    })?;
    let reader = run(pick)?;
    Ok(Program {
        file: file.into(),
        steps: reader.steps,
        frames: reader.frames,
        routine: names[pick].clone(),
        other_routines: names
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != pick && !reader.called.contains(i))
            .map(|(_, n)| n.clone())
            .collect(),
        warnings: reader.warnings,
    })
}

/// The `.var` file's positions: `name POS ... X:x Y:y Z:z A:a E:e R:r [C:'...']`.
fn var_file(file: &str, text: &str, data: &mut HashMap<String, Pos>) -> Result<(), PointsError> {
    for line in text.lines() {
        let mut words = line.split_whitespace();
        let (Some(name), Some(ty)) = (words.next(), words.next()) else {
            continue;
        };
        if !matches!(ty.to_ascii_uppercase().as_str(), "POS" | "XTNDPOS") {
            continue;
        }
        let mut six = [None; 6];
        for w in line.split_whitespace() {
            if let Some((k, v)) = w.split_once(':') {
                let at = ["X", "Y", "Z", "A", "E", "R"]
                    .iter()
                    .position(|x| x.eq_ignore_ascii_case(k));
                if let (Some(i), Ok(v)) = (at, v.parse::<f64>()) {
                    six[i] = Some(v).filter(|v| v.is_finite());
                }
            }
        }
        if let [Some(x), Some(y), Some(z), Some(a), Some(e), Some(r)] = six {
            data.insert(
                name.to_ascii_uppercase(),
                Pos {
                    xyz_mm: [x, y, z],
                    zyz_deg: [a, e, r],
                },
            );
        } else if six.iter().any(Option::is_some) {
            return Err(super::whole(
                file,
                format!("{name}: a position without all of X Y Z A E R"),
            ));
        }
    }
    Ok(())
}

/// The program's body and each routine's, as statement token ranges.
fn walk(file: &str, toks: &[lex::Token]) -> Result<Vec<Routine>, PointsError> {
    let mut c = Cursor::new(file, toks);
    let mut routines: Vec<Routine> = Vec::new();
    let mut pending: Option<String> = None;
    let mut program: Option<String> = None;
    let mut inside = false;
    while let Some(tok) = c.peek() {
        let start = c.at;
        let word = match tok {
            Tok::Name(n) => n.clone(),
            _ => String::new(),
        };
        match word.as_str() {
            "PROGRAM" | "ROUTINE" => {
                c.advance();
                let name = c.name()?;
                let from = c.at;
                c.skip_statement();
                // `ROUTINE r(...) EXPORTED FROM other` declares one that another file holds.
                let exported = c.toks[from..c.at]
                    .iter()
                    .any(|t| t.tok == Tok::Name("EXPORTED".into()));
                if word == "PROGRAM" {
                    program = Some(name);
                } else if !exported {
                    pending = Some(name);
                }
            }
            "BEGIN" => {
                c.skip_statement();
                let name = pending
                    .take()
                    .or_else(|| program.clone())
                    .unwrap_or_else(|| "MAIN".into());
                routines.push(Routine {
                    name,
                    body: Vec::new(),
                });
                inside = true;
            }
            "END" if inside => {
                c.skip_statement();
                inside = false;
            }
            _ => {
                c.skip_statement();
                if inside && let Some(r) = routines.last_mut() {
                    r.body.push((start, c.at));
                }
            }
        }
    }
    if routines.is_empty() {
        return Err(super::whole(file, "no BEGIN: not a PDL2 program"));
    }
    Ok(routines)
}

/// The motion settings in force.
#[derive(Clone, Copy)]
struct Settings {
    lin_spd_mm_s: Option<f64>,
    fly_cart: bool,
    fly_dist_mm: Option<f64>,
    fly_per: f64,
    joint_default: bool,
}

struct Reader<'a> {
    file: &'a str,
    toks: &'a [lex::Token],
    routines: &'a [Routine],
    data: HashMap<String, Pos>,
    steps: Vec<Step>,
    shares: Vec<(usize, f64)>,
    frames: super::Frames,
    warnings: Vec<String>,
    called: Vec<usize>,
    set: Settings,
    calls: super::Calls,
}

impl<'a> Reader<'a> {
    fn new(
        file: &'a str,
        toks: &'a [lex::Token],
        routines: &'a [Routine],
        data: HashMap<String, Pos>,
    ) -> Reader<'a> {
        Reader {
            file,
            toks,
            routines,
            data,
            steps: Vec::new(),
            shares: Vec::new(),
            frames: super::Frames::default(),
            warnings: Vec::new(),
            called: Vec::new(),
            set: Settings {
                lin_spd_mm_s: None,
                fly_cart: false,
                fly_dist_mm: None,
                fly_per: 100.0,
                joint_default: true,
            },
            calls: super::Calls::default(),
        }
    }

    fn routine(&mut self, i: usize, depth: usize) -> Result<(), PointsError> {
        if depth > MAX_DEPTH {
            return Ok(());
        }
        if !self.calls.enter(i) {
            let name = &self.routines[i].name;
            self.warnings.push(super::recursion(self.file, name));
            return Ok(());
        }
        let body = &self.routines[i].body;
        let mut k = 0;
        while k < body.len() {
            let (s, mut e) = body[k];
            // A statement ending in `,` goes on on the next line; a move's `WITH` clauses
            // to its `ENDMOVE`.
            while k + 1 < body.len() && self.continues(s, e) {
                k += 1;
                e = body[k].1;
            }
            self.calls.count(self.file)?;
            self.statement(s, e, depth)?;
            k += 1;
        }
        self.calls.leave();
        if depth == 0 {
            self.blend_shares();
        }
        Ok(())
    }

    fn continues(&self, s: usize, e: usize) -> bool {
        let toks = &self.toks[s..e];
        let has = |n: &str| toks.iter().any(|t| t.tok == Tok::Name(n.into()));
        let comma = toks
            .iter()
            .rev()
            .find(|t| t.tok != Tok::End)
            .map(|t| &t.tok)
            == Some(&Tok::Sym(","));
        comma || (has("WITH") && !has("ENDMOVE"))
    }

    fn blend_shares(&mut self) {
        for &(i, share) in &self.shares {
            let prev = self.steps[i.saturating_sub(1)].pos_mm;
            let next = self.steps.get(i + 1).map(|s| s.pos_mm);
            self.steps[i].blend_mm =
                Some(super::share_blend(share, prev, self.steps[i].pos_mm, next));
        }
    }

    fn statement(&mut self, s: usize, e: usize, depth: usize) -> Result<(), PointsError> {
        let toks: &'a [lex::Token] = &self.toks[s..e];
        let mut c = Cursor::new(self.file, toks);
        let line = c.line();
        let Some(Tok::Name(first)) = c.peek() else {
            return Ok(());
        };
        c.advance();
        match first.as_str() {
            "MOVE" | "MOVEFLY" => self.motion(&mut c, first == "MOVEFLY", line),
            "IF" | "FOR" | "WHILE" | "REPEAT" | "SELECT" | "CASE" | "GOTO" => {
                self.warnings.push(super::control(self.file, line, first));
                Ok(())
            }
            name => {
                if c.eat(":=") {
                    return self.assign(name, &mut c, line);
                }
                if let Some(i) = self.routines.iter().position(|r| r.name == name) {
                    self.called.push(i);
                    return self.routine(i, depth + 1);
                }
                Ok(())
            }
        }
    }

    /// `name := value`: a position, a frame or a motion setting.
    fn assign(&mut self, name: &str, c: &mut Cursor, line: usize) -> Result<(), PointsError> {
        match name {
            "$LIN_SPD" => self.set.lin_spd_mm_s = Some(c.number()? * 1000.0),
            "$FLY_DIST" => self.set.fly_dist_mm = Some(c.number()?),
            "$FLY_PER" => self.set.fly_per = c.number()?,
            "$FLY_TYPE" => self.set.fly_cart = c.name()? == "FLY_CART",
            "$MOVE_TYPE" => self.set.joint_default = c.name()? == "JOINT",
            "$TOOL" | "$UFRAME" | "$BASE" => {
                let Some(p) = self.position(c)? else {
                    self.frames.unknown.push(format!(
                        "{name} ({}:{line}): set to a value known only at run time",
                        self.file
                    ));
                    return Ok(());
                };
                let frame = Frame {
                    pos: p,
                    from: format!("{}:{line}", self.file),
                };
                match name {
                    "$TOOL" => self.frames.tool = Some(frame),
                    "$UFRAME" => self.frames.uframe = Some(frame),
                    _ => self.frames.base = Some(frame),
                }
            }
            _ => {
                if let Some(p) = self.position(c)? {
                    self.data.insert(name.to_string(), p);
                }
            }
        }
        Ok(())
    }

    /// `POS(x, y, z, a, e, r[, cnfg])`, `POS(0)`, or a known name; none for anything else.
    fn position(&mut self, c: &mut Cursor) -> Result<Option<Pos>, PointsError> {
        match c.peek() {
            Some(Tok::Name(n)) if n == "POS" && c.peek_at(1) == Some(&Tok::Sym("(")) => {
                c.advance();
                c.advance();
                let mut v = Vec::new();
                while !c.eat(")") {
                    match c.peek() {
                        Some(Tok::Str(_)) => {
                            c.advance();
                        }
                        Some(Tok::Sym(",")) => {
                            c.advance();
                        }
                        None | Some(Tok::End) => return Err(c.expected("`)`")),
                        _ => v.push(c.number()?),
                    }
                }
                match v.as_slice() {
                    [0.0] => Ok(Some(Pos::default())),
                    [x, y, z, a, e, r] => Ok(Some(Pos {
                        xyz_mm: [*x, *y, *z],
                        zyz_deg: [*a, *e, *r],
                    })),
                    _ => Err(c.expected("POS(x, y, z, a, e, r, cnfg)")),
                }
            }
            Some(Tok::Name(n)) => {
                let n = n.clone();
                c.advance();
                Ok(self.data.get(&n).copied())
            }
            _ => Ok(None),
        }
    }

    /// `MOVE[FLY] [LINEAR|CIRCULAR|JOINT] TO target [VIA via] [ADVANCE] [, WITH ... ENDMOVE]`.
    fn motion(&mut self, c: &mut Cursor, fly: bool, line: usize) -> Result<(), PointsError> {
        let kind = if c.eat_name("LINEAR") {
            Kind::Line
        } else if c.eat_name("CIRCULAR") {
            Kind::ArcEnd
        } else if c.eat_name("JOINT") || self.set.joint_default {
            Kind::Joint
        } else {
            Kind::Line
        };
        if !c.eat_name("TO") {
            let what = match c.peek() {
                Some(Tok::Name(n)) => n.clone(),
                _ => String::new(),
            };
            self.warnings.push(format!(
                "{}:{line}: MOVE {what}: not a move to a target pathtune reads (a replay, NEAR, \
                 AWAY, RELATIVE): skipped",
                self.file
            ));
            return Ok(());
        }
        let label = match c.peek() {
            Some(Tok::Name(n)) if n != "POS" => n.clone(),
            _ => "a POS literal".into(),
        };
        let joint_literal = c.peek() == Some(&Tok::Sym("{"));
        let target = if joint_literal {
            None
        } else {
            self.position(c)?
        };
        let via = if c.eat_name("VIA") {
            self.position(c)?
        } else {
            None
        };
        let mut set = self.set;
        while let Some(t) = c.advance() {
            if let Tok::Name(n) = &t.tok
                && n.starts_with('$')
                && c.eat("=")
            {
                match n.as_str() {
                    "$LIN_SPD" => set.lin_spd_mm_s = Some(c.number()? * 1000.0),
                    "$FLY_DIST" => set.fly_dist_mm = Some(c.number()?),
                    "$FLY_PER" => set.fly_per = c.number()?,
                    "$FLY_TYPE" => set.fly_cart = c.name()? == "FLY_CART",
                    _ => {}
                }
            }
        }
        let Some(target) = target else {
            if !(joint_literal && kind == Kind::Joint && self.steps.is_empty()) {
                self.warnings.push(format!(
                    "{}:{line}: the move to {label} is skipped: joint values, or a position \
                     not in the file nor its .var",
                    self.file
                ));
            }
            return Ok(());
        };
        let step = |kind: Kind, p: &Pos, label: String| Step {
            kind,
            pos_mm: p.xyz_mm,
            orient: Orient::Quat(super::quat_zyz_deg(p.zyz_deg)),
            speed_mm_s: set.lin_spd_mm_s,
            blend_mm: None,
            line,
            label,
        };
        if kind == Kind::ArcEnd {
            let Some(via) = via else {
                self.warnings.push(format!(
                    "{}:{line}: a circular move whose VIA point is not known: skipped",
                    self.file
                ));
                return Ok(());
            };
            self.steps
                .push(step(Kind::ArcVia, &via, "its VIA point".into()));
        }
        let mut s = step(kind, &target, label);
        if !fly {
            s.blend_mm = Some(0.0);
        } else if set.fly_cart && set.fly_dist_mm.is_some() {
            s.blend_mm = set.fly_dist_mm;
        } else {
            self.shares.push((self.steps.len(), set.fly_per / 100.0));
        }
        self.steps.push(s);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moves_flies_frames_and_the_var_file() {
        let text = "PROGRAM seam\nVAR p2, p3 : POSITION\nBEGIN\n\
                    $TOOL := POS(0, 0, 250, 0, 0, 0, '')\n  $LIN_SPD := 0.1\n\
                    MOVE TO {0, 0, -90, 0, 90, 0}\n\
                    MOVE LINEAR TO POS(0, 0, 0, 0, 180, 0, '')\n\
                    $FLY_TYPE := FLY_CART\n  $FLY_DIST := 4\n\
                    MOVEFLY LINEAR TO p2 ADVANCE\n\
                    MOVE CIRCULAR TO p3 VIA POS(150, 50, 0, 0, 180, 0, ''),\n\
                    \x20 WITH $LIN_SPD = 0.02,\n  ENDMOVE\nEND seam\n";
        let var = "p2 POS Priv X:100 Y:0 Z:0 A:0 E:180 R:0 C:''\n\
                   p3 POS Priv X:100 Y:100 Z:0 A:0 E:180 R:0 C:''\n";
        let p = read(
            "s.pdl",
            text,
            &Some(("s.var".into(), var.into())),
            &ReadOptions::default(),
        )
        .unwrap();
        assert_eq!(p.steps.len(), 4, "{:?}", p.warnings);
        assert_eq!(p.steps[1].blend_mm, Some(4.0));
        assert_eq!(p.steps[1].speed_mm_s, Some(100.0));
        assert_eq!(p.steps[2].kind, Kind::ArcVia);
        assert_eq!(p.steps[3].speed_mm_s, Some(20.0));
        assert_eq!(p.steps[3].pos_mm, [100.0, 100.0, 0.0]);
        assert_eq!(
            p.frames.tool.as_ref().unwrap().pos.xyz_mm,
            [0.0, 0.0, 250.0]
        );
    }
}
