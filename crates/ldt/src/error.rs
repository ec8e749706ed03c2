//! The one error type of the crate: every way reading, writing or building an LDT can fail.

/// Everything that can go wrong with a Light Distribution Texture.
///
/// Variants carry the data a caller needs for a clear message; the CLI adds the file name.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The side length is outside what this crate accepts.
    #[error("an LDT must be N×N with {min} ≤ N ≤ {max}; this one is {size}×{size}")]
    Size {
        /// The side length asked for or found in a file.
        size: u64,
        /// The smallest accepted side length.
        min: u32,
        /// The largest accepted side length.
        max: u32,
    },
    /// A file claims dimensions beyond what we are willing to allocate.
    #[error(
        "the {format} header claims {width}×{height} pixels, larger than the {max}×{max} an LDT may be"
    )]
    TooLarge {
        /// `"hdr"`, `"exr"` or `"png"`.
        format: &'static str,
        /// Claimed width in pixels.
        width: u64,
        /// Claimed height in pixels.
        height: u64,
        /// The largest accepted side length.
        max: u32,
    },
    /// The image is not square.
    #[error("the image is {width}×{height} pixels; an LDT must be square (N×N)")]
    NotSquare {
        /// Width in pixels.
        width: u64,
        /// Height in pixels.
        height: u64,
    },
    /// The texel vector does not have N² entries.
    #[error("{got} texels given for a {size}×{size} LDT, expected {expected}")]
    TexelCount {
        /// The side length.
        size: u32,
        /// N².
        expected: usize,
        /// The number of texels given.
        got: usize,
    },
    /// A texel holds a value that is not a finite, non-negative intensity.
    #[error(
        "texel (x {x}, y {y}) holds {value}; LDT values must be finite and non-negative (linear RGB)"
    )]
    BadTexel {
        /// Column, 0 at the left.
        x: u32,
        /// Row, 0 at the top.
        y: u32,
        /// The offending channel value.
        value: f32,
    },
    /// The candela scale in the metadata is not a finite positive number.
    #[error("the candela scale must be a finite positive number of candela, got {0}")]
    BadScale(f64),
    /// The header of a file does not follow its format.
    #[error("{format} header, line {line}: {message}")]
    Header {
        /// `"hdr"`, `"exr"` or `"png"`.
        format: &'static str,
        /// 1-based line number (for `.hdr`; 0 where a format has no lines).
        line: usize,
        /// What was found and what was expected.
        message: String,
    },
    /// A `GONIO_*` metadata entry has a value we cannot use.
    #[error("metadata {name}={value:?} is not valid: expected {expected}")]
    Metadata {
        /// The entry's name, e.g. `GONIO_CANDELA_SCALE`.
        name: String,
        /// The value as written.
        value: String,
        /// What the value should look like.
        expected: &'static str,
    },
    /// The file declares a layout other than the one this crate implements.
    #[error("unsupported LDT layout {0:?}: this version reads polar-equidistant-v1")]
    Layout(String),
    /// The pixel data ends before the header's dimensions are filled.
    #[error("the {format} data ends early: {what}")]
    Truncated {
        /// `"hdr"`, `"exr"` or `"png"`.
        format: &'static str,
        /// Where the data ran out.
        what: String,
    },
    /// The pixel data is malformed.
    #[error("the {format} pixel data is corrupt: {what}")]
    Corrupt {
        /// `"hdr"`, `"exr"` or `"png"`.
        format: &'static str,
        /// What was wrong, and where.
        what: String,
    },
    /// The OpenEXR file has no channels an LDT can be read from.
    #[error("the OpenEXR image has channels [{found}]; expected R, G and B, or a single Y")]
    ExrChannels {
        /// The channel names found, comma-separated.
        found: String,
    },
    /// The OpenEXR decoder or encoder reported an error.
    #[error("OpenEXR: {0}")]
    Exr(String),
    /// The PNG decoder or encoder reported an error.
    #[error("PNG: {0}")]
    Png(String),
    /// The Radiance HDR encoder reported an error.
    #[error("writing Radiance HDR: {0}")]
    HdrEncode(String),
    /// A value does not fit an 8/16-bit PNG.
    #[error(
        "texel (x {x}, y {y}) holds {value}, above 1.0; a PNG cannot hold it (write .hdr or .exr)"
    )]
    PngRange {
        /// Column, 0 at the left.
        x: u32,
        /// Row, 0 at the top.
        y: u32,
        /// The offending channel value.
        value: f32,
    },
}
