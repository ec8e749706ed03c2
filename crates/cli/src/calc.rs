//! `gonio calc SCENE.toml`: the numbers a lighting designer signs off, per calculation grid.
//!
//! Reads the scene and its `[[grid]]` tables, computes the direct illuminance point by point
//! with `gonio-calc` (exact shadow rays, on the CPU) and reports, per grid, the points and
//! spacing, Ē, Emin, Emax, U0, Ud, the maintenance factor and PASS/FAIL against the
//! requirements, as text or one JSON object; optionally one CSV and one picture (PNG and SVG,
//! drawn by `gonio_calc::plot`) per grid. Values are maintained (MF × E) and include
//! interreflections (a final gather over gonio-radiosity's solution) unless `--direct-only` or
//! `[render] indirect = false` asks for direct light alone, which gives the direct figures
//! exactly.
//!
//! `--report FILE.html` (or `FILE.pdf`) writes the project report from the same run
//! ([`crate::project_report`]).

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use gonio_calc::plot::{LightMark, PlotOptions, plot};
use gonio_calc::{Grid, GridResult, Occluder, compute, compute_with_indirect, parse_grids};
use gonio_files::FsAssets;
use gonio_render::Scene;
use serde_json::{Value, json};

use crate::Failure;

/// The exit code of `--check` when a grid fails a requirement.
pub const EXIT_REQUIREMENT_FAILED: u8 = 3;

/// Arguments of `gonio calc`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// The scene file (TOML) with one or more `[[grid]]` tables.
    pub scene: PathBuf,
    /// Print one JSON object instead of the report.
    #[arg(long)]
    pub json: bool,
    /// Add each light's share of every grid's average.
    #[arg(long)]
    pub per_light: bool,
    /// Write one CSV per grid (x, y, z, maintained lux) into this folder.
    #[arg(long, value_name = "DIR")]
    pub csv: Option<PathBuf>,
    /// Write a picture of every grid into this folder, as PNG and SVG: the values in false
    /// colour with labelled isolux lines, the values at the points (when few enough), the
    /// luminaires and the statistics.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Exit with code 3 when any grid fails a requirement.
    #[arg(long)]
    pub check: bool,
    /// Direct light only: no interreflections (today's figures, exactly).
    #[arg(long)]
    pub direct_only: bool,
    /// Print how the interreflections were prepared (patches, rays or the cache, bounces).
    #[arg(short, long)]
    pub verbose: bool,
    /// Find the fewest luminaires of this field array (rows × columns, cells as square as the
    /// rectangle allows) that meet the grid's required_lux and required_u0: the lumen-method
    /// estimate, then exact calculations around it. Exits 3 when no layout passes.
    #[arg(
        long,
        value_name = "ARRAY",
        conflicts_with_all = ["per_light", "csv", "plot", "check"]
    )]
    pub fill: Option<String>,
    /// The grid `--fill` must meet (by name; may be left out when the scene has one).
    #[arg(long, value_name = "GRID", requires = "fill")]
    pub grid: Option<String>,
    /// With --fill: write the rows and columns found into the array's table of the scene file.
    #[arg(long, requires = "fill")]
    pub write: bool,
    /// Write the project report, one HTML page (`FILE.html`, with its picture `FILE.png`
    /// beside it) or, by the `.pdf` extension, A4 PDF pages (`FILE.pdf`, the picture inside):
    /// the picture, the luminaire schedule, the power density, every grid and observer, and
    /// how each number was computed.
    #[arg(long, value_name = "FILE.html|FILE.pdf", conflicts_with = "fill")]
    pub report: Option<PathBuf>,
}

impl From<gonio_calc::Error> for Failure {
    fn from(e: gonio_calc::Error) -> Failure {
        // Every gonio-calc error is about the scene file.
        Failure::of(true, &e)
    }
}

/// What was computed: the text to print and whether every requirement was met.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The report or the JSON object, ending in a newline.
    pub text: String,
    /// False when some grid failed a requirement (grids without requirements pass).
    pub all_pass: bool,
    /// The CSV and plot files written.
    pub written: Vec<PathBuf>,
}

/// Computes every grid of the scene as `args` say; `log` receives warnings.
pub fn run(args: &Args, log: &mut dyn FnMut(String)) -> Result<Outcome, Failure> {
    let started = Instant::now();
    let (text, file_name) = crate::options::read_scene(&args.scene)?;
    let assets = FsAssets::beside(&args.scene);
    let scene = Scene::load(&text, &file_name, &assets)?;
    for w in &scene.warnings {
        log(format!("warning: {w}"));
    }
    let grids = parse_grids(&text, &file_name)?;
    let observers = gonio_scene::desc::parse_observers(&text, &file_name)?;
    if grids.is_empty() && observers.is_empty() {
        return Err(Failure::BadInput(format!(
            "{file_name}: no [[grid]] tables (nor [[observer]]s): add a calculation surface \
             (see the README's \"Calculation surfaces\")"
        )));
    }
    let load_seconds = started.elapsed().as_secs_f64();
    let started = Instant::now();
    let occluder = Occluder::new(&scene.mesh);
    let indirect = if scene.desc.render.indirect && !args.direct_only {
        crate::indirect::prepare(&scene, Some(&occluder), args.verbose, log)?
    } else {
        None
    };
    let rays = gonio_files::indirect::gather_rays(&scene);
    let results: Vec<GridResult> = grids
        .iter()
        .map(|g| match &indirect {
            Some(ind) => compute_with_indirect(&scene, &occluder, g, ind, rays),
            None => compute(&scene, &occluder, g),
        })
        .collect();
    let areas = gonio_calc::observers::areas(&scene, &assets);
    let rated = gonio_calc::observers::rate(
        &scene,
        &occluder,
        observers,
        &areas,
        indirect.as_ref(),
        rays,
    );
    let compute_seconds = started.elapsed().as_secs_f64();
    let all_pass = results.iter().all(|r| r.pass != Some(false))
        && rated.iter().all(|o| o.pass() != Some(false));

    let mut written = Vec::new();
    if let Some(dir) = &args.csv {
        std::fs::create_dir_all(dir).map_err(|e| {
            Failure::Failed(format!("{}: cannot create the folder: {e}", dir.display()))
        })?;
        for (stem, (g, r)) in file_stems(&grids).iter().zip(grids.iter().zip(&results)) {
            let path = dir.join(format!("{stem}.csv"));
            gonio_files::write_atomic(&path, csv(g, r).as_bytes())
                .map_err(|e| Failure::Failed(e.to_string()))?;
            written.push(path);
        }
    }
    if let Some(dir) = &args.plot {
        let mut inputs = assets.files_read();
        inputs.push(args.scene.clone());
        written.extend(write_plots(dir, &scene, &grids, &results, &inputs)?);
    }
    for path in &written {
        log(format!("wrote {}", path.display()));
    }

    if let Some(path) = &args.report {
        report_format(path)?;
    }
    let report = Report {
        file: &file_name,
        scene: &scene,
        triangles: occluder.triangle_count(),
        grids: &grids,
        results: &results,
        per_light: args.per_light,
        observers: &rated,
        areas: &areas,
    };
    if let Some(path) = &args.report {
        let mut inputs = assets.files_read();
        inputs.push(args.scene.clone());
        let files = write_project_report(path, &report, &assets, indirect.as_ref(), &inputs, log)?;
        for p in &files {
            log(format!("wrote {}", p.display()));
        }
        written.extend(files);
    }
    let text = if args.json {
        let mut s = serde_json::to_string_pretty(&report.json())
            .map_err(|e| Failure::Failed(format!("cannot write JSON: {e}")))?;
        s.push('\n');
        s
    } else {
        report.text(load_seconds, compute_seconds)
    };
    Ok(Outcome {
        text,
        all_pass,
        written,
    })
}

/// The format `--report`'s extension asks for: `true` for PDF, `false` for HTML.
fn report_format(path: &std::path::Path) -> Result<bool, Failure> {
    crate::options::by_extension(
        path,
        &[("html", false), ("htm", false), ("pdf", true)],
        "--report",
        ".html (one page, its picture beside it) or .pdf (A4 pages, the picture inside)",
    )
}

/// Writes the project report `path`: HTML with its picture beside it (`path` with `.png`), or
/// one PDF with the picture inside; never over an input.
fn write_project_report(
    path: &std::path::Path,
    report: &Report<'_>,
    assets: &FsAssets,
    indirect: Option<&gonio_radiosity::Indirect>,
    inputs: &[PathBuf],
    log: &mut dyn FnMut(String),
) -> Result<Vec<PathBuf>, Failure> {
    use crate::project_report::{Parts, page, pdf, picture, schedule};
    let is_pdf = report_format(path)?;
    let png_path = path.with_extension("png");
    crate::options::refuse_overwriting_inputs(path, inputs)?;
    if !is_pdf {
        crate::options::refuse_overwriting_inputs(&png_path, inputs)?;
    }
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| {
            Failure::Failed(format!("{}: cannot create the folder: {e}", dir.display()))
        })?;
    }
    let json = report.json();
    let marks = LightMark::of_scene(report.scene);
    let plots = report
        .grids
        .iter()
        .zip(report.results)
        .map(|(g, r)| plot(g, r, &marks, &PlotOptions::default()).map(|p| p.svg))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| Failure::Failed(e.to_string()))?;
    let read = |file: &str| {
        use gonio_render::AssetReader as _;
        assets
            .read(&gonio_render::normalise(std::path::Path::new(file)))
            .ok()
    };
    let rows = schedule(report.scene, &read);
    let mut written = Vec::new();
    let picture = match picture(report.scene, indirect) {
        Ok(png) => {
            if !is_pdf {
                gonio_files::write_atomic(&png_path, &png)
                    .map_err(|e| Failure::Failed(e.to_string()))?;
                written.push(png_path.clone());
            }
            let name = png_path
                .file_name()
                .map_or(String::new(), |n| n.to_string_lossy().into_owned());
            Ok((name, png))
        }
        Err(why) => {
            log(format!("warning: the report has no picture: {why}"));
            Err(why)
        }
    };
    let parts = Parts {
        title: report.file,
        json: &json,
        plots: &plots,
        schedule: &rows,
        picture,
    };
    let bytes = if is_pdf {
        pdf(&parts).map_err(|e| Failure::Failed(e.to_string()))?
    } else {
        page(&parts).into_bytes()
    };
    gonio_files::write_atomic(path, &bytes).map_err(|e| Failure::Failed(e.to_string()))?;
    written.push(path.to_path_buf());
    Ok(written)
}

/// Draws every grid and writes `STEM.png` and `STEM.svg` into `dir` (the CSVs' stems); checks
/// every path against `inputs` before anything is written, so no input is ever replaced.
fn write_plots(
    dir: &std::path::Path,
    scene: &Scene,
    grids: &[Grid],
    results: &[GridResult],
    inputs: &[PathBuf],
) -> Result<Vec<PathBuf>, Failure> {
    let marks = LightMark::of_scene(scene);
    let mut files: Vec<(PathBuf, Vec<u8>)> = Vec::new();
    for (stem, (g, r)) in file_stems(grids).iter().zip(grids.iter().zip(results)) {
        let p = plot(g, r, &marks, &PlotOptions::default())
            .map_err(|e| Failure::Failed(e.to_string()))?;
        files.push((dir.join(format!("{stem}.png")), p.png));
        files.push((dir.join(format!("{stem}.svg")), p.svg.into_bytes()));
    }
    for (path, _) in &files {
        crate::options::refuse_overwriting_inputs(path, inputs)?;
    }
    std::fs::create_dir_all(dir).map_err(|e| {
        Failure::Failed(format!("{}: cannot create the folder: {e}", dir.display()))
    })?;
    let mut written = Vec::new();
    for (path, bytes) in files {
        gonio_files::write_atomic(&path, &bytes).map_err(|e| Failure::Failed(e.to_string()))?;
        written.push(path);
    }
    Ok(written)
}

/// File stems for the grids' CSVs and plots: the name made safe for any file system, unique.
fn file_stems(grids: &[Grid]) -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for g in grids {
        let slug: String = g
            .name
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() {
                    c.to_ascii_lowercase()
                } else {
                    '-'
                }
            })
            .collect();
        let slug = slug.trim_matches('-').to_string();
        let slug = if slug.is_empty() {
            "grid".to_string()
        } else {
            slug
        };
        let mut name = slug.clone();
        let mut n = 2;
        while names.contains(&name) {
            name = format!("{slug}-{n}");
            n += 1;
        }
        names.push(name);
    }
    names
}

fn csv(g: &Grid, r: &GridResult) -> String {
    let mut s = format!(
        "# {}: maintained illuminance (MF = {}), lux, {}\ni,j,x,y,z,lux,direct_lux\n",
        g.name,
        g.maintenance_factor,
        r.method()
    );
    for (k, (p, (e, d))) in r
        .points
        .iter()
        .zip(r.lux.iter().zip(&r.direct_lux))
        .enumerate()
    {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{e:.3},{d:.3}",
            k % g.nx,
            k / g.nx,
            p[0],
            p[1],
            p[2]
        );
    }
    s
}

/// `s` with its first letter upper-case.
fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map_or(String::new(), |f| f.to_uppercase().chain(c).collect())
}

fn round(x: f64, digits: i32) -> f64 {
    let k = 10f64.powi(digits);
    (x * k).round() / k
}

fn per_light_json(scene: &Scene, r: &GridResult) -> Value {
    scene
        .lights
        .iter()
        .zip(&r.per_light_avg)
        .map(|(l, &e)| {
            json!({
                "name": l.name,
                "enabled": l.enabled,
                "e_avg": e,
                "share": (r.stats.e_avg > 0.0).then(|| e / r.stats.e_avg),
            })
        })
        .collect()
}

/// Every light after the arrays are expanded: its name, position and the `[[array]]` it is a
/// member of (`null` for a `[[light]]` table).
fn luminaires_json(scene: &Scene) -> Value {
    scene
        .lights
        .iter()
        .zip(&scene.desc.lights)
        .map(|(l, d)| {
            json!({
                "name": l.name,
                "position": l.position,
                "array": d.member.map(|m| scene.desc.arrays[m.array].name.as_str()),
            })
        })
        .collect()
}

/// Everything one report shows.
struct Report<'a> {
    file: &'a str,
    scene: &'a Scene,
    triangles: usize,
    grids: &'a [Grid],
    results: &'a [GridResult],
    per_light: bool,
    observers: &'a [gonio_calc::observers::Rated],
    areas: &'a [Option<gonio_calc::LuminousArea>],
}

impl Report<'_> {
    fn json(&self) -> Value {
        let (scene, results, per_light) = (self.scene, self.results, self.per_light);
        let grids: Vec<Value> = self
            .grids
            .iter()
            .zip(results)
            .map(|(g, r)| {
                let points: Vec<[f64; 4]> = r
                    .points
                    .iter()
                    .zip(&r.lux)
                    .map(|(p, &e)| [p[0], p[1], p[2], e])
                    .collect();
                let mut o = json!({
                    "name": g.name,
                    "origin": g.origin,
                    "u": g.u,
                    "v": g.v,
                    "normal": g.normal,
                    "spacing": g.spacing,
                    "border": g.border,
                    "nx": g.nx,
                    "ny": g.ny,
                    "maintenance_factor": g.maintenance_factor,
                    "required_lux": g.required_lux,
                    "required_u0": g.required_u0,
                    "e_avg": r.stats.e_avg,
                    "e_min": r.stats.e_min,
                    "e_max": r.stats.e_max,
                    "u0": r.stats.u0,
                    "ud": r.stats.ud,
                    "pass": r.pass,
                    "method": r.method(),
                    "e_avg_direct": r.e_avg_direct(),
                    "indirect_share": r.indirect_share(),
                    "points": points,
                    "direct_lux": r.direct_lux,
                });
                if per_light {
                    o["lights"] = per_light_json(scene, r);
                }
                o
            })
            .collect();
        let any = results.iter().any(|r| r.pass.is_some())
            || self.observers.iter().any(|o| o.pass().is_some());
        json!({
            "scene": self.file,
            "method": match results.first().and_then(|r| r.indirect) {
                None => "direct illuminance point by point, exact ray-cast occlusion; no interreflections; values maintained (MF × E)".to_string(),
                Some(i) => format!(
                    "direct illuminance point by point, exact ray-cast occlusion, plus interreflections (radiosity: {} patches of at most {} m, {} bounces; final gather of {} rays per point); values maintained (MF × E)",
                    i.patches, i.patch_size, i.bounces, i.gather_rays
                ),
            },
            "lights": scene.lights.len(),
            "lights_on": scene.lights.iter().filter(|l| l.enabled).count(),
            "luminaires": luminaires_json(scene),
            "triangles": self.triangles,
            "pass": any.then(|| {
                results.iter().all(|r| r.pass != Some(false))
                    && self.observers.iter().all(|o| o.pass() != Some(false))
            }),
            "grids": grids,
            "observers_method": gonio_calc::observers::METHOD,
            "observers": crate::observers::json(scene, self.observers, self.areas),
        })
    }

    fn text(&self, load_seconds: f64, compute_seconds: f64) -> String {
        let (scene, grids, results, per_light) =
            (self.scene, self.grids, self.results, self.per_light);
        let on = scene.lights.iter().filter(|l| l.enabled).count();
        let mut s = format!(
            "{}: {} grid{}, {} light{} ({on} on), {} triangles; loaded in {load_seconds:.2} s, \
         computed in {:.1} ms\n\
         {}; values maintained (MF × E).\n",
            self.file,
            grids.len(),
            if grids.len() == 1 { "" } else { "s" },
            scene.lights.len(),
            if scene.lights.len() == 1 { "" } else { "s" },
            self.triangles,
            1e3 * compute_seconds,
            capitalised(
                &results
                    .first()
                    .map_or("direct light only".into(), |r| r.method())
            )
            .replace(
                "direct light only",
                "direct light only (no interreflections)"
            )
            .replace(
                "Direct light only",
                "Direct light only (no interreflections)"
            ),
        );
        for (g, r) in grids.iter().zip(results) {
            let st = &r.stats;
            let ratio =
                |u: Option<f64>| u.map_or("-".to_string(), |u| format!("{:.2}", round(u, 2)));
            let _ = writeln!(
                s,
                "\n{}: {} × {} = {} points, spacing {:.3} m, border {} m, MF {}",
                g.name,
                g.nx,
                g.ny,
                g.nx * g.ny,
                g.spacing,
                g.border,
                g.maintenance_factor
            );
            let req_lux = g
                .required_lux
                .map_or(String::new(), |x| format!("   required ≥ {x} lx"));
            let req_u0 = g
                .required_u0
                .map_or(String::new(), |x| format!("   required ≥ {x}"));
            // `+ 0.0`: a sum over no lights is −0.0, which would print as "-0.0 lx".
            let _ = writeln!(s, "  Ē     {:>9.1} lx{req_lux}", st.e_avg + 0.0);
            if r.indirect.is_some() {
                let _ = writeln!(
                    s,
                    "  Ē direct {:>6.1} lx   interreflected {:.0} %",
                    r.e_avg_direct() + 0.0,
                    100.0 * r.indirect_share()
                );
            }
            let _ = writeln!(s, "  Emin  {:>9.1} lx", st.e_min + 0.0);
            let _ = writeln!(s, "  Emax  {:>9.1} lx", st.e_max + 0.0);
            let _ = writeln!(s, "  U0    {:>9}{req_u0}", ratio(st.u0));
            let _ = writeln!(s, "  Ud    {:>9}", ratio(st.ud));
            if per_light {
                for (l, &e) in scene.lights.iter().zip(&r.per_light_avg) {
                    let share = if st.e_avg > 0.0 {
                        format!("{:5.1} %", 100.0 * e / st.e_avg)
                    } else {
                        "    - ".to_string()
                    };
                    let off = if l.enabled { "" } else { "  (off)" };
                    let _ = writeln!(s, "    {:<20} {:>9.1} lx  {share}{off}", l.name, e);
                }
            }
            let verdict = match r.pass {
                None => "no requirements",
                Some(true) => "PASS",
                Some(false) => "FAIL",
            };
            let _ = writeln!(s, "  {verdict}");
        }
        if !self.observers.is_empty() {
            let _ = writeln!(
                s,
                "\nGlare ({} observer{}): {}.",
                self.observers.len(),
                if self.observers.len() == 1 { "" } else { "s" },
                gonio_calc::observers::METHOD
            );
            crate::observers::text(scene, self.observers, self.areas, &mut s);
        }
        s
    }
}
