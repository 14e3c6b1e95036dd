//! The Trade-offs tab drawn: Run sweep (with the number of plans and their estimated time)
//! or the progress with its Cancel; the figures for the plot's axes and colour; the table of
//! knobs beside the plot of every plan, coloured in bands of the colour's figure, the
//! front over the chosen figures ringed and joined, the plans over a joint limit crossed,
//! the current plan a diamond; the tooltip of the point hovered says what moved against
//! the current plan.

use egui::Color32;
use egui_plot::{Legend, Line, MarkerShape, Plot, PlotPoint, Points};

use super::controls::Action;
use super::sweep_knobs::{self, KnobRow};
use super::tradeoffs::{PlotAxes, Progress};
use crate::planner::Params;
use crate::sweep::{self, Figure, Row};

/// What the tab shows and what it edits.
pub struct View<'a> {
    pub rows: Option<&'a [Row]>,
    pub progress: Option<Progress>,
    /// The current plan's figures (its parameters in `params`).
    pub current: Option<&'a Row>,
    pub base: &'a Params,
    pub knobs: &'a mut Vec<KnobRow>,
    pub axes: &'a mut PlotAxes,
    /// One plan of the part here with its joint path, s (the estimate's unit).
    pub plan_s: Option<f64>,
}

/// The knobs' column's width, points.
const KNOBS_WIDTH: f32 = 262.0;
/// A figure picker's width, points.
const PICKER_WIDTH: f32 = 118.0;

/// The tab: its header, then the knobs beside the plot; pushes what was asked for onto
/// `actions`.
pub fn tradeoffs_ui(ui: &mut egui::Ui, view: &mut View<'_>, actions: &mut Vec<Action>) {
    header_ui(ui, view, actions);
    figures_ui(ui, view.axes);
    ui.horizontal_top(|ui| {
        ui.vertical(|ui| {
            ui.set_width(KNOBS_WIDTH);
            egui::ScrollArea::vertical()
                .id_salt("sweep knobs")
                .auto_shrink([false, false])
                .show(ui, |ui| sweep_knobs::table_ui(ui, view.knobs));
        });
        ui.vertical(|ui| match view.rows {
            None => {
                ui.label("No sweep yet.");
                ui.allocate_space(ui.available_size());
            }
            Some(rows) => plot_ui(ui, rows, view, actions),
        });
    });
}

/// Run sweep with its size and estimate (or why it cannot run), or the progress and Cancel.
fn header_ui(ui: &mut egui::Ui, view: &View<'_>, actions: &mut Vec<Action>) {
    ui.horizontal(|ui| {
        if let Some(p) = view.progress {
            let left = p.left_s.map_or(String::new(), |s| {
                format!(", {} left", crate::words::duration(s))
            });
            ui.add(
                egui::ProgressBar::new(p.done as f32 / p.total.max(1) as f32)
                    .desired_width(260.0)
                    .text(format!("{} / {} plans{left}", p.done, p.total)),
            );
            if ui.button("Cancel").clicked() {
                actions.push(Action::CancelSweep);
            }
            return;
        }
        let grid = sweep_knobs::axes(view.knobs, view.base);
        let run = ui
            .add_enabled(grid.is_ok(), egui::Button::new("Run sweep"))
            .on_hover_text("Plan the part at every combination of the knobs switched on");
        if run.clicked() {
            actions.push(Action::RunSweep);
        }
        match grid {
            Err(e) => {
                ui.colored_label(ui.visuals().error_fg_color, e);
            }
            Ok(_) => {
                let n = sweep_knobs::plans(view.knobs);
                let threads = rayon::current_num_threads().max(1) as f64;
                let about = view
                    .plan_s
                    .map_or(String::new(), |s| estimate(s * n as f64 / threads));
                ui.label(format!("{}{about}", crate::words::counted(n, "plan")));
                ui.weak("click a point to apply it");
            }
        }
    });
}

/// A sweep's estimated time, as coarse as an estimate from one plan is (and as steady from
/// frame to frame).
fn estimate(seconds: f64) -> String {
    match seconds {
        s if s < 1.0 => ", under a second".into(),
        s if s < 10.0 => ", a few seconds".into(),
        s => format!(", about {}", crate::words::duration(s)),
    }
}

/// The figures on the plot's axes and in its colour, and whether the front is over the
/// colour too.
fn figures_ui(ui: &mut egui::Ui, axes: &mut PlotAxes) {
    let pick = |ui: &mut egui::Ui, name: &str, f: &mut Figure| {
        let l = ui.label(name);
        egui::ComboBox::from_id_salt(format!("trade-off {name}"))
            .selected_text(f.short())
            .width(PICKER_WIDTH)
            .show_ui(ui, |ui| {
                for g in Figure::ALL {
                    ui.selectable_value(f, g, g.short())
                        .on_hover_text(g.label());
                }
            })
            .response
            .labelled_by(l.id);
    };
    ui.horizontal(|ui| {
        pick(ui, "x", &mut axes.x);
        pick(ui, "y", &mut axes.y);
        let l = ui.label("colour");
        egui::ComboBox::from_id_salt("trade-off colour")
            .selected_text(axes.colour.map_or("none", |f| f.short()))
            .width(PICKER_WIDTH)
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut axes.colour, None, "none");
                for g in Figure::ALL {
                    ui.selectable_value(&mut axes.colour, Some(g), g.short())
                        .on_hover_text(g.label());
                }
            })
            .response
            .labelled_by(l.id);
        ui.add_enabled(
            axes.colour.is_some(),
            egui::Checkbox::new(&mut axes.front_over_colour, "front over the colour"),
        );
    });
}

/// The plot of the plans that succeeded; a hover explains a point, a click applies it.
fn plot_ui(ui: &mut egui::Ui, rows: &[Row], view: &View<'_>, actions: &mut Vec<Action>) {
    let ok: Vec<&Row> = rows.iter().filter(|r| r.error.is_none()).collect();
    let on = sweep::front(&ok, &view.axes.objectives());
    let response = front_plot(ui, &ok, &on, view.axes, view.current);
    let (x, y) = (view.axes.x, view.axes.y);
    // The point nearest the pointer, within 12 points on screen.
    let nearest = response.response.hover_pos().and_then(|at| {
        ok.iter()
            .zip(&on)
            .filter_map(|(r, on)| {
                let p = PlotPoint::new(x.of(r), y.of(r));
                let d = response.transform.position_from_point(&p).distance(at);
                (d < 12.0).then_some((d, *r, *on))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
    });
    let Some((_, row, on_front)) = nearest else {
        return;
    };
    let clicked = response.response.clicked();
    let text = describe(row, on_front, view);
    response.response.on_hover_text_at_pointer(text);
    if clicked {
        actions.push(Action::ApplyTradeoff(row.index));
    }
}

/// A band of the colour's figure: values below `upper` (and from the band before).
struct Band {
    upper: f64,
    colour: Color32,
    name: String,
}

/// Five colours from cool to hot.
const RAMP: [Color32; 5] = [
    Color32::from_rgb(70, 160, 230),
    Color32::from_rgb(90, 200, 120),
    Color32::from_rgb(230, 200, 60),
    Color32::from_rgb(240, 130, 50),
    Color32::from_rgb(220, 60, 60),
];

/// The colour's bands: for a figure over a limit, 0-50 %, 50-80 %, 80-100 %, over 100 %
/// and over 150 % of it; for another, five equal bands from its least to its largest value.
fn bands(colour: Option<Figure>, ok: &[&Row]) -> Vec<Band> {
    let Some(f) = colour else {
        return vec![Band {
            upper: f64::INFINITY,
            colour: RAMP[0],
            name: "plans".into(),
        }];
    };
    if matches!(f, Figure::JointUse | Figure::JointJerk) {
        let word = f.short();
        let names = ["0-50 %", "50-80 %", "80-100 %", "over 100 %", "over 150 %"];
        return [0.5, 0.8, 1.0, 1.5, f64::INFINITY]
            .into_iter()
            .zip(RAMP)
            .zip(names)
            .map(|((upper, colour), n)| Band {
                upper,
                colour,
                name: format!("{word} {n}"),
            })
            .collect();
    }
    let values = ok.iter().map(|r| f.of(r)).filter(|v| v.is_finite());
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let step = ((hi - lo) / 5.0).max(f64::MIN_POSITIVE);
    (0..5)
        .map(|i| Band {
            upper: if i == 4 {
                f64::INFINITY
            } else {
                lo + step * (i + 1) as f64
            },
            colour: RAMP[i],
            name: format!(
                "{} {}-{}",
                f.short(),
                f.show(lo + step * i as f64),
                f.show(lo + step * (i + 1) as f64)
            ),
        })
        .collect()
}

/// The front's rings and line, and the current plan's diamond.
const FRONT: Color32 = Color32::from_gray(220);
/// The cross on a plan over a joint limit.
const OVER: Color32 = Color32::from_rgb(255, 90, 90);

/// The plans as points of the chosen figures, coloured in bands, the front `on` ringed
/// and joined, those over a joint limit crossed, the current plan a diamond.
fn front_plot(
    ui: &mut egui::Ui,
    ok: &[&Row],
    on: &[bool],
    axes: &PlotAxes,
    current: Option<&Row>,
) -> egui_plot::PlotResponse<()> {
    let (x, y) = (axes.x, axes.y);
    let xy = |r: &Row| [x.of(r), y.of(r)];
    let finite = |p: &[f64; 2]| p[0].is_finite() && p[1].is_finite();
    let (top, (left, right)) = ok.iter().map(|r| xy(r)).filter(finite).fold(
        (0.0f64, (f64::INFINITY, f64::NEG_INFINITY)),
        |(t, (a, b)), p| (t.max(p[1]), (a.min(p[0]), b.max(p[0]))),
    );
    let mut plot = Plot::new("trade-offs")
        .width(ui.available_width())
        .height(ui.available_height())
        .legend(
            Legend::default()
                .follow_insertion_order(true)
                .text_style(egui::TextStyle::Small),
        )
        .include_y(0.0)
        .show_background(false)
        .allow_scroll(false)
        .x_axis_label(x.label())
        .y_axis_label(y.label());
    if right.is_finite() {
        // Room right of the points for the legend.
        plot = plot
            .include_y(top * 1.15 + 1e-3)
            .include_x(right + 0.8 * (right - left).max(0.1 * right.abs().max(1e-3)));
    }
    plot.show(ui, |p| {
        let bands = bands(axes.colour, ok);
        // Each plan in the first band its colour's figure is below (one not measured, NaN,
        // in the first).
        let band_of = |r: &Row| {
            let c = axes.colour.map_or(0.0, |f| f.of(r));
            bands.iter().position(|b| c < b.upper).unwrap_or(0)
        };
        for (i, band) in bands.iter().enumerate() {
            let points: Vec<[f64; 2]> = ok
                .iter()
                .filter(|r| band_of(r) == i)
                .map(|r| xy(r))
                .collect();
            if !points.is_empty() {
                p.points(
                    Points::new(band.name.as_str(), points)
                        .color(band.colour)
                        .radius(3.0),
                );
            }
        }
        let over: Vec<[f64; 2]> = ok
            .iter()
            .filter(|r| r.joint_limit_violations > 0)
            .map(|r| xy(r))
            .collect();
        if !over.is_empty() {
            p.points(
                Points::new("over a joint limit", over)
                    .shape(MarkerShape::Cross)
                    .radius(5.0)
                    .color(OVER),
            );
        }
        front_items(p, ok, on, &xy);
        if let Some(c) = current {
            p.points(
                Points::new("current plan", vec![xy(c)])
                    .shape(MarkerShape::Diamond)
                    .radius(7.0)
                    .filled(false)
                    .color(Color32::WHITE),
            );
        }
    })
}

/// The front's plans ringed; its line is the front of the two figures drawn, a staircase
/// along x (a third figure, the colour, can keep plans on the front off that line).
fn front_items(
    p: &mut egui_plot::PlotUi<'_>,
    ok: &[&Row],
    on: &[bool],
    xy: &dyn Fn(&Row) -> [f64; 2],
) {
    let ringed: Vec<[f64; 2]> = ok
        .iter()
        .zip(on)
        .filter(|(_, on)| **on)
        .map(|(r, _)| xy(r))
        .collect();
    let mut line: Vec<[f64; 2]> = ringed
        .iter()
        .zip(sweep::pareto(&ringed))
        .filter_map(|(f, keep)| keep.then_some(*f))
        .collect();
    line.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.points(
        Points::new("Pareto front", ringed)
            .shape(MarkerShape::Circle)
            .radius(6.0)
            .filled(false)
            .color(FRONT),
    );
    p.line(
        Line::new("Pareto front", line)
            .color(FRONT)
            .allow_band(false),
    );
}

/// A row's tooltip: what moved against the current plan's parameters, each figure and
/// its change against the current plan's, whether it is on the front, and the click.
fn describe(r: &Row, on_front: bool, view: &View<'_>) -> String {
    let mut lines = Vec::new();
    let base = view.current.map(|c| &c.params);
    let moved: Vec<String> = view
        .knobs
        .iter()
        .filter_map(|k| {
            let v = k.knob.get(&r.params);
            match base.map(|b| k.knob.get(b)) {
                Some(was) if was == v || (was.is_nan() && v.is_nan()) => None,
                Some(was) => Some(format!("{} {} -> {}", k.knob.label(), short(was), short(v))),
                None => Some(format!("{} {}", k.knob.label(), short(v))),
            }
        })
        .collect();
    lines.push(match moved.is_empty() {
        true => "the current plan's parameters".to_string(),
        false => moved.join(", "),
    });
    for f in Figure::ALL {
        let v = f.of(r);
        if !v.is_finite() {
            continue;
        }
        let change = view
            .current
            .map(|c| v - f.of(c))
            .filter(|d| d.is_finite() && *d != 0.0)
            .map_or(String::new(), |d| {
                format!(" ({}{})", if d > 0.0 { "+" } else { "-" }, f.show(d.abs()))
            });
        lines.push(format!("{}: {}{change}", f.label(), f.show(v)));
    }
    if on_front {
        lines.push("on the Pareto front".into());
    }
    lines.push("click to apply (the current plan becomes the baseline if none is pinned)".into());
    lines.join("\n")
}

/// A parameter's value, short: 0.6, 150, 2.5.
fn short(v: f64) -> String {
    let s = format!("{v:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}
