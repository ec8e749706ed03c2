//! Clustered light lists: which lights can reach each part of the view, so that a fragment
//! shades those only (clustered forward shading, after Olsson, Billeter and Assarsson 2012, in
//! the layout of Bevy's `bevy_pbr/src/cluster/`).
//!
//! **The clusters.** The view frustum is cut into [`CLUSTER_DIMS`] clusters: 16 × 9 tiles of
//! normalised device coordinates times 24 depth slices, the first from the eye to `z1`, the
//! others exponential from `z1` to the far end of the scene's bounding box (an infinite far
//! plane has no end of its own). The grid is made from the view-projection matrix alone
//! ([`Grid::new`]): for a perspective matrix, row 3 gives the depth w and rows 0, 1 and 3 fix
//! the world point of given (x, y, w), so a cluster's eight corners are three small solves and
//! its world box holds the piece of frustum. The fragment finds its cluster with the matrix the
//! lists were made for (not the view it is drawn with), so a list is only ever read for points
//! inside its own box.
//!
//! **Exactness.** A light adds at most I / d² lux at a point d metres away (cos ε ≤ 1, and
//! shadows only darken), I its candela towards the point. Each LDT layer has a [`Profile`]: the
//! most its lookup can return at any polar angle beyond θ (its texels, each counted as far out
//! as a bilinear lookup can read it, as `cos_reach` counts them), so the profile is the peak on
//! the axis and falls to exactly zero past the distribution's reach. Over a cluster's box each
//! light has the bound b = colour × profile(θ_min) / d_min², θ_min the smallest polar angle
//! from the light to the box's bounding sphere and d_min its distance to the box (the box is
//! the cluster's within the scene's bounding box: fragments lie on geometry). A light is left
//! out of a cluster only while the bounds of all the lights left out of it add up to less than
//! the threshold (`[render] cull_lux`, default
//! [`DEFAULT_CULL_LUX`](gonio_scene::desc::DEFAULT_CULL_LUX)); the brightest are kept first. So at
//! any point the lights a fragment skips add less than the threshold *together*, and the lux
//! differs from the unculled frame's by less than it. Each light alone is kept within a reach
//! sphere of radius √(I_max / E), E the threshold, also a light outside the view that reaches
//! the visible floor: the test is by world boxes, not by what is on screen.
//!
//! **Fallbacks**, which shade every light rather than lose one: clustering off (threshold 0),
//! a matrix that is not a perspective (orthographic: nothing to slice by depth), a fragment
//! outside the frustum the lists were made for (behind it, beside it, beyond the last slice:
//! a view drawn without [`Renderer::prepare_clusters`](crate::Renderer::prepare_clusters)), and
//! a cluster whose list no longer fits the index buffer. A cluster that would list at least 7/8
//! of the lights takes the same path on purpose: reading an index per light costs more than
//! the few lights it would skip (on lavapipe every storage read is a loop over the SIMD lanes),
//! and shading every light is the unculled frame itself.
//!
//! **A relative tolerance** (`[render] tolerance`, a fraction f, default 0.02) is for
//! buildings, where hundreds of lights each add a little everywhere and a list exact to
//! 0.1 lx in total must keep nearly all of them. Far lights are then merged, not dropped: a
//! light tree (module `tree`, after Walter et al., "Lightcuts", 2005) groups lights of one
//! kind, each node shaded as one of its lights carrying the node's intensity, and each cluster
//! gets a cut through it, entries (representative, scale) in ascending light order, with the
//! sum ε of its merged entries' error bounds over the cluster (visibility bounded by 1). The
//! faintest entries are left out while they add less than `cull_lux` / 2, as above. The cut
//! is planned from an estimate of the cluster's lux; the fragment then checks it against what
//! it gathered, Ẽ (the least channel): the exact lux E of what it shaded is at least Ẽ − ε, so
//! where ε (1 + f) ≤ f Ẽ + `cull_lux` / 2 the merged entries err by at most f E + `cull_lux` /
//! 2, and with the entries left out the pixel is within f E + `cull_lux` of the exact sum of
//! all lights. Where the check fails (a wall facing away, deep shadow) the fragment shades
//! every light instead, exactly. So a cut costs more than its entries, and a cluster takes
//! it only where it holds at most [`CUT_SHARE`] of the entries of the cluster's exact list
//! (made as without a tolerance), else that list (scales 1, ε = 0, never a second pass); a
//! cluster whose list and cut would both hold at least 7/8 of the lights takes the every-light
//! path. `cull_lux` 0 is still clustering off, the exact frame.
//!
//! The lists are made on the CPU (the depth slices spread over its threads), when the view,
//! the shading mode, the lights, their LDTs or the threshold changed since the last frame; the
//! last two are kept, so frames alternating two modes on one view upload them again. A list
//! keeps the lights in index order, so a culled frame adds the same terms in the same order as
//! the unculled one, less those it skips.

mod assign;
mod grid;
mod reach;
mod tree;

use std::sync::{Arc, Mutex, PoisonError};

use bytemuck::{Pod, Zeroable};
use glam::{DVec3, Mat4};

pub use self::assign::CUT_SHARE;
use self::assign::{Assignment, Mode, assign};
use self::grid::Grid;
use self::reach::Reach;
use self::tree::LightTree;
use super::context::GpuContext;
use super::ldt_reach::Profile;
use super::lights::ResolvedLight;

/// Tiles across, tiles up and depth slices of the cluster grid.
pub const CLUSTER_DIMS: [u32; 3] = [16, 9, 24];
/// Clusters in the grid.
pub const CLUSTER_COUNT: usize = (CLUSTER_DIMS[0] * CLUSTER_DIMS[1] * CLUSTER_DIMS[2]) as usize;
/// The count of a cluster whose fragments shade every light (`ALL_LIGHTS` in `cluster.wgsl`).
pub(crate) const ALL_LIGHTS: u32 = u32::MAX;
/// Most words the list buffer holds (64 MiB; 4,854 lights per cluster on average at the full
/// grid, half as many with a relative tolerance's two words per entry), within the adapter's
/// storage-binding limit.
const MAX_INDICES: u64 = 1 << 24;
/// `ClusterParams` in `shaders/cluster.wgsl` (96 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub(crate) struct ClusterParams {
    pub view_proj: [[f32; 4]; 4],
    pub dims: [u32; 3],
    /// 0: every fragment shades every light.
    pub enabled: u32,
    pub z1: f32,
    pub log_scale: f32,
    /// The relative tolerance; 0: lists in light order, one word per light; else cuts
    /// through the light tree, two words per entry (light, scale).
    pub tolerance: f32,
    /// The absolute part of the error the merged entries may make, lux (half `cull_lux`).
    pub merge_lux: f32,
}

/// What the last frame's clustering did (for the benchmarks and `--verbose`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ClusterStats {
    /// Whether the lists are in use (off: threshold 0, no perspective, no lights, no geometry).
    pub enabled: bool,
    /// The threshold, lux.
    pub cull_lux: f64,
    /// The relative tolerance (0: exact lists, no light tree).
    pub tolerance: f64,
    /// Entries (light indices, or with a tolerance representatives of tree nodes) in all
    /// lists together.
    pub indices: usize,
    /// The longest list (with a tolerance: the largest cut).
    pub max_lights: usize,
    /// Entries per list, on average over the clusters that hold geometry and a list.
    pub mean_lights: f64,
    /// Clusters that shade every light because their list did not fit.
    pub overflowed: usize,
    /// Clusters that shade every light because they would list at least 7/8 of them (reading
    /// an index per light would cost more than the few lights it skips).
    pub dense: usize,
    /// Clusters whose box meets the scene's (those a fragment can be in).
    pub occupied: usize,
    /// With a relative tolerance: clusters that shade a cut with merged entries; the others
    /// shade their exact list, where the cut would not hold at most [`CUT_SHARE`] of its
    /// entries.
    pub cuts: usize,
    /// Milliseconds the CPU took to make the lists (0 when they were reused).
    pub assign_ms: f64,
    /// Whether the lists save next to nothing: under [`SAVES_NOTHING`] of the shading over
    /// the clusters a fragment can be in (dense and overflowed clusters count every light), or
    /// the lists are off. The frame is then drawn with the forward pipeline that reads no list
    /// and shades every light: the unculled frame, within the threshold of the lists' sum.
    pub every_light: bool,
}

/// What the lists were made for: the view matrix's bits and whether LDTs were ignored.
type Key = ([u32; 16], bool);

/// The cluster buffers of a scene and what they hold.
pub(crate) struct Clusters {
    pub params: wgpu::Buffer,
    pub ranges: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    /// Indices `indices` has room for.
    capacity: usize,
    /// The threshold, lux; 0 = off.
    pub cull_lux: f64,
    /// The relative tolerance, a fraction; 0 = off (exact to `cull_lux`).
    pub tolerance: f64,
    /// The share of its exact list's entries a cluster's cut may hold and be taken
    /// ([`CUT_SHARE`] unless set).
    pub cut_share: f64,
    /// The scene's bounding box, `None` without geometry.
    bounds: Option<(DVec3, DVec3)>,
    /// What is uploaded and what was made lately.
    state: Mutex<State>,
}

/// Lists made for one key, kept to upload again.
struct Made {
    params: ClusterParams,
    assignment: Assignment,
    stats: ClusterStats,
}

/// How many made lists are kept (a view in two shading modes).
const RECENT: usize = 2;

/// What [`Clusters`] knows between frames.
#[derive(Default)]
struct State {
    /// The key of the lists in the buffers (`None`: nothing valid is uploaded, and the params
    /// say "every light").
    uploaded: Option<Key>,
    /// The stats of the last frame (`every_light` says what the uploaded lists are).
    stats: ClusterStats,
    /// The lists made last, oldest first, at most [`RECENT`].
    recent: Vec<(Key, Made)>,
    /// The light tree of the lights, made for point shading or not (kept until they change).
    tree: Option<(bool, Arc<LightTree>)>,
}

/// Words the list buffer gets for `lights` lights on `device`: every light in every cluster,
/// two words each (a relative tolerance's cuts), if that fits, else what the limits allow.
fn capacity_for(device: &wgpu::Device, lights: usize) -> usize {
    let limits = device.limits();
    let by_limit = limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size)
        / 4;
    let want = (CLUSTER_COUNT as u64).saturating_mul(2 * lights.max(1) as u64);
    want.min(by_limit).clamp(1, MAX_INDICES) as usize
}

impl Clusters {
    /// Buffers for `lights` lights over geometry within `bounds`, with threshold `cull_lux`
    /// and relative tolerance `tolerance`.
    pub fn new(
        ctx: &GpuContext,
        lights: usize,
        bounds: Option<(DVec3, DVec3)>,
        (cull_lux, tolerance): (f64, f64),
    ) -> Clusters {
        let device = ctx.device();
        let buffer = |label, size: u64, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: usage | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let capacity = capacity_for(device, lights);
        let clusters = Clusters {
            params: buffer(
                "cluster params",
                std::mem::size_of::<ClusterParams>() as u64,
                wgpu::BufferUsages::UNIFORM,
            ),
            ranges: buffer(
                "cluster ranges",
                16 * CLUSTER_COUNT as u64,
                wgpu::BufferUsages::STORAGE,
            ),
            indices: buffer(
                "cluster lights",
                4 * capacity as u64,
                wgpu::BufferUsages::STORAGE,
            ),
            capacity,
            cull_lux,
            tolerance,
            cut_share: CUT_SHARE,
            bounds,
            state: Mutex::new(State::default()),
        };
        clusters.write_off(ctx);
        clusters
    }

    /// The scene's bounding box the grid ends at.
    pub fn bounds(&self) -> Option<(DVec3, DVec3)> {
        self.bounds
    }

    /// Whether `lights` lights want a larger list buffer than this one.
    pub fn too_small_for(&self, device: &wgpu::Device, lights: usize) -> bool {
        capacity_for(device, lights) > self.capacity
    }

    /// Forgets the lists (the lights, their LDTs or the threshold changed): until the next
    /// [`Clusters::prepare`], every fragment shades every light.
    pub fn invalidate(&mut self, ctx: &GpuContext) {
        let state = self.state.get_mut().unwrap_or_else(PoisonError::into_inner);
        state.uploaded = None;
        state.recent.clear();
        state.tree = None;
        self.write_off(ctx);
    }

    fn write_off(&self, ctx: &GpuContext) {
        let params = ClusterParams {
            dims: CLUSTER_DIMS,
            ..ClusterParams::zeroed()
        };
        ctx.queue()
            .write_buffer(&self.params, 0, bytemuck::bytes_of(&params));
    }

    /// Whether the uploaded lists save nothing (see [`ClusterStats::every_light`]) or none are
    /// uploaded: the frame is drawn without reading them (the forward pass's `CLUSTERED` = 0
    /// pipeline), since on lavapipe finding the cluster and reading its entries costs every
    /// light a storage read whether the list is every light or not.
    pub fn every_light(&self) -> bool {
        let state = self.state.lock().unwrap_or_else(PoisonError::into_inner);
        state.uploaded.is_none() || state.stats.every_light
    }

    /// The stats of the last prepared frame.
    pub fn stats(&self) -> ClusterStats {
        self.state
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .stats
    }

    /// Makes and uploads the lists for `view_proj` and `lights` (with the LDTs' `profiles`;
    /// `point` when the frame ignores LDTs), unless the uploaded ones were made for the same.
    pub fn prepare(
        &self,
        ctx: &GpuContext,
        view_proj: Mat4,
        point: bool,
        lights: &[ResolvedLight],
        profiles: &[Profile],
    ) {
        let key: Key = (view_proj.to_cols_array().map(f32::to_bits), point);
        let mut state = self.state.lock().unwrap_or_else(PoisonError::into_inner);
        if state.uploaded == Some(key) {
            state.stats.assign_ms = 0.0;
            return;
        }
        // The benchmarks alternate shading modes on one view: lists made a frame ago are
        // uploaded again rather than made again.
        if let Some(k) = state.recent.iter().position(|(k, _)| *k == key) {
            let (_, made) = state.recent.remove(k);
            self.upload(ctx, &made);
            state.stats = ClusterStats {
                assign_ms: 0.0,
                ..made.stats
            };
            state.uploaded = Some(key);
            state.recent.push((key, made));
            return;
        }
        let start = std::time::Instant::now();
        let grid = (self.cull_lux > 0.0 && !lights.is_empty())
            .then_some(self.bounds)
            .flatten()
            .and_then(|b| Grid::new(view_proj, b));
        let off = ClusterParams {
            dims: CLUSTER_DIMS,
            ..ClusterParams::zeroed()
        };
        let mut made = Made {
            params: off,
            assignment: Assignment::default(),
            stats: ClusterStats {
                cull_lux: self.cull_lux,
                tolerance: self.tolerance,
                every_light: true,
                ..Default::default()
            },
        };
        if let Some(grid) = grid {
            let reach: Vec<Reach> = lights
                .iter()
                .map(|g| Reach::of(g, profiles, point))
                .collect();
            let merged = self.tolerance > 0.0;
            let cached = state
                .tree
                .as_ref()
                .filter(|(p, _)| *p == point)
                .map(|(_, t)| Arc::clone(t));
            let tree = match cached {
                _ if !merged => None,
                Some(t) => Some(t),
                None => {
                    let t = Arc::new(tree_of(lights, &reach, point));
                    state.tree = Some((point, Arc::clone(&t)));
                    Some(t)
                }
            };
            let mode = match &tree {
                Some(t) if merged => Mode::Tree(t, self.tolerance, self.cut_share),
                _ => Mode::Exact,
            };
            let a = assign(&grid, &reach, self.cull_lux, mode, self.capacity);
            made.params = ClusterParams {
                view_proj: grid.view_proj.to_cols_array_2d(),
                dims: CLUSTER_DIMS,
                enabled: 1,
                z1: grid.z1 as f32,
                log_scale: grid.log_scale() as f32,
                tolerance: if merged { self.tolerance as f32 } else { 0.0 },
                merge_lux: if merged {
                    (self.cull_lux * 0.5) as f32
                } else {
                    0.0
                },
            };
            let listed: Vec<usize> = a
                .ranges
                .iter()
                .filter(|r| r[1] != ALL_LIGHTS && r[1] > 0)
                .map(|r| r[1] as usize)
                .collect();
            made.stats = ClusterStats {
                enabled: true,
                indices: a.indices.len() / if merged { 2 } else { 1 },
                max_lights: listed.iter().copied().max().unwrap_or(0),
                mean_lights: listed.iter().sum::<usize>() as f64 / listed.len().max(1) as f64,
                overflowed: a.overflowed,
                dense: a.dense,
                occupied: a.occupied,
                cuts: a.cuts,
                every_light: every_light(&a, lights.len(), merged),
                ..made.stats
            };
            made.assignment = a;
        }
        made.stats.assign_ms = start.elapsed().as_secs_f64() * 1e3;
        self.upload(ctx, &made);
        state.stats = made.stats;
        state.uploaded = Some(key);
        state.recent.push((key, made));
        if state.recent.len() > RECENT {
            state.recent.remove(0);
        }
    }

    /// Writes `made` into the buffers.
    fn upload(&self, ctx: &GpuContext, made: &Made) {
        let queue = ctx.queue();
        let a = &made.assignment;
        if made.params.enabled != 0 {
            queue.write_buffer(&self.ranges, 0, bytemuck::cast_slice(&a.ranges));
            if !a.indices.is_empty() {
                queue.write_buffer(&self.indices, 0, bytemuck::cast_slice(&a.indices));
            }
        }
        queue.write_buffer(&self.params, 0, bytemuck::bytes_of(&made.params));
    }
}

/// Whether the lists of `a` for `n` lights (two words an entry when `merged`) save less than
/// [`SAVES_NOTHING`] of the shading: the clusters a fragment can be in shade all but that
/// share of the lights on average (by cluster, not by pixel: the CPU does not know the
/// pixels).
fn every_light(a: &Assignment, n: usize, merged: bool) -> bool {
    let entries = a.indices.len() / if merged { 2 } else { 1 };
    let shaded = (entries + n * (a.dense + a.overflowed)) as f64;
    let all = (n * a.occupied.max(1)) as f64;
    shaded >= (1.0 - SAVES_NOTHING) * all
}

/// The share of the shading below which the lists save nothing worth their reads. On lavapipe
/// finding the cluster and reading its entries made the paper's workload (its eight lights
/// listed in nearly every cluster, 1.2 % of the shading saved) about 7 % slower than shading
/// every light without them; on a GPU the reads are cheaper, so the rule is kept for views
/// where the lists all but never skip a light.
pub const SAVES_NOTHING: f64 = 1.0 / 32.0;

/// The light tree of `lights` (their `reach` as the frame sees them; `point`: LDTs ignored).
fn tree_of(lights: &[ResolvedLight], reach: &[Reach], point: bool) -> LightTree {
    let shape: Vec<i32> = lights
        .iter()
        .map(|g| if point || g.layer < 0 { -1 } else { g.layer })
        .collect();
    let c: Vec<f64> = lights
        .iter()
        .map(|g| f64::from(g.colour.iter().fold(0.0f32, |m, c| m.max(*c))))
        .collect();
    let chroma: Vec<[f32; 3]> = lights
        .iter()
        .zip(&c)
        .map(|(g, &c)| g.colour.map(|v| (f64::from(v) / c) as f32))
        .collect();
    LightTree::new(reach, &shape, &chroma, &c)
}

/// The bounding box of `points`, `None` if there are none.
pub(crate) fn bounds(points: impl Iterator<Item = [f32; 3]>) -> Option<(DVec3, DVec3)> {
    points.fold(None, |b, p| {
        let p = DVec3::from(p.map(f64::from));
        Some(b.map_or((p, p), |(lo, hi): (DVec3, DVec3)| (lo.min(p), hi.max(p))))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An assignment of `occupied` clusters: `dense` of them every light, the others lists of
    /// `len` entries each (one word an entry).
    fn lists(occupied: usize, dense: usize, len: u32) -> Assignment {
        let listed = occupied - dense;
        Assignment {
            ranges: Vec::new(),
            indices: vec![0; listed * len as usize],
            overflowed: 0,
            dense,
            occupied,
            cuts: 0,
        }
    }

    #[test]
    fn lists_that_save_under_a_32nd_of_the_shading_are_not_read() {
        // 100 clusters of 8 lights: 90 dense, 10 lists of 6: 2 × 10 = 20 of 800 shadings
        // saved, 2.5 % < 1/32.
        assert!(every_light(&lists(100, 90, 6), 8, false));
        // 10 lists of 4: 40 of 800, 5 % ≥ 1/32: read.
        assert!(!every_light(&lists(100, 90, 4), 8, false));
        // Two words an entry with a tolerance: the same count of entries.
        let mut two = lists(100, 90, 4);
        two.indices = vec![0; 2 * 10 * 4];
        assert!(!every_light(&two, 8, true));
        // Empty lists where a fragment can be (no light reaches there) save their lights.
        assert!(!every_light(&lists(100, 90, 0), 8, false));
        // Every cluster dense.
        assert!(every_light(&lists(100, 100, 0), 8, false));
    }
}
