//! One light of the panel's list: its header (on, colour, name, solo) and, opened, its
//! shadows, intensity and lumens, CCT, position, aim and roll, distribution file and polar
//! diagram.

use egui::{Color32, Sense, Vec2};

use super::angles::{aim_angles, aim_from_angles, orient_from_roll, roll_angle};
use super::widgets::{polar_plot, swatch, vec3_drag};
use super::{Action, Model, UiOutput};
use crate::state::{CCT_SLIDER_K, Edit, LightEdit};

pub(super) fn light_panel(ui: &mut egui::Ui, m: &mut Model, i: usize, out: &mut UiOutput) {
    let state = &m.state.lights()[i];
    let (candela_scale, layer, state_id) = (state.candela_scale(), state.layer, state.id);
    let l = state.desc.clone();
    let lit = m.state.is_lit(i);
    let id = ui.make_persistent_id(("light", state_id));
    egui::collapsing_header::CollapsingState::load_with_default_open(ui.ctx(), id, false)
        .show_header(ui, |ui| {
            let mut on = l.enabled;
            if ui.checkbox(&mut on, "").changed() {
                out.edits.push(Edit::Light(i, LightEdit::Enabled(on)));
            }
            let (rect, _) = ui.allocate_exact_size(Vec2::new(12.0, 12.0), Sense::hover());
            ui.painter().rect_filled(
                rect,
                2.0,
                if lit {
                    swatch(l.cct_k)
                } else {
                    Color32::from_gray(40)
                },
            );
            // A click selects the light, shift-click adds it or takes it out.
            let id = state_id;
            if ui
                .selectable_label(m.edit.selection.contains(id), &l.name)
                .clicked()
            {
                let shift = ui.input(|i| i.modifiers.shift);
                m.edit.selection.click(id, shift);
            }
            let solo = m.state.solo() == Some(i);
            if ui.selectable_label(solo, "solo").clicked() {
                out.edits
                    .push(Edit::Solo(if solo { None } else { Some(i) }));
            }
        })
        .body(|ui| {
            light_keys(ui, m, i, out);
            ui.label("position (m)");
            let mut p = l.position;
            if vec3_drag(ui, &mut p, 0.01, "") {
                out.edits.push(Edit::Light(i, LightEdit::Position(p)));
            }
            let (mut tilt, mut pan) = aim_angles(l.aim);
            let mut roll = roll_angle(l.aim, l.orient);
            ui.horizontal(|ui| {
                let t = ui.add(
                    egui::DragValue::new(&mut tilt)
                        .speed(0.5)
                        .range(0.0..=180.0)
                        .prefix("tilt ")
                        .suffix("°")
                        .max_decimals(1),
                );
                let p = ui.add(
                    egui::DragValue::new(&mut pan)
                        .speed(0.5)
                        .prefix("pan ")
                        .suffix("°")
                        .max_decimals(1),
                );
                if t.changed() || p.changed() {
                    out.edits
                        .push(Edit::Light(i, LightEdit::Aim(aim_from_angles(tilt, pan))));
                }
                if ui
                    .add(
                        egui::DragValue::new(&mut roll)
                            .speed(0.5)
                            .prefix("roll ")
                            .suffix("°")
                            .max_decimals(1),
                    )
                    .changed()
                {
                    out.edits.push(Edit::Light(
                        i,
                        LightEdit::Orient(orient_from_roll(l.aim, roll)),
                    ));
                }
            });
            ui.small(format!(
                "S = [{:.3}, {:.3}, {:.3}]  O = [{:.3}, {:.3}, {:.3}]",
                l.aim[0], l.aim[1], l.aim[2], l.orient[0], l.orient[1], l.orient[2]
            ));
            source_row(ui, m, i, out);
            ui.small(format!("{candela_scale:.0} cd at LDT 1.0"));
            if let Some(c) = m.polar.get(layer) {
                polar_plot(ui, c, 160.0);
            }
        });
}

/// Light `i`'s switches, dimmer (with its lumens), and colour: for a member, its array's (the
/// state applies a member's edit to the whole array).
pub(super) fn light_keys(ui: &mut egui::Ui, m: &Model, i: usize, out: &mut UiOutput) {
    let state = &m.state.lights()[i];
    let (candela_scale, layer) = (state.candela_scale(), state.layer);
    let l = &state.desc;
    let mut shadows = l.shadows;
    if ui.checkbox(&mut shadows, "casts shadows").changed() {
        out.edits.push(Edit::Light(i, LightEdit::Shadows(shadows)));
    }
    let mut x = l.intensity;
    if ui
        .add(egui::Slider::new(&mut x, 0.0..=4.0).text("intensity"))
        .changed()
    {
        out.edits.push(Edit::Light(i, LightEdit::Intensity(x)));
    }
    let per_cd = m.layer_flux.get(layer).copied().unwrap_or(0.0);
    if let Some(x) = crate::lumens::field(ui, candela_scale, x, per_cd) {
        out.edits.push(Edit::Light(i, LightEdit::Intensity(x)));
    }
    ui.horizontal(|ui| {
        let mut has = l.cct_k.is_some();
        if ui.checkbox(&mut has, "CCT").changed() {
            out.edits
                .push(Edit::Light(i, LightEdit::Cct(has.then_some(3000.0))));
        }
        if let Some(mut k) = l.cct_k {
            let k0 = k;
            k = k.clamp(*CCT_SLIDER_K.start(), *CCT_SLIDER_K.end());
            if ui
                .add(
                    egui::Slider::new(&mut k, CCT_SLIDER_K)
                        .suffix(" K")
                        .step_by(50.0),
                )
                .changed()
                && k != k0
            {
                out.edits.push(Edit::Light(i, LightEdit::Cct(Some(k))));
            }
        }
        let (rect, _) = ui.allocate_exact_size(Vec2::new(24.0, 14.0), Sense::hover());
        ui.painter().rect_filled(rect, 2.0, swatch(l.cct_k));
    });
}

/// The distribution file of light `i` (of its array, for a member): typed, or picked among the
/// files beside the scene.
pub(super) fn source_row(ui: &mut egui::Ui, m: &mut Model, i: usize, out: &mut UiOutput) {
    let key = m.state.lights()[i].desc.source.key();
    // The previewed file is fixed (it is the one being watched); a scene's lights can
    // switch to any distribution file.
    if m.can_save {
        ui.horizontal(|ui| {
            let text = &mut m.source_text[i];
            ui.label(key);
            ui.add(egui::TextEdit::singleline(text).desired_width(150.0));
            egui::ComboBox::from_id_salt(("files", i))
                .selected_text("…")
                .width(30.0)
                .show_ui(ui, |ui| {
                    for f in &m.files {
                        if ui.selectable_label(*f == *text, f).clicked() {
                            *text = f.clone();
                            out.actions.push(Action::LoadSource(i, f.clone()));
                        }
                    }
                });
            if ui.button("load").clicked() {
                out.actions.push(Action::LoadSource(i, text.clone()));
            }
        });
    }
}
