//! The promises on real programs from public repositories (tests/programs/README.md names
//! their sources and licences): a laser-scanned weld seam and a wire-arc zig-zag, each at a
//! slow weld's, a sealer's and a fast stroke's speed.

mod common;

use common::programs::{Tally, check};
use pathtune::planner::{Params, plan};

fn program(name: &str) -> pathtune::io::points_csv::LoadedPoints {
    let path = format!("{}/tests/programs/{name}", env!("CARGO_MANIFEST_DIR"));
    pathtune::io::points_csv::load(std::path::Path::new(&path), Default::default())
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn real_programs_hold_the_process_speed_within_the_tool_acceleration() {
    for name in ["laser_scan_weld_seam.csv", "gcode_waam_zigzag.csv"] {
        let part = program(name);
        for speed in [5.0, 20.0, 150.0, 600.0] {
            let params = Params {
                speed_mm_s: Some(speed),
                ..Params::default()
            };
            let p = plan(&part.via, &params).unwrap_or_else(|e| panic!("{name}: {e}"));
            let mut tally = Tally::default();
            check(&p, &params, &format!("{name} at {speed} mm/s"), &mut tally);
            eprintln!(
                "{name} at {speed} mm/s: {:.2} s, {} corners ({:.2} s lost), median {:.4} m/s, \
                 worst speed error {:.3} %, acceleration {:.4} of the limit, via-point error \
                 {:.3} mm",
                p.metrics().total_time_s,
                tally.corners,
                p.metrics().corner_time_lost_s,
                p.metrics().cruise_velocity_m_s,
                100.0 * tally.worst_speed_error,
                tally.worst_accel_share,
                p.metrics().max_path_error_mm
            );
        }
    }
}

#[test]
fn the_zig_zag_s_step_overs_are_its_reported_corners() {
    // 17 beads, 16 step-overs of two 90 degree turns 5.2 mm apart: at 150 mm/s each
    // step-over is a corner slowed for, and the beads run at the speed asked.
    let part = program("gcode_waam_zigzag.csv");
    let params = Params {
        speed_mm_s: Some(150.0),
        ..Params::default()
    };
    let p = plan(&part.via, &params).unwrap();
    let corners: Vec<_> = p.corner_slowdowns().collect();
    assert_eq!(corners.len(), 16, "{corners:?}");
    assert!(
        (p.metrics().cruise_velocity_m_s / 0.150 - 1.0).abs() < 0.005,
        "{}",
        p.metrics().cruise_velocity_m_s
    );
}

/// The real programs of lines and arcs (tests/programs/README.md), each with its move types,
/// speeds and lifts, at the tolerance of 1 mm: every sample within it of the program's lines
/// and arcs, the speeds held away from the reported slow-downs, no sample over the tool's
/// acceleration, every via-point within the tolerance.
#[test]
fn real_programs_of_lines_and_arcs_stay_on_them() {
    for name in [
        "gcode_cncjs_calibration.csv",
        "gcode_cncjs_helical_thread.csv",
        "gcode_dexarm_lettering.csv",
    ] {
        let part = program(name);
        assert!(
            part.via
                .moves()
                .contains(&pathtune::planner::Move::Circular),
            "{name} has its arcs"
        );
        let params = Params {
            speed_mm_s: Some(100.0),
            tolerance_mm: 1.0,
            ..Params::default()
        };
        let p = plan(&part.via, &params).unwrap_or_else(|e| panic!("{name}: {e}"));
        let m = p.metrics();
        assert_eq!(m.samples_off_program, 0, "{name}: {:?}", p.off_program());
        assert!(
            m.max_program_deviation_mm <= 1.0,
            "{name}: {}",
            m.max_program_deviation_mm
        );
        let mut tally = Tally::default();
        check(&p, &params, name, &mut tally);
        eprintln!(
            "{name}: {:.1} s, deviation from the program {:.3} mm, via-point error {:.4} mm, \
             {} corners, worst speed error {:.3} %",
            m.total_time_s,
            m.max_program_deviation_mm,
            m.max_path_error_mm,
            tally.corners,
            100.0 * tally.worst_speed_error
        );
    }
}

/// The zig-zag as the lines it is (its G-code is G1 moves): on them within 1 mm at
/// 150 mm/s, where the spline through its sparse points overshoots the step-overs.
#[test]
fn the_zig_zag_as_lines_stays_on_its_lines() {
    let part = program("gcode_waam_zigzag.csv");
    let lines = part
        .with_moves(vec![pathtune::planner::Move::Line; part.via.len()])
        .unwrap();
    let params = Params {
        speed_mm_s: Some(150.0),
        tolerance_mm: 1.0,
        ..Params::default()
    };
    let p = plan(&lines.via, &params).unwrap();
    assert_eq!(p.metrics().samples_off_program, 0, "{:?}", p.off_program());
    assert!(p.metrics().max_program_deviation_mm < 0.5);
}

/// The two real programs given by normals, placed and auto-reoriented at 150 mm/s as a user
/// runs them (the command line): every joint within its limits, the tool's z axis on the
/// normal within 1 degree at every sample, and with the steady spin (the default) the
/// zig-zag's vertical torch does not turn (with the tangent it turned 180 degrees at every
/// step-over, axis 6 at 7.6 times its speed limit).
#[test]
fn real_programs_placed_and_auto_reoriented_keep_every_joint_and_the_torch_still() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["laser_scan_weld_seam.csv", "gcode_waam_zigzag.csv"] {
        let points = format!("{}/tests/programs/{name}", env!("CARGO_MANIFEST_DIR"));
        let json = dir.path().join("m.json");
        let csv = dir.path().join("t.csv");
        let out = common::pathtune(&[
            "plan",
            "--points",
            &points,
            "--speed",
            "150",
            "--place",
            "auto",
            "--auto-reorient",
            "--json",
            json.to_str().unwrap(),
            "--csv",
            csv.to_str().unwrap(),
            "--force",
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{name}: {err}");
        let m: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
        for key in ["joint_limit_violations", "unreachable_samples"] {
            assert_eq!(m[key], 0, "{name}: {key}");
        }
        for key in ["max_joint_speed_ratio", "max_joint_accel_ratio"] {
            let r = m[key].as_f64().unwrap();
            assert!(r <= 1.0, "{name}: {key} {r}");
        }
        // Both programs give the normal (0, 0, 1): the tool's z is -z at every sample.
        let text = std::fs::read_to_string(&csv).unwrap();
        let mut worst = 0.0_f64;
        for line in text.lines().skip(1) {
            let f: Vec<f64> = line
                .split(',')
                .take(8)
                .map(|x| x.parse().unwrap())
                .collect();
            let (w, x, y, z) = (f[4], f[5], f[6], f[7]);
            // The third column of the rotation matrix, dotted with (0, 0, -1).
            let zz = 1.0 - 2.0 * (x * x + y * y);
            let n = w * w + x * x + y * y + z * z;
            worst = worst.max((-zz / n).clamp(-1.0, 1.0).acos().to_degrees());
        }
        assert!(
            worst <= 1.0,
            "{name}: the tool's z {worst} deg off the normal"
        );
        let turn = m["max_angular_velocity_deg_s"].as_f64().unwrap();
        assert!(turn < 1.0, "{name}: the tool turns at {turn} deg/s");
    }
}

/// `--spin robot`: on the zig-zag where the NJ130 stands by default (no placement), the
/// one spin about the torch's axis that the search keeps uses the joints less than the
/// steady frame's own, keeps every sample in reach and within the limits, and moves no
/// tool centre point.
#[test]
fn the_robot_s_spin_keeps_the_joints_further_within_their_limits() {
    let part = program("gcode_waam_zigzag.csv");
    let robot = pathtune::io::robot_file::nj130().unwrap();
    let params = Params {
        speed_mm_s: Some(150.0),
        ..Params::default()
    };
    let (best, steady) = pathtune::robot::spin::choose(&part.via, &params, &robot).unwrap();
    assert!(
        best.largest_use <= steady.largest_use,
        "{best:?} against {steady:?}"
    );
    assert_eq!((best.unreachable, best.over_limit), (0, 0), "{best:?}");
    let spun = pathtune::robot::spin::spun(&part.via, best.spin_deg).unwrap();
    let (a, b) = (
        plan(&part.via, &params).unwrap(),
        plan(&spun, &params).unwrap(),
    );
    assert_eq!(a.samples().len(), b.samples().len());
    for (s, t) in a.samples().iter().zip(b.samples()) {
        let d: f64 = (0..3).map(|c| (s.pos_mm[c] - t.pos_mm[c]).powi(2)).sum();
        assert!(d.sqrt() < 1e-9);
    }
    eprintln!(
        "robot spin {:+.0} deg: joints' use {:.2} (steady {:.2}), margin {:.2} (steady {:.2})",
        best.spin_deg, best.largest_use, steady.largest_use, best.least_margin, steady.least_margin
    );
}
