// The uniforms every pathfollow shader sees (`gpu::Globals` on the Rust side); prepended to
// each shader by `gpu.rs`.

struct Globals {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    // x, y: the target size in pixels; z: the factor on every line width
    viewport: vec4<f32>,
};

@group(0) @binding(0) var<uniform> g: Globals;
