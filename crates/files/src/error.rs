//! The crate's one error type: the file first, then what failed, with the system's error kept as
//! the cause.

use std::path::PathBuf;

/// A file could not be written.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A no-clobber write found the destination already there; it was left as it was.
    #[error("{}: already exists", path.display())]
    Exists {
        /// The destination.
        path: PathBuf,
    },
    /// The system refused a step of the write; the destination is unchanged.
    #[error("{}: {what}: {source}", path.display())]
    Io {
        /// The destination.
        path: PathBuf,
        /// The step that failed, e.g. "cannot write".
        what: &'static str,
        /// The system's error.
        #[source]
        source: std::io::Error,
    },
}
