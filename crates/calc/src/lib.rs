//! gonio-calc: calculation surfaces, the numbers a lighting designer signs off.
//!
//! - [`parse_grids`]: the `[[grid]]` tables of a scene file → validated [`Grid`]s (errors name
//!   file, line, column and key, like the scene parser's).
//! - [`Occluder`]: every triangle of a loaded [`gonio_render::Scene`] in a BVH, for exact
//!   shadow rays.
//! - [`compute`]: point-by-point direct illuminance at the grid's cell centres from every
//!   enabled light, maintained (× MF), with [`Stats`] (Ē, Emin, Emax, U0, Ud) and PASS/FAIL.
//! - [`plot::plot`]: a computed grid as a picture (PNG and SVG): false colour, labelled isolux
//!   lines, the values, the luminaires and the statistics.
//!
//! Direct light only: no interreflections and no ambient term, on the CPU and independent of
//! the renderer's shadow maps, so each checks the other.
//!
//! ```no_run
//! use gonio_calc::*;
//! let text = std::fs::read_to_string("scene.toml")?;
//! let assets = |p: &std::path::Path| std::fs::read(p);
//! let scene = gonio_render::Scene::load(&text, "scene.toml", &assets)?;
//! let occluder = Occluder::new(&scene.mesh);
//! for grid in parse_grids(&text, "scene.toml")? {
//!     let result = compute(&scene, &occluder, &grid);
//!     let _ = (grid.name, result.stats.e_avg, result.stats.u0, result.pass);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod compute;
mod error;
mod grid;
mod occlusion;
pub mod plot;
mod stats;

pub use compute::{GridResult, RAY_OFFSET_M, compute, point_illuminance};
pub use error::Error;
pub use grid::{Grid, MAX_AUTO_SPACING, MAX_POINTS, auto_spacing, parse_grids};
pub use occlusion::{Occluder, RayCache};
pub use stats::Stats;
