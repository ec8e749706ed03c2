//! `gonio calc`'s observers as text and JSON: the ratings of
//! [`gonio_calc::observers::rate`] (CIE 117 at every `[[observer]]`, the background from the
//! interreflection solution the grids use) as the report and `--json` give them.

use std::fmt::Write as _;

use gonio_calc::LuminousArea;
use gonio_calc::observers::Rated;
use gonio_render::Scene;
use serde_json::{Value, json};

/// The observers as JSON.
pub fn json(scene: &Scene, rated: &[Rated], areas: &[Option<LuminousArea>]) -> Value {
    rated
        .iter()
        .map(|o| {
            let r = &o.result;
            let sources: Vec<Value> = r
                .terms
                .iter()
                .map(|t| {
                    json!({
                        "name": scene.lights[t.light].name,
                        "luminance": t.luminance,
                        "solid_angle": t.solid_angle,
                        "position_index": t.position_index,
                        "term": t.term,
                        "area_from": areas[t.light].map(|a| a.source.name()),
                    })
                })
                .collect();
            let not_counted: Vec<Value> = r
                .not_counted
                .iter()
                .map(|(k, why)| json!({"name": scene.lights[*k].name, "why": why.name()}))
                .collect();
            json!({
                "name": o.desc.name,
                "position": o.desc.position,
                "direction": o.desc.direction,
                "max_ugr": o.desc.max_ugr,
                "ugr": if o.rated { r.ugr } else { None },
                "ugr_text": o.ugr_text(),
                "indirect_lux": o.rated.then_some(r.indirect_lux),
                "background_cd_m2": o.rated.then_some(r.background_cd_m2),
                "pass": o.pass(),
                "sources": sources,
                "not_counted": not_counted,
            })
        })
        .collect()
}

/// The observers as report text, appended to `s`.
pub fn text(scene: &Scene, rated: &[Rated], areas: &[Option<LuminousArea>], s: &mut String) {
    for o in rated {
        let r = &o.result;
        let [x, y, z] = o.desc.position;
        let [dx, dy, dz] = o.desc.direction;
        let _ = writeln!(
            s,
            "\n{}: observer at ({x}, {y}, {z}) m looking ({dx:.2}, {dy:.2}, {dz:.2})",
            o.desc.name
        );
        let limit = o
            .desc
            .max_ugr
            .map_or(String::new(), |m| format!("   required ≤ {m}"));
        let _ = writeln!(s, "  UGR   {}{limit}", o.ugr_text());
        if o.rated {
            let _ = writeln!(
                s,
                "  Lb    {:.1} cd/m² (indirect {:.1} lx at the eye)",
                r.background_cd_m2 + 0.0,
                r.indirect_lux + 0.0
            );
        }
        let mut counts: Vec<(&str, usize)> = Vec::new();
        for (_, why) in &r.not_counted {
            match counts.iter_mut().find(|(n, _)| *n == why.name()) {
                Some((_, c)) => *c += 1,
                None => counts.push((why.name(), 1)),
            }
        }
        let others: String = counts.iter().map(|(n, c)| format!(", {c} {n}")).collect();
        let _ = writeln!(s, "  luminaires: {} counted{others}", r.terms.len());
        let outline = r
            .terms
            .iter()
            .filter(|t| {
                areas[t.light].map(|a| a.source)
                    == Some(gonio_calc::AreaSource::LuminaireDimensions)
            })
            .count();
        if outline > 0 {
            let _ = writeln!(
                s,
                "  ({outline} rated on the luminaire's outline: the photometry states no luminous opening)"
            );
        }
        if let Some(t) = r.terms.iter().max_by(|a, b| a.term.total_cmp(&b.term)) {
            let _ = writeln!(
                s,
                "  brightest: {} (L {:.0} cd/m², p {:.2})",
                scene.lights[t.light].name, t.luminance, t.position_index
            );
        }
        let verdict = match o.pass() {
            None if o.desc.max_ugr.is_some() => "not judged",
            None => "no requirements",
            Some(true) => "PASS",
            Some(false) => "FAIL",
        };
        let _ = writeln!(s, "  {verdict}");
    }
}
