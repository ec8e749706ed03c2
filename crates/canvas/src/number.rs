//! Numbers as labels and scales want them: round values for a scale's maximum and steps (rings
//! of the polar diagram, a plot's axes and isolines, the false-colour legend), and as many
//! decimals as the figures asked for need, so labels read alike whatever the decade.

/// Mantissas of a scale's steps: 1, 2, 2.5 or 5 × 10^k.
const STEPS: [f64; 4] = [1.0, 2.0, 2.5, 5.0];

/// The smallest m × 10^k not below `x`, m one of `mantissas` (ascending, in [1, 10)); 1 for a
/// value that is not positive and finite. With 1, 2, 5: 130 → 200, 200 → 200, 201 → 500.
pub fn nice_ceil(x: f64, mantissas: &[f64]) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(x.log10().floor());
    // The tolerance keeps a value that is nice but for rounding (200.00000000000003, one ulp
    // above 200) from moving up to the next mantissa.
    mantissas
        .iter()
        .map(|m| m * p)
        .find(|&v| v >= x * (1.0 - 1e-12))
        .unwrap_or(10.0 * p)
}

/// A round step (1, 2, 2.5 or 5 × 10^k) dividing `0..span` into 3 to 6 parts: the rings of a
/// polar diagram, the ticks of an axis.
pub fn nice_step(span: f64) -> f64 {
    nice_ceil(span / 5.0, &STEPS)
}

/// `v` (≥ 0) with `figures` significant figures from 1 up (whole numbers from 10^(figures − 1)
/// on, never rounded to tens) and `figures` decimals below 1: with 3, 512 → "512", 12.5 → "12.5",
/// 1.25 → "1.25", 0.25 → "0.250".
pub fn significant(v: f64, figures: usize) -> String {
    let decimals = if v < 1.0 {
        figures
    } else {
        let mut decimals = figures.saturating_sub(1);
        let mut decade = 10.0;
        while decimals > 0 && v >= decade {
            decimals -= 1;
            decade *= 10.0;
        }
        decimals
    };
    format!("{v:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_values_round_up_to_the_next_mantissa() {
        let one_two_five = [1.0, 2.0, 5.0];
        for (x, want) in [
            (0.7, 1.0),
            (130.0, 200.0),
            (200.0, 200.0),
            (199.99999999999997, 200.0),
            (200.00000000000003, 200.0),
            (201.0, 500.0),
            (5001.0, 10000.0),
            (0.0, 1.0),
            (f64::NAN, 1.0),
        ] {
            assert_eq!(nice_ceil(x, &one_two_five), want, "{x}");
        }
        // Steps: 1000 / 5 = 200 exactly; 1200 / 5 = 240 → 250; 4086 / 5 → 1000; 37 / 5 → 10.
        for (span, want) in [
            (1000.0, 200.0),
            (1200.0, 250.0),
            (4086.0, 1000.0),
            (37.0, 10.0),
        ] {
            assert_eq!(nice_step(span), want, "{span}");
            let parts = span / want;
            assert!((3.0..=6.0).contains(&parts.ceil()), "{span}: {parts} parts");
        }
    }

    #[test]
    fn decimals_follow_the_decade() {
        let three = [
            (20000.0, "20000"),
            (512.0, "512"),
            (100.0, "100"),
            (99.5, "99.5"),
            (12.5, "12.5"),
            (1.25, "1.25"),
            (1.0, "1.00"),
            (0.25, "0.250"),
            (0.0, "0.000"),
        ];
        for (v, want) in three {
            assert_eq!(significant(v, 3), want, "{v} to 3 figures");
        }
        let two = [(512.0, "512"), (10.0, "10"), (9.5, "9.5"), (0.25, "0.25")];
        for (v, want) in two {
            assert_eq!(significant(v, 2), want, "{v} to 2 figures");
        }
    }
}
