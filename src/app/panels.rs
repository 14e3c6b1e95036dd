//! The window's panels, laid out after every change to the plan is made: the status bar,
//! the controls, the metrics, the plots, the 3-D view, and the placement found.

use egui::{Color32, RichText};

use super::controls::{self, Action, PanelInfo};
use super::settings::PlotTab;
use super::{App, SPINNER_AFTER, metrics_panel, plots, tradeoffs_plot};
use crate::planner::ZoneInfo;
use crate::report;

impl App {
    /// The whole window, inside `ui`.
    pub fn window_ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.dropped_files(&ctx);
        self.shortcuts(&ctx);
        self.playback_keys(&ctx);
        // Every change to the plan first (what the controls asked for last frame, the
        // edits, the replan), so that every panel below shows the same plan.
        for a in std::mem::take(&mut self.actions) {
            self.apply(a);
        }
        self.settle_edits(&ctx);
        self.replan_if_needed();
        self.refresh_scene();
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
        egui::CentralPanel::no_frame().show(ui, |ui| self.view_ui(ui));
        self.export.show(
            ui.ctx(),
            &mut self.settings.export,
            self.plan.as_deref(),
            (self.robot.as_deref(), self.joints.as_deref()),
        );
        self.placement_window(&ctx);
        // What the panels changed (a slider, a button) is planned at the next frame, at
        // once, and shown there in every panel together (the Trade-offs tab pushed its own).
        self.actions.extend(actions);
        let changed = !self.planned_now();
        if !self.actions.is_empty() || (changed && !self.replanner.pending()) {
            ctx.request_repaint();
        }
        if self.busy() {
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_millis(16));
        }
        if self.playback.playing {
            ctx.request_repaint();
        }
    }

    /// A file dropped on the window is opened: a mesh (.stl, .obj) as the part's surface,
    /// anything else as a via-point file.
    fn dropped_files(&mut self, ctx: &egui::Context) {
        let dropped = ctx.input(|i| i.raw.dropped_files.first().map(|f| f.path().to_path_buf()));
        if let Some(path) = dropped {
            let ext = path
                .extension()
                .and_then(|e| e.to_str())
                .map(str::to_ascii_lowercase);
            match ext.as_deref() {
                Some("stl" | "obj") => self.load_surface(&path),
                _ => self.load(&path),
            }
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
                let shown = self.shown(plan.clone());
                let playhead = self.playback_sample();
                let hovered = plots::plots_ui(
                    ui,
                    &shown,
                    &mut self.plot_lines,
                    &mut self.settings.plot_tab,
                    self.hover,
                    playhead,
                );
                if self.settings.plot_tab == PlotTab::TradeOffs {
                    self.tradeoffs_tab_ui(ui);
                }
                hovered
            })
            .inner
    }

    /// The Trade-offs tab under the plots' tab bar.
    fn tradeoffs_tab_ui(&mut self, ui: &mut egui::Ui) {
        let current = self.current_row();
        let rows = self.tradeoffs.shown_rows();
        let progress = self.tradeoffs.progress();
        let zones = self.part.via.zones().len();
        let base = self.settings.params.clone();
        let t = &mut self.tradeoffs;
        t.knobs_for(&base, zones);
        let mut view = tradeoffs_plot::View {
            rows: rows.as_deref().map(|r| r.as_slice()),
            progress,
            current: current.as_ref(),
            base: &base,
            knobs: &mut t.knobs,
            axes: &mut t.axes,
            plan_s: self.fixed_plan_seconds.or(self.plan_seconds),
        };
        tradeoffs_plot::tradeoffs_ui(ui, &mut view, &mut self.actions);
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
                metrics_panel::off_program_ui(ui, p, &|i| lines.get(i).copied().unwrap_or(0));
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

/// Panels paint no background of their own: the frame is cleared to the panel colour
/// instead ([`eframe::App::clear_color`], [`crate::headless`]). On a software rasteriser each
/// full-window layer of fill costs a large share of a frame; a clear costs next to nothing.
fn panel_frame(ui: &egui::Ui) -> egui::Frame {
    egui::Frame::side_top_panel(ui.style()).fill(Color32::TRANSPARENT)
}
