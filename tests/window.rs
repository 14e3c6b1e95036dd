//! The window, headless: snapshots of the whole window on the hood (the seed's Test 1 and
//! Test 2, and a second re-orientation frequency) on the software renderer, and the sliders
//! driving the plan and the picture. `UPDATE_SNAPSHOTS=1` rewrites the snapshots.

use egui_kittest::SnapshotOptions;
use egui_kittest::kittest::Queryable;
use pathtune::app::StartOptions;
use pathtune::headless;
use pathtune::planner::Params;

const W: u32 = 1280;
const H: u32 = 800;

fn start(params: Params) -> StartOptions {
    StartOptions {
        part: pathtune::hood::hood().unwrap(),
        params: Some(params),
        ephemeral: true,
        plot_tab: None,
        robot: None,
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
    let before = h.state().plan().unwrap().metrics.clone();
    // Move the Velocity slider to its top, as a screen reader or the keyboard would.
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "Velocity")
        .set_value_accesskit(5.0);
    settle(&mut h);
    let after = h.state().plan().unwrap().metrics.clone();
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
    let samples = h.state().plan().unwrap().samples.len();
    h.state_mut().load(&bad);
    settle(&mut h);
    let err = h.state().error().unwrap().to_string();
    assert!(err.contains("bad.csv:3: column z"), "{err}");
    assert_eq!(h.state().plan().unwrap().samples.len(), samples);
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
    let slow =
        pathtune::robot::NJ130_TOML.replace("max_speed_deg_s = 230.0", "max_speed_deg_s = 60.0");
    let robot = pathtune::robot::Robot::parse("slow.toml", &slow).unwrap();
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
    h.get_by_label("Colour path by joint-speed use").click();
    settle(&mut h);
    headless::image(&mut h)
        .unwrap()
        .save(std::env::temp_dir().join("pathtune_joints.png"))
        .unwrap();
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
            acc_pos: r(0.1, 1.0, (-0.2, 1.2)),
            acc_or: r(0.1, 1.0, (0.0, 1.1)),
            freq_hz: r(20.0, 250.0, (0.5, 400.0)),
            reorient_freq_hz: vec![r(5.0, 250.0, (0.5, 300.0))],
            ts_s: r(0.001, 0.004, (0.0001, 0.03)),
            raw: case % 5 == 0,
            curvature_oversampling: r(2.0, 100.0, (0.0, 150.0)) as usize,
            tolerance_mm: r(0.01, 100.0, (0.0, 200.0)),
            abscissa_smoothing_s: r(0.0, 2.0, (0.0, 3.0)),
            max_tool_accel_m_s2: r(0.05, 50.0, (-1.0, 80.0)),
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
    let t = h.state().plan().unwrap().samples[k].t_s;
    assert!((8.0..20.0).contains(&t), "hovered t = {t} s");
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
    let far = pathtune::robot::NJ130_TOML.replace(
        "xyz_mm = [715.5, 438.6, 558.0]",
        "xyz_mm = [3400.0, 0.0, 300.0]",
    );
    let start = StartOptions {
        robot: Some(pathtune::robot::Robot::parse("far.toml", &far).unwrap()),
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
