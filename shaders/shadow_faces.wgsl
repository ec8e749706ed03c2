// Shadow maps as a 2D array of faces (six layers per cube), for adapters without cube-map
// arrays: the face and its (s, t) are chosen here exactly as a cube-map lookup chooses them
// (Vulkan's face-selection table), so the same faces serve both paths. The filter does not
// cross face edges here; it clamps at them.

@group(GROUP_SHADOW) @binding(BINDING_SHADOW_MAPS) var shadow_maps: texture_depth_2d_array;
@group(GROUP_SHADOW) @binding(BINDING_SHADOW_SAMPLER) var shadow_sampler: sampler_comparison;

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

// The 2×2-filtered comparison of `reference` with cube `cube`'s depth in direction `v`.
fn shadow_compare(v: vec3<f32>, cube: i32, reference: f32) -> f32 {
    let f = cube_face(v);
    return textureSampleCompareLevel(
        shadow_maps,
        shadow_sampler,
        f.xy,
        cube * 6 + i32(f.z),
        reference,
    );
}
