//! The one error type of the crate: the file could not be read as photometry, or the JSON or
//! the PDF could not be written.

/// Everything that can go wrong making a data sheet.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The bytes are no photometric file this toolchain reads, or the lamp set is not there.
    #[error("{0}")]
    Photometry(#[source] gonio_photometry::Error),
    /// Serialising the JSON failed (a number that is not finite, say).
    #[error("writing the JSON: {0}")]
    Json(#[source] serde_json::Error),
    /// A figure's SVG did not parse (the PDF draws it from its tree).
    #[error("a figure of the PDF: {0}")]
    Svg(#[source] usvg::Error),
    /// The picture the PDF embeds is no PNG (the reason in words: the PNG reader gives no
    /// error value).
    #[error("the picture of the PDF: {0}")]
    Picture(String),
    /// The embedded font did not load (it is compiled in, so this is a build fault).
    #[error("the embedded font (fonts/DejaVuSans.ttf) did not load")]
    Font,
    /// Writing the PDF failed.
    #[error("writing the PDF: {0}")]
    Pdf(#[source] krilla::error::KrillaError),
}

impl From<gonio_photometry::Error> for Error {
    fn from(e: gonio_photometry::Error) -> Error {
        Error::Photometry(e)
    }
}
