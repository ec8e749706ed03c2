//! What `gonio preview` tells about the painted distribution after each save: flux, peak and
//! its direction, beam and field angles in both main planes, downward share, each with its
//! change from the previous save; and what the pointer over the LDT image points at.
//!
//! The numbers are [`gonio_ldt::figures::Figures`], the very ones `gonio info` prints for the
//! file, so the panel and the command line never disagree. Plain data, tested without a window.

use gonio_ldt::figures::Figures;
use gonio_render::ldt::Ldt;

/// The newest figures and those of the save before.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PanelFigures {
    /// The distribution on screen.
    pub now: Figures,
    /// The one before the latest save, if there was a save.
    pub before: Option<Figures>,
}

/// One line of the panel: what, the value, and the change from the previous save.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// The figure's name.
    pub name: &'static str,
    /// Its value with units.
    pub value: String,
    /// `+12.0 %`, `−3.5°`, or empty when unchanged or on the first load.
    pub change: String,
}

impl PanelFigures {
    /// The figures of the first load.
    pub fn new(ldt: &Ldt) -> PanelFigures {
        PanelFigures {
            now: Figures::of(ldt),
            before: None,
        }
    }

    /// Takes in a save: the figures on screen become the previous ones.
    pub fn saved(&mut self, ldt: &Ldt) {
        self.before = Some(self.now);
        self.now = Figures::of(ldt);
    }

    /// The panel's lines.
    pub fn lines(&self) -> Vec<Line> {
        let (f, b) = (&self.now, self.before.as_ref());
        let pct = |now: f64, was: Option<f64>| match was {
            Some(w) if w > 0.0 && (now - w).abs() > 1e-9 * w => {
                format!("{:+.1} %", 100.0 * (now / w - 1.0))
            }
            _ => String::new(),
        };
        let deg = |now: f64, was: Option<f64>| match was {
            Some(w) if (now - w).abs() >= 0.05 => format!("{:+.1}°", now - w),
            _ => String::new(),
        };
        let pair = |p: (f64, f64)| format!("{:.1}° / {:.1}°", p.0, p.1);
        let pair_change = |now: (f64, f64), was: Option<(f64, f64)>| {
            let a = deg(now.0, was.map(|w| w.0));
            let c = deg(now.1, was.map(|w| w.1));
            if a.is_empty() && c.is_empty() {
                String::new()
            } else {
                format!("{} / {}", or_zero(a), or_zero(c))
            }
        };
        vec![
            Line {
                name: "flux",
                value: format!("{:.1} lm", f.flux_lm),
                change: pct(f.flux_lm, b.map(|b| b.flux_lm)),
            },
            Line {
                name: "peak",
                value: format!(
                    "{:.1} cd at θ {:.1}°, φ {:.1}°",
                    f.peak_cd, f.peak_deg.0, f.peak_deg.1
                ),
                change: pct(f.peak_cd, b.map(|b| b.peak_cd)),
            },
            Line {
                name: "beam C0 / C90",
                value: pair(f.beam_deg),
                change: pair_change(f.beam_deg, b.map(|b| b.beam_deg)),
            },
            Line {
                name: "field C0 / C90",
                value: pair(f.field_deg),
                change: pair_change(f.field_deg, b.map(|b| b.field_deg)),
            },
            Line {
                name: "downward",
                value: f
                    .downward
                    .map_or("-".into(), |d| format!("{:.1} %", 100.0 * d)),
                change: match (f.downward, b.and_then(|b| b.downward)) {
                    (Some(d), Some(w)) if (d - w).abs() >= 0.0005 => {
                        format!("{:+.1} pt", 100.0 * (d - w))
                    }
                    _ => String::new(),
                },
            },
        ]
    }

    /// The figures as one line for the log after a save: `flux 1527.0 lm; peak …`.
    pub fn log_line(&self) -> String {
        self.lines()
            .iter()
            .map(|l| {
                if l.change.is_empty() {
                    format!("{} {}", l.name, l.value)
                } else {
                    format!("{} {} ({})", l.name, l.value, l.change)
                }
            })
            .collect::<Vec<_>>()
            .join("; ")
    }
}

fn or_zero(s: String) -> String {
    if s.is_empty() { "±0.0°".into() } else { s }
}

/// What the pointer at `(u, v)` over the LDT image (0..1 from its top-left) points at:
/// θ and φ in degrees and the intensity in candela, or `None` outside the disc.
pub fn probe(ldt: &Ldt, u: f64, v: f64) -> Option<(f64, f64, f64)> {
    let (theta, phi) = gonio_ldt::angles_from_st(u, v);
    (theta <= std::f64::consts::PI).then(|| {
        (
            theta.to_degrees(),
            phi.to_degrees().rem_euclid(360.0),
            ldt.intensity_angles(theta, phi),
        )
    })
}

/// Side of the LDT image in the panel, points.
const IMAGE_SIDE: f32 = 200.0;

/// The guide layer (`gonio_ldt::guide`) at the panel's image size, as a texture.
pub fn guide_texture(ctx: &egui::Context) -> Option<egui::TextureHandle> {
    let g = gonio_ldt::guide::Guide::new(256).ok()?;
    let n = g.size() as usize;
    let img = egui::ColorImage::from_rgba_unmultiplied([n, n], g.rgba());
    Some(ctx.load_texture("ldt-guide", img, egui::TextureOptions::LINEAR))
}

/// The preview's LDT image `img` (with `guide` over it when asked), the pointer's θ, φ and
/// candela under it (read from `ldt`, the LDT shown), and the `figures` of the latest save.
pub fn panel(
    ui: &mut egui::Ui,
    img: &egui::TextureHandle,
    guide: Option<&egui::TextureHandle>,
    ldt: Option<&Ldt>,
    figures: Option<&PanelFigures>,
) {
    let resp = ui.add(
        egui::Image::new((img.id(), egui::Vec2::splat(IMAGE_SIDE))).sense(egui::Sense::hover()),
    );
    if let Some(g) = guide {
        let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        ui.painter()
            .image(g.id(), resp.rect, uv, egui::Color32::WHITE);
    }
    let pointed = resp.hover_pos().zip(ldt).and_then(|(pos, ldt)| {
        let r = resp.rect;
        let (u, v) = (
            (pos.x - r.left()) / r.width(),
            (pos.y - r.top()) / r.height(),
        );
        probe(ldt, f64::from(u), f64::from(v))
    });
    ui.label(match pointed {
        Some((t, ph, cd)) => format!("pointer: θ {t:.1}°, φ {ph:.1}°, {cd:.1} cd"),
        None => "pointer: over the image for θ, φ, cd".into(),
    });
    if let Some(f) = figures {
        egui::Grid::new("preview-figures")
            .num_columns(3)
            .show(ui, |ui| {
                for l in f.lines() {
                    ui.label(l.name);
                    ui.label(l.value);
                    ui.weak(l.change);
                    ui.end_row();
                }
            });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gonio_render::ldt::BakeOptions;

    fn disc(half_deg: f64, cd: f64) -> Ldt {
        let edge = half_deg.to_radians();
        Ldt::bake_fn(
            |t, _| if t < edge { cd } else { 0.0 },
            &BakeOptions {
                size: 256,
                samples: 2,
                source: None,
            },
        )
    }

    #[test]
    fn a_save_shows_the_change_from_the_one_before() {
        let mut p = PanelFigures::new(&disc(20.0, 1000.0));
        assert!(p.lines().iter().all(|l| l.change.is_empty()));
        // Twice the candela: flux and peak +100 %, the angles unchanged.
        p.saved(&disc(20.0, 2000.0));
        let l = p.lines();
        assert_eq!(l[0].change, "+100.0 %");
        assert_eq!(l[1].change, "+100.0 %");
        assert_eq!(l[2].change, "");
        // A wider disc: the beam grows by about 20° in both planes.
        p.saved(&disc(30.0, 2000.0));
        let l = p.lines();
        assert!(
            l[2].change.starts_with("+2") || l[2].change.starts_with("+1"),
            "{}",
            l[2].change
        );
        // Flux of a flat disc: cd · 2π(1 − cos α).
        let by_hand = 2000.0 * 2.0 * std::f64::consts::PI * (1.0 - 30f64.to_radians().cos());
        assert!(
            (p.now.flux_lm / by_hand - 1.0).abs() < 0.02,
            "{}",
            p.now.flux_lm
        );
        assert!(p.log_line().starts_with("flux "), "{}", p.log_line());
    }

    #[test]
    fn the_pointer_reads_angles_and_candela_by_the_layout() {
        let ldt = disc(20.0, 1000.0);
        // The centre is the axis; a quarter of the way right of it is θ = 90°, φ = 0.
        let (t, _, cd) = probe(&ldt, 0.5, 0.5).unwrap();
        assert!(t < 1e-9 && (cd - 1000.0).abs() < 1.0);
        let (t, p, cd) = probe(&ldt, 0.75, 0.5).unwrap();
        assert!((t - 90.0).abs() < 1e-9 && p.abs() < 1e-9 && cd == 0.0);
        // Straight up from the centre is φ = 90°.
        let (_, p, _) = probe(&ldt, 0.5, 0.4).unwrap();
        assert!((p - 90.0).abs() < 1e-9);
        assert!(
            probe(&ldt, 0.02, 0.02).is_none(),
            "a corner is outside the disc"
        );
    }
}
