//! `gonio catalogue`: index folders of luminaires into an SQLite catalogue, and find the ones
//! closest to a distribution (a painted LDT image, an IES or EULUMDAT file).
//!
//! The library (`gonio-catalogue`) computes entries from bytes and reads and writes the database;
//! this module walks folders, reads files (in parallel, with a progress bar on a terminal),
//! writes the index atomically (a temporary file beside it, renamed into place), prints and
//! draws the contact sheet's pictures from their bytes (gonio-canvas lays the sheet out).

mod index;
mod search;
mod sheet;

use std::path::PathBuf;

use clap::{Args as ClapArgs, Subcommand};
use gonio_catalogue::{Error as CatalogueError, Hit};

use crate::Failure;

/// `gonio catalogue …`.
#[derive(ClapArgs, Debug)]
pub struct Args {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The two verbs.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Index folders of IES, EULUMDAT and LDT files into an SQLite catalogue (re-indexing an
    /// existing one reads only new or changed files)
    Index(IndexArgs),
    /// Find the catalogue luminaires closest to a distribution (LDT image, IES or EULUMDAT)
    Search(SearchArgs),
}

/// `gonio catalogue index DIR... -o lights.sqlite`.
#[derive(ClapArgs, Debug)]
pub struct IndexArgs {
    /// Folders (searched recursively) or files to index; every file is told apart by content.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// The catalogue to write (an existing one is updated: unchanged files are not read again).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Print a JSON summary instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `gonio catalogue search lights.sqlite --like FILE`.
#[derive(ClapArgs, Debug)]
pub struct SearchArgs {
    /// The catalogue made by `gonio catalogue index`.
    pub index: PathBuf,
    /// The distribution to match: an LDT image (.hdr, .exr, .png), an IES or an EULUMDAT file.
    #[arg(long)]
    pub like: PathBuf,
    /// How many hits.
    #[arg(short = 'n', default_value_t = 10)]
    pub n: usize,
    /// Only luminaires of these total lumens (e.g. 800..1500, ..2000, 500..).
    #[arg(long)]
    pub lumens: Option<String>,
    /// Only luminaires whose beam angle (both planes) lies in this range, degrees (e.g. ..40).
    #[arg(long)]
    pub beam: Option<String>,
    /// Only luminaires stating input watts in this range (e.g. ..20).
    #[arg(long)]
    pub watts: Option<String>,
    /// Only luminaires stating a colour temperature in this range, kelvin (e.g. 2700..3500).
    #[arg(long)]
    pub cct: Option<String>,
    /// Also match mirrored hits (φ → −φ), for asymmetric luminaires painted the other way round.
    #[arg(long)]
    pub mirror: bool,
    /// Print JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Draw a contact sheet PNG: the query's LDT and polar diagram beside each hit's.
    #[arg(long)]
    pub sheet: Option<PathBuf>,
}

/// Runs `gonio catalogue`; returns what goes to stdout. `say` takes the lines for stderr.
pub fn run(args: &Args, say: &mut dyn FnMut(String)) -> Result<String, Failure> {
    match &args.command {
        Command::Index(a) => index::index(a, say),
        Command::Search(a) => search::search(a, say),
    }
}

fn bad(e: &CatalogueError) -> Failure {
    Failure::of(e.is_bad_input(), e)
}

/// " (+N copies)" for a hit found in several files of identical content, else nothing.
fn copies(h: &Hit) -> String {
    match h.paths.len() {
        0 | 1 => String::new(),
        2 => " (+1 copy)".to_owned(),
        n => format!(" (+{} copies)", n - 1),
    }
}
