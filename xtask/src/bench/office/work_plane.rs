//! Part (c) of the office rows: `gonio calc` of the office's work plane, timed, and its
//! paragraph.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result, ensure};
use gonio_calc::{Occluder, compute, parse_grids};
use gonio_render::Scene;
use serde::{Deserialize, Serialize};

use super::super::harness::{Bench, median};
use super::{OFFICE, Sizes};

/// The goal for the work plane's calculation, ms.
const CALC_GOAL_MS: f64 = 10_000.0;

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

/// Times the calculation and says what it measured.
pub(super) fn run(b: &mut Bench, office: &Scene, sizes: &Sizes) -> Result<OfficeCalc> {
    let calc = calc(office, sizes)?;
    b.say(&format!(
        "office: calc of {} points × {} lights in {:.0} ms (goal {:.0} ms), Ē {:.0} lx",
        calc.points, calc.lights, calc.median_ms, calc.goal_ms, calc.e_avg
    ));
    Ok(calc)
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

/// The calculation's paragraph.
pub(super) fn markdown(s: &mut String, c: &OfficeCalc) {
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
}
