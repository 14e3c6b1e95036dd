//! The tuning window (eframe, wgpu renderer): sliders that replan, the 3-D view, the plots,
//! the metrics. The same `App` runs in a window, headless (`pathtune render`) and in the
//! snapshot tests.

mod background;
pub mod controls;
mod editing;
pub mod export_dialog;
pub mod history;
pub mod metrics_panel;
pub mod plots;
pub mod replanner;
pub mod scene;
pub mod selection;
pub mod settings;
pub mod shown;
pub mod view3d;

use std::path::Path;
use std::sync::Arc;

use egui::{Color32, RichText};

use crate::io::points_csv::{self, LoadedPoints};
use crate::planner::{Params, Plan, PlanError, ViaPoints, ZoneInfo};
use crate::recorded::{Comparison, Recorded};
use crate::render::{LineRenderer, OrbitCamera, Segment};
use crate::report;
use crate::robot::auto_reorient::AutoReorient;
use crate::robot::placement::Placement;
use crate::robot::{self, JointPath, Robot};
use background::Background;
use controls::{Action, PanelInfo};
use history::{EditState, History};
use replanner::{Outcome, Replanner};
use selection::Selection;
use settings::{PathColour, Settings};
use shown::Shown;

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
    /// The robot for the joint-space figures (None: the embedded NJ130-2.6).
    pub robot: Option<Robot>,
    /// A log recorded on the controller, to compare with the plan.
    pub recorded: Option<Recorded>,
}

/// The window's state: what is persisted (`settings`) apart from what is derived.
pub struct App {
    pub settings: Settings,
    part: LoadedPoints,
    via: Arc<ViaPoints>,
    plan: Option<Arc<Plan>>,
    joints: Option<Arc<JointPath>>,
    robot: Option<Arc<Robot>>,
    planned: Option<Params>,
    baseline: Option<Arc<Plan>>,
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
        let (mut settings, mut notes) = if start.ephemeral {
            (Settings::default(), Vec::new())
        } else {
            saved_settings(cc.storage)
        };
        // egui's own saved zoom: 0 (or NaN) would break every layout.
        let zoom = cc.egui_ctx.zoom_factor();
        if !(zoom.is_finite() && (0.25..=5.0).contains(&zoom)) {
            cc.egui_ctx.set_zoom_factor(1.0);
            notes.push(format!("zoom factor {zoom}"));
        }
        if let Some(p) = start.params {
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
        // A part given by normals arrives tipped as the command line asked.
        if start.part.normals.is_some() {
            settings.tip = start.part.tip;
        }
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
        };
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

    /// The message shown for the last failure (bad file or parameters), if any.
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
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

    fn framing_camera(&self) -> OrbitCamera {
        match &self.plan {
            Some(p) => {
                let (lo, hi) = scene::bounds(p);
                OrbitCamera::framing(lo, hi)
            }
            None => OrbitCamera::default(),
        }
    }

    fn accept(&mut self, out: Outcome) {
        match out.result {
            Ok(plan) => {
                self.joints = out.joints.map(Arc::new);
                self.plan = Some(Arc::new(plan));
                self.error = None;
                self.compare_recorded();
            }
            Err(e) => self.error = Some(self.part.describe(&e)),
        }
        self.planned = Some(out.params);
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
        if self.planned.as_ref() == Some(&self.settings.params) || self.replanner.pending() {
            return;
        }
        if let Some(out) = self.replanner.request(
            self.via.clone(),
            self.settings.params.clone(),
            self.robot.clone(),
        ) {
            self.accept(out);
        } else {
            self.planned = Some(self.settings.params.clone());
        }
    }

    /// Loads a via-point file; a bad one leaves the current part and shows why.
    pub fn load(&mut self, path: &Path) {
        match points_csv::load(path, self.settings.tip) {
            Ok(part) => {
                self.set_part(part);
                // A new part: its log's lag is searched afresh.
                self.comparison = None;
                self.settings.params.reorient_freq_hz.clear();
                self.selection.clear();
                self.history = History::new(self.edit_state());
                self.baseline = None;
                self.error = None;
                self.notice = Some(match self.part.warnings.as_slice() {
                    [] => format!("loaded {}", self.part.name),
                    w => format!("loaded with warnings: {}", w.join("; ")),
                });
                self.replan_if_needed();
                self.camera = self.framing_camera();
            }
            Err(e) => self.error = Some(e.to_string()),
        }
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

    /// Starts the search for each zone's fastest frequency at which the robot keeps its
    /// limits, on a worker thread ([`App::poll_background`] applies it).
    pub fn auto_reorient(&mut self) {
        let Some(robot) = self.robot.clone() else {
            self.error = Some("no robot loaded: open a robot description first".into());
            return;
        };
        let (via, params) = (self.via.clone(), self.settings.params.clone());
        let started = self.auto_job.start("the re-orientation search", move || {
            robot::auto_reorient::search(&via, &params, &robot)
        });
        if let Err(e) = started {
            self.error = Some(e);
        }
    }

    /// Whether the automatic re-orientation search is still running.
    pub fn auto_reorient_pending(&self) -> bool {
        self.auto_job.pending()
    }

    /// Starts the search for a placement of the part (its `[uframe]`) where the whole
    /// current plan is reachable, on a worker thread ([`App::poll_background`] applies it
    /// to the loaded robot and shows the block to paste into its file).
    pub fn place_part(&mut self) {
        let (Some(robot), Some(plan)) = (self.robot.clone(), self.plan.clone()) else {
            self.error =
                Some("placing needs a robot and a plan: open a robot description first".into());
            return;
        };
        let started = self.place_job.start("the placement search", move || {
            robot::placement::search(&plan, &robot)
        });
        if let Err(e) = started {
            self.error = Some(e);
        }
    }

    /// Whether any background work (a slow plan, a search) is still running.
    pub fn busy(&self) -> bool {
        self.planning() || self.auto_job.pending() || self.place_job.pending()
    }

    /// The last placement found, as a `[uframe]` block.
    pub fn placement_toml(&self) -> Option<&str> {
        self.placement_toml.as_deref()
    }

    /// Applies the searches' results once they are there.
    fn poll_background(&mut self) {
        match self.auto_job.poll() {
            Some(Ok(Ok(a))) => {
                let lines = &self.part.lines;
                let text = a.describe(&|i| lines.get(i).copied().unwrap_or(0));
                self.notice = Some(text.replace('\n', " ").replace("  ", " "));
                self.settings.params = a.params;
            }
            Some(Ok(Err(e))) => self.error = Some(self.part.describe(&e)),
            Some(Err(e)) => self.error = Some(format!("the re-orientation search: {e}")),
            None => {}
        }
        match self.place_job.poll() {
            Some(Ok(Some(placed))) => {
                if let Some(r) = &self.robot {
                    self.robot = Some(Arc::new(Robot {
                        uframe: placed.uframe,
                        ..(**r).clone()
                    }));
                    self.planned = None;
                }
                self.notice = Some(placed.describe());
                self.placement_toml = Some(placed.toml());
            }
            Some(Ok(None)) => {
                self.error = Some(
                    "no placement within the robot's reach makes the whole path reachable".into(),
                )
            }
            Some(Err(e)) => self.error = Some(format!("the placement search: {e}")),
            None => {}
        }
    }

    /// The joint path of the current plan, if a robot is loaded.
    pub fn joints(&self) -> Option<&JointPath> {
        self.joints.as_deref()
    }

    fn apply(&mut self, action: Action) {
        match action {
            Action::OpenFile => {
                if let Some(path) = rfd::FileDialog::new()
                    .add_filter("via-point CSV", &["csv", "txt"])
                    .pick_file()
                {
                    self.load(&path);
                }
            }
            Action::PinBaseline => self.baseline = self.plan.clone(),
            Action::ClearBaseline => self.baseline = None,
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
        }
    }

    /// `plan` with what is drawn with it.
    fn shown(&self, plan: Arc<Plan>) -> Shown {
        Shown {
            plan,
            baseline: self.baseline.clone(),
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

    /// The whole window, inside `ui`.
    pub fn window_ui(&mut self, ui: &mut egui::Ui) {
        self.dropped_files(ui.ctx());
        self.shortcuts(ui.ctx());
        let zones = self
            .plan
            .as_ref()
            .map(|p| p.zones().to_vec())
            .unwrap_or_default();
        egui::Panel::top("status")
            .frame(panel_frame(ui))
            .show(ui, |ui| self.status_bar_ui(ui, zones.len()));
        let actions = egui::Panel::left("controls")
            .frame(panel_frame(ui))
            .resizable(false)
            .exact_size(300.0)
            .show(ui, |ui| self.controls_panel_ui(ui, &zones))
            .inner;
        egui::Panel::right("metrics")
            .frame(panel_frame(ui))
            .resizable(false)
            .exact_size(330.0)
            .show(ui, |ui| self.metrics_panel_ui(ui));
        self.hover = self.plots_panel_ui(ui);
        for a in actions {
            self.apply(a);
        }
        self.end_of_frame_edits(ui.ctx());
        self.replan_if_needed();
        self.refresh_scene();
        egui::CentralPanel::no_frame().show(ui, |ui| self.view_ui(ui));
        self.export.show(
            ui.ctx(),
            &mut self.settings.export,
            self.plan.as_deref(),
            (self.robot.as_deref(), self.joints.as_deref()),
        );
        self.placement_window(ui.ctx());
        if self.busy() {
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_millis(16));
        }
    }

    /// A via-point file dropped on the window is opened.
    fn dropped_files(&mut self, ctx: &egui::Context) {
        let dropped = ctx.input(|i| i.raw.dropped_files.first().map(|f| f.path().to_path_buf()));
        if let Some(path) = dropped {
            self.load(&path);
        }
    }

    /// The side panel's controls, scrolling; the actions they asked for.
    fn controls_panel_ui(&mut self, ui: &mut egui::Ui, zones: &[ZoneInfo]) -> Vec<Action> {
        egui::ScrollArea::vertical()
            .show(ui, |ui| {
                let info = PanelInfo {
                    zones,
                    process_speed_mm_s: self
                        .plan
                        .as_ref()
                        .map(|p| p.metrics().process_speed_m_s * 1000.0),
                    has_baseline: self.baseline.is_some(),
                    robot: self.robot.as_ref().map(|r| r.name.as_str()),
                    recorded: self.recorded.as_ref().map(|r| r.name.as_str()),
                    part: self.part_info(),
                };
                controls::controls_ui(ui, &mut self.settings, &info)
            })
            .inner
    }

    /// The bottom panel's plots; the sample hovered in them.
    fn plots_panel_ui(&mut self, ui: &mut egui::Ui) -> Option<usize> {
        let plan = self.plan.clone()?;
        egui::Panel::bottom("plots")
            .frame(panel_frame(ui))
            .resizable(true)
            .default_size(290.0)
            .min_size(160.0)
            .show(ui, |ui| {
                let shown = self.shown(plan);
                plots::plots_ui(
                    ui,
                    &shown,
                    &mut self.plot_lines,
                    &mut self.settings.plot_tab,
                    self.hover,
                )
            })
            .inner
    }

    /// The part, what runs in the background, and the last error or notice.
    fn status_bar_ui(&self, ui: &mut egui::Ui, zones: usize) {
        ui.horizontal(|ui| {
            ui.strong("pathtune");
            ui.label(format!(
                "{}  ({}, {})",
                self.part.name,
                crate::words::counted(self.part.via.len(), "via-point"),
                crate::words::counted(zones, "re-orientation zone")
            ));
            // A background plan that comes back within a few frames (the hood's, while a
            // slider moves) would only flash the spinner.
            if self.replanner.waited().is_some_and(|w| w > SPINNER_AFTER) {
                ui.spinner();
                ui.label("planning...");
            }
            if self.auto_job.pending() {
                ui.spinner();
                ui.label("searching the zones' frequencies...");
            }
            if self.place_job.pending() {
                ui.spinner();
                ui.label("searching a placement...");
            }
            if let Some(e) = &self.error {
                // Truncated to the window (the full text on hover), so a long message
                // never widens the layout.
                ui.add(
                    egui::Label::new(
                        RichText::new(format!("Error: {e}  (showing the last good plan)"))
                            .color(Color32::from_rgb(255, 90, 90)),
                    )
                    .truncate(),
                );
            } else if let Some(n) = &self.notice {
                ui.add(egui::Label::new(RichText::new(n).color(Color32::GRAY)).truncate());
            }
        });
    }

    /// The plan's metrics (against the pinned baseline) and the joint-space figures.
    fn metrics_panel_ui(&self, ui: &mut egui::Ui) {
        ui.heading("Metrics (tables 3.5, 3.7)");
        match &self.plan {
            Some(p) => {
                metrics_panel::metrics_ui(
                    ui,
                    p.metrics(),
                    self.baseline.as_ref().map(|b| b.metrics()),
                    !self.ephemeral,
                );
                if self.baseline.is_some() {
                    ui.label(
                        RichText::new("third column: change against the pinned baseline").small(),
                    );
                }
                let lines = &self.part.lines;
                let corners = report::corner_rows(p, &|i| lines.get(i).copied().unwrap_or(0));
                metrics_panel::corners_ui(ui, &corners);
            }
            None => {
                ui.label("No plan yet.");
            }
        }
        if let (Some(j), Some(p)) = (&self.joints, &self.plan) {
            ui.separator();
            ui.heading("Joint space");
            metrics_panel::joints_ui(ui, &j.metrics, p.params().ts_s);
        }
        if let (Some(r), Some(c)) = (&self.recorded, &self.comparison) {
            ui.separator();
            ui.heading("Recorded log");
            metrics_panel::recorded_ui(ui, r, c);
        }
    }

    /// The 3-D view of the path, coloured by speed or joint use, with the hovered sample.
    fn view_ui(&mut self, ui: &mut egui::Ui) {
        let points = self.part.via.points();
        let selected: Vec<[f64; 3]> = self.selection.iter().map(|i| points[i].pos_mm).collect();
        let input = view3d::ViewInput {
            segments: &self.segments,
            generation: self.scene_generation,
            gpu: self.gpu,
            legend: match (&self.joints, &self.comparison, self.settings.path_colour) {
                (Some(j), _, PathColour::JointUse) => {
                    Some(("joint use [%]", 0.0, 100.0 * scene::joint_range(j)))
                }
                (_, Some(c), PathColour::Deviation) => {
                    Some(("deviation [mm]", 0.0, scene::deviation_range(c)))
                }
                _ => self.plan.as_deref().map(|p| {
                    let (a, b) = scene::speed_range(p);
                    ("speed [m/s]", a, b)
                }),
            },
            marker: self
                .hover
                .and_then(|k| self.plan.as_ref()?.samples().get(k))
                .map(|s| (s.pos_mm, s.quat)),
            selected: &selected,
        };
        let out = view3d::view_ui(ui, &mut self.camera, &mut self.box_from, &input);
        self.view_rect = Some(out.rect);
        if let Some(pick) = out.pick {
            self.pick(pick, out.rect);
        }
    }

    /// The placement found, as the block to paste into the robot file; already applied to
    /// the loaded robot.
    fn placement_window(&mut self, ctx: &egui::Context) {
        let Some(toml) = self.placement_toml.clone() else {
            return;
        };
        let mut open = true;
        egui::Window::new("Placement")
            .open(&mut open)
            .collapsible(false)
            // Over the 3-D view's lower left, clear of the controls and the metrics.
            .default_pos([320.0, 330.0])
            .show(ctx, |ui| {
                ui.label("Applied to the loaded robot. To keep it, paste into its file:");
                ui.code(toml.trim_end());
                if ui.button("Copy").clicked() {
                    ctx.copy_text(toml.clone());
                }
            });
        if !open {
            self.placement_toml = None;
        }
    }
}

/// The saved settings ([`Settings::from_saved`]), with what was replaced.
fn saved_settings(storage: Option<&dyn eframe::Storage>) -> (Settings, Vec<String>) {
    match storage.and_then(|s| s.get_string(eframe::APP_KEY)) {
        Some(text) => Settings::from_saved(&text),
        None => (Settings::default(), Vec::new()),
    }
}

/// Panels paint no background of their own: the frame is cleared to the panel colour
/// instead ([`eframe::App::clear_color`], [`crate::headless`]). On a software rasteriser each
/// full-window layer of fill costs a large share of a frame; a clear costs next to nothing.
fn panel_frame(ui: &egui::Ui) -> egui::Frame {
    egui::Frame::side_top_panel(ui.style()).fill(Color32::TRANSPARENT)
}

impl eframe::App for App {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.window_ui(ui);
    }

    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        if !self.ephemeral {
            self.settings.camera = Some(self.camera);
            eframe::set_value(storage, eframe::APP_KEY, &self.settings);
        }
    }
}

/// Opens the window on `start`.
pub fn run_window(start: StartOptions) -> Result<(), eframe::Error> {
    let options = native_options(&format!("pathtune - {}", start.part.name));
    eframe::run_native(
        "pathtune",
        options,
        Box::new(move |cc| Ok(Box::new(App::new(cc, start)))),
    )
}

/// The window's options (the window bench opens the same window).
pub fn native_options(title: &str) -> eframe::NativeOptions {
    eframe::NativeOptions {
        renderer: eframe::Renderer::Wgpu,
        viewport: egui::ViewportBuilder::default()
            .with_title(title)
            .with_inner_size([1280.0, 800.0])
            .with_drag_and_drop(true),
        ..Default::default()
    }
}
