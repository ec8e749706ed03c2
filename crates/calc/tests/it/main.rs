//! gonio-calc's integration tests, one binary: grid parsing and the spacing rule, the
//! illuminance against hand computation and against the photometry, occlusion, statistics,
//! and the grid plot.

use gonio_calc::{Grid, Occluder, compute, parse_grids};
use gonio_render::{MemoryAssets, Scene};

mod grids;
mod illuminance;
mod plot;
mod stats;

/// An IES file of a light that gives `cd` candela in every direction.
pub fn isotropic_ies(cd: f64) -> String {
    format!(
        "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 3 1 1 2 0 0 0\n1 1 0\n0 90 180\n0\n{cd} {cd} {cd}\n"
    )
}

/// An OBJ quad with corners `a`, `a + u`, `a + u + v`, `a + v`.
pub fn quad_obj(a: [f64; 3], u: [f64; 3], v: [f64; 3]) -> String {
    let p = |s: f64, t: f64| [0, 1, 2].map(|k| a[k] + s * u[k] + t * v[k]);
    let mut text = String::new();
    for c in [p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)] {
        text += &format!("v {} {} {}\n", c[0], c[1], c[2]);
    }
    text + "f 1 2 3 4\n"
}

/// Loads `scene` (a scene file with grids) with `assets`, and computes every grid.
pub fn run(scene: &str, assets: &MemoryAssets) -> (Scene, Vec<Grid>, Vec<gonio_calc::GridResult>) {
    let loaded = Scene::load(scene, "scene.toml", assets).expect("scene loads");
    let grids = parse_grids(scene, "scene.toml").expect("grids parse");
    let occluder = Occluder::new(&loaded.mesh);
    let results = grids
        .iter()
        .map(|g| compute(&loaded, &occluder, g))
        .collect();
    (loaded, grids, results)
}

/// Relative difference.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}
