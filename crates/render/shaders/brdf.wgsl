// Surface reflection: the scene's materials and the two BRDFs.

struct Material {
    kd: vec3<f32>,
    ns: f32,
    ks: vec3<f32>,
    _pad: f32,
}

@group(GROUP_SCENE) @binding(BINDING_MATERIALS) var<storage, read> materials: array<Material>;

// Physical: Lambert (ρ/π) plus energy-normalised Blinn–Phong ((n + 8)/(8π)), per lux arriving
// from direction `dl` at a surface with normal `n` seen from `v`. Multiply by E for cd/m².
fn brdf_physical(m: Material, n: vec3<f32>, dl: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    let h = normalize(dl + v);
    let spec = (m.ns + 8.0) / (8.0 * PI) * pow(max(dot(n, h), 0.0), m.ns);
    return m.kd * INV_PI + m.ks * spec;
}

// The paper's Eq. (1): Phong terms (Kd·N·L + Ks·(R·V)^Ns), to be multiplied by I/d².
fn brdf_paper(m: Material, n: vec3<f32>, dl: vec3<f32>, v: vec3<f32>, ndl: f32) -> vec3<f32> {
    let r = reflect(-dl, n);
    let spec = pow(max(dot(r, v), 0.0), m.ns);
    return m.kd * ndl + m.ks * spec;
}
