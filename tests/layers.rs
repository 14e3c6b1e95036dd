//! The layers of `src/`, read from its `use` lines: each top-level module uses only the
//! layers below its own, and inside every folder the files use each other without a
//! circle. `docs/layout.md` draws the same layers.
//!
//! What counts as a use: `crate::NAME` anywhere in code (comments and doc comments aside),
//! `use crate::{NAME, ...}` groups, and `super::NAME` between files of one folder. A file's
//! unit tests (from `#[cfg(test)] mod` to its end) may reach higher: the planner's tests
//! plan the embedded hood.
//!
//! And the length of every function in `src/`: under [`MAX_FN_LINES`] lines each, so that
//! each reads on one screen.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The layers, lowest first. A module may use the modules of lower layers only; a module
/// missing here fails the test, so that a new one is placed on purpose.
const LAYERS: &[&[&str]] = &[
    &["frames", "process"],
    &["planner"],
    &["words"],
    &["robot"],
    &["sweep"],
    &["io"],
    &["export", "recorded"],
    &["report"],
    &["render"],
    &["app"],
    &["headless"],
    &["cli"],
];

/// One source file: its path under `src/` and its text.
struct Source {
    rel: String,
    text: String,
}

fn sources(root: &Path) -> Vec<Source> {
    let mut out = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let rel = path
                    .strip_prefix(root)
                    .unwrap()
                    .to_string_lossy()
                    .replace('\\', "/");
                out.push(Source {
                    rel,
                    text: std::fs::read_to_string(&path).unwrap(),
                });
            }
        }
    }
    out
}

/// The code of a file: its unit tests cut off, comment lines dropped, trailing comments cut.
fn code(text: &str) -> String {
    let mut out = String::new();
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        if line.trim() == "#[cfg(test)]"
            && lines
                .peek()
                .is_some_and(|n| n.trim_start().starts_with("mod "))
        {
            break;
        }
        let line = line.split("//").next().unwrap_or("");
        out.push_str(line);
        out.push('\n');
    }
    out
}

/// The identifiers that follow `prefix` in `code`: `prefix::NAME` and each name at the top
/// of a `prefix::{A, b::C, ...}` group.
fn names_after(code: &str, prefix: &str) -> BTreeSet<String> {
    let ident = |s: &str| -> String {
        s.chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect()
    };
    let mut out = BTreeSet::new();
    let pat = format!("{prefix}::");
    let mut rest = code;
    while let Some(at) = rest.find(&pat) {
        let before = rest[..at].chars().last();
        rest = &rest[at + pat.len()..];
        if before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_' || c == ':') {
            continue;
        }
        if let Some(group) = rest.strip_prefix('{') {
            let mut depth = 1;
            let mut item = String::new();
            let mut tops = Vec::new();
            for c in group.chars() {
                match c {
                    '{' => depth += 1,
                    '}' => depth -= 1,
                    ',' if depth == 1 => tops.push(std::mem::take(&mut item)),
                    _ if depth == 1 => item.push(c),
                    _ => {}
                }
                if depth == 0 {
                    tops.push(std::mem::take(&mut item));
                    break;
                }
            }
            out.extend(
                tops.iter()
                    .map(|t| ident(t.trim()))
                    .filter(|t| !t.is_empty()),
            );
        } else {
            let name = ident(rest);
            if !name.is_empty() {
                out.insert(name);
            }
        }
    }
    out
}

/// The top-level module a file belongs to (`planner/knots.rs` -> `planner`).
fn top(rel: &str) -> &str {
    let first = rel.split('/').next().unwrap();
    first.strip_suffix(".rs").unwrap_or(first)
}

/// Uses between top-level modules: module -> the modules it names.
fn module_uses(files: &[Source]) -> BTreeMap<String, BTreeSet<String>> {
    let mut uses: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for f in files {
        let from = top(&f.rel);
        if from == "lib" || from == "main" {
            continue;
        }
        let entry = uses.entry(from.to_string()).or_default();
        entry.extend(
            names_after(&code(&f.text), "crate")
                .into_iter()
                .filter(|m| m != from),
        );
    }
    uses
}

/// Each use that goes to the same layer or up, as "a -> b".
fn arrows_up(uses: &BTreeMap<String, BTreeSet<String>>) -> Vec<String> {
    let layer = |m: &str| LAYERS.iter().position(|l| l.contains(&m));
    let mut bad = Vec::new();
    for (from, tos) in uses {
        let Some(lf) = layer(from) else {
            bad.push(format!("{from}: not in any layer of tests/layers.rs"));
            continue;
        };
        for to in tos {
            match layer(to) {
                Some(lt) if lt < lf => {}
                Some(_) => bad.push(format!("{from} -> {to}")),
                None => {}
            }
        }
    }
    bad
}

/// Uses between the files of each folder (`super::NAME` and `crate::FOLDER::NAME` naming a
/// sibling file or folder), `mod.rs` aside: it is the folder itself.
fn sibling_uses(files: &[Source]) -> BTreeMap<String, BTreeSet<String>> {
    let mut uses: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let folders: BTreeSet<&str> = files
        .iter()
        .filter_map(|f| f.rel.rsplit_once('/').map(|(d, _)| d))
        .collect();
    for folder in folders {
        let stem = |rel: &str| -> Option<String> {
            let rest = rel.strip_prefix(folder)?.strip_prefix('/')?;
            let first = rest.split('/').next()?;
            (first != "mod.rs").then(|| first.trim_end_matches(".rs").to_string())
        };
        let siblings: BTreeSet<String> = files.iter().filter_map(|f| stem(&f.rel)).collect();
        let crate_path = format!("crate::{}", folder.replace('/', "::"));
        for f in files {
            let Some(from) = stem(&f.rel) else { continue };
            let direct = f.rel == format!("{folder}/{from}.rs")
                || f.rel == format!("{folder}/{from}/mod.rs");
            let body = code(&f.text);
            let mut named = names_after(&body, &crate_path);
            if direct {
                named.extend(names_after(&body, "super"));
            }
            let entry = uses.entry(format!("{folder}/{from}")).or_default();
            for n in named {
                if n != from && siblings.contains(&n) {
                    entry.insert(format!("{folder}/{n}"));
                }
            }
        }
    }
    uses
}

/// A circle in a graph, if there is one, as its nodes in order.
fn circle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        node: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(node.to_string(), 1);
        path.push(node.to_string());
        for next in graph.get(node).into_iter().flatten() {
            match state.get(next.as_str()) {
                Some(1) => {
                    let from = path.iter().position(|p| p == next).unwrap();
                    let mut c = path[from..].to_vec();
                    c.push(next.clone());
                    return Some(c);
                }
                Some(_) => {}
                None => {
                    if let Some(c) = visit(next, graph, state, path) {
                        return Some(c);
                    }
                }
            }
        }
        path.pop();
        state.insert(node.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for node in graph.keys() {
        if !state.contains_key(node)
            && let Some(c) = visit(node, graph, &mut state, &mut Vec::new())
        {
            return Some(c);
        }
    }
    None
}

fn src() -> Vec<Source> {
    sources(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"))
}

#[test]
fn every_module_uses_only_the_layers_below_it() {
    let uses = module_uses(&src());
    let bad = arrows_up(&uses);
    assert!(
        bad.is_empty(),
        "uses against the layers: {bad:?}\nall uses: {uses:#?}"
    );
    // The core stays free of the product: no file, UI or GPU crate in it.
    for f in src() {
        if ["planner", "frames", "robot"].contains(&top(&f.rel)) {
            let body = code(&f.text);
            for krate in ["std::fs", "egui", "eframe", "wgpu", "toml::", "csv::"] {
                assert!(!body.contains(krate), "{} uses {krate}", f.rel);
            }
        }
    }
}

#[test]
fn no_folder_has_a_circle_between_its_files() {
    let uses = sibling_uses(&src());
    assert!(uses.contains_key("planner/knots"), "{:?}", uses.keys());
    if let Some(c) = circle(&uses) {
        panic!("a circle between files: {}", c.join(" -> "));
    }
}

/// The check itself: it sees an arrow up, a circle, a use inside a group, and lets a unit
/// test reach up.
#[test]
fn the_check_sees_what_it_is_for() {
    let file = |rel: &str, text: &str| Source {
        rel: rel.into(),
        text: text.into(),
    };
    let files = [
        file("planner/a.rs", "use super::b::X;\n"),
        file("planner/b.rs", "use crate::planner::{a::Y, c};\n"),
        file(
            "planner/c.rs",
            "// use super::a;\nfn f() { super::d::g(); }\n",
        ),
        file(
            "planner/d.rs",
            "#[cfg(test)]\nmod tests { use super::a; }\n",
        ),
        file("robot/mod.rs", "use crate::{frames::Pos, io::moni};\n"),
        file("frames/mod.rs", "/// [`crate::planner`]\npub struct Pos;\n"),
    ];
    let uses = module_uses(&files);
    assert_eq!(arrows_up(&uses), ["robot -> io"]);
    assert_eq!(
        uses["planner"].iter().collect::<Vec<_>>(),
        Vec::<&String>::new()
    );
    let siblings = sibling_uses(&files);
    assert_eq!(
        siblings["planner/b"],
        BTreeSet::from(["planner/a".to_string(), "planner/c".to_string()])
    );
    assert!(siblings["planner/d"].is_empty());
    let c = circle(&siblings).expect("a -> b -> a");
    assert_eq!(c.first(), c.last());
    assert!(c.len() == 3, "{c:?}");
}

/// The most lines a function of `src/` may take, from its `fn` line to its closing brace.
const MAX_FN_LINES: usize = 99;

/// Each function of a file as (its name, its first line, its length in lines). The code is
/// rustfmt's, so a body closes on a line that is its `fn` line's indentation and `}`; a
/// declaration without a body (a trait's) and a one-line function are skipped.
fn function_lengths(text: &str) -> Vec<(String, usize, usize)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let trimmed = line.trim_start();
        let indent = &line[..line.len() - trimmed.len()];
        let Some(at) = trimmed.find("fn ") else {
            continue;
        };
        let before = &trimmed[..at];
        let qualifiers = before.split_whitespace().all(|w| {
            w == "pub"
                || w.starts_with("pub(")
                || ["const", "async", "unsafe", "extern", "\"C\""].contains(&w)
        });
        if !qualifiers || trimmed.starts_with("//") {
            continue;
        }
        let name: String = trimmed[at + 3..]
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        if name.is_empty() {
            continue;
        }
        // The signature's last line: where the body opens, or a `;` or `}` on one line.
        let Some(open) = (i..lines.len()).find(|&j| {
            let l = lines[j].trim_end();
            l.ends_with('{') || l.ends_with(';') || l.ends_with('}')
        }) else {
            continue;
        };
        if !lines[open].trim_end().ends_with('{') {
            continue;
        }
        let close = format!("{indent}}}");
        if let Some(end) = (open + 1..lines.len()).find(|&j| lines[j] == close) {
            out.push((name, i + 1, end - i + 1));
        }
    }
    out
}

#[test]
fn every_function_in_src_is_under_the_line_limit() {
    let files = src();
    let mut long = Vec::new();
    let mut counted = 0;
    for f in &files {
        for (name, line, len) in function_lengths(&f.text) {
            counted += 1;
            if len > MAX_FN_LINES {
                long.push(format!("src/{}:{line} {name}: {len} lines", f.rel));
            }
        }
    }
    // The check reads the tree: far fewer functions than `src/` holds means it read none.
    assert!(counted > 1000, "only {counted} functions found in src/");
    assert!(
        long.is_empty(),
        "over {MAX_FN_LINES} lines (split them by what they do):\n{}",
        long.join("\n")
    );
}

/// The measure itself: a body's lines from `fn` to its brace, a method indented, a trait's
/// declaration and a one-line function skipped, a `fn` in a comment or a string ignored.
#[test]
fn the_function_measure_counts_from_fn_to_its_brace() {
    let text = "pub fn a(\n    x: u8,\n) -> u8 {\n    x\n}\n\
                // fn not_one() {\n\
                impl T {\n    pub(crate) fn b(&self) {\n        if x {\n        }\n    }\n}\n\
                trait U {\n    fn c(&self);\n}\n\
                fn d() { 1 }\n\
                const unsafe fn e() {\n}\n";
    let got = function_lengths(text);
    let want = [("a", 1, 5), ("b", 8, 4), ("e", 17, 2)];
    let got: Vec<(&str, usize, usize)> = got.iter().map(|(n, l, c)| (n.as_str(), *l, *c)).collect();
    assert_eq!(got, want);
}
