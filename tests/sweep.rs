//! The trade-off sweep (`pathtune sweep`, `pathtune::sweep`): the Pareto set is exactly
//! the non-dominated subset; each row is the single plan of its parameters; the command
//! writes every row and prints the front; a stop ends it with the rows done.

mod common;

use std::sync::atomic::AtomicBool;

use pathtune::planner::{Params, plan};
use pathtune::robot::joint_path;
use pathtune::sweep::{self, Axis, Knob, pareto};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// Whether `a` dominates `b`: at most it everywhere, below it somewhere.
fn dominates(a: &[f64; 3], b: &[f64; 3]) -> bool {
    a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y)
}

#[test]
fn the_pareto_set_is_exactly_the_non_dominated_subset() {
    let (seed, cases) = common::seed_and_cases(300);
    let mut rng = StdRng::seed_from_u64(seed);
    for case in 0..cases {
        let n = rng.random_range(0..60);
        // Few levels, so that ties and equal sets are common.
        let levels = rng.random_range(1..8) as f64;
        let figures: Vec<[f64; 3]> = (0..n)
            .map(|_| std::array::from_fn(|_| (rng.random_range(0.0..levels)).floor()))
            .collect();
        let on = pareto(&figures);
        for (i, f) in figures.iter().enumerate() {
            let dominated = figures.iter().any(|g| dominates(g, f));
            assert_eq!(on[i], !dominated, "case {case}: {f:?} in {figures:?}");
        }
    }
}

#[test]
fn every_row_is_the_single_plan_of_its_parameters() {
    let hood = pathtune::io::hood::hood().unwrap();
    let robot = pathtune::io::robot_file::nj130().unwrap();
    let axes = [
        Axis {
            knob: Knob::AccPos,
            values: sweep::parse_range("0.4..1:3").unwrap(),
        },
        Axis {
            knob: Knob::FreqZone,
            values: vec![20.0, 100.0],
        },
    ];
    let grid = sweep::grid(&Params::default(), &axes).unwrap();
    assert_eq!(grid.len(), 6);
    let done = std::sync::atomic::AtomicUsize::new(0);
    let rows = sweep::run(
        &hood.via,
        &grid,
        Some(&robot),
        &sweep::Measures::default(),
        &AtomicBool::new(false),
        &|_| {
            done.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        },
    );
    assert_eq!(done.into_inner(), 6);
    assert_eq!(rows.len(), 6);
    for (r, p) in rows.iter().zip(&grid) {
        assert_eq!(&r.params, p);
        let single = plan(&hood.via, p).unwrap();
        let j = joint_path::solve(&single, &robot).metrics;
        assert_eq!(r.total_time_s, single.metrics().total_time_s);
        assert_eq!(r.max_path_error_mm, single.metrics().max_path_error_mm);
        assert_eq!(r.max_joint_speed_ratio, j.max_joint_speed_ratio);
        assert_eq!(r.joint_limit_violations, j.joint_limit_violations);
    }
    // The zone at 20 Hz is slower and keeps the wrist; at 100 Hz it is faster and over:
    // both ends of the trade-off are on the front.
    assert!(
        rows.iter()
            .any(|r| r.pareto && r.params.zone_freq_hz(0) == 20.0)
    );
    assert!(
        rows.iter()
            .any(|r| r.pareto && r.params.zone_freq_hz(0) == 100.0)
    );
}

#[test]
fn a_stopped_sweep_returns_the_rows_done() {
    let hood = pathtune::io::hood::hood().unwrap();
    let grid = sweep::grid(
        &Params::default(),
        &[Axis {
            knob: Knob::AccOr,
            values: vec![0.5, 1.0],
        }],
    )
    .unwrap();
    let rows = sweep::run(
        &hood.via,
        &grid,
        None,
        &sweep::Measures::default(),
        &AtomicBool::new(true),
        &|_| {},
    );
    assert!(rows.is_empty());
}

#[test]
fn the_command_writes_every_row_and_prints_the_front() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, json) = (dir.path().join("s.csv"), dir.path().join("s.json"));
    let out = common::pathtune(&[
        "sweep",
        "--acc-pos",
        "0.4..1:3",
        "--zone-freq",
        "20..100:2",
        "--csv",
        csv.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
        "--quiet",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("6 plans in"), "{stdout}");
    assert!(stdout.contains("Pareto front"), "{stdout}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 7, "{text}");
    assert!(lines[0].starts_with("index,acc_pos,acc_or"));
    assert!(lines[1..].iter().any(|l| l.contains(",true,")));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["rows"].as_array().unwrap().len(), 6);
    assert_eq!(v["axes"][0]["knob"], "acc_pos");
    // What exists is not replaced without --force.
    let again = common::pathtune(&["sweep", "--csv", csv.to_str().unwrap(), "--quiet"]);
    assert_eq!(again.status.code(), Some(2));
}

#[test]
fn a_bad_range_names_its_option_and_the_valid_range() {
    for (args, want) in [
        (vec!["sweep", "--acc-pos", "0..1:3"], "--acc-pos"),
        (vec!["sweep", "--freq", "50..10:3"], "HI is below LO"),
        (vec!["sweep", "--speed", "1..2"], "no :N"),
        (
            vec!["sweep", "--objectives", "time,speed"],
            "\"speed\" is not a figure (one of time, over_bound",
        ),
        (
            vec!["sweep", "--objectives", "time,time"],
            "\"time\" is named twice",
        ),
        (
            vec!["sweep", "--objectives", "over_bound", "--no-robot"],
            "leave out --no-robot",
        ),
    ] {
        let out = common::pathtune(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
}

#[test]
fn ctrl_c_stops_the_sweep_and_writes_what_is_done() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, json) = (dir.path().join("s.csv"), dir.path().join("s.json"));
    // 3 000 plans, some 7 s on two cores: interrupted after the first second.
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_pathtune"))
        .args([
            "sweep",
            "--acc-pos",
            "0.1..1:50",
            "--acc-or",
            "0.1..1:60",
            "--quiet",
        ])
        .args(["--no-robot", "--csv", csv.to_str().unwrap()])
        .args(["--json", json.to_str().unwrap()])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_secs(1));
    let kill = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    // Cut short is not done: exit 130 (as a shell says for SIGINT), and stderr says so.
    assert_eq!(out.status.code(), Some(130), "{stdout}{stderr}");
    assert!(stderr.contains("stopped after"), "{stderr}");
    assert!(stdout.contains("stopped after"), "{stdout}");
    let rows = std::fs::read_to_string(&csv).unwrap().lines().count() - 1;
    assert!(rows > 0 && rows < 3000, "{rows} rows");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["stopped"], true);
    assert_eq!(v["rows"].as_array().unwrap().len(), rows);
}

#[test]
fn one_zone_can_be_swept_alone() {
    // The hood has one zone: zone 1 alone is the same as every zone, and zone 2 is refused.
    let out = common::pathtune(&[
        "sweep",
        "--zone-freq",
        "1=20..100:3",
        "--no-robot",
        "--quiet",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("3 plans in") && stdout.contains("zone1_freq_hz"),
        "{stdout}"
    );
    let out = common::pathtune(&["sweep", "--zone-freq", "2=20..100:3"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(err.contains("1 re-orientation zone"), "{err}");
}

/// A part with three re-orientation zones, each of three via-points, in a 200 mm line.
fn three_zones(dir: &std::path::Path) -> String {
    let mut text = String::from("x,y,z,qw,qx,qy,qz,region\n");
    for i in 0..40 {
        let region = if matches!(i % 13, 5..=7) {
            "reorient"
        } else {
            "tech"
        };
        let x = 5.0 * i as f64;
        text += &format!("{x},{},0,0,1,0,0,{region}\n", 20.0 * (x / 40.0).sin());
    }
    let path = dir.join("zones.csv");
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn one_zone_of_three_swept_moves_that_zone_alone_and_rows_reproduce_with_plan() {
    let dir = tempfile::tempdir().unwrap();
    let part = three_zones(dir.path());
    let csv = dir.path().join("s.csv");
    let out = common::pathtune(&[
        "sweep",
        "--points",
        &part,
        "--zone-freq",
        "2=10..100:2",
        "--speed",
        "50",
        "--no-robot",
        "--quiet",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let head: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let zones = head.iter().position(|h| *h == "zone_freq_hz").unwrap();
    let time = head.iter().position(|h| *h == "total_time_s").unwrap();
    let rows: Vec<Vec<String>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows[0][zones], "100;10;100", "{text}");
    assert_eq!(rows[1][zones], "100;100;100", "{text}");
    // The row is the plan of its parameters.
    let json = dir.path().join("m.json");
    let o = common::pathtune(&[
        "plan",
        "--points",
        &part,
        "--speed",
        "50",
        "--reorient-freq",
        "100,10,100",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let t: f64 = rows[0][time].parse().unwrap();
    assert_eq!(t, m["total_time_s"].as_f64().unwrap());
    // A zone above F tech is planned as plan plans it, not clamped.
    let o = common::pathtune(&[
        "sweep",
        "--points",
        &part,
        "--freq",
        "50",
        "--zone-freq",
        "80",
        "--speed",
        "50",
        "--no-robot",
        "--quiet",
        "--csv",
        csv.to_str().unwrap(),
        "--force",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.lines().nth(1).unwrap().contains("80;80;80"), "{text}");
}

#[test]
fn a_zone_swept_twice_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let part = three_zones(dir.path());
    for twice in [
        ["1=10..20:2", "1=30..40:2"],
        ["10..20:2", "2=30..40:2"],
        ["2=10..20:2", "10..20:2"],
    ] {
        let out = common::pathtune(&[
            "sweep",
            "--points",
            &part,
            "--zone-freq",
            twice[0],
            "--zone-freq",
            twice[1],
            "--no-robot",
            "--quiet",
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{twice:?}: {err}");
        assert!(err.contains("swept already"), "{twice:?}: {err}");
    }
}

/// A sweep that would take long says so before it starts, from the cost of one of its
/// plans (100 000 plans were once accepted in silence), and Ctrl-C still stops it.
#[test]
fn a_long_sweep_says_how_long_before_it_starts() {
    use std::io::BufRead;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_pathtune"))
        .args(["sweep", "--acc-pos", "0.1..1:400", "--acc-or", "0.1..1:250"])
        .args(["--no-robot", "--quiet"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let stderr = child.stderr.take().unwrap();
    let first = std::io::BufReader::new(stderr).lines().next();
    let kill = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let status = child.wait().unwrap();
    let line = first.expect("a line on stderr").unwrap();
    assert!(
        line.contains("100000 plans of hood (embedded) take about ")
            && line.contains("Ctrl-C stops the sweep"),
        "{line}"
    );
    assert_eq!(status.code(), Some(130));
}

/// `pathtune sweep ARGS` (writing its CSV to standard output), which must succeed: the
/// CSV's header and rows.
fn sweep_csv(args: &[&str]) -> (Vec<String>, Vec<csv::StringRecord>) {
    let out = common::pathtune(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut csv = csv::Reader::from_reader(&out.stdout[..]);
    let head = csv.headers().unwrap().iter().map(String::from).collect();
    (head, csv.records().map(|r| r.unwrap()).collect())
}

/// `pathtune sweep` over the options beyond the thesis's four (the tolerance, the tool's
/// acceleration, the end ramps', the sampling time, the fine corners' blend, the process
/// speed), with fixed ones beside them (--moves, --keep-corners, a frame): each row is
/// what `plan` with the same options gives, its time, errors and joint figures bit for
/// bit, on the hood and on a real program (the wire-arc zig-zag).
#[test]
fn a_sweep_over_any_planner_option_is_plan_row_by_row() {
    let zigzag = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/programs/gcode_waam_zigzag.csv"
    );
    let cases: [(&[&str], &[&str]); 2] = [
        (
            &[
                "--tolerance",
                "1..5:2",
                "--max-tool-accel",
                "1..3:2",
                "--speed",
                "100..200:2",
            ],
            &[],
        ),
        (
            &[
                "--end-ramp-accel",
                "0.5..2:2",
                "--ts",
                "0.002..0.004:2",
                "--blend-fine",
                "0..2:2",
            ],
            &[
                "--points",
                zigzag,
                "--moves",
                "L",
                "--speed",
                "150",
                "--keep-corners",
                "--tool",
                "0,0,240,0,0,0",
            ],
        ),
    ];
    for (swept, fixed) in cases {
        let mut args = vec!["sweep", "--quiet", "--bound", "--csv", "-"];
        args.extend(swept);
        args.extend(fixed);
        let (head, rows) = sweep_csv(&args);
        let col = |name: &str| head.iter().position(|h| h == name).unwrap();
        assert_eq!(rows.len(), 8, "{args:?}");
        for row in &rows {
            // The row's parameters as `plan` options: the swept ones from the row itself.
            let mut plan = vec!["plan".to_string(), "--json".into(), "-".into()];
            for (flag, column) in [
                ("--tolerance", "tolerance_mm"),
                ("--max-tool-accel", "max_tool_accel_m_s2"),
                ("--end-ramp-accel", "end_ramp_accel_m_s2"),
                ("--ts", "ts_s"),
                ("--blend-fine", "blend_fine_mm"),
                ("--speed", "speed_mm_s"),
            ] {
                let v = &row[col(column)];
                if !v.is_empty() && swept.contains(&flag) {
                    plan.extend([flag.to_string(), v.to_string()]);
                }
            }
            plan.extend(fixed.iter().map(|s| s.to_string()));
            let refs: Vec<&str> = plan.iter().map(String::as_str).collect();
            let out = common::pathtune(&refs);
            assert!(
                out.status.success(),
                "{refs:?}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            for key in [
                "total_time_s",
                "samples",
                "max_path_error_mm",
                "via_points_out_of_tolerance",
                "max_program_deviation_mm",
                "corner_time_lost_s",
                "max_jerk_m_s3",
                "max_joint_speed_ratio",
                "max_joint_accel_ratio",
                "max_joint_jerk_ratio",
                "joint_limit_violations",
                "unreachable_samples",
                "wrist_singular_samples",
                "time_optimal_bound_s",
            ] {
                let swept_value: f64 = row[col(key)].parse().unwrap();
                let planned = json[key].as_f64().unwrap();
                assert_eq!(
                    swept_value.to_bits(),
                    planned.to_bits(),
                    "{key}: the sweep's {swept_value}, plan's {planned} ({refs:?})"
                );
            }
        }
    }
}

/// `--objectives` names the figures of the front: on the wire-arc zig-zag swept over the
/// process speed and the tolerance, the rows marked are exactly those no other row beats
/// on cycle time and the deviation from the program, the table prints those figures, and
/// the front moves when the objectives do (a bad list is refused, in
/// `a_bad_range_names_its_option_and_the_valid_range`); the bound's columns are empty unless it is asked, and the time over it is the cycle
/// time less the bound.
#[test]
fn the_front_is_over_the_objectives_named() {
    let zigzag = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/programs/gcode_waam_zigzag.csv"
    );
    let sweep = |objectives: &str| {
        let (head, rows) = sweep_csv(&[
            "sweep",
            "--quiet",
            "--points",
            zigzag,
            "--speed",
            "50..200:4",
            "--tolerance",
            "0.5..5:3",
            "--objectives",
            objectives,
            "--csv",
            "-",
        ]);
        let col = |name: &str| head.iter().position(|h| h == name).unwrap();
        rows.into_iter()
            .map(|r| {
                let f = |name: &str| r[col(name)].parse::<f64>().unwrap();
                (
                    [f("total_time_s"), f("max_program_deviation_mm")],
                    &r[col("pareto")] == "true",
                    r[col("time_optimal_bound_s")].to_string(),
                )
            })
            .collect::<Vec<_>>()
    };
    let rows = sweep("time,deviation");
    assert_eq!(rows.len(), 12);
    let two = |a: &[f64; 2], b: &[f64; 2]| {
        a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y)
    };
    for (f, on, bound) in &rows {
        let beaten = rows.iter().any(|(g, _, _)| two(g, f));
        assert_eq!(*on, !beaten, "{f:?}");
        assert!(bound.is_empty(), "the bound was not asked: {bound}");
    }
    let front: Vec<_> = rows.iter().filter(|r| r.1).map(|r| r.0).collect();
    assert!(front.len() >= 2, "a trade-off, not one winner: {front:?}");
    // Over the cycle time alone, only the fastest plans are on the front.
    let fastest = rows.iter().map(|r| r.0[0]).fold(f64::INFINITY, f64::min);
    for (f, on, _) in sweep("time") {
        assert_eq!(on, f[0] == fastest, "{f:?}");
    }
    let table = common::pathtune(&[
        "sweep",
        "--points",
        zigzag,
        "--speed",
        "50..200:2",
        "--objectives",
        "time,deviation,over_bound",
        "--quiet",
    ]);
    let text = String::from_utf8_lossy(&table.stdout);
    assert!(table.status.success(), "{text}");
    assert!(
        text.contains("Pareto front (time, deviation, over_bound)"),
        "{text}"
    );
    assert!(
        text.contains("speed_mm_s  time  deviation  over_bound  over_limit"),
        "{text}"
    );
}

/// The rows reach the caller as they are made (the window draws them so), one call a
/// plan, each the row returned.
#[test]
fn every_row_is_handed_over_as_it_is_made() {
    let hood = pathtune::io::hood::hood().unwrap();
    let grid = sweep::grid(
        &Params::default(),
        &[Axis {
            knob: Knob::Tolerance,
            values: vec![1.0, 2.0, 5.0],
        }],
    )
    .unwrap();
    let seen = std::sync::Mutex::new(Vec::new());
    let rows = sweep::run(
        &hood.via,
        &grid,
        None,
        &sweep::Measures::over(&[sweep::Figure::Time, sweep::Figure::Deviation]),
        &AtomicBool::new(false),
        &|r| seen.lock().unwrap().push(r.clone()),
    );
    let mut seen = seen.into_inner().unwrap();
    seen.sort_by_key(|r| r.index);
    for (a, b) in seen.iter().zip(&rows) {
        assert_eq!((a.index, a.total_time_s), (b.index, b.total_time_s));
    }
    assert_eq!(seen.len(), 3);
}
