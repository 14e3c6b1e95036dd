//! The joint CSV: `t_s,a1_deg,..,a6_deg`, one row a trajectory sample (the rows of the
//! trajectory CSV), in the controller's axis conventions (`assets/nj130-2.6.toml`).

use crate::planner::Plan;
use crate::robot::JointPath;

/// The header line's fields.
pub const HEADER: [&str; 7] = [
    "t_s", "a1_deg", "a2_deg", "a3_deg", "a4_deg", "a5_deg", "a6_deg",
];

/// The whole file as bytes; `joints` must be the joint path of `plan`.
pub fn to_bytes(plan: &Plan, joints: &JointPath) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::with_capacity(plan.samples().len() * 80));
    w.write_record(HEADER)?;
    for (s, q) in plan.samples().iter().zip(&joints.q) {
        let mut row = Vec::with_capacity(7);
        row.push(format!("{:.4}", s.t_s));
        row.extend(q.iter().map(|a| format!("{:.6}", a.to_degrees())));
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}
