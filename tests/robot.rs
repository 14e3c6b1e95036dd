//! Joint space: kinematics against each other and the DH table, the hood on the NJ130, the
//! automatic re-orientation frequency, bad robot files.

mod common;

use pathtune::frames::Pose;
use pathtune::planner::{Params, Region};
use pathtune::robot::{auto_reorient, joint_path};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

fn close_pose(a: &Pose, b: &Pose, tol_mm: f64, tol_r: f64) -> bool {
    (a.translation.vector - b.translation.vector).amax() < tol_mm
        && (a.rotation.matrix() - b.rotation.matrix()).amax() < tol_r
}

#[test]
fn forward_of_inverse_returns_the_pose_on_every_branch() {
    let robot = pathtune::io::robot_file::nj130().unwrap();
    let k = robot.kinematics;
    let (seed, cases) = common::seed_and_cases(500);
    let mut rng = StdRng::seed_from_u64(seed);
    let mut solutions = 0;
    for _ in 0..cases {
        let q: [f64; 6] =
            std::array::from_fn(|i| rng.random_range(-2.5..2.5) * if i == 4 { 0.9 } else { 1.0 });
        let pose = k.forward(q);
        let all = k.inverse(&pose);
        assert!(
            !all.is_empty(),
            "no solution for a pose made by forward kinematics: {q:?}"
        );
        for (b, sol) in all {
            assert!(
                close_pose(&k.forward(sol), &pose, 1e-6, 1e-9),
                "branch {b} of {q:?}"
            );
            solutions += 1;
        }
    }
    assert!(
        solutions >= cases * 4,
        "{solutions} solutions for {cases} poses"
    );
}

/// Forward kinematics of the NJ130-2.6 built from its published URDF (the ROS 2 description
/// `comau_nj_130_2_6_description` of ukaea/CRCOpenROS2Driver, urdf/nj_130_2_6_arm.urdf.xacro),
/// joint by joint from the file's origins (xyz m, rpy rad) and z axes, mimic joints included:
/// written independently of the OPW model. Returns the wrist centre (the origin of joint
/// wrist_angle) in mm and the flange's outward axis (link_7's z points into the wrist).
fn urdf_forward(q_deg: [f64; 6]) -> ([f64; 3], [f64; 3]) {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
    use std::f64::consts::{FRAC_PI_2, PI};
    let origin = |xyz: [f64; 3], rpy: [f64; 3]| {
        Isometry3::from_parts(
            Translation3::new(xyz[0] * 1000.0, xyz[1] * 1000.0, xyz[2] * 1000.0),
            UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
        )
    };
    let turn = |angle: f64| {
        Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle),
        )
    };
    let q = q_deg.map(f64::to_radians);
    // (origin xyz, origin rpy, joint position) along base_link -> link_7.
    let chain = [
        ([0.0, 0.0, 0.331], [PI, 0.0, 0.0], q[0]),          // waist
        ([0.35, 0.0, -0.499], [-FRAC_PI_2, 0.0, PI], q[1]), // shoulder
        ([0.0, 1.16, 0.0], [0.0, PI, 0.0], q[1]),           // elbow_passive_mimic_1 = shoulder
        ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], q[2] + FRAC_PI_2), // elbow_passive_mimic_2 = elbow + 90
        ([0.145, 0.25, 0.0], [-FRAC_PI_2, 0.0, FRAC_PI_2], q[3]), // forearm_roll
    ];
    let mut t = Isometry3::identity();
    for (xyz, rpy, angle) in chain {
        t = t * origin(xyz, rpy) * turn(angle);
    }
    let wrist = t * origin([0.0, 0.0, -0.96058], [-FRAC_PI_2, 0.0, 0.0]);
    let link7 = wrist * turn(q[4]) * origin([0.0, 0.165, 0.0], [FRAC_PI_2, 0.0, 0.0]) * turn(q[5]);
    let c = wrist.translation.vector;
    let axis = -(link7.rotation * Vector3::z());
    ([c.x, c.y, c.z], [axis.x, axis.y, axis.z])
}

#[test]
fn the_controller_axes_match_the_published_urdf() {
    let k = pathtune::io::robot_file::nj130().unwrap().kinematics;
    let opw = |q_deg: [f64; 6]| {
        let pose = k.forward(q_deg.map(f64::to_radians));
        let z = pose.rotation.matrix().column(2).into_owned();
        let c = pose.translation.vector - k.c4 * z;
        (<[f64; 3]>::from(c), <[f64; 3]>::from(z))
    };
    // The pinned poses: forearm horizontal, wrist centre at (1455.6, 0, 2240) mm;
    // with axis 5 at 90 the flange points down.
    let (c, z) = opw([0.0, 0.0, -90.0, 0.0, 0.0, 0.0]);
    let want = [1455.58, 0.0, 2240.0];
    assert!((0..3).all(|i| (c[i] - want[i]).abs() < 0.01), "{c:?}");
    assert!((z[0] - 1.0).abs() < 1e-9, "{z:?}");
    let (_, z) = opw([0.0, 0.0, -90.0, 0.0, 90.0, 0.0]);
    assert!((z[2] + 1.0).abs() < 1e-9, "flange not down: {z:?}");
    // Axis 1 positive turns clockwise seen from above: the wrist goes to -y.
    let (c, _) = opw([30.0, 0.0, -90.0, 0.0, 0.0, 0.0]);
    assert!(c[1] < -700.0, "{c:?}");
    let (seed, cases) = common::seed_and_cases(200);
    let mut rng = StdRng::seed_from_u64(seed);
    let robot = pathtune::io::robot_file::nj130().unwrap();
    for case in 0..cases.max(100) {
        let q: [f64; 6] = std::array::from_fn(|a| {
            let j = &robot.joints[a];
            rng.random_range(j.min_deg.max(-400.0)..j.max_deg.min(400.0))
        });
        let (c_opw, z_opw) = opw(q);
        let (c_urdf, z_urdf) = urdf_forward(q);
        let d = (0..3)
            .map(|i| (c_opw[i] - c_urdf[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        let cos = (0..3)
            .map(|i| z_opw[i] * z_urdf[i])
            .sum::<f64>()
            .clamp(-1.0, 1.0);
        let angle_deg = cos.acos().to_degrees();
        assert!(
            d < 0.1 && angle_deg < 0.01,
            "case {case} {q:?}: wrist centres {d} mm apart, flange axes {angle_deg} deg"
        );
    }
}

#[test]
fn the_hood_is_reachable_on_one_branch_and_the_zone_is_worst_for_the_wrist() {
    let robot = pathtune::io::robot_file::nj130().unwrap();
    let plan = common::hood_plan(&Params {
        acc_pos: 0.4,
        acc_or: 0.6,
        ..Params::default()
    });
    let jp = joint_path::solve(&plan, &robot);
    let m = &jp.metrics;
    eprintln!("{m:?}");
    assert_eq!(m.unreachable_samples, 0);
    assert_eq!(m.branch_changes, 0);
    assert_eq!(m.wrist_singular_samples, 0);
    let jump =
        jp.q.windows(2)
            .flat_map(|w| (0..6).map(move |a| (w[1][a] - w[0][a]).abs()))
            .fold(0.0, f64::max);
    assert!(jump < 0.02, "a joint jumps by {jump} rad between samples");
    // The wrist (axes 4-6) is busiest in the re-orientation zone.
    let wrist_peak = |zone: bool| {
        plan.samples()
            .iter()
            .zip(&jp.speed)
            .filter(|(s, _)| (s.region == Region::Reorient) == zone)
            .map(|(_, v)| (3..6).map(|a| v[a].abs()).fold(0.0, f64::max))
            .fold(0.0, f64::max)
    };
    assert!(
        wrist_peak(true) > 1.5 * wrist_peak(false),
        "zone {} vs tech {}",
        wrist_peak(true),
        wrist_peak(false)
    );
}

#[test]
fn auto_reorientation_removes_the_violations_and_reports_the_cost() {
    // A wrist slower than the default's, so that the thesis's Test 2 at 100 Hz breaks it.
    let slow = pathtune::io::robot_file::NJ130_TOML
        .replace(
            "max_speed_deg_s = 190.0\nmax_accel_deg_s2 = 3300.0",
            "max_speed_deg_s = 60.0\nmax_accel_deg_s2 = 3300.0",
        )
        .replace("max_speed_deg_s = 230.0", "max_speed_deg_s = 60.0");
    let robot = pathtune::io::robot_file::parse("slow-wrist.toml", &slow).unwrap();
    let hood = pathtune::io::hood::hood().unwrap();
    let params = Params {
        acc_pos: 0.4,
        acc_or: 0.6,
        ..Params::default()
    };
    let before = joint_path::solve(
        &pathtune::planner::plan(&hood.via, &params).unwrap(),
        &robot,
    );
    assert!(
        before.metrics.joint_limit_violations > 0,
        "the slow wrist must be overdriven at 100 Hz"
    );
    let auto = auto_reorient::search(&hood.via, &params, &robot).unwrap();
    eprintln!("{auto:?}");
    assert!(
        auto.zones[0].safe
            && auto.zones[0].freq_hz < 100.0
            && auto.zones[0].freq_hz >= auto_reorient::FLOOR_HZ
    );
    let after = joint_path::solve(
        &pathtune::planner::plan(&hood.via, &auto.params).unwrap(),
        &robot,
    );
    let in_zone = plan_zone_violations(&hood.via, &auto.params, &after);
    assert_eq!(in_zone, 0);
    let floor = Params {
        reorient_freq_hz: vec![auto_reorient::FLOOR_HZ],
        ..auto.params.clone()
    };
    let floor_time = pathtune::planner::plan(&hood.via, &floor)
        .unwrap()
        .metrics()
        .total_time_s;
    assert!(
        auto.total_time_s < floor_time,
        "faster than the slowest setting"
    );
    // One frequency step faster breaks a limit again: the search found the edge.
    let n = pathtune::planner::samples_per_knot(auto.zones[0].freq_hz, params.ts_s);
    let faster = Params {
        reorient_freq_hz: vec![1.0 / ((n - 1) as f64 * params.ts_s)],
        ..auto.params.clone()
    };
    let jp = joint_path::solve(
        &pathtune::planner::plan(&hood.via, &faster).unwrap(),
        &robot,
    );
    assert!(plan_zone_violations(&hood.via, &faster, &jp) > 0);
}

fn plan_zone_violations(
    via: &pathtune::planner::ViaPoints,
    p: &Params,
    jp: &joint_path::JointPath,
) -> usize {
    let plan = pathtune::planner::plan(via, p).unwrap();
    plan.samples()
        .iter()
        .zip(&jp.violation)
        .filter(|(s, v)| **v && s.zone.is_some())
        .count()
}

#[test]
fn an_unreachable_part_names_its_first_sample() {
    let far = pathtune::io::robot_file::NJ130_TOML.replace(
        "xyz_mm = [715.5, 438.6, 558.0]",
        "xyz_mm = [3400.0, 0.0, 300.0]",
    );
    let robot = pathtune::io::robot_file::parse("far.toml", &far).unwrap();
    let plan = common::hood_plan(&Params::default());
    let jp = joint_path::solve(&plan, &robot);
    assert!(jp.metrics.unreachable_samples > 0);
    assert!(jp.metrics.first_unreachable_sample.is_some());
    assert!(jp.metrics.joint_limit_violations >= jp.metrics.unreachable_samples);
}

#[test]
fn command_line_reports_joint_space_and_refuses_bad_robots() {
    let run = common::pathtune;
    let o = run(&["plan", "--acc-pos", "0.4", "--acc-or", "0.6", "--json", "-"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in [
        "max_joint_speed_ratio",
        "joint_limit_violations",
        "unreachable_samples",
        "total_time_s",
    ] {
        assert!(!m[key].is_null(), "missing {key}");
    }
    assert_eq!(m["unreachable_samples"].as_u64(), Some(0));
    let o = run(&["plan"]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("COMAU NJ130-2.6: joint space") && out.contains("Max joint speed / limit"),
        "{out}"
    );
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        pathtune::io::robot_file::NJ130_TOML
            .replace("max_accel_deg_s2 = 600.0", "max_accel_deg_s2 = 0.0"),
    )
    .unwrap();
    let o = run(&["plan", "--robot", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("bad.toml: joints[1].max_accel_deg_s2: must be > 0"),
        "{err}"
    );
    let far = dir.path().join("far.toml");
    std::fs::write(
        &far,
        pathtune::io::robot_file::NJ130_TOML.replace(
            "xyz_mm = [715.5, 438.6, 558.0]",
            "xyz_mm = [3400.0, 0.0, 300.0]",
        ),
    )
    .unwrap();
    let o = run(&["plan", "--robot", far.to_str().unwrap()]);
    assert!(o.status.success());
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("Unreachable samples") && out.contains("(first: sample"),
        "{out}"
    );
    let o = run(&[
        "plan",
        "--acc-pos",
        "0.4",
        "--acc-or",
        "0.6",
        "--auto-reorient",
    ]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("Automatic re-orientation frequency:") && out.contains("zone 1:"),
        "{out}"
    );
}

#[test]
fn joints_csv_place_auto_and_the_tool_acceleration_limit_from_the_command_line() {
    let run = common::pathtune;
    let dir = tempfile::tempdir().unwrap();
    let joints = dir.path().join("j.csv");
    let csv = dir.path().join("t.csv");
    let j = joints.to_str().unwrap();
    let o = run(&[
        "plan",
        "--joints",
        j,
        "--csv",
        csv.to_str().unwrap(),
        "--json",
        "-",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let text = std::fs::read_to_string(&joints).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("t_s,a1_deg,a2_deg,a3_deg,a4_deg,a5_deg,a6_deg,reachable")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let traj_rows = std::fs::read_to_string(&csv).unwrap().lines().count() - 1;
    assert_eq!(rows.len(), traj_rows, "one joint row a trajectory row");
    assert_eq!(rows.len() as u64, m["samples"].as_u64().unwrap());
    let robot = pathtune::io::robot_file::nj130().unwrap();
    for r in &rows {
        assert_eq!(r[7], 1.0, "every sample of the hood is in reach");
        for a in 0..6 {
            let l = &robot.joints[a];
            assert!(
                r[a + 1] >= l.min_deg && r[a + 1] <= l.max_deg,
                "axis {} at {}",
                a + 1,
                r[a + 1]
            );
        }
    }
    // The tool acceleration limit holds at the default and at a lower setting.
    assert!(
        m["max_acceleration_m_s2"].as_f64().unwrap() <= 2.0 + 1e-9,
        "{m}"
    );
    let o = run(&["plan", "--max-tool-accel", "0.5", "--json", "-"]);
    let m: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(
        m["max_acceleration_m_s2"].as_f64().unwrap() <= 0.5 + 1e-9,
        "{m}"
    );
    let o = run(&["plan", "--max-tool-accel", "-1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("max_tool_accel_m_s2"));
    // The start and stop ramps alone gentler: each lasts 1.5 v_c / a (the margin aside), and
    // the cycle is the path at cruise plus one ramp.
    let json = |args: &[&str]| -> serde_json::Value {
        serde_json::from_slice(&run(&[&["plan", "--json", "-"], args].concat()).stdout).unwrap()
    };
    let (fast, gentle) = (json(&[]), json(&["--end-ramp-accel", "0.25"]));
    let vc = fast["cruise_velocity_m_s"].as_f64().unwrap();
    let longer = gentle["total_time_s"].as_f64().unwrap() - fast["total_time_s"].as_f64().unwrap();
    let want = 1.5 * vc * (1.0 / 0.25 - 1.0 / 2.0) / pathtune::planner::time_law::ACCEL_MARGIN;
    assert!(
        (longer - want).abs() < 0.005,
        "{longer} s longer, not {want}"
    );
    let o = run(&["plan", "--end-ramp-accel", "0"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("end_ramp_accel_m_s2") && err.contains("0.05..50"),
        "{err}"
    );
    // A part out of reach: named lines and the advice; --place auto finds a placement.
    let far = dir.path().join("far.toml");
    std::fs::write(
        &far,
        pathtune::io::robot_file::NJ130_TOML.replace(
            "xyz_mm = [715.5, 438.6, 558.0]",
            "xyz_mm = [3400.0, 0.0, 300.0]",
        ),
    )
    .unwrap();
    let f = far.to_str().unwrap();
    let o = run(&["plan", "--robot", f]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("via-point lines") && out.contains("--place auto"),
        "{out}"
    );
    // Placed, then each zone at its fastest safe frequency: nothing over a limit anywhere.
    let o = run(&[
        "plan",
        "--robot",
        f,
        "--place",
        "auto",
        "--auto-reorient",
        "--json",
        "-",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(m["unreachable_samples"].as_u64(), Some(0), "{m}");
    assert_eq!(m["joint_limit_violations"].as_u64(), Some(0), "{m}");
    let o = run(&["plan", "--robot", f, "--place", "auto"]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("[uframe]\nxyz_mm = ["), "{out}");
    // Printed at the export's 0.001 mm and deg: pasted back, the frame exported.
    for key in ["xyz_mm = [", "zyz_deg = ["] {
        let at = out.find(key).unwrap() + key.len();
        let list = &out[at..at + out[at..].find(']').unwrap()];
        for v in list.split(", ") {
            let decimals = v.split('.').nth(1).map_or(0, str::len);
            assert_eq!(decimals, 3, "{key}{list}]");
        }
    }
}

#[test]
fn auto_reorientation_at_a_process_speed_says_what_passes_within_the_sample_cap() {
    // The search for a passing speed started at the bottom of the range, 0.1 mm/s: on the
    // hood a plan of 11 hours, past the 3 000 000 samples a plan may have, and the whole
    // search failed with "raise the frequency or Velocity" (exit 2 on the command line).
    let slow = pathtune::io::robot_file::NJ130_TOML
        .replace("max_speed_deg_s = 230.0", "max_speed_deg_s = 35.0");
    let robot = pathtune::io::robot_file::parse("very-slow.toml", &slow).unwrap();
    let hood = pathtune::io::hood::hood().unwrap();
    let params = Params {
        speed_mm_s: Some(150.0),
        ..Params::default()
    };
    let auto = auto_reorient::search(&hood.via, &params, &robot).unwrap();
    assert!(auto.violations_outside_zones > 0, "{auto:?}");
    let v = auto
        .passing_speed_mm_s
        .expect("a slower process speed passes");
    assert!(v > 0.1 && v < 150.0, "{v}");
    let text = pathtune::report::zones::zone_search(&auto, &|i| hood.lines[i]);
    assert!(
        text.contains(&format!("what would pass: a process speed of {v:.1} mm/s")),
        "{text}"
    );
    // What is said to pass passes.
    let passing = Params {
        speed_mm_s: Some(v),
        ..auto.params.clone()
    };
    let plan = pathtune::planner::plan(&hood.via, &passing).unwrap();
    let jp = joint_path::solve(&plan, &robot);
    assert_eq!(
        *auto_reorient::violations_by_zone(&plan, &jp)
            .last()
            .unwrap(),
        0,
        "{v} mm/s was said to pass"
    );
}

#[test]
fn auto_reorientation_leaves_no_violation_or_says_where_the_technological_path_breaks() {
    // A wrist so slow that the technological path itself breaks it: auto must say where
    // and what Velocity would pass, and that Velocity must pass.
    let slow = pathtune::io::robot_file::NJ130_TOML
        .replace("max_speed_deg_s = 230.0", "max_speed_deg_s = 35.0");
    let robot = pathtune::io::robot_file::parse("very-slow.toml", &slow).unwrap();
    let hood = pathtune::io::hood::hood().unwrap();
    let params = Params::default();
    let auto = auto_reorient::search(&hood.via, &params, &robot).unwrap();
    assert!(auto.violations_before > 0);
    // At 35 deg/s the wrist breaks its limit on the technological path itself.
    assert!(auto.violations_outside_zones > 0, "{auto:?}");
    assert!(!auto.outside.is_empty());
    let text = pathtune::report::zones::zone_search(&auto, &|i| hood.lines[i]);
    assert!(text.contains("via-point lines"), "{text}");
    let outside_after = |p: &Params| {
        let plan = pathtune::planner::plan(&hood.via, p).unwrap();
        let jp = joint_path::solve(&plan, &robot);
        *auto_reorient::violations_by_zone(&plan, &jp)
            .last()
            .unwrap()
    };
    // What is said to pass passes: the Velocity, if one does, and the frequency.
    match auto.passing_velocity {
        Some(v) => {
            assert!(text.contains("what would pass: Velocity"), "{text}");
            let passing = Params {
                velocity: v,
                ..auto.params.clone()
            };
            assert_eq!(outside_after(&passing), 0, "Velocity {v} was said to pass");
        }
        None => assert!(text.contains("no Velocity in range passes"), "{text}"),
    }
    let f = auto
        .passing_freq_hz
        .expect("a technological frequency passes");
    assert!(
        text.contains(&format!("the technological frequency at {f:.1} Hz")),
        "{text}"
    );
    let passing = common::at_tech_freq(&auto.params, f);
    assert_eq!(outside_after(&passing), 0, "{f} Hz was said to pass");
}
