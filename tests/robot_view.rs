//! The robot and the part in the 3-D view, headless: the arm posed by the plan's joint
//! angles at two instants of the hood, a part given by normals on its surface mesh (STL and
//! OBJ alike), the playback's keys and buttons, a bad mesh, and `render --at` and `--part`
//! from the command line. `UPDATE_SNAPSHOTS=1` rewrites the snapshots.
#![cfg(feature = "gui")]

mod common;

use egui_kittest::SnapshotOptions;
use egui_kittest::kittest::Queryable;
use pathtune::app::StartOptions;
use pathtune::headless;
use pathtune::io::mesh::TriMesh;

const W: u32 = 1280;
const H: u32 = 800;

fn start(part: pathtune::io::points_csv::LoadedPoints) -> StartOptions {
    StartOptions {
        params: Some(Default::default()),
        show_frames: Some(false),
        ..StartOptions::ephemeral(part)
    }
}

fn hood() -> StartOptions {
    start(pathtune::io::hood::hood().unwrap())
}

fn options() -> SnapshotOptions {
    SnapshotOptions::new()
        .threshold(1.5)
        .max_failed_pixels(400)
        .output_path("tests/snapshots")
}

type Harness = egui_kittest::Harness<'static, pathtune::app::App>;

fn harness(start: StartOptions) -> Harness {
    let rs = headless::render_state().expect("a software adapter (lavapipe or llvmpipe)");
    let mut h = headless::harness(start, W, H, rs);
    headless::settle(&mut h, std::time::Duration::from_secs(120)).unwrap();
    h
}

/// Pixels that differ between two renders of the same size.
fn changed(a: &image::RgbaImage, b: &image::RgbaImage) -> usize {
    a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count()
}

/// The sample at `t_s` of the harness's plan.
fn sample_at(h: &Harness, t_s: f64) -> usize {
    let plan = h.state().plan().unwrap();
    (t_s / plan.params().ts_s).round() as usize
}

#[test]
fn the_arm_follows_the_plan_at_two_instants_of_the_hood() {
    let mut images = Vec::new();
    for (name, t) in [("hood_arm_at_5s", 5.0), ("hood_arm_at_20s", 20.0)] {
        let mut h = harness(StartOptions {
            at_s: Some(t),
            ..hood()
        });
        let pose = h.state().arm_pose().expect("the arm is drawn").clone();
        assert_eq!(pose.sample, sample_at(&h, t));
        // The exported joint angles of that sample, exactly.
        assert_eq!(pose.q_rad, h.state().joints().unwrap().q[pose.sample]);
        let img = headless::image(&mut h).unwrap();
        egui_kittest::image_snapshot_options(&img, name, &options());
        // Without the arm the view changes where it stood.
        h.state_mut().settings.show_robot = false;
        h.run();
        assert!(h.state().arm_pose().is_none());
        let bare = headless::image(&mut h).unwrap();
        assert!(
            changed(&img, &bare) > 5_000,
            "{} pixels",
            changed(&img, &bare)
        );
        images.push(img);
    }
    let moved = changed(&images[0], &images[1]);
    assert!(
        moved > 5_000,
        "the arm moved {moved} pixels between 5 s and 20 s"
    );
}

/// A curved panel (a cylinder of radius 500 mm about x), 600 x 500 mm, as triangles, and a
/// wavy seam on it given by its normals.
fn curved_panel() -> (Vec<[[f64; 3]; 3]>, String) {
    let r = 500.0;
    let z = |y: f64| (r * r - y * y).sqrt() - r;
    let at = |i: usize, j: usize| {
        let (x, y) = (-300.0 + 20.0 * i as f64, -250.0 + 20.0 * j as f64);
        [x, y, z(y)]
    };
    let mut tris = Vec::new();
    for i in 0..30 {
        for j in 0..25 {
            tris.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            tris.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    let mut csv = String::from("x,y,z,nx,ny,nz\n");
    for k in 0..=50 {
        let x = -250.0 + 10.0 * k as f64;
        let y = 120.0 * (x / 100.0).sin();
        let n = [0.0, y / r, (z(y) + r) / r];
        csv += &format!("{x},{y},{},{},{},{}\n", z(y), n[0], n[1], n[2]);
    }
    (tris, csv)
}

#[test]
fn a_part_given_by_normals_stands_on_its_surface_mesh_from_stl_and_obj_alike() {
    let dir = tempfile::tempdir().unwrap();
    let (tris, csv) = curved_panel();
    let seam = dir.path().join("seam.csv");
    std::fs::write(&seam, csv).unwrap();
    let stl = dir.path().join("panel.stl");
    std::fs::write(&stl, common::mesh::binary_stl("panel", &tris)).unwrap();
    let obj = dir.path().join("panel.obj");
    std::fs::write(&obj, common::mesh::obj(&tris)).unwrap();
    let mut part = pathtune::io::points_csv::load(&seam, Default::default()).unwrap();
    // The status bar names the part: not its temporary folder, in a snapshot.
    part.name = "seam.csv".into();
    let meshes: Vec<TriMesh> = [&stl, &obj]
        .iter()
        .map(|p| pathtune::io::mesh::load(p).unwrap())
        .collect();
    assert_eq!(meshes[0].triangles.len(), 1500);
    assert_eq!(meshes[0].triangles, meshes[1].triangles);
    let mut images = Vec::new();
    for mesh in meshes {
        let mut h = harness(StartOptions {
            surface: Some(mesh),
            at_s: Some(1.5),
            ..start(part.clone())
        });
        assert_eq!(h.state().surface().unwrap().triangles.len(), 1500);
        assert!(h.state().arm_pose().is_some(), "the seam is in reach");
        images.push(headless::image(&mut h).unwrap());
        // Without the surface the view changes under the path.
        h.state_mut().settings.show_surface = false;
        h.run();
        let bare = headless::image(&mut h).unwrap();
        assert!(changed(&images[images.len() - 1], &bare) > 5_000);
    }
    assert_eq!(changed(&images[0], &images[1]), 0, "STL and OBJ draw alike");
    egui_kittest::image_snapshot_options(&images[0], "seam_on_part_surface", &options());
}

#[test]
fn playback_plays_pauses_steps_and_changes_speed_from_keys_and_buttons() {
    let mut h = harness(hood());
    assert_eq!(h.state().playback().t_s, 0.0);
    h.key_press(egui::Key::Space);
    h.run_steps(1);
    assert!(h.state().playback().playing);
    // Each of kittest's frames is `stable_dt` of real time.
    let dt = h.ctx.input(|i| i.stable_dt) as f64;
    let t0 = h.state().playback().t_s;
    h.run_steps(8);
    let t1 = h.state().playback().t_s;
    approx::assert_abs_diff_eq!(t1 - t0, 8.0 * dt, epsilon = 1e-6);
    // The arm follows: its sample is the playback's.
    assert_eq!(h.state().arm_pose().unwrap().sample, sample_at(&h, t1));
    for _ in 0..2 {
        h.key_press(egui::Key::ArrowUp);
        h.run_steps(1);
    }
    assert_eq!(h.state().settings.playback_rate, 4.0);
    let t2 = h.state().playback().t_s;
    h.run_steps(4);
    let t3 = h.state().playback().t_s;
    approx::assert_abs_diff_eq!(t3 - t2, 4.0 * 4.0 * dt, epsilon = 1e-6);
    h.key_press(egui::Key::Space);
    h.run_steps(1);
    assert!(!h.state().playback().playing);
    let paused = h.state().playback().t_s;
    h.key_press(egui::Key::ArrowRight);
    h.run_steps(1);
    approx::assert_abs_diff_eq!(h.state().playback().t_s, paused + 0.1, epsilon = 1e-9);
    h.key_press_modifiers(egui::Modifiers::SHIFT, egui::Key::ArrowLeft);
    h.run_steps(1);
    approx::assert_abs_diff_eq!(h.state().playback().t_s, paused - 0.9, epsilon = 1e-9);
    h.key_press(egui::Key::End);
    h.run_steps(1);
    let end = h.state().plan().unwrap().samples().last().unwrap().t_s;
    assert_eq!(h.state().playback().t_s, end);
    // Play at the end starts again from the beginning; the button does what space does.
    h.get_by_label("Play").click();
    h.run_steps(2);
    assert!(h.state().playback().playing);
    assert!(h.state().playback().t_s < 0.5);
    h.get_by_label("Pause").click();
    h.run_steps(2);
    assert!(!h.state().playback().playing);
    h.key_press(egui::Key::Home);
    h.run_steps(1);
    assert_eq!(h.state().arm_pose().unwrap().sample, 0);
    // The plots draw the playback's cursor (named in their legend).
    assert!(h.query_by_label("playback").is_some());
    // A new part starts at its beginning, paused.
    h.key_press(egui::Key::Space);
    h.run_steps(3);
    assert!(h.state().playback().playing && h.state().playback().t_s > 0.0);
    let zigzag = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/programs/gcode_waam_zigzag.csv");
    h.state_mut().load(&zigzag);
    assert_eq!(h.state().playback(), Default::default());
}

/// A file dropped on the window, as the windowing layer hands it over.
#[derive(Debug)]
struct Dropped(std::path::PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &std::path::Path {
        &self.0
    }

    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

#[test]
fn a_bad_mesh_names_its_file_and_place_and_keeps_the_last_surface() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(hood());
    let panel = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/hood_panel.stl");
    h.state_mut().load_surface(&panel);
    h.run();
    let count = h.state().surface().unwrap().triangles.len();
    assert!(h.state().error().is_none());
    let bad = dir.path().join("broken.obj");
    std::fs::write(&bad, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n").unwrap();
    h.state_mut().load_surface(&bad);
    h.run();
    let e = h.state().error().unwrap().to_string();
    assert!(e.contains("broken.obj: line 4: face index 9"), "{e}");
    assert_eq!(h.state().surface().unwrap().triangles.len(), count);
    // A mesh dropped on the window is taken as the part's surface, not as via-points.
    let obj = dir.path().join("square.obj");
    std::fs::write(
        &obj,
        "v 0 0 0\nv 100 0 0\nv 100 100 0\nv 0 100 0\nf 1 2 3 4\n",
    )
    .unwrap();
    h.input_mut()
        .dropped_files
        .push(std::sync::Arc::new(Dropped(obj.clone())));
    h.run();
    assert!(h.state().error().is_none(), "{:?}", h.state().error());
    assert_eq!(h.state().surface().unwrap().triangles.len(), 2);
    assert_eq!(h.state().part().via.len(), 70, "the hood stays loaded");
    // A mesh in metres is drawn, and said to be the wrong size.
    let metres = dir.path().join("metres.obj");
    std::fs::write(&metres, "v 0 0 0\nv 1.5 0 0\nv 1.5 0.9 0\nf 1 2 3\n").unwrap();
    h.state_mut().load_surface(&metres);
    h.run();
    assert_eq!(h.state().surface().unwrap().triangles.len(), 1);
    let note = h.state().notice().unwrap_or_default().to_string();
    assert!(
        note.contains("times the via-points' size: is it in mm"),
        "{note}"
    );
    h.state_mut().load_surface(&panel);
    let cut = dir.path().join("cut.stl");
    let bytes = std::fs::read(&panel).unwrap();
    std::fs::write(&cut, &bytes[..bytes.len() - 10]).unwrap();
    h.state_mut().load_surface(&cut);
    h.run();
    let e = h.state().error().unwrap().to_string();
    assert!(e.contains("cut.stl") && e.contains("bytes 80-83"), "{e}");
    assert_eq!(h.state().surface().unwrap().triangles.len(), count);
}

#[test]
fn render_at_an_instant_with_a_part_surface_and_its_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("at.png");
    let o = out.to_str().unwrap();
    let panel = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/hood_panel.stl");
    let r = common::pathtune(&["render", "--out", o, "--at", "12", "--part", panel]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let img = image::open(&out).unwrap();
    assert_eq!((img.width(), img.height()), (W, H));
    for (args, want) in [
        (
            vec!["--at", "99"],
            "--at 99: past the plan's end: valid 0..28.9",
        ),
        (
            vec!["--at", "-1"],
            "--at -1: the instant must be a time >= 0 s",
        ),
        (
            vec!["--part", "/nonexistent/p.stl"],
            "/nonexistent/p.stl: cannot read",
        ),
        (
            vec!["--part", "Cargo.toml"],
            "Cargo.toml: not a mesh this reads",
        ),
    ] {
        let out2 = dir.path().join("bad.png");
        let mut a = vec!["render", "--out", out2.to_str().unwrap()];
        a.extend(args);
        let r = common::pathtune(&a);
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(want), "{stderr}");
        assert!(!out2.exists());
    }
}

#[test]
fn an_axis_out_of_range_turns_its_link_red_and_its_breach_keeps_the_panels_in_place() {
    use pathtune::app::arm::Standing;
    let text = pathtune::io::robot_file::NJ130_TOML.replacen(
        "min_deg = -180.0\nmax_deg = 180.0",
        "min_deg = -10.0\nmax_deg = 10.0",
        1,
    );
    let robot = pathtune::io::robot_file::parse("narrow.toml", &text).unwrap();
    let mut h = harness(StartOptions {
        robot: Some(robot),
        at_s: Some(12.0),
        ..hood()
    });
    let j = h.state().joints().unwrap();
    assert!(!j.metrics.range_breaches.is_empty());
    let pose = h.state().arm_pose().unwrap();
    assert!(pose.q_rad[0].to_degrees() < -10.0, "{:?}", pose.q_rad);
    assert_eq!(pose.standing[0], Standing::Over);
    // Its link is drawn red, the others not.
    let red = pathtune::app::arm::OVER_COLOUR.to_array();
    let vertices = h.state().arm_vertices().unwrap();
    let reds = vertices.iter().filter(|v| v.color == red).count();
    assert!(
        reds > 100 && reds < vertices.len() / 2,
        "{reds} of {} red",
        vertices.len()
    );
    // The breach's rows fit the metrics panel: the view ends where that panel begins (a
    // row too wide for it once pushed the view and the plots under it).
    let view = h.state().view_rect().unwrap();
    assert!(
        view.right() <= (W - 330) as f32 + 1.0,
        "the view reaches {}",
        view.right()
    );
    let img = headless::image(&mut h).unwrap();
    img.save(std::env::temp_dir().join("pathtune_out_of_range.png"))
        .unwrap();
}

/// The arm stands on the path of real programs too: at the middle of each committed one
/// (`tests/programs`: a laser-scanned weld seam, a WAAM zig-zag), its tool tip, in the
/// part's frame, is the plan's position.
#[test]
fn on_real_programs_the_arm_s_tool_tip_is_on_the_path() {
    use pathtune::app::arm::{part_from_base, tool_in_base};
    let robot = pathtune::io::robot_file::nj130().unwrap();
    for name in ["laser_scan_weld_seam.csv", "gcode_waam_zigzag.csv"] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/programs")
            .join(name);
        let mut part = pathtune::io::points_csv::load(&path, Default::default()).unwrap();
        // The status bar names the part: not the checkout's folder, in a snapshot.
        part.name = name.into();
        let mut h = harness(start(part));
        let end = h.state().plan().unwrap().samples().last().unwrap().t_s;
        for t in [0.25 * end, 0.5 * end, 0.75 * end] {
            h.state_mut().seek(t);
            h.run();
            let pose = h.state().arm_pose().expect("the arm is drawn").clone();
            assert_eq!(pose.sample, sample_at(&h, t), "{name}");
            let tip = part_from_base(&robot) * tool_in_base(&robot, pose.q_rad);
            let want =
                nalgebra::Vector3::from(h.state().plan().unwrap().samples()[pose.sample].pos_mm);
            let off = (tip.translation.vector - want).norm();
            assert!(
                off < 0.01,
                "{name} at {t} s: the tool tip is {off} mm off the path"
            );
            // The arm is the NJ130's own meshes: the flange's (link_7) corners, posed by
            // the chain at this sample, are among the vertices drawn.
            let chain = robot.chain.as_ref().unwrap();
            let meshes = pathtune::io::robot_file::link_meshes(&robot).unwrap();
            let (link, flange) = meshes.chained.last().unwrap();
            let at = part_from_base(&robot) * chain.poses(pose.q_rad)[*link];
            let c = flange.triangles[0][0];
            let corner = at * nalgebra::Point3::new(c[0] as f64, c[1] as f64, c[2] as f64);
            let drawn = h.state().arm_vertices().unwrap();
            assert!(
                drawn.iter().any(|v| {
                    (nalgebra::Point3::new(v.pos[0], v.pos[1], v.pos[2]).cast::<f64>() - corner)
                        .norm()
                        < 0.05
                }),
                "{name} at {t} s: the flange's mesh is not drawn where the chain puts it"
            );
        }
        if name == "gcode_waam_zigzag.csv" {
            // The zig-zag is framed alone (the arm would make it a dot): zoomed out to show
            // the arm over it.
            h.state_mut().seek(0.5 * end);
            let view = h.state().view_rect().unwrap();
            h.hover_at(view.center());
            h.event(egui::Event::MouseWheel {
                unit: egui::MouseWheelUnit::Point,
                delta: egui::vec2(0.0, -1500.0),
                phase: egui::TouchPhase::Move,
                source: egui::MouseWheelSource::Wheel,
                modifiers: Default::default(),
            });
            headless::settle(&mut h, std::time::Duration::from_secs(120)).unwrap();
            let img = headless::image(&mut h).unwrap();
            egui_kittest::image_snapshot_options(&img, "zigzag_arm_meshes", &options());
        }
    }
}

/// A robot file's link meshes (in the base frame at the zero pose) are drawn for their links.
#[test]
fn a_robot_file_s_link_mesh_is_drawn_in_the_window() {
    let dir = tempfile::tempdir().unwrap();
    // A plinth under the robot, 1200 mm square and 300 mm high, as the base's mesh.
    let (a, top) = (600.0, 300.0);
    let c = |x: f64, y: f64, z: f64| [x, y, z];
    let quad = |p: [[f64; 3]; 4]| [[p[0], p[1], p[2]], [p[0], p[2], p[3]]];
    let mut tris = Vec::new();
    for q in [
        [c(-a, -a, top), c(a, -a, top), c(a, a, top), c(-a, a, top)],
        [c(-a, -a, 0.0), c(a, -a, 0.0), c(a, -a, top), c(-a, -a, top)],
        [c(a, -a, 0.0), c(a, a, 0.0), c(a, a, top), c(a, -a, top)],
        [c(a, a, 0.0), c(-a, a, 0.0), c(-a, a, top), c(a, a, top)],
        [c(-a, a, 0.0), c(-a, -a, 0.0), c(-a, -a, top), c(-a, a, top)],
    ] {
        tris.extend(quad(q));
    }
    std::fs::write(
        dir.path().join("plinth.stl"),
        common::mesh::binary_stl("plinth", &tris),
    )
    .unwrap();
    let file = dir.path().join("nj130_plinth.toml");
    let text = format!(
        "{}\n[meshes]\nbase = \"plinth.stl\"\n",
        pathtune::io::robot_file::NJ130_TOML
    );
    std::fs::write(&file, text).unwrap();
    let mut h = harness(hood());
    let before = headless::image(&mut h).unwrap();
    h.state_mut().load_robot(&file);
    headless::settle(&mut h, std::time::Duration::from_secs(120)).unwrap();
    assert!(h.state().error().is_none(), "{:?}", h.state().error());
    // The plinth's top corner, in the part's frame, is among the arm's corners.
    let robot = pathtune::io::robot_file::load(&file).unwrap();
    let corner = pathtune::app::arm::part_from_base(&robot) * nalgebra::Point3::new(a, a, top);
    let near = |v: &pathtune::render::SolidVertex| {
        (nalgebra::Point3::new(v.pos[0], v.pos[1], v.pos[2]).cast::<f64>() - corner).norm() < 0.01
    };
    assert!(
        h.state().arm_vertices().unwrap().iter().any(near),
        "no plinth corner drawn"
    );
    // And the view shows it: pixels change inside the view, not only in the status bar.
    let after = headless::image(&mut h).unwrap();
    let view = h.state().view_rect().unwrap();
    let inside = before
        .enumerate_pixels()
        .zip(after.pixels())
        .filter(|((x, y, p), q)| view.contains(egui::pos2(*x as f32, *y as f32)) && p != q)
        .count();
    assert!(inside > 2_000, "{inside} pixels of the view changed");
}

/// The Spin control's `robot`: on the zig-zag where the NJ130 stands, the window turns the
/// steady torch by the spin the search chooses, says so, and the joint path it shows uses
/// the joints less than the steady frame's.
#[test]
fn the_window_chooses_the_robot_s_spin_when_asked() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/programs/gcode_waam_zigzag.csv");
    let part = pathtune::io::points_csv::load(&path, Default::default()).unwrap();
    let params = pathtune::planner::Params {
        speed_mm_s: Some(150.0),
        ..Default::default()
    };
    let mut h = harness(StartOptions {
        params: Some(params.clone()),
        ..start(part.clone())
    });
    let use_of = |h: &Harness| {
        let m = &h.state().joints().unwrap().metrics;
        m.max_joint_speed_ratio.max(m.max_joint_accel_ratio)
    };
    let steady_use = use_of(&h);
    h.state_mut().settings.tip.spin = pathtune::frames::normal::Spin::Robot;
    h.run_steps(3);
    headless::settle(&mut h, std::time::Duration::from_secs(120)).unwrap();
    h.run_steps(3);
    assert!(h.state().error().is_none(), "{:?}", h.state().error());
    let notice = h.state().notice().unwrap_or_default().to_string();
    assert!(notice.starts_with("Spin chosen for the robot"), "{notice}");
    let robot = pathtune::io::robot_file::nj130().unwrap();
    let (best, _) = pathtune::robot::spin::choose(&part.via, &params, &robot).unwrap();
    let want = pathtune::robot::spin::spun(&part.via, best.spin_deg).unwrap();
    assert_eq!(h.state().part().via, want);
    assert!(
        use_of(&h) < steady_use,
        "{} against {steady_use}",
        use_of(&h)
    );
}
