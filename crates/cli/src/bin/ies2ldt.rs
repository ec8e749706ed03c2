//! `ies2ldt`: convert IES files to Light Distribution Textures.
#![allow(clippy::print_stderr)]

fn main() -> std::process::ExitCode {
    // Conversion lands with the LDT issue; until then say so instead of silently doing nothing.
    eprintln!("ies2ldt: not yet implemented");
    std::process::ExitCode::from(1)
}
