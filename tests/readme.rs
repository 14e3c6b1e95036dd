//! The README stays true: every command in its `sh` blocks runs as written and exits 0, its
//! set-up is the two commands CI runs, it stays a front door, and every relative link of it
//! and of `docs/` leads to a file that is there.
//!
//! The commands run as the built binary, in a scratch folder where the repository's
//! `assets/` and `tests/programs/` are reachable under the same paths; one line may read what
//! an earlier one wrote. `cargo run --release -- ARGS` runs as `pathtune ARGS`. A line with
//! no subcommand opens the window; it runs as `pathtune render` with its options, which the
//! render takes alike, so that each of them is still parsed and planned.
#![cfg(feature = "gui")]

use std::path::{Path, PathBuf};
use std::process::Command;

const SUBCOMMANDS: &[&str] = &["plan", "render", "sweep", "import", "moni-info", "help"];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The lines of the Markdown's ```sh blocks, comments and blank lines dropped, a trailing
/// `# comment` cut.
fn sh_lines(markdown: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut inside = false;
    for line in markdown.lines() {
        let t = line.trim();
        if t.starts_with("```") {
            inside = !inside && t == "```sh";
            continue;
        }
        if !inside {
            continue;
        }
        let command = t.split(" #").next().unwrap_or("").trim();
        if !command.is_empty() && !command.starts_with('#') {
            out.push(command.to_string());
        }
    }
    out
}

/// The command a README line runs, as a shell line for `sh -c` with `pathtune` on the PATH;
/// none for the test command itself (checked, not run: it is this test's own run).
fn runnable(line: &str, k: usize) -> Result<Option<String>, String> {
    if line == "bash scripts/test" || line == "scripts/test" {
        return Ok(None);
    }
    let args = if let Some(rest) = line.strip_prefix("cargo run --release --") {
        rest.trim()
    } else if line == "pathtune" {
        ""
    } else if let Some(rest) = line.strip_prefix("pathtune ") {
        rest.trim()
    } else {
        return Err(format!(
            "`{line}`: a README sh block holds pathtune commands and the test command only"
        ));
    };
    let first = args.split_whitespace().next().unwrap_or("");
    Ok(Some(if SUBCOMMANDS.contains(&first) {
        format!("pathtune {args}")
    } else {
        format!("pathtune render --out readme_window_{k}.png {args}")
    }))
}

/// A scratch folder with the repository's inputs reachable and `bin/pathtune`.
fn scratch() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let r = root();
    std::os::unix::fs::symlink(r.join("assets"), dir.path().join("assets")).unwrap();
    std::fs::create_dir(dir.path().join("tests")).unwrap();
    std::os::unix::fs::symlink(r.join("tests/programs"), dir.path().join("tests/programs"))
        .unwrap();
    std::fs::create_dir(dir.path().join("bin")).unwrap();
    std::os::unix::fs::symlink(
        env!("CARGO_BIN_EXE_pathtune"),
        dir.path().join("bin/pathtune"),
    )
    .unwrap();
    dir
}

#[test]
fn every_command_in_the_readme_runs_as_written() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let lines = sh_lines(&readme);
    assert!(
        lines.contains(&"cargo run --release -- plan".to_string()),
        "the set-up's main job is missing: {lines:?}"
    );
    assert!(
        lines.iter().any(|l| l.ends_with("scripts/test")),
        "the set-up's test command is missing: {lines:?}"
    );
    let ci = std::fs::read_to_string(root().join(".ci/run")).unwrap();
    assert!(
        ci.lines().any(|l| l.trim() == "exec scripts/test"),
        ".ci/run must run the README's test command"
    );
    let dir = scratch();
    let path = format!(
        "{}:{}",
        dir.path().join("bin").display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut ran = 0;
    for (k, line) in lines.iter().enumerate() {
        let Some(shell) = runnable(line, k).unwrap() else {
            continue;
        };
        let o = Command::new("sh")
            .arg("-c")
            .arg(&shell)
            .current_dir(dir.path())
            .env("PATH", &path)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "README: `{line}` exited {:?}:\n{}",
            o.status.code(),
            String::from_utf8_lossy(&o.stderr)
        );
        ran += 1;
    }
    assert!(ran >= 5, "only {ran} commands in the README's tour");
}

#[test]
fn the_readme_is_a_front_door() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let n = readme.lines().count();
    assert!(
        n <= 220,
        "README.md has {n} lines: the reference belongs in docs/"
    );
    assert!(readme.contains("](docs/"), "the README links into docs/");
    assert!(
        readme.matches("![").count() >= 2,
        "the README shows pictures"
    );
}

/// The relative targets of a Markdown file's links and pictures, anchors cut.
fn relative_links(markdown: &str) -> Vec<String> {
    markdown
        .split("](")
        .skip(1)
        .filter_map(|rest| rest.split(')').next())
        .map(|t| t.split('#').next().unwrap_or("").trim().to_string())
        .filter(|t| !t.is_empty() && !t.contains("://") && !t.starts_with("mailto:"))
        .collect()
}

#[test]
fn every_link_of_the_readme_and_the_docs_leads_somewhere() {
    let r = root();
    let mut pages = vec![r.join("README.md")];
    for e in std::fs::read_dir(r.join("docs")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "md") {
            pages.push(p);
        }
    }
    let mut broken = Vec::new();
    for page in &pages {
        let text = std::fs::read_to_string(page).unwrap();
        let base = page.parent().unwrap_or(Path::new("."));
        for target in relative_links(&text) {
            if !base.join(&target).exists() {
                broken.push(format!("{}: {target}", page.display()));
            }
        }
    }
    assert!(
        broken.is_empty(),
        "links to nothing:\n{}",
        broken.join("\n")
    );
    // The index names every page of docs/.
    let index = std::fs::read_to_string(r.join("docs/README.md")).unwrap();
    for page in &pages[1..] {
        let name = page.file_name().unwrap().to_string_lossy();
        if name != "README.md" {
            assert!(
                index.contains(&format!("({name})")),
                "docs/README.md does not link {name}"
            );
        }
    }
}

/// The readers above: a block's lines and comments, the commands' forms, the links.
#[test]
fn the_readme_readers_see_what_they_are_for() {
    let md = "text\n```sh\ncargo run --release -- plan   # main\n# a comment\n\npathtune --speed 5\n```\n```text\npathtune not-run\n```\n";
    assert_eq!(
        sh_lines(md),
        ["cargo run --release -- plan", "pathtune --speed 5"]
    );
    assert_eq!(
        runnable("cargo run --release -- plan", 0).unwrap().unwrap(),
        "pathtune plan"
    );
    assert_eq!(
        runnable("pathtune --speed 5", 3).unwrap().unwrap(),
        "pathtune render --out readme_window_3.png --speed 5"
    );
    assert_eq!(runnable("bash scripts/test", 0).unwrap(), None);
    assert!(runnable("rm -rf /", 0).is_err());
    assert_eq!(
        relative_links("![a](x.png) [b](docs/y.md#z) [c](https://e.org)"),
        ["x.png", "docs/y.md"]
    );
}
