//! The office-floor rows of `cargo xtask bench` (issue 25): the committed open-plan office
//! (`fixtures/scenes/office/`, 40 m × 25 m, 400 luminaires) as a building, not a room.
//!
//! (a) Frames with shadows on and every map cached, at the scaling tables' size (480×270),
//! seen from the scene's own camera (eye height, across the floor), the floor lit by a grid of
//! 8, 32, 128, 512 and 2,048 copies of its downlight (built in memory with the harness's
//! `light_grid`, under the ceiling over the whole plan, so some sit over the core), each row's
//! ratio to the 8-light frame; goals: 512 lights ≤ 3×, 2,048 ≤ 6×. (b) The shadow maps' first
//! frame (every face rendered) and a frame after one light moved 1 cm, with the face size the
//! memory budget left, for each of those rows and for the committed floor's own 400 luminaires.
//! A scene the renderer refuses to upload (more shadowed lights than its cube-map arrays hold)
//! is a row "refused: <message>", not a failed run. (c) `gonio calc` of the office's work plane:
//! `gonio_calc::compute` on all four zone grids of the scene file, every one of the 400
//! luminaires, exact shadow rays; goal ≤ 10 s. (d) What the frame goals ask of any culling:
//! on the grid rows' lightings, at points of the floor and of the desk-top plane (exact shadow
//! rays), the fewest lights a point must shade for what it leaves out to stay below 0.1 lx, 1 %,
//! 2 % and 5 % of its illuminance, counted by an oracle that knows every light's true share
//! there and keeps the largest ([`lights_needed`]): a lower bound for any method that shades a
//! subset of the lights exactly, set beside what a goal leaves (its ratio × the 8-light row's 8
//! lights, the frame time being linear in the lights shaded). (e) What approximating the far
//! lights instead would cost in accuracy ([`far_field`]): each light split by distance into a
//! near part (weight 1 to `reach`, smoothstep to 0 at `reach` + 1 m), shaded exactly, and the
//! rest, baked at the corners of a square grid on the floor (a window west of the core) with
//! exact shadow rays and
//! interpolated bilinearly, as a light map would hold it; at the cells' centres, the lights
//! within the near reach and the interpolation's error as a share of the exact illuminance.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result, ensure};
use glam::DVec3;
use gonio_calc::{Occluder, compute, parse_grids};
use gonio_raycast::{DirectLight, RayCache};
use gonio_render::{FrameSettings, GpuScene, Scene, Shading};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::harness::gpu::Span;
use super::harness::markdown::Align::{Left as L, Right as R};
use super::harness::markdown::{Table, f2, ms_fps};
use super::harness::scene::light_grid;
use super::harness::{Bench, Gpu, median};

/// The committed office, relative to the workspace root.
const OFFICE: &str = "fixtures/scenes/office/office.toml";

/// The goals of issue 25: (lights, most frame time as a multiple of the 8-light frame).
const GOALS: [(usize, f64); 2] = [(512, 3.0), (2048, 6.0)];
/// The goal for the work plane's calculation, ms.
const CALC_GOAL_MS: f64 = 10_000.0;

/// The sizes of this run.
struct Sizes {
    /// Light counts of the grid rows; the first is what ratios are taken to.
    counts: Vec<usize>,
    /// Also the committed floor's own 400 luminaires.
    committed: bool,
    /// Timed cached frames per row.
    frames: usize,
    /// Timed frames with one light moved per row.
    move_frames: usize,
    /// Timed runs of the calculation.
    calc_runs: usize,
    /// Only the smallest zone grid (the smoke run).
    calc_one_grid: bool,
    /// Shadow-map face side instead of the scene's (the smoke run's tiny maps).
    map_size: Option<u32>,
    /// Relative tolerances (`[render] cull_relative`) the grid rows are also timed at.
    relative: Vec<f64>,
    /// Spacing of the oracle's points on the floor and the desk-top plane, metres.
    oracle_spacing: f64,
    /// The far-field estimate's runs: (lights, near reach in metres), its grid spacing and the
    /// side of its square window of floor, metres.
    far_field: (Vec<(usize, f64)>, f64, f64),
}

impl Sizes {
    fn of(quick: bool) -> Sizes {
        if quick {
            Sizes {
                counts: vec![2, 3],
                committed: false,
                frames: 1,
                move_frames: 1,
                calc_runs: 1,
                calc_one_grid: true,
                map_size: Some(32),
                relative: vec![0.05],
                oracle_spacing: 8.0,
                far_field: (vec![(32, 3.0)], 1.0, 2.0),
            }
        } else {
            Sizes {
                counts: vec![8, 32, 128, 512, 2048],
                committed: true,
                frames: 5,
                move_frames: 3,
                calc_runs: 3,
                calc_one_grid: false,
                map_size: None,
                relative: vec![0.02, 0.05],
                oracle_spacing: 1.0,
                // The reaches that leave about the goals' 24 and 48 lights per point.
                far_field: (vec![(512, 3.5), (2048, 3.0)], 0.125, 10.0),
            }
        }
    }
}

/// One lighting of the floor: shadows on, timed cached, first frame and one light moved; or
/// the renderer's refusal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LightsRow {
    /// What lights the floor: `"grid"` (copies of its downlight) or `"office"` (its own 400).
    pub layout: String,
    /// Lights, all casting shadows.
    pub lights: usize,
    /// Triangles drawn.
    pub triangles: usize,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Why the renderer refused the scene; the times are 0 then.
    pub refused: Option<String>,
    /// Side of one shadow cube-map face after the memory budget, texels.
    pub map_size: u32,
    /// Timed cached frames.
    pub frames: usize,
    /// Median frame time, shadows on and every map cached (no face rendered), ms.
    pub cached_ms: f64,
    /// The first frame after upload (every face rendered), ms.
    pub first_frame_ms: f64,
    /// Faces it rendered.
    pub first_frame_faces: usize,
    /// Median frame time when one light moved 1 cm before the frame, ms.
    pub moved_light_ms: f64,
    /// Faces that frame rendered.
    pub moved_light_faces: usize,
}

/// `gonio calc` of the office's work plane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OfficeCalc {
    /// Zone grids computed.
    pub grids: usize,
    /// Their points.
    pub points: usize,
    /// Lights, all on and occluded.
    pub lights: usize,
    /// Triangles the shadow rays are tested against.
    pub triangles: usize,
    /// Threads available to rayon.
    pub threads: usize,
    /// Building the occluder, ms (not counted in the median).
    pub occluder_ms: f64,
    /// Timed runs.
    pub runs: usize,
    /// Median time of all grids, ms.
    pub median_ms: f64,
    /// The goal, ms.
    pub goal_ms: f64,
    /// The points' average, lux (maintained), so a calculation that computes nothing shows.
    pub e_avg: f64,
}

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

/// Everything the office experiment measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OfficeReport {
    /// The lightings of the floor, in order.
    pub rows: Vec<LightsRow>,
    /// The work plane's calculation.
    pub calc: OfficeCalc,
    /// What the frame goals ask of any culling, per grid lighting.
    pub oracle: Vec<OracleRow>,
    /// What approximating the far lights would cost in accuracy.
    pub far_field: Vec<FarFieldRow>,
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
            let e = s.illuminance(occluder, cache, k, p, DVec3::Y);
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
                    .map(|(k, s)| s.illuminance(occluder, cache, k, p, DVec3::Y))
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

fn load() -> Result<Scene> {
    let file = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(OFFICE);
    let text = std::fs::read_to_string(&file).with_context(|| file.display().to_string())?;
    let assets = gonio_files::FsAssets::beside(&file);
    Ok(Scene::load(&text, OFFICE, &assets)?)
}

/// Runs the office rows.
pub fn run(b: &mut Bench) -> Result<OfficeReport> {
    let sizes = Sizes::of(b.config.quick);
    let office = load()?;
    let mut lightings: Vec<(String, Scene)> = Vec::new();
    for f in std::iter::once(0.0).chain(sizes.relative.iter().copied()) {
        for &n in &sizes.counts {
            let mut s = office.clone();
            s.lights = light_grid(&office, n);
            s.desc.render.cull_relative = f;
            lightings.push((grid_layout(f), s));
        }
    }
    if sizes.committed {
        lightings.push(("office".into(), office.clone()));
    }
    let mut rows = Vec::new();
    for (layout, mut scene) in lightings {
        let layout = layout.as_str();
        scene.desc.render.shadows = true;
        if let Some(n) = sizes.map_size {
            scene.desc.render.shadow_map_size = n;
        }
        for l in &mut scene.lights {
            l.shadows = true;
        }
        let row = lighting(b.gpu, layout, &scene, b.config.scaling_size, &sizes)?;
        b.say(&match &row.refused {
            Some(why) => format!("office: {} lights ({layout}): refused: {why}", row.lights),
            None => format!(
                "office: {} lights ({layout}), maps {}²: cached {:.1} ms, first frame {:.0} ms \
                 ({} faces), one light moved {:.1} ms ({} faces)",
                row.lights,
                row.map_size,
                row.cached_ms,
                row.first_frame_ms,
                row.first_frame_faces,
                row.moved_light_ms,
                row.moved_light_faces
            ),
        });
        rows.push(row);
    }
    let calc = calc(&office, &sizes)?;
    b.say(&format!(
        "office: calc of {} points × {} lights in {:.0} ms (goal {:.0} ms), Ē {:.0} lx",
        calc.points, calc.lights, calc.median_ms, calc.goal_ms, calc.e_avg
    ));
    let occluder = Occluder::new(&office.mesh);
    let mut rows_oracle = Vec::new();
    for &n in &sizes.counts {
        let mut s = office.clone();
        s.lights = light_grid(&office, n);
        for l in &mut s.lights {
            l.shadows = true;
        }
        let o = oracle(&s, &occluder, sizes.oracle_spacing);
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
    let (runs, spacing, window) = &sizes.far_field;
    let mut far = Vec::new();
    for &(n, reach) in runs {
        let mut s = office.clone();
        s.lights = light_grid(&office, n);
        for l in &mut s.lights {
            l.shadows = true;
        }
        let f = far_field(&s, &occluder, reach, *spacing, *window);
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
    Ok(OfficeReport {
        rows,
        calc,
        oracle: rows_oracle,
        far_field: far,
    })
}

/// One lighting's row: uploaded (or refused), its first frame, cached frames, one light moved.
fn lighting(
    gpu: &Gpu,
    layout: &str,
    scene: &Scene,
    (width, height): (u32, u32),
    sizes: &Sizes,
) -> Result<LightsRow> {
    let mut row = LightsRow {
        layout: layout.to_string(),
        lights: scene.lights.len(),
        triangles: scene.mesh.triangle_count(),
        width,
        height,
        refused: None,
        map_size: 0,
        frames: 0,
        cached_ms: 0.0,
        first_frame_ms: 0.0,
        first_frame_faces: 0,
        moved_light_ms: 0.0,
        moved_light_faces: 0,
    };
    // Only the upload is allowed to refuse: a failing frame is a failed run.
    let mut uploaded = match gpu.renderer.upload(scene, scene.desc.render.ldt_size) {
        Ok(u) => u,
        Err(e) => {
            row.refused = Some(format!("{e:#}"));
            return Ok(row);
        }
    };
    row.map_size = uploaded.shadow_map_size();
    let target = gpu.renderer.create_target(width, height)?;
    let frame = FrameSettings {
        camera: scene.desc.camera,
        shading: Shading::Physical,
        ambient_cd_m2: scene.desc.render.ambient_cd_m2,
        shadows: true,
    };
    let first = gpu.frame(&uploaded, &frame, &target, Span::Frame)?;
    (row.first_frame_ms, row.first_frame_faces) = (first.ms, first.faces);
    let mut ms = Vec::new();
    for _ in 0..sizes.frames.max(1) {
        let s = gpu.frame(&uploaded, &frame, &target, Span::Frame)?;
        ensure!(
            s.faces == 0,
            "a cached frame rendered {} shadow faces",
            s.faces
        );
        ms.push(s.ms);
    }
    (row.frames, row.cached_ms) = (ms.len(), median(&mut ms));
    (row.moved_light_ms, row.moved_light_faces) = moved_light(
        gpu,
        scene,
        &mut uploaded,
        &frame,
        &target,
        sizes.move_frames,
    )?;
    Ok(row)
}

/// Frames after light 0 moved by 1 cm (back and forth, so each is a move): median ms and the
/// faces each rendered (all the same, or the row fails).
fn moved_light(
    gpu: &Gpu,
    scene: &Scene,
    uploaded: &mut GpuScene,
    frame: &FrameSettings,
    target: &gonio_render::RenderTarget,
    frames: usize,
) -> Result<(f64, usize)> {
    let mut lights = scene.lights.clone();
    let mut ms = Vec::new();
    let mut faces = Vec::new();
    for k in 0..frames.max(1) {
        lights[0].position[0] = scene.lights[0].position[0] + if k % 2 == 0 { 0.01 } else { 0.0 };
        uploaded.set_lights(&gpu.renderer, &lights)?;
        let s = gpu.frame(uploaded, frame, target, Span::Frame)?;
        ms.push(s.ms);
        faces.push(s.faces);
    }
    uploaded.set_lights(&gpu.renderer, &scene.lights)?;
    ensure!(
        faces.iter().all(|&f| f == faces[0]),
        "moving one light rendered {faces:?} faces: not one number"
    );
    Ok((median(&mut ms), faces[0]))
}

/// `gonio calc` of the work plane: every zone grid of the scene file (the smallest only in the
/// smoke run), every light on and occluded.
fn calc(office: &Scene, sizes: &Sizes) -> Result<OfficeCalc> {
    let file = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(OFFICE);
    let text = std::fs::read_to_string(&file).with_context(|| file.display().to_string())?;
    let mut grids = parse_grids(&text, OFFICE)?;
    if sizes.calc_one_grid {
        grids.sort_by_key(|g| g.nx * g.ny);
        grids.truncate(1);
    }
    let mut scene = office.clone();
    for l in &mut scene.lights {
        l.enabled = true;
        l.shadows = true;
    }
    let t = Instant::now();
    let occluder = Occluder::new(&scene.mesh);
    let occluder_ms = t.elapsed().as_secs_f64() * 1e3;
    let points: usize = grids.iter().map(|g| g.nx * g.ny).sum();
    let mut ms = Vec::new();
    let mut e_avg = 0.0;
    for _ in 0..sizes.calc_runs.max(1) {
        let t = Instant::now();
        let results: Vec<_> = grids
            .iter()
            .map(|g| compute(&scene, &occluder, g))
            .collect();
        ms.push(t.elapsed().as_secs_f64() * 1e3);
        let sum: f64 = results.iter().flat_map(|r| r.lux.iter()).sum();
        e_avg = sum / points.max(1) as f64;
    }
    ensure!(
        e_avg > 0.0,
        "the office's work plane is dark: the calculation measured nothing"
    );
    Ok(OfficeCalc {
        grids: grids.len(),
        points,
        lights: scene.lights.len(),
        triangles: occluder.triangle_count(),
        threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
        occluder_ms,
        runs: ms.len(),
        median_ms: median(&mut ms),
        goal_ms: CALC_GOAL_MS,
        e_avg,
    })
}

/// The layout name of the grid rows at relative tolerance `f`: `"grid"` when exact.
fn grid_layout(f: f64) -> String {
    if f > 0.0 {
        format!("grid, cull_relative {f}")
    } else {
        "grid".into()
    }
}

/// The report's section.
pub fn markdown(s: &mut String, r: &OfficeReport) {
    let _ = writeln!(s, "## Office floor\n");
    let (w, h, tri) = r
        .rows
        .first()
        .map_or((0, 0, 0), |f| (f.width, f.height, f.triangles));
    let _ = writeln!(
        s,
        "The committed office floor (`{OFFICE}`: 40 m × 25 m, {tri} triangles) from its own \
         camera at {w}×{h}, `physical` shading, shadows on for every light. \"grid\" rows light it \
         with copies of its downlight on a grid under the ceiling, \"office\" with its own 400 \
         luminaires. Cached: median of frames that render no shadow face; first frame: every face \
         rendered; one light moved: 1 cm before each frame. Ratio: cached frame ÷ the cached frame \
         of the first row of the same layout. Goals (issue 25): 512 lights ≤ 3×, 2,048 ≤ 6×, \
         with lists exact to `cull_lux` (\"grid\"); the \"cull_relative f\" rows let a \
         fragment leave out up to f of its lux as well (not what the goals ask).\n"
    );
    let base = |layout: &str| {
        r.rows
            .iter()
            .find(|x| x.refused.is_none() && x.layout == layout)
    };
    let mut t = Table::new(
        s,
        &[
            ("lights", R),
            ("layout", L),
            ("map", R),
            ("cached", R),
            ("ratio", R),
            ("goal", L),
            ("first frame", R),
            ("faces (first)", R),
            ("one light moved", R),
            ("faces (moved)", R),
        ],
    );
    for x in &r.rows {
        let goal = GOALS
            .iter()
            .find(|(n, _)| *n == x.lights && x.layout.starts_with("grid"))
            .map(|&(_, g)| g);
        let ratio = base(&x.layout)
            .filter(|_| x.refused.is_none())
            .map(|b| x.cached_ms / b.cached_ms);
        let verdict = match (goal, ratio) {
            (Some(g), Some(q)) => format!("≤ {g}× {}", if q <= g { "met" } else { "missed" }),
            (Some(g), None) => format!("≤ {g}× not measured"),
            _ => String::new(),
        };
        match &x.refused {
            Some(why) => t.row(&[
                &x.lights,
                &x.layout,
                &"",
                &format!("refused: {}", why.replace('|', "\\|")),
                &"",
                &verdict,
                &"",
                &"",
                &"",
                &"",
            ]),
            None => t.row(&[
                &x.lights,
                &x.layout,
                &format!("{}²", x.map_size),
                &ms_fps(x.cached_ms),
                &ratio.map_or(String::new(), f2),
                &verdict,
                &format!("{:.0} ms", x.first_frame_ms),
                &x.first_frame_faces,
                &format!("{:.1} ms", x.moved_light_ms),
                &x.moved_light_faces,
            ]),
        }
    }
    t.end();
    let c = &r.calc;
    let _ = writeln!(
        s,
        "\n`gonio calc` of the work plane: `gonio_calc::compute` on {} zone grid{} ({} points at \
         0.8 m), {} lights, exact shadow rays against {} triangles, {} threads; occluder built in \
         {:.0} ms (not counted): median of {} run{} **{:.0} ms** (goal ≤ {:.0} ms {}), Ē {:.0} lx.\n",
        c.grids,
        if c.grids == 1 { "" } else { "s" },
        c.points,
        c.lights,
        c.triangles,
        c.threads,
        c.occluder_ms,
        c.runs,
        if c.runs == 1 { "" } else { "s" },
        c.median_ms,
        c.goal_ms,
        if c.median_ms <= c.goal_ms {
            "met"
        } else {
            "missed"
        },
        c.e_avg
    );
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
    let first = r.oracle.first().map_or(0, |o| o.lights);
    for o in &r.oracle {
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
    for f in &r.far_field {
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
    use super::{lights_needed, near_weight};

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
