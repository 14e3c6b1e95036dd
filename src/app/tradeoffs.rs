//! The Trade-offs tab: a sweep of the part over the knobs the engineer switched on
//! ([`super::sweep_knobs`]) on a worker thread ([`crate::sweep`]), with progress, the time
//! left and a Cancel that answers at once; the rows drawn as they come, on the figures
//! chosen for the plot's axes and colour, with the Pareto front over them
//! ([`super::tradeoffs_plot`]); hovering a point explains it against the current plan,
//! clicking it applies its parameters (one undo step; the current plan is pinned as the
//! baseline where none is, so the plots show the pick against it).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use super::App;
use super::background::Background;
use super::controls::Action;
use super::sweep_knobs::{self, KnobRow};
use crate::planner::Params;
use crate::sweep::{self, Figure, Knob, Measures, Row};

/// The figures the plot shows: on its axes, in its colour, and whether the front is taken
/// over the colour too.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlotAxes {
    pub x: Figure,
    pub y: Figure,
    pub colour: Option<Figure>,
    pub front_over_colour: bool,
}

impl Default for PlotAxes {
    fn default() -> Self {
        PlotAxes {
            x: Figure::Time,
            y: Figure::Error,
            colour: Some(Figure::JointUse),
            front_over_colour: true,
        }
    }
}

impl PlotAxes {
    /// The figures the front is over.
    pub fn objectives(&self) -> Vec<Figure> {
        let mut f = vec![self.x, self.y];
        if let (Some(c), true) = (self.colour, self.front_over_colour)
            && !f.contains(&c)
        {
            f.push(c);
        }
        f.dedup();
        f
    }
}

/// The sweep under way or done, and the tab's choices.
#[derive(Default)]
pub struct Tradeoffs {
    job: Background<Vec<Row>>,
    stop: Arc<AtomicBool>,
    /// The rows of the sweep under way, as its plans finish.
    partial: Arc<Mutex<Vec<Row>>>,
    total: usize,
    started: Option<Instant>,
    /// The last sweep's rows, in grid order (a cancelled one keeps the plans it made).
    pub rows: Option<Arc<Vec<Row>>>,
    /// The table of knobs, filled around the settings for a part of `knobs_for` zones.
    pub knobs: Vec<KnobRow>,
    knobs_for: Option<usize>,
    pub axes: PlotAxes,
}

/// A sweep's progress: plans done and planned, and the time left at the pace so far.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    pub done: usize,
    pub total: usize,
    pub left_s: Option<f64>,
}

impl Tradeoffs {
    /// The sweep's progress while one runs.
    pub fn progress(&self) -> Option<Progress> {
        if !self.job.pending() {
            return None;
        }
        let done = self.partial.lock().map_or(0, |r| r.len());
        let left_s = self.started.filter(|_| done > 0).map(|t| {
            t.elapsed().as_secs_f64() / done as f64 * (self.total - done.min(self.total)) as f64
        });
        Some(Progress {
            done,
            total: self.total,
            left_s,
        })
    }

    /// The rows to draw: the sweep's under way as they came (in grid order), else the last.
    pub fn shown_rows(&self) -> Option<Arc<Vec<Row>>> {
        if self.job.pending() {
            let mut rows = self.partial.lock().map(|r| r.clone()).unwrap_or_default();
            rows.sort_by_key(|r| r.index);
            return Some(Arc::new(rows));
        }
        self.rows.clone()
    }

    /// The table of knobs for a part of `zones` zones around `p`, filled afresh where the
    /// part's zones changed.
    pub fn knobs_for(&mut self, p: &Params, zones: usize) -> &mut Vec<KnobRow> {
        if self.knobs_for != Some(zones) {
            self.knobs = sweep_knobs::around(p, zones);
            self.knobs_for = Some(zones);
        }
        &mut self.knobs
    }
}

impl App {
    /// Starts the sweep of the knobs switched on around the current parameters on a worker
    /// thread (the joint paths and their bound on the loaded robot, if any). A swept process
    /// speed replaces a speed column of the part, as the command line's does.
    pub fn run_sweep(&mut self) {
        let params = self.settings.params.clone();
        let zones = self.part.via.zones().len();
        let knobs = self.tradeoffs.knobs_for(&params, zones).clone();
        let grid = sweep_knobs::axes(&knobs, &params)
            .and_then(|axes| sweep::grid(&params, &axes).map_err(|e| e.0));
        let grid = match grid {
            Ok(g) => g,
            Err(e) => {
                self.error = Some(format!("the trade-off sweep: {e}"));
                return;
            }
        };
        let mut via = self.via.clone();
        let speed_swept = knobs.iter().any(|k| k.on && k.knob == Knob::Speed);
        if speed_swept
            && !via.speeds().is_empty()
            && let Ok(v) = via.as_ref().clone().with_speeds(Vec::new())
        {
            via = Arc::new(v);
        }
        let robot = self.robot.clone();
        let mut measures = Measures::over(&self.tradeoffs.axes.objectives());
        measures.bound = robot.is_some();
        let t = &mut self.tradeoffs;
        t.stop = Arc::new(AtomicBool::new(false));
        t.partial = Arc::new(Mutex::new(Vec::with_capacity(grid.len())));
        t.total = grid.len();
        t.started = Some(Instant::now());
        let (stop, partial) = (t.stop.clone(), t.partial.clone());
        let started = t.job.start("the trade-off sweep", move || {
            sweep::run(&via, &grid, robot.as_deref(), &measures, &stop, &|row| {
                if let Ok(mut rows) = partial.lock() {
                    rows.push(row.clone());
                }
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
    /// such row: a cancelled sweep keeps only the plans it made). With no baseline pinned,
    /// the plan it replaces becomes the baseline.
    pub(super) fn take_tradeoff(&mut self, index: usize) {
        let rows = self.tradeoffs.rows.as_ref();
        let row = rows.and_then(|r| r.iter().find(|r| r.index == index));
        if let Some(r) = row {
            self.settings.params = r.params.clone();
            if self.baseline.is_none() {
                self.pin();
            }
        }
    }

    /// Stops the sweep under way at once: the rows done are kept and shown, and the plans
    /// still running on the pool (one a thread at most) finish unseen.
    pub fn cancel_sweep(&mut self) {
        let t = &mut self.tradeoffs;
        if !t.job.pending() {
            return;
        }
        t.stop.store(true, Ordering::Relaxed);
        let mut rows = t.partial.lock().map(|r| r.clone()).unwrap_or_default();
        rows.sort_by_key(|r| r.index);
        t.job = Background::default();
        self.notice = Some(format!(
            "trade-offs: cancelled after {} of {} plans",
            rows.len(),
            t.total
        ));
        t.rows = Some(Arc::new(rows));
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

    /// The current plan's figures, as a sweep's row.
    pub(super) fn current_row(&self) -> Option<Row> {
        let plan = self.plan.as_ref()?;
        let joints = self.joints.as_ref().map(|j| &j.metrics);
        Some(Row::of_plan(
            usize::MAX,
            &self.settings.params,
            plan,
            joints,
        ))
    }
}
