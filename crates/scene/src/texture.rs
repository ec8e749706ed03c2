//! What a texture reflects on average, until textures are drawn per texel: the mean linear
//! colour of an encoded image (PNG or JPEG), its 8-bit values sRGB-decoded (IEC 61966-2-1), as
//! glTF's base colour and OBJ's `map_Kd` are. Used for a glTF `baseColorTexture` and an MTL's
//! `map_Kd`, multiplying the material's own factor or `Kd`.

/// The mean linear RGB of the image in `bytes`.
pub fn mean_colour(bytes: &[u8]) -> Result<[f32; 3], image::ImageError> {
    let decoded = image::load_from_memory(bytes)?.to_rgb8();
    let n = (decoded.width() as usize * decoded.height() as usize).max(1);
    let mut sum = [0.0f64; 3];
    for p in decoded.pixels() {
        for (s, &v) in sum.iter_mut().zip(&p.0) {
            *s += srgb_to_linear(v);
        }
    }
    Ok(sum.map(|s| (s / n as f64) as f32))
}

/// The sRGB transfer function's inverse of an 8-bit value.
fn srgb_to_linear(v: u8) -> f64 {
    let c = f64::from(v) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}
