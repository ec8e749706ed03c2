//! Images read back from the GPU: linear HDR buffers and the finished frame.
//!
//! These are plain data with no GPU handles, so the false-colour scale, the encoders and the
//! metering can use them without depending on the renderer.

/// Linear HDR pixels read back from a render target, row-major from the top-left.
#[derive(Debug, Clone, PartialEq)]
pub struct HdrImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// RGBA per pixel; alpha is 1 where geometry was drawn and 0 on the background.
    pub pixels: Vec<[f32; 4]>,
}

impl HdrImage {
    /// The pixel in column `x`, row `y`.
    pub fn get(&self, x: u32, y: u32) -> [f32; 4] {
        self.pixels[(y * self.width + x) as usize]
    }
}

/// A finished frame: physical buffers and the displayable picture.
#[derive(Debug, Clone)]
pub struct RenderedImage {
    /// Luminance towards the camera, cd/m² per channel.
    pub luminance: HdrImage,
    /// Direct illuminance at the visible surface, lux per channel.
    pub illuminance: HdrImage,
    /// The displayed image, 8-bit sRGB RGBA, row-major from the top-left (with the legend drawn
    /// in for false colour).
    pub rgba8: Vec<u8>,
    /// The exposure used, EV100 (the metered value when the exposure was automatic).
    pub ev100: f64,
}
