//! The line pipeline (`shaders/lines.wgsl`): built once per render state, with its uniform
//! and instance buffers kept in egui_wgpu's callback resources. Segments are re-uploaded only
//! when their generation changes, i.e. when the scene changed.

use std::sync::Arc;

use egui_wgpu::wgpu;
use wgpu::util::DeviceExt;

use super::gpu;
use super::solids::{SolidsFrame, SolidsRenderer};

/// The WGSL source, compiled in.
pub const SHADER: &str = include_str!("../../shaders/lines.wgsl");

/// One thick segment (or a point, where `a == b`); colour premultiplied, sRGB-encoded like
/// egui's own.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Segment {
    pub a: [f32; 3],
    pub width_px: f32,
    pub b: [f32; 3],
    pub unused: f32,
    pub color: [f32; 4],
}

impl Segment {
    pub fn new(a: [f32; 3], b: [f32; 3], width_px: f32, color: egui::Color32) -> Self {
        let c = egui::Rgba::from(color); // premultiplied, linear
        let to_gamma = |v: f32| egui::ecolor::gamma_from_linear(v);
        Self {
            a,
            width_px,
            b,
            unused: 0.0,
            color: [to_gamma(c.r()), to_gamma(c.g()), to_gamma(c.b()), c.a()],
        }
    }
}

#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct Uniforms {
    clip_from_world: [[f32; 4]; 4],
    viewport_px: [f32; 2],
    pad: [f32; 2],
}

/// GPU side of the 3-D view.
pub struct LineRenderer {
    pipeline: wgpu::RenderPipeline,
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    instances: wgpu::Buffer,
    capacity: usize,
    count: usize,
    generation: u64,
}

impl LineRenderer {
    /// Builds the pipeline for `target_format` (the render state's: Bgra8Unorm in a window,
    /// Rgba8Unorm off-screen).
    pub fn new(device: &wgpu::Device, target_format: wgpu::TextureFormat) -> Self {
        let uniforms = gpu::uniform_group(
            device,
            "pathtune view",
            std::mem::size_of::<Uniforms>() as u64,
            wgpu::ShaderStages::VERTEX,
        );
        let attributes = wgpu::vertex_attr_array![
            0 => Float32x3, 1 => Float32, 2 => Float32x3, 3 => Float32, 4 => Float32x4
        ];
        let pipeline = gpu::pipeline(
            device,
            gpu::PipelineSpec {
                label: "pathtune lines",
                source: SHADER,
                groups: &[&uniforms.layout],
                vertices: Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<Segment>() as u64,
                    step_mode: wgpu::VertexStepMode::Instance,
                    attributes: &attributes,
                }),
                format: target_format,
                blend: wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING,
                constants: &[],
                depth: None,
                samples: 1,
            },
        );
        let capacity = 1024;
        let instances = Self::instance_buffer(device, capacity);
        Self {
            pipeline,
            uniforms: uniforms.buffer,
            bind_group: uniforms.group,
            instances,
            capacity,
            count: 0,
            generation: u64::MAX,
        }
    }

    fn instance_buffer(device: &wgpu::Device, capacity: usize) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("pathtune segments"),
            size: (capacity * std::mem::size_of::<Segment>()) as u64,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    /// Registers a renderer in an egui_wgpu render state, once, with the solids' beside it.
    pub fn install(render_state: &egui_wgpu::RenderState) {
        let renderer = LineRenderer::new(&render_state.device, render_state.target_format);
        let solids = SolidsRenderer::new(&render_state.device, render_state.target_format);
        let mut r = render_state.renderer.write();
        r.callback_resources.insert(renderer);
        r.callback_resources.insert(solids);
    }

    fn upload(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        generation: u64,
        segments: &[Segment],
    ) {
        if generation == self.generation {
            return;
        }
        if segments.len() > self.capacity {
            self.capacity = segments.len().next_power_of_two();
            self.instances = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("pathtune segments"),
                contents: &{
                    let mut bytes = bytemuck::cast_slice(segments).to_vec();
                    bytes.resize(self.capacity * std::mem::size_of::<Segment>(), 0);
                    bytes
                },
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            });
        } else if !segments.is_empty() {
            queue.write_buffer(&self.instances, 0, bytemuck::cast_slice(segments));
        }
        self.count = segments.len();
        self.generation = generation;
    }
}

/// One frame of the 3-D view: the scene (with the generation that identifies it), the
/// solids under it, the camera matrix and the viewport.
pub struct ViewCallback {
    pub segments: Arc<Vec<Segment>>,
    pub solids: Option<SolidsFrame>,
    pub generation: u64,
    pub clip_from_world: nalgebra::Matrix4<f32>,
    /// Size of the view in physical pixels (its rect times pixels per point).
    pub viewport_px: [f32; 2],
}

impl egui_wgpu::CallbackTrait for ViewCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let m = self.clip_from_world;
        let columns = std::array::from_fn(|col| std::array::from_fn(|row| m[(row, col)]));
        if let Some(s) = resources.get_mut::<SolidsRenderer>() {
            s.prepare(
                device,
                queue,
                encoder,
                self.solids.as_ref(),
                columns,
                self.viewport_px,
            );
        }
        let Some(r) = resources.get_mut::<LineRenderer>() else {
            return Vec::new();
        };
        r.upload(device, queue, self.generation, &self.segments);
        let u = Uniforms {
            clip_from_world: columns,
            viewport_px: self.viewport_px,
            pad: [0.0; 2],
        };
        queue.write_buffer(&r.uniforms, 0, bytemuck::bytes_of(&u));
        Vec::new()
    }

    fn paint(
        &self,
        info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        if let Some(s) = resources.get::<SolidsRenderer>() {
            s.paint(pass);
        }
        let Some(r) = resources.get::<LineRenderer>() else {
            return;
        };
        if r.count == 0 {
            return;
        }
        let _ = info;
        pass.set_pipeline(&r.pipeline);
        pass.set_bind_group(0, &r.bind_group, &[]);
        pass.set_vertex_buffer(0, r.instances.slice(..));
        pass.draw(0..6, 0..r.count as u32);
    }
}
