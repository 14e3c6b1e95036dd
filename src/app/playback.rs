//! Playback of the plan: the time shown (the arm's pose, the plots' cursor, the joint
//! table), play and pause at 0.25x to 4x real time, the timeline under the 3-D view, and
//! the keys: space plays or pauses, left and right step 0.1 s (with shift 1 s), up and down
//! change the speed, Home and End go to either end.

use egui::{Key, Modifiers};

use super::controls::Action;

pub use super::settings::PLAYBACK_RATES as RATES;
/// What the left and right keys step, s (with shift: ten times as much).
pub const STEP_S: f64 = 0.1;

/// Where the playback is and whether it runs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Playback {
    pub t_s: f64,
    pub playing: bool,
}

impl Playback {
    /// Runs on by `dt_s` of real time at `rate`, stopping at the end `end_s`.
    pub fn advance(&mut self, dt_s: f64, rate: f64, end_s: f64) {
        if self.playing {
            self.t_s = (self.t_s + dt_s.max(0.0) * rate).min(end_s);
            if self.t_s >= end_s {
                self.playing = false;
            }
        }
        self.t_s = self.t_s.clamp(0.0, end_s.max(0.0));
    }

    /// Play or pause; play at the end starts again from the beginning.
    pub fn toggle(&mut self, end_s: f64) {
        if !self.playing && self.t_s >= end_s {
            self.t_s = 0.0;
        }
        self.playing = !self.playing;
    }

    /// Goes to `t_s`, within the plan.
    pub fn seek(&mut self, t_s: f64, end_s: f64) {
        if t_s.is_finite() {
            self.t_s = t_s.clamp(0.0, end_s.max(0.0));
        }
    }

    /// The sample shown, of `n` samples `ts_s` apart.
    pub fn sample(&self, ts_s: f64, n: usize) -> usize {
        ((self.t_s / ts_s).round().max(0.0) as usize).min(n.saturating_sub(1))
    }
}

/// The next speed up (`up`) or down from `rate`, within [`RATES`].
pub fn next_rate(rate: f64, up: bool) -> f64 {
    let i = RATES.iter().position(|r| *r == rate).unwrap_or(2);
    match up {
        true => RATES[(i + 1).min(RATES.len() - 1)],
        false => RATES[i.saturating_sub(1)],
    }
}

/// The playback keys, taken from the input so no focused widget sees them (a button
/// focused by its click would take the space too), as actions (and the rate changed) for
/// a plan of `end_s` seconds; none while a text field has the keyboard.
pub fn keys(ctx: &egui::Context, now_s: f64, end_s: f64, rate: &mut f64) -> Vec<Action> {
    if ctx.text_edit_focused() {
        return Vec::new();
    }
    let mut actions = Vec::new();
    ctx.input_mut(|i| {
        if i.consume_key(Modifiers::NONE, Key::Space) {
            actions.push(Action::PlayPause);
        }
        for (key, sign) in [(Key::ArrowLeft, -1.0), (Key::ArrowRight, 1.0)] {
            if i.consume_key(Modifiers::SHIFT, key) {
                actions.push(Action::Seek(now_s + sign * 10.0 * STEP_S));
            } else if i.consume_key(Modifiers::NONE, key) {
                actions.push(Action::Seek(now_s + sign * STEP_S));
            }
        }
        if i.consume_key(Modifiers::NONE, Key::Home) {
            actions.push(Action::Seek(0.0));
        }
        if i.consume_key(Modifiers::NONE, Key::End) {
            actions.push(Action::Seek(end_s));
        }
        for (key, up) in [(Key::ArrowUp, true), (Key::ArrowDown, false)] {
            if i.consume_key(Modifiers::NONE, key) {
                *rate = next_rate(*rate, up);
            }
        }
    });
    actions
}

/// The timeline: play or pause, the time to scrub, the speed; what was asked for.
pub fn timeline_ui(
    ui: &mut egui::Ui,
    playback: &Playback,
    end_s: f64,
    rate: &mut f64,
    actions: &mut Vec<Action>,
) {
    ui.horizontal(|ui| {
        let label = if playback.playing { "Pause" } else { "Play" };
        if ui
            .button(label)
            .on_hover_text(
                "space: play or pause   left/right: 0.1 s (shift: 1 s)   up/down: speed   Home/End",
            )
            .clicked()
        {
            actions.push(Action::PlayPause);
        }
        let mut t = playback.t_s;
        let name = ui.label(format!("{:6.2} / {end_s:.2} s", playback.t_s));
        ui.spacing_mut().slider_width = (ui.available_width() - 80.0).max(60.0);
        let slider = egui::Slider::new(&mut t, 0.0..=end_s.max(1e-6))
            .show_value(false)
            .trailing_fill(true);
        if ui.add(slider).labelled_by(name.id).changed() {
            actions.push(Action::Seek(t));
        }
        egui::ComboBox::from_id_salt("playback rate")
            .width(58.0)
            .selected_text(rate_text(*rate))
            .show_ui(ui, |ui| {
                for r in RATES {
                    ui.selectable_value(rate, r, rate_text(r));
                }
            })
            .response
            .on_hover_text("Playback speed, times real time");
    });
}

fn rate_text(r: f64) -> String {
    format!("{r}x")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn playback_runs_at_its_rate_stops_at_the_end_and_restarts() {
        let mut p = Playback::default();
        p.toggle(10.0);
        p.advance(1.0, 0.25, 10.0);
        assert_eq!(p.t_s, 0.25);
        p.advance(3.0, 4.0, 10.0);
        assert_eq!((p.t_s, p.playing), (10.0, false));
        p.toggle(10.0);
        assert_eq!((p.t_s, p.playing), (0.0, true));
        p.seek(-3.0, 10.0);
        assert_eq!(p.t_s, 0.0);
        p.seek(f64::NAN, 10.0);
        assert_eq!(p.t_s, 0.0);
        p.seek(4.0009, 10.0);
        assert_eq!(p.sample(0.002, 6000), 2000);
        assert_eq!(p.sample(0.002, 100), 99);
        assert_eq!(next_rate(4.0, true), 4.0);
        assert_eq!(next_rate(1.0, false), 0.5);
        assert_eq!(next_rate(0.25, false), 0.25);
    }
}
