//! The WGSL modules and the one way they are composed.
//!
//! Each file under `shaders/` does one job: `common.wgsl` (constants, the view record),
//! `light.wgsl` (the light record, its frame, the LDT lookup), `cluster.wgsl` (which lights a
//! fragment shades: its cluster's list), `shadow.wgsl` (the shadow-map lookup;
//! `shadow_atlas.wgsl` before it says how the atlas is read),
//! `brdf.wgsl` (materials and the BRDFs), `area.wgsl` (a luminous opening near the luminaire
//! and its soft shadow), `forward.wgsl` (the lit pass's entry points), `face.wgsl` (the luminous
//! openings drawn with their luminance),
//! `shadow_depth.wgsl` (the shadow-map faces) and `tonemap.wgsl` (the display pass).
//! A pass's shader is their plain concatenation in a fixed order, after the binding slots
//! generated from [`crate::gpu::bindings`]: no preprocessor, no imports, so what the GPU compiles
//! is exactly the text [`forward`] and [`display`] return (naga validates both in a CPU test).
//! A module may use only what the modules before it define.

use crate::gpu::bindings::wgsl_slots;

/// `shaders/common.wgsl`.
pub const COMMON: &str = include_str!("../shaders/common.wgsl");
/// `shaders/light.wgsl`.
pub const LIGHT: &str = include_str!("../shaders/light.wgsl");
/// `shaders/cluster.wgsl`.
pub const CLUSTER: &str = include_str!("../shaders/cluster.wgsl");
/// `shaders/shadow.wgsl`.
pub const SHADOW: &str = include_str!("../shaders/shadow.wgsl");
/// `shaders/shadow_atlas.wgsl`.
pub const SHADOW_ATLAS: &str = include_str!("../shaders/shadow_atlas.wgsl");
/// `shaders/shadow_depth.wgsl`.
pub const SHADOW_DEPTH: &str = include_str!("../shaders/shadow_depth.wgsl");
/// `shaders/area.wgsl`.
pub const AREA: &str = include_str!("../shaders/area.wgsl");
/// `shaders/brdf.wgsl`.
pub const BRDF: &str = include_str!("../shaders/brdf.wgsl");
/// `shaders/forward.wgsl`.
pub const FORWARD: &str = include_str!("../shaders/forward.wgsl");
/// `shaders/face.wgsl`.
pub const FACE: &str = include_str!("../shaders/face.wgsl");
/// `shaders/tonemap.wgsl`.
pub const TONEMAP: &str = include_str!("../shaders/tonemap.wgsl");

/// The modules of the forward pass, in composition order.
pub const FORWARD_MODULES: [(&str, &str); 9] = [
    ("common.wgsl", COMMON),
    ("light.wgsl", LIGHT),
    ("cluster.wgsl", CLUSTER),
    ("shadow_atlas.wgsl", SHADOW_ATLAS),
    ("shadow.wgsl", SHADOW),
    ("brdf.wgsl", BRDF),
    ("area.wgsl", AREA),
    ("forward.wgsl", FORWARD),
    ("face.wgsl", FACE),
];
/// The modules of the shadow-depth pass, in composition order.
pub const SHADOW_DEPTH_MODULES: [(&str, &str); 3] = [
    ("common.wgsl", COMMON),
    ("brdf.wgsl", BRDF),
    ("shadow_depth.wgsl", SHADOW_DEPTH),
];
/// The modules of the display pass, in composition order.
pub const DISPLAY_MODULES: [(&str, &str); 1] = [("tonemap.wgsl", TONEMAP)];

fn compose(modules: &[(&str, &str)]) -> String {
    let mut s = wgsl_slots();
    for (name, text) in modules {
        s.push_str(&format!("\n// ---- shaders/{name} ----\n"));
        s.push_str(text);
    }
    s
}

/// The forward pass's shader, composed.
pub fn forward() -> String {
    compose(&FORWARD_MODULES)
}

/// The shadow-depth pass's shader, composed.
pub fn shadow_depth() -> String {
    compose(&SHADOW_DEPTH_MODULES)
}

/// The display pass's shader, composed.
pub fn display() -> String {
    compose(&DISPLAY_MODULES)
}

/// The size of the WGSL struct `name` in the composed `wgsl` and the byte offset of each of its
/// members, as naga lays it out: the shader's own view of a record, independent of any Rust
/// struct (for tests).
#[cfg(test)]
pub(crate) fn struct_layout(wgsl: &str, name: &str) -> (usize, Vec<(String, usize)>) {
    let module = naga::front::wgsl::parse_str(wgsl).expect("the composed shader parses");
    // The WGSL front end lays structs out (member offsets and span) as WGSL requires.
    let (_, ty) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("no struct {name} in the shader"));
    let naga::TypeInner::Struct { members, span } = &ty.inner else {
        panic!("{name} is not a struct");
    };
    let members = members
        .iter()
        .map(|m| (m.name.clone().unwrap_or_default(), m.offset as usize))
        .collect();
    (*span as usize, members)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::clusters::ClusterParams;
    use crate::gpu::scene::SceneParams;
    use crate::gpu::views::ViewRecord;
    use crate::pass::display::DisplayParams;
    use gonio_scene::Material;

    /// `record_fields!(Type: a, b, c)`: `[("a", offset of a), …]` for [`assert_mirrors`].
    macro_rules! record_fields {
        ($t:ty: $($f:ident),* $(,)?) => {
            [$((stringify!($f), std::mem::offset_of!($t, $f))),*]
        };
    }

    /// Asserts that naga lays the struct `name` of the composed `wgsl` out as the Rust record
    /// it is uploaded from: the same size (so arrays of it share a stride), and every member not
    /// named `_…` (padding) at the offset `fields` gives it, none missing on either side.
    fn assert_mirrors(wgsl: &str, name: &str, size: usize, fields: &[(&str, usize)]) {
        let (span, members) = struct_layout(wgsl, name);
        assert_eq!(size, span, "size of {name} (Rust, WGSL)");
        let shader: Vec<(String, usize)> = members
            .into_iter()
            .filter(|(n, _)| !n.starts_with('_'))
            .collect();
        let rust: Vec<(String, usize)> = fields
            .iter()
            .filter(|(n, _)| !n.starts_with('_'))
            .map(|&(n, o)| (n.to_string(), o))
            .collect();
        assert_eq!(
            rust, shader,
            "members of {name}, (name, byte offset): Rust, WGSL"
        );
    }

    #[test]
    fn every_uniform_record_is_laid_out_as_the_shader_reads_it() {
        // The light records are checked through what `pack` writes (gpu/lights.rs).
        let view = record_fields!(ViewRecord: view_proj, position, ambient, inv_range);
        assert_mirrors(&forward(), "View", size_of::<ViewRecord>(), &view);
        let scene = record_fields!(SceneParams: light_count, mono, shadow_inv_range);
        assert_mirrors(&forward(), "SceneParams", size_of::<SceneParams>(), &scene);
        let clusters = record_fields!(ClusterParams: view_proj, dims, enabled, z1, log_scale, tolerance, merge_lux);
        let size = size_of::<ClusterParams>();
        assert_mirrors(&forward(), "ClusterParams", size, &clusters);
        let material = record_fields!(Material: kd, ns, ks, texture, alpha_cutoff, _pad);
        assert_mirrors(&forward(), "Material", size_of::<Material>(), &material);
        let params = record_fields!(DisplayParams: exposure, mode, encode_srgb, band_count,
            log2_lux_min, log2_step, palette);
        assert_mirrors(&display(), "Params", size_of::<DisplayParams>(), &params);
    }
}
