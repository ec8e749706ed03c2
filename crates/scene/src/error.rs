//! The scene model's one error type.
//!
//! Every variant carries what a user needs to fix the problem: the file, and for scene files the
//! line, column and key, so a message reads like `scene.toml:12:9: [[light]] aim: zero-length vector`.

use std::fmt;
/// A position in a text file, 1-based, for error messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    /// Line number, starting at 1.
    pub line: usize,
    /// Column number (in characters), starting at 1.
    pub column: usize,
}

impl Location {
    /// The line and column of byte offset `offset` in `text`.
    pub fn from_offset(text: &str, offset: usize) -> Location {
        let offset = offset.min(text.len());
        // Back off to a char boundary so slicing cannot panic on odd spans.
        let mut end = offset;
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        let before = &text[..end];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = before[line_start..].chars().count() + 1;
        Location { line, column }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// Everything that can go wrong while reading a scene and the files it names, or encoding an
/// image.
///
/// Variants about a file name it first; variants caused by another library keep that library's
/// error as their [`source`](std::error::Error::source), so nothing is flattened into a string.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The scene file is not valid TOML, has an unknown key, a wrong type or a bad value.
    #[error("{file}:{location}: {key}: {message}")]
    Scene {
        /// The scene file, as the caller named it.
        file: String,
        /// Where in the file.
        location: Location,
        /// The key (dotted path such as `light[2].aim`) the problem is about.
        key: String,
        /// What is wrong and what was expected.
        message: String,
    },
    /// A file the scene file names could not be read.
    #[error("{file}:{location}: {key}: cannot read {what} {path}: {source}")]
    SceneAsset {
        /// The scene file, as the caller named it.
        file: String,
        /// Where in the scene file the path is written.
        location: Location,
        /// The key naming the file, e.g. `model[0].path`.
        key: String,
        /// What the file is (`model`, `file`).
        what: &'static str,
        /// The path as the asset reader shows it.
        path: String,
        /// The reader's error.
        #[source]
        source: std::io::Error,
    },
    /// A file that another file refers to could not be read.
    #[error("{file}: cannot read {what}: {source}")]
    Asset {
        /// The path as resolved against the scene's folder.
        file: String,
        /// What the file was for (`model`, `material library`, `LDT`, `IES file`).
        what: &'static str,
        /// The reader's error (e.g. "No such file or directory").
        #[source]
        source: std::io::Error,
    },
    /// An OBJ or MTL file could not be parsed.
    #[error("{file}: invalid OBJ/MTL: {message}")]
    Obj {
        /// The model file.
        file: String,
        /// What is wrong (our own check, such as a face index out of range, or tobj's words).
        message: String,
        /// tobj's error, where it reported one.
        #[source]
        source: Option<tobj::LoadError>,
    },
    /// A glTF model could not be read: its JSON or GLB container, a buffer, an accessor, an
    /// index, an extension it requires.
    #[error("{file}: {path}: {message}")]
    Gltf {
        /// The model file.
        file: String,
        /// Where in its JSON (`meshes[3].primitives[0].indices`).
        path: String,
        /// What is wrong.
        message: String,
    },
    /// An LDT image could not be decoded.
    #[error("{file}: invalid LDT: {source}")]
    Ldt {
        /// The LDT file.
        file: String,
        /// The decoder's error.
        #[source]
        source: gonio_ldt::Error,
    },
    /// A photometric file (IES or EULUMDAT, told apart by content) could not be parsed.
    #[error("{file}: invalid photometric file: {source}")]
    Photometry {
        /// The photometric file.
        file: String,
        /// The parser's error (with line and column).
        #[source]
        source: gonio_photometry::Error,
    },
    /// A light distribution file whose format could not be told.
    #[error("{file}: unknown light distribution format: {message}")]
    UnknownFormat {
        /// The file.
        file: String,
        /// What was found and what was expected.
        message: String,
        /// Why the photometry sniffer took it for neither IES nor EULUMDAT (boxed: it is
        /// large, and every scene error would carry its size).
        #[source]
        source: Box<gonio_photometry::Error>,
    },
    /// An argument given by the caller (not a file) is out of range.
    #[error("invalid {what}: {message}")]
    Invalid {
        /// The argument.
        what: String,
        /// What was expected.
        message: String,
    },
    /// An image could not be encoded.
    #[error("cannot encode {what}: {message}")]
    Encode {
        /// The kind of output (PNG, EXR).
        what: &'static str,
        /// Why, in the encoder's words.
        message: String,
        /// The encoder's error, where there is one.
        #[source]
        source: Option<Box<dyn std::error::Error + Send + Sync>>,
    },
}

impl Error {
    /// True for errors caused by the user's input (scene file, assets, arguments), as opposed to
    /// a failure to encode an output. The front ends map these to exit codes 2 and 1.
    pub fn is_bad_input(&self) -> bool {
        !matches!(self, Error::Encode { .. })
    }
}
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn location_counts_lines_and_columns_from_one() {
        let text = "a = 1\nbb = 2\n  c = 3";
        assert_eq!(
            Location::from_offset(text, 0),
            Location { line: 1, column: 1 }
        );
        assert_eq!(
            Location::from_offset(text, 6),
            Location { line: 2, column: 1 }
        );
        assert_eq!(
            Location::from_offset(text, 15),
            Location { line: 3, column: 3 }
        );
    }

    #[test]
    fn location_survives_offsets_past_the_end_and_inside_characters() {
        let text = "é = 1";
        assert_eq!(Location::from_offset(text, 1).line, 1);
        assert_eq!(Location::from_offset(text, 999).column, 6);
    }
}
