//! A scene on the GPU: geometry, materials, the light buffer and the LDT array, each bound by
//! how often it changes (see [`bindings`](super::bindings)).

use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

use super::bindings::{
    BINDING_CLUSTER_LIGHTS, BINDING_CLUSTER_PARAMS, BINDING_CLUSTERS, BINDING_INDIRECT,
    BINDING_INDIRECT_MAP, BINDING_LIGHTS, BINDING_MATERIALS, BINDING_SCENE_PARAMS,
    BINDING_TEXTURE_SAMPLER, BINDING_TEXTURES, sampler, view, whole,
};
use super::clusters::{ClusterStats, Clusters};
use super::context::GpuContext;
use super::indirect::LightMap;
use super::ldt_array::{LdtArray, LdtStorage};
use super::lights::{self, LightBuffer};
use super::near::NearSplit;
use super::shadows::{SHADOW_RANGE_M, ShadowMaps, ShadowSettings};
use super::surface::{SurfaceTextures, gpu_materials};
use super::views::Views;
use crate::error::Error;
use gonio_scene::IndirectMap;
use gonio_scene::ldt::Ldt;
use gonio_scene::{Light, Scene};

/// `SceneParams` in `shaders/light.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(crate) struct SceneParams {
    pub(crate) light_count: u32,
    /// 1 when the LDT array is single-channel.
    pub(crate) mono: u32,
    /// 1 / the shadow maps' range.
    pub(crate) shadow_inv_range: f32,
}

/// View slots every scene brings for [`Renderer::render`](crate::Renderer::render) (slot 0 is
/// the camera).
const SCENE_VIEWS: usize = 1;

/// A scene uploaded to the GPU.
pub struct GpuScene {
    pub(crate) vertices: wgpu::Buffer,
    /// The mesh's triangles, those near a luminous opening last (see [`NearSplit`]).
    pub(crate) indices: wgpu::Buffer,
    pub(crate) index_count: u32,
    /// How many triangles at the end of `indices` lie near an opening of a light that is on:
    /// the forward pass draws them with the area sources' shader.
    pub(crate) near_triangles: u32,
    /// The triangles' boxes, to find the near ones again when the lights change.
    near: NearSplit,
    /// The materials and their diffuse textures.
    textures: SurfaceTextures,
    /// Whether a material has a texture: the forward pass samples none otherwise.
    textured: bool,
    /// The light map of indirect irradiance (layer 0 front, 1 back), lux; one zero texel
    /// until [`GpuScene::set_indirect_map`].
    indirect: wgpu::Texture,
    /// Per triangle its square in the light map and its cuts; zeros (no interreflections)
    /// until [`GpuScene::set_indirect_map`].
    indirect_map: wgpu::Buffer,
    /// The light map's layout, once there is one.
    light_map: Option<LightMap>,
    /// Whether the mesh is drawn unshared (vertex 3t + k is corner k of triangle t), as an
    /// [`IndirectMap`] needs.
    unshared: bool,
    vertex_count: usize,
    lights: LightBuffer,
    pub(crate) ldts: LdtArray,
    params: wgpu::Buffer,
    pub(crate) scene_group: wgpu::BindGroup,
    /// The camera's view slot for [`Renderer::render`](crate::Renderer::render).
    pub(crate) views: Views,
    /// The lights' shadow maps.
    pub(crate) shadows: ShadowMaps,
    /// The clustered light lists.
    clusters: Clusters,
    triangles: usize,
}

impl GpuScene {
    pub(crate) fn new(
        ctx: &GpuContext,
        scene: &Scene,
        ldt_size: u32,
        ldt_storage: LdtStorage,
    ) -> Result<GpuScene, Error> {
        let device = ctx.device();
        let mesh = &scene.mesh;
        // Empty buffers are not allowed; a scene without geometry draws nothing.
        let vertices: &[u8] = if mesh.vertices.is_empty() {
            &[0u8; std::mem::size_of::<gonio_scene::mesh::Vertex>()]
        } else {
            bytemuck::cast_slice(&mesh.vertices)
        };
        let init = |label: &str, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        let vertices = init("vertices", vertices, wgpu::BufferUsages::VERTEX);
        let gpu_materials = gpu_materials(mesh);
        let textured = gpu_materials.iter().any(|m| m.texture != 0);
        let materials = init(
            "materials",
            bytemuck::cast_slice(&gpu_materials),
            wgpu::BufferUsages::STORAGE,
        );
        let textures = SurfaceTextures::new(ctx, mesh, materials)?;
        // Direct light only until set_indirect_map: a zero map (every triangle reads "no
        // cuts", WebGPU's bounds checks making an index past the end read a value of the
        // buffer or zero, and every value here is zero) and one zero record pair, so a scene
        // of millions of triangles binds no buffer of its size.
        let indirect = light_map_texture(device, 1, 1);
        let indirect_map = indirect_buffer(device, 32);
        let unshared = mesh.indices.len() == mesh.vertices.len()
            && mesh
                .indices
                .iter()
                .enumerate()
                .all(|(k, &i)| i as usize == k);
        let ldts = LdtArray::new(ctx, &scene.ldts, ldt_size, ldt_storage)?;
        let r = &scene.desc.render;
        let settings = ShadowSettings {
            size: r.shadow_map_size,
            budget_bytes: u64::from(r.shadow_budget_mb) << 20,
        };
        // A scene rendered without shadows gets no maps: 4,096 lights need no 24,576 layers.
        // (The viewer turns them on later through set_lights, with each light's flag.)
        let shadowed: Vec<bool> = shadowed(&scene.lights)
            .into_iter()
            .map(|s| s && r.shadows)
            .collect();
        let shadows = ShadowMaps::new(ctx, settings, &scene.lights, &shadowed)?;
        let packed = lights::pack(&scene.lights, &ldts.reach, shadows.cubes());
        let positions: Vec<[f32; 3]> = mesh.vertices.iter().map(|v| v.position).collect();
        let near = NearSplit::new(&positions, &mesh.indices);
        let split = near.split(&packed);
        let order = split.as_ref().map_or(near.mesh_order(), |s| &s.indices);
        let indices: &[u8] = if order.is_empty() {
            &[0u8; 12]
        } else {
            bytemuck::cast_slice(order)
        };
        let indices = init(
            "indices",
            indices,
            wgpu::BufferUsages::INDEX | wgpu::BufferUsages::COPY_DST,
        );
        let lights = LightBuffer::new(device, packed);
        // The box of what can be drawn: the corners of triangles with an area (a degenerate
        // triangle or an unused vertex must not move the cluster grid, or the picture).
        let drawn = mesh.indices.chunks_exact(3).filter(|t| {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| {
                let p = mesh
                    .vertices
                    .get(i as usize)
                    .map_or([0.0; 3], |v| v.position);
                glam::Vec3::from(p)
            });
            (b - a).cross(c - a).length_squared() > 0.0
        });
        let bounds = super::clusters::bounds(drawn.flat_map(|t| {
            t.iter()
                .filter_map(|&i| mesh.vertices.get(i as usize).map(|v| v.position))
        }));
        let clusters = Clusters::new(ctx, lights.len(), bounds, (r.cull_lux, r.tolerance));
        let params = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("scene params"),
            size: std::mem::size_of::<SceneParams>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let scene_group = scene_group(
            ctx,
            &params,
            &lights.buffer,
            &textures,
            &indirect,
            &indirect_map,
            &clusters,
        );
        let gpu = GpuScene {
            vertices,
            indices,
            index_count: mesh.indices.len() as u32,
            near_triangles: split.map_or(0, |s| s.near_triangles),
            near,
            textures,
            textured,
            indirect,
            indirect_map,
            light_map: None,
            unshared,
            vertex_count: mesh.vertices.len(),
            lights,
            ldts,
            params,
            scene_group,
            views: Views::new(ctx, SCENE_VIEWS),
            shadows,
            clusters,
            triangles: mesh.triangle_count(),
        };
        gpu.write_params(ctx);
        Ok(gpu)
    }

    /// The surface texture array: texels per side of a layer, layers, and whether it is
    /// sampled with anisotropic filtering (the adapter has it).
    pub fn texture_array(&self) -> (u32, u32, bool) {
        (
            self.textures.side,
            self.textures.layers,
            self.textures.anisotropic,
        )
    }

    /// Number of triangles drawn.
    pub fn triangle_count(&self) -> usize {
        self.triangles
    }
    /// Side of the LDT texture array.
    pub fn ldt_size(&self) -> u32 {
        self.ldts.size
    }
    /// Number of lights in the buffer.
    pub fn light_count(&self) -> usize {
        self.lights.len()
    }
    /// Texels per side of the largest shadow-map face any light got, after the memory budget
    /// (the size asked for, rounded down to a power of two, when no light casts a shadow).
    pub fn shadow_map_size(&self) -> u32 {
        self.shadows.plan().largest()
    }
    /// Each light's shadow-map face size, texels per side, 0 for a light without a shadow
    /// (it casts none, or the budget could not hold it).
    pub fn shadow_map_sizes(&self) -> Vec<u32> {
        self.shadows.plan().sizes()
    }
    /// Bytes the shadow atlas takes (whole pages).
    pub fn shadow_atlas_bytes(&self) -> u64 {
        self.shadows.plan().bytes()
    }
    /// Problems of the upload the user should hear of: the shadow budget that left lights
    /// unshadowed (naming them and the key that raises it).
    pub fn warnings(&self) -> Vec<String> {
        self.shadows
            .warning()
            .map(String::from)
            .into_iter()
            .collect()
    }
    /// The face size the scene asked for (larger than [`GpuScene::shadow_map_size`] when the
    /// budget stepped it down).
    pub fn requested_shadow_map_size(&self) -> u32 {
        self.shadows.requested_size()
    }
    /// Shadow-map faces rendered by the last frame (0 when no light moved).
    pub fn shadow_faces_rendered(&self) -> usize {
        self.shadows.last_faces()
    }
    /// The lights as packed for the GPU.
    pub(crate) fn packed_lights(&self) -> &[super::lights::ResolvedLight] {
        &self.lights.packed
    }

    /// The texture format the LDT array was given (see [`LdtStorage`]).
    pub fn ldt_format(&self) -> wgpu::TextureFormat {
        self.ldts.texture.format()
    }

    fn write_params(&self, ctx: &GpuContext) {
        let params = SceneParams {
            light_count: self.lights.len() as u32,
            mono: u32::from(self.ldts.single_channel()),
            shadow_inv_range: 1.0 / SHADOW_RANGE_M,
        };
        ctx.queue()
            .write_buffer(&self.params, 0, bytemuck::bytes_of(&params));
    }

    /// Rewrites the light storage buffer from `lights` (grown if there are more lights than
    /// before). Light `ldt` indices must be below the number of uploaded LDTs.
    pub fn set_lights(
        &mut self,
        ctx: &impl AsRef<GpuContext>,
        lights: &[Light],
    ) -> Result<(), Error> {
        let ctx = ctx.as_ref();
        let n = self.ldts.len();
        if let Some(l) = lights.iter().find(|l| l.ldt.is_some_and(|k| k >= n)) {
            return Err(Error::Invalid {
                what: format!("light \"{}\"", l.name),
                message: format!("LDT index {:?} but only {n} LDTs are uploaded", l.ldt),
            });
        }
        self.shadows.set_lights(ctx, lights, &shadowed(lights))?;
        let packed = lights::pack(lights, &self.ldts.reach, self.shadows.cubes());
        let split = self.near.split(&packed);
        // Without an opening near anything, before or now, the mesh's order stands as it is.
        let near = split.as_ref().map_or(0, |s| s.near_triangles);
        if near > 0 || self.near_triangles > 0 {
            let order = split
                .as_ref()
                .map_or(self.near.mesh_order(), |s| &s.indices);
            if !order.is_empty() {
                ctx.queue()
                    .write_buffer(&self.indices, 0, bytemuck::cast_slice(order));
            }
            self.near_triangles = near;
        }
        let grown = self.clusters.too_small_for(ctx.device(), packed.len());
        if grown {
            let share = self.clusters.cut_share;
            self.clusters = Clusters::new(
                ctx,
                packed.len(),
                self.clusters.bounds(),
                (self.clusters.cull_lux, self.clusters.tolerance),
            );
            self.clusters.cut_share = share;
        }
        self.clusters.invalidate(ctx);
        if self.lights.write(ctx.device(), ctx.queue(), packed) || grown {
            self.rebind(ctx);
        }
        self.write_params(ctx);
        Ok(())
    }

    /// Says where the indirect irradiance lies on the uploaded mesh's triangles (see
    /// [`IndirectMap`]); the values follow with [`GpuScene::set_indirect`] and start at zero.
    /// The mesh must have been uploaded unshared, as the map's doc says.
    pub fn set_indirect_map(
        &mut self,
        ctx: &impl AsRef<GpuContext>,
        map: &IndirectMap,
    ) -> Result<(), Error> {
        if !self.unshared {
            return Err(Error::Invalid {
                what: "indirect map".into(),
                message: "the uploaded mesh shares vertices between triangles; an indirect \
                          map needs vertex 3t + k to be corner k of triangle t"
                    .into(),
            });
        }
        let ctx = ctx.as_ref();
        let max_height = ctx.device().limits().max_texture_dimension_2d;
        let layout = LightMap::new(map, self.index_count as usize / 3, max_height)?;
        self.indirect_map = indirect_buffer(ctx.device(), 8 * layout.headers.len() as u64);
        ctx.queue()
            .write_buffer(&self.indirect_map, 0, bytemuck::cast_slice(&layout.headers));
        self.indirect = light_map_texture(ctx.device(), layout.width, layout.height);
        self.light_map = Some(layout);
        self.rebind(ctx);
        Ok(())
    }

    /// Sets the indirect irradiance the forward pass adds (ρ/π of it as luminance, all of it
    /// as illuminance): per record pair of the [`IndirectMap`], its front then its back (the
    /// side the vertex normals point to, then the other), `[r, g, b, _]` in lux. How it was
    /// computed is not the renderer's business (gonio-radiosity makes it).
    pub fn set_indirect(
        &mut self,
        ctx: &impl AsRef<GpuContext>,
        per_pair: &[[f32; 4]],
    ) -> Result<(), Error> {
        let Some(layout) = &self.light_map else {
            return Err(Error::Invalid {
                what: "indirect irradiance".into(),
                message: "no indirect map: call set_indirect_map first".into(),
            });
        };
        if per_pair.len() != 2 * layout.pairs() as usize {
            return Err(Error::Invalid {
                what: "indirect irradiance".into(),
                message: format!(
                    "{} values for {} record pairs; expected two per pair (front, back)",
                    per_pair.len(),
                    layout.pairs()
                ),
            });
        }
        if let Some(v) = per_pair
            .iter()
            .flatten()
            .find(|v| !(v.is_finite() && **v >= 0.0))
        {
            return Err(Error::Invalid {
                what: "indirect irradiance".into(),
                message: format!("{v} lx; expected finite values ≥ 0"),
            });
        }
        let texels = layout.texels(per_pair);
        write_light_map(ctx.as_ref(), &self.indirect, &texels);
        Ok(())
    }

    /// Direct light only again: the indirect values (if any) become zero; the map stays, so
    /// [`GpuScene::set_indirect`] turns them back on.
    pub fn clear_indirect(&mut self, ctx: &impl AsRef<GpuContext>) {
        let size = self.indirect.size();
        let zeros = vec![[0.0f32; 4]; (size.width * size.height * 2) as usize];
        write_light_map(ctx.as_ref(), &self.indirect, &zeros);
    }

    /// A new scene bind group, after any of its buffers or the light map was replaced.
    fn rebind(&mut self, ctx: &GpuContext) {
        self.scene_group = scene_group(
            ctx,
            &self.params,
            &self.lights.buffer,
            &self.textures,
            &self.indirect,
            &self.indirect_map,
            &self.clusters,
        );
    }

    /// Vertices of the uploaded mesh.
    pub fn vertex_count(&self) -> usize {
        self.vertex_count
    }

    /// Replaces the distribution of LDT `layer` (e.g. the viewer picked another file for a
    /// light, or a watched file changed); it is resampled to [`GpuScene::ldt_size`].
    pub fn set_ldt(
        &mut self,
        ctx: &impl AsRef<GpuContext>,
        layer: usize,
        ldt: &Ldt,
    ) -> Result<(), Error> {
        let ctx = ctx.as_ref();
        if let Some(array) = self.ldts.replace(ctx, layer, ldt)? {
            self.ldts = array;
        }
        self.after_ldts_changed(ctx);
        Ok(())
    }

    /// Replaces all distributions (the texture array is rebuilt at `size`).
    pub fn set_ldts(
        &mut self,
        ctx: &impl AsRef<GpuContext>,
        ldts: &[Ldt],
        size: u32,
    ) -> Result<(), Error> {
        let ctx = ctx.as_ref();
        self.ldts = LdtArray::new(ctx, ldts, size, self.ldts.storage())?;
        self.after_ldts_changed(ctx);
        Ok(())
    }

    fn after_ldts_changed(&mut self, ctx: &GpuContext) {
        self.lights.refresh_reach(ctx.queue(), &self.ldts.reach);
        self.clusters.invalidate(ctx);
        self.write_params(ctx);
    }

    /// The clustered light lists' threshold, lux (0: every fragment shades every light).
    pub fn cull_lux(&self) -> f64 {
        self.clusters.cull_lux
    }

    /// Sets the clustered light lists' threshold: the lights a fragment leaves out add less
    /// than `lux` at it; 0 turns clustering off (every fragment shades every light, the frame
    /// to compare with). Refused unless finite and ≥ 0.
    pub fn set_cull_lux(&mut self, ctx: &impl AsRef<GpuContext>, lux: f64) -> Result<(), Error> {
        if !(lux.is_finite() && lux >= 0.0) {
            return Err(Error::Invalid {
                what: "cull_lux".into(),
                message: format!("{lux} lx; expected a finite illuminance ≥ 0"),
            });
        }
        self.clusters.cull_lux = lux;
        self.clusters.invalidate(ctx.as_ref());
        Ok(())
    }

    /// The picture's relative tolerance (0: lists exact to [`GpuScene::cull_lux`], no light
    /// tree).
    pub fn tolerance(&self) -> f64 {
        self.clusters.tolerance
    }

    /// Sets the picture's relative tolerance: far lights are merged in a light tree so that
    /// each pixel's illuminance is within `fraction` of itself plus `cull_lux` of the exact sum
    /// of all lights; 0 is exact to `cull_lux`. Refused unless 0 ≤ `fraction` < 0.5
    /// (`[render] tolerance`'s range).
    pub fn set_tolerance(
        &mut self,
        ctx: &impl AsRef<GpuContext>,
        fraction: f64,
    ) -> Result<(), Error> {
        if !(0.0..0.5).contains(&fraction) {
            return Err(Error::Invalid {
                what: "tolerance".into(),
                message: format!("{fraction}; expected a fraction 0 ≤ f < 0.5"),
            });
        }
        self.clusters.tolerance = fraction;
        self.clusters.invalidate(ctx.as_ref());
        Ok(())
    }

    /// Sets the share of the entries of a cluster's exact list that its light-tree cut may
    /// hold and still be shaded (see [`CUT_SHARE`](crate::gpu::clusters::CUT_SHARE), the
    /// default); `f64::INFINITY` takes every cut, 0 every exact list. For tests and
    /// experiments: the cuts keep the tolerance's promise whichever a cluster takes.
    pub fn set_cut_share(&mut self, ctx: &impl AsRef<GpuContext>, share: f64) -> Result<(), Error> {
        if share.is_nan() || share < 0.0 {
            return Err(Error::Invalid {
                what: "cut share".into(),
                message: format!("{share}; expected a share ≥ 0"),
            });
        }
        self.clusters.cut_share = share;
        self.clusters.invalidate(ctx.as_ref());
        Ok(())
    }

    /// What the clustering of the last prepared frame did.
    pub fn cluster_stats(&self) -> ClusterStats {
        self.clusters.stats()
    }

    /// Whether a material has a texture (else the forward pass is drawn without sampling
    /// one).
    pub(crate) fn textured(&self) -> bool {
        self.textured
    }

    /// Whether the scene has a light map ([`GpuScene::set_indirect_map`]; else the forward
    /// pass is drawn without reading one).
    pub(crate) fn has_light_map(&self) -> bool {
        self.light_map.is_some()
    }

    /// Whether the uploaded light lists save nothing, so the forward pass reads none (see
    /// [`ClusterStats::every_light`]).
    pub(crate) fn lists_save_nothing(&self) -> bool {
        self.clusters.every_light()
    }

    /// Makes the light lists for `view_proj` unless they were made for it (see
    /// [`Renderer::prepare_clusters`](crate::Renderer::prepare_clusters)).
    pub(crate) fn prepare_clusters(&self, ctx: &GpuContext, view_proj: glam::Mat4, point: bool) {
        self.clusters.prepare(
            ctx,
            view_proj,
            point,
            &self.lights.packed,
            &self.ldts.profiles,
        );
    }
}

/// The light map's texture (two layers: front, back), zeroed.
fn light_map_texture(device: &wgpu::Device, width: u32, height: u32) -> wgpu::Texture {
    crate::gpu::texture_layers(
        device,
        "indirect light map",
        [width, height, 2],
        wgpu::TextureFormat::Rgba32Float,
        wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
    )
}

/// Writes both layers of the light map (`texels`: layer 0, then layer 1, rows of its width).
fn write_light_map(ctx: &GpuContext, texture: &wgpu::Texture, texels: &[[f32; 4]]) {
    let size = texture.size();
    ctx.queue().write_texture(
        texture.as_image_copy(),
        bytemuck::cast_slice(texels),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(16 * size.width),
            rows_per_image: Some(size.height),
        },
        size,
    );
}

/// A zeroed storage buffer of `bytes` bytes (the light map's triangle headers).
fn indirect_buffer(device: &wgpu::Device, bytes: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("indirect"),
        size: bytes.max(32),
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// Which lights cast shadows.
fn shadowed(lights: &[Light]) -> Vec<bool> {
    lights.iter().map(|l| l.shadows).collect()
}

fn scene_group(
    ctx: &GpuContext,
    params: &wgpu::Buffer,
    lights: &wgpu::Buffer,
    textures: &SurfaceTextures,
    indirect: &wgpu::Texture,
    map: &wgpu::Buffer,
    clusters: &Clusters,
) -> wgpu::BindGroup {
    let light_map = indirect.create_view(&wgpu::TextureViewDescriptor {
        dimension: Some(wgpu::TextureViewDimension::D2Array),
        ..Default::default()
    });
    ctx.device().create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("scene"),
        layout: &ctx.layouts.scene,
        entries: &[
            whole(BINDING_SCENE_PARAMS, params),
            whole(BINDING_LIGHTS, lights),
            whole(BINDING_MATERIALS, &textures.materials),
            wgpu::BindGroupEntry {
                binding: BINDING_INDIRECT,
                resource: wgpu::BindingResource::TextureView(&light_map),
            },
            whole(BINDING_INDIRECT_MAP, map),
            whole(BINDING_CLUSTER_PARAMS, &clusters.params),
            whole(BINDING_CLUSTERS, &clusters.ranges),
            whole(BINDING_CLUSTER_LIGHTS, &clusters.indices),
            view(BINDING_TEXTURES, &textures.view),
            sampler(BINDING_TEXTURE_SAMPLER, &textures.sampler),
        ],
    })
}
