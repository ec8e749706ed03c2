//! The contact sheet of `gonio catalogue search --sheet`: for the query and each hit its LDT
//! (grey) and its polar diagram, drawn from the file's bytes, beside its figures; gonio-canvas's
//! [`ContactSheet`] lays them out.

use std::path::Path;

use gonio_canvas::sheet::{ContactSheet, Labels, Picture};
use gonio_catalogue::{Hit, read_source};
use gonio_ldt::{BakeOptions, Ldt, luminance};

use super::copies;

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

/// The two pictures of a distribution's row: its LDT, and its polar diagram with its labels (the
/// boxes they were drawn with).
fn pictures(f: &(dyn Fn(f64, f64) -> f64 + Sync)) -> [Option<Picture>; 2] {
    let ldt = Picture {
        pixels: ldt_pixels(f),
        labels: Vec::new(),
    };
    let diagram = gonio_ldt::diagram::Diagram::polar(f, CELL, "");
    let (pixels, boxes) = diagram.render();
    let labels = diagram
        .label_boxes()
        .into_iter()
        .zip(boxes)
        .map(|((b, l), drawn)| {
            debug_assert_eq!(b, drawn);
            (drawn, l.text.clone())
        })
        .collect();
    [Some(ldt), Some(Picture { pixels, labels })]
}

/// Query and hits, a row each: LDT, polar diagram, figures. Lines too long for the text column
/// (a long path) are shortened in the middle with an ellipsis. Returns the PNG and its labels.
pub(super) fn contact_sheet(query: &[u8], query_path: &Path, hits: &[Hit]) -> (Vec<u8>, Labels) {
    let rows = hits.len() as u32 + 1;
    let mut sheet = ContactSheet::new(CELL, 2, 520, rows);
    let row = |sheet: &mut ContactSheet,
               k: u32,
               f: Option<&(dyn Fn(f64, f64) -> f64 + Sync)>,
               lines: &[String]| {
        let pictures = f.map_or([None, None], pictures);
        sheet.row(k, &pictures, lines);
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
    let (sheet, labels) = sheet.finish();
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
    use gonio_canvas::Rect;
    use gonio_canvas::sheet::TEXT_MARGIN;
    use gonio_catalogue::{
        Catalogue, IndexWriter, SearchOptions, content_hash, describe, query_shape,
    };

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
