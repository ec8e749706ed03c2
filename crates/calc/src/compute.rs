//! Point-by-point illuminance on a grid from every enabled light of a scene.
//!
//! Direct: E = I(direction) · cos ε / d² per light and point, with I from the light's LDT
//! through the renderer's CPU sampler (the same texture the GPU reads) times the light's
//! candela scale and dimming ([`gonio_raycast::DirectLight`]). Colour temperature does not
//! change direct lux: the LDT's luminance is used. A light whose ray to the point is blocked by
//! any triangle gives nothing there.
//!
//! Interreflections ([`compute_with_indirect`]): a final gather at each point over a
//! [`gonio_radiosity::Indirect`] solution (rays over the hemisphere the grid faces, meeting
//! patches whose exitance is interpolated at the hit), the Rec. 709 luminance of the RGB
//! result, so coloured walls and light colours change the bounce as they should. No ambient
//! term either way.

use glam::DVec3;
use gonio_radiosity::{Field, Indirect};
use gonio_raycast::{DirectLight, Occluder, RayCache};
use gonio_scene::Scene;
use rayon::prelude::*;

use crate::grid::Grid;
use crate::stats::Stats;

/// The illuminance on one grid.
#[derive(Debug, Clone, PartialEq)]
pub struct GridResult {
    /// The points, as [`Grid::points`] orders them.
    pub points: Vec<[f64; 3]>,
    /// Maintained illuminance (MF × E) at each point, lux: direct, plus interreflections when
    /// [`GridResult::indirect`] says so.
    pub lux: Vec<f64>,
    /// The maintained direct part of `lux` at each point (all of it for direct light only).
    pub direct_lux: Vec<f64>,
    /// Per light (in the scene's order), its maintained direct average over the grid, lux; 0
    /// for a light that is off.
    pub per_light_avg: Vec<f64>,
    /// What interreflections `lux` includes; `None`: direct light only.
    pub indirect: Option<IndirectInfo>,
    /// Statistics of `lux`.
    pub stats: Stats,
    /// Whether the requirements are met; `None` when the grid states none.
    pub pass: Option<bool>,
}

/// How the interreflections in a [`GridResult`] were computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IndirectInfo {
    /// Bounces of the solution (the most any light needed).
    pub bounces: u32,
    /// Patch size, metres.
    pub patch_size: f64,
    /// Patches.
    pub patches: usize,
    /// Final-gather rays per point.
    pub gather_rays: u32,
}

impl GridResult {
    /// The maintained direct average, lux.
    pub fn e_avg_direct(&self) -> f64 {
        self.direct_lux.iter().sum::<f64>() / self.direct_lux.len().max(1) as f64
    }

    /// The share of Ē that is interreflected light (0 for direct light only).
    pub fn indirect_share(&self) -> f64 {
        if self.stats.e_avg > 0.0 {
            (1.0 - self.e_avg_direct() / self.stats.e_avg).max(0.0)
        } else {
            0.0
        }
    }

    /// "direct + interreflections (N bounces, patch size P m)" or "direct light only".
    pub fn method(&self) -> String {
        match &self.indirect {
            None => "direct light only".to_string(),
            Some(i) => format!(
                "direct + interreflections ({} bounces, patch size {} m)",
                i.bounces,
                gonio_canvas::significant(i.patch_size, 3)
            ),
        }
    }
}

/// [`compute`], plus the interreflections of `indirect` (made for this scene) by a final
/// gather of `rays` rays at each point; maintained like the direct light (MF × E).
pub fn compute_with_indirect(
    scene: &Scene,
    occluder: &Occluder,
    grid: &Grid,
    indirect: &Indirect,
    rays: u32,
) -> GridResult {
    compute_with_field(
        scene,
        occluder,
        grid,
        indirect,
        &indirect.field(&scene.lights),
        rays,
    )
}

/// [`compute_with_indirect`] with the exitance `field` given: made from `indirect`'s patches
/// for `scene`'s lights as they are, however it was combined (`gonio calc --fill` solves an
/// array's members as one).
pub fn compute_with_field(
    scene: &Scene,
    occluder: &Occluder,
    grid: &Grid,
    indirect: &Indirect,
    field: &Field,
    rays: u32,
) -> GridResult {
    let mut result = compute(scene, occluder, grid);
    let normal = DVec3::from(grid.normal);
    let mf = grid.maintenance_factor;
    let patches = indirect.patches();
    let gathered: Vec<f64> = result
        .points
        .par_iter()
        .enumerate()
        .map_init(
            || RayCache::new(0),
            |cache, (k, &p)| {
                let seed =
                    gonio_radiosity::DEFAULT_SEED ^ (k as u64).wrapping_mul(0x2545_f491_4f6c_dd1d);
                let rgb =
                    field.gather(patches, occluder, cache, DVec3::from(p), normal, rays, seed);
                mf * gonio_scene::luminance(rgb)
            },
        )
        .collect();
    for (e, g) in result.lux.iter_mut().zip(&gathered) {
        *e += g;
    }
    result.stats = Stats::of(&result.lux);
    result.pass = result.stats.pass(grid.required_lux, grid.required_u0);
    result.indirect = Some(IndirectInfo {
        bounces: indirect.report().bounces,
        patch_size: indirect.settings().patch_size,
        patches: patches.len(),
        gather_rays: rays,
    });
    result
}

/// Computes `grid` under every enabled light of `scene`, in parallel over the points: direct
/// light only.
///
/// Lights with `shadows = false` are not occluded, as in the renderer (the scene file's way of
/// saying a luminaire's own housing must not block it); `[render] shadows` is a rendering
/// setting and does not switch occlusion off here.
pub fn compute(scene: &Scene, occluder: &Occluder, grid: &Grid) -> GridResult {
    let points = grid.points();
    let normal = DVec3::from(grid.normal);
    let mf = grid.maintenance_factor;
    let n_lights = scene.lights.len();
    let sources: Vec<DirectLight> = scene
        .lights
        .iter()
        .map(|l| DirectLight::of(scene, l))
        .collect();
    // Neighbouring points go to the same thread in order, so each thread's ray cache sees
    // coherent shadows.
    let per_point: Vec<Vec<f64>> = points
        .par_iter()
        .map_init(
            || RayCache::new(n_lights),
            |cache, &p| {
                sources
                    .iter()
                    .enumerate()
                    .map(|(k, s)| {
                        mf * s.illuminance(occluder, cache, k, DVec3::from(p), normal, s.dimming())
                    })
                    .collect()
            },
        )
        .collect();
    let lux: Vec<f64> = per_point.iter().map(|v| v.iter().sum()).collect();
    let count = points.len().max(1) as f64;
    let per_light_avg = (0..n_lights)
        .map(|k| per_point.iter().map(|v| v[k]).sum::<f64>() / count)
        .collect();
    let stats = Stats::of(&lux);
    let pass = stats.pass(grid.required_lux, grid.required_u0);
    GridResult {
        points,
        direct_lux: lux.clone(),
        lux,
        per_light_avg,
        indirect: None,
        stats,
        pass,
    }
}
