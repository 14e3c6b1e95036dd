//! `pathtune moni-info`: a decoded moni log in words.

use crate::io::moni::{self, MoniLog};

/// `text` with what a terminal would act on escaped: control characters (an ESC, a CR, a
/// line feed in a header's name forged a "checksum: OK" line) as `\xNN`, and a backslash
/// doubled.
pub fn printable(text: &str) -> String {
    text.chars()
        .map(|c| match c {
            '\\' => "\\\\".to_string(),
            c if c.is_control() => format!("\\x{:02x}", c as u32),
            c => c.to_string(),
        })
        .collect()
}

/// Header, checksum verdict and a summary of the records.
pub fn describe(name: &str, bytes: &[u8], log: &MoniLog) -> String {
    let mut out = format!("{name}: C5G moni log, {} bytes\n", bytes.len());
    out += &format!(
        "  preamble: period {} ms, axis mask {}, mode {}, decimation {}, version {}\n",
        log.period_ms, log.axis_mask, log.mode, log.decimation, log.version
    );
    out += &format!("  header versions: {:?}\n", log.versions);
    out += &format!(
        "  date {:02}/{:02}/{:04}, start {:02}:{:02}:{:02}.{:02}, stop {:02}:{:02}:{:02}.{:02}\n",
        log.date[0],
        log.date[1],
        2000 + log.date[2] as u32,
        log.start_time[0],
        log.start_time[1],
        log.start_time[2],
        log.start_time[3],
        log.stop_time[0],
        log.stop_time[1],
        log.stop_time[2],
        log.stop_time[3]
    );
    for (label, (p, cfg)) in ["BASE", "UFRAME", "TOOL", "POS_INI", "POS_FIN"]
        .iter()
        .zip(&log.positions)
    {
        let v = p.values();
        out += &format!(
            "  {label:<8} x {:.3} y {:.3} z {:.3} mm, ZYZ {:.3} {:.3} {:.3} deg, config {cfg}\n",
            v[0], v[1], v[2], v[3], v[4], v[5]
        );
    }
    out += &format!(
        "  speeds: start {:.4}, max {:.4}, end {:.4} m/s\n",
        log.start_speed_m_s, log.max_speed_m_s, log.end_speed_m_s
    );
    out += &format!("  robot: {}\n", printable(&log.robot_name));
    let verdict = if moni::has_pathtune_checksum(bytes, log) {
        "matches pathtune's checksum (wrapping u32 sum of the record bytes; the controller's own function is not published)"
    } else {
        "does not match pathtune's checksum (not written by pathtune, or altered; the controller's function is not published)"
    };
    out += &format!("  checksum: {:#010x} {verdict}\n", log.checksum as u32);
    let n = log.records.len();
    let step_ms = f64::from(log.period_ms) * f64::from(log.decimation.max(1));
    out += &format!(
        "  records: {n}, duration {:.3} s, one every {} ms (period {} ms x decimation {})\n",
        // From the first record to the last, as the plan's total time counts its samples.
        n.saturating_sub(1) as f64 * step_ms / 1000.0,
        step_ms,
        log.period_ms,
        log.decimation
    );
    if let (Some(first), Some(last)) = (log.records.first(), log.records.last()) {
        let (lo, hi) = log
            .records
            .iter()
            .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), r| {
                (lo.min(r.speed_m_s), hi.max(r.speed_m_s))
            });
        out += &format!("  speed range: {lo:.4} .. {hi:.4} m/s\n");
        for (label, r) in [("first", first), ("last", last)] {
            out += &format!(
                "  {label} pose: x {:.3} y {:.3} z {:.3} mm, angles {:.4} {:.4} {:.4} {}\n",
                r.xyz_mm[0],
                r.xyz_mm[1],
                r.xyz_mm[2],
                r.angles[0],
                r.angles[1],
                r.angles[2],
                "(as stored: rad by default, deg if written with --record-angles deg)"
            );
        }
    }
    out
}
