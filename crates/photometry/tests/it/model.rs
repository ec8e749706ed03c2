//! The model against hand computations: fluxes of distributions with known integrals, the
//! sweep expansions, the factors, and the type A/B axes on hand-made files.

use crate::common::*;
use gonio_photometry::{Distribution, Summary, parse};
use gonio_testkit::rel;
use std::f64::consts::PI;

fn dist(text: &str) -> Distribution {
    Distribution::from_ies(&parse(text.as_bytes()).unwrap())
}

#[test]
fn uniform_sphere_is_4_pi_times_i() {
    // Rotationally symmetric, one plane.
    let d = dist(&type_c(&steps(0.0, 180.0, 180), &[0.0], |_, _| 1000.0));
    assert!(rel(d.flux(), 4.0 * PI * 1000.0) < 1e-12, "{}", d.flux());
    // The same with a full 0–360° sweep of 24 planes.
    let d = dist(&type_c(
        &steps(0.0, 180.0, 36),
        &steps(0.0, 360.0, 24),
        |_, _| 1000.0,
    ));
    assert!(rel(d.flux(), 4.0 * PI * 1000.0) < 1e-12, "{}", d.flux());
    assert_eq!(
        d.downward_flux().map(|f| rel(f, 2.0 * PI * 1000.0) < 1e-12),
        Some(true)
    );
}

#[test]
fn cosine_lower_hemisphere_is_pi_times_i0() {
    // I = I0 cos θ for θ ≤ 90°: ∫ I0 cos θ sin θ dθ dφ = π I0.
    let i0 = 2500.0;
    let d = dist(&type_c(&steps(0.0, 90.0, 180), &[0.0], |_, v| {
        i0 * v.to_radians().cos().max(0.0)
    }));
    assert!(rel(d.flux(), PI * i0) < 1e-3, "{} vs {}", d.flux(), PI * i0);
    // Nothing above the measured range.
    assert_eq!(d.intensity(100f64.to_radians(), 0.3), 0.0);
    // The independent quadrature of the interpolated intensity agrees too.
    let q = quadrature_flux(|t, p| d.intensity(t, p), 720, 8);
    assert!(rel(q, PI * i0) < 1e-3, "{q}");
}

#[test]
fn cosine_beam_and_field_angles() {
    // cos θ = 0.5 at 60° → beam 120°; cos θ = 0.1 at 84.26° → field 168.52°.
    let f = parse(
        type_c(&steps(0.0, 90.0, 180), &[0.0], |_, v| {
            1000.0 * v.to_radians().cos()
        })
        .as_bytes(),
    )
    .unwrap();
    let s = Summary::new(&f);
    let field = 2.0 * 0.1f64.acos().to_degrees();
    for (got, want) in [
        (s.beam_angle_deg.c0_c180, 120.0),
        (s.beam_angle_deg.c90_c270, 120.0),
        (s.field_angle_deg.c0_c180, field),
        (s.field_angle_deg.c90_c270, field),
    ] {
        assert!((got - want).abs() < 0.02, "{got} vs {want}");
    }
    assert_eq!(s.nadir_candela, 1000.0);
    assert_eq!(s.max_candela, 1000.0);
    assert_eq!(s.downward_flux_fraction, Some(1.0));
}

#[test]
fn uniform_sphere_spread_is_capped_at_360() {
    let f = parse(type_c(&steps(0.0, 180.0, 18), &[0.0], |_, _| 10.0).as_bytes()).unwrap();
    let s = Summary::new(&f);
    assert_eq!(s.beam_angle_deg.c0_c180, 360.0);
    assert_eq!(s.field_angle_deg.c90_c270, 360.0);
    assert!((s.downward_flux_fraction.unwrap() - 0.5).abs() < 1e-12);
}

/// An azimuth-dependent test function in degrees.
fn g(h: f64, v: f64) -> f64 {
    let (h, v) = (h.to_radians(), v.to_radians());
    (1.0 + v.sin()) * (100.0 + 40.0 * h.cos() + 25.0 * (2.0 * h).cos() + 10.0 * h.sin().abs())
}

#[test]
fn sweeps_expand_by_their_symmetry() {
    let v = steps(0.0, 180.0, 12);
    // Quadrant: symmetric about C0–C180 and C90–C270, so g' (h) = g(h) with h folded into 0..90.
    let fold_q = |h: f64| {
        let h = h.rem_euclid(360.0);
        let h = if h > 180.0 { 360.0 - h } else { h };
        if h > 90.0 { 180.0 - h } else { h }
    };
    let q = dist(&type_c(&v, &steps(0.0, 90.0, 6), g));
    // Bilateral about C0–C180: g(h) with h folded into 0..180.
    let fold_b = |h: f64| {
        let h = h.rem_euclid(360.0);
        if h > 180.0 { 360.0 - h } else { h }
    };
    let b = dist(&type_c(&v, &steps(0.0, 180.0, 12), g));
    // Bilateral about C90–C270: h ↦ 180 − h.
    let fold_c = |h: f64| {
        let h = h.rem_euclid(360.0);
        if (90.0..=270.0).contains(&h) {
            h
        } else {
            (180.0 - h).rem_euclid(360.0)
        }
    };
    let c = dist(&type_c(&v, &steps(90.0, 270.0, 12), g));
    let full = dist(&type_c(&v, &steps(0.0, 360.0, 24), g));
    for k in 0..24 {
        let h = 15.0 * k as f64 - 360.0; // also negative azimuths
        for &vv in &v {
            let (t, p) = (vv.to_radians(), h.to_radians());
            assert!(
                (q.intensity(t, p) - g(fold_q(h), vv)).abs() < 1e-9,
                "quadrant {h} {vv}"
            );
            assert!(
                (b.intensity(t, p) - g(fold_b(h), vv)).abs() < 1e-9,
                "bilateral {h} {vv}"
            );
            assert!(
                (c.intensity(t, p) - g(fold_c(h), vv)).abs() < 1e-9,
                "90-270 {h} {vv}"
            );
            assert!(
                (full.intensity(t, p) - g(h.rem_euclid(360.0), vv)).abs() < 1e-9,
                "full {h} {vv}"
            );
        }
    }
}

#[test]
fn intensity_is_exact_at_grid_points_and_bilinear_between() {
    let v = steps(0.0, 90.0, 9);
    let h = steps(0.0, 360.0, 8);
    let d = dist(&type_c(&v, &h, |a, b| {
        if a == 360.0 { g(0.0, b) } else { g(a, b) }
    }));
    for &a in &h[..8] {
        for &b in &v {
            assert_eq!(d.intensity(b.to_radians(), a.to_radians()), g(a, b));
        }
    }
    // Midway between four grid points: the mean of the four corners.
    let mid = d.intensity(15f64.to_radians(), 22.5f64.to_radians());
    let want = 0.25 * (g(0.0, 10.0) + g(0.0, 20.0) + g(45.0, 10.0) + g(45.0, 20.0));
    assert!((mid - want).abs() < 1e-9, "{mid} vs {want}");
    // Continuous across φ = 0.
    let t = 33f64.to_radians();
    assert!((d.intensity(t, -1e-9) - d.intensity(t, 0.0)).abs() < 1e-6);
    assert!((d.intensity(t, 2.0 * PI) - d.intensity(t, 0.0)).abs() < 1e-9);
}

/// One header-to-numbers file with the given version line and ballast line.
fn factors_file(header: &str, multiplier: f64, ballast: &str) -> String {
    format!("{header}\nTILT=NONE\n1 -1 {multiplier} 2 1 1 2 0 0 0\n{ballast}\n0 180\n0\n100 100\n")
}

#[test]
fn factors_follow_the_edition() {
    let sphere = 4.0 * PI * 100.0;
    // (version line, candela multiplier, ballast line, expected flux ÷ that of 100 cd all round)
    let cases = [
        // Multiplier × ballast factor everywhere.
        ("IESNA:LM-63-2002", 2.0, "0.5 1 0", 1.0),
        ("IESNA:LM-63-2002", 3.0, "1 1 0", 3.0),
        // The middle number: a factor in 1986/1991, future use in 1995/2002, file generation
        // type in 2019.
        ("IESNA91", 1.0, "1 0.8 0", 0.8),
        ("free text, 1986", 1.0, "1 0.8 0", 0.8),
        ("IESNA:LM-63-1995", 1.0, "1 0.8 0", 1.0),
        ("IESNA:LM-63-2002", 1.0, "1 0.8 0", 1.0),
        ("IES:LM-63-2019", 1.0, "1 1.10001 0", 1.0),
    ];
    for (header, multiplier, ballast, factor) in cases {
        let flux = dist(&factors_file(header, multiplier, ballast)).flux();
        assert!(
            rel(flux, factor * sphere) < 1e-12,
            "{header}, multiplier {multiplier}, ballast line `{ballast}`: {flux} lm, want \
             {factor} × {sphere}"
        );
    }
}

#[test]
fn summary_lor_and_efficacy() {
    // 2 lamps × 1000 lm, a uniform 100 cd sphere (1256.6 lm), 50 W.
    let text = "IESNA:LM-63-2002\nTILT=NONE\n2 1000 1 2 1 1 2 0 0 0\n1 1 50\n0 180\n0\n100 100\n";
    let s = Summary::new(&parse(text.as_bytes()).unwrap());
    let flux = 4.0 * PI * 100.0;
    assert_eq!(s.lamp_lumens, Some(2000.0));
    assert!(rel(s.lor.unwrap(), flux / 2000.0) < 1e-12);
    assert_eq!(s.input_watts, Some(50.0));
    assert!(rel(s.efficacy_lm_per_w.unwrap(), flux / 50.0) < 1e-12);
    // Absolute photometry: no lamp lumens, no LOR.
    let abs = Summary::new(&parse(text.replace("2 1000 1", "1 -1 1").as_bytes()).unwrap());
    assert_eq!((abs.lamp_lumens, abs.lor), (None, None));
}

/// A hand-made type B (or A) file: 0 cd everywhere except 100 cd at (H = 30°, V = 0°) and
/// 200 cd at (H = 0°, V = 30°).
fn hand_ab(kind: u8) -> Distribution {
    let a = [-90.0, -30.0, 0.0, 30.0, 90.0];
    let mut text = format!("IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 5 5 {kind} 2 0 0 0\n1 1 0\n");
    text += "-90 -30 0 30 90\n-90 -30 0 30 90\n";
    for &h in &a {
        for &v in &a {
            let c = if (h, v) == (30.0, 0.0) {
                100
            } else if (h, v) == (0.0, 30.0) {
                200
            } else {
                0
            };
            text += &format!("{c} ");
        }
        text += "\n";
    }
    dist(&text)
}

#[test]
fn type_b_axes() {
    // Type B: H is a longitude about O (H = +90° along W = O × S), V the latitude towards O.
    let d = hand_ab(2);
    let deg = f64::to_radians;
    assert!((d.intensity(deg(30.0), deg(90.0)) - 100.0).abs() < 1e-9); // H = +30°: towards W
    assert!(d.intensity(deg(30.0), deg(270.0)).abs() < 1e-9); // H = −30°
    assert!((d.intensity(deg(30.0), 0.0) - 200.0).abs() < 1e-9); // V = +30°: towards O
    assert!(d.intensity(deg(30.0), deg(180.0)).abs() < 1e-9); // V = −30°
    assert_eq!(d.intensity(deg(150.0), 0.4), 0.0); // behind the luminaire
    let (t, p) = d.max_direction();
    assert!(
        (t.to_degrees() - 30.0).abs() < 1e-9 && p.to_degrees().abs() < 1e-9,
        "{t} {p}"
    );
}

#[test]
fn type_a_axes() {
    // Type A: a quarter turn about S from type B: the pole is W, H = +90° along −O.
    let d = hand_ab(3);
    let deg = f64::to_radians;
    assert!((d.intensity(deg(30.0), deg(180.0)) - 100.0).abs() < 1e-9); // H = +30°: towards −O
    assert!(d.intensity(deg(30.0), 0.0).abs() < 1e-9);
    assert!((d.intensity(deg(30.0), deg(90.0)) - 200.0).abs() < 1e-9); // V = +30°: towards W
    assert!(d.intensity(deg(30.0), deg(270.0)).abs() < 1e-9);
}

#[test]
fn type_b_uniform_front_hemisphere_and_lateral_symmetry() {
    // 50 cd over H, V in −90..90: the front hemisphere, 2π · 50 lm by ΔH · (sin V₂ − sin V₁).
    let mut text = String::from("IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 7 4 2 2 0 0 0\n1 1 0\n");
    text += "-90 -60 -30 0 30 60 90\n0 30 60 90\n";
    for h in [0.0f64, 30.0, 60.0, 90.0] {
        for v in [-90.0f64, -60.0, -30.0, 0.0, 30.0, 60.0, 90.0] {
            text += &format!("{} ", 50.0 + h + 0.5 * v);
        }
        text += "\n";
    }
    let d = dist(&text);
    let deg = f64::to_radians;
    // Lateral symmetry: H and −H agree (φ = 90° and 270° at V = 0).
    for t in [10.0, 30.0, 60.0] {
        assert!((d.intensity(deg(t), deg(90.0)) - d.intensity(deg(t), deg(270.0))).abs() < 1e-9);
        assert!((d.intensity(deg(t), deg(90.0)) - (50.0 + t)).abs() < 1e-9);
    }
    let uniform = text
        .lines()
        .take(6)
        .chain(std::iter::repeat_n("50 50 50 50 50 50 50", 4))
        .collect::<Vec<_>>()
        .join("\n");
    let u = dist(&uniform);
    assert!(rel(u.flux(), 2.0 * PI * 50.0) < 1e-12, "{}", u.flux());
    let q = quadrature_flux(|t, p| u.intensity(t, p), 360, 360);
    assert!(rel(q, 2.0 * PI * 50.0) < 1e-3, "{q}");
}

#[test]
fn hard_edge_spread_stops_at_the_edge() {
    // 100 cd over the lower hemisphere and nothing above: beam and field are both exactly 180°,
    // not a little more (the crossing is at the end of the measured range, not in the dark).
    let f = parse(type_c(&steps(0.0, 90.0, 18), &[0.0], |_, _| 100.0).as_bytes()).unwrap();
    let s = Summary::new(&f);
    for a in [
        s.beam_angle_deg.c0_c180,
        s.beam_angle_deg.c90_c270,
        s.field_angle_deg.c0_c180,
        s.field_angle_deg.c90_c270,
    ] {
        assert!((a - 180.0).abs() < 1e-6, "{a}");
    }
}
