//! The thesis's tables 3.5 (Test 1) and 3.7 (Test 2), reproduced by the command line on the
//! embedded hood, and the behaviour of the accuracy parameters on it.

mod common;

use common::hood_plan;
use pathtune::planner::{Params, Region, hemisphere::dot};
use serde_json::Value;

fn cli_metrics(args: &[&str]) -> Value {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_pathtune"))
        .args(["plan", "--json", "-"])
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn test_1_table_3_5() {
    let m = cli_metrics(&["--velocity", "1.2"]);
    let total = m["total_time_s"].as_f64().unwrap();
    let cruise = m["cruise_velocity_m_s"].as_f64().unwrap();
    let err = m["max_path_error_mm"].as_f64().unwrap();
    assert!((total / 28.86 - 1.0).abs() < 0.01, "total time {total} s");
    assert!((cruise / 0.1366 - 1.0).abs() < 0.03, "cruise {cruise} m/s");
    assert!(err <= 2.83, "max error {err} mm");
    assert_eq!(m["n_samp"].as_u64().unwrap(), 3459);
    for key in [
        "samples",
        "ts_s",
        "path_length_mm",
        "max_path_error_tech_mm",
        "max_velocity_m_s",
        "max_acceleration_m_s2",
        "max_jerk_m_s3",
        "max_quat_norm_error",
        "max_angular_velocity_deg_s",
        "resampled_points",
        "plan_ms",
    ] {
        assert!(m[key].is_number(), "missing {key}");
    }
}

#[test]
fn test_2_table_3_7_beats_the_seed() {
    let m = cli_metrics(&["--acc-pos", "0.4", "--acc-or", "0.6"]);
    let cruise = m["cruise_velocity_m_s"].as_f64().unwrap();
    let vmax = m["max_velocity_tech_m_s"].as_f64().unwrap();
    let err = m["max_path_error_mm"].as_f64().unwrap();
    assert!(vmax <= cruise * 1.01, "max {vmax} against cruise {cruise}");
    // 1.163 mm here; the thesis's 10.33 mm was with Acc_pos moving the via-points themselves.
    assert!(err <= 1.3, "max error {err} mm (seed: 10.33)");
    approx::assert_abs_diff_eq!(
        m["total_time_s"].as_f64().unwrap() / 28.86,
        1.0,
        epsilon = 0.01
    );
}

#[test]
fn error_grows_as_acc_pos_falls_and_acc_one_changes_nothing() {
    let errs: Vec<f64> = [1.0, 0.7, 0.4, 0.1]
        .iter()
        .map(|a| {
            hood_plan(&Params {
                acc_pos: *a,
                ..Params::default()
            })
            .metrics()
            .max_path_error_mm
        })
        .collect();
    assert!(errs[0] < 0.01, "{errs:?}");
    for w in errs.windows(2) {
        assert!(w[1] > w[0], "{errs:?}");
    }
}

#[test]
fn orientation_is_unit_continuous_and_smoothed_by_acc_or() {
    for acc_or in [1.0, 0.6, 0.1] {
        let p = hood_plan(&Params {
            acc_or,
            ..Params::default()
        });
        for w in p.samples().windows(2) {
            approx::assert_abs_diff_eq!(dot(w[1].quat, w[1].quat).sqrt(), 1.0, epsilon = 1e-9);
            assert!(dot(w[0].quat, w[1].quat) > 0.99, "jump between q and -q");
        }
        // Angular velocity continuous: no sample-to-sample change above 4 % of its peak (8 %
        // for the orientation as taught, Acc_or 1: at constant tool speed the taught
        // quaternions' own ripple over the 1.1 mm zone spacing shows; see the closing note).
        let om: Vec<f64> = p
            .samples()
            .iter()
            .map(|s| s.angular_velocity_deg_s)
            .collect();
        let peak = om.iter().copied().fold(0.0, f64::max);
        let step = om
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max);
        let allowed = if acc_or == 1.0 { 0.08 } else { 0.04 };
        assert!(
            step < allowed * peak,
            "acc_or {acc_or}: step {step} of peak {peak}"
        );
    }
    // Lower Acc_or spreads the turn: the peak angular velocity and acceleration fall.
    let peaks: Vec<(f64, f64)> = [1.0, 0.6, 0.3, 0.1]
        .iter()
        .map(|a| {
            let p = hood_plan(&Params {
                acc_or: *a,
                ..Params::default()
            });
            let om: Vec<f64> = p
                .samples()
                .iter()
                .map(|s| s.angular_velocity_deg_s)
                .collect();
            let alpha = om
                .windows(2)
                .map(|w| (w[1] - w[0]).abs() / p.params().ts_s)
                .fold(0.0, f64::max);
            (p.metrics().max_angular_velocity_deg_s, alpha)
        })
        .collect();
    // The peak angular velocity falls at every step; the peak angular acceleration falls
    // from the taught orientation to any smoothing (below 0.6 it levels off near
    // 1000 deg/s^2, within 10 %).
    for w in peaks.windows(2) {
        assert!(w[1].0 < w[0].0 && w[1].1 < w[0].1 * 1.15, "{peaks:?}");
    }
    assert!(peaks[3].1 < 0.2 * peaks[0].1, "{peaks:?}");
}

#[test]
fn per_region_frequency_keeps_geometry_and_speed_continuity() {
    let base = Params {
        acc_pos: 0.4,
        acc_or: 0.6,
        ..Params::default()
    };
    let fast = hood_plan(&base);
    let slow_all = hood_plan(&Params {
        freq_hz: 10.0,
        ..base.clone()
    });
    for zone_hz in [10.0, 40.0] {
        let mixed = hood_plan(&Params {
            reorient_freq_hz: vec![zone_hz],
            ..base.clone()
        });
        let d = common::max_distance(&fast, &mixed).max(common::max_distance(&mixed, &fast));
        assert!(d < 0.5, "{zone_hz} Hz: paths {d} mm apart");
        let zone_speed = mixed
            .samples()
            .iter()
            .filter(|s| s.region == Region::Reorient)
            .map(|s| s.speed_m_s)
            .fold(f64::INFINITY, f64::min);
        let expect = fast.metrics().cruise_velocity_m_s * zone_hz / 100.0;
        assert!(
            (zone_speed / expect - 1.0).abs() < 0.05,
            "zone at {zone_speed} m/s, expected {expect}"
        );
        let dv = fast.metrics().cruise_velocity_m_s - expect;
        let bound = common::max_speed_step(&fast).max(common::max_speed_step(&slow_all))
            + dv * zone_hz * base.ts_s;
        let step = common::max_speed_step(&mixed);
        assert!(
            step <= bound,
            "{zone_hz} Hz: speed step {step} above {bound}"
        );
        assert!(mixed.metrics().total_time_s > fast.metrics().total_time_s);
    }
}

#[test]
fn abscissa_low_pass_softens_the_zone_edges_and_keeps_the_path() {
    let base = Params {
        acc_pos: 0.4,
        acc_or: 0.6,
        reorient_freq_hz: vec![20.0],
        ..Params::default()
    };
    let plain = hood_plan(&base);
    let smooth = hood_plan(&Params {
        abscissa_smoothing_s: 0.6,
        ..base.clone()
    });
    let d = common::max_distance(&plain, &smooth);
    assert!(d < 0.05, "the path moved {d} mm");
    assert!(
        smooth.samples().len() >= plain.samples().len()
            && smooth.metrics().total_time_s < plain.metrics().total_time_s + 0.7
    );
    assert_eq!(smooth.samples()[0].pos_mm, plain.samples()[0].pos_mm);
    assert_eq!(
        smooth.samples().last().unwrap().pos_mm,
        plain.samples().last().unwrap().pos_mm
    );
    let (a, b) = (
        common::max_speed_step(&plain),
        common::max_speed_step(&smooth),
    );
    assert!(b < a, "speed steps {a} -> {b}");
}
