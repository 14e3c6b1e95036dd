//! The Trade-offs tab: a sweep of the part around its current parameters on a worker
//! thread ([`crate::sweep`]), with progress and a Cancel button; every plan as a point of
//! cycle time against path error, coloured by the joints' use of their limits; the Pareto
//! front as a line; the current plan marked; hovering a point shows its parameters and
//! figures, clicking it applies them (one undo step; the pinned baseline stays).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use egui::Color32;
use egui_plot::{Legend, Line, MarkerShape, Plot, PlotPoint, Points};

use super::App;
use super::background::Background;
use super::controls::Action;
use crate::planner::Params;
use crate::sweep::{self, Axis, Knob, Row};

/// The sweep under way or done.
#[derive(Default)]
pub struct Tradeoffs {
    job: Background<Vec<Row>>,
    stop: Arc<AtomicBool>,
    done: Arc<AtomicUsize>,
    total: usize,
    pub rows: Option<Arc<Vec<Row>>>,
}

impl Tradeoffs {
    /// Plans done and planned, while a sweep runs.
    pub fn progress(&self) -> Option<(usize, usize)> {
        self.job
            .pending()
            .then(|| (self.done.load(Ordering::Relaxed), self.total))
    }
}

/// The axes swept around `p`: Acc_pos and Acc_or from 0.4 to 1 in four steps each and, with
/// zones, their frequency from 10 Hz to F tech in six (the rest as set): 96 plans with
/// zones, 16 without.
pub fn axes_around(p: &Params, zones: usize) -> Vec<Axis> {
    let steps = sweep::evenly;
    let mut axes = vec![
        Axis {
            knob: Knob::AccPos,
            values: steps(0.4, 1.0, 4),
        },
        Axis {
            knob: Knob::AccOr,
            values: steps(0.4, 1.0, 4),
        },
    ];
    if zones > 0 {
        axes.push(Axis {
            knob: Knob::FreqZone,
            values: steps(10.0f64.min(p.freq_hz), p.freq_hz, 6),
        });
    }
    axes
}

impl App {
    /// Starts the sweep around the current parameters on a worker thread (the joint paths
    /// on the loaded robot, if any).
    pub fn run_sweep(&mut self) {
        let params = self.settings.params.clone();
        let axes = axes_around(&params, self.part.via.zones().len());
        let grid = match sweep::grid(&params, &axes) {
            Ok(g) => g,
            Err(e) => {
                self.error = Some(e.0);
                return;
            }
        };
        let t = &mut self.tradeoffs;
        t.stop = Arc::new(AtomicBool::new(false));
        t.done = Arc::new(AtomicUsize::new(0));
        t.total = grid.len();
        let (via, robot) = (self.via.clone(), self.robot.clone());
        let (stop, done) = (t.stop.clone(), t.done.clone());
        let started = t.job.start("the trade-off sweep", move || {
            sweep::run(&via, &grid, robot.as_deref(), &stop, &|| {
                done.fetch_add(1, Ordering::Relaxed);
            })
        });
        if let Err(e) = started {
            self.error = Some(e);
        }
    }

    /// Applies the parameters of the sweep's row of grid index `index` at the next frame: what a click on
    /// its point asks for (one undo step).
    pub fn apply_tradeoff(&mut self, index: usize) {
        self.actions.push(Action::ApplyTradeoff(index));
    }

    /// The parameters of the sweep's row of grid index `index`, now (nothing if there is no
    /// such row: a cancelled sweep keeps only the plans it made).
    pub(super) fn take_tradeoff(&mut self, index: usize) {
        let rows = self.tradeoffs.rows.as_ref();
        let row = rows.and_then(|r| r.iter().find(|r| r.index == index));
        if let Some(r) = row {
            self.settings.params = r.params.clone();
        }
    }

    /// Stops the sweep under way; the plans done are shown.
    pub fn cancel_sweep(&mut self) {
        self.tradeoffs.stop.store(true, Ordering::Relaxed);
    }

    /// Takes the sweep's rows in once they are there.
    pub(super) fn poll_sweep(&mut self) {
        match self.tradeoffs.job.poll() {
            Some(Ok(rows)) => {
                let front = rows.iter().filter(|r| r.pareto).count();
                self.notice = Some(format!(
                    "trade-offs: {} plans, {front} on the Pareto front",
                    rows.len()
                ));
                self.tradeoffs.rows = Some(Arc::new(rows));
            }
            Some(Err(e)) => self.error = Some(format!("the trade-off sweep: {e}")),
            None => {}
        }
    }
}

/// What the tab shows.
pub struct View<'a> {
    pub rows: Option<&'a [Row]>,
    pub progress: Option<(usize, usize)>,
    pub current: &'a Params,
    /// The current plan's cycle time, path error and joint use.
    pub current_figures: Option<[f64; 3]>,
}

/// The joints' use of their limits in five bands, each a colour and a name.
/// (The legend sorts its names: these sort in the bands' order.)
const BANDS: [(f64, Color32, &str); 5] = [
    (0.5, Color32::from_rgb(70, 160, 230), "joint use 0-50 %"),
    (0.8, Color32::from_rgb(90, 200, 120), "joint use 50-80 %"),
    (1.0, Color32::from_rgb(230, 200, 60), "joint use 80-100 %"),
    (1.5, Color32::from_rgb(240, 130, 50), "joint use over 100 %"),
    (
        f64::INFINITY,
        Color32::from_rgb(220, 60, 60),
        "joint use over 150 %",
    ),
];

/// The front's rings and line.
const FRONT: Color32 = Color32::from_gray(220);

/// The tab: its buttons, then the plot; pushes what was asked for onto `actions`.
pub fn tradeoffs_ui(ui: &mut egui::Ui, view: &View<'_>, actions: &mut Vec<Action>) {
    sweep_buttons(ui, view, actions);
    let Some(rows) = view.rows else {
        ui.label("No sweep yet.");
        ui.allocate_space(ui.available_size());
        return;
    };
    let ok: Vec<&Row> = rows.iter().filter(|r| r.error.is_none()).collect();
    let response = front_plot(ui, &ok, view.current_figures);
    // The point nearest the pointer, within 12 points on screen.
    let nearest = response.response.hover_pos().and_then(|at| {
        ok.iter()
            .map(|r| {
                let pos = response
                    .transform
                    .position_from_point(&PlotPoint::new(r.total_time_s, r.max_path_error_mm));
                (pos.distance(at), *r)
            })
            .filter(|(d, _)| *d < 12.0)
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, r)| r)
    });
    let Some(row) = nearest else { return };
    let clicked = response.response.clicked();
    response
        .response
        .on_hover_text_at_pointer(describe(row, view.current));
    if clicked {
        actions.push(Action::ApplyTradeoff(row.index));
    }
}

/// Run sweep, or the progress of the one running with its Cancel.
fn sweep_buttons(ui: &mut egui::Ui, view: &View<'_>, actions: &mut Vec<Action>) {
    ui.horizontal(|ui| match view.progress {
        Some((done, total)) => {
            ui.add(
                egui::ProgressBar::new(done as f32 / total.max(1) as f32)
                    .desired_width(240.0)
                    .text(format!("{done} / {total} plans")),
            );
            if ui.button("Cancel").clicked() {
                actions.push(Action::CancelSweep);
            }
        }
        None => {
            if ui
                .button("Run sweep")
                .on_hover_text(
                    "Plan the part at Acc_pos and Acc_or 0.4-1 and, with zones, the zones' \
                     frequency 10 Hz-F tech, around the current settings",
                )
                .clicked()
            {
                actions.push(Action::RunSweep);
            }
            ui.label("click a point to apply its parameters");
        }
    });
}

/// The plans as points on cycle time against path error, coloured by the joints' use,
/// the front ringed and joined, the current plan a diamond.
fn front_plot(
    ui: &mut egui::Ui,
    ok: &[&Row],
    current: Option<[f64; 3]>,
) -> egui_plot::PlotResponse<()> {
    // Room right of the points for the legend.
    let top = ok.iter().map(|r| r.max_path_error_mm).fold(0.0, f64::max);
    let (fastest, slowest) = ok.iter().fold((f64::INFINITY, 0.0f64), |(a, b), r| {
        (a.min(r.total_time_s), b.max(r.total_time_s))
    });
    Plot::new("trade-offs")
        .legend(Legend::default())
        .include_y(0.0)
        .include_y(top * 1.15 + 1e-3)
        .include_x(slowest + 0.45 * (slowest - fastest).max(0.1))
        .show_background(false)
        .allow_scroll(false)
        .x_axis_label("cycle time [s]")
        .y_axis_label("max path error [mm]")
        .show(ui, |p| {
            let mut lower = 0.0;
            for (top, colour, name) in BANDS {
                let band: Vec<[f64; 2]> = ok
                    .iter()
                    .filter(|r| {
                        let u = r.objectives()[2];
                        u >= lower && u < top
                    })
                    .map(|r| [r.total_time_s, r.max_path_error_mm])
                    .collect();
                lower = top;
                if !band.is_empty() {
                    p.points(Points::new(name, band).color(colour).radius(3.0));
                }
            }
            // The front's plans ringed; its line is the front of the two figures drawn, a
            // staircase from the fastest to the most accurate (the third, the joints' use,
            // is the colour).
            let on: Vec<[f64; 2]> = ok
                .iter()
                .filter(|r| r.pareto)
                .map(|r| [r.total_time_s, r.max_path_error_mm])
                .collect();
            let mut line: Vec<[f64; 2]> = on
                .iter()
                .zip(sweep::pareto(&on))
                .filter_map(|(f, keep)| keep.then_some(*f))
                .collect();
            line.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
            p.points(
                Points::new("Pareto front", on)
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
            if let Some([t, e, _]) = current {
                p.points(
                    Points::new("current plan", vec![[t, e]])
                        .shape(MarkerShape::Diamond)
                        .radius(7.0)
                        .filled(false)
                        .color(Color32::WHITE),
                );
            }
        })
}

/// A row's parameters and figures, for its tooltip.
fn describe(r: &Row, current: &Params) -> String {
    let p = &r.params;
    format!(
        "Acc_pos {:.2}, Acc_or {:.2}, F tech {:.0} Hz, zones {:.1} Hz\n\
         cycle {:.2} s, path error {:.3} mm, joints {:.0} % ({} samples over a limit){}{}\n\
         click to apply",
        p.acc_pos,
        p.acc_or,
        p.freq_hz,
        p.zone_freq_hz(0),
        r.total_time_s,
        r.max_path_error_mm,
        100.0 * r.objectives()[2],
        r.joint_limit_violations,
        if r.pareto {
            "\non the Pareto front"
        } else {
            ""
        },
        if p == current {
            "\nthe current plan"
        } else {
            ""
        },
    )
}
