//! The 3-D view's solids (`shaders/solids.wgsl`): the robot's links and the part's surface,
//! shaded, with depth. They are drawn before the egui pass, in the `prepare` step of the
//! view's paint callback, into the view's own 4x multisampled colour and depth targets;
//! the paint step then lays the resolved image into the view's rectangle
//! (`shaders/composite.wgsl`) and the line renderer draws the path over it, as before.
//!
//! Why its own targets rather than a depth buffer in egui's pass: every pipeline drawn in
//! that pass (egui's, the panels' painter, the lines) would have to declare it, and the
//! window and the headless harness would both have to make one. Here nothing else changes.
//!
//! The image is drawn again only when what it shows changed (the camera, the view's size,
//! the mesh, the arm's pose): hovering a plot or laying out a panel costs the composite
//! alone. The mesh is drawn into a layer of its own, again only when the camera, the size
//! or the mesh changed; a playback frame copies that layer in (colour and depth) and draws
//! the arm over it, so a 200 000-triangle part costs the copy, not its triangles.
//!
//! The samples (4x) are resolved into the image the composite reads. A software rasteriser
//! pays about 10 ms a playback frame for them at 650 x 460 px; without them the arm's edges
//! stair-step.

use std::sync::Arc;

use egui_wgpu::wgpu;
use wgpu::util::DeviceExt;

use super::gpu;

pub const SHADER: &str = include_str!("../../shaders/solids.wgsl");
pub const COMPOSITE_SHADER: &str = include_str!("../../shaders/composite.wgsl");

/// Samples a pixel of the solids' targets.
pub const SAMPLES: u32 = 4;
const COLOUR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// One corner of a solid's triangle: position (mm), the triangle's unit normal, its colour
/// (sRGB, opaque).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SolidVertex {
    pub pos: [f32; 3],
    pub normal: [f32; 3],
    pub color: [u8; 4],
}

/// Triangle `t`'s three corners, flat-shaded by its own normal (a triangle of no area: z).
pub fn triangle(t: [[f32; 3]; 3], color: egui::Color32) -> [SolidVertex; 3] {
    let e1 = [0, 1, 2].map(|c| t[1][c] - t[0][c]);
    let e2 = [0, 1, 2].map(|c| t[2][c] - t[0][c]);
    let n = [
        e1[1] * e2[2] - e1[2] * e2[1],
        e1[2] * e2[0] - e1[0] * e2[2],
        e1[0] * e2[1] - e1[1] * e2[0],
    ];
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    let normal = if len > 0.0 && len.is_finite() {
        n.map(|v| v / len)
    } else {
        [0.0, 0.0, 1.0]
    };
    let color = color.to_array();
    t.map(|pos| SolidVertex { pos, normal, color })
}

/// What the solids show this frame: the part's mesh and the arm, each with the generation
/// that identifies it (a new one is uploaded), and the unit vector towards the eye.
#[derive(Clone)]
pub struct SolidsFrame {
    pub mesh: Option<(Arc<Vec<SolidVertex>>, u64)>,
    pub arm: Option<(Arc<Vec<SolidVertex>>, u64)>,
    pub towards_eye: [f32; 3],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
struct Uniforms {
    clip_from_world: [[f32; 4]; 4],
    light: [f32; 4],
}

/// A vertex buffer replaced when its generation changes.
struct Uploaded {
    buffer: Option<wgpu::Buffer>,
    count: u32,
    generation: Option<u64>,
}

impl Uploaded {
    fn new() -> Self {
        Self {
            buffer: None,
            count: 0,
            generation: None,
        }
    }

    fn set(&mut self, device: &wgpu::Device, data: Option<&(Arc<Vec<SolidVertex>>, u64)>) {
        let Some((vertices, generation)) = data else {
            (self.buffer, self.count, self.generation) = (None, 0, None);
            return;
        };
        if self.generation == Some(*generation) {
            return;
        }
        self.buffer = (!vertices.is_empty()).then(|| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("pathtune solids"),
                contents: bytemuck::cast_slice(vertices),
                usage: wgpu::BufferUsages::VERTEX,
            })
        });
        self.count = vertices.len() as u32;
        self.generation = Some(*generation);
    }
}

/// The targets, at the view's size in pixels: the frame's samples and their resolved image,
/// and the mesh's layer kept apart, copied in before the arm is drawn over it.
struct Targets {
    size: [u32; 2],
    colour: wgpu::Texture,
    depth: wgpu::Texture,
    resolved: wgpu::TextureView,
    mesh_colour: wgpu::Texture,
    mesh_depth: wgpu::Texture,
    composite: wgpu::BindGroup,
}

/// GPU side of the solids, kept in egui_wgpu's callback resources beside the lines.
pub struct SolidsRenderer {
    pipeline: wgpu::RenderPipeline,
    composite: wgpu::RenderPipeline,
    composite_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    uniforms: wgpu::Buffer,
    uniform_group: wgpu::BindGroup,
    mesh: Uploaded,
    arm: Uploaded,
    targets: Option<Targets>,
    /// What the image in the targets shows, and what the mesh's layer shows; the same
    /// again draws nothing new.
    drawn: Option<Vec<u8>>,
    mesh_drawn: Option<Vec<u8>>,
    /// Whether this frame shows solids (the paint step lays the image in).
    shown: bool,
}

impl SolidsRenderer {
    /// The pipelines, the composite's drawn into `target_format` (the render state's).
    pub fn new(device: &wgpu::Device, target_format: wgpu::TextureFormat) -> Self {
        let uniforms = gpu::uniform_group(
            device,
            "pathtune solids",
            std::mem::size_of::<Uniforms>() as u64,
            wgpu::ShaderStages::VERTEX_FRAGMENT,
        );
        let attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Unorm8x4];
        let pipeline = gpu::pipeline(
            device,
            gpu::PipelineSpec {
                label: "pathtune solids",
                source: SHADER,
                groups: &[&uniforms.layout],
                vertices: Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<SolidVertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &attributes,
                }),
                format: COLOUR_FORMAT,
                blend: wgpu::BlendState::REPLACE,
                constants: &[],
                depth: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                samples: SAMPLES,
            },
        );
        let composite_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("pathtune solids image"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let composite = gpu::pipeline(
            device,
            gpu::PipelineSpec {
                label: "pathtune solids composite",
                source: COMPOSITE_SHADER,
                groups: &[&composite_layout],
                vertices: None,
                format: target_format,
                blend: wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING,
                constants: &[],
                depth: None,
                samples: 1,
            },
        );
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("pathtune solids image"),
            mag_filter: wgpu::FilterMode::Nearest,
            min_filter: wgpu::FilterMode::Nearest,
            ..Default::default()
        });
        Self {
            pipeline,
            composite,
            composite_layout,
            sampler,
            uniforms: uniforms.buffer,
            uniform_group: uniforms.group,
            mesh: Uploaded::new(),
            arm: Uploaded::new(),
            targets: None,
            drawn: None,
            mesh_drawn: None,
            shown: false,
        }
    }

    fn targets(&mut self, device: &wgpu::Device, size: [u32; 2]) -> &Targets {
        if self.targets.as_ref().is_none_or(|t| t.size != size) {
            let texture = |label, format, samples, usage| {
                device.create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width: size[0],
                        height: size[1],
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                })
            };
            let target = wgpu::TextureUsages::RENDER_ATTACHMENT;
            let (to, from) = (
                target | wgpu::TextureUsages::COPY_DST,
                target | wgpu::TextureUsages::COPY_SRC,
            );
            let resolved = texture(
                "pathtune solids resolved",
                COLOUR_FORMAT,
                1,
                target | wgpu::TextureUsages::TEXTURE_BINDING,
            )
            .create_view(&Default::default());
            let composite = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("pathtune solids image"),
                layout: &self.composite_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(&resolved),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::Sampler(&self.sampler),
                    },
                ],
            });
            self.targets = Some(Targets {
                size,
                colour: texture("pathtune solids", COLOUR_FORMAT, SAMPLES, to),
                depth: texture("pathtune solids depth", DEPTH_FORMAT, SAMPLES, to),
                resolved,
                mesh_colour: texture("pathtune mesh layer", COLOUR_FORMAT, SAMPLES, from),
                mesh_depth: texture("pathtune mesh layer depth", DEPTH_FORMAT, SAMPLES, from),
                composite,
            });
            (self.drawn, self.mesh_drawn) = (None, None);
        }
        self.targets.as_ref().expect("made above")
    }

    /// Uploads what changed and draws the solids into their targets when what they show
    /// changed; `frame` None shows none.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        frame: Option<&SolidsFrame>,
        clip_from_world: [[f32; 4]; 4],
        viewport_px: [f32; 2],
    ) {
        let Some(frame) = frame.filter(|f| f.mesh.is_some() || f.arm.is_some()) else {
            self.shown = false;
            return;
        };
        self.mesh.set(device, frame.mesh.as_ref());
        self.arm.set(device, frame.arm.as_ref());
        let size = viewport_px.map(|v| (v.round() as u32).clamp(1, 8192));
        let u = Uniforms {
            clip_from_world,
            light: [
                frame.towards_eye[0],
                frame.towards_eye[1],
                frame.towards_eye[2],
                0.0,
            ],
        };
        let mesh_key: Vec<u8> = [
            bytemuck::bytes_of(&u),
            bytemuck::bytes_of(&size),
            bytemuck::bytes_of(&self.mesh.generation.map_or(u64::MAX, |g| g)),
        ]
        .concat();
        let key = [
            &mesh_key[..],
            bytemuck::bytes_of(&self.arm.generation.map_or(u64::MAX, |g| g)),
        ]
        .concat();
        self.targets(device, size);
        self.shown = true;
        if self.drawn.as_deref() == Some(&key) {
            return;
        }
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
        let t = self.targets.as_ref().expect("made above");
        // The mesh's layer, drawn again only when the camera, the size or the mesh changed:
        // a playback frame over a large mesh draws the arm alone.
        let has_mesh = self.mesh.buffer.is_some();
        if has_mesh && self.mesh_drawn.as_deref() != Some(&mesh_key) {
            let colour = t.mesh_colour.create_view(&Default::default());
            let depth = t.mesh_depth.create_view(&Default::default());
            self.draw(encoder, &colour, &depth, None, false, &self.mesh);
            self.mesh_drawn = Some(mesh_key);
        }
        if has_mesh {
            for (from, to) in [(&t.mesh_colour, &t.colour), (&t.mesh_depth, &t.depth)] {
                encoder.copy_texture_to_texture(
                    from.as_image_copy(),
                    to.as_image_copy(),
                    from.size(),
                );
            }
        }
        let colour = t.colour.create_view(&Default::default());
        let depth = t.depth.create_view(&Default::default());
        self.draw(
            encoder,
            &colour,
            &depth,
            Some(&t.resolved),
            has_mesh,
            &self.arm,
        );
        self.drawn = Some(key);
    }

    /// One pass drawing `part` into `colour` and `depth`, cleared first unless `load`,
    /// resolved into `resolve` (or stored for a later copy without one).
    fn draw(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        colour: &wgpu::TextureView,
        depth: &wgpu::TextureView,
        resolve: Option<&wgpu::TextureView>,
        load: bool,
        part: &Uploaded,
    ) {
        let (colour_load, depth_load) = match load {
            true => (wgpu::LoadOp::Load, wgpu::LoadOp::Load),
            false => (
                wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                wgpu::LoadOp::Clear(1.0),
            ),
        };
        let store = match resolve {
            Some(_) => wgpu::StoreOp::Discard,
            None => wgpu::StoreOp::Store,
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("pathtune solids"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: colour,
                depth_slice: None,
                resolve_target: resolve,
                ops: wgpu::Operations {
                    load: colour_load,
                    store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: depth,
                depth_ops: Some(wgpu::Operations {
                    load: depth_load,
                    store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.uniform_group, &[]);
        if let Some(b) = &part.buffer {
            pass.set_vertex_buffer(0, b.slice(..));
            pass.draw(0..part.count, 0..1);
        }
    }

    /// Lays the solids' image into the view (the pass's viewport is the view's rectangle).
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'static>) {
        let Some(t) = self.targets.as_ref().filter(|_| self.shown) else {
            return;
        };
        pass.set_pipeline(&self.composite);
        pass.set_bind_group(0, &t.composite, &[]);
        pass.draw(0..3, 0..1);
    }
}
