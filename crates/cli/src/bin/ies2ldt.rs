//! `ies2ldt`: convert IES files to Light Distribution Textures (see `gonio_cli::convert`).
#![allow(clippy::print_stdout, clippy::print_stderr)]

use std::io::IsTerminal;
use std::process::ExitCode;

use clap::Parser;
use gonio_cli::convert;

fn main() -> ExitCode {
    let args = convert::Args::parse();
    match convert::run(&args, std::io::stderr().is_terminal()) {
        Ok(outcome) => {
            for w in &outcome.warnings {
                eprintln!("ies2ldt: {w}");
            }
            for (input, reason) in &outcome.failed {
                // Batch reasons already name the file when it matters; add the input for context.
                if reason.contains(&input.display().to_string()) {
                    eprintln!("ies2ldt: {reason}");
                } else {
                    eprintln!("ies2ldt: {}: {reason}", input.display());
                }
            }
            if outcome.batch {
                eprintln!("{}", outcome.summary());
            } else {
                for path in &outcome.written {
                    eprintln!("ies2ldt: wrote {}", path.display());
                }
            }
            if outcome.failed.is_empty() {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            }
        }
        Err(f) => {
            eprintln!("ies2ldt: {}", f.message());
            ExitCode::from(f.exit_code())
        }
    }
}
