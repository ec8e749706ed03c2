//! Part (d) of the office rows: what the frame goals ask of any culling, counted by an oracle
//! that knows every light's true share at each point ([`lights_needed`]), and its table.

use std::fmt::Write as _;

use glam::DVec3;
use gonio_calc::Occluder;
use gonio_raycast::{DirectLight, RayCache};
use gonio_render::Scene;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::super::harness::Bench;
use super::super::harness::markdown::Align::Right as R;
use super::super::harness::markdown::Table;
use super::{GOALS, Sizes, shadowed_grid};

/// The tolerances the oracle counts for: what a point may leave out, as (lux, fraction of its
/// illuminance); the larger of the two applies.
const ORACLE_TOLERANCES: [(f64, f64); 4] = [(0.1, 0.0), (0.0, 0.01), (0.0, 0.02), (0.0, 0.05)];

/// What one grid lighting asks of any culling (part (d) of the module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OracleRow {
    /// Lights of the grid.
    pub lights: usize,
    /// Points counted (lit ones: at least 1 lx).
    pub points: usize,
    /// Their average illuminance, lux.
    pub e_avg: f64,
    /// Per tolerance of [`ORACLE_TOLERANCES`]: the lights a point must shade, averaged over the
    /// points.
    pub needed: Vec<f64>,
    /// The same, at the point that needs most.
    pub needed_max: Vec<usize>,
}

/// The fewest of `shares` (each light's lux at one point, any order) whose sum leaves less than
/// `tolerance` lux out: the largest are taken first, which no other choice beats.
pub fn lights_needed(shares: &mut [f64], tolerance: f64) -> usize {
    shares.sort_by(|a, b| b.total_cmp(a));
    let mut left: f64 = shares.iter().sum();
    let mut k = 0;
    while k < shares.len() && left >= tolerance {
        left -= shares[k];
        k += 1;
    }
    k
}

/// The oracle's row for `scene` (its lights all on and occluded): points every `spacing` metres
/// on the floor (y = 0) and on the desk-top plane (0.75 m) of the plan, facing up; points
/// below 1 lx (inside the core, under a desk in the dark) are not counted.
fn oracle(scene: &Scene, occluder: &Occluder, spacing: f64) -> OracleRow {
    let (lo, hi) = scene.mesh.bounds().unwrap_or(([0.0; 3], [0.0; 3]));
    let (nx, nz) = (
        ((f64::from(hi[0] - lo[0]) / spacing).floor() as usize).max(1),
        ((f64::from(hi[2] - lo[2]) / spacing).floor() as usize).max(1),
    );
    let points: Vec<DVec3> = (0..nx * nz)
        .flat_map(|k| {
            let x = f64::from(lo[0]) + spacing * ((k % nx) as f64 + 0.5);
            let z = f64::from(lo[2]) + spacing * ((k / nx) as f64 + 0.5);
            // A millimetre above the plane, as a calculation grid lies on its surface.
            [0.001, 0.751].map(|y| DVec3::new(x, f64::from(lo[1]) + y, z))
        })
        .collect();
    let sources: Vec<DirectLight> = scene
        .lights
        .iter()
        .map(|l| DirectLight::of(scene, l))
        .collect();
    let per_point: Vec<(f64, Vec<usize>)> = points
        .par_iter()
        .map_init(
            || RayCache::new(sources.len()),
            |cache, &p| {
                let mut shares: Vec<f64> = sources
                    .iter()
                    .enumerate()
                    .map(|(k, s)| s.illuminance(occluder, cache, k, p, DVec3::Y, s.dimming()))
                    .collect();
                let e: f64 = shares.iter().sum();
                let needed = ORACLE_TOLERANCES
                    .iter()
                    .map(|&(lux, fraction)| lights_needed(&mut shares, lux.max(fraction * e)))
                    .collect();
                (e, needed)
            },
        )
        .filter(|(e, _)| *e >= 1.0)
        .collect();
    let n = per_point.len().max(1) as f64;
    OracleRow {
        lights: scene.lights.len(),
        points: per_point.len(),
        e_avg: per_point.iter().map(|(e, _)| e).sum::<f64>() / n,
        needed: (0..ORACLE_TOLERANCES.len())
            .map(|j| per_point.iter().map(|(_, k)| k[j] as f64).sum::<f64>() / n)
            .collect(),
        needed_max: (0..ORACLE_TOLERANCES.len())
            .map(|j| per_point.iter().map(|(_, k)| k[j]).max().unwrap_or(0))
            .collect(),
    }
}

/// The oracle's rows, one per grid lighting.
pub(super) fn rows(
    b: &mut Bench,
    office: &Scene,
    occluder: &Occluder,
    sizes: &Sizes,
) -> Vec<OracleRow> {
    let mut rows_oracle = Vec::new();
    for &n in &sizes.counts {
        let s = shadowed_grid(office, n);
        let o = oracle(&s, occluder, sizes.oracle_spacing);
        b.say(&format!(
            "office: {n} lights, Ē {:.0} lx at {} points: a point needs {} lights (0.1 lx, 1 %, \
             2 %, 5 % left out)",
            o.e_avg,
            o.points,
            o.needed
                .iter()
                .map(|k| format!("{k:.0}"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
        rows_oracle.push(o);
    }
    rows_oracle
}

/// The oracle's paragraph and table.
pub(super) fn markdown(s: &mut String, rows: &[OracleRow]) {
    let _ = writeln!(
        s,
        "What the frame goals ask of any culling: at points of the floor and the desk-top plane \
         (1 m apart, exact shadow rays, points under 1 lx not counted), the fewest lights a \
         point must shade for what it leaves out to stay below the tolerance, counted by an \
         oracle that knows every light's true share there and keeps the largest: a lower bound \
         for any method that shades a subset of the lights exactly (the clusters' bounds know \
         less). \"goal leaves\": the ratio goal × the 8 lights of the first row, the frame time \
         being linear in the lights shaded (see the ratios above).\n"
    );
    let mut t = Table::new(
        s,
        &[
            ("lights", R),
            ("Ē", R),
            ("points", R),
            ("≤ 0.1 lx", R),
            ("≤ 1 %", R),
            ("≤ 2 %", R),
            ("≤ 5 %", R),
            ("goal leaves", R),
        ],
    );
    let first = rows.first().map_or(0, |o| o.lights);
    for o in rows {
        let cell = |j: usize| {
            o.needed.get(j).map_or(String::new(), |k| {
                format!("{k:.0} (max {})", o.needed_max.get(j).copied().unwrap_or(0))
            })
        };
        let leaves = GOALS
            .iter()
            .find(|(n, _)| *n == o.lights)
            .map_or(String::new(), |&(_, g)| format!("{:.0}", g * first as f64));
        t.row(&[
            &o.lights,
            &format!("{:.0} lx", o.e_avg),
            &o.points,
            &cell(0),
            &cell(1),
            &cell(2),
            &cell(3),
            &leaves,
        ]);
    }
    t.end();
}

#[cfg(test)]
mod tests {
    use super::lights_needed;

    /// Shares 5, 3, 1, 0.5, 0.5 lux (10 in all, given out of order): leaving out less than
    /// 0.1 lx takes all five; less than 1 lx, four (after the 5, 3 and 1, the 0.5 + 0.5 = 1
    /// left is not less); less than 2.5 lx, the 5 and 3 (2 left); less than 11 lx, none.
    #[test]
    fn the_oracle_keeps_the_largest_shares_until_what_is_left_is_below_the_tolerance() {
        let shares = [0.5, 3.0, 0.5, 5.0, 1.0];
        for (tolerance, want) in [(0.1, 5), (1.0, 4), (2.5, 2), (11.0, 0)] {
            assert_eq!(
                lights_needed(&mut shares.clone(), tolerance),
                want,
                "{tolerance}"
            );
        }
    }
}
