//! The command line's reference, `docs/cli.md`, made from clap's own help so that it
//! cannot drift from the options parsed: `tests/cli_reference.rs` compares the two, and
//! `UPDATE_DOCS=1 cargo test --test cli_reference` writes it again.

use clap::CommandFactory;

use super::Cli;

/// The reference as Markdown: the top level's help (the window's options), then each
/// subcommand's long help.
pub fn markdown() -> String {
    let mut top = Cli::command();
    let mut out = String::from(
        "# The command line\n\n\
         Every command and option of `pathtune`, as its `--help` prints them. Made from the \
         parser itself (`UPDATE_DOCS=1 cargo test --test cli_reference`); a test fails when \
         this page and the parser differ. What the options do together, the exit status and \
         the outputs are in [command-line.md](command-line.md).\n\n",
    );
    out += &section("pathtune", &mut top);
    // clap's own `help` subcommand says nothing the others do not.
    for sub in top.get_subcommands_mut().filter(|s| s.get_name() != "help") {
        let name = format!("pathtune {}", sub.get_name());
        out += &section(&name, sub);
    }
    out
}

/// One command's heading and its long help in a text block.
fn section(name: &str, cmd: &mut clap::Command) -> String {
    let help = cmd.render_long_help().to_string();
    let help: Vec<&str> = help.lines().map(str::trim_end).collect();
    format!(
        "## `{name}`\n\n```text\n{}\n```\n\n",
        help.join("\n").trim_end()
    )
}
