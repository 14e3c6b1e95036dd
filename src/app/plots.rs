//! The bottom panel's plots (egui_plot), each with axis names and units. Hovering one returns
//! the sample under the pointer, which the 3-D view marks.

use std::cell::RefCell;
use std::collections::HashMap;

use egui::Color32;
use egui_plot::{HLine, Legend, Line, Plot, PlotPoints, PlotUi, VLine};

use super::settings::PlotTab;
use super::shown::Shown;
use crate::planner::Plan;
use crate::recorded::Comparison;
use crate::robot::JointPath;

/// Most points drawn a line.
pub const MAX_PLOT_POINTS: usize = 2500;

const CHANNEL_COLOURS: [Color32; 4] = [
    Color32::from_rgb(90, 160, 255),
    Color32::from_rgb(255, 120, 80),
    Color32::from_rgb(110, 210, 110),
    Color32::from_rgb(230, 200, 60),
];

fn stride(n: usize) -> usize {
    n.div_ceil(MAX_PLOT_POINTS).max(1)
}

/// The points `[x(k), y(k)]` of samples `0..n`, at most [`MAX_PLOT_POINTS`]: all of them, or
/// the lowest and the highest of each run of consecutive samples, in order. A one-sample
/// peak (a joint's speed over its limit for 2 ms) stays on the plot, where taking every
/// k-th sample could step over it.
fn envelope(n: usize, x: impl Fn(usize) -> f64, y: impl Fn(usize) -> f64) -> Vec<[f64; 2]> {
    if n <= MAX_PLOT_POINTS {
        return (0..n).map(|k| [x(k), y(k)]).collect();
    }
    let run = n.div_ceil(MAX_PLOT_POINTS / 2);
    let mut out = Vec::with_capacity(MAX_PLOT_POINTS);
    for start in (0..n).step_by(run) {
        let (mut lo, mut hi) = ((start, y(start)), (start, y(start)));
        for k in start + 1..(start + run).min(n) {
            let v = y(k);
            if v < lo.1 || lo.1.is_nan() {
                lo = (k, v);
            }
            if v > hi.1 || hi.1.is_nan() {
                hi = (k, v);
            }
        }
        let (a, b) = if lo.0 <= hi.0 { (lo, hi) } else { (hi, lo) };
        out.push([x(a.0), a.1]);
        if b.0 != a.0 {
            out.push([x(b.0), b.1]);
        }
    }
    out
}

/// A plan's figure against time ([`envelope`]).
fn series(plan: &Plan, f: impl Fn(usize) -> f64) -> Vec<[f64; 2]> {
    envelope(plan.samples().len(), |k| plan.samples()[k].t_s, f)
}

/// The plotted lines of one [`Shown`], kept until it changes: a line's [`envelope`] reads
/// every sample (on the joint-speed tab, six passes over the path), which each frame would
/// repeat for nothing.
#[derive(Default)]
pub struct LineCache {
    data: Option<Shown>,
    lines: RefCell<HashMap<&'static str, Vec<[f64; 2]>>>,
}

/// What every plot tab draws from.
struct Tab<'a> {
    plan: &'a Plan,
    baseline: Option<&'a Plan>,
    baseline_joints: Option<&'a JointPath>,
    joints: Option<&'a JointPath>,
    recorded: Option<&'a Comparison>,
    /// The hovered sample, and its time.
    hover: Option<usize>,
    marker: Option<f64>,
    /// The playback's sample (the arm's pose when no plot is hovered).
    playhead: Option<usize>,
    lines: &'a RefCell<HashMap<&'static str, Vec<[f64; 2]>>>,
}

impl Tab<'_> {
    /// The line kept as `key`, made by `points` the first time.
    fn line(
        &self,
        key: &'static str,
        points: impl FnOnce() -> Vec<[f64; 2]>,
    ) -> PlotPoints<'static> {
        let mut lines = self.lines.borrow_mut();
        PlotPoints::new(lines.entry(key).or_insert_with(points).clone())
    }

    /// The pinned baseline's curve of the same figure (kept as `key`), in grey under the
    /// plan's.
    fn pinned(
        &self,
        p: &mut PlotUi<'_>,
        key: &'static str,
        points: impl Fn(&Plan) -> Vec<[f64; 2]>,
    ) {
        if let Some(b) = self.baseline {
            let line = self.line(key, || points(b));
            p.line(Line::new("pinned", line).color(Color32::from_gray(140)));
        }
    }

    /// The hovered instant marked, and the sample under the pointer, on a time axis.
    fn time_hover(&self, p: &mut PlotUi<'_>) -> Option<usize> {
        if let Some(s) = self.playhead.and_then(|k| self.plan.samples().get(k)) {
            p.vline(VLine::new("playback", s.t_s).color(PLAYHEAD_COLOUR));
        }
        if let Some(t) = self.marker {
            p.vline(VLine::new("hover", t).color(Color32::YELLOW));
        }
        p.pointer_coordinate()
            .map(|c| self.plan.sample_at_time(c.x))
    }

    /// The same on an arc-length axis whose unit is `unit_mm` (1000: metres; the path's
    /// length: the abscissa s / L).
    fn arc_hover(&self, p: &mut PlotUi<'_>, unit_mm: f64) -> Option<usize> {
        let plan = self.plan;
        if let Some(s) = self.playhead.and_then(|k| plan.samples().get(k)) {
            p.vline(VLine::new("playback", s.arc_mm / unit_mm).color(PLAYHEAD_COLOUR));
        }
        if let Some(s) = self.hover.and_then(|k| plan.samples().get(k)) {
            p.vline(VLine::new("hover", s.arc_mm / unit_mm).color(Color32::YELLOW));
        }
        p.pointer_coordinate()
            .map(|c| plan.sample_at_arc(c.x * unit_mm))
    }
}

/// The tab bar and the selected plot; returns the hovered sample, if any.
pub fn plots_ui(
    ui: &mut egui::Ui,
    data: &Shown,
    cache: &mut LineCache,
    tab: &mut PlotTab,
    hover: Option<usize>,
    playhead: Option<usize>,
) -> Option<usize> {
    if !cache.data.as_ref().is_some_and(|d| d.same(data)) {
        cache.lines.get_mut().clear();
        cache.data = Some(data.clone());
    }
    let (plan, baseline) = (&*data.plan, data.baseline.as_deref());
    let (joints, recorded) = (data.joints.as_deref(), data.recorded.as_deref());
    ui.horizontal_wrapped(|ui| {
        for t in PlotTab::ALL {
            ui.selectable_value(tab, t, t.title());
        }
    });
    let t = Tab {
        plan,
        baseline,
        baseline_joints: data.baseline_joints.as_deref(),
        joints,
        recorded,
        hover,
        marker: hover.and_then(|k| plan.samples().get(k)).map(|s| s.t_s),
        playhead,
        lines: &cache.lines,
    };
    // Every plot alike: a legend, no background fill (a full fill layer is expensive on a
    // software rasteriser; the panel colour shows through), no scroll capture.
    let plot = |name: &str, x_label: &str| {
        Plot::new(name.to_string())
            .legend(Legend::default())
            .show_background(false)
            .x_axis_label(x_label.to_string())
            .allow_scroll(false)
    };
    let time_axis = |name: &str| plot(name, "time [s]");
    let response = match tab {
        PlotTab::Speed => time_axis("speed")
            .y_axis_label("speed [m/s]")
            // Headroom above the cruise line, which would otherwise sit on the frame.
            .include_y(plan.metrics().max_velocity_m_s * 1.15)
            .show(ui, |p| speed(p, &t)),
        PlotTab::Acceleration => time_axis("acceleration")
            .y_axis_label("acceleration [m/s^2]")
            .show(ui, |p| acceleration(p, &t)),
        PlotTab::QuaternionVelocity => time_axis("quat velocity")
            .y_axis_label("dq/dt [1/s]")
            .show(ui, |p| quaternion_velocity(p, &t)),
        PlotTab::Euler => time_axis("euler")
            .y_axis_label("angle [deg]")
            .show(ui, |p| euler(p, &t)),
        PlotTab::JointSpeed => time_axis("joint speeds")
            .y_axis_label("|joint speed| / limit [%]")
            .show(ui, |p| joint_speeds(p, &t)),
        PlotTab::Error => plot("error", "arc length [m]")
            .y_axis_label("error [mm]")
            .show(ui, |p| error(p, &t)),
        PlotTab::Quaternions => plot("quaternions", "abscissa s / L [-]")
            .y_axis_label("quaternion [-]")
            .show(ui, |p| quaternions(p, &t)),
        // Drawn by the caller (`tradeoffs`), under the same tab bar.
        PlotTab::TradeOffs => return None,
        PlotTab::Deviation if recorded.is_none() => {
            ui.label("No recorded log: open one with Recorded log > Open recorded log...");
            // Keep the panel's height for when a log is opened.
            ui.allocate_space(ui.available_size());
            return None;
        }
        PlotTab::Deviation => plot("deviation", "arc length [m]")
            .y_axis_label("deviation [mm]")
            .include_y(0.0)
            .show(ui, |p| deviation(p, &t)),
    };
    if response.response.hovered() {
        response.inner
    } else {
        None
    }
}

/// The playback's cursor on every plot (the hovered instant's is yellow).
pub const PLAYHEAD_COLOUR: Color32 = Color32::from_rgb(230, 230, 230);

/// The time-optimal bound's speed on the speed plot.
const BOUND_COLOUR: Color32 = Color32::from_rgb(120, 200, 120);

/// Fig. 3.16: the speed, the pinned speed, the process speed asked (a step at each
/// via-point that sets its own) and, with a robot, the fastest admissible speed.
fn speed(p: &mut PlotUi<'_>, t: &Tab<'_>) -> Option<usize> {
    let plan = t.plan;
    t.pinned(p, "pinned speed", |b| {
        series(b, |k| b.samples()[k].speed_m_s)
    });
    if let Some(j) = t.joints.filter(|j| !j.bound_speed.is_empty()) {
        // The fastest admissible speed where the plan is at each time: the time-optimal
        // bound's, under the joints' and the tool's limits (`robot::bound`); under the
        // plan's speed, which it bounds.
        let pts = t.line("bound speed", || {
            j.bound_speed
                .iter()
                .map(|(t, v)| [*t, v / 1000.0])
                .collect()
        });
        p.line(Line::new("fastest admissible", pts).color(BOUND_COLOUR));
    }
    let speed = t.line("speed", || series(plan, |k| plan.samples()[k].speed_m_s));
    p.line(Line::new("speed", speed).color(CHANNEL_COLOURS[0]));
    if let Some(c) = t.recorded {
        let pts = t.line("recorded speed", || {
            envelope(c.speed.len(), |k| c.speed[k][0], |k| c.speed[k][1])
        });
        p.line(Line::new("recorded", pts).color(RECORDED_COLOUR));
    }
    let asked = plan.process_speeds();
    let grey = Color32::from_rgb(120, 120, 120);
    match asked.as_slice() {
        [] => {}
        [(_, v)] => p.hline(HLine::new("process speed", *v).color(grey)),
        _ => {
            let end = plan.metrics().total_time_s;
            let mut steps = Vec::with_capacity(2 * asked.len());
            for (i, (t0, v)) in asked.iter().enumerate() {
                let t1 = asked.get(i + 1).map_or(end, |(t, _)| *t);
                steps.push([*t0, *v]);
                steps.push([t1, *v]);
            }
            p.line(Line::new("process speed", steps).color(grey));
        }
    }
    t.time_hover(p)
}

/// The recorded log's speed and deviation.
const RECORDED_COLOUR: Color32 = Color32::from_rgb(255, 120, 200);

/// The recorded log's distance from the plan at the same instant, against arc length.
fn deviation(p: &mut PlotUi<'_>, t: &Tab<'_>) -> Option<usize> {
    if let Some(c) = t.recorded {
        let d = &c.deviation_by_arc;
        let pts = t.line("deviation", || {
            envelope(d.len(), |k| d[k][0] / 1000.0, |k| d[k][1])
        });
        p.line(Line::new("deviation", pts).color(RECORDED_COLOUR));
        p.hline(HLine::new("RMS", c.recorded_rms_deviation_mm).color(Color32::from_gray(140)));
    }
    t.arc_hover(p, 1000.0)
}

/// |a| along time, and the pinned plan's.
fn acceleration(p: &mut PlotUi<'_>, t: &Tab<'_>) -> Option<usize> {
    let plan = t.plan;
    t.pinned(p, "pinned accel", |b| {
        series(b, |k| b.samples()[k].accel_m_s2)
    });
    let accel = t.line("accel", || series(plan, |k| plan.samples()[k].accel_m_s2));
    p.line(Line::new("|a|", accel).color(CHANNEL_COLOURS[1]));
    t.time_hover(p)
}

/// Fig. 3.18: the quaternion channels' first differences over Ts.
fn quaternion_velocity(p: &mut PlotUi<'_>, t: &Tab<'_>) -> Option<usize> {
    let plan = t.plan;
    let (n, ts) = (plan.samples().len(), plan.params().ts_s);
    for (c, name) in ["dqw/dt", "dqx/dt", "dqy/dt", "dqz/dt"]
        .into_iter()
        .enumerate()
    {
        let s = plan.samples();
        let pts = t.line(name, || {
            envelope(
                n.saturating_sub(1),
                |k| s[k + 1].t_s,
                |k| (s[k + 1].quat[c] - s[k].quat[c]) / ts,
            )
        });
        p.line(Line::new(name, pts).color(CHANNEL_COLOURS[c]));
    }
    t.time_hover(p)
}

/// Figs. 4.7-4.9: the continuous ZYZ angles.
fn euler(p: &mut PlotUi<'_>, t: &Tab<'_>) -> Option<usize> {
    let plan = t.plan;
    let n = plan.samples().len();
    // Every k-th sample: the angles are smooth, and their continuity is followed sample by
    // sample ([`crate::frames::euler::zyz_sequence`]).
    let angles = |c: usize| -> Vec<[f64; 2]> {
        let idx: Vec<usize> = (0..n).step_by(stride(n)).collect();
        let quats: Vec<[f64; 4]> = idx.iter().map(|k| plan.samples()[*k].quat).collect();
        let e = crate::frames::euler::zyz_sequence(&quats);
        idx.iter()
            .zip(&e)
            .map(|(k, a)| [plan.samples()[*k].t_s, a[c].to_degrees()])
            .collect()
    };
    for (c, name) in ["phi (Z)", "theta (Y)", "psi (Z)"].into_iter().enumerate() {
        let pts = t.line(name, || angles(c));
        p.line(Line::new(name, pts).color(CHANNEL_COLOURS[c]));
    }
    t.time_hover(p)
}

/// Each axis's |speed| against its limit, with the 100 % line.
fn joint_speeds(p: &mut PlotUi<'_>, t: &Tab<'_>) -> Option<usize> {
    let plan = t.plan;
    if let Some(j) = t.joints {
        let colours = [
            CHANNEL_COLOURS[0],
            CHANNEL_COLOURS[1],
            CHANNEL_COLOURS[2],
            CHANNEL_COLOURS[3],
            Color32::from_rgb(200, 120, 255),
            Color32::from_rgb(120, 230, 230),
        ];
        for (a, colour) in colours.iter().enumerate() {
            let limit = j.limits_rad_s[a];
            let key = ["axis 1", "axis 2", "axis 3", "axis 4", "axis 5", "axis 6"][a];
            let pts = t.line(key, || {
                series(plan, |k| 100.0 * j.speed[k][a].abs() / limit)
            });
            p.line(Line::new(format!("axis {}", a + 1), pts).color(*colour));
        }
        p.hline(HLine::new("limit", 100.0).color(Color32::from_rgb(255, 60, 60)));
    }
    // The pinned baseline's joints: the most used axis at each instant, in grey.
    if let (Some(b), Some(bj)) = (t.baseline, t.baseline_joints) {
        let pts = t.line("pinned joints", || {
            series(b, |k| {
                (0..6)
                    .map(|a| 100.0 * bj.speed[k][a].abs() / bj.limits_rad_s[a])
                    .fold(0.0, f64::max)
            })
        });
        p.line(Line::new("pinned: most used axis", pts).color(Color32::from_gray(140)));
    }
    t.time_hover(p)
}

/// Fig. 3.17: each via-point's distance from the path, against arc length, and the
/// tolerance; with every sample's distance from the program.
fn error(p: &mut PlotUi<'_>, t: &Tab<'_>) -> Option<usize> {
    let plan = t.plan;
    let pts = |pl: &Plan| -> Vec<[f64; 2]> {
        pl.via()
            .iter()
            .map(|v| [v.arc_mm / 1000.0, v.error_mm])
            .collect()
    };
    t.pinned(p, "pinned error", pts);
    let errors = t.line("error", || pts(plan));
    p.line(Line::new("error at via-points", errors).color(CHANNEL_COLOURS[1]));
    // Every sample's distance from the program's lines, arcs and spline: what the error at
    // the via-points alone can hide between them.
    let dev = |pl: &Plan| {
        let d = pl.program_deviation_mm();
        envelope(
            d.len(),
            |k| pl.samples()[k].arc_mm / 1000.0,
            |k| f64::from(d[k]),
        )
    };
    let deviation = t.line("program deviation", || dev(plan));
    p.line(Line::new("deviation from the program", deviation).color(CHANNEL_COLOURS[2]));
    p.hline(
        HLine::new("tolerance", plan.params().tolerance_mm).color(Color32::from_rgb(255, 60, 60)),
    );
    t.arc_hover(p, 1000.0)
}

/// Fig. 3.14: the quaternion channels at the resampled points, as taught and smoothed.
fn quaternions(p: &mut PlotUi<'_>, t: &Tab<'_>) -> Option<usize> {
    let plan = t.plan;
    let resampled = plan.resampled();
    let total = resampled.last().map_or(1.0, |r| r.arc_mm).max(1e-9);
    let m = resampled.len();
    for c in 0..4 {
        let name = ["qw", "qx", "qy", "qz"][c];
        let points = |quat: fn(&crate::planner::Resampled) -> [f64; 4]| -> PlotPoints<'static> {
            resampled
                .iter()
                .step_by(stride(m))
                .map(|r| [r.arc_mm / total, quat(r)[c]])
                .collect()
        };
        let before = points(|r| r.quat_taught);
        let after = points(|r| r.quat);
        // One legend entry for the four faint taught lines.
        p.line(Line::new("taught (faint)", before).color(CHANNEL_COLOURS[c].gamma_multiply(0.45)));
        p.line(
            Line::new(format!("{name} smoothed"), after)
                .color(CHANNEL_COLOURS[c])
                .width(2.0),
        );
    }
    let path_total = plan.samples().last().map_or(1.0, |s| s.arc_mm).max(1e-9);
    t.arc_hover(p, path_total)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_short_series_is_plotted_whole() {
        let p = envelope(7, |k| k as f64, |k| (k * k) as f64);
        assert_eq!(
            p,
            (0..7)
                .map(|k| [k as f64, (k * k) as f64])
                .collect::<Vec<_>>()
        );
    }

    #[test]
    fn the_envelope_keeps_one_sample_peaks_that_a_stride_steps_over() {
        let n = 14_463;
        let base = |k: usize| 20.0 + 5.0 * (k as f64 / 900.0).sin();
        for peak in [1, 3, 4000, 7777, n - 2] {
            let y = |k: usize| match k {
                _ if k == peak => 130.0,
                _ if k == peak + 1 => -40.0,
                _ => base(k),
            };
            let p = envelope(n, |k| k as f64 * 0.002, y);
            assert!(p.len() <= MAX_PLOT_POINTS, "{} points", p.len());
            assert!(p.windows(2).all(|w| w[0][0] < w[1][0]), "time runs forward");
            let top = p.iter().map(|q| q[1]).fold(f64::MIN, f64::max);
            let bottom = p.iter().map(|q| q[1]).fold(f64::MAX, f64::min);
            assert_eq!((top, bottom), (130.0, -40.0), "peak at {peak}");
            // Every point is a sample of the series, at its own time.
            for q in &p {
                let k = (q[0] / 0.002).round() as usize;
                assert_eq!(q[1], y(k));
            }
            let strided: Vec<f64> = (0..n).step_by(stride(n)).map(y).collect();
            if peak % stride(n) != 0 {
                assert!(
                    strided.iter().all(|v| *v < 100.0),
                    "the stride kept the peak"
                );
            }
        }
    }
}
