//! `gonio info` for Light Distribution Texture images (`.hdr`, `.exr`, `.png`): size, layout,
//! candela scale, source, peak, and the flux integrated from the texture itself.
//!
//! `info` hands a file here when it starts with an image signature ([`gonio_ldt::kind_of`]),
//! so an LDT is recognised whatever it is called, and nothing else is taken for one.

use std::path::Path;

use gonio_ldt::{Format, LAYOUT, Ldt, Metadata, luminance};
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

/// What the report says about one decoded LDT.
struct Facts {
    peak_cd: f64,
    peak_theta_deg: f64,
    peak_phi_deg: f64,
    monochrome: bool,
    flux: f64,
    has_metadata: bool,
}

fn facts(ldt: &Ldt) -> Facts {
    let n = ldt.size();
    let (mut best, mut at) = (-1.0f32, (0, 0));
    let mut monochrome = true;
    for y in 0..n {
        for x in 0..n {
            let t = ldt.texel(x, y);
            if t[0] != t[1] || t[1] != t[2] {
                monochrome = false;
            }
            let v = luminance(t);
            if v > best {
                best = v;
                at = (x, y);
            }
        }
    }
    let s = (f64::from(at.0) + 0.5) / f64::from(n);
    let t = (f64::from(at.1) + 0.5) / f64::from(n);
    let (theta, phi) = gonio_ldt::angles_from_st(s, t);
    Facts {
        peak_cd: ldt.meta.candela_scale * f64::from(best.max(0.0)),
        peak_theta_deg: theta.to_degrees(),
        peak_phi_deg: phi.to_degrees().rem_euclid(360.0),
        monochrome,
        flux: ldt.flux(),
        has_metadata: ldt.meta != Metadata::default(),
    }
}

/// The report on the LDT `bytes` (read from `path`, decoded as `format`): text or JSON.
pub fn describe(path: &Path, bytes: &[u8], format: Format, json: bool) -> Result<String, Failure> {
    let ldt = Ldt::decode(bytes, format)
        .map_err(|e| Failure::BadInput(format!("{}: {e}", path.display())))?;
    let f = facts(&ldt);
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
            "total_flux_lm": f.flux,
            "stated_flux_lm": ldt.meta.flux_lm,
            "max_candela": f.peak_cd,
            "max_candela_direction_deg": { "theta": f.peak_theta_deg, "phi": f.peak_phi_deg },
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
            fmt(f.peak_cd),
            f.peak_theta_deg,
            f.peak_phi_deg
        ),
    ));
    rows.push(("flux (texture)", format!("{} lm", fmt(f.flux))));
    if let Some(stated) = ldt.meta.flux_lm {
        rows.push((
            "flux (stated)",
            format!(
                "{} lm (GONIO_FLUX_LM; texture {:+.2} %)",
                fmt(stated),
                if stated > 0.0 {
                    100.0 * (f.flux / stated - 1.0)
                } else {
                    0.0
                }
            ),
        ));
    }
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
