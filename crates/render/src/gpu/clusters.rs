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
//! **A relative tolerance** (`[render] cull_relative`, a fraction f, default 0: off) is for
//! buildings, where hundreds of lights each add a little everywhere and a list exact to
//! 0.1 lx in total must keep nearly all of them. The lists then keep their lights brightest
//! bound first, each with the sum of the bounds from it to the end of the list; a fragment
//! stops as soon as that sum is below f times the least channel of what it has gathered. What
//! it skips is then less than `cull_lux` (the lights left out of the list) plus f × E (the rest
//! of the list), E its unculled illuminance in each channel. Such lists never take the
//! every-light path for being dense: the order is what lets a fragment stop.
//!
//! The lists are made on the CPU (the depth slices spread over its threads), when the view,
//! the shading mode, the lights, their LDTs or the threshold changed since the last frame; the
//! last two are kept, so frames alternating two modes on one view upload them again. A list
//! keeps the lights in index order, so a culled frame adds the same terms in the same order as
//! the unculled one, less those it skips.

use std::sync::{Mutex, PoisonError};

use bytemuck::{Pod, Zeroable};
use glam::{DMat3, DVec3, Mat4};

use super::context::GpuContext;
use super::lights::GpuLight;

/// Tiles across, tiles up and depth slices of the cluster grid.
pub const CLUSTER_DIMS: [u32; 3] = [16, 9, 24];
/// Clusters in the grid.
pub const CLUSTER_COUNT: usize = (CLUSTER_DIMS[0] * CLUSTER_DIMS[1] * CLUSTER_DIMS[2]) as usize;
/// The count of a cluster whose fragments shade every light (`ALL_LIGHTS` in `cluster.wgsl`).
pub(crate) const ALL_LIGHTS: u32 = u32::MAX;
/// Most words the list buffer holds (64 MiB; 4,854 lights per cluster on average at the full
/// grid, half as many with a relative tolerance's two words per light), within the adapter's
/// storage-binding limit.
const MAX_INDICES: u64 = 1 << 24;
/// Bins of a [`Profile`].
pub const PROFILE_BINS: usize = 128;

/// The most an LDT lookup can return (any channel) in any direction whose polar angle θ is at
/// least θ_j, for bins j = 0‥[`PROFILE_BINS`] with cos θ_j = 1 − 2j / PROFILE_BINS (uniform in
/// cos θ: bin 0 is the whole sphere and holds the peak); never increasing with j.
pub type Profile = [f32; PROFILE_BINS];

/// The bin of a direction whose polar angle has cosine `cos_theta` (its θ_j is not past θ).
fn bin(cos_theta: f64) -> usize {
    let j = ((1.0 - cos_theta) * (PROFILE_BINS as f64 / 2.0)).floor();
    (j.max(0.0) as usize).min(PROFILE_BINS - 1)
}

/// The [`Profile`] of a `size × size` LDT layer of `linear` texels as uploaded (f32, rounded up
/// past the half-float rounding, 2⁻¹¹ relative). A lookup at polar angle θ (radius ½θ/π from the
/// centre) reads texels whose centres lie within √2 texels of it; one more texel covers the f32
/// rounding of the shader's θ, as in [`cos_reach`](super::ldt_array::cos_reach). So a texel at
/// radius ρ is read by no direction beyond θ = 2π(ρ + (√2 + 1)/n), and counts in every bin up
/// to that angle. Texels past the disc and its margin (the corners) are never read.
pub(crate) fn profile(linear: &[[f32; 3]], size: u32) -> Profile {
    let n = f64::from(size);
    let margin = (std::f64::consts::SQRT_2 + 1.0) / n;
    let mut p = [0.0f32; PROFILE_BINS];
    for (k, t) in linear.iter().enumerate() {
        let v = t.iter().fold(0.0f32, |m, c| {
            if c.is_finite() {
                m.max(*c)
            } else {
                f32::INFINITY
            }
        });
        if v <= 0.0 {
            continue;
        }
        let (i, j) = ((k as u32 % size) as f64, (k as u32 / size) as f64);
        let rho = ((i + 0.5) / n - 0.5).hypot((j + 0.5) / n - 0.5);
        if rho > 0.5 + margin {
            continue;
        }
        let theta = (2.0 * std::f64::consts::PI * (rho + margin)).min(std::f64::consts::PI);
        let last = bin(theta.cos());
        p[last] = p[last].max(v);
    }
    for j in (0..PROFILE_BINS - 1).rev() {
        p[j] = p[j].max(p[j + 1]);
    }
    p.map(|v| v * (1.0 + 1.0 / 1024.0))
}

/// A light as the assignment sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Reach {
    /// Position, metres.
    pub position: DVec3,
    /// Unit main axis S.
    pub aim: DVec3,
    /// The most candela it sends beyond each polar angle ([`Profile`] × its colour's largest
    /// channel); all zero when it gives nothing.
    pub candela: Profile,
}

impl Reach {
    /// The light `g` with the profiles of the LDT layers (`profiles[k]` for LDT k); `point`
    /// when the frame ignores the LDTs (`Shading::Point`: the colour alone, in every direction).
    pub fn of(g: &GpuLight, profiles: &[Profile], point: bool) -> Reach {
        let colour = g.colour.iter().fold(0.0f32, |m, c| m.max(*c));
        let candela = match usize::try_from(g.layer) {
            _ if g.enabled == 0 => [0.0; PROFILE_BINS],
            // The layer of ones, or the LDT ignored.
            Err(_) => [colour; PROFILE_BINS],
            Ok(_) if point => [colour; PROFILE_BINS],
            Ok(k) => profiles
                .get(k)
                .map_or([f32::INFINITY; PROFILE_BINS], |p| p.map(|v| v * colour)),
        };
        Reach {
            position: DVec3::from(g.position.map(f64::from)),
            aim: DVec3::from(g.aim.map(f64::from)).normalize_or(DVec3::Z),
            candela,
        }
    }

    /// The most candela it sends in any direction.
    fn peak(&self) -> f64 {
        f64::from(self.candela[0])
    }

    /// The most lux it can add anywhere in the ball of `radius` around `centre`, at least `d2`
    /// square metres away.
    fn bound(&self, d2: f64, centre: DVec3, radius: f64) -> f64 {
        if d2 <= 0.0 {
            return f64::INFINITY;
        }
        let v = centre - self.position;
        let dist = v.length();
        if dist <= radius {
            return self.peak() / d2;
        }
        // The smallest polar angle into the ball: β − γ, β the angle of its centre from the
        // axis and γ = asin(r / dist) its angular radius, as a cosine without any acos.
        let cos_b = (v.dot(self.aim) / dist).clamp(-1.0, 1.0);
        let sin_g = radius / dist;
        let cos_g = (1.0 - sin_g * sin_g).max(0.0).sqrt();
        if cos_b >= cos_g {
            return self.peak() / d2;
        }
        let sin_b = (1.0 - cos_b * cos_b).max(0.0).sqrt();
        let cos_min = cos_b * cos_g + sin_b * sin_g;
        f64::from(self.candela[bin(cos_min)]) / d2
    }
}

/// The cluster grid of one view.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Grid {
    /// The matrix the grid was made from, as the shader gets it.
    pub view_proj: Mat4,
    /// Inverse of the 3 × 3 of rows 0, 1 and 3 (x, y and w without their constant terms).
    inverse: DMat3,
    /// The constant terms of rows 0, 1 and 3.
    constant: DVec3,
    /// Depth where the exponential slices begin (slice 0 is the eye to here).
    pub z1: f64,
    /// Depth of the far end of the last slice.
    pub far: f64,
    /// The scene's box, padded: every fragment lies in it.
    scene: (DVec3, DVec3),
}

impl Grid {
    /// The grid of `view_proj` over the scene box `bounds` (min, max); `None` when the matrix is
    /// not a perspective or nothing of the box is in front of the eye.
    pub fn new(view_proj: Mat4, bounds: (DVec3, DVec3)) -> Option<Grid> {
        let m = view_proj.as_dmat4();
        let (r0, r1, r3) = (m.row(0), m.row(1), m.row(3));
        // An orthographic (or affine) matrix has w = 1 everywhere: no depth to slice.
        if r3.truncate().length() < 1e-9 {
            return None;
        }
        let rows = DMat3::from_cols(r0.truncate(), r1.truncate(), r3.truncate()).transpose();
        let det = rows.determinant();
        if !(det.is_finite() && det.abs() > 1e-12) {
            return None;
        }
        let (lo, hi) = bounds;
        let far = (0..8)
            .map(|k| {
                let c = DVec3::new(
                    if k & 1 == 0 { lo.x } else { hi.x },
                    if k & 2 == 0 { lo.y } else { hi.y },
                    if k & 4 == 0 { lo.z } else { hi.z },
                );
                r3.truncate().dot(c) + r3.w
            })
            .fold(f64::NEG_INFINITY, f64::max);
        if !(far.is_finite() && far > 0.0) {
            return None;
        }
        // A little beyond the box, so its farthest corner is inside the last slice.
        let far = far * 1.001 + 1e-3;
        // Slice 0 ends at 1/200 of the depth range, at least half a metre in (nearer, few
        // fragments fall and thin slices buy nothing), and never past half the range.
        let z1 = (far / 200.0).max(0.5).min(far * 0.5);
        Some(Grid {
            view_proj,
            inverse: rows.inverse(),
            constant: DVec3::new(r0.w, r1.w, r3.w),
            z1,
            far,
            scene: (lo - pad(lo, hi), hi + pad(lo, hi)),
        })
    }

    /// Where the fragments of a cluster can be: its box within the scene's, or `None` when they
    /// do not meet (no geometry there, nothing to light).
    pub fn occupied_box(&self, ix: u32, iy: u32, iz: u32) -> Option<(DVec3, DVec3)> {
        let (lo, hi) = self.cluster_box(ix, iy, iz);
        let (lo, hi) = (lo.max(self.scene.0), hi.min(self.scene.1));
        lo.cmple(hi).all().then_some((lo, hi))
    }

    /// Slices per e-fold of depth past `z1`: slice = 1 + ⌊ln(w / z1) · this⌋.
    pub fn log_scale(&self) -> f64 {
        f64::from(CLUSTER_DIMS[2] - 1) / (self.far / self.z1).ln()
    }

    /// The depth where slice `k` begins (`k` = the slice count: the far end).
    pub fn slice_start(&self, k: u32) -> f64 {
        match k {
            0 => 0.0,
            k => {
                let t = f64::from(k - 1) / f64::from(CLUSTER_DIMS[2] - 1);
                self.z1 * (self.far / self.z1).powf(t)
            }
        }
    }

    /// The world point at normalised device coordinates (x, y) and depth w.
    pub fn point(&self, x: f64, y: f64, w: f64) -> DVec3 {
        let c = self.constant;
        self.inverse * DVec3::new(x * w - c.x, y * w - c.y, w - c.z)
    }

    /// The world box (min, max) of cluster (tile `ix` from the left, `iy` from the bottom,
    /// slice `iz`), padded for the f32 arithmetic of the shader that picks it.
    pub fn cluster_box(&self, ix: u32, iy: u32, iz: u32) -> (DVec3, DVec3) {
        let [nx, ny, _] = CLUSTER_DIMS.map(f64::from);
        let xs = [ix, ix + 1].map(|i| -1.0 + 2.0 * f64::from(i) / nx);
        let ys = [iy, iy + 1].map(|i| -1.0 + 2.0 * f64::from(i) / ny);
        let ws = [self.slice_start(iz), self.slice_start(iz + 1)];
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for x in xs {
            for y in ys {
                for w in ws {
                    let p = self.point(x, y, w);
                    lo = lo.min(p);
                    hi = hi.max(p);
                }
            }
        }
        (lo - pad(lo, hi), hi + pad(lo, hi))
    }
}

/// How far the box `(lo, hi)` is grown for the f32 arithmetic of the GPU (the shader that
/// picks a fragment's cluster, the vertices it interpolates).
fn pad(lo: DVec3, hi: DVec3) -> f64 {
    1e-4 * (hi - lo).length() + 1e-6 * lo.abs().max(hi.abs()).max_element() + 1e-6
}

/// Squared distance from `p` to the box `(lo, hi)` (0 inside).
fn distance2(p: DVec3, (lo, hi): (DVec3, DVec3)) -> f64 {
    let d = (lo - p).max(p - hi).max(DVec3::ZERO);
    d.length_squared()
}

/// The light lists of every cluster.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Assignment {
    /// Per cluster (index (slice · tiles up + tile y) · tiles across + tile x): the offset of
    /// its list in `indices` and its length, or [`ALL_LIGHTS`].
    pub ranges: Vec<[u32; 2]>,
    /// The lists, one after another: each in ascending light order, or, with a relative
    /// tolerance, brightest bound first with each light index followed by the bits of the f32
    /// sum of the bounds from it to the end of its list (two words per light).
    pub indices: Vec<u32>,
    /// Clusters that shade every light because their list did not fit.
    pub overflowed: usize,
    /// Clusters that shade every light because they would list at least 7/8 of them.
    pub dense: usize,
}

/// The light lists of `grid`'s clusters for `lights`, leaving out of each cluster lights whose
/// bounds add up to less than `cull_lux` (> 0), in at most `capacity` words; `relative`: the
/// lists of a relative tolerance (brightest first, with their sums; see the module doc). The
/// depth slices are shared among the CPU's threads; their lists are joined in cluster order.
pub(crate) fn assign(
    grid: &Grid,
    lights: &[Reach],
    cull_lux: f64,
    relative: bool,
    capacity: usize,
) -> Assignment {
    let [nx, ny, nz] = CLUSTER_DIMS;
    let per_slice = (nx * ny) as usize;
    // Below this, a light's bound is taken from its peak without finding its angle: all such
    // lights together stay below a quarter of the threshold.
    let faint = cull_lux / (4.0 * lights.len().max(1) as f64);
    let slice_lists = |iz: u32| -> Vec<Option<Vec<u32>>> {
        let (mut keep, mut left_out) = (Vec::new(), Vec::new());
        let mut lists = Vec::with_capacity(per_slice);
        for iy in 0..ny {
            for ix in 0..nx {
                let c = [ix, iy, iz];
                lists.push(cluster_list(
                    grid,
                    lights,
                    (cull_lux, relative),
                    faint,
                    c,
                    &mut keep,
                    &mut left_out,
                ));
            }
        }
        lists
    };
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, nz as usize);
    let mut slices: Vec<Vec<Option<Vec<u32>>>> = vec![Vec::new(); nz as usize];
    if threads == 1 {
        for (iz, slice) in slices.iter_mut().enumerate() {
            *slice = slice_lists(iz as u32);
        }
    } else {
        let slice_lists = &slice_lists;
        std::thread::scope(|scope| {
            let workers: Vec<_> = (0..threads)
                .map(|t| {
                    scope.spawn(move || {
                        (t..nz as usize)
                            .step_by(threads)
                            .map(|iz| (iz, slice_lists(iz as u32)))
                            .collect::<Vec<_>>()
                    })
                })
                .collect();
            for worker in workers {
                // A worker that failed leaves its slices empty: they shade every light below.
                for (iz, lists) in worker.join().unwrap_or_default() {
                    slices[iz] = lists;
                }
            }
        });
    }
    let mut out = Assignment {
        ranges: Vec::with_capacity(CLUSTER_COUNT),
        ..Default::default()
    };
    let stride = if relative { 2 } else { 1 };
    for slice in slices {
        let slice = if slice.len() == per_slice {
            slice
        } else {
            vec![None; per_slice]
        };
        for list in slice {
            let offset = out.indices.len();
            match list {
                None => {
                    out.ranges.push([0, ALL_LIGHTS]);
                    out.dense += 1;
                }
                Some(keep) if offset + keep.len() > capacity => {
                    out.ranges.push([0, ALL_LIGHTS]);
                    out.overflowed += 1;
                }
                Some(keep) => {
                    out.ranges
                        .push([offset as u32, (keep.len() / stride) as u32]);
                    out.indices.extend_from_slice(&keep);
                }
            }
        }
    }
    out
}

/// The list of cluster `[ix, iy, iz]` of `grid` in ascending light order (empty where it holds
/// no geometry), or `None` when it would hold at least 7/8 of the lights: shading the few
/// others too (they add what they add, exactly as unculled) is cheaper than reading an index
/// per light. With `relative`, the list of a relative tolerance instead: brightest bound
/// first, each index followed by its sum's bits, never `None`. `keep` and `left_out` are
/// scratch space.
fn cluster_list(
    grid: &Grid,
    lights: &[Reach],
    (cull_lux, relative): (f64, bool),
    faint: f64,
    [ix, iy, iz]: [u32; 3],
    keep: &mut Vec<(f64, u32)>,
    left_out: &mut Vec<(f64, u32)>,
) -> Option<Vec<u32>> {
    let Some(aabb) = grid.occupied_box(ix, iy, iz) else {
        return Some(Vec::new());
    };
    let centre = (aabb.0 + aabb.1) * 0.5;
    let radius = (aabb.1 - aabb.0).length() * 0.5;
    keep.clear();
    left_out.clear();
    let mut sum = 0.0;
    for (i, l) in lights.iter().enumerate() {
        let peak = l.peak();
        if peak.is_nan() || peak <= 0.0 {
            continue;
        }
        let d2 = distance2(l.position, aabb);
        let mut bound = if d2 > 0.0 { peak / d2 } else { f64::INFINITY };
        if bound >= faint {
            bound = l.bound(d2, centre, radius);
        }
        if bound >= cull_lux {
            keep.push((bound, i as u32));
        } else if bound > 0.0 {
            left_out.push((bound, i as u32));
            sum += bound;
        }
    }
    if sum >= cull_lux {
        // Many faint lights together: keep the brightest of them until what is left out adds
        // up to less than the threshold.
        left_out.sort_by(|a, b| b.0.total_cmp(&a.0));
        for &(b, i) in left_out.iter() {
            if sum < cull_lux * (1.0 - 1e-9) {
                break;
            }
            keep.push((b, i));
            sum -= b;
        }
    }
    if relative {
        keep.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        let mut words = vec![0; 2 * keep.len()];
        let mut rest = 0.0f64;
        for (k, &(b, i)) in keep.iter().enumerate().rev() {
            rest += b;
            words[2 * k] = i;
            // Rounded up, so the f32 never says less than the f64 sum.
            let r = rest as f32;
            let r = if f64::from(r) < rest { r.next_up() } else { r };
            words[2 * k + 1] = r.to_bits();
        }
        return Some(words);
    }
    if !keep.is_empty() && keep.len() * 8 >= lights.len() * 7 {
        return None;
    }
    keep.sort_unstable_by_key(|&(_, i)| i);
    Some(keep.iter().map(|&(_, i)| i).collect())
}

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
    /// The relative tolerance; 0: lists in light order, one word per light.
    pub relative: f32,
    pub _pad: f32,
}

/// What the last frame's clustering did (for the benchmarks and `--verbose`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ClusterStats {
    /// Whether the lists are in use (off: threshold 0, no perspective, no lights, no geometry).
    pub enabled: bool,
    /// The threshold, lux.
    pub cull_lux: f64,
    /// The relative tolerance (0: off).
    pub cull_relative: f64,
    /// Light indices in all lists together.
    pub indices: usize,
    /// The longest list.
    pub max_lights: usize,
    /// Clusters that shade every light because their list did not fit.
    pub overflowed: usize,
    /// Clusters that shade every light because they would list at least 7/8 of them (reading
    /// an index per light would cost more than the few lights it skips).
    pub dense: usize,
    /// Milliseconds the CPU took to make the lists (0 when they were reused).
    pub assign_ms: f64,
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
    pub cull_relative: f64,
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
    /// The stats of the last frame.
    stats: ClusterStats,
    /// The lists made last, oldest first, at most [`RECENT`].
    recent: Vec<(Key, Made)>,
}

/// Words the list buffer gets for `lights` lights on `device`: every light in every cluster,
/// two words each (a relative tolerance's lists), if that fits, else what the limits allow.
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
    /// and relative tolerance `cull_relative`.
    pub fn new(
        ctx: &GpuContext,
        lights: usize,
        bounds: Option<(DVec3, DVec3)>,
        (cull_lux, cull_relative): (f64, f64),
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
                8 * CLUSTER_COUNT as u64,
                wgpu::BufferUsages::STORAGE,
            ),
            indices: buffer(
                "cluster lights",
                4 * capacity as u64,
                wgpu::BufferUsages::STORAGE,
            ),
            capacity,
            cull_lux,
            cull_relative,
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
        lights: &[GpuLight],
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
                cull_relative: self.cull_relative,
                ..Default::default()
            },
        };
        if let Some(grid) = grid {
            let reach: Vec<Reach> = lights
                .iter()
                .map(|g| Reach::of(g, profiles, point))
                .collect();
            let relative = self.cull_relative > 0.0;
            let a = assign(&grid, &reach, self.cull_lux, relative, self.capacity);
            made.params = ClusterParams {
                view_proj: grid.view_proj.to_cols_array_2d(),
                dims: CLUSTER_DIMS,
                enabled: 1,
                z1: grid.z1 as f32,
                log_scale: grid.log_scale() as f32,
                relative: if relative {
                    self.cull_relative as f32
                } else {
                    0.0
                },
                _pad: 0.0,
            };
            made.stats = ClusterStats {
                enabled: true,
                indices: a.indices.len() / if relative { 2 } else { 1 },
                max_lights: a
                    .ranges
                    .iter()
                    .filter(|r| r[1] != ALL_LIGHTS)
                    .map(|r| r[1] as usize)
                    .max()
                    .unwrap_or(0),
                overflowed: a.overflowed,
                dense: a.dense,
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
    use gonio_scene::Camera;

    /// A camera 1.7 m up at the edge of a 20 m floor, looking across it, and its grid.
    fn camera() -> (Camera, u32, u32) {
        let c = Camera {
            position: [0.0, 1.7, 12.0],
            look_at: [0.0, 0.0, 0.0],
            up: [0.0, 1.0, 0.0],
            fov_y: 60f64.to_radians(),
        };
        (c, 160, 90)
    }

    fn floor_box() -> (DVec3, DVec3) {
        (DVec3::new(-10.0, 0.0, -10.0), DVec3::new(10.0, 3.0, 10.0))
    }

    /// The candela of test light `k` at polar angle θ per candela of its peak: every third a
    /// 40° spot, every third a Lambertian downlight (cos θ, nothing upwards), the rest the same
    /// in every direction.
    fn shape(k: usize, cos_theta: f64) -> f64 {
        match k % 3 {
            0 => f64::from(u8::from(cos_theta >= 40f64.to_radians().cos())),
            1 => cos_theta.max(0.0),
            _ => 1.0,
        }
    }

    /// The exact profile of `shape(k, ·)`: its largest value at any θ ≥ θ_j (every shape is
    /// largest on the axis and never grows with θ, so that is its value at θ_j).
    fn exact_profile(k: usize, peak: f64) -> Profile {
        std::array::from_fn(|j| {
            let cos_j = 1.0 - 2.0 * j as f64 / PROFILE_BINS as f64;
            (peak * shape(k, cos_j)) as f32
        })
    }

    /// 64 lights 3 m up on an 8 × 8 grid over the floor, of 0.5 to 5 cd (reaching 0.1 lx at
    /// 2.2 to 7 m), every fifth off, and one outside the floor and the view (behind the camera,
    /// 3 cd in every direction).
    fn lights() -> Vec<(Reach, f64)> {
        let mut v: Vec<(Reach, f64)> = (0..64)
            .map(|k| {
                let (i, j) = ((k % 8) as f64, (k / 8) as f64);
                let peak = if k % 5 == 4 {
                    0.0
                } else {
                    0.5 + (k % 7) as f64 * 0.75
                };
                let reach = Reach {
                    position: DVec3::new(-8.75 + 2.5 * i, 3.0, -8.75 + 2.5 * j),
                    aim: DVec3::NEG_Y,
                    candela: exact_profile(k, peak),
                };
                (reach, peak)
            })
            .collect();
        v.push((
            Reach {
                position: DVec3::new(0.0, 2.0, 13.0),
                aim: DVec3::NEG_Y,
                candela: [3.0; PROFILE_BINS],
            },
            3.0,
        ));
        v
    }

    /// A small deterministic generator in [0, 1).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// The world point at normalised device coordinates (x, y) and depth `w` along the view
    /// direction, from the camera model itself (its basis and field of view), not the matrix.
    fn camera_point(c: &Camera, w_px: u32, h_px: u32, x: f64, y: f64, w: f64) -> DVec3 {
        let b = c.basis();
        let t = (c.fov_y * 0.5).tan();
        let aspect = f64::from(w_px) / f64::from(h_px);
        DVec3::from(c.position)
            + w * (DVec3::from(b.forward)
                + DVec3::from(b.right) * (x * t * aspect)
                + DVec3::from(b.up) * (y * t))
    }

    /// The most test light `k` (peak `peak`) can add at `p`: its candela towards `p` over d².
    fn most_lux(k: usize, l: &Reach, peak: f64, p: DVec3) -> f64 {
        let d = p - l.position;
        let cos_theta = d.normalize().dot(l.aim);
        let shape = if k == 64 { 1.0 } else { shape(k, cos_theta) };
        peak * shape / d.length_squared()
    }

    #[test]
    fn lists_hold_every_light_whose_sphere_meets_the_cluster_and_leave_out_less_than_the_threshold()
    {
        let (cam, w, h) = camera();
        let grid = Grid::new(cam.view_proj(w, h), floor_box()).expect("a perspective");
        let with_peaks = lights();
        let lights: Vec<Reach> = with_peaks.iter().map(|l| l.0).collect();
        let cull = 0.1;
        let a = assign(&grid, &lights, cull, false, usize::MAX);
        assert_eq!(a.ranges.len(), CLUSTER_COUNT);
        assert_eq!(a.overflowed, 0);
        let [nx, ny, nz] = CLUSTER_DIMS;
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        let mut listed_total = 0usize;
        for iz in 0..nz {
            for iy in 0..ny {
                for ix in 0..nx {
                    let k = ((iz * ny + iy) * nx + ix) as usize;
                    let [off, n] = a.ranges[k];
                    if n == ALL_LIGHTS {
                        // Every light: nothing left out.
                        listed_total += lights.len();
                        continue;
                    }
                    let list = &a.indices[off as usize..(off + n) as usize];
                    listed_total += list.len();
                    assert!(
                        list.windows(2).all(|p| p[0] < p[1]),
                        "ascending, no repeats"
                    );
                    // The cluster's piece of frustum from the camera model: its box from
                    // its eight corners, and points inside it.
                    let x = |i: u32| -1.0 + 2.0 * f64::from(i) / f64::from(nx);
                    let y = |i: u32| -1.0 + 2.0 * f64::from(i) / f64::from(ny);
                    let (w0, w1) = (grid.slice_start(iz), grid.slice_start(iz + 1));
                    let (mut lo, mut hi) = (DVec3::splat(f64::MAX), DVec3::splat(f64::MIN));
                    for (cx, cy, cw) in [
                        (x(ix), y(iy), w0),
                        (x(ix + 1), y(iy), w0),
                        (x(ix), y(iy + 1), w0),
                        (x(ix + 1), y(iy + 1), w0),
                        (x(ix), y(iy), w1),
                        (x(ix + 1), y(iy), w1),
                        (x(ix), y(iy + 1), w1),
                        (x(ix + 1), y(iy + 1), w1),
                    ] {
                        let p = camera_point(&cam, w, h, cx, cy, cw);
                        lo = lo.min(p);
                        hi = hi.max(p);
                    }
                    // Fragments lie on the scene's geometry, so within its box: the part of
                    // the cluster there.
                    let (scene_lo, scene_hi) = floor_box();
                    let (lo, hi) = (lo.max(scene_lo), hi.min(scene_hi));
                    if !lo.cmple(hi).all() {
                        continue;
                    }
                    // Brute force: every lit light whose reach sphere, radius √(I/E) for its
                    // peak I, meets that box, and that shines the same in every direction, is
                    // listed.
                    for (i, (l, peak)) in with_peaks.iter().enumerate() {
                        let nearest = l.position.clamp(lo, hi);
                        let uniform = i == 64 || i % 3 == 2;
                        if *peak > 0.0
                            && uniform
                            && (nearest - l.position).length_squared() <= peak / cull
                        {
                            assert!(
                                list.contains(&(i as u32)),
                                "cluster {ix},{iy},{iz}: light {i} meets it but is not listed"
                            );
                        }
                    }
                    // At points inside the piece, what the unlisted lights can add together
                    // is below the threshold.
                    for _ in 0..12 {
                        let px = x(ix) + (x(ix + 1) - x(ix)) * rng.next();
                        let py = y(iy) + (y(iy + 1) - y(iy)) * rng.next();
                        let pw = w0 + (w1 - w0) * rng.next();
                        let p = camera_point(&cam, w, h, px, py, pw.max(1e-3));
                        let (blo, bhi) = grid.cluster_box(ix, iy, iz);
                        assert!(
                            p.cmpge(blo).all() && p.cmple(bhi).all(),
                            "{p} outside the box of cluster {ix},{iy},{iz}"
                        );
                        if !(p.cmpge(scene_lo).all() && p.cmple(scene_hi).all()) {
                            continue;
                        }
                        let left_out: f64 = with_peaks
                            .iter()
                            .enumerate()
                            .filter(|(i, _)| !list.contains(&(*i as u32)))
                            .map(|(i, (l, peak))| most_lux(i, l, *peak, p))
                            .sum();
                        assert!(
                            left_out < cull,
                            "cluster {ix},{iy},{iz}: {left_out} lx left out at {p}"
                        );
                    }
                }
            }
        }
        // And it culls: on average a cluster lists under a quarter of the lights.
        let mean = listed_total as f64 / CLUSTER_COUNT as f64;
        assert!(
            mean < 0.25 * lights.len() as f64,
            "{mean} lights per cluster"
        );
        // The light behind the camera reaches the near floor: it is listed somewhere.
        assert!(
            a.indices.contains(&64),
            "the light outside the view is culled"
        );
        // The lights that are off are listed nowhere.
        assert!(!a.indices.contains(&4) && !a.indices.contains(&9));
    }

    #[test]
    fn relative_lists_hold_the_same_lights_brightest_first_with_sums_that_bound_their_rest() {
        let (cam, w, h) = camera();
        let grid = Grid::new(cam.view_proj(w, h), floor_box()).unwrap();
        let with_peaks = lights();
        let lights: Vec<Reach> = with_peaks.iter().map(|l| l.0).collect();
        let exact = assign(&grid, &lights, 0.1, false, usize::MAX);
        let rel = assign(&grid, &lights, 0.1, true, usize::MAX);
        assert_eq!(rel.dense, 0, "never the every-light path for being dense");
        let (scene_lo, scene_hi) = floor_box();
        let mut rng = Rng(0x2545_F491_4F6C_DD1D);
        let mut checked = 0;
        for (k, (&[off, n], &[eoff, en])) in rel.ranges.iter().zip(&exact.ranges).enumerate() {
            assert_ne!(n, ALL_LIGHTS);
            let words = &rel.indices[off as usize..(off + 2 * n) as usize];
            let listed: Vec<u32> = words.iter().step_by(2).copied().collect();
            let sums: Vec<f64> = words
                .iter()
                .skip(1)
                .step_by(2)
                .map(|b| f64::from(f32::from_bits(*b)))
                .collect();
            // The same lights as the exact list (all of them where that one is dense).
            let mut sorted = listed.clone();
            sorted.sort_unstable();
            if en == ALL_LIGHTS {
                assert!(8 * sorted.len() >= 7 * lights.len(), "cluster {k}");
            } else {
                let e = &exact.indices[eoff as usize..(eoff + en) as usize];
                assert_eq!(sorted, e, "cluster {k}");
            }
            // Sums never grow along the list, and each is at least what the lights from there
            // on can add at points of the cluster (the hand bound `most_lux`).
            assert!(
                sums.windows(2).all(|p| p[0] >= p[1]),
                "cluster {k}: {sums:?}"
            );
            let (iz, rest) = (k as u32 / (CLUSTER_DIMS[0] * CLUSTER_DIMS[1]), k as u32);
            let (iy, ix) = (
                (rest / CLUSTER_DIMS[0]) % CLUSTER_DIMS[1],
                rest % CLUSTER_DIMS[0],
            );
            let (lo, hi) = grid.cluster_box(ix, iy, iz);
            let (lo, hi) = (lo.max(scene_lo), hi.min(scene_hi));
            if listed.is_empty() || !lo.cmple(hi).all() {
                continue;
            }
            for _ in 0..4 {
                let t = DVec3::new(rng.next(), rng.next(), rng.next());
                let p = lo + (hi - lo) * t;
                for (j, &sum) in sums.iter().enumerate() {
                    let most: f64 = listed[j..]
                        .iter()
                        .map(|&i| {
                            let (l, peak) = &with_peaks[i as usize];
                            most_lux(i as usize, l, *peak, p)
                        })
                        .sum();
                    assert!(
                        most <= sum * (1.0 + 1e-6),
                        "cluster {k} at {j}: {most} > {sum}"
                    );
                }
                checked += 1;
            }
        }
        assert!(checked > 100, "{checked} points checked");
    }

    #[test]
    fn a_zero_or_overflowing_budget_and_odd_matrices_fall_back_to_every_light() {
        let (cam, w, h) = camera();
        let grid = Grid::new(cam.view_proj(w, h), floor_box()).unwrap();
        let lights: Vec<Reach> = lights().iter().map(|l| l.0).collect();
        // Room for 100 indices: the clusters past it shade every light.
        let a = assign(&grid, &lights, 0.1, false, 100);
        assert!(a.indices.len() <= 100);
        assert!(a.overflowed > 0);
        let all = a.ranges.iter().filter(|r| r[1] == ALL_LIGHTS).count();
        assert_eq!(all, a.overflowed + a.dense);
        // An orthographic view has no depth to slice; a box behind the eye has nothing to cut.
        let ortho = Mat4::orthographic_rh(-5.0, 5.0, -3.0, 3.0, 0.1, 50.0);
        assert!(Grid::new(ortho, floor_box()).is_none());
        let behind = (DVec3::new(-1.0, 0.0, 20.0), DVec3::new(1.0, 1.0, 30.0));
        assert!(Grid::new(cam.view_proj(w, h), behind).is_none());
        // The slices run from the eye to the far corner of the box, contiguous and growing.
        assert_eq!(grid.slice_start(0), 0.0);
        let far_corner = DVec3::new(10.0, 0.0, -10.0) - DVec3::from(cam.position);
        let depth = far_corner.dot(DVec3::from(cam.basis().forward));
        let end = grid.slice_start(CLUSTER_DIMS[2]);
        assert!(end >= depth && end < depth * 1.01, "{end} vs {depth}");
        for k in 1..CLUSTER_DIMS[2] {
            let (a, b) = (grid.slice_start(k), grid.slice_start(k + 1));
            // What the shader computes for a depth inside slice k.
            let mid = (a * b).sqrt();
            let s = 1.0 + ((mid / grid.z1).ln() * grid.log_scale()).floor();
            assert_eq!(s as u32, k, "depth {mid}");
        }
    }

    #[test]
    fn reach_takes_the_ldt_profile_times_the_colour() {
        let g = GpuLight {
            position: [1.0, 2.0, 3.0],
            layer: 1,
            aim: [0.0, -1.0, 0.0],
            enabled: 1,
            orient: [1.0, 0.0, 0.0],
            cos_reach: 0.5,
            side: [0.0, 0.0, -1.0],
            shadow_cube: -1,
            colour: [100.0, 250.0, 80.0],
            _pad2: 0.0,
        };
        let profiles = [[0.5; PROFILE_BINS], [3.0; PROFILE_BINS]];
        assert_eq!(
            Reach::of(&g, &profiles, false).candela,
            [750.0; PROFILE_BINS]
        );
        // Point shading ignores the LDT: the colour, everywhere; so does a light without one.
        assert_eq!(
            Reach::of(&g, &profiles, true).candela,
            [250.0; PROFILE_BINS]
        );
        let none = GpuLight { layer: -1, ..g };
        assert_eq!(
            Reach::of(&none, &profiles, false).candela,
            [250.0; PROFILE_BINS]
        );
        // Off: nothing.
        let off = GpuLight { enabled: 0, ..g };
        assert_eq!(
            Reach::of(&off, &profiles, false).candela,
            [0.0; PROFILE_BINS]
        );
    }

    #[test]
    fn a_profile_bounds_every_lookup_beyond_its_angle_and_is_zero_past_the_reach() {
        // A 64² layer: 8 inside radius 0.1 (θ < 36°), 0.5 out to radius 0.25 (θ < 90°),
        // 0 beyond, and 99 in the corners, which no lookup reads.
        let n = 64u32;
        let texels: Vec<[f32; 3]> = (0..n * n)
            .map(|k| {
                let (i, j) = (f64::from(k % n), f64::from(k / n));
                let rho = ((i + 0.5) / 64.0 - 0.5).hypot((j + 0.5) / 64.0 - 0.5);
                let v = if rho < 0.1 {
                    8.0
                } else if rho < 0.25 {
                    0.5
                } else if rho > 0.54 {
                    99.0
                } else {
                    0.0
                };
                [v as f32, (v * 0.5) as f32, 0.0]
            })
            .collect();
        let p = profile(&texels, n);
        let up = 1.0 + 1.0 / 1024.0;
        assert_eq!(p[0], 8.0 * up, "the peak, not the unread corners");
        assert!(p.windows(2).all(|w| w[0] >= w[1]), "never increasing");
        // Past the spot (36° + the bilinear footprint and one texel, 2π·(√2 + 1)/64 = 13.6°)
        // only 0.5 is left; past 90° + 13.6°, nothing.
        assert_eq!(p[bin(52f64.to_radians().cos())], 0.5 * up);
        assert_eq!(p[bin(105f64.to_radians().cos())], 0.0);
        // Against the CPU's bilinear sampler of the same texels at many directions.
        let ldt = gonio_scene::ldt::Ldt::new(n, texels, Default::default()).unwrap();
        for k in 0..2000 {
            let theta = std::f64::consts::PI * f64::from(k) / 2000.0;
            let phi = f64::from(k) * 2.399;
            let rho = 0.5 * theta / std::f64::consts::PI;
            let (s, t) = (0.5 + rho * phi.cos(), 0.5 - rho * phi.sin());
            let v = ldt.sample_st(s as f32, t as f32);
            let most = v.iter().fold(0.0f32, |m, c| m.max(*c));
            assert!(
                most <= p[bin(theta.cos())],
                "θ = {theta}: {most} > {}",
                p[bin(theta.cos())]
            );
        }
    }
}
