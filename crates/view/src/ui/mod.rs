//! The egui panel and the 3D viewport widget.
//!
//! Drawing never changes the lights itself: widgets work on copies and every change becomes an
//! [`Edit`] (validated by [`crate::state::ViewState::apply`]) or an [`Action`] for the frame loop.
//! Camera input is applied directly, since it cannot be invalid.

pub mod edit;

use egui::{Color32, Key, Modifiers, Pos2, Rect, Sense, Stroke, Vec2};
use gonio_render::false_colour::{Scale, format_lux};
use gonio_render::{Exposure, Shading, ToneCurve};

use self::edit::EditTools;
use crate::camera::{CameraController, FlyKeys, NavMode};
use crate::catalogue::CataloguePanel;
use crate::grid_view::{self, GridsPanel};
use crate::polar::PolarCurves;
use crate::state::{CCT_SLIDER_K, Edit, LightEdit, ViewState};

/// Width of the side panel, points.
pub const PANEL_WIDTH: f32 = 340.0;

/// How the HDR frame is shown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Look {
    /// Exposure: metered or fixed EV100.
    pub exposure: Exposure,
    /// Shading model.
    pub shading: Shading,
    /// Tone curve.
    pub tone_curve: ToneCurve,
    /// Show illuminance in false colour instead of the picture.
    pub false_colour: bool,
    /// Lights that cast shadows are occluded by the scene.
    pub shadows: bool,
    /// Interreflections (when the scene has them prepared).
    pub indirect: bool,
    /// A faster frame for a building of many luminaires: each pixel may also leave out the
    /// fraction [`fast_fraction`] of its own lux (`[render] cull_relative`).
    pub fast: bool,
}

/// The relative tolerance the viewer's "fast" switch turns on: the scene's `[render]
/// cull_relative` where it sets one, else 5 % (what a live look at a building can spare; the
/// numbers one signs off come from `gonio calc`, which is exact).
pub fn fast_fraction(scene_cull_relative: f64) -> f64 {
    if scene_cull_relative > 0.0 {
        scene_cull_relative
    } else {
        0.05
    }
}

/// What `gonio preview` shows beside the room.
pub struct PreviewPanel {
    /// The watched file.
    pub path: String,
    /// The error of the latest reload, if it failed.
    pub error: Option<String>,
    /// Number of successful reloads.
    pub generation: u64,
    /// The LDT image as a texture.
    pub image: Option<egui::TextureHandle>,
    /// The figures of the painted distribution and of the save before (`preview_figures`).
    pub figures: Option<crate::preview_figures::PanelFigures>,
    /// The LDT shown, for the pointer's θ, φ and candela.
    pub ldt: Option<gonio_render::ldt::Ldt>,
    /// `--guide`: draw the layout's guide over the LDT image.
    pub show_guide: bool,
    /// The guide as a texture, made with the window.
    pub guide: Option<egui::TextureHandle>,
}

/// Everything the panel shows and edits.
pub struct Model {
    /// The lights.
    pub state: ViewState,
    /// Navigation.
    pub camera: CameraController,
    /// Display settings.
    pub look: Look,
    /// The relative tolerance the "fast" switch gives ([`fast_fraction`] of the scene's).
    pub fast_fraction: f64,
    /// The exposure in use (metered when automatic).
    pub ev100: f64,
    /// The false-colour scale of the last frame.
    pub scale: Option<Scale>,
    /// Adapter description.
    pub adapter: String,
    /// Time between the last two frames, ms.
    pub frame_ms: f64,
    /// Time the last 3D frame took (render, meter, display), ms.
    pub render_ms: f64,
    /// Shadow-map faces the last 3D frame rendered (lights that moved).
    pub shadow_faces: usize,
    /// Whether interreflections were prepared (the scene's `[render] indirect`).
    pub indirect_available: bool,
    /// The interreflections' state for the panel: "updating indirect…" or how long the last
    /// update took.
    pub indirect_note: String,
    /// The latest message for the status line, and whether it is an error.
    pub status: Option<(String, bool)>,
    /// Hide the panel (the 3D view fills the window).
    pub no_ui: bool,
    /// `gonio preview` only.
    pub preview: Option<PreviewPanel>,
    /// Polar diagrams per LDT layer.
    pub polar: Vec<PolarCurves>,
    /// Lumens per candela of scale of each texture-array layer's distribution, for the lights'
    /// lumens fields.
    pub layer_flux: Vec<f64>,
    /// Distribution files in the scene's folder.
    pub files: Vec<String>,
    /// The path typed for each light's distribution.
    pub source_text: Vec<String>,
    /// WASD speed, m/s.
    pub fly_speed: f64,
    /// Title shown at the top of the panel.
    pub title: String,
    /// Whether Ctrl+S can write a scene file (false in preview).
    pub can_save: bool,
    /// The texture showing the 3D view.
    pub viewport: Option<egui::TextureId>,
    /// Width / height of the scene's render settings.
    pub aspect: f32,
    /// The calculation grids and their latest figures.
    pub grids: GridsPanel,
    /// `--catalogue`: the nearest catalogue luminaires and what was picked.
    pub catalogue: Option<CataloguePanel>,
    /// Adding, selecting, copying, deleting; undo.
    pub edit: EditTools,
}

/// The largest rectangle of aspect ratio `aspect` (width / height) centred in `area`.
pub fn fit_aspect(area: Rect, aspect: f32) -> Rect {
    if !(aspect.is_finite() && aspect > 0.0) || area.height() <= 0.0 {
        return area;
    }
    let (w, h) = if area.width() / area.height() > aspect {
        (area.height() * aspect, area.height())
    } else {
        (area.width(), area.width() / aspect)
    };
    Rect::from_center_size(area.center(), Vec2::new(w, h))
}

/// Something for the frame loop to do.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// Write the lights back to the scene file.
    Save,
    /// Save a screenshot PNG and the HDR EXR.
    Screenshot,
    /// Load another distribution file for light `0`.
    LoadSource(usize, String),
    /// List the catalogue's luminaires nearest this light.
    CatalogueFor(usize),
    /// Swap hit `k` of the catalogue list into the list's light.
    PickHit(usize),
    /// Put the list's light back as it was before its first pick.
    Unpick,
    /// Mount a new luminaire where the ray through this pixel of the 3D view meets the scene.
    AddAt((u32, u32)),
    /// Aim the selected lights at where the ray through this pixel meets the scene.
    AimAt((u32, u32)),
    /// Copy the selected lights.
    Copy,
    /// Delete the selected lights.
    Delete,
    /// Take back the last edit.
    Undo,
    /// Do again what undo took back.
    Redo,
}

/// What one UI pass produced.
#[derive(Debug, Default)]
pub struct UiOutput {
    /// Light edits, in order.
    pub edits: Vec<Edit>,
    /// Actions, in order.
    pub actions: Vec<Action>,
    /// The viewport rectangle, points.
    pub viewport: Option<Rect>,
    /// The camera moved.
    pub camera_moved: bool,
    /// The look (exposure, shading, false colour) changed.
    pub look_changed: bool,
    /// Movement keys are held: keep drawing frames.
    pub animating: bool,
}

fn swatch(cct: Option<f64>) -> Color32 {
    let w = cct.map_or([1.0f32; 3], gonio_render::white);
    let m = w.iter().copied().fold(f32::MIN, f32::max).max(1e-6);
    let c = w.map(|v| (v / m).clamp(0.0, 1.0));
    Color32::from(egui::Rgba::from_rgb(c[0], c[1], c[2]))
}

/// Tilt from straight down and pan (azimuth from +X towards +Z), degrees, of a unit aim vector.
pub fn aim_angles(aim: [f64; 3]) -> (f64, f64) {
    let tilt = (-aim[1]).clamp(-1.0, 1.0).acos().to_degrees();
    let pan = if aim[0].abs() < 1e-12 && aim[2].abs() < 1e-12 {
        0.0
    } else {
        aim[2].atan2(aim[0]).to_degrees()
    };
    (tilt, pan)
}

/// The aim for a tilt from straight down and a pan, degrees (inverse of [`aim_angles`]).
pub fn aim_from_angles(tilt: f64, pan: f64) -> [f64; 3] {
    let (t, p) = (tilt.to_radians(), pan.to_radians());
    [t.sin() * p.cos(), -t.cos(), t.sin() * p.sin()]
}

/// The roll of O about S, degrees, measured from the default orientation for that aim.
pub fn roll_angle(aim: [f64; 3], orient: [f64; 3]) -> f64 {
    let s = glam::DVec3::from(aim);
    let base = glam::DVec3::from(gonio_render::default_orient(aim));
    let o = glam::DVec3::from(orient);
    // Counter-clockwise seen looking along S, like φ: towards O × S.
    let y = base.cross(s).dot(o);
    let x = base.dot(o);
    y.atan2(x).to_degrees()
}

/// O for a roll about S from the default orientation, degrees (inverse of [`roll_angle`]).
pub fn orient_from_roll(aim: [f64; 3], roll: f64) -> [f64; 3] {
    let s = glam::DVec3::from(aim).normalize();
    let base = glam::DVec3::from(gonio_render::default_orient(s.into()));
    // Counter-clockwise seen looking along S is clockwise about S by the right-hand rule.
    glam::DQuat::from_axis_angle(s, -roll.to_radians())
        .mul_vec3(base)
        .into()
}

fn vec3_drag(ui: &mut egui::Ui, v: &mut [f64; 3], speed: f64, suffix: &str) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        for (c, name) in v.iter_mut().zip(["x", "y", "z"]) {
            changed |= ui
                .add(
                    egui::DragValue::new(c)
                        .speed(speed)
                        .prefix(format!("{name} "))
                        .suffix(suffix)
                        .max_decimals(3),
                )
                .changed();
        }
    });
    changed
}

/// Draws a polar diagram in a square of side `size`.
pub fn polar_plot(ui: &mut egui::Ui, curves: &PolarCurves, size: f32) {
    let (rect, _) = ui.allocate_exact_size(Vec2::splat(size), Sense::hover());
    let p = ui.painter_at(rect);
    let c = rect.center();
    let r = size * 0.45;
    let grid = Stroke::new(1.0, Color32::from_gray(70));
    for k in 1..=4 {
        p.circle_stroke(c, r * k as f32 / 4.0, grid);
    }
    p.line_segment([Pos2::new(c.x - r, c.y), Pos2::new(c.x + r, c.y)], grid);
    p.line_segment([Pos2::new(c.x, c.y - r), Pos2::new(c.x, c.y + r)], grid);
    let line = |pts: &[[f32; 2]], colour: Color32| {
        let pts: Vec<Pos2> = pts
            .iter()
            .map(|q| Pos2::new(c.x + q[0] * r, c.y + q[1] * r))
            .collect();
        p.add(egui::Shape::line(pts, Stroke::new(1.5, colour)));
    };
    line(&curves.c0_c180, Color32::from_rgb(240, 90, 60));
    line(&curves.c90_c270, Color32::from_rgb(80, 160, 255));
    p.text(
        rect.left_top(),
        egui::Align2::LEFT_TOP,
        format!("{:.0} cd", curves.max_cd),
        egui::FontId::proportional(11.0),
        Color32::GRAY,
    );
    p.text(
        rect.right_top(),
        egui::Align2::RIGHT_TOP,
        "C0–C180",
        egui::FontId::proportional(11.0),
        Color32::from_rgb(240, 90, 60),
    );
    p.text(
        Pos2::new(rect.right(), rect.top() + 13.0),
        egui::Align2::RIGHT_TOP,
        "C90–C270",
        egui::FontId::proportional(11.0),
        Color32::from_rgb(80, 160, 255),
    );
}

fn legend(ui: &mut egui::Ui, scale: &Scale) {
    let edges = scale.edges();
    ui.label("Illuminance (lux)");
    for k in (0..scale.bands as usize).rev() {
        let [r, g, b] = scale.colour_srgb8(k + 1);
        ui.horizontal(|ui| {
            let (rect, _) = ui.allocate_exact_size(Vec2::new(18.0, 12.0), Sense::hover());
            ui.painter()
                .rect_filled(rect, 0.0, Color32::from_rgb(r, g, b));
            ui.label(format!(
                "{} – {}",
                format_lux(edges[k]),
                format_lux(edges[k + 1])
            ));
        });
    }
}

/// One UI pass: the panel (unless hidden) and the 3D viewport filling the rest.
pub fn draw(ui: &mut egui::Ui, m: &mut Model) -> UiOutput {
    let mut out = UiOutput::default();
    let ctx = ui.ctx().clone();
    let typing = ctx.egui_wants_keyboard_input();
    ctx.input_mut(|i| {
        if i.consume_key(Modifiers::COMMAND, Key::S) {
            out.actions.push(Action::Save);
        }
        if i.consume_key(Modifiers::NONE, Key::F12) {
            out.actions.push(Action::Screenshot);
        }
        if i.consume_key(Modifiers::NONE, Key::F1) {
            m.no_ui = !m.no_ui;
        }
    });
    edit::keys(&ctx, m, &mut out);

    if !m.no_ui {
        egui::Panel::right("panel")
            .exact_size(PANEL_WIDTH)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| panel(ui, m, &mut out));
            });
    }

    egui::CentralPanel::no_frame().show(ui, |ui| {
        // The viewport keeps the scene's aspect ratio (letterboxed), so it frames the scene as
        // `gonio render` does.
        let area = ui.max_rect();
        let rect = fit_aspect(area, m.aspect);
        out.viewport = Some(rect);
        let response = ui.allocate_rect(rect, Sense::click_and_drag());
        if let Some(id) = m.viewport {
            ui.painter().image(
                id,
                rect,
                Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0)),
                Color32::WHITE,
            );
        }
        grid_view::overlay(ui.painter(), rect, &m.camera.camera(), &m.grids);
        let selecting = edit::viewport(ui, m, rect, &response, &mut out);
        // Camera: left drag rotates (shift-drag selects), right or middle drag pans, the wheel
        // zooms.
        let rad_per_point = 0.005;
        if response.dragged_by(egui::PointerButton::Primary) && !selecting {
            let d = response.drag_delta();
            m.camera
                .rotate(d.x as f64 * rad_per_point, d.y as f64 * rad_per_point);
            out.camera_moved |= d != Vec2::ZERO;
        }
        if response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
        {
            let d = response.drag_delta();
            let k = 1.0 / rect.height().max(1.0) as f64;
            m.camera.pan(-d.x as f64 * k, d.y as f64 * k);
            out.camera_moved |= d != Vec2::ZERO;
        }
        if response.hovered() {
            let scroll = ctx.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                m.camera.zoom(scroll as f64 / 50.0);
                out.camera_moved = true;
            }
        }
        if !typing {
            let keys = ctx.input(|i| FlyKeys {
                forward: i.key_down(Key::W),
                back: i.key_down(Key::S) && !i.modifiers.command,
                left: i.key_down(Key::A),
                right: i.key_down(Key::D),
                down: i.key_down(Key::Q),
                up: i.key_down(Key::E),
            });
            if keys.any() {
                let dt = ctx.input(|i| i.stable_dt).min(0.1) as f64;
                if m.camera.mode == NavMode::Orbit {
                    // WASD always walks; it switches to fly mode as in most 3D tools.
                    m.camera.mode = NavMode::Fly;
                }
                m.camera.fly_step(keys, m.fly_speed, dt);
                out.camera_moved = true;
                out.animating = true;
            }
            if ctx.input(|i| i.key_pressed(Key::R) && i.modifiers.is_none()) {
                m.camera.reset();
                out.camera_moved = true;
            }
        }
        if !m.no_ui {
            let text = format!(
                "{:.1} ms/frame · 3D {:.1} ms ({} shadow faces) · {}",
                m.frame_ms, m.render_ms, m.shadow_faces, m.adapter
            );
            let p = ui.painter();
            let pos = rect.left_top() + Vec2::new(6.0, 4.0);
            let galley = p.layout_no_wrap(text, egui::FontId::monospace(11.0), Color32::WHITE);
            p.rect_filled(
                Rect::from_min_size(pos - Vec2::splat(2.0), galley.size() + Vec2::splat(4.0)),
                2.0,
                Color32::from_black_alpha(150),
            );
            p.galley(pos, galley, Color32::WHITE);
        }
    });
    out
}

fn panel(ui: &mut egui::Ui, m: &mut Model, out: &mut UiOutput) {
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
    ui.checkbox(&mut m.look.fast, "fast with many lights")
        .on_hover_text(format!(
            "each pixel may skip up to {:.0} % of its lux (cull_relative) for a faster frame; \
             gonio calc stays exact",
            100.0 * m.fast_fraction
        ));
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

    for i in 0..m.state.lights().len() {
        light_panel(ui, m, i, out);
    }
}

/// The catalogue's nearest luminaires for one light; a click swaps one in, and the two polar
/// diagrams (the light's own, the chosen one turned as it is mounted) stand side by side.
fn catalogue_panel(ui: &mut egui::Ui, m: &mut Model, out: &mut UiOutput) {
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

fn light_panel(ui: &mut egui::Ui, m: &mut Model, i: usize, out: &mut UiOutput) {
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
            // The previewed file is fixed (it is the one being watched); a scene's lights can
            // switch to any distribution file.
            if m.can_save {
                ui.horizontal(|ui| {
                    let text = &mut m.source_text[i];
                    ui.label(l.source.key());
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
            ui.small(format!("{candela_scale:.0} cd at LDT 1.0"));
            if let Some(c) = m.polar.get(layer) {
                polar_plot(ui, c, 160.0);
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The "fast" switch keeps a scene's own relative tolerance and gives 5 % to a scene that
    /// sets none (the scene-file guide's suggestion for a building).
    #[test]
    fn the_fast_switch_takes_the_scenes_tolerance_or_five_percent() {
        assert_eq!(fast_fraction(0.0), 0.05);
        assert_eq!(fast_fraction(0.02), 0.02);
    }

    #[test]
    fn the_viewport_is_letterboxed_to_the_scene_aspect() {
        let area = Rect::from_min_size(Pos2::new(0.0, 0.0), Vec2::new(480.0, 640.0));
        let r = fit_aspect(area, 16.0 / 9.0);
        assert_eq!((r.width(), r.height()), (480.0, 270.0));
        assert_eq!(r.center(), area.center());
        let wide = Rect::from_min_size(Pos2::new(10.0, 0.0), Vec2::new(1000.0, 100.0));
        let r = fit_aspect(wide, 2.0);
        assert_eq!((r.width(), r.height(), r.center().x), (200.0, 100.0, 510.0));
    }

    #[test]
    fn aim_angles_round_trip_and_match_their_meaning() {
        assert_eq!(aim_angles([0.0, -1.0, 0.0]), (0.0, 0.0));
        let a = aim_from_angles(90.0, 0.0);
        assert!(
            (a[0] - 1.0).abs() < 1e-12 && a[1].abs() < 1e-12,
            "tilt 90° pan 0° is +X: {a:?}"
        );
        let a = aim_from_angles(30.0, 120.0);
        let (t, p) = aim_angles(a);
        assert!((t - 30.0).abs() < 1e-9 && (p - 120.0).abs() < 1e-9);
    }

    #[test]
    fn roll_rotates_o_about_s_counter_clockwise_seen_along_s() {
        let s = [0.0, -1.0, 0.0];
        assert!(roll_angle(s, [1.0, 0.0, 0.0]).abs() < 1e-12);
        // Like φ: a quarter turn counter-clockwise seen looking along S goes to O × S, and for
        // S = −Y, O = +X that is X × (−Y) = −Z.
        let o = orient_from_roll(s, 90.0);
        assert!(
            (glam::DVec3::from(o) - glam::DVec3::NEG_Z).length() < 1e-12,
            "{o:?}"
        );
        assert!((roll_angle(s, o) - 90.0).abs() < 1e-9);
    }
}
