//! Point-by-point direct illuminance on a grid from every enabled light of a scene.
//!
//! E = I(direction) · cos ε / d² per light and point, with I from the light's LDT through the
//! renderer's CPU sampler (the same texture the GPU reads) times the light's candela scale and
//! dimming. Colour temperature does not change lux: the LDT's luminance is used. A light whose
//! ray to the point is blocked by any triangle gives nothing there. Direct light only: no
//! interreflections, no ambient term.

use glam::DVec3;
use gonio_render::ldt::luminance;
use gonio_render::{Light, Scene};
use rayon::prelude::*;

use crate::grid::Grid;
use crate::occlusion::{Occluder, RayCache};
use crate::stats::Stats;

/// How far above the surface shadow rays start (and how far short of the luminaire they
/// stop), metres: a point on a table top is not shadowed by the table itself, and a recessed
/// downlight not by its own ceiling.
pub const RAY_OFFSET_M: f64 = 1e-3;

/// The illuminance on one grid.
#[derive(Debug, Clone, PartialEq)]
pub struct GridResult {
    /// The points, as [`Grid::points`] orders them.
    pub points: Vec<[f64; 3]>,
    /// Maintained illuminance (MF × E) at each point, lux.
    pub lux: Vec<f64>,
    /// Per light (in the scene's order), its maintained average over the grid, lux; 0 for a
    /// light that is off.
    pub per_light_avg: Vec<f64>,
    /// Statistics of `lux`.
    pub stats: Stats,
    /// Whether the requirements are met; `None` when the grid states none.
    pub pass: Option<bool>,
}

/// The direct illuminance (lux, not maintained) that `light` gives at `p` on a surface facing
/// `normal` (unit), with shadow rays against `occluder`.
pub fn point_illuminance(
    scene: &Scene,
    occluder: &Occluder,
    light: &Light,
    p: DVec3,
    normal: DVec3,
) -> f64 {
    Source::of(scene, light).illuminance(occluder, &mut RayCache::new(1), 0, p, normal)
}

/// A light as the calculation needs it, worked out once per grid rather than per point.
struct Source<'a> {
    light: &'a Light,
    ldt: Option<&'a gonio_render::ldt::Ldt>,
    pos: DVec3,
    frame: ([f64; 3], [f64; 3]),
}

impl<'a> Source<'a> {
    fn of(scene: &'a Scene, light: &'a Light) -> Source<'a> {
        let (s, o, _) = light.frame();
        Source {
            light,
            ldt: light.ldt.and_then(|i| scene.ldts.get(i)),
            pos: DVec3::from(light.position),
            frame: (s, o),
        }
    }

    /// [`point_illuminance`], with light `slot` of `cache` for the shadow ray.
    fn illuminance(
        &self,
        occluder: &Occluder,
        cache: &mut RayCache,
        slot: usize,
        p: DVec3,
        normal: DVec3,
    ) -> f64 {
        let light = self.light;
        if !light.enabled {
            return 0.0;
        }
        let to_light = self.pos - p;
        let d2 = to_light.length_squared();
        if d2 < 1e-12 {
            return 0.0;
        }
        let d = d2.sqrt();
        let cos_eps = normal.dot(to_light) / d;
        if cos_eps <= 0.0 {
            return 0.0;
        }
        let (s, o) = self.frame;
        let y = match self.ldt {
            Some(ldt) => f64::from(luminance(ldt.sample((-to_light).into(), s, o))),
            // An isotropic light: the LDT value is 1 in every direction.
            None => 1.0,
        };
        let intensity = light.candela_scale * light.intensity * y;
        if intensity <= 0.0 {
            return 0.0;
        }
        if light.shadows
            && occluder.blocked_cached(
                cache,
                slot,
                p + RAY_OFFSET_M * normal,
                self.pos,
                RAY_OFFSET_M,
            )
        {
            return 0.0;
        }
        intensity * cos_eps / d2
    }
}

/// Computes `grid` under every enabled light of `scene`, in parallel over the points.
///
/// Lights with `shadows = false` are not occluded, as in the renderer (the scene file's way of
/// saying a luminaire's own housing must not block it); `[render] shadows` is a rendering
/// setting and does not switch occlusion off here.
pub fn compute(scene: &Scene, occluder: &Occluder, grid: &Grid) -> GridResult {
    let points = grid.points();
    let normal = DVec3::from(grid.normal);
    let mf = grid.maintenance_factor;
    let n_lights = scene.lights.len();
    let sources: Vec<Source> = scene.lights.iter().map(|l| Source::of(scene, l)).collect();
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
                    .map(|(k, s)| mf * s.illuminance(occluder, cache, k, DVec3::from(p), normal))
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
        lux,
        per_light_avg,
        stats,
        pass,
    }
}
