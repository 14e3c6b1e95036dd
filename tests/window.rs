//! The window, headless: snapshots of the whole window on the hood (the thesis's Test 1 and
//! Test 2, and a second re-orientation frequency) on the software renderer, and the sliders
//! driving the plan and the picture. `UPDATE_SNAPSHOTS=1` rewrites the snapshots.
#![cfg(feature = "gui")]

mod common;

use egui_kittest::SnapshotOptions;
use egui_kittest::kittest::Queryable;
use pathtune::app::StartOptions;
use pathtune::headless;
use pathtune::planner::Params;

const W: u32 = 1280;
const H: u32 = 800;

fn start(params: Params) -> StartOptions {
    StartOptions {
        params: Some(params),
        ..StartOptions::ephemeral(pathtune::io::hood::hood().unwrap())
    }
}

/// One threshold for every snapshot: GL and Vulkan, and Mesa versions, differ by a few pixels
/// on custom lines.
fn options() -> SnapshotOptions {
    SnapshotOptions::new()
        .threshold(1.5)
        .max_failed_pixels(400)
        .output_path("tests/snapshots")
}

/// Runs the window until background plans and searches have reported (see
/// [`headless::settle`]).
fn settle(h: &mut egui_kittest::Harness<'_, pathtune::app::App>) {
    headless::settle(h, std::time::Duration::from_secs(120)).unwrap();
}

fn snapshot(name: &str, params: Params) {
    let rs = headless::render_state().expect("a software adapter (lavapipe or llvmpipe)");
    let mut h = headless::harness(start(params), W, H, rs);
    settle(&mut h);
    assert!(h.state().plan().is_some());
    let img = headless::image(&mut h).unwrap();
    egui_kittest::image_snapshot_options(&img, name, &options());
}

#[test]
fn snapshot_test_1() {
    snapshot("hood_test_1", Params::default());
}

#[test]
fn snapshot_test_2() {
    snapshot(
        "hood_test_2",
        Params {
            acc_pos: 0.4,
            acc_or: 0.6,
            ..Params::default()
        },
    );
}

#[test]
fn snapshot_second_reorientation_frequency() {
    snapshot(
        "hood_test_2_reorient_20hz",
        Params {
            acc_pos: 0.4,
            acc_or: 0.6,
            reorient_freq_hz: vec![20.0],
            ..Params::default()
        },
    );
}

#[test]
fn moving_a_slider_replans_and_changes_the_picture() {
    let rs = headless::render_state().unwrap();
    let mut h = headless::harness(start(Params::default()), W, H, rs);
    settle(&mut h);
    let before_img = headless::image(&mut h).unwrap();
    let before = h.state().plan().unwrap().metrics().clone();
    // Move the Velocity slider to its top, as a screen reader or the keyboard would.
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "Velocity")
        .set_value_accesskit(5.0);
    settle(&mut h);
    let after = h.state().plan().unwrap().metrics().clone();
    assert_eq!(h.state().settings.params.velocity, 5.0);
    assert!(
        after.total_time_s < before.total_time_s * 0.5,
        "{} -> {}",
        before.total_time_s,
        after.total_time_s
    );
    let after_img = headless::image(&mut h).unwrap();
    let changed = before_img
        .pixels()
        .zip(after_img.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert!(changed > 1000, "only {changed} pixels changed");
}

#[test]
fn a_bad_file_shows_its_error_and_keeps_the_last_good_plan() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.csv");
    std::fs::write(
        &bad,
        "x,y,z,qw,qx,qy,qz,region\n0,0,0,1,0,0,0,tech\n1,0,zz,1,0,0,0,tech\n",
    )
    .unwrap();
    let rs = headless::render_state().unwrap();
    let mut h = headless::harness(start(Params::default()), W, H, rs);
    settle(&mut h);
    let samples = h.state().plan().unwrap().samples().len();
    h.state_mut().load(&bad);
    settle(&mut h);
    let err = h.state().error().unwrap().to_string();
    assert!(err.contains("bad.csv:3: column z"), "{err}");
    assert_eq!(h.state().plan().unwrap().samples().len(), samples);
    assert_eq!(h.state().part().via.len(), 70);
    h.get_by_label_contains("bad.csv:3: column z");
}

#[test]
fn render_command_writes_a_png() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("w.png");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_pathtune"))
        .args([
            "render",
            "--out",
            out.to_str().unwrap(),
            "--width",
            "640",
            "--height",
            "400",
            "--acc-pos",
            "0.5",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = image::open(&out).unwrap();
    assert_eq!((img.width(), img.height()), (640, 400));
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_pathtune"))
        .args(["render", "--out", out.to_str().unwrap(), "--velocity", "0"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn export_dialog_writes_the_files_and_asks_before_replacing() {
    let dir = tempfile::tempdir().unwrap();
    let rs = headless::render_state().unwrap();
    let mut h = headless::harness(
        start(Params {
            velocity: 5.0,
            ..Params::default()
        }),
        W,
        H,
        rs,
    );
    settle(&mut h);
    h.get_by_label("Export...").click();
    settle(&mut h);
    {
        let d = h.state_mut().export_dialog();
        d.folder = dir.path().display().to_string();
        d.base = "hood".into();
    }
    settle(&mut h);
    h.get_by_label("Export").click();
    settle(&mut h);
    for ext in ["log", "pdl", "csv"] {
        assert!(
            dir.path().join(format!("hood.{ext}")).exists(),
            "hood.{ext}"
        );
    }
    h.get_by_label_contains("hood.log (");
    let pdl = dir.path().join("hood.pdl");
    std::fs::write(&pdl, "edited by hand").unwrap();
    h.get_by_label("Export").click();
    settle(&mut h);
    h.get_by_label_contains("Replace /");
    assert_eq!(
        std::fs::read_to_string(&pdl).unwrap(),
        "edited by hand",
        "nothing replaced before the confirmation"
    );
    h.get_by_label("Replace").click();
    settle(&mut h);
    assert!(
        std::fs::read_to_string(&pdl)
            .unwrap()
            .starts_with("PROGRAM Test_2")
    );
    let img = headless::image(&mut h).unwrap();
    img.save(std::env::temp_dir().join("pathtune_export_dialog.png"))
        .unwrap();
}

#[test]
fn joint_speeds_plot_and_auto_reorientation_button() {
    let rs = headless::render_state().unwrap();
    let slow = pathtune::io::robot_file::NJ130_TOML
        .replace("max_speed_deg_s = 230.0", "max_speed_deg_s = 60.0");
    let robot = pathtune::io::robot_file::parse("slow.toml", &slow).unwrap();
    let start = StartOptions {
        robot: Some(robot),
        plot_tab: Some(pathtune::app::settings::PlotTab::JointSpeed),
        ..start(Params {
            acc_pos: 0.4,
            acc_or: 0.6,
            ..Params::default()
        })
    };
    let mut h = headless::harness(start, W, H, rs);
    settle(&mut h);
    assert!(h.state().joints().unwrap().metrics.max_joint_speed_ratio > 1.0);
    h.get_by_label("axis 6");
    h.get_by_label("Auto re-orientation").click();
    // The search runs on a worker thread: the window keeps drawing meanwhile.
    settle(&mut h);
    let f = h.state().settings.params.reorient_freq_hz.clone();
    assert!(f.len() == 1 && f[0] < 100.0, "{f:?}");
    h.get_by_label_contains("Automatic re-orientation frequency");
    let by_speed = headless::image(&mut h).unwrap();
    h.get_by_label("joint-speed use").click();
    settle(&mut h);
    assert_eq!(
        h.state().settings.path_colour,
        pathtune::app::settings::PathColour::JointUse
    );
    let by_joints = headless::image(&mut h).unwrap();
    by_joints
        .save(std::env::temp_dir().join("pathtune_joints.png"))
        .unwrap();
    // The path's colours in the 3-D view changed.
    let changed = by_speed
        .enumerate_pixels()
        .zip(by_joints.pixels())
        .filter(|((x, y, a), b)| (300..950).contains(x) && *y < 600 && a != b)
        .count();
    assert!(
        changed > 500,
        "only {changed} pixels of the 3-D view changed"
    );
}

#[test]
fn the_start_and_stop_ramps_take_their_own_acceleration_from_the_advanced_section() {
    let rs = headless::render_state().unwrap();
    let mut h = headless::harness(start(Params::default()), W, H, rs);
    settle(&mut h);
    let ramp_before = h.state().plan().unwrap().end_ramp_s();
    h.get_by_label("Advanced").click();
    h.run();
    h.get_by_label("gentler start and stop").click();
    settle(&mut h);
    // Half the tool's 2 m/s^2: the ramps from and to rest take twice as long.
    assert_eq!(h.state().settings.params.end_ramp_accel_m_s2, Some(1.0));
    let ramp = h.state().plan().unwrap().end_ramp_s();
    assert!(
        (ramp / ramp_before - 2.0).abs() < 1e-9,
        "{ramp_before} -> {ramp}"
    );
    headless::image(&mut h)
        .unwrap()
        .save(std::env::temp_dir().join("pathtune_end_ramps.png"))
        .unwrap();
    h.get_by_label("gentler start and stop").click();
    settle(&mut h);
    assert_eq!(h.state().settings.params.end_ramp_accel_m_s2, None);
}

#[test]
fn no_slider_combination_makes_the_window_panic() {
    use rand::rngs::StdRng;
    use rand::{RngExt, SeedableRng};
    let rs = headless::render_state().unwrap();
    let mut h = headless::harness(start(Params::default()), W, H, rs);
    settle(&mut h);
    let mut rng = StdRng::seed_from_u64(7);
    let mut valid_cases = 0;
    for case in 0..24 {
        // Even cases inside every range, odd ones anywhere, as typed into the number fields.
        let inside = case % 2 == 0;
        let mut r = |lo: f64, hi: f64, wide: (f64, f64)| {
            if inside {
                rng.random_range(lo..hi)
            } else {
                rng.random_range(wide.0..wide.1)
            }
        };
        let p = Params {
            velocity: r(1.0, 5.0, (-1.0, 7.0)),
            speed_mm_s: (case % 4 == 1).then(|| r(0.1, 5000.0, (-10.0, 9000.0))),
            acc_pos: r(0.1, 1.0, (-0.2, 1.2)),
            acc_or: r(0.1, 1.0, (0.0, 1.1)),
            freq_hz: r(20.0, 250.0, (0.5, 400.0)),
            reorient_freq_hz: vec![r(5.0, 250.0, (0.5, 300.0))],
            ts_s: r(0.001, 0.004, (0.0001, 0.03)),
            raw: case % 5 == 0,
            curvature_oversampling: r(2.0, 100.0, (0.0, 150.0)) as usize,
            tolerance_mm: r(0.01, 100.0, (0.0, 200.0)),
            round_corners: case % 3 != 1,
            abscissa_smoothing_s: r(0.0, 2.0, (0.0, 3.0)),
            max_tool_accel_m_s2: r(0.05, 50.0, (-1.0, 80.0)),
            end_ramp_accel_m_s2: (case % 3 == 0).then(|| r(0.05, 50.0, (-1.0, 80.0))),
            blend_fine_mm: r(0.0, 100.0, (-5.0, 150.0)),
        };
        h.state_mut().settings.params = p.clone();
        // A slow plan runs on the worker (the window shows a spinner meanwhile): wait for it.
        settle(&mut h);
        // The sliders clamp what they can; what is left invalid must show its error.
        let now = h.state().settings.params.clone();
        let valid = now.validate().is_ok();
        valid_cases += usize::from(valid);
        assert!(
            h.state().plan().is_some(),
            "case {case}: the last good plan stays"
        );
        let e = h.state().error().unwrap_or_default().to_string();
        if valid {
            assert!(
                e.is_empty() || e.contains("samples"),
                "case {case}: {now:?} gave {e:?}"
            );
        } else {
            assert!(e.contains("parameter"), "case {case}: {now:?} gave {e:?}");
        }
    }
    assert!(valid_cases >= 8, "only {valid_cases} valid cases");
}

#[test]
fn hovering_a_plot_marks_the_instant_on_the_path() {
    let rs = headless::render_state().unwrap();
    let mut h = headless::harness(start(Params::default()), W, H, rs);
    settle(&mut h);
    let before = headless::image(&mut h).unwrap();
    // The middle of the speed plot (bottom panel, between the side panels): about t = 14 s.
    h.hover_at(egui::Pos2::new(645.0, 680.0));
    settle(&mut h);
    let k = h.state().hovered_sample().expect("a hovered sample");
    let t = h.state().plan().unwrap().samples()[k].t_s;
    assert!((8.0..20.0).contains(&t), "hovered t = {t} s");
    // The arm stands at the hovered instant, not the playback's.
    assert_eq!(h.state().arm_pose().unwrap().sample, k);
    let after = headless::image(&mut h).unwrap();
    after
        .save(std::env::temp_dir().join("pathtune_hover.png"))
        .unwrap();
    // The marker is drawn over the 3-D view (the top half of the central area).
    let view_changed = before
        .enumerate_pixels()
        .zip(after.pixels())
        .filter(|((x, y, a), b)| (300..950).contains(x) && *y < 500 && a != b)
        .count();
    assert!(
        view_changed > 50,
        "only {view_changed} pixels of the 3-D view changed"
    );
}

#[test]
fn place_part_button_finds_a_placement_and_applies_it() {
    let rs = headless::render_state().unwrap();
    // The hood 3.4 m in front of the robot: out of reach.
    let far = pathtune::io::robot_file::NJ130_TOML.replace(
        "xyz_mm = [715.5, 438.6, 558.0]",
        "xyz_mm = [3400.0, 0.0, 300.0]",
    );
    let start = StartOptions {
        robot: Some(pathtune::io::robot_file::parse("far.toml", &far).unwrap()),
        ..start(Params::default())
    };
    let mut h = headless::harness(start, W, H, rs);
    settle(&mut h);
    assert!(h.state().joints().unwrap().metrics.unreachable_samples > 0);
    h.get_by_label("Place part automatically").click();
    settle(&mut h);
    let toml = h.state().placement_toml().expect("a placement").to_string();
    assert!(toml.contains("[uframe]"), "{toml}");
    let m = &h.state().joints().unwrap().metrics;
    assert_eq!(m.unreachable_samples, 0, "the placement was applied");
    assert_eq!(m.wrist_singular_samples, 0);
    h.get_by_label_contains("Applied to the loaded robot");
    headless::image(&mut h)
        .unwrap()
        .save(std::env::temp_dir().join("pathtune_placement.png"))
        .unwrap();
}

#[test]
fn a_broken_saved_zoom_starts_the_window_at_zoom_1_with_a_note() {
    let rs = headless::render_state().unwrap();
    let start = start(Params::default());
    let mut h = egui_kittest::Harness::builder()
        .with_size(egui::Vec2::new(W as f32, H as f32))
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(rs))
        .build_eframe(move |cc| {
            cc.egui_ctx.options_mut(|o| o.zoom_factor = 0.0);
            pathtune::app::App::new(cc, start)
        });
    settle(&mut h);
    assert_eq!(h.ctx.zoom_factor(), 1.0);
    assert!(h.state().plan().is_some());
    h.get_by_label_contains("zoom factor 0");
}

#[test]
fn a_recorded_log_overlays_its_speed_and_colours_the_path_by_deviation() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("recorded.log");
    let plan = common::hood_plan(&Params::default());
    // 0.1 s late, 0.2 mm off, and lagging in the curves.
    std::fs::write(&log, common::recorded_log(&plan, 50, [0.2, 0.0, 0.0], 2e-4)).unwrap();
    let rs = headless::render_state().unwrap();
    let start = StartOptions {
        plot_tab: Some(pathtune::app::settings::PlotTab::Deviation),
        ..start(Params::default())
    };
    let mut h = headless::harness(start, W, H, rs);
    settle(&mut h);
    h.get_by_label_contains("No recorded log");
    let plain = headless::image(&mut h).unwrap();
    h.state_mut().load_recorded(&log);
    settle(&mut h);
    let c = h.state().comparison().expect("the log compares").clone();
    assert!((c.recorded_time_lag_s - 0.1).abs() < 1e-4, "{c:?}");
    assert!(c.recorded_max_deviation_mm > 0.3, "{c:?}");
    assert_eq!(
        h.state().settings.path_colour,
        pathtune::app::settings::PathColour::Deviation
    );
    h.get_by_label("RMS deviation [mm]");
    h.get_by_label_contains("the controller's own");
    let coloured = headless::image(&mut h).unwrap();
    coloured
        .save(std::env::temp_dir().join("pathtune_recorded_deviation.png"))
        .unwrap();
    // The path's colours changed in the 3-D view, and the plot drew a curve.
    let changed = |(x0, x1): (u32, u32), (y0, y1): (u32, u32)| {
        plain
            .enumerate_pixels()
            .zip(coloured.pixels())
            .filter(|((x, y, a), b)| (x0..x1).contains(x) && (y0..y1).contains(y) && a != b)
            .count()
    };
    assert!(changed((300, 950), (40, 500)) > 500, "3-D view");
    assert!(changed((300, 950), (560, 780)) > 500, "deviation plot");
    // The speed plot overlays the recorded speed.
    h.get_by_label("Speed (Fig. 3.16)").click();
    settle(&mut h);
    h.get_by_label("recorded");
    headless::image(&mut h)
        .unwrap()
        .save(std::env::temp_dir().join("pathtune_recorded_speed.png"))
        .unwrap();
    // A bad log keeps the one loaded.
    let bad = dir.path().join("bad.log");
    std::fs::write(&bad, b"nope").unwrap();
    h.state_mut().load_recorded(&bad);
    settle(&mut h);
    assert!(h.state().error().unwrap().contains("bad.log: truncated"));
    assert!(h.state().comparison().is_some());
}

/// A click at `pos` with `modifiers` held, one frame an event as a user's would be.
fn click_at(
    h: &egui_kittest::Harness<'_, pathtune::app::App>,
    pos: egui::Pos2,
    modifiers: egui::Modifiers,
) {
    let button = |pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers,
    };
    h.event(egui::Event::ModifiersChanged(modifiers));
    h.event(egui::Event::PointerMoved(pos));
    h.event(button(true));
    h.event(button(false));
    h.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
}

/// A ctrl-drag from `a` to `b`.
fn box_drag(h: &egui_kittest::Harness<'_, pathtune::app::App>, a: egui::Pos2, b: egui::Pos2) {
    let m = egui::Modifiers::COMMAND;
    let button = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: m,
    };
    h.event(egui::Event::ModifiersChanged(m));
    h.event(egui::Event::PointerMoved(a));
    h.event(button(a, true));
    for i in 1..=4 {
        h.event(egui::Event::PointerMoved(a + (b - a) * (i as f32 / 4.0)));
    }
    h.event(button(b, false));
    h.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
}

#[test]
fn picking_via_points_and_marking_a_new_zone_with_undo_redo_and_save() {
    let rs = headless::render_state().unwrap();
    let mut h = headless::harness(start(Params::default()), W, H, rs);
    settle(&mut h);
    let zone = h.state().part().via.zones()[0];
    assert_eq!(h.state().plan().unwrap().zones().len(), 1);
    // A click picks one via-point, shift-click adds more, a ctrl-drag box picks a run.
    let at =
        |h: &egui_kittest::Harness<'_, pathtune::app::App>, i| h.state().via_on_screen(i).unwrap();
    click_at(&h, at(&h, 5), egui::Modifiers::NONE);
    settle(&mut h);
    assert_eq!(h.state().picked(), [5]);
    click_at(&h, at(&h, 7), egui::Modifiers::SHIFT);
    settle(&mut h);
    assert_eq!(h.state().picked(), [5, 7]);
    let run = 50..=54;
    assert!(run.end() + 3 < zone.first || *run.start() > zone.last + 3);
    let corners: Vec<egui::Pos2> = run.clone().map(|i| at(&h, i)).collect();
    let bounds = egui::Rect::from_points(&corners).expand(3.0);
    box_drag(&h, bounds.left_top(), bounds.right_bottom());
    settle(&mut h);
    let picked = h.state().picked();
    assert!(run.clone().all(|i| picked.contains(&i)), "{picked:?}");
    assert!(
        picked.iter().all(|i| bounds.contains(at(&h, *i))),
        "{picked:?}"
    );
    h.get_by_label_contains("via-points picked (lines");
    egui_kittest::image_snapshot_options(
        &headless::image(&mut h).unwrap(),
        "hood_picked",
        &options(),
    );

    // Marked as re-orientation: a second zone, planned at once.
    h.get_by_label("Mark reorient").click();
    settle(&mut h);
    assert_eq!(h.state().part().via.zones().len(), 2);
    assert_eq!(h.state().plan().unwrap().zones().len(), 2);
    egui_kittest::image_snapshot_options(
        &headless::image(&mut h).unwrap(),
        "hood_remarked_zone",
        &options(),
    );

    // A parameter change is a step too; undo goes back over it, then over the mark.
    h.state_mut().settings.params.velocity = 2.0;
    settle(&mut h);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    settle(&mut h);
    assert_eq!(
        h.state().settings.params.velocity,
        Params::default().velocity
    );
    assert_eq!(h.state().plan().unwrap().zones().len(), 2);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    settle(&mut h);
    assert_eq!(h.state().plan().unwrap().zones().len(), 1);
    h.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    settle(&mut h);
    assert_eq!(h.state().plan().unwrap().zones().len(), 2);
    h.get_by_label("Redo").click();
    settle(&mut h);
    assert_eq!(h.state().settings.params.velocity, 2.0);

    // Saved whole, it reads back with its two zones.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("hood_two_zones.csv");
    h.state_mut().save_part(&path);
    settle(&mut h);
    let saved = pathtune::io::points_csv::load(&path, Default::default()).unwrap();
    assert_eq!(saved.via, h.state().part().via);
    assert_eq!(saved.via.zones().len(), 2);
    h.get_by_label_contains("saved ");
}

#[test]
fn a_part_given_by_normals_is_tipped_by_the_lead_slider_and_undone() {
    let dir = tempfile::tempdir().unwrap();
    let part = dir.path().join("floor_seam.csv");
    let mut csv = String::from("x,y,z,nx,ny,nz\n");
    for i in 0..40 {
        let x = 10.0 * i as f64;
        csv += &format!("{x},{},0,0,0,1\n", 30.0 * (x / 80.0).sin());
    }
    std::fs::write(&part, csv).unwrap();
    let rs = headless::render_state().unwrap();
    let mut h = headless::harness(start(Params::default()), W, H, rs);
    settle(&mut h);
    h.state_mut().load(&part);
    settle(&mut h);
    // The tool's z axis (third column of its rotation) of the first sample.
    let z_of = |h: &egui_kittest::Harness<'_, pathtune::app::App>| {
        let [w, x, y, z] = h.state().plan().unwrap().samples()[0].quat;
        [
            2.0 * (x * z + w * y),
            2.0 * (y * z - w * x),
            1.0 - 2.0 * (x * x + y * y),
        ]
    };
    assert!((z_of(&h)[2] + 1.0).abs() < 1e-6, "{:?}", z_of(&h));
    assert!(h.query_all_by_label("Lead").count() > 0);
    h.state_mut().settings.tip.lead_deg = 30.0;
    settle(&mut h);
    let z = z_of(&h);
    assert!((z[2] + 30f64.to_radians().cos()).abs() < 1e-3, "{z:?}");
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    settle(&mut h);
    assert_eq!(h.state().settings.tip.lead_deg, 0.0);
    approx::assert_abs_diff_eq!(z_of(&h)[2], -1.0, epsilon = 1e-6);
}

#[test]
fn the_fastest_safe_plan_button_shapes_the_zones_by_the_robot() {
    let rs = headless::render_state().unwrap();
    let start = StartOptions {
        robot: Some(pathtune::io::robot_file::nj130().unwrap()),
        ..start(Params::default())
    };
    let mut h = headless::harness(start, W, H, rs);
    settle(&mut h);
    let before = h.state().plan().unwrap().metrics().total_time_s;
    let over = |h: &egui_kittest::Harness<'_, pathtune::app::App>| {
        let j = h.state().joints().unwrap();
        j.violation.iter().filter(|v| **v).count()
    };
    // Test 1 on the NJ130: the zone at 100 Hz breaks the wrist's limits.
    assert!(over(&h) > 0);
    h.get_by_label("Fastest safe plan").click();
    settle(&mut h);
    assert!(h.state().settings.shape_zones);
    h.get_by_label("Fastest safe plan: on");
    let shaped = h.state().plan().unwrap().metrics().total_time_s;
    let ratio = h
        .state()
        .joints()
        .unwrap()
        .metrics
        .time_optimal_ratio
        .unwrap();
    assert_eq!(over(&h), 0);
    assert!(ratio < 1.01, "{ratio} times the bound");
    assert!(shaped > before, "{shaped} s against {before} s unsafe");
    let image = headless::image(&mut h).unwrap();
    image
        .save(std::env::temp_dir().join("pathtune_fastest_safe.png"))
        .unwrap();
    // And back to the zone frequencies.
    h.get_by_label("Fastest safe plan: on").click();
    settle(&mut h);
    assert!(!h.state().settings.shape_zones);
    assert!(over(&h) > 0);
}

#[test]
fn the_trade_offs_tab_sweeps_draws_the_front_and_applies_a_point() {
    let rs = headless::render_state().unwrap();
    let start = StartOptions {
        robot: Some(pathtune::io::robot_file::nj130().unwrap()),
        plot_tab: Some(pathtune::app::settings::PlotTab::TradeOffs),
        // The estimate shown from a set plan time, not the load of the moment.
        plan_seconds: Some(0.05),
        ..start(Params::default())
    };
    let mut h = headless::harness(start, W, H, rs);
    settle(&mut h);
    h.get_by_label("No sweep yet.");
    h.get_by_label("96 plans, a few seconds");
    h.get_by_label("Run sweep").click();
    settle(&mut h);
    let rows = h.state().tradeoffs.rows.clone().expect("the sweep's rows");
    // Acc_pos and Acc_or in four steps, the hood's one zone in six.
    assert_eq!(rows.len(), 96);
    let front: Vec<_> = rows.iter().filter(|r| r.pareto).collect();
    assert!(!front.is_empty() && front.len() < rows.len());
    h.get_by_label_contains("on the Pareto front");
    let img = headless::image(&mut h).unwrap();
    egui_kittest::image_snapshot_options(&img, "hood_tradeoffs", &options());
    // The fastest plan on the front, applied as its point's click applies it; one undo
    // step back, the baseline untouched.
    let fastest = front
        .iter()
        .min_by(|a, b| a.total_time_s.total_cmp(&b.total_time_s))
        .unwrap();
    h.state_mut().apply_tradeoff(fastest.index);
    h.run();
    settle(&mut h);
    assert_eq!(h.state().settings.params, fastest.params);
    let t = h.state().plan().unwrap().metrics().total_time_s;
    assert_eq!(t, fastest.total_time_s);
    h.get_by_label("Undo").click();
    settle(&mut h);
    assert_eq!(h.state().settings.params, Params::default());
}

/// The Trade-offs tab as an engineer sets it up on a real program (the wire-arc zig-zag):
/// the process speed and the tolerance switched on in its table with their ranges, Acc_pos
/// and Acc_or off, cycle time against the deviation from the program on the plot. The
/// sweep makes exactly the plans the table says, its front is over those two figures, a
/// faster range of speeds moves the front, and a front point applied is that plan, the
/// plan it replaced pinned as the baseline.
#[test]
fn a_sweep_of_speed_and_tolerance_on_a_real_program_fronts_the_chosen_figures() {
    use pathtune::app::tradeoffs::PlotAxes;
    use pathtune::sweep::{Figure, Knob};
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/programs/gcode_waam_zigzag.csv");
    let mut part = pathtune::io::points_csv::load(&path, Default::default()).unwrap();
    part.name = "gcode_waam_zigzag.csv".into();
    let start = StartOptions {
        params: Some(Params {
            speed_mm_s: Some(100.0),
            ..Params::default()
        }),
        robot: Some(pathtune::io::robot_file::nj130().unwrap()),
        plot_tab: Some(pathtune::app::settings::PlotTab::TradeOffs),
        plan_seconds: Some(0.01),
        ..StartOptions::ephemeral(part)
    };
    let rs = headless::render_state().unwrap();
    let mut h = headless::harness(start, W, H, rs);
    settle(&mut h);
    // The table, filled around the settings: Acc_pos and Acc_or on, the others off.
    h.get_by_label("16 plans, under a second");
    let check = egui::accesskit::Role::CheckBox;
    h.get_by_role_and_label(check, "Process speed [mm/s]")
        .click();
    h.get_by_role_and_label(check, "Tolerance [mm]").click();
    h.run();
    let set = |h: &mut egui_kittest::Harness<'_, pathtune::app::App>, speeds: (f64, f64, usize)| {
        for k in &mut h.state_mut().tradeoffs.knobs {
            match k.knob {
                Knob::AccPos | Knob::AccOr => k.on = false,
                Knob::Speed => (k.from, k.to, k.steps) = speeds,
                Knob::Tolerance => (k.from, k.to, k.steps) = (0.5, 5.0, 3),
                _ => {}
            }
        }
    };
    set(&mut h, (50.0, 200.0, 4));
    let on: Vec<Knob> = h
        .state()
        .tradeoffs
        .knobs
        .iter()
        .filter(|k| k.on)
        .map(|k| k.knob)
        .collect();
    assert_eq!(on, vec![Knob::Speed, Knob::Tolerance]);
    h.state_mut().tradeoffs.axes = PlotAxes {
        x: Figure::Time,
        y: Figure::Deviation,
        colour: Some(Figure::JointUse),
        front_over_colour: false,
    };
    h.run();
    h.get_by_label("12 plans, under a second");
    h.get_by_label("Run sweep").click();
    settle(&mut h);
    let rows = h.state().tradeoffs.rows.clone().expect("the sweep's rows");
    assert_eq!(rows.len(), 12);
    let two = |r: &pathtune::sweep::Row| [r.total_time_s, r.max_program_deviation_mm];
    let beats = |a: [f64; 2], b: [f64; 2]| {
        a.iter().zip(&b).all(|(x, y)| x <= y) && a.iter().zip(&b).any(|(x, y)| x < y)
    };
    for r in rows.iter() {
        let beaten = rows.iter().any(|o| beats(two(o), two(r)));
        assert_eq!(r.pareto, !beaten, "{:?}", two(r));
    }
    let front: Vec<[f64; 2]> = rows.iter().filter(|r| r.pareto).map(two).collect();
    assert!(front.len() >= 2, "{front:?}");
    let img = headless::image(&mut h).unwrap();
    egui_kittest::image_snapshot_options(&img, "zigzag_tradeoffs_speed_tolerance", &options());
    // Faster speeds: the front moves to shorter cycles.
    set(&mut h, (150.0, 400.0, 4));
    h.run();
    h.get_by_label("Run sweep").click();
    settle(&mut h);
    let faster = h.state().tradeoffs.rows.clone().unwrap();
    let quickest = |rows: &[pathtune::sweep::Row]| {
        rows.iter()
            .filter(|r| r.pareto)
            .map(|r| r.total_time_s)
            .fold(f64::INFINITY, f64::min)
    };
    assert!(
        quickest(&faster) < quickest(&rows),
        "{} {}",
        quickest(&faster),
        quickest(&rows)
    );
    // The most accurate front point applied: its parameters and figures, the old plan pinned.
    let pick = faster
        .iter()
        .filter(|r| r.pareto)
        .min_by(|a, b| {
            a.max_program_deviation_mm
                .total_cmp(&b.max_program_deviation_mm)
        })
        .unwrap();
    let before = h.state().plan().unwrap().metrics().total_time_s;
    h.state_mut().apply_tradeoff(pick.index);
    h.run();
    settle(&mut h);
    assert_eq!(h.state().settings.params, pick.params);
    let m = h.state().plan().unwrap().metrics();
    assert_eq!(m.total_time_s, pick.total_time_s);
    assert_eq!(m.max_program_deviation_mm, pick.max_program_deviation_mm);
    let baseline = h.state().baseline().expect("the replaced plan pinned");
    assert_eq!(baseline.metrics().total_time_s, before);
    // The joints of the pick against the baseline's.
    h.state_mut().settings.plot_tab = pathtune::app::settings::PlotTab::JointSpeed;
    h.run();
    h.get_by_label("pinned: most used axis");
    let img = headless::image(&mut h).unwrap();
    img.save(std::env::temp_dir().join("pathtune_pick_joints.png"))
        .unwrap();
}

/// A sweep of a 4-minute program (the cncjs calibration at 50 mm/s: 240.6 s, 120 307
/// samples a plan) over 50 tolerances: its rows drawn as they come with the time left,
/// and Cancel answering in the frame it is clicked with the rows done, the window then
/// idle and ready for another sweep.
#[test]
fn a_long_programs_sweep_shows_its_progress_and_cancels_at_once() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/programs/gcode_cncjs_calibration.csv");
    let mut part = pathtune::io::points_csv::load(&path, Default::default()).unwrap();
    part.name = "gcode_cncjs_calibration.csv".into();
    part.via = part.via.with_speeds(Vec::new()).unwrap();
    let rs = headless::render_state().unwrap();
    let start = StartOptions {
        params: Some(Params {
            speed_mm_s: Some(50.0),
            ..Params::default()
        }),
        robot: Some(pathtune::io::robot_file::nj130().unwrap()),
        plot_tab: Some(pathtune::app::settings::PlotTab::TradeOffs),
        ..StartOptions::ephemeral(part)
    };
    let mut h = headless::harness(start, W, H, rs);
    settle(&mut h);
    let t = h.state().plan().unwrap().metrics().total_time_s;
    assert!(t > 240.0, "{t}");
    for k in &mut h.state_mut().tradeoffs.knobs {
        let tolerance = k.knob == pathtune::sweep::Knob::Tolerance;
        (k.on, k.from, k.to, k.steps) = (tolerance, 0.5, 5.0, 20);
    }
    h.run();
    h.get_by_label_contains("20 plans, ");
    h.get_by_label("Run sweep").click();
    h.run();
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    while h.state().tradeoffs.progress().is_some_and(|p| p.done == 0) {
        assert!(std::time::Instant::now() < deadline);
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.step();
    }
    let p = h.state().tradeoffs.progress().expect("still running");
    assert_eq!(p.total, 20);
    assert!(p.left_s.is_some_and(|s| s > 0.0), "{p:?}");
    h.run();
    h.get_by_label_contains(" left");
    // The first rows are drawn before the sweep ends.
    let shown = h.state().tradeoffs.shown_rows().unwrap();
    assert!(!shown.is_empty() && shown.len() < 20, "{}", shown.len());
    let clicked = std::time::Instant::now();
    h.get_by_label("Cancel").click();
    h.run();
    let answered = clicked.elapsed();
    assert!(h.state().tradeoffs.progress().is_none());
    assert!(!h.state().busy());
    let kept = h.state().tradeoffs.rows.clone().unwrap();
    assert!(!kept.is_empty() && kept.len() < 20, "{}", kept.len());
    let notice = h.state().notice().unwrap_or_default().to_string();
    assert!(notice.contains("cancelled after"), "{notice}");
    h.get_by_label("Run sweep");
    eprintln!("cancel answered in {answered:?} with {} rows", kept.len());
}

/// A robot program opened in the window (as Open part... and a drop do) plans as read, its
/// tool becomes the robot's, and the status bar says whence; a broken one keeps the last
/// good part and shows the file, line and column.
#[test]
fn a_robot_program_opens_with_its_frames_and_a_broken_one_keeps_the_part() {
    let dir = tempfile::tempdir().unwrap();
    let rows = common::robot_programs::part(
        5,
        12,
        common::robot_programs::Can {
            splines: false,
            any_plane: true,
            no_blend: false,
            orientation: true,
            blends: true,
        },
    );
    let path = dir.path().join("seam.mod");
    std::fs::write(&path, common::robot_programs::rapid(&rows)).unwrap();
    let rs = headless::render_state().unwrap();
    let start = StartOptions {
        robot: Some(pathtune::io::robot_file::nj130().unwrap()),
        ..start(Params::default())
    };
    let mut h = headless::harness(start, W, H, rs);
    settle(&mut h);
    h.state_mut().load(&path);
    settle(&mut h);
    assert_eq!(h.state().error(), None);
    assert_eq!(h.state().part().via.len(), rows.len());
    assert!(h.state().plan().is_some());
    assert_eq!(h.state().robot().unwrap().tool.xyz_mm, [0.0, 0.0, 200.0]);
    let notice = h.state().notice().unwrap_or_default().to_string();
    assert!(
        notice.contains("the program's frames: $TOOL    from "),
        "{notice}"
    );
    let broken = dir.path().join("broken.mod");
    std::fs::write(
        &broken,
        "MODULE m\n  PROC main()\n    MoveL [[1,2,3]], v100, fine;\n",
    )
    .unwrap();
    h.state_mut().load(&broken);
    settle(&mut h);
    let e = h.state().error().unwrap_or_default().to_string();
    assert!(e.contains("broken.mod"), "{e}");
    assert_eq!(
        h.state().part().via.len(),
        rows.len(),
        "the last good part kept"
    );
}
