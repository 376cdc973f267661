// Lit, shaded triangle meshes. Normals are turned towards the viewer per fragment, so that
// models light correctly whichever way their faces wind; back faces (clockwise on screen)
// take the instance's back colour (the ribbon's underside; the colour itself for models).
// The instance's colour multiplies the mesh's own per vertex (white where it has none).

// (`Globals` and `g` come from globals.wgsl.)

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) m0: vec4<f32>,
    @location(3) m1: vec4<f32>,
    @location(4) m2: vec4<f32>,
    @location(5) m3: vec4<f32>,
    @location(6) color: vec4<f32>,
    @location(7) back_color: vec4<f32>,
    @location(8) own_color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
    @location(3) back_color: vec4<f32>,
    @location(4) own_color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    let model = mat4x4<f32>(v.m0, v.m1, v.m2, v.m3);
    let world = model * vec4<f32>(v.position, 1.0);
    var out: VertexOut;
    out.clip = g.view_proj * world;
    out.world = world.xyz;
    out.normal = (model * vec4<f32>(v.normal, 0.0)).xyz;
    out.color = v.color;
    out.back_color = v.back_color;
    out.own_color = v.own_color;
    return out;
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    let color = select(in.back_color, in.color, front) * in.own_color;
    var n = normalize(in.normal);
    let view = normalize(g.eye.xyz - in.world);
    if (dot(n, view) < 0.0) {
        n = -n;
    }
    let key = normalize(vec3<f32>(0.35, 1.0, 0.45));
    let diffuse = max(dot(n, key), 0.0);
    let fill = max(dot(n, view), 0.0);
    let h = normalize(key + view);
    let specular = pow(max(dot(n, h), 0.0), 40.0) * 0.25;
    // a key light, a fill from the eye and ambient enough that no face is darker than 0.55
    // of its colour (the colours are written as they are, without a transfer curve: a face
    // turned from both lights stays a readable grey), about 1 where both light it
    let light = 0.55 + 0.30 * diffuse + 0.17 * fill;
    return vec4<f32>(color.rgb * light + vec3<f32>(specular), color.a);
}
