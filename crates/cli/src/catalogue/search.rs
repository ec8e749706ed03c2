//! `gonio catalogue search`: the filters, the search, the table or JSON and the contact sheet.

use std::time::Instant;

use gonio_catalogue::{Catalogue, Filters, Hit, Range, SearchOptions, query_shape};
use serde_json::json;

use super::sheet::contact_sheet;
use super::{SearchArgs, bad, copies};
use crate::Failure;

fn range(text: &Option<String>, flag: &str) -> Result<Option<Range>, Failure> {
    text.as_deref()
        .map(|t| {
            t.parse::<Range>()
                .map_err(|e| Failure::BadInput(format!("--{flag}: {e}")))
        })
        .transpose()
}

pub(super) fn search(args: &SearchArgs, say: &mut dyn FnMut(String)) -> Result<String, Failure> {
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
