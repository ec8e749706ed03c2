//! Shadow maps: one depth cube map per shadowed light, cached while its light stays put.
//!
//! Geometry is static and a cube map does not depend on where the light aims, so a light's faces
//! are rendered once and then only again when the light moves (or becomes shadowed, or lands on
//! another cube when the set of shadowed lights changes). Aim, orientation, intensity, colour,
//! on/off and LDT swaps re-render nothing, except a face a light needs for the first time.
//!
//! Faces the light's distribution never reaches are neither rendered nor sampled: a face spans
//! directions within [`FACE_RADIUS`] of its axis, and the forward pass skips every direction
//! beyond the light's reach θ_r before it looks up a shadow, so a face whose axis is more than
//! θ_r + [`FACE_RADIUS`] from the aim is never read (a downlight needs five faces, a narrow spot
//! one). `point` shading ignores the distribution and needs all six.
//!
//! Memory: every cube holds 6 faces of `size²` 32-bit depths. The size asked for
//! ([`ShadowSettings::size`]) is halved until all cubes fit the budget, and the effective size is
//! reported by [`GpuScene::shadow_map_size`](crate::GpuScene::shadow_map_size).

use std::sync::Mutex;

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};
use wgpu::util::DeviceExt;

use super::bindings::{self, BINDING_SHADOW_MAPS, BINDING_SHADOW_SAMPLER, BINDING_SHADOWS};
use super::context::GpuContext;
use super::lights::GpuLight;
use super::views::{View, Views};
use crate::error::Error;

/// Depth format of the shadow maps.
pub const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// The angle from a cube face's axis to its corners, acos(1/√3).
pub const FACE_RADIUS: f32 = 0.955_316_6;
/// Geometry nearer to a light than this (metres) casts no shadow (the luminaire's own housing
/// is not modelled).
const NEAR_M: f32 = 0.005;

/// The cube faces in layer order (+X, −X, +Y, −Y, +Z, −Z): the axis and the up vector whose view,
/// mirrored in x, puts each direction where a cube-map lookup reads it (Vulkan's face selection:
/// e.g. on +X, s = ½(1 − z/x), t = ½(1 − y/x)).
pub const FACES: [([f32; 3], [f32; 3]); 6] = [
    ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
    ([-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
    ([0.0, 1.0, 0.0], [0.0, 0.0, -1.0]),
    ([0.0, -1.0, 0.0], [0.0, 0.0, 1.0]),
    ([0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
    ([0.0, 0.0, -1.0], [0.0, 1.0, 0.0]),
];

/// What the scene asks of shadows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShadowSettings {
    /// Side of one face in texels, before the budget.
    pub size: u32,
    /// Most bytes all shadow maps together may take.
    pub budget_bytes: u64,
}

/// The world → clip transform of face `face` of a cube map at `light`.
pub fn face_view_proj(light: [f32; 3], face: usize) -> Mat4 {
    let (dir, up) = FACES[face];
    let view = Mat4::look_to_rh(Vec3::from(light), Vec3::from(dir), Vec3::from(up));
    let proj = Mat4::perspective_infinite_rh(std::f32::consts::FRAC_PI_2, 1.0, NEAR_M);
    // Cube-map faces are seen from inside the cube: mirrored relative to a right-handed camera.
    Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)) * proj * view
}

/// The faces (bit f for face f) a light aimed along `aim` with reach `cos_reach` (see
/// [`GpuLight::cos_reach`]) can light; all six when `all` (point shading).
pub fn needed_faces(aim: [f32; 3], cos_reach: f32, all: bool) -> u8 {
    if all || cos_reach <= -1.0 {
        return 0b11_1111;
    }
    if cos_reach > 1.0 {
        return 0;
    }
    let reach = cos_reach.acos();
    let s = Vec3::from(aim).normalize_or(Vec3::NEG_Y);
    let mut mask = 0;
    for (f, (axis, _)) in FACES.iter().enumerate() {
        let angle = s.dot(Vec3::from(*axis)).clamp(-1.0, 1.0).acos();
        if angle < reach + FACE_RADIUS + 1e-3 {
            mask |= 1 << f;
        }
    }
    mask
}

/// The size of a face after the budget: `size` halved (not below 16) until `cubes` cubes fit.
pub fn fit_size(size: u32, cubes: usize, budget_bytes: u64) -> u32 {
    let mut s = size.max(16);
    while s > 16 && cubes as u64 * 6 * u64::from(s) * u64::from(s) * 4 > budget_bytes {
        s /= 2;
    }
    s
}

/// `Shadow` in `shaders/shadow.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
struct ShadowRecord {
    cube: i32,
    inv_range: f32,
    texel: f32,
    _pad: f32,
}

const UNSHADOWED: ShadowRecord = ShadowRecord {
    cube: -1,
    inv_range: 0.0,
    texel: 0.0,
    _pad: 0.0,
};

/// What a cube holds now.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cube {
    light: usize,
    position: [f32; 3],
    /// Bit f: face f is rendered for `position`.
    valid: u8,
}

#[derive(Debug, Default)]
struct State {
    cubes: Vec<Option<Cube>>,
    records: Vec<ShadowRecord>,
    /// Faces rendered by the last update.
    last_faces: usize,
}

/// The shadow maps of one scene.
pub(crate) struct ShadowMaps {
    settings: ShadowSettings,
    size: u32,
    /// Cubes the texture holds (at least one, so the binding always exists).
    capacity: usize,
    /// Light → cube, −1 for a light that casts no shadow.
    assignment: Vec<i32>,
    texture: wgpu::Texture,
    face_views: Vec<wgpu::TextureView>,
    records: wgpu::Buffer,
    record_capacity: usize,
    pub views: Views,
    pub bind_group: wgpu::BindGroup,
    sampler: wgpu::Sampler,
    /// The scene's bounding box, for each light's range.
    bounds: (Vec3, Vec3),
    state: Mutex<State>,
}

impl ShadowMaps {
    pub fn new(
        ctx: &GpuContext,
        settings: ShadowSettings,
        bounds: (Vec3, Vec3),
        shadowed: &[bool],
    ) -> Result<ShadowMaps, Error> {
        let sampler = ctx.device().create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            address_mode_w: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            // Lit where the point's (biased) distance is not beyond the stored one.
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        let assignment = assign(shadowed);
        let cubes = assignment.iter().filter(|&&c| c >= 0).count();
        let (size, capacity) = (
            fit_size(settings.size, cubes, settings.budget_bytes),
            cubes.max(1),
        );
        let (texture, face_views) = create_maps(ctx, size, capacity)?;
        let records = records_buffer(ctx, shadowed.len());
        let views = Views::new(ctx, 6 * capacity);
        let bind_group = bind_group(ctx, &texture, &sampler, &records);
        Ok(ShadowMaps {
            settings,
            size,
            capacity,
            state: Mutex::new(State {
                cubes: vec![None; capacity],
                records: vec![UNSHADOWED; shadowed.len()],
                last_faces: 0,
            }),
            assignment,
            texture,
            face_views,
            records,
            record_capacity: shadowed.len().max(1),
            views,
            bind_group,
            sampler,
            bounds,
        })
    }

    /// Side of one face in texels (after the budget).
    pub fn size(&self) -> u32 {
        self.size
    }

    /// The size asked for.
    pub fn requested_size(&self) -> u32 {
        self.settings.size
    }

    /// Faces rendered by the last frame.
    pub fn last_faces(&self) -> usize {
        self.state
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .last_faces
    }

    /// Follows a new set of lights (`shadowed[i]`: light i casts shadows): cubes are kept for
    /// lights that keep theirs, the maps are made again when more cubes (or another size) are
    /// needed.
    pub fn set_lights(&mut self, ctx: &GpuContext, shadowed: &[bool]) -> Result<(), Error> {
        let assignment = assign(shadowed);
        let cubes = assignment.iter().filter(|&&c| c >= 0).count();
        let size = fit_size(self.settings.size, cubes, self.settings.budget_bytes);
        let state = self.state.get_mut().unwrap_or_else(|p| p.into_inner());
        let mut rebind = false;
        if cubes > self.capacity || size != self.size {
            let capacity = cubes.max(1);
            (self.texture, self.face_views) = create_maps(ctx, size, capacity)?;
            self.views = Views::new(ctx, 6 * capacity);
            self.size = size;
            self.capacity = capacity;
            state.cubes = vec![None; capacity];
            rebind = true;
        }
        if shadowed.len() > self.record_capacity {
            self.records = records_buffer(ctx, shadowed.len());
            self.record_capacity = shadowed.len();
            rebind = true;
        }
        if rebind {
            self.bind_group = bind_group(ctx, &self.texture, &self.sampler, &self.records);
        }
        state.records = vec![UNSHADOWED; shadowed.len()];
        // A cube now assigned to another light holds the wrong light's view: forget it. The
        // records are refilled by the next update.
        for (light, &cube) in assignment.iter().enumerate() {
            if let Some(c) = usize::try_from(cube)
                .ok()
                .and_then(|k| state.cubes.get_mut(k))
                && c.is_some_and(|c| c.light != light)
            {
                *c = None;
            }
        }
        self.assignment = assignment;
        Ok(())
    }

    /// Records the depth passes of every face a light needs that is not rendered for its
    /// position, with `pass` (the shadow-depth pass), into `encoder`; writes the face views and
    /// the shadow records through the queue first.
    pub fn update(
        &self,
        ctx: &GpuContext,
        lights: &[GpuLight],
        all_faces: bool,
        mut record_face: impl FnMut(&mut wgpu::CommandEncoder, &Views, usize, &wgpu::TextureView),
        encoder: &mut wgpu::CommandEncoder,
    ) -> Result<(), Error> {
        let mut state = self.state.lock().unwrap_or_else(|p| p.into_inner());
        let mut faces = 0;
        let mut records_changed = false;
        for (i, light) in lights.iter().enumerate() {
            let Some(cube) = self
                .assignment
                .get(i)
                .and_then(|&c| usize::try_from(c).ok())
            else {
                continue;
            };
            let range = self.range(light.position);
            let record = ShadowRecord {
                cube: cube as i32,
                inv_range: 1.0 / range,
                texel: 2.0 / self.size as f32,
                _pad: 0.0,
            };
            if state.records.get(i) != Some(&record) {
                if let Some(r) = state.records.get_mut(i) {
                    *r = record;
                }
                records_changed = true;
            }
            let fresh = Cube {
                light: i,
                position: light.position,
                valid: 0,
            };
            let slot = &mut state.cubes[cube];
            if !slot.is_some_and(|c| c.light == i && c.position == light.position) {
                // Moved, or new to this cube: every face is stale.
                *slot = Some(fresh);
            }
            let current = slot.get_or_insert(fresh);
            if light.enabled == 0 {
                continue;
            }
            let todo = needed_faces(light.aim, light.cos_reach, all_faces) & !current.valid;
            if todo == 0 {
                continue;
            }
            let face_views: Vec<View> = (0..6)
                .map(|f| View {
                    view_proj: face_view_proj(light.position, f),
                    position: light.position,
                    ambient_cd_m2: 0.0,
                    inv_range: 1.0 / range,
                })
                .collect();
            self.views.write(ctx, 6 * cube, &face_views)?;
            for f in (0..6).filter(|f| todo & (1 << f) != 0) {
                record_face(
                    encoder,
                    &self.views,
                    6 * cube + f,
                    &self.face_views[6 * cube + f],
                );
                faces += 1;
            }
            current.valid |= todo;
        }
        if records_changed {
            ctx.queue()
                .write_buffer(&self.records, 0, bytemuck::cast_slice(&state.records));
        }
        state.last_faces = faces;
        Ok(())
    }

    /// The distance from `position` beyond which the scene has nothing: to the farthest corner
    /// of its bounding box, with a margin.
    fn range(&self, position: [f32; 3]) -> f32 {
        let p = Vec3::from(position);
        let (lo, hi) = self.bounds;
        let far = Vec3::new(
            (p.x - lo.x).abs().max((hi.x - p.x).abs()),
            (p.y - lo.y).abs().max((hi.y - p.y).abs()),
            (p.z - lo.z).abs().max((hi.z - p.z).abs()),
        );
        far.length() * 1.01 + 0.01
    }
}

/// Cube k for the k-th light that casts shadows.
fn assign(shadowed: &[bool]) -> Vec<i32> {
    let mut next = 0;
    shadowed
        .iter()
        .map(|&s| {
            if s {
                next += 1;
                next - 1
            } else {
                -1
            }
        })
        .collect()
}

fn create_maps(
    ctx: &GpuContext,
    size: u32,
    cubes: usize,
) -> Result<(wgpu::Texture, Vec<wgpu::TextureView>), Error> {
    let limits = ctx.device().limits();
    let layers = 6 * cubes as u32;
    if layers > limits.max_texture_array_layers {
        return Err(Error::Invalid {
            what: "number of shadowed lights".into(),
            message: format!(
                "{cubes}; this adapter holds at most {} shadow cube maps (turn shadows off for some \
                 lights with `shadows = false`)",
                limits.max_texture_array_layers / 6
            ),
        });
    }
    let texture = ctx.device().create_texture(&wgpu::TextureDescriptor {
        label: Some("shadow maps"),
        size: wgpu::Extent3d {
            width: size,
            height: size,
            depth_or_array_layers: layers,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: SHADOW_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let face_views: Vec<wgpu::TextureView> = (0..layers)
        .map(|layer| {
            texture.create_view(&wgpu::TextureViewDescriptor {
                label: Some("shadow face"),
                dimension: Some(wgpu::TextureViewDimension::D2),
                base_array_layer: layer,
                array_layer_count: Some(1),
                ..Default::default()
            })
        })
        .collect();
    // A new texture reads as depth 0 (all shadowed); clear every face to "nothing there" so a
    // face the filter touches before it is rendered lets the light through.
    let mut encoder = ctx
        .device()
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("shadow clear"),
        });
    for view in &face_views {
        clear_face(&mut encoder, view);
    }
    ctx.queue().submit([encoder.finish()]);
    Ok((texture, face_views))
}

/// Begins a depth-only pass into one face, cleared to 1 (the light's range).
pub(crate) fn clear_face<'a>(
    encoder: &'a mut wgpu::CommandEncoder,
    view: &'a wgpu::TextureView,
) -> wgpu::RenderPass<'a> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("shadow face"),
        color_attachments: &[],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(1.0),
                store: wgpu::StoreOp::Store,
            }),
            stencil_ops: None,
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

fn records_buffer(ctx: &GpuContext, lights: usize) -> wgpu::Buffer {
    ctx.device()
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("shadow records"),
            contents: bytemuck::cast_slice(&vec![UNSHADOWED; lights.max(1)]),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        })
}

fn bind_group(
    ctx: &GpuContext,
    texture: &wgpu::Texture,
    sampler: &wgpu::Sampler,
    records: &wgpu::Buffer,
) -> wgpu::BindGroup {
    let view = texture.create_view(&wgpu::TextureViewDescriptor {
        label: Some("shadow cubes"),
        dimension: Some(bindings::shadow_view_dimension(ctx.gpu.cube_array_shadows)),
        ..Default::default()
    });
    ctx.device().create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("shadow"),
        layout: &ctx.layouts.shadow,
        entries: &[
            bindings::view(BINDING_SHADOW_MAPS, &view),
            bindings::sampler(BINDING_SHADOW_SAMPLER, sampler),
            bindings::whole(BINDING_SHADOWS, records),
        ],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Vulkan's cube-map face selection and (s, t) for direction `r` (the specification's table),
    /// written independently of [`FACES`].
    fn vulkan_lookup(r: Vec3) -> (usize, f32, f32) {
        let (ax, ay, az) = (r.x.abs(), r.y.abs(), r.z.abs());
        let (face, sc, tc, ma) = if ax >= ay && ax >= az {
            if r.x > 0.0 {
                (0, -r.z, -r.y, ax)
            } else {
                (1, r.z, -r.y, ax)
            }
        } else if ay >= az {
            if r.y > 0.0 {
                (2, r.x, r.z, ay)
            } else {
                (3, r.x, -r.z, ay)
            }
        } else if r.z > 0.0 {
            (4, r.x, -r.y, az)
        } else {
            (5, -r.x, -r.y, az)
        };
        (face, 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0))
    }

    #[test]
    fn each_face_draws_a_direction_where_the_cube_lookup_reads_it() {
        let light = [0.5, 2.0, -1.0];
        let mut checked = 0;
        for k in 0..500 {
            // Directions spread over the sphere (a golden-angle spiral).
            let z = 1.0 - 2.0 * (k as f32 + 0.5) / 500.0;
            let a = k as f32 * 2.399_963;
            let r = Vec3::new(
                (1.0 - z * z).sqrt() * a.cos(),
                z,
                (1.0 - z * z).sqrt() * a.sin(),
            );
            let (face, s, t) = vulkan_lookup(r);
            let clip = face_view_proj(light, face) * (Vec3::from(light) + 3.0 * r).extend(1.0);
            let ndc = clip.truncate() / clip.w;
            assert!(clip.w > 0.0, "in front of face {face}");
            // Framebuffer x grows with s, y downwards with t.
            let (x, y) = (0.5 * (ndc.x + 1.0), 0.5 * (1.0 - ndc.y));
            assert!(
                (x - s).abs() < 1e-4 && (y - t).abs() < 1e-4,
                "face {face}: {r}"
            );
            checked += 1;
        }
        assert_eq!(checked, 500);
    }

    #[test]
    fn a_downlight_needs_five_faces_a_narrow_spot_one_point_shading_six() {
        let down = [0.0, -1.0, 0.0];
        // Reach just past the horizon (95°): everything but +Y.
        let mask = needed_faces(down, 95f32.to_radians().cos(), false);
        assert_eq!(mask, 0b11_1111 & !(1 << 2));
        // A 20° spot: only −Y (the side faces start 35.3° from −Y).
        assert_eq!(needed_faces(down, 20f32.to_radians().cos(), false), 1 << 3);
        assert_eq!(
            needed_faces(down, 20f32.to_radians().cos(), true),
            0b11_1111
        );
        // Reaches everywhere (−2), or nowhere (2: a black LDT).
        assert_eq!(needed_faces(down, -2.0, false), 0b11_1111);
        assert_eq!(needed_faces(down, 2.0, false), 0);
        // A spot aimed at a cube edge between −Y and +X: both faces.
        let edge = [
            std::f32::consts::FRAC_1_SQRT_2,
            -std::f32::consts::FRAC_1_SQRT_2,
            0.0,
        ];
        assert_eq!(needed_faces(edge, 5f32.to_radians().cos(), false), 0b1001);
    }

    #[test]
    fn the_budget_halves_the_size_until_the_cubes_fit() {
        // 8 cubes at 1024²: 8 · 6 · 4 MiB = 192 MiB.
        assert_eq!(fit_size(1024, 8, 192 << 20), 1024);
        assert_eq!(fit_size(1024, 8, (192 << 20) - 1), 512);
        // 256 cubes in 256 MiB: 256 · 6 · 4 · s² ≤ 2^28 → s ≤ 209 → 128.
        assert_eq!(fit_size(1024, 256, 256 << 20), 128);
        assert_eq!(fit_size(1024, 100_000, 1), 16);
    }
}
