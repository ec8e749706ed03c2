//! Filters on hand-made catalogues and the errors of opening something that is no index.

use std::f64::consts::PI;

use gonio_catalogue::{Catalogue, Error, Filters, SearchOptions, query_shape};

use crate::common::{catalogue_of, ies_rotational};

/// A cone of full beam `beam` degrees (constant inside, 0 outside) carrying about `lumens`.
fn cone(name: &str, beam: f64, lumens: f64, watts: f64) -> (String, Vec<u8>) {
    let half = (beam / 2.0).to_radians();
    let cd = lumens / (2.0 * std::f64::consts::PI * (1.0 - half.cos()));
    let text = ies_rotational(name, watts, |t| if t <= beam / 2.0 { cd } else { 0.0 });
    (format!("{name}.ies"), text.into_bytes())
}

#[test]
fn filters_keep_exactly_the_rows_that_state_those_figures() {
    // Beams 20–90°, lumens 500–3000, watts 8–40: the expected rows are read off this table.
    let table = [
        ("a", 20.0, 500.0, 8.0),
        ("b", 30.0, 1000.0, 12.0),
        ("c", 36.0, 1200.0, 15.0),
        ("d", 60.0, 1400.0, 18.0),
        ("e", 90.0, 3000.0, 40.0),
        ("f", 30.0, 2000.0, 25.0),
    ];
    let files: Vec<_> = table.iter().map(|&(n, b, l, w)| cone(n, b, l, w)).collect();
    let dir = tempfile::tempdir().unwrap();
    let cat = catalogue_of(dir.path(), &files);
    let query = query_shape(&files[0].1).unwrap();
    let names = |filters: Filters| -> Vec<String> {
        let opts = SearchOptions {
            n: 10,
            mirror: false,
            filters,
        };
        let mut v: Vec<String> = cat
            .search(&query, &opts)
            .unwrap()
            .0
            .into_iter()
            .map(|h| h.path.trim_end_matches(".ies").to_owned())
            .collect();
        v.sort();
        v
    };
    let r = |s: &str| Some(s.parse().unwrap());
    assert_eq!(names(Filters::default()), ["a", "b", "c", "d", "e", "f"]);
    assert_eq!(
        names(Filters {
            lumens: r("800..1500"),
            ..Filters::default()
        }),
        ["b", "c", "d"]
    );
    assert_eq!(
        names(Filters {
            lumens: r("800..1500"),
            beam: r("..40"),
            ..Filters::default()
        }),
        ["b", "c"]
    );
    assert_eq!(
        names(Filters {
            watts: r("..20"),
            ..Filters::default()
        }),
        ["a", "b", "c", "d"]
    );
    assert_eq!(
        names(Filters {
            beam: r("50.."),
            ..Filters::default()
        }),
        ["d", "e"]
    );
    assert!(
        names(Filters {
            lumens: r("5000.."),
            ..Filters::default()
        })
        .is_empty()
    );
    // The nearest to the 20° cone is itself, then the 30° cones before the floods.
    let (hits, _) = cat.search(&query, &SearchOptions::default()).unwrap();
    let order: Vec<&str> = hits.iter().map(|h| h.path.as_str()).collect();
    assert_eq!(order[0], "a.ies");
    assert!(order.iter().position(|&p| p == "b.ies") < order.iter().position(|&p| p == "d.ies"));
    assert!(order.iter().position(|&p| p == "d.ies") < order.iter().position(|&p| p == "e.ies"));
    // Stated figures come back with the hit.
    let a = &hits[0];
    assert_eq!(a.watts, Some(8.0));
    assert_eq!(a.manufacturer.as_deref(), Some("ACME Lighting"));
    // The file steps from the cone's candela to 0 over the next degree, which the photometry
    // interpolates linearly: 2π ∫ I(θ) sin θ dθ with that ramp, by the midpoint rule.
    let (half, cd) = (
        10.0f64,
        500.0 / (2.0 * PI * (1.0 - 10f64.to_radians().cos())),
    );
    let steps = 100_000;
    let flux: f64 = (0..steps)
        .map(|i| {
            let t = (i as f64 + 0.5) * 180.0 / steps as f64;
            let i_t = if t <= half {
                cd
            } else {
                (cd * (half + 1.0 - t)).max(0.0)
            };
            2.0 * PI * i_t * t.to_radians().sin() * (180.0 / steps as f64).to_radians()
        })
        .sum();
    assert!(
        (a.lumens / flux - 1.0).abs() < 0.01,
        "{} vs {flux}",
        a.lumens
    );
    assert!((a.beam_deg[0] - 20.0).abs() < 1.5, "{:?}", a.beam_deg);
}

#[test]
fn opening_what_is_no_catalogue_says_what_it_is() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("none.sqlite");
    assert!(matches!(Catalogue::open(&missing), Err(Error::Open { .. })));
    let text = dir.path().join("notes.sqlite");
    std::fs::write(&text, "these are my notes, not a database\n".repeat(200)).unwrap();
    let e = Catalogue::open(&text).err().unwrap();
    assert!(matches!(e, Error::NotSqlite { .. }), "{e:?}");
    assert!(e.to_string().contains("not an SQLite database"), "{e}");
    let other = dir.path().join("other.sqlite");
    let conn = rusqlite::Connection::open(&other).unwrap();
    conn.execute_batch("CREATE TABLE lamps (name TEXT); INSERT INTO lamps VALUES ('x');")
        .unwrap();
    drop(conn);
    let e = Catalogue::open(&other).err().unwrap();
    assert!(matches!(e, Error::NotACatalogue { .. }), "{e:?}");
    // Nothing was written beside them.
    assert_eq!(
        gonio_testkit::file_names(dir.path()),
        ["notes.sqlite", "other.sqlite"]
    );
}

#[test]
fn a_query_that_is_no_distribution_is_refused() {
    assert!(matches!(
        query_shape(b"hello\nworld\n"),
        Err(Error::NotADistribution { .. })
    ));
    assert!(matches!(
        query_shape(b""),
        Err(Error::NotADistribution { .. })
    ));
    // A dark luminaire has no shape.
    let dark = ies_rotational("dark", 1.0, |_| 0.0);
    assert!(matches!(query_shape(dark.as_bytes()), Err(Error::Dark)));
    // A broken IES file keeps its parser's line and column.
    let e = query_shape(b"IESNA:LM-63-2002\nTILT=NONE\n1 -1 x\n").unwrap_err();
    assert!(matches!(e, Error::Photometry { .. }), "{e:?}");
    assert!(e.to_string().contains("line 3"), "{e}");
}

#[test]
fn search_returns_what_comparing_every_row_returns() {
    // 700 rows (three blocks): lobes of random width, tilt in azimuth and lumens.
    let template = gonio_catalogue::describe(
        ies_rotational("t", 1.0, |t| t.to_radians().cos().max(0.0)).as_bytes(),
    )
    .unwrap()
    .remove(0);
    let mut rng = fastrand::Rng::with_seed(7);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("many.sqlite");
    let mut w = gonio_catalogue::IndexWriter::create(&path).unwrap();
    let mut shapes = Vec::new();
    for k in 0..700 {
        let (n, a, p0) = (1.0 + 30.0 * rng.f64(), rng.f64(), rng.f64() * 6.0);
        let shape = gonio_catalogue::Shape::of(|t, p| {
            t.cos().max(0.0).powf(n) * (1.0 + a * (p - p0).cos())
        })
        .unwrap();
        let mut e = template.clone();
        e.lumens = 100.0 + 20.0 * k as f64;
        e.shape = shape.clone();
        // Each its own content (a hash of its own): rows of one hash are copies of one file.
        w.add(&format!("{k}.ies"), &format!("h{k}"), &[e]).unwrap();
        shapes.push((format!("{k}.ies"), e_lumens(k), shape));
    }
    w.finish().unwrap();
    let cat = Catalogue::open(&path).unwrap();
    let query =
        gonio_catalogue::Shape::of(|t, p| t.cos().max(0.0).powf(9.0) * (1.0 + 0.4 * p.sin()))
            .unwrap();
    for (mirror, lumens) in [(false, None), (true, None), (false, Some("3000..9000"))] {
        let filters = Filters {
            lumens: lumens.map(|l| l.parse().unwrap()),
            ..Filters::default()
        };
        let (hits, stats) = cat
            .search(
                &query,
                &SearchOptions {
                    n: 8,
                    mirror,
                    filters: filters.clone(),
                },
            )
            .unwrap();
        // Brute force: every row passing the filter compared, sorted by distance.
        let mut all: Vec<(f64, &str)> = shapes
            .iter()
            .filter(|(_, lm, _)| lumens.is_none() || (3000.0..=9000.0).contains(lm))
            .map(|(name, _, s)| (query.compare(s, mirror).distance, name.as_str()))
            .collect();
        all.sort_by(|a, b| a.0.total_cmp(&b.0));
        let expected: Vec<&str> = all.iter().take(8).map(|x| x.1).collect();
        let got: Vec<&str> = hits.iter().map(|h| h.path.as_str()).collect();
        assert_eq!(got, expected, "mirror {mirror}, lumens {lumens:?}");
        assert_eq!(stats.rows, all.len());
        // And the bounds spared most of the exact comparisons.
        assert!(stats.compared < all.len() / 2, "{stats:?}");
    }
}

fn e_lumens(k: usize) -> f64 {
    100.0 + 20.0 * k as f64
}

#[test]
fn two_copies_of_one_file_are_one_hit_listing_both_paths() {
    let (_, spot) = cone("spot", 30.0, 800.0, 8.0);
    let (_, flood) = cone("flood", 90.0, 2000.0, 20.0);
    // A second spot with other bytes (its name) but the same shape stays a hit of its own.
    let (_, renamed) = cone("spot2", 30.0, 800.0, 8.0);
    let files = vec![
        ("x/spot.ies".to_owned(), spot.clone()),
        ("flood.ies".to_owned(), flood),
        ("y/spot.ies".to_owned(), spot),
        ("z/spot2.ies".to_owned(), renamed),
    ];
    let dir = tempfile::tempdir().unwrap();
    let cat = catalogue_of(dir.path(), &files);
    assert_eq!(cat.len().unwrap(), 3);
    let (hits, stats) = cat
        .search(
            &query_shape(&files[0].1).unwrap(),
            &SearchOptions::default(),
        )
        .unwrap();
    assert_eq!(stats.rows, 3);
    let paths: Vec<&[String]> = hits.iter().map(|h| h.paths.as_slice()).collect();
    assert_eq!(paths.len(), 3, "{paths:?}");
    let spot = hits
        .iter()
        .find(|h| h.paths.len() == 2)
        .expect("the copies' hit");
    assert_eq!(spot.paths, ["x/spot.ies", "y/spot.ies"]);
    assert_eq!(spot.path, "x/spot.ies");
    for h in &hits {
        if h.id != spot.id {
            assert_eq!(h.paths.len(), 1, "{:?}", h.paths);
            assert_eq!(h.paths[0], h.path);
        }
    }
}
