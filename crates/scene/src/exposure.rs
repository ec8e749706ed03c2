//! Exposure: the one metering policy of every front end (`gonio render`, the viewer, the demo).
//!
//! A fixed exposure is used as given; an automatic one is what a reflected-light meter would
//! choose on the frame's luminance. [`ev100_of`] (for an image already read back) and
//! `Renderer::meter` (for a render target, reading back only when metering) are the only places
//! that decide between the two, so a picture's exposure cannot depend on which tool made it.

use crate::desc::Exposure;
use crate::image::HdrImage;

/// The factor that maps cd/m² to display-referred values for an exposure of `ev100`: a luminance
/// of `2^EV · 12.5/100` (what a reflected-light meter calls EV at ISO 100) becomes middle grey 0.18.
pub fn exposure_scale(ev100: f64) -> f64 {
    0.18 / (2f64.powf(ev100) * 12.5 / 100.0)
}

/// The EV100 a reflected-light meter would choose: log-average luminance of the pixels that show
/// geometry (alpha > 0), mapped to middle grey. An image without lit geometry gives EV 0.
pub fn auto_ev100(luminance: &HdrImage) -> f64 {
    // The floor keeps black pixels from sending the log-average to −∞.
    let floor = 1e-4;
    let (mut sum, mut n) = (0.0f64, 0usize);
    for p in &luminance.pixels {
        if p[3] > 0.0 {
            let y = crate::colour::luminance([p[0] as f64, p[1] as f64, p[2] as f64]);
            sum += y.max(floor).ln();
            n += 1;
        }
    }
    if n == 0 {
        return 0.0;
    }
    let avg = (sum / n as f64).exp();
    if avg <= floor * 1.0001 {
        return 0.0;
    }
    (avg * 100.0 / 12.5).log2()
}

/// The EV100 of `exposure` for a frame whose luminance is `luminance`.
pub fn ev100_of(exposure: Exposure, luminance: &HdrImage) -> f64 {
    match exposure {
        Exposure::Ev100(ev) => ev,
        Exposure::Auto => auto_ev100(luminance),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exposure_maps_the_metered_luminance_to_middle_grey() {
        // A uniform 100 cd/m² frame meters as EV = log2(100 · 100/12.5) = log2(800).
        let img = HdrImage {
            width: 2,
            height: 1,
            pixels: vec![[100.0, 100.0, 100.0, 1.0], [0.0, 0.0, 0.0, 0.0]],
        };
        let ev = auto_ev100(&img);
        assert!((ev - 800f64.log2()).abs() < 1e-9, "{ev}");
        assert!((100.0 * exposure_scale(ev) - 0.18).abs() < 1e-12);
        // Sunny-16: EV 15 is about 4096 cd/m².
        assert!((exposure_scale(15.0) * 4096.0 - 0.18).abs() < 1e-12);
        assert_eq!(ev100_of(Exposure::Ev100(3.5), &img), 3.5);
        assert_eq!(ev100_of(Exposure::Auto, &img), ev);
    }

    #[test]
    fn a_frame_without_geometry_meters_as_ev_zero() {
        let img = HdrImage {
            width: 1,
            height: 1,
            pixels: vec![[500.0, 500.0, 500.0, 0.0]],
        };
        assert_eq!(auto_ev100(&img), 0.0);
    }
}
