//! wgpu set-up shared by the two pipelines: the 3-D view's lines and the panels' meshes.

use egui_wgpu::wgpu;

/// A uniform buffer bound alone at binding 0 of its group.
pub struct UniformGroup {
    pub buffer: wgpu::Buffer,
    pub layout: wgpu::BindGroupLayout,
    pub group: wgpu::BindGroup,
}

/// A uniform buffer of `size` bytes (written later), its layout and its bind group, for
/// the shader stages `visibility`.
pub fn uniform_group(
    device: &wgpu::Device,
    label: &str,
    size: u64,
    visibility: wgpu::ShaderStages,
) -> UniformGroup {
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &[uniform_entry(0, visibility)],
    });
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout: &layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: buffer.as_entire_binding(),
        }],
    });
    UniformGroup {
        buffer,
        layout,
        group,
    }
}

/// A layout entry for a uniform buffer at `binding`.
pub fn uniform_entry(binding: u32, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// What a pipeline of [`pipeline`] draws from and to.
pub struct PipelineSpec<'a> {
    pub label: &'a str,
    pub source: &'a str,
    pub groups: &'a [&'a wgpu::BindGroupLayout],
    /// None: the vertex shader makes its corners from their index (a full-view triangle).
    pub vertices: Option<wgpu::VertexBufferLayout<'a>>,
    pub format: wgpu::TextureFormat,
    pub blend: wgpu::BlendState,
    /// Depth test and write (the solids'); None: no depth attachment.
    pub depth: Option<wgpu::DepthStencilState>,
    /// Samples a pixel (1: no multisampling).
    pub samples: u32,
    /// Values of the shader's pipeline-overridable constants (its fragment stage's).
    pub constants: &'a [(&'a str, f64)],
}

/// A pipeline of `vs_main` and `fs_main` from WGSL `source`: triangle lists without
/// culling, one colour target, the depth and samples `spec` gives.
pub fn pipeline(device: &wgpu::Device, spec: PipelineSpec<'_>) -> wgpu::RenderPipeline {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(spec.label),
        source: wgpu::ShaderSource::Wgsl(spec.source.into()),
    });
    let groups: Vec<Option<&wgpu::BindGroupLayout>> =
        spec.groups.iter().map(|g| Some(*g)).collect();
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(spec.label),
        bind_group_layouts: &groups,
        immediate_size: 0,
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(spec.label),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[spec.vertices],
        },
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_main"),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: spec.constants,
                ..Default::default()
            },
            targets: &[Some(wgpu::ColorTargetState {
                format: spec.format,
                blend: Some(spec.blend),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        primitive: wgpu::PrimitiveState {
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: spec.depth,
        multisample: wgpu::MultisampleState {
            count: spec.samples,
            ..Default::default()
        },
        multiview_mask: None,
        cache: None,
    })
}
