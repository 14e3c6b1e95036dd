// The 3-D view's solids: the robot's links and the part's surface, lit by a light at the
// eye (so the side faced is always lit), drawn with depth into the view's own colour and
// depth targets (render::solids), then laid under the lines by composite.wgsl.
//
// Colours are sRGB-encoded, as egui's: the shading scales them as they are.

struct Uniforms {
    clip_from_world: mat4x4<f32>,
    // Towards the eye, unit, world frame.
    light: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;

struct VsIn {
    @location(0) pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

struct VsOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) color: vec4<f32>,
};

@vertex
fn vs_main(v: VsIn) -> VsOut {
    var out: VsOut;
    out.pos = u.clip_from_world * vec4<f32>(v.pos, 1.0);
    out.normal = v.normal;
    out.color = v.color;
    return out;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    // Two-sided: a mesh's winding is whatever its writer chose.
    let d = abs(dot(in.normal, u.light.xyz));
    let lit = in.color.rgb * (0.32 + 0.68 * d) + vec3<f32>(0.18 * pow(d, 24.0));
    return vec4<f32>(min(lit, vec3<f32>(1.0)), 1.0);
}
