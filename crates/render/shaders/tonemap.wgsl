// The display pass: HDR luminance (cd/m²) → exposure → filmic tone curve → sRGB, or illuminance
// (lux) → a banded false-colour scale. Draws one full-screen triangle into any colour target, so
// the same pass serves offscreen PNG output and a window surface. Composed after the generated
// binding slots only (it shares nothing else with the forward pass).

const MAX_BANDS: u32 = 16u;

struct Params {
    // Multiplies cd/m² so that middle grey is 0.18.
    exposure: f32,
    // 0 = ACES fitted, 1 = AgX, 2 = false colour of illuminance.
    mode: u32,
    // 1 when the target format is not an *Srgb format and the shader must encode.
    encode_srgb: u32,
    // Number of false-colour bands (≤ MAX_BANDS).
    band_count: u32,
    // Lower edge of the first band, log2(lux).
    log2_lux_min: f32,
    // Width of one band in log2(lux).
    log2_step: f32,
    _pad0: f32,
    _pad1: f32,
    // palette[0] is for E below the first band; palette[k + 1] for band k.
    palette: array<vec4<f32>, 17>,
}

@group(GROUP_DISPLAY) @binding(BINDING_DISPLAY_PARAMS) var<uniform> params: Params;
@group(GROUP_DISPLAY) @binding(BINDING_DISPLAY_LUMINANCE) var hdr: texture_2d<f32>;
@group(GROUP_DISPLAY) @binding(BINDING_DISPLAY_ILLUMINANCE) var lux: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    // A triangle covering the whole viewport: (−1, −1), (3, −1), (−1, 3).
    let x = f32((i << 1u) & 2u) * 2.0 - 1.0;
    let y = f32(i & 2u) * 2.0 - 1.0;
    return vec4<f32>(x, y, 0.0, 1.0);
}

// Stephen Hill's fit of the ACES RRT + ODT (sRGB primaries in and out).
fn aces_fitted(c: vec3<f32>) -> vec3<f32> {
    // Rows as in the reference implementation; WGSL matrices are column-major, hence the transpose.
    let input = transpose(mat3x3<f32>(
        0.59719, 0.35458, 0.04823,
        0.07600, 0.90834, 0.01566,
        0.02840, 0.13383, 0.83777,
    ));
    let output = transpose(mat3x3<f32>(
        1.60475, -0.53108, -0.07367,
        -0.10208, 1.10813, -0.00605,
        -0.00327, -0.07276, 1.07602,
    ));
    let v = input * c;
    let a = v * (v + 0.0245786) - 0.000090537;
    let b = v * (0.983729 * v + 0.4329510) + 0.238081;
    return clamp(output * (a / b), vec3<f32>(0.0), vec3<f32>(1.0));
}

// AgX (Troy Sobotka) with the widely used 6th-order polynomial fit of its contrast curve;
// returns linear sRGB.
fn agx(c: vec3<f32>) -> vec3<f32> {
    let inset = mat3x3<f32>(
        0.842479062253094, 0.0423282422610123, 0.0423756549057051,
        0.0784335999999992, 0.878468636469772, 0.0784336,
        0.0792237451477643, 0.0791661274605434, 0.879142973793104,
    );
    let outset = mat3x3<f32>(
        1.19687900512017, -0.0528968517574562, -0.0529716355144438,
        -0.0980208811401368, 1.15190312990417, -0.0980434501171241,
        -0.0990297440797205, -0.0989611768448433, 1.15107367264116,
    );
    let min_ev = -12.47393;
    let max_ev = 4.026069;
    var v = inset * max(c, vec3<f32>(1e-10));
    v = clamp(log2(v), vec3<f32>(min_ev), vec3<f32>(max_ev));
    v = (v - min_ev) / (max_ev - min_ev);
    let x2 = v * v;
    let x4 = x2 * x2;
    v = 15.5 * x4 * x2 - 40.14 * x4 * v + 31.96 * x4 - 6.868 * x2 * v + 0.4298 * x2 + 0.1191 * v - 0.00232;
    v = outset * v;
    // The curve's output is display-encoded with a 2.2 power; return linear light.
    return pow(clamp(v, vec3<f32>(0.0), vec3<f32>(1.0)), vec3<f32>(2.2));
}

fn srgb_encode(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

@fragment
fn fs_main(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(floor(pos.xy));
    var rgb: vec3<f32>;
    if params.mode == 2u {
        let e = textureLoad(lux, p, 0);
        // Photometric illuminance: the Rec.709 luminance of the per-channel E.
        let y = dot(e.rgb, vec3<f32>(0.2126, 0.7152, 0.0722));
        var k = 0u;
        if e.a > 0.0 && y > 0.0 {
            let band = floor((log2(y) - params.log2_lux_min) / params.log2_step);
            if band >= 0.0 {
                k = min(u32(band), params.band_count - 1u) + 1u;
            }
        }
        rgb = params.palette[min(k, MAX_BANDS)].rgb;
    } else {
        let l = textureLoad(hdr, p, 0).rgb * params.exposure;
        if params.mode == 1u {
            rgb = agx(l);
        } else {
            rgb = aces_fitted(l);
        }
    }
    if params.encode_srgb == 1u {
        rgb = srgb_encode(rgb);
    }
    return vec4<f32>(rgb, 1.0);
}
