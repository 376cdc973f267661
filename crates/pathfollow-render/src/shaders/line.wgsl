// Lines of a constant width in pixels: each segment is a screen-space quad, extended by half
// its width at both ends so that the segments of a polyline overlap at the joins.

// (`Globals` and `g` come from globals.wgsl.)

struct LineIn {
    @location(0) a: vec3<f32>,
    @location(1) b: vec3<f32>,
    @location(2) color: vec4<f32>,
    @location(3) width: f32,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) index: u32, line: LineIn) -> VertexOut {
    // each line is four vertices (its corners), drawn as the triangles 0 1 2 and 0 2 3:
    // (a,-) (b,-) (b,+) and (a,-) (b,+) (a,+)
    var ends = array<f32, 4>(0.0, 1.0, 1.0, 0.0);
    var sides = array<f32, 4>(-1.0, -1.0, 1.0, 1.0);
    let corner = index % 4u;
    let t = ends[corner];
    let side = sides[corner];
    var ca = g.view_proj * vec4<f32>(line.a, 1.0);
    var cb = g.view_proj * vec4<f32>(line.b, 1.0);
    var out: VertexOut;
    out.color = line.color;
    if (ca.w <= 0.0 || cb.w <= 0.0) {
        out.clip = vec4<f32>(0.0, 0.0, 0.0, 0.0); // behind the camera: dropped
        return out;
    }
    let half = g.viewport.xy * 0.5;
    let sa = ca.xy / ca.w * half;
    let sb = cb.xy / cb.w * half;
    var dir = sb - sa;
    if (length(dir) < 1e-6) {
        dir = vec2<f32>(1.0, 0.0);
    }
    dir = normalize(dir);
    let normal = vec2<f32>(-dir.y, dir.x);
    let c = mix(ca, cb, t);
    let offset = (normal * side + dir * (t * 2.0 - 1.0)) * (max(line.width * g.viewport.z, 1.0) * 0.5);
    out.clip = vec4<f32>(c.xy + offset / half * c.w, c.z, c.w);
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return in.color;
}
