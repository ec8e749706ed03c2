//! `gonio calc SCENE --fill ARRAY [--grid GRID] [--write]`: the fewest luminaires of a field
//! array that meet a grid's `required_lux` and `required_u0`, interreflections included.
//!
//! Prints the lumen-method estimate and what it was made of, each layout as it is computed
//! (rows × columns, Ē, Emin, U0, PASS/FAIL), and the answer; `--write` puts the answer's
//! `rows` and `columns` into the array's table of the scene file, touching nothing else (the
//! file is read again just before, so edits made meanwhile are kept). When no layout up to the
//! scene's light limit passes it says so, and `gonio` exits 3.

use std::fmt::Write as _;

use gonio_calc::fill::{Estimate, Fill, FillJob, Layout, Step, Tried, find_field, one_member};
use gonio_calc::{Occluder, parse_grids};
use gonio_files::FsAssets;
use gonio_render::Scene;
use serde_json::{Value, json};
use toml_edit::{DocumentMut, Item};

use crate::Failure;
use crate::calc::{Args, Outcome};

/// Fills array `array` as `args` say: `log` receives warnings and progress, `print` each line
/// of the report as it is known (text mode only; the JSON object comes back whole).
pub fn run(
    args: &Args,
    array: &str,
    log: &mut dyn FnMut(String),
    print: &mut dyn FnMut(&str),
) -> Result<Outcome, Failure> {
    let (text, file) = crate::options::read_scene(&args.scene)?;
    let assets = FsAssets::beside(&args.scene);
    let scene = Scene::load(&text, &file, &assets)?;
    for w in &scene.warnings {
        log(format!("warning: {w}"));
    }
    let grids = parse_grids(&text, &file)?;
    let g = match (&args.grid, grids.len()) {
        (Some(name), _) => grids.iter().position(|g| &g.name == name).ok_or_else(|| {
            Failure::BadInput(format!(
                "{file}: --grid {name}: no [[grid]] of that name; the scene's grids: {}",
                names(&grids)
            ))
        })?,
        (None, 1) => 0,
        (None, 0) => {
            return Err(Failure::BadInput(format!(
                "{file}: no [[grid]] tables: --fill needs a grid with required_lux to meet"
            )));
        }
        (None, _) => {
            return Err(Failure::BadInput(format!(
                "{file}: --fill needs --grid NAME, the scene has several: {}",
                names(&grids)
            )));
        }
    };
    let k = find_field(&scene, array, &file)?;
    let base = one_member(&scene, k, &file)?;
    let occluder = Occluder::new(&base.mesh);
    let mut indirect = if base.desc.render.indirect && !args.direct_only {
        crate::indirect::prepare(&base, Some(&occluder), args.verbose, log)?
    } else {
        None
    };
    let rays = gonio_files::indirect::gather_rays(&base);
    let grid = &grids[g];
    let method = if indirect.is_some() {
        "direct + interreflections"
    } else {
        "direct light only"
    };
    let mut head = format!("Filling array `{array}` to grid `{}` (", grid.name);
    let mut wants = Vec::new();
    if let Some(e) = grid.required_lux {
        wants.push(format!("Ē ≥ {e} lx"));
    }
    if let Some(u) = grid.required_u0 {
        wants.push(format!("U0 ≥ {u}"));
    }
    let _ = write!(head, "{}), {method}:", wants.join(", "));
    let json = args.json;
    let mut say = |line: &str| {
        if !json {
            print(line);
        }
    };
    say(&head);
    let job = FillJob {
        base: &base,
        file: &file,
        array: k,
        grid: (grid, g),
        occluder: &occluder,
        indirect: indirect.as_mut().map(|i| (i, rays)),
    };
    let started = std::time::Instant::now();
    let fill = gonio_calc::fill::fill(job, &mut |step| match step {
        Step::Estimate(e, start) => {
            say(estimate_text(e, start).trim_end());
            say("Layouts computed (rows × columns):");
        }
        Step::Tried(t) => say(&tried_line(t)),
    })?;
    let seconds = started.elapsed().as_secs_f64();
    if json {
        let mut s = serde_json::to_string_pretty(&fill_json(&file, array, grid, &fill))
            .map_err(|e| Failure::Failed(format!("cannot write JSON: {e}")))?;
        s.push('\n');
        return Ok(Outcome {
            text: s,
            all_pass: fill.found.is_some(),
            written: Vec::new(),
        });
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} layouts computed in {seconds:.1} s.",
        fill.tried.len()
    );
    let mut written = Vec::new();
    match &fill.found {
        None => {
            let _ = writeln!(
                out,
                "No layout of `{array}` up to {} luminaires meets grid `{}`'s requirements.",
                fill.limit, grid.name
            );
        }
        Some(t) => {
            let _ = writeln!(
                out,
                "Fewest that pass: {} rows × {} columns = {} luminaires (Ē {:.1} lx, U0 {}).",
                t.layout.rows,
                t.layout.columns,
                t.layout.count(),
                t.stats.e_avg,
                u0(t)
            );
            if args.write {
                let now = crate::options::read_scene(&args.scene)?.0;
                let new = write_counts(&now, &file, array, t.layout)?;
                gonio_files::write_atomic(&args.scene, new.as_bytes())
                    .map_err(|e| Failure::Failed(e.to_string()))?;
                let _ = writeln!(
                    out,
                    "Wrote rows = {}, columns = {} into {file}.",
                    t.layout.rows, t.layout.columns
                );
                written.push(args.scene.clone());
            }
        }
    }
    Ok(Outcome {
        text: out,
        all_pass: fill.found.is_some(),
        written,
    })
}

fn names(grids: &[gonio_calc::Grid]) -> String {
    let n: Vec<&str> = grids.iter().map(|g| g.name.as_str()).collect();
    n.join(", ")
}

fn u0(t: &Tried) -> String {
    t.stats.u0.map_or("-".into(), |u| format!("{u:.2}"))
}

fn tried_line(t: &Tried) -> String {
    format!(
        "  {:>3} × {:<3} = {:>5}   Ē {:>8.1} lx   Emin {:>8.1} lx   U0 {:>5}   {}",
        t.layout.rows,
        t.layout.columns,
        t.layout.count(),
        t.stats.e_avg,
        t.stats.e_min,
        u0(t),
        if t.pass { "PASS" } else { "FAIL" }
    )
}

/// The lumen method's figures, and the count the search starts from.
fn estimate_text(e: &Estimate, start: usize) -> String {
    let mut s = String::new();
    match (e.required_lux, e.luminaires) {
        (Some(lux), Some(n)) => {
            let _ = writeln!(
                s,
                "Lumen method: N = Ē·A / (Φ·CU·MF) = {lux} lx × {:.2} m² / ({:.0} lm × {:.3} × {}) = {n:.1} luminaires (started from {}).",
                e.area_m2(),
                e.flux_lm,
                e.cu,
                e.maintenance_factor,
                start
            );
        }
        (Some(_), None) => {
            let _ = writeln!(
                s,
                "Lumen method: no estimate (no light of the array reaches the work plane); started from 1."
            );
        }
        (None, _) => {
            let _ = writeln!(
                s,
                "Lumen method: no estimate (the grid requires only U0); started from 1."
            );
        }
    }
    let _ = writeln!(
        s,
        "  room {:.2} m × {:.2} m, luminaires {:.2} m above the work plane: RCR {:.2}; \
         reflectances ceiling cavity {:.0} %, walls {:.0} %, floor cavity {:.0} %",
        e.length_m,
        e.width_m,
        e.mounting_m,
        e.rcr,
        100.0 * e.ceiling_cavity,
        100.0 * e.walls,
        100.0 * e.floor_cavity
    );
    let _ = writeln!(
        s,
        "  CU {:.3}: the data sheet's zonal-cavity coefficient (IES LM-57) of the luminaire as aimed in the scene",
        e.cu
    );
    s
}

fn fill_json(file: &str, array: &str, grid: &gonio_calc::Grid, fill: &Fill) -> Value {
    let e = &fill.estimate;
    let layout = |t: &Tried| {
        json!({
            "rows": t.layout.rows,
            "columns": t.layout.columns,
            "luminaires": t.layout.count(),
            "e_avg": t.stats.e_avg,
            "e_min": t.stats.e_min,
            "u0": t.stats.u0,
            "pass": t.pass,
        })
    };
    json!({
        "scene": file,
        "array": array,
        "grid": grid.name,
        "required_lux": grid.required_lux,
        "required_u0": grid.required_u0,
        "estimate": {
            "luminaires": e.luminaires,
            "area_m2": e.area_m2(),
            "length_m": e.length_m,
            "width_m": e.width_m,
            "mounting_m": e.mounting_m,
            "rcr": e.rcr,
            "ceiling_cavity_reflectance": e.ceiling_cavity,
            "wall_reflectance": e.walls,
            "floor_cavity_reflectance": e.floor_cavity,
            "flux_lm": e.flux_lm,
            "cu": e.cu,
            "maintenance_factor": e.maintenance_factor,
        },
        "start": fill.start,
        "limit": fill.limit,
        "tried": fill.tried.iter().map(layout).collect::<Vec<_>>(),
        "found": fill.found.as_ref().map(layout),
    })
}

/// `text` with array `array`'s `rows` and `columns` set to `layout`'s, each keeping its
/// comment and spacing; nothing else changes.
fn write_counts(text: &str, file: &str, array: &str, layout: Layout) -> Result<String, Failure> {
    let bad = |m: &str| Failure::Failed(format!("{file}: cannot write the layout: {m}"));
    let mut doc: DocumentMut = text
        .parse()
        .map_err(|e: toml_edit::TomlError| bad(&e.to_string()))?;
    let tables = doc
        .get_mut("array")
        .and_then(Item::as_array_of_tables_mut)
        .ok_or_else(|| bad("the file has no [[array]] tables any more"))?;
    let table = tables
        .iter_mut()
        .find(|t| t.get("name").and_then(Item::as_str) == Some(array))
        .ok_or_else(|| {
            bad(&format!(
                "the file has no [[array]] called `{array}` any more"
            ))
        })?;
    for (key, n) in [("rows", layout.rows), ("columns", layout.columns)] {
        let mut value = toml_edit::Value::from(n as i64);
        if let Some(Item::Value(old)) = table.get(key) {
            *value.decor_mut() = old.decor().clone();
        }
        table.insert(key, Item::Value(value));
    }
    Ok(doc.to_string())
}
