//! What a light distribution file is, from its bytes alone: the one rule every gonio reader
//! follows (the scene loader, the viewer, the catalogue, `gonio info`).
//!
//! gonio's "LDT" is the Light Distribution Texture, an image, while everyone else calls EULUMDAT
//! files `.ldt`; and any file may be misnamed. So a name never decides: an image signature
//! ([`Format::sniff`]) means an LDT image, anything else is whatever
//! [`gonio_photometry::sniff`] finds (IES or EULUMDAT), or its error says why it is neither.

use crate::Format;

/// The kind of a light distribution file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A Light Distribution Texture image (Radiance `.hdr`, OpenEXR, PNG).
    Image(Format),
    /// A photometric file: IES LM-63 or EULUMDAT.
    Photometry(gonio_photometry::Format),
}

impl Kind {
    /// The name people use: `"LDT image (OpenEXR)"`, `"IES"`, `"EULUMDAT"`.
    pub fn name(self) -> String {
        match self {
            Kind::Image(f) => format!("LDT image ({})", f.name()),
            Kind::Photometry(f) => f.name().to_string(),
        }
    }
}

/// The kind of `bytes`, by content alone; `Err` with the photometry sniffer's reason (another
/// known kind of file, an empty one, no IES or EULUMDAT layout) when it is neither.
pub fn kind_of(bytes: &[u8]) -> Result<Kind, gonio_photometry::Error> {
    if let Some(format) = Format::sniff(bytes) {
        return Ok(Kind::Image(format));
    }
    gonio_photometry::sniff(bytes).map(Kind::Photometry)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn images_by_signature_photometry_by_layout_never_by_name() {
        // Signatures from the formats' specifications, written out here.
        assert_eq!(kind_of(b"#?RADIANCE\n"), Ok(Kind::Image(Format::Hdr)));
        assert_eq!(
            kind_of(&[0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0]),
            Ok(Kind::Image(Format::Exr))
        );
        assert_eq!(
            kind_of(b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR"),
            Ok(Kind::Image(Format::Png))
        );
        assert_eq!(
            kind_of(b"IESNA:LM-63-2002\nTILT=NONE\n"),
            Ok(Kind::Photometry(gonio_photometry::Format::Ies))
        );
        // EULUMDAT: a company line, then Ityp and Isym as whole numbers.
        assert_eq!(
            kind_of(b"ACME\n1\n2\n36\n"),
            Ok(Kind::Photometry(gonio_photometry::Format::Eulumdat))
        );
        assert!(kind_of(b"").is_err());
        assert!(kind_of(b"%PDF-1.7").is_err());
    }
}
