//! Editing the part in the window: picking via-points, marking them tech or re-orientation,
//! the lead and tilt of a part given by normals, undo and redo, **Save part...**.

use std::path::Path;
use std::sync::Arc;

use egui::{Key, KeyboardShortcut, Modifiers, Pos2, Rect};

use super::App;
use super::controls::PartInfo;
use super::history::EditState;
use super::selection::Pick;
use crate::io::points_csv::LoadedPoints;
use crate::planner::Region;
use crate::words::counted;

impl App {
    /// What undo and redo step over.
    pub(super) fn edit_state(&self) -> EditState {
        EditState {
            params: self.settings.params.clone(),
            regions: self.part.via.points().iter().map(|p| p.region).collect(),
            tip: self.settings.tip,
        }
    }

    /// Makes `part` the one planned.
    pub(super) fn set_part(&mut self, part: LoadedPoints) {
        self.via = Arc::new(part.via.clone());
        self.part = part;
        self.selection.keep_below(self.part.via.len());
        self.planned = None;
    }

    /// The panel's view of the editing state.
    pub(super) fn part_info(&self) -> PartInfo {
        let lines = &self.part.lines;
        let line = |i: Option<usize>| i.and_then(|i| lines.get(i).copied());
        PartInfo {
            picked: self.selection.len(),
            picked_lines: line(self.selection.iter().next())
                .zip(line(self.selection.iter().last())),
            normals: self.part.normals.is_some(),
            can_undo: self.history.can_undo(),
            can_redo: self.history.can_redo(),
        }
    }

    /// Marks the picked via-points as `region`; the part replans at once. A change in the
    /// number of zones drops a per-zone frequency list (it would no longer match).
    pub fn mark_selection(&mut self, region: Region) {
        if self.selection.is_empty() {
            return;
        }
        let mut regions = self.edit_state().regions;
        for i in self.selection.iter() {
            regions[i] = region;
        }
        let zones = self.part.via.zones().len();
        self.set_part(self.part.with_regions(&regions));
        if self.part.via.zones().len() != zones && self.settings.params.reorient_freq_hz.len() > 1 {
            self.settings.params.reorient_freq_hz.clear();
        }
        self.notice = Some(format!(
            "marked {} {}",
            counted(self.selection.len(), "via-point"),
            region.as_str()
        ));
    }

    /// Applies a state from the history.
    fn restore(&mut self, state: EditState) {
        self.settings.params = state.params;
        self.settings.tip = state.tip;
        if state.regions != self.edit_state().regions {
            self.set_part(self.part.with_regions(&state.regions));
        }
    }

    pub fn undo(&mut self) {
        if let Some(s) = self.history.undo().cloned() {
            self.restore(s);
            self.notice = Some("undone".into());
        }
    }

    pub fn redo(&mut self) {
        if let Some(s) = self.history.redo().cloned() {
            self.restore(s);
            self.notice = Some("redone".into());
        }
    }

    /// Ctrl+Z, Ctrl+Shift+Z (or Ctrl+Y) and Escape (unpick), unless a text field has the
    /// keyboard.
    pub(super) fn shortcuts(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let (undo, redo, escape) = ctx.input_mut(|i| {
            let shift_z = KeyboardShortcut::new(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
            let redo = i.consume_shortcut(&shift_z)
                || i.consume_shortcut(&KeyboardShortcut::new(Modifiers::COMMAND, Key::Y));
            let undo = i.consume_shortcut(&KeyboardShortcut::new(Modifiers::COMMAND, Key::Z));
            (undo, redo, i.key_pressed(Key::Escape))
        });
        if redo {
            self.redo();
        } else if undo {
            self.undo();
        }
        if escape {
            self.selection.clear();
        }
    }

    /// Records the state as a step once no button is held (a slider drag is one step), and
    /// re-tips a part given by normals when the lead or tilt changed.
    pub(super) fn settle_edits(&mut self, ctx: &egui::Context) {
        if self.part.normals.is_some() && self.settings.tip != self.part.tip {
            match self.part.tipped(self.settings.tip) {
                Ok(part) => {
                    let part = self.robot_spun(part);
                    self.set_part(part)
                }
                Err(e) => {
                    self.error = Some(e.to_string());
                    self.settings.tip = self.part.tip;
                }
            }
        }
        let regions = self.part.via.points().iter().map(|p| p.region);
        if !ctx.input(|i| i.pointer.any_down())
            && !self
                .history
                .is_current(&self.settings.params, regions, self.settings.tip)
        {
            self.history.record(self.edit_state());
        }
    }

    /// With the robot's spin asked (`Spin::Robot`) and a robot loaded, `part`'s steady
    /// frame turned by the spin [`crate::robot::spin::choose`] finds for it at the current
    /// parameters, and a notice that says which; else `part` as it is (the steady frame).
    pub(super) fn robot_spun(&mut self, part: LoadedPoints) -> LoadedPoints {
        let Some(robot) = self.robot.clone() else {
            return part;
        };
        if part.tip.spin != crate::frames::normal::Spin::Robot {
            return part;
        }
        let spin = crate::robot::spin::choose(&part.via, &self.settings.params, &robot).and_then(
            |(best, steady)| {
                let via = crate::robot::spin::spun(&part.via, best.spin_deg)?;
                Ok((via, best.describe(&steady)))
            },
        );
        match spin {
            Ok((via, note)) => {
                self.notice = Some(note.trim_end().to_string());
                LoadedPoints { via, ..part }
            }
            Err(e) => {
                self.error = Some(part.describe(&e));
                part
            }
        }
    }

    /// Each via-point's place on screen in the 3-D view drawn at `rect`.
    fn via_screen(&self, rect: Rect) -> Vec<Option<Pos2>> {
        self.part
            .via
            .points()
            .iter()
            .map(|p| super::view3d::project(&self.camera, rect, p.pos_mm))
            .collect()
    }

    /// Where via-point `i` was on screen last frame (tests click there).
    pub fn via_on_screen(&self, i: usize) -> Option<Pos2> {
        let p = self.part.via.points().get(i)?;
        super::view3d::project(&self.camera, self.view_rect?, p.pos_mm)
    }

    /// Applies a pick from the 3-D view drawn at `rect`.
    pub(super) fn pick(&mut self, pick: Pick, rect: Rect) {
        let screen = self.via_screen(rect);
        self.selection.apply(pick, &screen);
    }

    /// The picked via-points, by index, in path order.
    pub fn picked(&self) -> Vec<usize> {
        self.selection.iter().collect()
    }

    /// Writes the part as it is now, whole or not at all; it is then the part's file.
    pub fn save_part(&mut self, path: &Path) {
        let text = self.part.to_csv();
        match crate::io::atomic_write::write(path, text.as_bytes(), true) {
            Ok(()) => {
                self.part.name = path.display().to_string();
                // The saved file's lines: a comment, the header, then one a via-point.
                self.part.lines = (3..3 + self.part.via.len()).collect();
                self.notice = Some(format!(
                    "saved {} ({}, {})",
                    self.part.name,
                    counted(self.part.via.len(), "via-point"),
                    counted(self.part.via.zones().len(), "re-orientation zone")
                ));
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }
}
