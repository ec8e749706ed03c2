//! Luminous openings in `gonio calc`: every grid of the living room (its `[[grid]]` tables)
//! computed with the lights' luminous openings (the downlight's file states a 0.12 m disc, so
//! points within 0.6 m of a luminaire take the area path) against the same lights as points.
//! The goal is the openings issue's: area ÷ point ≤ 2.
//!
//! And the picture: frames of the living room and the office floor with every light an area
//! source (the openings their files state; and the living room with every light given a 0.6 m
//! square panel, whose near field reaches 4.2 m) against the same lights as points, rendered
//! alternately on one adapter, shadows as each scene says (goal ≤ 1.3).

use std::fmt::Write as _;
use std::time::Instant;

use anyhow::{Context, Result, ensure};
use gonio_calc::{Occluder, compute, parse_grids};
use gonio_render::{FrameSettings, Scene, Shading};
use gonio_scene::Opening;
use serde::{Deserialize, Serialize};

use super::harness::gpu::Span;
use super::harness::scene::BASE_SCENE;
use super::harness::{Bench, alternate, median};

/// The grids timed with openings and as points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AreaRow {
    /// Grids of the scene file.
    pub grids: usize,
    /// Their points, all together.
    pub points: usize,
    /// Lights with a luminous opening.
    pub lights_with_opening: usize,
    /// Timed runs of each.
    pub runs: usize,
    /// Every grid with the openings, median ms.
    pub area_ms: f64,
    /// Every grid with every light a point, median ms.
    pub point_ms: f64,
    /// area ÷ point: the median over the runs of each pair's ratio.
    pub ratio: f64,
    /// The goal for the ratio.
    pub goal_ratio: f64,
    /// The largest difference between the two at any point, relative to the point's value
    /// (where the point gives at least 1 lx).
    pub max_change: f64,
    /// The picture's frames, area source ÷ point, per scene and opening.
    #[serde(default)]
    pub frames: Vec<AreaFrameRow>,
}

/// One scene's frames with its lights' openings against the same lights as points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AreaFrameRow {
    /// The scene.
    pub scene: String,
    /// The openings: `"files"` (what the files state) or `"panel 0.6 m"` (every light).
    pub openings: String,
    /// Lights, and those with an opening.
    pub lights: usize,
    /// Lights with an opening.
    pub with_opening: usize,
    /// Whether shadows were on.
    pub shadows: bool,
    /// Image size.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Timed frames of each.
    pub frames: usize,
    /// Median forward-pass time as points, ms.
    pub point_ms: f64,
    /// Median forward-pass time with the openings, ms.
    pub area_ms: f64,
    /// The paired ratio, area ÷ point.
    pub ratio: f64,
    /// The goal for the ratio.
    pub goal_ratio: f64,
}

/// Times `scene`'s frames with `opening` on every light (`None`: as the files state) against
/// every light a point.
fn frame_row(
    b: &mut Bench,
    name: &str,
    scene: &Scene,
    opening: Option<(&str, Opening)>,
) -> Result<AreaFrameRow> {
    let mut area = scene.clone();
    if let Some((_, o)) = opening {
        for l in &mut area.lights {
            l.opening = o;
        }
    }
    let mut point = scene.clone();
    for l in &mut point.lights {
        l.opening = Opening::Point;
    }
    let (width, height) = if b.config.quick {
        (160, 120)
    } else {
        (640, 480)
    };
    // The office floor's frames take about 16 s each on lavapipe (400 shadowed lights).
    let frames = match (b.config.quick, scene.lights.len() > 100) {
        (true, _) => 2,
        (false, false) => 20,
        (false, true) => 3,
    };
    let gpu = b.gpu;
    let ldt = scene.desc.render.ldt_size;
    let uploads = [
        gpu.renderer.upload(&point, ldt)?,
        gpu.renderer.upload(&area, ldt)?,
    ];
    let target = gpu.renderer.create_target(width, height)?;
    let settings = FrameSettings {
        camera: scene.desc.camera,
        shading: Shading::Physical,
        ambient_cd_m2: scene.desc.render.ambient_cd_m2,
        shadows: scene.desc.render.shadows,
    };
    let timed = alternate(b.config.warmup.max(1), frames, |m| {
        gpu.frame(&uploads[m], &settings, &target, Span::Forward)
    })?;
    let [point_ms, area_ms] = timed.ms();
    let row = AreaFrameRow {
        scene: name.into(),
        openings: opening.map_or("files".into(), |(n, _)| n.into()),
        lights: area.lights.len(),
        with_opening: area.lights.iter().filter(|l| !l.opening.is_point()).count(),
        shadows: settings.shadows,
        width,
        height,
        frames,
        point_ms,
        area_ms,
        ratio: timed.pair_ratio(),
        goal_ratio: 1.3,
    };
    b.say(&format!(
        "area frames: {name}, openings {}: {:.2} ms as points, {:.2} ms with openings, paired ratio {:.2} (goal ≤ 1.3)",
        row.openings, row.point_ms, row.area_ms, row.ratio
    ));
    Ok(row)
}

/// The frame rows: the living room and the office floor with their files' openings, and the
/// living room with every light a 0.6 m panel.
fn frame_rows(b: &mut Bench) -> Result<Vec<AreaFrameRow>> {
    let panel = Opening::Rectangle {
        width: 0.6,
        length: 0.6,
    };
    let office = super::office::load()?;
    let living = b.base.clone();
    // The office's 400 lights as panels would take most of an hour on lavapipe: its own
    // openings only.
    let rows = vec![
        frame_row(b, "living room", &living, None)?,
        frame_row(b, "living room", &living, Some(("panel 0.6 m", panel)))?,
        frame_row(b, "office floor", &office, None)?,
    ];
    Ok(rows)
}

/// Times the living room's grids with and without the openings.
pub fn run(b: &mut Bench) -> Result<AreaRow> {
    let root = crate::workspace_root()?;
    let path = root.join(BASE_SCENE);
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read {}", path.display()))?;
    let grids = parse_grids(&text, BASE_SCENE)?;
    ensure!(!grids.is_empty(), "{BASE_SCENE} has no [[grid]]");
    let area = b.base.clone();
    let mut point = area.clone();
    for l in &mut point.lights {
        l.opening = Opening::Point;
    }
    let with_opening = area.lights.iter().filter(|l| !l.opening.is_point()).count();
    let occluder = Occluder::new(&area.mesh);
    let runs = if b.config.quick { 5 } else { 51 };
    // The two alternate, run by run, and the ratio is the median of each pair's: a machine
    // whose load drifts slows both alike.
    let once = |scene: &gonio_scene::Scene| {
        let t = Instant::now();
        let lux: Vec<f64> = grids
            .iter()
            .flat_map(|g| compute(scene, &occluder, g).lux)
            .collect();
        (t.elapsed().as_secs_f64() * 1e3, lux)
    };
    let (mut area_times, mut point_times, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
    let (mut area_lux, mut point_lux) = (Vec::new(), Vec::new());
    for _ in 0..runs {
        let (a, lux_a) = once(&area);
        let (p, lux_p) = once(&point);
        (area_lux, point_lux) = (lux_a, lux_p);
        area_times.push(a);
        point_times.push(p);
        ratios.push(a / p);
    }
    let (area_ms, point_ms) = (median(&mut area_times), median(&mut point_times));
    let max_change = area_lux
        .iter()
        .zip(&point_lux)
        .filter(|(_, p)| **p >= 1.0)
        .map(|(a, p)| (a - p).abs() / p)
        .fold(0.0, f64::max);
    let row = AreaRow {
        grids: grids.len(),
        points: point_lux.len(),
        lights_with_opening: with_opening,
        runs,
        area_ms,
        point_ms,
        ratio: median(&mut ratios),
        goal_ratio: 2.0,
        max_change,
        frames: frame_rows(b)?,
    };
    b.say(&format!(
        "area: {} grids, {} points, {} lights with an opening: {:.2} ms with openings, {:.2} ms as points, paired ratio {:.2} (goal ≤ 2)",
        row.grids, row.points, row.lights_with_opening, row.area_ms, row.point_ms, row.ratio
    ));
    Ok(row)
}

/// The report's section.
pub fn markdown(s: &mut String, r: &AreaRow) {
    let _ = writeln!(
        s,
        "\n## Luminous openings in `gonio calc`\n\n\
         The living room's {} grids ({} points) under its lights, {} of them with a luminous \
         opening (an area source within five sizes), against the same lights as points: \
         {:.2} ms and {:.2} ms (medians of {} runs, alternating), paired ratio **{:.2}** \
         (goal ≤ {}); the largest change at a point is {:.1} %.\n",
        r.grids,
        r.points,
        r.lights_with_opening,
        r.area_ms,
        r.point_ms,
        r.runs,
        r.ratio,
        r.goal_ratio,
        100.0 * r.max_change
    );
    if r.frames.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "\n### Luminous openings in the picture\n\n\
         Forward-pass time with every light an area source (the openings the files state; \
         and the living room with every light a 0.6 m square panel) against the same lights \
         as points, frames alternating; goal ≤ 1.3.\n\n\
         | scene | openings | lights (with an opening) | shadows | size | points, ms | openings, ms | paired ratio |\n\
         |---|---|---:|---|---|---:|---:|---:|"
    );
    for f in &r.frames {
        let _ = writeln!(
            s,
            "| {} | {} | {} ({}) | {} | {}×{} | {:.2} | {:.2} | **{:.2}** |",
            f.scene,
            f.openings,
            f.lights,
            f.with_opening,
            if f.shadows { "on" } else { "off" },
            f.width,
            f.height,
            f.point_ms,
            f.area_ms,
            f.ratio
        );
    }
}
