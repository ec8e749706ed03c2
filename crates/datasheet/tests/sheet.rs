//! The data sheet's figures against independent expectations: zonal lumens computed by hand,
//! CU through the LM-57 formulas typed again here step by step, the spacing criterion of a
//! Lambertian downlight against its closed form, a single-luminaire UGR through the CIE 117
//! formula, and the table's values in their known range.

use gonio_datasheet::{Datasheet, ugr};
use std::f64::consts::PI;

/// An LM-63-2002 type C file with one plane (rotationally symmetric): `lumens` per lamp,
/// opening `w` × `l` × `h` metres, candela `cd` at vertical angles `v`.
fn ies(lumens: f64, (w, l, h): (f64, f64, f64), v: &[f64], cd: &[f64]) -> Vec<u8> {
    let nums = |a: &[f64]| {
        a.iter()
            .map(|x| format!("{x}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    format!(
        "IESNA:LM-63-2002\n[LUMINAIRE] hand-made\n[MANUFAC] test\nTILT=NONE\n1 {lumens} 1 {} 1 1 2 {w} {l} {h}\n1 1 50\n{}\n0\n{}\n",
        v.len(),
        nums(v),
        nums(cd)
    )
    .into_bytes()
}

fn degrees(step: f64, to: f64) -> Vec<f64> {
    let n = (to / step).round() as usize;
    (0..=n).map(|k| k as f64 * step).collect()
}

/// A 1000 cd isotropic source, vertical angles every 10°, lamp lumens = its flux (a bare lamp).
fn isotropic() -> Datasheet {
    let v = degrees(10.0, 180.0);
    let cd = vec![1000.0; v.len()];
    Datasheet::new(&ies(4000.0 * PI, (0.0, 0.0, 0.0), &v, &cd), "iso.ies", 0).unwrap()
}

/// A Lambertian downlight I = 1000 cos γ below the horizontal, every `step` degrees to 180°,
/// with a 0.6 m square opening.
fn lambertian(step: f64) -> (Vec<f64>, Vec<f64>, Datasheet) {
    let v = degrees(step, 180.0);
    let cd: Vec<f64> = v
        .iter()
        .map(|g| {
            if *g <= 90.0 {
                1000.0 * g.to_radians().cos().max(0.0)
            } else {
                0.0
            }
        })
        .collect();
    let d = Datasheet::new(&ies(5000.0, (0.6, 0.6, 0.0), &v, &cd), "lambert.ies", 0).unwrap();
    (v, cd, d)
}

#[test]
fn zonal_lumens_of_an_isotropic_source_are_2pi_i_times_the_cosine_difference() {
    let d = isotropic();
    let z = d.zonal_lumens.values.unwrap();
    for (n, zone) in z.zones.iter().enumerate() {
        let (a, b) = (
            (10.0 * n as f64).to_radians(),
            (10.0 * (n + 1) as f64).to_radians(),
        );
        let want = 2.0 * PI * 1000.0 * (a.cos() - b.cos());
        assert!(
            (zone.lumens - want).abs() < 1e-6,
            "zone {n}: {} vs {want}",
            zone.lumens
        );
        // The lamp lumens are the flux: % lamp = % luminaire.
        assert!((zone.percent_lamp.unwrap() - zone.percent_luminaire).abs() < 1e-9);
    }
    // 0–60°: 2π · 1000 · (1 − cos 60°) = π · 1000.
    assert!((z.ranges[2].lumens - PI * 1000.0).abs() < 1e-6);
    // 90–180 is half of everything.
    assert!((z.ranges[7].percent_luminaire - 50.0).abs() < 1e-9);
}

#[test]
fn zonal_lumens_of_a_lambertian_downlight_by_hand_and_the_total_is_the_flux() {
    let (v, cd, d) = lambertian(5.0);
    let z = d.zonal_lumens.values.as_ref().unwrap();
    // By hand: each 5° band of a rotationally symmetric file emits 2π × the mean of its two
    // edge intensities × (cos a − cos b); a 10° zone holds two bands.
    let band = |k: usize| {
        2.0 * PI
            * 0.5
            * (cd[k] + cd[k + 1])
            * (v[k].to_radians().cos() - v[k + 1].to_radians().cos())
    };
    for (n, zone) in z.zones.iter().enumerate() {
        let want = band(2 * n) + band(2 * n + 1);
        assert!(
            (zone.lumens - want).abs() < 1e-9 * want.max(1.0),
            "zone {n}"
        );
    }
    // And close to the exact Lambertian zone flux π I₀ (sin² b − sin² a).
    let exact = |a: f64, b: f64| {
        PI * 1000.0 * (b.to_radians().sin().powi(2) - a.to_radians().sin().powi(2))
    };
    assert!((z.ranges[0].lumens - exact(0.0, 30.0)).abs() < 0.005 * exact(0.0, 30.0));
    assert!(z.ranges[7].lumens.abs() < 1e-9, "nothing goes up");
    // 0–180 equals the total flux the summary reports.
    let total = d.header.luminaire_lumens;
    assert!((z.ranges[8].lumens - total).abs() < 1e-9 * total);
    assert!((z.ranges[8].percent_luminaire - 100.0).abs() < 1e-9);
    // % lamp: 5000 lm rated.
    assert!((z.ranges[3].percent_lamp.unwrap() - 100.0 * total / 5000.0).abs() < 1e-9);
}

/// LM-57's zonal cavity formulas, typed again from the IES Handbook (not the library's).
fn cu_by_hand(zones: &[f64; 9], up: f64, rcr: f64, pw: f64, pcc: f64, pfc: f64) -> f64 {
    let a = [0.0, 0.041, 0.070, 0.100, 0.136, 0.190, 0.315, 0.640, 2.100];
    let b = [0.0, 0.98, 1.05, 1.12, 1.16, 1.25, 1.25, 1.25, 0.80];
    let down: f64 = zones.iter().sum();
    if rcr == 0.0 {
        return (down + pcc * up) / (1.0 - pcc * pfc);
    }
    let mut k_sum = 0.0;
    for n in 0..9 {
        let k = (-a[n] * rcr.powf(b[n])).exp();
        k_sum += k * zones[n];
    }
    let dg = k_sum / down;
    let f = 0.026 + 0.503 * (-0.270 * rcr).exp() + 0.470 * (-0.119 * rcr).exp();
    let c1 = (1.0 - pw) * (1.0 - f * f) * rcr / (2.5 * pw * (1.0 - f * f) + rcr * f * (1.0 - pw));
    let c2 = (1.0 - pcc) * (1.0 + f) / (1.0 + pcc * f);
    let c3 = (1.0 - pfc) * (1.0 + f) / (1.0 + pfc * f);
    let c0 = c1 + c2 + c3;
    let walls = 2.5 * pw * c1 * c3 * (1.0 - dg) * down / (rcr * (1.0 - pw) * (1.0 - pfc) * c0);
    let ceiling = pcc * c2 * c3 * up / ((1.0 - pcc) * (1.0 - pfc) * c0);
    let direct = (1.0 - pfc * c3 * (c1 + c2) / ((1.0 - pfc) * c0)) * dg * down / (1.0 - pfc);
    walls + ceiling + direct
}

#[test]
fn cu_of_a_bare_lamp_follows_the_zonal_cavity_formulas_step_by_step() {
    let d = isotropic();
    let t = d.coefficients_of_utilisation.values.unwrap();
    // An isotropic bare lamp sends (cos a − cos b) / 2 of its lumens into each zone.
    let zones: [f64; 9] = std::array::from_fn(|n| {
        let (a, b) = (
            (10.0 * n as f64).to_radians(),
            (10.0 * (n + 1) as f64).to_radians(),
        );
        0.5 * (a.cos() - b.cos())
    });
    let ceilings = [
        80, 80, 80, 80, 70, 70, 70, 70, 50, 50, 50, 30, 30, 30, 10, 10, 10, 0,
    ];
    let walls = [
        70, 50, 30, 10, 70, 50, 30, 10, 50, 30, 10, 50, 30, 10, 50, 30, 10, 0,
    ];
    assert_eq!(t.ceiling_percent, ceilings);
    assert_eq!(t.wall_percent, walls);
    for rcr in 0..=10 {
        for col in 0..18 {
            let want = cu_by_hand(
                &zones,
                0.5,
                f64::from(rcr),
                f64::from(walls[col]) / 100.0,
                f64::from(ceilings[col]) / 100.0,
                0.2,
            );
            let got = t.cu[rcr as usize][col];
            assert!(
                (got - want).abs() < 1e-9,
                "RCR {rcr} column {col}: {got} vs {want}"
            );
        }
    }
    // RCR 0, ceiling 80 %: two infinite planes, (½ + 0.8 · ½) / (1 − 0.8 · 0.2).
    assert!((t.cu[0][0] - 0.9 / 0.84).abs() < 1e-12);
    // CU falls as the room gets narrower, and with darker walls.
    for col in 0..18 {
        for rcr in 1..=10 {
            assert!(t.cu[rcr][col] < t.cu[rcr - 1][col] + 1e-12);
        }
    }
    for rcr in 1..=10 {
        assert!(t.cu[rcr][0] > t.cu[rcr][1] && t.cu[rcr][1] > t.cu[rcr][2]);
    }
}

#[test]
fn with_black_walls_and_ceiling_cu_is_the_direct_ratio_times_the_downward_flux() {
    // Light the floor cavity reflects goes to black surfaces and is lost, so only the direct
    // part D_G Φ_D reaches the work plane: a physical check of the formulas.
    let (_, _, d) = lambertian(5.0);
    let t = d.coefficients_of_utilisation.values.as_ref().unwrap();
    let z = d.zonal_lumens.values.as_ref().unwrap();
    let zones: Vec<f64> = z.zones[..9].iter().map(|zn| zn.lumens / 5000.0).collect();
    let a = [0.0, 0.041, 0.070, 0.100, 0.136, 0.190, 0.315, 0.640, 2.100];
    let b = [0.0, 0.98, 1.05, 1.12, 1.16, 1.25, 1.25, 1.25, 0.80];
    for rcr in 1..=10 {
        let r = f64::from(rcr);
        let direct: f64 = (0..9)
            .map(|n| (-a[n] * r.powf(b[n])).exp() * zones[n])
            .sum();
        let got = t.cu[rcr as usize][17];
        assert!((got - direct).abs() < 1e-9, "RCR {rcr}: {got} vs {direct}");
    }
}

#[test]
fn spacing_criterion_of_a_lambertian_downlight_is_its_closed_form() {
    // Midpoint of two: 2 I₀ cos⁴θ = I₀ with tan θ = x/2 → x = 2√(√2 − 1).
    // Centre of four: 4 I₀ cos⁴θ = I₀ with tan θ = x/√2 → x = √2.
    let (_, _, d) = lambertian(1.0);
    let sc = d.spacing_criterion.values.unwrap();
    let along = 2.0 * (2f64.sqrt() - 1.0).sqrt();
    for (name, v, want) in [
        ("0-180", sc.c0_c180, along),
        ("90-270", sc.c90_c270, along),
        ("diagonal", sc.diagonal, 2f64.sqrt()),
    ] {
        let v = v.unwrap();
        assert!((v - want).abs() < 0.005, "{name}: {v} vs {want}");
    }
}

#[test]
fn a_single_luminaire_ugr_by_the_cie_117_formula() {
    // 1000 cd isotropic luminaire, 0.6 m × 0.6 m flat opening, 1 m to the side, 2 m above the
    // eye, 4 m ahead; background 10 cd/m².
    let d = isotropic();
    let v = degrees(10.0, 180.0);
    let bytes = ies(4000.0 * PI, (0.6, 0.6, 0.0), &v, &vec![1000.0; v.len()]);
    let p = gonio_photometry::read(&bytes).unwrap();
    let lum = gonio_datasheet::Luminaire::new(&p, 0).unwrap();
    assert!(d.ugr.values.is_none(), "no area, no UGR");
    let (t, h, r, lb) = (1.0f64, 2.0f64, 4.0f64, 10.0f64);
    let s = ugr::source(&lum.distribution, &lum.opening, t, h, r, ugr::View::Endwise).unwrap();
    // By hand.
    let dist2 = t * t + h * h + r * r; // 21 m²
    let area = 0.36 * h / dist2.sqrt(); // the flat opening seen at cos γ = h / d
    let lum_cd_m2 = 1000.0 / area;
    let omega = area / dist2;
    let tau = (t / h).atan().to_degrees(); // 26.57°
    let sigma = ((t * t + h * h).sqrt() / r).atan().to_degrees(); // 29.21°
    let ln_p = (35.2 - 0.31889 * tau - 1.22 * (-2.0 * tau / 9.0).exp()) * 1e-3 * sigma
        + (21.0 + 0.26667 * tau - 0.002963 * tau * tau) * 1e-5 * sigma * sigma;
    let p_index = ln_p.exp();
    let want = 8.0 * (0.25 / lb * lum_cd_m2 * lum_cd_m2 * omega / (p_index * p_index)).log10();
    assert!((s.luminance - lum_cd_m2).abs() < 1e-6 * lum_cd_m2);
    assert!((s.solid_angle - omega).abs() < 1e-12);
    assert!((s.position_index - p_index).abs() < 1e-12);
    let got = ugr::ugr(lb, &[s]).unwrap();
    assert!((got - want).abs() < 1e-9, "{got} vs {want}");
    // A source on the line of sight has position index 1.
    assert!((ugr::position_index(0.0, 1e-9, 1.0) - 1.0).abs() < 1e-6);
    // Behind the eye: not seen.
    assert!(
        ugr::source(
            &lum.distribution,
            &lum.opening,
            t,
            h,
            -1.0,
            ugr::View::Endwise
        )
        .is_none()
    );
}

#[test]
fn the_form_factor_of_two_facing_squares_is_the_textbook_value() {
    // Squares of side = distance: F = 0.1998 (tables of parallel-plate view factors).
    assert!((ugr::parallel_form_factor(1.0, 1.0, 1.0) - 0.1998).abs() < 1e-4);
    // Huge plates close together see only each other.
    assert!(ugr::parallel_form_factor(1000.0, 1000.0, 1.0) > 0.99);
}

#[test]
fn ugr_table_values_stay_in_the_known_range_and_grow_with_the_room() {
    let (_, _, d) = lambertian(5.0);
    let t = d.ugr.values.unwrap();
    assert_eq!(t.rows.len(), 19);
    for row in &t.rows {
        for v in row.crosswise.iter().chain(&row.endwise) {
            let v = v.unwrap();
            assert!(
                (10.0..=34.0).contains(&v),
                "{}H × {}H: {v}",
                row.x_h,
                row.y_h
            );
        }
        // Rotationally symmetric with a square opening: crosswise and endwise agree.
        for (a, b) in row.crosswise.iter().zip(&row.endwise) {
            assert!((a.unwrap() - b.unwrap()).abs() < 1e-9);
        }
    }
    // Darker walls (less background) glare more: column 1 (70/30/20) above column 0 (70/50/20).
    for row in &t.rows {
        assert!(row.crosswise[1].unwrap() > row.crosswise[0].unwrap());
    }
    // A longer room along the line of sight shows more luminaires: 4H × 8H above 4H × 2H.
    assert!(t.rows[10].crosswise[0].unwrap() > t.rows[6].crosswise[0].unwrap());
}

#[test]
fn luminance_is_intensity_over_the_projected_area() {
    let (_, _, d) = lambertian(5.0);
    let t = d.luminance.values.unwrap();
    assert_eq!(t.c_planes_deg, vec![0.0]);
    // A flat Lambertian opening has the same luminance at every angle: I₀ / A.
    for (k, row) in t.cd_per_m2.iter().enumerate() {
        assert!(
            (row[0] - 1000.0 / 0.36).abs() < 1.0,
            "γ {}: {}",
            t.gamma_deg[k],
            row[0]
        );
    }
}

#[test]
fn the_cone_follows_the_inverse_square_law() {
    // A narrow beam: 10 000 cd on the axis, 0 from 30° on.
    let v = degrees(5.0, 90.0);
    let cd: Vec<f64> = v
        .iter()
        .map(|g| (10_000.0 * (1.0 - g / 30.0)).max(0.0))
        .collect();
    let d = Datasheet::new(&ies(1000.0, (0.1, 0.1, 0.0), &v, &cd), "spot.ies", 0).unwrap();
    let c = d.illuminance_cone.values.unwrap();
    // 50 % at 15°: a 30° beam.
    assert!((c.beam_angle_deg.0 - 30.0).abs() < 0.01);
    for r in &c.rows {
        let dist = r.distance_m;
        assert!((r.centre_lux - 10_000.0 / (dist * dist)).abs() < 1e-9);
        let want = 2.0 * dist * 15f64.to_radians().tan();
        assert!((r.diameter_c0_c180_m - want).abs() < 1e-3);
    }
    // The wide isotropic source is no spot.
    assert!(isotropic().illuminance_cone.values.is_none());
}

#[test]
fn type_b_files_say_why_the_room_blocks_do_not_apply() {
    let file = "IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 3 2 2 0.2 0.2 0\n1 1 100\n-10 0 10\n0 45 90\n100 200 100\n50 100 50\n20 40 20\n";
    let d = Datasheet::new(file.as_bytes(), "flood.ies", 0).unwrap();
    assert_eq!(d.header.photometric_type, "B");
    for why in [
        &d.zonal_lumens.not_applicable,
        &d.coefficients_of_utilisation.not_applicable,
        &d.spacing_criterion.not_applicable,
        &d.ugr.not_applicable,
    ] {
        assert!(why.as_deref().unwrap().contains("type B"), "{why:?}");
    }
    assert!(d.candela.values.is_some());
    // The cone applies along the photometric axis.
    assert!(d.illuminance_cone.values.is_some());
}

#[test]
fn bad_bytes_are_an_error_not_a_panic() {
    assert!(Datasheet::new(b"\x89PNG\r\n", "x.png", 0).is_err());
    assert!(Datasheet::new(b"", "empty", 0).is_err());
}

#[test]
fn direct_ratios_agree_with_those_real_eulumdat_files_state() {
    // EULUMDAT files state the direct ratios their maker's software computed (CIE 52 / LiTG
    // method) for room indices k = 0.6 … 5. The IES direct ratio D_G at RCR = 5 / k is the same
    // quantity by another method (zonal multipliers), so the two agree only to a method
    // tolerance; a misread distribution (units, planes, flux) would miss by far more.
    for (file, tolerance) in [
        ("sample8.ldt", 0.02),
        ("sample6.ldt", 0.03),
        ("sample5.ldt", 0.045),
    ] {
        let bytes = gonio_testkit::fixture(&format!(
            "fixtures/eulumdat/valid/corpus/123VincentB+eulumdat-py/{file}"
        ));
        let p = gonio_photometry::read(&bytes).unwrap();
        let gonio_photometry::Photometry::Eulumdat(e) = &p else {
            panic!("{file} is EULUMDAT")
        };
        let lum = gonio_datasheet::Luminaire::new(&p, 0).unwrap();
        let f = gonio_datasheet::cu::ZonalFractions::of(&lum);
        for (k, stated) in gonio_photometry::eulumdat::ROOM_INDICES
            .iter()
            .zip(e.direct_ratios)
        {
            let ours = gonio_datasheet::cu::direct_ratio(&f, 5.0 / k);
            assert!(
                (ours - stated).abs() < tolerance,
                "{file} k = {k}: {ours:.3} vs {stated}"
            );
        }
    }
}

/// The root in (0, 1) of a function rising or falling through 0 there, by bisection.
fn root(f: impl Fn(f64) -> f64) -> f64 {
    let (mut lo, mut hi) = (1e-9, 1.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if (f(lo) < 0.0) == (f(mid) < 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn spacing_criterion_of_an_asymmetric_downlight_is_its_closed_form() {
    // I = I₀ cos θ (1 + ½ sin²θ cos 4C + 0.3 sin θ cos C), stated every 45° all round. The
    // cos C part cancels between opposite luminaires (and among the four of the diagonal), the
    // cos 4C part is +1 in C0/C90 and −1 on the diagonals. With u = cos²θ:
    //   along a plane: 2u² (1 + ½ (1 − u)) = 1, tan θ = x / 2,
    //   diagonal:      4u² (1 − ½ (1 − u)) = 1, tan θ = x / √2.
    let v = degrees(1.0, 90.0);
    let planes = degrees(45.0, 360.0);
    let mut cd = Vec::new();
    for c in &planes {
        let c = c.to_radians();
        for g in &v {
            let t = g.to_radians();
            let s = t.sin();
            cd.push(1000.0 * t.cos() * (1.0 + 0.5 * s * s * (4.0 * c).cos() + 0.3 * s * c.cos()));
        }
    }
    let nums = |a: &[f64]| {
        a.iter()
            .map(|x| format!("{x}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let file = format!(
        "IESNA:LM-63-2002\nTILT=NONE\n1 5000 1 {} {} 1 2 0.6 0.6 0\n1 1 50\n{}\n{}\n{}\n",
        v.len(),
        planes.len(),
        nums(&v),
        nums(&planes),
        nums(&cd)
    );
    let d = Datasheet::new(file.as_bytes(), "asym.ies", 0).unwrap();
    let sc = d.spacing_criterion.values.unwrap();
    let u_along = root(|u| 2.0 * u * u * (1.0 + 0.5 * (1.0 - u)) - 1.0);
    let u_diag = root(|u| 4.0 * u * u * (1.0 - 0.5 * (1.0 - u)) - 1.0);
    let along = 2.0 * (1.0 / u_along - 1.0).sqrt();
    let diag = 2f64.sqrt() * (1.0 / u_diag - 1.0).sqrt();
    for (name, got, want) in [
        ("0-180", sc.c0_c180, along),
        ("90-270", sc.c90_c270, along),
        ("diagonal", sc.diagonal, diag),
    ] {
        let got = got.unwrap();
        assert!((got - want).abs() < 0.005, "{name}: {got} vs {want}");
    }
}

#[test]
fn the_polar_diagram_of_a_real_file_with_a_long_name_has_no_label_over_another() {
    let bytes = gonio_testkit::fixture(
        "fixtures/ies/valid/corpus/mrdoob+three.js/007cfb11e343e2f42e3b476be4ab684e.ies",
    );
    let title = "BEGA 50975.6K3 recessed downlight, preliminary photometry of 2024 (copy).ies";
    let p = gonio_photometry::read(&bytes).unwrap();
    let lum = gonio_datasheet::Luminaire::new(&p, 0).unwrap();
    let d = gonio_datasheet::plot::polar(&lum, title);
    let size = gonio_datasheet::plot::POLAR_SIZE as f32;
    let boxed = d.label_boxes();
    let page = gonio_canvas::Rect {
        x0: 0.0,
        y0: 0.0,
        x1: size,
        y1: size,
    };
    for (b, l) in &boxed {
        assert!(page.contains(b), "{:?} at {b:?} leaves the figure", l.text);
    }
    let grown: Vec<_> = boxed.iter().map(|b| b.0.inflated(0.5)).collect();
    let bad: Vec<_> = gonio_canvas::overlapping(&grown)
        .into_iter()
        .map(|(i, j)| (&boxed[i].1.text, &boxed[j].1.text))
        .collect();
    assert!(bad.is_empty(), "overlapping labels: {bad:?}");
    // The long title is shortened in the middle; the legend and the maximum are all there.
    let texts: Vec<&str> = boxed.iter().map(|b| b.1.text.as_str()).collect();
    let shown = texts
        .iter()
        .find(|t| t.contains('…'))
        .expect("the title shortened");
    let (start, end) = shown.split_once('…').unwrap();
    assert!(
        title.starts_with(start) && title.ends_with(end),
        "{shown:?}"
    );
    for t in ["C0–C180", "C90–C270", "0°", "90°", "180°"] {
        assert!(texts.contains(&t), "{t} missing from {texts:?}");
    }
    assert!(texts.iter().any(|t| t.starts_with("max ")));
    // The SVG says the same text size the boxes were measured at.
    let svg = d.to_svg();
    assert!(
        svg.contains(&format!("font-size=\"{}\"", d.text_size)),
        "{svg:.300}"
    );
}
