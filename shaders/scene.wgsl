// The scene pass: OBJ geometry lit by goniometric luminaires, in photometric units.
//
// Outputs two Rgba16Float attachments: location 0 holds the luminance leaving the surface towards
// the camera in cd/m², location 1 the direct illuminance arriving at the surface in lux (before the
// BRDF). Alpha is 1 where geometry was drawn and stays 0 (the clear value) elsewhere, which lets
// auto-exposure ignore the background.
//
// All lights live in one storage buffer and all Light Distribution Textures in one 2D texture
// array, so the number and kind of luminaires never changes the pipeline. The shading mode is a
// pipeline-overridable constant, so each mode gets its own specialised pipeline with no per-pixel
// branch on it.

// 0 = physical (Lambert + normalised Blinn–Phong), 1 = paper (the paper's Eq. 1), 2 = point
// (physical shading, LDT ignored).
override SHADING: u32 = 0u;

const PI: f32 = 3.14159265358979;
const INV_PI: f32 = 0.318309886183791;
// The largest finite half-precision value.
const F16_MAX: f32 = 65504.0;

struct Globals {
    view_proj: mat4x4<f32>,
    camera_pos: vec3<f32>,
    light_count: u32,
    // Ambient luminance in cd/m² of a white (ρ = 1) surface.
    ambient: f32,
    // 1 when the LDT array is single-channel (R16Float, every LDT monochrome): use red for all.
    mono: u32,
    _pad1: f32,
    _pad2: f32,
}

// One luminaire (48 bytes). It is kept small on purpose: on lavapipe, every component a fragment
// reads from this buffer costs a loop over the SIMD lanes, so the frame is one quaternion rather
// than three axes, and "off" is a negative layer rather than a flag of its own.
struct Light {
    position: vec3<f32>,
    // Layer of the LDT texture array: 0 holds ones (a light without an LDT), −1 = off.
    layer: i32,
    // Unit quaternion (x, y, z, w) turning the local axes (O, S × O, S) into world axes.
    frame: vec4<f32>,
    // candela_scale · intensity · white(cct): candela per channel for an LDT value of 1.
    colour: vec3<f32>,
    // cos θ beyond which every LDT texel the lookup could read is zero (−2: reaches everywhere).
    cos_reach: f32,
}

struct Material {
    kd: vec3<f32>,
    ns: f32,
    ks: vec3<f32>,
    _pad: f32,
}

@group(0) @binding(0) var<uniform> globals: Globals;
@group(0) @binding(1) var<storage, read> lights: array<Light>;
@group(0) @binding(2) var<storage, read> materials: array<Material>;
@group(0) @binding(3) var ldts: texture_2d_array<f32>;
@group(0) @binding(4) var ldt_sampler: sampler;

struct VsIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) material: u32,
}

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) @interpolate(flat) material: u32,
}

@vertex
fn vs_main(v: VsIn) -> VsOut {
    var out: VsOut;
    out.clip = globals.view_proj * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    out.material = v.material;
    return out;
}

struct FsOut {
    @location(0) luminance: vec4<f32>,
    @location(1) illuminance: vec4<f32>,
}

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

// What one light adds at a fragment: luminance towards the camera (cd/m²) and illuminance (lx).
struct Lit {
    lum: vec3<f32>,
    ill: vec3<f32>,
}

// The light `l` at surface point `world` with unit normal `n` (facing the camera), unit view
// vector `v` and material `m`.
fn shade(l: Light, world: vec3<f32>, n: vec3<f32>, v: vec3<f32>, m: Material) -> Lit {
    var out = Lit(vec3<f32>(0.0), vec3<f32>(0.0));
    if l.layer < 0 {
        return out;
    }
    let to_light = l.position - world;
    let d2 = dot(to_light, to_light);
    let dl = to_light * inverseSqrt(d2);
    let ndl = dot(n, dl);
    // A surface facing away from the light receives nothing: skip the texture fetch.
    if ndl <= 0.0 {
        return out;
    }
    var intensity = l.colour;
    if SHADING != 2u {
        let p = to_local(-dl, l.frame);
        // Outside the distribution's reach the lookup returns exactly zero (the CPU measured
        // the last non-zero texel): the light cannot reach this point, skip it.
        if p.z < l.cos_reach {
            return out;
        }
        let st = ldt_st(p);
        let t = textureSampleLevel(ldts, ldt_sampler, st, l.layer, 0.0);
        intensity *= select(t.rgb, t.rrr, globals.mono != 0u);
    }
    // E = I · cos ε / d², lux.
    let e = intensity * (ndl / d2);
    out.ill = e;
    if SHADING == 1u {
        // The paper's Eq. (1): Phong terms times the LDT sample over d².
        let r = reflect(-dl, n);
        let spec = pow(max(dot(r, v), 0.0), m.ns);
        out.lum = intensity / d2 * (m.kd * ndl + m.ks * spec);
    } else {
        // Lambert (ρ/π) plus energy-normalised Blinn–Phong ((n + 8)/(8π)), times E.
        let h = normalize(dl + v);
        let spec = (m.ns + 8.0) / (8.0 * PI) * pow(max(dot(n, h), 0.0), m.ns);
        out.lum = (m.kd * INV_PI + m.ks * spec) * e;
    }
    return out;
}

@fragment
fn fs_main(in: VsOut) -> FsOut {
    let m = materials[in.material];
    let v = normalize(globals.camera_pos - in.world);
    var n = normalize(in.normal);
    // Surfaces are two-sided: the side facing the camera is the lit one.
    if dot(n, v) < 0.0 {
        n = -n;
    }
    var lum = vec3<f32>(0.0);
    var ill = vec3<f32>(0.0);
    for (var i = 0u; i < globals.light_count; i++) {
        let lit = shade(lights[i], in.world, n, v, m);
        lum += lit.lum;
        ill += lit.ill;
    }
    lum += m.kd * globals.ambient;
    var out: FsOut;
    // Rgba16Float holds at most 65504; saturate there rather than store infinity (which the
    // tone curve would turn into NaN). That is 65504 cd/m² or lux, far above interior levels.
    out.luminance = vec4<f32>(min(lum, vec3<f32>(F16_MAX)), 1.0);
    out.illuminance = vec4<f32>(min(ill, vec3<f32>(F16_MAX)), 1.0);
    return out;
}
