//! The two figures of the sheet, as SVG: gonio-ldt's polar candela diagram (C0–C180 and
//! C90–C270, as manufacturers print it) and a linear (Cartesian) plot of the four main
//! half-planes C0, C90, C180 and C270, candela over γ from 0° (nadir) to 180°.

use crate::Luminaire;
use gonio_canvas::nice_step;
use gonio_canvas::svg::{escape, hex, points};
use gonio_ldt::diagram::{C0_COLOUR, C90_COLOUR, Diagram, format_cd};
use std::fmt::Write as _;

/// Side of the polar diagram, pixels.
pub const POLAR_SIZE: u32 = 420;
/// Width and height of the linear plot, pixels.
pub const LINEAR_SIZE: (u32, u32) = (560, 420);

/// Both figures, SVG documents.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Figures {
    /// The polar diagram.
    pub polar_svg: String,
    /// The linear plot.
    pub linear_svg: String,
}

impl Figures {
    /// The figures of a luminaire, titled `title`.
    pub fn new(lum: &Luminaire, title: &str) -> Figures {
        let d = &lum.distribution;
        Figures {
            polar_svg: polar(lum, title).to_svg(),
            linear_svg: linear(|t, p| d.intensity(t, p)),
        }
    }
}

/// The sheet's polar diagram of a luminaire, titled `title`, before it is written as SVG (its
/// laid-out label boxes are [`Diagram::label_boxes`]).
pub fn polar(lum: &Luminaire, title: &str) -> Diagram {
    let d = &lum.distribution;
    Diagram::polar(|t, p| d.intensity(t, p), POLAR_SIZE, title)
}

/// The linear plot of `intensity(θ, φ)` (radians, candela).
pub fn linear(intensity: impl Fn(f64, f64) -> f64) -> String {
    let (w, h) = (f64::from(LINEAR_SIZE.0), f64::from(LINEAR_SIZE.1));
    let (left, right, top, bottom) = (70.0, 20.0, 30.0, 50.0);
    let (pw, ph) = (w - left - right, h - top - bottom);
    // (plane in degrees, colour, dash): C180/C270 dashed in their partner's colour.
    let planes = [
        (0.0, C0_COLOUR, 0.0),
        (180.0, C0_COLOUR, 6.0),
        (90.0, C90_COLOUR, 0.0),
        (270.0, C90_COLOUR, 6.0),
    ];
    let steps = 360;
    let curves: Vec<Vec<(f64, f64)>> = planes
        .iter()
        .map(|&(c, _, _): &(f64, _, f64)| {
            (0..=steps)
                .map(|k| {
                    let g = 180.0 * f64::from(k) / f64::from(steps);
                    (g, intensity(g.to_radians(), c.to_radians()))
                })
                .collect()
        })
        .collect();
    let peak = curves
        .iter()
        .flatten()
        .map(|p| p.1)
        .fold(0.0, f64::max)
        .max(1e-9);
    let step = nice_step(peak);
    let top_value = (peak / step).ceil() * step;
    let px = |g: f64| left + pw * g / 180.0;
    let py = |v: f64| top + ph * (1.0 - v / top_value);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="13">"#
    );
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let grid = hex([200, 200, 200]);
    let label = hex([90, 90, 90]);
    let mut v = 0.0;
    while v <= top_value * (1.0 + 1e-9) {
        let y = py(v);
        let _ = writeln!(
            s,
            r#"<line x1="{left:.2}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="{grid}"/><text x="{:.2}" y="{:.2}" text-anchor="end" fill="{label}">{}</text>"#,
            left + pw,
            left - 6.0,
            y + 4.0,
            escape(&format_cd(v))
        );
        v += step;
    }
    for g in (0..=180).step_by(30) {
        let x = px(f64::from(g));
        let _ = writeln!(
            s,
            r#"<line x1="{x:.2}" y1="{top:.2}" x2="{x:.2}" y2="{:.2}" stroke="{grid}"/><text x="{x:.2}" y="{:.2}" text-anchor="middle" fill="{label}">{g}°</text>"#,
            top + ph,
            top + ph + 18.0
        );
    }
    for (curve, &(c, colour, dash)) in curves.iter().zip(&planes) {
        let pts: Vec<(f64, f64)> = curve.iter().map(|&(g, v)| (px(g), py(v))).collect();
        let dash = if dash > 0.0 {
            format!(r#" stroke-dasharray="{dash} {}""#, dash * 0.6)
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="2"{dash}><title>C{c}</title></polyline>"#,
            points(&pts),
            hex(colour)
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{:.2}" y="{:.2}" text-anchor="middle" fill="{label}">γ from nadir — C0 and C90 solid, C180 and C270 dashed</text>"#,
        left + pw / 2.0,
        h - 10.0
    );
    let _ = writeln!(s, r#"<text x="{left:.2}" y="18" fill="{label}">cd</text>"#);
    s.push_str("</svg>\n");
    s
}

/// Both figures side by side as one SVG page (`gonio report -o sheet.svg`).
pub fn figures_svg(f: &Figures) -> String {
    let (pw, lw, lh) = (POLAR_SIZE, LINEAR_SIZE.0, LINEAR_SIZE.1);
    let (w, h) = (pw + lw, pw.max(lh));
    let nested = |svg: &str, x: u32| {
        svg.replacen(
            r#"<svg xmlns="http://www.w3.org/2000/svg" "#,
            &format!(r#"<svg x="{x}" y="0" "#),
            1,
        )
    };
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n{}{}</svg>\n",
        nested(&f.polar_svg, 0),
        nested(&f.linear_svg, pw)
    )
}
