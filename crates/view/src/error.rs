//! The viewer's one error type.

/// Everything that can go wrong in the viewer.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// An edit from the UI was refused (the message says what range is allowed).
    #[error("{0}")]
    Edit(String),
    /// The scene could not be written back.
    #[error("{file}: cannot save: {message}")]
    Save {
        /// The scene file.
        file: String,
        /// Why.
        message: String,
    },
    /// An input file (scene, distribution) could not be read.
    #[error("{path}: {message}")]
    Read {
        /// The file.
        path: String,
        /// The system's message.
        message: String,
    },
    /// A file could not be written (or re-read for saving).
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The system's message.
        message: String,
    },
    /// A light distribution file is not valid.
    #[error("{file}: {message}")]
    Distribution {
        /// The LDT or IES file.
        file: String,
        /// What the decoder or parser reported.
        message: String,
    },
    /// A file could not be watched for changes.
    #[error("{path}: cannot watch for changes: {message}")]
    Watch {
        /// The file.
        path: String,
        /// What notify reported.
        message: String,
    },
    /// Loading or rendering the scene failed.
    #[error(transparent)]
    Render(#[from] gonio_render::Error),
    /// The window or its surface could not be created.
    #[error("window: {0}")]
    Window(String),
    /// The GPU failed.
    #[error("GPU error: {0}")]
    Gpu(String),
}

impl Error {
    /// True for errors caused by the user's input (files, arguments), as opposed to the machine.
    /// The CLI maps these to exit codes 2 and 1.
    pub fn is_bad_input(&self) -> bool {
        match self {
            Error::Edit(_) | Error::Read { .. } | Error::Distribution { .. } => true,
            Error::Render(e) => e.is_bad_input(),
            _ => false,
        }
    }
}
