//! The panel's Catalogue section (`--catalogue`): the nearest luminaires of one light, the pick
//! and the way back, and the two polar diagrams side by side.

use egui::Color32;

use super::widgets::polar_plot;
use super::{Action, Model, UiOutput};

/// The catalogue's nearest luminaires for one light; a click swaps one in, and the two polar
/// diagrams (the light's own, the chosen one turned as it is mounted) stand side by side.
pub(super) fn catalogue_panel(ui: &mut egui::Ui, m: &mut Model, out: &mut UiOutput) {
    let names: Vec<String> = m
        .state
        .lights()
        .iter()
        .map(|l| l.desc.name.clone())
        .collect();
    let preview = m.preview.is_some();
    let Some(c) = &m.catalogue else { return };
    ui.separator();
    ui.strong("Catalogue");
    ui.small(&c.file);
    if !preview && names.len() > 1 {
        let mut light = c.light;
        ui.horizontal(|ui| {
            ui.label("nearest to");
            egui::ComboBox::from_id_salt("catalogue-light")
                .selected_text(names.get(light).map_or("", String::as_str))
                .show_ui(ui, |ui| {
                    for (i, n) in names.iter().enumerate() {
                        ui.selectable_value(&mut light, i, n);
                    }
                });
        });
        if light != c.light {
            out.actions.push(Action::CatalogueFor(light));
        }
    }
    if c.pending {
        ui.label("searching…");
    } else if let Some(e) = &c.error {
        ui.colored_label(Color32::from_rgb(255, 110, 90), e);
    } else if c.suggestions.is_empty() {
        ui.label(format!("no luminaire among {} rows", c.rows));
    } else {
        ui.small(format!(
            "the {} nearest of {} rows ({:.0} ms)",
            c.suggestions.len(),
            c.rows,
            c.latency_ms
        ));
    }
    for (k, s) in c.suggestions.iter().enumerate() {
        let h = &s.hit;
        // The file's name too: a catalogue often holds several files of one name.
        let file = std::path::Path::new(&h.path)
            .file_name()
            .map_or_else(|| h.path.clone(), |n| n.to_string_lossy().into_owned());
        let text = format!(
            "{}. {}\n   {} · {file}\n   d {:.4} · {:.1}% · ×{:.3} · {:.0} lm",
            k + 1,
            crate::catalogue::name_of(h),
            h.manufacturer.as_deref().unwrap_or("—"),
            h.distance,
            h.similarity_percent,
            h.scale,
            h.lumens
        );
        if ui
            .selectable_label(c.chosen == Some(k), text)
            .on_hover_text(s.line(k + 1))
            .clicked()
            && c.chosen != Some(k)
        {
            out.actions.push(Action::PickHit(k));
        }
    }
    if c.original(c.light).is_some() {
        let back = if preview {
            "back to painted"
        } else {
            "back to the original"
        };
        if ui.button(back).clicked() {
            out.actions.push(Action::Unpick);
        }
    }
    if let (Some(k), Some(q)) = (c.chosen, &c.query_polar)
        && let Some(s) = c.suggestions.get(k)
    {
        ui.horizontal(|ui| {
            ui.vertical(|ui| {
                ui.small(if preview { "painted" } else { "original" });
                polar_plot(ui, q, 158.0);
            });
            ui.vertical(|ui| {
                ui.small(format!("{}. {}", k + 1, crate::catalogue::name_of(&s.hit)));
                match &s.polar {
                    Some(p) => polar_plot(ui, p, 158.0),
                    None => {
                        ui.label("its file no longer reads");
                    }
                }
            });
        });
    }
}
