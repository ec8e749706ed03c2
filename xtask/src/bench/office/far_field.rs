//! Part (e) of the office rows: what approximating the far lights by a baked grid would cost in
//! accuracy ([`far_field`]), and its table.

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
use super::{Sizes, shadowed_grid};

/// What baking the far part of each light would cost in accuracy (part (e) of the module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FarFieldRow {
    /// Lights of the grid.
    pub lights: usize,
    /// Distance where a light's near part starts to fade, metres (gone 1 m further).
    pub reach_m: f64,
    /// Spacing of the baked grid, metres.
    pub spacing_m: f64,
    /// Cell centres compared (lit ones: at least 1 lx).
    pub points: usize,
    /// Lights with a near part at a centre: average and most.
    pub near_mean: f64,
    /// The most.
    pub near_max: usize,
    /// The far part's share of the illuminance, averaged.
    pub far_share: f64,
    /// |interpolated far part − exact far part| ÷ exact illuminance: mean, 99th percentile and
    /// largest.
    pub error_mean: f64,
    /// The 99th percentile.
    pub error_p99: f64,
    /// The largest.
    pub error_max: f64,
}

/// A light's near weight at distance `d`: 1 up to `reach`, a smoothstep down to 0 at `reach`
/// + 1 m (so near + far is the whole light everywhere and neither part has a seam).
fn near_weight(d: f64, reach: f64) -> f64 {
    let t = (d - reach).clamp(0.0, 1.0);
    1.0 - t * t * (3.0 - 2.0 * t)
}

/// The far-field row for `scene` (its lights all on and occluded) with near reach `reach`: a
/// square `window` metres wide of the floor west of the core, baked every `spacing`.
fn far_field(
    scene: &Scene,
    occluder: &Occluder,
    reach: f64,
    spacing: f64,
    window: f64,
) -> FarFieldRow {
    let lo = scene.mesh.bounds().map_or([0.0; 3], |b| b.0).map(f64::from);
    let m = ((window / spacing).round() as usize).max(1);
    // West of the core, over desks and partitions: from 4 m in from the plan's west wall and
    // 4.5 m from its north wall (the core, solid, fills the plan's centre).
    let origin = DVec3::new(lo[0] + 4.0, lo[1] + 0.001, lo[2] + 4.5);
    let sources: Vec<DirectLight> = scene
        .lights
        .iter()
        .map(|l| DirectLight::of(scene, l))
        .collect();
    // (near part, far part, lights with a near part) at `p`, facing up.
    let split = |cache: &mut RayCache, p: DVec3| {
        let (mut near, mut far, mut count) = (0.0, 0.0, 0);
        for (k, s) in sources.iter().enumerate() {
            let w = near_weight((s.position() - p).length(), reach);
            let e = s.illuminance(occluder, cache, k, p, DVec3::Y, s.dimming());
            near += w * e;
            far += (1.0 - w) * e;
            count += usize::from(w > 0.0);
        }
        (near, far, count)
    };
    let at = |i: f64, j: f64| origin + DVec3::new(spacing * i, 0.0, spacing * j);
    let corners: Vec<f64> = (0..(m + 1) * (m + 1))
        .into_par_iter()
        .map_init(
            || RayCache::new(sources.len()),
            |cache, k| split(cache, at((k % (m + 1)) as f64, (k / (m + 1)) as f64)).1,
        )
        .collect();
    let centres: Vec<(f64, f64, usize)> = (0..m * m)
        .into_par_iter()
        .map_init(
            || RayCache::new(sources.len()),
            |cache, k| split(cache, at((k % m) as f64 + 0.5, (k / m) as f64 + 0.5)),
        )
        .collect();
    let (mut errors, mut near, mut share) = (Vec::new(), Vec::new(), Vec::new());
    for (k, &(n, f, count)) in centres.iter().enumerate() {
        let (i, j) = (k % m, k / m);
        let c = |a: usize, b: usize| corners[b * (m + 1) + a];
        let baked = 0.25 * (c(i, j) + c(i + 1, j) + c(i, j + 1) + c(i + 1, j + 1));
        let e = n + f;
        if e < 1.0 {
            continue;
        }
        errors.push((baked - f).abs() / e);
        near.push(count);
        share.push(f / e);
    }
    errors.sort_by(f64::total_cmp);
    let count = errors.len().max(1) as f64;
    FarFieldRow {
        lights: scene.lights.len(),
        reach_m: reach,
        spacing_m: spacing,
        points: errors.len(),
        near_mean: near.iter().sum::<usize>() as f64 / count,
        near_max: near.iter().copied().max().unwrap_or(0),
        far_share: share.iter().sum::<f64>() / count,
        error_mean: errors.iter().sum::<f64>() / count,
        error_p99: errors
            .get(errors.len() * 99 / 100)
            .or(errors.last())
            .copied()
            .unwrap_or(0.0),
        error_max: errors.last().copied().unwrap_or(0.0),
    }
}

/// The far-field rows, one per (lights, reach) of the run.
pub(super) fn rows(
    b: &mut Bench,
    office: &Scene,
    occluder: &Occluder,
    sizes: &Sizes,
) -> Vec<FarFieldRow> {
    let (runs, spacing, window) = &sizes.far_field;
    let mut far = Vec::new();
    for &(n, reach) in runs {
        let s = shadowed_grid(office, n);
        let f = far_field(&s, occluder, reach, *spacing, *window);
        b.say(&format!(
            "office: {n} lights, far part beyond {reach} m baked every {spacing} m: {:.0} near \
             lights per point, far share {:.1} %, error mean {:.2} %, p99 {:.1} %",
            f.near_mean,
            100.0 * f.far_share,
            100.0 * f.error_mean,
            100.0 * f.error_p99
        ));
        far.push(f);
    }
    far
}

/// The far field's paragraph and table.
pub(super) fn markdown(s: &mut String, rows: &[FarFieldRow]) {
    let _ = writeln!(
        s,
        "\nWhat approximating the far lights instead would cost: each light split by distance \
         into a near part (weight 1 to the reach, a smoothstep to 0 one metre further), shaded \
         exactly, and the rest baked with exact shadow rays at the corners of a square grid on \
         the floor (a 10 m window west of the core, over desks) and interpolated bilinearly, as a light map \
         would hold it; at the cells' centres (under 1 lx not counted), the lights with a near \
         part and |baked − exact far part| ÷ the exact illuminance.\n"
    );
    let mut t = Table::new(
        s,
        &[
            ("lights", R),
            ("reach", R),
            ("grid", R),
            ("points", R),
            ("near lights", R),
            ("far share", R),
            ("error mean", R),
            ("p99", R),
            ("max", R),
        ],
    );
    for f in rows {
        t.row(&[
            &f.lights,
            &format!("{} m", f.reach_m),
            &format!("{} m", f.spacing_m),
            &f.points,
            &format!("{:.0} (max {})", f.near_mean, f.near_max),
            &format!("{:.1} %", 100.0 * f.far_share),
            &format!("{:.2} %", 100.0 * f.error_mean),
            &format!("{:.1} %", 100.0 * f.error_p99),
            &format!("{:.1} %", 100.0 * f.error_max),
        ]);
    }
    t.end();
}

#[cfg(test)]
mod tests {
    use super::near_weight;

    /// The near weight by hand: 1 up to the reach, ½ half a metre past it (smoothstep(½) = ½),
    /// 0 from a metre past it on, and never outside 0..=1.
    #[test]
    fn the_near_weight_is_one_to_the_reach_a_half_between_and_zero_a_metre_on() {
        assert_eq!(near_weight(2.9, 3.0), 1.0);
        assert_eq!(near_weight(3.0, 3.0), 1.0);
        assert!((near_weight(3.5, 3.0) - 0.5).abs() < 1e-12);
        assert!((near_weight(3.25, 3.0) - (1.0 - 0.15625)).abs() < 1e-12);
        assert_eq!(near_weight(4.0, 3.0), 0.0);
        assert_eq!(near_weight(40.0, 3.0), 0.0);
    }
}
