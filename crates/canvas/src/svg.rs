//! The text pieces of the SVG (and HTML) documents written beside the PNGs: escaped text, a
//! colour, a list of points. The PNGs are drawn on a [`Canvas`](crate::Canvas); their SVG twins
//! keep real SVG text, and these keep the two back ends' markup alike.

use crate::{Align, Rgb};
use std::fmt::Write as _;

/// `text` escaped for XML and HTML element content and attribute values. Control characters
/// (line breaks included) become spaces: XML 1.0 forbids most of them, and a label or caption
/// is one line.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c if c.is_control() => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// The `text-anchor` that places text as `align` does on a canvas.
pub fn anchor(align: Align) -> &'static str {
    match align {
        Align::Left => "start",
        Align::Centre => "middle",
        Align::Right => "end",
    }
}

/// `#rrggbb`.
pub fn hex(c: Rgb) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// A `points` attribute: `x,y` pairs to 0.01 px, separated by spaces.
pub fn points(pts: &[(f64, f64)]) -> String {
    let mut out = String::with_capacity(pts.len() * 14);
    for (i, p) in pts.iter().enumerate() {
        let sep = if i == 0 { "" } else { " " };
        let _ = write!(out, "{sep}{:.2},{:.2}", p.0, p.1);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_markup_quotes_and_control_characters() {
        assert_eq!(
            escape("a<b>&\"c'\nd\u{7}"),
            "a&lt;b&gt;&amp;&quot;c&#39; d "
        );
        assert_eq!(escape("E ≥ 500 lx"), "E ≥ 500 lx");
    }

    #[test]
    fn colours_and_points() {
        assert_eq!(hex([255, 16, 0]), "#ff1000");
        assert_eq!(
            points(&[(1.0, 2.345), (-0.5, 10.0)]),
            "1.00,2.35 -0.50,10.00"
        );
        assert_eq!(points(&[]), "");
    }
}
