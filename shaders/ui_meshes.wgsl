// egui's meshes (the panels, text, plots) for pathtune's window, drawn through a paint
// callback by `src/render/ui_meshes.rs` instead of egui-wgpu's own pipeline.
//
// Why: egui-wgpu 0.37 picks its texture filtering with a branch on a uniform. Software
// rasterisers (lavapipe, llvmpipe) run both sides of every branch, so each pixel paid for
// the four-tap software filter and its integer wrap arithmetic too: 40 ms for one
// full-window rectangle at 1280x800 where this pipeline takes 6 ms. Here each choice is a
// pipeline-overridable constant, fixed when the pipeline is made, so the compiler removes
// the paths not taken.
//
// The arithmetic is egui's contract for its meshes: vertex positions in points, colours
// premultiplied sRGB-encoded bytes, textures sampled as stored (gamma) and multiplied in
// gamma space, written to a gamma framebuffer (or encoded for an sRGB one).

/// 1: the four-tap filter in the shader, for snapshots identical on every driver.
override PREDICTABLE_FILTERING: bool = false;
/// 1: a little noise before the framebuffer's eight bits, against banding.
override DITHER: bool = true;
/// 1: the framebuffer is sRGB-encoding, so the gamma colour is decoded first.
override LINEAR_TARGET: bool = false;

struct Screen {
    size_points: vec2<f32>,
    pad: vec2<f32>,
};
@group(0) @binding(0) var<uniform> screen: Screen;

@group(1) @binding(0) var tex: texture_2d<f32>;
@group(1) @binding(1) var tex_sampler: sampler;
/// x: 1 for nearest filtering; y: wrap mode, 0 clamp, 1 repeat, 2 mirrored repeat. Read
/// only by the four-tap filter; the sampler holds the same for the hardware path.
@group(1) @binding(2) var<uniform> tex_mode: vec4<u32>;

struct VsOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) color: vec4<f32>,
};

@vertex
fn vs_main(
    @location(0) pos: vec2<f32>,
    @location(1) uv: vec2<f32>,
    @location(2) rgba: u32,
) -> VsOut {
    var out: VsOut;
    out.pos = vec4<f32>(
        2.0 * pos.x / screen.size_points.x - 1.0,
        1.0 - 2.0 * pos.y / screen.size_points.y,
        0.0,
        1.0,
    );
    out.uv = uv;
    // Bytes r, g, b, a from the lowest up.
    out.color = vec4<f32>(
        f32(rgba & 255u),
        f32((rgba >> 8u) & 255u),
        f32((rgba >> 16u) & 255u),
        f32(rgba >> 24u),
    ) / 255.0;
    return out;
}

/// Texel coordinate `c` brought inside a texture of `size` by the wrap mode.
fn wrapped(c: vec2<i32>, size: vec2<i32>) -> vec2<i32> {
    if tex_mode.y == 1u {
        return ((c % size) + size) % size;
    }
    if tex_mode.y == 2u {
        let period = 2 * size;
        let m = ((c % period) + period) % period;
        return min(m, period - vec2<i32>(1) - m);
    }
    return clamp(c, vec2<i32>(0), size - vec2<i32>(1));
}

/// Nearest texel, or bilinear between the four texel centres around `uv`.
fn four_tap(uv: vec2<f32>) -> vec4<f32> {
    let size = vec2<i32>(textureDimensions(tex, 0));
    let sizef = vec2<f32>(size);
    if tex_mode.x == 1u {
        return textureLoad(tex, wrapped(vec2<i32>(floor(uv * sizef)), size), 0);
    }
    let p = uv * sizef - 0.5;
    let f = fract(p);
    let c = vec2<i32>(floor(p));
    let top = mix(
        textureLoad(tex, wrapped(c, size), 0),
        textureLoad(tex, wrapped(c + vec2<i32>(1, 0), size), 0),
        f.x,
    );
    let bottom = mix(
        textureLoad(tex, wrapped(c + vec2<i32>(0, 1), size), 0),
        textureLoad(tex, wrapped(c + vec2<i32>(1, 1), size), 0),
        f.x,
    );
    return mix(top, bottom, f.y);
}

/// Interleaved gradient noise in [0, 1) at a pixel (Jimenez, "Next Generation
/// Post-Processing in Call of Duty: Advanced Warfare", SIGGRAPH 2014).
fn gradient_noise(px: vec2<f32>) -> f32 {
    return fract(52.9829189 * fract(0.06711056 * px.x + 0.00583715 * px.y));
}

/// The sRGB decoding (IEC 61966-2-1) of gamma-encoded channels.
fn linear_from_srgb(c: vec3<f32>) -> vec3<f32> {
    let low = c / 12.92;
    let high = pow((c + 0.055) / 1.055, vec3<f32>(2.4));
    return select(high, low, c < vec3<f32>(0.04045));
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    var texel: vec4<f32>;
    if PREDICTABLE_FILTERING {
        texel = four_tap(in.uv);
    } else {
        texel = textureSample(tex, tex_sampler, in.uv);
    }
    var c = in.color * texel;
    if DITHER {
        // Within +-0.475 of one eight-bit step, so flat colours stay flat.
        let noise = (gradient_noise(in.pos.xy) - 0.5) * 0.95 / 255.0;
        c = vec4<f32>(c.rgb + noise, c.a);
    }
    if LINEAR_TARGET {
        c = vec4<f32>(linear_from_srgb(c.rgb), c.a);
    }
    return c;
}
