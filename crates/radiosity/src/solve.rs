//! One light's solution: its direct irradiance on every patch side, then the bounces.
//!
//! The direct part is exact point-by-point illuminance (the calculation's own, with shadow
//! rays) at four points of each patch (the centroids of its midpoint split), averaged. The
//! bounces are Jacobi steps on the sparse transfer: the exitance of a bounce is ρ times the
//! irradiance the previous one caused, until what the bounces still to come would add (the geometric tail of the last two) is
//! below 0.1 % of the light so far.
//! Each light is solved at full output, switched on, in white: switching, dimming and colour
//! are then a weighted sum of solutions (see [`crate::Indirect::combine`]), exact because every
//! step is linear and the three channels never mix.

use glam::DVec3;
use gonio_raycast::{DirectLight, Occluder, RayCache};
use rayon::prelude::*;

use crate::patches::Patches;
use crate::transfer::Transfer;

/// The barycentric points where a patch's direct light is taken.
const SAMPLES: [(f64, f64); 4] = [
    (1.0 / 6.0, 1.0 / 6.0),
    (2.0 / 3.0, 1.0 / 6.0),
    (1.0 / 6.0, 2.0 / 3.0),
    (1.0 / 3.0, 1.0 / 3.0),
];

/// One light's light on every patch side.
#[derive(Debug, Clone, PartialEq)]
pub struct LightSolution {
    /// Direct irradiance per side, lux, at full output.
    pub direct: Vec<f32>,
    /// Indirect irradiance per side and channel, lux, at full output in white.
    pub indirect: Vec<[f32; 3]>,
    /// Bounces it took.
    pub bounces: u32,
}

/// The direct irradiance of `light` on every side of `patches`, at full output.
pub fn direct(patches: &Patches, occluder: &Occluder, light: &DirectLight<'_>) -> Vec<f32> {
    patches
        .patches()
        .par_iter()
        .with_min_len(64)
        .map_init(
            || RayCache::new(1),
            |cache, patch| {
                let mut sides = [0.0f64; 2];
                for (k, n) in [patch.normal, -patch.normal].into_iter().enumerate() {
                    if n == DVec3::ZERO {
                        continue;
                    }
                    let sum: f64 = SAMPLES
                        .iter()
                        .map(|&(u, v)| {
                            light.illuminance(occluder, cache, 0, patch.point(u, v), n, 1.0)
                        })
                        .sum();
                    sides[k] = sum / SAMPLES.len() as f64;
                }
                sides.map(|e| e as f32)
            },
        )
        .flatten_iter()
        .collect()
}

/// The bounces of direct irradiance `direct` (per side) over `transfer`, with reflectance
/// `rho` per side: the indirect irradiance per side and channel, and the number of bounces.
pub fn bounce(
    transfer: &Transfer,
    rho: &[[f32; 3]],
    direct: &[f32],
    tolerance: f64,
    max_bounces: u32,
) -> (Vec<[f32; 3]>, u32) {
    let sides = transfer.sides();
    let mut indirect = vec![[0.0f32; 3]; sides];
    let mut exitance: Vec<[f32; 3]> = (0..sides).map(|s| rho[s].map(|r| r * direct[s])).collect();
    let mut total: f64 = direct.iter().map(|&e| 3.0 * f64::from(e)).sum();
    let mut incoming = vec![[0.0f32; 3]; sides];
    let mut bounces = 0;
    let mut previous = f64::INFINITY;
    while bounces < max_bounces {
        incoming.iter_mut().for_each(|e| *e = [0.0; 3]);
        transfer.scatter(&exitance, &mut incoming);
        bounces += 1;
        let added: f64 = incoming
            .iter()
            .map(|e| e.iter().map(|&c| f64::from(c)).sum::<f64>())
            .sum();
        total += added;
        for s in 0..sides {
            for c in 0..3 {
                indirect[s][c] += incoming[s][c];
                exitance[s][c] = rho[s][c] * incoming[s][c];
            }
        }
        // What the bounces still to come would add, from the ratio q of the last two: the
        // geometric tail q/(1 − q) of this one. Stop when that is below the tolerance.
        if added <= 0.0 || added.is_nan() {
            break;
        }
        let q = (added / previous).min(0.999_999);
        previous = added;
        let tail = added * q / (1.0 - q);
        if bounces > 1 && (tail <= tolerance * total || tail.is_nan()) {
            break;
        }
    }
    (indirect, bounces)
}
