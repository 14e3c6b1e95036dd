//! The export dialog: folder, base name, the PDL and moni options, then the files written and
//! their sizes, or why nothing was written.

use std::path::PathBuf;

use egui::{Color32, DragValue, RichText};

use crate::export::{self, AngleUnit, ExportOptions};
use crate::frames::Pos;
use crate::planner::Plan;
use crate::robot::{JointPath, Robot};

/// The dialog's state (options persist with the settings).
#[derive(Clone, Debug)]
pub struct ExportDialog {
    pub open: bool,
    pub folder: String,
    pub base: String,
    /// Existing files the user has been asked about.
    confirm: Option<Vec<PathBuf>>,
    message: Option<Result<String, String>>,
}

/// The frames the program sets, read-only: those the joint-space figures were checked
/// with (the robot file's, the placement's), so that the robot replays what was checked.
fn frames_ui(ui: &mut egui::Ui, opts: &ExportOptions, robot: Option<&Robot>) {
    let line = |ui: &mut egui::Ui, label: &str, p: &Pos| {
        let [x, y, z, a, e, r] = p.values();
        ui.monospace(format!(
            "{label:<8} {x:.1}, {y:.1}, {z:.1}, {a:.1}, {e:.1}, {r:.1}"
        ));
    };
    line(ui, "$BASE", &opts.base);
    line(ui, "$UFRAME", &opts.uframe);
    line(ui, "$TOOL", &opts.tool);
    ui.label(match robot {
        Some(r) => format!(
            "The frames of {} as checked: change them in its robot file, or with Place part \
             automatically",
            r.name
        ),
        None => "No robot: the frames are zero".to_string(),
    });
}

/// The safe joint pose of the first MOVE TO.
fn safe_pose_ui(ui: &mut egui::Ui, opts: &mut ExportOptions) {
    ui.label("Safe joint pose (MOVE TO), deg");
    ui.horizontal(|ui| {
        for (j, v) in opts.safe_pose.0.iter_mut().enumerate() {
            ui.add(
                DragValue::new(v)
                    .speed(0.5)
                    .range(-360.0..=360.0)
                    .prefix(format!("j{} ", j + 1)),
            );
        }
    });
}

/// Closed, writing `moni_2.*` (listing 4.1's name) into the working folder.
impl Default for ExportDialog {
    fn default() -> Self {
        Self {
            open: false,
            folder: ".".into(),
            base: "moni_2".into(),
            confirm: None,
            message: None,
        }
    }
}

impl ExportDialog {
    /// Shows the dialog when open; writes the files on request.
    pub fn show(
        &mut self,
        ctx: &egui::Context,
        opts: &mut ExportOptions,
        plan: Option<&Plan>,
        (robot, joints): (Option<&Robot>, Option<&JointPath>),
    ) {
        let mut open = self.open;
        egui::Window::new("Export for the C5G")
            .open(&mut open)
            .resizable(false)
            .show(ctx, |ui| {
                self.names_ui(ui, opts);
                safe_pose_ui(ui, opts);
                let framed = robot.map_or_else(|| opts.clone(), |r| opts.with_frames(r));
                frames_ui(ui, &framed, robot);
                ui.separator();
                let targets = export::targets_in(
                    std::path::Path::new(&self.folder),
                    &self.base,
                    joints.is_some(),
                );
                self.export_ui(ui, &framed, plan, joints, &targets);
                self.message_ui(ui);
            });
        self.open = open;
    }

    /// Folder, base name, program name, `$RPL_DIR_PATH`, the records' angle unit.
    fn names_ui(&mut self, ui: &mut egui::Ui, opts: &mut ExportOptions) {
        egui::Grid::new("export_grid")
            .num_columns(2)
            .show(ui, |ui| {
                let l = ui.label("Folder");
                ui.horizontal(|ui| {
                    ui.text_edit_singleline(&mut self.folder).labelled_by(l.id);
                    if ui.button("Browse...").clicked()
                        && let Some(dir) = rfd::FileDialog::new().pick_folder()
                    {
                        self.folder = dir.display().to_string();
                    }
                });
                ui.end_row();
                let l = ui.label("Base name");
                ui.text_edit_singleline(&mut self.base)
                    .labelled_by(l.id)
                    .on_hover_text(
                        "Writes BASE.log, BASE.pdl, BASE.csv and, with a robot, BASE_joints.csv",
                    );
                ui.end_row();
                let l = ui.label("Program name");
                ui.text_edit_singleline(&mut opts.program).labelled_by(l.id);
                ui.end_row();
                let l = ui.label("$RPL_DIR_PATH");
                ui.text_edit_singleline(&mut opts.rpl_dir).labelled_by(l.id);
                ui.end_row();
                ui.label("Record angles");
                ui.horizontal(|ui| {
                    let unit = &mut opts.record_angles;
                    ui.radio_value(unit, AngleUnit::Rad, "rad (published tooling)");
                    ui.radio_value(unit, AngleUnit::Deg, "deg");
                });
                ui.end_row();
            });
    }

    /// The Export button, or the question whether to replace files that exist.
    fn export_ui(
        &mut self,
        ui: &mut egui::Ui,
        opts: &ExportOptions,
        plan: Option<&Plan>,
        joints: Option<&JointPath>,
        targets: &export::Targets,
    ) {
        if let Some(existing) = self.confirm.clone() {
            let names: Vec<String> = existing.iter().map(|p| p.display().to_string()).collect();
            ui.label(
                RichText::new(format!("Replace {}?", names.join(", ")))
                    .color(Color32::from_rgb(255, 200, 80)),
            );
            ui.horizontal(|ui| {
                if ui.button("Replace").clicked() {
                    self.confirm = None;
                    self.message = Some(Self::write(plan, joints, opts, targets, true));
                }
                if ui.button("Cancel").clicked() {
                    self.confirm = None;
                }
            });
            return;
        }
        let ready = plan.is_some() && !self.base.trim().is_empty();
        if ui.add_enabled(ready, egui::Button::new("Export")).clicked() {
            let existing: Vec<PathBuf> =
                [&targets.moni, &targets.pdl, &targets.csv, &targets.joints]
                    .into_iter()
                    .flatten()
                    .filter(|p| p.exists())
                    .cloned()
                    .collect();
            if existing.is_empty() {
                self.message = Some(Self::write(plan, joints, opts, targets, false));
            } else {
                self.confirm = Some(existing);
            }
        }
    }

    /// The files written and their sizes, or why nothing was written.
    fn message_ui(&self, ui: &mut egui::Ui) {
        match &self.message {
            Some(Ok(m)) => {
                ui.label(RichText::new(m).color(Color32::from_rgb(120, 220, 120)));
            }
            Some(Err(m)) => {
                ui.label(
                    RichText::new(format!("Nothing written: {m}"))
                        .color(Color32::from_rgb(255, 90, 90)),
                );
            }
            None => {}
        }
    }

    fn write(
        plan: Option<&Plan>,
        joints: Option<&JointPath>,
        opts: &ExportOptions,
        targets: &export::Targets,
        overwrite: bool,
    ) -> Result<String, String> {
        let plan = plan.ok_or("no plan to export")?;
        let written = export::export(plan, joints, opts, export::now(), targets, overwrite)
            .map_err(|e| e.to_string())?;
        Ok(written
            .iter()
            .map(|(p, n)| format!("wrote {} ({n} bytes)", p.display()))
            .collect::<Vec<_>>()
            .join("\n"))
    }
}
