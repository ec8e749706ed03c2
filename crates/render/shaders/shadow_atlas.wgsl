// Shadow maps as tiles of one atlas (a 2D array of square pages; see gpu/shadows.rs): a light's
// cube is six square tiles, each light at its own size. The face and its (s, t) are chosen here
// exactly as a cube-map lookup chooses them (Vulkan's face-selection table); the face's record
// says where its tile lies. The 2×2 filter is clamped to the tile, so it never reads a
// neighbour's texels (it does not cross face edges: it clamps at them).

@group(GROUP_SHADOW) @binding(BINDING_SHADOW_MAPS) var shadow_atlas: texture_depth_2d_array;
@group(GROUP_SHADOW) @binding(BINDING_SHADOW_SAMPLER) var shadow_sampler: sampler_comparison;
// Six records per shadowed light (its slot k at 6k + face): (u₀, v₀, size, page), the tile's
// corner and side as fractions of a page, and its array layer.
@group(GROUP_SHADOW) @binding(BINDING_SHADOW_FACES) var<storage, read> shadow_faces: array<vec4<f32>>;

// (s, t, face) of direction `v`.
fn cube_face(v: vec3<f32>) -> vec3<f32> {
    let a = abs(v);
    if a.x >= a.y && a.x >= a.z {
        if v.x > 0.0 {
            return vec3<f32>(0.5 * (1.0 - v.z / a.x), 0.5 * (1.0 - v.y / a.x), 0.0);
        }
        return vec3<f32>(0.5 * (1.0 + v.z / a.x), 0.5 * (1.0 - v.y / a.x), 1.0);
    }
    if a.y >= a.z {
        if v.y > 0.0 {
            return vec3<f32>(0.5 * (1.0 + v.x / a.y), 0.5 * (1.0 + v.z / a.y), 2.0);
        }
        return vec3<f32>(0.5 * (1.0 + v.x / a.y), 0.5 * (1.0 - v.z / a.y), 3.0);
    }
    if v.z > 0.0 {
        return vec3<f32>(0.5 * (1.0 + v.x / a.z), 0.5 * (1.0 - v.y / a.z), 4.0);
    }
    return vec3<f32>(0.5 * (1.0 - v.x / a.z), 0.5 * (1.0 - v.y / a.z), 5.0);
}

// The angular size of a texel of slot `cube`'s faces, 2 / (face size): a face spans 90°, 2
// units at unit distance.
fn shadow_texel(cube: i32) -> f32 {
    let page = f32(textureDimensions(shadow_atlas).x);
    return 2.0 / (shadow_faces[cube * 6].z * page);
}

// The 2×2-filtered comparison of `reference` with slot `cube`'s depth in direction `v`.
fn shadow_compare(v: vec3<f32>, cube: i32, reference: f32) -> f32 {
    let f = cube_face(v);
    return shadow_compare_at(f, shadow_faces[cube * 6 + i32(f.z)], reference);
}

// The same at (s, t, face) `f` of the tile whose record is `r` (a caller that looks up many
// directions reads a face's record once: on lavapipe each storage read is a loop over lanes).
fn shadow_compare_at(f: vec3<f32>, r: vec4<f32>, reference: f32) -> f32 {
    // Half a texel inside the tile's edge: the filter's footprint stays within the tile.
    let half = 0.5 / f32(textureDimensions(shadow_atlas).x);
    let uv = clamp(r.xy + f.xy * r.z, r.xy + vec2<f32>(half), r.xy + vec2<f32>(r.z - half));
    return textureSampleCompareLevel(shadow_atlas, shadow_sampler, uv, i32(r.w), reference);
}
