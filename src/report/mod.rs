//! The metrics as the thesis's tables 3.5 and 3.7 (text) and as the metrics JSON (docs/files.md, "Outputs").

use crate::planner::{Metrics, Params, Plan};
use crate::recorded::{Comparison, Recorded};
use crate::robot::JointMetrics;
use crate::words::bounded;

pub mod zones;

/// Label of the wall-time row (the only figure that differs between two identical plans).
pub const PLAN_TIME_ROW: &str = "Plan time [ms]";

/// One figure of the table: label with unit, value, how to print it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    pub label: &'static str,
    pub value: f64,
    /// Decimals; `None` prints in scientific notation.
    pub decimals: Option<usize>,
}

impl Row {
    pub fn format(&self, value: f64) -> String {
        match self.decimals {
            Some(d) => format!("{value:.d$}"),
            None => format!("{value:.2e}"),
        }
    }
}

/// The figures of tables 3.5 and 3.7, and a few more, in display order.
pub fn rows(m: &Metrics) -> Vec<Row> {
    let r = |label, value, decimals| Row {
        label,
        value,
        decimals,
    };
    vec![
        r("Total time [s]", m.total_time_s, Some(2)),
        r("Max error [mm]", m.max_path_error_mm, Some(4)),
        r(
            "Max error, technological [mm]",
            m.max_path_error_tech_mm,
            Some(4),
        ),
        r(
            "Deviation from program [mm]",
            m.max_program_deviation_mm,
            Some(4),
        ),
        r("Process speed [m/s]", m.process_speed_m_s, Some(4)),
        r(
            "Cruise velocity (median) [m/s]",
            m.cruise_velocity_m_s,
            Some(4),
        ),
        r("Max velocity [m/s]", m.max_velocity_m_s, Some(4)),
        r(
            "Max velocity, technological [m/s]",
            m.max_velocity_tech_m_s,
            Some(4),
        ),
        r("Max acceleration [m/s^2]", m.max_acceleration_m_s2, Some(3)),
        r("Max jerk [m/s^3]", m.max_jerk_m_s3, Some(1)),
        r("Max unit-quaternion error", m.max_quat_norm_error, None),
        r(
            "Max angular velocity [deg/s]",
            m.max_angular_velocity_deg_s,
            Some(1),
        ),
        r("Path length [mm]", m.path_length_mm, Some(1)),
        r("Samples", m.samples as f64, Some(0)),
        r("n_samp", m.n_samp as f64, Some(0)),
        r("Resampled points", m.resampled_points as f64, Some(0)),
        r(
            "Via-points out of tolerance",
            m.via_points_out_of_tolerance as f64,
            Some(0),
        ),
        r("Corner slow-downs", m.corner_slowdown_count as f64, Some(0)),
        r("Time lost at corners [s]", m.corner_time_lost_s, Some(3)),
        r(PLAN_TIME_ROW, m.plan_ms, Some(2)),
    ]
}

/// The table, with the parameters that made it on top.
pub fn table(part: &str, params: &Params, m: &Metrics) -> String {
    let speed = match params.speed_mm_s {
        Some(v) => format!("Speed {} mm/s", bounded(v)),
        None => format!("Velocity {}", bounded(params.velocity)),
    };
    let mut out = format!(
        "{part}: {speed} Acc_pos {} Acc_or {} F {} Hz{} Ts {} s{}\n",
        params.acc_pos,
        params.acc_or,
        params.freq_hz,
        if params.reorient_freq_hz.is_empty() {
            String::new()
        } else {
            format!(" (re-orientation {:?} Hz)", params.reorient_freq_hz)
        },
        params.ts_s,
        if params.raw { " raw" } else { "" }
    );
    let rows = rows(m);
    let width = rows.iter().map(|r| r.label.len()).max().unwrap_or(0);
    for row in rows {
        out.push_str(&format!(
            "  {:<width$}  {:>12}\n",
            row.label,
            row.format(row.value)
        ));
    }
    out
}

/// One corner slow-down as the table, the JSON and the window give it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CornerRow {
    /// The via-points around it, 0-based, first and last.
    #[serde(skip)]
    pub via: (usize, usize),
    /// Their lines in the part's file (1-based; 0 for the embedded hood's lines unknown).
    pub via_lines: [usize; 2],
    pub from_s: f64,
    pub to_s: f64,
    pub lowest_speed_m_s: f64,
    pub time_lost_s: f64,
}

/// The plan's corner slow-downs, each with the via-points around it (`line` gives a
/// via-point's line in the file).
pub fn corner_rows(plan: &Plan, line: &dyn Fn(usize) -> usize) -> Vec<CornerRow> {
    plan.corner_slowdowns()
        .map(|d| {
            let (a, b) = plan.via_span(plan.sample_at_time(d.from_s), plan.sample_at_time(d.to_s));
            CornerRow {
                via: (a, b),
                via_lines: [line(a), line(b)],
                from_s: d.from_s,
                to_s: d.to_s,
                lowest_speed_m_s: d.lowest_mm_s / 1000.0,
                time_lost_s: d.lost_s,
            }
        })
        .collect()
}

/// The corner slow-downs as lines under the table: at most `shown`, then how many more.
pub fn corner_lines(rows: &[CornerRow], shown: usize) -> String {
    if rows.is_empty() {
        return String::new();
    }
    let mut out = format!(
        "Corners slowed for the tool's acceleration: {}\n",
        crate::words::counted(rows.len(), "corner")
    );
    for r in rows.iter().take(shown) {
        out += &format!(
            "  via-point lines {}-{}: {:.1} mm/s lowest, {:.3} s lost (t = {:.2}-{:.2} s)\n",
            r.via_lines[0],
            r.via_lines[1],
            r.lowest_speed_m_s * 1000.0,
            r.time_lost_s,
            r.from_s,
            r.to_s
        );
    }
    if rows.len() > shown {
        out += &format!("  ... and {} more\n", rows.len() - shown);
    }
    out
}

/// The stretches where the path passes farther from the program than its tolerance (or a
/// via-point's larger blend) allows, at most `shown` of them, with their via-point lines.
pub fn off_program_lines(plan: &Plan, line: &dyn Fn(usize) -> usize, shown: usize) -> String {
    let off = plan.off_program();
    if off.is_empty() {
        return String::new();
    }
    let tol = plan.params().tolerance_mm;
    let mut out = format!(
        "Off the program's lines, arcs and spline by more than the tolerance ({tol} mm): {}\n",
        crate::words::counted(off.len(), "stretch")
    );
    let t = |k: usize| plan.samples()[k].t_s;
    for o in off.iter().take(shown) {
        out += &format!(
            "  via-point lines {}-{}: {:.3} mm at t = {:.3} s ({:.3}-{:.3} s)\n",
            line(o.via),
            line(o.via + 1),
            o.max_mm,
            t(o.at),
            t(o.first),
            t(o.last)
        );
    }
    if off.len() > shown {
        out += &format!("  ... and {} more\n", off.len() - shown);
    }
    out
}

/// The metrics JSON: one flat object, with the corner slow-downs (`corner_slowdowns`), the
/// joint-space figures and the comparison with a recorded log when there are some.
pub fn json(
    m: &Metrics,
    corners: &[CornerRow],
    joints: Option<&JointMetrics>,
    recorded: Option<&Comparison>,
) -> String {
    let mut value = serde_json::to_value(m).unwrap_or_default();
    let extras = [
        Some(serde_json::json!({ "corner_slowdowns": corners })),
        joints.and_then(|j| serde_json::to_value(j).ok()),
        recorded.and_then(|c| serde_json::to_value(c).ok()),
    ];
    if let serde_json::Value::Object(map) = &mut value {
        for extra in extras.into_iter().flatten() {
            if let serde_json::Value::Object(extra) = extra {
                map.extend(extra);
            }
        }
    }
    // Serialising plain numbers cannot fail; keep a fallback rather than a panic.
    serde_json::to_string_pretty(&value).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
        + "\n"
}

/// The joint-space rows of the table.
pub fn joint_table(robot: &str, j: &JointMetrics, ts_s: f64) -> String {
    let mut out = format!("{robot}: joint space\n");
    let axes: Vec<String> = j
        .max_joint_speed_ratio_per_axis
        .iter()
        .map(|r| format!("{:.0}%", r * 100.0))
        .collect();
    out += &format!("  Max joint speed / limit (axes 1-6)  {}\n", axes.join(" "));
    out += &if j.worst_axis == 0 {
        "  Worst: none (no sample is reachable)\n".to_string()
    } else {
        format!(
            "  Worst: axis {} at {:.0}% of its speed limit, t = {:.2} s\n",
            j.worst_axis,
            j.max_joint_speed_ratio * 100.0,
            j.worst_sample as f64 * ts_s
        )
    };
    out += &format!(
        "  Max joint acceleration / limit      {:.0}%\n",
        j.max_joint_accel_ratio * 100.0
    );
    let jerks: Vec<String> = j
        .max_joint_jerk_ratio_per_axis
        .iter()
        .map(|r| format!("{:.0}%", r * 100.0))
        .collect();
    out += &format!(
        "  Max joint jerk / limit (axes 1-6)   {}\n",
        jerks.join(" ")
    );
    out += &format!(
        "  Samples over a joint limit          {}",
        j.joint_limit_violations
    );
    out += &match j.first_violation {
        Some((k, 0)) => format!(
            " (first: sample {k}, t = {:.3} s, unreachable)\n",
            k as f64 * ts_s
        ),
        Some((k, a)) => format!(
            " (first: sample {k}, t = {:.3} s, axis {a})\n",
            k as f64 * ts_s
        ),
        None => "\n".into(),
    };
    out += &format!(
        "  Wrist-singular samples (axis 5 ~ 0) {}\n",
        j.wrist_singular_samples
    );
    match j.first_unreachable_sample {
        Some(k) => {
            out += &format!(
                "  Unreachable samples                 {} (first: sample {k}, t = {:.3} s)\n",
                j.unreachable_samples,
                k as f64 * ts_s
            )
        }
        None => out += "  Unreachable samples                 0\n",
    }
    if let (Some(b), Some(r)) = (j.time_optimal_bound_s, j.time_optimal_ratio) {
        let note = if r < 1.0 {
            ": faster than the bound, so over a limit"
        } else {
            ""
        };
        out += &format!(
            "  Time-optimal bound                  {b:.2} s (the plan takes {r:.3} times it{note})\n"
        );
        for (z, over) in j.zone_time_over_bound_s.iter().enumerate() {
            out += &format!("    zone {}: {}\n", z + 1, zone_over_bound(*over));
        }
    }
    out
}

/// A zone's time over the bound, in words: under it (by more than the grid's rounding)
/// only where the plan breaks a limit there.
pub fn zone_over_bound(over_s: f64) -> String {
    if over_s < -0.005 {
        format!(
            "{:.2} s under the bound across it: over a limit there",
            -over_s
        )
    } else {
        format!("{:.2} s over the bound across it", over_s.max(0.0))
    }
}

/// Each axis outside its range, one line each: how far, where (time and via-point lines)
/// and what to do. A range is broken by where the part is, not by how fast it is run.
pub fn range_lines(j: &JointMetrics, plan: &Plan, line: &dyn Fn(usize) -> usize) -> String {
    let ts = plan.params().ts_s;
    j.range_breaches
        .iter()
        .map(|b| {
            let (first, last) = plan.via_span(b.first_sample, b.last_sample);
            format!(
                "  Axis {} outside its range: {:.1} deg, outside {}..{} deg, t = {:.2}-{:.2} s \
                 (via-point lines {}-{}, {}): the part must move (--place auto)\n",
                b.axis,
                b.worst_deg,
                bounded(b.min_deg),
                bounded(b.max_deg),
                b.first_sample as f64 * ts,
                b.last_sample as f64 * ts,
                line(first),
                line(last),
                crate::words::counted(b.samples, "sample")
            )
        })
        .collect()
}

/// A warning for each process speed the tool never reaches on the technological path
/// within its own stretch (the first, `--speed`'s or the thesis's cruise, and each a
/// `speed_mm_s` column sets from a via-point on), saying what to change: the speed asked
/// where it was asked in mm/s, `--speed` where the thesis's Velocity set it.
pub fn unreached_speeds(plan: &Plan, column: bool) -> Vec<String> {
    let speeds = plan.process_speeds();
    let samples = plan.samples();
    let params = plan.params();
    let mut out = Vec::new();
    for (i, (from, asked)) in speeds.iter().enumerate() {
        let to = speeds.get(i + 1).map_or(f64::INFINITY, |(t, _)| *t);
        let most = samples
            .iter()
            .filter(|s| s.region == crate::planner::Region::Tech && s.t_s >= *from && s.t_s < to)
            .fold(0.0_f64, |m, s| m.max(s.speed_m_s));
        if *asked <= 0.0 || most >= 0.99 * asked {
            continue;
        }
        let how = if i > 0 || (column && params.speed_mm_s.is_none()) {
            "lower the part's speed_mm_s there or raise --max-tool-accel"
        } else if params.speed_mm_s.is_some() {
            "lower --speed or raise --max-tool-accel"
        } else {
            "the thesis's Velocity sets it from the closest pair of via-points: ask a speed in \
             mm/s with --speed"
        };
        let stretch = if speeds.len() > 1 {
            format!(" asked from t = {from:.2} s")
        } else {
            String::new()
        };
        out.push(format!(
            "the tool never reaches the process speed {:.4} m/s{stretch} (at most {:.4} m/s on \
             the technological path there): the stretch is too short for it within the \
             tool's acceleration; {how}",
            asked, most
        ));
    }
    out
}

/// The comparison with a recorded log as (label, value) rows, for the table and the window.
pub fn recorded_rows(c: &Comparison) -> Vec<(&'static str, String)> {
    // Rounded first, here and below: no "-0.000" for what is zero to the digits shown.
    let [x, y, z] = c.recorded_offset_mm.map(|v| (v * 1e3).round() / 1e3 + 0.0);
    vec![
        (
            "Time lag behind the plan [s]",
            format!("{:.4}", (c.recorded_time_lag_s * 1e4).round() / 1e4 + 0.0),
        ),
        (
            "Max deviation [mm]",
            format!("{:.3}", c.recorded_max_deviation_mm),
        ),
        (
            "RMS deviation [mm]",
            format!("{:.3}", c.recorded_rms_deviation_mm),
        ),
        ("Mean offset x y z [mm]", format!("{x:.3} {y:.3} {z:.3}")),
        (
            "Max speed error [m/s]",
            format!("{:.4}", c.recorded_max_speed_error_m_s),
        ),
    ]
}

/// The rows of the comparison with a recorded log.
pub fn recorded_table(r: &Recorded, c: &Comparison) -> String {
    let mut out = format!(
        "{}: recorded log, {} records compared\n",
        r.name, c.recorded_samples
    );
    if r.foreign_checksum {
        out += "  (its checksum is not pathtune's: the controller's own, not checked)\n";
    }
    for (label, value) in recorded_rows(c) {
        out += &format!("  {label:<34}  {value}\n");
    }
    out
}
