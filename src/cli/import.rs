//! `pathtune import`: a robot program (or a via-point CSV) read as the planner reads it,
//! written as a via-point CSV with its move types, speeds and blends, so the user sees
//! exactly what pathtune understood.

use std::path::PathBuf;

use clap::Args;

use super::{Failure, ReadArgs, interrupt, to_stdout, warn};
use crate::io::{atomic_write, output_paths, points_csv};

#[derive(Args, Debug)]
pub struct ImportCmd {
    /// The program: PDL2, RAPID, KRL, Fanuc TP, G-code (by its extension or --format).
    pub program: PathBuf,
    /// The via-point CSV to write (`-`: standard output).
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
    /// Replace an existing --out file.
    #[arg(long)]
    pub force: bool,
    #[command(flatten)]
    pub read: ReadArgs,
}

pub fn run_import(cmd: &ImportCmd) -> Result<(), Failure> {
    interrupt::exit_on_interrupt();
    let outputs = [("--out", cmd.out.as_path())];
    let (dat, var) = (
        cmd.program.with_extension("dat"),
        cmd.program.with_extension("var"),
    );
    let inputs = [
        ("PROGRAM", cmd.program.as_path()),
        ("the program's .dat", dat.as_path()),
        ("the program's .var", var.as_path()),
    ];
    output_paths::check(&outputs, &inputs, &[]).map_err(Failure::Input)?;
    if !output_paths::is_stdout(&cmd.out) {
        atomic_write::check(&cmd.out, cmd.force)?;
    }
    let part = cmd
        .read
        .load(&cmd.program, points_csv::ToolTip::default())?;
    for w in &part.warnings {
        warn(w);
    }
    let text = csv_of(&part);
    if output_paths::is_stdout(&cmd.out) {
        return to_stdout(text.as_bytes());
    }
    interrupt::while_writing(|| atomic_write::write(&cmd.out, text.as_bytes(), cmd.force))?;
    let (lines, arcs) = count_moves(&part);
    let summary = format!(
        "{}: {} via-points ({lines} reached by lines, {arcs} arc rows) written to {}\n",
        part.name,
        part.via.len(),
        cmd.out.display()
    );
    // The summary goes to standard error: standard output may be the CSV itself.
    let _ = std::io::Write::write_all(&mut std::io::stderr(), summary.as_bytes());
    Ok(())
}

/// The part's CSV, its first lines saying whence it was read and the frames it gives.
fn csv_of(part: &points_csv::LoadedPoints) -> String {
    let mut head = format!("# read by pathtune import from {}\n", part.name);
    for l in part.frames.lines(&|_| None) {
        head += &format!("# {l}\n");
    }
    head + &part.to_csv()
}

fn count_moves(part: &points_csv::LoadedPoints) -> (usize, usize) {
    use crate::planner::Move;
    let moves = part.via.moves();
    let n = |m: Move| moves.iter().filter(|x| **x == m).count();
    (n(Move::Line), n(Move::Circular))
}
