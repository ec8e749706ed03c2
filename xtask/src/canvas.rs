//! Composing figures: panels side by side or in a grid, with labels drawn into the image.
//!
//! Text uses the public-domain 8×8 bitmap font of the `font8x8` crate, scaled by whole pixels, so
//! figures are deterministic on every machine and need no font file or text shaping.

use image::{Rgb, RgbImage};

/// Background of figure margins and label bars.
pub const BACKGROUND: Rgb<u8> = Rgb([24, 24, 28]);
/// Colour of label text.
pub const INK: Rgb<u8> = Rgb([235, 235, 235]);

/// The glyph for a character: ASCII, Latin-1 (for `°`) and the Greek letters θ and φ.
fn glyph(c: char) -> [u8; 8] {
    use font8x8::legacy::{BASIC_LEGACY, GREEK_LEGACY, LATIN_LEGACY};
    let code = c as usize;
    match c {
        '\u{0}'..='\u{7f}' => BASIC_LEGACY[code],
        '\u{a0}'..='\u{ff}' => LATIN_LEGACY[code - 0xa0],
        // GREEK_LEGACY starts at U+0390.
        '\u{390}'..='\u{3c9}' => GREEK_LEGACY[code - 0x390],
        _ => BASIC_LEGACY[b'?' as usize],
    }
}

/// Width in pixels of `text` drawn at `scale`.
pub fn text_width(text: &str, scale: u32) -> u32 {
    text.chars().count() as u32 * 8 * scale
}

/// Draws `text` with its top-left corner at (x, y); pixels outside the image are skipped.
pub fn draw_text(img: &mut RgbImage, x: i64, y: i64, text: &str, scale: u32, colour: Rgb<u8>) {
    let scale = i64::from(scale.max(1));
    for (i, c) in text.chars().enumerate() {
        let rows = glyph(c);
        let gx = x + i as i64 * 8 * scale;
        for (row, bits) in rows.iter().enumerate() {
            for col in 0..8 {
                if bits & (1 << col) == 0 {
                    continue;
                }
                for dy in 0..scale {
                    for dx in 0..scale {
                        let px = gx + col * scale + dx;
                        let py = y + row as i64 * scale + dy;
                        if px >= 0
                            && py >= 0
                            && (px as u32) < img.width()
                            && (py as u32) < img.height()
                        {
                            img.put_pixel(px as u32, py as u32, colour);
                        }
                    }
                }
            }
        }
    }
}

/// Fills a rectangle, clipped to the image.
pub fn fill_rect(img: &mut RgbImage, x: u32, y: u32, w: u32, h: u32, colour: Rgb<u8>) {
    for py in y..(y + h).min(img.height()) {
        for px in x..(x + w).min(img.width()) {
            img.put_pixel(px, py, colour);
        }
    }
}

/// Copies `src` into `dst` with its top-left corner at (x, y), clipped.
pub fn blit(dst: &mut RgbImage, src: &RgbImage, x: u32, y: u32) {
    for (sx, sy, p) in src.enumerate_pixels() {
        let (dx, dy) = (x + sx, y + sy);
        if dx < dst.width() && dy < dst.height() {
            dst.put_pixel(dx, dy, *p);
        }
    }
}

/// A panel with a label bar above it.
pub fn labelled(panel: &RgbImage, label: &str) -> RgbImage {
    let scale = label_scale(panel.width(), label);
    let bar = 8 * scale + 12;
    let mut out = RgbImage::from_pixel(panel.width(), panel.height() + bar, BACKGROUND);
    draw_text(&mut out, 6, 6, label, scale, INK);
    blit(&mut out, panel, 0, bar);
    out
}

/// The largest text scale (1 or 2) at which `label` fits the panel's width, so that the panels of
/// one figure get the same size of label whenever they fit.
fn label_scale(width: u32, label: &str) -> u32 {
    (1..=2u32)
        .rev()
        .find(|&s| text_width(label, s) + 12 <= width)
        .unwrap_or(1)
}

/// Panels in a grid of `columns`, separated by `gap` pixels, with a title bar on top.
/// Panels may differ in size; each cell is as large as the largest panel.
pub fn grid(panels: &[RgbImage], columns: usize, gap: u32, title: &str) -> RgbImage {
    let columns = columns.max(1);
    let rows = panels.len().div_ceil(columns);
    let cell_w = panels.iter().map(|p| p.width()).max().unwrap_or(1);
    let cell_h = panels.iter().map(|p| p.height()).max().unwrap_or(1);
    let width = columns as u32 * cell_w + (columns as u32 + 1) * gap;
    let title_scale = label_scale(width, title);
    let title_columns = (width.saturating_sub(2 * gap) / (8 * title_scale)).max(8) as usize;
    let lines = wrap(title, title_columns);
    let title_h = if lines.is_empty() {
        0
    } else {
        lines.len() as u32 * (8 * title_scale + 4) + 2 * gap
    };
    let height = title_h + rows as u32 * cell_h + (rows as u32 + 1) * gap;
    let mut out = RgbImage::from_pixel(width, height, BACKGROUND);
    for (i, line) in lines.iter().enumerate() {
        let y = gap + i as u32 * (8 * title_scale + 4);
        draw_text(
            &mut out,
            i64::from(gap),
            i64::from(y),
            line,
            title_scale,
            INK,
        );
    }
    for (i, panel) in panels.iter().enumerate() {
        let (col, row) = ((i % columns) as u32, (i / columns) as u32);
        let x = gap + col * (cell_w + gap);
        let y = title_h + gap + row * (cell_h + gap);
        blit(&mut out, panel, x, y);
    }
    out
}

/// Splits `text` into lines of at most `columns` characters at spaces (a longer word gets a line
/// of its own).
fn wrap(text: &str, columns: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split_whitespace() {
        match lines.last_mut() {
            Some(line) if line.chars().count() + 1 + word.chars().count() <= columns => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

/// Pastes `inset` into the bottom-right corner of `img` with a thin frame (Fig. 6's LDT insets).
pub fn inset_bottom_right(img: &mut RgbImage, inset: &RgbImage, margin: u32) {
    let x = img.width().saturating_sub(inset.width() + margin);
    let y = img.height().saturating_sub(inset.height() + margin);
    fill_rect(
        img,
        x.saturating_sub(2),
        y.saturating_sub(2),
        inset.width() + 4,
        inset.height() + 4,
        INK,
    );
    blit(img, inset, x, y);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_drawn_where_asked_and_nowhere_else() {
        let mut img = RgbImage::from_pixel(40, 20, BACKGROUND);
        draw_text(&mut img, 2, 3, "I", 1, INK);
        let inked: Vec<(u32, u32)> = img
            .enumerate_pixels()
            .filter(|(_, _, p)| **p == INK)
            .map(|(x, y, _)| (x, y))
            .collect();
        assert!(!inked.is_empty());
        // The glyph lives in the 8×8 cell starting at (2, 3).
        assert!(
            inked
                .iter()
                .all(|&(x, y)| (2..10).contains(&x) && (3..11).contains(&y))
        );
    }

    #[test]
    fn degree_sign_and_greek_have_glyphs() {
        assert_ne!(glyph('°'), glyph('?'));
        assert_ne!(glyph('θ'), glyph('?'));
        assert_ne!(glyph('φ'), glyph('?'));
        assert_ne!(glyph('θ'), glyph('φ'));
    }

    #[test]
    fn wrap_breaks_at_spaces_within_the_width() {
        assert_eq!(wrap("one two three", 7), vec!["one two", "three"]);
        assert_eq!(wrap("a verylongword b", 4), vec!["a", "verylongword", "b"]);
        assert!(wrap("", 10).is_empty());
    }

    #[test]
    fn grid_places_panels_in_rows() {
        let red = RgbImage::from_pixel(10, 10, Rgb([255, 0, 0]));
        let blue = RgbImage::from_pixel(10, 10, Rgb([0, 0, 255]));
        let g = grid(&[red.clone(), blue.clone(), red], 2, 4, "");
        assert_eq!(g.width(), 2 * 10 + 3 * 4);
        assert_eq!(g.height(), 2 * 10 + 3 * 4);
        assert_eq!(*g.get_pixel(4, 4), Rgb([255, 0, 0]));
        assert_eq!(*g.get_pixel(18, 4), Rgb([0, 0, 255]));
        assert_eq!(*g.get_pixel(4, 18), Rgb([255, 0, 0]));
        assert_eq!(*g.get_pixel(18, 18), BACKGROUND);
    }
}
