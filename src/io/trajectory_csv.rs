//! The trajectory CSV (docs/files.md, "Outputs"): `t_s,x_mm,y_mm,z_mm,qw,qx,qy,qz,speed_m_s,region`, one row
//! every Ts.

use crate::planner::Plan;

/// The header line's fields.
pub const HEADER: [&str; 10] = [
    "t_s",
    "x_mm",
    "y_mm",
    "z_mm",
    "qw",
    "qx",
    "qy",
    "qz",
    "speed_m_s",
    "region",
];

/// The whole file, written into `out` row by row (a long seam's file is hundreds of MB).
pub fn write_to(plan: &Plan, out: &mut dyn std::io::Write) -> Result<(), csv::Error> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record(HEADER)?;
    for s in plan.samples() {
        w.write_record([
            format!("{:.4}", s.t_s),
            format!("{:.6}", s.pos_mm[0]),
            format!("{:.6}", s.pos_mm[1]),
            format!("{:.6}", s.pos_mm[2]),
            format!("{:.12}", s.quat[0]),
            format!("{:.12}", s.quat[1]),
            format!("{:.12}", s.quat[2]),
            format!("{:.12}", s.quat[3]),
            format!("{:.6}", s.speed_m_s),
            s.region.as_str().to_string(),
        ])?;
    }
    w.flush()?;
    Ok(())
}
