//! Every reader against mutated input: the via-point CSV, the robot TOML, the moni log, the
//! part's surface mesh (binary and ASCII STL, OBJ) and the window's saved settings, each
//! seeded and mutated 10 000 times (byte flips,
//! truncations, insertions of bytes and of absurd tokens, huge numbers, repeated chunks).
//! No reader may panic or hang; parts that still parse are planned (one in 50); a sample of
//! the mutated files goes through the command line, which must exit 0 or 2.
//! `PATHTUNE_SEED` / `PATHTUNE_CASES` (default 10 000 a reader) choose the mutations.

mod common;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::{Duration, Instant};

#[cfg(feature = "gui")]
use pathtune::app::settings::Settings;
use pathtune::export::{self, ExportOptions, Stamp};
use pathtune::io::moni;
use pathtune::planner::{Params, Region, ViaPoint, ViaPoints, plan};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// Tokens that break readers in interesting ways.
const TOKENS: &[&str] = &[
    "1e308",
    "-1e308",
    "NaN",
    "inf",
    "-0",
    "1e-320",
    "99999999999999999999",
    ",",
    ",,",
    "\n",
    "\r\n",
    "\"",
    "'",
    "[",
    "]",
    "{",
    "}",
    "=",
    "#",
    "\0",
    "\u{feff}",
    "tech",
    "reorient",
    "é",
];

/// One to four mutations of `seed`.
fn mutate(rng: &mut StdRng, seed: &[u8]) -> Vec<u8> {
    let mut b = seed.to_vec();
    for _ in 0..rng.random_range(1..=4) {
        let at = rng.random_range(0..=b.len());
        match rng.random_range(0..6) {
            0 if !b.is_empty() => {
                let i = at.min(b.len() - 1);
                b[i] ^= 1 << rng.random_range(0..8);
            }
            1 => b.truncate(at),
            2 => {
                let n = rng.random_range(1..8);
                let bytes: Vec<u8> = (0..n).map(|_| rng.random_range(0..=255)).collect();
                b.splice(at..at, bytes);
            }
            3 => {
                let t = TOKENS[rng.random_range(0..TOKENS.len())];
                b.splice(at..at, t.bytes());
            }
            4 => {
                // Replace the digits around `at` by a huge or tiny number.
                let t = ["1e308", "1e30", "-4e9", "1e-320"][rng.random_range(0..4)];
                let end = (at + rng.random_range(1..6)).min(b.len());
                b.splice(at..end, t.bytes());
            }
            _ if !b.is_empty() => {
                let from = rng.random_range(0..b.len());
                let to = (from + rng.random_range(1..64)).min(b.len());
                let chunk = b[from..to].to_vec();
                b.splice(at..at, chunk);
            }
            _ => {}
        }
    }
    b
}

/// Runs `read` on `cases` mutations of `seed`: no panic, none slower than a second (a
/// hang), and the mutated inputs kept for the command-line sample.
fn fuzz(name: &str, seed: &[u8], read: &mut dyn FnMut(&[u8], usize)) -> Vec<Vec<u8>> {
    let (s, cases) = common::seed_and_cases(10_000);
    let mut rng = StdRng::seed_from_u64(s ^ name.len() as u64);
    let mut keep = Vec::new();
    let mut slowest = Duration::ZERO;
    for case in 0..cases {
        let input = mutate(&mut rng, seed);
        let start = Instant::now();
        let ok = catch_unwind(AssertUnwindSafe(|| read(&input, case)));
        assert!(
            ok.is_ok(),
            "{name}: case {case} (PATHTUNE_SEED={s}) panicked on {:?}",
            String::from_utf8_lossy(&input[..input.len().min(300)])
        );
        slowest = slowest.max(start.elapsed());
        assert!(
            start.elapsed() < Duration::from_secs(1),
            "{name}: case {case} (PATHTUNE_SEED={s}) took {:?}",
            start.elapsed()
        );
        if case % (cases / 20).max(1) == 0 {
            keep.push(input);
        }
    }
    eprintln!("{name}: slowest case {slowest:?}");
    keep
}

/// The command line on each kept input, written to `file`: exit 0 or 2, never a panic.
fn through_the_command_line(kept: &[Vec<u8>], file: &str, args: &dyn Fn(&str) -> Vec<String>) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(file);
    for input in kept {
        std::fs::write(&path, input).unwrap();
        let a = args(path.to_str().unwrap());
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        exits_0_or_2(&a);
    }
}

/// Runs the command line with `a`: it must exit 0 or 2, never panic; whether it succeeded.
fn exits_0_or_2(a: &[&str]) -> bool {
    let o = common::pathtune(a);
    assert!(
        matches!(o.status.code(), Some(0 | 2)),
        "{a:?}: exit {:?}: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
    o.status.success()
}

#[test]
fn via_point_csv_survives_mutation() {
    let params = Params::default();
    let (mut read, mut planned) = (0, 0);
    let kept = fuzz(
        "points",
        pathtune::io::hood::HOOD_CSV.as_bytes(),
        &mut |b, case| {
            if let Ok(p) = pathtune::io::points_csv::parse("m.csv", b, Default::default()) {
                read += 1;
                if case % 50 == 0 {
                    planned += usize::from(plan(&p.via, &params).is_ok());
                }
            }
        },
    );
    // Both paths are exercised: most mutations are refused, some still make a part.
    assert!(
        read > 100 && planned > 0,
        "{read} parsed, {planned} planned"
    );
    through_the_command_line(&kept, "m.csv", &|p| {
        vec![
            "plan".into(),
            "--points".into(),
            p.into(),
            "--json".into(),
            "-".into(),
        ]
    });
}

/// The hood with every optional column: a speed a via-point on (some empty), move types
/// (lines, arcs, splines) and blends (some `fine`, 0, some empty).
fn hood_with_speeds_moves_and_blends() -> String {
    let mut out = String::new();
    let mut row = 0;
    let rows = pathtune::io::hood::HOOD_CSV
        .lines()
        .filter(|l| !(l.starts_with('#') || l.starts_with('x') || l.trim().is_empty()))
        .count();
    for line in pathtune::io::hood::HOOD_CSV.lines() {
        if line.starts_with('#') || line.trim().is_empty() {
            out += line;
        } else if line.starts_with('x') {
            out += &format!("{line},speed_mm_s,move,blend_mm");
        } else {
            let speed = ["120", "", "300", "", "45.5"][row % 5];
            // An arc's two rows never split by the end.
            let mv = match ["S", "L", "L", "", "S", "C", "C", "S"][row % 8] {
                "C" if row % 8 == 5 && row + 1 >= rows => "L",
                m => m,
            };
            let blend = ["", "0", "2.5", "", "12"][row % 5];
            out += &format!("{line},{speed},{mv},{blend}");
            row += 1;
        }
        out.push('\n');
    }
    out
}

#[test]
fn speed_move_and_blend_columns_survive_mutation() {
    let seed = hood_with_speeds_moves_and_blends();
    let params = Params::default();
    let first = pathtune::io::points_csv::parse("s.csv", seed.as_bytes(), Default::default())
        .expect("the seed reads");
    assert!(plan(&first.via, &params).is_ok(), "the seed plans");
    let (mut read, mut planned, mut tried) = (0, 0, 0);
    let kept = fuzz("speed columns", seed.as_bytes(), &mut |b, case| {
        let Ok(p) = pathtune::io::points_csv::parse("s.csv", b, Default::default()) else {
            return;
        };
        read += 1;
        // Every speed read is one the planner takes, and a plan honours it.
        for v in p.via.speeds().iter().flatten() {
            assert!(v.is_finite() && *v > 0.0, "case {case}: speed {v}");
        }
        if case % 50 == 0 {
            tried += 1;
            planned += usize::from(plan(&p.via, &params).is_ok());
        }
    });
    eprintln!("speed columns: {read} parsed, {planned} of {tried} planned");
    assert!(
        read > 100 && planned * 2 > tried,
        "{read} parsed, {planned} of {tried} planned"
    );
    through_the_command_line(&kept, "s.csv", &|p| {
        vec![
            "plan".into(),
            "--points".into(),
            p.into(),
            "--speed".into(),
            "200".into(),
            "--json".into(),
            "-".into(),
        ]
    });
}

/// Ranges as the sweep writes them, mutated: a range read has 1 or 2..=1000 values, both
/// ends exact, in order, finite; none panics. A sample goes through `pathtune sweep`.
#[test]
fn sweep_ranges_survive_mutation() {
    use pathtune::sweep::{MAX_STEPS, parse_range};
    let seeds = [
        "0.1..1:10",
        "10..100:6",
        "0.4..1:4",
        "150..1000:999",
        "1e-3..2.5e1:7",
    ];
    let mut read = 0;
    let (mut kept, mut readable) = (Vec::new(), Vec::new());
    for seed in seeds {
        kept.extend(fuzz(seed, seed.as_bytes(), &mut |b, case| {
            let Ok(text) = std::str::from_utf8(b) else {
                return;
            };
            let Ok(values) = parse_range(text) else {
                return;
            };
            read += 1;
            if values.len() <= 20 && readable.len() < 1000 {
                readable.push(text.to_string());
            }
            let n = values.len();
            assert!(
                n == 1 || (2..=MAX_STEPS).contains(&n),
                "case {case}: {text:?} gave {n} values"
            );
            assert!(values.iter().all(|v| v.is_finite()), "{text:?}: {values:?}");
            assert!(
                values.windows(2).all(|w| w[0] <= w[1]),
                "{text:?}: out of order"
            );
            if let Some((span, _)) = text.split_once(':') {
                let (lo, hi) = span.split_once("..").unwrap();
                let (lo, hi): (f64, f64) = (lo.trim().parse().unwrap(), hi.trim().parse().unwrap());
                assert_eq!((values[0], values[n - 1]), (lo, hi), "{text:?}: the ends");
            }
        }));
    }
    eprintln!("sweep ranges: {read} read");
    assert!(read > 1000, "{read} ranges read");
    // The command line, a range at a time on --acc-pos (each value checked against the
    // parameter's range): exit 0 or 2, never a panic; at most 20 small grids.
    let dir = tempfile::tempdir().unwrap();
    // Ten of the mutations kept (most refused) and ten that read, of at most 20 values.
    let small = |t: &str| parse_range(t).map_or(true, |v| v.len() <= 20);
    let refused: Vec<String> = kept
        .iter()
        .map(|b| String::from_utf8_lossy(b).into_owned())
        .filter(|t| small(t))
        .collect();
    let sample = |v: &[String]| {
        let step = v.len().div_ceil(10).max(1);
        v.iter().step_by(step).cloned().collect::<Vec<_>>()
    };
    let texts = [sample(&refused), sample(&readable)].concat();
    let mut swept = 0;
    for (i, text) in texts.iter().enumerate() {
        let csv = dir.path().join(format!("{i}.csv"));
        let a = [
            "sweep",
            "--acc-pos",
            text,
            "--no-robot",
            "--csv",
            csv.to_str().unwrap(),
        ];
        swept += usize::from(exits_0_or_2(&a));
    }
    eprintln!("sweep ranges: {swept} of the command-line sample swept");
    assert!(swept > 0, "no range of the sample was swept");
}

#[test]
fn robot_toml_survives_mutation() {
    let (mut read, mut refused) = (0, 0);
    let kept = fuzz(
        "robot",
        pathtune::io::robot_file::NJ130_TOML.as_bytes(),
        &mut |b, _| {
            if let Ok(text) = std::str::from_utf8(b) {
                match pathtune::io::robot_file::parse("m.toml", text) {
                    Ok(_) => read += 1,
                    Err(_) => refused += 1,
                }
            }
        },
    );
    // Both paths are exercised: mutations in comments leave a robot, others break it.
    assert!(
        read > 100 && refused > 100,
        "{read} parsed, {refused} refused"
    );
    through_the_command_line(&kept, "m.toml", &|p| {
        vec![
            "plan".into(),
            "--robot".into(),
            p.into(),
            "--json".into(),
            "-".into(),
        ]
    });
}

/// A straight seam of `n` via-points `step` mm apart, its plan and the moni log pathtune
/// writes of it.
fn straight_seam_log(n: usize, step: f64) -> (pathtune::planner::Plan, Vec<u8>) {
    let via = ViaPoints::new(
        (0..n)
            .map(|i| ViaPoint {
                pos_mm: [1500.0 + step * i as f64, 0.0, 500.0],
                quat: [0.0, 1.0, 0.0, 0.0],
                region: Region::Tech,
            })
            .collect(),
    )
    .unwrap();
    let p = plan(&via, &Params::default()).unwrap();
    let stamp = Stamp {
        date: [14, 12, 26],
        time: [4, 19, 35, 25],
    };
    let bytes = moni::encode(&export::moni_log(&p, &ExportOptions::default(), stamp));
    (p, bytes)
}

#[test]
fn moni_log_survives_mutation() {
    // A short straight seam: a log of a few hundred records.
    let (_, bytes) = straight_seam_log(4, 20.0);
    let mut read = 0;
    let kept = fuzz("moni", &bytes, &mut |b, _| {
        if let Ok(log) = moni::decode(b) {
            read += 1;
            let _ = export::info::describe("m.log", b, &log);
        }
    });
    assert!(read > 100, "only {read} mutated logs decoded");
    through_the_command_line(&kept, "m.log", &|p| vec!["moni-info".into(), p.into()]);
}

#[cfg(feature = "gui")]
#[test]
fn saved_settings_survive_mutation() {
    let text = ron::to_string(&Settings::default()).unwrap();
    let mut unreadable = 0;
    fuzz("settings", text.as_bytes(), &mut |b, _| {
        let text = String::from_utf8_lossy(b);
        let (s, notes) = Settings::from_saved(&text);
        // Whatever was read is usable: the planner accepts its parameters.
        assert!(s.params.validate().is_ok(), "{notes:?}");
        unreadable += usize::from(!notes.is_empty());
    });
    assert!(unreadable > 0, "the mutations never broke the file");
}

#[test]
fn moni_preambles_are_refused_or_compared_at_once() {
    // A log pathtune wrote of a short seam, its 8-byte preamble (period, axis mask, mode,
    // decimation, version) mutated: every decodable one is described and compared with
    // the plan without a panic, quickly, and one whose record step passes 0.1 s is refused.
    let (p, bytes) = straight_seam_log(6, 30.0);
    let (seed, cases) = common::seed_and_cases(600);
    let mut rng = StdRng::seed_from_u64(seed ^ 0x0b7e_0001);
    let (mut compared, mut refused_step) = (0, 0);
    for case in 0..cases {
        let mut b = bytes.clone();
        b[0] = rng.random_range(0..=255u8);
        if rng.random_range(0.0..1.0) < 0.7 {
            let d: i16 = match rng.random_range(0..3) {
                0 => rng.random_range(i16::MIN..=i16::MAX),
                1 => rng.random_range(-3..60),
                _ => 1,
            };
            b[5..7].copy_from_slice(&d.to_le_bytes());
        }
        let Ok(log) = moni::decode(&b) else { continue };
        let _ = export::info::describe("m.log", &b, &log);
        let t = Instant::now();
        let step = f64::from(log.period_ms) * f64::from(log.decimation.max(1)) * 1e-3;
        let result = catch_unwind(AssertUnwindSafe(|| pathtune::recorded::compare(&p, &log)))
            .unwrap_or_else(|_| panic!("case {case}: compare panicked"));
        assert!(
            t.elapsed() < Duration::from_secs(2),
            "case {case}: {:?} comparing",
            t.elapsed()
        );
        if step > pathtune::recorded::MAX_RECORD_STEP_S {
            assert!(
                result.is_err(),
                "case {case}: a record every {step} s compared"
            );
            refused_step += 1;
        }
        compared += 1;
    }
    assert!(
        compared > cases / 4 && refused_step > cases / 40,
        "{compared} compared, {refused_step} refused for their step"
    );
}

#[test]
fn robot_arrays_of_another_length_are_refused_with_their_field() {
    let text = pathtune::io::robot_file::NJ130_TOML;
    let (seed, cases) = common::seed_and_cases(500);
    let mut rng = StdRng::seed_from_u64(seed ^ 0x0b7e_0002);
    let fields = [
        ("home_deg = [", 6, "home_deg"),
        ("offsets_deg = [", 6, "kinematics.offsets_deg"),
        ("signs = [", 6, "kinematics.signs"),
        ("xyz_mm = [", 3, ".xyz_mm"),
        ("zyz_deg = [", 3, ".zyz_deg"),
    ];
    for case in 0..cases {
        let (start, len, name) = fields[rng.random_range(0..fields.len())];
        let at = text.find(start).unwrap() + start.len();
        let end = at + text[at..].find(']').unwrap();
        let n = loop {
            let n = rng.random_range(0..12usize);
            if n != len {
                break n;
            }
        };
        let items: Vec<String> = (0..n)
            .map(|i| {
                if i < len {
                    "1".into()
                } else {
                    "\"junk\"".to_string()
                }
            })
            .collect();
        let bad = format!("{}{}{}", &text[..at], items.join(", "), &text[end..]);
        let e = pathtune::io::robot_file::parse("m.toml", &bad);
        let msg = e.as_ref().err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.is_err(), "case {case}: {name} with {n} values accepted");
        assert!(
            msg.contains(name) || msg.contains("invalid length") || msg.contains("invalid type"),
            "case {case}: {name} with {n} values: {msg}"
        );
    }
}

/// A small panel, 4 x 4 squares, 100 mm each, as triangles.
fn small_panel() -> Vec<[[f64; 3]; 3]> {
    let at = |i: usize, j: usize| [100.0 * i as f64 - 200.0, 100.0 * j as f64 - 200.0, 0.0];
    let mut tris = Vec::new();
    for i in 0..4 {
        for j in 0..4 {
            tris.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            tris.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    tris
}

#[test]
fn mesh_files_survive_mutation() {
    let tris = small_panel();
    let mut ascii = String::from("solid panel\n");
    for t in &tris {
        ascii += " facet normal 0 0 1\n  outer loop\n";
        for p in t {
            ascii += &format!("   vertex {} {} {}\n", p[0], p[1], p[2]);
        }
        ascii += "  endloop\n endfacet\n";
    }
    ascii += "endsolid panel\n";
    let binary = common::mesh::binary_stl("panel", &tris);
    let obj = common::mesh::obj(&tris);
    type Parse = fn(&[u8]) -> Result<Vec<pathtune::io::mesh::Triangle>, String>;
    let seeds: [(&str, &[u8], Parse); 3] = [
        ("stl-binary", &binary, pathtune::io::mesh::parse_stl),
        ("stl-ascii", ascii.as_bytes(), pathtune::io::mesh::parse_stl),
        ("obj", obj.as_bytes(), pathtune::io::mesh::parse_obj),
    ];
    for (name, seed, parse) in seeds {
        let (mut read, mut refused) = (0, 0);
        // Mutated meshes that still read, for the renderer below.
        let mut readable: Vec<Vec<u8>> = Vec::new();
        let kept = fuzz(name, seed, &mut |b, case| match parse(b) {
            Ok(t) => {
                assert!(
                    t.iter().flatten().flatten().all(|v| v.is_finite()),
                    "{name}"
                );
                read += 1;
                if readable.len() < 4 && case % 7 == 0 {
                    readable.push(b.to_vec());
                }
            }
            Err(e) => {
                assert!(!e.is_empty(), "{name}: an empty error");
                refused += 1;
            }
        });
        // Both paths are exercised.
        assert!(
            read > 100 && refused > 100,
            "{name}: {read} read, {refused} refused"
        );
        // The window, headless, draws what reads and refuses the rest: exit 0 or 2.
        #[cfg(feature = "gui")]
        {
            assert!(!readable.is_empty(), "{name}: no mutated mesh to draw");
            let ext = if name == "obj" { "obj" } else { "stl" };
            let out = tempfile::tempdir().unwrap();
            let png = out.path().join("m.png").display().to_string();
            let inputs: Vec<Vec<u8>> = readable
                .into_iter()
                .chain(kept.into_iter().take(3))
                .collect();
            through_the_command_line(&inputs, &format!("m.{ext}"), &|p| {
                vec![
                    "render".into(),
                    "--part".into(),
                    p.into(),
                    "--out".into(),
                    png.clone(),
                    "--force".into(),
                ]
            });
        }
        #[cfg(not(feature = "gui"))]
        let _ = (kept, readable);
    }
}
