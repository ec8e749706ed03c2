//! Colour of light: the white point of a luminaire at a colour temperature.
//!
//! `white(cct)` integrates Planck's law against the CIE 1931 2° colour-matching functions, converts
//! XYZ to linear Rec.709 and scales the result to luminance Y = 1. Keeping Y = 1 means a light's
//! candela value stays photometric whatever its colour: the colour only redistributes the same
//! luminous intensity between the channels. No chromatic adaptation is applied, on purpose: a
//! 2700 K lamp must look warm next to a 6500 K one, as it does to a designer on site.

/// Lowest colour temperature a scene may ask for, in kelvin.
pub const CCT_MIN_K: f64 = 1000.0;
/// Highest colour temperature a scene may ask for, in kelvin.
pub const CCT_MAX_K: f64 = 25000.0;

/// First wavelength of [`CIE_1931_2DEG`], in nanometres.
pub const CMF_START_NM: f64 = 360.0;
/// Spacing of [`CIE_1931_2DEG`], in nanometres.
pub const CMF_STEP_NM: f64 = 5.0;

/// The CIE 1931 2° standard observer colour-matching functions x̄, ȳ, z̄ from 360 nm to 830 nm in
/// 5 nm steps (CIE 015:2018; values as distributed by the Colour & Vision Research Laboratory, UCL).
pub const CIE_1931_2DEG: [[f64; 3]; 95] = [
    [0.0001299, 0.000003917, 0.0006061],  // 360 nm
    [0.0002321, 0.000006965, 0.001086],   // 365 nm
    [0.0004149, 0.00001239, 0.001946],    // 370 nm
    [0.0007416, 0.00002202, 0.003486],    // 375 nm
    [0.001368, 0.000039, 0.006450001],    // 380 nm
    [0.002236, 0.000064, 0.01054999],     // 385 nm
    [0.004243, 0.00012, 0.02005001],      // 390 nm
    [0.00765, 0.000217, 0.03621],         // 395 nm
    [0.01431, 0.000396, 0.06785001],      // 400 nm
    [0.02319, 0.00064, 0.1102],           // 405 nm
    [0.04351, 0.00121, 0.2074],           // 410 nm
    [0.07763, 0.00218, 0.3713],           // 415 nm
    [0.13438, 0.004, 0.6456],             // 420 nm
    [0.21477, 0.0073, 1.0390501],         // 425 nm
    [0.2839, 0.0116, 1.3856],             // 430 nm
    [0.3285, 0.01684, 1.62296],           // 435 nm
    [0.34828, 0.023, 1.74706],            // 440 nm
    [0.34806, 0.0298, 1.7826],            // 445 nm
    [0.3362, 0.038, 1.77211],             // 450 nm
    [0.3187, 0.048, 1.7441],              // 455 nm
    [0.2908, 0.06, 1.6692],               // 460 nm
    [0.2511, 0.0739, 1.5281],             // 465 nm
    [0.19536, 0.09098, 1.28764],          // 470 nm
    [0.1421, 0.1126, 1.0419],             // 475 nm
    [0.09564, 0.13902, 0.8129501],        // 480 nm
    [0.05795001, 0.1693, 0.6162],         // 485 nm
    [0.03201, 0.20802, 0.46518],          // 490 nm
    [0.0147, 0.2586, 0.3533],             // 495 nm
    [0.0049, 0.323, 0.272],               // 500 nm
    [0.0024, 0.4073, 0.2123],             // 505 nm
    [0.0093, 0.503, 0.1582],              // 510 nm
    [0.0291, 0.6082, 0.1117],             // 515 nm
    [0.06327, 0.71, 0.07824999],          // 520 nm
    [0.1096, 0.7932, 0.05725001],         // 525 nm
    [0.1655, 0.862, 0.04216],             // 530 nm
    [0.2257499, 0.9148501, 0.02984],      // 535 nm
    [0.2904, 0.954, 0.0203],              // 540 nm
    [0.3597, 0.9803, 0.0134],             // 545 nm
    [0.4334499, 0.9949501, 0.008749999],  // 550 nm
    [0.5120501, 1.0, 0.005749999],        // 555 nm
    [0.5945, 0.995, 0.0039],              // 560 nm
    [0.6784, 0.9786, 0.002749999],        // 565 nm
    [0.7621, 0.952, 0.0021],              // 570 nm
    [0.8425, 0.9154, 0.0018],             // 575 nm
    [0.9163, 0.87, 0.001650001],          // 580 nm
    [0.9786, 0.8163, 0.0014],             // 585 nm
    [1.0263, 0.757, 0.0011],              // 590 nm
    [1.0567, 0.6949, 0.001],              // 595 nm
    [1.0622, 0.631, 0.0008],              // 600 nm
    [1.0456, 0.5668, 0.0006],             // 605 nm
    [1.0026, 0.503, 0.00034],             // 610 nm
    [0.9384, 0.4412, 0.00024],            // 615 nm
    [0.8544499, 0.381, 0.00019],          // 620 nm
    [0.7514, 0.321, 0.0001],              // 625 nm
    [0.6424, 0.265, 0.00004999999],       // 630 nm
    [0.5419, 0.217, 0.00003],             // 635 nm
    [0.4479, 0.175, 0.00002],             // 640 nm
    [0.3608, 0.1382, 0.00001],            // 645 nm
    [0.2835, 0.107, 0.0],                 // 650 nm
    [0.2187, 0.0816, 0.0],                // 655 nm
    [0.1649, 0.061, 0.0],                 // 660 nm
    [0.1212, 0.04458, 0.0],               // 665 nm
    [0.0874, 0.032, 0.0],                 // 670 nm
    [0.0636, 0.0232, 0.0],                // 675 nm
    [0.04677, 0.017, 0.0],                // 680 nm
    [0.0329, 0.01192, 0.0],               // 685 nm
    [0.0227, 0.00821, 0.0],               // 690 nm
    [0.01584, 0.005723, 0.0],             // 695 nm
    [0.01135916, 0.004102, 0.0],          // 700 nm
    [0.008110916, 0.002929, 0.0],         // 705 nm
    [0.005790346, 0.002091, 0.0],         // 710 nm
    [0.004106457, 0.001484, 0.0],         // 715 nm
    [0.002899327, 0.001047, 0.0],         // 720 nm
    [0.00204919, 0.00074, 0.0],           // 725 nm
    [0.001439971, 0.00052, 0.0],          // 730 nm
    [0.0009999493, 0.0003611, 0.0],       // 735 nm
    [0.0006900786, 0.0002492, 0.0],       // 740 nm
    [0.0004760213, 0.0001719, 0.0],       // 745 nm
    [0.0003323011, 0.00012, 0.0],         // 750 nm
    [0.0002348261, 0.0000848, 0.0],       // 755 nm
    [0.0001661505, 0.00006, 0.0],         // 760 nm
    [0.000117413, 0.0000424, 0.0],        // 765 nm
    [0.00008307527, 0.00003, 0.0],        // 770 nm
    [0.00005870652, 0.0000212, 0.0],      // 775 nm
    [0.00004150994, 0.00001499, 0.0],     // 780 nm
    [0.00002935326, 0.0000106, 0.0],      // 785 nm
    [0.00002067383, 0.0000074657, 0.0],   // 790 nm
    [0.00001455977, 0.0000052578, 0.0],   // 795 nm
    [0.00001025398, 0.0000037029, 0.0],   // 800 nm
    [0.000007221456, 0.0000026078, 0.0],  // 805 nm
    [0.000005085868, 0.0000018366, 0.0],  // 810 nm
    [0.000003581652, 0.0000012934, 0.0],  // 815 nm
    [0.000002522525, 0.00000091093, 0.0], // 820 nm
    [0.000001776509, 0.00000064153, 0.0], // 825 nm
    [0.000001251141, 0.00000045181, 0.0], // 830 nm
];

/// Second radiation constant c₂ = h·c / k in metre·kelvin (CODATA 2018).
const C2: f64 = 1.438_776_877e-2;

/// Spectral radiance of a black body at wavelength `lambda_m` (metres) and temperature `t_k`, up to
/// the constant factor 2hc², which cancels when we normalise to Y = 1.
fn planck_relative(lambda_m: f64, t_k: f64) -> f64 {
    1.0 / (lambda_m.powi(5) * ((C2 / (lambda_m * t_k)).exp_m1()))
}

/// CIE XYZ of a black body at `t_k` kelvin, scaled to Y = 1.
pub fn blackbody_xyz(t_k: f64) -> [f64; 3] {
    let mut xyz = [0.0; 3];
    for (i, cmf) in CIE_1931_2DEG.iter().enumerate() {
        let lambda = (CMF_START_NM + CMF_STEP_NM * i as f64) * 1e-9;
        let b = planck_relative(lambda, t_k);
        for c in 0..3 {
            xyz[c] += b * cmf[c];
        }
    }
    let y = xyz[1];
    [xyz[0] / y, 1.0, xyz[2] / y]
}

/// CIE XYZ → linear Rec.709/sRGB primaries, D65 white (IEC 61966-2-1).
pub fn xyz_to_linear_rec709(xyz: [f64; 3]) -> [f64; 3] {
    let [x, y, z] = xyz;
    [
        3.240_454_2 * x - 1.537_138_5 * y - 0.498_531_4 * z,
        -0.969_266_0 * x + 1.876_010_8 * y + 0.041_556_0 * z,
        0.055_643_4 * x - 0.204_025_9 * y + 1.057_225_2 * z,
    ]
}

/// Rec.709 luminance of linear RGB.
pub fn luminance(rgb: [f64; 3]) -> f64 {
    0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]
}

/// The linear Rec.709 colour of a black body at `cct_k` kelvin with Rec.709 luminance 1.
///
/// Very warm temperatures lie outside the Rec.709 gamut (blue goes slightly negative below about
/// 1900 K); such channels are clipped to 0 before the luminance is renormalised, so the result is
/// always a displayable colour of luminance 1. `cct_k` is clamped to [`CCT_MIN_K`, `CCT_MAX_K`].
pub fn white(cct_k: f64) -> [f32; 3] {
    let t = if cct_k.is_finite() {
        cct_k.clamp(CCT_MIN_K, CCT_MAX_K)
    } else {
        6500.0
    };
    let rgb = xyz_to_linear_rec709(blackbody_xyz(t)).map(|c| c.max(0.0));
    let y = luminance(rgb);
    rgb.map(|c| (c / y) as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn relative_to_max(rgb: [f32; 3]) -> [f64; 3] {
        let m = rgb.iter().cloned().fold(0.0f32, f32::max) as f64;
        rgb.map(|c| c as f64 / m)
    }

    /// Published chromaticities of black bodies, relative to the largest channel (the figures the
    /// issue quotes, from the usual blackbody → sRGB tables).
    #[test]
    fn white_matches_published_blackbody_ratios() {
        let cases = [
            (2700.0, [1.0, 0.415, 0.099]),
            (4000.0, [1.0, 0.654, 0.377]),
            (6500.0, [1.0, 0.943, 0.992]),
            (10000.0, [0.609, 0.695, 1.0]),
        ];
        for (t, want) in cases {
            let got = relative_to_max(white(t));
            for c in 0..3 {
                assert!(
                    (got[c] - want[c]).abs() <= 0.005,
                    "{t} K channel {c}: got {:.4}, want {:.3}",
                    got[c],
                    want[c]
                );
            }
        }
    }

    #[test]
    fn white_has_unit_luminance() {
        for t in [1000.0, 1800.0, 2700.0, 6500.0, 12000.0, 25000.0] {
            let w = white(t).map(|c| c as f64);
            assert!(
                (luminance(w) - 1.0).abs() < 1e-5,
                "{t} K: Y = {}",
                luminance(w)
            );
            assert!(w.iter().all(|c| *c >= 0.0));
        }
    }

    #[test]
    fn cmf_table_peaks_where_the_standard_says() {
        // ȳ is the photopic luminous efficiency: 1 at 555 nm, its maximum.
        let peak = CIE_1931_2DEG
            .iter()
            .enumerate()
            .max_by(|a, b| a.1[1].total_cmp(&b.1[1]))
            .map(|(i, _)| CMF_START_NM + CMF_STEP_NM * i as f64);
        assert_eq!(peak, Some(555.0));
        assert_eq!(
            CMF_START_NM + CMF_STEP_NM * (CIE_1931_2DEG.len() - 1) as f64,
            830.0
        );
    }

    #[test]
    fn d65_ish_blackbody_is_near_the_planckian_locus_chromaticity() {
        // Planckian locus at 6500 K: x ≈ 0.3135, y ≈ 0.3237 (CIE 015 tables).
        let [x, y, z] = blackbody_xyz(6500.0);
        let (cx, cy) = (x / (x + y + z), y / (x + y + z));
        assert!(
            (cx - 0.3135).abs() < 0.001 && (cy - 0.3237).abs() < 0.001,
            "{cx} {cy}"
        );
    }
}
