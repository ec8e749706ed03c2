//! Helpers: hand-made IES files, a catalogue built in a temporary folder.

use std::fmt::Write as _;
use std::path::Path;

use gonio_catalogue::{Catalogue, IndexWriter, content_hash, describe};

/// An absolute-photometry IES file of a rotationally symmetric luminaire whose intensity at
/// θ degrees from the axis is `cd(θ)`, sampled every degree.
pub fn ies_rotational(name: &str, watts: f64, cd: impl Fn(f64) -> f64) -> String {
    ies_full(name, watts, &[0.0], |t, _| cd(t))
}

/// An absolute-photometry IES file with the given horizontal angles (degrees) and intensity
/// `cd(θ, φ)` (degrees), vertical angles every degree 0–180.
pub fn ies_full(name: &str, watts: f64, h: &[f64], cd: impl Fn(f64, f64) -> f64) -> String {
    let mut s = String::new();
    writeln!(s, "IESNA:LM-63-2002").unwrap();
    writeln!(s, "[MANUFAC] ACME Lighting").unwrap();
    writeln!(s, "[LUMINAIRE] {name}").unwrap();
    writeln!(s, "[LUMCAT] {name}-01").unwrap();
    writeln!(s, "TILT=NONE").unwrap();
    writeln!(s, "1 -1 1 181 {} 1 2 0 0 0", h.len()).unwrap();
    writeln!(s, "1 1 {watts}").unwrap();
    let v: Vec<String> = (0..=180).map(|k| k.to_string()).collect();
    writeln!(s, "{}", v.join(" ")).unwrap();
    let hs: Vec<String> = h.iter().map(|a| a.to_string()).collect();
    writeln!(s, "{}", hs.join(" ")).unwrap();
    for &p in h {
        let row: Vec<String> = (0..=180)
            .map(|k| format!("{:.4}", cd(f64::from(k), p).max(0.0)))
            .collect();
        writeln!(s, "{}", row.join(" ")).unwrap();
    }
    s
}

/// A catalogue of `files` (name, bytes) written with the library, as the CLI would, in `dir`.
pub fn catalogue_of(dir: &Path, files: &[(String, Vec<u8>)]) -> Catalogue {
    let path = dir.join("catalogue.sqlite");
    let mut w = IndexWriter::create(&path).unwrap();
    for (name, bytes) in files {
        let hash = content_hash(bytes);
        match describe(bytes) {
            Ok(entries) => {
                w.add(name, &hash, &entries).unwrap();
            }
            Err(e) => w.add_bad(name, &hash, &e.to_string()).unwrap(),
        }
    }
    w.finish().unwrap();
    Catalogue::open(&path).unwrap()
}

/// Every real photometric file among the fixtures: the IES corpus and the EULUMDAT files.
pub fn real_files() -> Vec<(String, Vec<u8>)> {
    let root = gonio_testkit::repo();
    let mut out = Vec::new();
    for (dir, ext) in [
        ("fixtures/ies/valid/corpus", "ies"),
        ("fixtures/eulumdat/valid", "ldt"),
    ] {
        for p in gonio_testkit::files_with(&root.join(dir), ext) {
            let name = p
                .strip_prefix(&root)
                .unwrap()
                .to_string_lossy()
                .into_owned();
            out.push((name, std::fs::read(&p).unwrap()));
        }
    }
    out
}
