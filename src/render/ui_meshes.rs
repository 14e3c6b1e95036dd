//! egui's meshes drawn by our own pipeline (`shaders/ui_meshes.wgsl`) inside paint
//! callbacks, instead of by egui-wgpu's.
//!
//! egui-wgpu 0.37 chooses its texture filtering by a branch on a uniform, and software
//! rasterisers (lavapipe, llvmpipe: a VM, a remote desktop, CI) execute both sides of every
//! branch: each pixel of every panel paid for a four-tap filter with integer wrap arithmetic
//! it did not use. With the choices made constants of the pipeline a full-window rectangle
//! costs a fraction of that on lavapipe (`benches/frame.rs`; the runs are in
//! `benches/HISTORY.md`). On a GPU both cost nothing to speak of.
//!
//! How: a [`egui::Plugin`] ([`MeshesAsCallbacks`]) takes each frame's shapes as egui hands
//! them to the painter, tessellates them itself, and replaces every run of meshes by one
//! paint callback; other callbacks (the 3-D view) stay where they were in the paint order.
//! The texture updates of each frame are queued for [`UiMeshes`], which keeps its own copy
//! of egui's textures (the font atlas). egui-wgpu then draws only callbacks. Without a
//! render state (no GPU at all) nothing is installed and egui-wgpu is never asked.

use std::collections::{HashMap, HashSet};
use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use egui::epaint::{ClippedPrimitive, ClippedShape, ImageDelta, Mesh, Primitive, Vertex};
use egui::{Rect, TextureId, TexturesDelta};
use egui_wgpu::wgpu;

use super::gpu;

/// The WGSL source, compiled in.
pub const SHADER: &str = include_str!("../../shaders/ui_meshes.wgsl");

/// Texture updates that egui handed over and the painter has not applied yet, merged in
/// order ([`TexturesDelta::append`]).
type Pending = Arc<Mutex<Queued>>;

/// See [`Pending`]. Cleared when dropped: egui asserts that no update is dropped unapplied,
/// and a window may close (a test may end) before the last frame is painted.
#[derive(Default)]
pub struct Queued(TexturesDelta);

impl Drop for Queued {
    fn drop(&mut self) {
        self.0.clear();
    }
}

/// Installs the painter in `render_state` with egui-wgpu's `options` mirrored (dithering,
/// predictable filtering), unless one is there.
pub fn install_painter(
    render_state: &egui_wgpu::RenderState,
    options: &egui_wgpu::RendererOptions,
) {
    let mut renderer = render_state.renderer.write();
    if renderer.callback_resources.get::<UiMeshes>().is_none() {
        let painter = UiMeshes::new(&render_state.device, render_state.target_format, options);
        renderer.callback_resources.insert(painter);
    }
}

/// Routes `ctx`'s meshes to the painter of `render_state` (installed with egui-wgpu's
/// default options if it is not there yet), once per context.
pub fn attach(ctx: &egui::Context, render_state: &egui_wgpu::RenderState) {
    if ctx.plugin_opt::<MeshesAsCallbacks>().is_some() {
        return;
    }
    install_painter(render_state, &egui_wgpu::RendererOptions::default());
    let pending = render_state
        .renderer
        .read()
        .callback_resources
        .get::<UiMeshes>()
        .map(|p| p.pending.clone());
    if let Some(pending) = pending {
        ctx.add_plugin(MeshesAsCallbacks {
            pending,
            known: HashSet::new(),
        });
    }
}

/// The plugin: each frame's meshes into paint callbacks ([module doc](self)).
pub struct MeshesAsCallbacks {
    pending: Pending,
    /// Textures the painter was sent whole. A mesh on any other (one made before the plugin
    /// was attached) is left to egui-wgpu, which has them all.
    known: HashSet<TextureId>,
}

impl egui::Plugin for MeshesAsCallbacks {
    fn debug_name(&self) -> &'static str {
        "pathtune meshes as callbacks"
    }

    fn output_hook(&mut self, ctx: &egui::Context, output: &mut egui::FullOutput) {
        let delta = &output.textures_delta;
        if !delta.is_empty()
            && let Ok(mut p) = self.pending.lock()
        {
            p.0.append(delta.clone());
        }
        let whole = delta
            .set
            .iter()
            .filter(|(_, d)| d.iter().any(|d| d.is_whole()));
        self.known.extend(whole.map(|(id, _)| *id));
        // Unique in the process: the painter uploads a frame once, by its id.
        let frame = NEXT_FRAME.fetch_add(1, Ordering::Relaxed);
        let shapes = std::mem::take(&mut output.shapes);
        let primitives = ctx.tessellate(shapes, output.pixels_per_point);
        let known = |id: &TextureId| self.known.contains(id);
        output.shapes = as_callbacks(primitives, known, frame, ctx.content_rect());
        // Freed after this frame is painted.
        for id in &output.textures_delta.free {
            self.known.remove(id);
        }
    }
}

/// The id of the next frame [`MeshesAsCallbacks`] hands over, whatever its context.
static NEXT_FRAME: AtomicU64 = AtomicU64::new(0);

/// One frame's meshes, shared by its runs.
struct Frame {
    id: u64,
    meshes: Vec<(Rect, Mesh)>,
}

/// A run of consecutive meshes of a frame, drawn by one callback.
struct Run {
    frame: Arc<Frame>,
    meshes: Range<usize>,
}

/// A step of a frame's paint order: a run of meshes (indices into the frame's meshes), or a
/// primitive egui-wgpu draws itself.
enum Item {
    Meshes(Range<usize>),
    Shape(ClippedShape),
}

/// The meshes on textures the painter has (`ours`), in order, and the paint order as runs of
/// them between the other primitives (callbacks, meshes on other textures).
fn group(
    primitives: Vec<ClippedPrimitive>,
    ours: impl Fn(&TextureId) -> bool,
) -> (Vec<(Rect, Mesh)>, Vec<Item>) {
    let mut meshes = Vec::new();
    let mut items = Vec::new();
    let shape = |clip_rect, shape| {
        Item::Shape(ClippedShape {
            clip_rect,
            shape,
            transform_after_tessellation: Default::default(),
        })
    };
    for ClippedPrimitive {
        clip_rect,
        primitive,
    } in primitives
    {
        match primitive {
            Primitive::Mesh(m) if ours(&m.texture_id) => {
                if let Some(Item::Meshes(r)) = items.last_mut() {
                    r.end += 1;
                } else {
                    items.push(Item::Meshes(meshes.len()..meshes.len() + 1));
                }
                meshes.push((clip_rect, m));
            }
            // A texture given to egui-wgpu directly, or made before the plugin was attached.
            Primitive::Mesh(m) => items.push(shape(clip_rect, egui::Shape::mesh(m))),
            Primitive::Callback(cb) => items.push(shape(clip_rect, egui::Shape::Callback(cb))),
        }
    }
    (meshes, items)
}

/// `primitives` in paint order as shapes: each run of meshes on textures the painter has
/// (`ours`) one callback over `screen` ([`group`]), any other primitive as it was.
fn as_callbacks(
    primitives: Vec<ClippedPrimitive>,
    ours: impl Fn(&TextureId) -> bool,
    id: u64,
    screen: Rect,
) -> Vec<ClippedShape> {
    let (meshes, items) = group(primitives, ours);
    let frame = Arc::new(Frame { id, meshes });
    items
        .into_iter()
        .map(|item| match item {
            Item::Shape(s) => s,
            Item::Meshes(meshes) => ClippedShape {
                clip_rect: screen,
                shape: egui::Shape::Callback(egui_wgpu::Callback::new_paint_callback(
                    screen,
                    Run {
                        frame: frame.clone(),
                        meshes,
                    },
                )),
                transform_after_tessellation: Default::default(),
            },
        })
        .collect()
}

/// One of egui's textures on the GPU.
struct Texture {
    texture: wgpu::Texture,
    bind_group: wgpu::BindGroup,
}

/// Where a mesh of the uploaded frame lies in the buffers.
#[derive(Clone)]
struct Placed {
    indices: Range<u32>,
    base_vertex: i32,
}

/// The painter, kept in egui-wgpu's callback resources.
pub struct UiMeshes {
    pipeline: wgpu::RenderPipeline,
    screen: wgpu::Buffer,
    screen_group: wgpu::BindGroup,
    texture_layout: wgpu::BindGroupLayout,
    textures: HashMap<TextureId, Texture>,
    vertices: Grown,
    indices: Grown,
    pending: Pending,
    /// Textures egui freed with the frames applied last: freed before the next frame's.
    to_free: Vec<TextureId>,
    uploaded: Option<u64>,
    placed: Vec<Placed>,
}

/// A buffer that grows to the next power of two when a frame needs more.
struct Grown {
    buffer: wgpu::Buffer,
    usage: wgpu::BufferUsages,
}

impl Grown {
    fn new(device: &wgpu::Device, usage: wgpu::BufferUsages) -> Self {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        Self {
            buffer: Self::make(device, usage, 1 << 16),
            usage,
        }
    }

    fn make(device: &wgpu::Device, usage: wgpu::BufferUsages, size: u64) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("pathtune ui meshes"),
            size,
            usage,
            mapped_at_creation: false,
        })
    }

    fn reserve(&mut self, device: &wgpu::Device, bytes: u64) {
        if bytes > self.buffer.size() {
            self.buffer = Self::make(device, self.usage, bytes.next_power_of_two());
        }
    }
}

impl UiMeshes {
    fn new(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        options: &egui_wgpu::RendererOptions,
    ) -> Self {
        let screen =
            gpu::uniform_group(device, "pathtune ui screen", 16, wgpu::ShaderStages::VERTEX);
        let fragment = wgpu::ShaderStages::FRAGMENT;
        let texture_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("pathtune ui texture"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: fragment,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: fragment,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
                gpu::uniform_entry(2, fragment),
            ],
        });
        let flag = |on: bool| f64::from(u8::from(on));
        let constants = [
            (
                "PREDICTABLE_FILTERING",
                flag(options.predictable_texture_filtering),
            ),
            ("DITHER", flag(options.dithering)),
            ("LINEAR_TARGET", flag(format.is_srgb())),
        ];
        let pipeline = gpu::pipeline(
            device,
            gpu::PipelineSpec {
                label: "pathtune ui meshes",
                source: SHADER,
                groups: &[&screen.layout, &texture_layout],
                vertices: Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<Vertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![
                        0 => Float32x2, 1 => Float32x2, 2 => Uint32
                    ],
                }),
                format,
                blend: BLEND,
                constants: &constants,
                depth: None,
                samples: 1,
            },
        );
        Self {
            pipeline,
            screen: screen.buffer,
            screen_group: screen.group,
            texture_layout,
            textures: HashMap::new(),
            vertices: Grown::new(device, wgpu::BufferUsages::VERTEX),
            indices: Grown::new(device, wgpu::BufferUsages::INDEX),
            pending: Pending::default(),
            to_free: Vec::new(),
            uploaded: None,
            placed: Vec::new(),
        }
    }
}

/// egui's blending: premultiplied colour over the target; alpha accumulated as coverage,
/// so a transparent clear ends with the panels' opacity (what a composited window shows).
const BLEND: wgpu::BlendState = wgpu::BlendState {
    color: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::One,
        dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
        operation: wgpu::BlendOperation::Add,
    },
    alpha: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::OneMinusDstAlpha,
        dst_factor: wgpu::BlendFactor::One,
        operation: wgpu::BlendOperation::Add,
    },
};

impl UiMeshes {
    /// Frees what the frames applied last freed, then applies the queued texture updates.
    fn apply_textures(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) {
        for id in self.to_free.drain(..) {
            if let Some(t) = self.textures.remove(&id) {
                t.texture.destroy();
            }
        }
        let mut delta = match self.pending.lock() {
            Ok(mut p) => std::mem::take(&mut p.0),
            Err(_) => return,
        };
        for (id, images) in delta.set.drain() {
            for image in &images {
                self.set_texture(device, queue, id, image);
            }
        }
        self.to_free.extend(delta.free.drain());
    }

    /// A whole new texture (`pos` none) or a patch of an existing one; a patch that does not
    /// fit its texture is dropped rather than handed to wgpu, which would stop the window.
    fn set_texture(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        id: TextureId,
        delta: &ImageDelta,
    ) {
        let egui::ImageData::Color(image) = &delta.image;
        let [w, h] = image.size.map(|s| s as u32);
        if w == 0 || h == 0 {
            return;
        }
        let size = wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        };
        let origin = match delta.pos {
            None => {
                let texture = device.create_texture(&wgpu::TextureDescriptor {
                    label: Some("pathtune ui texture"),
                    size,
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format: wgpu::TextureFormat::Rgba8Unorm,
                    usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                    view_formats: &[],
                });
                let bind_group = self.texture_group(device, &texture, delta.options);
                if let Some(old) = self.textures.insert(
                    id,
                    Texture {
                        texture,
                        bind_group,
                    },
                ) {
                    old.texture.destroy();
                }
                wgpu::Origin3d::ZERO
            }
            Some([x, y]) => {
                let Some(t) = self.textures.get_mut(&id) else {
                    return;
                };
                let (x, y) = (x as u32, y as u32);
                if x.saturating_add(w) > t.texture.width()
                    || y.saturating_add(h) > t.texture.height()
                {
                    return;
                }
                wgpu::Origin3d { x, y, z: 0 }
            }
        };
        let Some(t) = self.textures.get(&id) else {
            return;
        };
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &t.texture,
                mip_level: 0,
                origin,
                aspect: wgpu::TextureAspect::All,
            },
            bytemuck::cast_slice(&image.pixels),
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * w),
                rows_per_image: Some(h),
            },
            size,
        );
    }

    /// The texture's bind group: its view, a sampler for `options`, and the same options
    /// as flags for the shader's four-tap filter.
    fn texture_group(
        &self,
        device: &wgpu::Device,
        texture: &wgpu::Texture,
        options: egui::TextureOptions,
    ) -> wgpu::BindGroup {
        use egui::{TextureFilter, TextureWrapMode};
        use wgpu::util::DeviceExt;
        let filter = |f| match f {
            TextureFilter::Nearest => wgpu::FilterMode::Nearest,
            TextureFilter::Linear => wgpu::FilterMode::Linear,
        };
        let (address, wrap) = match options.wrap_mode {
            TextureWrapMode::ClampToEdge => (wgpu::AddressMode::ClampToEdge, 0u32),
            TextureWrapMode::Repeat => (wgpu::AddressMode::Repeat, 1),
            TextureWrapMode::MirroredRepeat => (wgpu::AddressMode::MirrorRepeat, 2),
        };
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("pathtune ui sampler"),
            mag_filter: filter(options.magnification),
            min_filter: filter(options.minification),
            address_mode_u: address,
            address_mode_v: address,
            ..Default::default()
        });
        let nearest = u32::from(options.magnification == TextureFilter::Nearest);
        let flags = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("pathtune ui texture mode"),
            contents: bytemuck::cast_slice(&[nearest, wrap, 0, 0]),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("pathtune ui texture"),
            layout: &self.texture_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(
                        &texture.create_view(&wgpu::TextureViewDescriptor::default()),
                    ),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&sampler),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: flags.as_entire_binding(),
                },
            ],
        })
    }

    /// Every mesh of `frame` into the vertex and index buffers, once per frame.
    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, frame: &Frame) {
        let (vertices, indices) = frame.meshes.iter().fold((0, 0), |(v, i), (_, m)| {
            (v + m.vertices.len(), i + m.indices.len())
        });
        self.vertices
            .reserve(device, (vertices * std::mem::size_of::<Vertex>()) as u64);
        self.indices.reserve(device, (indices * 4) as u64);
        self.placed.clear();
        let (mut v, mut i) = (0usize, 0usize);
        for (_, m) in &frame.meshes {
            if !m.vertices.is_empty() {
                let at = (v * std::mem::size_of::<Vertex>()) as u64;
                queue.write_buffer(&self.vertices.buffer, at, bytemuck::cast_slice(&m.vertices));
            }
            if !m.indices.is_empty() {
                queue.write_buffer(
                    &self.indices.buffer,
                    (i * 4) as u64,
                    bytemuck::cast_slice(&m.indices),
                );
            }
            self.placed.push(Placed {
                indices: i as u32..(i + m.indices.len()) as u32,
                base_vertex: v as i32,
            });
            v += m.vertices.len();
            i += m.indices.len();
        }
        self.uploaded = Some(frame.id);
    }
}

/// The scissor rectangle of a clip rectangle in points, in pixels within the target (x, y,
/// width, height); None where nothing of it is on the target.
fn scissor(clip: Rect, pixels_per_point: f32, [w, h]: [u32; 2]) -> Option<[u32; 4]> {
    // `as u32` saturates: negative (and NaN) to 0.
    let px = |v: f32| (v * pixels_per_point).round() as u32;
    let (x0, y0) = (px(clip.min.x).min(w), px(clip.min.y).min(h));
    let (x1, y1) = (px(clip.max.x).clamp(x0, w), px(clip.max.y).clamp(y0, h));
    (x1 > x0 && y1 > y0).then_some([x0, y0, x1 - x0, y1 - y0])
}

impl egui_wgpu::CallbackTrait for Run {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        screen: &egui_wgpu::ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(p) = resources.get_mut::<UiMeshes>() else {
            return Vec::new();
        };
        p.apply_textures(device, queue);
        let [w, h] = screen
            .size_in_pixels
            .map(|s| s as f32 / screen.pixels_per_point);
        queue.write_buffer(&p.screen, 0, bytemuck::cast_slice(&[w, h, 0.0, 0.0]));
        if p.uploaded != Some(self.frame.id) {
            p.upload(device, queue, &self.frame);
        }
        Vec::new()
    }

    fn paint(
        &self,
        info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(p) = resources.get::<UiMeshes>() else {
            return;
        };
        if p.uploaded != Some(self.frame.id) {
            return;
        }
        let size = info.screen_size_px;
        pass.set_viewport(0.0, 0.0, size[0] as f32, size[1] as f32, 0.0, 1.0);
        pass.set_pipeline(&p.pipeline);
        pass.set_bind_group(0, &p.screen_group, &[]);
        pass.set_vertex_buffer(0, p.vertices.buffer.slice(..));
        pass.set_index_buffer(p.indices.buffer.slice(..), wgpu::IndexFormat::Uint32);
        for k in self.meshes.clone() {
            let (clip, mesh) = &self.frame.meshes[k];
            let (Some([x, y, w, h]), Some(t), Some(at)) = (
                scissor(*clip, info.pixels_per_point, size),
                p.textures.get(&mesh.texture_id),
                p.placed.get(k),
            ) else {
                continue;
            };
            pass.set_scissor_rect(x, y, w, h);
            pass.set_bind_group(1, &t.bind_group, &[]);
            pass.draw_indexed(at.indices.clone(), at.base_vertex, 0..1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::{Color32, Pos2, pos2, vec2};

    fn mesh(texture_id: TextureId) -> Primitive {
        let mut m = Mesh::with_texture(texture_id);
        let rect = Rect::from_min_size(Pos2::ZERO, vec2(4.0, 4.0));
        m.add_rect_with_uv(
            rect,
            Rect::from_min_max(Pos2::ZERO, pos2(1.0, 1.0)),
            Color32::RED,
        );
        Primitive::Mesh(m)
    }

    fn clipped(primitive: Primitive) -> ClippedPrimitive {
        ClippedPrimitive {
            clip_rect: Rect::EVERYTHING,
            primitive,
        }
    }

    #[test]
    fn runs_of_meshes_keep_their_place_between_callbacks() {
        let callback = || {
            Primitive::Callback(egui::PaintCallback {
                rect: Rect::from_min_size(Pos2::ZERO, vec2(10.0, 10.0)),
                callback: Arc::new(()),
            })
        };
        let (meshes, items) = group(
            [
                mesh(TextureId::Managed(0)),
                mesh(TextureId::Managed(3)),
                callback(),
                mesh(TextureId::User(7)),
                mesh(TextureId::Managed(5)),
                mesh(TextureId::Managed(0)),
                callback(),
            ]
            .into_iter()
            .map(clipped)
            .collect(),
            |id| matches!(id, TextureId::Managed(0 | 3)),
        );
        assert_eq!(meshes.len(), 3);
        assert_eq!(meshes[1].1.texture_id, TextureId::Managed(3));
        let plan: Vec<String> = items
            .iter()
            .map(|i| match i {
                Item::Meshes(r) => format!("run {r:?}"),
                Item::Shape(s) => match &s.shape {
                    egui::Shape::Callback(_) => "callback".into(),
                    egui::Shape::Mesh(m) => format!("mesh {:?}", m.texture_id),
                    _ => "other".into(),
                },
            })
            .collect();
        assert_eq!(
            plan,
            [
                "run 0..2",
                "callback",
                "mesh User(7)",
                "mesh Managed(5)",
                "run 2..3",
                "callback"
            ]
        );
    }

    #[test]
    fn scissors_are_pixels_within_the_target() {
        let r = |a: [f32; 2], b: [f32; 2]| Rect::from_min_max(pos2(a[0], a[1]), pos2(b[0], b[1]));
        // Points to pixels, rounded.
        assert_eq!(
            scissor(r([10.2, 20.0], [30.0, 40.6]), 2.0, [1000, 1000]),
            Some([20, 40, 40, 41])
        );
        // Clamped to the target on every side.
        assert_eq!(
            scissor(r([-5.0, -5.0], [2000.0, 50.0]), 1.0, [640, 400]),
            Some([0, 0, 640, 50])
        );
        assert_eq!(
            scissor(Rect::EVERYTHING, 1.0, [640, 400]),
            Some([0, 0, 640, 400])
        );
        // Nothing left: off the target, empty, or NaN.
        assert_eq!(
            scissor(r([700.0, 0.0], [800.0, 10.0]), 1.0, [640, 400]),
            None
        );
        assert_eq!(scissor(r([5.0, 5.0], [5.0, 9.0]), 1.0, [640, 400]), None);
        assert_eq!(scissor(Rect::NAN, 1.0, [640, 400]), None);
    }
}
