//! `gonio calc --fill` on an empty 12 m × 8 m × 3 m room (6 × 4 × 2.8 with `--quick`), 70/50/20,
//! a work plane at 0.8 m with a 0.5 m border required to reach 500 lx and U0 0.6, filled with
//! the office downlight from the ceiling: the time to the answer (the interreflection
//! transfer cast afresh, no cache; then the layouts), how many layouts were computed, and the
//! answer against the lumen-method estimate. The goal is the design issue's: ≤ 10 s.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use gonio_calc::fill::{FillJob, find_field, one_member};
use gonio_calc::{Occluder, parse_grids};
use gonio_scene::{MemoryAssets, Scene};
use serde::{Deserialize, Serialize};

use super::harness::markdown::Align::Right as R;
use super::harness::markdown::Table;

/// One fill.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FillRow {
    /// The room, metres: width × depth × height.
    pub room: [f64; 3],
    /// Patches of the interreflection solution.
    pub patches: usize,
    /// Loading the scene and casting the transfer, s.
    pub prepare_s: f64,
    /// The estimate and every layout, s.
    pub search_s: f64,
    /// Layouts computed.
    pub layouts: usize,
    /// The lumen-method estimate, luminaires.
    pub estimate: f64,
    /// The answer, rows × columns.
    pub found: Option<[usize; 2]>,
    /// Threads available to rayon.
    pub threads: usize,
}

/// A closed box `w` × `d` × `h` around the origin (floor at y = 0), faces wound into the room,
/// in three materials.
fn room_obj(w: f64, d: f64, h: f64) -> String {
    let (x, z) = (w / 2.0, d / 2.0);
    let mut s = String::from("mtllib room.mtl\n");
    for (px, py, pz) in [
        (-x, 0.0, -z),
        (x, 0.0, -z),
        (x, 0.0, z),
        (-x, 0.0, z),
        (-x, h, -z),
        (x, h, -z),
        (x, h, z),
        (-x, h, z),
    ] {
        let _ = writeln!(s, "v {px} {py} {pz}");
    }
    // Each quad's corners in the order that makes its normal point inside.
    let faces = [
        ("floor", [1, 4, 3, 2]),
        ("ceiling", [5, 6, 7, 8]),
        ("walls", [1, 2, 6, 5]),
        ("walls", [2, 3, 7, 6]),
        ("walls", [3, 4, 8, 7]),
        ("walls", [4, 1, 5, 8]),
    ];
    for (m, [a, b, c, e]) in faces {
        let _ = writeln!(s, "usemtl {m}\nf {a} {b} {c}\nf {a} {c} {e}");
    }
    s
}

/// Fills the room; `root` is the repository (for the downlight).
pub fn run(quick: bool) -> Result<FillRow> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let [w, d, h] = if quick {
        [6.0, 4.0, 2.8]
    } else {
        [12.0, 8.0, 3.0]
    };
    let ies = std::fs::read(root.join("fixtures/scenes/office/downlight.ies"))
        .context("the office downlight")?;
    let mut assets = MemoryAssets::new();
    assets.insert("room.obj", room_obj(w, d, h));
    assets.insert(
        "room.mtl",
        "newmtl ceiling\nKd 0.7 0.7 0.7\nnewmtl walls\nKd 0.5 0.5 0.5\nnewmtl floor\nKd 0.2 0.2 0.2\n",
    );
    assets.insert("downlight.ies", ies);
    let (x, z) = (w / 2.0, d / 2.0);
    let text = format!(
        "[camera]\nposition = [0.0, 1.6, {z}]\nlook_at = [0.0, 1.0, 0.0]\n\
         [[model]]\npath = \"room.obj\"\n\
         [[array]]\nname = \"downlights\"\nphotometry = \"downlight.ies\"\nkind = \"field\"\n\
         rows = 1\ncolumns = 1\nmin = [-{x}, -{z}]\nmax = [{x}, {z}]\nheight = \"ceiling\"\n\
         [[grid]]\nname = \"work plane\"\nheight = 0.8\nmin = [-{x}, -{z}]\nmax = [{x}, {z}]\n\
         border = 0.5\nrequired_lux = 500.0\nrequired_u0 = 0.6\n"
    );
    let file = "room.toml";
    let started = Instant::now();
    let scene = Scene::load(&text, file, &assets)?;
    let grids = parse_grids(&text, file)?;
    let k = find_field(&scene, "downlights", file)?;
    let base = one_member(&scene, k, file)?;
    let occluder = Occluder::new(&base.mesh);
    let mut indirect = gonio_files::indirect::prepare(&base, &occluder, false, &|_| {})?;
    let prepare_s = started.elapsed().as_secs_f64();
    let started = Instant::now();
    let fill = gonio_calc::fill::fill(
        FillJob {
            base: &base,
            file,
            array: k,
            grid: (&grids[0], 0),
            occluder: &occluder,
            indirect: Some((&mut indirect, gonio_radiosity::DEFAULT_GATHER_RAYS)),
        },
        &mut |_| {},
    )?;
    Ok(FillRow {
        room: [w, d, h],
        patches: indirect.patches().len(),
        prepare_s,
        search_s: started.elapsed().as_secs_f64(),
        layouts: fill.tried.len(),
        estimate: fill.estimate.luminaires.unwrap_or(0.0),
        found: fill.found.map(|t| [t.layout.rows, t.layout.columns]),
        threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
    })
}

/// The section of report.md.
pub fn markdown(s: &mut String, row: &FillRow) {
    s.push_str(
        "\n## Filling an array to the requirement (`gonio calc --fill`)\n\n\
         An empty room, 70/50/20, the work plane at 0.8 m (border 0.5 m) to reach 500 lx and \
         U0 0.6 with interreflections, filled with the office downlight on the ceiling; the \
         transfer cast afresh (no cache). Goal: ≤ 10 s to the answer.\n\n",
    );
    let [w, d, h] = row.room;
    let found = row
        .found
        .map_or("none".into(), |[r, c]| format!("{r} × {c} = {}", r * c));
    let mut t = Table::new(
        s,
        &[
            ("Room (m)", R),
            ("Patches", R),
            ("Prepare (s)", R),
            ("Search (s)", R),
            ("Total (s)", R),
            ("Layouts", R),
            ("Estimate", R),
            ("Found", R),
            ("Threads", R),
        ],
    );
    t.row(&[
        &format!("{w} × {d} × {h}"),
        &row.patches,
        &format!("{:.2}", row.prepare_s),
        &format!("{:.2}", row.search_s),
        &format!("{:.2}", row.prepare_s + row.search_s),
        &row.layouts,
        &format!("{:.1}", row.estimate),
        &found,
        &row.threads,
    ]);
    t.end();
}
