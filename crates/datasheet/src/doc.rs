//! A page as a list of blocks (headings, paragraphs, tables, figures, a picture), written out as
//! HTML ([`html`]) or PDF ([`crate::pdf::render`]). Both pages are built from the one list, so
//! the data sheet and the project report hold the same content in the same order in either
//! format.

use gonio_canvas::svg::escape;
use std::fmt::Write as _;

/// One block of a page, in reading order.
#[derive(Debug, Clone)]
pub enum Block {
    /// The page's title (`h1`).
    Title(String),
    /// A section heading (`h2`).
    Heading(String),
    /// A subsection heading (`h3`).
    Subheading(String),
    /// A paragraph; `class` styles it (`std` small grey, `na` red, `None` plain).
    Para {
        /// The CSS class.
        class: Option<&'static str>,
        /// The words.
        text: String,
    },
    /// A table.
    Table(Table),
    /// SVG figures side by side (`div` of class `class` when there is one, else one `figure`
    /// each).
    Figures {
        /// The wrapping `div`'s class, or `None` for plain `figure`s.
        class: Option<&'static str>,
        /// The figures.
        figures: Vec<Figure>,
    },
    /// A raster picture: the file the HTML page links (`src`) and its PNG bytes, which the PDF
    /// embeds.
    Image {
        /// The file name beside the HTML page.
        src: String,
        /// The PNG bytes.
        png: Vec<u8>,
        /// The `alt` text.
        alt: String,
        /// The caption.
        caption: String,
    },
}

/// One SVG figure.
#[derive(Debug, Clone)]
pub struct Figure {
    /// The SVG document.
    pub svg: String,
    /// Its caption, if any.
    pub caption: Option<String>,
    /// The widest it is drawn, CSS pixels.
    pub max_width_px: Option<u32>,
}

/// A table: rows of cells, the first `header_rows` repeated where it continues on a new page.
#[derive(Debug, Clone, Default)]
pub struct Table {
    /// The HTML `id`.
    pub id: Option<String>,
    /// The HTML `class`.
    pub class: Option<&'static str>,
    /// Wrapped in a horizontally scrolling `div` on the HTML page.
    pub scroll: bool,
    /// Rows repeated at the top of each PDF page the table runs over.
    pub header_rows: usize,
    /// Leading columns repeated when the PDF splits a table too wide for the page into parts
    /// (only where no cell spans columns); 0: never split.
    pub key_columns: usize,
    /// The rows.
    pub rows: Vec<Vec<Cell>>,
}

/// One table cell.
#[derive(Debug, Clone)]
pub struct Cell {
    /// The text; a `\n` breaks the line.
    pub text: String,
    /// A `th` (else a `td`).
    pub header: bool,
    /// The JSON pointer of the number it shows (`data-json`).
    pub json: Option<String>,
    /// The cell's CSS class (`n`: a right-aligned number).
    pub class: Option<&'static str>,
    /// The text sits in a `span` of this class (`pass`, `fail`: the verdict's colour).
    pub span: Option<&'static str>,
    /// Columns spanned.
    pub colspan: usize,
}

impl Cell {
    /// A `td` with `text`.
    pub fn td(text: impl Into<String>) -> Cell {
        Cell {
            text: text.into(),
            header: false,
            json: None,
            class: None,
            span: None,
            colspan: 1,
        }
    }

    /// A `th` with `text`.
    pub fn th(text: impl Into<String>) -> Cell {
        Cell {
            header: true,
            ..Cell::td(text)
        }
    }

    /// A `td` of class `n` (a number, right-aligned).
    pub fn n(text: impl Into<String>) -> Cell {
        Cell {
            class: Some("n"),
            ..Cell::td(text)
        }
    }

    /// This cell pointing at `ptr` in the JSON.
    pub fn at(self, ptr: impl Into<String>) -> Cell {
        Cell {
            json: Some(ptr.into()),
            ..self
        }
    }

    /// This cell spanning `n` columns.
    pub fn span_columns(self, n: usize) -> Cell {
        Cell { colspan: n, ..self }
    }

    /// This cell's text in a `span` of class `class`.
    pub fn in_span(self, class: &'static str) -> Cell {
        Cell {
            span: Some(class),
            ..self
        }
    }
}

/// The page as one self-contained HTML document with `css` inline.
pub fn html(title: &str, css: &str, blocks: &[Block]) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title><style>{css}</style></head><body>",
        escape(title)
    );
    for b in blocks {
        match b {
            Block::Title(t) => {
                let _ = writeln!(o, "<h1>{}</h1>", escape(t));
            }
            Block::Heading(t) => {
                let _ = writeln!(o, "<h2>{}</h2>", escape(t));
            }
            Block::Subheading(t) => {
                let _ = writeln!(o, "<h3>{}</h3>", escape(t));
            }
            Block::Para { class, text } => {
                let _ = match class {
                    Some(c) => writeln!(o, "<p class=\"{c}\">{}</p>", escape(text)),
                    None => writeln!(o, "<p>{}</p>", escape(text)),
                };
            }
            Block::Table(t) => table_html(&mut o, t),
            Block::Figures { class, figures } => {
                if let Some(c) = class {
                    let _ = writeln!(o, "<div class=\"{c}\">");
                }
                for f in figures {
                    if class.is_some() && f.caption.is_none() && f.max_width_px.is_none() {
                        o.push_str(&f.svg);
                        continue;
                    }
                    match f.max_width_px {
                        Some(w) => {
                            let _ = write!(o, "<figure style=\"max-width:{w}px\">");
                        }
                        None => o.push_str("<figure>"),
                    }
                    o.push_str(&f.svg);
                    if let Some(c) = &f.caption {
                        let _ = write!(o, "<figcaption>{}</figcaption>", escape(c));
                    }
                    o.push_str("</figure>\n");
                }
                if class.is_some() {
                    o.push_str("</div>\n");
                }
            }
            Block::Image {
                src, alt, caption, ..
            } => {
                let _ = writeln!(
                    o,
                    "<figure><img src=\"{}\" alt=\"{}\" style=\"max-width:100%\"><figcaption>{}</figcaption></figure>",
                    escape(src),
                    escape(alt),
                    escape(caption)
                );
            }
        }
    }
    o.push_str("</body></html>\n");
    o
}

fn table_html(o: &mut String, t: &Table) {
    if t.scroll {
        o.push_str("<div class=\"scroll\">");
    }
    o.push_str("<table");
    if let Some(c) = t.class {
        let _ = write!(o, " class=\"{c}\"");
    }
    if let Some(id) = &t.id {
        let _ = write!(o, " id=\"{}\"", escape(id));
    }
    o.push_str(">\n");
    for row in &t.rows {
        o.push_str("<tr>");
        for c in row {
            let tag = if c.header { "th" } else { "td" };
            let _ = write!(o, "<{tag}");
            if let Some(class) = c.class {
                let _ = write!(o, " class=\"{class}\"");
            }
            if c.colspan > 1 {
                let _ = write!(o, " colspan=\"{}\"", c.colspan);
            }
            if let Some(p) = &c.json {
                let _ = write!(o, " data-json=\"{}\"", escape(p));
            }
            o.push('>');
            let text = c
                .text
                .split('\n')
                .map(escape)
                .collect::<Vec<_>>()
                .join("<br>");
            match c.span {
                Some(s) => {
                    let _ = write!(o, "<span class=\"{s}\">{text}</span>");
                }
                None => o.push_str(&text),
            }
            let _ = write!(o, "</{tag}>");
        }
        o.push_str("</tr>\n");
    }
    o.push_str("</table>");
    if t.scroll {
        o.push_str("</div>");
    }
    o.push('\n');
}
