//! PNG (`.png`) for quick sketches: 8 or 16 bit, grey or colour, sRGB-decoded to linear on read;
//! alpha multiplies the colour (transparent paint is no light). PNG carries no LDT metadata.

use std::io::Cursor;

use image::{ImageDecoder, ImageEncoder};

use crate::{Error, Ldt, Metadata, check_dimensions};

const FORMAT: &str = "png";

/// The sRGB electro-optical transfer function (IEC 61966-2-1).
pub(crate) fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The inverse of [`srgb_to_linear`].
pub(crate) fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// Decodes a PNG into an LDT with candela scale 1.
pub(crate) fn decode(bytes: &[u8]) -> Result<Ldt, Error> {
    let decoder = image::codecs::png::PngDecoder::new(Cursor::new(bytes))
        .map_err(|e| Error::Png(e.to_string()))?;
    let (w, h) = decoder.dimensions();
    let n = check_dimensions(FORMAT, u64::from(w), u64::from(h))?;
    let img = image::DynamicImage::from_decoder(decoder).map_err(|e| match e {
        image::ImageError::IoError(io) if io.kind() == std::io::ErrorKind::UnexpectedEof => {
            Error::Truncated {
                format: FORMAT,
                what: "the image data stops before the last row".into(),
            }
        }
        other => Error::Png(other.to_string()),
    })?;
    let rgba = img.into_rgba16();
    let texels = rgba
        .pixels()
        .map(|p| {
            let a = f32::from(p.0[3]) / 65535.0;
            [0, 1, 2].map(|k| srgb_to_linear(f32::from(p.0[k]) / 65535.0) * a)
        })
        .collect();
    Ldt::new(n, texels, Metadata::default())
}

/// Encodes an LDT as a 16-bit sRGB PNG. Values above 1.0 cannot be stored and are an error;
/// the metadata is not stored.
pub(crate) fn encode(ldt: &Ldt) -> Result<Vec<u8>, Error> {
    let n = ldt.size();
    let mut data = Vec::with_capacity(ldt.texels().len() * 6);
    for (k, rgb) in ldt.texels().iter().enumerate() {
        for &c in rgb {
            if c > 1.0 {
                return Err(Error::PngRange {
                    x: k as u32 % n,
                    y: k as u32 / n,
                    value: c,
                });
            }
            let v = (linear_to_srgb(c) * 65535.0).round() as u16;
            // The encoder takes 16-bit samples in native byte order and writes them big-endian.
            data.extend_from_slice(&v.to_ne_bytes());
        }
    }
    let mut out = Vec::new();
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(&data, n, n, image::ExtendedColorType::Rgb16)
        .map_err(|e| Error::Png(e.to_string()))?;
    Ok(out)
}
