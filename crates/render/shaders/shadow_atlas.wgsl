// Shadow maps as tiles of one atlas (a 2D array of square pages; see gpu/shadows.rs): a light's
// cube is six square tiles, each light at its own size. The face and its (s, t) are chosen here
// exactly as a cube-map lookup chooses them (Vulkan's face-selection table); the cube's record
// says where its tiles lie. The 2×2 filter is clamped to the tile, so it never reads a
// neighbour's texels (it does not cross face edges: it clamps at them).
//
// One u32 per cube, not a record per face: on lavapipe every component a fragment reads from a
// storage buffer costs a loop over the SIMD lanes, and the face differs from lane to lane, so
// reading a vec4 per face made a shadowed frame cost 1.6× an unshadowed one (1.4× without the
// reads). The tiles are where the plan puts them (plan.rs): face f of a cube whose faces are
// 2^s texels wide is tile i + f, counting tiles of that size in Morton order within a page and
// page after page, so its place is a few shifts away.

@group(GROUP_SHADOW) @binding(BINDING_SHADOW_MAPS) var shadow_atlas: texture_depth_2d_array;
@group(GROUP_SHADOW) @binding(BINDING_SHADOW_SAMPLER) var shadow_sampler: sampler_comparison;
// One record per shadowed light (its slot k): s = log2 of its faces' side in the top 4 bits,
// and i, the index of its first face's tile among tiles of that size, in the low 28.
@group(GROUP_SHADOW) @binding(BINDING_SHADOW_FACES) var<storage, read> shadow_cubes: array<u32>;

// The even bits of `m`, packed: x of Morton index m (y is that of m >> 1).
fn morton_even(m: u32) -> u32 {
    var v = m & 0x55555555u;
    v = (v | (v >> 1u)) & 0x33333333u;
    v = (v | (v >> 2u)) & 0x0F0F0F0Fu;
    v = (v | (v >> 4u)) & 0x00FF00FFu;
    return (v | (v >> 8u)) & 0x0000FFFFu;
}

// Where face `face` of the cube with record `rec` lies: (u₀, v₀, size) as fractions of a page,
// and its page (array layer).
fn shadow_tile(rec: u32, face: u32) -> vec4<f32> {
    let log_size = rec >> 28u;
    let page = textureDimensions(shadow_atlas).x;
    // log2 of the tiles of this size on a page (pages and faces are powers of two).
    let per_page = 2u * (countTrailingZeros(page) - log_size);
    let t = (rec & 0x0FFFFFFFu) + face;
    let m = t & ((1u << per_page) - 1u);
    let tile = vec2<f32>(vec2<u32>(morton_even(m), morton_even(m >> 1u)) << vec2<u32>(log_size));
    let inv_page = 1.0 / f32(page);
    return vec4<f32>(tile * inv_page, f32(1u << log_size) * inv_page, f32(t >> per_page));
}

// (s, t, face) of direction `v`. Selects, not branches: lavapipe runs every branch for every
// lane, so six returns cost six faces' arithmetic; these cost one (the same arithmetic, bit for
// bit: s = ½(1 + sc/ma), t = ½(1 + tc/ma) with the table's signs).
fn cube_face(v: vec3<f32>) -> vec3<f32> {
    let a = abs(v);
    let x_major = a.x >= a.y && a.x >= a.z;
    let y_major = !x_major && a.y >= a.z;
    let pos = v > vec3<f32>(0.0);
    let ma = select(select(a.z, a.y, y_major), a.x, x_major);
    let sc_x = select(v.z, -v.z, pos.x);
    let sc_z = select(-v.x, v.x, pos.z);
    let sc = select(select(sc_z, v.x, y_major), sc_x, x_major);
    let tc = select(-v.y, select(-v.z, v.z, pos.y), y_major);
    let face_x = select(1.0, 0.0, pos.x);
    let face_y = select(3.0, 2.0, pos.y);
    let face_z = select(5.0, 4.0, pos.z);
    let face = select(select(face_z, face_y, y_major), face_x, x_major);
    return vec3<f32>(0.5 * (1.0 + sc / ma), 0.5 * (1.0 + tc / ma), face);
}

// The angular size of a texel of slot `cube`'s faces, 2 / (face size): a face spans 90°, 2
// units at unit distance.
fn shadow_texel(cube: i32) -> f32 {
    return 2.0 / f32(1u << (shadow_cubes[cube] >> 28u));
}

// The 2×2-filtered comparison of `reference` with slot `cube`'s depth in direction `v`.
fn shadow_compare(v: vec3<f32>, cube: i32, reference: f32) -> f32 {
    let f = cube_face(v);
    return shadow_compare_at(f, shadow_tile(shadow_cubes[cube], u32(f.z)), reference);
}

// The same at (s, t, face) `f` of the tile `r` (as `shadow_tile` gives it: a caller that looks
// up many directions finds a face's tile once).
fn shadow_compare_at(f: vec3<f32>, r: vec4<f32>, reference: f32) -> f32 {
    // Half a texel inside the tile's edge: the filter's footprint stays within the tile.
    let half = 0.5 / f32(textureDimensions(shadow_atlas).x);
    let uv = clamp(r.xy + f.xy * r.z, r.xy + vec2<f32>(half), r.xy + vec2<f32>(r.z - half));
    return textureSampleCompareLevel(shadow_atlas, shadow_sampler, uv, i32(r.w), reference);
}
