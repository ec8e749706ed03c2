//! The one error type of the crate.

use std::path::PathBuf;

/// Everything that can go wrong reading a distribution, writing an index or searching one.
///
/// Messages about a distribution's bytes carry no file name: the front end adds it.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The bytes are neither an LDT image nor a photometric file.
    #[error(
        "neither an LDT image (Radiance .hdr, OpenEXR .exr, PNG) nor a photometric file (IES, EULUMDAT): {source}"
    )]
    NotADistribution {
        /// What the photometry reader said about them.
        #[source]
        source: gonio_photometry::Error,
    },
    /// An LDT image that does not decode.
    #[error("LDT image: {source}")]
    Ldt {
        /// The decoder's error.
        #[source]
        source: gonio_ldt::Error,
    },
    /// A photometric file (IES or EULUMDAT by its content) that does not parse.
    #[error("{source}")]
    Photometry {
        /// The parser's error, with line and column.
        #[source]
        source: gonio_photometry::Error,
    },
    /// The distribution has no light anywhere, so it has no shape to compare.
    #[error("the distribution is dark everywhere: there is no shape to compare")]
    Dark,
    /// The index file does not exist or cannot be opened.
    #[error("{}: cannot open the catalogue: {source}", path.display())]
    Open {
        /// The index.
        path: PathBuf,
        /// SQLite's error.
        #[source]
        source: rusqlite::Error,
    },
    /// The file exists but is no SQLite database.
    #[error("{}: not an SQLite database (make one with `gonio catalogue index`)", path.display())]
    NotSqlite {
        /// The file.
        path: PathBuf,
    },
    /// An SQLite database without gonio's catalogue tables.
    #[error("{}: an SQLite database, but not a gonio catalogue (it has no `catalogue_meta` table)", path.display())]
    NotACatalogue {
        /// The database.
        path: PathBuf,
    },
    /// A catalogue written in another format (descriptor, row layout) than this version reads.
    #[error(
        "{}: it was written as catalogue format `{found}`, this gonio reads `{expected}`: index the folders again",
        path.display()
    )]
    Version {
        /// The database.
        path: PathBuf,
        /// The format it holds.
        found: String,
        /// The format this crate reads ([`crate::index::FORMAT_VERSION`]).
        expected: &'static str,
    },
    /// A database holding what gonio never writes (a trigger, a view, an extra table or
    /// index, a changed column): refused before any row is read, nothing in it run.
    #[error("{}: refused: {what}; not a catalogue as gonio writes it (index the folders again into a new file)", path.display())]
    Refused {
        /// The database.
        path: PathBuf,
        /// What is wrong, naming the object.
        what: String,
    },
    /// SQLite found the file's pages or records inconsistent, or a value longer than any gonio
    /// writes (refused before it was allocated).
    #[error("{}: {what} is damaged or crafted: {source}", path.display())]
    Malformed {
        /// The database.
        path: PathBuf,
        /// Where: the schema or a table.
        what: String,
        /// SQLite's error.
        #[source]
        source: rusqlite::Error,
    },
    /// A stored value whose declared length is not what gonio writes there, found before the
    /// value is read (so a declared gigabyte is never allocated).
    #[error("{}: row {id} of table `{table}` declares a {bytes}-byte `{column}`; gonio writes {expected} there", path.display())]
    BadLength {
        /// The database.
        path: PathBuf,
        /// The table.
        table: &'static str,
        /// The column.
        column: &'static str,
        /// The row id (the block number in `coarse_blocks`).
        id: i64,
        /// The length declared.
        bytes: i64,
        /// What gonio writes there.
        expected: String,
    },
    /// A row whose stored shape has the wrong size.
    #[error("{}: row {id} holds a damaged shape descriptor: index the folders again", path.display())]
    Damaged {
        /// The database.
        path: PathBuf,
        /// The row id.
        id: i64,
    },
    /// A filter range that does not parse, e.g. `--lumens 800..abc`.
    #[error("`{text}` is no range: write MIN..MAX, MIN.. or ..MAX with numbers (e.g. 800..1500)")]
    Range {
        /// The text given.
        text: String,
    },
    /// SQLite failed while writing or reading an index.
    #[error("catalogue database: {source}")]
    Sql {
        /// SQLite's error.
        #[source]
        source: rusqlite::Error,
    },
}

impl Error {
    /// Whether the user's input caused it (exit 2), rather than the system (exit 1).
    pub fn is_bad_input(&self) -> bool {
        match self {
            // A damaged or oversized database is the input's fault too.
            Error::Sql { source } => matches!(
                source.sqlite_error_code(),
                Some(
                    rusqlite::ErrorCode::DatabaseCorrupt
                        | rusqlite::ErrorCode::TooBig
                        | rusqlite::ErrorCode::NotADatabase
                )
            ),
            _ => true,
        }
    }
}

impl From<rusqlite::Error> for Error {
    fn from(source: rusqlite::Error) -> Error {
        Error::Sql { source }
    }
}
