//! `gonio report`: the data sheet written as HTML, PDF, JSON and SVG; every number on the page
//! equals the JSON; the page renders in a real browser (headless Chromium); the PDF's text, as
//! poppler reads it back, holds every number of the page, in an embedded font; bad input exits
//! 2; and `gonio info --json` carries the zonal lumens and spacing criteria.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::{assert_fonts_embedded, gonio, pdf_words, poppler, stderr};

/// A real file with a luminous opening (0.24 m × 0.27 m) and 37 × 37 angles.
const IES: &str =
    "fixtures/ies/valid/corpus/gkjohnson+3d-demo-data/02a7562c650498ebb301153dbbf59207.ies";
/// A real EULUMDAT file with a rectangular luminous opening.
const LDT: &str = "fixtures/eulumdat/valid/corpus/dlippok+photometric-viewer/rectangular_luminaire_rectangular_luminous_opening.ldt";

fn path(rel: &str) -> PathBuf {
    crate::repo().join(rel)
}

/// Runs `gonio report IN -o DIR/NAME`, which must succeed, and returns what it wrote (as text;
/// a PDF's binary parts lossily).
fn report(input: &Path, dir: &Path, name: &str) -> String {
    let out_path = dir.join(name);
    let out = gonio(&[
        "report",
        input.to_str().unwrap(),
        "-o",
        out_path.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "stderr: {}", stderr(&out));
    String::from_utf8_lossy(&std::fs::read(&out_path).unwrap()).into_owned()
}

/// Every `data-json="PTR">TEXT<` of the page: pointer and shown text.
fn cells(html: &str) -> Vec<(String, String)> {
    let mut found = Vec::new();
    let mut rest = html;
    while let Some(i) = rest.find("data-json=\"") {
        rest = &rest[i + 11..];
        let end = rest.find('"').unwrap();
        let ptr = rest[..end].to_owned();
        let open = rest.find('>').unwrap();
        let close = rest[open..].find('<').unwrap() + open;
        found.push((ptr, rest[open + 1..close].to_owned()));
        rest = &rest[close..];
    }
    found
}

/// Checks each cell against the JSON and that no number on the page lacks a pointer.
fn page_matches_json(html: &str, json: &Value) -> usize {
    let cells = cells(html);
    for (ptr, text) in &cells {
        let v = json
            .pointer(ptr)
            .unwrap_or_else(|| panic!("{ptr} is not in the JSON"));
        if text == "—" {
            assert!(v.is_null(), "{ptr}: the page shows a dash, the JSON {v}");
            continue;
        }
        let shown: f64 = text.parse().unwrap_or_else(|_| panic!("{ptr}: {text:?}"));
        let decimals = text.split('.').nth(1).map_or(0, str::len) as i32;
        let want = v
            .as_f64()
            .unwrap_or_else(|| panic!("{ptr}: {v} is no number"));
        let half_unit = 0.5 * 10f64.powi(-decimals) * (1.0 + 1e-9);
        assert!(
            (shown - want).abs() <= half_unit,
            "{ptr}: the page shows {text}, the JSON {want}"
        );
    }
    // No plain table cell holds a bare number: every number on the page has its pointer.
    for piece in html.split("<td>").skip(1).chain(html.split("<th>").skip(1)) {
        let text = &piece[..piece.find('<').unwrap_or(piece.len())];
        assert!(
            text.trim().parse::<f64>().is_err(),
            "a number without a pointer: {text}"
        );
    }
    cells.len()
}

/// Checks the PDF sheet `pdf` of `stem` against its HTML page and JSON: every number of the
/// page is a word of the PDF's text, as often as the page shows it (the PDF may hold more: the
/// figures' axis labels, the foot line); the flux, efficacy and CU straight from the JSON; the
/// font embedded; more than one page.
fn pdf_holds_the_page(pdf: &Path, html: &str, json: &Value, stem: &str) {
    let bytes = std::fs::read(pdf).unwrap();
    assert!(bytes.starts_with(b"%PDF-"), "{stem}: no PDF header");
    // The face is embedded as a TrueType font program, and pdffonts agrees.
    assert!(
        bytes.windows(9).any(|w| w == b"FontFile2"),
        "{stem}: no FontFile2 stream"
    );
    assert_fonts_embedded(pdf);
    let mut have: BTreeMap<String, usize> = BTreeMap::new();
    for w in pdf_words(pdf) {
        *have.entry(w).or_default() += 1;
    }
    let mut need: BTreeMap<String, usize> = BTreeMap::new();
    for (_, text) in cells(html) {
        *need.entry(text).or_default() += 1;
    }
    assert!(
        need.len() > 100,
        "{stem}: only {} distinct numbers",
        need.len()
    );
    for (text, n) in &need {
        let got = have.get(text).copied().unwrap_or(0);
        assert!(
            got >= *n,
            "{stem}: {text} is on the page {n}×, in the PDF's text {got}×"
        );
    }
    let h = &json["header"];
    let flux = format!("{:.1}", h["luminaire_lumens"].as_f64().unwrap());
    assert!(have.contains_key(&flux), "{stem}: flux {flux}");
    if let Some(e) = h["efficacy_lm_per_w"].as_f64() {
        assert!(
            have.contains_key(&format!("{e:.1}")),
            "{stem}: efficacy {e}"
        );
    }
    for row in json["coefficients_of_utilisation"]["values"]["cu"]
        .as_array()
        .unwrap()
    {
        for v in row.as_array().unwrap() {
            let shown = format!("{:.2}", v.as_f64().unwrap());
            assert!(have.contains_key(&shown), "{stem}: CU {shown}");
        }
    }
    // The tables run over A4: several pages, the last one's foot line says so.
    let info = poppler("pdfinfo", &[], pdf);
    let pages: usize = info
        .lines()
        .find_map(|l| l.strip_prefix("Pages:"))
        .and_then(|n| n.trim().parse().ok())
        .unwrap_or_else(|| panic!("{stem}: no page count in {info}"));
    assert!(pages > 1, "{stem}: {pages} page");
    let text = poppler("pdftotext", &[], pdf);
    assert!(
        text.contains(&format!("page {pages} of {pages}")),
        "{stem}: the last page's foot line"
    );
    // The figures' labels are text too (krilla-svg embeds them), not outlines.
    assert!(text.contains("C90"), "{stem}: the plots' labels");
}

#[test]
fn every_number_on_the_page_equals_the_json_and_the_pdf_holds_them() {
    let dir = tempfile::tempdir().unwrap();
    for (input, stem) in [(IES, "ies"), (LDT, "ldt")] {
        let html = report(&path(input), dir.path(), &format!("{stem}.html"));
        let json: Value =
            serde_json::from_str(&report(&path(input), dir.path(), &format!("{stem}.json")))
                .unwrap();
        let n = page_matches_json(&html, &json);
        // Header, candela table, zonal, CU (11 × 18), spacing, luminance, UGR (19 × 10): many.
        assert!(n > 500, "{stem}: only {n} numbers checked");
        // The PDF of the same sheet holds them all.
        report(&path(input), dir.path(), &format!("{stem}.pdf"));
        pdf_holds_the_page(&dir.path().join(format!("{stem}.pdf")), &html, &json, stem);
        for block in [
            "zonal_lumens",
            "coefficients_of_utilisation",
            "spacing_criterion",
            "luminance",
            "ugr",
        ] {
            assert!(
                json[block]["values"].is_object(),
                "{stem}: {block} missing: {}",
                json[block]
            );
            assert!(json[block]["standard"].is_string());
        }
        // Self-contained: no scripts, nothing fetched.
        assert!(!html.contains("<script") && !html.contains("src=") && !html.contains("href="));
        // The 0–180° zone is the total flux.
        let z = &json["zonal_lumens"]["values"]["ranges"][8];
        let total = json["header"]["luminaire_lumens"].as_f64().unwrap();
        assert!((z["lumens"].as_f64().unwrap() - total).abs() < 1e-6 * total);
        // The known range of tabular UGR values, for the general-lighting luminaire (the IES
        // file is a strongly asymmetric BEGA light whose endwise view exceeds it).
        if stem == "ldt" {
            ugr_in_range(&json);
        }
    }
    // Written atomically (a temporary file renamed): nothing but the six outputs is left.
    assert_eq!(
        crate::file_names(dir.path()),
        [
            "ies.html", "ies.json", "ies.pdf", "ldt.html", "ldt.json", "ldt.pdf"
        ]
    );
}

fn ugr_in_range(json: &Value) {
    {
        for row in json["ugr"]["values"]["rows"].as_array().unwrap() {
            for v in row["crosswise"]
                .as_array()
                .unwrap()
                .iter()
                .chain(row["endwise"].as_array().unwrap())
            {
                let v = v.as_f64().unwrap();
                assert!((10.0..=34.0).contains(&v), "UGR {v}");
            }
        }
    }
}

#[test]
fn the_svg_page_holds_both_plots() {
    let dir = tempfile::tempdir().unwrap();
    let svg = report(&path(IES), dir.path(), "plots.svg");
    assert!(svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""));
    assert_eq!(
        svg.matches("<svg").count(),
        3,
        "outer page, polar and linear"
    );
    // The linear plot's four half-planes.
    for c in ["C0", "C90", "C180", "C270"] {
        assert!(svg.contains(&format!("<title>{c}</title>")), "{c}");
    }
}

#[test]
fn the_page_renders_in_headless_chromium() {
    let dir = tempfile::tempdir().unwrap();
    report(&path(IES), dir.path(), "sheet.html");
    let png = dir.path().join("shot.png");
    // chromium-headless-shell is on .ci/packages.txt (the README installs it); without it this test
    // cannot pass.
    let out = std::process::Command::new("chromium-headless-shell")
        .args([
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--window-size=1200,1400",
            &format!("--screenshot={}", png.display()),
        ])
        .arg(format!(
            "file://{}",
            dir.path().join("sheet.html").display()
        ))
        .output()
        .expect("run chromium-headless-shell (apt-get install chromium-headless-shell)");
    assert!(out.status.success(), "chromium: {}", stderr(&out));
    let img = image::open(&png).expect("a PNG screenshot").to_rgb8();
    assert_eq!(img.dimensions(), (1200, 1400));
    // The inline SVGs were drawn: the C0 curve's red and the C90 curve's blue are on screen,
    // and text (dark pixels) is too.
    let count = |f: &dyn Fn(&image::Rgb<u8>) -> bool| img.pixels().filter(|p| f(p)).count();
    let red = count(&|p| p[0] > 150 && p[1] < 90 && p[2] < 90);
    let blue = count(&|p| p[2] > 150 && p[0] < 90 && p[1] < 130);
    let dark = count(&|p| p[0] < 80 && p[1] < 80 && p[2] < 80);
    assert!(red > 200, "{red} red pixels");
    assert!(blue > 200, "{blue} blue pixels");
    assert!(dark > 2000, "{dark} dark pixels");
}

#[test]
fn bad_input_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("image.png");
    std::fs::write(&png, b"\x89PNG\r\n\x1a\n").unwrap();
    let html = dir.path().join("x.html");
    let cases: [(Vec<String>, &str); 4] = [
        (vec![png.display().to_string()], "a PNG image"),
        (
            vec![dir.path().join("missing.ies").display().to_string()],
            "cannot read",
        ),
        (
            vec![
                path(IES).display().to_string(),
                "--lamp-set".into(),
                "2".into(),
            ],
            "lamp set",
        ),
        (
            vec![
                path(IES).display().to_string(),
                "-o".into(),
                dir.path().join("x.docx").display().to_string(),
            ],
            "must end in .html",
        ),
    ];
    for (mut args, words) in cases {
        if !args.contains(&"-o".to_owned()) {
            args.extend(["-o".to_owned(), html.display().to_string()]);
        }
        let mut all = vec!["report".to_owned()];
        all.extend(args);
        let refs: Vec<&str> = all.iter().map(String::as_str).collect();
        let out = gonio(&refs);
        assert_eq!(out.status.code(), Some(2), "{refs:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(words), "{refs:?}: {}", stderr(&out));
    }
    assert!(!html.exists());
}

#[test]
fn an_existing_output_is_kept_without_force() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["sheet.json", "sheet.pdf"] {
        let out_path = dir.path().join(name);
        std::fs::write(&out_path, "keep").unwrap();
        let args = ["report", IES, "-o", out_path.to_str().unwrap()];
        let out = crate::gonio_command()
            .current_dir(crate::repo())
            .args(args)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{name}: {}", stderr(&out));
        assert_eq!(std::fs::read_to_string(&out_path).unwrap(), "keep");
    }
}

#[test]
fn a_pdf_never_replaces_its_input_even_with_force() {
    let dir = tempfile::tempdir().unwrap();
    // The content decides the format, so an IES file may well be named lamp.pdf.
    let input = dir.path().join("lamp.pdf");
    std::fs::copy(path(IES), &input).unwrap();
    let before = std::fs::read(&input).unwrap();
    let i = input.to_str().unwrap();
    let out = gonio(&["report", i, "-o", i, "--force"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("refusing to overwrite the input"));
    assert_eq!(std::fs::read(&input).unwrap(), before);
}

#[test]
fn info_json_has_zonal_lumens_and_spacing_criteria() {
    for rel in [IES, LDT] {
        let v = crate::info_json(&path(rel));
        let total = v["total_flux_lm"].as_f64().unwrap();
        let ranges = v["zonal_lumens"]["ranges"].as_array().unwrap();
        assert_eq!(ranges.len(), 9);
        assert_eq!(ranges[8]["from_deg"], 0.0);
        assert_eq!(ranges[8]["to_deg"], 180.0);
        assert!((ranges[8]["lumens"].as_f64().unwrap() - total).abs() < 1e-6 * total);
        // 0–90 plus 90–180 is everything.
        let sum = ranges[3]["lumens"].as_f64().unwrap() + ranges[7]["lumens"].as_f64().unwrap();
        assert!((sum - total).abs() < 1e-6 * total);
        assert_eq!(v["zonal_lumens"]["zones"].as_array().unwrap().len(), 18);
        for k in ["c0_c180", "c90_c270", "diagonal"] {
            let sc = &v["spacing_criterion"][k];
            assert!(sc.is_number() || sc.is_null(), "{rel} {k}: {sc}");
        }
    }
}
