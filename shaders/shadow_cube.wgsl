// Shadow maps as a depth cube-map array, where the adapter has cube-map arrays: the hardware
// picks the face and filters across face edges.

@group(GROUP_SHADOW) @binding(BINDING_SHADOW_MAPS) var shadow_maps: texture_depth_cube_array;
@group(GROUP_SHADOW) @binding(BINDING_SHADOW_SAMPLER) var shadow_sampler: sampler_comparison;

// The 2×2-filtered comparison of `reference` with cube `cube`'s depth in direction `v`.
fn shadow_compare(v: vec3<f32>, cube: i32, reference: f32) -> f32 {
    return textureSampleCompareLevel(shadow_maps, shadow_sampler, v, cube, reference);
}
