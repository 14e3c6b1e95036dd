//! One frame of the window while a slider moves: replan, UI layout, tessellation and the
//! wgpu render (with its read-back) at 1280x800 on the software adapter (lavapipe here).
//! Target: under 16 ms median. The parts are measured apart (replan + layout + tessellation,
//! render) beside the floor of an empty window; the window's panels are tessellated within
//! its step, by the plugin that hands them to `render::ui_meshes`. `LP_NUM_THREADS=1|2|4` and
//! `WGPU_BACKEND=gl` (llvmpipe through GL) run the same bench on the other configurations
//! docs/performance.md's breakdown compares.

/// The binary's allocator (see src/main.rs).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use criterion::{Criterion, criterion_group, criterion_main};
use pathtune::app::StartOptions;
use pathtune::planner::Params;

fn bench(c: &mut Criterion) {
    // As the binary runs (src/process.rs).
    pathtune::process::no_transparent_huge_pages();
    // The window's renderer options (the snapshots use the slower, predictable filtering).
    let Ok(rs) = pathtune::headless::render_state_with(egui_wgpu::RendererOptions::default())
    else {
        eprintln!("no graphics adapter: the frame benchmark needs Mesa's lavapipe or llvmpipe");
        return;
    };
    let info = rs.adapter.get_info();
    eprintln!(
        "adapter: {} ({:?}, {})",
        info.name, info.backend, info.driver_info
    );
    let start = StartOptions {
        params: Some(Params::default()),
        ..StartOptions::ephemeral(pathtune::io::hood::hood().expect("hood"))
    };
    let mut h = pathtune::headless::harness(start, 1280, 800, rs);
    h.run();
    let mut k = 0u32;
    c.bench_function(
        "frame 1280x800: replan + layout + render (slider moving)",
        |b| {
            b.iter(|| {
                k += 1;
                h.state_mut().settings.params.acc_pos = 0.4 + 0.001 * (k % 500) as f64;
                h.step();
                pathtune::headless::image(&mut h).expect("render")
            })
        },
    );
    c.bench_function(
        "frame 1280x800: replan + layout only (slider moving)",
        |b| {
            b.iter(|| {
                k += 1;
                h.state_mut().settings.params.acc_pos = 0.4 + 0.001 * (k % 500) as f64;
                h.step();
            })
        },
    );
    c.bench_function("frame 1280x800: layout + render (idle)", |b| {
        b.iter(|| {
            h.step();
            pathtune::headless::image(&mut h).expect("render")
        })
    });
}

/// The floor: an almost empty window through the same renderer and read-back.
fn floor(c: &mut Criterion) {
    // As the binary runs (src/process.rs).
    pathtune::process::no_transparent_huge_pages();
    let Ok(rs) = pathtune::headless::render_state_with(egui_wgpu::RendererOptions::default())
    else {
        return;
    };
    let mut h = egui_kittest::Harness::builder()
        .with_size(egui::Vec2::new(1280.0, 800.0))
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(rs))
        .build_ui(|ui| {
            ui.label("empty");
        });
    h.run();
    c.bench_function(
        "frame 1280x800: empty window, render + read-back (floor)",
        |b| {
            b.iter(|| {
                h.step();
                h.render().expect("render")
            })
        },
    );
}

/// A grid of `n` x `n` squares (2 n^2 triangles) over the hood's box, on a crowned surface.
fn big_mesh(n: usize) -> pathtune::io::mesh::TriMesh {
    let at = |i: usize, j: usize| {
        let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
        let (x, y) = (-800.0 + 1600.0 * u, -500.0 + 1000.0 * v);
        [
            x,
            y,
            40.0 * (1.0 - (2.0 * u - 1.0).powi(2)) * (1.0 - (2.0 * v - 1.0).powi(2)) - 3.0,
        ]
    };
    let mut triangles = Vec::with_capacity(2 * n * n);
    for i in 0..n {
        for j in 0..n {
            triangles.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            triangles.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    pathtune::io::mesh::TriMesh {
        name: "grid".into(),
        triangles,
    }
}

/// The robot and the part in the view: a playback frame (the arm posed anew, so the solids
/// are drawn again) with and without the arm, with the hood's panel (5 520 triangles) and
/// with a 200 000-triangle mesh; and an idle frame over that mesh (drawn once, laid in).
fn robot_view(c: &mut Criterion) {
    pathtune::process::no_transparent_huge_pages();
    let panel = pathtune::io::mesh::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/hood_panel.stl"
    )))
    .expect("the hood's panel");
    let cases = [
        ("no arm, no mesh", false, None),
        ("arm, no mesh", true, None),
        ("arm, hood panel (5 520 triangles)", true, Some(panel)),
        ("arm, 200 000-triangle mesh", true, Some(big_mesh(317))),
    ];
    for (name, arm, mesh) in cases {
        let big = mesh.as_ref().is_some_and(|m| m.triangles.len() > 100_000);
        let start = StartOptions {
            params: Some(Params::default()),
            surface: mesh,
            ..StartOptions::ephemeral(pathtune::io::hood::hood().expect("hood"))
        };
        // A harness takes a render state never used before.
        let Ok(rs) = pathtune::headless::render_state_with(egui_wgpu::RendererOptions::default())
        else {
            return;
        };
        let mut h = pathtune::headless::harness(start, 1280, 800, rs);
        h.state_mut().settings.show_robot = arm;
        h.run();
        let mut k = 0u32;
        c.bench_function(&format!("frame 1280x800 playing: {name}"), |b| {
            b.iter(|| {
                k += 1;
                h.state_mut().seek(0.02 * (k % 1000) as f64);
                h.step();
                pathtune::headless::image(&mut h).expect("render")
            })
        });
        if big {
            c.bench_function(&format!("frame 1280x800 idle: {name}"), |b| {
                b.iter(|| {
                    h.step();
                    pathtune::headless::image(&mut h).expect("render")
                })
            });
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = floor, bench, robot_view
}
criterion_main!(benches);
