//! ABB RAPID modules (`.mod`, `.prg`, `.modx`, `.sys`), read statically: `MoveL`, `MoveC`,
//! `MoveJ`, the arc-welding `ArcL`/`ArcLStart`/`ArcLEnd`/`ArcC`/`ArcCStart`/`ArcCEnd`,
//! `TriggL`/`TriggC`/`TriggJ` and the `...DO` moves; `robtarget` literals and
//! `CONST`/`PERS`/`VAR` declarations (arrays too), `Offs(p, dx, dy, dz)` (in the work
//! object) and `RelTool(p, dx, dy, dz)` (along the tool's axes) of declared data;
//! calls of the module's own routines, followed.
//!
//! - A robtarget is `[[x, y, z], [q1, q2, q3, q4], [cf1, cf4, cf6, cfx], [eax_a, ...]]`,
//!   the quaternion `[w, x, y, z]` in the work object.
//! - `speeddata` `[v_tcp, v_ori, v_leax, v_reax]`: the file's own first (one may shadow a
//!   standard name), then the standard `v5`..`v7000` and `vmax`; `\V:=` replaces v_tcp.
//! - `zonedata` `[finep, pzone_tcp, ...]`: the file's own, then `fine` (0), `z0` (0.3 mm)
//!   and `zN` (N mm); `\Z:=` replaces pzone_tcp.
//! - While the arc burns (the moves after an `...Start` or `\On`, to the `...End` or `\Off`
//!   that ends it) the travel speed is the `welddata`'s weld speed, its first component
//!   (RobotWare Arc's `weld_speed`, mm/s), not the move's speeddata.
//! - `tooldata` `[robhold, [[x, y, z], [q]], load]` and `wobjdata` `[robhold, ufprog,
//!   ufmec, uframe, oframe]` declared in the file become the plan's `$TOOL` and `$UFRAME`
//!   (the work object's uframe times its oframe).

use std::collections::HashMap;

use super::lex::{self, Cursor, Syntax, Tok};
use super::{Frame, Frames, Kind, Orient, Program, ReadOptions, Step};
use crate::io::points_csv::PointsError;

const SYNTAX: Syntax = Syntax {
    comments: &["!"],
    semicolon_ends: true,
    newline_ends: false,
    name_chars: "",
    quotes: "\"",
};

/// The standard speeddata's v_tcp, mm/s (RAPID reference, "speeddata").
const SPEEDS: [u32; 25] = [
    5, 10, 20, 30, 40, 50, 60, 80, 100, 150, 200, 300, 400, 500, 600, 800, 1000, 1500, 2000, 2500,
    3000, 4000, 5000, 6000, 7000,
];

/// How deep calls of the module's routines are followed.
const MAX_DEPTH: usize = 16;

/// A value as written: what static reading can know of it.
#[derive(Clone, Debug, PartialEq)]
enum Val {
    Num(f64),
    Str(String),
    Bool(bool),
    List(Vec<Val>),
    Name(String),
    /// `name{i}`: an array's element.
    Index(String, usize),
    Call(String, Vec<Val>),
    /// What only the running program knows, with what it is.
    Runtime(String),
}

/// A routine: its name and its statements as token ranges.
struct Routine {
    name: String,
    line: usize,
    body: Vec<(usize, usize)>,
}

/// The module's data and routines.
struct Module {
    data: HashMap<String, Val>,
    routines: Vec<Routine>,
    skipped: Vec<String>,
}

/// Reads a RAPID module: the routine `opts.routine`, else `main`, else the first with
/// Cartesian moves.
pub fn read(file: &str, text: &str, opts: &ReadOptions) -> Result<Program, PointsError> {
    let toks = lex::lex(file, text, SYNTAX)?;
    let module = walk(file, &toks)?;
    let names: Vec<String> = module.routines.iter().map(|r| r.name.clone()).collect();
    let pick = super::pick_routine(file, &names, opts.routine.as_deref(), |i| {
        let mut probe = Reader::new(file, &toks, &module);
        probe.routine(i, 0).is_ok() && super::plannable(&probe.steps)
    })?;
    let mut reader = Reader::new(file, &toks, &module);
    reader.routine(pick, 0)?;
    let mut warnings = module.skipped.clone();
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

/// The module's declarations and its routines' statements.
fn walk(file: &str, toks: &[lex::Token]) -> Result<Module, PointsError> {
    let mut c = Cursor::new(file, toks);
    let mut module = Module {
        data: HashMap::new(),
        routines: Vec::new(),
        skipped: Vec::new(),
    };
    let mut current: Option<Routine> = None;
    while let Some(tok) = c.peek() {
        let line = c.line();
        let first = match tok {
            Tok::Name(n) => n.clone(),
            Tok::End => {
                c.advance();
                continue;
            }
            other => return Err(c.expected(&format!("a statement, not {}", lex::describe(other)))),
        };
        match first.as_str() {
            "PROC" | "FUNC" | "TRAP" => {
                c.advance();
                if first == "FUNC" {
                    c.name()?; // its type
                }
                let name = c.name()?;
                rest_of_line(&mut c, line);
                if let Some(r) = current.take() {
                    module.routines.push(r);
                }
                current = Some(Routine {
                    name,
                    line,
                    body: Vec::new(),
                });
            }
            "ENDPROC" | "ENDFUNC" | "ENDTRAP" => {
                rest_of_line(&mut c, line);
                if let Some(r) = current.take() {
                    module.routines.push(r);
                }
            }
            "MODULE" | "ENDMODULE" | "ELSE" | "ENDIF" | "ENDWHILE" | "ENDFOR" | "ENDTEST"
            | "DEFAULT" | "ERROR" | "UNDO" | "BACKWARD" | "RECORD" | "ENDRECORD" => {
                rest_of_line(&mut c, line);
            }
            "IF" | "ELSEIF" | "WHILE" | "FOR" | "TEST" | "CASE" => {
                c.advance();
                let compact = control(&mut c, line);
                module.skipped.push(if compact {
                    format!(
                        "{file}:{line}: {first}: a one-line condition is not followed: its \
                         statement is skipped"
                    )
                } else {
                    super::control(file, line, &first)
                });
            }
            "LOCAL" | "TASK" | "CONST" | "PERS" | "VAR" => {
                declaration(&mut c, &mut module.data)?;
            }
            _ => {
                let start = c.at;
                c.skip_statement();
                match current.as_mut() {
                    Some(r) => r.body.push((start, c.at)),
                    None => module.skipped.push(format!(
                        "{file}:{line}: a statement outside a routine: skipped"
                    )),
                }
            }
        }
    }
    if let Some(r) = current.take() {
        module.routines.push(r);
    }
    Ok(module)
}

/// Skips the tokens left on `line` (a block's header or its end).
fn rest_of_line(c: &mut Cursor, line: usize) {
    while c.toks.get(c.at).is_some_and(|t| t.line == line) {
        c.advance();
    }
}

/// Skips a condition or loop header to its `THEN`/`DO`/`:`; a compact `IF cond stmt;`
/// (no `THEN`) is skipped whole. Returns whether it was compact.
fn control(c: &mut Cursor, line: usize) -> bool {
    while let Some(t) = c.toks.get(c.at) {
        match &t.tok {
            Tok::Name(n) if n == "THEN" || n == "DO" => {
                c.advance();
                return false;
            }
            Tok::Sym(":") if t.line == line => {
                c.advance();
                return false;
            }
            Tok::End => {
                c.advance();
                return true;
            }
            _ if t.line != line && !matches!(t.tok, Tok::Sym(_) | Tok::Num(_)) => return false,
            _ => {
                c.advance();
            }
        }
    }
    false
}

/// `[LOCAL|TASK] CONST|PERS|VAR type name[{n}] [:= value];` into `data`.
fn declaration(c: &mut Cursor, data: &mut HashMap<String, Val>) -> Result<(), PointsError> {
    while c.eat_name("LOCAL") || c.eat_name("TASK") {}
    if !(c.eat_name("CONST") || c.eat_name("PERS") || c.eat_name("VAR")) {
        return Err(c.expected("CONST, PERS or VAR"));
    }
    c.name()?;
    let name = c.name()?;
    if c.eat("{") {
        c.skip_group("{", "}")?;
    }
    if c.eat(":=") {
        let v = value(c)?;
        data.insert(name, v);
    }
    if !c.eat_end() {
        return Err(c.expected("`;`"));
    }
    Ok(())
}

/// One value: a literal, a name, an array element, a call, or an expression (runtime).
fn value(c: &mut Cursor) -> Result<Val, PointsError> {
    let v = primary(c)?;
    if matches!(c.peek(), Some(Tok::Sym("+" | "-" | "*" | "/" | "."))) {
        skip_expression(c)?;
        return Ok(Val::Runtime("an expression".into()));
    }
    Ok(v)
}

fn primary(c: &mut Cursor) -> Result<Val, PointsError> {
    if c.eat("[") {
        let mut items = Vec::new();
        if c.eat("]") {
            return Ok(Val::List(items));
        }
        loop {
            items.push(value(c)?);
            if c.eat("]") {
                return Ok(Val::List(items));
            }
            c.expect(",")?;
        }
    }
    match c.peek() {
        Some(Tok::Num(_)) | Some(Tok::Sym("-" | "+")) => Ok(Val::Num(c.number()?)),
        Some(Tok::Str(s)) => {
            c.advance();
            Ok(Val::Str(s.clone()))
        }
        Some(Tok::Name(n)) => {
            c.advance();
            match n.as_str() {
                "TRUE" => return Ok(Val::Bool(true)),
                "FALSE" => return Ok(Val::Bool(false)),
                _ => {}
            }
            if c.eat("(") {
                let mut args = Vec::new();
                while !c.eat(")") {
                    if c.eat("\\") {
                        c.name()?;
                        if c.eat(":=") {
                            value(c)?;
                        }
                    } else if !c.eat(",") {
                        args.push(value(c)?);
                    }
                    if c.done() {
                        return Err(c.expected("`)`"));
                    }
                }
                return Ok(Val::Call(n.clone(), args));
            }
            if c.eat("{") {
                let i = c.number()?;
                if !c.eat("}") {
                    c.skip_group("{", "}")?;
                    return Ok(Val::Runtime(format!("an element of {n}")));
                }
                return Ok(Val::Index(n.clone(), i as usize));
            }
            Ok(Val::Name(n.clone()))
        }
        _ => Err(c.expected("a value")),
    }
}

/// Skips the rest of an expression, to a `,`, `;`, `]` or `)` outside brackets.
fn skip_expression(c: &mut Cursor) -> Result<(), PointsError> {
    loop {
        match c.peek() {
            None | Some(Tok::End) | Some(Tok::Sym("," | "]" | ")")) => return Ok(()),
            Some(Tok::Sym("(")) => {
                c.advance();
                c.skip_group("(", ")")?;
            }
            Some(Tok::Sym("[")) => {
                c.advance();
                c.skip_group("[", "]")?;
            }
            _ => {
                c.advance();
            }
        }
    }
}

/// Walks a routine's statements into steps.
struct Reader<'a> {
    file: &'a str,
    toks: &'a [lex::Token],
    module: &'a Module,
    steps: Vec<Step>,
    frames: Frames,
    warnings: Vec<String>,
    called: Vec<usize>,
    /// The welddata's weld speed while an arc burns.
    burning: Option<Option<f64>>,
    tool_name: Option<String>,
    wobj_name: Option<String>,
    calls: super::Calls,
}

/// An instruction's arguments: positional values and the optional `\Name[:=value]` ones.
struct Args {
    pos: Vec<Val>,
    opt: Vec<(String, Option<Val>)>,
}

impl Args {
    fn opt(&self, name: &str) -> Option<&Option<Val>> {
        self.opt.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }
}

impl<'a> Reader<'a> {
    fn new(file: &'a str, toks: &'a [lex::Token], module: &'a Module) -> Reader<'a> {
        Reader {
            file,
            toks,
            module,
            steps: Vec::new(),
            frames: Frames::default(),
            warnings: Vec::new(),
            called: Vec::new(),
            burning: None,
            tool_name: None,
            wobj_name: None,
            calls: super::Calls::default(),
        }
    }

    fn routine(&mut self, index: usize, depth: usize) -> Result<(), PointsError> {
        let r = &self.module.routines[index];
        if depth > MAX_DEPTH {
            self.warnings.push(format!(
                "{}:{}: calls nested deeper than {MAX_DEPTH}: {} not followed",
                self.file, r.line, r.name
            ));
            return Ok(());
        }
        if !self.calls.enter(index) {
            self.warnings.push(super::recursion(self.file, &r.name));
            return Ok(());
        }
        for &(start, end) in &r.body {
            self.calls.count(self.file)?;
            self.statement(&self.toks[start..end], depth)?;
        }
        self.calls.leave();
        Ok(())
    }

    fn statement(&mut self, toks: &'a [lex::Token], depth: usize) -> Result<(), PointsError> {
        let mut c = Cursor::new(self.file, toks);
        let line = c.line();
        let Some(Tok::Name(name)) = c.peek() else {
            return Ok(());
        };
        c.advance();
        if let Some(i) = self.module.routines.iter().position(|r| &r.name == name)
            && matches!(
                c.peek(),
                Some(Tok::End) | None | Some(Tok::Num(_)) | Some(Tok::Name(_))
            )
        {
            self.called.push(i);
            return self.routine(i, depth + 1);
        }
        let kind = match name.as_str() {
            "MOVEL" | "MOVELDO" | "TRIGGL" | "MOVELSYNC" => Some((Kind::Line, false)),
            "MOVEJ" | "MOVEJDO" | "TRIGGJ" | "MOVEJSYNC" => Some((Kind::Joint, false)),
            "MOVEC" | "MOVECDO" | "TRIGGC" | "MOVECSYNC" => Some((Kind::ArcEnd, false)),
            "ARCL" | "ARCLSTART" | "ARCLEND" => Some((Kind::Line, true)),
            "ARCC" | "ARCCSTART" | "ARCCEND" => Some((Kind::ArcEnd, true)),
            _ => None,
        };
        if name.contains(':') || toks.iter().any(|t| t.tok == Tok::Sym(":=")) && kind.is_none() {
            return self.runtime_assign(toks, line);
        }
        let Some((kind, arc)) = kind else {
            if name.starts_with("MOVE") || name.starts_with("SEARCH") || name.starts_with("ARC") {
                self.warnings.push(format!(
                    "{}:{line}: {name} is not a move pathtune reads: skipped",
                    self.file
                ));
            }
            return Ok(());
        };
        let args = self.args(&mut c)?;
        self.instruction(name, kind, arc, &args, line)
    }

    /// An assignment: a target given a value at run time is not followed.
    fn runtime_assign(&mut self, toks: &[lex::Token], line: usize) -> Result<(), PointsError> {
        if let Some(Tok::Name(n)) = toks.first().map(|t| &t.tok)
            && self.module.data.contains_key(n)
        {
            self.warnings.push(format!(
                "{}:{line}: {n} is assigned at run time: its declared value is used",
                self.file
            ));
        }
        Ok(())
    }

    fn args(&self, c: &mut Cursor) -> Result<Args, PointsError> {
        let mut args = Args {
            pos: Vec::new(),
            opt: Vec::new(),
        };
        loop {
            if c.eat_end() || c.done() {
                return Ok(args);
            }
            if c.eat("\\") {
                let n = c.name()?;
                let v = if c.eat(":=") { Some(value(c)?) } else { None };
                args.opt.push((n, v));
            } else if !c.eat(",") {
                args.pos.push(value(c)?);
            }
        }
    }

    fn instruction(
        &mut self,
        name: &str,
        kind: Kind,
        arc: bool,
        args: &Args,
        line: usize,
    ) -> Result<(), PointsError> {
        let circ = kind == Kind::ArcEnd;
        let need = if arc {
            6 + usize::from(circ)
        } else {
            4 + usize::from(circ)
        };
        if args.pos.len() < need.min(4) {
            return Err(super::syntax(
                self.file,
                line,
                1,
                format!(
                    "{name} takes at least {need} arguments, found {}",
                    args.pos.len()
                ),
            ));
        }
        let target_at = usize::from(circ);
        let speed = self.speed(&args.pos[target_at + 1], args, line);
        let zone_at = if arc {
            args.pos.len().saturating_sub(2)
        } else {
            target_at + 2
        };
        let blend = args.pos.get(zone_at).and_then(|z| self.zone(z, args, line));
        let tool_at = if arc {
            args.pos.len() - 1
        } else {
            target_at + 3
        };
        if kind != Kind::Joint {
            self.frames_of(args.pos.get(tool_at), args, line);
        }
        let weld = arc.then(|| self.weld_speed(args.pos.get(target_at + 3), line));
        let starts = name.ends_with("START") || args.opt("ON").is_some();
        let ends = name.ends_with("END") || args.opt("OFF").is_some();
        // The move that reaches an arc's start runs at its speeddata; the moves while the
        // arc burns at the weld speed.
        let speed = match (self.burning, weld) {
            (Some(w), _) if arc => w.or(speed),
            _ => speed,
        };
        if arc && starts {
            self.burning = Some(weld.flatten());
        }
        if circ {
            let via = self.target(&args.pos[0], line)?;
            if let Some((p, q, label)) = via {
                self.push(Kind::ArcVia, p, q, speed, None, line, label);
            } else {
                return Ok(());
            }
        }
        if let Some((p, q, label)) = self.target(&args.pos[target_at], line)? {
            self.push(kind, p, q, speed, blend, line, label);
        } else if circ {
            self.steps.pop();
        }
        if arc && ends {
            self.burning = None;
        }
        Ok(())
    }

    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        kind: Kind,
        pos_mm: [f64; 3],
        quat: [f64; 4],
        speed_mm_s: Option<f64>,
        blend_mm: Option<f64>,
        line: usize,
        label: String,
    ) {
        self.steps.push(Step {
            kind,
            pos_mm,
            orient: Orient::Quat(quat),
            speed_mm_s,
            blend_mm,
            line,
            label,
        });
    }

    /// A value with names resolved through the module's data (depth-limited).
    fn resolve(&self, v: &Val, depth: usize) -> Val {
        if depth > MAX_DEPTH {
            return Val::Runtime("a chain of names too deep".into());
        }
        match v {
            Val::Name(n) => match self.module.data.get(n) {
                Some(d) => self.resolve(d, depth + 1),
                None => Val::Runtime(format!("{n}, not declared in the file")),
            },
            Val::Index(n, i) => match self.module.data.get(n) {
                Some(Val::List(items)) if (1..=items.len()).contains(i) => {
                    self.resolve(&items[i - 1], depth + 1)
                }
                _ => Val::Runtime(format!("{n}{{{i}}}, not in the file")),
            },
            Val::List(items) => {
                Val::List(items.iter().map(|x| self.resolve(x, depth + 1)).collect())
            }
            Val::Call(f, args) if f == "OFFS" && args.len() == 4 => {
                let base = self.resolve(&args[0], depth + 1);
                let d: Vec<Option<f64>> = args[1..]
                    .iter()
                    .map(|a| num(&self.resolve(a, depth + 1)))
                    .collect();
                match (robtarget(&base), d.as_slice()) {
                    (Some((p, _)), [Some(dx), Some(dy), Some(dz)]) => {
                        let Val::List(mut items) = base else {
                            unreachable!("a robtarget is a list")
                        };
                        items[0] =
                            Val::List([p[0] + dx, p[1] + dy, p[2] + dz].map(Val::Num).to_vec());
                        Val::List(items)
                    }
                    _ => Val::Runtime("Offs of values known only at run time".into()),
                }
            }
            Val::Call(f, args) if f == "RELTOOL" && args.len() == 4 => {
                let base = self.resolve(&args[0], depth + 1);
                let d: Vec<Option<f64>> = args[1..]
                    .iter()
                    .map(|a| num(&self.resolve(a, depth + 1)))
                    .collect();
                match (robtarget(&base), d.as_slice()) {
                    (Some((p, q)), [Some(dx), Some(dy), Some(dz)]) => {
                        // The offset along the tool's own axes: p + R(q) d.
                        let r = crate::frames::euler::matrix_from_quat(super::unit(q));
                        let moved: [f64; 3] = std::array::from_fn(|i| {
                            p[i] + r[i][0] * dx + r[i][1] * dy + r[i][2] * dz
                        });
                        let Val::List(mut items) = base else {
                            unreachable!("a robtarget is a list")
                        };
                        items[0] = Val::List(moved.map(Val::Num).to_vec());
                        Val::List(items)
                    }
                    _ => Val::Runtime("RelTool of values known only at run time".into()),
                }
            }
            Val::Call(f, _) => Val::Runtime(format!("{f}(...), computed at run time")),
            other => other.clone(),
        }
    }

    /// A target's position, quaternion and label; none (with a warning) where only the
    /// running program knows it.
    #[allow(clippy::type_complexity)]
    fn target(
        &mut self,
        v: &Val,
        line: usize,
    ) -> Result<Option<([f64; 3], [f64; 4], String)>, PointsError> {
        let label = match v {
            Val::Name(n) => n.clone(),
            Val::Index(n, i) => format!("{n}{{{i}}}"),
            Val::Call(f, _) => format!("{f}(...)"),
            _ => "a robtarget literal".into(),
        };
        let resolved = self.resolve(v, 0);
        match robtarget(&resolved) {
            Some((p, q)) => Ok(Some((p, super::unit(q), label))),
            None => {
                let why = match resolved {
                    Val::Runtime(w) => w,
                    _ => "not a robtarget".into(),
                };
                self.warnings.push(format!(
                    "{}:{line}: the move to {label} is skipped: {why}",
                    self.file
                ));
                Ok(None)
            }
        }
    }

    /// The TCP speed of a speeddata argument, mm/s; `\V:=` replaces it.
    fn speed(&mut self, v: &Val, args: &Args, line: usize) -> Option<f64> {
        if let Some(Some(x)) = args.opt("V")
            && let Some(s) = num(&self.resolve(x, 0))
        {
            return Some(s);
        }
        if args.opt("T").is_some() {
            self.warnings.push(format!(
                "{}:{line}: a move timed by \\T: its speed is not known statically",
                self.file
            ));
            return None;
        }
        let Val::Name(n) = v else {
            return list_first(&self.resolve(v, 0));
        };
        if let Some(d) = self.module.data.get(n) {
            return list_first(&self.resolve(d, 0));
        }
        if n == "VMAX" {
            return Some(5000.0);
        }
        let standard = n
            .strip_prefix('V')
            .and_then(|s| s.parse::<u32>().ok())
            .filter(|s| SPEEDS.contains(s));
        if standard.is_none() {
            self.warnings.push(format!(
                "{}:{line}: speeddata {n} is not in the file nor standard: the speed before \
                 goes on",
                self.file
            ));
        }
        standard.map(f64::from)
    }

    /// The blend of a zonedata argument, mm; `\Z:=` replaces it.
    fn zone(&mut self, v: &Val, args: &Args, line: usize) -> Option<f64> {
        if let Some(Some(x)) = args.opt("Z")
            && let Some(z) = num(&self.resolve(x, 0))
        {
            return Some(z);
        }
        let Val::Name(n) = v else {
            return zonedata(&self.resolve(v, 0));
        };
        if let Some(d) = self.module.data.get(n) {
            return zonedata(&self.resolve(d, 0));
        }
        match n.as_str() {
            "FINE" => Some(0.0),
            "Z0" => Some(0.3),
            _ => {
                let z = n.strip_prefix('Z').and_then(|s| s.parse::<u32>().ok());
                if z.is_none() {
                    self.warnings.push(format!(
                        "{}:{line}: zonedata {n} is not in the file nor standard: the \
                         planner's rounding",
                        self.file
                    ));
                }
                z.map(f64::from)
            }
        }
    }

    /// The weld speed of a welddata argument (its first component), mm/s.
    fn weld_speed(&mut self, v: Option<&Val>, line: usize) -> Option<f64> {
        let found = v.and_then(|v| list_first(&self.resolve(v, 0)));
        if found.is_none() {
            self.warnings.push(format!(
                "{}:{line}: the welddata is not in the file: the move's speeddata is used \
                 while the arc burns",
                self.file
            ));
        }
        found
    }

    /// The tool and work object of a Cartesian move, as the plan's frames (the first
    /// move's; a change is said).
    fn frames_of(&mut self, tool: Option<&Val>, args: &Args, line: usize) {
        let tool = match tool {
            Some(Val::Name(n)) => n.clone(),
            _ => return,
        };
        let wobj = match args.opt("WOBJ") {
            Some(Some(Val::Name(n))) => n.clone(),
            _ => "WOBJ0".into(),
        };
        for (name, is_tool) in [(tool, true), (wobj, false)] {
            let kept = if is_tool {
                &self.tool_name
            } else {
                &self.wobj_name
            };
            match kept.clone() {
                Some(old) if old != name => self.warnings.push(format!(
                    "{}:{line}: the {} changes from {old} to {name}: the plan keeps {old}",
                    self.file,
                    if is_tool { "tool" } else { "work object" }
                )),
                Some(_) => {}
                None => {
                    let frame = self.frame(&name, is_tool);
                    if is_tool {
                        self.tool_name = Some(name);
                        self.frames.tool = frame;
                    } else {
                        self.wobj_name = Some(name);
                        self.frames.uframe = frame;
                    }
                }
            }
        }
    }

    fn frame(&self, name: &str, is_tool: bool) -> Option<Frame> {
        let from = |what: &str| format!("{} ({name}{what})", self.file);
        if name == "TOOL0" || name == "WOBJ0" {
            return Some(Frame {
                pos: crate::frames::Pos::default(),
                from: from(if is_tool {
                    ": the flange"
                } else {
                    ": the world"
                }),
            });
        }
        let Val::List(items) = self.resolve(self.module.data.get(name)?, 0) else {
            return None;
        };
        let pose =
            |v: &Val| robtarget(v).map(|(p, q)| crate::frames::pose::from_quat(p, super::unit(q)));
        let pose = if is_tool {
            pose(items.get(1)?)?
        } else {
            pose(items.get(3)?)? * pose(items.get(4)?)?
        };
        Some(Frame {
            pos: crate::frames::pose::to_pos(&pose),
            from: from(""),
        })
    }
}

fn num(v: &Val) -> Option<f64> {
    match v {
        Val::Num(x) => Some(*x),
        _ => None,
    }
}

fn list_first(v: &Val) -> Option<f64> {
    match v {
        Val::List(items) => items.first().and_then(num),
        _ => None,
    }
}

/// `[finep, pzone_tcp, ...]`: 0 for a stop point, else pzone_tcp.
fn zonedata(v: &Val) -> Option<f64> {
    match v {
        Val::List(items) => match items.first() {
            Some(Val::Bool(true)) => Some(0.0),
            _ => items.get(1).and_then(num),
        },
        _ => None,
    }
}

/// `[[x, y, z], [q1, q2, q3, q4], ...]` (a robtarget, a pose): position and quaternion.
fn robtarget(v: &Val) -> Option<([f64; 3], [f64; 4])> {
    let Val::List(items) = v else { return None };
    let nums = |v: &Val, n: usize| -> Option<Vec<f64>> {
        match v {
            Val::List(xs) if xs.len() == n => xs.iter().map(num).collect(),
            _ => None,
        }
    };
    let p = nums(items.first()?, 3)?;
    let q = nums(items.get(1)?, 4)?;
    let finite = p.iter().chain(&q).all(|x| x.is_finite());
    finite.then(|| ([p[0], p[1], p[2]], [q[0], q[1], q[2], q[3]]))
}

#[cfg(test)]
mod tests {
    use super::*;

    const MODULE: &str = "MODULE Seam\n\
        PERS tooldata tGun := [TRUE,[[0,0,200],[1,0,0,0]],[1,[0,0,1],[1,0,0,0],0,0,0]];\n\
        CONST robtarget p1 := [[0,0,0],[0,0,1,0],[0,0,0,0],[9E9,9E9,9E9,9E9,9E9,9E9]];\n\
        CONST robtarget p2 := [[100,0,0],[0,0,1,0],[0,0,0,0],[9E9,9E9,9E9,9E9,9E9,9E9]];\n\
        VAR speeddata v100 := [42,500,5000,1000];\n\
        PERS welddata wd1 := [7,0,[0,0,0,0,0,0,0,0,0],[0,0,0,0,0,0,0,0,0]];\n\
        PROC main()\n\
          MoveJ Offs(p1,0,0,50), v1000, z50, tGun;\n\
          MoveL p1, v200, fine, tGun;\n\
          MoveL p2, v100, z10, tGun;\n\
          ArcLStart Offs(p2,0,100,0), v100, sm1, wd1, fine, tGun;\n\
          ArcL Offs(p2,100,100,0), v100, sm1, wd1, z1, tGun;\n\
          ArcLEnd Offs(p2,100,200,0), v100, sm1, wd1, fine, tGun;\n\
          MoveJ Offs(p2,0,0,50), v1000, z50, tGun;\n\
        ENDPROC\n\
        PROC other()\n\
          MoveL p2, v5, fine, tool0;\n\
        ENDPROC\n\
        ENDMODULE\n";

    #[test]
    fn moves_speeds_zones_welds_and_frames() {
        let p = read("s.mod", MODULE, &ReadOptions::default()).unwrap();
        assert_eq!(p.routine, "MAIN");
        assert_eq!(p.other_routines, vec!["OTHER".to_string()]);
        let pos: Vec<[f64; 3]> = p.steps.iter().map(|s| s.pos_mm).collect();
        assert_eq!(pos[0], [0.0, 0.0, 50.0]);
        assert_eq!(pos[3], [100.0, 100.0, 0.0]);
        let speeds: Vec<Option<f64>> = p.steps.iter().map(|s| s.speed_mm_s).collect();
        // v100 is the file's own (42 mm/s); the arc burns at wd1's 7 mm/s after its start.
        assert_eq!(
            speeds,
            vec![
                Some(1000.0),
                Some(200.0),
                Some(42.0),
                Some(42.0),
                Some(7.0),
                Some(7.0),
                Some(1000.0)
            ]
        );
        let blends: Vec<Option<f64>> = p.steps.iter().map(|s| s.blend_mm).collect();
        assert_eq!(blends[2], Some(10.0));
        assert_eq!(blends[4], Some(1.0));
        assert_eq!(blends[1], Some(0.0));
        assert_eq!(
            p.frames.tool.as_ref().unwrap().pos.xyz_mm,
            [0.0, 0.0, 200.0]
        );
    }
}
