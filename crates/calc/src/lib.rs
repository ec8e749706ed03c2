//! gonio-calc: calculation surfaces, the numbers a lighting designer signs off.
//!
//! - [`parse_grids`]: the `[[grid]]` tables of a scene file → validated [`Grid`]s (errors name
//!   file, line, column and key, like the scene parser's).
//! - [`Occluder`]: every triangle of a loaded [`gonio_scene::Scene`] in a BVH, for exact
//!   shadow rays.
//! - [`compute`]: point-by-point direct illuminance at the grid's cell centres from every
//!   enabled light, maintained (× MF), with [`Stats`] (Ē, Emin, Emax, U0, Ud) and PASS/FAIL.
//! - [`plot::plot`]: a computed grid as a picture (PNG and SVG): false colour, labelled isolux
//!   lines, the values, the luminaires and the statistics.
//!
//! - [`compute_with_indirect`]: the same plus interreflections, a final gather over a
//!   [`gonio_radiosity::Indirect`] solution.
//! - [`observer_ugr`]: the unified glare rating (CIE 117) at an `[[observer]]` of the scene,
//!   from the scene's own luminaires, with [`indirect_at_eye`] for its background luminance;
//!   [`observers::rate`] rates every observer of a scene.
//! - [`fill::fill`]: the fewest luminaires of a field array that meet a grid's requirements,
//!   from the lumen-method estimate to exact calculations around it.
//!
//! No ambient term; on the CPU and independent of the renderer's shadow maps, so each checks
//! the other.
//!
//! ```no_run
//! use gonio_calc::*;
//! let text = std::fs::read_to_string("scene.toml")?;
//! let assets = |p: &std::path::Path| std::fs::read(p);
//! let scene = gonio_scene::Scene::load(&text, "scene.toml", &assets)?;
//! let occluder = Occluder::new(&scene.mesh);
//! for grid in parse_grids(&text, "scene.toml")? {
//!     let result = compute(&scene, &occluder, &grid);
//!     let _ = (grid.name, result.stats.e_avg, result.stats.u0, result.pass);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod compute;
mod error;
pub mod fill;
mod glare;
mod grid;
pub mod observers;
pub mod plot;
mod stats;

pub use compute::{GridResult, IndirectInfo, compute, compute_with_field, compute_with_indirect};
pub use error::Error;
pub use glare::{
    AreaSource, GlareTerm, LuminousArea, NotCounted, ObserverResult, indirect_at_eye,
    luminous_area, observer_ugr,
};
pub use grid::{Grid, MAX_AUTO_SPACING, MAX_POINTS, auto_spacing, parse_grids};
// The rays live in gonio-raycast (shared with gonio-radiosity); re-exported for the
// calculation's callers.
pub use gonio_raycast::{Occluder, RAY_OFFSET_M, RayCache, point_illuminance};
pub use stats::Stats;
