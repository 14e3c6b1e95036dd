//! The side panel: the thesis's parameters as sliders, one frequency a re-orientation zone, the
//! advanced settings folded away, and the actions.

use egui::{Slider, SliderClamping};

use super::settings::{PathColour, Settings};
use crate::frames::normal::Spin;
use crate::io::points_csv::TIP_LIMIT_DEG;
use crate::planner::params::{
    ABSCISSA_SMOOTHING_RANGE_S, ACCURACY_RANGE, BLEND_FINE_RANGE_MM, FREQ_RANGE_HZ,
    OVERSAMPLING_RANGE, SPEED_RANGE_MM_S, TOLERANCE_RANGE_MM, TOOL_ACCEL_RANGE_M_S2, TS_RANGE_S,
    VELOCITY_RANGE,
};
use crate::planner::{Params, Region, ZoneInfo};

/// Actions from the panel, applied after layout.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    OpenFile,
    PinBaseline,
    ClearBaseline,
    ResetView,
    ResetParams,
    OpenExport,
    OpenRobot,
    AutoReorient,
    PlacePart,
    /// The Trade-offs tab's sweep, and its Cancel.
    RunSweep,
    CancelSweep,
    /// Take the parameters of the sweep's row (a trade-off point clicked).
    ApplyTradeoff(usize),
    OpenRecorded,
    CloseRecorded,
    /// Open part surface...: a mesh to draw under the path.
    OpenSurface,
    /// Playback: play or pause, and go to a time (s).
    PlayPause,
    Seek(f64),
    SavePart,
    Undo,
    Redo,
    /// Mark the picked via-points as this region.
    Mark(Region),
    Unpick,
}

/// What the panel shows besides the settings it edits.
pub struct PanelInfo<'a> {
    pub zones: &'a [ZoneInfo],
    /// The process speed of the plan shown, mm/s: where a Speed control starts.
    pub process_speed_mm_s: Option<f64>,
    pub has_baseline: bool,
    pub robot: Option<&'a str>,
    pub recorded: Option<&'a str>,
    pub part: PartInfo,
}

/// The part's editing state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PartInfo {
    /// Picked via-points, and the first and last line they are on.
    pub picked: usize,
    pub picked_lines: Option<(usize, usize)>,
    /// The part has surface normals: the lead and tilt sliders apply.
    pub normals: bool,
    pub can_undo: bool,
    pub can_redo: bool,
}

/// The controls; edits `settings` in place and returns the actions asked for.
pub fn controls_ui(
    ui: &mut egui::Ui,
    settings: &mut Settings,
    info: &PanelInfo<'_>,
) -> Vec<Action> {
    let PanelInfo {
        zones,
        process_speed_mm_s,
        has_baseline,
        robot,
        recorded,
        part,
    } = *info;
    let mut actions = Vec::new();
    file_buttons_ui(ui, &mut actions);
    ui.separator();
    ui.heading("Part");
    part_ui(ui, settings, &part, &mut actions);
    ui.separator();
    ui.heading("Planner");
    planner_ui(ui, &mut settings.params, zones, process_speed_mm_s);
    advanced_ui(ui, &mut settings.params, &mut actions);
    ui.separator();
    ui.heading("View");
    view_ui(ui, settings, has_baseline, &mut actions);
    colour_ui(ui, settings, robot.is_some(), recorded.is_some());
    ui.separator();
    ui.heading("Robot");
    robot_ui(ui, robot, &mut settings.shape_zones, &mut actions);
    ui.separator();
    ui.heading("Recorded log");
    recorded_ui(ui, recorded, &mut actions);
    actions
}

/// Open part, reset the view, export.
fn file_buttons_ui(ui: &mut egui::Ui, actions: &mut Vec<Action>) {
    ui.horizontal(|ui| {
        if ui
            .button("Open part...")
            .on_hover_text(
                "Open a via-point CSV or a robot program: PDL2, RAPID, KRL, Fanuc TP, G-code \
                 (or drop one on the window)",
            )
            .clicked()
        {
            actions.push(Action::OpenFile);
        }
        if ui.button("Reset view").clicked() {
            actions.push(Action::ResetView);
        }
        if ui
            .button("Export...")
            .on_hover_text("Write the moni log, its PDL2 program and the trajectory CSV")
            .clicked()
        {
            actions.push(Action::OpenExport);
        }
    });
}

/// The process speed the Speed control starts at when the plan shown has none, mm/s.
pub const DEFAULT_SPEED_MM_S: f64 = 100.0;

/// Acc_pos, Acc_or, the process speed (in mm/s, or the thesis's Velocity), the technological
/// and per-zone frequencies, raw. `shown_speed_mm_s`: the process speed of the plan shown.
fn planner_ui(
    ui: &mut egui::Ui,
    params: &mut Params,
    zones: &[ZoneInfo],
    shown_speed_mm_s: Option<f64>,
) {
    let Params {
        velocity,
        speed_mm_s,
        acc_pos,
        acc_or,
        freq_hz,
        reorient_freq_hz,
        raw,
        ..
    } = params;
    let slider = |ui: &mut egui::Ui, v: &mut f64, (lo, hi): (f64, f64), text: &str, tip: &str| {
        ui.add(Slider::new(v, lo..=hi).text(text))
            .on_hover_text(tip);
    };
    ui.add_enabled_ui(!*raw, |ui| {
        slider(
            ui,
            acc_pos,
            ACCURACY_RANGE,
            "Acc_pos",
            "Geometric accuracy: 1 keeps the path, lower smooths high-curvature corners",
        );
        slider(
            ui,
            acc_or,
            ACCURACY_RANGE,
            "Acc_or",
            "Orientation accuracy: 1 keeps the taught orientation, lower spreads the turns",
        );
        speed_ui(ui, speed_mm_s, shown_speed_mm_s);
        if speed_mm_s.is_none() {
            slider(
                ui,
                velocity,
                VELOCITY_RANGE,
                "Velocity",
                "The thesis's Velocity (3.28): the path resampled to n_samp / Velocity points. \
                 Its speed follows the closest pair of via-points; F tech moves it too",
            );
        }
    });
    ui.add(
        Slider::new(freq_hz, FREQ_RANGE_HZ.0..=FREQ_RANGE_HZ.1)
            .logarithmic(true)
            .suffix(" Hz")
            .text("F tech"),
    )
    .on_hover_text("FIR frequency on the technological path (T = 1/F, N = round(T/Ts))");
    if !*raw {
        for (z, zone) in zones.iter().enumerate() {
            let mut f = zone.freq_hz;
            let label = format!("F zone {}", z + 1);
            let changed = ui
                .add(
                    Slider::new(&mut f, FREQ_RANGE_HZ.0..=FREQ_RANGE_HZ.1)
                        .logarithmic(true)
                        .suffix(" Hz")
                        .text(label),
                )
                .on_hover_text(format!(
                    "FIR frequency in re-orientation zone {} (via-points {}-{})",
                    z + 1,
                    zone.first + 1,
                    zone.last + 1
                ))
                .changed();
            if changed {
                let current: Vec<f64> = zones.iter().map(|z| z.freq_hz).collect();
                *reorient_freq_hz = current;
                reorient_freq_hz[z] = f;
            }
        }
    }
    ui.checkbox(
        raw,
        "Raw (via-points straight into the solver and the cascade)",
    );
}

/// The process speed in mm/s, or the thesis's Velocity: a checkbox between the two, and the
/// speed's slider (logarithmic, typed values within its range).
fn speed_ui(ui: &mut egui::Ui, speed_mm_s: &mut Option<f64>, shown_mm_s: Option<f64>) {
    let mut asked = speed_mm_s.is_some();
    let toggled = ui
        .checkbox(&mut asked, "Process speed in mm/s")
        .on_hover_text(
            "Hold the tool at this speed on the technological path, whatever the via-points' \
             spacing (off: the thesis's unitless Velocity)",
        )
        .changed();
    if toggled {
        let (lo, hi) = SPEED_RANGE_MM_S;
        *speed_mm_s = asked.then(|| {
            shown_mm_s
                .filter(|v| v.is_finite() && *v > 0.0)
                .unwrap_or(DEFAULT_SPEED_MM_S)
                .clamp(lo, hi)
                .round()
                .max(lo)
        });
    }
    if let Some(v) = speed_mm_s {
        let (lo, hi) = SPEED_RANGE_MM_S;
        ui.add(
            Slider::new(v, lo..=hi)
                .logarithmic(true)
                .suffix(" mm/s")
                .text("Speed"),
        )
        .on_hover_text(
            "Process speed of the technological path; corners the tool's acceleration cannot \
             take at it are slowed for, and shown on the path",
        );
    }
}

/// Ts, curvature oversampling, tolerance, tool acceleration, gentler start and stop, fine corners,
/// abscissa low-pass, defaults.
fn advanced_ui(ui: &mut egui::Ui, params: &mut Params, actions: &mut Vec<Action>) {
    let Params {
        ts_s,
        curvature_oversampling,
        tolerance_mm,
        round_corners,
        abscissa_smoothing_s,
        max_tool_accel_m_s2,
        end_ramp_accel_m_s2,
        blend_fine_mm,
        ..
    } = params;
    ui.collapsing("Advanced", |ui| {
        ui.add(
            Slider::new(ts_s, TS_RANGE_S.0..=TS_RANGE_S.1)
                .logarithmic(true)
                .suffix(" s")
                .text("Ts"),
        )
        .on_hover_text("Controller sampling time");
        let (lo, hi) = OVERSAMPLING_RANGE;
        ui.add(Slider::new(curvature_oversampling, lo..=hi).text("curvature oversampling"))
            .on_hover_text(
                "Dense points per via-point span for the curvature estimate (A.10 multi)",
            );
        ui.add(
            Slider::new(tolerance_mm, TOLERANCE_RANGE_MM.0..=TOLERANCE_RANGE_MM.1)
                .logarithmic(true)
                .suffix(" mm")
                .text("tolerance"),
        )
        .on_hover_text("Via-points farther than this from the path are marked red");
        ui.checkbox(round_corners, "round corners within half the tolerance")
            .on_hover_text(
                "Widen the bends the process speed cannot take within the tool's acceleration, \
                 moving the path by at most half the tolerance, before slowing for the rest",
            );
        let (lo, hi) = TOOL_ACCEL_RANGE_M_S2;
        ui.add(
            Slider::new(max_tool_accel_m_s2, lo..=hi)
                .logarithmic(true)
                .suffix(" m/s²")
                .text("max tool acceleration"),
        )
        .on_hover_text(
            "Tool acceleration limit, tangential and centripetal together, everywhere: the \
             ramps, the zones' speed changes and the corners",
        );
        end_ramp_ui(ui, end_ramp_accel_m_s2, *max_tool_accel_m_s2);
        let (lo, hi) = BLEND_FINE_RANGE_MM;
        ui.add(Slider::new(blend_fine_mm, lo..=hi).suffix(" mm").text("round fine corners by"))
            .on_hover_text(
                "How far the path may pass from a fine corner (blend_mm 0): 0 goes through \
                 the point, slowing for it; more saves time at the corner",
            );
        let (lo, hi) = ABSCISSA_SMOOTHING_RANGE_S;
        ui.add(Slider::new(abscissa_smoothing_s, lo..=hi).suffix(" s").text("abscissa low-pass"))
            .on_hover_text("Optional zero-phase low-pass of the arc-length abscissa (the thesis's A.12 filtfilt); 0 = off");
        if ui.button("Defaults").clicked() {
            actions.push(Action::ResetParams);
        }
    });
}

/// The start and stop ramps' own acceleration: off (the tool's), or a slider up to the
/// tool's limit (they take the lower of the two).
fn end_ramp_ui(ui: &mut egui::Ui, end_ramp_accel_m_s2: &mut Option<f64>, tool_m_s2: f64) {
    let lo = TOOL_ACCEL_RANGE_M_S2.0;
    let mut own = end_ramp_accel_m_s2.is_some();
    if ui
        .checkbox(&mut own, "gentler start and stop")
        .on_hover_text(
            "The start and stop ramps alone at a lower acceleration than the zones' (near a \
             singular pose the ramp from rest alone can break an axis's limit)",
        )
        .changed()
    {
        *end_ramp_accel_m_s2 = own.then_some((0.5 * tool_m_s2).max(lo));
    }
    if let Some(a) = end_ramp_accel_m_s2 {
        // Kept as set when the tool's limit falls below it (the ramps take the lower).
        ui.add(
            Slider::new(a, lo..=tool_m_s2.max(lo))
                .clamping(SliderClamping::Edits)
                .logarithmic(true)
                .suffix(" m/s²")
                .text("start/stop acceleration"),
        )
        .on_hover_text("Tool acceleration of the start and stop ramps, at most the tool's");
    }
}

/// What the 3-D view draws, and the pinned baseline.
fn view_ui(
    ui: &mut egui::Ui,
    settings: &mut Settings,
    has_baseline: bool,
    actions: &mut Vec<Action>,
) {
    ui.checkbox(&mut settings.show_arrows, "Curvature arrows (Fig. 3.9)");
    ui.checkbox(&mut settings.show_frames, "Tool frames");
    ui.add_enabled(
        settings.show_frames,
        Slider::new(&mut settings.frame_every_s, 0.1..=5.0)
            .logarithmic(true)
            .suffix(" s")
            .text("frame every"),
    );
    ui.checkbox(&mut settings.show_baseline, "Pinned baseline path");
    ui.horizontal(|ui| {
        ui.checkbox(&mut settings.show_robot, "Robot arm")
            .on_hover_text("The arm posed by the plan's joint angles at the playback time");
        ui.checkbox(&mut settings.show_surface, "Part surface");
        if ui
            .button("Surface...")
            .on_hover_text(
                "Open part surface: a triangle mesh (STL or OBJ) in the via-points' frame, mm \
                 (or drop one on the window)",
            )
            .clicked()
        {
            actions.push(Action::OpenSurface);
        }
    });
    ui.horizontal(|ui| {
        if ui
            .button("Pin as baseline")
            .on_hover_text("Compare every figure against this plan")
            .clicked()
        {
            actions.push(Action::PinBaseline);
        }
        if ui
            .add_enabled(has_baseline, egui::Button::new("Unpin"))
            .clicked()
        {
            actions.push(Action::ClearBaseline);
        }
    });
}

/// The robot file and the two searches.
fn robot_ui(ui: &mut egui::Ui, robot: Option<&str>, shape: &mut bool, actions: &mut Vec<Action>) {
    ui.horizontal(|ui| {
        ui.label(robot.unwrap_or("none"));
        if ui
            .button("Robot...")
            .on_hover_text("Open a robot description (TOML)")
            .clicked()
        {
            actions.push(Action::OpenRobot);
        }
    });
    ui.horizontal(|ui| {
        let label = if *shape {
            "Fastest safe plan: on"
        } else {
            "Fastest safe plan"
        };
        if ui
            .add_enabled(robot.is_some(), egui::Button::selectable(*shape, label))
            .on_hover_text(
                "Every zone at the technological frequency, its speed held under each joint's \
                 speed and acceleration limit along it (the zone frequencies are not used); \
                 click again for the zone frequencies",
            )
            .clicked()
        {
            *shape = !*shape;
        }
    });
    if ui
        .add_enabled(robot.is_some(), egui::Button::new("Auto re-orientation"))
        .on_hover_text(
            "Each zone at the highest frequency that keeps every joint within its limits",
        )
        .clicked()
    {
        actions.push(Action::AutoReorient);
    }
    if ui
        .add_enabled(
            robot.is_some(),
            egui::Button::new("Place part automatically"),
        )
        .on_hover_text(
            "Find a [uframe] (a shift and a turn about the base's z) where the whole path is \
             reachable, away from the wrist singularity, with the most joint-speed margin",
        )
        .clicked()
    {
        actions.push(Action::PlacePart);
    }
}

/// The log recorded on the controller.
fn recorded_ui(ui: &mut egui::Ui, recorded: Option<&str>, actions: &mut Vec<Action>) {
    ui.horizontal(|ui| {
        if ui
            .button("Open recorded log...")
            .on_hover_text(
                "A moni log recorded on the controller while it replayed this plan: its \
                 speed, its deviation from the plan and the time lag",
            )
            .clicked()
        {
            actions.push(Action::OpenRecorded);
        }
        if ui
            .add_enabled(recorded.is_some(), egui::Button::new("Close log"))
            .clicked()
        {
            actions.push(Action::CloseRecorded);
        }
    });
    if let Some(name) = recorded {
        ui.label(egui::RichText::new(name).small());
    }
}

/// What colours the path: speed, joint-speed use (with a robot), deviation (with a log).
fn colour_ui(ui: &mut egui::Ui, settings: &mut Settings, has_robot: bool, has_log: bool) {
    ui.label("Colour the path by");
    ui.horizontal(|ui| {
        let colour = &mut settings.path_colour;
        ui.radio_value(colour, PathColour::Speed, "speed");
        ui.add_enabled_ui(has_robot, |ui| {
            ui.radio_value(colour, PathColour::JointUse, "joint-speed use")
        });
        ui.add_enabled_ui(has_log, |ui| {
            ui.radio_value(colour, PathColour::Deviation, "deviation")
                .on_hover_text("Distance from the recorded position at the same instant")
        });
    });
}

/// Save, undo and redo, the picked via-points re-marked, the lead and tilt of a part given
/// by normals.
fn part_ui(ui: &mut egui::Ui, settings: &mut Settings, part: &PartInfo, actions: &mut Vec<Action>) {
    ui.horizontal(|ui| {
        if ui
            .button("Save part...")
            .on_hover_text("Write the part, with its regions as marked here, as a via-point CSV")
            .clicked()
        {
            actions.push(Action::SavePart);
        }
        let undo = ui.add_enabled(part.can_undo, egui::Button::new("Undo"));
        if undo
            .on_hover_text("Ctrl+Z: the last edit or parameter change")
            .clicked()
        {
            actions.push(Action::Undo);
        }
        let redo = ui.add_enabled(part.can_redo, egui::Button::new("Redo"));
        if redo.on_hover_text("Ctrl+Shift+Z").clicked() {
            actions.push(Action::Redo);
        }
    });
    ui.label(match (part.picked, part.picked_lines) {
        (0, _) | (_, None) => "Pick via-points in the 3-D view".to_string(),
        (1, Some((a, _))) => format!("1 via-point picked (line {a})"),
        (n, Some((a, b))) => format!("{n} via-points picked (lines {a}-{b})"),
    });
    ui.add_enabled_ui(part.picked > 0, |ui| {
        ui.horizontal(|ui| {
            if ui.button("Mark tech").clicked() {
                actions.push(Action::Mark(Region::Tech));
            }
            if ui.button("Mark reorient").clicked() {
                actions.push(Action::Mark(Region::Reorient));
            }
            if ui.button("Unpick").clicked() {
                actions.push(Action::Unpick);
            }
        });
    });
    if part.normals {
        let tip = &mut settings.tip;
        let range = -TIP_LIMIT_DEG..=TIP_LIMIT_DEG;
        ui.add(
            Slider::new(&mut tip.lead_deg, range.clone())
                .suffix(" deg")
                .text("Lead"),
        )
        .on_hover_text("The tool tipped about its y axis: z towards the travel");
        ui.add(
            Slider::new(&mut tip.tilt_deg, range)
                .suffix(" deg")
                .text("Tilt"),
        )
        .on_hover_text("The tool tipped about its x axis");
        ui.horizontal(|ui| {
            ui.label("Spin");
            ui.radio_value(&mut tip.spin, Spin::Steady, "steady")
                .on_hover_text(
                    "x kept as still as the normals allow: a round torch or nozzle does not \
                 turn at corners or with a scan's noise",
                );
            ui.radio_value(&mut tip.spin, Spin::Tangent, "tangent")
                .on_hover_text("x along the path: a fan nozzle, a knife, a laser line");
            ui.radio_value(&mut tip.spin, Spin::Robot, "robot")
                .on_hover_text(
                    "steady, turned about z by the one angle that keeps the robot's joints \
                 furthest within their limits (chosen when picked, at the parameters then)",
                );
        });
    }
}
