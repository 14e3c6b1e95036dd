//! The tokens the robot languages share (names, numbers, strings, symbols, statement
//! ends), each with its line and column, and a cursor the readers walk them with.
//!
//! Numbers and names are taken with `winnow`'s parsers (its `float` is the Rust grammar
//! of a decimal number, exponent included); the statements above are walked by hand in
//! each reader: their grammars are a few statements each, read for their moves only, and
//! an error must name the line and column of the token that was not expected.

use winnow::prelude::*;
use winnow::token::take_while;

use super::syntax;
use crate::io::points_csv::PointsError;

/// A token's kind; names are upper-cased (every language here ignores case).
#[derive(Clone, Debug, PartialEq)]
pub enum Tok {
    Name(String),
    Num(f64),
    Str(String),
    Sym(&'static str),
    /// The end of a statement: a line's end, or `;` where it ends statements.
    End,
}

/// A token where it stands: 1-based line and column.
#[derive(Clone, Debug, PartialEq)]
pub struct Token {
    pub tok: Tok,
    pub line: usize,
    pub col: usize,
}

/// What a language's text looks like to the lexer.
#[derive(Clone, Copy, Debug)]
pub struct Syntax {
    /// What starts a comment to the line's end.
    pub comments: &'static [&'static str],
    /// `;` ends a statement (RAPID, Fanuc); else it is a comment if listed there.
    pub semicolon_ends: bool,
    /// A line's end ends a statement (KRL, PDL2, Fanuc); else it is white space (RAPID).
    pub newline_ends: bool,
    /// Characters a name may hold beside letters, digits and `_`.
    pub name_chars: &'static str,
    /// The quote of strings: `"` or `'`.
    pub quotes: &'static str,
}

/// The two- and one-character symbols, longest first.
const SYMBOLS: [&str; 27] = [
    ":=", "<>", "<=", ">=", "..", "(", ")", "[", "]", "{", "}", ",", ":", "=", "+", "-", "*", "/",
    "<", ">", ".", "\\", "#", "%", ";", "&", "|",
];

/// The tokens of `text`; an unterminated string or a character no language here has is
/// an error naming its line and column.
pub fn lex(file: &str, text: &str, syn: Syntax) -> Result<Vec<Token>, PointsError> {
    let mut out = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let mut rest = raw;
        loop {
            rest = rest.trim_start_matches([' ', '\t', '\r', '\u{c}']);
            let col = raw.len() - rest.len() + 1;
            let Some(c) = rest.chars().next() else { break };
            if syn.comments.iter().any(|m| rest.starts_with(m)) {
                break;
            }
            let push = |tok: Tok, out: &mut Vec<Token>| out.push(Token { tok, line, col });
            if c == ';' && syn.semicolon_ends {
                push(Tok::End, &mut out);
                rest = &rest[1..];
            } else if syn.quotes.contains(c) {
                let Some(end) = rest[1..].find(c) else {
                    return Err(syntax(
                        file,
                        line,
                        col,
                        "a string that does not end on its line",
                    ));
                };
                push(Tok::Str(rest[1..=end].to_string()), &mut out);
                rest = &rest[end + 2..];
            } else if c.is_ascii_digit()
                || (c == '.' && rest[1..].starts_with(|d: char| d.is_ascii_digit()))
            {
                let mut input = rest;
                let v: f64 = winnow::ascii::float.parse_next(&mut input).map_err(
                    |_: winnow::error::ContextError| syntax(file, line, col, "a malformed number"),
                )?;
                push(Tok::Num(v), &mut out);
                rest = input;
            } else if c.is_alphabetic() || c == '_' || syn.name_chars.contains(c) {
                let mut input = rest;
                let name: &str = take_while(1.., |ch: char| {
                    ch.is_alphanumeric() || ch == '_' || syn.name_chars.contains(ch)
                })
                .parse_next(&mut input)
                .map_err(|_: winnow::error::ContextError| syntax(file, line, col, "a name"))?;
                push(Tok::Name(name.to_ascii_uppercase()), &mut out);
                rest = input;
            } else if let Some(s) = SYMBOLS.iter().find(|s| rest.starts_with(**s)) {
                push(Tok::Sym(s), &mut out);
                rest = &rest[s.len()..];
            } else {
                return Err(syntax(
                    file,
                    line,
                    col,
                    format!("`{c}` is not a character of this language"),
                ));
            }
        }
        if syn.newline_ends && out.last().is_some_and(|t| t.tok != Tok::End) {
            out.push(Token {
                tok: Tok::End,
                line,
                col: raw.len() + 1,
            });
        }
    }
    Ok(out)
}

/// A walk over tokens with the reader's file for errors.
pub struct Cursor<'a> {
    pub file: &'a str,
    pub toks: &'a [Token],
    pub at: usize,
}

impl<'a> Cursor<'a> {
    pub fn new(file: &'a str, toks: &'a [Token]) -> Cursor<'a> {
        Cursor { file, toks, at: 0 }
    }

    pub fn peek(&self) -> Option<&'a Tok> {
        self.toks.get(self.at).map(|t| &t.tok)
    }

    pub fn peek_at(&self, ahead: usize) -> Option<&'a Tok> {
        self.toks.get(self.at + ahead).map(|t| &t.tok)
    }

    pub fn done(&self) -> bool {
        self.at >= self.toks.len()
    }

    /// The line of the token at the cursor (the last line at the end).
    pub fn line(&self) -> usize {
        self.toks
            .get(self.at)
            .or(self.toks.last())
            .map_or(1, |t| t.line)
    }

    pub fn advance(&mut self) -> Option<&'a Token> {
        let t = self.toks.get(self.at);
        self.at += usize::from(t.is_some());
        t
    }

    /// An error at the token under the cursor: `expected ..., found ...`.
    pub fn expected(&self, what: &str) -> PointsError {
        match self.toks.get(self.at) {
            Some(t) => syntax(
                self.file,
                t.line,
                t.col,
                format!("expected {what}, found {}", describe(&t.tok)),
            ),
            None => {
                let (line, col) = self.toks.last().map_or((1, 1), |t| (t.line, t.col + 1));
                syntax(
                    self.file,
                    line,
                    col,
                    format!("expected {what}, found the file's end"),
                )
            }
        }
    }

    /// Takes the symbol `s` if it is next.
    pub fn eat(&mut self, s: &str) -> bool {
        if matches!(self.peek(), Some(Tok::Sym(x)) if *x == s) {
            self.at += 1;
            true
        } else {
            false
        }
    }

    /// Takes the name `n` if it is next.
    pub fn eat_name(&mut self, n: &str) -> bool {
        if matches!(self.peek(), Some(Tok::Name(x)) if x == n) {
            self.at += 1;
            true
        } else {
            false
        }
    }

    pub fn eat_end(&mut self) -> bool {
        if self.peek() == Some(&Tok::End) {
            self.at += 1;
            true
        } else {
            false
        }
    }

    pub fn expect(&mut self, s: &str) -> Result<(), PointsError> {
        if self.eat(s) {
            Ok(())
        } else {
            Err(self.expected(&format!("`{s}`")))
        }
    }

    pub fn name(&mut self) -> Result<String, PointsError> {
        match self.peek() {
            Some(Tok::Name(n)) => {
                self.at += 1;
                Ok(n.clone())
            }
            _ => Err(self.expected("a name")),
        }
    }

    /// A number, with its sign.
    pub fn number(&mut self) -> Result<f64, PointsError> {
        let neg = if self.eat("-") {
            true
        } else {
            self.eat("+");
            false
        };
        match self.peek() {
            Some(Tok::Num(v)) => {
                self.at += 1;
                Ok(if neg { -v } else { *v })
            }
            _ => Err(self.expected("a number")),
        }
    }

    /// Skips to the token after the statement's end.
    pub fn skip_statement(&mut self) {
        while let Some(t) = self.advance() {
            if t.tok == Tok::End {
                break;
            }
        }
    }

    /// Skips a bracketed group whose opening symbol was just taken, to its closing one.
    pub fn skip_group(&mut self, open: &str, close: &str) -> Result<(), PointsError> {
        let mut depth = 1;
        while depth > 0 {
            match self.advance().map(|t| &t.tok) {
                Some(Tok::Sym(s)) if *s == open => depth += 1,
                Some(Tok::Sym(s)) if *s == close => depth -= 1,
                Some(_) => {}
                None => return Err(self.expected(&format!("`{close}`"))),
            }
        }
        Ok(())
    }
}

/// A token as an error names it.
pub fn describe(t: &Tok) -> String {
    match t {
        Tok::Name(n) => format!("`{}`", clip(n)),
        Tok::Num(v) => format!("the number {v}"),
        Tok::Str(s) => format!("the string `{}`", clip(s)),
        Tok::Sym(s) => format!("`{s}`"),
        Tok::End => "the statement's end".into(),
    }
}

/// A name cut to 40 characters for a message.
fn clip(s: &str) -> String {
    match s.char_indices().nth(40) {
        Some((at, _)) => format!("{}...", &s[..at]),
        None => s.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RAPID: Syntax = Syntax {
        comments: &["!"],
        semicolon_ends: true,
        newline_ends: false,
        name_chars: "",
        quotes: "\"",
    };

    #[test]
    fn tokens_carry_their_line_and_column() {
        let t = lex("f", "MoveL p1,v100;\n  ! note\n x:=-1.5e1;", RAPID).unwrap();
        assert_eq!(t[0].tok, Tok::Name("MOVEL".into()));
        assert_eq!((t[0].line, t[0].col), (1, 1));
        assert_eq!(t[3].tok, Tok::Name("V100".into()));
        assert_eq!(t[4].tok, Tok::End);
        let x = t
            .iter()
            .position(|k| k.tok == Tok::Name("X".into()))
            .unwrap();
        assert_eq!((t[x].line, t[x].col), (3, 2));
        assert_eq!(t[x + 1].tok, Tok::Sym(":="));
        assert_eq!(t[x + 3].tok, Tok::Num(15.0));
    }

    #[test]
    fn bad_text_names_line_and_column() {
        let e = lex("f.mod", "a;\n b \"open", RAPID)
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "f.mod:2: column 4: a string that does not end on its line"
        );
        let e = lex("f.mod", "a @ b", RAPID).unwrap_err().to_string();
        assert!(e.contains("f.mod:1: column 3: `@`"), "{e}");
    }
}
