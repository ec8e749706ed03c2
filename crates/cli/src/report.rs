//! `gonio report FILE -o sheet.html|.pdf|.json|.svg`: the photometric data sheet of an IES or
//! EULUMDAT file (computed by `gonio-datasheet`): one self-contained HTML page, the same as A4
//! PDF pages (vector plots, text in an embedded font), every number as JSON, or the polar and
//! linear candela plots as one SVG page.
//!
//! The input is told apart by content; the output format comes from OUT's extension. The write
//! is atomic, never replaces an input, and replaces an existing OUT only with `--force`. Exit
//! codes: 0 ok, 1 failure (OUT exists, the write failed), 2 bad input (unreadable or invalid
//! FILE, a bad extension, a lamp set the file lacks).

use std::path::PathBuf;

use gonio_datasheet::Datasheet;

use crate::Failure;

/// Arguments of `gonio report`.
#[derive(Debug, Clone, clap::Args)]
#[command(
    after_help = "Examples:\n  gonio report downlight.ies -o downlight.html    the data sheet page\n  \
                  gonio report downlight.ies -o downlight.pdf     the same, A4 PDF pages\n  \
                  gonio report catalogue.ldt -o catalogue.json    every number\n  \
                  gonio report spot.ies -o spot.svg               polar and linear plots"
)]
pub struct Args {
    /// The photometric file to read (IES or EULUMDAT, told apart by content).
    pub input: PathBuf,
    /// The file to write: `.html` (the sheet), `.pdf` (the sheet on A4 pages), `.json` (every
    /// number) or `.svg` (the plots); the extension decides.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Replace OUT if it exists (never an input).
    #[arg(long)]
    pub force: bool,
    /// For EULUMDAT input with several lamp sets: the set the sheet is for (from 1).
    #[arg(long, default_value_t = 1)]
    pub lamp_set: usize,
}

/// What OUT's extension asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Target {
    Html,
    Pdf,
    Json,
    Svg,
}

/// Run `gonio report`: the line to print on success, or the failure. Parser warnings about the
/// input go to `warn`.
pub fn run(args: &Args, warn: &mut dyn FnMut(String)) -> Result<String, Failure> {
    let (input, output) = (&args.input, &args.output);
    let target = crate::options::by_extension(
        output,
        &[
            ("html", Target::Html),
            ("htm", Target::Html),
            ("pdf", Target::Pdf),
            ("json", Target::Json),
            ("svg", Target::Svg),
        ],
        "the output",
        ".html (the data sheet), .pdf (the data sheet, A4), .json (every number) or .svg (the plots)",
    )?;
    if args.lamp_set == 0 {
        return Err(Failure::BadInput(
            "--lamp-set 0: lamp sets are numbered from 1".into(),
        ));
    }
    let bytes = crate::options::read_input(input, "the input")?;
    crate::options::refuse_overwriting_inputs(output, std::slice::from_ref(input))?;
    let bad = |e: String| Failure::BadInput(format!("{}: {e}", input.display()));
    let p = gonio_photometry::read(&bytes).map_err(|e| bad(e.to_string()))?;
    for w in p.warnings() {
        warn(format!("{}: warning: {w}", input.display()));
    }
    let name = input.file_name().map_or_else(
        || input.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let sheet =
        Datasheet::from_photometry(&p, &name, args.lamp_set - 1).map_err(|e| bad(e.to_string()))?;
    let failed = |e: gonio_datasheet::Error| Failure::Failed(e.to_string());
    let bytes = match target {
        Target::Html => gonio_datasheet::html::page(&sheet).into_bytes(),
        Target::Pdf => gonio_datasheet::pdf::sheet(&sheet).map_err(failed)?,
        Target::Json => sheet.to_json().map_err(failed)?.into_bytes(),
        Target::Svg => gonio_datasheet::plot::figures_svg(&sheet.figures).into_bytes(),
    };
    crate::options::write_output(output, &bytes, args.force, std::slice::from_ref(input))?;
    Ok(format!(
        "wrote {} (data sheet of {})",
        output.display(),
        input.display()
    ))
}
