//! The figures a designer signs off: Ē, Emin, Emax and the uniformities, and PASS/FAIL.

/// Statistics of the illuminance values of one grid (maintained, lux).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stats {
    /// The average Ē.
    pub e_avg: f64,
    /// The minimum.
    pub e_min: f64,
    /// The maximum.
    pub e_max: f64,
    /// Overall uniformity U0 = Emin / Ē; `None` where Ē = 0 (undefined).
    pub u0: Option<f64>,
    /// Diversity Ud = Emin / Emax; `None` where Emax = 0.
    pub ud: Option<f64>,
}

impl Stats {
    /// The statistics of `values`; all zero (uniformities undefined) for an empty list.
    pub fn of(values: &[f64]) -> Stats {
        if values.is_empty() {
            return Stats {
                e_avg: 0.0,
                e_min: 0.0,
                e_max: 0.0,
                u0: None,
                ud: None,
            };
        }
        let e_avg = values.iter().sum::<f64>() / values.len() as f64;
        let e_min = values.iter().copied().fold(f64::INFINITY, f64::min);
        let e_max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let ratio = |a: f64, b: f64| (b > 0.0).then(|| a / b);
        Stats {
            e_avg,
            e_min,
            e_max,
            u0: ratio(e_min, e_avg),
            ud: ratio(e_min, e_max),
        }
    }

    /// Whether Ē ≥ `required_lux` and U0 ≥ `required_u0` (an undefined U0 fails); `None` when
    /// neither is required.
    pub fn pass(&self, required_lux: Option<f64>, required_u0: Option<f64>) -> Option<bool> {
        if required_lux.is_none() && required_u0.is_none() {
            return None;
        }
        let lux_ok = required_lux.is_none_or(|r| self.e_avg >= r);
        let u0_ok = required_u0.is_none_or(|r| self.u0.is_some_and(|u| u >= r));
        Some(lux_ok && u0_ok)
    }
}
