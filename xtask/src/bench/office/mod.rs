//! The office-floor rows of `cargo xtask bench` (issue 25): the committed open-plan office
//! (`fixtures/scenes/office/`, 40 m × 25 m, 400 luminaires) as a building, not a room.
//!
//! (a) Frames with shadows on and every map cached, at the scaling tables' size (480×270), seen
//! from the scene's own camera (eye height, across the floor), the floor lit by a grid of 8, 32,
//! 128, 512 and 2,048 copies of its downlight (built in memory with the harness's `light_grid`,
//! under the ceiling over the whole plan, so some sit over the core), each row's ratio to the
//! 8-light frame; goals: 512 lights ≤ 3×, 2,048 ≤ 6×. (b) The shadow maps' first frame (every face
//! rendered) and a frame after one light moved 1 cm, with the face size the memory budget left, for
//! each of those rows and for the committed floor's own 400 luminaires. A scene the renderer
//! refuses to upload (more shadowed lights than its cube-map arrays hold) is a row "refused:
//! <message>", not a failed run. (c) `gonio calc` of the office's work plane: `gonio_calc::compute`
//! on all four zone grids of the scene file, every one of the 400 luminaires, exact shadow rays;
//! goal ≤ 10 s. (d) What the frame goals ask of any culling: on the grid rows' lightings, at points
//! of the floor and of the desk-top plane (exact shadow rays), the fewest lights a point must shade
//! for what it leaves out to stay below 0.1 lx, 1 %, 2 % and 5 % of its illuminance, counted by an
//! oracle that knows every light's true share there and keeps the largest
//! ([`oracle::lights_needed`]): a lower bound for any method that shades a subset of the lights
//! exactly, set beside what a goal leaves (its ratio × the 8-light row's 8 lights, the frame time
//! being linear in the lights shaded). (e) What approximating the far lights instead would cost in
//! accuracy ([`far_field::far_field`]): each light split by distance into a near part (weight 1 to
//! `reach`, smoothstep to 0 at `reach` + 1 m), shaded exactly, and the rest, baked at the corners
//! of a square grid on the floor (a window west of the core) with exact shadow rays and
//! interpolated bilinearly, as a light map would hold it; at the cells' centres, the lights within
//! the near reach and the interpolation's error as a share of the exact illuminance.
//!
//! (f) The interreflections of the committed floor (its two light groups) and of the largest
//! grid row's lighting as one group: prepare time and memory ([`interreflections`]), run as the
//! experiment `office-groups`.
//!
//! Each part is one file: (a) and (b), one upload per lighting, in [`frames`]; (c) in
//! [`work_plane`]; (d) in [`oracle`]; (e) in [`far_field`]. This file holds the run's sizes, the
//! committed office and the order the parts run and report in.

mod far_field;
mod frames;
mod interreflections;
mod oracle;
mod work_plane;

use std::path::Path;

use anyhow::{Context, Result};
use gonio_calc::Occluder;
use gonio_render::Scene;
use serde::{Deserialize, Serialize};

use super::harness::Bench;
use super::harness::scene::light_grid;

use far_field::FarFieldRow;
use frames::LightsRow;
pub use interreflections::IndirectRow;
use oracle::OracleRow;
use work_plane::OfficeCalc;

/// The committed office, relative to the workspace root.
const OFFICE: &str = "fixtures/scenes/office/office.toml";

/// The goals of issues 25 and 33: (lights, most frame time as a multiple of the 8-light
/// frame), at tolerance [`GOAL_TOLERANCE`].
const GOALS: [(usize, f64); 2] = [(512, 3.0), (2048, 6.0)];
/// The relative tolerance the goals are for (issue 33's decision).
const GOAL_TOLERANCE: f64 = 0.02;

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
    /// Relative tolerances (`[render] tolerance`, light-tree cuts) the grid rows are also
    /// timed at, beside the exact lists (tolerance 0).
    tolerances: Vec<f64>,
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
                tolerances: vec![0.02],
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
                tolerances: vec![0.02],
                oracle_spacing: 1.0,
                // The reaches that leave about the goals' 24 and 48 lights per point.
                far_field: (vec![(512, 3.5), (2048, 3.0)], 0.125, 10.0),
            }
        }
    }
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

/// The office floor as committed (also the area experiment's second scene).
pub(super) fn load() -> Result<Scene> {
    let file = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(OFFICE);
    let text = std::fs::read_to_string(&file).with_context(|| file.display().to_string())?;
    let assets = gonio_files::FsAssets::beside(&file);
    Ok(Scene::load(&text, OFFICE, &assets)?)
}

/// A copy of `office` lit by a grid of `n` copies of its downlight, every one casting shadows.
fn shadowed_grid(office: &Scene, n: usize) -> Scene {
    let mut s = office.clone();
    s.lights = light_grid(office, n);
    for l in &mut s.lights {
        l.shadows = true;
    }
    s
}

/// Runs the office rows.
pub fn run(b: &mut Bench) -> Result<OfficeReport> {
    let sizes = Sizes::of(b.config.quick);
    let office = load()?;
    let rows = frames::rows(b, &office, &sizes)?;
    let calc = work_plane::run(b, &office, &sizes)?;
    let occluder = Occluder::new(&office.mesh);
    let oracle = oracle::rows(b, &office, &occluder, &sizes);
    let far_field = far_field::rows(b, &office, &occluder, &sizes);
    Ok(OfficeReport {
        rows,
        calc,
        oracle,
        far_field,
    })
}

/// Runs part (f), the experiment `office-groups` of its own (the frames of `office` take
/// minutes on lavapipe; this takes the CPU only).
pub fn run_groups(b: &mut Bench) -> Result<Vec<IndirectRow>> {
    let sizes = Sizes::of(b.config.quick);
    interreflections::rows(b, &load()?, &sizes)
}

/// The report's section.
pub fn markdown(s: &mut String, r: &OfficeReport) {
    frames::markdown(s, &r.rows);
    work_plane::markdown(s, &r.calc);
    oracle::markdown(s, &r.oracle);
    far_field::markdown(s, &r.far_field);
}

/// The `office-groups` section.
pub fn groups_markdown(s: &mut String, rows: &[IndirectRow]) {
    interreflections::markdown(s, rows);
}
