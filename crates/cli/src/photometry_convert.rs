//! `gonio convert IN -o OUT`: a photometric file from one format to the other.
//!
//! The input is IES or EULUMDAT, told apart by content; the output format comes from OUT's
//! extension: `.ies` writes IES LM-63-2019, `.ldt` writes EULUMDAT (the tightest symmetry that
//! holds exactly, else Isym 0). The write is atomic (`options::write_output`, through gonio-files),
//! never replaces an input, and
//! replaces an existing OUT only with `--force`. Exit codes as `ies2ldt`: 0 ok, 1 failure (OUT
//! exists, the write failed), 2 bad input (unreadable or invalid IN, a bad extension, a lamp set
//! the file lacks, a distribution the target format cannot hold).

use std::path::{Path, PathBuf};

use crate::Failure;

/// Arguments of `gonio convert`.
#[derive(Debug, Clone, clap::Args)]
#[command(
    after_help = "Examples:\n  gonio convert downlight.ies -o downlight.ldt     IES to EULUMDAT\n  \
                  gonio convert catalogue.ldt -o catalogue.ies     EULUMDAT to IES LM-63-2019\n  \
                  gonio convert two-sets.ldt -o b.ies --lamp-set 2"
)]
pub struct Args {
    /// The photometric file to read (IES or EULUMDAT, told apart by content).
    pub input: PathBuf,
    /// The file to write: `.ies` (IES LM-63-2019) or `.ldt` (EULUMDAT).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Replace OUT if it exists (never an input).
    #[arg(long)]
    pub force: bool,
    /// For EULUMDAT input with several lamp sets: the set whose flux scales the candela (from 1).
    /// Writing EULUMDAT keeps every set.
    #[arg(long, default_value_t = 1)]
    pub lamp_set: usize,
}

/// The target format named by an output path's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Target {
    Ies,
    Eulumdat,
}

fn target_of(path: &Path) -> Result<Target, Failure> {
    let targets = [("ies", Target::Ies), ("ldt", Target::Eulumdat)];
    let expected = ".ies (IES LM-63-2019) or .ldt (EULUMDAT)";
    crate::options::by_extension(path, &targets, "the output", expected)
}

/// Run `gonio convert`: the line to print on success (what was written), or the failure.
/// Parser warnings about the input go to `warn`.
pub fn run(args: &Args, warn: &mut dyn FnMut(String)) -> Result<String, Failure> {
    let (input, output) = (&args.input, &args.output);
    let target = target_of(output)?;
    if args.lamp_set == 0 {
        return Err(Failure::BadInput(
            "--lamp-set 0: lamp sets are numbered from 1".into(),
        ));
    }
    let bytes = crate::options::read_input(input, "the input")?;
    crate::options::refuse_overwriting_inputs(output, std::slice::from_ref(input))?;
    let bad = |e: gonio_photometry::Error| Failure::BadInput(format!("{}: {e}", input.display()));
    let p = gonio_photometry::read(&bytes).map_err(bad)?;
    for w in p.warnings() {
        warn(format!("{}: warning: {w}", input.display()));
    }
    let set = args.lamp_set - 1;
    let text = match target {
        Target::Ies => gonio_photometry::to_ies(&p, set),
        Target::Eulumdat => gonio_photometry::to_eulumdat(&p, set),
    }
    .map_err(bad)?;
    crate::options::write_output(
        output,
        text.as_bytes(),
        args.force,
        std::slice::from_ref(input),
    )?;
    let (from, to) = (
        p.format().name(),
        match target {
            Target::Ies => "IES LM-63-2019",
            Target::Eulumdat => "EULUMDAT",
        },
    );
    Ok(format!(
        "wrote {} ({to}, from {from} {})",
        output.display(),
        input.display()
    ))
}
