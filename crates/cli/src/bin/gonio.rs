//! `gonio`: inspect, render and view goniometric lighting.
#![allow(clippy::print_stdout, clippy::print_stderr)]

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use gonio_cli::{Failure, calc, info, photometry_convert, render, view};

#[derive(Parser)]
#[command(
    name = "gonio",
    version,
    about = "Inspect, render and view goniometric lighting"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print the photometry of an IES or EULUMDAT file: flux, peak candela, beam angles…
    Info(info::Args),
    /// Convert a photometric file between IES (LM-63-2019) and EULUMDAT (format from -o's extension)
    Convert(photometry_convert::Args),
    /// Render a scene file to a PNG (and linear EXRs of luminance and illuminance)
    Render(Box<render::Args>),
    /// Compute the direct illuminance on a scene's calculation grids: Ē, Emin, U0, PASS/FAIL
    Calc(calc::Args),
    /// Open a scene in a window: move, dim, recolour and switch luminaires live; Ctrl+S saves
    View(view::ViewArgs),
    /// Light the test room with one LDT image or IES/EULUMDAT file, reloading it on every save
    Preview(view::PreviewArgs),
}

fn main() -> ExitCode {
    match Cli::parse().command {
        Command::Info(args) => match info::run(&args) {
            Ok(text) => {
                print!("{text}");
                ExitCode::SUCCESS
            }
            Err(f) => fail("info", &f),
        },
        Command::Convert(args) => {
            match photometry_convert::run(&args, &mut |w| eprintln!("gonio convert: {w}")) {
                Ok(line) => {
                    println!("{line}");
                    ExitCode::SUCCESS
                }
                Err(f) => fail("convert", &f),
            }
        }
        Command::Render(args) => {
            match render::run(&args, &mut |line| eprintln!("gonio render: {line}")) {
                Ok(_) => ExitCode::SUCCESS,
                Err(f) => fail("render", &f),
            }
        }
        Command::Calc(args) => match calc::run(&args, &mut |l| eprintln!("gonio calc: {l}")) {
            Ok(outcome) => {
                print!("{}", outcome.text);
                if args.check && !outcome.all_pass {
                    eprintln!("gonio calc: a requirement is not met");
                    ExitCode::from(calc::EXIT_REQUIREMENT_FAILED)
                } else {
                    ExitCode::SUCCESS
                }
            }
            Err(f) => fail("calc", &f),
        },
        Command::View(args) => match view::view(&args, &mut |l| eprintln!("gonio view: {l}")) {
            Ok(()) => ExitCode::SUCCESS,
            Err(f) => fail("view", &f),
        },
        Command::Preview(args) => {
            match view::preview(&args, &mut |l| eprintln!("gonio preview: {l}")) {
                Ok(()) => ExitCode::SUCCESS,
                Err(f) => fail("preview", &f),
            }
        }
    }
}

/// Reports a failed subcommand on stderr and gives its exit code.
fn fail(command: &str, f: &Failure) -> ExitCode {
    eprintln!("gonio {command}: {}", f.message());
    ExitCode::from(f.exit_code())
}
