//! The command line: exit codes, error messages, atomic outputs.

mod common;

use std::path::Path;
use std::process::Output;

use common::pathtune;

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn write(dir: &Path, name: &str, text: &[u8]) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn plan_prints_the_table_and_exits_0() {
    let o = pathtune(&["plan"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    for row in [
        "Total time [s]",
        "Max error [mm]",
        "Process speed [m/s]",
        "Cruise velocity (median) [m/s]",
        "Max jerk [m/s^3]",
        "hood (embedded)",
    ] {
        assert!(out.contains(row), "missing {row} in\n{out}");
    }
}

#[test]
fn parameters_out_of_range_exit_2_naming_the_range() {
    for (args, needle) in [
        (
            vec!["plan", "--velocity", "7"],
            "velocity: 7 is outside its valid range 1..5",
        ),
        (vec!["plan", "--acc-pos", "0"], "acc_pos"),
        (
            vec!["plan", "--reorient-freq", "900"],
            "reorient_freq_hz: 900 is outside its valid range 1..250",
        ),
        (vec!["plan", "--ts", "1"], "ts_s"),
        (vec!["plan", "--velocity", "fast"], "invalid value 'fast'"),
        (vec!["plan", "--no-such-option"], "unexpected argument"),
    ] {
        let o = pathtune(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn bad_files_exit_2_with_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let head = "x,y,z,qw,qx,qy,qz,region\n";
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        (
            "nan.csv",
            format!("{head}0,0,0,1,0,0,0,tech\n1,0,nan,1,0,0,0,tech\n").into_bytes(),
            "nan.csv:3: column z",
        ),
        (
            "word.csv",
            format!("{head}0,0,0,1,0,0,0,tech\n# c\n1,0,0,one,0,0,0,tech\n").into_bytes(),
            "word.csv:4: column qw: `one` is not a number",
        ),
        (
            "region.csv",
            format!("{head}0,0,0,1,0,0,0,paint\n").into_bytes(),
            "region.csv:2: column region",
        ),
        (
            "short.csv",
            format!("{head}0,0,0,1,0,0\n").into_bytes(),
            "short.csv:2: missing columns",
        ),
        (
            "few.csv",
            format!("{head}0,0,0,1,0,0,0,tech\n").into_bytes(),
            "few.csv: too few via-points: 1",
        ),
        (
            "zero.csv",
            "x,y,z,qw,qx,qy,qz\n0,0,0,1,0,0,0\n1,0,0,0,0,0,0\n2,0,0,1,0,0,0\n"
                .to_string()
                .into_bytes(),
            "zero.csv:3: columns qw,qx,qy,qz",
        ),
        (
            "binary.csv",
            vec![0x89, b'P', b'N', b'G', 0, 0xff, 0xfe],
            "not a text file",
        ),
    ];
    for (name, text, needle) in cases {
        let path = write(dir.path(), name, &text);
        let o = pathtune(&["plan", "--points", &path]);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{name}: {}", stderr(&o));
    }
    let o = pathtune(&["plan", "--points", "/no/such/file.csv"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("/no/such/file.csv: cannot read"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn json_and_csv_outputs_are_whole() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("m.json");
    let csv = dir.path().join("t.csv");
    std::fs::write(&csv, "old contents").unwrap();
    let o = pathtune(&[
        "plan",
        "--json",
        json.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
        "--force",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let m: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let samples = m["samples"].as_u64().unwrap() as usize;
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("t_s,x_mm,y_mm,z_mm,qw,qx,qy,qz,speed_m_s,region")
    );
    assert_eq!(lines.count(), samples);
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        2,
        "no temporary files left"
    );
}

#[test]
fn json_to_stdout() {
    let o = pathtune(&["plan", "--json", "-", "--velocity", "2"]);
    assert_eq!(o.status.code(), Some(0));
    let m: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(m["total_time_s"].as_f64().unwrap() < 20.0);
}

#[test]
fn failures_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("m.json");
    // Planning fails: nothing written.
    let o = pathtune(&["plan", "--velocity", "9", "--json", json.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!json.exists());
    // One output cannot be written: exit 1, and the other is not written either.
    let bad = dir.path().join("missing/dir/t.csv");
    let o = pathtune(&[
        "plan",
        "--json",
        json.to_str().unwrap(),
        "--csv",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("missing/dir/t.csv"), "{}", stderr(&o));
    assert!(!json.exists());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn raw_plans_the_via_points_directly() {
    let o = pathtune(&["plan", "--raw", "--json", "-"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let m: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(m["resampled_points"].as_u64(), Some(70));
}

#[test]
fn a_plan_too_long_is_refused_not_allocated() {
    let o = pathtune(&["plan", "--freq", "1", "--ts", "0.0005", "--velocity", "1"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("more than the 3000000 a plan may have"),
        "{}",
        stderr(&o)
    );
}

#[cfg(feature = "gui")]
#[test]
fn render_without_an_adapter_fails_clearly() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("w.png");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_pathtune"))
        .args(["render", "--out", out.to_str().unwrap()])
        .env("WGPU_BACKEND", "vulkan")
        .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
        .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("no graphics adapter"), "{}", stderr(&o));
    assert!(!out.exists());
}

/// A seam round a cylinder of radius 300 mm, its normals radial and not unit, half a turn
/// re-oriented.
fn cylinder_seam_with_normals() -> String {
    let mut t = String::from("# a seam on a cylinder\nx,y,z,nx,ny,nz,region\n");
    for i in 0..60 {
        let a = (i as f64 * 2.0).to_radians();
        let (s, c) = a.sin_cos();
        let region = if (25..32).contains(&i) {
            "reorient"
        } else {
            "tech"
        };
        t += &format!(
            "{},{},{},{},{},0,{region}\n",
            300.0 * c,
            300.0 * s,
            0.2 * i as f64,
            3.0 * c,
            3.0 * s
        );
    }
    t
}

#[test]
fn a_part_given_by_surface_normals_plans_and_takes_lead_and_tilt() {
    let dir = tempfile::tempdir().unwrap();
    let part = write(
        dir.path(),
        "seam.csv",
        cylinder_seam_with_normals().as_bytes(),
    );
    let o = pathtune(&[
        "plan",
        "--points",
        &part,
        "--lead-deg",
        "10",
        "--tilt-deg",
        "-5",
        "--json",
        "-",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let length = json["path_length_mm"].as_f64().unwrap();
    assert!(
        (length - 300.0 * 118f64.to_radians()).abs() < 5.0,
        "{length}"
    );
    // A lead beyond its range, or on a part that gives quaternions, is refused.
    let o = pathtune(&["plan", "--points", &part, "--lead-deg", "95"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--lead-deg 95 is outside -80..80 deg"),
        "{}",
        stderr(&o)
    );
    let o = pathtune(&["plan", "--tilt-deg", "3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("tip a tool set from surface normals"),
        "{}",
        stderr(&o)
    );
    // A normal along the path names its line.
    let along_the_path = |(i, line): (usize, &str)| {
        if i + 1 != 13 {
            return line.to_string();
        }
        let f: Vec<&str> = line.split(',').collect();
        let x: f64 = f[0].parse().unwrap();
        format!("{},{},{},{},{},0,tech", f[0], f[1], f[2], f[1], -x)
    };
    let seam = cylinder_seam_with_normals();
    let bad: Vec<String> = seam.lines().enumerate().map(along_the_path).collect();
    let bad = bad.join("\n");
    let part = write(dir.path(), "bad.csv", bad.as_bytes());
    let o = pathtune(&["plan", "--points", &part, "--spin", "tangent"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("bad.csv:13: columns nx,ny,nz: the normal is"),
        "{}",
        stderr(&o)
    );
    // With the steady spin (the default) the tool's x comes from the point before: a
    // normal along the path (a plunge) plans.
    let o = pathtune(&["plan", "--points", &part]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn an_axis_outside_its_range_is_named_apart_from_speeds() {
    // The hood 1.7 m out in front: in reach, but axis 2 leaves its -75..60 deg.
    let o = pathtune(&["plan", "--uframe", "1700,0,200,0,0,0"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    let line = out
        .lines()
        .find(|l| l.contains("Axis 2 outside its range"))
        .unwrap_or_else(|| panic!("no range line in\n{out}"));
    assert!(
        line.contains("deg, outside -75..60 deg, t = ")
            && line.contains("via-point lines ")
            && line.contains("the part must move (--place auto)"),
        "{line}"
    );
}

#[test]
fn place_auto_says_plainly_when_no_placement_keeps_every_limit() {
    let o = pathtune(&["plan", "--speed", "600", "--place", "auto"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("No placement keeps every joint within its limits")
            && out.contains("over a speed or acceleration limit")
            && !out.contains("Placement found"),
        "{out}"
    );
    let o = pathtune(&["plan", "--place", "auto"]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("Placement found") || out.contains("No placement"),
        "{out}"
    );
}

#[test]
fn a_part_in_metres_is_warned_about_and_planned() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "m.csv",
        b"x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0\n0.9,0,0,0,1,0,0\n1.8,0.1,0,0,1,0,0\n",
    );
    let o = pathtune(&["plan", "--points", &p]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("warning: ") && err.contains("m.csv: the part spans only 1.80"),
        "{err}"
    );
}

#[cfg(feature = "gui")]
#[test]
fn render_can_leave_out_the_arrows_and_the_frames() {
    let dir = tempfile::tempdir().unwrap();
    let with = dir.path().join("with.png");
    let without = dir.path().join("without.png");
    let o = pathtune(&["render", "--out", with.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // An existing picture is replaced with --force only, as plan's and sweep's outputs.
    let before = std::fs::read(&with).unwrap();
    let o = pathtune(&[
        "render",
        "--out",
        with.to_str().unwrap(),
        "--acc-pos",
        "0.2",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(std::fs::read(&with).unwrap(), before);
    let o = pathtune(&["render", "--out", with.to_str().unwrap(), "--force"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = pathtune(&[
        "render",
        "--out",
        without.to_str().unwrap(),
        "--no-arrows",
        "--no-frames",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_ne!(
        std::fs::read(&with).unwrap(),
        std::fs::read(&without).unwrap()
    );
}

#[test]
fn the_command_line_wins_over_the_speed_column_and_raw_refuses_what_it_cannot_hold() {
    let dir = tempfile::tempdir().unwrap();
    let mut text = String::from("x,y,z,qw,qx,qy,qz,speed_mm_s\n");
    for i in 0..=40 {
        let speed = if i == 0 { "100" } else { "" };
        text += &format!("{},0,0,0,1,0,0,{speed}\n", i * 10);
    }
    let part = write(dir.path(), "s.csv", text.as_bytes());
    let json = dir.path().join("m.json");
    let o = pathtune(&[
        "plan",
        "--points",
        &part,
        "--speed",
        "300",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("--speed 300 replaces the part's speed_mm_s column"),
        "{}",
        stderr(&o)
    );
    let m: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let cruise = m["cruise_velocity_m_s"].as_f64().unwrap();
    assert!((cruise - 0.3).abs() < 0.003, "{cruise}");
    // Without --speed the column runs.
    let o = pathtune(&[
        "plan",
        "--points",
        &part,
        "--json",
        json.to_str().unwrap(),
        "--force",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let m: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert!((m["cruise_velocity_m_s"].as_f64().unwrap() - 0.1).abs() < 0.001);
    // The raw core has no process speed nor tool limits: asking for them is refused.
    for flag in [
        ["--speed", "100"],
        ["--max-tool-accel", "1"],
        ["--end-ramp-accel", "1"],
    ] {
        let o = pathtune(&["plan", "--raw", flag[0], flag[1]]);
        assert_eq!(o.status.code(), Some(2), "{flag:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("cannot be used with"), "{}", stderr(&o));
    }
    // A zone frequency for a part without zones says so.
    let o = pathtune(&["plan", "--points", &part, "--reorient-freq", "100"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("has no re-orientation zone"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn every_process_speed_never_reached_is_warned_about_with_what_to_change() {
    let dir = tempfile::tempdir().unwrap();
    // 300 mm at 100 mm/s, then 3000 mm/s for the last 30 mm: never reached there.
    let mut text = String::from("x,y,z,qw,qx,qy,qz,speed_mm_s\n");
    for i in 0..=33 {
        let speed = match i {
            0 => "100",
            30 => "3000",
            _ => "",
        };
        text += &format!("{},0,0,0,1,0,0,{speed}\n", i * 10);
    }
    let part = write(dir.path(), "s.csv", text.as_bytes());
    let o = pathtune(&["plan", "--points", &part]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("never reaches the process speed 3.0000 m/s asked from t ="),
        "{err}"
    );
    assert!(err.contains("lower the part's speed_mm_s there"), "{err}");
    assert!(!err.contains("0.1000 m/s asked"), "{err}");
}
