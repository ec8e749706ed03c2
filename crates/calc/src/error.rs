//! The one error type of gonio-calc.
//!
//! Grid tables are part of the scene file, so their errors read like the scene parser's:
//! `scene.toml:12:9: grid[1].spacing: -1 is out of range; expected a spacing > 0 or "auto"`.

use gonio_scene::Location;

/// Everything that can go wrong while reading calculation surfaces.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A `[[grid]]` table has a bad value, a missing or unknown key, or contradicting keys.
    #[error("{file}:{location}: {key}: {message}")]
    Grid {
        /// The scene file, as the caller named it.
        file: String,
        /// Where in the file.
        location: Location,
        /// The key (dotted path such as `grid[1].spacing`) the problem is about.
        key: String,
        /// What is wrong and what was expected.
        message: String,
    },
    /// The scene file is not TOML, or a `[[grid]]` key has the wrong type or is unknown.
    #[error("{file}:{location}: {key}: {message}")]
    Toml {
        /// The scene file, as the caller named it.
        file: String,
        /// Where in the file.
        location: Location,
        /// The grid table (`grid[N]`, with the key where toml names one).
        key: String,
        /// toml's message, trimmed.
        message: String,
        /// toml's error.
        #[source]
        source: Box<toml::de::Error>,
    },
    /// A grid's picture could not be made: values that do not fit the grid, or the PNG
    /// encoder failed.
    #[error("{grid}: cannot draw the plot: {message}")]
    Plot {
        /// The grid's name.
        grid: String,
        /// What went wrong.
        message: String,
        /// The encoder's error, where there is one.
        #[source]
        source: Option<Box<gonio_scene::Error>>,
    },
    /// `--fill` cannot work on this array or grid: not a field, no requirement, a work plane the
    /// lumen method cannot use.
    #[error("{file}:{location}: {key}: {message}")]
    Fill {
        /// The scene file, as the caller named it.
        file: String,
        /// Where in the file.
        location: Location,
        /// The key (`array[0].kind`, `grid[1].required_lux`) the problem is about.
        key: String,
        /// What is wrong and what to do.
        message: String,
    },
    /// A layout could not be made in the scene (a count the scene cannot hold, a member with
    /// no ceiling above it).
    #[error(transparent)]
    Scene(#[from] gonio_scene::Error),
}
