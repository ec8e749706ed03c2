//! `gonio calc SCENE --report FILE.html|FILE.pdf`: the project report a designer hands to a
//! client.
//!
//! One HTML page, or the same as an A4 PDF (gonio-datasheet's PDF writer over the same blocks,
//! the picture embedded): the scene's name and picture, the luminaire schedule (each photometric file:
//! manufacturer, product, flux, watts, how many, its polar diagram), the lighting power density
//! per grid, per grid its plot and numbers against its requirements, per observer its UGR, and
//! how every number was computed. Every number on the page is taken from the object
//! `gonio calc --json` prints for the same run, so the two always agree (a test reads both);
//! the plots are the SVGs `--plot` writes and the polar diagrams the data sheet's.

use std::collections::BTreeMap;

use gonio_datasheet::doc::{Block, Cell, Figure, Table};
use gonio_render::{LightSource, Scene};
use serde_json::Value;

/// One photometric file of the scene, as the schedule lists it.
#[derive(Debug, Clone)]
pub struct ScheduleRow {
    /// The file as the scene names it.
    pub file: String,
    /// Manufacturer, product and catalogue number as the file states them.
    pub manufacturer: Option<String>,
    /// The luminaire's name.
    pub product: Option<String>,
    /// Its catalogue number.
    pub catalogue: Option<String>,
    /// The luminaire's flux, lumens, as the file gives it.
    pub lumens: Option<f64>,
    /// Input watts, as the file gives them.
    pub watts: Option<f64>,
    /// Lights of the scene with this file; of them switched on.
    pub count: usize,
    /// Of them switched on.
    pub on: usize,
    /// Lights whose `candela` or `lumens` key scales the file.
    pub rescaled: usize,
    /// The polar diagram (SVG), when the file is IES or EULUMDAT.
    pub polar_svg: Option<String>,
    /// Why the row has no photometric figures (a painted LDT, a file that does not read).
    pub note: Option<String>,
}

/// The schedule of `scene`: one row per distinct photometric file, in the order first used;
/// `read` gives a file's bytes.
pub fn schedule(scene: &Scene, read: &dyn Fn(&str) -> Option<Vec<u8>>) -> Vec<ScheduleRow> {
    let mut rows: Vec<ScheduleRow> = Vec::new();
    let mut index: BTreeMap<String, usize> = BTreeMap::new();
    for (d, l) in scene.desc.lights.iter().zip(&scene.lights) {
        let path = d.source.path().to_string();
        let k = *index.entry(path.clone()).or_insert_with(|| {
            rows.push(row_of(&path, &d.source, read));
            rows.len() - 1
        });
        let r = &mut rows[k];
        r.count += 1;
        r.on += usize::from(l.enabled);
        r.rescaled += usize::from(d.candela.is_some() || d.lumens.is_some());
    }
    rows
}

/// The schedule row of one file, its counts 0.
fn row_of(path: &str, source: &LightSource, read: &dyn Fn(&str) -> Option<Vec<u8>>) -> ScheduleRow {
    let mut row = ScheduleRow {
        file: path.to_string(),
        manufacturer: None,
        product: None,
        catalogue: None,
        lumens: None,
        watts: None,
        count: 0,
        on: 0,
        rescaled: 0,
        polar_svg: None,
        note: None,
    };
    if matches!(source, LightSource::Ldt(_)) {
        row.note =
            Some("a Light Distribution Texture (painted or baked): no photometric file".into());
        return row;
    }
    let Some(bytes) = read(path) else {
        row.note = Some("the file could not be read again".into());
        return row;
    };
    match gonio_datasheet::Datasheet::new(&bytes, path, 0) {
        Ok(sheet) => {
            let h = &sheet.header;
            row.manufacturer = h.manufacturer.clone();
            row.product = h.luminaire.clone();
            row.catalogue = h.catalogue_number.clone();
            row.lumens = Some(h.luminaire_lumens);
            row.watts = h.input_watts;
            row.polar_svg = Some(sheet.figures.polar_svg);
        }
        Err(e) => row.note = Some(format!("no data sheet: {e}")),
    }
    row
}

/// Installed watts of the lights that are on (the files' input watts; a dimmer or a rescaled
/// flux does not change them), and whether every one of them states its watts.
pub fn installed_watts(rows: &[ScheduleRow]) -> (f64, bool) {
    let mut all = true;
    let mut sum = 0.0;
    for r in rows.iter().filter(|r| r.on > 0) {
        match r.watts {
            Some(w) => sum += w * r.on as f64,
            None => all = false,
        }
    }
    (sum, all)
}

/// A grid's area as the scene file draws it, m², from its JSON: its evaluated rectangle (u, v)
/// with the border that calculation leaves out around it added back.
fn area(g: &Value) -> Option<f64> {
    let length = |k: &str| -> Option<f64> {
        let a = g[k].as_array()?;
        let v: Vec<f64> = a.iter().filter_map(Value::as_f64).collect();
        Some(v.iter().map(|x| x * x).sum::<f64>().sqrt())
    };
    let border = g["border"].as_f64().unwrap_or(0.0);
    Some((length("u")? + 2.0 * border) * (length("v")? + 2.0 * border))
}

/// A number of the JSON with `digits` decimals, "–" when absent.
fn num(v: &Value, digits: usize) -> String {
    v.as_f64()
        .map_or("–".to_string(), |x| format!("{x:.digits$}"))
}

/// What the report holds beyond the JSON.
pub struct Parts<'a> {
    /// The title: the scene's file name.
    pub title: &'a str,
    /// `gonio calc --json`'s object for this run.
    pub json: &'a Value,
    /// Per grid (in the JSON's order), its plot as SVG.
    pub plots: &'a [String],
    /// The luminaire schedule.
    pub schedule: &'a [ScheduleRow],
    /// The picture: its file name beside the HTML page and its PNG bytes, or why there is none.
    pub picture: Result<(String, Vec<u8>), String>,
}

const CSS: &str = "body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}\
table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #bbb;\
padding:3px 8px;text-align:left}td.n{text-align:right}.pass{color:#060;\
font-weight:bold}.fail{color:#b00;font-weight:bold}figure{margin:0}\
svg{max-width:100%;height:auto}";

/// The page as HTML.
pub fn page(p: &Parts<'_>) -> String {
    gonio_datasheet::doc::html(&format!("{} — lighting report", p.title), CSS, &blocks(p))
}

/// The report as a PDF (the same blocks as the HTML page, the picture embedded).
pub fn pdf(p: &Parts<'_>) -> Result<Vec<u8>, gonio_datasheet::Error> {
    gonio_datasheet::pdf::render(&format!("{} — lighting report", p.title), &blocks(p))
}

fn para(text: String) -> Block {
    Block::Para { class: None, text }
}

/// The report's blocks, in reading order.
fn blocks(p: &Parts<'_>) -> Vec<Block> {
    let j = p.json;
    let mut s = vec![
        Block::Title(p.title.to_string()),
        para(format!(
            "Lighting report by gonio calc: {} lights ({} on), {} triangles.",
            j["lights"], j["lights_on"], j["triangles"]
        )),
    ];
    match &p.picture {
        Ok((file, png)) => s.push(Block::Image {
            src: file.clone(),
            png: png.clone(),
            alt: "the scene from its camera".into(),
            caption: "The scene from its own camera (gonio render).".into(),
        }),
        Err(why) => s.push(para(format!("No picture: {why}."))),
    }
    schedule_section(&mut s, p.schedule);
    let (watts, all_stated) = installed_watts(p.schedule);
    grids_section(&mut s, j, p.plots, watts, all_stated);
    observers_section(&mut s, j);
    s.push(Block::Heading("How these numbers were computed".into()));
    s.push(para(format!(
        "Grids: {}.",
        j["method"].as_str().unwrap_or("")
    )));
    s.push(para(format!(
        "Glare: {}.",
        j["observers_method"].as_str().unwrap_or("")
    )));
    s.push(para(
        "Every value is maintained illuminance (MF × E, the grid's maintenance factor) in lux \
         unless marked; U0 = Emin / Ē, Ud = Emin / Emax. The lighting power density is the \
         installed watts of the lights that are on (their files' input watts) over the grid's \
         area as the scene draws it (its border included)."
            .into(),
    ));
    s
}

fn table(header_rows: usize, rows: Vec<Vec<Cell>>) -> Block {
    Block::Table(Table {
        header_rows,
        rows,
        ..Table::default()
    })
}

/// A table's heading row.
fn head(names: &[&str]) -> Vec<Cell> {
    names.iter().map(|n| Cell::th(*n)).collect()
}

fn schedule_section(s: &mut Vec<Block>, rows: &[ScheduleRow]) {
    s.push(Block::Heading("Luminaire schedule".into()));
    let mut t = vec![head(&[
        "file",
        "manufacturer",
        "product",
        "catalogue no.",
        "flux (lm)",
        "watts",
        "count",
        "on",
    ])];
    let opt = |o: &Option<String>| Cell::td(o.as_deref().unwrap_or("–"));
    for r in rows {
        t.push(vec![
            Cell::td(r.file.clone()),
            opt(&r.manufacturer),
            opt(&r.product),
            opt(&r.catalogue),
            Cell::n(r.lumens.map_or("–".into(), |x| format!("{x:.0}"))),
            Cell::n(r.watts.map_or("–".into(), |x| format!("{x:.1}"))),
            Cell::n(r.count.to_string()),
            Cell::n(r.on.to_string()),
        ]);
    }
    s.push(table(1, t));
    for r in rows {
        if r.rescaled > 0 {
            s.push(para(format!(
                "{} of the lights with {} scale it in the scene (candela or lumens): their \
                 flux differs from the file's.",
                r.rescaled, r.file
            )));
        }
        if let Some(n) = &r.note {
            s.push(para(format!("{}: {n}.", r.file)));
        }
        if let Some(svg) = &r.polar_svg {
            s.push(Block::Figures {
                class: None,
                figures: vec![Figure {
                    svg: svg.clone(),
                    caption: Some(format!("{}: polar diagram (candela)", r.file)),
                    max_width_px: Some(420),
                }],
            });
        }
    }
}

/// The verdict cell: PASS or FAIL in colour, or `none` in plain text.
fn verdict(pass: Option<bool>, none: &str) -> Cell {
    match pass {
        Some(true) => Cell::td("PASS").in_span("pass"),
        Some(false) => Cell::td("FAIL").in_span("fail"),
        None => Cell::td(none),
    }
}

fn grids_section(s: &mut Vec<Block>, j: &Value, plots: &[String], watts: f64, all_stated: bool) {
    let empty = Vec::new();
    let grids = j["grids"].as_array().unwrap_or(&empty);
    if grids.is_empty() {
        return;
    }
    s.push(Block::Heading("Calculation grids".into()));
    for (k, g) in grids.iter().enumerate() {
        s.push(Block::Subheading(g["name"].as_str().unwrap_or("").into()));
        let required = |key: &str, digits| {
            g[key]
                .as_f64()
                .map_or(String::new(), |x| format!(" (required ≥ {x:.digits$})"))
        };
        let lpd = match (area(g), all_stated) {
            (Some(a), true) if a > 0.0 => format!("{:.2} W/m²", watts / a),
            (Some(_), false) => "– (a file states no watts)".to_string(),
            _ => "–".to_string(),
        };
        let rows = [
            ("points", format!("{} × {}", g["nx"], g["ny"])),
            ("maintenance factor", num(&g["maintenance_factor"], 2)),
            (
                "Ē",
                format!("{} lx{}", num(&g["e_avg"], 1), required("required_lux", 0)),
            ),
            ("Ē direct", format!("{} lx", num(&g["e_avg_direct"], 1))),
            ("Emin", format!("{} lx", num(&g["e_min"], 1))),
            ("Emax", format!("{} lx", num(&g["e_max"], 1))),
            (
                "U0",
                format!("{}{}", num(&g["u0"], 2), required("required_u0", 2)),
            ),
            ("Ud", num(&g["ud"], 2)),
            ("lighting power density", lpd),
        ];
        let mut t: Vec<Vec<Cell>> = rows
            .into_iter()
            .map(|(k, v)| vec![Cell::td(k), Cell::n(v)])
            .collect();
        t.push(vec![
            Cell::td("verdict"),
            verdict(g["pass"].as_bool(), "no requirements"),
        ]);
        s.push(table(0, t));
        s.push(para(format!(
            "Computed: {}.",
            g["method"].as_str().unwrap_or("")
        )));
        if let Some(svg) = plots.get(k) {
            s.push(Block::Figures {
                class: None,
                figures: vec![Figure {
                    svg: svg.clone(),
                    caption: None,
                    max_width_px: None,
                }],
            });
        }
    }
}

fn observers_section(s: &mut Vec<Block>, j: &Value) {
    let empty = Vec::new();
    let observers = j["observers"].as_array().unwrap_or(&empty);
    if observers.is_empty() {
        return;
    }
    s.push(Block::Heading("Glare at the observers (UGR)".into()));
    let mut t = vec![head(&[
        "observer",
        "UGR",
        "limit",
        "background (cd/m²)",
        "luminaires counted",
        "verdict",
    ])];
    for o in observers {
        t.push(vec![
            Cell::td(o["name"].as_str().unwrap_or("")),
            Cell::n(o["ugr_text"].as_str().unwrap_or("")),
            Cell::n(num(&o["max_ugr"], 1)),
            Cell::n(num(&o["background_cd_m2"], 2)),
            Cell::n(o["sources"].as_array().map_or(0, Vec::len).to_string()),
            verdict(o["pass"].as_bool(), "–"),
        ]);
    }
    s.push(table(1, t));
}

/// The scene from its own camera as `gonio render` draws it by default (interreflections when
/// `indirect` holds them), at most 960 pixels wide, as PNG bytes; or why not.
pub fn picture(
    scene: &Scene,
    indirect: Option<&gonio_radiosity::Indirect>,
) -> Result<Vec<u8>, String> {
    use gonio_render::{FrameSettings, GpuOptions, OutputSettings, Renderer};
    let width = scene.desc.render.width.min(960);
    let (width, height) = scene
        .desc
        .render
        .size_for(Some(width), None)
        .map_err(|e| e.to_string())?;
    let mut scene = scene.clone();
    if let Some(ind) = indirect {
        scene.mesh = ind.mesh().clone();
    }
    let renderer = Renderer::new(&GpuOptions::default()).map_err(|e| e.to_string())?;
    let mut gpu = renderer
        .upload(&scene, scene.desc.render.ldt_size)
        .map_err(|e| e.to_string())?;
    if let Some(ind) = indirect {
        gpu.set_indirect_map(&renderer, &ind.map())
            .map_err(|e| e.to_string())?;
        gpu.set_indirect(&renderer, &ind.vertex_irradiance(&scene.lights))
            .map_err(|e| e.to_string())?;
    }
    let frame = FrameSettings::from_desc(&scene.desc);
    let mut output = OutputSettings::from_render(&scene.desc.render);
    output.width = width;
    output.height = height;
    let image = renderer
        .render_image(&gpu, &frame, &output)
        .map_err(|e| e.to_string())?;
    gonio_render::encode_png(width, height, &image.rgba8).map_err(|e| e.to_string())
}
