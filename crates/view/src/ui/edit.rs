//! The egui side of editing the light list: the panel's "Edit" section (tool, the file a new
//! luminaire gets, its offset from the surface, copy, delete, rename, undo, redo), the keys, and
//! what a click or a drag in the 3D view does.
//!
//! Nothing here changes the lights: the section and the view produce [`Action`]s (the frame
//! loop casts the rays and edits the list, recording each step for undo) or change the
//! selection, which is not part of the scene.

use egui::{Color32, Key, Modifiers, Pos2, Rect, Response, Stroke};

use super::{Action, Model, UiOutput};
use crate::edit::picking::{inside, light_points, nearest, pixel_under};
use crate::edit::selection::Selection;

/// What a click in the 3D view does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Tool {
    /// Selects the light drawn under the pointer (shift: toggles it); shift-drag selects those in
    /// a rectangle.
    #[default]
    Select,
    /// Mounts a new luminaire on the surface clicked.
    Add,
    /// Turns the selected lights to aim at the point clicked.
    AimAt,
}

/// The distribution a new luminaire gets.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum AddSource {
    /// A file beside the scene (its name).
    File(String),
    /// Hit `k` of the catalogue's list (`--catalogue`).
    Hit(usize),
}

/// The default distance of a mounted luminaire's photometric centre from the surface, metres:
/// on the surface, as a recessed downlight's opening is (IES and EULUMDAT put the photometric
/// centre at the luminous opening).
pub const DEFAULT_OFFSET_M: f64 = 0.0;

/// The editing tools' state.
#[derive(Debug, Clone)]
pub struct EditTools {
    /// What a click in the view does.
    pub tool: Tool,
    /// The distribution of the next luminaire added (`None`: the selected light's, else the
    /// first light's, else the first file beside the scene).
    pub add_source: Option<AddSource>,
    /// Photometric centre's distance from the surface, metres.
    pub offset_m: f64,
    /// The selected lights.
    pub selection: Selection,
    /// The name being typed for the selected light (its id, the text).
    pub rename: Option<(u64, String)>,
    /// Pointer presses so far: edits within one press are one undo step.
    pub press: u64,
    /// Whether undo and redo have a step (set by the frame loop).
    pub can_undo: bool,
    /// See `can_undo`.
    pub can_redo: bool,
    /// Where a shift-drag rectangle started.
    drag_from: Option<Pos2>,
}

impl Default for EditTools {
    fn default() -> EditTools {
        EditTools {
            tool: Tool::Select,
            add_source: None,
            offset_m: DEFAULT_OFFSET_M,
            selection: Selection::default(),
            rename: None,
            press: 0,
            can_undo: false,
            can_redo: false,
            drag_from: None,
        }
    }
}

/// The editing keys (not while a text field has the keyboard).
pub fn keys(ctx: &egui::Context, m: &mut Model, out: &mut UiOutput) {
    if ctx.egui_wants_keyboard_input() {
        return;
    }
    ctx.input_mut(|i| {
        // Ctrl+Shift+Z first: Ctrl+Z would match it too.
        if i.consume_key(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z)
            || i.consume_key(Modifiers::COMMAND, Key::Y)
        {
            out.actions.push(Action::Redo);
        }
        if i.consume_key(Modifiers::COMMAND, Key::Z) {
            out.actions.push(Action::Undo);
        }
        if i.consume_key(Modifiers::COMMAND, Key::D) {
            out.actions.push(Action::Copy);
        }
        if i.consume_key(Modifiers::COMMAND, Key::F) {
            out.actions.push(Action::Fill(None));
        }
        if i.consume_key(Modifiers::COMMAND, Key::A) {
            m.edit.selection.set(m.state.lights().iter().map(|l| l.id));
        }
        if i.consume_key(Modifiers::NONE, Key::Delete) {
            out.actions.push(Action::Delete);
        }
        if i.consume_key(Modifiers::NONE, Key::N) {
            m.edit.tool = Tool::Add;
        }
        if i.consume_key(Modifiers::NONE, Key::T) {
            m.edit.tool = Tool::AimAt;
        }
        if i.consume_key(Modifiers::NONE, Key::Escape) {
            if m.edit.tool == Tool::Select {
                m.edit.selection.clear();
            }
            m.edit.tool = Tool::Select;
        }
    });
    if ctx.input(|i| i.pointer.any_pressed()) {
        m.edit.press += 1;
    }
}

/// What the pointer does in the 3D view `rect` with the editing tools; returns true when it
/// used a primary drag (a selection rectangle), which then does not turn the camera.
pub fn viewport(
    ui: &egui::Ui,
    m: &mut Model,
    rect: Rect,
    r: &Response,
    out: &mut UiOutput,
) -> bool {
    let ctx = ui.ctx();
    let shift = ctx.input(|i| i.modifiers.shift);
    let camera = m.camera.camera();
    let points = light_points(&camera, rect, m.state.lights());
    // The lights, drawn as small rings; selected ones filled.
    let painter = ui.painter_at(rect);
    for (l, p) in m.state.lights().iter().zip(&points) {
        let Some(p) = *p else { continue };
        if m.edit.selection.contains(l.id) {
            painter.circle(
                p,
                5.0,
                Color32::from_rgb(255, 170, 40),
                Stroke::new(1.0, Color32::BLACK),
            );
        } else if !m.no_ui {
            painter.circle_stroke(p, 4.0, Stroke::new(1.0, Color32::from_white_alpha(140)));
        }
    }
    let mut used_drag = false;
    if r.drag_started_by(egui::PointerButton::Primary) && shift {
        m.edit.drag_from = ctx.input(|i| i.pointer.press_origin());
    }
    if let Some(from) = m.edit.drag_from {
        used_drag = true;
        if let Some(to) = ctx.input(|i| i.pointer.interact_pos()) {
            let sel = Rect::from_two_pos(from, to);
            painter.rect_stroke(
                sel,
                0.0,
                Stroke::new(1.0, Color32::from_rgb(255, 170, 40)),
                egui::StrokeKind::Inside,
            );
            if r.drag_stopped() || !ctx.input(|i| i.pointer.primary_down()) {
                let ids: Vec<u64> = inside(&points, sel)
                    .into_iter()
                    .map(|i| m.state.lights()[i].id)
                    .collect();
                m.edit.selection.rectangle(ids, true);
                m.edit.drag_from = None;
            }
        }
    }
    if r.clicked_by(egui::PointerButton::Primary)
        && let Some(pos) = r.interact_pointer_pos()
    {
        let ppp = ctx.pixels_per_point();
        match (m.edit.tool, pixel_under(pos, rect, ppp)) {
            (Tool::Add, Some(px)) => out.actions.push(Action::AddAt(px)),
            (Tool::AimAt, Some(px)) => out.actions.push(Action::AimAt(px)),
            _ => match nearest(&points, pos) {
                Some(i) => m.edit.selection.click(m.state.lights()[i].id, shift),
                None if !shift => m.edit.selection.clear(),
                None => {}
            },
        }
    }
    used_drag
}

/// The name of an add source, for the panel.
fn source_label(m: &Model, s: &AddSource) -> String {
    match s {
        AddSource::File(f) => f.clone(),
        AddSource::Hit(k) => m
            .catalogue
            .as_ref()
            .and_then(|c| c.suggestions.get(*k))
            .map_or_else(
                || format!("catalogue #{}", k + 1),
                |s| {
                    format!(
                        "catalogue #{}: {}",
                        k + 1,
                        crate::catalogue::name_of(&s.hit)
                    )
                },
            ),
    }
}

/// The panel's "Edit" section.
pub fn section(ui: &mut egui::Ui, m: &mut Model, out: &mut UiOutput) {
    ui.separator();
    ui.strong("Edit");
    ui.horizontal(|ui| {
        ui.radio_value(&mut m.edit.tool, Tool::Select, "select");
        ui.radio_value(&mut m.edit.tool, Tool::Add, "add (N)");
        ui.radio_value(&mut m.edit.tool, Tool::AimAt, "aim at (T)");
    });
    match m.edit.tool {
        Tool::Select => ui.small(
            "click a light: select · shift-click: add/remove · shift-drag: rectangle · Ctrl+A: all",
        ),
        Tool::Add => ui.small("click a surface: a luminaire mounted on it, aimed away from it"),
        Tool::AimAt => ui.small("click a point: the selected lights aim at it"),
    };
    if m.can_save {
        let mut choices: Vec<AddSource> = m.files.iter().cloned().map(AddSource::File).collect();
        if let Some(c) = &m.catalogue {
            choices.extend((0..c.suggestions.len()).map(AddSource::Hit));
        }
        let current = m.edit.add_source.as_ref().map_or_else(
            || "the selected light's".to_string(),
            |s| source_label(m, s),
        );
        let mut picked = None;
        ui.horizontal(|ui| {
            ui.label("new");
            egui::ComboBox::from_id_salt("add-source")
                .selected_text(current)
                .width(170.0)
                .show_ui(ui, |ui| {
                    if ui
                        .selectable_label(m.edit.add_source.is_none(), "the selected light's")
                        .clicked()
                    {
                        picked = Some(None);
                    }
                    for s in &choices {
                        let on = m.edit.add_source.as_ref() == Some(s);
                        if ui.selectable_label(on, source_label(m, s)).clicked() {
                            picked = Some(Some(s.clone()));
                        }
                    }
                });
        });
        if let Some(p) = picked {
            m.edit.add_source = p;
        }
        ui.add(
            egui::DragValue::new(&mut m.edit.offset_m)
                .speed(0.005)
                .range(0.0..=2.0)
                .prefix("offset from the surface ")
                .suffix(" m")
                .max_decimals(3),
        );
    }
    let selected = m.edit.selection.indices(&m.state);
    ui.horizontal(|ui| {
        ui.label(format!("{} selected", selected.len()));
        ui.add_enabled_ui(!selected.is_empty(), |ui| {
            if ui.button("copy").on_hover_text("Ctrl+D").clicked() {
                out.actions.push(Action::Copy);
            }
            if ui.button("delete").on_hover_text("Delete").clicked() {
                out.actions.push(Action::Delete);
            }
        });
        if ui.button("all").on_hover_text("Ctrl+A").clicked() {
            m.edit.selection.set(m.state.lights().iter().map(|l| l.id));
        }
    });
    if let [i] = selected[..] {
        let light = &m.state.lights()[i];
        let (id, name) = (light.id, light.desc.name.clone());
        if m.edit.rename.as_ref().is_none_or(|(r, _)| *r != id) {
            m.edit.rename = Some((id, name.clone()));
        }
        if let Some((_, text)) = &mut m.edit.rename {
            ui.horizontal(|ui| {
                ui.label("name");
                let r = ui.add(egui::TextEdit::singleline(text).desired_width(160.0));
                if (r.lost_focus() || ui.button("rename").clicked()) && *text != name {
                    out.edits.push(crate::state::Edit::Light(
                        i,
                        crate::state::LightEdit::Name(text.clone()),
                    ));
                }
            });
        }
    }
    ui.horizontal(|ui| {
        ui.add_enabled_ui(m.edit.can_undo, |ui| {
            if ui.button("undo").on_hover_text("Ctrl+Z").clicked() {
                out.actions.push(Action::Undo);
            }
        });
        ui.add_enabled_ui(m.edit.can_redo, |ui| {
            if ui.button("redo").on_hover_text("Ctrl+Shift+Z").clicked() {
                out.actions.push(Action::Redo);
            }
        });
    });
}
