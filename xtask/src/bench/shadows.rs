//! What shadows cost, timed apart from the shading experiments (which keep them off, as in the
//! paper): the same `physical` frame with shadows on (maps cached: no face rendered) against
//! off, and with one or every light moved 1 cm before each frame (its cube faces rendered again,
//! as when a light is dragged in the viewer) against cached; then the shadow-map size, and many
//! lights with their first frame. These timestamps span the whole frame, shadow passes and
//! forward pass ([`Span::Frame`]).

use std::fmt::Write as _;

use anyhow::Result;
use gonio_render::{FrameSettings, GpuScene, Scene, Shading};
use serde::{Deserialize, Serialize};

use super::harness::gpu::Span;
use super::harness::markdown::Align::{Left as L, Right as R};
use super::harness::markdown::{Table, f3, ms_fps};
use super::harness::scene::{light_grid, with_triangles};
use super::harness::{Bench, Gpu, alternate};

/// One workload with shadows on and every map cached against shadows off.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShadowWorkload {
    /// Triangles drawn (into the image and into every face rendered).
    pub triangles: usize,
    /// Lights, all casting shadows.
    pub lights: usize,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Side of one shadow cube-map face, texels (after the memory budget).
    pub map_size: u32,
    /// Timed frames per mode of the cached rows.
    pub frames: usize,
    /// Median frame time with shadows off, ms.
    pub unshadowed_ms: f64,
    /// Median frame time with shadows on and every map cached (no face rendered), ms.
    pub shadowed_ms: f64,
    /// `shadowed_ms / unshadowed_ms`.
    pub ratio: f64,
    /// Median of shadowed ÷ unshadowed over back-to-back frame pairs.
    pub pair_ratio: f64,
}

/// Shadows on the paper's workload: what occlusion costs with the maps cached, and what moving
/// lights costs (their faces rendered again every frame). Every time here spans the whole frame:
/// the shadow faces rendered (if any), then the forward pass; `physical` shading throughout.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShadowReport {
    /// Shadows on (maps cached) against off.
    #[serde(flatten)]
    pub cached: ShadowWorkload,
    /// Median wall time around submit + wait, shadows off, ms.
    pub unshadowed_wall_ms: f64,
    /// Median wall time around submit + wait, shadows on and cached, ms.
    pub shadowed_wall_ms: f64,
    /// Timed frames per mode of the rows that move lights.
    pub move_frames: usize,
    /// Median frame time when one light moves before every frame (its faces rendered again), ms.
    pub move_one_light_ms: f64,
    /// Faces that frame renders.
    pub move_one_light_faces: usize,
    /// Median of (one light moved) ÷ (cached) over back-to-back frame pairs.
    pub move_one_light_pair_ratio: f64,
    /// Median frame time when every light moves before every frame, ms.
    pub move_all_lights_ms: f64,
    /// Faces that frame renders.
    pub move_all_lights_faces: usize,
    /// Median of (all lights moved) ÷ (cached) over back-to-back frame pairs.
    pub move_all_lights_pair_ratio: f64,
    /// The same workload at several shadow-map sizes.
    pub sizes: Vec<ShadowSizeRow>,
    /// Many lights with shadows, at the scaling tables' size.
    pub many_lights: ShadowLightsRow,
}

/// The paper's workload with shadows at one shadow-map size: one light moved per frame against
/// the maps cached.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShadowSizeRow {
    /// Face side asked for.
    pub requested: u32,
    /// Face side used (the budget is raised so that it is the one asked for).
    pub map_size: u32,
    /// Timed frames per mode.
    pub frames: usize,
    /// Median frame time, maps cached, ms.
    pub cached_ms: f64,
    /// Median frame time, one light moved before every frame, ms.
    pub move_one_light_ms: f64,
    /// Faces that frame renders.
    pub faces: usize,
    /// Median of (one light moved) ÷ (cached) over back-to-back frame pairs.
    pub pair_ratio: f64,
}

/// Many lights with shadows: cached against unshadowed, and the first frame (every face).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShadowLightsRow {
    /// Shadows on (maps cached, at the size the default memory budget leaves) against off.
    #[serde(flatten)]
    pub cached: ShadowWorkload,
    /// Median time of a frame that renders every face (as the first frame does: every light
    /// moved), ms.
    pub first_frame_ms: f64,
    /// Faces that frame renders.
    pub first_frame_faces: usize,
    /// Samples of the first frame.
    pub first_frames: usize,
}

/// The shadow rows: the paper's workload with shadows on (maps cached) against off, with one and
/// with every light moving, at every shadow-map size, and with many lights.
pub fn run(b: &mut Bench) -> Result<ShadowReport> {
    let (gpu, base, paper_scene, config) = (b.gpu, b.base, b.paper_scene, b.config);
    let size = config.paper_size;
    let (warmup, frames, move_frames) = (
        config.warmup,
        config.shadow_frames.max(1),
        config.shadow_move_frames.max(1),
    );
    let all: Vec<usize> = (0..paper_scene.lights.len()).collect();
    let mut scene = with_shadow_maps(paper_scene, config.shadow_map_size);
    // Point sources, as these rows were measured before luminous openings: they time the
    // shadow lookups themselves (what openings cost, soft shadows included, is the area
    // bench's).
    for l in &mut scene.lights {
        l.opening = gonio_render::Opening::Point;
    }
    let mut uploaded = gpu.renderer.upload(&scene, config.fixed_ldt_size)?;
    b.say(&format!(
        "shadows: {} triangles, {} lights, {}×{}, maps {}², {frames} frames per mode",
        uploaded.triangle_count(),
        uploaded.light_count(),
        size.0,
        size.1,
        uploaded.shadow_map_size()
    ));
    use ShadowMode::{Cached, Move, Off};
    // The three comparisons differ only in their frames and modes.
    let mut paired =
        |frames, modes| compare(gpu, &scene, &mut uploaded, size, warmup, frames, modes);
    let cached = paired(frames, [Off, Cached])?;
    b.say(&cached.line("shadows cached ÷ off"));
    let one = paired(move_frames, [Cached, Move(&all[..1])])?;
    b.say(&one.line("one light moved ÷ cached"));
    let every = paired(move_frames, [Cached, Move(&all)])?;
    b.say(&every.line("every light moved ÷ cached"));
    let map_size = uploaded.shadow_map_size();
    drop(uploaded);

    let mut sizes = Vec::new();
    for &n in &config.shadow_sizes {
        scene = with_shadow_maps(paper_scene, n);
        let mut uploaded = gpu.renderer.upload(&scene, config.fixed_ldt_size)?;
        let pair = compare(
            gpu,
            &scene,
            &mut uploaded,
            size,
            warmup,
            move_frames,
            [Cached, Move(&all[..1])],
        )?;
        b.say(&pair.line(&format!("maps {n}²: one light moved ÷ cached")));
        sizes.push(ShadowSizeRow {
            requested: n,
            map_size: uploaded.shadow_map_size(),
            frames: pair.frames,
            cached_ms: pair.ms[0],
            move_one_light_ms: pair.ms[1],
            faces: pair.faces[1],
            pair_ratio: pair.pair_ratio,
        });
    }

    // Many lights: the lights table's scene and size, with the scene's default map size and
    // memory budget (what a user gets; the size steps down to fit).
    let mut many = with_triangles(base, config.fixed_triangles);
    many.lights = light_grid(&many, config.shadow_many_lights);
    let mut uploaded = gpu.renderer.upload(&many, config.fixed_ldt_size)?;
    let all_many: Vec<usize> = (0..many.lights.len()).collect();
    let small = config.scaling_size;
    let many_cached = compare(
        gpu,
        &many,
        &mut uploaded,
        small,
        warmup,
        config.shadow_many_frames.max(1),
        [Off, Cached],
    )?;
    b.say(&many_cached.line(&format!(
        "{} lights, maps {}²: cached ÷ off",
        many.lights.len(),
        uploaded.shadow_map_size()
    )));
    // No warm-up: the maps are current after the comparison above, so the first frame of
    // each pair that moves every light renders every face, as a scene's first frame does.
    let first = compare(
        gpu,
        &many,
        &mut uploaded,
        small,
        0,
        config.shadow_first_frames.max(1),
        [Cached, Move(&all_many)],
    )?;
    b.say(&first.line("every light moved (first frame) ÷ cached"));
    let many_lights = ShadowLightsRow {
        cached: many_cached.workload(
            uploaded.triangle_count(),
            uploaded.light_count(),
            small,
            uploaded.shadow_map_size(),
        ),
        first_frame_ms: first.ms[1],
        first_frame_faces: first.faces[1],
        first_frames: first.frames,
    };

    Ok(ShadowReport {
        cached: cached.workload(
            paper_scene.mesh.triangle_count(),
            paper_scene.lights.len(),
            size,
            map_size,
        ),
        unshadowed_wall_ms: cached.wall_ms[0],
        shadowed_wall_ms: cached.wall_ms[1],
        move_frames: one.frames,
        move_one_light_ms: one.ms[1],
        move_one_light_faces: one.faces[1],
        move_one_light_pair_ratio: one.pair_ratio,
        move_all_lights_ms: every.ms[1],
        move_all_lights_faces: every.faces[1],
        move_all_lights_pair_ratio: every.pair_ratio,
        sizes,
        many_lights,
    })
}

/// `scene` with shadows on, faces of `size` texels, and a memory budget that holds every light's
/// cube at that size (so the size table measures the size it names).
fn with_shadow_maps(scene: &Scene, size: u32) -> Scene {
    let mut scene = scene.clone();
    let r = &mut scene.desc.render;
    r.shadows = true;
    r.shadow_map_size = size;
    let bytes = scene.lights.len() as u64 * 6 * u64::from(size) * u64::from(size) * 4;
    r.shadow_budget_mb = r.shadow_budget_mb.max(bytes.div_ceil(1 << 20) as u32);
    for l in &mut scene.lights {
        l.shadows = true;
    }
    scene
}

/// One side of a shadow comparison (`physical` shading, whole frames).
#[derive(Debug, Clone, Copy)]
enum ShadowMode<'a> {
    /// Shadows off.
    Off,
    /// Shadows on, no light moved since the last frame: no face is rendered.
    Cached,
    /// These lights moved (1 cm, back and forth) just before the frame: their faces are
    /// rendered again.
    Move(&'a [usize]),
}

/// Two shadow modes timed alternately.
struct ShadowPair {
    frames: usize,
    /// Median frame time per mode, ms (GPU timestamps where available).
    ms: [f64; 2],
    /// Median wall time around submit + wait per mode, ms.
    wall_ms: [f64; 2],
    /// Median of mode 1 ÷ mode 0 over back-to-back frame pairs.
    pair_ratio: f64,
    /// Shadow faces every timed frame of each mode rendered.
    faces: [usize; 2],
}

impl ShadowPair {
    /// Shadows off (mode 0) against on and cached (mode 1), for the report.
    fn workload(
        &self,
        triangles: usize,
        lights: usize,
        (width, height): (u32, u32),
        map_size: u32,
    ) -> ShadowWorkload {
        ShadowWorkload {
            triangles,
            lights,
            width,
            height,
            map_size,
            frames: self.frames,
            unshadowed_ms: self.ms[0],
            shadowed_ms: self.ms[1],
            ratio: self.ms[1] / self.ms[0],
            pair_ratio: self.pair_ratio,
        }
    }

    fn line(&self, what: &str) -> String {
        format!(
            "{what}: {:.2} ms ({} faces) vs {:.2} ms ({} faces), paired {:.3}",
            self.ms[1], self.faces[1], self.ms[0], self.faces[0], self.pair_ratio
        )
    }
}

/// Times two shadow modes of `scene` (uploaded as `uploaded`) alternately, ABBA, `physical`
/// shading, whole frames. Fails if a mode's frames do not all render the same number of faces
/// (a cached frame that renders any would not be cached).
fn compare(
    gpu: &Gpu,
    scene: &Scene,
    uploaded: &mut GpuScene,
    (width, height): (u32, u32),
    warmup: usize,
    frames: usize,
    modes: [ShadowMode; 2],
) -> Result<ShadowPair> {
    let target = gpu.renderer.create_target(width, height)?;
    let settings = |shadows| FrameSettings {
        camera: scene.desc.camera,
        shading: Shading::Physical,
        ambient_cd_m2: scene.desc.render.ambient_cd_m2,
        shadows,
    };
    let mut moved = scene.lights.clone();
    let mut nudged = false;
    let timed = alternate(warmup, frames, |m| {
        let frame = match modes[m] {
            ShadowMode::Off => settings(false),
            ShadowMode::Cached => settings(true),
            ShadowMode::Move(which) => {
                // Back and forth by 1 cm, so every move is a move and the lights stay where
                // the scene puts them.
                nudged = !nudged;
                for &i in which {
                    moved[i].position[0] =
                        scene.lights[i].position[0] + if nudged { 0.01 } else { 0.0 };
                }
                uploaded.set_lights(&gpu.renderer, &moved)?;
                settings(true)
            }
        };
        gpu.frame(uploaded, &frame, &target, Span::Frame)
    })?;
    uploaded.set_lights(&gpu.renderer, &scene.lights)?;
    let faces = [0, 1].map(|m| {
        let f: Vec<usize> = timed.samples[m].iter().map(|s| s.faces).collect();
        if f.iter().all(|&n| n == f[0]) {
            Ok(f[0])
        } else {
            Err(anyhow::anyhow!(
                "{:?} frames rendered {f:?} shadow faces: not one number",
                modes[m]
            ))
        }
    });
    let [f0, f1] = faces;
    Ok(ShadowPair {
        frames,
        ms: timed.ms(),
        wall_ms: timed.wall_ms(),
        pair_ratio: timed.pair_ratio(),
        faces: [f0?, f1?],
    })
}

/// The shadow tables of the report.
pub fn markdown(s: &mut String, sh: &ShadowReport) {
    let _ = writeln!(s, "## Shadows\n");
    let _ = writeln!(
        s,
        "The paper's workload ({} triangles, {} lights, {}×{}, `physical` shading) with shadows; maps \
         {}² unless varied. Every time spans the whole frame: the shadow faces rendered, then the \
         forward pass. A moved light moves by 1 cm before every frame, so its faces are rendered \
         again, as while dragging it in the viewer. {} timed frames per mode for the cached row, {} \
         for the others; paired = median over back-to-back frames of the row ÷ the frame it is \
         compared with.\n",
        sh.cached.triangles,
        sh.cached.lights,
        sh.cached.width,
        sh.cached.height,
        sh.cached.map_size,
        sh.cached.frames,
        sh.move_frames
    );
    let mut t = Table::new(
        s,
        &[
            ("frame", L),
            ("faces rendered", R),
            ("time", R),
            ("compared with", L),
            ("ratio", R),
            ("paired", R),
        ],
    );
    let off = ms_fps(sh.cached.unshadowed_ms);
    t.row(&[&"shadows off", &0, &off, &"", &"", &""]);
    t.row(&[
        &"shadows on, maps cached",
        &0,
        &ms_fps(sh.cached.shadowed_ms),
        &"shadows off",
        &f3(sh.cached.ratio),
        &f3(sh.cached.pair_ratio),
    ]);
    for (what, ms, faces, pair) in [
        (
            "one light moved",
            sh.move_one_light_ms,
            sh.move_one_light_faces,
            sh.move_one_light_pair_ratio,
        ),
        (
            "every light moved",
            sh.move_all_lights_ms,
            sh.move_all_lights_faces,
            sh.move_all_lights_pair_ratio,
        ),
    ] {
        t.row(&[
            &what,
            &faces,
            &ms_fps(ms),
            &"maps cached",
            &f3(ms / sh.cached.shadowed_ms),
            &f3(pair),
        ]);
    }
    t.end();
    let _ = writeln!(s, "### Shadow-map size\n");
    let _ = writeln!(
        s,
        "One light moved per frame against the maps cached, same workload.\n"
    );
    let mut t = Table::new(
        s,
        &[
            ("map", R),
            ("faces rendered", R),
            ("cached", R),
            ("one light moved", R),
            ("paired", R),
        ],
    );
    for row in &sh.sizes {
        t.row(&[
            &format!("{}²", row.map_size),
            &row.faces,
            &ms_fps(row.cached_ms),
            &ms_fps(row.move_one_light_ms),
            &f3(row.pair_ratio),
        ]);
    }
    t.end();
    let m = &sh.many_lights;
    let _ = writeln!(s, "### {} lights with shadows\n", m.cached.lights);
    let _ = writeln!(
        s,
        "{} triangles at {}×{}, maps {}² (the default size, stepped down to fit the default \
         memory budget); {} timed frames per mode cached, {} samples of the first frame (every \
         light moved, so every face rendered).\n",
        m.cached.triangles,
        m.cached.width,
        m.cached.height,
        m.cached.map_size,
        m.cached.frames,
        m.first_frames
    );
    let mut t = Table::new(
        s,
        &[
            ("frame", L),
            ("faces rendered", R),
            ("time", R),
            ("ratio to shadows off", R),
            ("paired", R),
        ],
    );
    t.row(&[
        &"shadows off",
        &0,
        &ms_fps(m.cached.unshadowed_ms),
        &"",
        &"",
    ]);
    t.row(&[
        &"shadows on, maps cached",
        &0,
        &ms_fps(m.cached.shadowed_ms),
        &f3(m.cached.ratio),
        &f3(m.cached.pair_ratio),
    ]);
    t.row(&[
        &"first frame",
        &m.first_frame_faces,
        &ms_fps(m.first_frame_ms),
        &format!("{:.1}", m.first_frame_ms / m.cached.unshadowed_ms),
        &"",
    ]);
    t.end();
}
