//! The command line against hostile input: outputs that are not regular files, outputs
//! that name inputs or each other, `-` for standard output, a closed standard output,
//! endless inputs, unknown robot keys, names PDL2 cannot quote, a byte-order mark.

mod common;

use std::process::{Command, Output, Stdio};

use common::pathtune;

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn outputs_may_not_name_inputs_or_each_other() {
    let dir = tempfile::tempdir().unwrap();
    let d = |n: &str| dir.path().join(n).display().to_string();
    let o = pathtune(&["plan", "--moni", &d("s.out"), "--csv", &d("s.out")]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    let e = err(&o);
    assert!(
        e.contains("name the same file") && e.contains("--moni") && e.contains("--csv"),
        "{e}"
    );
    assert!(!dir.path().join("s.out").exists());
    let robot = d("r.toml");
    std::fs::write(&robot, pathtune::io::robot_file::NJ130_TOML).unwrap();
    let o = pathtune(&["plan", "--robot", &robot, "--json", &robot]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        err(&o).contains("--json would overwrite the input --robot"),
        "{}",
        err(&o)
    );
    assert_eq!(
        std::fs::read_to_string(&robot).unwrap(),
        pathtune::io::robot_file::NJ130_TOML
    );
}

#[cfg(unix)]
#[test]
fn devices_stay_devices_links_are_followed_and_folders_refused() {
    let dir = tempfile::tempdir().unwrap();
    let o = pathtune(&["plan", "--json", "/dev/null", "--csv", "/dev/null"]);
    assert_eq!(o.status.code(), Some(2), "two outputs on one file");
    let o = pathtune(&["plan", "--json", "/dev/null"]);
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    assert!(!std::fs::metadata("/dev/null").unwrap().is_file());
    let real = dir.path().join("real.json");
    std::fs::write(&real, "old").unwrap();
    let link = dir.path().join("link.json");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let o = pathtune(&["plan", "--json", link.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(
        std::fs::read_to_string(&real)
            .unwrap()
            .contains("total_time_s")
    );
    let o = pathtune(&["plan", "--csv", dir.path().to_str().unwrap(), "--force"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).contains("is a folder"), "{}", err(&o));
}

#[test]
fn a_dash_is_standard_output_for_every_text_output() {
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_pathtune"))
        .args(["plan", "--csv", "-"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.starts_with("t_s,x_mm,y_mm,z_mm"),
        "{}",
        &out[..out.len().min(200)]
    );
    assert!(!dir.path().join("-").exists(), "no file named -");
    let o = pathtune(&["plan", "--joints", "-", "--json", "-"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).contains("standard output"), "{}", err(&o));
    let o = pathtune(&["plan", "--moni", "-"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn a_closed_standard_output_ends_quietly() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_pathtune"))
        .args(["plan", "--csv", "-"])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    assert!(err(&o).is_empty(), "{}", err(&o));
}

/// `pathtune args` with `line` written to its standard input over and over until it stops
/// reading: an endless text stream.
#[cfg(unix)]
fn fed_endlessly(args: &[&str], line: &'static [u8]) -> Output {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_pathtune"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let feeder = std::thread::spawn(move || {
        let block = line.repeat(4096);
        while stdin.write_all(&block).is_ok() {}
    });
    let o = child.wait_with_output().unwrap();
    feeder.join().unwrap();
    o
}

#[cfg(unix)]
#[test]
fn endless_inputs_are_read_up_to_a_cap() {
    let o = pathtune(&["plan", "--points", "/dev/zero"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        err(&o).contains("/dev/zero: line 1: a NUL byte (byte 0): binary data, not a text file"),
        "{}",
        err(&o)
    );
    let o = pathtune(&["plan", "--robot", "/dev/zero"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).contains("a NUL byte"), "{}", err(&o));
    let o = pathtune(&["moni-info", "/dev/zero"]);
    assert_eq!(o.status.code(), Some(2));
    // Endless text: read up to the cap, and refused there.
    let row = b"1.0,2.0,3.0,1.0,0.0,0.0,0.0,T\n";
    let o = fed_endlessly(&["plan", "--points", "/dev/stdin"], row);
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).contains("larger than the 64 MiB"), "{}", err(&o));
    let o = fed_endlessly(&["plan", "--robot", "/dev/stdin"], b"# a comment\n");
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).contains("larger than the 1 MiB"), "{}", err(&o));
}

#[test]
fn unknown_robot_keys_pdl_quotes_and_a_byte_order_mark() {
    let dir = tempfile::tempdir().unwrap();
    let robot = dir.path().join("typo.toml");
    let text = pathtune::io::robot_file::NJ130_TOML.replacen(
        "[tool]",
        "[tool]\nxyz_nm = [0.0, 0.0, 0.0]",
        1,
    );
    std::fs::write(&robot, text).unwrap();
    let o = pathtune(&["plan", "--robot", robot.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(
        err(&o).contains("xyz_nm") && err(&o).contains("line 103"),
        "{}",
        err(&o)
    );
    let moni = dir.path().join("a'b.log");
    let pdl = dir.path().join("a.pdl");
    let o = pathtune(&[
        "plan",
        "--moni",
        moni.to_str().unwrap(),
        "--pdl",
        pdl.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        err(&o).contains("PDL2 string cannot hold quotes"),
        "{}",
        err(&o)
    );
    assert!(!moni.exists() && !pdl.exists());
    let csv = dir.path().join("bom.csv");
    let mut bytes = "\u{feff}x,y,z,qw,qx,qy,qz\n".as_bytes().to_vec();
    for i in 0..5 {
        bytes.extend(format!("{},0,0,1,0,0,0\n", 10 * i).as_bytes());
    }
    std::fs::write(&csv, bytes).unwrap();
    let o = pathtune(&["plan", "--points", csv.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
}

#[test]
fn ranges_zone_counts_and_negative_numbers_are_checked() {
    for (args, says) in [
        (
            vec!["--velocity", "-1"],
            "velocity: -1 is outside its valid range",
        ),
        (
            vec!["--reorient-freq", "10,20"],
            "2 values, but hood (embedded) has 1 re-orientation zone",
        ),
        (
            vec!["--uframe", "1e308,0,0,0,0,0"],
            "1e308 is outside its valid range -100000..100000 mm",
        ),
        (
            vec!["--tool", "0,0,0,1e20,0,0"],
            "is outside its valid range -360..360 deg",
        ),
        (
            vec!["--safe-pose", "999,0,0,0,0,0"],
            "j1 = 999 deg is outside axis 1's range -180..180 deg",
        ),
        (
            vec!["--safe-pose", "9999,0,0,0,0,0"],
            "j1: 9999 deg is outside its valid range -3600..3600 deg",
        ),
        (
            vec!["--safe-pose", "0,80,-90,0,90,0"],
            "j2 = 80 deg is outside axis 2's range",
        ),
    ] {
        let mut all = vec!["plan"];
        all.extend(&args);
        let o = pathtune(&all);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", err(&o));
        assert!(err(&o).contains(says), "{args:?}: {}", err(&o));
        assert!(err(&o).len() < 400, "{args:?}: a short message");
    }
    // One value for every zone is fine.
    assert_eq!(
        pathtune(&["plan", "--reorient-freq", "20"]).status.code(),
        Some(0)
    );
}

#[test]
fn messages_name_the_absurd_line_and_stay_short() {
    let dir = tempfile::tempdir().unwrap();
    let part = |name: &str, row: &str| {
        let p = dir.path().join(name);
        std::fs::write(
            &p,
            format!("x,y,z,qw,qx,qy,qz\n0,0,0,1,0,0,0\n{row}\n2,0,0,1,0,0,0\n"),
        )
        .unwrap();
        p.display().to_string()
    };
    for (file, says) in [
        (
            part("far.csv", "1e30,0,0,1,0,0,0"),
            "far.csv:3: x = 1e30 mm is beyond any robot cell",
        ),
        (
            part("km.csv", "30000000,0,0,1,0,0,0"),
            "km.csv:3: x = 3e7 mm",
        ),
        (
            part("tiny.csv", "1,0,0,1e-320,0,0,0"),
            "tiny.csv:3: the quaternion's norm 1e-320",
        ),
        (
            part("long.csv", &format!("{}a,0,0,1,0,0,0", "9".repeat(100_000))),
            "long.csv:3: column x",
        ),
    ] {
        let o = pathtune(&["plan", "--points", &file]);
        assert_eq!(o.status.code(), Some(2), "{file}: {}", err(&o));
        assert!(err(&o).contains(says), "{file}: {}", err(&o));
        assert!(
            err(&o).len() < 300,
            "{file}: {} bytes on stderr",
            err(&o).len()
        );
    }
}

#[test]
fn moni_info_refuses_a_log_that_cannot_be_replayed() {
    use pathtune::export::{self, ExportOptions, Stamp};
    use pathtune::io::moni;
    let plan = common::hood_plan(&pathtune::planner::Params::default());
    let stamp = Stamp {
        date: [14, 12, 26],
        time: [4, 19, 35, 25],
    };
    let good = export::moni_log(&plan, &ExportOptions::default(), stamp);
    assert!(moni::decode(&moni::encode(&good)).is_ok());
    let mut cases: Vec<(moni::MoniLog, &str)> = Vec::new();
    let mut l = good.clone();
    l.period_ms = 0;
    cases.push((l, "period 0 ms"));
    let mut l = good.clone();
    l.period_ms = -1;
    cases.push((l, "period -1 ms"));
    let mut l = good.clone();
    l.date = [255, 255, 255, 0];
    cases.push((l, "is not a date"));
    let mut l = good.clone();
    l.records[10].speed_m_s = f32::INFINITY;
    cases.push((l, "record 11"));
    let mut l = good.clone();
    l.records[3].xyz_mm[1] = f32::NAN;
    cases.push((l, "record 4"));
    let mut l = good.clone();
    l.max_speed_m_s = f32::NAN;
    cases.push((l, "header speeds"));
    for (log, says) in cases {
        let e = moni::decode(&moni::encode(&log)).unwrap_err().to_string();
        assert!(e.contains(says), "{says}: {e}");
    }
    // Sizes read unsigned: a header size of 0xE801 is 59393 bytes, not -6143.
    let mut bytes = moni::encode(&good);
    bytes[moni::PREAMBLE_LEN..moni::PREAMBLE_LEN + 2].copy_from_slice(&0xE801u16.to_le_bytes());
    let e = moni::decode(&bytes).unwrap_err().to_string();
    assert!(e.contains("59393 bytes"), "{e}");
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.log");
    std::fs::write(&p, &bytes).unwrap();
    let o = pathtune(&["moni-info", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).contains("59393"), "{}", err(&o));
    // Refused by its header: a record count of 2^31 - 1 is 80 GiB, and nothing of a body
    // that size is read.
    let good_bytes = moni::encode(&good);
    assert_eq!(
        moni::declared_len(&good_bytes),
        Some(good_bytes.len() as u64)
    );
    let count_at = (0..good_bytes.len() - 4)
        .find(|&i| {
            let mut b = good_bytes.clone();
            b[i..i + 4].copy_from_slice(&i32::MAX.to_le_bytes());
            let head = (moni::PREAMBLE_LEN + moni::HEADER_LEN) as u64;
            moni::declared_len(&b) == Some(head + i32::MAX as u64 * moni::RECORD_LEN as u64)
        })
        .unwrap();
    let mut huge = good_bytes[..moni::PREAMBLE_LEN + moni::HEADER_LEN].to_vec();
    huge[count_at..count_at + 4].copy_from_slice(&i32::MAX.to_le_bytes());
    std::fs::write(&p, &huge).unwrap();
    let o = pathtune(&["moni-info", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).contains("its header declares"), "{}", err(&o));
}

#[cfg(feature = "gui")]
#[test]
fn render_keeps_stderr_clean_when_nothing_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("w.png");
    let o = Command::new(env!("CARGO_BIN_EXE_pathtune"))
        .args(["render", "--out", out.to_str().unwrap()])
        .env_remove("XDG_RUNTIME_DIR")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    assert!(err(&o).is_empty(), "{}", err(&o));
    assert!(out.exists());
}

#[cfg(target_os = "linux")]
#[test]
fn a_full_standard_output_is_exit_1_with_a_message() {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_pathtune"))
        .arg("plan")
        .stdout(full)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", err(&o));
    assert!(
        err(&o).contains("cannot write to standard output"),
        "{}",
        err(&o)
    );
}

/// Parts whose cost follows from their spacing and length alone are refused before any
/// stage runs, naming the segment (before: 70 s and 24 GB for the first of them).
#[test]
fn absurd_parts_are_refused_before_any_work_naming_their_segment() {
    let dir = tempfile::tempdir().unwrap();
    let part = |name: &str, rows: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, format!("x,y,z,qw,qx,qy,qz\n{rows}")).unwrap();
        p.display().to_string()
    };
    let crowded = part(
        "crowded.csv",
        "0,0,0,1,0,0,0\n0.001,0,0,1,0,0,0\n99999,0,0,1,0,0,0\n-99999,5,0,1,0,0,0\n",
    );
    let o = pathtune(&["plan", "--points", &crowded]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(
        err(&o).contains("crowded.csv: lines 2-3: a segment of 0.001 mm in a path of 300.0 m"),
        "{}",
        err(&o)
    );
    let zigzag: String = (0..300)
        .map(|i| format!("{},{i},0,1,0,0,0\n", if i % 2 == 0 { -1e5 } else { 1e5 }))
        .collect();
    let long = part("long.csv", &zigzag);
    let o = pathtune(&["plan", "--points", &long]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(err(&o).contains("the path is 59.8 km long"), "{}", err(&o));
    // Raw, the via-points are the knots: 300 of them cost what 300 cost, however long.
    let o = pathtune(&["plan", "--points", &long, "--raw"]);
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
}

#[test]
fn a_dangling_link_cannot_make_one_output_overwrite_another() {
    let dir = tempfile::tempdir().unwrap();
    let q = dir.path();
    std::os::unix::fs::symlink("s.csv", q.join("lnk.csv")).unwrap();
    let o = pathtune(&[
        "plan",
        "--csv",
        q.join("s.csv").to_str().unwrap(),
        "--joints",
        q.join("lnk.csv").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(
        err(&o).contains("--csv and --joints name the same file"),
        "{}",
        err(&o)
    );
    assert!(!q.join("s.csv").exists());
}

#[test]
fn standard_output_by_its_device_name_is_written_in_place_on_a_pipe() {
    for name in ["/dev/stdout", "/dev/fd/1"] {
        let out = Command::new(env!("CARGO_BIN_EXE_pathtune"))
            .args(["plan", "--json", name])
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0), "{name}: {}", err(&out));
        // The JSON, then the table (the JSON went to a file, as far as pathtune knows).
        let m: serde_json::Value = serde_json::Deserializer::from_slice(&out.stdout)
            .into_iter()
            .next()
            .expect("a JSON object")
            .unwrap_or_else(|e| panic!("{name}: {e}: {}", String::from_utf8_lossy(&out.stdout)));
        assert!(m["total_time_s"].as_f64().unwrap() > 28.0);
    }
}

#[test]
fn one_output_failing_commits_none() {
    let dir = tempfile::tempdir().unwrap();
    let ok = dir.path().join("ok.csv");
    let o = pathtune(&["plan", "--csv", ok.to_str().unwrap(), "--json", "/dev/full"]);
    assert_eq!(o.status.code(), Some(1), "{}", err(&o));
    assert!(err(&o).contains("/dev/full"), "{}", err(&o));
    assert!(
        !ok.exists(),
        "the trajectory was committed without its JSON"
    );
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "no temporary file"
    );
}

#[cfg(feature = "gui")]
#[test]
fn render_and_the_window_check_the_plan_options_as_plan_does() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("r.png");
    let o = pathtune(&[
        "render",
        "--out",
        png.to_str().unwrap(),
        "--reorient-freq",
        "1,2,3,4,5",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(err(&o).contains("--reorient-freq: 5 values"), "{}", err(&o));
    assert!(!png.exists());
    // A folder as the picture: refused before the render's work.
    let t = std::time::Instant::now();
    let o = pathtune(&["render", "--out", &format!("{}/", dir.path().display())]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(err(&o).contains("is a folder"), "{}", err(&o));
    assert!(t.elapsed().as_secs_f64() < 5.0);
}

#[test]
fn robot_numbers_and_arrays_are_checked_with_their_field() {
    let base = pathtune::io::robot_file::NJ130_TOML;
    for (from, to, needle) in [
        (
            "offsets_deg = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
            "offsets_deg = [nan, 0.0, 0.0, 0.0, 0.0, 0.0]",
            "kinematics.offsets_deg[1]: NaN is outside -360..360 deg",
        ),
        (
            "c2 = 1160.0",
            "c2 = 1e300",
            "kinematics.c2: 1.000e300 mm is outside",
        ),
        (
            "home_deg = [0.0, 20.0, -110.0, 0.0, 90.0, 0.0]",
            "home_deg = [0,20,-110,0,90,0,\"junk\"]",
            "home_deg: 7 values given, it takes 6",
        ),
        (
            "signs = [-1, 1, -1, -1, 1, -1]",
            "signs = [-1, 1, -1, -1, 1, -1, 1]",
            "kinematics.signs: 7 values given, it takes 6",
        ),
        (
            "xyz_mm = [0.0, 0.0, 250.0]",
            "xyz_mm = [0.0, 0.0, 250.0, 4.0]",
            "tool.xyz_mm: 4 values given, it takes 3",
        ),
        (
            "max_speed_deg_s = 230.0",
            "max_speed_deg_s = 5e-324",
            "max_speed_deg_s: 4.941e-324 is outside its valid range 0.001..",
        ),
    ] {
        assert!(base.contains(from), "{from}");
        let bad = base.replacen(from, to, 1);
        let e = pathtune::io::robot_file::parse("r.toml", &bad)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("r.toml: ") && e.contains(needle), "{e}");
    }
}

#[test]
fn the_joint_csv_marks_what_is_out_of_reach_instead_of_inventing_a_pose() {
    let dir = tempfile::tempdir().unwrap();
    let joints = dir.path().join("j.csv");
    // The hood 3.4 m out in front: partly out of reach.
    let o = pathtune(&[
        "plan",
        "--uframe",
        "2200,0,-300,0,0,0",
        "--joints",
        joints.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    let text = std::fs::read_to_string(&joints).unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let out: Vec<&Vec<&str>> = rows.iter().filter(|r| r[7] == "0").collect();
    assert!(!out.is_empty(), "some samples out of reach");
    assert!(out.iter().all(|r| r[1..7].iter().all(|c| c.is_empty())));
    assert!(
        rows.iter()
            .filter(|r| r[7] == "1")
            .all(|r| r[1..7].iter().all(|c| c.parse::<f64>().is_ok()))
    );
}

/// A moni log of `args`' plan, written by pathtune into `dir` as `name`.
fn log_of(dir: &std::path::Path, name: &str, args: &[&str]) -> std::path::PathBuf {
    let path = dir.join(name);
    let mut all = vec!["plan", "--moni", path.to_str().unwrap()];
    all.extend_from_slice(args);
    let o = pathtune(&all);
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    path
}

#[test]
fn a_recorded_log_is_held_to_its_own_time_and_to_this_plan() {
    let dir = tempfile::tempdir().unwrap();
    let good = log_of(dir.path(), "good.log", &[]);
    let bytes = std::fs::read(&good).unwrap();
    // The preamble's decimation (bytes 5-6) at 32767: a record every 65 s.
    let mut slow = bytes.clone();
    slow[5..7].copy_from_slice(&32767_i16.to_le_bytes());
    let slow_path = dir.path().join("slow.log");
    std::fs::write(&slow_path, &slow).unwrap();
    let t = std::time::Instant::now();
    let o = pathtune(&["plan", "--recorded", slow_path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(err(&o).contains("a record every 65.534 s"), "{}", err(&o));
    assert!(t.elapsed().as_secs_f64() < 10.0, "refused at once");
    // moni-info counts the decimation in the duration, and escapes the header's name.
    let o = pathtune(&["moni-info", slow_path.to_str().unwrap()]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("one every 65534 ms (period 2 ms x decimation 32767)"),
        "{out}"
    );
    let at = bytes
        .windows(9)
        .position(|w| w == b"NJ1_06016")
        .expect("the robot's name in the header");
    let mut forged = bytes.clone();
    forged[at..at + 9].copy_from_slice(b"\x1b[2J\r\nOK!");
    let forged_path = dir.path().join("forged.log");
    std::fs::write(&forged_path, &forged).unwrap();
    let o = pathtune(&["moni-info", forged_path.to_str().unwrap()]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("robot: \\x1b[2J\\x0d\\x0aOK!") && !out.contains('\x1b'),
        "{out}"
    );
    // The log of another part, compared with the hood: refused, saying how far off it is.
    let raster = dir.path().join("raster.csv");
    std::fs::write(
        &raster,
        common::programs::program(0, 3, 136.6, 28.0).to_csv(),
    )
    .unwrap();
    let other = log_of(
        dir.path(),
        "other.log",
        &["--points", raster.to_str().unwrap(), "--speed", "136.6"],
    );
    let o = pathtune(&["plan", "--recorded", other.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(
        err(&o).contains("the log does not follow this plan")
            && err(&o).contains("mm from it")
            && err(&o).contains("is it the log of this part?"),
        "{}",
        err(&o)
    );
    // The hood's own log is compared.
    let o = pathtune(&["plan", "--recorded", good.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
}

#[test]
fn small_things_stay_small() {
    // A 120 KB program name is not echoed whole.
    let long = "x".repeat(120_000);
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("m.log");
    let pdl = dir.path().join("m.pdl");
    let o = pathtune(&[
        "plan",
        "--moni",
        log.to_str().unwrap(),
        "--pdl",
        pdl.to_str().unwrap(),
        "--program",
        &format!("1{long}"),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).len() < 400, "{} bytes of message", err(&o).len());
    // A number far out of range is printed short.
    let o = pathtune(&["plan", "--velocity", "1e308"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        err(&o).contains("1.000e308") && err(&o).len() < 200,
        "{}",
        err(&o)
    );
    // The safe pose's axes against their own ranges: axis 6 of the NJ130 turns +-2700.
    let o = pathtune(&["plan", "--safe-pose", "0,0,-90,0,90,400"]);
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    let o = pathtune(&["plan", "--safe-pose", "0,0,-90,0,90,2800"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        err(&o).contains("j6 = 2800 deg is outside axis 6's range"),
        "{}",
        err(&o)
    );
    // A killed run's temporary file in the output's folder is removed by the next run.
    let stale = dir.path().join(".pathtune-killed.tmp");
    std::fs::write(&stale, vec![0u8; 1000]).unwrap();
    let old = std::time::SystemTime::now() - std::time::Duration::from_secs(3600);
    std::fs::File::options()
        .write(true)
        .open(&stale)
        .unwrap()
        .set_modified(old)
        .unwrap();
    let fresh = dir.path().join(".pathtune-other-run.tmp");
    std::fs::write(&fresh, b"a run writing now").unwrap();
    let csv = dir.path().join("t.csv");
    let o = pathtune(&["plan", "--csv", csv.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    assert!(!stale.exists(), "the stale temporary file is gone");
    assert!(fresh.exists(), "a fresh one may be another run's");
}

#[test]
fn huge_and_tiny_normals_are_normals_in_a_file_too() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("n.csv");
    std::fs::write(
        &p,
        "x,y,z,nx,ny,nz\n0,0,0,0,0,1e155\n10,0,0,0,0,1e-170\n20,0,0,0,0,1\n",
    )
    .unwrap();
    let o = pathtune(&["plan", "--points", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
}

/// A robot file's meshes are inputs: no output may replace them, with --force or without,
/// from plan, render and sweep alike.
#[test]
fn an_output_may_not_replace_a_robot_file_s_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let tris = vec![[[0.0, 0.0, 0.0], [100.0, 0.0, 0.0], [0.0, 100.0, 0.0]]];
    let mesh = dir.path().join("base.stl");
    let bytes = common::mesh::binary_stl("base", &tris);
    std::fs::write(&mesh, &bytes).unwrap();
    let robot = dir.path().join("r.toml");
    std::fs::write(
        &robot,
        format!(
            "{}\n[meshes]\nbase = \"base.stl\"\n",
            pathtune::io::robot_file::NJ130_TOML
        ),
    )
    .unwrap();
    let (m, r) = (mesh.to_str().unwrap(), robot.to_str().unwrap());
    for args in [
        vec!["plan", "--robot", r, "--csv", m, "--force"],
        vec!["plan", "--robot", r, "--json", m],
        vec!["render", "--robot", r, "--out", m],
        vec!["sweep", "--robot", r, "--json", m, "--force", "--quiet"],
    ] {
        let o = common::pathtune(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("would overwrite the input --robot's [meshes] base"),
            "{args:?}: {err}"
        );
        assert_eq!(
            std::fs::read(&mesh).unwrap(),
            bytes,
            "{args:?} replaced the mesh"
        );
    }
}

/// A binary STL of `n` triangles, every record zero (sparse on disk): its header alone
/// tells its count.
fn sparse_stl(path: &std::path::Path, n: u64) {
    let f = std::fs::File::create(path).unwrap();
    f.set_len(84 + 50 * n).unwrap();
    use std::io::{Seek, SeekFrom, Write};
    let mut f = f;
    f.seek(SeekFrom::Start(80)).unwrap();
    f.write_all(&(n as u32).to_le_bytes()).unwrap();
}

/// The caps on meshes hold: a robot's meshes at most 1 000 000 triangles in all (a base of
/// 1 000 001 is refused, and so are two links that pass it together), a part's surface at
/// most 3 000 000, each binary STL refused by its header before it is read.
#[test]
fn the_meshes_caps_hold_for_a_robot_and_a_part() {
    let dir = tempfile::tempdir().unwrap();
    sparse_stl(&dir.path().join("big.stl"), 1_000_001);
    sparse_stl(&dir.path().join("half.stl"), 600_000);
    for (meshes, key) in [
        ("base = \"big.stl\"", "meshes.base"),
        ("link1 = \"half.stl\"\nlink2 = \"half.stl\"", "meshes.link2"),
    ] {
        let robot = dir.path().join("r.toml");
        std::fs::write(
            &robot,
            format!(
                "{}\n[meshes]\n{meshes}\n",
                pathtune::io::robot_file::NJ130_TOML
            ),
        )
        .unwrap();
        let o = common::pathtune(&["plan", "--robot", robot.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{meshes}: {err}");
        assert!(
            err.contains(key) && err.contains("more than the 1000000"),
            "{err}"
        );
    }
    let part = dir.path().join("part.stl");
    sparse_stl(&part, 3_000_001);
    let e = pathtune::io::mesh::load(&part).unwrap_err().to_string();
    assert!(
        e.contains("gives 3000001 triangles, more than the 3000000"),
        "{e}"
    );
    assert_eq!(pathtune::io::mesh::binary_stl_count(&part), Some(3_000_001));
}

/// Ctrl-C ends `plan` at once with 130, even where SIGINT came ignored (a background job
/// of a non-interactive shell, where it once ran on for 34 s), and leaves no output, half
/// made or whole.
#[test]
fn ctrl_c_ends_a_long_plan_at_once_leaving_nothing() {
    use std::os::unix::process::CommandExt;
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("t.csv");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_pathtune"));
    // Some 10 s uninterrupted (the debug build, two cores).
    cmd.args([
        "plan",
        "--speed",
        "1",
        "--auto-reorient",
        "--csv",
        csv.to_str().unwrap(),
    ])
    .stdout(Stdio::piped())
    .stderr(Stdio::piped());
    // SAFETY: signal(2) is async-signal-safe, called between fork and exec.
    unsafe {
        cmd.pre_exec(|| {
            libc::signal(libc::SIGINT, libc::SIG_IGN);
            Ok(())
        });
    }
    let child = cmd.spawn().unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let sent = std::time::Instant::now();
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    let took = sent.elapsed().as_secs_f64();
    assert_eq!(out.status.code(), Some(130), "{}", err(&out));
    assert!(err(&out).contains("interrupted"), "{}", err(&out));
    assert!(took < 5.0, "ended {took:.1} s after Ctrl-C");
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert!(left.is_empty(), "{left:?}");
}

/// A named pipe that nobody writes to, as the part's mesh or the via-points, is refused
/// after a bounded wait instead of blocking forever; one with a writer is read.
#[test]
fn a_named_pipe_without_a_writer_is_refused_not_waited_on_forever() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("p.csv");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let f = fifo.to_str().unwrap();
    let started = std::time::Instant::now();
    let out = pathtune(&["plan", "--points", f, "--no-robot"]);
    assert_eq!(out.status.code(), Some(2), "{}", err(&out));
    assert!(
        err(&out).contains("a named pipe that nothing wrote to in 10 s"),
        "{}",
        err(&out)
    );
    assert!(started.elapsed().as_secs() < 60);
    let mesh = dir.path().join("m.stl");
    assert!(
        Command::new("mkfifo")
            .arg(&mesh)
            .status()
            .unwrap()
            .success()
    );
    let png = dir.path().join("r.png");
    let out = pathtune(&[
        "render",
        "--part",
        mesh.to_str().unwrap(),
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", err(&out));
    assert!(
        err(&out).contains("a named pipe that nothing wrote to"),
        "{}",
        err(&out)
    );
    // With a writer, the pipe is read as a file.
    let hood = format!("{}/assets/hood.csv", env!("CARGO_MANIFEST_DIR"));
    let mut writer = Command::new("sh")
        .arg("-c")
        .arg(format!("sleep 1; cat {hood} > {f}"))
        .spawn()
        .unwrap();
    let out = pathtune(&["plan", "--points", f, "--no-robot"]);
    assert!(out.status.success(), "{}", err(&out));
    let _ = writer.wait();
}
