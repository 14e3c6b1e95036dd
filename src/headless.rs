//! The window rendered off-screen: the same `App`, laid out by egui_kittest's harness and
//! drawn by egui-wgpu on whatever adapter wgpu finds (lavapipe or llvmpipe here), 3-D view
//! included. Used by `pathtune render`, the snapshot tests and the frame benchmark.

use egui_kittest::Harness;

use crate::app::{App, StartOptions};

/// Why a headless render failed.
#[derive(Debug, thiserror::Error)]
pub enum HeadlessError {
    #[error(
        "no graphics adapter: {0}. Install Mesa's software drivers (Debian: mesa-vulkan-drivers \
         libvulkan1, or libegl1 libegl-mesa0 libgl1-mesa-dri with WGPU_BACKEND=gl)"
    )]
    NoAdapter(String),
    #[error("rendering failed: {0}")]
    Render(String),
    #[error(transparent)]
    Write(#[from] crate::io::atomic_write::WriteError),
}

/// An egui_wgpu render state on the preferred (software) adapter, or why there is none,
/// with egui-wgpu's predictable texture filtering (reproducible snapshots).
pub fn render_state() -> Result<egui_wgpu::RenderState, HeadlessError> {
    render_state_with(egui_wgpu::RendererOptions::PREDICTABLE)
}

/// The same with given renderer options (the window's are `RendererOptions::default()`).
pub fn render_state_with(
    options: egui_wgpu::RendererOptions,
) -> Result<egui_wgpu::RenderState, HeadlessError> {
    let setup = egui_kittest::wgpu::default_wgpu_setup();
    let instance = pollster::block_on(setup.new_instance());
    let config = egui_wgpu::WgpuConfiguration {
        wgpu_setup: setup,
        ..Default::default()
    };
    let rs = pollster::block_on(egui_wgpu::RenderState::create(
        &config, &instance, None, options,
    ))
    .map_err(|e| HeadlessError::NoAdapter(e.to_string()))?;
    // The panels' painter with the same options, before the app installs a default one.
    crate::render::ui_meshes::install_painter(&rs, &options);
    Ok(rs)
}

/// A harness running the app at `width` x `height` points on `render_state`.
pub fn harness(
    start: StartOptions,
    width: u32,
    height: u32,
    render_state: egui_wgpu::RenderState,
) -> Harness<'static, App> {
    Harness::builder()
        .with_size(egui::Vec2::new(width as f32, height as f32))
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            render_state,
        ))
        .build_eframe(move |cc| App::new(cc, start))
}

/// Runs the window until it is idle: background work (a slow plan, the automatic
/// re-orientation or placement search) has reported and the frame has settled. Fails after `limit`.
///
/// [`Harness::run`] alone is not enough: once a plan took longer than a frame, later plans
/// run on a worker thread and the window repaints (a spinner) until they report, so how many
/// frames it takes depends on the machine's load.
pub fn settle(h: &mut Harness<'_, App>, limit: std::time::Duration) -> Result<(), HeadlessError> {
    let deadline = std::time::Instant::now() + limit;
    h.run_steps(2);
    while h.state().busy() {
        if std::time::Instant::now() > deadline {
            return Err(HeadlessError::Render(format!(
                "the window was still busy after {limit:?}"
            )));
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
        h.step();
    }
    h.try_run()
        .map(|_| ())
        .map_err(|e| HeadlessError::Render(e.to_string()))
}

/// The window as an image: the harness's render (cleared to transparent) laid over the
/// panel colour, as the window clears its frame.
pub fn image(h: &mut Harness<'_, App>) -> Result<image::RgbaImage, HeadlessError> {
    let mut img = h.render().map_err(HeadlessError::Render)?;
    let bg = h.ctx.global_style().visuals.panel_fill;
    for p in img.pixels_mut() {
        // Premultiplied over opaque: out = src + (1 - a) * bg.
        let a = 255 - u16::from(p.0[3]);
        for (c, b) in p.0.iter_mut().take(3).zip([bg.r(), bg.g(), bg.b()]) {
            *c = (u16::from(*c) + (a * u16::from(b) + 127) / 255).min(255) as u8;
        }
        p.0[3] = 255;
    }
    Ok(img)
}

/// Renders the window once to PNG bytes.
pub fn render_png(start: StartOptions, width: u32, height: u32) -> Result<Vec<u8>, HeadlessError> {
    let rs = render_state()?;
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(move || {
        let mut h = harness(start, width, height, rs);
        settle(&mut h, std::time::Duration::from_secs(120))?;
        image(&mut h)
    }));
    let image = match result {
        Ok(r) => r?,
        Err(_) => return Err(HeadlessError::Render("the renderer panicked".into())),
    };
    let mut bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .map_err(|e| HeadlessError::Render(e.to_string()))?;
    Ok(bytes)
}
