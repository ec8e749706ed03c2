//! `gonio`: inspect, render and view goniometric lighting.
#![allow(clippy::print_stdout, clippy::print_stderr)]

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use gonio_cli::{calc, catalogue, fill, info, new, photometry_convert, render, report, view};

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
    /// Make a starting scene: `gonio new room DIR --size 6x4x2.8` (a room, its reflectances, a work plane)
    New(new::Args),
    /// Print the photometry of an IES or EULUMDAT file: flux, peak candela, beam angles…
    Info(info::Args),
    /// Convert a photometric file between IES (LM-63-2019) and EULUMDAT (format from -o's extension)
    Convert(photometry_convert::Args),
    /// Write the photometric data sheet of an IES or EULUMDAT file (.html, .json or .svg by -o)
    Report(report::Args),
    /// Render a scene file to a PNG (and linear EXRs of luminance and illuminance)
    Render(Box<render::Args>),
    /// Compute the direct illuminance on a scene's calculation grids: Ē, Emin, U0, PASS/FAIL
    Calc(calc::Args),
    /// Open a scene in a window: move, dim, recolour and switch luminaires live; Ctrl+S saves
    View(view::ViewArgs),
    /// Light the test room with one LDT image or IES/EULUMDAT file, reloading it on every save
    Preview(view::PreviewArgs),
    /// Index luminaire files into an SQLite catalogue and find those closest to a distribution
    Catalogue(catalogue::Args),
}

fn main() -> ExitCode {
    let (name, result) = match Cli::parse().command {
        Command::New(args) => (
            "new",
            new::run(&args).map(|text| {
                println!("{text}");
                ExitCode::SUCCESS
            }),
        ),
        Command::Info(args) => (
            "info",
            info::run(&args).map(|text| {
                print!("{text}");
                ExitCode::SUCCESS
            }),
        ),
        Command::Convert(args) => (
            "convert",
            photometry_convert::run(&args, &mut say("convert")).map(|line| {
                println!("{line}");
                ExitCode::SUCCESS
            }),
        ),
        Command::Report(args) => (
            "report",
            report::run(&args, &mut say("report")).map(|line| {
                println!("{line}");
                ExitCode::SUCCESS
            }),
        ),
        Command::Render(args) => ("render", render::run(&args, &mut say("render")).map(ok)),
        Command::Calc(args) if args.fill.is_some() => (
            "calc",
            fill::run(
                &args,
                args.fill.as_deref().unwrap_or_default(),
                &mut say("calc"),
                &mut |line| println!("{line}"),
            )
            .map(|outcome| {
                print!("{}", outcome.text);
                if outcome.all_pass {
                    ExitCode::SUCCESS
                } else {
                    eprintln!("gonio calc: no layout meets the requirement");
                    ExitCode::from(calc::EXIT_REQUIREMENT_FAILED)
                }
            }),
        ),
        Command::Calc(args) => (
            "calc",
            calc::run(&args, &mut say("calc")).map(|outcome| {
                print!("{}", outcome.text);
                if args.check && !outcome.all_pass {
                    eprintln!("gonio calc: a requirement is not met");
                    ExitCode::from(calc::EXIT_REQUIREMENT_FAILED)
                } else {
                    ExitCode::SUCCESS
                }
            }),
        ),
        Command::View(args) => ("view", view::view(&args, &mut say("view")).map(ok)),
        Command::Preview(args) => ("preview", view::preview(&args, &mut say("preview")).map(ok)),
        Command::Catalogue(args) => (
            "catalogue",
            catalogue::run(&args, &mut say("catalogue")).map(|text| {
                print!("{text}");
                ExitCode::SUCCESS
            }),
        ),
    };
    result.unwrap_or_else(|f| {
        eprintln!("gonio {name}: {}", f.message());
        ExitCode::from(f.exit_code())
    })
}

/// The progress and warning lines of subcommand `name`, on stderr.
fn say(name: &'static str) -> impl FnMut(String) {
    move |line| eprintln!("gonio {name}: {line}")
}

/// Success for a subcommand that prints nothing on stdout.
fn ok<T>(_: T) -> ExitCode {
    ExitCode::SUCCESS
}
