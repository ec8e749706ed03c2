// Luminous faces: each light with a luminous opening (area.wgsl) drawn as itself, with the
// luminance it has towards the camera, so a panel reads as a panel. That luminance is uniform
// over what one sees of the opening from a direction d: L(d) = I(d) / A⊥(d), A⊥ = A·|cos θ| the
// projected area of a flat opening (A its area, θ from S), a solid's its own (a box, an
// ellipsoid, a cylinder, drawn as a mesh of their faces), as gonio-raycast's area.rs shares the
// light. Drawn after the scene in the forward pass, one instance per light: two triangles for
// a flat opening, a solid's mesh (`solid_vertex`); a light without an opening, or a flat one
// with no area (a line), gives degenerate triangles, so nothing is drawn. The illuminance
// attachment is left as the scene made it.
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
    let code = l.opening.z;
    if l.layer < 0 || l.opening.w <= 0.0 || (code < 2.0 && l.opening.x * l.opening.y <= 0.0) {
        return out;
    }
    // Two triangles: (−,−) (+,−) (+,+) and (−,−) (+,+) (−,+).
    let corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    let sq = corners[k % 6u];
    out.square = sq;
    var local = vec3<f32>(sq * l.opening.xy, 0.0);
    if code >= 2.0 {
        let at = solid_vertex(code, opening_half(l.opening), k);
        if at.w == 0.0 {
            return out;
        }
        local = at.xyz;
    } else if k >= 6u {
        return out;
    }
    out.world = l.position + to_world(local, l.frame);
    out.clip = view.view_proj * vec4<f32>(out.world, 1.0);
    return out;
}

// Vertex `k` of the mesh of the solid of shape `code` (half extents `e`), local, with w = 1;
// w = 0 past the mesh's vertices (see `face_vertices` in pass/forward.rs): a box's six faces
// as two triangles each, an ellipsoid's shell as 8 × 16 quads, a cylinder's side as 16 quads
// round and its two ends as 16 triangles each.
fn solid_vertex(code: f32, e: vec3<f32>, k: u32) -> vec4<f32> {
    // The corners (s, t) ∈ {0, 1}² of a quad's two triangles, as the flat face's.
    let quad = array<vec2<f32>, 6>(
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 0.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 1.0), vec2<f32>(0.0, 1.0),
    );
    let c = quad[k % 6u];
    let q = k / 6u;
    if code == 2.0 {
        if q >= 6u {
            return vec4<f32>(0.0);
        }
        return vec4<f32>(solid_at(code, e, q, c).pos, 1.0);
    }
    if code == 3.0 {
        if q >= 128u {
            return vec4<f32>(0.0);
        }
        let st = (vec2<f32>(f32(q / 16u), f32(q % 16u)) + c) / vec2<f32>(8.0, 16.0);
        return vec4<f32>(solid_at(code, e, 0u, st).pos, 1.0);
    }
    if q < 16u {
        let st = vec2<f32>(c.x, (f32(q) + c.y) / 16.0);
        return vec4<f32>(solid_at(code, e, 0u, st).pos, 1.0);
    }
    let m = k - 96u;
    let tri = m / 3u;
    if tri >= 32u {
        return vec4<f32>(0.0);
    }
    // An end's fan: its centre, then two points of its rim.
    let corner = m % 3u;
    let seg = f32(tri % 16u) + select(0.0, 1.0, corner == 2u);
    let st = vec2<f32>(select(1.0, 0.0, corner == 0u), seg / 16.0);
    return vec4<f32>(solid_at(code, e, 1u + tri / 16u, st).pos, 1.0);
}

@fragment
fn fs_face(in: FaceOut) -> FsOut {
    let l = lights[in.light];
    let code = l.opening.z;
    if code == 1.0 && dot(in.square, in.square) > 1.0 {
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
    // A flat opening's projected area A |cos θ|; a solid's A⊥(d), as the area sources share
    // its light (area.wgsl).
    let area = select(4.0, PI, code == 1.0) * l.opening.x * l.opening.y;
    var projected = area * max(abs(p.z), 1e-3);
    if code >= 2.0 {
        projected = solid_projected(code, opening_half(l.opening), p);
    }
    let lum = intensity / projected;
    var out: FsOut;
    out.luminance = vec4<f32>(min(lum, vec3<f32>(F16_MAX)), 1.0);
    out.illuminance = vec4<f32>(0.0);
    return out;
}
