//! What the window remembers between runs: the parameters and the view's choices.

use serde::{Deserialize, Serialize};

use crate::planner::Params;
use crate::render::OrbitCamera;

/// The playback speeds, times real time.
pub const PLAYBACK_RATES: [f64; 5] = [0.25, 0.5, 1.0, 2.0, 4.0];

/// The plot shown in the bottom panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum PlotTab {
    #[default]
    Speed,
    Error,
    Quaternions,
    QuaternionVelocity,
    Euler,
    Acceleration,
    JointSpeed,
    /// The recorded log's distance from the plan, against arc length.
    Deviation,
    /// A sweep around the current settings: cycle time against path error.
    TradeOffs,
}

impl PlotTab {
    pub const ALL: [PlotTab; 9] = [
        PlotTab::Speed,
        PlotTab::Error,
        PlotTab::Quaternions,
        PlotTab::QuaternionVelocity,
        PlotTab::Euler,
        PlotTab::Acceleration,
        PlotTab::JointSpeed,
        PlotTab::Deviation,
        PlotTab::TradeOffs,
    ];

    pub fn title(self) -> &'static str {
        match self {
            PlotTab::Speed => "Speed (Fig. 3.16)",
            PlotTab::Error => "Error (Fig. 3.17)",
            PlotTab::Quaternions => "Quaternions (Fig. 3.14)",
            PlotTab::QuaternionVelocity => "Quaternion velocity (Fig. 3.18)",
            PlotTab::Euler => "Euler ZYZ (Fig. 4.7-4.9)",
            PlotTab::Acceleration => "Acceleration",
            PlotTab::JointSpeed => "Joint speeds",
            PlotTab::Deviation => "Deviation (recorded)",
            PlotTab::TradeOffs => "Trade-offs",
        }
    }
}

/// What colours the path in the 3-D view.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum PathColour {
    /// The tool's speed.
    #[default]
    Speed,
    /// The largest |joint speed| / limit (needs a robot).
    JointUse,
    /// The distance from the recorded log's position at the same instant (needs a log).
    Deviation,
}

/// Persisted state of the window.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    pub params: Params,
    /// The fastest safe plan: the zones at the technological frequency, their speed held
    /// under the robot's joint limits along them (`robot::shaping`; needs a robot).
    pub shape_zones: bool,
    pub show_arrows: bool,
    pub show_frames: bool,
    pub show_baseline: bool,
    /// The arm in the 3-D view, posed by the plan's joint angles (needs a robot).
    pub show_robot: bool,
    /// The part's surface mesh under the path (needs one opened).
    pub show_surface: bool,
    /// Playback speed, times real time ([`PLAYBACK_RATES`]).
    pub playback_rate: f64,
    pub path_colour: PathColour,
    /// Seconds between two tool frames drawn along the path.
    pub frame_every_s: f64,
    pub plot_tab: PlotTab,
    pub camera: Option<OrbitCamera>,
    pub export: crate::export::ExportOptions,
    /// Lead and tilt of a tool set from surface normals.
    pub tip: crate::io::points_csv::ToolTip,
}

impl Settings {
    /// Settings from the text the window saved (RON, as eframe stores it), sanitised, with
    /// what was replaced; unreadable text gives the defaults and says so.
    pub fn from_saved(text: &str) -> (Self, Vec<String>) {
        match ron::from_str::<Settings>(text) {
            Ok(s) => s.sanitized(),
            Err(_) => (
                Settings::default(),
                vec!["the whole file (unreadable, or from another version)".into()],
            ),
        }
    }

    /// The settings with what cannot be used replaced by its default, and what was
    /// replaced, in words (a saved file from an older version, or edited by hand).
    pub fn sanitized(mut self) -> (Self, Vec<String>) {
        let mut notes = Vec::new();
        let d = Settings::default();
        if let Err(e) = self.params.validate() {
            notes.push(format!("planner parameters ({e})"));
            self.params = d.params;
        }
        if !(self.frame_every_s.is_finite() && self.frame_every_s > 0.0) {
            notes.push(format!("tool frame spacing {}", self.frame_every_s));
            self.frame_every_s = d.frame_every_s;
        }
        if let Some(c) = &self.camera {
            let [x, y, z] = c.target_mm;
            let finite = [x, y, z, c.yaw_rad, c.pitch_rad, c.distance_mm, c.fov_y_rad]
                .iter()
                .all(|v| v.is_finite());
            if !finite || c.distance_mm <= 0.0 || !(0.01..3.1).contains(&c.fov_y_rad) {
                notes.push("camera".into());
                self.camera = None;
            }
        }
        if !PLAYBACK_RATES.contains(&self.playback_rate) {
            notes.push(format!("playback rate {}", self.playback_rate));
            self.playback_rate = d.playback_rate;
        }
        if let Err(e) = self.export.validate() {
            notes.push(format!("export options ({e})"));
            self.export = d.export;
        }
        if let Err(e) = self.tip.check() {
            notes.push(format!("lead and tilt ({e})"));
            self.tip = d.tip;
        }
        (self, notes)
    }
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            params: Params::default(),
            shape_zones: false,
            show_arrows: true,
            show_frames: true,
            show_baseline: true,
            show_robot: true,
            show_surface: true,
            playback_rate: 1.0,
            path_colour: PathColour::Speed,
            frame_every_s: 1.0,
            plot_tab: PlotTab::Speed,
            camera: None,
            export: crate::export::ExportOptions::default(),
            tip: crate::io::points_csv::ToolTip::default(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_saved_values_fall_back_to_their_defaults_and_are_named() {
        let mut s = Settings::default();
        s.params.ts_s = 0.0;
        s.frame_every_s = f64::NAN;
        s.camera = Some(OrbitCamera {
            distance_mm: 0.0,
            ..OrbitCamera::default()
        });
        let (fixed, notes) = s.sanitized();
        assert_eq!(fixed.params, Params::default());
        assert_eq!(fixed.frame_every_s, 1.0);
        assert!(fixed.camera.is_none());
        assert_eq!(notes.len(), 3, "{notes:?}");
        assert!(notes[0].contains("ts_s"), "{notes:?}");
        let (same, none) = Settings::default().sanitized();
        assert!(none.is_empty());
        assert_eq!(same.params, Params::default());
    }
}
