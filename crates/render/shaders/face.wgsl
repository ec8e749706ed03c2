// Luminous faces: each light with a flat luminous opening (area.wgsl) drawn as itself, with
// the luminance it has towards the camera, so a panel reads as a panel. That luminance is
// uniform over what one sees of the opening from a direction d: L(d) = I(d) / A⊥(d), A⊥ = A·|cos θ|
// the projected area of the flat opening (A its area, θ from S), as gonio-raycast's area.rs
// shares the light (either side). Drawn after the scene in the forward pass, one instance per
// light, two triangles each (a light without an opening, or with no area, a line, gives a
// degenerate quad: nothing is drawn); the illuminance attachment is left as the scene made it.
// Seen from a side the opening sends nothing to, it is not drawn at all.

struct FaceOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) @interpolate(flat) light: u32,
    // Where on the opening's square [−1, 1]² (an ellipse keeps what lies inside the unit disc).
    @location(2) square: vec2<f32>,
}

@vertex
fn vs_face(@builtin(vertex_index) k: u32, @builtin(instance_index) i: u32) -> FaceOut {
    var out: FaceOut;
    out.light = i;
    out.clip = vec4<f32>(0.0, 0.0, 0.0, 1.0);
    out.world = vec3<f32>(0.0);
    out.square = vec2<f32>(0.0);
    let l = lights[i];
    if l.layer < 0 || l.opening.w <= 0.0 || l.opening.x * l.opening.y <= 0.0 {
        return out;
    }
    // Two triangles: (−,−) (+,−) (+,+) and (−,−) (+,+) (−,+).
    let corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    let sq = corners[k % 6u];
    out.square = sq;
    out.world = l.position + to_world(vec3<f32>(sq * l.opening.xy, 0.0), l.frame);
    out.clip = view.view_proj * vec4<f32>(out.world, 1.0);
    return out;
}

@fragment
fn fs_face(in: FaceOut) -> FsOut {
    let l = lights[in.light];
    if l.opening.z > 0.5 && dot(in.square, in.square) > 1.0 {
        discard;
    }
    let p = to_local(normalize(view.position - in.world), l.frame);
    var intensity = vec3<f32>(0.0);
    if p.z >= l.cos_reach {
        let t = textureSampleLevel(ldts, ldt_sampler, ldt_st(p), l.layer & 0xFFF, 0.0);
        intensity = l.colour * select(t.rgb, t.rrr, scene.mono != 0u);
    }
    // Where the opening sends nothing towards the eye (a downlight seen from above) nothing
    // of it is drawn: the housing is not modelled, so the face is a source only, never a
    // black disc over what lies behind it.
    if all(intensity <= vec3<f32>(0.0)) {
        discard;
    }
    let area = select(4.0, PI, l.opening.z > 0.5) * l.opening.x * l.opening.y;
    let lum = intensity / (area * max(abs(p.z), 1e-3));
    var out: FsOut;
    out.luminance = vec4<f32>(min(lum, vec3<f32>(F16_MAX)), 1.0);
    out.illuminance = vec4<f32>(0.0);
    return out;
}
