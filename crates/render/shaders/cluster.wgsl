// Clustered light lists: which lights a fragment shades.
//
// The CPU cuts the frustum of one view into clusters (tiles of the image × exponential depth
// slices) and lists, per cluster, the lights that can add anything there; the lights it leaves
// out of a cluster add less than the scene's `cull_lux` together at any point of it (see
// crates/render/src/gpu/clusters/mod.rs). With a relative tolerance the list is a cut through
// the light tree instead: each entry a representative light and the scale that makes it carry
// its node's intensity, and the range says how much the merged entries may err. A fragment
// finds its cluster with the matrix the lists were made for, so any view reads a list only
// inside that list's own cluster; everywhere else (clustering off, behind, beside or beyond
// that frustum, a list that did not fit) it shades every light rather than lose one.

struct ClusterParams {
    // The view-projection the lists were made for (row 3 gives the depth w).
    view_proj: mat4x4<f32>,
    // Tiles across, tiles up, depth slices.
    dims: vec3<u32>,
    // 0: every fragment shades every light.
    enabled: u32,
    // Slice 0 is depths 0..z1; slice k ≥ 1 begins at z1 · e^((k − 1) / log_scale).
    z1: f32,
    log_scale: f32,
    // The relative tolerance f, or 0. With f > 0 a list is two words per entry: the light's
    // index and the bits of its f32 scale; a fragment whose cut errs by more than f × what it
    // gathered (plus merge_lux) shades every light instead (see `cut_is_fine`).
    tolerance: f32,
    // The absolute part of the error the merged entries may make, lux.
    merge_lux: f32,
}

// The count of a range that stands for every light.
const ALL_LIGHTS: u32 = 0xFFFFFFFFu;

@group(GROUP_SCENE) @binding(BINDING_CLUSTER_PARAMS) var<uniform> clusters: ClusterParams;
// Per cluster (index (slice · tiles up + tile y) · tiles across + tile x, tile y from the
// bottom): the offset of its list in `cluster_lights` (in words), its length (in entries) or
// ALL_LIGHTS, the bits of the f32 error bound ε of its merged entries (0: exact) and padding.
@group(GROUP_SCENE) @binding(BINDING_CLUSTERS) var<storage, read> cluster_ranges: array<vec4<u32>>;
@group(GROUP_SCENE) @binding(BINDING_CLUSTER_LIGHTS) var<storage, read> cluster_lights: array<u32>;

// The lights to shade at `world`: (offset, count, ε, 0) of its cluster's list in
// `cluster_lights`, or count ALL_LIGHTS for every light.
fn cluster_range(world: vec3<f32>) -> vec4<u32> {
    let every = vec4<u32>(0u, ALL_LIGHTS, 0u, 0u);
    if clusters.enabled == 0u {
        return every;
    }
    let c = clusters.view_proj * vec4<f32>(world, 1.0);
    // Behind the eye (or NaN): not in any cluster.
    if !(c.w > 0.0) {
        return every;
    }
    let ndc = c.xy / c.w;
    if !all(abs(ndc) <= vec2<f32>(1.0)) {
        return every;
    }
    let dims = clusters.dims;
    let tile = min(vec2<u32>((ndc * 0.5 + 0.5) * vec2<f32>(dims.xy)), dims.xy - 1u);
    var slice = 0u;
    if c.w >= clusters.z1 {
        let s = 1.0 + floor(log(c.w / clusters.z1) * clusters.log_scale);
        // Beyond the last slice: past the scene's box as seen from that view.
        if !(s < f32(dims.z)) {
            return every;
        }
        slice = u32(s);
    }
    return cluster_ranges[(slice * dims.y + tile.y) * dims.x + tile.x];
}

// Whether a cut whose merged entries err by at most `range`'s ε is fine enough for a fragment
// that gathered `ill` lux from it: the exact lux E of the same lights is at least the least
// channel of `ill` less ε, so ε (1 + f) ≤ f · that + merge_lux means the merged entries err by
// at most f E + merge_lux. Exact lists (ε = 0) always are.
fn cut_is_fine(range: vec4<u32>, ill: vec3<f32>) -> bool {
    let err = bitcast<f32>(range.z);
    let f = clusters.tolerance;
    return err <= 0.0 || err * (1.0 + f) <= f * min(ill.r, min(ill.g, ill.b)) + clusters.merge_lux;
}
