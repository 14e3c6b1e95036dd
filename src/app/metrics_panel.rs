//! The live figures of tables 3.5 and 3.7, with the change against a pinned baseline.

use egui::{Color32, RichText};

use crate::planner::Metrics;
use crate::report;

/// The metrics grid; `baseline` adds a column of differences; `timing` shows the plan's wall
/// time (off in headless renders, whose pictures are compared pixel by pixel).
pub fn metrics_ui(ui: &mut egui::Ui, current: &Metrics, baseline: Option<&Metrics>, timing: bool) {
    let keep = |rows: Vec<report::Row>| -> Vec<report::Row> {
        rows.into_iter()
            .filter(|r| timing || r.label != report::PLAN_TIME_ROW)
            .collect()
    };
    let rows = keep(report::rows(current));
    let base_rows = baseline.map(|b| keep(report::rows(b)));
    egui::Grid::new("metrics")
        .num_columns(3)
        .striped(true)
        .spacing([8.0, 3.0])
        .show(ui, |ui| {
            for (i, row) in rows.iter().enumerate() {
                ui.label(row.label);
                ui.label(RichText::new(row.format(row.value)).monospace());
                match base_rows.as_ref().map(|b| b[i]) {
                    Some(b) => {
                        let d = row.value - b.value;
                        let text = match d {
                            0.0 => "=".to_string(),
                            d if d > 0.0 => format!("+{}", row.format(d)),
                            d => row.format(d),
                        };
                        let colour = if d == 0.0 {
                            Color32::GRAY
                        } else {
                            Color32::from_rgb(120, 190, 255)
                        };
                        ui.label(RichText::new(text).monospace().color(colour));
                    }
                    None => {
                        ui.label("");
                    }
                }
                ui.end_row();
            }
        });
}

/// The corners slowed for the tool's acceleration (drawn on the path as a magenta band):
/// their via-point lines, lowest speed and time lost, folded when there are many.
pub fn corners_ui(ui: &mut egui::Ui, corners: &[report::CornerRow]) {
    if corners.is_empty() {
        return;
    }
    let title = format!(
        "Corner slow-downs: {}",
        crate::words::counted(corners.len(), "corner")
    );
    egui::CollapsingHeader::new(title)
        .default_open(corners.len() <= 6)
        .show(ui, |ui| {
            egui::Grid::new("corners")
                .num_columns(3)
                .striped(true)
                .spacing([8.0, 2.0])
                .show(ui, |ui| {
                    ui.label(RichText::new("lines").small());
                    ui.label(RichText::new("lowest").small());
                    ui.label(RichText::new("lost").small());
                    ui.end_row();
                    for c in corners.iter().take(MAX_CORNER_ROWS) {
                        ui.label(format!("{}-{}", c.via_lines[0], c.via_lines[1]));
                        ui.label(
                            RichText::new(format!("{:.1} mm/s", c.lowest_speed_m_s * 1000.0))
                                .monospace(),
                        );
                        ui.label(RichText::new(format!("{:.3} s", c.time_lost_s)).monospace());
                        ui.end_row();
                    }
                });
            if corners.len() > MAX_CORNER_ROWS {
                ui.label(format!("... and {} more", corners.len() - MAX_CORNER_ROWS));
            }
        });
}

/// The stretches farther from the program than it allows (drawn on the path as a red
/// band): their via-point lines, largest deviation and time; `line` gives a via-point's
/// line in the part's file.
pub fn off_program_ui(
    ui: &mut egui::Ui,
    plan: &crate::planner::Plan,
    line: &dyn Fn(usize) -> usize,
) {
    let off = plan.off_program();
    if off.is_empty() {
        return;
    }
    let title = format!(
        "Off the program: {}",
        crate::words::counted(off.len(), "stretch")
    );
    let t = |k: usize| plan.samples()[k].t_s;
    egui::CollapsingHeader::new(RichText::new(title).color(super::scene::VIOLATION_COLOUR))
        .default_open(off.len() <= 6)
        .show(ui, |ui| {
            egui::Grid::new("off program")
                .num_columns(3)
                .striped(true)
                .spacing([8.0, 2.0])
                .show(ui, |ui| {
                    ui.label(RichText::new("lines").small());
                    ui.label(RichText::new("deviation").small());
                    ui.label(RichText::new("at").small());
                    ui.end_row();
                    for o in off.iter().take(MAX_CORNER_ROWS) {
                        ui.label(format!("{}-{}", line(o.via), line(o.via + 1)));
                        ui.label(RichText::new(format!("{:.3} mm", o.max_mm)).monospace());
                        ui.label(RichText::new(format!("{:.2} s", t(o.at))).monospace());
                        ui.end_row();
                    }
                });
            if off.len() > MAX_CORNER_ROWS {
                ui.label(format!("... and {} more", off.len() - MAX_CORNER_ROWS));
            }
        });
}

/// The most corner slow-downs listed in the panel.
pub const MAX_CORNER_ROWS: usize = 40;

/// The joint-space figures: speed and acceleration use, violations, reachability.
pub fn joints_ui(ui: &mut egui::Ui, j: &crate::robot::JointMetrics, ts_s: f64) {
    egui::Grid::new("joint_metrics")
        .num_columns(2)
        .striped(true)
        .spacing([8.0, 3.0])
        .show(ui, |ui| {
            let speed = if j.worst_axis == 0 {
                "no reachable sample".to_string()
            } else {
                format!(
                    "{:.0}% (axis {})",
                    100.0 * j.max_joint_speed_ratio,
                    j.worst_axis
                )
            };
            flagged_row(
                ui,
                "Max joint speed / limit",
                speed,
                j.max_joint_speed_ratio > 1.0,
            );
            flagged_row(
                ui,
                "Max joint accel. / limit",
                format!("{:.0}%", 100.0 * j.max_joint_accel_ratio),
                j.max_joint_accel_ratio > 1.0,
            );
            flagged_row(
                ui,
                "Max joint jerk / limit",
                format!("{:.0}%", 100.0 * j.max_joint_jerk_ratio),
                j.max_joint_jerk_ratio > 1.0,
            );
            let first = j.first_violation.map_or(String::new(), |(k, _)| {
                format!(" (from {:.2} s)", k as f64 * ts_s)
            });
            flagged_row(
                ui,
                "Samples over a limit",
                format!("{}{first}", j.joint_limit_violations),
                j.joint_limit_violations > 0,
            );
            flagged_row(
                ui,
                "Unreachable samples",
                j.unreachable_samples.to_string(),
                j.unreachable_samples > 0,
            );
            bound_rows(ui, j);
            flagged_row(
                ui,
                "Wrist-singular samples",
                j.wrist_singular_samples.to_string(),
                j.wrist_singular_samples > 0,
            );
            breach_rows(ui, j, ts_s);
        });
}

/// One row of a grid: its label and its value in monospace, red when `bad`.
fn flagged_row(ui: &mut egui::Ui, label: &str, value: String, bad: bool) {
    ui.label(label);
    let text = RichText::new(value).monospace();
    ui.label(if bad {
        text.color(Color32::from_rgb(255, 90, 90))
    } else {
        text
    });
    ui.end_row();
}

/// The time-optimal bound and, a row a zone, the plan's time over it across the zone.
fn bound_rows(ui: &mut egui::Ui, j: &crate::robot::JointMetrics) {
    let (Some(b), Some(r)) = (j.time_optimal_bound_s, j.time_optimal_ratio) else {
        return;
    };
    ui.label("Time-optimal bound")
        .on_hover_text("The least cycle time along this path within the joints' speed and acceleration limits, the process speed and the tool's acceleration (TOPP-RA); the plan's time over it");
    ui.label(RichText::new(format!("{b:.2} s (plan {r:.3}x)")).monospace());
    ui.end_row();
    for (z, over) in j.zone_time_over_bound_s.iter().enumerate() {
        ui.label(format!("  zone {}", z + 1))
            .on_hover_text("The plan's time across the zone over the bound's across it: what slowing the zone whole costs");
        // Short, so that the panel keeps its width: the words are the hover's.
        let words = crate::report::zone_over_bound(*over);
        let text = if *over < -0.005 {
            format!("under by {:.2} s", -over)
        } else {
            words.replace(" across it", "")
        };
        ui.label(RichText::new(text).monospace())
            .on_hover_text(words);
        ui.end_row();
    }
}

/// Two short rows a joint range breach: one long row widened the panel past the window,
/// and the panels laid out after it with it.
fn breach_rows(ui: &mut egui::Ui, j: &crate::robot::JointMetrics, ts_s: f64) {
    for b in &j.range_breaches {
        let range = format!(
            "{:.1}° ({}..{})",
            b.worst_deg,
            crate::words::bounded(b.min_deg),
            crate::words::bounded(b.max_deg),
        );
        flagged_row(ui, &format!("Axis {} out of range", b.axis), range, true);
        let when = format!(
            "{:.2}-{:.2} s",
            b.first_sample as f64 * ts_s,
            b.last_sample as f64 * ts_s
        );
        flagged_row(ui, "", when, true);
    }
}

/// The recorded log against the plan: lag, deviation, offset, speed error.
pub fn recorded_ui(
    ui: &mut egui::Ui,
    r: &crate::recorded::Recorded,
    c: &crate::recorded::Comparison,
) {
    egui::Grid::new("recorded_metrics")
        .num_columns(2)
        .striped(true)
        .spacing([8.0, 3.0])
        .show(ui, |ui| {
            for (label, value) in report::recorded_rows(c) {
                ui.label(label);
                ui.label(RichText::new(value).monospace());
                ui.end_row();
            }
        });
    ui.label(RichText::new(format!("{} records compared", c.recorded_samples)).small());
    if r.foreign_checksum {
        ui.label(RichText::new("checksum: the controller's own (not checked)").small());
    }
}
