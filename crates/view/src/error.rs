//! The viewer's one error type. Every message names the file first where there is one, and the
//! error underneath (the system's, the renderer's, notify's, winit's) is kept as the cause.

use std::path::PathBuf;

/// A cause from a library whose error types differ (winit's event loop, window and surface).
pub type Cause = Box<dyn std::error::Error + Send + Sync>;

/// Everything that can go wrong in the viewer.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// An edit from the UI was refused (the message says what range is allowed).
    #[error("{0}")]
    Edit(String),
    /// The scene could not be written back (its lights no longer match, or it no longer parses).
    #[error("{file}: cannot save: {message}")]
    Save {
        /// The scene file.
        file: String,
        /// Why.
        message: String,
        /// toml_edit's error, when the file on disk no longer parses (boxed: it is large).
        #[source]
        source: Option<Box<toml_edit::TomlError>>,
    },
    /// An input file (scene, distribution) could not be read.
    #[error("{}: cannot read {what}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// What the file is for, e.g. "the scene file".
        what: &'static str,
        /// The system's error.
        #[source]
        source: std::io::Error,
    },
    /// A file (screenshot, saved scene, backup) could not be written.
    #[error(transparent)]
    Write(#[from] gonio_files::Error),
    /// A file could not be watched for changes.
    #[error("{}: cannot watch for changes: {source}", path.display())]
    Watch {
        /// The file.
        path: PathBuf,
        /// notify's error.
        #[source]
        source: notify::Error,
    },
    /// Reading the scene or a file it names failed, or a distribution file is not valid.
    #[error(transparent)]
    Scene(#[from] gonio_scene::Error),
    /// The GPU failed, or refused the scene.
    #[error(transparent)]
    Render(#[from] gonio_render::Error),
    /// The interreflections could not be prepared (too many patches, a bad `[indirect]` key).
    #[error(transparent)]
    Indirect(#[from] gonio_radiosity::Error),
    /// A `[[grid]]` calculation surface of the scene is not valid.
    #[error(transparent)]
    Grid(#[from] gonio_calc::Error),
    /// The `--catalogue` database could not be opened (missing, not SQLite, not a catalogue).
    #[error(transparent)]
    Catalogue(#[from] gonio_catalogue::Error),
    /// The window or its surface could not be created.
    #[error("window: {what}: {source}")]
    Window {
        /// What failed, e.g. "cannot create a surface".
        what: &'static str,
        /// winit's or wgpu's error.
        #[source]
        source: Cause,
    },
    /// A worker thread (the calculation, the catalogue search) could not be started.
    #[error("cannot start the {what} thread: {source}")]
    Thread {
        /// Which worker.
        what: &'static str,
        /// The system's error.
        #[source]
        source: std::io::Error,
    },
    /// The window was asked for something before it was ready (no window, nothing rendered).
    #[error("{0}")]
    NotReady(&'static str),
}

impl Error {
    /// True for errors caused by the user's input (files, arguments), as opposed to the machine.
    /// The CLI maps these to exit codes 2 and 1.
    pub fn is_bad_input(&self) -> bool {
        match self {
            Error::Edit(_) | Error::Read { .. } | Error::Grid(_) => true,
            Error::Scene(e) => e.is_bad_input(),
            Error::Render(e) => e.is_bad_input(),
            Error::Catalogue(e) => e.is_bad_input(),
            _ => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_file_first_and_keep_the_cause() {
        let e = Error::Read {
            path: "room/scene.toml".into(),
            what: "the scene file",
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "gone"),
        };
        assert_eq!(
            e.to_string(),
            "room/scene.toml: cannot read the scene file: gone"
        );
        assert_eq!(std::error::Error::source(&e).unwrap().to_string(), "gone");
        assert!(e.is_bad_input());
        let w = Error::from(gonio_files::Error::Exists {
            path: "shot.png".into(),
        });
        assert_eq!(w.to_string(), "shot.png: already exists");
        assert!(!w.is_bad_input());
    }
}
