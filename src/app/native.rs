//! The window as eframe runs it: the saved settings, the frame's clear colour, and the
//! native window's options.

use super::settings::Settings;
use super::{App, StartOptions};

/// The saved settings ([`Settings::from_saved`]), with what was replaced.
pub(super) fn saved_settings(storage: Option<&dyn eframe::Storage>) -> (Settings, Vec<String>) {
    match storage.and_then(|s| s.get_string(eframe::APP_KEY)) {
        Some(text) => Settings::from_saved(&text),
        None => (Settings::default(), Vec::new()),
    }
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
