//! The polar candela diagram of `ies2ldt --diagram`: the C0–C180 and C90–C270 curves in candela
//! with labelled rings, as manufacturers print them (nadir down, C0 and C90 on the right).
//!
//! The drawing is built once as a list of shapes in pixel coordinates, then written either as
//! SVG (a few lines of text per shape, the viewer's own sans-serif font) or rasterised into a PNG
//! with `gonio-canvas` (antialiased strokes, TrueType text in its bundled Ubuntu Light face), so
//! no font files or plotting crates are needed.

use std::f64::consts::PI;
use std::fmt::Write as _;

use gonio_canvas::svg::{self, hex};
use gonio_canvas::{Align, Canvas, Format, TextStyle, VAlign};

/// A colour, 8-bit sRGB.
pub type Rgb = [u8; 3];

/// Em size of the PNG's labels, pixels: the layout's label offsets (a few pixels from their
/// ring or spoke) are made for text of about the SVG's 13 px; Ubuntu Light reads best a little
/// larger.
const PNG_TEXT_SIZE: f32 = 15.0;

const GRID: Rgb = [200, 200, 200];
const LABEL: Rgb = [90, 90, 90];
/// The C0–C180 curve.
pub const C0_COLOUR: Rgb = [200, 30, 30];
/// The C90–C270 curve.
pub const C90_COLOUR: Rgb = [30, 70, 200];

/// One shape of the diagram, in pixels (y down).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A circle outline.
    Circle {
        /// Centre.
        c: (f64, f64),
        /// Radius.
        r: f64,
        /// Stroke colour.
        colour: Rgb,
    },
    /// An open or closed line through points.
    Path {
        /// The points.
        points: Vec<(f64, f64)>,
        /// Stroke colour.
        colour: Rgb,
        /// Stroke width.
        width: f64,
        /// Dash length (0 = solid).
        dash: f64,
    },
    /// A text label.
    Text(Label),
}

/// A text label of a [`Shape::Text`].
#[derive(Debug, Clone, PartialEq)]
pub struct Label {
    /// Anchor point: the left, centre or right of the baseline, as `align` says.
    pub at: (f64, f64),
    /// The text.
    pub text: String,
    /// Where the text runs from the anchor.
    pub align: Align,
    /// Colour.
    pub colour: Rgb,
}

/// A finished diagram: its size and shapes.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagram {
    /// Width and height in pixels.
    pub size: u32,
    /// The centre of the polar plot (the light).
    pub centre: (f64, f64),
    /// Pixel radius of the outermost ring.
    pub radius: f64,
    /// Candela of the outermost ring.
    pub ring_max: f64,
    /// Everything to draw, in order.
    pub shapes: Vec<Shape>,
}

/// Candela with thousands grouped by a space, no needless decimals.
pub fn format_cd(v: f64) -> String {
    if v >= 1000.0 || v.fract() == 0.0 {
        let s = format!("{}", v.round() as i64);
        let mut out = String::new();
        for (k, ch) in s.chars().enumerate() {
            if k > 0 && (s.len() - k) % 3 == 0 {
                out.push(' ');
            }
            out.push(ch);
        }
        out
    } else {
        let s = format!("{v:.2}");
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    }
}

impl Diagram {
    /// Draws the diagram of `intensity(θ, φ)` (radians, candela), `size` pixels square, titled
    /// `title` (e.g. the file name).
    pub fn polar(intensity: impl Fn(f64, f64) -> f64, size: u32, title: &str) -> Diagram {
        let sz = f64::from(size);
        let centre = (sz / 2.0, sz * 0.49);
        let radius = sz * 0.36;
        let steps = 360;
        // Sample both planes first: the largest value sets the rings.
        let plane = |phi_right: f64| -> Vec<(f64, f64)> {
            (0..=2 * steps)
                .map(|k| {
                    // k in 0..=steps walks the right half from nadir to zenith, then the left
                    // half back down, so the closed curve is one path.
                    let (theta, phi) = if k <= steps {
                        (PI * f64::from(k) / f64::from(steps), phi_right)
                    } else {
                        (
                            PI * f64::from(2 * steps - k) / f64::from(steps),
                            phi_right + PI,
                        )
                    };
                    let side = if k <= steps { 1.0 } else { -1.0 };
                    (side * theta, intensity(theta, phi).max(0.0))
                })
                .collect()
        };
        let c0 = plane(0.0);
        let c90 = plane(PI / 2.0);
        let max = c0.iter().chain(&c90).map(|p| p.1).fold(0.0, f64::max);
        let step = gonio_canvas::nice_step(max);
        let rings = (max / step).ceil().max(1.0) as u32;
        let ring_max = step * f64::from(rings);
        let mut d = Diagram {
            size,
            centre,
            radius,
            ring_max,
            shapes: Vec::new(),
        };
        for k in 1..=rings {
            d.shapes.push(Shape::Circle {
                c: centre,
                r: radius * f64::from(k) / f64::from(rings),
                colour: GRID,
            });
        }
        for deg in (0..360).step_by(30) {
            let a = f64::from(deg).to_radians();
            d.shapes.push(Shape::Path {
                points: vec![centre, d.at(a, ring_max)],
                colour: GRID,
                width: 1.0,
                dash: 0.0,
            });
        }
        // Angle labels outside the outer ring: 0° at the bottom, 180° at the top, both sides.
        for deg in (0..=180).step_by(30) {
            for side in [1.0, -1.0] {
                if side < 0.0 && (deg == 0 || deg == 180) {
                    continue;
                }
                let a = side * f64::from(deg).to_radians();
                let (x, y) = d.at(a, ring_max * 1.09);
                let align = if deg == 0 || deg == 180 {
                    Align::Centre
                } else if side > 0.0 {
                    Align::Left
                } else {
                    Align::Right
                };
                d.shapes.push(Shape::Text(Label {
                    at: (x, y + 5.0),
                    text: format!("{deg}°"),
                    align,
                    colour: LABEL,
                }));
            }
        }
        for k in 1..=rings {
            let v = step * f64::from(k);
            let (x, y) = d.at(PI, v);
            d.shapes.push(Shape::Text(Label {
                at: (x + 4.0, y + 14.0),
                text: format!("{} cd", format_cd(v)),
                align: Align::Left,
                colour: LABEL,
            }));
        }
        for (points, colour, dash) in [(&c0, C0_COLOUR, 0.0), (&c90, C90_COLOUR, 8.0)] {
            let pts = points.iter().map(|&(a, v)| d.at(a, v)).collect();
            d.shapes.push(Shape::Path {
                points: pts,
                colour,
                width: 2.0,
                dash,
            });
        }
        // Legend and title.
        let y0 = sz - 0.03 * sz;
        for (k, (label, colour, dash)) in
            [("C0-C180", C0_COLOUR, 0.0), ("C90-C270", C90_COLOUR, 8.0)]
                .into_iter()
                .enumerate()
        {
            let x = 0.06 * sz + k as f64 * 0.3 * sz;
            d.shapes.push(Shape::Path {
                points: vec![(x, y0 - 5.0), (x + 40.0, y0 - 5.0)],
                colour,
                width: 2.0,
                dash,
            });
            d.shapes.push(Shape::Text(Label {
                at: (x + 48.0, y0),
                text: label.to_owned(),
                align: Align::Left,
                colour: LABEL,
            }));
        }
        d.shapes.push(Shape::Text(Label {
            at: (sz - 0.04 * sz, y0),
            text: format!("max {} cd", format_cd(max)),
            align: Align::Right,
            colour: LABEL,
        }));
        d.shapes.push(Shape::Text(Label {
            at: (sz / 2.0, 0.05 * sz),
            text: title.to_owned(),
            align: Align::Centre,
            colour: [0, 0, 0],
        }));
        d
    }

    /// The pixel position of intensity `v` at signed angle `a` from nadir (positive: right).
    pub fn at(&self, a: f64, v: f64) -> (f64, f64) {
        let r = self.radius * v / self.ring_max;
        (self.centre.0 + r * a.sin(), self.centre.1 + r * a.cos())
    }

    /// The diagram as an SVG document.
    pub fn to_svg(&self) -> String {
        let mut s = String::new();
        let n = self.size;
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{n}" height="{n}" viewBox="0 0 {n} {n}" font-family="sans-serif" font-size="13">"#
        );
        let _ = writeln!(s, r#"<rect width="{n}" height="{n}" fill="white"/>"#);
        for shape in &self.shapes {
            match shape {
                Shape::Circle { c, r, colour } => {
                    let _ = writeln!(
                        s,
                        r#"<circle cx="{:.2}" cy="{:.2}" r="{:.2}" fill="none" stroke="{}"/>"#,
                        c.0,
                        c.1,
                        r,
                        hex(*colour)
                    );
                }
                Shape::Path {
                    points,
                    colour,
                    width,
                    dash,
                } => {
                    let dash = if *dash > 0.0 {
                        format!(r#" stroke-dasharray="{dash} {}""#, dash * 0.6)
                    } else {
                        String::new()
                    };
                    let _ = writeln!(
                        s,
                        r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="{width}"{dash}/>"#,
                        svg::points(points),
                        hex(*colour)
                    );
                }
                Shape::Text(l) => {
                    let anchor = svg::anchor(l.align);
                    let _ = writeln!(
                        s,
                        r#"<text x="{:.2}" y="{:.2}" text-anchor="{anchor}" fill="{}">{}</text>"#,
                        l.at.0,
                        l.at.1,
                        hex(l.colour),
                        svg::escape(&l.text)
                    );
                }
            }
        }
        s.push_str("</svg>\n");
        s
    }

    /// The diagram rasterised as 8-bit RGB pixels (row-major, top row first).
    pub fn to_pixels(&self) -> Vec<u8> {
        let mut canvas = Canvas::new(self.size, self.size, Format::Rgb8, [255, 255, 255]);
        for shape in &self.shapes {
            match shape {
                Shape::Circle { c, r, colour } => {
                    let pts: Vec<(f64, f64)> = (0..=256)
                        .map(|k| {
                            let a = 2.0 * PI * f64::from(k) / 256.0;
                            (c.0 + r * a.cos(), c.1 + r * a.sin())
                        })
                        .collect();
                    canvas.polyline(&pts, 1.0, *colour);
                }
                // The same dash pattern as the SVG's: on `dash`, off 0.6 · `dash`.
                Shape::Path {
                    points,
                    colour,
                    width,
                    dash,
                } => canvas.dashed_polyline(points, *width, [*dash, dash * 0.6], *colour),
                Shape::Text(l) => {
                    let style =
                        TextStyle::new(PNG_TEXT_SIZE, l.colour).anchored(l.align, VAlign::Baseline);
                    canvas.text((l.at.0 as f32, l.at.1 as f32), &l.text, &style);
                }
            }
        }
        canvas.into_inner()
    }

    /// The diagram as a PNG file.
    pub fn to_png(&self) -> Result<Vec<u8>, crate::Error> {
        use image::ImageEncoder;
        let mut out = Vec::new();
        image::codecs::png::PngEncoder::new(&mut out)
            .write_image(
                &self.to_pixels(),
                self.size,
                self.size,
                image::ExtendedColorType::Rgb8,
            )
            .map_err(|e| crate::Error::Png(e.to_string()))?;
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn candela_labels_group_thousands_and_drop_needless_decimals() {
        assert_eq!(format_cd(12500.0), "12 500");
        assert_eq!(format_cd(250.0), "250");
        assert_eq!(format_cd(2.5), "2.5");
    }

    /// A lobe I = 1000·cos θ toward nadir, brighter toward φ = 0 than φ = 180°.
    fn lobe(theta: f64, phi: f64) -> f64 {
        1000.0 * theta.cos().max(0.0) * (0.75 + 0.25 * phi.cos())
    }

    #[test]
    fn curves_are_placed_in_candela_with_nadir_down_and_c0_right() {
        let d = Diagram::polar(lobe, 800, "lobe.ies");
        assert_eq!(d.ring_max, 1000.0);
        // The first red stroke is the curve (the legend's sample line comes later).
        let Some(Shape::Path { points, .. }) = d.shapes.iter().find(
            |s| matches!(s, Shape::Path { colour, width, .. } if *colour == C0_COLOUR && *width == 2.0),
        ) else {
            panic!("no C0 curve");
        };
        // Nadir: 1000 cd straight below the centre, on the outer ring.
        let p = points[0];
        assert!((p.0 - d.centre.0).abs() < 1e-9);
        assert!((p.1 - (d.centre.1 + d.radius)).abs() < 1e-9);
        // 60° on the C0 side (right): 1000·0.5 = 500 cd; on the C180 side (left) 0.5·0.5·1000.
        let right = points[120];
        let r = ((right.0 - d.centre.0).powi(2) + (right.1 - d.centre.1).powi(2)).sqrt();
        assert!(right.0 > d.centre.0 && (r / d.radius - 0.5).abs() < 1e-9);
        let left = points[720 - 120];
        let r = ((left.0 - d.centre.0).powi(2) + (left.1 - d.centre.1).powi(2)).sqrt();
        assert!(left.0 < d.centre.0 && (r / d.radius - 0.25).abs() < 1e-9);
    }

    #[test]
    fn svg_has_labelled_rings_and_both_curves() {
        let svg = Diagram::polar(lobe, 600, "a<b>.ies").to_svg();
        assert!(svg.starts_with("<svg"));
        assert!(svg.trim_end().ends_with("</svg>"));
        for label in [
            "200 cd",
            "1 000 cd",
            "30°",
            "C0-C180",
            "C90-C270",
            "a&lt;b&gt;.ies",
        ] {
            assert!(svg.contains(label), "missing {label}");
        }
        assert_eq!(svg.matches("<circle").count(), 5);
        assert!(svg.contains("stroke-dasharray"));
    }

    #[test]
    fn png_pixels_show_the_curves_where_the_model_puts_them() {
        let d = Diagram::polar(lobe, 400, "lobe");
        let px = d.to_pixels();
        let at = |p: (f64, f64)| {
            let i = (p.1 as usize * 400 + p.0 as usize) * 3;
            [px[i], px[i + 1], px[i + 2]]
        };
        // On the C0 curve at 30° right of nadir the pixel is red; the background is white.
        let on = at(d.at(30f64.to_radians(), lobe(30f64.to_radians(), 0.0)));
        assert!(on[0] > 150 && on[1] < 120 && on[2] < 120, "{on:?}");
        assert_eq!(at((3.0, 3.0)), [255, 255, 255]);
        let png = d.to_png().unwrap();
        assert!(png.starts_with(b"\x89PNG"));
    }

    #[test]
    fn png_draws_every_label_beside_its_anchor() {
        let d = Diagram::polar(lobe, 400, "lobe");
        let px = d.to_pixels();
        // Label ink is grey (90) or black, darker in every channel than the grid (200) and the
        // curves (one channel at 200): look for it just above each label's baseline, on the side
        // its anchor says the text runs.
        let dark = |x: i64, y: i64| {
            let i = (y as usize * 400 + x as usize) * 3;
            px[i..i + 3].iter().all(|&c| c < 150)
        };
        let mut labels = 0;
        for shape in &d.shapes {
            let Shape::Text(Label {
                at, align, text, ..
            }) = shape
            else {
                continue;
            };
            let (x, y) = (at.0.round() as i64, at.1.round() as i64);
            let xs = match align {
                Align::Left => x..x + 12,
                Align::Centre => x - 6..x + 6,
                Align::Right => x - 12..x,
            };
            let found = (y - 10..y).any(|y| xs.clone().any(|x| dark(x, y)));
            assert!(found, "no ink for {text:?} at {at:?}");
            // Nothing on the other side of a left- or right-anchored label's anchor.
            let beyond = match align {
                Align::Left => x - 8..x - 1,
                Align::Right => x + 2..x + 8,
                Align::Centre => 0..0,
            };
            assert!(
                !(y - 10..y).any(|y| beyond.clone().any(|x| dark(x, y))),
                "ink before the anchor of {text:?}"
            );
            labels += 1;
        }
        // 12 angle labels, 5 ring labels, 2 legend entries, the maximum and the title.
        assert_eq!(labels, 12 + 5 + 2 + 1 + 1);
    }
}
