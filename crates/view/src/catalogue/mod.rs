//! The catalogue in the viewer (`--catalogue lights.sqlite`): the [`NEAREST`] catalogue
//! luminaires closest to the previewed LDT or to a scene light's distribution, and swapping one
//! of them in.
//!
//! The search (gonio-catalogue's, the one `gonio catalogue search` runs) happens on a thread of
//! its own, [`CatalogueWorker`], because at 10⁵ rows it takes tens of milliseconds: on start,
//! when the panel's light changes, when a light gets another file from the panel and after each
//! save of the previewed file. As with the grids, only the newest request of a burst is searched
//! and a finished search wakes the event loop. Each result carries the polar diagrams of the
//! query and of every hit (the hit's turned by its matching rotation, so the two compare in one
//! frame), made on the worker from the files themselves.
//!
//! The query is the distribution a light had before anything was picked from the list (its
//! [`Original`]), so clicking through the hits keeps the list still. Picking a hit is a
//! [`Swap`]: the hit's file, the source key it is written under (`photometry` for IES and
//! EULUMDAT files, `ldt` for LDT images; its path relative to the scene file where the two share
//! a folder above the root) and the orientation turned by the hit's rotation, so that the swapped
//! luminaire throws its light where the query did. [`apply_swap`] puts it into the
//! [`ViewState`](crate::state::ViewState), whose Ctrl+S then writes it like any other edit. Going back restores the
//! original source and orientation. All of this is plain data, tested without a window; the
//! frame loop (`app/`) only reads the files and fills the texture array.

mod panel;
mod search;
mod swap;

use std::path::Path;

use gonio_catalogue::Hit;

pub use self::panel::CataloguePanel;
pub use self::search::{CatalogueWorker, Found, Searched, search};
pub use self::swap::{Original, Swap, apply_swap, relative_to, restore, source_for, turned};
use crate::polar::PolarCurves;

/// How many hits the panel lists.
pub const NEAREST: usize = 5;

/// One hit as the panel shows it.
#[derive(Debug, Clone)]
pub struct Suggestion {
    /// The catalogue's row, as `gonio catalogue search` reports it.
    pub hit: Hit,
    /// Its polar diagram turned by the hit's rotation; `None` when its file no longer reads.
    pub polar: Option<PolarCurves>,
}

impl Suggestion {
    /// The line the panel's tooltip (and `-v`) shows: rank, name, manufacturer, the figures
    /// `gonio catalogue search` prints and the file (every file, for copies of one file).
    pub fn line(&self, rank: usize) -> String {
        let h = &self.hit;
        let rotation = h
            .rotation_deg
            .map_or_else(|| "—".to_owned(), |r| format!("{r:.1}°"));
        format!(
            "{rank}. {} · {} · distance {:.4} · {:.1}% · rotate {rotation} · scale {:.3} · {:.0} lm · {}",
            name_of(h),
            h.manufacturer.as_deref().unwrap_or("—"),
            h.distance,
            h.similarity_percent,
            h.scale,
            h.lumens,
            h.paths.join(", ")
        )
    }
}

/// A hit's name: its luminaire name and number where the file states them, else the file's name
/// (with its lamp set).
pub fn name_of(h: &Hit) -> String {
    let named: Vec<&str> = [h.luminaire.as_deref(), h.number.as_deref()]
        .into_iter()
        .flatten()
        .filter(|s| !s.trim().is_empty())
        .collect();
    let base = if named.is_empty() {
        Path::new(&h.path)
            .file_name()
            .map_or_else(|| h.path.clone(), |n| n.to_string_lossy().into_owned())
    } else {
        named.join(" ")
    };
    match h.lamp_set {
        Some(s) if s > 1 => format!("{base} (lamp set {s})"),
        _ => base,
    }
}

#[cfg(test)]
mod tests;
