//! The planner as a library: plan the embedded hood at 150 mm/s, check it on the NJ130's
//! joints, and print the figures. `cargo run --example plan_hood --no-default-features`
//! builds it without the window's stack.

// An example prints its figures; the lint is for the library.
#![allow(clippy::print_stdout)]

use pathtune::io::{hood, robot_file};
use pathtune::planner::{self, Params};
use pathtune::robot::joint_path;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let part = hood::hood()?;
    let params = Params {
        speed_mm_s: Some(150.0),
        ..Params::default()
    };
    let plan = planner::plan(&part.via, &params)?;
    let joints = joint_path::solve(&plan, &robot_file::nj130()?);
    let m = plan.metrics();
    println!(
        "{} samples, {:.2} s, median speed {:.4} m/s, path error {:.3} mm, joint speed {:.0} %",
        m.samples,
        m.total_time_s,
        m.cruise_velocity_m_s,
        m.max_path_error_mm,
        100.0 * joints.metrics.max_joint_speed_ratio
    );
    Ok(())
}
