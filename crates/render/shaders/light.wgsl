// Luminaires: the light record, its frame, and the lookup of its Light Distribution Texture.
//
// All lights live in one storage buffer and all LDTs in one 2D texture array, so the number and
// kind of luminaires never changes a pipeline.

struct SceneParams {
    light_count: u32,
    // 1 when the LDT array is single-channel (R16Float or R32Float, every LDT monochrome): use
    // red for all three channels.
    mono: u32,
    // 1 / the range of every shadow map: a face stores distance · shadow_inv_range.
    shadow_inv_range: f32,
}

// One luminaire (64 bytes). It is kept small on purpose: on lavapipe, every component a fragment
// reads from this buffer costs a loop over the SIMD lanes, so the frame is one quaternion rather
// than three axes, and "off" is a negative layer rather than a flag of its own.
struct Light {
    position: vec3<f32>,
    // −1 = off. Else the layer of the LDT texture array in the low 12 bits (0 holds ones, for a
    // light without an LDT) and 1 + its shadow cube above them (0 = casts no shadow): packed so
    // that a shadowed light reads nothing more than one that is not.
    layer: i32,
    // Unit quaternion (x, y, z, w) turning the local axes (O, S × O, S) into world axes.
    frame: vec4<f32>,
    // candela_scale · intensity · white(cct): candela per channel for an LDT value of 1.
    colour: vec3<f32>,
    // cos θ beyond which every LDT texel the lookup could read is zero (−2: reaches everywhere).
    cos_reach: f32,
    // The luminous opening (see area.wgsl): half its length along O, half its width along W,
    // its shape (0 rectangle, 1 ellipse) and its size (the diagonal; 0 = a point, read alone
    // unless a point is within five sizes).
    opening: vec4<f32>,
}

@group(GROUP_SCENE) @binding(BINDING_SCENE_PARAMS) var<uniform> scene: SceneParams;
@group(GROUP_SCENE) @binding(BINDING_LIGHTS) var<storage, read> lights: array<Light>;
@group(GROUP_LDT) @binding(BINDING_LDTS) var ldts: texture_2d_array<f32>;
@group(GROUP_LDT) @binding(BINDING_LDT_SAMPLER) var ldt_sampler: sampler;

// The direction `d` (world) in the light's local axes (O, S × O, S): `d` rotated by the conjugate
// of the frame quaternion q = (u, w), d + w·t + (−u) × t with t = 2(−u) × d.
fn to_local(d: vec3<f32>, q: vec4<f32>) -> vec3<f32> {
    let u = -q.xyz;
    let t = 2.0 * cross(u, d);
    return d + q.w * t + cross(u, t);
}

// Texture coordinates of the unit direction whose local coordinates are `p` (p.z = cos θ) in the
// LDT layout polar-equidistant-v1: s = 0.5 + 0.5(θ/π)cos φ, t = 0.5 − 0.5(θ/π)sin φ, with φ
// measured from O towards O × S. cos φ and sin φ are the normalised projection of the direction
// onto the plane ⟂ S, so no atan2 is needed: (θ/π)·cos φ = (θ/π)·p.x/r with r = |p.xy| = sin θ,
// and −sin φ = p.y/r because p.y is measured on S × O = −(O × S). The radius needs θ itself:
// one acos is the only transcendental of the lookup.
fn ldt_st(p: vec3<f32>) -> vec2<f32> {
    let r = sqrt(p.x * p.x + p.y * p.y);
    let theta = acos(clamp(p.z, -1.0, 1.0));
    // On the axis itself φ is undefined: the centre whatever φ is along S, and along −S the
    // rim at φ = 0, as the CPU sampler reads it (atan2(0, 0) = 0).
    if r <= 1e-7 {
        return select(vec2<f32>(0.5), vec2<f32>(1.0, 0.5), p.z < 0.0);
    }
    return vec2<f32>(0.5) + (0.5 * theta * INV_PI / r) * p.xy;
}
