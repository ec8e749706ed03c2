//! The panel's small drawings: a light's colour swatch, a drag field per axis of a vector, the
//! polar diagram and the false-colour legend.

use egui::{Color32, Pos2, Sense, Stroke, Vec2};
use gonio_render::false_colour::{Scale, format_lux};

use crate::polar::PolarCurves;

pub(super) fn swatch(cct: Option<f64>) -> Color32 {
    let w = cct.map_or([1.0f32; 3], gonio_render::white);
    let m = w.iter().copied().fold(f32::MIN, f32::max).max(1e-6);
    let c = w.map(|v| (v / m).clamp(0.0, 1.0));
    Color32::from(egui::Rgba::from_rgb(c[0], c[1], c[2]))
}

pub(super) fn vec3_drag(ui: &mut egui::Ui, v: &mut [f64; 3], speed: f64, suffix: &str) -> bool {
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

pub(super) fn legend(ui: &mut egui::Ui, scale: &Scale) {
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
