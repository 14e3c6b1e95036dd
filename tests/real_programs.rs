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
