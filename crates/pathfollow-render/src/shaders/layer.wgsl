// The layer of static lines put under a frame (`gpu/layer.rs`, the composite's way): the
// layer was drawn at twice the picture's width and height; one triangle over the whole
// picture writes, at each pixel, the mean of its four layer pixels' colours and the nearest
// of their depths into every sample of the frame's targets.

@group(0) @binding(0) var layer_color: texture_2d<f32>;
// the depth texture read as unfilterable floats: GLSL cannot `textureLoad` a depth texture
@group(0) @binding(1) var layer_depth: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    // (-1, 1), (3, 1), (-1, -3): a triangle that covers the picture
    let x = f32((index & 1u) * 4u) - 1.0;
    let y = 1.0 - f32((index >> 1u) * 4u);
    return vec4<f32>(x, y, 0.0, 1.0);
}

struct Under {
    @location(0) color: vec4<f32>,
    @builtin(frag_depth) depth: f32,
};

@fragment
fn fs_main(@builtin(position) at: vec4<f32>) -> Under {
    // the four written out, not a loop: SwiftShader runs a shader's loop for every pixel
    let p = vec2<i32>(at.xy) * 2;
    let q = array<vec2<i32>, 4>(p, p + vec2<i32>(1, 0), p + vec2<i32>(0, 1), p + vec2<i32>(1, 1));
    var out: Under;
    out.color = 0.25 * (textureLoad(layer_color, q[0], 0) + textureLoad(layer_color, q[1], 0)
        + textureLoad(layer_color, q[2], 0) + textureLoad(layer_color, q[3], 0));
    out.depth = min(
        min(textureLoad(layer_depth, q[0], 0).x, textureLoad(layer_depth, q[1], 0).x),
        min(textureLoad(layer_depth, q[2], 0).x, textureLoad(layer_depth, q[3], 0).x),
    );
    return out;
}
