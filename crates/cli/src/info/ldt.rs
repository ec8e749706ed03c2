//! `gonio info` for Light Distribution Texture images (`.hdr`, `.exr`, `.png`): size, layout,
//! candela scale, source, peak, and the flux integrated from the texture itself.
//!
//! `info` hands a file here when it starts with an image signature ([`gonio_ldt::kind_of`]),
//! so an LDT is recognised whatever it is called, and nothing else is taken for one.

use std::path::Path;

use gonio_ldt::figures::Figures;
use gonio_ldt::{Format, LAYOUT, Ldt, Metadata};
use serde_json::{Value, json};

use super::output::{Table, json_text};
use crate::Failure;

fn format_name(f: Format) -> &'static str {
    match f {
        Format::Hdr => "Radiance HDR (RGBE)",
        Format::Exr => "OpenEXR",
        Format::Png => "PNG (sRGB, no metadata)",
    }
}

/// What the report says about one decoded LDT: the designer's figures (shared with the
/// preview panel, [`Figures`]) and what the file is made of.
struct Facts {
    figures: Figures,
    monochrome: bool,
    has_metadata: bool,
}

fn facts(ldt: &Ldt) -> Facts {
    Facts {
        figures: Figures::of(ldt),
        monochrome: ldt.texels().iter().all(|t| t[0] == t[1] && t[1] == t[2]),
        has_metadata: ldt.meta != Metadata::default(),
    }
}

/// The report on the LDT `bytes` (read from `path`, decoded as `format`): text or JSON.
pub fn describe(path: &Path, bytes: &[u8], format: Format, json: bool) -> Result<String, Failure> {
    let ldt = Ldt::decode(bytes, format)
        .map_err(|e| Failure::BadInput(format!("{}: {e}", path.display())))?;
    let f = facts(&ldt);
    let g = &f.figures;
    let n = ldt.size();
    if json {
        let v: Value = json!({
            "file": path.display().to_string(),
            "kind": "ldt",
            "format": format.extension(),
            "layout": LAYOUT,
            "size": n,
            "candela_scale": ldt.meta.candela_scale,
            "has_metadata": f.has_metadata,
            "source": ldt.meta.source,
            "total_flux_lm": g.flux_lm,
            "stated_flux_lm": ldt.meta.flux_lm,
            "max_candela": g.peak_cd,
            "max_candela_direction_deg": { "theta": g.peak_deg.0, "phi": g.peak_deg.1 },
            "beam_angle_deg": { "c0_c180": g.beam_deg.0, "c90_c270": g.beam_deg.1 },
            "field_angle_deg": { "c0_c180": g.field_deg.0, "c90_c270": g.field_deg.1 },
            "downward_flux_fraction": g.downward,
            "monochrome": f.monochrome,
        });
        return json_text(&v);
    }
    let mut rows: Vec<(&str, String)> = vec![
        ("file", path.display().to_string()),
        ("kind", "Light Distribution Texture".into()),
        ("format", format_name(format).into()),
        ("layout", format!("{LAYOUT}, {n} × {n} texels")),
    ];
    rows.push((
        "candela scale",
        if f.has_metadata {
            format!("{} cd for Y = 1.0", fmt(ldt.meta.candela_scale))
        } else {
            "1 cd for Y = 1.0 (no GONIO_* metadata; a scene may set `candela`)".into()
        },
    ));
    rows.push((
        "source",
        ldt.meta.source.clone().unwrap_or_else(|| "-".into()),
    ));
    rows.push((
        "max intensity",
        format!(
            "{} cd at θ {:.1}°, φ {:.1}°",
            fmt(g.peak_cd),
            g.peak_deg.0,
            g.peak_deg.1
        ),
    ));
    rows.push(("flux (texture)", format!("{} lm", fmt(g.flux_lm))));
    if let Some(stated) = ldt.meta.flux_lm {
        rows.push((
            "flux (stated)",
            format!(
                "{} lm (GONIO_FLUX_LM; texture {:+.2} %)",
                fmt(stated),
                if stated > 0.0 {
                    100.0 * (g.flux_lm / stated - 1.0)
                } else {
                    0.0
                }
            ),
        ));
    }
    rows.push((
        "beam angle",
        format!(
            "{:.1}° C0–C180, {:.1}° C90–C270 (50 %)",
            g.beam_deg.0, g.beam_deg.1
        ),
    ));
    rows.push((
        "field angle",
        format!(
            "{:.1}° C0–C180, {:.1}° C90–C270 (10 %)",
            g.field_deg.0, g.field_deg.1
        ),
    ));
    rows.push((
        "downward flux",
        g.downward
            .map_or("-".into(), |d| format!("{:.1} %", 100.0 * d)),
    ));
    rows.push((
        "colour",
        if f.monochrome {
            "monochrome (R = G = B)"
        } else {
            "coloured"
        }
        .into(),
    ));
    let mut out = Table::new(16);
    for (k, v) in rows {
        out.row(k, v);
    }
    Ok(out.into_string())
}

/// A number with sensible precision for candela and lumens.
fn fmt(v: f64) -> String {
    if v.abs() >= 100.0 {
        format!("{v:.1}")
    } else if v.abs() >= 1.0 {
        format!("{v:.3}")
    } else {
        format!("{v:.4}")
    }
}
