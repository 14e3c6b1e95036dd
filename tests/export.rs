//! Export: the moni log written and decoded again, the Euler angles, the PDL program, the
//! refusals of bad logs, and writes that are whole or nothing.
#![allow(clippy::needless_range_loop)]

mod common;

use std::path::Path;

use pathtune::export::{self, AngleUnit, ExportOptions, Stamp, Targets};
use pathtune::frames::euler::{matrix_from_quat, matrix_from_zyz, zyz_sequence};
use pathtune::frames::{JointPose, Pos};
use pathtune::io::moni;
use pathtune::planner::Params;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

use common::pathtune;

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const STAMP: Stamp = Stamp {
    date: [14, 12, 26],
    time: [4, 19, 35, 25],
};

#[test]
fn moni_round_trip_matches_the_plan_in_f32() {
    let plan = common::hood_plan(&Params {
        acc_pos: 0.4,
        acc_or: 0.6,
        reorient_freq_hz: vec![20.0],
        ..Params::default()
    });
    for unit in [AngleUnit::Rad, AngleUnit::Deg] {
        let opts = ExportOptions {
            record_angles: unit,
            ..ExportOptions::default()
        };
        let bytes = moni::encode(&export::moni_log(&plan, &opts, STAMP));
        // The file the export streams (its records made twice, never held) is this log,
        // byte for byte.
        let targets = export::Targets {
            moni: Some("m.log".into()),
            ..Default::default()
        };
        let files = export::file_writers(&plan, None, &opts, STAMP, &targets).unwrap();
        let mut streamed = Vec::new();
        (files[0].1)(&mut streamed).unwrap();
        assert!(streamed == bytes, "{unit:?}: the streamed file differs");
        assert_eq!(
            bytes.len(),
            moni::PREAMBLE_LEN + moni::HEADER_LEN + moni::RECORD_LEN * plan.samples().len()
        );
        let log = moni::decode(&bytes).unwrap();
        assert!(moni::has_pathtune_checksum(&bytes, &log));
        assert_eq!(
            (
                log.period_ms,
                log.axis_mask,
                log.mode,
                log.decimation,
                log.version
            ),
            (2, 63, 32, 1, 25)
        );
        assert_eq!(log.versions, [1, 1, 3, 1, 1, 0]);
        assert_eq!(log.robot_name, "NJ1_06016");
        assert_eq!(log.date, [14, 12, 26, 0]);
        let angles = zyz_sequence(&plan.samples().iter().map(|s| s.quat).collect::<Vec<_>>());
        assert_eq!(log.records.len(), plan.samples().len());
        for ((r, s), a) in log.records.iter().zip(plan.samples()).zip(&angles) {
            for c in 0..3 {
                assert_eq!(r.xyz_mm[c], s.pos_mm[c] as f32);
                let want = match unit {
                    AngleUnit::Rad => a[c] as f32,
                    AngleUnit::Deg => a[c].to_degrees() as f32,
                };
                approx::assert_abs_diff_eq!(
                    r.angles[c],
                    want,
                    epsilon = want.abs() * f32::EPSILON * 2.0 + 1e-6
                );
            }
            assert_eq!(r.speed_m_s, s.speed_m_s as f32);
            assert_eq!(
                (r.config, r.digital_inputs, r.general_override),
                (0, [0; 4], 1.0)
            );
        }
        // No angle jumps by 2 pi between samples, even with the tool near theta = pi.
        let step = angles
            .windows(2)
            .flat_map(|w| (0..3).map(move |c| (w[1][c] - w[0][c]).abs()))
            .fold(0.0, f64::max);
        assert!(step < 0.1, "an Euler angle jumps by {step} rad");
    }
}

#[test]
fn euler_angles_reproduce_the_rotation_random_and_near_singular() {
    let mut rng = StdRng::seed_from_u64(common::seed_and_cases(0).0);
    let close = |a: [[f64; 3]; 3], b: [[f64; 3]; 3], tol: f64| {
        (0..3).all(|i| (0..3).all(|j| (a[i][j] - b[i][j]).abs() < tol))
    };
    for _ in 0..2000 {
        let q: [f64; 4] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
        let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        let q = q.map(|v| v / n);
        let e = zyz_sequence(&[q])[0];
        assert!(close(matrix_from_zyz(e), matrix_from_quat(q), 1e-9));
    }
    // Near and through the singularities theta = 0 and theta = pi: continuous angles that
    // still reproduce every rotation.
    for theta0 in [0.0, std::f64::consts::PI] {
        let path: Vec<[f64; 3]> = (0..400)
            .map(|k| {
                [
                    0.3 + 0.01 * k as f64,
                    theta0 + 1e-3 * (k as f64 - 200.0) / 20.0,
                    -0.2 + 0.02 * k as f64,
                ]
            })
            .collect();
        let quats: Vec<[f64; 4]> = path
            .iter()
            .map(|e| quat_from_matrix(matrix_from_zyz(*e)))
            .collect();
        let seq = zyz_sequence(&quats);
        for (e, q) in seq.iter().zip(&quats) {
            assert!(close(matrix_from_zyz(*e), matrix_from_quat(*q), 1e-9));
        }
        let step = seq
            .windows(2)
            .flat_map(|w| (0..3).map(move |c| (w[1][c] - w[0][c]).abs()))
            .fold(0.0, f64::max);
        assert!(step < 0.2, "theta0 {theta0}: jump of {step} rad");
    }
}

fn quat_from_matrix(r: [[f64; 3]; 3]) -> [f64; 4] {
    let m = nalgebra::Matrix3::from_fn(|i, j| r[i][j]);
    let q = nalgebra::UnitQuaternion::from_rotation_matrix(
        &nalgebra::Rotation3::from_matrix_unchecked(m),
    );
    [q.w, q.i, q.j, q.k]
}

#[test]
fn pdl_program_is_listing_4_1() {
    let first = Pos {
        xyz_mm: [0.0, 500.0, 0.0],
        zyz_deg: [0.0, -90.0, 0.0],
    };
    let text = export::pdl::program(&ExportOptions::default(), &first, "moni_2.log");
    let expected = "PROGRAM Test_2
VAR p1 : POSITION
BEGIN
  $RPL_DIR_PATH := 'UD:\\\\usr\\\\Prova_1'
  $RPL_SPD_OVR := 100
  $BASE := POS(0)
  $TOOL := POS(0)
  $UFRAME := POS(0)
  p1 := POS(0, 500, 0, 0, -90, 0, '')
  MOVE TO {0, 0, -90, 0, 90, 0}
  DELAY 1000
  CYCLE
    MOVE TO p1
    DELAY 1000
    MOVE FROM p1 REPLAY 'moni_2.log'
    DELAY 1000
END Test_2
";
    assert_eq!(text, expected);
    let opts = ExportOptions {
        tool: Pos {
            xyz_mm: [0.0, 0.0, 210.5],
            zyz_deg: [0.0, 0.0, 0.0],
        },
        program: "Hood_Seal".into(),
        safe_pose: JointPose([10.0, 0.0, -80.0, 0.0, 85.0, 0.0]),
        ..ExportOptions::default()
    };
    let text = export::pdl::program(&opts, &first, "hood.log");
    assert!(
        text.contains("$TOOL := POS(0, 0, 210.5, 0, 0, 0, '')"),
        "{text}"
    );
    assert!(text.starts_with("PROGRAM Hood_Seal\n") && text.ends_with("END Hood_Seal\n"));
    assert!(text.contains("MOVE TO {10, 0, -80, 0, 85, 0}"));
    let bad = ExportOptions {
        program: "1st".into(),
        ..ExportOptions::default()
    };
    assert!(bad.validate().is_err());
}

#[test]
fn cli_exports_and_moni_info_decodes() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("moni_2.log");
    let pdl = dir.path().join("Test_2.pdl");
    let (l, p) = (log.to_str().unwrap(), pdl.to_str().unwrap());
    let o = pathtune(&[
        "plan",
        "--moni",
        l,
        "--pdl",
        p,
        "--tool",
        "0,0,210,0,0,0",
        "--record-angles",
        "deg",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        std::fs::read_to_string(&pdl)
            .unwrap()
            .contains("MOVE FROM p1 REPLAY 'moni_2.log'")
    );
    let o = pathtune(&["moni-info", l]);
    assert_eq!(o.status.code(), Some(0));
    let out = String::from_utf8_lossy(&o.stdout);
    for needle in [
        "records: 14463",
        "duration 28.924 s",
        "matches pathtune's checksum",
        "TOOL     x 0.000 y 0.000 z 210.000",
        "first pose",
    ] {
        assert!(out.contains(needle), "missing {needle} in\n{out}");
    }
    // Existing files: refused without --force and left as they were, replaced with it.
    let before = std::fs::read(&log).unwrap();
    let o = pathtune(&["plan", "--velocity", "2", "--moni", l, "--pdl", p]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("already exists (use --force"));
    assert_eq!(std::fs::read(&log).unwrap(), before);
    let o = pathtune(&[
        "plan",
        "--velocity",
        "2",
        "--moni",
        l,
        "--pdl",
        p,
        "--force",
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(std::fs::read(&log).unwrap().len() < before.len());
    // A PDL program without its log, and bad options, are refused.
    let o = pathtune(&["plan", "--pdl", dir.path().join("x.pdl").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let o = pathtune(&["plan", "--moni", l, "--tool", "1,2,3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("expected 6 comma-separated numbers"));
}

#[test]
fn bad_moni_files_are_refused() {
    let plan = common::hood_plan(&Params {
        velocity: 5.0,
        ..Params::default()
    });
    let good = moni::encode(&export::moni_log(&plan, &ExportOptions::default(), STAMP));
    let dir = tempfile::tempdir().unwrap();
    let mut header = good.clone();
    header[8..10].copy_from_slice(&480i16.to_le_bytes());
    let mut count = good.clone();
    count[8 + 172..8 + 176].copy_from_slice(&7i32.to_le_bytes());
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("short.log", good[..300].to_vec(), "truncated: 300 bytes"),
        (
            "header.log",
            header,
            "wrong header size: the header says 480",
        ),
        (
            "count.log",
            count,
            "record count 7 disagrees with the length",
        ),
        (
            "partial.log",
            good[..good.len() - 3].to_vec(),
            "and a partial one",
        ),
    ];
    for (name, bytes, needle) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, &bytes).unwrap();
        let o = pathtune(&["moni-info", path.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{name}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle) && err.contains(name), "{name}: {err}");
    }
}

/// A folder nobody can write into: a 0555 folder, or (as root, who ignores modes) one under
/// /proc, where no file can be created.
fn read_only_dir(tmp: &Path) -> std::path::PathBuf {
    use std::os::unix::fs::PermissionsExt;
    let ro = tmp.join("ro");
    std::fs::create_dir(&ro).unwrap();
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
    if std::fs::write(ro.join("probe"), b"x").is_ok() {
        std::fs::remove_file(ro.join("probe")).unwrap();
        return Path::new("/proc/self").to_path_buf();
    }
    ro
}

#[test]
fn export_into_a_read_only_folder_fails_cleanly() {
    let plan = common::hood_plan(&Params {
        velocity: 5.0,
        ..Params::default()
    });
    let tmp = tempfile::tempdir().unwrap();
    let ro = read_only_dir(tmp.path());
    let ok_csv = tmp.path().join("t.csv");
    let targets = Targets {
        moni: Some(ro.join("m.log")),
        pdl: Some(ro.join("m.pdl")),
        csv: Some(ok_csv.clone()),
        joints: None,
    };
    let err = export::export(
        &plan,
        None,
        &ExportOptions::default(),
        STAMP,
        &targets,
        false,
    )
    .unwrap_err();
    assert!(err.to_string().contains("m.log"), "{err}");
    assert!(
        !ok_csv.exists(),
        "the writable target must not be written either"
    );
    assert!(!ro.join("m.log").exists());
    let left: Vec<_> = std::fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, vec![std::ffi::OsString::from("ro")]);
    if ro.starts_with(tmp.path()) {
        assert_eq!(std::fs::read_dir(&ro).unwrap().count(), 0);
    }
}

/// The six values of `$NAME := POS(...)` in a PDL program (all zero for `POS(0)`).
fn pdl_pos(text: &str, name: &str) -> [f64; 6] {
    let line = text
        .lines()
        .map(str::trim)
        .find(|l| l.starts_with(&format!("{name} := POS(")))
        .unwrap_or_else(|| panic!("no {name} in\n{text}"));
    let inner = &line[line.find('(').unwrap() + 1..line.rfind(')').unwrap()];
    let values: Vec<f64> = inner
        .split(',')
        .filter_map(|v| v.trim().parse().ok())
        .collect();
    match values.as_slice() {
        [0.0] => [0.0; 6],
        v => v[..6].try_into().unwrap(),
    }
}

fn near(a: [f64; 6], b: [f64; 6], tol: f64) -> bool {
    a.iter().zip(&b).all(|(x, y)| (x - y).abs() <= tol)
}

#[test]
fn the_program_and_the_log_set_the_frames_the_joints_were_checked_with() {
    let robot = pathtune::io::robot_file::nj130().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let run = |extra: &[&str], base: &str| {
        let log = dir.path().join(format!("{base}.log"));
        let pdl = dir.path().join(format!("{base}.pdl"));
        let json = dir.path().join(format!("{base}.json"));
        let mut args = vec![
            "plan",
            "--moni",
            log.to_str().unwrap(),
            "--pdl",
            pdl.to_str().unwrap(),
            "--json",
            json.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let o = pathtune(&args);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let text = std::fs::read_to_string(&pdl).unwrap();
        let bytes = std::fs::read(&log).unwrap();
        let decoded = moni::decode(&bytes).unwrap();
        let metrics: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        (
            text,
            decoded,
            metrics,
            String::from_utf8_lossy(&o.stdout).to_string(),
        )
    };
    // Defaults: the robot file's [uframe] and [tool], no base, in the program and the
    // log's header alike (the log's frames are f32).
    let (text, log, plain, _) = run(&[], "plain");
    assert!(near(pdl_pos(&text, "$TOOL"), robot.tool.values(), 1e-9));
    assert!(near(pdl_pos(&text, "$UFRAME"), robot.uframe.values(), 1e-9));
    assert_eq!(pdl_pos(&text, "$BASE"), [0.0; 6]);
    let header = |i: usize| log.positions[i].0.values();
    assert!(near(header(0), [0.0; 6], 0.0));
    assert!(near(header(1), robot.uframe.values(), 1e-3));
    assert!(near(header(2), robot.tool.values(), 1e-3));
    assert!(!robot.tool.is_zero() && !robot.uframe.is_zero());
    // --tool changes the check and the export together: a longer nozzle moves the flange,
    // so the joint figures change, and the program sets that nozzle.
    let (text, log, longer, _) = run(&["--tool", "0,0,400,0,0,0"], "longer");
    assert_eq!(pdl_pos(&text, "$TOOL"), [0.0, 0.0, 400.0, 0.0, 0.0, 0.0]);
    assert!(near(
        log.positions[2].0.values(),
        [0.0, 0.0, 400.0, 0.0, 0.0, 0.0],
        1e-3
    ));
    assert_ne!(
        plain["max_joint_speed_ratio"], longer["max_joint_speed_ratio"],
        "the check took the new tool"
    );
    // --base moves the robot in the world: the program and the log say so, and the
    // part's place relative to the robot moves with it (other joint figures).
    let (text, log, based, _) = run(&["--base", "0,0,-200,0,0,0"], "based");
    assert_eq!(pdl_pos(&text, "$BASE"), [0.0, 0.0, -200.0, 0.0, 0.0, 0.0]);
    assert!(near(
        log.positions[0].0.values(),
        [0.0, 0.0, -200.0, 0.0, 0.0, 0.0],
        1e-3
    ));
    assert_ne!(
        plain["max_joint_speed_ratio"],
        based["max_joint_speed_ratio"]
    );
    // A placement found by --place auto is exported as it is: the program's $UFRAME is
    // the [uframe] it prints (to its one decimal).
    let (text, _, _, out) = run(&["--place", "auto"], "placed");
    let block = &out[out.find("[uframe]").expect("the placement's block")..];
    let numbers: Vec<f64> = block
        .lines()
        .skip(1)
        .take(2)
        .flat_map(|l| {
            let inner = &l[l.find('[').unwrap() + 1..l.rfind(']').unwrap()];
            inner
                .split(',')
                .map(|v| v.trim().parse::<f64>().unwrap())
                .collect::<Vec<_>>()
        })
        .collect();
    let printed: [f64; 6] = numbers.try_into().unwrap();
    assert!(
        near(pdl_pos(&text, "$UFRAME"), printed, 0.051),
        "{:?} vs {printed:?}",
        pdl_pos(&text, "$UFRAME")
    );
}

#[test]
fn a_sampling_time_the_log_cannot_say_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("m.log");
    for ts in ["0.0014", "0.0005", "0.0025"] {
        let o = pathtune(&["plan", "--ts", ts, "--moni", log.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "--ts {ts}");
        let err = stderr(&o);
        assert!(
            err.contains(&format!("--ts {ts} s cannot be written to a moni log"))
                && err.contains("0.001, 0.002"),
            "{err}"
        );
        assert!(!log.exists(), "nothing written");
    }
    // Whole milliseconds are written with their own period.
    let o = pathtune(&["plan", "--ts", "0.004", "--moni", log.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let decoded = moni::decode(&std::fs::read(&log).unwrap()).unwrap();
    assert_eq!(decoded.period_ms, 4);
}
