//! Metamorphic and property tests: rewriting a file's layout never changes its photometry, and
//! no input, random or a damaged real file, makes the library panic.

use crate::common::*;
use gonio_photometry::{Distribution, Summary, Version, parse, read, to_eulumdat, to_ies};
use proptest::prelude::*;

fn corpus() -> Vec<Vec<u8>> {
    ies_files(&fixtures().join("valid/corpus"))
        .iter()
        .map(|p| std::fs::read(p).unwrap())
        .collect()
}

/// Split a file after its TILT line: (header lines including the TILT line, the numbers).
fn split_at_tilt(bytes: &[u8]) -> (Vec<u8>, Vec<u8>) {
    let mut start = 0;
    while start < bytes.len() {
        let end = bytes[start..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |p| start + p + 1);
        let line = String::from_utf8_lossy(&bytes[start..end]);
        if line
            .trim_start()
            .trim_start_matches('\u{feff}')
            .to_ascii_uppercase()
            .starts_with("TILT")
        {
            return (bytes[..end].to_vec(), bytes[end..].to_vec());
        }
        start = end;
    }
    panic!("no TILT line");
}

fn numbers(body: &[u8]) -> Vec<String> {
    String::from_utf8(body.to_vec())
        .unwrap()
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|t| !t.is_empty())
        .map(str::to_owned)
        .collect()
}

fn flux_bits(bytes: &[u8]) -> u64 {
    Distribution::from_ies(&parse(bytes).unwrap())
        .flux()
        .to_bits()
}

#[test]
fn layout_rewrites_leave_the_flux_bit_identical() {
    for original in corpus() {
        let want = flux_bits(&original);
        let (head, body) = split_at_tilt(&original);
        let nums = numbers(&body);
        let unix: Vec<u8> = String::from_utf8_lossy(&original)
            .replace("\r\n", "\n")
            .into_bytes();
        let rewrites: Vec<(&str, Vec<u8>)> = vec![
            (
                "CRLF",
                String::from_utf8_lossy(&unix)
                    .replace('\n', "\r\n")
                    .into_bytes(),
            ),
            ("LF", unix.clone()),
            (
                "commas",
                [head.clone(), nums.join(",").into_bytes(), b"\n".to_vec()].concat(),
            ),
            (
                "comma-space",
                [head.clone(), nums.join(", ").into_bytes()].concat(),
            ),
            (
                "one per line",
                [
                    head.clone(),
                    nums.join("\n").into_bytes(),
                    b"\nEND\n".to_vec(),
                ]
                .concat(),
            ),
            (
                "tabs and blank lines",
                [head.clone(), nums.join("\t\n\n").into_bytes()].concat(),
            ),
            ("other header", {
                let f = parse(&original).unwrap();
                // The middle ballast number is a factor only in 1986/1991; these files have 1 or
                // "future use" there, so swapping editions must not change the photometry.
                assert!(f.ballast_lamp_factor().is_none_or(|b| b == 1.0));
                let other = if f.version == Version::Lm63_1995 {
                    "IESNA:LM-63-2002"
                } else {
                    "IESNA:LM-63-1995"
                };
                let text = String::from_utf8_lossy(&original).into_owned();
                let first_end = text.find('\n').unwrap();
                let first = text[..first_end].trim_end_matches('\r');
                let rest = if first
                    .trim_start_matches('\u{feff}')
                    .to_ascii_uppercase()
                    .starts_with("TILT")
                {
                    &text[..]
                } else {
                    &text[first_end + 1..]
                };
                format!("{other}\n{rest}").into_bytes()
            }),
        ];
        for (what, bytes) in rewrites {
            assert_eq!(flux_bits(&bytes), want, "{what}");
        }
    }
}

fn exercise(bytes: &[u8]) {
    if let Ok(f) = parse(bytes) {
        let d = Distribution::from_ies(&f);
        let _ = d.flux();
        let _ = d.intensity(0.3, -7.0);
        let _ = Summary::with_distribution(&f, &d);
    }
    exercise_either(bytes);
}

/// Through the format sniffer, the EULUMDAT parser, every lamp set and both writers.
fn exercise_either(bytes: &[u8]) {
    if let Ok(p) = read(bytes) {
        let d = p.distribution();
        let _ = (d.flux(), d.intensity(2.0, 9.0), d.max_direction());
        for set in 0..3 {
            let _ = p.summary(set);
            if let Ok(text) = to_eulumdat(&p, set) {
                let _ = read(text.as_bytes()).map(|q| q.distribution().flux());
            }
            if let Ok(text) = to_ies(&p, set) {
                let _ = read(text.as_bytes()).map(|q| q.distribution().flux());
            }
        }
    }
}

fn eulumdat_corpus() -> Vec<Vec<u8>> {
    ldt_files(&eulumdat_fixtures().join("valid"))
        .iter()
        .filter(|p| std::fs::metadata(p).unwrap().len() < 40_000)
        .map(|p| std::fs::read(p).unwrap())
        .collect()
}

fn mutated() -> impl Strategy<Value = Vec<u8>> {
    mutated_from(corpus())
}

fn mutated_eulumdat() -> impl Strategy<Value = Vec<u8>> {
    mutated_from(eulumdat_corpus())
}

fn mutated_from(files: Vec<Vec<u8>>) -> impl Strategy<Value = Vec<u8>> {
    (
        0..files.len(),
        prop::collection::vec((any::<u32>(), any::<u8>(), 0u8..5), 1..12),
    )
        .prop_map(move |(i, edits)| {
            let mut b = files[i].clone();
            for (pos, byte, op) in edits {
                if b.is_empty() {
                    break;
                }
                let p = pos as usize % b.len();
                match op {
                    0 => b[p] = byte,
                    1 => b.insert(p, byte),
                    2 => {
                        b.remove(p);
                    }
                    3 => b.truncate(p),
                    // Digits are where counts and values live: a digit for a digit.
                    _ => b[p] = b'0' + byte % 10,
                }
            }
            b
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..2048)) {
        exercise(&bytes);
    }

    #[test]
    fn random_text_with_a_tilt_line_never_panics(
        head in "[ -~\n]{0,80}",
        body in prop::collection::vec("[-+0-9.eE, \t\r\n]{1,8}", 0..60),
    ) {
        let text = format!("{head}\nTILT=NONE\n{}", body.concat());
        exercise(text.as_bytes());
    }

    #[test]
    fn mutated_corpus_files_never_panic(bytes in mutated()) {
        exercise(&bytes);
    }

    #[test]
    fn mutated_eulumdat_files_never_panic(bytes in mutated_eulumdat()) {
        exercise_either(&bytes);
    }

    #[test]
    fn random_eulumdat_shaped_text_never_panics(
        head in prop::collection::vec("([0-9]{1,3}|[ -~]{0,6})", 0..48),
        body in prop::collection::vec("[-+0-9.,e \t\r\n]{1,8}", 0..80),
    ) {
        // A header of short lines (numbers land where counts are read), then a number soup.
        let text = format!("ACME\n{}\n{}", head.join("\n"), body.concat());
        exercise_either(text.as_bytes());
    }

    #[test]
    fn generated_type_c_files_obey_the_bounds(
        nv in 2usize..12,
        sweep in 0usize..5,
        values in prop::collection::vec(0.0f64..1e5, 12 * 9),
        multiplier in 0.0f64..4.0,
    ) {
        let vertical = steps(0.0, 180.0, nv - 1);
        let horizontal = match sweep {
            0 => vec![0.0],
            1 => steps(0.0, 90.0, 3),
            2 => steps(0.0, 180.0, 4),
            3 => steps(90.0, 270.0, 4),
            _ => steps(0.0, 360.0, 8),
        };
        let nv = vertical.len();
        let value = |h: f64, v: f64| {
            let hi = horizontal.iter().position(|&x| x == h).unwrap();
            let vi = vertical.iter().position(|&x| x == v).unwrap();
            values[hi * nv + vi]
        };
        let text = type_c(&vertical, &horizontal, value).replacen("1 -1 1 ", &format!("1 -1 {multiplier} "), 1);
        let f = parse(text.as_bytes()).unwrap();
        let d = Distribution::from_ies(&f);
        // Exact at every grid point.
        for &h in &horizontal {
            for &v in &vertical {
                let got = d.intensity(v.to_radians(), h.to_radians());
                let want = value(h, v) * multiplier;
                prop_assert!((got - want).abs() <= 1e-9 * want.max(1.0), "{} {} {} {}", h, v, got, want);
            }
        }
        // The zonal flux is a weighted mean of intensities over 4π sr.
        let flux = d.flux();
        prop_assert!(flux >= 0.0);
        prop_assert!(flux <= 4.0 * std::f64::consts::PI * d.max_candela() * (1.0 + 1e-12));
    }
}
