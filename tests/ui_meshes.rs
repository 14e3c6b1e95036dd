//! The panels' painter (`render::ui_meshes`) against egui-wgpu's own: the same frames, text
//! whose glyphs grow the font atlas between renders, rounded shapes, and images on
//! textures of every filter and wrap mode, must come out pixel for pixel the same, with the
//! snapshots' options and with the window's, at one and more pixels a point.
#![cfg(feature = "gui")]

use egui::{Color32, ColorImage, Rect, TextureHandle, TextureOptions, pos2, vec2};
use egui_kittest::Harness;
use pathtune::headless;
use pathtune::render::ui_meshes;

struct State {
    step: usize,
    textures: Vec<(TextureHandle, Rect)>,
    /// The painter to attach in the first frame, as the app does before its first.
    attach: Option<egui_wgpu::RenderState>,
}

/// A checker and a gradient, each on a filter and wrap mode, with the uv range that shows
/// the wrapping.
fn textures(ctx: &egui::Context) -> Vec<(TextureHandle, Rect)> {
    let image = |n: usize, f: &dyn Fn(usize, usize) -> Color32| {
        ColorImage::new([n, n], (0..n * n).map(|k| f(k % n, k / n)).collect())
    };
    let checker = image(8, &|x, y| {
        if (x + y) % 2 == 0 {
            Color32::from_rgb(230, 60, 20)
        } else {
            Color32::from_rgba_premultiplied(0, 40, 90, 160)
        }
    });
    let gradient = image(16, &|x, y| {
        Color32::from_rgb((x * 16) as u8, (y * 16) as u8, 128)
    });
    let wide = Rect::from_min_max(pos2(-1.0, -1.0), pos2(2.0, 2.0));
    let mut out = Vec::new();
    for (name, image) in [("checker", checker), ("gradient", gradient)] {
        for (k, options) in [
            TextureOptions::NEAREST_REPEAT,
            TextureOptions::LINEAR_MIRRORED_REPEAT,
            TextureOptions::LINEAR,
        ]
        .into_iter()
        .enumerate()
        {
            let handle = ctx.load_texture(format!("{name} {k}"), image.clone(), options);
            out.push((handle, wide));
        }
    }
    out
}

fn scene(ui: &mut egui::Ui, s: &mut State) {
    if let Some(rs) = s.attach.take() {
        ui_meshes::attach(ui.ctx(), &rs);
    }
    if s.textures.is_empty() {
        s.textures = textures(ui.ctx());
    }
    // New glyphs every step: the atlas is patched between renders.
    let words = ["Acc_pos", "ÅÉÎ ßøπ", "0123456789", "Ω ≈ ç √ ∑"];
    ui.heading(format!("step {}: {}", s.step, words[s.step % words.len()]));
    ui.label("Re-orientation zone at 20 Hz, cruise 0.137 m/s");
    let _ = ui.button("Export...");
    ui.separator();
    egui::Frame::group(ui.style())
        .fill(Color32::from_rgba_unmultiplied(40, 120, 200, 120))
        .corner_radius(9.0)
        .show(ui, |ui| ui.label("a translucent rounded frame"));
    ui.horizontal_wrapped(|ui| {
        for (t, uv) in &s.textures {
            let (rect, _) = ui.allocate_exact_size(vec2(70.0, 45.0), egui::Sense::hover());
            ui.painter().image(t.id(), rect, *uv, Color32::WHITE);
        }
    });
    ui.painter()
        .circle_stroke(pos2(400.0, 60.0), 30.0, (2.5, Color32::YELLOW));
    s.step += 1;
}

/// Renders of the scene after steps 1, 4 (two frames unrendered before) and 5, at
/// `pixels_per_point`.
fn renders(
    options: egui_wgpu::RendererOptions,
    pixels_per_point: f32,
    ours: bool,
) -> Vec<image::RgbaImage> {
    let rs = headless::render_state_with(options).expect("a software adapter");
    let mut h = Harness::builder()
        .with_size(vec2(480.0, 300.0))
        .with_pixels_per_point(pixels_per_point)
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            rs.clone(),
        ))
        .build_ui_state(
            scene,
            State {
                step: 0,
                textures: Vec::new(),
                attach: ours.then(|| rs.clone()),
            },
        );
    let mut out = Vec::new();
    for steps in [1, 3, 1] {
        for _ in 0..steps {
            h.step();
        }
        let meshes = h
            .output()
            .shapes
            .iter()
            .filter(|s| matches!(s.shape, egui::Shape::Mesh(_)))
            .count();
        // Not a comparison of egui-wgpu with itself: with the plugin no mesh reaches it.
        assert_eq!(meshes == 0, ours, "{meshes} meshes left to egui-wgpu");
        out.push(h.render().expect("render"));
    }
    out
}

fn same_pixels(options: egui_wgpu::RendererOptions, pixels_per_point: f32) {
    let theirs = renders(options, pixels_per_point, false);
    let ours = renders(options, pixels_per_point, true);
    for (k, (a, b)) in theirs.iter().zip(&ours).enumerate() {
        assert_eq!(a.dimensions(), b.dimensions());
        let differing = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
        assert_eq!(differing, 0, "render {k}: {differing} pixels differ");
        // Something was drawn: the panel's text and images, not an empty frame.
        assert!(a.pixels().filter(|p| p.0[3] > 0).count() > 10_000);
    }
}

#[test]
fn the_painter_draws_what_egui_wgpu_draws_with_the_snapshots_options() {
    same_pixels(egui_wgpu::RendererOptions::PREDICTABLE, 1.0);
}

#[test]
fn the_painter_draws_what_egui_wgpu_draws_with_the_windows_options() {
    same_pixels(egui_wgpu::RendererOptions::default(), 1.0);
}

#[test]
fn the_painter_draws_what_egui_wgpu_draws_on_a_high_density_screen() {
    // A fractional scale: scissors and texel positions off the pixel grid.
    same_pixels(egui_wgpu::RendererOptions::PREDICTABLE, 1.5);
    same_pixels(egui_wgpu::RendererOptions::default(), 2.0);
}
