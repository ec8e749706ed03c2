//! The bind-group plan: groups by how often they change, with named slots shared by Rust and WGSL.
//!
//! | group | changes when | slots |
//! |---|---|---|
//! | [`GROUP_VIEW`] = 0 | every pass (camera, later each shadow-map face) | the view record, dynamic offset |
//! | [`GROUP_SCENE`] = 1 | lights are edited | scene parameters, lights, materials, cluster lists, surface textures |
//! | [`GROUP_LDT`] = 2 | an LDT is swapped or the array is rebuilt | LDT array, its sampler |
//! | [`GROUP_SHADOW`] = 3 | the atlas is resized | depth atlas, comparison sampler, cube records |
//! | [`GROUP_DISPLAY`] = 0 | every display (its own pipeline) | parameters, luminance, illuminance |
//!
//! The constants below are the only place the numbers are written: [`wgsl_slots`] turns them
//! into WGSL `const`s that every composed shader starts with, and the layouts here use the same
//! constants, so Rust and WGSL cannot disagree about a slot.

/// The view (camera) group of every scene-space pass.
pub const GROUP_VIEW: u32 = 0;
/// Scene-wide data: parameters, lights, materials.
pub const GROUP_SCENE: u32 = 1;
/// The LDT texture array and its sampler.
pub const GROUP_LDT: u32 = 2;
/// The shadow maps of the forward pass.
pub const GROUP_SHADOW: u32 = 3;
/// The display pass's only group.
pub const GROUP_DISPLAY: u32 = 0;

/// The view record (`View` in `common.wgsl`), with a dynamic offset.
pub const BINDING_VIEW: u32 = 0;
/// `SceneParams` (light count, single-channel flag).
pub const BINDING_SCENE_PARAMS: u32 = 0;
/// The light records.
pub const BINDING_LIGHTS: u32 = 1;
/// The materials.
pub const BINDING_MATERIALS: u32 = 2;
/// The indirect irradiance's light map (layer 0 front, 1 back; read by the fragment stage).
pub const BINDING_INDIRECT: u32 = 3;
/// Per triangle its square of the light map and its cuts (read by the vertex stage).
pub const BINDING_INDIRECT_MAP: u32 = 4;
/// The cluster grid the light lists were made for (`ClusterParams`, see
/// [`clusters`](super::clusters)).
pub const BINDING_CLUSTER_PARAMS: u32 = 5;
/// Each cluster's (offset, count) in the light-index list.
pub const BINDING_CLUSTERS: u32 = 6;
/// The light-index lists of all clusters, one after another.
pub const BINDING_CLUSTER_LIGHTS: u32 = 7;
/// The materials' diffuse textures, one array (see [`surface`](super::surface)).
pub const BINDING_TEXTURES: u32 = 8;
/// Their trilinear (anisotropic where the adapter has it), repeating sampler.
pub const BINDING_TEXTURE_SAMPLER: u32 = 9;
/// The LDT texture array.
pub const BINDING_LDTS: u32 = 0;
/// The LDT array's bilinear sampler.
pub const BINDING_LDT_SAMPLER: u32 = 1;
/// The shadow atlas: the shadowed lights' cube faces as tiles of a 2D depth array.
pub const BINDING_SHADOW_MAPS: u32 = 0;
/// The comparison sampler of the shadow maps (hardware 2×2 PCF).
pub const BINDING_SHADOW_SAMPLER: u32 = 1;
/// Where each face's tile lies in the atlas.
pub const BINDING_SHADOW_FACES: u32 = 2;
/// The display parameters.
pub const BINDING_DISPLAY_PARAMS: u32 = 0;
/// The luminance attachment, read by the display pass.
pub const BINDING_DISPLAY_LUMINANCE: u32 = 1;
/// The illuminance attachment, read by the display pass.
pub const BINDING_DISPLAY_ILLUMINANCE: u32 = 2;

/// Every slot by its WGSL name.
const SLOTS: [(&str, u32); 24] = [
    ("GROUP_VIEW", GROUP_VIEW),
    ("GROUP_SCENE", GROUP_SCENE),
    ("GROUP_LDT", GROUP_LDT),
    ("GROUP_SHADOW", GROUP_SHADOW),
    ("BINDING_SHADOW_MAPS", BINDING_SHADOW_MAPS),
    ("BINDING_SHADOW_SAMPLER", BINDING_SHADOW_SAMPLER),
    ("BINDING_SHADOW_FACES", BINDING_SHADOW_FACES),
    ("GROUP_DISPLAY", GROUP_DISPLAY),
    ("BINDING_VIEW", BINDING_VIEW),
    ("BINDING_SCENE_PARAMS", BINDING_SCENE_PARAMS),
    ("BINDING_LIGHTS", BINDING_LIGHTS),
    ("BINDING_MATERIALS", BINDING_MATERIALS),
    ("BINDING_INDIRECT", BINDING_INDIRECT),
    ("BINDING_INDIRECT_MAP", BINDING_INDIRECT_MAP),
    ("BINDING_CLUSTER_PARAMS", BINDING_CLUSTER_PARAMS),
    ("BINDING_CLUSTERS", BINDING_CLUSTERS),
    ("BINDING_CLUSTER_LIGHTS", BINDING_CLUSTER_LIGHTS),
    ("BINDING_TEXTURES", BINDING_TEXTURES),
    ("BINDING_TEXTURE_SAMPLER", BINDING_TEXTURE_SAMPLER),
    ("BINDING_LDTS", BINDING_LDTS),
    ("BINDING_LDT_SAMPLER", BINDING_LDT_SAMPLER),
    ("BINDING_DISPLAY_PARAMS", BINDING_DISPLAY_PARAMS),
    ("BINDING_DISPLAY_LUMINANCE", BINDING_DISPLAY_LUMINANCE),
    ("BINDING_DISPLAY_ILLUMINANCE", BINDING_DISPLAY_ILLUMINANCE),
];

/// The slots as WGSL constants, the first lines of every composed shader.
pub fn wgsl_slots() -> String {
    let mut s = String::from("// Generated from crates/render/src/gpu/bindings.rs.\n");
    for (name, value) in SLOTS {
        s.push_str(&format!("const {name}: u32 = {value}u;\n"));
    }
    s
}

/// The bind-group layouts of all passes, made once per device.
pub(crate) struct Layouts {
    pub view: wgpu::BindGroupLayout,
    pub scene: wgpu::BindGroupLayout,
    pub ldt: wgpu::BindGroupLayout,
    pub shadow: wgpu::BindGroupLayout,
    pub display: wgpu::BindGroupLayout,
}

fn entry(
    binding: u32,
    visibility: wgpu::ShaderStages,
    ty: wgpu::BindingType,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty,
        count: None,
    }
}

fn buffer(ty: wgpu::BufferBindingType, dynamic: bool) -> wgpu::BindingType {
    wgpu::BindingType::Buffer {
        ty,
        has_dynamic_offset: dynamic,
        min_binding_size: None,
    }
}

fn texture(filterable: bool, dimension: wgpu::TextureViewDimension) -> wgpu::BindingType {
    wgpu::BindingType::Texture {
        sample_type: wgpu::TextureSampleType::Float { filterable },
        view_dimension: dimension,
        multisampled: false,
    }
}

impl Layouts {
    /// The layouts on `device`.
    pub fn new(device: &wgpu::Device) -> Layouts {
        let vf = wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT;
        let fs = wgpu::ShaderStages::FRAGMENT;
        let uniform = wgpu::BufferBindingType::Uniform;
        let storage = wgpu::BufferBindingType::Storage { read_only: true };
        let layout = |label, entries: &[wgpu::BindGroupLayoutEntry]| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some(label),
                entries,
            })
        };
        Layouts {
            view: layout("view", &[entry(BINDING_VIEW, vf, buffer(uniform, true))]),
            scene: layout(
                "scene",
                &[
                    entry(BINDING_SCENE_PARAMS, fs, buffer(uniform, false)),
                    // The vertex stage too: the luminous faces' quads come from the records.
                    entry(BINDING_LIGHTS, vf, buffer(storage, false)),
                    entry(BINDING_MATERIALS, fs, buffer(storage, false)),
                    entry(
                        BINDING_INDIRECT,
                        fs,
                        texture(false, wgpu::TextureViewDimension::D2Array),
                    ),
                    entry(
                        BINDING_INDIRECT_MAP,
                        wgpu::ShaderStages::VERTEX,
                        buffer(storage, false),
                    ),
                    entry(BINDING_CLUSTER_PARAMS, fs, buffer(uniform, false)),
                    entry(BINDING_CLUSTERS, fs, buffer(storage, false)),
                    entry(BINDING_CLUSTER_LIGHTS, fs, buffer(storage, false)),
                    entry(
                        BINDING_TEXTURES,
                        fs,
                        texture(true, wgpu::TextureViewDimension::D2Array),
                    ),
                    entry(
                        BINDING_TEXTURE_SAMPLER,
                        fs,
                        wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    ),
                ],
            ),
            ldt: layout(
                "ldt",
                &[
                    entry(
                        BINDING_LDTS,
                        fs,
                        texture(true, wgpu::TextureViewDimension::D2Array),
                    ),
                    entry(
                        BINDING_LDT_SAMPLER,
                        fs,
                        wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    ),
                ],
            ),
            shadow: layout(
                "shadow",
                &[
                    entry(
                        BINDING_SHADOW_MAPS,
                        fs,
                        wgpu::BindingType::Texture {
                            sample_type: wgpu::TextureSampleType::Depth,
                            view_dimension: wgpu::TextureViewDimension::D2Array,
                            multisampled: false,
                        },
                    ),
                    entry(
                        BINDING_SHADOW_SAMPLER,
                        fs,
                        wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
                    ),
                    entry(BINDING_SHADOW_FACES, fs, buffer(storage, false)),
                ],
            ),
            display: layout(
                "display",
                &[
                    entry(BINDING_DISPLAY_PARAMS, fs, buffer(uniform, false)),
                    entry(
                        BINDING_DISPLAY_LUMINANCE,
                        fs,
                        texture(false, wgpu::TextureViewDimension::D2),
                    ),
                    entry(
                        BINDING_DISPLAY_ILLUMINANCE,
                        fs,
                        texture(false, wgpu::TextureViewDimension::D2),
                    ),
                ],
            ),
        }
    }
}

/// A bind-group entry for a texture view.
pub(crate) fn view(binding: u32, view: &wgpu::TextureView) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry {
        binding,
        resource: wgpu::BindingResource::TextureView(view),
    }
}

/// A bind-group entry for a sampler.
pub(crate) fn sampler(binding: u32, sampler: &wgpu::Sampler) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry {
        binding,
        resource: wgpu::BindingResource::Sampler(sampler),
    }
}

/// A bind-group entry for a whole buffer.
pub(crate) fn whole(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry {
        binding,
        resource: buffer.as_entire_binding(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_slot_constant_is_in_the_wgsl_prelude_once() {
        let wgsl = wgsl_slots();
        for (name, value) in SLOTS {
            let line = format!("const {name}: u32 = {value}u;");
            assert_eq!(wgsl.matches(&line).count(), 1, "{line}");
        }
        // No two bindings of one group share a number.
        let groups = [
            (
                GROUP_SCENE,
                vec![
                    BINDING_SCENE_PARAMS,
                    BINDING_LIGHTS,
                    BINDING_MATERIALS,
                    BINDING_INDIRECT,
                    BINDING_INDIRECT_MAP,
                    BINDING_CLUSTER_PARAMS,
                    BINDING_CLUSTERS,
                    BINDING_CLUSTER_LIGHTS,
                    BINDING_TEXTURES,
                    BINDING_TEXTURE_SAMPLER,
                ],
            ),
            (GROUP_LDT, vec![BINDING_LDTS, BINDING_LDT_SAMPLER]),
            (
                GROUP_SHADOW,
                vec![
                    BINDING_SHADOW_MAPS,
                    BINDING_SHADOW_SAMPLER,
                    BINDING_SHADOW_FACES,
                ],
            ),
            (
                GROUP_DISPLAY,
                vec![
                    BINDING_DISPLAY_PARAMS,
                    BINDING_DISPLAY_LUMINANCE,
                    BINDING_DISPLAY_ILLUMINANCE,
                ],
            ),
        ];
        for (g, mut b) in groups {
            let n = b.len();
            b.sort();
            b.dedup();
            assert_eq!(b.len(), n, "group {g}");
        }
    }
}
