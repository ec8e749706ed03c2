//! How the calculation grids look in the viewer: the panel's figures per grid (Ē, Emin, U0,
//! PASS/FAIL against the scene's requirements) and the grids drawn over the 3D view, each cell
//! in the false colour of its value with the grid's outline and name; beside them the glare at
//! each `[[observer]]` (UGR, PASS/FAIL against `max_ugr`), its eye and line of sight drawn in
//! the view.
//!
//! The overlay is drawn by egui over the rendered picture, projected with the same camera
//! model, so it costs no 3D frame and is never hidden by the geometry it sits on (a work plane
//! at desk height lies inside the desks).

use egui::{Color32, Pos2, Rect, Stroke};
use glam::{DVec3, Vec4};
use gonio_calc::observers::Rated;
use gonio_calc::{Grid, GridResult};
use gonio_render::false_colour::{FalseColour, Scale, format_lux};
use gonio_render::{Camera, NEAR_M};
use gonio_scene::desc::ObserverDesc;

/// The grids of the scene and their latest results.
#[derive(Debug, Default)]
pub struct GridsPanel {
    /// The scene's `[[grid]]` surfaces, in file order (empty: no grid section is shown).
    pub grids: Vec<Grid>,
    /// The latest results, one per grid, once the first computation is done.
    pub results: Option<Vec<GridResult>>,
    /// The scene's `[[observer]]`s, in file order (empty: no glare section is shown).
    pub observers: Vec<ObserverDesc>,
    /// Their latest ratings, computed with the grids.
    pub ratings: Option<Vec<Rated>>,
    /// A newer computation is running: the figures shown are one edit old.
    pub pending: bool,
    /// How long the latest computation took, ms.
    pub compute_ms: f64,
    /// From the edit to its results, ms.
    pub latency_ms: f64,
    /// Whether the latest results include the interreflections.
    pub interreflections: bool,
    /// Draw the grids over the 3D view.
    pub show: bool,
}

const PASS: Color32 = Color32::from_rgb(140, 220, 140);
const FAIL: Color32 = Color32::from_rgb(255, 110, 90);

/// One grid's figures as the panel writes them.
pub fn summary(grid: &Grid, r: &GridResult) -> String {
    let s = &r.stats;
    let u0 = s.u0.map_or("—".to_string(), |u| format!("{u:.2}"));
    let mut line = format!("Ē {:.1} lx · Emin {:.1} lx · U0 {u0}", s.e_avg, s.e_min);
    let mut req = Vec::new();
    if let Some(e) = grid.required_lux {
        req.push(format!("Ē ≥ {}", format_lux(e)));
    }
    if let Some(u) = grid.required_u0 {
        req.push(format!("U0 ≥ {u}"));
    }
    if !req.is_empty() {
        line += &format!(" (required {})", req.join(", "));
    }
    line
}

/// One observer's figures as the panel writes them: the UGR (as `gonio calc` prints it), the
/// limit, and how many luminaires it counts.
pub fn observer_summary(o: &Rated) -> String {
    let limit = o
        .desc
        .max_ugr
        .map_or(String::new(), |m| format!(" (required ≤ {m})"));
    let n = o.result.terms.len();
    format!(
        "UGR {}{limit} · {n} luminaire{} counted",
        o.ugr_text(),
        if n == 1 { "" } else { "s" }
    )
}

/// The panel's glare section: one block per observer.
fn observers_panel(ui: &mut egui::Ui, p: &GridsPanel) {
    if p.observers.is_empty() {
        return;
    }
    ui.separator();
    ui.strong(format!(
        "Glare at observers ({}), CIE 117",
        p.observers.len()
    ));
    let Some(ratings) = &p.ratings else {
        ui.label("computing…");
        return;
    };
    for o in ratings {
        ui.horizontal(|ui| {
            ui.label(&o.desc.name);
            verdict(ui, o.pass());
        });
        ui.small(observer_summary(o));
    }
}

/// PASS or FAIL in colour, or nothing without a requirement.
fn verdict(ui: &mut egui::Ui, pass: Option<bool>) {
    match pass {
        Some(true) => ui.colored_label(PASS, "PASS"),
        Some(false) => ui.colored_label(FAIL, "FAIL"),
        None => ui.label(""),
    };
}

/// The panel's sections: one block per grid with the overlay switch, then the observers.
pub fn panel(ui: &mut egui::Ui, p: &mut GridsPanel) {
    grids_panel(ui, p);
    observers_panel(ui, p);
}

/// The grids' section: one block per grid, and the overlay switch.
fn grids_panel(ui: &mut egui::Ui, p: &mut GridsPanel) {
    if p.grids.is_empty() {
        return;
    }
    ui.separator();
    ui.horizontal(|ui| {
        ui.strong(format!("Calculation grids ({})", p.grids.len()));
        ui.checkbox(&mut p.show, "show in view");
    });
    match &p.results {
        None => {
            ui.label("computing…");
        }
        Some(results) => {
            for (g, r) in p.grids.iter().zip(results) {
                ui.horizontal(|ui| {
                    ui.label(format!("{} ({} points)", g.name, r.lux.len()));
                    verdict(ui, r.pass);
                });
                ui.small(summary(g, r));
            }
            let state = if p.pending {
                "updating…".to_string()
            } else {
                format!(
                    "computed in {:.0} ms ({:.0} ms after the edit)",
                    p.compute_ms, p.latency_ms
                )
            };
            ui.small(format!(
                "maintained, {}, exact shadows · {state}",
                light_of(p)
            ));
        }
    }
}

/// What light the panel's figures hold.
pub fn light_of(p: &GridsPanel) -> &'static str {
    if p.interreflections {
        "direct light and interreflections"
    } else {
        "direct light only"
    }
}

/// The false-colour scale of one grid: its maximum rounded up to 1-2-5 at the top.
pub fn scale_of(r: &GridResult) -> Scale {
    FalseColour::default().scale_for_max(r.stats.e_max)
}

/// Where a world point lands in `rect` (the viewport, points), or `None` behind the camera.
pub fn project(view_proj: &glam::Mat4, rect: Rect, p: DVec3) -> Option<Pos2> {
    let c = *view_proj * Vec4::new(p.x as f32, p.y as f32, p.z as f32, 1.0);
    if c.w <= NEAR_M as f32 {
        return None;
    }
    let (x, y) = (c.x / c.w, c.y / c.w);
    Some(Pos2::new(
        rect.left() + (x * 0.5 + 0.5) * rect.width(),
        rect.top() + (0.5 - y * 0.5) * rect.height(),
    ))
}

/// Draws every grid with results over the 3D view in `rect`, seen by `camera`, and each
/// observer's eye with its line of sight (half a metre of it).
pub fn overlay(painter: &egui::Painter, rect: Rect, camera: &Camera, p: &GridsPanel) {
    if !p.show {
        return;
    }
    let w = rect.width().max(1.0).round() as u32;
    let h = rect.height().max(1.0).round() as u32;
    let vp = camera.view_proj(w, h);
    let at = |q: DVec3| project(&vp, rect, q);
    let painter = painter.with_clip_rect(rect);
    for (k, o) in p.observers.iter().enumerate() {
        let eye = DVec3::from(o.position);
        let (Some(e), Some(t)) = (at(eye), at(eye + DVec3::from(o.direction) * 0.5)) else {
            continue;
        };
        let pass = p
            .ratings
            .as_ref()
            .and_then(|r| r.get(k))
            .and_then(Rated::pass);
        let colour = match pass {
            Some(true) => PASS,
            Some(false) => FAIL,
            None => Color32::WHITE,
        };
        painter.circle_stroke(e, 5.0, Stroke::new(2.0, colour));
        painter.arrow(e, t - e, Stroke::new(1.5, colour));
        painter.text(
            e + egui::vec2(7.0, -7.0),
            egui::Align2::LEFT_BOTTOM,
            &o.name,
            egui::FontId::proportional(13.0),
            colour,
        );
    }
    let Some(results) = p.results.as_ref() else {
        return;
    };
    for (g, r) in p.grids.iter().zip(results) {
        let scale = scale_of(r);
        let (o, u, v) = (DVec3::from(g.origin), DVec3::from(g.u), DVec3::from(g.v));
        let (du, dv) = (u / g.nx as f64 / 2.0, v / g.ny as f64 / 2.0);
        for (q, &lux) in r.points.iter().zip(&r.lux) {
            let c = DVec3::from(*q);
            let corners = [c - du - dv, c + du - dv, c + du + dv, c - du + dv].map(at);
            let Some(pts) = corners.into_iter().collect::<Option<Vec<Pos2>>>() else {
                continue;
            };
            let k = scale.band_of(lux).map_or(0, |b| b as usize + 1);
            let [r8, g8, b8] = scale.colour_srgb8(k);
            painter.add(egui::Shape::convex_polygon(
                pts,
                Color32::from_rgba_unmultiplied(r8, g8, b8, 170),
                Stroke::NONE,
            ));
        }
        let outline: Option<Vec<Pos2>> = [o, o + u, o + u + v, o + v].into_iter().map(at).collect();
        if let Some(pts) = outline {
            let label_at = pts[0];
            painter.add(egui::Shape::closed_line(
                pts,
                Stroke::new(1.5, Color32::WHITE),
            ));
            painter.text(
                label_at,
                egui::Align2::LEFT_BOTTOM,
                &g.name,
                egui::FontId::proportional(13.0),
                Color32::WHITE,
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_point_looked_at_lands_in_the_middle_and_one_beside_it_to_the_right() {
        let camera = Camera {
            position: [0.0, 0.0, 5.0],
            look_at: [0.0, 0.0, 0.0],
            up: [0.0, 1.0, 0.0],
            fov_y: 90f64.to_radians(),
        };
        let rect = Rect::from_min_size(Pos2::new(100.0, 50.0), egui::vec2(200.0, 100.0));
        let vp = camera.view_proj(200, 100);
        let centre = project(&vp, rect, DVec3::ZERO).unwrap();
        assert!(
            (centre - Pos2::new(200.0, 100.0)).length() < 1e-3,
            "{centre:?}"
        );
        // fov 90°: at distance 5 the half-height is 5 m, so y = 5 is the top edge and
        // x = 5 (aspect 2) a quarter of the width right of the centre.
        let top = project(&vp, rect, DVec3::new(0.0, 5.0, 0.0)).unwrap();
        assert!((top.y - 50.0).abs() < 1e-3, "{top:?}");
        let right = project(&vp, rect, DVec3::new(5.0, 0.0, 0.0)).unwrap();
        assert!((right.x - 250.0).abs() < 1e-3, "{right:?}");
        // Behind the camera: nothing.
        assert!(project(&vp, rect, DVec3::new(0.0, 0.0, 6.0)).is_none());
    }
}
