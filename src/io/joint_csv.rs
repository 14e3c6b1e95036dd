//! The joint CSV: `t_s,a1_deg,..,a6_deg,reachable`, one row a trajectory sample (the rows
//! of the trajectory CSV), in the controller's axis conventions (`assets/nj130-2.6.toml`).
//! A sample out of the robot's reach has no joint values: its cells are empty and its
//! `reachable` 0, never a pose the robot would not take.

use crate::planner::Plan;
use crate::robot::JointPath;

/// The header line's fields.
pub const HEADER: [&str; 8] = [
    "t_s",
    "a1_deg",
    "a2_deg",
    "a3_deg",
    "a4_deg",
    "a5_deg",
    "a6_deg",
    "reachable",
];

/// The whole file, written into `out` row by row; `joints` must be the joint path of
/// `plan`.
pub fn write_to(
    plan: &Plan,
    joints: &JointPath,
    out: &mut dyn std::io::Write,
) -> Result<(), csv::Error> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record(HEADER)?;
    for ((s, q), ok) in plan.samples().iter().zip(&joints.q).zip(&joints.reachable) {
        let mut row = Vec::with_capacity(HEADER.len());
        row.push(format!("{:.4}", s.t_s));
        if *ok {
            row.extend(q.iter().map(|a| format!("{:.6}", a.to_degrees())));
        } else {
            row.extend(std::iter::repeat_n(String::new(), 6));
        }
        row.push(u8::from(*ok).to_string());
        w.write_record(&row)?;
    }
    w.flush()?;
    Ok(())
}
