//! The process speed asked in mm/s: from the command line on the hood, a sparse raster and
//! a hatch; against the thesis's Velocity; changed from a via-point on by a `speed_mm_s`
//! column, continuous within the tool's acceleration.

mod common;

use common::pathtune;
use pathtune::planner::{DepartureKind, Params, Region, plan};

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The value of a table row of `pathtune plan`'s output.
fn row(out: &str, label: &str) -> f64 {
    let line = out
        .lines()
        .find(|l| l.trim_start().starts_with(label))
        .unwrap_or_else(|| panic!("no row {label} in\n{out}"));
    line.split_whitespace().last().unwrap().parse().unwrap()
}

#[test]
fn speed_150_is_held_on_the_hood_a_sparse_raster_and_a_hatch() {
    let dir = tempfile::tempdir().unwrap();
    // A seeded sparse raster written as a user's file would be, and the wire-arc zig-zag
    // of tests/programs (110 mm passes, 5.2 mm step-overs).
    let raster = common::programs::program(0, 7, 150.0, 12.0);
    let p = dir.path().join("raster.csv");
    std::fs::write(&p, raster.to_csv()).unwrap();
    let hatch = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/programs/gcode_waam_zigzag.csv");
    let files = [None, Some(p), Some(hatch)];
    for file in &files {
        let mut args = vec!["plan", "--speed", "150"];
        if let Some(p) = file {
            args.extend(["--points", p.to_str().unwrap()]);
        }
        let o = pathtune(&args);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let out = String::from_utf8_lossy(&o.stdout);
        assert_eq!(row(&out, "Process speed [m/s]"), 0.15, "{out}");
        let cruise = row(&out, "Cruise velocity (median) [m/s]");
        assert!(
            (cruise / 0.15 - 1.0).abs() <= 0.005,
            "{file:?}: {cruise}\n{out}"
        );
        assert!(row(&out, "Max acceleration [m/s^2]") <= 2.0, "{out}");
        assert!(out.contains("Speed 150 mm/s"), "{out}");
    }
}

#[test]
fn the_speed_does_not_follow_the_via_points_spacing_where_velocity_did() {
    // One seam sampled twice as densely: the thesis's Velocity runs it at another speed, a
    // speed in mm/s runs both alike.
    let seam = |step: f64| {
        let text: String = std::iter::once("x,y,z,qw,qx,qy,qz\n".to_string())
            .chain((0..=(600.0 / step) as usize).map(|i| {
                let x = i as f64 * step;
                format!("{x},{},0,0,1,0,0\n", 40.0 * (x / 200.0).sin())
            }))
            .collect();
        pathtune::io::points_csv::parse("seam.csv", text.as_bytes(), Default::default()).unwrap()
    };
    let (sparse, dense) = (seam(20.0), seam(10.0));
    let speed = |part: &pathtune::io::points_csv::LoadedPoints, params: &Params| {
        let p = plan(&part.via, params).unwrap();
        (
            p.metrics().process_speed_m_s,
            p.metrics().cruise_velocity_m_s,
        )
    };
    let thesis = Params::default();
    let (a, b) = (speed(&sparse, &thesis).0, speed(&dense, &thesis).0);
    // (3.28): n_samp and round(n_samp / Velocity) follow the spacing, about twice.
    assert!((a / b - 2.0).abs() < 0.1, "Velocity: {a} and {b}");
    let asked = Params {
        speed_mm_s: Some(120.0),
        ..Params::default()
    };
    for part in [&sparse, &dense] {
        let (asked, median) = speed(part, &asked);
        assert!(
            asked == 0.12 && (median - 0.120).abs() < 1e-6,
            "{asked} {median}"
        );
    }
    // Both asked is a bad command line: exit 2 naming the two.
    let o = pathtune(&["plan", "--speed", "120", "--velocity", "2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("'--speed <MM_S>' cannot be used with '--velocity"),
        "{}",
        stderr(&o)
    );
    let o = pathtune(&["plan", "--speed", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("speed_mm_s: 0 is outside its valid range 0.1..5000"));
}

#[test]
fn a_speed_column_changes_the_speed_from_its_via_point_on_within_the_tool_acceleration() {
    // A straight seam of 41 points 10 mm apart: 150 mm/s, 40 mm/s from point 11 (x = 100),
    // 150 again from point 31 (x = 300).
    let mut text = String::from("x,y,z,qw,qx,qy,qz,speed_mm_s\n");
    for i in 0..=40 {
        let speed = match i {
            0 => "150",
            10 => "40",
            30 => "150",
            _ => "",
        };
        text += &format!("{},0,0,0,1,0,0,{speed}\n", i * 10);
    }
    let part =
        pathtune::io::points_csv::parse("s.csv", text.as_bytes(), Default::default()).unwrap();
    let params = Params::default();
    let p = plan(&part.via, &params).unwrap();
    // Each sample at its section's speed away from the changes, the slow section slow all
    // along: the ramps lie on the faster side.
    let mut seen_slow = 0;
    for s in p.samples() {
        let x = s.pos_mm[0];
        if (100.0..=300.0).contains(&x) && s.t_s > 0.0 {
            // The via-point's arc on the curve, scaled to the cascade's: a few micrometres.
            assert!(
                s.speed_m_s <= 0.040 * 1.001,
                "{} m/s at x = {x}",
                s.speed_m_s
            );
            seen_slow += 1;
        }
        if s.region == Region::Tech && !p.departs_at(s.t_s) {
            let asked = p.process_speed_m_s(s.t_s);
            assert!(
                (s.speed_m_s / asked - 1.0).abs() < 0.01,
                "{} m/s at x = {x}, {asked} asked",
                s.speed_m_s
            );
        }
    }
    assert!(seen_slow > 1000);
    let changes = p
        .departures()
        .iter()
        .filter(|d| d.kind == DepartureKind::SpeedChange)
        .count();
    assert_eq!(changes, 2, "{:?}", p.departures());
    assert_eq!(p.process_speeds().len(), 3);
    // Continuous speed within the tool's acceleration.
    let a = p.metrics().max_acceleration_m_s2;
    assert!(a <= params.max_tool_accel_m_s2 * (1.0 + 1e-6), "{a}");
    let step = common::max_speed_step(&p);
    assert!(
        step <= params.max_tool_accel_m_s2 * params.ts_s * (1.0 + 1e-6),
        "{step}"
    );
}

#[test]
fn a_corner_near_an_end_is_reported_apart_from_the_start_and_stop_ramps() {
    // At 1000 mm/s with the zone at 10 Hz the hood's last corner ran on into the stop
    // ramp: "lines 57-73, 1.221 s lost (t = 3.93-6.33 s)", to the whole plan's end. (A
    // corner may lie inside a long end ramp; it ends where the ramp takes over.)
    let hood = pathtune::io::hood::hood().unwrap().via;
    let raster = common::programs::program(0, 4, 1000.0, 6.0).via;
    for (name, via, speed, zone_hz) in [
        ("hood", &hood, 1000.0, vec![10.0]),
        ("hood", &hood, 2000.0, vec![]),
        ("raster", &raster, 1000.0, vec![]),
    ] {
        let params = Params {
            speed_mm_s: Some(speed),
            reorient_freq_hz: zone_hz,
            ..Params::default()
        };
        let p = plan(via, &params).unwrap();
        let (total, ramp) = (p.metrics().total_time_s, p.end_ramp_s());
        assert!(
            p.corner_slowdowns().count() > 0,
            "{name} at {speed}: no corner"
        );
        for d in p.corner_slowdowns() {
            assert!(
                d.from_s > 0.1 * ramp && d.to_s < total - 0.1 * ramp,
                "{name} at {speed} mm/s: a corner at {:.2}-{:.2} s of {total:.2} s (end ramps {ramp:.2} s)",
                d.from_s,
                d.to_s
            );
        }
    }
}
