//! The real window's frame intervals: the app under eframe at 1280x800 on whatever display
//! there is (`xvfb-run cargo bench --bench window` on a machine without one), its frames
//! repainted back to back, idle, then with `Acc_pos` moved every frame, then playing the
//! plan (the arm posed anew every frame, at 20 ms of plan a frame). It prints (to
//! standard error, as the other benches) the median interval and the 10th and 90th
//! percentiles of each after a warm-up, the app's own time a frame, and, while moving, how
//! many frames the shown plan trails the slider. Unlike the `frame` bench, nothing is read
//! back: the window presents its frames as it would for a user. Without a display it says
//! so and exits. Not criterion: criterion cannot drive a window's event loop, which owns
//! the thread.

/// The binary's allocator (see src/main.rs).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::time::Instant;

use pathtune::app::{App, StartOptions};

/// Frames measured in each phase, after [`WARM_UP`] frames.
const FRAMES: usize = 120;
const WARM_UP: usize = 30;

/// While moving, `Acc_pos` steps by [`ACC_POS_STEP`] a frame from [`ACC_POS_FROM`], over a
/// cycle of [`CYCLE`] frames.
const ACC_POS_FROM: f64 = 0.4;
const ACC_POS_STEP: f64 = 0.001;
const CYCLE: u32 = 500;

/// `Acc_pos` at frame `frame` while moving.
fn acc_pos_of(frame: u32) -> f64 {
    ACC_POS_FROM + ACC_POS_STEP * (frame % CYCLE) as f64
}

/// The app, with the frame clock around it: first idle, then moving (one event loop a
/// process, so both phases run in one window).
struct Timed {
    app: App,
    moving: bool,
    /// The third phase: the playback moves every frame, so the arm is drawn anew.
    playing: bool,
    last: Option<Instant>,
    intervals: Vec<f64>,
    frame: u32,
    /// While moving: how many frames behind the slider each frame's shown plan was.
    lags: Vec<u32>,
    /// The app's own time in each frame (layout, and any plan made or taken in), ms.
    ui_ms: Vec<f64>,
}

impl eframe::App for Timed {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let now = Instant::now();
        if let Some(last) = self.last {
            self.intervals.push((now - last).as_secs_f64() * 1e3);
        }
        self.last = Some(now);
        self.frame += 1;
        if self.moving {
            self.app.settings.params.acc_pos = acc_pos_of(self.frame);
        }
        if self.playing {
            self.app.seek(0.02 * (self.frame % 1000) as f64);
        }
        let started = Instant::now();
        eframe::App::ui(&mut self.app, ui, frame);
        self.ui_ms.push(started.elapsed().as_secs_f64() * 1e3);
        if self.moving
            && let Some(p) = self.app.plan()
        {
            // The frame (in the slider's cycle) whose value the shown plan was made with.
            let made = ((p.params().acc_pos - ACC_POS_FROM) / ACC_POS_STEP).round() as u32;
            self.lags.push((self.frame % CYCLE + CYCLE - made) % CYCLE);
        }
        ui.ctx().request_repaint();
        if self.intervals.len() == WARM_UP + FRAMES {
            let what = match (self.moving, self.playing) {
                (true, _) => "Acc_pos moving every frame",
                (_, true) => "playing (the arm posed anew every frame)",
                _ => "idle",
            };
            report(&self.intervals[WARM_UP..], what);
            report_ui(&self.ui_ms[WARM_UP..], what);
            if self.moving {
                report_lag(&self.lags[WARM_UP..]);
            }
            self.intervals.clear();
            self.ui_ms.clear();
            if self.playing {
                ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
            }
            (self.playing, self.moving) = (self.moving, !self.moving && !self.playing);
        }
    }

    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        eframe::App::clear_color(&self.app, visuals)
    }
}

fn report(intervals: &[f64], what: &str) {
    let mut t = intervals.to_vec();
    t.sort_by(f64::total_cmp);
    let at = |q: usize| t[(t.len() - 1) * q / 100];
    eprintln!(
        "window 1280x800, {what}: median frame interval {:.1} ms (p10 {:.1}, p90 {:.1})",
        at(50),
        at(10),
        at(90)
    );
}

/// The app's share of the frame on the UI thread: layout, and in the moving phase the
/// plan made in the frame or taken from the worker (the rest is egui's tessellation, the
/// render and the present).
fn report_ui(ui_ms: &[f64], what: &str) {
    let mut t = ui_ms.to_vec();
    t.sort_by(f64::total_cmp);
    eprintln!(
        "window 1280x800, {what}: the app's own time a frame {:.2} ms median (p90 {:.2})",
        t[(t.len() - 1) / 2],
        t[(t.len() - 1) * 9 / 10]
    );
}

/// How far the shown plan trailed the slider: plans on the worker show a frame or more late.
fn report_lag(lags: &[u32]) {
    let mut l = lags.to_vec();
    l.sort_unstable();
    eprintln!(
        "window 1280x800, Acc_pos moving every frame: the shown plan {} frames behind the \
         slider (median; at most {}), {} of {} frames showing the plan of that frame or the one before",
        l[(l.len() - 1) / 2],
        l[l.len() - 1],
        l.iter().filter(|x| **x <= 1).count(),
        l.len()
    );
}

fn main() {
    // `cargo bench` passes `--bench`; a filter that names another bench skips this one.
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args
        .iter()
        .any(|a| !a.starts_with('-') && !"window".contains(a.as_str()))
    {
        return;
    }
    if ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .all(|v| std::env::var_os(v).is_none())
    {
        eprintln!("no display: the window bench needs one (xvfb-run cargo bench --bench window)");
        return;
    }
    // As the binary runs (src/process.rs), in the window it opens.
    pathtune::process::no_transparent_huge_pages();
    let options = pathtune::app::native_options("pathtune window bench");
    let start = StartOptions::ephemeral(pathtune::io::hood::hood().expect("hood"));
    let run = eframe::run_native(
        "pathtune window bench",
        options,
        Box::new(move |cc| {
            Ok(Box::new(Timed {
                app: App::new(cc, start),
                moving: false,
                playing: false,
                last: None,
                intervals: Vec::new(),
                frame: 0,
                lags: Vec::new(),
                ui_ms: Vec::new(),
            }))
        }),
    );
    if let Err(e) = run {
        eprintln!("the window could not run: {e}");
    }
}
