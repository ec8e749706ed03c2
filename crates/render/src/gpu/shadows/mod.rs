//! Shadow maps: the six faces of every shadowed light's depth cube, as tiles of one shadow atlas,
//! each light at its own size, cached while its light stays put.
//!
//! **Storage.** The atlas is a `Depth32Float` 2D array of square pages ([`PAGE_SIZE`]² texels,
//! fewer for a budget smaller than one page). A light's six faces are six square tiles of
//! `size²` texels, `size` a power of two from the size asked for
//! ([`ShadowSettings::size`], rounded down to a power of two) down to [`MIN_FACE_SIZE`]. Tiles
//! are laid out largest first, one after the other in Morton (Z) order within a page and page
//! after page, so powers of two pack without a gap and the atlas holds exactly what the budget
//! allows; the shader reads each face's place from a record (`shadow_atlas.wgsl`), picks the
//! face as a cube-map lookup would and clamps the 2×2 filter to the tile. An atlas of 2D tiles
//! was chosen over cube-map arrays of a few size classes because it needs one binding whatever
//! the number of lights or sizes (an array holds at most `max_texture_array_layers / 6` cubes,
//! 341 on lavapipe, and a shader cannot bind a variable number of arrays), and because it
//! needs no cube-map arrays at all, so every adapter runs the same path.
//!
//! **Sizes by importance.** A light's importance is its peak luminous intensity at full output
//! (`candela_scale`, the photometric file's peak, before dimming or colour): its reach, the
//! distance at which it still gives a stated illuminance, grows as √I, so the strongest lights
//! light the most floor and get the sharpest maps. Neither the camera nor the dimmer, aim,
//! colour or on/off enter it, so moving the camera or editing a light re-renders nothing (an
//! off light keeps its map for when it comes on). Every light starts at the size asked for;
//! while the maps exceed `shadow_budget_mb`, the least important light above the smallest size
//! is halved, then the next least important, pass after pass ([`plan`]), so the sizes fall in
//! rank order. When the budget cannot hold every light at [`MIN_FACE_SIZE`], the least important
//! lights cast no shadow and [`Plan::warning`] says which, and which key raises the budget.
//!
//! **Caching.** Geometry is static and a cube does not depend on where the light aims, so a
//! light's faces are rendered once and then only again when the light moves (or becomes
//! shadowed, or its tile moves because the set of shadowed lights changed). Aim, orientation,
//! intensity, colour, on/off and LDT swaps re-render nothing, except a face a light needs for
//! the first time. The faces of one page are drawn in one render pass, each into its tile's
//! viewport, after a full-tile triangle at depth 1 clears it.
//!
//! Faces the light's distribution never reaches are neither rendered nor sampled: a face spans
//! directions within [`FACE_RADIUS`] of its axis, and the forward pass skips every direction
//! beyond the light's reach θ_r before it looks up a shadow, so a face whose axis is more than
//! θ_r + [`FACE_RADIUS`] from the aim is never read (a downlight needs five faces, a narrow spot
//! one). `point` shading ignores the distribution and needs all six.

mod faces;
mod plan;

use std::sync::Mutex;

use super::bindings::{self, BINDING_SHADOW_FACES, BINDING_SHADOW_MAPS, BINDING_SHADOW_SAMPLER};
use super::context::GpuContext;
use super::lights::ResolvedLight;
use super::views::{View, Views};
use crate::error::Error;
use gonio_scene::Light;

pub use self::faces::{FACE_RADIUS, FACES, face_view_proj, needed_faces};
pub use self::plan::{Placement, Plan, Tile, plan};

/// Depth format of the shadow maps.
pub const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// The range of every shadow map, metres: a face stores distance / range. One range for all
/// lights keeps the light record free of it (the depth is a float, so its precision is relative
/// to the distance whatever the range); beyond it nothing casts a shadow.
pub const SHADOW_RANGE_M: f32 = 10_000.0;
/// Side of an atlas page, texels (16 MiB): small enough that the last, partly used page wastes
/// little of the budget, large enough that a 4,096-light scene is drawn in a few dozen passes.
/// A size asked for above it gets pages of its own size.
pub const PAGE_SIZE: u32 = 2048;
/// The smallest face: 64² texels (96 KiB a light). At 2.5 m a texel then covers about 8 cm of
/// floor, a soft but placed shadow; below it a light goes unshadowed rather than blur further.
pub const MIN_FACE_SIZE: u32 = 64;
/// Names a warning lists before it says how many more.
const NAMES_LISTED: usize = 8;

/// What the scene asks of shadows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShadowSettings {
    /// Side of one face in texels for the most important lights, before the budget (rounded
    /// down to a power of two).
    pub size: u32,
    /// Most bytes all shadow maps together may take.
    pub budget_bytes: u64,
}

/// One face to draw: its view slot and its tile (on the page being drawn).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct FaceDraw {
    /// The slot of the face's view in [`ShadowMaps::views`].
    pub view: usize,
    /// Where it goes.
    pub tile: Tile,
}

/// What a slot holds now.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cube {
    light: usize,
    placement: Placement,
    position: [f32; 3],
    /// Bit f: face f is rendered for `position`.
    valid: u8,
}

#[derive(Debug, Default)]
struct State {
    /// Per slot.
    cubes: Vec<Option<Cube>>,
    /// Faces rendered by the last update.
    last_faces: usize,
}

/// The shadow atlas of one scene.
pub(crate) struct ShadowMaps {
    settings: ShadowSettings,
    plan: Plan,
    /// Light → slot (its cube record and six view slots), −1 for a light that casts no shadow.
    assignment: Vec<i32>,
    /// Slot → light.
    slots: Vec<usize>,
    /// The pages the texture holds, and their side.
    page_capacity: u32,
    page: u32,
    texture: wgpu::Texture,
    page_views: Vec<wgpu::TextureView>,
    faces: wgpu::Buffer,
    pub views: Views,
    pub bind_group: wgpu::BindGroup,
    sampler: wgpu::Sampler,
    warning: Option<String>,
    state: Mutex<State>,
}

/// The importance of each light ([`plan`]): its peak candela at full output.
fn importance(lights: &[Light]) -> Vec<f64> {
    lights.iter().map(|l| l.candela_scale.abs()).collect()
}

impl ShadowMaps {
    /// The atlas for `lights`, light i shadowed where `shadowed[i]`.
    pub fn new(
        ctx: &GpuContext,
        settings: ShadowSettings,
        lights: &[Light],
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
        let plan = plan_for(ctx, settings, lights, shadowed);
        let (texture, page_views) = create_atlas(ctx, plan.page, plan.pages, 0);
        let faces = faces_buffer(ctx, 1);
        let bind_group = bind_group(ctx, &texture, &sampler, &faces);
        let mut maps = ShadowMaps {
            settings,
            page_capacity: plan.pages,
            page: plan.page,
            plan,
            assignment: Vec::new(),
            slots: Vec::new(),
            texture,
            page_views,
            faces,
            views: Views::new(ctx, 6),
            bind_group,
            sampler,
            warning: None,
            state: Mutex::new(State::default()),
        };
        maps.apply(ctx, lights, maps.plan.clone());
        Ok(maps)
    }

    /// The plan in use.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The size asked for.
    pub fn requested_size(&self) -> u32 {
        self.settings.size
    }

    /// Each light's slot, −1 for a light that casts no shadow.
    pub fn cubes(&self) -> &[i32] {
        &self.assignment
    }

    /// The budget warning of the last plan, if lights went unshadowed.
    pub fn warning(&self) -> Option<&str> {
        self.warning.as_deref()
    }

    /// Faces rendered by the last frame.
    pub fn last_faces(&self) -> usize {
        self.state
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .last_faces
    }

    /// Follows a new set of lights (`shadowed[i]`: light i casts shadows): a light whose tiles
    /// stay where they were keeps its rendered faces; the atlas is made again when it needs more
    /// pages (or another page size).
    pub fn set_lights(
        &mut self,
        ctx: &GpuContext,
        lights: &[Light],
        shadowed: &[bool],
    ) -> Result<(), Error> {
        let plan = plan_for(ctx, self.settings, lights, shadowed);
        self.apply(ctx, lights, plan);
        Ok(())
    }

    fn apply(&mut self, ctx: &GpuContext, lights: &[Light], plan: Plan) {
        let state = self.state.get_mut().unwrap_or_else(|p| p.into_inner());
        let mut rebind = false;
        if plan.pages > self.page_capacity || plan.page != self.page {
            // More pages of the same size (a light added): the faces rendered so far are copied
            // over and kept, rather than every light's map rendered again; only the new pages
            // are cleared. Pages of another size hold no face.
            let grown = plan.page == self.page;
            let old = if grown { self.page_capacity } else { 0 };
            let (texture, page_views) = create_atlas(ctx, plan.page, plan.pages, old);
            if grown {
                copy_pages(ctx, &self.texture, &texture, plan.page, old);
            } else {
                state.cubes.clear();
            }
            (self.texture, self.page_views) = (texture, page_views);
            self.page_capacity = plan.pages;
            self.page = plan.page;
            rebind = true;
        }
        let slots: Vec<usize> = (0..plan.placements.len())
            .filter(|&i| plan.placements[i].is_some())
            .collect();
        let records = plan.records(&slots);
        if (records.len() * 4) as u64 > self.faces.size() {
            self.faces = faces_buffer(ctx, records.len());
            rebind = true;
        }
        ctx.queue()
            .write_buffer(&self.faces, 0, bytemuck::cast_slice(&records));
        if 6 * slots.len() > self.views.capacity() {
            self.views = Views::new(ctx, 6 * slots.len());
        }
        if rebind {
            self.bind_group = bind_group(ctx, &self.texture, &self.sampler, &self.faces);
        }
        // A tile keeps its rendered faces for the light that has it now, which `update` keeps
        // while that light stands where they were rendered from: a light whose tiles did not
        // move keeps its faces even when lights added before it shift its index (the viewer
        // adds a light before an array's members).
        let mut kept: Vec<Cube> = state.cubes.drain(..).flatten().collect();
        state.cubes = slots
            .iter()
            .map(|&light| {
                let p = plan.placements[light]?;
                let k = kept.iter().position(|c| c.placement == p)?;
                let mut c = kept.swap_remove(k);
                c.light = light;
                Some(c)
            })
            .collect();
        let mut assignment = vec![-1; plan.placements.len()];
        for (k, &light) in slots.iter().enumerate() {
            assignment[light] = k as i32;
        }
        self.warning = plan.warning(self.settings.budget_bytes >> 20, |i| {
            lights
                .get(i)
                .map_or_else(|| i.to_string(), |l| l.name.clone())
        });
        self.assignment = assignment;
        self.slots = slots;
        self.plan = plan;
    }

    /// Records the depth passes of every face a light needs that is not rendered for its
    /// position, with `record_page` (the shadow-depth pass: one pass per page, each face into
    /// its tile), into `encoder`; writes the face views through the queue first.
    pub fn update(
        &self,
        ctx: &GpuContext,
        lights: &[ResolvedLight],
        all_faces: bool,
        mut record_page: impl FnMut(&mut wgpu::CommandEncoder, &Views, &wgpu::TextureView, &[FaceDraw]),
        encoder: &mut wgpu::CommandEncoder,
    ) -> Result<(), Error> {
        let mut state = self.state.lock().unwrap_or_else(|p| p.into_inner());
        let mut faces = 0;
        let mut draws: Vec<Vec<FaceDraw>> = vec![Vec::new(); self.page_views.len()];
        for (slot, &i) in self.slots.iter().enumerate() {
            let (Some(light), Some(placement)) = (lights.get(i), self.plan.placements[i]) else {
                continue;
            };
            let fresh = Cube {
                light: i,
                placement,
                position: light.position,
                valid: 0,
            };
            let Some(entry) = state.cubes.get_mut(slot) else {
                continue;
            };
            if !entry.is_some_and(|c| c.light == i && c.position == light.position) {
                // Moved, or new to this tile: every face is stale.
                *entry = Some(fresh);
            }
            let current = entry.get_or_insert(fresh);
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
                    inv_range: 1.0 / SHADOW_RANGE_M,
                })
                .collect();
            self.views.write(ctx, 6 * slot, &face_views)?;
            for f in (0..6).filter(|f| todo & (1 << f) != 0) {
                let tile = self.plan.tile(placement, f);
                if let Some(page) = draws.get_mut(tile.page as usize) {
                    page.push(FaceDraw {
                        view: 6 * slot + f,
                        tile,
                    });
                    faces += 1;
                }
            }
            current.valid |= todo;
        }
        for (page, list) in draws.iter().enumerate() {
            if !list.is_empty() {
                record_page(encoder, &self.views, &self.page_views[page], list);
            }
        }
        state.last_faces = faces;
        Ok(())
    }
}

/// The plan for `lights` on `ctx`'s adapter.
fn plan_for(
    ctx: &GpuContext,
    settings: ShadowSettings,
    lights: &[Light],
    shadowed: &[bool],
) -> Plan {
    let limits = ctx.device().limits();
    plan(
        settings,
        shadowed,
        &importance(lights),
        limits.max_texture_dimension_2d,
        limits.max_texture_array_layers,
    )
}

/// A storage buffer for `records` cube records.
fn faces_buffer(ctx: &GpuContext, records: usize) -> wgpu::Buffer {
    ctx.device().create_buffer(&wgpu::BufferDescriptor {
        label: Some("shadow faces"),
        size: 4 * records.max(1) as u64,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// Copies the first `pages` pages of `page²` texels of atlas `from` into atlas `to`.
fn copy_pages(ctx: &GpuContext, from: &wgpu::Texture, to: &wgpu::Texture, page: u32, pages: u32) {
    let mut encoder = ctx
        .device()
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("shadow atlas grown"),
        });
    let at = |texture| wgpu::TexelCopyTextureInfo {
        texture,
        mip_level: 0,
        origin: wgpu::Origin3d::ZERO,
        aspect: wgpu::TextureAspect::All,
    };
    encoder.copy_texture_to_texture(
        at(from),
        at(to),
        wgpu::Extent3d {
            width: page,
            height: page,
            depth_or_array_layers: pages,
        },
    );
    ctx.queue().submit([encoder.finish()]);
}

/// An atlas of `pages` pages of `page²` texels, every page from `clear_from` on cleared to
/// "nothing there" (the ones before are copied into by `copy_pages`).
fn create_atlas(
    ctx: &GpuContext,
    page: u32,
    pages: u32,
    clear_from: u32,
) -> (wgpu::Texture, Vec<wgpu::TextureView>) {
    let texture = crate::gpu::texture_layers(
        ctx.device(),
        "shadow atlas",
        [page, page, pages],
        SHADOW_FORMAT,
        // Copied from and into when the atlas grows by pages (`copy_pages`).
        wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC
            | wgpu::TextureUsages::COPY_DST,
    );
    let page_views: Vec<wgpu::TextureView> = (0..pages)
        .map(|layer| {
            texture.create_view(&wgpu::TextureViewDescriptor {
                label: Some("shadow page"),
                dimension: Some(wgpu::TextureViewDimension::D2),
                base_array_layer: layer,
                array_layer_count: Some(1),
                ..Default::default()
            })
        })
        .collect();
    // A new texture reads as depth 0 (all shadowed); a face is cleared again before it is drawn,
    // but a tile no light has drawn yet should not read as an occluder either.
    let mut encoder = ctx
        .device()
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("shadow clear"),
        });
    for view in page_views.iter().skip(clear_from as usize) {
        let _ = page_pass(&mut encoder, view, wgpu::LoadOp::Clear(1.0));
    }
    ctx.queue().submit([encoder.finish()]);
    (texture, page_views)
}

/// Begins a depth-only pass into one page, loaded as it is or cleared to 1 (the maps' range).
pub(crate) fn page_pass<'a>(
    encoder: &'a mut wgpu::CommandEncoder,
    view: &'a wgpu::TextureView,
    load: wgpu::LoadOp<f32>,
) -> wgpu::RenderPass<'a> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("shadow page"),
        color_attachments: &[],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view,
            depth_ops: Some(wgpu::Operations {
                load,
                store: wgpu::StoreOp::Store,
            }),
            stencil_ops: None,
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

fn bind_group(
    ctx: &GpuContext,
    texture: &wgpu::Texture,
    sampler: &wgpu::Sampler,
    faces: &wgpu::Buffer,
) -> wgpu::BindGroup {
    let view = texture.create_view(&wgpu::TextureViewDescriptor {
        label: Some("shadow atlas"),
        dimension: Some(wgpu::TextureViewDimension::D2Array),
        ..Default::default()
    });
    ctx.device().create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("shadow"),
        layout: &ctx.layouts.shadow,
        entries: &[
            bindings::view(BINDING_SHADOW_MAPS, &view),
            bindings::sampler(BINDING_SHADOW_SAMPLER, sampler),
            bindings::whole(BINDING_SHADOW_FACES, faces),
        ],
    })
}
