//! Robot programs in: seeded parts written as a program in each language by the tests'
//! own writers and read back equal (0.001 mm, 0.001 degree, speeds and blends included);
//! every reader survives 10 000 seeded mutations of its programs; the real G-code programs
//! (tests/programs/README.md) plan from their own files within the tolerance of their
//! lines and arcs, at their own feeds; the exported PDL2 program reads back.

mod common;

use common::robot_programs::{self as writers, Can, Row};
use pathtune::io::points_csv::{LoadedPoints, ToolTip};
use pathtune::io::program::{self, Format, ReadOptions};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

const QUAT: Can = Can {
    splines: false,
    any_plane: true,
    no_blend: false,
    orientation: true,
    blends: true,
};

fn read(file: &str, text: &str, companion: Option<(&str, &str)>) -> Result<LoadedPoints, String> {
    program::parse(
        file,
        text,
        companion,
        ToolTip::default(),
        &ReadOptions::default(),
    )
    .map_err(|e| e.to_string())
}

/// The angle between two unit quaternions' rotations, degrees.
fn angle_deg(a: [f64; 4], b: [f64; 4]) -> f64 {
    let dot: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
    2.0 * dot.abs().min(1.0).acos().to_degrees()
}

/// The read part equals the rows: positions, orientations, moves, speeds, blends.
fn assert_same(ctx: &str, part: &LoadedPoints, rows: &[Row], orientation: bool) {
    let points = part.via.points();
    assert_eq!(points.len(), rows.len(), "{ctx}: {:?}", part.warnings);
    let moves = part.via.moves();
    let speeds = part.via.speeds();
    let blends = part.via.blends();
    for (i, (p, r)) in points.iter().zip(rows).enumerate() {
        let d = (0..3)
            .map(|k| (p.pos_mm[k] - r.pos[k]).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(d <= 0.001, "{ctx}: row {i} is {d} mm off");
        if orientation {
            let a = angle_deg(p.quat, r.quat);
            assert!(a <= 0.001, "{ctx}: row {i} is turned {a} degrees");
        }
        assert_eq!(moves[i].letter(), r.moves, "{ctx}: row {i}'s move");
        let got = speeds.get(i).copied().flatten();
        match (got, r.speed) {
            (Some(g), Some(w)) => {
                assert!((g - w).abs() <= 1e-6 * w, "{ctx}: row {i}: {g} vs {w} mm/s")
            }
            (g, w) => assert_eq!(g, w, "{ctx}: row {i}'s speed"),
        }
        let got = blends.get(i).copied().flatten();
        match (got, r.blend) {
            (Some(g), Some(w)) => assert!(
                (g - w).abs() <= 0.001,
                "{ctx}: row {i}: blend {g} vs {w} mm"
            ),
            (g, w) => assert_eq!(g, w, "{ctx}: row {i}'s blend"),
        }
    }
}

/// A seeded part as one language's writer wrote it.
struct Written {
    format: Format,
    rows: Vec<Row>,
    file: String,
    text: String,
    /// The `.dat` or `.var` beside it: its name and text.
    companion: Option<(String, String)>,
}

impl Written {
    fn companion(&self) -> Option<(&str, &str)> {
        self.companion
            .as_ref()
            .map(|(f, t)| (f.as_str(), t.as_str()))
    }
}

/// The five writers' texts of one seeded part.
fn programs(seed: u64) -> Vec<Written> {
    let n = 8 + (seed % 17) as usize;
    let written =
        |format, rows: Vec<Row>, file: &str, text, companion: Option<(&str, String)>| Written {
            format,
            rows,
            file: file.into(),
            text,
            companion: companion.map(|(f, t)| (f.to_string(), t)),
        };
    let rows = writers::part(seed, n, QUAT);
    let krl = writers::part(
        seed,
        n,
        Can {
            splines: true,
            no_blend: true,
            ..QUAT
        },
    );
    let (src, dat) = writers::krl(&krl);
    let (pdl, var) = writers::pdl2(&rows);
    // Fanuc's corner region is whole millimetres.
    let tp: Vec<Row> = rows
        .iter()
        .map(|r| Row {
            blend: r.blend.map(f64::floor),
            ..r.clone()
        })
        .collect();
    let flat = writers::part(
        seed,
        n,
        Can {
            any_plane: false,
            orientation: false,
            blends: false,
            ..QUAT
        },
    );
    vec![
        written(
            Format::Rapid,
            rows.clone(),
            "seed.mod",
            writers::rapid(&rows),
            None,
        ),
        written(Format::Krl, krl, "seed.src", src, Some(("seed.dat", dat))),
        written(Format::Pdl2, rows, "seed.pdl", pdl, Some(("seed.var", var))),
        written(
            Format::Tp,
            tp.clone(),
            "seed.ls",
            writers::tp(&tp, seed),
            None,
        ),
        written(
            Format::Gcode,
            flat.clone(),
            "seed.nc",
            writers::gcode(&flat),
            None,
        ),
    ]
}

#[test]
fn seeded_parts_written_in_each_language_read_back_the_same() {
    for seed in 0..40 {
        for w in programs(seed) {
            let (format, rows) = (w.format, &w.rows);
            let ctx = format!("seed {seed}, {}", format.name());
            let part = read(&w.file, &w.text, w.companion())
                .unwrap_or_else(|e| panic!("{ctx}: {e}\n{}", w.text));
            assert_same(&ctx, &part, rows, format != Format::Gcode);
            if format == Format::Gcode {
                let normals = part.normals.as_ref().expect("G-code gives the tool's axis");
                assert!(normals.iter().all(|n| *n == [0.0, 0.0, 1.0]), "{ctx}");
            } else if format == Format::Tp {
                // A TP program names its frames' numbers; their values are in the controller.
                assert_eq!(part.frames.unknown.len(), 2, "{ctx}: {:?}", part.frames);
                assert!(part.frames.tool.is_none(), "{ctx}");
            } else {
                let tool = part
                    .frames
                    .tool
                    .as_ref()
                    .unwrap_or_else(|| panic!("{ctx}: the tool"));
                assert_eq!(tool.pos.xyz_mm, [0.0, 0.0, 200.0], "{ctx}");
            }
        }
    }
}

#[test]
fn the_approach_and_retract_are_listed_and_a_joint_move_between_is_a_zone() {
    let rows = writers::part(7, 10, QUAT);
    let mut text = writers::rapid(&rows);
    // A joint move between the Cartesian ones.
    text = text.replacen("    MoveL p3,", "    MoveJ p3,", 1);
    let part = read("seed.mod", &text, None).unwrap();
    let warnings = part.warnings.join("\n");
    assert!(
        warnings.contains("the approach is left out: PHOME"),
        "{warnings}"
    );
    assert!(
        warnings.contains("the retract is left out: PHOME"),
        "{warnings}"
    );
    if text.contains("MoveJ p3,") {
        assert!(
            warnings.contains("the joint move to P3 is planned as a straight move"),
            "{warnings}"
        );
        let zones = part.via.zones();
        assert_eq!(zones.len(), 1, "{zones:?}");
        assert_eq!((zones[0].first, zones[0].last), (2, 3));
    }
}

#[test]
fn routines_are_chosen_by_name_main_or_the_first_with_moves() {
    let rows = writers::part(3, 9, QUAT);
    let text = writers::rapid(&rows).replace("PROC main()", "PROC seam()");
    let other = "  PROC approach()\n    MoveJ pHome, v1000, fine, tSeed;\n  ENDPROC\n";
    let text = text.replace("MODULE Seeded\n", &format!("MODULE Seeded\n{other}"));
    // No main: the first routine with Cartesian moves, the other listed.
    let part = read("r.mod", &text, None).unwrap();
    assert_eq!(part.via.len(), rows.len());
    assert!(
        part.warnings
            .iter()
            .any(|w| w.contains("planned routine SEAM; the others (APPROACH)")),
        "{:?}",
        part.warnings
    );
    let asked = ReadOptions {
        routine: Some("nothing".into()),
        ..ReadOptions::default()
    };
    let e = program::parse("r.mod", &text, None, ToolTip::default(), &asked)
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "r.mod: --routine nothing: no such routine; the file has APPROACH, SEAM"
    );
    let asked = ReadOptions {
        routine: Some("approach".into()),
        ..ReadOptions::default()
    };
    let e = program::parse("r.mod", &text, None, ToolTip::default(), &asked)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("routine APPROACH has no Cartesian move to plan (1 joint move)"),
        "{e}"
    );
}

#[test]
fn what_cannot_be_read_statically_is_named_and_the_rest_planned() {
    let rows = writers::part(11, 12, QUAT);
    let text = writers::rapid(&rows)
        .replacen(
            "    MoveL p4,",
            "    FOR i FROM 1 TO 3 DO\n    MoveL p4,",
            1,
        )
        .replacen("    MoveL p6,", "    MoveL CRobT(),", 1);
    let part = read("s.mod", &text, None).unwrap();
    let warnings = part.warnings.join("\n");
    if text.contains("FOR i") {
        assert!(
            warnings
                .contains("s.mod: 1 condition, loop or jump statement not followed (FOR at line"),
            "{warnings}"
        );
    }
    if text.contains("CRobT") {
        assert!(
            warnings
                .contains("the move to CROBT(...) is skipped: CROBT(...), computed at run time"),
            "{warnings}"
        );
        assert_eq!(part.via.len(), rows.len() - 1);
    }
    // Calls are followed, but not into a routine already being read, nor beyond a budget
    // however they unfold (each routine calling the next twice, twenty deep).
    let looped = "PROGRAM p\nROUTINE r\nBEGIN\n  r\n  MOVE LINEAR TO POS(10, 0, 0, 0, 180, 0, '')\nEND r\n\
                  BEGIN\n  MOVE LINEAR TO POS(0, 0, 0, 0, 180, 0, '')\n  r\n  MOVE LINEAR TO POS(10, 10, 0, 0, 180, 0, '')\nEND p\n";
    let part = read("p.pdl", looped, None).unwrap();
    assert!(
        part.warnings.iter().any(|w| w.contains("R calls itself")),
        "{:?}",
        part.warnings
    );
    assert_eq!(part.via.len(), 3);
    let mut module = String::from("MODULE m\n");
    for k in 0..20 {
        module += &format!(
            "  PROC r{k}()\n    r{};\n    r{};\n  ENDPROC\n",
            k + 1,
            k + 1
        );
    }
    module += "  PROC r20()\n    MoveL [[1,2,3],[1,0,0,0],[0,0,0,0],[9E9,9E9,9E9,9E9,9E9,9E9]], v100, fine, tool0;\n  ENDPROC\nENDMODULE\n";
    let asked = ReadOptions {
        routine: Some("r0".into()),
        ..ReadOptions::default()
    };
    let e = program::parse("m.mod", &module, None, ToolTip::default(), &asked)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("calls unfold into more than 200000 statements"),
        "{e}"
    );
    // A syntax error names file, line and column and what was expected.
    let e = read("s.mod", "MODULE m\n  PROC main()\n    MoveL [[1,2,3],[1,0,0,0]]], v100, fine, tool0;\n  ENDPROC\nENDMODULE\n", None).unwrap_err();
    assert!(e.starts_with("s.mod:3: column "), "{e}");
    let e = read("s.src", "DEF s()\n  LIN {X 1, Y 2,, Z}\nEND\n", None).unwrap_err();
    assert!(e.starts_with("s.src:2: column "), "{e}");
    let e = read(
        "s.ls",
        "/PROG S\n/MN\n 1:L P[9] 100mm/sec FINE ;\n/POS\n/END\n",
        None,
    )
    .unwrap_err();
    assert_eq!(e, "s.ls:3: column 1: P[9] is not in the /POS section");
}

/// Mutations of a text: deletions, duplicated or swapped lines, inserted characters,
/// numbers made huge, truncation.
fn mutate(text: &str, rng: &mut StdRng) -> String {
    let mut b: Vec<char> = text.chars().collect();
    for _ in 0..rng.random_range(1..=4) {
        if b.is_empty() {
            break;
        }
        let at = rng.random_range(0..b.len());
        match rng.random_range(0..7) {
            0 => {
                let end = (at + rng.random_range(1..20)).min(b.len());
                b.drain(at..end);
            }
            1 => {
                let set = "0123456789.-+eE,;:=[]{}()'\"\\\n !#$%&|XYZPLC ";
                let c = set
                    .chars()
                    .nth(rng.random_range(0..set.chars().count()))
                    .unwrap();
                b.insert(at, c);
            }
            2 => b.truncate(at),
            3 => {
                for (k, c) in "1e308".chars().enumerate() {
                    b.insert(at + k, c);
                }
            }
            4 => b[at] = char::from_u32(rng.random_range(1..0x2fff)).unwrap_or('?'),
            _ => {
                let s: String = b.iter().collect();
                let mut lines: Vec<&str> = s.lines().collect();
                if lines.len() > 2 {
                    let i = rng.random_range(0..lines.len());
                    let j = rng.random_range(0..lines.len());
                    if rng.random_bool(0.5) {
                        lines.swap(i, j);
                    } else {
                        lines.insert(i, lines[j]);
                    }
                }
                b = lines.join("\n").chars().collect();
            }
        }
    }
    b.into_iter().collect()
}

fn real_gcode() -> Vec<(String, String)> {
    let dir = format!("{}/tests/programs", env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    for name in REAL_GCODE {
        let text = std::fs::read_to_string(format!("{dir}/{name}")).unwrap();
        out.push((name.to_string(), text));
    }
    out
}

#[test]
fn every_reader_survives_ten_thousand_seeded_mutations() {
    let mut rng = StdRng::seed_from_u64(40);
    let mut sources: Vec<Written> = (100..104).flat_map(programs).collect();
    for (name, text) in real_gcode() {
        sources.push(Written {
            format: Format::Gcode,
            rows: Vec::new(),
            file: name,
            text,
            companion: None,
        });
    }
    for format in &Format::ALL[1..] {
        let sources: Vec<&Written> = sources.iter().filter(|w| w.format == *format).collect();
        let (mut planned, mut refused, mut read_ok) = (0, 0, 0);
        for k in 0..10_000 {
            let w = sources[k % sources.len()];
            let (file, comp) = (&w.file, &w.companion);
            let mutated = mutate(&w.text, &mut rng);
            let comp_m = comp.as_ref().map(|(f, t)| {
                let t = if rng.random_bool(0.3) {
                    mutate(t, &mut rng)
                } else {
                    t.clone()
                };
                (f.clone(), t)
            });
            let c = comp_m.as_ref().map(|(f, t)| (f.as_str(), t.as_str()));
            match read(file, &mutated, c) {
                Ok(part) => {
                    read_ok += 1;
                    assert!(part.via.len() >= 2);
                    // Some are planned: a clear error or a plan, never a panic.
                    if k % 500 == 0 {
                        let params = pathtune::planner::Params {
                            speed_mm_s: Some(100.0),
                            ..Default::default()
                        };
                        match pathtune::planner::plan(&part.via, &params) {
                            Ok(_) => planned += 1,
                            Err(e) => assert!(!part.describe(&e).is_empty()),
                        }
                    }
                }
                Err(e) => {
                    refused += 1;
                    let named = e.starts_with(file.as_str())
                        || comp
                            .as_ref()
                            .is_some_and(|(f, _)| e.starts_with(f.as_str()));
                    assert!(named, "{}: the error names the file: {e}", format.name());
                    assert!(
                        e.len() < 2000,
                        "{}: a short error: {} bytes",
                        format.name(),
                        e.len()
                    );
                }
            }
        }
        eprintln!(
            "{}: {read_ok} read ({planned} of those tried planned), {refused} refused",
            format.name()
        );
        assert!(
            read_ok > 0 && refused > 0,
            "{}: mutations both read and refused",
            format.name()
        );
    }
}

/// The real G-code programs committed with their licences (tests/programs/README.md).
const REAL_GCODE: [&str; 4] = [
    "cncjs_Circle_Diamond_Square_Calibration.gcode",
    "cncjs_circle-inch.gcode",
    "cncjs_helical-thread-milling.gcode",
    "dexarm_HaveBeautifulDay.gcode",
];

#[test]
fn real_g_code_plans_from_its_own_file_on_its_lines_and_arcs_at_its_feeds() {
    use common::programs::{Tally, check};
    for (name, text) in real_gcode() {
        let text = if name.starts_with("cncjs_Circle") {
            // The file's own typo, refused as the controller would: five arcs
            // `G3 X21 Y-20 I20 J21` whose end is not on their circle (I-20 is meant, as the
            // mirrored quadrants say).
            let e = read(&name, &text, None).unwrap_err();
            assert!(
                e.contains(":624: column 1: the arc's end is not on its circle"),
                "{e}"
            );
            text.replace("G3 X21 Y-20 I20 J21", "G3 X21 Y-20 I-20 J21")
        } else {
            text
        };
        let part = read(&name, &text, None).unwrap_or_else(|e| panic!("{e}"));
        assert!(
            part.via
                .moves()
                .contains(&pathtune::planner::Move::Circular),
            "{name}"
        );
        let params = pathtune::planner::Params {
            tolerance_mm: 1.0,
            ..Default::default()
        };
        let p =
            pathtune::planner::plan(&part.via, &params).unwrap_or_else(|e| panic!("{name}: {e}"));
        let m = p.metrics();
        assert_eq!(m.samples_off_program, 0, "{name}: {:?}", p.off_program());
        assert!(
            m.max_program_deviation_mm <= 1.0,
            "{name}: {}",
            m.max_program_deviation_mm
        );
        assert!(
            m.max_path_error_mm <= 1.0,
            "{name}: via-point error {}",
            m.max_path_error_mm
        );
        let mut tally = Tally::default();
        check(&p, &params, &name, &mut tally);
        eprintln!(
            "{name}: {} via-points, {:.1} s, deviation {:.3} mm, via-point error {:.4} mm, worst speed error {:.3} %",
            part.via.len(),
            m.total_time_s,
            m.max_program_deviation_mm,
            m.max_path_error_mm,
            100.0 * tally.worst_speed_error
        );
    }
}

#[test]
fn the_exported_pdl2_program_reads_back_its_frames_and_says_it_only_replays() {
    let opts = pathtune::export::ExportOptions {
        tool: pathtune::frames::Pos {
            xyz_mm: [0.0, 0.0, 250.0],
            zyz_deg: [0.0, 0.0, 0.0],
        },
        uframe: pathtune::frames::Pos {
            xyz_mm: [1200.0, -300.0, 400.0],
            zyz_deg: [90.0, 0.0, 0.0],
        },
        ..Default::default()
    };
    let first = pathtune::frames::Pos {
        xyz_mm: [10.0, 20.0, 30.0],
        zyz_deg: [0.0, 180.0, 0.0],
    };
    let text = pathtune::export::pdl::program(&opts, &first, "seam.log");
    let read_back = program::pdl2::read("seam.pdl", &text, &None, &ReadOptions::default()).unwrap();
    assert_eq!(read_back.frames.tool.as_ref().unwrap().pos, opts.tool);
    assert_eq!(read_back.frames.uframe.as_ref().unwrap().pos, opts.uframe);
    assert_eq!(
        read_back.steps.len(),
        1,
        "MOVE TO p1, the joint move to the first pose"
    );
    assert_eq!(read_back.steps[0].pos_mm, first.xyz_mm);
    let e = read("seam.pdl", &text, None).unwrap_err();
    assert!(
        e.contains("has no Cartesian move to plan (1 joint move)"),
        "{e}"
    );
    assert!(
        e.contains("MOVE FROM: not a move to a target pathtune reads (a replay"),
        "{e}"
    );
}
