//! Numbers as labels print them: as many decimals as the figures asked for need, so a legend or
//! a grid's cells read alike whatever the decade.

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
