//! `cargo xtask render`: the paper's figures as demos, rendered in-process with `gonio-render`.
//!
//! Every figure is a composite of renders of the committed scenes under `fixtures/scenes/`, with
//! labels drawn in, written to `target/demo/` next to an `index.html` gallery that says what each
//! figure shows and the numbers behind it. Output is deterministic for a given adapter: no clocks
//! or random numbers reach the pixels (render times appear only in the gallery text).
//!
//! One figure is one file here (a `Demo` method) and one row of [`FIGURES`], the table
//! `--only` picks from, in gallery order; what they all use (the renderer, one render at the
//! panel size, the facts of a caption, LDTs as pictures) is [`shots`].

mod car;
mod false_colour;
mod fig1;
mod fig4;
mod fig5;
mod fig6;
mod fig7;
mod fig8;
mod fig_area;
mod fig_calc;
mod fig_gltf;
mod fig_indirect;
mod fig_office;
mod fig_shadows;
mod shots;

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};

use shots::write_png;

use crate::gallery;
pub use shots::{Demo, Figure};

/// One figure: the name `--only` selects it by and how it is made.
pub struct FigureKind {
    /// Its name on the command line.
    pub name: &'static str,
    /// Renders it.
    pub render: fn(&Demo) -> Result<Figure>,
}

/// The figures, in gallery order.
pub const FIGURES: [FigureKind; 14] = [
    FigureKind {
        name: "fig1",
        render: Demo::fig1,
    },
    FigureKind {
        name: "fig4",
        render: Demo::fig4,
    },
    FigureKind {
        name: "fig5",
        render: Demo::fig5,
    },
    FigureKind {
        name: "fig6",
        render: Demo::fig6,
    },
    FigureKind {
        name: "fig7",
        render: Demo::fig7,
    },
    FigureKind {
        name: "fig8",
        render: Demo::fig8,
    },
    FigureKind {
        name: "car",
        render: Demo::car,
    },
    FigureKind {
        name: "false-colour",
        render: Demo::false_colour,
    },
    FigureKind {
        name: "fig-shadows",
        render: Demo::fig_shadows,
    },
    FigureKind {
        name: "fig-indirect",
        render: Demo::fig_indirect,
    },
    FigureKind {
        name: "fig-calc",
        render: Demo::fig_calc,
    },
    FigureKind {
        name: "fig-area",
        render: Demo::fig_area,
    },
    FigureKind {
        name: "fig-office",
        render: Demo::fig_office,
    },
    FigureKind {
        name: "fig-gltf",
        render: Demo::fig_gltf,
    },
];

/// The figures' names, comma-separated.
fn names() -> String {
    let names: Vec<&str> = FIGURES.iter().map(|f| f.name).collect();
    names.join(", ")
}

impl Demo {
    /// Renders the figure called `name` (one of [`FIGURES`]).
    pub fn figure(&self, name: &str) -> Result<Figure> {
        match FIGURES.iter().find(|f| f.name == name) {
            Some(f) => (f.render)(self),
            None => bail!("unknown figure `{name}`"),
        }
    }
}

/// `cargo xtask render --help`, the figures listed from the table.
fn usage() -> String {
    format!(
        "\
usage: cargo xtask render [--only NAME[,NAME…]] [--width W] [--out DIR]

Renders the demo figures into target/demo/ (or DIR) with an index.html gallery.
  --only      figures to render (comma-separated; default all):
              {}
  --width     width of one panel in pixels (default 640; height follows the scene's aspect)
  --out       output folder (default target/demo)
",
        names()
    )
}

/// Parsed command line.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Figures to render; all when empty.
    pub only: Vec<String>,
    /// Width of one panel, pixels.
    pub panel_width: u32,
    /// Output folder.
    pub out: PathBuf,
}

impl Options {
    /// Parses the arguments after `render`.
    pub fn parse(args: &[String], root: &Path) -> Result<Options> {
        let mut o = Options {
            only: Vec::new(),
            panel_width: 640,
            out: root.join("target/demo"),
        };
        let mut it = args.iter();
        while let Some(arg) = it.next() {
            let mut value = |name: &str| {
                it.next()
                    .cloned()
                    .with_context(|| format!("{name} needs a value\n\n{}", usage()))
            };
            match arg.as_str() {
                "--only" => {
                    for name in value("--only")?.split(',').filter(|s| !s.is_empty()) {
                        if !FIGURES.iter().any(|f| f.name == name) {
                            bail!("unknown figure `{name}`; the figures are {}", names());
                        }
                        o.only.push(name.to_string());
                    }
                }
                "--width" => {
                    let v = value("--width")?;
                    o.panel_width = v
                        .parse()
                        .ok()
                        .filter(|w| (64..=4096).contains(w))
                        .with_context(|| format!("--width must be 64..4096 pixels, got `{v}`"))?;
                }
                "--out" => o.out = PathBuf::from(value("--out")?),
                "-h" | "--help" => bail!("{}", usage()),
                other => bail!("unknown option `{other}`\n\n{}", usage()),
            }
        }
        Ok(o)
    }

    fn wants(&self, name: &str) -> bool {
        self.only.is_empty() || self.only.iter().any(|n| n == name)
    }
}

/// Entry point of `cargo xtask render`.
pub fn run(root: &Path, args: &[String]) -> Result<()> {
    let options = Options::parse(args, root)?;
    std::fs::create_dir_all(&options.out)
        .with_context(|| format!("cannot create {}", options.out.display()))?;
    let started = Instant::now();
    let demo = Demo::new(root, &options)?;
    println!("adapter: {}", demo.adapter);
    let mut entries = Vec::new();
    for name in FIGURES.iter().map(|f| f.name) {
        if !options.wants(name) {
            continue;
        }
        let t = Instant::now();
        let entry = demo
            .figure(name)
            .with_context(|| format!("figure {name} failed"))?;
        let path = options.out.join(&entry.gallery.file);
        write_png(&path, &entry.image)?;
        println!(
            "{name:>12}: {} ({}×{}, {} panel{}) in {:.1} s",
            path.display(),
            entry.image.width(),
            entry.image.height(),
            entry.panels.len(),
            if entry.panels.len() == 1 { "" } else { "s" },
            t.elapsed().as_secs_f64()
        );
        entries.push(entry.gallery);
    }
    let facts = vec![
        ("adapter".to_string(), demo.adapter.clone()),
        (
            "panel width".to_string(),
            format!("{} px", options.panel_width),
        ),
        (
            "total time".to_string(),
            format!("{:.1} s", started.elapsed().as_secs_f64()),
        ),
    ];
    let html = gallery::page(&entries, &facts);
    let index = options.out.join("index.html");
    gonio_files::write_atomic(&index, html.as_bytes())?;
    println!("gallery: {}", index.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &[&str]) -> Vec<String> {
        s.iter().map(|a| a.to_string()).collect()
    }

    #[test]
    fn options_parse_and_reject() {
        let root = Path::new("/r");
        let o = Options::parse(&args(&["--only", "fig5,car", "--width", "200"]), root).unwrap();
        assert_eq!(o.only, vec!["fig5", "car"]);
        assert_eq!(o.panel_width, 200);
        assert_eq!(o.out, PathBuf::from("/r/target/demo"));
        assert!(o.wants("car") && !o.wants("fig4"));
        assert!(Options::parse(&args(&["--only", "fig2"]), root).is_err());
        assert!(Options::parse(&args(&["--width", "10"]), root).is_err());
        assert!(Options::parse(&args(&["--frobnicate"]), root).is_err());
        assert!(Options::parse(&args(&["--only"]), root).is_err());
    }
}
