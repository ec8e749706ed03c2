// Shared by every pass: constants and the view (camera) record.
//
// The composed modules are plain concatenations in a fixed order (see crates/render/src/shaders.rs):
// first the binding slots generated from crates/render/src/gpu/bindings.rs (GROUP_*, BINDING_*),
// then this file, then the pass's own modules. Nothing here may depend on a later module.

const PI: f32 = 3.14159265358979;
const INV_PI: f32 = 0.318309886183791;
// The largest finite half-precision value.
const F16_MAX: f32 = 65504.0;

// One view (96 bytes, one slot of the view buffer, bound with a dynamic offset), written before
// any pass is recorded, so several passes with different views share one submission: the camera
// of the forward pass, or one face of a light's shadow cube map.
struct View {
    view_proj: mat4x4<f32>,
    // Eye position, world metres (the light's position for a shadow face).
    position: vec3<f32>,
    // Ambient luminance in cd/m² of a white (ρ = 1) surface (forward pass only).
    ambient: f32,
    // 1 / the light's range in metres: a shadow face stores distance · inv_range as its depth.
    inv_range: f32,
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
}

@group(GROUP_VIEW) @binding(BINDING_VIEW) var<uniform> view: View;
