//! A light's output in lumens beside its dimmer: what it emits now (its distribution's flux at
//! its candela scale, times the dimmer), and typing lumens moves the dimmer to give them, so the
//! scene file keeps its candela scale and only `intensity` changes on Ctrl+S.

use gonio_render::ldt::Ldt;

/// Lumens per candela of scale: the LDT's flux ([`Ldt::flux`], as `gonio info` reports it)
/// divided by its scale; 0 for an LDT without light.
pub fn flux_per_candela(ldt: &Ldt) -> f64 {
    ldt.flux() / ldt.meta.candela_scale
}

/// The lumens a light gives at `candela_scale` and dimmer `intensity` with a distribution of
/// `per_cd` lumens per candela.
pub fn lumens(candela_scale: f64, intensity: f64, per_cd: f64) -> f64 {
    candela_scale * intensity * per_cd
}

/// The dimmer setting that gives `lm` lumens, or `None` where no setting can (no light).
pub fn intensity_for(lm: f64, candela_scale: f64, per_cd: f64) -> Option<f64> {
    let full = candela_scale * per_cd;
    (full > 0.0 && lm.is_finite() && lm >= 0.0).then(|| lm / full)
}

/// The lumens field beside the dimmer; the new dimmer setting when it was edited.
pub fn field(ui: &mut egui::Ui, candela_scale: f64, intensity: f64, per_cd: f64) -> Option<f64> {
    let mut lm = lumens(candela_scale, intensity, per_cd);
    let before = lm;
    let changed = ui
        .horizontal(|ui| {
            let r = ui.add(
                egui::DragValue::new(&mut lm)
                    .range(0.0..=f64::MAX)
                    .speed((before * 0.005).max(1.0))
                    .max_decimals(0)
                    .suffix(" lm"),
            );
            ui.small("flux (sets the dimmer)");
            r.changed()
        })
        .inner;
    if changed && lm != before {
        intensity_for(lm, candela_scale, per_cd)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gonio_render::ldt::BakeOptions;

    #[test]
    fn lumens_follow_the_dimmer_and_typed_lumens_set_it() {
        // A uniform 100 cd source: 4π · 100 = 1256.6 lm at full, half that at a dimmer of 0.5.
        let ldt = Ldt::bake_fn(
            |_, _| 100.0,
            &BakeOptions {
                size: 128,
                samples: 2,
                source: None,
            },
        );
        let per_cd = flux_per_candela(&ldt);
        let full = lumens(ldt.meta.candela_scale, 1.0, per_cd);
        assert!(
            (full / (400.0 * std::f64::consts::PI) - 1.0).abs() < 0.005,
            "{full}"
        );
        let half = lumens(ldt.meta.candela_scale, 0.5, per_cd);
        assert!((half - full / 2.0).abs() < 1e-9);
        let x = intensity_for(full * 1.5, ldt.meta.candela_scale, per_cd).unwrap();
        assert!((x - 1.5).abs() < 1e-12);
        assert_eq!(intensity_for(10.0, 100.0, 0.0), None);
    }
}
