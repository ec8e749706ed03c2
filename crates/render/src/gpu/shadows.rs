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

use std::sync::Mutex;

use glam::{Mat4, Vec3};

use super::bindings::{self, BINDING_SHADOW_FACES, BINDING_SHADOW_MAPS, BINDING_SHADOW_SAMPLER};
use super::context::GpuContext;
use super::lights::GpuLight;
use super::views::{View, Views};
use crate::error::Error;
use gonio_scene::Light;

/// Depth format of the shadow maps.
pub const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// The angle from a cube face's axis to its corners, acos(1/√3).
pub const FACE_RADIUS: f32 = 0.955_316_6;
/// Geometry nearer to a light than this (metres) casts no shadow (the luminaire's own housing
/// is not modelled).
const NEAR_M: f32 = 0.005;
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
    /// Side of one face in texels for the most important lights, before the budget (rounded
    /// down to a power of two).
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

/// Where a light's six faces lie: tiles of `size²` texels, face f at texel `offset + f·size²`
/// of the atlas counted page after page, in Morton order within a page.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Placement {
    /// Side of each face, texels.
    pub size: u32,
    /// The first face's first texel in the atlas's order.
    pub offset: u64,
}

/// One face's tile: the page (array layer) and its top-left texel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Tile {
    /// Array layer.
    pub page: u32,
    /// Left column, texels.
    pub x: u32,
    /// Top row, texels.
    pub y: u32,
    /// Side, texels.
    pub size: u32,
}

/// The atlas for a set of lights: its page size and count, each light's tiles, and the lights
/// the budget left unshadowed.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Side of a page, texels.
    pub page: u32,
    /// Pages used (at least one, so the binding always exists).
    pub pages: u32,
    /// Per light: its faces' place, `None` for a light without a shadow.
    pub placements: Vec<Option<Placement>>,
    /// Shadowed lights the budget could not hold, least important last.
    pub dropped: Vec<usize>,
    /// The budget, MiB, that would hold every shadowed light at [`MIN_FACE_SIZE`] (or the
    /// smallest size asked for); 0 when nothing was dropped.
    pub budget_mb_for_all: u64,
    /// Lights that asked for a shadow.
    pub shadowed: usize,
    /// The face size asked for, after rounding to a power of two and to the page.
    pub top: u32,
}

/// Texels of the six faces of one light at `size`.
fn cube_texels(size: u32) -> u64 {
    6 * u64::from(size) * u64::from(size)
}

/// The largest power of two ≤ `n` (1 for 0).
fn floor_pow2(n: u32) -> u32 {
    if n == 0 {
        1
    } else {
        1 << (31 - n.leading_zeros())
    }
}

/// Page side and the most pages a budget of `budget_bytes` allows on an adapter whose textures
/// are at most `max_dim` wide and `max_layers` deep, for faces of at most `top` texels.
fn pages_for(top: u32, budget_bytes: u64, max_dim: u32, max_layers: u32) -> (u32, u64) {
    let mut page = PAGE_SIZE.max(top).min(floor_pow2(max_dim));
    // A budget below one page: a smaller page (faces larger than it are then halved).
    while page > 16 && u64::from(page) * u64::from(page) * 4 > budget_bytes {
        page /= 2;
    }
    let pages = (budget_bytes / (u64::from(page) * u64::from(page) * 4)).min(u64::from(max_layers));
    (page, pages)
}

/// The atlas for lights `shadowed[i]` (casts a shadow) of importance `importance[i]` (peak
/// candela; larger is more important, ties go to the earlier light), within `settings`, on an
/// adapter whose 2D textures are at most `max_dim` texels wide and `max_layers` layers deep.
pub fn plan(
    settings: ShadowSettings,
    shadowed: &[bool],
    importance: &[f64],
    max_dim: u32,
    max_layers: u32,
) -> Plan {
    let asked = floor_pow2(settings.size.clamp(16, 8192));
    let (page, pages_max) = pages_for(asked, settings.budget_bytes, max_dim, max_layers);
    let top = asked.min(page);
    let floor = MIN_FACE_SIZE.min(top);
    let capacity = pages_max * u64::from(page) * u64::from(page);
    let weight = |i: usize| {
        let w = importance.get(i).copied().unwrap_or(0.0);
        if w.is_nan() { 0.0 } else { w }
    };
    let mut order: Vec<usize> = (0..shadowed.len()).filter(|&i| shadowed[i]).collect();
    order.sort_by(|&a, &b| weight(b).total_cmp(&weight(a)).then(a.cmp(&b)));
    let kept = order
        .len()
        .min(usize::try_from(capacity / cube_texels(floor)).unwrap_or(usize::MAX));
    let dropped = order.split_off(kept);
    // Everyone at the top size, then halve from the least important up, pass after pass, until
    // the maps fit: the sizes never grow with rank, and two neighbouring sizes at most remain.
    let mut sizes = vec![top; order.len()];
    let mut total = order.len() as u64 * cube_texels(top);
    let mut i = order.len();
    while total > capacity {
        if i == 0 {
            i = order.len();
        }
        i -= 1;
        if sizes[i] > floor {
            total -= cube_texels(sizes[i]) - cube_texels(sizes[i] / 2);
            sizes[i] /= 2;
        }
    }
    // Largest first (the rank order), one after the other: every offset is then a multiple of
    // the tile's area, so no tile straddles a page and powers of two leave no gap.
    let mut placements = vec![None; shadowed.len()];
    let mut offset = 0;
    for (&light, &size) in order.iter().zip(&sizes) {
        placements[light] = Some(Placement { size, offset });
        offset += cube_texels(size);
    }
    let page_texels = u64::from(page) * u64::from(page);
    let budget_mb_for_all = if dropped.is_empty() {
        0
    } else {
        let need = (order.len() + dropped.len()) as u64 * cube_texels(floor);
        let mut mb = (need * 4).div_ceil(1 << 20);
        // The page rounding: the first budget whose pages hold them all.
        loop {
            let (p, n) = pages_for(asked, mb << 20, max_dim, max_layers);
            if n * u64::from(p) * u64::from(p) >= need || n == u64::from(max_layers) {
                break mb;
            }
            mb += 1;
        }
    };
    Plan {
        page,
        pages: u32::try_from(offset.div_ceil(page_texels).max(1)).unwrap_or(u32::MAX),
        placements,
        dropped,
        budget_mb_for_all,
        shadowed: shadowed.iter().filter(|&&s| s).count(),
        top,
    }
}

/// The x (even bits) and y (odd bits) of Morton index `m`.
fn morton(m: u64) -> (u32, u32) {
    let compact = |mut v: u64| {
        v &= 0x5555_5555_5555_5555;
        v = (v | (v >> 1)) & 0x3333_3333_3333_3333;
        v = (v | (v >> 2)) & 0x0F0F_0F0F_0F0F_0F0F;
        v = (v | (v >> 4)) & 0x00FF_00FF_00FF_00FF;
        v = (v | (v >> 8)) & 0x0000_FFFF_0000_FFFF;
        v = (v | (v >> 16)) & 0x0000_0000_FFFF_FFFF;
        v as u32
    };
    (compact(m), compact(m >> 1))
}

impl Plan {
    /// The tile of face `face` of a light placed at `p`.
    pub fn tile(&self, p: Placement, face: usize) -> Tile {
        let page_texels = u64::from(self.page) * u64::from(self.page);
        let area = u64::from(p.size) * u64::from(p.size);
        let at = p.offset + face as u64 * area;
        let (x, y) = morton((at % page_texels) / area);
        Tile {
            page: (at / page_texels) as u32,
            x: x * p.size,
            y: y * p.size,
            size: p.size,
        }
    }

    /// Each light's face size, 0 for a light without a shadow.
    pub fn sizes(&self) -> Vec<u32> {
        self.placements
            .iter()
            .map(|p| p.map_or(0, |p| p.size))
            .collect()
    }

    /// The largest face of any light (the size asked for when no light has one).
    pub fn largest(&self) -> u32 {
        self.placements
            .iter()
            .flatten()
            .map(|p| p.size)
            .max()
            .unwrap_or(self.top)
    }

    /// Bytes the atlas takes.
    pub fn bytes(&self) -> u64 {
        u64::from(self.pages) * u64::from(self.page) * u64::from(self.page) * 4
    }

    /// What the user should know when the budget left lights unshadowed: how many, which ones
    /// (`name(i)` for light i; the first [`NAMES_LISTED`]), and the key that raises it.
    pub fn warning(&self, budget_mb: u64, name: impl Fn(usize) -> String) -> Option<String> {
        if self.dropped.is_empty() {
            return None;
        }
        let mut names: Vec<String> = self
            .dropped
            .iter()
            .take(NAMES_LISTED)
            .map(|&i| format!("\"{}\"", name(i)))
            .collect();
        if self.dropped.len() > NAMES_LISTED {
            names.push(format!("and {} more", self.dropped.len() - NAMES_LISTED));
        }
        let floor = MIN_FACE_SIZE.min(self.top);
        Some(format!(
            "{} of {} shadowed lights cast no shadow: shadow_budget_mb = {budget_mb} holds {} \
             at {floor}² faces, the smallest (the least important by peak intensity go \
             unshadowed: {}); raise `[render] shadow_budget_mb` to {} for all of them, or set \
             `shadows = false` on lights that need none",
            self.dropped.len(),
            self.shadowed,
            self.shadowed - self.dropped.len(),
            names.join(", "),
            self.budget_mb_for_all
        ))
    }

    /// The face records the shader reads (`shadow_faces` in `shadow_atlas.wgsl`): six per
    /// slot, slot k for light `slots[k]`, each (u₀, v₀, size, page) with u₀, v₀ and size as
    /// fractions of the page; one zero record when there are none.
    fn records(&self, slots: &[usize]) -> Vec<[f32; 4]> {
        let page = self.page as f32;
        let mut records = Vec::with_capacity(6 * slots.len().max(1));
        for p in slots.iter().filter_map(|&l| self.placements[l]) {
            for f in 0..6 {
                let t = self.tile(p, f);
                records.push([
                    t.x as f32 / page,
                    t.y as f32 / page,
                    t.size as f32 / page,
                    t.page as f32,
                ]);
            }
        }
        if records.is_empty() {
            records.push([0.0; 4]);
        }
        records
    }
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
    /// Light → slot (its six face records and view slots), −1 for a light that casts no shadow.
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
        let (texture, page_views) = create_atlas(ctx, plan.page, plan.pages);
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
            (self.texture, self.page_views) = create_atlas(ctx, plan.page, plan.pages);
            self.page_capacity = plan.pages;
            self.page = plan.page;
            // A new atlas holds no face.
            state.cubes.clear();
            rebind = true;
        }
        let slots: Vec<usize> = (0..plan.placements.len())
            .filter(|&i| plan.placements[i].is_some())
            .collect();
        let records = plan.records(&slots);
        if (records.len() * 16) as u64 > self.faces.size() {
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
        // A light keeps its rendered faces where its tiles did not move.
        let mut kept: Vec<Option<Cube>> = vec![None; plan.placements.len()];
        for c in state.cubes.drain(..).flatten() {
            if let Some(k) = kept.get_mut(c.light) {
                *k = Some(c);
            }
        }
        state.cubes = slots
            .iter()
            .map(|&light| kept[light].filter(|c| Some(c.placement) == plan.placements[light]))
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
        lights: &[GpuLight],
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

/// A storage buffer for `records` face records.
fn faces_buffer(ctx: &GpuContext, records: usize) -> wgpu::Buffer {
    ctx.device().create_buffer(&wgpu::BufferDescriptor {
        label: Some("shadow faces"),
        size: 16 * records.max(1) as u64,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// An atlas of `pages` pages of `page²` texels, every page cleared to "nothing there".
fn create_atlas(
    ctx: &GpuContext,
    page: u32,
    pages: u32,
) -> (wgpu::Texture, Vec<wgpu::TextureView>) {
    let texture = ctx.device().create_texture(&wgpu::TextureDescriptor {
        label: Some("shadow atlas"),
        size: wgpu::Extent3d {
            width: page,
            height: page,
            depth_or_array_layers: pages,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: SHADOW_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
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
    for view in &page_views {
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

    /// lavapipe's limits: 16384² textures, 2048 layers.
    fn plan_of(size: u32, mb: u64, importance: &[f64]) -> Plan {
        let settings = ShadowSettings {
            size,
            budget_bytes: mb << 20,
        };
        plan(
            settings,
            &vec![true; importance.len()],
            importance,
            16384,
            2048,
        )
    }

    #[test]
    fn the_budget_halves_the_least_important_lights_first() {
        // 8 cubes at 1024² take 8 · 6 · 4 MiB = 192 MiB: all fit at the size asked for.
        let p = plan_of(1024, 192, &[1.0; 8]);
        assert_eq!(p.sizes(), vec![1024; 8]);
        assert_eq!(p.bytes(), 192 << 20);
        // 256 equal lights in 512 MiB (32 pages of 2048², 2^27 texels): at 512² they would take
        // 256 · 1.5 Mi texels = 384 Mi; halving the last x to 256² saves 1.125 Mi each, and
        // 384 − 1.125·x ≤ 128 first holds at x = 228. Ties go to the earlier light.
        let p = plan_of(1024, 512, &[1.0; 256]);
        let want: Vec<u32> = (0..256).map(|i| if i < 28 { 512 } else { 256 }).collect();
        assert_eq!(p.sizes(), want);
        assert!(p.dropped.is_empty() && p.pages == 32, "{} pages", p.pages);
        // Importance decides, not the order: the brightest light keeps the largest map.
        let p = plan_of(1024, 16, &[100.0, 3000.0, 200.0]);
        // One 2048² page (4 Mi texels): all at 512² is 4.5 Mi, the weakest (light 0) at 256²
        // makes it 3.375 Mi.
        assert_eq!(p.sizes(), vec![256, 512, 512]);
        let p = plan_of(1024, 16, &[100.0, 3000.0, 50.0, 200.0]);
        // 6 Mi at 512²; then the weakest two halve (lights 2, 0): 6 − 2 · 1.125 = 3.75 Mi.
        assert_eq!(p.sizes(), vec![256, 512, 256, 512]);
        // A size that is not a power of two is rounded down to one.
        assert_eq!(plan_of(1000, 512, &[1.0]).sizes(), vec![512]);
    }

    #[test]
    fn faces_pack_page_after_page_in_morton_order() {
        // 12 MiB: pages of 1024² (4 MiB, as 2048² would not fit), three of them (3 Mi texels).
        // Sizes 512, 256, 256 (4.5 Mi at 512²; halving the last two gives 2.25 Mi).
        let p = plan_of(1024, 12, &[3.0, 2.0, 1.0]);
        assert_eq!((p.page, p.sizes()), (1024, vec![512, 256, 256]));
        assert_eq!(p.pages, 3, "2.25 Mi texels on 1 Mi pages");
        let t = |l: usize, f: usize| {
            let t = p.tile(p.placements[l].unwrap(), f);
            (t.page, t.x, t.y, t.size)
        };
        // Light 0: four 512² tiles fill page 0 in Z order, faces 4 and 5 start page 1.
        assert_eq!(t(0, 0), (0, 0, 0, 512));
        assert_eq!(t(0, 1), (0, 512, 0, 512));
        assert_eq!(t(0, 2), (0, 0, 512, 512));
        assert_eq!(t(0, 3), (0, 512, 512, 512));
        assert_eq!(t(0, 4), (1, 0, 0, 512));
        assert_eq!(t(0, 5), (1, 512, 0, 512));
        // Light 1 at 1.5 Mi: page 1, 256² tile 8 (binary 1000: x = 0, y = 2).
        assert_eq!(t(1, 0), (1, 0, 512, 256));
        assert_eq!(t(1, 1), (1, 256, 512, 256));
        // Light 2 at 1.875 Mi: tile 14 (1110: x = 2, y = 3), its third face opens page 2.
        assert_eq!(t(2, 0), (1, 512, 768, 256));
        assert_eq!(t(2, 1), (1, 768, 768, 256));
        assert_eq!(t(2, 2), (2, 0, 0, 256));
    }

    #[test]
    fn no_two_tiles_overlap_and_every_tile_is_inside_its_page() {
        // A mix of sizes over several pages: 300 lights of varied importance in 40 MiB.
        let importance: Vec<f64> = (0..300).map(|i| ((i * 37) % 101) as f64).collect();
        let p = plan_of(1024, 40, &importance);
        let sizes = p.sizes();
        assert!(sizes.iter().any(|&s| s != sizes[0]), "{sizes:?}");
        let tiles: Vec<Tile> = p
            .placements
            .iter()
            .flatten()
            .flat_map(|&pl| (0..6).map(move |f| (pl, f)))
            .map(|(pl, f)| p.tile(pl, f))
            .collect();
        assert_eq!(tiles.len(), 6 * 300);
        for (a, t) in tiles.iter().enumerate() {
            assert!(t.page < p.pages && t.x + t.size <= p.page && t.y + t.size <= p.page);
            for u in &tiles[a + 1..] {
                let apart = t.page != u.page
                    || t.x + t.size <= u.x
                    || u.x + u.size <= t.x
                    || t.y + t.size <= u.y
                    || u.y + u.size <= t.y;
                assert!(apart, "{t:?} overlaps {u:?}");
            }
        }
        assert!(p.bytes() <= 40 << 20);
    }

    #[test]
    fn a_budget_too_small_for_all_drops_the_least_important_and_says_which() {
        // 1 MiB: one 512² page, 262,144 texels; a light at 64² takes 24,576: ten fit.
        let importance: Vec<f64> = (0..16).map(|i| 100.0 + i as f64).collect();
        let p = plan_of(1024, 1, &importance);
        assert_eq!(p.sizes().iter().filter(|&&s| s == 64).count(), 10);
        // The six weakest (lights 0..5) go, weakest last.
        assert_eq!(p.dropped, vec![5, 4, 3, 2, 1, 0]);
        // 16 · 24,576 texels = 1.5 MiB, on two 512² pages: 2 MiB.
        assert_eq!(p.budget_mb_for_all, 2);
        let w = p.warning(1, |i| format!("l{i}")).unwrap();
        assert!(
            w.starts_with("6 of 16 shadowed lights cast no shadow"),
            "{w}"
        );
        assert!(
            w.contains("\"l5\", \"l4\", \"l3\", \"l2\", \"l1\", \"l0\""),
            "{w}"
        );
        assert!(w.contains("`[render] shadow_budget_mb` to 2"), "{w}");
        assert!(!w.contains("l6"), "{w}");
        // A long list is cut after eight names.
        let p = plan_of(1024, 1, &[1.0; 30]);
        let w = p.warning(1, |i| format!("l{i}")).unwrap();
        assert!(w.contains("\"l10\"") && w.contains("and 12 more"), "{w}");
        assert!(!w.contains("\"l18\""), "{w}");
        // Enough budget: no warning.
        assert!(
            plan_of(1024, 2, &[1.0; 16])
                .warning(2, |i| i.to_string())
                .is_none()
        );
    }
}
