// Shadows in the forward pass: how much of a light reaches a point past the scene's geometry.
//
// Every shadowed light has a depth cube map (six tiles of the shadow atlas) that stores, per
// direction from the light, the distance to the nearest surface divided by the light's range
// (see shadow_depth.wgsl). A point is lit where its own distance, less a bias, is not beyond the
// stored one; the comparison sampler filters four such tests (2×2 PCF), so shadow edges are
// smooth over a texel. How the maps are stored and read (`shadow_compare`, `shadow_texel`) comes
// from the module before this one, shadow_atlas.wgsl.

// 0 = no shadows (the pipeline compiles without any lookup), 1 = shadowed lights are looked up.
override SHADOWS: u32 = 0u;

// The fraction of the light at `light` whose cube (atlas slot) is `cube` that reaches surface
// point `world` with unit normal `n` (facing the camera), `ndl` = n·dl > 0 for `dl` the unit
// direction to the light. Every face stores distance / range with one range for all lights
// (`scene.shadow_inv_range`), so a light's record needs nothing but its cube.
//
// Bias: a texel covers 2·d/size metres at distance d (size: this light's faces), so its stored depth stands for a patch of
// surface whose distance varies by about texel·tan ε across it (ε the angle of incidence). The
// lookup point moves one texel along the normal (normal offset), and the distance compared is
// shortened by texel·(1 + 2·tan ε) (slope-scaled), enough for the 2×2 filter's neighbours.
fn visibility(cube: i32, light: vec3<f32>, world: vec3<f32>, n: vec3<f32>, ndl: f32) -> f32 {
    let d = distance(world, light);
    let texel = shadow_texel(cube) * d;
    let tan_e = min(sqrt(max(1.0 - ndl * ndl, 0.0)) / ndl, 8.0);
    let p = world + n * texel;
    let v = p - light;
    let reference = (length(v) - texel * (1.0 + 2.0 * tan_e)) * scene.shadow_inv_range;
    return shadow_compare(v, cube, min(reference, 1.0));
}
