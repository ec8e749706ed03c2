//! The plot as a list of shapes in pixels, written once and output twice: rasterised with
//! `gonio-canvas` (antialiased strokes, Ubuntu Light text) into RGBA, or written as SVG text.
//! The one difference is the false-colour field: the PNG colours every pixel from the clamped
//! bilinear field, the SVG fills the regions marching squares gives for each band edge (see
//! `isolines.rs`); both use the renderer's scale, so they agree to within a pixel.

use std::fmt::Write as _;

use gonio_canvas::svg::{self, hex};
use gonio_canvas::{Align, Canvas, Format, TextStyle, VAlign};

/// A colour, 8-bit sRGB.
pub type Rgb = [u8; 3];

/// One shape, in pixels (x right, y down).
#[derive(Debug, Clone)]
pub enum Shape {
    /// The false-colour field over the rectangle `[x0, x0 + w) × [y0, y0 + h)`.
    Field {
        /// Left edge.
        x0: i64,
        /// Top edge.
        y0: i64,
        /// Width.
        w: i64,
        /// Height.
        h: i64,
        /// The PNG's pixels, row by row from the top.
        pixels: Vec<Rgb>,
        /// The SVG's filled regions, painted in order: a colour and its path (even-odd).
        regions: Vec<(Rgb, String)>,
    },
    /// A filled rectangle, optionally outlined.
    Rect {
        /// Left, top, right, bottom.
        r: [f64; 4],
        /// Fill colour and opacity, if filled.
        fill: Option<(Rgb, f32)>,
        /// Outline colour (one pixel wide), if outlined.
        stroke: Option<Rgb>,
    },
    /// An open polyline.
    Line {
        /// The points.
        points: Vec<(f64, f64)>,
        /// Width in pixels.
        width: f64,
        /// Colour.
        colour: Rgb,
        /// The SVG class, and a `data-lux` value for isolines.
        class: &'static str,
        /// The value the line stands for, written as `data-lux` in the SVG.
        lux: Option<f64>,
    },
    /// A circle, filled and/or outlined.
    Circle {
        /// Centre.
        c: (f64, f64),
        /// Radius.
        r: f64,
        /// Fill colour.
        fill: Option<Rgb>,
        /// Outline colour and width.
        stroke: Option<(Rgb, f64)>,
    },
    /// One line of text.
    Text(Label),
}

/// One line of text; `at` is on the baseline, at the left, centre or right by `align`.
#[derive(Debug, Clone)]
pub struct Label {
    /// The anchor on the baseline.
    pub at: (f64, f64),
    /// The text.
    pub text: String,
    /// Em size, pixels.
    pub size: f32,
    /// Ink colour.
    pub colour: Rgb,
    /// Horizontal placement.
    pub align: Align,
    /// The SVG class (what the text is: "caption", "value", "isoline-label", …).
    pub class: &'static str,
}

/// The finished drawing.
#[derive(Debug, Clone)]
pub struct Drawing {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Everything to draw, in order, over a white page.
    pub shapes: Vec<Shape>,
}

fn circle_points(c: (f64, f64), r: f64) -> Vec<(f64, f64)> {
    (0..=48)
        .map(|k| {
            let a = std::f64::consts::TAU * f64::from(k) / 48.0;
            (c.0 + r * a.cos(), c.1 + r * a.sin())
        })
        .collect()
}

impl Drawing {
    /// The drawing rasterised: RGBA8, opaque, row by row from the top.
    pub fn to_rgba(&self) -> Vec<u8> {
        let mut canvas = Canvas::new(self.width, self.height, Format::Rgba8, [255, 255, 255]);
        for shape in &self.shapes {
            match shape {
                Shape::Field {
                    x0, y0, w, pixels, ..
                } => {
                    for (k, p) in pixels.iter().enumerate() {
                        let (x, y) = (x0 + k as i64 % w, y0 + k as i64 / w);
                        canvas.blend(x, y, *p, 1.0);
                    }
                }
                Shape::Rect { r, fill, stroke } => {
                    if let Some((colour, alpha)) = fill {
                        canvas.fill_rect(
                            r[0].round() as i64,
                            r[1].round() as i64,
                            r[2].round() as i64,
                            r[3].round() as i64,
                            *colour,
                            *alpha,
                        );
                    }
                    if let Some(colour) = stroke {
                        let pts = [
                            (r[0], r[1]),
                            (r[2], r[1]),
                            (r[2], r[3]),
                            (r[0], r[3]),
                            (r[0], r[1]),
                        ];
                        canvas.polyline(&pts, 1.0, *colour);
                    }
                }
                Shape::Line {
                    points,
                    width,
                    colour,
                    ..
                } => canvas.polyline(points, *width, *colour),
                Shape::Circle { c, r, fill, stroke } => {
                    if let Some(colour) = fill {
                        // A zero-length stroke is a disc of half its width.
                        canvas.line(*c, *c, 2.0 * r, *colour);
                    }
                    if let Some((colour, width)) = stroke {
                        canvas.polyline(&circle_points(*c, *r), *width, *colour);
                    }
                }
                Shape::Text(t) => {
                    let style =
                        TextStyle::new(t.size, t.colour).anchored(t.align, VAlign::Baseline);
                    canvas.text((t.at.0 as f32, t.at.1 as f32), &t.text, &style);
                }
            }
        }
        canvas.into_inner()
    }

    /// The drawing as an SVG document.
    pub fn to_svg(&self) -> String {
        let (w, h) = (self.width, self.height);
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="Ubuntu, sans-serif">"#
        );
        let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
        for shape in &self.shapes {
            match shape {
                Shape::Field {
                    x0,
                    y0,
                    w,
                    h,
                    regions,
                    ..
                } => {
                    let _ = writeln!(
                        s,
                        r#"<g class="field"><clipPath id="frame"><rect x="{x0}" y="{y0}" width="{w}" height="{h}"/></clipPath>"#
                    );
                    for (colour, d) in regions {
                        let _ = writeln!(
                            s,
                            r#"<path d="{d}" fill="{}" fill-rule="evenodd" clip-path="url(#frame)"/>"#,
                            hex(*colour)
                        );
                    }
                    s.push_str("</g>\n");
                }
                Shape::Rect { r, fill, stroke } => {
                    let fill = match fill {
                        Some((c, a)) if *a < 1.0 => {
                            format!(r#"fill="{}" fill-opacity="{a}""#, hex(*c))
                        }
                        Some((c, _)) => format!(r#"fill="{}""#, hex(*c)),
                        None => r#"fill="none""#.to_string(),
                    };
                    let stroke = stroke.map_or(String::new(), |c| {
                        format!(r#" stroke="{}" stroke-width="1""#, hex(c))
                    });
                    let _ = writeln!(
                        s,
                        r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" {fill}{stroke}/>"#,
                        r[0],
                        r[1],
                        r[2] - r[0],
                        r[3] - r[1]
                    );
                }
                Shape::Line {
                    points,
                    width,
                    colour,
                    class,
                    lux,
                } => {
                    let data = lux.map_or(String::new(), |l| format!(r#" data-lux="{l}""#));
                    let _ = writeln!(
                        s,
                        r#"<polyline class="{class}"{data} points="{}" fill="none" stroke="{}" stroke-width="{width}" stroke-linejoin="round" stroke-linecap="round"/>"#,
                        svg::points(points),
                        hex(*colour)
                    );
                }
                Shape::Circle { c, r, fill, stroke } => {
                    let fill = fill.map_or("none".to_string(), hex);
                    let stroke = stroke.map_or(String::new(), |(c, w)| {
                        format!(r#" stroke="{}" stroke-width="{w}""#, hex(c))
                    });
                    let _ = writeln!(
                        s,
                        r#"<circle cx="{:.2}" cy="{:.2}" r="{r}" fill="{fill}"{stroke}/>"#,
                        c.0, c.1
                    );
                }
                Shape::Text(t) => {
                    let anchor = svg::anchor(t.align);
                    let _ = writeln!(
                        s,
                        r#"<text class="{}" x="{:.2}" y="{:.2}" font-size="{}" text-anchor="{anchor}" fill="{}" xml:space="preserve">{}</text>"#,
                        t.class,
                        t.at.0,
                        t.at.1,
                        t.size,
                        hex(t.colour),
                        svg::escape(&t.text)
                    );
                }
            }
        }
        s.push_str("</svg>\n");
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_escaped_and_every_shape_is_written() {
        let d = Drawing {
            width: 40,
            height: 30,
            shapes: vec![
                Shape::Text(Label {
                    at: (1.0, 10.0),
                    text: "a <b> & \"c\"".into(),
                    size: 12.0,
                    colour: [0, 0, 0],
                    align: Align::Left,
                    class: "caption",
                }),
                Shape::Circle {
                    c: (20.0, 15.0),
                    r: 4.0,
                    fill: Some([255, 0, 0]),
                    stroke: None,
                },
            ],
        };
        let svg = d.to_svg();
        assert!(svg.contains("a &lt;b&gt; &amp; &quot;c&quot;"), "{svg}");
        assert!(svg.contains(r##"<circle cx="20.00" cy="15.00" r="4" fill="#ff0000"/>"##));
        // The disc is filled in the raster: its centre pixel is red.
        let px = d.to_rgba();
        let i = (15 * 40 + 20) * 4;
        assert_eq!(&px[i..i + 4], &[255, 0, 0, 255]);
    }
}
