//! `gonio catalogue`: indexing folders, re-indexing after files are deleted, changed and added,
//! searching with JSON and a contact sheet, and the bad inputs (exit 2, nothing written).

use std::fmt::Write as _;
use std::path::Path;

use crate::{file_names, gonio, stderr};

/// An absolute-photometry IES cone of full beam `beam` degrees carrying about `lumens`.
fn cone(beam: f64, lumens: f64, watts: f64) -> String {
    let half = beam / 2.0;
    let cd = lumens / (2.0 * std::f64::consts::PI * (1.0 - half.to_radians().cos()));
    let mut s = String::from("IESNA:LM-63-2002\n[MANUFAC] ACME\nTILT=NONE\n");
    writeln!(s, "1 -1 1 181 1 1 2 0 0 0\n1 1 {watts}").unwrap();
    let v: Vec<String> = (0..=180).map(|k| k.to_string()).collect();
    writeln!(s, "{}\n0", v.join(" ")).unwrap();
    let c: Vec<String> = (0..=180)
        .map(|k| {
            if f64::from(k) <= half {
                format!("{cd:.3}")
            } else {
                "0".into()
            }
        })
        .collect();
    writeln!(s, "{}", c.join(" ")).unwrap();
    s
}

fn json(o: &std::process::Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", stderr(o));
    serde_json::from_slice(&o.stdout).unwrap()
}

fn index(dir: &Path, out: &Path) -> serde_json::Value {
    json(&gonio(&[
        "catalogue",
        "index",
        dir.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--json",
    ]))
}

/// `gonio catalogue search CAT --like LIKE -n N --json`, parsed.
fn search(cat: &Path, like: &Path, n: usize) -> serde_json::Value {
    json(&run_search(cat, like, &["-n", &n.to_string(), "--json"]))
}

/// `gonio catalogue search CAT --like LIKE ARGS…`, run to the end.
fn run_search(cat: &Path, like: &Path, args: &[&str]) -> std::process::Output {
    let mut all = vec![
        "catalogue",
        "search",
        cat.to_str().unwrap(),
        "--like",
        like.to_str().unwrap(),
    ];
    all.extend_from_slice(args);
    gonio(&all)
}

/// The file names of every row, through a search that keeps them all.
fn rows(cat: &Path, like: &Path) -> Vec<String> {
    let v = search(cat, like, 100);
    let mut names: Vec<String> = v["hits"]
        .as_array()
        .unwrap()
        .iter()
        .map(|h| {
            let p = h["path"].as_str().unwrap();
            Path::new(p)
                .file_name()
                .unwrap()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    names.sort();
    names
}

/// The hits of a search for `like`, as JSON.
fn hits(cat: &Path, like: &Path) -> Vec<serde_json::Value> {
    // Ten, the default of `-n`.
    search(cat, like, 10)["hits"].as_array().unwrap().clone()
}

/// The `paths` of a hit, relative to `dir`.
fn paths_of(hit: &serde_json::Value, dir: &Path) -> Vec<String> {
    let dir = std::fs::canonicalize(dir).unwrap();
    hit["paths"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            Path::new(p.as_str().unwrap())
                .strip_prefix(&dir)
                .unwrap()
                .to_string_lossy()
                .into_owned()
        })
        .collect()
}

#[test]
fn two_copies_of_one_file_are_one_hit_with_both_paths_through_a_reindex() {
    let tmp = tempfile::tempdir().unwrap();
    let lights = tmp.path().join("lights");
    for d in ["x", "y"] {
        std::fs::create_dir_all(lights.join(d)).unwrap();
        std::fs::write(lights.join(d).join("spot.ies"), cone(30.0, 800.0, 8.0)).unwrap();
    }
    std::fs::write(lights.join("flood.ies"), cone(90.0, 2000.0, 20.0)).unwrap();
    let cat = tmp.path().join("lights.sqlite");
    let first = index(&lights, &cat);
    // Three files, two contents: two luminaires.
    assert_eq!(first["luminaires"], 2, "{first}");
    assert_eq!(first["files"], 3, "{first}");
    let query = tmp.path().join("query.ies");
    std::fs::write(&query, cone(30.0, 500.0, 1.0)).unwrap();
    let found = hits(&cat, &query);
    assert_eq!(found.len(), 2, "{found:?}");
    assert_eq!(paths_of(&found[0], &lights), ["x/spot.ies", "y/spot.ies"]);
    assert_eq!(found[0]["path"], found[0]["paths"][0]);
    assert_eq!(paths_of(&found[1], &lights), ["flood.ies"]);
    // The table names the hit once.
    let o = run_search(&cat, &query, &[]);
    let table = String::from_utf8_lossy(&o.stdout).into_owned();
    assert_eq!(table.matches("spot.ies").count(), 1, "{table}");
    assert!(table.contains("(+1 copy)"), "{table}");

    // The first copy (whose path the rows were stored under) goes, a third copy comes: the
    // kept copy still finds its rows, and the new one joins them.
    std::fs::remove_file(lights.join("x/spot.ies")).unwrap();
    std::fs::create_dir(lights.join("z")).unwrap();
    std::fs::write(lights.join("z/spot.ies"), cone(30.0, 800.0, 8.0)).unwrap();
    let second = index(&lights, &cat);
    assert_eq!(second["luminaires"], 2, "{second}");
    assert_eq!(second["unchanged_files"], 2, "{second}");
    let found = hits(&cat, &query);
    assert_eq!(found.len(), 2, "{found:?}");
    assert_eq!(paths_of(&found[0], &lights), ["y/spot.ies", "z/spot.ies"]);
}

#[test]
fn a_reindex_after_deleting_changing_and_adding_leaves_exactly_the_right_rows() {
    let tmp = tempfile::tempdir().unwrap();
    let lights = tmp.path().join("lights");
    std::fs::create_dir(&lights).unwrap();
    std::fs::write(lights.join("a.ies"), cone(20.0, 500.0, 5.0)).unwrap();
    std::fs::write(lights.join("b.ies"), cone(40.0, 1000.0, 10.0)).unwrap();
    std::fs::write(lights.join("c.ies"), cone(80.0, 2000.0, 20.0)).unwrap();
    std::fs::write(lights.join("notes.txt"), "not a luminaire\n").unwrap();
    let cat = tmp.path().join("lights.sqlite");
    let first = index(&lights, &cat);
    assert_eq!(first["luminaires"], 3);
    assert_eq!(first["new_files"], 3);
    assert_eq!(first["ignored"].as_array().unwrap().len(), 1);
    let query = tmp.path().join("query.ies");
    std::fs::write(&query, cone(40.0, 700.0, 1.0)).unwrap();
    assert_eq!(rows(&cat, &query), ["a.ies", "b.ies", "c.ies"]);

    // Delete a, change b into a 60° cone, add d; c stays as it was.
    std::fs::remove_file(lights.join("a.ies")).unwrap();
    std::fs::write(lights.join("b.ies"), cone(60.0, 1500.0, 15.0)).unwrap();
    std::fs::write(lights.join("d.ies"), cone(30.0, 800.0, 8.0)).unwrap();
    let second = index(&lights, &cat);
    assert_eq!(second["luminaires"], 3);
    assert_eq!(second["new_files"], 2, "{second}");
    assert_eq!(second["unchanged_files"], 1, "{second}");
    assert_eq!(second["dropped_files"], 1, "{second}");
    assert_eq!(rows(&cat, &query), ["b.ies", "c.ies", "d.ies"]);
    // b's row is the new b: it finds itself at distance ~0 and states the new watts.
    let new_b = lights.join("b.ies");
    let v = search(&cat, &new_b, 1);
    let hit = &v["hits"][0];
    assert!(hit["path"].as_str().unwrap().ends_with("b.ies"), "{v}");
    assert!(hit["distance"].as_f64().unwrap() < 1e-3, "{v}");
    assert_eq!(hit["watts"], 15.0);
    // Nothing but the index (no temporary file) was left beside it.
    assert_eq!(
        file_names(tmp.path()),
        ["lights", "lights.sqlite", "query.ies"]
    );
}

#[test]
fn search_filters_ranks_and_draws_a_contact_sheet() {
    let tmp = tempfile::tempdir().unwrap();
    let lights = tmp.path().join("lights");
    std::fs::create_dir(&lights).unwrap();
    for (name, beam, lm, w) in [
        ("spot.ies", 20.0, 500.0, 6.0),
        ("narrow.ies", 30.0, 1000.0, 12.0),
        ("flood.ies", 90.0, 1200.0, 30.0),
    ] {
        std::fs::write(lights.join(name), cone(beam, lm, w)).unwrap();
    }
    let cat = tmp.path().join("c.sqlite");
    index(&lights, &cat);
    let query = tmp.path().join("q.ies");
    std::fs::write(&query, cone(24.0, 300.0, 1.0)).unwrap();
    let sheet = tmp.path().join("hits.png");
    let o = run_search(
        &cat,
        &query,
        &["--watts", "..20", "--sheet", sheet.to_str().unwrap()],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    // Header, then the 20° spot before the 30° one; the 30 W flood is filtered out.
    assert_eq!(lines.len(), 3, "{text}");
    assert!(
        lines[1].ends_with("spot.ies") && lines[2].ends_with("narrow.ies"),
        "{text}"
    );
    let img = image::open(&sheet).unwrap();
    // One row for the query and one per hit, 250 px each.
    assert_eq!((img.width(), img.height()), (1000, 3 * 250));
}

#[test]
fn bad_inputs_exit_2_and_write_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let query = dir.join("q.ies");
    std::fs::write(&query, cone(30.0, 500.0, 5.0)).unwrap();
    let s = |p: &Path| p.to_str().unwrap().to_owned();
    let refused = |args: &[&str], words: &[&str]| {
        let o = gonio(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        for w in words {
            assert!(e.contains(w), "{args:?}: {e} lacks {w}");
        }
    };
    // A missing index, and a file that is no SQLite database.
    let missing = dir.join("missing.sqlite");
    refused(
        &["catalogue", "search", &s(&missing), "--like", &s(&query)],
        &["missing.sqlite", "cannot open"],
    );
    let notes = dir.join("notes.sqlite");
    std::fs::write(&notes, "my notes\n".repeat(100)).unwrap();
    refused(
        &["catalogue", "search", &s(&notes), "--like", &s(&query)],
        &["notes.sqlite", "not an SQLite database"],
    );
    // Indexing onto it is refused too, and leaves it as it was.
    let lights = dir.join("lights");
    std::fs::create_dir(&lights).unwrap();
    std::fs::write(lights.join("a.ies"), cone(30.0, 500.0, 5.0)).unwrap();
    refused(
        &["catalogue", "index", &s(&lights), "-o", &s(&notes)],
        &["not an SQLite database", "refusing"],
    );
    assert_eq!(
        std::fs::read_to_string(&notes).unwrap(),
        "my notes\n".repeat(100)
    );
    // A catalogue of only bad files: each named with its error, no index written.
    let junk = dir.join("junk");
    std::fs::create_dir(&junk).unwrap();
    std::fs::write(
        junk.join("broken.ies"),
        "IESNA:LM-63-2002\nTILT=NONE\n1 -1 x\n",
    )
    .unwrap();
    std::fs::write(junk.join("readme.txt"), "hello\n").unwrap();
    let out = dir.join("junk.sqlite");
    refused(
        &["catalogue", "index", &s(&junk), "-o", &s(&out)],
        &["no light distribution", "broken.ies", "line 3, column 6"],
    );
    assert!(!out.exists());
    // A query that is no distribution, with a sheet asked for: no sheet.
    let cat = dir.join("ok.sqlite");
    index(&lights, &cat);
    let sheet = dir.join("hits.png");
    refused(
        &[
            "catalogue",
            "search",
            &s(&cat),
            "--like",
            &s(&junk.join("readme.txt")),
            "--sheet",
            &s(&sheet),
        ],
        &["readme.txt", "neither an LDT image"],
    );
    refused(
        &[
            "catalogue",
            "search",
            &s(&cat),
            "--like",
            &s(&query),
            "--lumens",
            "9..x",
        ],
        &["--lumens", "no range"],
    );
    assert!(!sheet.exists());
    assert_eq!(
        file_names(dir),
        ["junk", "lights", "notes.sqlite", "ok.sqlite", "q.ies"]
    );
}
