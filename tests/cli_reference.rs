//! `docs/cli.md` is the parser's own help: it fails when an option is added, dropped or
//! reworded without the page made again (`UPDATE_DOCS=1 cargo test --test cli_reference`).
#![cfg(feature = "gui")]

use std::path::Path;

#[test]
fn docs_cli_md_is_the_parsers_help() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/cli.md");
    let made = pathtune::cli::reference::markdown();
    if std::env::var_os("UPDATE_DOCS").is_some() {
        std::fs::write(&path, &made).unwrap();
    }
    let page = std::fs::read_to_string(&path).unwrap_or_default();
    for cmd in ["plan", "render", "sweep", "import", "moni-info"] {
        assert!(
            made.contains(&format!("## `pathtune {cmd}`")),
            "{cmd} missing"
        );
    }
    assert!(made.contains("--max-tool-accel"), "plan's options missing");
    assert!(
        page == made,
        "docs/cli.md differs from the parser's help: run UPDATE_DOCS=1 cargo test --test cli_reference"
    );
}
