//! Encoding rendered images to file bytes (PNG, OpenEXR). The caller writes them (atomically).

use crate::error::Error;
use crate::image::HdrImage;

/// Encodes an 8-bit RGBA image as PNG.
pub fn encode_png(width: u32, height: u32, rgba8: &[u8]) -> Result<Vec<u8>, Error> {
    let img =
        image::RgbaImage::from_raw(width, height, rgba8.to_vec()).ok_or_else(|| Error::Encode {
            what: "PNG",
            message: "pixel buffer does not match the size".into(),
            source: None,
        })?;
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png)
        .map_err(|e| Error::Encode {
            what: "PNG",
            message: e.to_string(),
            source: Some(Box::new(e)),
        })?;
    Ok(out.into_inner())
}

/// Encodes the RGB channels of an HDR image as a 32-bit float OpenEXR file (linear, the values
/// as rendered: cd/m² or lux).
pub fn encode_exr(img: &HdrImage) -> Result<Vec<u8>, Error> {
    use exr::prelude::*;
    let (w, h) = (img.width as usize, img.height as usize);
    let channels = SpecificChannels::rgb(|p: Vec2<usize>| {
        let px = img.pixels[p.y() * w + p.x()];
        (px[0], px[1], px[2])
    });
    let image = Image::from_channels((w, h), channels);
    let mut out = std::io::Cursor::new(Vec::new());
    image
        .write()
        .non_parallel()
        .to_buffered(&mut out)
        .map_err(|e| crate::error::Error::Encode {
            what: "EXR",
            message: e.to_string(),
            source: Some(Box::new(e)),
        })?;
    Ok(out.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exr_round_trips_float_values() {
        use exr::prelude::*;
        let img = HdrImage {
            width: 3,
            height: 2,
            pixels: (0..6)
                .map(|i| [i as f32 * 1000.5, 0.25, 7.0, 1.0])
                .collect(),
        };
        let bytes = encode_exr(&img).unwrap();
        let back = read()
            .no_deep_data()
            .largest_resolution_level()
            .all_channels()
            .first_valid_layer()
            .all_attributes()
            .from_buffered(std::io::Cursor::new(bytes))
            .unwrap();
        let layer = &back.layer_data;
        assert_eq!((layer.size.width(), layer.size.height()), (3, 2));
        // Channels are stored sorted by name: B, G, R.
        let names: Vec<String> = layer
            .channel_data
            .list
            .iter()
            .map(|c| c.name.to_string())
            .collect();
        assert_eq!(names, ["B", "G", "R"]);
        let red: Vec<f32> = layer.channel_data.list[2]
            .sample_data
            .values_as_f32()
            .collect();
        assert_eq!(red, (0..6).map(|i| i as f32 * 1000.5).collect::<Vec<_>>());
    }

    #[test]
    fn png_round_trips() {
        let px: Vec<u8> = (0..2 * 2 * 4).map(|i| (i * 13) as u8).collect();
        let bytes = encode_png(2, 2, &px).unwrap();
        let back = image::load_from_memory(&bytes).unwrap().into_rgba8();
        assert_eq!(back.into_raw(), px);
    }
}
