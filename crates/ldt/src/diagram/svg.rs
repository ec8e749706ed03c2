//! The diagram as SVG: a few lines of text per shape, the labels in the viewer's own sans-serif
//! font.

use std::fmt::Write as _;

use gonio_canvas::svg::{self, hex};

use super::{Diagram, Shape};

impl Diagram {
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
}
