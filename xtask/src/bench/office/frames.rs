//! Parts (a) and (b) of the office rows: each lighting of the floor uploaded once (or refused),
//! its first frame (every shadow face rendered), cached frames (none), and frames after one
//! light moved 1 cm; and their table.

use std::fmt::Write as _;

use anyhow::{Result, ensure};
use gonio_render::{Exposure, FrameSettings, GpuScene, OutputSettings, Scene, Shading, ToneCurve};
use serde::{Deserialize, Serialize};

use super::super::harness::gpu::Span;
use super::super::harness::markdown::Align::{Left as L, Right as R};
use super::super::harness::markdown::{Table, f2, ms_fps};
use super::super::harness::scene::light_grid;
use super::super::harness::{Bench, Gpu, median};
use super::{GOAL_TOLERANCE, GOALS, OFFICE, Sizes};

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
    /// The relative tolerance (0: lists exact to `cull_lux`).
    #[serde(default)]
    pub tolerance: f64,
    /// With a tolerance: the illuminance's error against the exact frame (every light at
    /// every pixel), see [`FrameError`].
    #[serde(default)]
    pub error: Option<FrameError>,
}

/// A frame's illuminance against the exact one's, over the pixels that hold geometry and at
/// least 1 lx exactly: |ΔE| / E.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FrameError {
    /// 99th percentile of |ΔE| / E, %.
    pub p99_pct: f64,
    /// Largest |ΔE| / E, %.
    pub max_pct: f64,
    /// Largest |ΔE| / (f E + cull_lux) over every pixel (the half-float rounding of both
    /// allowed for): at most 1 is within the tolerance.
    pub max_share: f64,
}

/// The layout name of the grid rows at relative tolerance `f`: `"grid"` when exact.
fn grid_layout(f: f64) -> String {
    if f > 0.0 {
        format!("grid, tolerance {f}")
    } else {
        "grid".into()
    }
}

/// The rows: the grid lightings at each relative tolerance, then the committed luminaires.
pub(super) fn rows(b: &mut Bench, office: &Scene, sizes: &Sizes) -> Result<Vec<LightsRow>> {
    let mut lightings: Vec<(String, Scene)> = Vec::new();
    for f in std::iter::once(0.0).chain(sizes.tolerances.iter().copied()) {
        for &n in &sizes.counts {
            let mut s = office.clone();
            s.lights = light_grid(office, n);
            s.desc.render.tolerance = f;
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
        let row = lighting(b.gpu, layout, &scene, b.config.scaling_size, sizes)?;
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
    Ok(rows)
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
        tolerance: scene.desc.render.tolerance,
        error: None,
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
    if row.tolerance > 0.0 {
        row.error = Some(error(gpu, scene, &mut uploaded, &frame, (width, height))?);
    }
    Ok(row)
}

/// The illuminance of `scene`'s frame at its tolerance against the exact frame (`cull_lux` 0:
/// every light at every pixel).
fn error(
    gpu: &Gpu,
    scene: &Scene,
    uploaded: &mut GpuScene,
    frame: &FrameSettings,
    (width, height): (u32, u32),
) -> Result<FrameError> {
    let out = OutputSettings {
        width,
        height,
        exposure: Exposure::Ev100(0.0),
        tone_curve: ToneCurve::Aces,
        false_colour: None,
    };
    let r = &gpu.renderer;
    let cut = r.render_image(uploaded, frame, &out)?.illuminance;
    let cull = uploaded.cull_lux();
    uploaded.set_cull_lux(r, 0.0)?;
    let exact = r.render_image(uploaded, frame, &out)?.illuminance;
    uploaded.set_cull_lux(r, cull)?;
    let f = scene.desc.render.tolerance;
    let (mut rel, mut share) = (Vec::new(), 0.0f64);
    for (c, e) in cut.pixels.iter().zip(&exact.pixels) {
        if e[3] == 0.0 {
            continue;
        }
        for ch in 0..3 {
            let (c, e) = (f64::from(c[ch]), f64::from(e[ch]));
            let d = (c - e).abs();
            share = share.max(d / (f * e + cull + (c.abs() + e.abs()) / 2048.0));
            if e >= 1.0 {
                rel.push(100.0 * d / e);
            }
        }
    }
    rel.sort_by(f64::total_cmp);
    let at = |q: f64| {
        rel.get(((rel.len() as f64 - 1.0) * q).round() as usize)
            .copied()
    };
    Ok(FrameError {
        p99_pct: at(0.99).unwrap_or(0.0),
        max_pct: rel.last().copied().unwrap_or(0.0),
        max_share: share,
    })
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

/// The frames' table.
pub(super) fn markdown(s: &mut String, rows: &[LightsRow]) {
    let _ = writeln!(s, "## Office floor\n");
    let (w, h, tri) = rows
        .first()
        .map_or((0, 0, 0), |f| (f.width, f.height, f.triangles));
    let _ = writeln!(
        s,
        "The committed office floor (`{OFFICE}`: 40 m × 25 m, {tri} triangles) from its own \
         camera at {w}×{h}, `physical` shading, shadows on for every light. \"grid\" rows light it \
         with copies of its downlight on a grid under the ceiling, \"office\" with its own 400 \
         luminaires. Cached: median of frames that render no shadow face; first frame: every face \
         rendered; one light moved: 1 cm before each frame. Ratio: cached frame ÷ the cached frame \
         of the first row of the same layout. \"grid\" rows have lists exact to `cull_lux` \
         (tolerance 0); \"tolerance f\" rows shade cuts through the light tree where a cut holds \
         at most `CUT_SHARE` of a cluster's exact list (else that list), each pixel within f of \
         its lux + `cull_lux` of the exact sum. Goals (issues 25 and 33): 512 lights \
         ≤ 3×, 2,048 ≤ 6× at tolerance {GOAL_TOLERANCE}. Error: that frame's illuminance \
         against the exact one (every light at every pixel), |ΔE| / E over the pixels of at \
         least 1 lx, 99th percentile and largest, and the largest |ΔE| / (f E + `cull_lux`) \
         (≤ 1: within the tolerance).\n"
    );
    let base = |layout: &str| {
        rows.iter()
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
            ("error p99", R),
            ("error max", R),
            ("of allowance", R),
        ],
    );
    for x in rows {
        let goal = GOALS
            .iter()
            .find(|(n, _)| {
                *n == x.lights && x.layout.starts_with("grid") && x.tolerance == GOAL_TOLERANCE
            })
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
                &x.error
                    .map_or(String::new(), |e| format!("{:.2} %", e.p99_pct)),
                &x.error
                    .map_or(String::new(), |e| format!("{:.2} %", e.max_pct)),
                &x.error
                    .map_or(String::new(), |e| format!("{:.2}", e.max_share)),
            ]),
        }
    }
    t.end();
}
