//! The polar candela diagram of `ies2ldt --diagram`: the C0–C180 and C90–C270 curves in candela
//! with labelled rings, as manufacturers print them (nadir down, C0 and C90 on the right).
//!
//! The drawing is built once as a list of shapes in pixel coordinates, then written either as
//! SVG (a few lines of text per shape, the viewer's own sans-serif font) or rasterised into a PNG
//! with `gonio-canvas` (antialiased strokes, TrueType text in its bundled Ubuntu Light face), so
//! no font files or plotting crates are needed.
//!
//! The layout is made from the labels' measured boxes (gonio-canvas's Ubuntu Light at
//! [`text_size_for`] the size): the title (shortened in the middle to fit) on top, the legend
//! and the maximum below, flowing onto a second row where one is too narrow, the plot fitted
//! between them with its angle labels outside the outer ring and its ring labels inside it.
//! [`Diagram::label_boxes`] gives those boxes, which are the ones the PNG is drawn with
//! ([`Diagram::render`]); none overlaps another, at any size. The SVG's browser font may be a
//! little wider than Ubuntu Light: the gaps between labels are a third of the text size.

use std::f64::consts::PI;
use std::fmt::Write as _;

use gonio_canvas::svg::{self, hex};
use gonio_canvas::{Align, Canvas, Format, Rect, TextStyle, VAlign, fit_middle, layout, measure};

/// A colour, 8-bit sRGB.
pub type Rgb = [u8; 3];

/// Em size of the labels of a `size`-pixel diagram: 11 px on the contact sheet's 240 px tiles,
/// 13 px on the data sheet's 420 px, 15 px from 484 px up (`ies2ldt --diagram`'s 800 px).
pub fn text_size_for(size: u32) -> f32 {
    (0.031 * size as f32).clamp(11.0, 15.0)
}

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
    /// Em size of every label, pixels (the PNG's and the SVG's `font-size`).
    pub text_size: f32,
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
        let ts = text_size_for(size);
        let m = measure("", ts);
        let line = f64::from(m.height());
        // Between labels and from the edges: a third of the text size, at least 3 px.
        let gap = f64::from(ts / 3.0).max(3.0);
        // From the picture's edges: 2 % of its side, at least the gap.
        let edge = (0.02 * sz).max(gap);
        let style = |align| TextStyle::new(ts, LABEL).anchored(align, VAlign::Baseline);
        let width = |text: &str| f64::from(measure(text, ts).width);
        let mut labels: Vec<Label> = Vec::new();
        let mut placed: Vec<Rect> = Vec::new();
        let put = |labels: &mut Vec<Label>, placed: &mut Vec<Rect>, label: Label| {
            placed.push(layout(
                (label.at.0 as f32, label.at.1 as f32),
                &label.text,
                &style(label.align),
            ));
            labels.push(label);
        };

        // Title on top, shortened in the middle to the width.
        let mut top = edge;
        let title = fit_middle(title, ts, (sz - 2.0 * edge) as f32);
        if !title.is_empty() {
            put(
                &mut labels,
                &mut placed,
                Label {
                    at: (sz / 2.0, top + f64::from(m.ascent)),
                    text: title,
                    align: Align::Centre,
                    colour: [0, 0, 0],
                },
            );
            top += line + gap;
        }

        // Legend and maximum at the bottom: items flow left to right, onto a row above when the
        // next does not fit; the maximum is pushed to the right end of its row.
        let sample = 2.2 * f64::from(ts);
        let max_text = format!("max {} cd", format_cd(max));
        let items: Vec<(Option<(Rgb, f64)>, String)> = vec![
            (Some((C0_COLOUR, 0.0)), "C0–C180".to_owned()),
            (Some((C90_COLOUR, 8.0)), "C90–C270".to_owned()),
            (None, max_text),
        ];
        let item_width = |item: &(Option<(Rgb, f64)>, String)| {
            width(&item.1) + if item.0.is_some() { sample + gap } else { 0.0 }
        };
        let mut rows: Vec<Vec<usize>> = vec![Vec::new()];
        let mut used = 0.0;
        for (k, item) in items.iter().enumerate() {
            let w = item_width(item);
            let row = rows.last_mut().expect("a row");
            if !row.is_empty() && used + 2.0 * gap + w > sz - 2.0 * edge {
                rows.push(vec![k]);
                used = w;
            } else {
                used += if row.is_empty() { 0.0 } else { 2.0 * gap } + w;
                row.push(k);
            }
        }
        let bottom = sz - edge - rows.len() as f64 * line - (rows.len() - 1) as f64 * gap / 2.0;
        let mut legend_lines = Vec::new();
        for (r, row) in rows.iter().enumerate() {
            let baseline = bottom + r as f64 * (line + gap / 2.0) + f64::from(m.ascent);
            let mut x = edge;
            for &k in row {
                let (sample_style, text) = &items[k];
                match sample_style {
                    Some((colour, dash)) => {
                        // The sample line at the height of the text's middle.
                        let y = baseline - f64::from(m.ascent - m.descent) / 2.0;
                        legend_lines.push(Shape::Path {
                            points: vec![(x, y), (x + sample, y)],
                            colour: *colour,
                            width: 2.0,
                            dash: *dash,
                        });
                        put(
                            &mut labels,
                            &mut placed,
                            Label {
                                at: (x + sample + gap, baseline),
                                text: text.clone(),
                                align: Align::Left,
                                colour: LABEL,
                            },
                        );
                    }
                    None => put(
                        &mut labels,
                        &mut placed,
                        Label {
                            at: (sz - edge, baseline),
                            text: text.clone(),
                            align: Align::Right,
                            colour: LABEL,
                        },
                    ),
                }
                x += item_width(&items[k]) + 2.0 * gap;
            }
        }

        // The plot between them: room for the angle labels (a line above and below, the widest
        // label beside) outside the outer ring.
        let below = bottom - gap;
        let side = ["30°", "60°", "90°", "120°", "150°"]
            .iter()
            .map(|t| width(t))
            .fold(0.0, f64::max);
        let radius = ((below - top) / 2.0 - line - gap)
            .min(sz / 2.0 - edge - gap - side)
            .max(1.0);
        let centre = (sz / 2.0, (top + below) / 2.0);
        let mut d = Diagram {
            size,
            centre,
            radius,
            ring_max,
            text_size: ts,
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
        // Each box is pushed out along its direction until its nearest point is `gap` beyond
        // the ring.
        for deg in (0..=180).step_by(30) {
            for sign in [1.0, -1.0] {
                if sign < 0.0 && (deg == 0 || deg == 180) {
                    continue;
                }
                let a = sign * f64::from(deg).to_radians();
                let text = format!("{deg}°");
                let (hw, hh) = (width(&text) / 2.0, line / 2.0);
                let (ux, uy) = (a.sin(), a.cos());
                let mut t = radius + gap;
                let mut box_centre = (0.0, 0.0);
                for _ in 0..8 {
                    box_centre = (centre.0 + t * ux + ux * hw, centre.1 + t * uy + uy * hh);
                    // Distance from the plot's centre to the nearest point of the box.
                    let dx = ((box_centre.0 - centre.0).abs() - hw).max(0.0);
                    let dy = ((box_centre.1 - centre.1).abs() - hh).max(0.0);
                    let short = radius + gap - dx.hypot(dy);
                    if short <= 0.01 {
                        break;
                    }
                    t += short;
                }
                let baseline = box_centre.1 - hh + f64::from(m.ascent);
                put(
                    &mut labels,
                    &mut placed,
                    Label {
                        at: (box_centre.0, baseline),
                        text,
                        align: Align::Centre,
                        colour: LABEL,
                    },
                );
            }
        }
        // Ring labels beside the upward spoke, just below each ring, outermost first: right of
        // the spoke, else left of it where that would touch a label already placed, else left
        // out; rings closer than a line keep every other label. On a small plot the outer
        // ring's "N cd" reaches the 150° label on both sides: the rings then say the bare
        // number (the maximum below still gives the unit).
        let spacing = radius / f64::from(rings);
        let stride = ((line + 2.0) / spacing).ceil().max(1.0) as usize;
        let place = |k: u32, unit: bool, placed: &[Rect]| -> Option<Label> {
            let v = format_cd(step * f64::from(k));
            let text = if unit { format!("{v} cd") } else { v };
            let r = radius * f64::from(k) / f64::from(rings);
            let baseline = centre.1 - r + 2.0 + f64::from(m.ascent);
            if baseline + f64::from(m.descent) > centre.1 {
                return None;
            }
            [
                (centre.0 + gap, Align::Left),
                (centre.0 - gap, Align::Right),
            ]
            .into_iter()
            .find(|&(x, align)| {
                let b = layout((x as f32, baseline as f32), &text, &style(align));
                placed.iter().all(|p| !p.inflated(1.0).overlaps(&b))
            })
            .map(|(x, align)| Label {
                at: (x, baseline),
                text: text.clone(),
                align,
                colour: LABEL,
            })
        };
        let unit = place(rings, true, &placed).is_some();
        for k in (1..=rings).rev().step_by(stride) {
            if let Some(label) = place(k, unit, &placed) {
                put(&mut labels, &mut placed, label);
            }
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
        d.shapes.extend(legend_lines);
        d.shapes.extend(labels.into_iter().map(Shape::Text));
        d
    }

    /// The line box of every label, in the order of the shapes, as the PNG draws them
    /// (gonio-canvas's [`layout`] at [`Diagram::text_size`]).
    pub fn label_boxes(&self) -> Vec<(Rect, &Label)> {
        self.shapes
            .iter()
            .filter_map(|s| match s {
                Shape::Text(l) => Some((
                    layout(
                        (l.at.0 as f32, l.at.1 as f32),
                        &l.text,
                        &self.label_style(l),
                    ),
                    l,
                )),
                _ => None,
            })
            .collect()
    }

    fn label_style(&self, l: &Label) -> TextStyle {
        TextStyle::new(self.text_size, l.colour).anchored(l.align, VAlign::Baseline)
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
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{n}" height="{n}" viewBox="0 0 {n} {n}" font-family="Ubuntu, sans-serif" font-weight="300" font-size="{}">"#,
            self.text_size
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
        self.render().0
    }

    /// The diagram rasterised as 8-bit RGB pixels, with the line box of each label as drawn
    /// (the same as [`Diagram::label_boxes`]).
    pub fn render(&self) -> (Vec<u8>, Vec<Rect>) {
        let mut boxes = Vec::new();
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
                    boxes.push(canvas.text(
                        (l.at.0 as f32, l.at.1 as f32),
                        &l.text,
                        &self.label_style(l),
                    ));
                }
            }
        }
        (canvas.into_inner(), boxes)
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
            "C0–C180",
            "C90–C270",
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
        // 12 angle labels, the ring labels, 2 legend entries, the maximum and the title.
        let rings = d
            .label_boxes()
            .iter()
            .filter(|(_, l)| l.text.ends_with(" cd"))
            .count()
            - 1;
        assert!(rings >= 3, "{rings} ring labels");
        assert_eq!(labels, 12 + rings + 2 + 1 + 1);
    }

    /// Distributions that stress the layout: a broad lobe, a narrow spot of high candela (long
    /// ring labels), a wide batwing, and an uplight whose curves fill the top half.
    type Intensity = Box<dyn Fn(f64, f64) -> f64>;

    fn stress() -> Vec<(&'static str, Intensity)> {
        vec![
            ("lobe", Box::new(lobe)),
            (
                "spot",
                Box::new(|t: f64, _| 123_456.0 * t.cos().max(0.0).powi(60)),
            ),
            (
                "batwing",
                Box::new(|t: f64, p: f64| {
                    850.0
                        * (t.sin() * 1.6).sin().abs()
                        * (1.2 + p.cos())
                        * f64::from(u8::from(t < 1.5))
                }),
            ),
            (
                "uplight",
                Box::new(|t: f64, _| 400.0 * (-t.cos()).max(0.0) + 3.0),
            ),
            ("dim", Box::new(|_, _| 0.4)),
        ]
    }

    #[test]
    fn no_label_overlaps_another_at_any_size_gonio_draws() {
        let long = "a luminaire file with a very long name from some catalogue folder/BEGA 50975.6K3 recessed downlight.ies";
        for size in [240, 420, 800] {
            for (name, f) in stress() {
                for title in ["", "downlight.ies", long] {
                    let d = Diagram::polar(&f, size, title);
                    let what = format!("{name} at {size} px, title {title:?}");
                    let boxed = d.label_boxes();
                    let boxes: Vec<Rect> = boxed.iter().map(|b| b.0).collect();
                    // The PNG draws exactly these boxes.
                    assert_eq!(d.render().1, boxes, "{what}");
                    let image = Rect {
                        x0: 0.0,
                        y0: 0.0,
                        x1: size as f32,
                        y1: size as f32,
                    };
                    for (b, l) in &boxed {
                        assert!(
                            image.contains(b),
                            "{what}: {:?} at {b:?} leaves the image",
                            l.text
                        );
                    }
                    // At least a pixel between any two labels.
                    let grown: Vec<Rect> = boxes.iter().map(|b| b.inflated(0.5)).collect();
                    let bad: Vec<_> = gonio_canvas::overlapping(&grown)
                        .into_iter()
                        .map(|(i, j)| (&boxed[i].1.text, &boxed[j].1.text))
                        .collect();
                    assert!(bad.is_empty(), "{what}: overlapping labels {bad:?}");
                    // The legend's sample lines touch no label.
                    for s in &d.shapes {
                        // (Two-point strokes of width 2; the spokes are 1 px wide.)
                        if let Shape::Path { points, width, .. } = s
                            && points.len() == 2
                            && *width == 2.0
                        {
                            let line = Rect {
                                x0: points[0].0 as f32,
                                y0: points[0].1 as f32 - 1.0,
                                x1: points[1].0 as f32,
                                y1: points[0].1 as f32 + 1.0,
                            };
                            assert!(image.contains(&line), "{what}: sample line {line:?}");
                            for (b, l) in &boxed {
                                assert!(
                                    !b.overlaps(&line),
                                    "{what}: sample line over {:?}",
                                    l.text
                                );
                            }
                        }
                    }
                    // Everything a reader needs is there: the angles outside the outer ring,
                    // at least two ring labels inside it, the legend, the maximum, the title
                    // (shortened in the middle to the width, never cut).
                    let texts: Vec<&str> = boxed.iter().map(|b| b.1.text.as_str()).collect();
                    for deg in (0..=180).step_by(30) {
                        let n = texts.iter().filter(|t| **t == format!("{deg}°")).count();
                        assert_eq!(n, if deg % 180 == 0 { 1 } else { 2 }, "{what}: {deg}°");
                    }
                    let (cx, cy) = (d.centre.0 as f32, d.centre.1 as f32);
                    let nearest = |b: &Rect| {
                        let dx = (b.x0 - cx).max(cx - b.x1).max(0.0);
                        let dy = (b.y0 - cy).max(cy - b.y1).max(0.0);
                        dx.hypot(dy)
                    };
                    let mut rings = 0;
                    for (b, l) in &boxed {
                        if l.text.ends_with('°') {
                            assert!(
                                nearest(b) >= d.radius as f32,
                                "{what}: {} on the plot",
                                l.text
                            );
                        } else if l
                            .text
                            .trim_end_matches(" cd")
                            .replace(' ', "")
                            .parse::<f64>()
                            .is_ok()
                        {
                            // Just below its ring, beside the spoke: within the outer ring but
                            // for a corner.
                            assert!(
                                nearest(b) < d.radius as f32 && b.y1 <= cy,
                                "{what}: {}",
                                l.text
                            );
                            rings += 1;
                        }
                    }
                    assert!(rings >= 2, "{what}: {rings} ring labels");
                    assert!(
                        texts.contains(&"C0–C180") && texts.contains(&"C90–C270"),
                        "{what}"
                    );
                    assert_eq!(texts.iter().filter(|t| t.starts_with("max ")).count(), 1);
                    let shown = boxed.iter().find(|b| b.1.colour == [0, 0, 0]);
                    match (title, shown) {
                        ("", None) => {}
                        (t, Some((_, l))) if l.text == t => {}
                        (t, Some((_, l))) => {
                            let (a, b) = l.text.split_once('…').expect("an ellipsis");
                            assert!(t.starts_with(a) && t.ends_with(b), "{what}: {:?}", l.text);
                            assert!(size < 800 || t == long, "{what}: shortened needlessly");
                        }
                        (t, None) => panic!("{what}: no title for {t:?}"),
                    }
                    // A reasonable plot: the rings take most of the picture.
                    assert!(
                        d.radius > 0.3 * f64::from(size),
                        "{what}: radius {}",
                        d.radius
                    );
                }
            }
        }
    }
}
