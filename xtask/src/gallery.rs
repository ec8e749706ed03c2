//! `target/demo/index.html`: a gallery of the demo figures that opens from disk in a browser.
//!
//! The page is self-contained (inline CSS, relative image links, no scripts), so it can be zipped
//! and mailed with the PNGs, and it says what each figure shows and the numbers behind it.

use gonio_canvas::svg::escape;
use std::fmt::Write as _;

/// One figure of the gallery.
pub struct Entry {
    /// File name of the PNG beside the page.
    pub file: String,
    /// Short title, e.g. "Fig. 4 — point versus goniometric lights".
    pub title: String,
    /// What the figure shows, in a sentence or two.
    pub caption: String,
    /// The numbers behind it: (name, value) rows, e.g. ("lights", "8").
    pub facts: Vec<(String, String)>,
}

/// The whole page for `entries`, with a header line describing the run (adapter, date, …).
pub fn page(entries: &[Entry], run_facts: &[(String, String)]) -> String {
    let mut html = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>gonio demo figures</title>\n<style>\n\
         body { font-family: system-ui, sans-serif; background: #18181c; color: #e8e8e8; margin: 2em; }\n\
         figure { margin: 0 0 3em 0; }\n img { max-width: 100%; border: 1px solid #444; }\n\
         figcaption { max-width: 70em; margin-top: .6em; line-height: 1.4; }\n\
         table { border-collapse: collapse; margin-top: .5em; font-size: 90%; }\n\
         td { padding: .15em 1em .15em 0; vertical-align: top; } td:first-child { color: #aaa; }\n\
         </style>\n</head>\n<body>\n<h1>gonio demo figures</h1>\n",
    );
    if !run_facts.is_empty() {
        html.push_str("<table>\n");
        for (k, v) in run_facts {
            let _ = writeln!(
                html,
                "<tr><td>{}</td><td>{}</td></tr>",
                escape(k),
                escape(v)
            );
        }
        html.push_str("</table>\n");
    }
    for e in entries {
        let _ = write!(
            html,
            "<figure id=\"{id}\">\n<h2>{title}</h2>\n<a href=\"{file}\"><img src=\"{file}\" alt=\"{title}\"></a>\n\
             <figcaption>{caption}\n<table>\n",
            id = escape(e.file.trim_end_matches(".png")),
            file = escape(&e.file),
            title = escape(&e.title),
            caption = escape(&e.caption),
        );
        for (k, v) in &e.facts {
            let _ = writeln!(
                html,
                "<tr><td>{}</td><td>{}</td></tr>",
                escape(k),
                escape(v)
            );
        }
        html.push_str("</table>\n</figcaption>\n</figure>\n");
    }
    html.push_str("</body>\n</html>\n");
    html
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn page_links_every_figure_and_shows_its_facts() {
        let entries = vec![Entry {
            file: "car.png".into(),
            title: "Car <showroom>".into(),
            caption: "The sedan.".into(),
            facts: vec![("lights".into(), "4".into())],
        }];
        let html = page(&entries, &[("adapter".into(), "llvmpipe".into())]);
        assert!(html.contains("<img src=\"car.png\""));
        assert!(html.contains("Car &lt;showroom&gt;"));
        assert!(html.contains("<td>lights</td><td>4</td>"));
        assert!(html.contains("<td>adapter</td><td>llvmpipe</td>"));
        assert!(!html.contains("<showroom>"));
    }
}
