//! KUKA KRL (`.src`, with the `.dat` of the same name beside it), read statically: `LIN`,
//! `CIRC aux, end`, `PTP`, and `SPL`/`SLIN`/`SCIRC`/`SPTP` in `SPLINE` blocks; targets
//! as `E6POS`/`POS`/`FRAME` aggregates `{X, Y, Z, A, B, C}` (a partial one keeps the
//! components of the point before), in the `.dat` or the `.src`; calls of the file's own
//! `DEF`s, followed.
//!
//! - The orientation is R = Rz(A) Ry(B) Rx(C), degrees, in the base.
//! - The speed is `$VEL.CP` (m/s), or the inline forms' `BAS(#CP_PARAMS, v)` (m/s) and
//!   `LDAT_ACT`'s `VEL` (m/s).
//! - `C_DIS` blends by `$APO.CDIS` (mm), or the inline forms' `LDAT`'s `APO_DIST`; a move
//!   without it stops (0); `C_VEL` and `C_ORI` blend by an amount the controller sets from
//!   the speed and the orientation: the planner's rounding, and said.
//! - `$TOOL` and `$BASE` given as aggregates, or as `TOOL_DATA[n]`/`BASE_DATA[n]` where the
//!   files declare them, become the plan's frames; a number the files do not hold is said.

use std::collections::HashMap;

use super::lex::{self, Cursor, Syntax, Tok};
use super::{Frame, Kind, Orient, Program, ReadOptions, Step};
use crate::io::points_csv::PointsError;

const SYNTAX: Syntax = Syntax {
    comments: &[";", "&"],
    semicolon_ends: false,
    newline_ends: true,
    name_chars: "$.",
    quotes: "\"",
};

const MAX_DEPTH: usize = 16;

/// A value as written.
#[derive(Clone, Debug, PartialEq)]
enum Val {
    Num(f64),
    /// `{X 1, Y 2, ...}`, components upper-cased.
    Agg(Vec<(String, Val)>),
    Name(String),
    /// `A : B : ...`, the geometric operator.
    Compose(Vec<Val>),
    Other,
}

impl Val {
    fn get(&self, key: &str) -> Option<f64> {
        match self {
            Val::Agg(items) => items
                .iter()
                .find(|(k, _)| k == key)
                .and_then(|(_, v)| match v {
                    Val::Num(x) => Some(*x),
                    _ => None,
                }),
            _ => None,
        }
    }
}

struct Routine {
    name: String,
    body: Vec<(usize, usize)>,
}

/// Reads a KRL program and the `.dat` beside it (`dat`: its name and text).
pub fn read(
    file: &str,
    text: &str,
    dat: &Option<(String, String)>,
    opts: &ReadOptions,
) -> Result<Program, PointsError> {
    let toks = lex::lex(file, text, SYNTAX)?;
    let mut data = HashMap::new();
    let mut warnings = Vec::new();
    if let Some((dat_file, dat_text)) = dat {
        let dat_toks = lex::lex(dat_file, dat_text, SYNTAX)?;
        walk(dat_file, &dat_toks, &mut data, &mut warnings)?;
    } else {
        warnings.push(format!(
            "{file}: no .dat beside it: only the targets written in the .src are known"
        ));
    }
    let routines = walk(file, &toks, &mut data, &mut warnings)?;
    let names: Vec<String> = routines.iter().map(|r| r.name.clone()).collect();
    let run = |i: usize| {
        let mut r = Reader::new(file, &toks, &routines, &data);
        r.routine(i, 0).map(|_| r)
    };
    let pick = super::pick_routine(file, &names, opts.routine.as_deref(), |i| {
        run(i).is_ok_and(|r| super::plannable(&r.steps))
    })?;
    let reader = run(pick)?;
    warnings.extend(reader.warnings);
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
        warnings,
    })
}

/// Declarations into `data`; the `DEF`s' statements as token ranges.
fn walk(
    file: &str,
    toks: &[lex::Token],
    data: &mut HashMap<String, Val>,
    warnings: &mut Vec<String>,
) -> Result<Vec<Routine>, PointsError> {
    let mut c = Cursor::new(file, toks);
    let mut routines: Vec<Routine> = Vec::new();
    let mut inside = false;
    while let Some(tok) = c.peek() {
        let start = c.at;
        let Tok::Name(first) = tok else {
            c.skip_statement();
            continue;
        };
        match first.as_str() {
            "DEF" | "GLOBAL" if is_def(&c) => {
                while c.eat_name("GLOBAL") {}
                c.advance();
                let name = c.name()?;
                c.skip_statement();
                routines.push(Routine {
                    name,
                    body: Vec::new(),
                });
                inside = true;
            }
            "END" | "ENDFCT" => {
                c.skip_statement();
                inside = false;
            }
            "DEFDAT" | "ENDDAT" | "DEFFCT" => {
                c.skip_statement();
            }
            "DECL" | "GLOBAL" | "E6POS" | "POS" | "FRAME" | "LDAT" | "FDAT" | "PDAT" => {
                declaration(&mut c, data, file, warnings)?;
            }
            _ if !inside => element(&mut c, data)?,
            _ => {
                c.skip_statement();
                if let Some(r) = routines.last_mut() {
                    r.body.push((start, c.at));
                }
            }
        }
    }
    Ok(routines)
}

fn is_def(c: &Cursor) -> bool {
    let mut i = 0;
    while c.peek_at(i) == Some(&Tok::Name("GLOBAL".into())) {
        i += 1;
    }
    c.peek_at(i) == Some(&Tok::Name("DEF".into()))
}

/// `[DECL] [GLOBAL] type name[[...]] [= value]`, or `name[...] = value` of an array.
fn declaration(
    c: &mut Cursor,
    data: &mut HashMap<String, Val>,
    file: &str,
    warnings: &mut Vec<String>,
) -> Result<(), PointsError> {
    let line = c.line();
    while c.eat_name("DECL") || c.eat_name("GLOBAL") {}
    let _ty = c.name()?;
    loop {
        let name = c.name()?;
        let key = match index(c)? {
            Some(i) => format!("{name}[{i}]"),
            None => name,
        };
        if c.eat("=") {
            let v = value(c)?;
            data.insert(key, v);
        }
        if !c.eat(",") {
            break;
        }
    }
    let _ = (file, line, warnings);
    // What follows (an INTERRUPT's condition, a trailing comment) is not data.
    c.skip_statement();
    Ok(())
}

/// `name[i] = value` outside a routine (a `.dat`'s array elements): into `data`.
fn element(c: &mut Cursor, data: &mut HashMap<String, Val>) -> Result<(), PointsError> {
    let name = c.name()?;
    let key = match index(c)? {
        Some(i) => format!("{name}[{i}]"),
        None => name,
    };
    if c.eat("=") {
        let v = value(c)?;
        data.insert(key, v);
    }
    c.skip_statement();
    Ok(())
}

/// `[n]` after a name, if there (empty `[]` for a string: none).
fn index(c: &mut Cursor) -> Result<Option<usize>, PointsError> {
    if !c.eat("[") {
        return Ok(None);
    }
    if c.eat("]") {
        return Ok(None);
    }
    let i = c.number()?;
    if !c.eat("]") {
        c.skip_group("[", "]")?;
        return Ok(None);
    }
    Ok(Some(i.max(0.0) as usize))
}

fn value(c: &mut Cursor) -> Result<Val, PointsError> {
    let v = value_primary(c)?;
    value_rest(c, v)
}

fn value_primary(c: &mut Cursor) -> Result<Val, PointsError> {
    Ok(match c.peek() {
        Some(Tok::Sym("{")) => {
            c.advance();
            let mut items = Vec::new();
            while !c.eat("}") {
                if c.eat(",") {
                    continue;
                }
                let key = c.name()?;
                if c.eat("[") {
                    c.skip_group("[", "]")?;
                }
                items.push((key, value(c)?));
                if c.done() {
                    return Err(c.expected("`}`"));
                }
            }
            Val::Agg(items)
        }
        Some(Tok::Num(_) | Tok::Sym("-" | "+")) => Val::Num(c.number()?),
        Some(Tok::Name(n)) => {
            c.advance();
            let key = match index(c)? {
                Some(i) => format!("{n}[{i}]"),
                None => n.clone(),
            };
            Val::Name(key)
        }
        Some(Tok::Sym("#")) => {
            c.advance();
            c.name()?;
            Val::Other
        }
        Some(Tok::Str(_)) => {
            c.advance();
            Val::Other
        }
        _ => return Err(c.expected("a value")),
    })
}

fn value_rest(c: &mut Cursor, v: Val) -> Result<Val, PointsError> {
    // The geometric operator `A : B`: B's frame in A's, composed once both are read.
    if c.peek() == Some(&Tok::Sym(":")) {
        let mut parts = vec![v];
        while c.eat(":") {
            parts.push(value_primary(c)?);
        }
        return Ok(Val::Compose(parts));
    }
    // Arithmetic: only the running program knows.
    if matches!(c.peek(), Some(Tok::Sym("+" | "-" | "*" | "/"))) {
        while !matches!(c.peek(), None | Some(Tok::End) | Some(Tok::Sym("," | "}"))) {
            c.advance();
        }
        return Ok(Val::Other);
    }
    Ok(v)
}

struct Reader<'a> {
    file: &'a str,
    toks: &'a [lex::Token],
    routines: &'a [Routine],
    data: &'a HashMap<String, Val>,
    steps: Vec<Step>,
    frames: super::Frames,
    warnings: Vec<String>,
    called: Vec<usize>,
    vel_mm_s: Option<f64>,
    cdis_mm: Option<f64>,
    last: [f64; 6],
    calls: super::Calls,
}

impl<'a> Reader<'a> {
    fn new(
        file: &'a str,
        toks: &'a [lex::Token],
        routines: &'a [Routine],
        data: &'a HashMap<String, Val>,
    ) -> Reader<'a> {
        Reader {
            file,
            toks,
            routines,
            data,
            steps: Vec::new(),
            frames: super::Frames::default(),
            warnings: Vec::new(),
            called: Vec::new(),
            vel_mm_s: None,
            cdis_mm: None,
            last: [0.0; 6],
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
        for &(s, e) in &self.routines[i].body {
            self.calls.count(self.file)?;
            self.statement(&self.toks[s..e], depth)?;
        }
        self.calls.leave();
        Ok(())
    }

    fn resolve(&self, v: &Val) -> Val {
        let mut v = v.clone();
        for _ in 0..MAX_DEPTH {
            match &v {
                Val::Name(n) => match self.data.get(n) {
                    Some(d) => v = d.clone(),
                    None => return Val::Other,
                },
                Val::Compose(parts) => return self.compose(parts),
                _ => return v,
            }
        }
        Val::Other
    }

    /// `A : B`: the pose B in the frame A (R = Ra Rb, p = pa + Ra pb), as an aggregate.
    fn compose(&self, parts: &[Val]) -> Val {
        let mut acc: Option<crate::frames::pose::Pose> = None;
        for p in parts {
            let r = self.resolve(p);
            let Some(six) = six_of(&r) else {
                return Val::Other;
            };
            let q = super::quat_zyx_deg(six[3], six[4], six[5]);
            let pose = crate::frames::pose::from_quat([six[0], six[1], six[2]], q);
            acc = Some(match acc {
                Some(a) => a * pose,
                None => pose,
            });
        }
        let Some(pose) = acc else { return Val::Other };
        let t = pose.translation.vector;
        let (c, b, a) = pose.rotation.euler_angles();
        let items = [
            ("X", t.x),
            ("Y", t.y),
            ("Z", t.z),
            ("A", a.to_degrees()),
            ("B", b.to_degrees()),
            ("C", c.to_degrees()),
        ];
        Val::Agg(
            items
                .iter()
                .map(|(k, v)| (k.to_string(), Val::Num(*v)))
                .collect(),
        )
    }

    fn statement(&mut self, toks: &'a [lex::Token], depth: usize) -> Result<(), PointsError> {
        let mut c = Cursor::new(self.file, toks);
        let line = c.line();
        let Some(Tok::Name(first)) = c.peek() else {
            return Ok(());
        };
        c.advance();
        let file = self.file;
        match first.as_str() {
            "LIN" | "SLIN" => self.motion(&mut c, Kind::Line, line)?,
            "SPL" => self.motion(&mut c, Kind::Spline, line)?,
            "PTP" | "SPTP" => self.motion(&mut c, Kind::Joint, line)?,
            "CIRC" | "SCIRC" => self.motion(&mut c, Kind::ArcEnd, line)?,
            "$VEL.CP" => {
                c.expect("=")?;
                self.vel_mm_s = num(&self.resolve(&value(&mut c)?)).map(|v| v * 1000.0);
            }
            "$APO.CDIS" => {
                c.expect("=")?;
                self.cdis_mm = num(&self.resolve(&value(&mut c)?));
            }
            "$TOOL" | "$BASE" => {
                c.expect("=")?;
                let v = value(&mut c)?;
                self.frame(first == "$TOOL", &v, line);
            }
            "BAS" => {
                c.expect("(")?;
                c.expect("#")?;
                if c.eat_name("CP_PARAMS") && c.eat(",") {
                    self.vel_mm_s = Some(c.number()? * 1000.0);
                }
            }
            "LDAT_ACT" => {
                c.expect("=")?;
                let v = self.resolve(&value(&mut c)?);
                if let Some(vel) = v.get("VEL") {
                    self.vel_mm_s = Some(vel * 1000.0);
                }
                if let Some(d) = v.get("APO_DIST") {
                    self.cdis_mm = Some(d);
                }
            }
            "FDAT_ACT" => {
                c.expect("=")?;
                let v = self.resolve(&value(&mut c)?);
                for (key, what) in [("TOOL_NO", "tool"), ("BASE_NO", "base")] {
                    if let Some(n) = v.get(key) {
                        let note = format!(
                            "{what} {n} ({file}:{line}): its values are in the controller's \
                             $config.dat, not in these files"
                        );
                        if !self.frames.unknown.contains(&note) {
                            self.frames.unknown.push(note);
                        }
                    }
                }
            }
            "IF" | "FOR" | "WHILE" | "LOOP" | "REPEAT" | "SWITCH" | "CASE" => {
                self.warnings.push(super::control(file, line, first));
            }
            name => {
                if let Some(i) = self.routines.iter().position(|r| r.name == name) {
                    self.called.push(i);
                    self.routine(i, depth + 1)?;
                }
            }
        }
        Ok(())
    }

    /// A motion: its target (and, for a circle, its auxiliary point before it), the
    /// speed in force and the blend its approximation asks.
    fn motion(&mut self, c: &mut Cursor, kind: Kind, line: usize) -> Result<(), PointsError> {
        let first = value(c)?;
        let aux = if kind == Kind::ArcEnd {
            c.expect(",")?;
            Some(first.clone())
        } else {
            None
        };
        let target = if aux.is_some() { value(c)? } else { first };
        let mut blend = Some(0.0);
        while let Some(t) = c.advance() {
            match &t.tok {
                Tok::Name(n) if n == "C_DIS" => {
                    blend = self.cdis_mm;
                    if blend.is_none() {
                        self.warnings.push(format!(
                            "{}:{line}: C_DIS with no $APO.CDIS in the file: the planner's \
                             rounding",
                            self.file
                        ));
                    }
                }
                Tok::Name(n) if n == "C_VEL" || n == "C_ORI" || n == "C_PTP" => {
                    blend = None;
                }
                Tok::Name(n) if n == "CA" => self.warnings.push(format!(
                    "{}:{line}: CA (a circle's angle) is not read: the arc ends at its target",
                    self.file
                )),
                _ => {}
            }
        }
        if let Some(aux) = aux {
            let Some((p, q)) = self.pose(&aux) else {
                return self.skip(line, "its auxiliary point");
            };
            self.push(Kind::ArcVia, p, q, None, line, "the auxiliary point".into());
        }
        let label = match &target {
            Val::Name(n) => n.clone(),
            _ => "an aggregate".into(),
        };
        match self.pose(&target) {
            Some((p, q)) => {
                self.push(kind, p, q, blend, line, label);
                Ok(())
            }
            None => {
                if kind == Kind::ArcEnd {
                    self.steps.pop();
                }
                self.skip(line, &label)
            }
        }
    }

    fn skip(&mut self, line: usize, what: &str) -> Result<(), PointsError> {
        self.warnings.push(format!(
            "{}:{line}: the move to {what} is skipped: an axis position, a value not in the \
             files, or one computed at run time",
            self.file
        ));
        Ok(())
    }

    fn push(
        &mut self,
        kind: Kind,
        p: [f64; 3],
        q: [f64; 4],
        blend: Option<f64>,
        line: usize,
        label: String,
    ) {
        self.steps.push(Step {
            kind,
            pos_mm: p,
            orient: Orient::Quat(q),
            speed_mm_s: self.vel_mm_s,
            blend_mm: blend,
            line,
            label,
        });
    }

    /// A Cartesian aggregate's position and quaternion; missing components keep the last
    /// point's. None for an axis aggregate or an unknown value.
    fn pose(&mut self, v: &Val) -> Option<([f64; 3], [f64; 4])> {
        let v = self.resolve(v);
        let Val::Agg(_) = v else { return None };
        if ["X", "Y", "Z", "A", "B", "C"]
            .iter()
            .all(|k| v.get(k).is_none())
        {
            return None;
        }
        let mut six = self.last;
        for (i, k) in ["X", "Y", "Z", "A", "B", "C"].iter().enumerate() {
            if let Some(x) = v.get(k) {
                six[i] = x;
            }
        }
        if !six.iter().all(|x| x.is_finite()) {
            return None;
        }
        self.last = six;
        Some((
            [six[0], six[1], six[2]],
            super::quat_zyx_deg(six[3], six[4], six[5]),
        ))
    }

    fn frame(&mut self, tool: bool, v: &Val, line: usize) {
        let label = match v {
            Val::Name(n) => n.clone(),
            _ => "an aggregate".into(),
        };
        let r = self.resolve(v);
        let six: Option<Vec<f64>> = ["X", "Y", "Z", "A", "B", "C"]
            .iter()
            .map(|k| r.get(k).or(matches!(r, Val::Agg(_)).then_some(0.0)))
            .collect();
        let Some(six) = six.filter(|_| matches!(r, Val::Agg(_))) else {
            self.frames.unknown.push(format!(
                "{} {label} ({}:{line}): its values are not in these files",
                if tool { "$TOOL" } else { "$BASE" },
                self.file
            ));
            return;
        };
        let q = super::quat_zyx_deg(six[3], six[4], six[5]);
        let frame = Frame {
            pos: super::pos_of([six[0], six[1], six[2]], q),
            from: format!("{}:{line} ({label})", self.file),
        };
        if tool {
            self.frames.tool.get_or_insert(frame);
        } else {
            self.frames.uframe.get_or_insert(frame);
        }
    }
}

/// An aggregate's X Y Z A B C, the missing ones 0 (a FRAME written in part).
fn six_of(v: &Val) -> Option<[f64; 6]> {
    let Val::Agg(_) = v else { return None };
    let keys = ["X", "Y", "Z", "A", "B", "C"];
    if keys.iter().all(|k| v.get(k).is_none()) {
        return None;
    }
    Some(keys.map(|k| v.get(k).unwrap_or(0.0)))
}

fn num(v: &Val) -> Option<f64> {
    match v {
        Val::Num(x) => Some(*x),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets_from_the_dat_speeds_and_blends() {
        let src = "&ACCESS RVP\nDEF seam( )\n$VEL.CP = 0.2\n$APO.CDIS = 5\n\
                   $TOOL = {X 0, Y 0, Z 150, A 0, B 0, C 0}\n\
                   PTP HOME\nLIN P1\nLIN P2 C_DIS\nCIRC P3, P4 C_DIS\nLIN {X 50}\nEND\n";
        let dat = "DEFDAT seam\nDECL E6POS P1={X 0,Y 0,Z 0,A 0,B 90,C 0,S 6,T 27}\n\
                   DECL E6POS P2={X 100,Y 0,Z 0,A 0,B 90,C 0}\n\
                   DECL POS P3={X 150,Y 50,Z 0,A 0,B 90,C 0}\n\
                   DECL POS P4={X 100,Y 100,Z 0,A 0,B 90,C 0}\nENDDAT\n";
        let p = read(
            "s.src",
            src,
            &Some(("s.dat".into(), dat.into())),
            &ReadOptions::default(),
        )
        .unwrap();
        assert_eq!(p.steps.len(), 5, "{:?}", p.warnings);
        assert_eq!(p.steps[0].blend_mm, Some(0.0));
        assert_eq!(p.steps[1].blend_mm, Some(5.0));
        assert_eq!(p.steps[2].kind, Kind::ArcVia);
        assert_eq!(p.steps[4].pos_mm, [50.0, 100.0, 0.0]);
        assert_eq!(p.steps[4].speed_mm_s, Some(200.0));
        assert_eq!(
            p.frames.tool.as_ref().unwrap().pos.xyz_mm,
            [0.0, 0.0, 150.0]
        );
    }
}
