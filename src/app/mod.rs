//! The tuning window (eframe, wgpu renderer): sliders that replan, the 3-D view, the plots,
//! the metrics. The same `App` runs in a window, headless (`pathtune render`) and in the
//! snapshot tests.
//!
//! This module holds the window's state ([`App`]) and what changes it: loading files,
//! the controls' actions, the replan. The panels are in `panels`, the background searches
//! in `jobs`, eframe's glue in `native`.

pub mod arm;
mod background;
pub mod controls;
mod editing;
pub mod export_dialog;
pub mod history;
mod jobs;
pub mod metrics_panel;
mod native;
pub use native::{native_options, run_window};
mod panels;
pub mod playback;
pub mod plots;
pub mod replanner;
pub mod scene;
pub mod selection;
pub mod settings;
pub mod shown;
mod stage;
pub mod sweep_knobs;
pub mod tradeoffs;
mod tradeoffs_plot;
pub mod view3d;

use std::path::Path;
use std::sync::Arc;

use crate::io::points_csv::LoadedPoints;
use crate::planner::{Params, Plan, PlanError, ViaPoints};
use crate::recorded::{Comparison, Recorded};
use crate::render::{LineRenderer, OrbitCamera, Segment};
use crate::robot::auto_reorient::AutoReorient;
use crate::robot::placement::Placement;
use crate::robot::{JointPath, Robot};
use background::Background;
use controls::Action;
use history::{EditState, History};
use replanner::{Outcome, Replanner};
use selection::Selection;
use settings::Settings;
use shown::Shown;

/// The camera frames the part with the arm when that box is at most this many times the
/// part's own (its diagonal), else the part alone.
const ARM_FRAMING_RATIO: f32 = 3.0;

/// A background plan is shown as under way (a spinner) once it has been waited for this long.
const SPINNER_AFTER: std::time::Duration = std::time::Duration::from_millis(250);

/// How the window starts.
#[derive(Clone, Debug)]
pub struct StartOptions {
    pub part: LoadedPoints,
    /// Parameters to start with instead of the remembered ones.
    pub params: Option<Params>,
    /// Do not read or write remembered settings (headless renders, tests).
    pub ephemeral: bool,
    /// The plot to show first instead of the remembered one.
    pub plot_tab: Option<settings::PlotTab>,
    /// Show the curvature arrows and the tool frames, instead of the remembered choice.
    pub show_arrows: Option<bool>,
    pub show_frames: Option<bool>,
    /// Show the arm, instead of the remembered choice.
    pub show_robot: Option<bool>,
    /// The robot for the joint-space figures (None: the embedded NJ130-2.6).
    pub robot: Option<Robot>,
    /// A log recorded on the controller, to compare with the plan.
    pub recorded: Option<Recorded>,
    /// The part's surface mesh, drawn under the path.
    pub surface: Option<crate::io::mesh::TriMesh>,
    /// The playback's time to start at, s (`pathtune render --at`).
    pub at_s: Option<f64>,
    /// The time one plan of the part takes, s, for the sweep's estimate, in place of the
    /// last plan's measured time (a snapshot that does not change with the machine's load).
    pub plan_seconds: Option<f64>,
}

impl StartOptions {
    /// The window on `part` with nothing remembered read or written and every choice left
    /// to its default (renders, tests, benches): fill in what differs with `..`.
    pub fn ephemeral(part: LoadedPoints) -> Self {
        Self {
            part,
            params: None,
            ephemeral: true,
            plot_tab: None,
            show_arrows: None,
            show_frames: None,
            show_robot: None,
            robot: None,
            recorded: None,
            surface: None,
            at_s: None,
            plan_seconds: None,
        }
    }
}

/// The window's state: what is persisted (`settings`) apart from what is derived.
pub struct App {
    pub settings: Settings,
    part: LoadedPoints,
    via: Arc<ViaPoints>,
    plan: Option<Arc<Plan>>,
    joints: Option<Arc<JointPath>>,
    robot: Option<Arc<Robot>>,
    /// The parameters of the plan shown, and whether its zones were shaped by the robot.
    planned: Option<(Params, bool)>,
    baseline: Option<Arc<Plan>>,
    /// The baseline's joint path, where it had one.
    baseline_joints: Option<Arc<JointPath>>,
    error: Option<String>,
    notice: Option<String>,
    replanner: Replanner,
    camera: OrbitCamera,
    gpu: bool,
    ephemeral: bool,
    segments: Arc<Vec<Segment>>,
    /// Bumped each time the scene's segments are rebuilt (the line renderer re-uploads).
    scene_generation: u64,
    scene_key: Option<SceneKey>,
    /// The plots' lines of the data they were made from.
    plot_lines: plots::LineCache,
    hover: Option<usize>,
    export: export_dialog::ExportDialog,
    /// The automatic re-orientation search under way on its worker thread.
    auto_job: Background<Result<AutoReorient, PlanError>>,
    /// The placement search under way on its worker thread.
    place_job: Background<Option<Placement>>,
    /// The Trade-offs tab's sweep.
    pub tradeoffs: tradeoffs::Tradeoffs,
    /// How long the last plan took with its joint path, s (the sweep's estimate), and the
    /// time given in its place ([`StartOptions::plan_seconds`]).
    plan_seconds: Option<f64>,
    fixed_plan_seconds: Option<f64>,
    /// The last placement found, as the `[uframe]` block to paste into the robot file.
    placement_toml: Option<String>,
    /// A log recorded on the controller, and its comparison with the current plan.
    recorded: Option<Recorded>,
    comparison: Option<Arc<Comparison>>,
    /// The via-points picked in the 3-D view, and where a ctrl-drag box began.
    selection: Selection,
    box_from: Option<egui::Pos2>,
    /// Where the 3-D view was drawn last frame (to find the via-points on screen).
    view_rect: Option<egui::Rect>,
    history: History,
    /// The time shown: the arm's pose, the plots' cursor, the joint table.
    playback: playback::Playback,
    /// The part's surface mesh and its triangles as drawn.
    surface: Option<stage::Surface>,
    /// The arm as drawn last: its pose, the robot it is of, its triangles.
    arm: Option<stage::ArmSolids>,
    /// The robot file's link meshes, of the robot loaded.
    link_meshes: Option<stage::LoadedLinks>,
    /// Bumped for every new surface or arm pose (the solids re-upload).
    solids_generation: u64,
    /// What the controls asked for in the last frame, applied before the next frame's
    /// panels are laid out.
    actions: Vec<Action>,
}

/// What the scene was built from; a change rebuilds it.
#[derive(Clone)]
struct SceneKey {
    shown: Shown,
    opts: scene::SceneOptions,
}

impl PartialEq for SceneKey {
    fn eq(&self, o: &Self) -> bool {
        self.shown.same(&o.shown) && self.opts == o.opts
    }
}

impl App {
    /// Builds the app; installs the 3-D pipeline and the panels' painter when eframe runs on
    /// wgpu ([`crate::render::ui_meshes`]), and plans the part.
    pub fn new(cc: &eframe::CreationContext<'_>, start: StartOptions) -> Self {
        let gpu = match cc.wgpu_render_state.as_ref() {
            Some(rs) => {
                LineRenderer::install(rs);
                crate::render::ui_meshes::attach(&cc.egui_ctx, rs);
                true
            }
            None => false,
        };
        let (settings, notes) = start_settings(cc, &start);
        let mut app = Self {
            camera: OrbitCamera::default(),
            via: Arc::new(start.part.via.clone()),
            part: start.part,
            settings,
            plan: None,
            joints: None,
            robot: start
                .robot
                .clone()
                .or_else(|| crate::io::robot_file::nj130().ok())
                .map(Arc::new),
            planned: None,
            baseline: None,
            baseline_joints: None,
            error: None,
            notice: None,
            replanner: Replanner::new(),
            gpu,
            ephemeral: start.ephemeral,
            segments: Arc::new(Vec::new()),
            scene_generation: 0,
            scene_key: None,
            plot_lines: plots::LineCache::default(),
            hover: None,
            export: export_dialog::ExportDialog::default(),
            auto_job: Background::default(),
            place_job: Background::default(),
            tradeoffs: tradeoffs::Tradeoffs::default(),
            plan_seconds: None,
            fixed_plan_seconds: start.plan_seconds,
            placement_toml: None,
            recorded: start.recorded,
            comparison: None,
            selection: Selection::default(),
            box_from: None,
            view_rect: None,
            history: History::new(EditState {
                params: Params::default(),
                regions: Vec::new(),
                tip: Default::default(),
            }),
            actions: Vec::new(),
            playback: playback::Playback {
                t_s: start.at_s.unwrap_or(0.0),
                playing: false,
            },
            surface: None,
            arm: None,
            link_meshes: None,
            solids_generation: 0,
        };
        if let Some(mesh) = start.surface {
            app.set_surface(mesh);
        }
        app.history = History::new(app.edit_state());
        if !app.part.warnings.is_empty() {
            app.notice = Some(app.part.warnings.join("; "));
        }
        if !notes.is_empty() {
            app.notice = Some(format!(
                "saved settings: {} could not be used; started on the defaults for them",
                notes.join(", ")
            ));
        }
        app.replan_if_needed();
        app.camera = app.settings.camera.unwrap_or_else(|| app.framing_camera());
        app
    }

    /// The current plan, if one succeeded.
    pub fn plan(&self) -> Option<&Plan> {
        self.plan.as_deref()
    }

    /// The robot the joint space is checked on, with the frames in force.
    pub fn robot(&self) -> Option<&crate::robot::Robot> {
        self.robot.as_deref()
    }

    /// The message shown for the last failure (bad file or parameters), if any.
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// The last notice shown in the status bar (a file loaded, a search's outcome), if any.
    pub fn notice(&self) -> Option<&str> {
        self.notice.as_deref()
    }

    /// The pinned baseline plan, if any.
    pub fn baseline(&self) -> Option<&Plan> {
        self.baseline.as_deref()
    }

    /// The sample under the pointer in a plot, marked on the 3-D path.
    pub fn hovered_sample(&self) -> Option<usize> {
        self.hover
    }

    /// Whether a plan is being made in the background.
    pub fn planning(&self) -> bool {
        self.replanner.pending()
    }

    /// The export dialog's state.
    pub fn export_dialog(&mut self) -> &mut export_dialog::ExportDialog {
        &mut self.export
    }

    /// The loaded part.
    pub fn part(&self) -> &LoadedPoints {
        &self.part
    }

    /// A camera on the via-points, with the arm at the playback's pose when it is shown and
    /// not much larger than the part.
    fn framing_camera(&self) -> OrbitCamera {
        match &self.plan {
            Some(p) => {
                let (part_lo, part_hi) = scene::bounds(p);
                let (mut lo, mut hi) = (part_lo, part_hi);
                for q in self.arm_outline() {
                    for c in 0..3 {
                        lo[c] = lo[c].min(q[c]);
                        hi[c] = hi[c].max(q[c]);
                    }
                }
                // A part much smaller than the arm (a weld circle, a small zig-zag) is
                // framed alone: framed with the arm it would be a dot.
                let size = |lo: [f32; 3], hi: [f32; 3]| {
                    (0..3).map(|c| (hi[c] - lo[c]).powi(2)).sum::<f32>().sqrt()
                };
                if size(lo, hi) > ARM_FRAMING_RATIO * size(part_lo, part_hi) {
                    (lo, hi) = (part_lo, part_hi);
                }
                OrbitCamera::framing(lo, hi)
            }
            None => OrbitCamera::default(),
        }
    }

    fn accept(&mut self, out: Outcome) {
        self.plan_seconds = Some(out.elapsed.as_secs_f64());
        match out.result {
            Ok(plan) => {
                self.joints = out.joints.map(Arc::new);
                self.plan = Some(Arc::new(plan));
                self.error = None;
                self.compare_recorded();
            }
            Err(e) => self.error = Some(self.part.describe(&e)),
        }
        self.planned = Some((out.params, out.shaped));
    }

    /// The recorded log against the current plan; a log that does not fit it is shown as
    /// the error, and kept for the next plan.
    fn compare_recorded(&mut self) {
        let near = self.comparison.take().map(|c| c.recorded_time_lag_s);
        let (Some(r), Some(plan)) = (&self.recorded, &self.plan) else {
            return;
        };
        match crate::recorded::compare_near(plan, &r.log, near) {
            Ok(c) => self.comparison = Some(Arc::new(c)),
            Err(e) => self.error = Some(format!("{}: {e}", r.name)),
        }
    }

    /// Loads a recorded log and compares it with the plan; a bad file keeps the last one.
    pub fn load_recorded(&mut self, path: &Path) {
        match crate::recorded::read(path) {
            Ok(r) => {
                self.notice = Some(match r.foreign_checksum {
                    true => format!(
                        "recorded log {} (its checksum is the controller's, not checked)",
                        r.name
                    ),
                    false => format!("recorded log {}", r.name),
                });
                self.recorded = Some(r);
                self.error = None;
                // A new log: search every lag, not near the last log's.
                self.comparison = None;
                self.compare_recorded();
                if self.comparison.is_some() {
                    self.settings.path_colour = settings::PathColour::Deviation;
                }
            }
            Err(e) => self.error = Some(e),
        }
    }

    /// The comparison of the recorded log with the current plan, if there is one.
    pub fn comparison(&self) -> Option<&Comparison> {
        self.comparison.as_deref()
    }

    fn replan_if_needed(&mut self) {
        self.poll_background();
        if let Some(out) = self.replanner.poll() {
            self.accept(out);
        }
        if self.planned_now() || self.replanner.pending() {
            return;
        }
        let shaped = self.shaping();
        if let Some(out) = self.replanner.request_shaped(
            self.via.clone(),
            self.settings.params.clone(),
            self.robot.clone(),
            shaped,
        ) {
            self.accept(out);
        } else {
            self.planned = Some((self.settings.params.clone(), shaped));
        }
    }

    /// Whether the plan shown (or under way) is of the parameters and the zone shaping set.
    pub(super) fn planned_now(&self) -> bool {
        let shaped = self.shaping();
        self.planned
            .as_ref()
            .is_some_and(|(p, s)| *p == self.settings.params && *s == shaped)
    }

    /// Whether plans shape their zones by the robot: asked for, and a robot loaded.
    fn shaping(&self) -> bool {
        self.settings.shape_zones && self.robot.is_some()
    }

    /// Loads a via-point file; a bad one leaves the current part and shows why.
    pub fn load(&mut self, path: &Path) {
        let read = crate::io::program::ReadOptions::default();
        match crate::io::program::load(path, self.settings.tip, &read) {
            Ok(part) => {
                let framed = self.framed_robot(&part);
                let part = self.robot_spun(part);
                self.set_part(part);
                // A new part: its log's lag is searched afresh.
                self.comparison = None;
                self.settings.params.reorient_freq_hz.clear();
                self.selection.clear();
                self.history = History::new(self.edit_state());
                self.unpin();
                self.error = None;
                let mut notes = self.part.warnings.clone();
                notes.extend(framed);
                // A part that gives no speed runs at the named default, not the thesis's
                // cruise, which follows its closest pair of via-points.
                if self.part.via.speeds().is_empty() && self.settings.params.speed_mm_s.is_none() {
                    let v = crate::planner::params::DEFAULT_PROCESS_SPEED_MM_S;
                    self.settings.params.speed_mm_s = Some(v);
                    notes.push(format!("the part gives no speed: it runs at {v} mm/s"));
                }
                self.notice = Some(match notes.as_slice() {
                    [] => format!("loaded {}", self.part.name),
                    w => format!("loaded with notes: {}", w.join("; ")),
                });
                // A new part's playback starts at its beginning, paused.
                self.playback = playback::Playback::default();
                self.replan_if_needed();
                self.camera = self.framing_camera();
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// The robot with the frames a robot program gives (its tool, work object, base); a
    /// note that says which, none for a part that gives none.
    fn framed_robot(&mut self, part: &LoadedPoints) -> Option<String> {
        let robot = self.robot.as_ref()?;
        if part.frames.tool.is_none() && part.frames.uframe.is_none() && part.frames.base.is_none()
        {
            return None;
        }
        let mut framed = (**robot).clone();
        part.frames.apply(&mut framed);
        self.robot = Some(Arc::new(framed));
        let given = part.frames.lines(&|_| None);
        Some(format!("the program's frames: {}", given.join("; ")))
    }

    /// Loads a robot description; a bad one keeps the current robot and shows why.
    pub fn load_robot(&mut self, path: &Path) {
        match crate::io::robot_file::load(path) {
            Ok(r) => {
                self.notice = Some(format!("robot: {}", r.name));
                self.robot = Some(Arc::new(r));
                self.error = None;
                self.planned = None;
                self.replan_if_needed();
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// The joint path of the current plan, if a robot is loaded.
    pub fn joints(&self) -> Option<&JointPath> {
        self.joints.as_deref()
    }

    fn apply(&mut self, action: Action) {
        match action {
            Action::OpenFile => {
                let mut dialog = rfd::FileDialog::new();
                for f in crate::io::program::Format::ALL {
                    dialog = dialog.add_filter(f.label(), f.extensions());
                }
                if let Some(path) = dialog.pick_file() {
                    self.load(&path);
                }
            }
            Action::PinBaseline => self.pin(),
            Action::ClearBaseline => self.unpin(),
            Action::ResetView => self.camera = self.framing_camera(),
            Action::ResetParams => self.settings.params = Params::default(),
            Action::OpenExport => self.export.open = true,
            Action::OpenRobot => {
                if let Some(path) = rfd::FileDialog::new()
                    .add_filter("robot description", &["toml"])
                    .pick_file()
                {
                    self.load_robot(&path);
                }
            }
            Action::OpenRecorded => {
                if let Some(path) = rfd::FileDialog::new()
                    .add_filter("moni log", &["log"])
                    .pick_file()
                {
                    self.load_recorded(&path);
                }
            }
            Action::CloseRecorded => {
                self.recorded = None;
                self.comparison = None;
            }
            Action::SavePart => {
                if let Some(path) = rfd::FileDialog::new()
                    .add_filter("via-point CSV", &["csv"])
                    .set_file_name("part.csv")
                    .save_file()
                {
                    self.save_part(&path);
                }
            }
            Action::Undo => self.undo(),
            Action::Redo => self.redo(),
            Action::Mark(region) => self.mark_selection(region),
            Action::Unpick => self.selection.clear(),
            Action::AutoReorient => self.auto_reorient(),
            Action::PlacePart => self.place_part(),
            Action::RunSweep => self.run_sweep(),
            Action::CancelSweep => self.cancel_sweep(),
            Action::ApplyTradeoff(i) => self.take_tradeoff(i),
            Action::OpenSurface => {
                if let Some(path) = rfd::FileDialog::new()
                    .add_filter("part surface (STL, OBJ)", &["stl", "STL", "obj", "OBJ"])
                    .pick_file()
                {
                    self.load_surface(&path);
                }
            }
            Action::PlayPause => {
                let end = self.plan_end_s();
                self.playback.toggle(end);
            }
            Action::Seek(t) => self.seek(t),
        }
    }

    /// The current plan and its joint path become the baseline.
    fn pin(&mut self) {
        self.baseline = self.plan.clone();
        self.baseline_joints = self.joints.clone();
    }

    fn unpin(&mut self) {
        self.baseline = None;
        self.baseline_joints = None;
    }

    /// `plan` with what is drawn with it.
    fn shown(&self, plan: Arc<Plan>) -> Shown {
        Shown {
            plan,
            baseline: self.baseline.clone(),
            baseline_joints: self.baseline_joints.clone(),
            joints: self.joints.clone(),
            recorded: self.comparison.clone(),
        }
    }

    fn refresh_scene(&mut self) {
        let Some(plan) = &self.plan else {
            return;
        };
        let key = SceneKey {
            shown: self.shown(plan.clone()),
            opts: scene::SceneOptions {
                arrows: self.settings.show_arrows,
                frames: self.settings.show_frames,
                frame_every_s: self.settings.frame_every_s,
                baseline: self.settings.show_baseline,
                tolerance_mm: plan.params().tolerance_mm,
                colour: self.settings.path_colour,
            },
        };
        if self.scene_key.as_ref() != Some(&key) {
            self.segments = Arc::new(scene::build(
                plan,
                self.baseline.as_deref(),
                self.joints.as_deref(),
                self.comparison.as_deref(),
                &key.opts,
            ));
            self.scene_generation += 1;
            self.scene_key = Some(key);
        }
    }
}

/// The settings a window starts on: the saved ones (the defaults for an ephemeral window),
/// with what the command line gave over them, and the names of the saved settings that
/// could not be used.
fn start_settings(
    cc: &eframe::CreationContext<'_>,
    start: &StartOptions,
) -> (Settings, Vec<String>) {
    let (mut settings, mut notes) = if start.ephemeral {
        (Settings::default(), Vec::new())
    } else {
        native::saved_settings(cc.storage)
    };
    // egui's own saved zoom: 0 (or NaN) would break every layout.
    let zoom = cc.egui_ctx.zoom_factor();
    if !(zoom.is_finite() && (0.25..=5.0).contains(&zoom)) {
        cc.egui_ctx.set_zoom_factor(1.0);
        notes.push(format!("zoom factor {zoom}"));
    }
    if let Some(p) = start.params.clone() {
        settings.params = p;
    }
    if let Some(t) = start.plot_tab {
        settings.plot_tab = t;
    }
    if let Some(a) = start.show_arrows {
        settings.show_arrows = a;
    }
    if let Some(f) = start.show_frames {
        settings.show_frames = f;
    }
    if let Some(r) = start.show_robot {
        settings.show_robot = r;
    }
    // A part given by normals arrives tipped as the command line asked.
    if start.part.normals.is_some() {
        settings.tip = start.part.tip;
    }
    (settings, notes)
}
