//! The side panel: the status line, what `gonio preview` watches, the View and Camera sections,
//! the grids, the catalogue, the Edit section and the light list (each array one item).

use egui::Color32;
use gonio_render::{Exposure, Shading, ToneCurve};

use super::array::array_panel;
use super::catalogue::catalogue_panel;
use super::light::light_panel;
use super::widgets::{legend, polar_plot};
use super::{Action, Model, UiOutput, edit};
use crate::camera::NavMode;
use crate::grid_view;
use crate::state::Edit;

pub(super) fn panel(ui: &mut egui::Ui, m: &mut Model, out: &mut UiOutput) {
    ui.heading(&m.title);
    if let Some((msg, is_err)) = &m.status {
        let colour = if *is_err {
            Color32::from_rgb(255, 110, 90)
        } else {
            Color32::from_rgb(140, 220, 140)
        };
        ui.colored_label(colour, msg);
    }
    if let Some(p) = &m.preview {
        ui.separator();
        ui.label(format!("Watching {}", p.path));
        ui.label(format!("reloaded {} times", p.generation));
        if let Some(e) = &p.error {
            ui.colored_label(
                Color32::from_rgb(255, 110, 90),
                format!("Not reloaded, keeping the last good LDT:\n{e}"),
            );
        }
        if let Some(img) = &p.image {
            crate::preview_figures::panel(
                ui,
                img,
                p.guide.as_ref(),
                p.ldt.as_ref(),
                p.figures.as_ref(),
            );
        }
        if let Some(c) = m.polar.first() {
            polar_plot(ui, c, 200.0);
        }
    }

    ui.separator();
    ui.strong("View");
    let before = m.look;
    ui.horizontal(|ui| {
        let mut auto = matches!(m.look.exposure, Exposure::Auto);
        if ui.checkbox(&mut auto, "auto exposure").changed() {
            m.look.exposure = if auto {
                Exposure::Auto
            } else {
                Exposure::Ev100((m.ev100 * 10.0).round() / 10.0)
            };
        }
        match &mut m.look.exposure {
            Exposure::Ev100(ev) => {
                ui.add(
                    egui::DragValue::new(ev)
                        .speed(0.05)
                        .range(-10.0..=25.0)
                        .prefix("EV ")
                        .max_decimals(2),
                );
            }
            Exposure::Auto => {
                ui.label(format!("EV {:.2}", m.ev100));
            }
        }
    });
    ui.horizontal(|ui| {
        ui.label("shading");
        egui::ComboBox::from_id_salt("shading")
            .selected_text(m.look.shading.name())
            .show_ui(ui, |ui| {
                for s in [Shading::Physical, Shading::Paper, Shading::Point] {
                    ui.selectable_value(&mut m.look.shading, s, s.name());
                }
            });
        ui.label("tone");
        egui::ComboBox::from_id_salt("tone")
            .selected_text(m.look.tone_curve.name())
            .show_ui(ui, |ui| {
                for t in [ToneCurve::Aces, ToneCurve::Agx] {
                    ui.selectable_value(&mut m.look.tone_curve, t, t.name());
                }
            });
    });
    ui.checkbox(&mut m.look.shadows, "shadows");
    ui.add_enabled_ui(m.indirect_available, |ui| {
        ui.checkbox(&mut m.look.indirect, "interreflections")
            .on_disabled_hover_text("off in the scene file ([render] indirect = false)");
    });
    if m.indirect_available && m.look.indirect && !m.indirect_note.is_empty() {
        ui.label(&m.indirect_note);
    }
    ui.checkbox(
        &mut m.look.fast,
        format!("merge far lights (within {:.0} %)", 100.0 * m.fast_fraction),
    )
    .on_hover_text(
        "far lights are shaded in groups (a light tree), each pixel within this share of its \
         lux plus cull_lux ([render] tolerance); off, lists exact to cull_lux; gonio calc \
         stays exact",
    );
    ui.checkbox(&mut m.look.false_colour, "false-colour lux");
    if m.look.false_colour
        && let Some(s) = &m.scale
    {
        legend(ui, s);
    }
    out.look_changed |= m.look != before;

    ui.separator();
    ui.strong("Camera");
    ui.horizontal(|ui| {
        ui.radio_value(&mut m.camera.mode, NavMode::Orbit, "orbit");
        ui.radio_value(&mut m.camera.mode, NavMode::Fly, "fly");
        if ui.button("reset").on_hover_text("R").clicked() {
            m.camera.reset();
            out.camera_moved = true;
        }
    });
    ui.add(
        egui::Slider::new(&mut m.fly_speed, 0.1..=10.0)
            .logarithmic(true)
            .text("WASD m/s"),
    );
    ui.small("drag: rotate · right/middle drag: pan · wheel: zoom · WASD QE: fly · R: reset");

    grid_view::panel(ui, &mut m.grids);
    if m.catalogue.is_some() {
        catalogue_panel(ui, m, out);
    }

    edit::section(ui, m, out);

    ui.separator();
    ui.horizontal(|ui| {
        ui.strong(format!("Lights ({})", m.state.lights().len()));
        if ui.button("all on").clicked() {
            out.edits.push(Edit::AllEnabled(true));
        }
        if ui.button("all off").clicked() {
            out.edits.push(Edit::AllEnabled(false));
        }
        if m.state.solo().is_some() && ui.button("end solo").clicked() {
            out.edits.push(Edit::Solo(None));
        }
    });
    if m.can_save {
        let label = if m.state.is_modified() {
            "Save scene (Ctrl+S) •"
        } else {
            "Save scene (Ctrl+S)"
        };
        ui.horizontal(|ui| {
            if ui.button(label).clicked() {
                out.actions.push(Action::Save);
            }
            if ui.button("Screenshot (F12)").clicked() {
                out.actions.push(Action::Screenshot);
            }
        });
    } else if ui.button("Screenshot (F12)").clicked() {
        out.actions.push(Action::Screenshot);
    }

    // An array's members are one item, the array's.
    for i in 0..m.state.lights().len() {
        if m.state.lights()[i].desc.member.is_none() {
            light_panel(ui, m, i, out);
        }
    }
    for a in 0..m.state.arrays().len() {
        array_panel(ui, m, a, out);
    }
}
