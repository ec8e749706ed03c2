//! `gonio`: inspect, render and view goniometric lighting.
#![allow(clippy::print_stdout, clippy::print_stderr)]

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use gonio_cli::{info, render};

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
    /// Print the photometry of an IES file: flux, peak candela, beam angles, keywords…
    Info(info::Args),
    /// Render a scene file to a PNG (and linear EXRs of luminance and illuminance)
    Render(Box<render::Args>),
}

fn main() -> ExitCode {
    match Cli::parse().command {
        Command::Info(args) => match info::run(&args) {
            Ok(text) => {
                print!("{text}");
                ExitCode::SUCCESS
            }
            Err(f) => {
                eprintln!("gonio info: {}", f.message());
                ExitCode::from(f.exit_code())
            }
        },
        Command::Render(args) => {
            match render::run(&args, &mut |line| eprintln!("gonio render: {line}")) {
                Ok(_) => ExitCode::SUCCESS,
                Err(f) => {
                    eprintln!("gonio render: {}", f.message());
                    ExitCode::from(f.exit_code())
                }
            }
        }
    }
}
