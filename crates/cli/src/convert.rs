//! `ies2ldt`: photometric files (IES or EULUMDAT, told apart by content) to Light Distribution
//! Textures, one at a time or in batches, and the polar candela diagram. The output is always a
//! texture (`.hdr`, `.exr`), whatever the input's extension: an EULUMDAT `x.ldt` gives `x.hdr`.
//!
//! ```text
//! ies2ldt INPUT.ies [-o OUT.hdr|OUT.exr] [--size 512] [--samples 4] [--force]
//! ies2ldt INPUT... --out-dir DIR [--format hdr|exr]        # batch: files and folders (recursive)
//! ies2ldt INPUT.ies --diagram polar.svg|polar.png         # the polar candela diagram
//! ies2ldt --guide 512 -o guide.png [--from FILE]          # the layout's guide layer
//! ```
//!
//! Everything here returns values; the binary prints them. Outputs are written atomically
//! (gonio-files: a temporary file in the destination folder, then a rename), an existing output
//! is kept unless `--force`, and an input is never overwritten, `--force` or not.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use gonio_ldt::{BakeOptions, Format, Ldt};
use gonio_photometry::Distribution;
use rayon::prelude::*;

use gonio_ldt::diagram::Diagram;

use crate::options::{by_extension, refuse_existing, refuse_overwriting_inputs, write_output};

/// The LDT file formats `ies2ldt` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum OutFormat {
    /// Radiance RGBE `.hdr`.
    Hdr,
    /// OpenEXR `.exr` (32-bit float).
    Exr,
}

impl OutFormat {
    fn format(self) -> Format {
        match self {
            OutFormat::Hdr => Format::Hdr,
            OutFormat::Exr => Format::Exr,
        }
    }
}

/// Arguments of `ies2ldt`.
#[derive(Debug, Clone, clap::Parser)]
#[command(
    name = "ies2ldt",
    version,
    about = "Convert IES or EULUMDAT photometric files to Light Distribution Textures (.hdr, .exr)",
    after_help = "Examples:\n  ies2ldt downlight.ies                     writes downlight.hdr beside it\n  \
                  ies2ldt downlight.ies -o downlight.exr --size 1024\n  \
                  ies2ldt catalogue.ldt                     an EULUMDAT file: writes catalogue.hdr\n  \
                  ies2ldt lights/ more.ies --out-dir ldt/   converts every .ies and .ldt, in parallel\n  \
                  ies2ldt downlight.ies --diagram polar.svg\n  \
                  ies2ldt --guide 512 -o guide.png          the layout's angles, a layer to paint on\n  \
                  ies2ldt --guide 512 --from x.ies -o start.png   the guide over a real LDT"
)]
pub struct Args {
    /// IES or EULUMDAT files; with --out-dir also folders, searched recursively for *.ies, *.ldt.
    #[arg(required_unless_present = "guide")]
    pub inputs: Vec<PathBuf>,
    /// The LDT to write (.hdr or .exr); default: the input's name with the format's extension.
    #[arg(short, long, conflicts_with = "out_dir")]
    pub output: Option<PathBuf>,
    /// Batch mode: write one LDT per input into this folder (made if missing).
    #[arg(long)]
    pub out_dir: Option<PathBuf>,
    /// The LDT format; default hdr, or the extension of -o.
    #[arg(long, value_enum)]
    pub format: Option<OutFormat>,
    /// LDT side length in texels.
    #[arg(long, default_value_t = 512, value_parser = clap::value_parser!(u32).range(16..=8192))]
    pub size: u32,
    /// Supersamples per texel along each axis (samples² per texel).
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(1..=16))]
    pub samples: u32,
    /// Replace outputs that already exist.
    #[arg(long)]
    pub force: bool,
    /// Also (or, without -o, only) write the polar candela diagram: .svg or .png.
    #[arg(long, conflicts_with = "out_dir")]
    pub diagram: Option<PathBuf>,
    /// Write the guide layer instead: a transparent PNG of this side (θ rings, φ spokes, rim)
    /// to -o OUT.png.
    #[arg(long, value_name = "SIZE", conflicts_with_all = ["inputs", "out_dir", "diagram"],
          value_parser = clap::value_parser!(u32).range(16..=8192))]
    pub guide: Option<u32>,
    /// With --guide: draw it over this distribution (IES, EULUMDAT or an LDT image).
    #[arg(long, value_name = "FILE", requires = "guide")]
    pub from: Option<PathBuf>,
}

pub use crate::Failure;

/// What a run did.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct Outcome {
    /// Files written, in input order.
    pub written: Vec<PathBuf>,
    /// Inputs that could not be converted, with the reason, in input order.
    pub failed: Vec<(PathBuf, String)>,
    /// Whether this was a batch (`--out-dir`) run.
    pub batch: bool,
    /// What the IES parser found odd in a single input (batches stay quiet about it).
    pub warnings: Vec<String>,
}

impl Outcome {
    /// The closing line of a batch: `converted N, failed M`.
    pub fn summary(&self) -> String {
        format!(
            "converted {}, failed {}",
            self.written.len(),
            self.failed.len()
        )
    }
}

/// Reads one photometric file (IES or EULUMDAT): its distribution, its file name and the parser's warnings.
fn load(input: &Path) -> Result<(Distribution, String, Vec<String>), Failure> {
    let bytes = crate::options::read_input(input, "the input")?;
    // IES or EULUMDAT, by content: the output is a texture whatever the input's extension.
    let file = gonio_photometry::read(&bytes)
        .map_err(|e| Failure::BadInput(format!("{}: {e}", input.display())))?;
    let dist: Distribution = file.distribution();
    if dist.max_candela().is_nan() || dist.max_candela() <= 0.0 {
        return Err(Failure::BadInput(format!(
            "{}: every candela value is zero; there is no distribution to bake",
            input.display()
        )));
    }
    let name = input
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let warnings = file
        .warnings()
        .iter()
        .map(|w| format!("{}: warning: {w}", input.display()))
        .collect();
    Ok((dist, name, warnings))
}

fn bake_options(args: &Args, source: String) -> BakeOptions {
    BakeOptions {
        size: args.size,
        samples: args.samples,
        source: Some(source),
    }
}

fn ldt_format_of(path: &Path) -> Result<OutFormat, Failure> {
    let formats = [("hdr", OutFormat::Hdr), ("exr", OutFormat::Exr)];
    by_extension(path, &formats, "the output", ".hdr or .exr")
}

/// Runs `ies2ldt`. `progress`: draw a progress bar on stderr during a batch (the binary passes
/// whether stderr is a terminal).
pub fn run(args: &Args, progress: bool) -> Result<Outcome, Failure> {
    if let Some(size) = args.guide {
        return run_guide(args, size);
    }
    if args.out_dir.is_some() {
        return run_batch(args, progress);
    }
    if args.inputs.len() > 1 {
        return Err(Failure::BadInput(format!(
            "{} inputs given; convert several at once with --out-dir DIR",
            args.inputs.len()
        )));
    }
    let input = &args.inputs[0];
    if input.is_dir() {
        return Err(Failure::BadInput(format!(
            "{} is a folder; convert folders with --out-dir DIR",
            input.display()
        )));
    }
    let ldt_out = match (&args.output, &args.diagram) {
        (Some(o), _) => {
            let f = ldt_format_of(o)?;
            if let Some(asked) = args.format.filter(|&a| a != f) {
                return Err(Failure::BadInput(format!(
                    "--format {asked:?} disagrees with the extension of {}",
                    o.display()
                )));
            }
            Some((o.clone(), f))
        }
        (None, Some(_)) => None,
        (None, None) => {
            let f = args.format.unwrap_or(OutFormat::Hdr);
            Some((input.with_extension(f.format().extension()), f))
        }
    };
    let diagram = match &args.diagram {
        Some(p) => {
            let kinds = [("svg", false), ("png", true)];
            let png = by_extension(p, &kinds, "the diagram", ".svg or .png")?;
            Some((p.clone(), png))
        }
        None => None,
    };
    // Check both outputs before any work, so a refusal costs nothing and writes nothing.
    for path in ldt_out
        .iter()
        .map(|o| &o.0)
        .chain(diagram.iter().map(|d| &d.0))
    {
        refuse_overwriting_inputs(path, std::slice::from_ref(input))?;
        refuse_existing(path, args.force)?;
    }
    let (dist, name, warnings) = load(input)?;
    let mut outcome = Outcome {
        warnings,
        ..Outcome::default()
    };
    if let Some((path, f)) = ldt_out {
        let ldt = Ldt::bake(&dist, &bake_options(args, name.clone()));
        let bytes = ldt
            .encode(f.format())
            .map_err(|e| Failure::Failed(format!("{}: {e}", path.display())))?;
        write_output(&path, &bytes, args.force, &args.inputs)?;
        outcome.written.push(path);
    }
    if let Some((path, png)) = diagram {
        let d = Diagram::polar(|t, p| dist.intensity(t, p), 800, &name);
        let bytes = if png {
            d.to_png()
                .map_err(|e| Failure::Failed(format!("{}: {e}", path.display())))?
        } else {
            d.to_svg().into_bytes()
        };
        write_output(&path, &bytes, args.force, &args.inputs)?;
        outcome.written.push(path);
    }
    Ok(outcome)
}

/// `--guide SIZE -o OUT.png [--from FILE]`: the guide layer, alone or over a distribution.
fn run_guide(args: &Args, size: u32) -> Result<Outcome, Failure> {
    let Some(out) = &args.output else {
        return Err(Failure::BadInput(
            "--guide needs -o OUT.png, the file to write".into(),
        ));
    };
    by_extension(out, &[("png", ())], "the guide", ".png")?;
    let inputs: Vec<PathBuf> = args.from.iter().cloned().collect();
    refuse_overwriting_inputs(out, &inputs)?;
    refuse_existing(out, args.force)?;
    let mut outcome = Outcome::default();
    let guide = match &args.from {
        None => gonio_ldt::guide::Guide::new(size)
            .map_err(|e| Failure::BadInput(format!("--guide {size}: {e}")))?,
        Some(from) => {
            let ldt = ldt_at_size(from, size, &mut outcome.warnings)?;
            gonio_ldt::guide::Guide::over(&ldt)
        }
    };
    let bytes = guide
        .to_png()
        .map_err(|e| Failure::Failed(format!("{}: {e}", out.display())))?;
    write_output(out, &bytes, args.force, &inputs)?;
    outcome.written.push(out.clone());
    Ok(outcome)
}

/// The distribution in `path` (IES, EULUMDAT or an LDT image, by content) as a `size`² LDT: a
/// photometric file is baked, an image of another size resampled through its own sampler.
fn ldt_at_size(path: &Path, size: u32, warnings: &mut Vec<String>) -> Result<Ldt, Failure> {
    let bytes = crate::options::read_input(path, "the distribution")?;
    let bad = |e: &dyn std::fmt::Display| Failure::BadInput(format!("{}: {e}", path.display()));
    let opts = BakeOptions {
        size,
        samples: 2,
        source: None,
    };
    match gonio_ldt::kind_of(&bytes).map_err(|e| bad(&e))? {
        gonio_ldt::Kind::Image(format) => {
            let ldt = Ldt::decode(&bytes, format).map_err(|e| bad(&e))?;
            if ldt.size() == size {
                return Ok(ldt);
            }
            Ok(Ldt::bake_fn(|t, p| ldt.intensity_angles(t, p), &opts))
        }
        gonio_ldt::Kind::Photometry(_) => {
            let (dist, _, w) = load(path)?;
            warnings.extend(w);
            Ok(Ldt::bake(&dist, &opts))
        }
    }
}

/// One conversion of a batch.
#[derive(Debug, Clone)]
struct Job {
    input: PathBuf,
    output: PathBuf,
}

/// Every `.ies` and EULUMDAT `.ldt` (any case) under `dir`, sorted, with its path relative to `dir`.
fn walk(dir: &Path, rel: &Path, out: &mut Vec<(PathBuf, PathBuf)>) -> std::io::Result<()> {
    let mut entries: Vec<_> = std::fs::read_dir(dir)?.collect::<Result<_, _>>()?;
    entries.sort_by_key(|e| e.file_name());
    for e in entries {
        let path = e.path();
        let rel = rel.join(e.file_name());
        if path.is_dir() {
            walk(&path, &rel, out)?;
        } else if matches!(
            gonio_files::extension(&path).as_deref(),
            Some("ies" | "ldt")
        ) {
            out.push((path, rel));
        }
    }
    Ok(())
}

fn run_batch(args: &Args, progress: bool) -> Result<Outcome, Failure> {
    let out_dir = args.out_dir.as_ref().expect("batch mode has --out-dir");
    let format = args.format.unwrap_or(OutFormat::Hdr).format();
    let mut outcome = Outcome {
        batch: true,
        ..Outcome::default()
    };
    let mut jobs = Vec::new();
    for input in &args.inputs {
        if input.is_dir() {
            let mut found = Vec::new();
            if let Err(e) = walk(input, Path::new(""), &mut found) {
                outcome
                    .failed
                    .push((input.clone(), format!("cannot read the folder: {e}")));
                continue;
            }
            if found.is_empty() {
                outcome.failed.push((
                    input.clone(),
                    "the folder holds no .ies or .ldt files".into(),
                ));
            }
            // Folders keep their structure under the output folder, so equal names in
            // different sub-folders do not collide.
            for (path, rel) in found {
                jobs.push(Job {
                    input: path,
                    output: out_dir.join(rel).with_extension(format.extension()),
                });
            }
        } else {
            let name = input.file_name().map(PathBuf::from).unwrap_or_default();
            jobs.push(Job {
                input: input.clone(),
                output: out_dir.join(name).with_extension(format.extension()),
            });
        }
    }
    std::fs::create_dir_all(out_dir).map_err(|e| {
        Failure::Failed(format!(
            "{}: cannot create the folder: {e}",
            out_dir.display()
        ))
    })?;
    // Two inputs must not race for one output: the later one fails.
    let mut seen: std::collections::HashMap<PathBuf, PathBuf> = std::collections::HashMap::new();
    let mut unique = Vec::new();
    for job in jobs {
        if let Some(first) = seen.get(&job.output) {
            outcome.failed.push((
                job.input.clone(),
                format!(
                    "its output {} is also the output of {}",
                    job.output.display(),
                    first.display()
                ),
            ));
        } else {
            seen.insert(job.output.clone(), job.input.clone());
            unique.push(job);
        }
    }
    let all_inputs: Vec<PathBuf> = unique.iter().map(|j| j.input.clone()).collect();
    let bar = progress.then(|| {
        let bar = indicatif::ProgressBar::new(unique.len() as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} {wide_msg}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    });
    let results: Mutex<Vec<(usize, Result<PathBuf, String>)>> = Mutex::new(Vec::new());
    unique.par_iter().enumerate().for_each(|(k, job)| {
        let r = convert_one(args, job, format, &all_inputs).map_err(|f| f.message().to_owned());
        if let Some(bar) = &bar {
            bar.set_message(job.input.display().to_string());
            bar.inc(1);
        }
        results
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .push((k, r));
    });
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let mut results = results.into_inner().unwrap_or_else(|p| p.into_inner());
    results.sort_by_key(|r| r.0);
    for (k, r) in results {
        match r {
            Ok(path) => outcome.written.push(path),
            Err(reason) => outcome.failed.push((unique[k].input.clone(), reason)),
        }
    }
    Ok(outcome)
}

fn convert_one(
    args: &Args,
    job: &Job,
    format: Format,
    inputs: &[PathBuf],
) -> Result<PathBuf, Failure> {
    refuse_existing(&job.output, args.force)?;
    let (dist, name, _) = load(&job.input)?;
    let ldt = Ldt::bake(&dist, &bake_options(args, name));
    let bytes = ldt
        .encode(format)
        .map_err(|e| Failure::Failed(format!("{}: {e}", job.output.display())))?;
    if let Some(dir) = job.output.parent() {
        std::fs::create_dir_all(dir).map_err(|e| {
            Failure::Failed(format!("{}: cannot create the folder: {e}", dir.display()))
        })?;
    }
    write_output(&job.output, &bytes, args.force, inputs)?;
    Ok(job.output.clone())
}
