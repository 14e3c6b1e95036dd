//! `pathtune import` and `plan --points PROGRAM` from the command line: what was read
//! written as a via-point CSV that plans the same, the program's frames in the table, the
//! reading options (`--format`, `--routine`, `--normal`) and their errors.

mod common;

use common::pathtune;
use common::robot_programs::{self as writers, Can};

const CAN: Can = Can {
    splines: true,
    any_plane: true,
    no_blend: false,
    orientation: true,
    blends: true,
};

fn text(out: &std::process::Output) -> (String, String) {
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn total_time(table: &str) -> String {
    table
        .lines()
        .find(|l| l.trim_start().starts_with("Total time"))
        .unwrap_or_else(|| panic!("no total time in {table}"))
        .to_string()
}

#[test]
fn import_writes_what_was_read_and_it_plans_as_the_program_does() {
    let dir = tempfile::tempdir().unwrap();
    let rows = writers::part(21, 14, CAN);
    let (src, dat) = writers::krl(&rows);
    let program = dir.path().join("seam.src");
    std::fs::write(&program, src).unwrap();
    std::fs::write(dir.path().join("seam.dat"), dat).unwrap();
    let csv = dir.path().join("seam.csv");
    let (p, c) = (program.to_str().unwrap(), csv.to_str().unwrap());
    let out = pathtune(&["import", p, "--out", c]);
    let (_, err) = text(&out);
    assert!(out.status.success(), "{err}");
    assert!(err.contains(&format!("{} via-points", rows.len())), "{err}");
    let written = std::fs::read_to_string(&csv).unwrap();
    assert!(
        written.starts_with(&format!("# read by pathtune import from {p}\n")),
        "{written}"
    );
    assert!(written.contains("# $TOOL    from "), "{written}");
    assert!(
        written.contains(",move,blend_mm") || written.contains(",speed_mm_s,move,blend_mm"),
        "{written}"
    );
    // Written whole, and not again without --force.
    let again = pathtune(&["import", p, "--out", c]);
    assert_eq!(again.status.code(), Some(2), "{}", text(&again).1);
    let from_program = pathtune(&["plan", "--points", p, "--no-robot"]);
    let from_csv = pathtune(&["plan", "--points", c, "--no-robot"]);
    let (a, ea) = text(&from_program);
    let (b, eb) = text(&from_csv);
    assert!(
        from_program.status.success() && from_csv.status.success(),
        "{ea}\n{eb}"
    );
    assert_eq!(total_time(&a), total_time(&b));
    // The same part to standard output.
    let stdout = pathtune(&["import", p, "--out", "-"]);
    assert_eq!(String::from_utf8_lossy(&stdout.stdout), written);
}

#[test]
fn the_table_says_which_frames_the_program_gave() {
    let dir = tempfile::tempdir().unwrap();
    let rows = writers::part(22, 10, CAN);
    let program = dir.path().join("seam.mod");
    std::fs::write(&program, writers::rapid(&rows)).unwrap();
    let p = program.to_str().unwrap();
    let out = pathtune(&["plan", "--points", p, "--uframe", "1000,0,500,0,0,0"]);
    let (table, err) = text(&out);
    assert!(out.status.success(), "{err}");
    assert!(
        table.contains(&format!("  $TOOL    from {p} (TSEED)")),
        "{table}"
    );
    assert!(table.contains("  $UFRAME  from --uframe"), "{table}");
    assert!(table.contains("  $BASE    from the robot file"), "{table}");
    assert!(err.contains("the approach is left out: PHOME"), "{err}");
}

#[test]
fn reading_options_and_their_errors() {
    let dir = tempfile::tempdir().unwrap();
    let rows = writers::part(23, 9, CAN);
    // A RAPID module with another extension, read by --format.
    let program = dir.path().join("seam.txt");
    std::fs::write(&program, writers::rapid(&rows)).unwrap();
    let p = program.to_str().unwrap();
    let out = pathtune(&["plan", "--points", p, "--format", "rapid", "--no-robot"]);
    assert!(out.status.success(), "{}", text(&out).1);
    let out = pathtune(&[
        "plan",
        "--points",
        p,
        "--format",
        "rapid",
        "--routine",
        "weld",
        "--no-robot",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out)
            .1
            .contains("--routine weld: no such routine; the file has MAIN"),
        "{}",
        text(&out).1
    );
    let out = pathtune(&["plan", "--points", p, "--normal", "0,0,1", "--no-robot"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out)
            .1
            .contains("--normal sets the tool of a G-code program"),
        "{}",
        text(&out).1
    );
    // G-code along a normal given: the tool's z is minus it.
    let flat = writers::part(
        23,
        9,
        Can {
            any_plane: false,
            orientation: false,
            blends: false,
            ..CAN
        },
    );
    let nc = dir.path().join("seam.nc");
    std::fs::write(&nc, writers::gcode(&flat)).unwrap();
    let csv = dir.path().join("seam.csv");
    let out = pathtune(&[
        "import",
        nc.to_str().unwrap(),
        "--out",
        csv.to_str().unwrap(),
        "--normal",
        "0,0,-2",
    ]);
    assert!(out.status.success(), "{}", text(&out).1);
    let written = std::fs::read_to_string(&csv).unwrap();
    assert!(written.contains("x,y,z,nx,ny,nz,"), "{written}");
    assert!(
        written.lines().filter(|l| l.contains(",0,0,-1,")).count() == flat.len(),
        "{written}"
    );
    let out = pathtune(&[
        "import",
        nc.to_str().unwrap(),
        "--out",
        "-",
        "--normal",
        "0,0,0",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out)
            .1
            .contains("the normal must be a finite, non-zero vector"),
        "{}",
        text(&out).1
    );
}
