//! The egui panel and the 3D viewport widget.
//!
//! Drawing never changes the lights itself: widgets work on copies and every change becomes an
//! [`Edit`] (validated by [`crate::state::ViewState::apply`]) or an [`Action`] for the frame loop.
//! Camera input is applied directly, since it cannot be invalid.

mod angles;
mod array;
mod catalogue;
pub mod edit;
mod light;
mod panel;
mod widgets;

use egui::{Color32, Key, Modifiers, Pos2, Rect, Sense, Vec2};
use gonio_render::false_colour::Scale;
use gonio_render::{Exposure, Shading, ToneCurve};

pub use self::angles::{aim_angles, aim_from_angles, orient_from_roll, roll_angle};
pub use self::array::FillPanel;
use self::edit::EditTools;
pub use self::widgets::polar_plot;
use crate::camera::{CameraController, FlyKeys, NavMode};
use crate::catalogue::CataloguePanel;
use crate::grid_view::{self, GridsPanel};
use crate::polar::PolarCurves;
use crate::state::{Edit, ViewState};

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
    /// Far lights merged in the light tree, each pixel within [`fast_fraction`] of its own lux
    /// (`[render] tolerance`); off, exact to `cull_lux`.
    pub fast: bool,
}

/// The relative tolerance the viewer's "merge far lights" switch turns on: the scene's
/// `[render] tolerance` where it sets one, else the default 2 % (below the eye's contrast
/// threshold; the numbers one signs off come from `gonio calc`, which is exact).
pub fn fast_fraction(scene_tolerance: f64) -> f64 {
    if scene_tolerance > 0.0 {
        scene_tolerance
    } else {
        gonio_render::DEFAULT_TOLERANCE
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
    /// The Fill button's search.
    pub fill: FillPanel,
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
    /// Fill this field array (`None`: the selected light's, else the first field) to the grid
    /// chosen: the fewest rows × columns that meet its requirements.
    Fill(Option<usize>),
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
                egui::ScrollArea::vertical().show(ui, |ui| panel::panel(ui, m, &mut out));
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The "merge far lights" switch keeps a scene's own tolerance and gives the 2 % to
    /// a scene that asks for exact lists (tolerance 0).
    #[test]
    fn the_merge_switch_takes_the_scenes_tolerance_or_two_percent() {
        assert_eq!(fast_fraction(0.0), 0.02);
        assert_eq!(fast_fraction(0.05), 0.05);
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
}
