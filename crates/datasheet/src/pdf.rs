//! A page of [`Block`]s as an A4 PDF: real, selectable text in DejaVu Sans (compiled in and
//! embedded as a subset, so the file is the same on every machine), the SVG figures as vectors
//! (through `krilla-svg`, their text selectable too), a picture as an embedded image. Tables
//! that run past the foot of a page go on at the top of the next, their heading rows repeated;
//! a table too wide for the page is split into column parts (its key columns repeated) where no
//! cell spans columns, else its columns are narrowed and their text wrapped.
//!
//! Laying out ([`layout`]) and drawing are separate passes, so the page count is known before a
//! page is drawn (the foot line says "page k of n") and the tests can read the layout.

use crate::Error;
use crate::doc::{Block, Cell, Table};
use ab_glyph::{Font as _, FontRef};
use krilla::color::rgb;
use krilla::geom::{PathBuilder, Point, Rect, Size};
use krilla::num::NormalizedF32;
use krilla::paint::{Fill, Stroke};
use krilla::text::{Font, TextDirection};
use krilla_svg::{SurfaceExt, SvgSettings};

/// DejaVu Sans 2.37 (`fonts/README.md` says where it comes from; its licence is beside it).
static DEJAVU: &[u8] = include_bytes!("../../../fonts/DejaVuSans.ttf");

/// A4 in points.
const PAGE: (f32, f32) = (595.28, 841.89);
const MARGIN: f32 = 42.0;
/// The foot line's baseline, from the page's bottom.
const FOOT: f32 = 22.0;
const BODY: f32 = 9.0;
const SMALL: f32 = 8.0;
const TABLE: f32 = 7.0;
const LEADING: f32 = 1.3;
const PAD_X: f32 = 2.5;
const PAD_Y: f32 = 1.6;
/// CSS pixels to points.
const PX: f32 = 0.75;

type Rgb = (u8, u8, u8);
const INK: Rgb = (0x22, 0x22, 0x22);
const GREY: Rgb = (0x55, 0x55, 0x55);
const RED: Rgb = (0xaa, 0x33, 0x33);
const PASS: Rgb = (0x00, 0x66, 0x00);
const FAIL: Rgb = (0xbb, 0x00, 0x00);
const RULE: Rgb = (0xcc, 0xcc, 0xcc);
const BORDER: Rgb = (0xbb, 0xbb, 0xbb);
const SHADE: Rgb = (0xf0, 0xf0, 0xf0);

/// One thing drawn on a page, in points from the page's top left.
#[derive(Debug, Clone)]
pub enum Item {
    /// A line of text, `y` its baseline.
    Text {
        /// Left end.
        x: f32,
        /// Baseline.
        y: f32,
        /// Font size.
        size: f32,
        /// Colour.
        color: (u8, u8, u8),
        /// The words.
        text: String,
    },
    /// A filled rectangle.
    Fill {
        /// Left, top, width, height.
        rect: [f32; 4],
        /// Colour.
        color: (u8, u8, u8),
    },
    /// A stroked rectangle or line (a zero height or width draws a line).
    Stroke {
        /// Left, top, width, height.
        rect: [f32; 4],
        /// Colour.
        color: (u8, u8, u8),
    },
    /// An SVG figure: the index into [`Layout::svgs`], drawn in the rectangle.
    Svg {
        /// Which figure.
        index: usize,
        /// Left, top, width, height.
        rect: [f32; 4],
    },
    /// A picture: the index into [`Layout::images`].
    Image {
        /// Which picture.
        index: usize,
        /// Left, top, width, height.
        rect: [f32; 4],
    },
}

/// The laid-out document: what each page draws.
pub struct Layout {
    /// Per page, its items.
    pub pages: Vec<Vec<Item>>,
    svgs: Vec<usvg::Tree>,
    images: Vec<krilla::image::Image>,
}

/// Text widths, from the same font the PDF embeds.
struct Measure {
    font: FontRef<'static>,
    per_em: f32,
}

impl Measure {
    fn new() -> Result<Measure, Error> {
        let font = FontRef::try_from_slice(DEJAVU).map_err(|_| Error::Font)?;
        let per_em = font.units_per_em().ok_or(Error::Font)?;
        Ok(Measure { font, per_em })
    }

    /// The advance of `text` at `size`, points (kerning included, as the shaper applies it).
    fn width(&self, text: &str, size: f32) -> f32 {
        let mut w = 0.0;
        let mut last = None;
        for c in text.chars() {
            let g = self.font.glyph_id(c);
            if let Some(p) = last {
                w += self.font.kern_unscaled(p, g);
            }
            w += self.font.h_advance_unscaled(g);
            last = Some(g);
        }
        w * size / self.per_em
    }

    /// `text` broken into lines no wider than `width` at `size`: at spaces, and inside a word
    /// only where the word alone is too wide; a `\n` always breaks.
    fn wrap(&self, text: &str, size: f32, width: f32) -> Vec<String> {
        let mut lines = Vec::new();
        for para in text.split('\n') {
            let mut line = String::new();
            for word in para.split(' ').filter(|w| !w.is_empty()) {
                let tried = if line.is_empty() {
                    word.to_string()
                } else {
                    format!("{line} {word}")
                };
                if self.width(&tried, size) <= width {
                    line = tried;
                    continue;
                }
                if !line.is_empty() {
                    lines.push(std::mem::take(&mut line));
                }
                for c in word.chars() {
                    line.push(c);
                    if self.width(&line, size) > width && line.chars().count() > 1 {
                        line.pop();
                        lines.push(std::mem::replace(&mut line, c.to_string()));
                    }
                }
            }
            lines.push(line);
        }
        lines
    }
}

/// The pages being filled: the cursor runs down from the top margin.
struct Writer {
    m: Measure,
    pages: Vec<Vec<Item>>,
    y: f32,
    svgs: Vec<usvg::Tree>,
    images: Vec<krilla::image::Image>,
}

const WIDTH: f32 = PAGE.0 - 2.0 * MARGIN;
const BOTTOM: f32 = PAGE.1 - MARGIN;

impl Writer {
    fn push(&mut self, item: Item) {
        if let Some(p) = self.pages.last_mut() {
            p.push(item);
        }
    }

    fn new_page(&mut self) {
        self.pages.push(Vec::new());
        self.y = MARGIN;
    }

    /// Starts a new page unless `h` points fit below the cursor (or the page is still empty).
    fn room(&mut self, h: f32) {
        if self.y + h > BOTTOM && self.pages.last().is_some_and(|p| !p.is_empty()) {
            self.new_page();
        }
    }

    /// Wrapped text across the page's width, `before` points above it.
    fn para(&mut self, text: &str, size: f32, color: Rgb, before: f32) {
        self.y += before;
        for line in self.m.wrap(text, size, WIDTH) {
            self.room(size * LEADING);
            self.y += size * LEADING;
            self.push(Item::Text {
                x: MARGIN,
                y: self.y - 0.25 * size,
                size,
                color,
                text: line,
            });
        }
    }

    /// A heading of `size`, kept with some lines of what follows; a rule under it when `rule`.
    fn heading(&mut self, text: &str, size: f32, rule: bool) {
        self.y += size * 0.9;
        self.room(size * LEADING + 60.0);
        self.para(text, size, INK, 0.0);
        if rule {
            self.y += 2.0;
            self.push(Item::Stroke {
                rect: [MARGIN, self.y, WIDTH, 0.0],
                color: RULE,
            });
        }
        self.y += 3.0;
    }

    fn svg(&mut self, svg: &str) -> Result<(usize, f32, f32), Error> {
        let mut opt = usvg::Options::default();
        let db = opt.fontdb_mut();
        db.load_font_data(DEJAVU.to_vec());
        // The figures ask for "Ubuntu, sans-serif": the generic family is the embedded face.
        db.set_sans_serif_family("DejaVu Sans");
        opt.font_family = "DejaVu Sans".into();
        let tree = usvg::Tree::from_str(svg, &opt).map_err(Error::Svg)?;
        let (w, h) = (tree.size().width(), tree.size().height());
        self.svgs.push(tree);
        Ok((self.svgs.len() - 1, w, h))
    }

    /// Figures side by side while they fit across, each at its CSS size (or `max` px) in
    /// points, smaller where the page is narrower or shorter.
    fn figures(&mut self, figs: &[(String, Option<String>, Option<u32>)]) -> Result<(), Error> {
        let mut row: Vec<(usize, f32, f32, Option<String>)> = Vec::new();
        let mut row_w = 0.0;
        for (svg, caption, max) in figs {
            let (i, w, h) = self.svg(svg)?;
            let mut fw = (w * PX).min(WIDTH);
            if let Some(m) = max {
                fw = fw.min(*m as f32 * PX);
            }
            let mut fh = fw * h / w.max(1.0);
            let tallest = BOTTOM - MARGIN - 3.0 * SMALL;
            if fh > tallest {
                fw *= tallest / fh;
                fh = tallest;
            }
            if !row.is_empty() && row_w + 12.0 + fw > WIDTH {
                self.figure_row(std::mem::take(&mut row));
                row_w = 0.0;
            }
            row_w += fw + if row.is_empty() { 0.0 } else { 12.0 };
            row.push((i, fw, fh, caption.clone()));
        }
        if !row.is_empty() {
            self.figure_row(row);
        }
        Ok(())
    }

    fn figure_row(&mut self, row: Vec<(usize, f32, f32, Option<String>)>) {
        let captioned = row.iter().any(|f| f.3.is_some());
        let h = row.iter().map(|f| f.2).fold(0.0, f32::max);
        self.y += 4.0;
        self.room(h + if captioned { 2.0 * SMALL } else { 0.0 });
        let top = self.y;
        let mut x = MARGIN;
        let mut bottom = top + h;
        for (index, w, fh, caption) in row {
            self.push(Item::Svg {
                index,
                rect: [x, top, w, fh],
            });
            if let Some(c) = caption {
                let mut y = top + fh;
                for line in self.m.wrap(&c, SMALL, w) {
                    y += SMALL * LEADING;
                    self.push(Item::Text {
                        x,
                        y: y - 0.25 * SMALL,
                        size: SMALL,
                        color: GREY,
                        text: line,
                    });
                }
                bottom = bottom.max(y);
            }
            x += w + 12.0;
        }
        self.y = bottom + 4.0;
    }

    fn image(&mut self, png: &[u8], caption: &str) -> Result<(), Error> {
        let img =
            krilla::image::Image::from_png(png.to_vec().into(), true).map_err(Error::Picture)?;
        let (pw, ph) = img.size();
        let mut w = (pw as f32 * PX).min(WIDTH);
        let mut h = w * ph as f32 / (pw as f32).max(1.0);
        let tallest = 0.6 * (BOTTOM - MARGIN);
        if h > tallest {
            w *= tallest / h;
            h = tallest;
        }
        self.images.push(img);
        self.y += 4.0;
        self.room(h + 2.0 * SMALL);
        self.push(Item::Image {
            index: self.images.len() - 1,
            rect: [MARGIN, self.y, w, h],
        });
        self.y += h;
        self.para(caption, SMALL, GREY, 0.0);
        self.y += 4.0;
        Ok(())
    }

    /// The table, split into column parts where it is too wide and may be split.
    fn table(&mut self, t: &Table) {
        let widths = self.natural_widths(&t.rows);
        let total: f32 = widths.iter().sum();
        let spans = t.rows.iter().flatten().any(|c| c.colspan > 1);
        if total <= WIDTH || t.key_columns == 0 || spans {
            let scale = (WIDTH / total).min(1.0);
            let widths: Vec<f32> = widths.iter().map(|w| w * scale).collect();
            self.table_part(t, &t.rows, &widths);
            return;
        }
        let key: f32 = widths[..t.key_columns].iter().sum();
        let mut start = t.key_columns;
        while start < widths.len() {
            let mut end = start + 1;
            let mut w = key + widths[start];
            while end < widths.len() && w + widths[end] <= WIDTH {
                w += widths[end];
                end += 1;
            }
            let pick = |r: &Vec<Cell>| -> Vec<Cell> {
                r[..t.key_columns.min(r.len())]
                    .iter()
                    .chain(r.get(start..end.min(r.len())).unwrap_or(&[]))
                    .cloned()
                    .collect()
            };
            let rows: Vec<Vec<Cell>> = t.rows.iter().map(pick).collect();
            let part: Vec<f32> = widths[..t.key_columns]
                .iter()
                .chain(&widths[start..end])
                .copied()
                .collect();
            self.table_part(t, &rows, &part);
            start = end;
        }
    }

    /// Each column's width: its widest single-column cell's widest line, padded; a cell that
    /// spans columns widens the last of them where it needs to.
    fn natural_widths(&self, rows: &[Vec<Cell>]) -> Vec<f32> {
        let n = rows
            .iter()
            .map(|r| r.iter().map(|c| c.colspan.max(1)).sum::<usize>())
            .max()
            .unwrap_or(0);
        let mut w = vec![2.0 * PAD_X; n];
        let line_w = |c: &Cell| {
            c.text
                .split('\n')
                .map(|l| self.m.width(l, TABLE))
                .fold(0.0, f32::max)
                + 2.0 * PAD_X
        };
        for spans in [false, true] {
            for r in rows {
                let mut col = 0;
                for c in r {
                    let k = c.colspan.max(1);
                    if (k > 1) == spans && col + k <= n {
                        let have: f32 = w[col..col + k].iter().sum();
                        let need = line_w(c);
                        if need > have {
                            w[col + k - 1] += need - have;
                        }
                    }
                    col += k;
                }
            }
        }
        w
    }

    fn table_part(&mut self, t: &Table, rows: &[Vec<Cell>], widths: &[f32]) {
        let line_h = TABLE * 1.25;
        let laid: Vec<Vec<(Vec<String>, f32, f32)>> = rows
            .iter()
            .map(|r| {
                let mut col = 0;
                r.iter()
                    .map(|c| {
                        let k = c.colspan.max(1);
                        let x: f32 = widths[..col.min(widths.len())].iter().sum();
                        let w: f32 = widths[col.min(widths.len())..(col + k).min(widths.len())]
                            .iter()
                            .sum();
                        col += k;
                        (self.m.wrap(&c.text, TABLE, w - 2.0 * PAD_X), x, w)
                    })
                    .collect()
            })
            .collect();
        let height = |r: &Vec<(Vec<String>, f32, f32)>| {
            r.iter().map(|c| c.0.len()).max().unwrap_or(1) as f32 * line_h + 2.0 * PAD_Y
        };
        let head = t.header_rows.min(rows.len());
        let head_h: f32 = laid[..head].iter().map(height).sum();
        self.y += 4.0;
        self.room(head_h + laid.get(head).map_or(0.0, height));
        for k in 0..head {
            self.row(&rows[k], &laid[k], height(&laid[k]));
        }
        for k in head..rows.len() {
            let h = height(&laid[k]);
            if self.y + h > BOTTOM {
                self.new_page();
                for j in 0..head {
                    self.row(&rows[j], &laid[j], height(&laid[j]));
                }
            }
            self.row(&rows[k], &laid[k], h);
        }
        self.y += 4.0;
    }

    fn row(&mut self, cells: &[Cell], laid: &[(Vec<String>, f32, f32)], h: f32) {
        let line_h = TABLE * 1.25;
        for (c, (lines, x, w)) in cells.iter().zip(laid) {
            let rect = [MARGIN + x, self.y, *w, h];
            if c.header {
                self.push(Item::Fill { rect, color: SHADE });
            }
            self.push(Item::Stroke {
                rect,
                color: BORDER,
            });
            let right = c.class == Some("n") || c.json.is_some();
            let color = match c.span {
                Some("pass") => PASS,
                Some("fail") => FAIL,
                _ => INK,
            };
            for (i, line) in lines.iter().enumerate().filter(|(_, l)| !l.is_empty()) {
                let lw = self.m.width(line, TABLE);
                let lx = if right {
                    rect[0] + w - PAD_X - lw
                } else {
                    rect[0] + PAD_X
                };
                self.push(Item::Text {
                    x: lx,
                    y: self.y + PAD_Y + (i as f32 + 1.0) * line_h - 0.3 * TABLE,
                    size: TABLE,
                    color,
                    text: line.clone(),
                });
            }
        }
        self.y += h;
    }
}

/// Lays `blocks` out on A4 pages.
pub fn layout(blocks: &[Block]) -> Result<Layout, Error> {
    let mut w = Writer {
        m: Measure::new()?,
        pages: vec![Vec::new()],
        y: MARGIN,
        svgs: Vec::new(),
        images: Vec::new(),
    };
    for b in blocks {
        match b {
            Block::Title(t) => {
                w.para(t, 17.0, INK, 0.0);
                w.y += 4.0;
            }
            Block::Heading(t) => w.heading(t, 12.0, true),
            Block::Subheading(t) => w.heading(t, 10.5, false),
            Block::Para { class, text } => {
                let (size, color) = match *class {
                    Some("std") => (SMALL, GREY),
                    Some("na") => (BODY, RED),
                    _ => (BODY, INK),
                };
                w.para(text, size, color, 2.0);
            }
            Block::Table(t) => w.table(t),
            Block::Figures { figures, .. } => {
                let figs: Vec<_> = figures
                    .iter()
                    .map(|f| (f.svg.clone(), f.caption.clone(), f.max_width_px))
                    .collect();
                w.figures(&figs)?;
            }
            Block::Image { png, caption, .. } => w.image(png, caption)?,
        }
    }
    Ok(Layout {
        pages: w.pages,
        svgs: w.svgs,
        images: w.images,
    })
}

fn fill(c: Rgb) -> Fill {
    Fill {
        paint: rgb::Color::new(c.0, c.1, c.2).into(),
        opacity: NormalizedF32::ONE,
        rule: Default::default(),
    }
}

fn rect_path(r: [f32; 4]) -> Option<krilla::geom::Path> {
    let mut pb = PathBuilder::new();
    if r[2] == 0.0 || r[3] == 0.0 {
        pb.move_to(r[0], r[1]);
        pb.line_to(r[0] + r[2], r[1] + r[3]);
        return pb.finish();
    }
    pb.push_rect(Rect::from_xywh(r[0], r[1], r[2], r[3])?);
    pb.finish()
}

/// The PDF of `blocks`, titled `title` (in the document's metadata and every page's foot line).
pub fn render(title: &str, blocks: &[Block]) -> Result<Vec<u8>, Error> {
    let laid = layout(blocks)?;
    let font = Font::new(DEJAVU.into(), 0).ok_or(Error::Font)?;
    let mut doc = krilla::Document::new();
    doc.set_metadata(
        krilla::metadata::Metadata::new()
            .title(title.to_string())
            .creator("gonio".to_string()),
    );
    let n = laid.pages.len();
    for (k, items) in laid.pages.iter().enumerate() {
        let size = Size::from_wh(PAGE.0, PAGE.1).ok_or(Error::Font)?;
        let mut page = doc.start_page_with(krilla::page::PageSettings::new(size));
        let mut s = page.surface();
        let foot = Item::Text {
            x: MARGIN,
            y: PAGE.1 - FOOT,
            size: 7.0,
            color: GREY,
            text: format!("{title} — page {} of {n}", k + 1),
        };
        for item in items.iter().chain(std::iter::once(&foot)) {
            match item {
                Item::Text {
                    x,
                    y,
                    size,
                    color,
                    text,
                } => {
                    s.set_fill(Some(fill(*color)));
                    s.set_stroke(None);
                    s.draw_text(
                        Point::from_xy(*x, *y),
                        font.clone(),
                        *size,
                        text,
                        false,
                        TextDirection::Auto,
                    );
                }
                Item::Fill { rect, color } => {
                    if let Some(p) = rect_path(*rect) {
                        s.set_fill(Some(fill(*color)));
                        s.set_stroke(None);
                        s.draw_path(&p);
                    }
                }
                Item::Stroke { rect, color } => {
                    if let Some(p) = rect_path(*rect) {
                        s.set_fill(None);
                        s.set_stroke(Some(Stroke {
                            paint: rgb::Color::new(color.0, color.1, color.2).into(),
                            width: 0.5,
                            ..Stroke::default()
                        }));
                        s.draw_path(&p);
                    }
                }
                Item::Svg { index, rect } => {
                    if let Some(size) = Size::from_wh(rect[2], rect[3]) {
                        s.push_transform(&krilla::geom::Transform::from_translate(
                            rect[0], rect[1],
                        ));
                        s.draw_svg(&laid.svgs[*index], size, SvgSettings::default());
                        s.pop();
                    }
                }
                Item::Image { index, rect } => {
                    if let Some(size) = Size::from_wh(rect[2], rect[3]) {
                        s.push_transform(&krilla::geom::Transform::from_translate(
                            rect[0], rect[1],
                        ));
                        s.draw_image(laid.images[*index].clone(), size);
                        s.pop();
                    }
                }
            }
        }
        s.finish();
        page.finish();
    }
    doc.finish().map_err(Error::Pdf)
}

/// The data sheet as a PDF: the HTML page's blocks ([`crate::html::blocks`]) on A4 pages.
pub fn sheet(d: &crate::Datasheet) -> Result<Vec<u8>, Error> {
    render(&crate::html::title(d), &crate::html::blocks(d))
}

#[cfg(test)]
mod tests;
