// The shadow-depth pass: the scene's geometry seen from a light through one face of its cube
// map. The depth stored is the distance from the light, divided by the light's range, so the
// forward pass compares distances directly, the same on every face (composed after common.wgsl;
// the view is the face's).

struct DepthOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
}

@vertex
fn vs_depth(@location(0) position: vec3<f32>) -> DepthOut {
    var out: DepthOut;
    out.clip = view.view_proj * vec4<f32>(position, 1.0);
    out.world = position;
    return out;
}

@fragment
fn fs_depth(in: DepthOut) -> @builtin(frag_depth) f32 {
    return clamp(distance(in.world, view.position) * view.inv_range, 0.0, 1.0);
}

// Clears one tile of the atlas before its face is drawn: a triangle over the whole viewport (the
// tile) at depth 1, the maps' range ("nothing there"), drawn with the depth test off.
@vertex
fn vs_clear(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let p = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(p * 2.0 - 1.0, 1.0, 1.0);
}
