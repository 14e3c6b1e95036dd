//! One frame of the window while a slider moves: replan, UI layout, tessellation and the
//! wgpu render (with its read-back) at 1280x800 on the software adapter (lavapipe here).
//! Target: under 16 ms median. The parts are measured apart (replan + layout + tessellation,
//! render) beside the floor of an empty window; the window's panels are tessellated within
//! its step, by the plugin that hands them to `render::ui_meshes`. `LP_NUM_THREADS=1|2|4` and
//! `WGPU_BACKEND=gl` (llvmpipe through GL) run the same bench on the other configurations
//! the README's breakdown compares.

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
        part: pathtune::io::hood::hood().expect("hood"),
        params: Some(Params::default()),
        ephemeral: true,
        plot_tab: None,
        show_arrows: None,
        show_frames: None,
        robot: None,
        recorded: None,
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

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = floor, bench
}
criterion_main!(benches);
