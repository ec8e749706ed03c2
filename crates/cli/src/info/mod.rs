//! `gonio info FILE [--json]`: what a lighting designer checks in a photometric file.
//!
//! This module reads the file once, tells its kind from its bytes (an image signature means a
//! Light Distribution Texture, whatever the name; the EULUMDAT line layout means EULUMDAT,
//! whatever the name, `.ldt` included; else an IES file) and hands the bytes to the kind's
//! report: [`ies`] (LM-63), [`eulumdat`] or [`ldt`] (`.hdr`, `.exr`, `.png`). Each report renders a
//! table or one JSON object with the shared helpers in [`output`]. Dependencies go one way:
//! this dispatcher → the reports → `output`. A new kind is a new report module and one arm in
//! [`run`]. Rendering is separate from printing so the binary stays a thin shell and the output
//! can be tested without a terminal.

use std::path::PathBuf;

use gonio_ldt::Format;

pub mod eulumdat;
pub mod ies;
pub mod ldt;
pub mod output;

pub use crate::Failure;
pub use ies::{Report, report, to_json, to_table};

/// Arguments of `gonio info`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// The photometric file (IES LM-63 or EULUMDAT, told apart by content) or LDT image (.hdr,
    /// .exr, .png) to read.
    pub file: PathBuf,
    /// For EULUMDAT files with several lamp sets: the set the numbers are for (from 1).
    #[arg(long, default_value_t = 1)]
    pub lamp_set: usize,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// What a file holds, as far as `info` is concerned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Ies,
    Eulumdat,
    Ldt(Format),
}

/// The kind of `bytes`, by content alone ([`gonio_ldt::kind_of`]): an image signature means an
/// LDT, the EULUMDAT line layout EULUMDAT, anything else is read as IES, whose parser then says
/// what is wrong (with line and column).
fn kind(bytes: &[u8]) -> Kind {
    match gonio_ldt::kind_of(bytes) {
        Ok(gonio_ldt::Kind::Image(format)) => Kind::Ldt(format),
        Ok(gonio_ldt::Kind::Photometry(gonio_photometry::Format::Eulumdat)) => Kind::Eulumdat,
        Ok(gonio_ldt::Kind::Photometry(gonio_photometry::Format::Ies)) | Err(_) => Kind::Ies,
    }
}

/// Run `gonio info`: the text to print on stdout, or the failure.
pub fn run(args: &Args) -> Result<String, Failure> {
    let bytes = crate::options::read_input(&args.file, "the file")?;
    match kind(&bytes) {
        Kind::Ldt(format) => ldt::describe(&args.file, &bytes, format, args.json),
        Kind::Eulumdat => {
            let file = gonio_photometry::eulumdat::parse(&bytes)
                .map_err(|e| Failure::BadInput(format!("{}: {e}", args.file.display())))?;
            eulumdat::run(&args.file, file, args.lamp_set, args.json)
        }
        Kind::Ies if args.lamp_set != 1 => Err(Failure::BadInput(format!(
            "{}: --lamp-set {}: an IES file has one lamp set",
            args.file.display(),
            args.lamp_set
        ))),
        Kind::Ies => {
            let r = ies::report_bytes(&args.file, &bytes)?;
            if args.json {
                output::json_text(&to_json(&r))
            } else {
                Ok(to_table(&r))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_kind_comes_from_the_bytes_never_the_name() {
        let exr = [0x76, 0x2f, 0x31, 0x01, 0, 0];
        assert_eq!(kind(&exr), Kind::Ldt(Format::Exr));
        assert_eq!(kind(b"IESNA:LM-63-2002\nTILT=NONE\n"), Kind::Ies);
        // EULUMDAT by its line layout (`.ldt` also names our textures).
        assert_eq!(kind(b"ACME\n1\n2\n36\n"), Kind::Eulumdat);
        // Neither: the IES parser reports what is wrong.
        assert_eq!(kind(b"hello"), Kind::Ies);
    }
}
