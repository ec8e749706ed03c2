//! `gonio calc SCENE --report FILE.html|.pdf`: every number on the page is the JSON's for the
//! same run; the schedule's flux and watts are `gonio info`'s; the power density is the watts
//! over the grid's area by hand; the page renders in headless Chromium; the PDF's text, read
//! back by poppler, holds the same numbers, its font embedded and the picture inside.

use std::path::Path;

use crate::{
    assert_fonts_embedded, copy_of_fixture_scene, gonio, info_json, pdf_words, poppler, stderr,
};

/// A grid's numbers on the report and the decimals the page shows them with.
const GRID_NUMBERS: [(&str, usize); 6] = [
    ("e_avg", 1),
    ("e_min", 1),
    ("e_max", 1),
    ("u0", 2),
    ("ud", 2),
    ("maintenance_factor", 2),
];

/// Runs `gonio calc SCENE --json --report REPORT`, which must succeed, and returns the JSON.
fn calc_with_report(scene: &Path, report: &Path) -> serde_json::Value {
    let out = gonio(&[
        "calc",
        scene.to_str().unwrap(),
        "--json",
        "--report",
        report.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    serde_json::from_slice(&out.stdout).expect("the JSON")
}

#[test]
fn the_report_holds_the_json_s_numbers_the_schedule_and_the_power_density() {
    let dir = copy_of_fixture_scene("living-room");
    let scene = dir.path().join("living-room.toml");
    let html_path = dir.path().join("report.html");
    let j = calc_with_report(&scene, &html_path);
    let html = std::fs::read_to_string(&html_path).expect("the report");
    // Per grid, Ē, Emin, Emax, U0, Ud and MF as the JSON has them, and the verdict.
    for g in j["grids"].as_array().unwrap() {
        let name = g["name"].as_str().unwrap();
        assert!(html.contains(&format!("<h3>{name}</h3>")), "{name}");
        for (key, digits) in GRID_NUMBERS {
            let v = g[key].as_f64().unwrap();
            let shown = format!(">{v:.digits$}");
            assert!(
                html.contains(&shown),
                "{name} {key}: {shown} not on the page"
            );
        }
    }
    assert!(
        html.contains("<span class=\"pass\">PASS</span>"),
        "the dining table passes"
    );
    // The schedule: the downlight, 8 of them, with gonio info's flux and watts.
    let info = info_json(&dir.path().join("downlight.ies"));
    let (flux, watts) = (
        info["total_flux_lm"].as_f64().unwrap(),
        info["input_watts"].as_f64().unwrap(),
    );
    assert!(
        html.contains(&format!(
            "<td class=\"n\">{flux:.0}</td><td class=\"n\">{watts:.1}</td><td class=\"n\">8</td>"
        )),
        "the schedule's row"
    );
    // Its polar diagram, inline.
    assert!(html.contains("polar diagram"));
    // The power density: 8 × 14 W over the 1.6 m × 1.0 m table, and over the 8 m × 2.7 m wall.
    assert!(html.contains(&format!("{:.2} W/m²", 8.0 * watts / 1.6)));
    assert!(html.contains(&format!("{:.2} W/m²", 8.0 * watts / (8.0 * 2.7))));
    // How it was computed, and the picture beside the page.
    assert!(html.contains("final gather"), "the method");
    let png = image::open(dir.path().join("report.png"))
        .expect("the picture")
        .to_rgb8();
    assert!(png.width() > 100 && png.pixels().any(|p| p[0] > 50));
    assert!(html.contains("src=\"report.png\""));

    // The page renders in a real browser: the plots' false colour is on screen.
    let shot = dir.path().join("shot.png");
    let out = std::process::Command::new("chromium-headless-shell")
        .args([
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--window-size=1200,4000",
            &format!("--screenshot={}", shot.display()),
        ])
        .arg(format!("file://{}", html_path.display()))
        .output()
        .expect("run chromium-headless-shell (apt-get install chromium-headless-shell)");
    assert!(out.status.success(), "chromium: {}", stderr(&out));
    let img = image::open(&shot).expect("a screenshot").to_rgb8();
    let dark = img.pixels().filter(|p| p.0.iter().all(|&c| c < 80)).count();
    let coloured = img
        .pixels()
        .filter(|p| {
            let (mx, mn) = (p.0.iter().max().unwrap(), p.0.iter().min().unwrap());
            mx - mn > 100
        })
        .count();
    assert!(dark > 5000, "{dark} dark pixels (text)");
    assert!(
        coloured > 20_000,
        "{coloured} coloured pixels (the picture and the plots)"
    );
}

#[test]
fn the_pdf_report_holds_every_number_of_the_json_and_the_picture() {
    let dir = copy_of_fixture_scene("living-room");
    let scene = dir.path().join("living-room.toml");
    // An observer on the sofa looking towards the dining table's lights, judged against 19.
    let mut text = std::fs::read_to_string(&scene).unwrap();
    text.push_str(
        "\n[[observer]]\nname = \"sofa-seat\"\nposition = [-2.0, 1.2, 0.5]\n\
         direction = [1.0, 0.0, -0.2]\nmax_ugr = 19\n",
    );
    std::fs::write(&scene, text).unwrap();
    let pdf = dir.path().join("out/report.pdf");
    let j = calc_with_report(&scene, &pdf);
    let words = pdf_words(&pdf);
    let has = |w: &str| words.iter().any(|x| x == w);
    let count = |w: &str| words.iter().filter(|x| *x == w).count();
    // Per grid: its name, Ē, Emin, Emax, U0, Ud and MF as the JSON has them, formatted as on the
    // HTML page; the verdicts, as many as the JSON has.
    let mut verdicts = [0, 0];
    for g in j["grids"].as_array().unwrap() {
        let name = g["name"].as_str().unwrap();
        assert!(name.split_whitespace().all(has), "grid {name}");
        for (key, digits) in GRID_NUMBERS {
            let shown = format!("{:.digits$}", g[key].as_f64().unwrap());
            assert!(has(&shown), "{name} {key}: {shown} not in the PDF");
        }
        if let Some(p) = g["pass"].as_bool() {
            verdicts[usize::from(!p)] += 1;
        }
    }
    // The observer: its UGR as the JSON writes it, the limit, the background, the verdict.
    let observers = j["observers"].as_array().unwrap();
    assert_eq!(observers.len(), 1);
    let o = &observers[0];
    assert!(has("sofa-seat"));
    let ugr = o["ugr_text"].as_str().unwrap();
    assert!(
        !ugr.is_empty() && ugr.split_whitespace().all(has),
        "UGR {ugr}"
    );
    assert!(has("19.0"), "the limit");
    let bg = format!("{:.2}", o["background_cd_m2"].as_f64().unwrap());
    assert!(has(&bg), "background {bg}");
    if let Some(p) = o["pass"].as_bool() {
        verdicts[usize::from(!p)] += 1;
    }
    assert!(verdicts[0] > 0, "the dining table passes");
    assert_eq!(count("PASS"), verdicts[0], "PASS");
    assert_eq!(count("FAIL"), verdicts[1], "FAIL");
    // The schedule's row, with gonio info's flux and watts; the power density by hand: 8 × the
    // watts over the 1.6 m × 1.0 m table and over the 8 m × 2.7 m wall.
    let info = info_json(&dir.path().join("downlight.ies"));
    let (flux, watts) = (
        info["total_flux_lm"].as_f64().unwrap(),
        info["input_watts"].as_f64().unwrap(),
    );
    let row = [
        "downlight.ies".to_string(),
        format!("{flux:.0}"),
        format!("{watts:.1}"),
        "8".into(),
    ];
    let at = words
        .iter()
        .position(|w| *w == row[0])
        .expect("the schedule's file");
    let rest = &words[at..(at + 12).min(words.len())];
    for w in &row[1..] {
        assert!(rest.contains(w), "the schedule's row {rest:?} lacks {w}");
    }
    for area in [1.6, 8.0 * 2.7] {
        let lpd = format!("{:.2}", 8.0 * watts / area);
        let k = words
            .iter()
            .position(|w| *w == lpd)
            .unwrap_or_else(|| panic!("{lpd} W/m²"));
        assert_eq!(words[k + 1], "W/m²");
    }
    // How it was computed.
    let text = poppler("pdftotext", &[], &pdf);
    assert!(text.contains("final gather"), "the method");
    assert!(
        text.contains("polar diagram"),
        "the polar diagram's caption"
    );
    // The font embedded; more than one page; the picture inside at its own size (the
    // scene's 1280 × 720 at most 960 wide), and no PNG written beside the PDF.
    assert_fonts_embedded(&pdf);
    let images = poppler("pdfimages", &["-list"], &pdf);
    assert!(
        images.lines().skip(2).any(|l| {
            let c: Vec<&str> = l.split_whitespace().collect();
            c.len() > 4 && c[3] == "960" && c[4] == "540"
        }),
        "no 960 × 540 picture: {images}"
    );
    let info = poppler("pdfinfo", &[], &pdf);
    assert!(
        info.lines()
            .any(|l| l.starts_with("Pages:") && l.trim_end() != "Pages:           1"),
        "{info}"
    );
    assert_eq!(crate::file_names(&dir.path().join("out")), ["report.pdf"]);
}

#[test]
fn a_report_of_another_kind_is_refused_as_bad_input() {
    let dir = copy_of_fixture_scene("living-room");
    let scene = dir.path().join("living-room.toml");
    let docx = dir.path().join("report.docx");
    let out = gonio(&[
        "calc",
        scene.to_str().unwrap(),
        "--direct-only",
        "--report",
        docx.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains(".html") && stderr(&out).contains(".pdf"),
        "{}",
        stderr(&out)
    );
    assert!(!docx.exists());
}
