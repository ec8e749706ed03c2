// The forward (lit) pass: OBJ geometry lit by goniometric luminaires, in photometric units.
//
// Outputs two Rgba16Float attachments: location 0 holds the luminance leaving the surface towards
// the camera in cd/m², location 1 the illuminance arriving at the surface in lux (before the
// BRDF): direct, plus the indirect irradiance the caller gave (interreflections; zero when none).
// Alpha is 1 where geometry was drawn and stays 0 (the clear value) elsewhere, which lets
// auto-exposure ignore the background.
//
// The shading mode and whether shadows are looked up are pipeline-overridable constants, so each
// combination gets its own specialised pipeline with no per-pixel branch on them.

// 0 = physical (Lambert + normalised Blinn–Phong), 1 = paper (the paper's Eq. 1), 2 = point
// (physical shading, LDT ignored). Set from the Rust `Shading` enum.
override SHADING: u32 = 0u;
// AREA (whether luminous openings are area sources) is declared in area.wgsl.
// 0 = every fragment shades every light without finding its cluster (the CPU's lists would
// save next to nothing, see ClusterStats::every_light), 1 = the cluster's list.
override CLUSTERED: u32 = 1u;
// 0 = no material has a texture (no texel sampled), 1 = materials may have one.
override TEXTURED: u32 = 1u;
// 0 = no light map (no indirect light read), 1 = the light map's interreflections.
override INDIRECT: u32 = 1u;

struct VsIn {
    @builtin(vertex_index) index: u32,
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) material: u32,
    @location(3) tex: vec2<f32>,
}

// Interreflections (plain data from the caller, gonio-radiosity's vertex radiosity; zeros for
// direct light only): the indirect irradiance (lux, RGB) at the points of a grid cut into each
// triangle, P(i, j) = a + (i/n)(b − a) + (j/n)(c − a), interpolated across each grid cell, so
// the bounce light is smooth without drawing the grid's n² triangles (see gpu/indirect.rs).
// `light_map` holds grid point (i, j) of a triangle at texel (x + i, y + j) of the triangle's
// square, layer 0 for the side the vertex normals point to and 1 for the other;
// `indirect_map` per triangle its square (x | y << 16) and n (0 = no interreflections).
@group(GROUP_SCENE) @binding(BINDING_INDIRECT) var light_map: texture_2d_array<f32>;
@group(GROUP_SCENE) @binding(BINDING_INDIRECT_MAP) var<storage, read> indirect_map: array<vec2<u32>>;

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) @interpolate(flat) material: u32,
    // The triangle's light-map square and n (the mesh is drawn unshared when it has a map:
    // vertex 3t + k is corner k of triangle t), and the barycentrics (u, v) of b and c.
    @location(3) @interpolate(flat) cell: vec3<u32>,
    @location(4) uv: vec2<f32>,
    // The material's texture coordinates.
    @location(5) tex: vec2<f32>,
}

@vertex
fn vs_main(v: VsIn) -> VsOut {
    var out: VsOut;
    out.clip = view.view_proj * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    out.material = v.material;
    out.tex = v.tex;
    let h = indirect_map[v.index / 3u];
    out.cell = vec3<u32>(h.x & 0xFFFFu, h.x >> 16u, h.y);
    let corner = v.index % 3u;
    out.uv = vec2<f32>(f32(corner == 1u), f32(corner == 2u));
    return out;
}

// The indirect irradiance at barycentrics `uv` of the triangle whose square and n are `cell`,
// on its `side` (0 = the side the vertex normals point to): the three grid points of its cell,
// linearly interpolated.
fn indirect_at(cell: vec3<u32>, uv: vec2<f32>, side: u32) -> vec3<f32> {
    let n = cell.z;
    if n == 0u {
        return vec3<f32>(0.0);
    }
    let nf = f32(n);
    let x = clamp(uv.x, 0.0, 1.0) * nf;
    let y = clamp(uv.y, 0.0, 1.0) * nf;
    let i = min(u32(x), n - 1u);
    let j = min(u32(y), n - 1u - i);
    let fu = x - f32(i);
    let fv = y - f32(j);
    // Cell (i, j) holds a lower triangle (i, j), (i + 1, j), (i, j + 1) and, off the edge, an
    // upper one (i + 1, j + 1), (i + 1, j), (i, j + 1).
    let upper = fu + fv > 1.0 && i + j + 2u <= n;
    let o = vec2<i32>(cell.xy) + vec2<i32>(i32(i), i32(j));
    var p0 = o;
    var w = vec3<f32>(1.0 - fu - fv, fu, fv);
    if upper {
        p0 = o + vec2<i32>(1, 1);
        w = vec3<f32>(fu + fv - 1.0, 1.0 - fv, 1.0 - fu);
    }
    w = clamp(w, vec3<f32>(0.0), vec3<f32>(1.0));
    let e0 = textureLoad(light_map, p0, side, 0).rgb;
    let e1 = textureLoad(light_map, o + vec2<i32>(1, 0), side, 0).rgb;
    let e2 = textureLoad(light_map, o + vec2<i32>(0, 1), side, 0).rgb;
    return w.x * e0 + w.y * e1 + w.z * e2;
}

struct FsOut {
    @location(0) luminance: vec4<f32>,
    @location(1) illuminance: vec4<f32>,
}

// What one light adds at a fragment: luminance towards the camera (cd/m²) and illuminance (lx).
struct Lit {
    lum: vec3<f32>,
    ill: vec3<f32>,
}

// The light `light` at surface point `world` with unit normal `n` (facing the camera), unit view
// vector `v` and material `m`.
fn shade(light: Light, world: vec3<f32>, n: vec3<f32>, v: vec3<f32>, m: Material) -> Lit {
    var out = Lit(vec3<f32>(0.0), vec3<f32>(0.0));
    if light.layer < 0 {
        return out;
    }
    // Unpack the texture layer and the shadow cube (see `Light` in light.wgsl).
    var l = light;
    l.layer = light.layer & 0xFFF;
    let cube = (light.layer >> 12u) - 1;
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
        intensity *= select(t.rgb, t.rrr, scene.mono != 0u);
        // Inside the reach but where the distribution is dark (beside a spot's beam): nothing
        // to shade, and no shadow lookup to pay for.
        if all(intensity == vec3<f32>(0.0)) {
            return out;
        }
    }
    if SHADOWS != 0u && cube >= 0 {
        intensity *= visibility(cube, l.position, world, n, ndl);
    }
    // E = I · cos ε / d², lux.
    let e = intensity * (ndl / d2);
    out.ill = e;
    if SHADING == 1u {
        out.lum = intensity / d2 * brdf_paper(m, n, dl, v, ndl);
    } else {
        out.lum = brdf_physical(m, n, dl, v) * e;
    }
    return out;
}

// The light of the list `range` (see `cluster_range`) at `world`: each entry's light times
// its scale (1 in exact lists; every light, in index order, for ALL_LIGHTS). Where the list is
// a cut that is not fine enough for what it gathered (`cut_is_fine`), every light instead,
// exactly. Lights nearer than five sizes of their opening are not shaded here but listed in
// `near_lights` for `gather_near`.
//
// One loop for both: a fragment whose cut fails starts again over every light. lavapipe runs
// a loop until its last lane leaves, plus one pass with every lane masked off, and runs an
// `if` whether a lane takes it or not: a second loop for the fallback cost every fragment a
// masked light (a shadowed frame 5 % more) where no fragment needed it.
fn gather(range: vec4<u32>, world: vec3<f32>, n: vec3<f32>, v: vec3<f32>, m: Material) -> Lit {
    var sum = Lit(vec3<f32>(0.0), vec3<f32>(0.0));
    near_count = 0u;
    var every = range.y == ALL_LIGHTS;
    var count = select(range.y, scene.light_count, every);
    let stride = select(1u, 2u, clusters.tolerance > 0.0);
    var k = 0u;
    loop {
        if k >= count {
            if every || cut_is_fine(range, sum.ill) {
                break;
            }
            every = true;
            count = scene.light_count;
            k = 0u;
            sum = Lit(vec3<f32>(0.0), vec3<f32>(0.0));
            near_count = 0u;
            continue;
        }
        var i = k;
        var scale = 1.0;
        if !every {
            let at = range.x + k * stride;
            i = cluster_lights[at];
            if stride == 2u {
                scale = bitcast<f32>(cluster_lights[at + 1u]);
            }
        }
        k += 1u;
        let light = lights[i];
        if SHADING == 0u && AREA != 0u && light.layer >= 0 && near_count < AREA_MAX_NEAR {
            if area_near(light, world) {
                near_lights[near_count] = vec2<u32>(i, bitcast<u32>(scale));
                near_count += 1u;
                continue;
            }
        }
        let lit = shade(light, world, n, v, m);
        sum.lum += scale * lit.lum;
        sum.ill += scale * lit.ill;
    }
    return sum;
}

// The lights `gather` listed in `near_lights` at `world` (unit normal `n`, towards the camera
// `v`, material `m`), each as an area source, times its scale.
fn gather_near(world: vec3<f32>, n: vec3<f32>, v: vec3<f32>, m: Material) -> Lit {
    var sum = Lit(vec3<f32>(0.0), vec3<f32>(0.0));
    for (var k = 0u; k < near_count; k++) {
        let entry = near_lights[k];
        // Unpack the texture layer and the shadow cube (see `Light` in light.wgsl).
        var l = lights[entry.x];
        let cube = (l.layer >> 12u) - 1;
        l.layer = l.layer & 0xFFF;
        let cells = area_cells(l.opening, to_local(world - l.position, l.frame));
        let a = area_light(l, cube, world, n, cells);
        let scale = bitcast<f32>(entry.y);
        sum.lum += scale * brdf_physical(m, n, a.dir, v) * a.ill;
        sum.ill += scale * a.ill;
    }
    return sum;
}

@fragment
fn fs_main(in: VsOut) -> FsOut {
    var m = materials[in.material];
    // Diffuse reflectance = factor × texel (the texel sRGB-decoded by the texture's format).
    // lavapipe samples whether a material has a texture or not: a scene without any is drawn
    // with TEXTURED = 0.
    var t = vec4<f32>(1.0);
    if TEXTURED != 0u {
        t = texel(m, in.tex);
    }
    if t.a < m.alpha_cutoff {
        discard;
    }
    m.kd *= t.rgb;
    let v = normalize(view.position - in.world);
    var n = normalize(in.normal);
    // Surfaces are two-sided: the side facing the camera is the lit one.
    let back = dot(n, v) < 0.0;
    if back {
        n = -n;
    }
    // The pixel, for the soft shadows' fixed pattern (area.wgsl).
    frag_xy = in.clip.xy;
    // Only the lights of this fragment's cluster (see cluster.wgsl); every light where the
    // cluster says so, or where its cut through the light tree is not fine enough here.
    var range = vec4<u32>(0u, ALL_LIGHTS, 0u, 0u);
    if CLUSTERED != 0u {
        range = cluster_range(in.world);
    }
    var lit = gather(range, in.world, n, v, m);
    // The area sources near this fragment, after the loop: lavapipe runs a branch's code for
    // every lane whether any takes it or not, so inside the loop the area code would cost every
    // light at every pixel; here it costs one pass per pixel. Only triangles near an opening
    // are drawn with this code at all (AREA = 1, gpu/near.rs).
    if SHADING == 0u && AREA != 0u {
        let near = gather_near(in.world, n, v, m);
        lit.lum += near.lum;
        lit.ill += near.ill;
    }
    var lum = lit.lum;
    var ill = lit.ill;
    // Interreflections: a diffuse surface reflects ρ/π of the irradiance as luminance.
    // (Read at every pixel on lavapipe, where a triangle has cuts or not: a scene without a
    // light map is drawn with INDIRECT = 0.)
    var e_indirect = vec3<f32>(0.0);
    if INDIRECT != 0u {
        e_indirect = indirect_at(in.cell, in.uv, u32(back));
    }
    lum += m.kd * INV_PI * e_indirect;
    ill += e_indirect;
    lum += m.kd * view.ambient;
    var out: FsOut;
    // Rgba16Float holds at most 65504; saturate there rather than store infinity (which the
    // tone curve would turn into NaN). That is 65504 cd/m² or lux, far above interior levels.
    out.luminance = vec4<f32>(min(lum, vec3<f32>(F16_MAX)), 1.0);
    out.illuminance = vec4<f32>(min(ill, vec3<f32>(F16_MAX)), 1.0);
    return out;
}
