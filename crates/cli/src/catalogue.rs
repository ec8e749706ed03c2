//! `gonio catalogue`: index folders of luminaires into an SQLite catalogue, and find the ones
//! closest to a distribution (a painted LDT image, an IES or EULUMDAT file).
//!
//! The library (`gonio-catalogue`) computes entries from bytes and reads and writes the database;
//! this module walks folders, reads files (in parallel, with a progress bar on a terminal),
//! writes the index atomically (a temporary file beside it, renamed into place), prints and
//! draws the contact sheet.

use std::collections::HashMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::{Args as ClapArgs, Subcommand};
use gonio_canvas::{Canvas, Format as CanvasFormat, Rect, TextStyle, fit_middle};
use gonio_catalogue::{
    Catalogue, Entry, Error as CatalogueError, Filters, Hit, IndexWriter, Range, SearchOptions,
    content_hash, describe, query_shape, read_source,
};
use gonio_ldt::{BakeOptions, Ldt, luminance};
use rayon::prelude::*;
use serde_json::json;

use crate::Failure;

/// `gonio catalogue …`.
#[derive(ClapArgs, Debug)]
pub struct Args {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The two verbs.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Index folders of IES, EULUMDAT and LDT files into an SQLite catalogue (re-indexing an
    /// existing one reads only new or changed files)
    Index(IndexArgs),
    /// Find the catalogue luminaires closest to a distribution (LDT image, IES or EULUMDAT)
    Search(SearchArgs),
}

/// `gonio catalogue index DIR... -o lights.sqlite`.
#[derive(ClapArgs, Debug)]
pub struct IndexArgs {
    /// Folders (searched recursively) or files to index; every file is told apart by content.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// The catalogue to write (an existing one is updated: unchanged files are not read again).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Print a JSON summary instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `gonio catalogue search lights.sqlite --like FILE`.
#[derive(ClapArgs, Debug)]
pub struct SearchArgs {
    /// The catalogue made by `gonio catalogue index`.
    pub index: PathBuf,
    /// The distribution to match: an LDT image (.hdr, .exr, .png), an IES or an EULUMDAT file.
    #[arg(long)]
    pub like: PathBuf,
    /// How many hits.
    #[arg(short = 'n', default_value_t = 10)]
    pub n: usize,
    /// Only luminaires of these total lumens (e.g. 800..1500, ..2000, 500..).
    #[arg(long)]
    pub lumens: Option<String>,
    /// Only luminaires whose beam angle (both planes) lies in this range, degrees (e.g. ..40).
    #[arg(long)]
    pub beam: Option<String>,
    /// Only luminaires stating input watts in this range (e.g. ..20).
    #[arg(long)]
    pub watts: Option<String>,
    /// Only luminaires stating a colour temperature in this range, kelvin (e.g. 2700..3500).
    #[arg(long)]
    pub cct: Option<String>,
    /// Also match mirrored hits (φ → −φ), for asymmetric luminaires painted the other way round.
    #[arg(long)]
    pub mirror: bool,
    /// Print JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Draw a contact sheet PNG: the query's LDT and polar diagram beside each hit's.
    #[arg(long)]
    pub sheet: Option<PathBuf>,
}

/// Runs `gonio catalogue`; returns what goes to stdout. `say` takes the lines for stderr.
pub fn run(args: &Args, say: &mut dyn FnMut(String)) -> Result<String, Failure> {
    match &args.command {
        Command::Index(a) => index(a, say),
        Command::Search(a) => search(a, say),
    }
}

fn bad(e: &CatalogueError) -> Failure {
    Failure::of(e.is_bad_input(), e)
}

/// What became of one file.
enum Outcome {
    /// Read now.
    New(Vec<Entry>),
    /// A photometric or LDT file that does not read.
    Bad(String),
    /// Not a light distribution at all (a README, a PDF).
    Ignored(String),
}

/// Every file under `roots` (recursively, sorted, names starting with `.` skipped, symbolic
/// links to folders not followed), as absolute paths.
fn walk(roots: &[PathBuf], output: &Path) -> Result<Vec<PathBuf>, Failure> {
    let mut out = Vec::new();
    for root in roots {
        let meta = std::fs::metadata(root)
            .map_err(|e| Failure::BadInput(format!("{}: cannot read: {e}", root.display())))?;
        let root = std::fs::canonicalize(root)
            .map_err(|e| Failure::BadInput(format!("{}: cannot read: {e}", root.display())))?;
        if meta.is_file() {
            out.push(root);
            continue;
        }
        let mut stack = vec![root];
        while let Some(dir) = stack.pop() {
            let entries = std::fs::read_dir(&dir).map_err(|e| {
                Failure::BadInput(format!("{}: cannot read the folder: {e}", dir.display()))
            })?;
            for entry in entries.flatten() {
                let path = entry.path();
                if entry.file_name().to_string_lossy().starts_with('.') {
                    continue;
                }
                match entry.file_type() {
                    Ok(t) if t.is_dir() => stack.push(path),
                    Ok(t) if t.is_file() || t.is_symlink() && path.is_file() => out.push(path),
                    _ => {}
                }
            }
        }
    }
    out.retain(|p| !gonio_files::same_file(p, output));
    out.sort();
    out.dedup();
    Ok(out)
}

fn index(args: &IndexArgs, say: &mut dyn FnMut(String)) -> Result<String, Failure> {
    let start = Instant::now();
    // An existing output must be a catalogue: it is read for re-indexing and then replaced,
    // and anything else there is somebody's file, not ours to replace.
    let old: HashMap<String, (String, Option<String>)> = if args.output.exists() {
        match Catalogue::open(&args.output) {
            Ok(cat) => cat
                .files()
                .map_err(|e| bad(&e))?
                .into_iter()
                .map(|f| (f.path, (f.hash, f.error)))
                .collect(),
            // Made by another descriptor: everything is read again.
            Err(CatalogueError::Version { .. }) => HashMap::new(),
            Err(e) => {
                return Err(Failure::BadInput(format!(
                    "{e}; refusing to replace it with a catalogue"
                )));
            }
        }
    } else {
        HashMap::new()
    };
    let reusable = args.output.exists() && !old.is_empty();
    let files = walk(&args.dirs, &args.output)?;
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(files.len() as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} {per_sec} {wide_msg}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    });
    // Pass 1: hash every file, so unchanged ones are known before anything is written.
    let hashed: Vec<(String, Option<String>)> = files
        .par_iter()
        .map(|p| {
            let name = p.to_string_lossy().into_owned();
            let hash = std::fs::read(p).ok().map(|b| content_hash(&b));
            (name, hash)
        })
        .collect();
    let (mut kept, mut changed) = (Vec::new(), Vec::new());
    for (k, (name, hash)) in hashed.iter().enumerate() {
        match (old.get(name), hash) {
            (Some((h, _)), Some(hash)) if h == hash && reusable => kept.push(name.clone()),
            _ => changed.push(&files[k]),
        }
    }
    if let Some(bar) = &bar {
        bar.inc(kept.len() as u64);
    }
    let read_one = |path: &&PathBuf| -> (String, String, Outcome) {
        let name = path.to_string_lossy().into_owned();
        let outcome = match std::fs::read(path) {
            Ok(bytes) => {
                let hash = content_hash(&bytes);
                let outcome = match describe(&bytes) {
                    Ok(entries) => Outcome::New(entries),
                    Err(e @ CatalogueError::NotADistribution { .. }) => {
                        Outcome::Ignored(e.to_string())
                    }
                    Err(e) => Outcome::Bad(e.to_string()),
                };
                (name, hash, outcome)
            }
            Err(e) => (
                name,
                String::new(),
                Outcome::Bad(format!("cannot read: {e}")),
            ),
        };
        if let Some(bar) = &bar {
            bar.inc(1);
        }
        outcome
    };
    let mut bad_files: Vec<(String, String)> = kept
        .iter()
        .filter_map(|p| match old.get(p) {
            Some((_, Some(e))) => Some((p.clone(), e.clone())),
            _ => None,
        })
        .collect();
    let mut ignored: Vec<(String, String)> = Vec::new();
    let (mut new_files, mut luminaires) = (0usize, 0usize);
    let mut kept_rows = 0usize;
    let mut failure: Option<Failure> = None;
    let written = gonio_files::write_via_path(&args.output, |tmp| {
        let io = |e: CatalogueError| std::io::Error::other(e);
        let mut w = IndexWriter::create(tmp).map_err(io)?;
        // Copied rows keep their ids, so they go in before any new row takes one.
        // The old index's rows are its input: a damaged or crafted one is bad input (exit 2),
        // and it stays as it was.
        kept_rows = match w.keep_from(&args.output, &kept) {
            Ok(n) => n,
            Err(e) => {
                if e.is_bad_input() {
                    failure = Some(Failure::BadInput(format!(
                        "{e}; refusing to replace it with a catalogue"
                    )));
                }
                return Err(io(e));
            }
        };
        // Pass 2: the changed files in parallel chunks, each written before the next is read,
        // so the entries waiting to be written stay few whatever the catalogue's size.
        for chunk in changed.chunks(256) {
            let results: Vec<(String, String, Outcome)> = chunk.par_iter().map(read_one).collect();
            for (name, hash, outcome) in results {
                match outcome {
                    Outcome::New(entries) => {
                        new_files += 1;
                        // A copy of a file already indexed adds its path, no rows.
                        luminaires += w.add(&name, &hash, &entries).map_err(io)?;
                    }
                    Outcome::Bad(e) => {
                        if !hash.is_empty() {
                            w.add_bad(&name, &hash, &e).map_err(io)?;
                        }
                        bad_files.push((name, e));
                    }
                    Outcome::Ignored(e) => ignored.push((name, e)),
                }
            }
        }
        if kept_rows + luminaires == 0 {
            failure = Some(Failure::BadInput(no_distribution(
                &args.dirs, &bad_files, &ignored,
            )));
            return Err(std::io::Error::other("no light distribution"));
        }
        w.finish().map_err(io)
    });
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    if let Some(f) = failure {
        return Err(f);
    }
    written.map_err(|e| Failure::Failed(e.to_string()))?;
    bad_files.sort();
    for (path, e) in &bad_files {
        say(format!("skipped {path}: {e}"));
    }
    let seen: std::collections::HashSet<&str> = files.iter().filter_map(|p| p.to_str()).collect();
    let dropped = old.keys().filter(|p| !seen.contains(p.as_str())).count();
    let seconds = start.elapsed().as_secs_f64();
    let unchanged = kept.len();
    if args.json {
        let list = |v: &[(String, String)]| {
            v.iter()
                .map(|(p, e)| json!({"path": p, "error": e}))
                .collect::<Vec<_>>()
        };
        let out = json!({
            "output": args.output.display().to_string(),
            "files": files.len(),
            "luminaires": kept_rows + luminaires,
            "new_files": new_files,
            "unchanged_files": unchanged,
            "dropped_files": dropped,
            "bad": list(&bad_files),
            "ignored": list(&ignored),
            "seconds": seconds,
            "files_per_second": files.len() as f64 / seconds.max(1e-9),
        });
        return Ok(format!("{out:#}\n"));
    }
    Ok(format!(
        "{}: {} luminaires from {} files ({new_files} read, {unchanged} unchanged, {dropped} \
         dropped, {} bad, {} not light distributions) in {seconds:.1} s\n",
        args.output.display(),
        kept_rows + luminaires,
        files.len(),
        bad_files.len(),
        ignored.len()
    ))
}

fn no_distribution(
    dirs: &[PathBuf],
    bad: &[(String, String)],
    ignored: &[(String, String)],
) -> String {
    let names: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
    let mut text = format!(
        "no light distribution in {} ({} bad files, {} others); nothing written",
        names.join(", "),
        bad.len(),
        ignored.len()
    );
    for (p, e) in bad.iter().take(20) {
        text.push_str(&format!("\n  {p}: {e}"));
    }
    text
}

fn range(text: &Option<String>, flag: &str) -> Result<Option<Range>, Failure> {
    text.as_deref()
        .map(|t| {
            t.parse::<Range>()
                .map_err(|e| Failure::BadInput(format!("--{flag}: {e}")))
        })
        .transpose()
}

fn search(args: &SearchArgs, say: &mut dyn FnMut(String)) -> Result<String, Failure> {
    let filters = Filters {
        lumens: range(&args.lumens, "lumens")?,
        beam: range(&args.beam, "beam")?,
        watts: range(&args.watts, "watts")?,
        cct: range(&args.cct, "cct")?,
    };
    if let Some(sheet) = &args.sheet {
        if gonio_files::extension(sheet).as_deref() != Some("png") {
            return Err(Failure::BadInput(format!(
                "{}: the contact sheet is a PNG: its name must end in .png",
                sheet.display()
            )));
        }
        for input in [&args.index, &args.like] {
            if gonio_files::same_file(sheet, input) {
                return Err(Failure::BadInput(format!(
                    "{}: is an input; refusing to write the sheet over it",
                    sheet.display()
                )));
            }
        }
    }
    let cat = Catalogue::open(&args.index).map_err(|e| bad(&e))?;
    let bytes = std::fs::read(&args.like)
        .map_err(|e| Failure::BadInput(format!("{}: cannot read: {e}", args.like.display())))?;
    let query = query_shape(&bytes)
        .map_err(|e| Failure::BadInput(format!("{}: {e}", args.like.display())))?;
    let opts = SearchOptions {
        n: args.n.max(1),
        mirror: args.mirror,
        filters,
    };
    let t0 = Instant::now();
    let (hits, stats) = cat.search(&query, &opts).map_err(|e| bad(&e))?;
    let ms = t0.elapsed().as_secs_f64() * 1e3;
    if let Some(sheet) = &args.sheet {
        let (png, _) = contact_sheet(&bytes, &args.like, &hits);
        gonio_files::write_atomic(sheet, &png).map_err(|e| Failure::Failed(e.to_string()))?;
        say(format!("wrote {}", sheet.display()));
    }
    if args.json {
        let out = json!({
            "index": args.index.display().to_string(),
            "query": args.like.display().to_string(),
            "rows": stats.rows,
            "compared": stats.compared,
            "milliseconds": ms,
            "hits": hits,
        });
        return Ok(format!("{out:#}\n"));
    }
    Ok(table(&hits, stats.rows))
}

fn table(hits: &[Hit], rows: usize) -> String {
    let mut out = format!(
        "{:>2}  {:>8}  {:>6}  {:>7}  {:>7}  {:>13}  {:>11}  file\n",
        "#", "distance", "simil.", "rotate", "scale", "lm (scaled)", "beam°"
    );
    for (k, h) in hits.iter().enumerate() {
        let rotation = match (h.rotation_deg, h.mirrored) {
            (Some(r), false) => format!("{r:.1}°"),
            (Some(r), true) => format!("m {r:.1}°"),
            (None, _) => "—".to_owned(),
        };
        let mut file = match h.lamp_set {
            Some(s) => format!("{} (lamp set {s})", h.path),
            None => h.path.clone(),
        };
        file.push_str(&copies(h));
        out.push_str(&format!(
            "{:>2}  {:>8.4}  {:>5.1}%  {:>7}  {:>7.3}  {:>13}  {:>11}  {file}\n",
            k + 1,
            h.distance,
            h.similarity_percent,
            rotation,
            h.scale,
            format!("{:.0} ({:.0})", h.lumens, h.scaled_lumens),
            format!("{:.0}×{:.0}", h.beam_deg[0], h.beam_deg[1]),
        ));
    }
    if hits.is_empty() {
        out.push_str(&format!("no luminaire among {rows} passes the filters\n"));
    }
    out
}

/// " (+N copies)" for a hit found in several files of identical content, else nothing.
fn copies(h: &Hit) -> String {
    match h.paths.len() {
        0 | 1 => String::new(),
        2 => " (+1 copy)".to_owned(),
        n => format!(" (+{} copies)", n - 1),
    }
}

/// Side of each picture on the contact sheet.
const CELL: u32 = 240;

/// The intensity of a distribution read from bytes, for drawing; `None` when it does not read.
fn drawable(bytes: &[u8]) -> Option<Box<dyn Fn(f64, f64) -> f64 + Sync>> {
    let f: Box<dyn Fn(f64, f64) -> f64 + Sync> = read_source(bytes).ok()?.into_intensity();
    Some(f)
}

/// The LDT of `f` as grey pixels (γ 2.2 of the intensity over its peak), CELL² RGB.
fn ldt_pixels(f: &(dyn Fn(f64, f64) -> f64 + Sync)) -> Vec<u8> {
    let opts = BakeOptions {
        size: CELL,
        samples: 1,
        source: None,
    };
    let ldt = Ldt::bake_fn(f, &opts);
    ldt.texels()
        .iter()
        .flat_map(|&t| {
            let v = (luminance(t).clamp(0.0, 1.0).powf(1.0 / 2.2) * 255.0).round() as u8;
            [v, v, v]
        })
        .collect()
}

/// The line box and text of every label of a contact sheet (the hits' lines and each diagram's
/// labels, in sheet pixels), the boxes it was drawn with.
type Labels = Vec<(Rect, String)>;

/// Space between the diagrams and the text, and the text and the sheet's right edge, pixels.
const TEXT_MARGIN: u32 = 12;

/// Query and hits, a row each: LDT, polar diagram, figures. Lines too long for the text column
/// (a long path) are shortened in the middle with an ellipsis. Returns the PNG and its labels.
fn contact_sheet(query: &[u8], query_path: &Path, hits: &[Hit]) -> (Vec<u8>, Labels) {
    let width = 2 * CELL + 520;
    let rows = hits.len() as u32 + 1;
    let mut sheet = Canvas::new(width, rows * (CELL + 10), CanvasFormat::Rgb8, [255; 3]);
    let mut labels: Labels = Vec::new();
    let text_x = 2 * CELL + TEXT_MARGIN;
    let text_width = (width - text_x - TEXT_MARGIN) as f32;
    let mut row = |sheet: &mut Canvas<Vec<u8>>,
                   k: u32,
                   f: Option<&(dyn Fn(f64, f64) -> f64 + Sync)>,
                   lines: &[String]| {
        let y = i64::from(k * (CELL + 10));
        if let Some(f) = f {
            if let Ok(c) = Canvas::from_buffer(ldt_pixels(f), CELL, CELL, CanvasFormat::Rgb8) {
                sheet.blit(&c, 0, y);
            }
            let diagram = gonio_ldt::diagram::Diagram::polar(f, CELL, "");
            let (pixels, boxes) = diagram.render();
            if let Ok(c) = Canvas::from_buffer(pixels, CELL, CELL, CanvasFormat::Rgb8) {
                sheet.blit(&c, i64::from(CELL), y);
            }
            for ((b, l), drawn) in diagram.label_boxes().into_iter().zip(boxes) {
                debug_assert_eq!(b, drawn);
                labels.push((drawn.offset(CELL as f32, y as f32), l.text.clone()));
            }
        }
        for (i, line) in lines.iter().enumerate() {
            let size = if i == 0 { 17.0 } else { 14.0 };
            let style = TextStyle::new(size, [30, 30, 30]);
            let line = fit_middle(line, size, text_width);
            let b = sheet.text(
                (text_x as f32, y as f32 + 12.0 + 22.0 * i as f32),
                &line,
                &style,
            );
            labels.push((b, line));
        }
    };
    let q = drawable(query);
    row(
        &mut sheet,
        0,
        q.as_deref(),
        &["query".to_owned(), query_path.display().to_string()],
    );
    for (k, h) in hits.iter().enumerate() {
        let f = std::fs::read(&h.path).ok().and_then(|b| drawable(&b));
        let rotation = h.rotation_deg.map_or("—".to_owned(), |r| {
            format!("{r:.1}°{}", if h.mirrored { " mirrored" } else { "" })
        });
        let lines = [
            format!("{}. {}{}", k + 1, h.path, copies(h)),
            format!(
                "distance {:.4} cd/lm, similarity {:.1} %",
                h.distance, h.similarity_percent
            ),
            format!("rotate {rotation}, scale ×{:.3}", h.scale),
            format!("{:.0} lm, scaled to {:.0} lm", h.lumens, h.scaled_lumens),
            format!("beam {:.0}° × {:.0}°", h.beam_deg[0], h.beam_deg[1]),
            h.description(),
        ];
        row(&mut sheet, k as u32 + 1, f.as_deref(), &lines);
    }
    let (w, h) = (sheet.width(), sheet.height());
    let mut png = Vec::new();
    // Encoding an in-memory RGB buffer of the size just made cannot fail.
    let _ = image::ImageEncoder::write_image(
        image::codecs::png::PngEncoder::new(&mut png),
        sheet.bytes(),
        w,
        h,
        image::ExtendedColorType::Rgb8,
    );
    (png, labels)
}

#[cfg(test)]
mod tests {
    use super::*;

    const BEGA: &str =
        "fixtures/ies/valid/corpus/mrdoob+three.js/007cfb11e343e2f42e3b476be4ab684e.ies";
    /// An IES file whose `[LUMINAIRE]` runs on over six `[MORE]` lines.
    const LONG: &str =
        "fixtures/ies/valid/corpus/mrdoob+three.js/1a936937a49c63374e6d4fbed9252b29.ies";

    #[test]
    fn the_contact_sheet_lays_out_every_label_clear_of_the_others_and_inside() {
        let dir = tempfile::tempdir().unwrap();
        // Two copies of the BEGA file in folders with long names, and the long-texted file.
        let deep = dir.path().join(
            "a catalogue folder with a long name/manufacturers/BEGA/2024/recessed downlights",
        );
        let mut files = Vec::new();
        for (k, (from, name)) in [(BEGA, "50975.ies"), (BEGA, "copy.ies"), (LONG, "track.ies")]
            .into_iter()
            .enumerate()
        {
            let to = deep.join(format!("series {k}"));
            std::fs::create_dir_all(&to).unwrap();
            let to = to.join(name);
            std::fs::copy(gonio_testkit::repo().join(from), &to).unwrap();
            files.push(to);
        }
        let db = dir.path().join("c.sqlite");
        let mut w = IndexWriter::create(&db).unwrap();
        for f in &files {
            let bytes = std::fs::read(f).unwrap();
            let name = f.to_string_lossy();
            w.add(&name, &content_hash(&bytes), &describe(&bytes).unwrap())
                .unwrap();
        }
        w.finish().unwrap();
        let query = std::fs::read(&files[0]).unwrap();
        let (hits, _) = Catalogue::open(&db)
            .unwrap()
            .search(&query_shape(&query).unwrap(), &SearchOptions::default())
            .unwrap();
        assert_eq!(hits.len(), 2, "the copies are one hit");
        let (png, labels) = contact_sheet(&query, &files[0], &hits);
        let png = image::load_from_memory(&png).unwrap();
        let (w, h) = (png.width() as f32, png.height() as f32);
        assert_eq!((w, h), ((2 * CELL + 520) as f32, (3 * (CELL + 10)) as f32));
        let page = Rect {
            x0: 0.0,
            y0: 0.0,
            x1: w,
            y1: h,
        };
        for (b, text) in &labels {
            assert!(page.contains(b), "{text:?} at {b:?} leaves the sheet");
            // The text column ends a margin before the edge: nothing runs off it.
            assert!(b.x1 <= w - TEXT_MARGIN as f32, "{text:?} runs to {}", b.x1);
        }
        let boxes: Vec<Rect> = labels.iter().map(|l| l.0.inflated(0.5)).collect();
        let bad: Vec<_> = gonio_canvas::overlapping(&boxes)
            .into_iter()
            .map(|(i, j)| (&labels[i].1, &labels[j].1))
            .collect();
        assert!(bad.is_empty(), "overlapping labels: {bad:?}");
        // Three diagrams, each with its legend, maximum and 12 angle labels.
        let texts: Vec<&str> = labels.iter().map(|l| l.1.as_str()).collect();
        assert_eq!(texts.iter().filter(|t| **t == "C90–C270").count(), 3);
        assert_eq!(texts.iter().filter(|t| t.starts_with("max ")).count(), 3);
        assert_eq!(texts.iter().filter(|t| **t == "90°").count(), 6);
        // The long paths are shortened in the middle: their start and their end are there.
        let copies = hits.iter().find(|h| h.paths.len() == 2).unwrap();
        let line = texts.iter().find(|t| t.contains("copy)")).unwrap();
        let (start, end) = line.split_once('…').expect("the path shortened");
        let full = format!("1. {} (+1 copy)", copies.path);
        assert!(full.starts_with(start) && full.ends_with(end), "{line:?}");
        assert!(end.ends_with("50975.ies (+1 copy)"), "{line:?}");
        // The text fields joined: `[MANUFAC] BEGA` + `[MORE] Copyright LUMCat V`, the name.
        assert!(
            texts.contains(&"BEGA Copyright LUMCat V · 50975.6K3 (Preliminary)"),
            "{texts:?}"
        );
        let track = texts
            .iter()
            .find(|t| t.starts_with("Efficient Lighting Systems, "))
            .expect("the long-texted luminaire's line");
        assert!(track.contains('…'), "{track:?}");
    }
}
